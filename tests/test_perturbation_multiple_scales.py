"""First-order multiple scales (lectures 3.4, 3.5, 6.5, 6.6, 6.9) against hand-derived and
published modulation equations (Nayfeh & Mook 1979, ch. 4), harmonic balance, Floquet and
nvlib simulations.

Notation: u = a cos(omega0 t + beta) for free oscillations; p_Omega Omega = p_omega omega0 +
eps sigma and gamma = eps sigma t - p_omega beta for resonances; damping 2 eps mu u'.
"""
import math

import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import (Lambda, Oscillator, a, beta, eps, gamma, multiple_scales,
                                sigma, t)

R = sp.Rational
W0, AL, MU, F = sp.symbols("omega0 alpha mu f", positive=True)


def same(x, y):
    return sp.simplify(sp.expand(x - y)) == 0


def steady_amplitude(system, x0, t_end, n_last=2000):
    traj = nv.simulate(system, x0, (0, t_end), t_eval=np.linspace(0.9 * t_end, t_end, n_last),
                       rtol=1e-9, atol=1e-11)
    x = traj.x[0]
    return 0.5 * (x.max() - x.min())


# -- free oscillations ---------------------------------------------------------------------
def test_free_damped_duffing():
    """a' = -eps mu a, beta' = 3 eps alpha a^2/(8 omega0) (hardening raises the frequency)."""
    ms = multiple_scales(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU))
    assert same(ms.a_dot, -eps * MU * a)
    assert same(ms.phase_dot, 3 * eps * AL * a**2 / (8 * W0))
    assert ms.phase == beta and same(ms.solution, a * sp.cos(W0 * t + beta))
    assert same(ms.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0))
    # closed-form solution of the slow flow (Nayfeh & Mook 1979, Eq. 4.1.12)
    a0, b0 = sp.symbols("a_0 beta_0", positive=True)
    a_t = a0 * sp.exp(-eps * MU * t)
    b_t = b0 + 3 * AL * a0**2 * (1 - sp.exp(-2 * eps * MU * t)) / (16 * MU * W0)
    assert same(sp.diff(a_t, t), ms.a_dot.subs(a, a_t))
    assert same(sp.diff(b_t, t), ms.phase_dot.subs(a, a_t))


def test_free_decay_envelope_matches_nvlib_weakly_forced_duffing():
    """Eq. (1.3.8) with f = 0 (mu = zeta omega_n): peaks follow a0 exp(-eps zeta omega_n t)."""
    e, zeta, wn = 0.05, 0.2, 1.0
    model = nv.WeaklyForcedDuffing(omega_n=wn, eps=e, zeta=zeta, alpha=1.0, f=0.0)
    t_eval = np.linspace(0, 100, 20001)
    x = nv.simulate(model, [1.0, 0.0], (0, 100), t_eval=t_eval)["x"]
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] > x[2:])) + 1
    env = np.exp(-e * zeta * wn * t_eval[i])
    np.testing.assert_allclose(x[i], env, rtol=0.01)


def test_van_der_pol_limit_cycle_amplitude_two():
    ms = multiple_scales(Oscillator.van_der_pol(omega0=W0))
    assert same(ms.a_dot, eps * a * (1 - a**2 / 4) / 2)
    assert ms.phase_dot == 0
    assert ms.slow_flow.limit_cycle_amplitudes == (2,)
    assert sp.diff(ms.a_dot, a).subs(a, 2) == -eps          # stable
    amp = steady_amplitude(nv.VanDerPol(omega0=1.0, eps=0.05), [0.5, 0.0], 400.0)
    assert amp == pytest.approx(2.0, rel=0.01)


def test_rayleigh_limit_cycle_eq_1_3_11():
    """u'' + omega0^2 u - eps (u' - u'^3) = 0: a' = eps (a/2 - 3 omega0^2 a^3/8),
    a = 2/(sqrt 3 omega0)."""
    ms = multiple_scales(Oscillator.rayleigh(omega0=W0))
    assert same(ms.a_dot, eps * (a / 2 - 3 * W0**2 * a**3 / 8))
    (amp,) = ms.slow_flow.limit_cycle_amplitudes
    assert same(amp, 2 / (sp.sqrt(3) * W0))
    num = steady_amplitude(nv.Rayleigh(omega0=1.0, eps=0.05), [0.3, 0.0], 400.0)
    assert num == pytest.approx(2 / math.sqrt(3), rel=0.01)


# -- primary resonance ---------------------------------------------------------------------
PRIMARY = multiple_scales(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F), 1, "primary")


def test_primary_resonance_modulation_equations():
    sf = PRIMARY.slow_flow
    assert PRIMARY.phase == gamma
    assert same(PRIMARY.a_dot, eps * (-MU * a + F / (2 * W0) * sp.sin(gamma)))
    assert same(a * PRIMARY.phase_dot,
                eps * (sigma * a - 3 * AL * a**3 / (8 * W0) + F / (2 * W0) * sp.cos(gamma)))
    assert same(PRIMARY.solution, a * sp.cos(sp.Symbol("Omega", positive=True) * t - gamma))
    # frequency response: sigma = 3 alpha a^2/(8 omega0) +/- sqrt(f^2/(4 omega0^2 a^2) - mu^2)
    expected = [3 * AL * a**2 / (8 * W0) + s * sp.sqrt(F**2 / (4 * W0**2 * a**2) - MU**2)
                for s in (-1, 1)]
    got = sf.detuning_branches
    assert len(got) == 2
    assert all(any(same(g, e) for g in got) for e in expected)
    assert same(sf.peak_amplitude, F / (2 * MU * W0))
    assert same(sf.backbone, 3 * AL * a**2 / (8 * W0))


P = dict(eps=0.02, mu=0.2, alpha=1.0, f=1.2, omega0=1.0)          # a_max = 3


def test_slow_flow_stability_and_jump_points():
    sf = PRIMARY.slow_flow
    rc = sf.response_curve(**P)
    assert rc.peak[1] == pytest.approx(3.0, rel=1e-6)
    lo_fold, hi_fold = rc.special_points                 # sorted by Omega
    (W_up, a_up), (W_down, a_down) = (lo_fold.value, lo_fold.amplitude), (hi_fold.value, hi_fold.amplitude)
    assert W_up < W_down and (W_up, W_down) == rc.fold_window()
    # at a fold det J = 0 (it changes sign along the curve there) and the branch has a
    # vertical tangent d sigma/d a = 0
    det = np.prod(rc.eigenvalues, axis=0).real
    for Wj, aj in [(sp.value, sp.amplitude) for sp in rc.special_points]:
        i = int(np.argmin(np.hypot((rc.Omega - Wj) / P["eps"], rc.amplitude - aj)))
        assert abs(det[i]) < 0.01 * np.abs(det).max()
        assert np.sign(det[max(i - 3, 0)]) != np.sign(det[min(i + 3, det.size - 1)])
    num_sub = {W0: 1, AL: 1, MU: 0.2, F: 1.2}
    dsig = [sp.diff(b.subs(num_sub), a) for b in sf.detuning_branches]
    for aj in [sp.amplitude for sp in rc.special_points]:
        assert min(abs(float(d.subs(a, aj))) for d in dsig) < 1e-5
    # in the hysteresis window: three states, the middle one a saddle (unstable)
    s_mid = (0.5 * (W_up + W_down) - 1.0) / P["eps"]
    states = sf.fixed_points(s_mid, **P)
    assert len(states) == 3
    assert [s.stable for s in states] == [True, False, True]
    lo, mid, hi = states
    assert np.prod(mid.eigenvalues).real < 0 < np.prod(lo.eigenvalues).real
    # stable solid, unstable dashed
    lines = rc.plot()
    assert {ln.get_linestyle() for ln in lines[:-1]} == {"-", "--"}


def test_coexisting_states_confirmed_by_simulation_of_eq_1_3_8():
    """Start nv.WeaklyForcedDuffing next to each MMS steady state (u = a cos(Omega t - gamma))."""
    sf = PRIMARY.slow_flow
    rc = sf.response_curve(**P)
    W_up, W_down = rc.fold_window()
    W = W_up + 0.3 * (W_down - W_up)
    states = sf.fixed_points((W - 1.0) / P["eps"], **P)
    model = nv.WeaklyForcedDuffing(omega_n=1.0, eps=P["eps"], zeta=P["mu"], alpha=P["alpha"],
                                   f=P["f"], Omega=W)
    T = 2 * math.pi / W
    out = []
    for s in states:
        x0 = [s.amplitude * math.cos(s.phase), s.amplitude * W * math.sin(s.phase)]
        out.append(steady_amplitude(model, x0, 140 * T, n_last=400))
    lo, mid, hi = states
    assert out[0] == pytest.approx(lo.amplitude, rel=0.03)
    assert out[2] == pytest.approx(hi.amplitude, rel=0.03)
    assert min(abs(out[1] - lo.amplitude), abs(out[1] - hi.amplitude)) < 0.05 * hi.amplitude


def test_agreement_with_harmonic_balance_at_small_eps():
    """nv.Duffing(delta, alpha, beta, gamma): delta = 2 eps mu, beta = eps alpha,
    gamma = eps f, omega0 = sqrt(alpha_D) = 1; Omega = omega0 + eps sigma."""
    e, mu_, al_, f_ = 0.002, 0.25, 1.0, 1.5
    hb = nv.duffing_frequency_response(nv.Duffing(delta=2 * e * mu_, alpha=1.0, beta=e * al_,
                                                  gamma=e * f_), n_points=4000)
    rc = PRIMARY.slow_flow.response_curve(eps=e, mu=mu_, alpha=al_, f=f_, omega0=1.0)
    assert rc.peak[1] == pytest.approx(hb.peak[1], rel=0.01)
    hb_up, hb_down = hb.fold_window()
    ms_up, ms_down = rc.fold_window()
    assert ms_up == pytest.approx(hb_up, abs=0.01 * e)
    assert ms_down == pytest.approx(hb_down, abs=0.1 * e)
    worst = 0.0
    for W in np.linspace(1 - 3 * e, 1 + 4 * e, 36):
        x, y = rc.amplitudes_at(W), hb.amplitudes_at(W)
        if len(x) == len(y) and len(x):
            worst = max(worst, np.max(np.abs(x - y) / y))
    assert worst < 0.01


# -- super- and subharmonic resonances (hard forcing, Eq. 1.3.9) --------------------------
HARD = Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F, forcing_order=0)


def test_superharmonic_resonance_nayfeh_mook_4_1_3():
    """3 Omega = omega0 + eps sigma, Lambda = f/[2(omega0^2 - Omega^2)]:
    a' = -mu a - (alpha Lambda^3/omega0) sin gamma,
    a gamma' = (sigma - 3 alpha Lambda^2/omega0) a - 3 alpha a^3/(8 omega0)
               - (alpha Lambda^3/omega0) cos gamma."""
    ms = multiple_scales(HARD, 1, "superharmonic")
    assert ms.ratio == (3, 1)
    assert same(ms.definitions[Lambda], 9 * F / (16 * W0**2))        # Omega = omega0/3
    assert same(ms.a_dot, eps * (-MU * a - AL * Lambda**3 / W0 * sp.sin(gamma)))
    assert same(a * ms.phase_dot, eps * ((sigma - 3 * AL * Lambda**2 / W0) * a
                                         - 3 * AL * a**3 / (8 * W0)
                                         - AL * Lambda**3 / W0 * sp.cos(gamma)))
    # [mu^2 + (sigma - 3 alpha Lambda^2/omega0 - 3 alpha a^2/(8 omega0))^2] a^2
    #     = alpha^2 Lambda^6/omega0^2
    nm = ((MU**2 + (sigma - 3 * AL * Lambda**2 / W0 - 3 * AL * a**2 / (8 * W0))**2) * a**2
          - AL**2 * Lambda**6 / W0**2)
    ratio = sp.simplify(ms.slow_flow.frequency_response / nm)
    assert not ratio.has(a) and not ratio.has(sigma) and ratio.is_positive
    Om = sp.Symbol("Omega", positive=True)
    assert same(ms.solution, a * sp.cos(3 * Om * t - gamma) + 2 * Lambda * sp.cos(Om * t))


def test_subharmonic_resonance_and_its_existence_condition():
    """Omega = 3 omega0 + eps sigma, gamma = eps sigma t - 3 beta (Nayfeh & Mook 1979, 4.1.4):
    a' = -mu a - (3 alpha Lambda/(4 omega0)) a^2 sin gamma,
    a gamma' = (sigma - 9 alpha Lambda^2/omega0) a - 9 alpha a^3/(8 omega0)
               - (9 alpha Lambda/(4 omega0)) a^2 cos gamma.
    Nontrivial solutions exist only if alpha Lambda^2 sigma/omega0 - 63 alpha^2 Lambda^4/(8
    omega0^2) - 2 mu^2 >= 0 (derived from the discriminant in a^2, alpha > 0)."""
    ms = multiple_scales(HARD, 1, "subharmonic")
    assert ms.ratio == (1, 3)
    assert same(ms.definitions[Lambda], -F / (16 * W0**2))           # Omega = 3 omega0
    assert same(ms.a_dot, eps * (-MU * a - 3 * AL * Lambda / (4 * W0) * a**2 * sp.sin(gamma)))
    assert same(a * ms.phase_dot, eps * ((sigma - 9 * AL * Lambda**2 / W0) * a
                                         - 9 * AL * a**3 / (8 * W0)
                                         - 9 * AL * Lambda / (4 * W0) * a**2 * sp.cos(gamma)))
    r = sp.Symbol("r", positive=True)
    rel = sp.expand(ms.slow_flow.frequency_response.subs(a, sp.sqrt(r)))
    disc = sp.discriminant(sp.Poly(rel, r))
    cond = AL * Lambda**2 * sigma / W0 - 63 * AL**2 * Lambda**4 / (8 * W0**2) - 2 * MU**2
    k = sp.simplify(disc / cond)
    assert not k.has(sigma) and k.is_positive
    # numerically: below the threshold only the trivial state, above it two more
    vals = dict(eps=0.1, mu=0.05, alpha=1.0, f=8.0, omega0=1.0)
    Lam = -8.0 / 16
    s_min = (2 * 0.05**2 + 63 * Lam**4 / 8) / Lam**2
    below = ms.slow_flow.fixed_points(0.95 * s_min, amplitudes=np.linspace(1e-3, 3, 3000), **vals)
    above = ms.slow_flow.fixed_points(1.2 * s_min, amplitudes=np.linspace(1e-3, 3, 3000), **vals)
    assert [s.amplitude for s in below] == [0.0]
    assert len(above) == 3 and above[0].amplitude == 0.0 and above[0].stable
    assert sorted(s.stable for s in above[1:]) == [False, True]
    # the default response curve starts at the threshold amplitude where the branches meet
    # (not a peak) and reaches the fold: its leftmost point is the existence threshold
    curve = ms.slow_flow.response_curve(**vals)
    a_meet = ms.slow_flow._peak(vals)
    assert curve.amplitude.size > 0 and curve.amplitude.min() >= a_meet
    assert curve.sigma.min() == pytest.approx(s_min, rel=1e-4)
    assert curve.stable.any() and not curve.stable.all()


def test_nonresonant_hard_forcing_shifts_the_frequency():
    """a beta' = (3 eps alpha/omega0)(Lambda^2 a + a^3/8) (Nayfeh & Mook 1979, 4.1.2)."""
    ms = multiple_scales(HARD, 1, None)
    assert same(ms.phase_dot, 3 * eps * AL / W0 * (Lambda**2 + a**2 / 8))
    Om = sp.Symbol("Omega", positive=True)
    assert same(ms.definitions[Lambda], F / (2 * (W0**2 - Om**2)))


# -- principal parametric resonance (Mathieu, Eq. 1.3.14) ----------------------------------
def test_mathieu_transition_curves():
    """u'' + (omega0^2 + 2 eps f cos Omega t) u = 0, Omega = 2 omega0 + eps sigma:
    the trivial solution is unstable for |sigma| < f/omega0 (Nayfeh & Mook 1979, 5.2)."""
    ms = multiple_scales(Oscillator.mathieu(omega0=W0, f=F), 1, "parametric")
    assert ms.ratio == (1, 2)
    assert set(ms.slow_flow.transition_curves) == {F / W0, -F / W0}
    damped = multiple_scales(Oscillator.mathieu(omega0=W0, f=F, mu=MU), 1, "parametric")
    assert all(any(same(c, s * sp.sqrt(F**2 / W0**2 - 4 * MU**2)) for c in
                   damped.slow_flow.transition_curves) for s in (-1, 1))
    # x'' + (delta + eps cos t) x = 0: omega0 = sqrt(delta), 2 f = 1, Omega = 1
    d = sp.Symbol("delta", positive=True)
    ms1 = multiple_scales(Oscillator.mathieu(omega0=sp.sqrt(d), f=R(1, 2), Omega=1), 1,
                          "parametric")
    curves = []
    for s_c in ms1.slow_flow.transition_curves:           # sigma(delta) = +/- 1/(2 sqrt(delta))
        d1 = sp.Symbol("d1")
        # 1 = 2 sqrt(delta) + eps sigma(delta) with delta = 1/4 + eps d1 + O(eps^2)
        expr = sp.series((2 * sp.sqrt(d) + eps * s_c - 1).subs(d, R(1, 4) + eps * d1), eps, 0, 2)
        curves.append(sp.solve(expr.removeO().coeff(eps, 1), d1)[0])
    assert set(curves) == {R(1, 2), -R(1, 2)}                  # delta = 1/4 +/- eps/2


def test_mathieu_instability_tongue_by_floquet():
    """nv.Mathieu: x'' + (omega_n^2 + 2 eps f cos Omega t) x = 0 with Omega = 1, 2 eps f = 0.1:
    unstable between delta = 1/4 -/+ 0.05 (up to O(eps^2)), stable outside."""
    def max_multiplier(delta):
        sys = nv.Mathieu(omega_n=math.sqrt(delta), eps=0.1, f=0.5, Omega=1.0)
        return np.abs(nv.monodromy(sys, [1.0, 0.0]).multipliers).max()
    assert max_multiplier(0.25) > 1.05
    assert max_multiplier(0.34) == pytest.approx(1.0, abs=1e-5)
    assert max_multiplier(0.17) == pytest.approx(1.0, abs=1e-5)


def test_parametric_duffing_response_branches():
    ms = multiple_scales(Oscillator.mathieu(omega0=W0, f=F, mu=MU, alpha=AL), 1, "parametric")
    br = ms.slow_flow.detuning_branches
    expected = [(3 * AL * a**2 / 4 + s * sp.sqrt(F**2 - 4 * MU**2 * W0**2)) / W0 for s in (-1, 1)]
    assert all(any(same(b, e) for b in br) for e in expected)
