"""Multi-harmonic balance by alternating frequency-time (lectures 3.6, 3.12): exact linear
response, the closed-form one-term balance of the Duffing oscillator, geometric
convergence toward shooting, folds against continuation of periodic orbits, a 1/3
subharmonic checked by shooting, and the input checks."""
import math

import numpy as np
import pytest
from scipy.optimize import fsolve

import nvlib as nv
from nvlib.harmonic_balance import harmonic_balance_response, solve_harmonic_balance

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)


def one_term_relation(a, W, d=0.1, al=1.0, be=0.3, g=0.2):
    """a^2 [(Omega^2 - alpha - 3 beta a^2/4)^2 + (delta Omega)^2] - gamma^2."""
    return a**2 * ((W**2 - al - 0.75 * be * a**2) ** 2 + (d * W) ** 2) - g**2


def test_linear_oscillator_is_exact_with_one_harmonic():
    """m x'' + c x' + k x = F sin(omega t): x = X sin(omega t - phi) exactly."""
    m, c, k, F, w = 1.0, 0.2, 4.0, 1.0, 1.5
    sdof = nv.LinearSDOF(m=m, c=c, k=k, F=F, omega=w)
    X = F / math.hypot(k - m * w**2, c * w)
    phi = math.atan2(c * w, k - m * w**2)
    for H in (1, 5):
        hb = solve_harmonic_balance(sdof, n_harmonics=H)
        assert hb.success and hb.status == "converged"
        assert hb.amplitude(1) == pytest.approx(X, rel=1e-12)
        # sin(wt - phi) = cos(phi) sin(wt) - sin(phi) cos(wt)
        assert hb.cos[0] == pytest.approx(-X * math.sin(phi), rel=1e-12)
        assert hb.sin[0] == pytest.approx(X * math.cos(phi), rel=1e-12)
        assert np.all(np.abs(hb.harmonic_amplitudes[2:]) < 1e-14) and abs(hb.constant) < 1e-14
        assert hb.max_amplitude == pytest.approx(X, rel=1e-6)
        t = np.linspace(0, 10, 7)
        np.testing.assert_allclose(hb.evaluate(t), X * np.sin(w * t - phi), atol=1e-12)
        np.testing.assert_allclose(hb.evaluate(t, 1), X * w * np.cos(w * t - phi), atol=1e-12)


def test_one_term_balance_is_the_closed_form_cubic():
    """H = 1 reproduces duffing_frequency_response: every point of the continued branch
    satisfies the frequency-response cubic, the folds are its turning points, and the
    amplitudes at a frequency inside the fold interval are the closed form's three."""
    fr = harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=1, stability=None)
    assert fr.success
    a, W = fr.harmonic(1), fr.Omega
    # to the corrector tolerance of the continuation
    np.testing.assert_allclose(one_term_relation(a, W) / 0.2**2, 0.0, rtol=0, atol=1e-9)
    assert np.all(np.abs(fr.coefficients[0]) < 1e-12)       # no mean for odd g

    # folds of the cubic: relation and its a-derivative vanish together
    def fold(x):
        a_, W_ = x
        h = 1e-6
        return [one_term_relation(a_, W_),
                (one_term_relation(a_ + h, W_) - one_term_relation(a_ - h, W_)) / (2 * h)]

    exact = sorted(fsolve(fold, guess, xtol=1e-12)[1] for guess in ((0.8, 1.17), (1.58, 1.256)))
    np.testing.assert_allclose(sorted(sp.value for sp in fr.special("fold")), exact, atol=1e-8)
    # and the closed form of duffing_frequency_response (jumps sampled on its grid)
    cf = nv.duffing_frequency_response(DUFF)
    np.testing.assert_allclose(sorted(sp.value for sp in fr.special("fold")), [sp.value for sp in cf.special_points], atol=1e-5)
    three = cf.amplitudes_at(1.2)
    assert three.size == 3
    for guess in three:
        # the closed form's phase: x = u cos + v sin, (u, v) = gamma (-kappa, delta W) / den
        kappa = 1.2**2 - 1.0 - 0.225 * guess**2
        den = kappa**2 + (0.1 * 1.2) ** 2
        hb = solve_harmonic_balance(DUFF, 1.2, n_harmonics=1,
                                    x0=[0.0, -0.2 * kappa / den, 0.2 * 0.1 * 1.2 / den])
        assert hb.success
        assert one_term_relation(hb.amplitude(1), 1.2) == pytest.approx(0.0, abs=1e-14)
        assert hb.amplitude(1) == pytest.approx(guess, rel=1e-3)


def test_convergence_in_the_number_of_harmonics_is_geometric():
    """Strongly nonlinear Duffing (max x ~ 1.9): max over one period of
    abs(x_HB - x_shoot) falls by a roughly constant factor per two harmonics."""
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=2.0, omega=1.6)
    orbit = nv.shoot(duff, [1.5, 0.0])
    assert orbit.success
    traj = orbit.trajectory(801)
    errs, guess = [], np.array([0.0, orbit.amplitude(), 0.0])
    for H in (1, 3, 5, 7, 9, 11):
        hb = solve_harmonic_balance(duff, n_harmonics=H, x0=guess)
        assert hb.success
        errs.append(float(np.max(np.abs(hb.evaluate(traj.t) - traj["x"]))))
        guess = hb
    errs = np.array(errs)
    ratios = errs[:-1] / errs[1:]
    assert np.all(ratios > 10) and np.all(ratios < 60), ratios
    assert errs[-1] < 1e-7
    # even harmonics and the mean vanish for the odd nonlinearity
    assert np.all(hb.harmonic_amplitudes[0::2] < 1e-12)
    # the converged balance gives the shooting state and multipliers
    np.testing.assert_allclose(hb.state0, orbit.x0, atol=1e-6)
    np.testing.assert_allclose(np.sort(np.abs(hb.floquet().multipliers)),
                               np.sort(np.abs(orbit.floquet.multipliers)), atol=1e-6)


def test_folds_and_stability_agree_with_continuation_of_periodic_orbits():
    fr = harmonic_balance_response(DUFF.with_params(omega=0.8), (0.8, 2.0), n_harmonics=7)
    assert fr.success and len(fr.special("fold")) == 2
    orbit = nv.shoot(DUFF.with_params(omega=0.8), [0.3, 0.0])
    br = nv.continue_periodic_orbits(DUFF.with_params(omega=0.8), "omega", orbit.x0, (0.8, 2.0))
    ref = sorted(sp.lam for sp in br.special("cyclic fold"))
    np.testing.assert_allclose(sorted(sp.value for sp in fr.special("fold")), ref, atol=1e-7)
    # stable solid up to the upper fold, the middle branch unstable, stable again after
    i1, i2 = sorted(sp.index for sp in fr.special_points if sp.kind == "fold")
    assert fr.stable[:i1 - 1].all() and not fr.stable[i1 + 2:i2 - 1].any()
    assert fr.stable[i2 + 2:].all()
    # Floquet stability changes where the balance folds (converged H)
    changes = fr.Omega[np.flatnonzero(np.diff(fr.stable.astype(int)))]
    for W in ref:
        assert np.min(np.abs(changes - W)) < 2e-3
    # the coexisting solutions at 1.2 are periodic orbits of the ODE
    amps = fr.amplitudes_at(1.2, y="max")
    assert amps.size == 3
    i = int(np.argmin(np.abs(fr.Omega - 1.2) + 10 * ~fr.stable))
    sol = fr.solution(i)
    check = nv.shoot(sol.system, sol.state0)
    assert np.max(np.abs(check.x0 - sol.state0)) < 1e-3


def test_one_third_subharmonic_of_duffing_is_confirmed_by_shooting():
    """x'' + 0.05 x' + x + 0.2 x^3 = 3 cos(3.4 t): a period-3T response with a large
    Omega/3 component, found from a guess a1 = 1 plus the forced term gamma/(1 - Omega^2)."""
    duff = nv.Duffing(delta=0.05, alpha=1.0, beta=0.2, gamma=3.0, omega=3.4)
    H = 15
    z = np.zeros(2 * H + 1)
    z[1], z[5] = 1.0, 3.0 / (1 - 3.4**2)
    hb = solve_harmonic_balance(duff, n_harmonics=H, x0=z, subharmonic=3)
    assert hb.success and hb.period == pytest.approx(3 * 2 * math.pi / 3.4)
    assert hb.amplitude(1) > 1.0 and hb.amplitude(3) > 0.2
    orbit = nv.shoot(duff, hb.state0, period=hb.period)
    assert orbit.success
    np.testing.assert_allclose(orbit.x0, hb.state0, atol=1e-8)
    traj = orbit.trajectory(601)
    assert np.max(np.abs(hb.evaluate(traj.t) - traj["x"])) < 1e-8
    assert hb.floquet().stable and orbit.stable
    # the branch turns at a fold on the low-frequency side; its lower part is unstable
    fr = harmonic_balance_response(duff, (2.8, 4.0), n_harmonics=9, x0=hb, subharmonic=3,
                                   Omega0=3.4, direction=-1)
    assert fr.success and len(fr.special("fold")) == 1
    W_fold = sorted(sp.value for sp in fr.special("fold"))[0]
    assert 3.0 < W_fold < 3.4
    assert fr.stable[0] and not fr.stable[-1]
    # the harmonic (period-T) solution also solves the period-3T balance
    harm = solve_harmonic_balance(duff, n_harmonics=H, subharmonic=3)
    assert harm.success and harm.amplitude(1) < 1e-10


def test_bad_inputs_raise_value_errors_naming_the_argument():
    with pytest.raises(ValueError, match="n_harmonics"):
        solve_harmonic_balance(DUFF, 1.2, n_harmonics=0)
    with pytest.raises(ValueError, match="n_harmonics"):
        solve_harmonic_balance(DUFF, 1.2, n_harmonics=2.5)
    with pytest.raises(ValueError, match="n_harmonics"):
        solve_harmonic_balance(DUFF, 1.2, n_harmonics=2, subharmonic=3)
    with pytest.raises(ValueError, match="x0"):
        solve_harmonic_balance(DUFF, 1.2, n_harmonics=3, x0=[0.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="Omega"):
        solve_harmonic_balance(DUFF, -1.0)
    for bad in ((), (np.nan, 2.0), (2.0, 1.0), (0.0, 1.0)):
        with pytest.raises(ValueError, match="Omega_range"):
            harmonic_balance_response(DUFF, bad, n_harmonics=3)
    with pytest.raises(ValueError, match="param"):
        solve_harmonic_balance(DUFF, 1.2, param="Omega")
    first_order = nv.System(lambda t, x, p: (-x[0] + np.cos(p.omega * t), -x[1] + x[0]),
                            ("a", "b"), {"omega": 1.0}, period=lambda p: 2 * np.pi / p.omega)
    with pytest.raises(ValueError, match="second-order"):
        solve_harmonic_balance(first_order, 1.0)
    with pytest.raises(ValueError, match="periodically forced"):
        solve_harmonic_balance(nv.Duffing(gamma=0.0), 1.0)


def test_non_convergence_is_reported_not_raised():
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=2.0, omega=1.6)
    hb = solve_harmonic_balance(duff, n_harmonics=1)          # from zero: stalls
    assert not hb.success and hb.status == "stagnated" and "max |R|" in hb.message
    assert "not making good progress" in hb.message
    hb = solve_harmonic_balance(duff, n_harmonics=3, x0=np.r_[0, 1.9, 0, 0, 0, 0, 0],
                                max_iter=1)
    assert not hb.success and hb.status == "max_iter" and "max_iter" in hb.message
    hb = solve_harmonic_balance(duff, n_harmonics=3, x0=np.r_[0, 1.9, 0, 0, 0, 0, 0])
    assert hb.success


def test_other_forcing_parameter_names_and_plain_systems():
    """The Nayfeh-form model (forcing frequency 'Omega') and a plain System of the
    perturbation package give the same solution as the equivalent Duffing model."""
    eps, zeta, alpha, f, W = 0.2, 0.25, 1.0, 1.0, 1.1
    weak = nv.WeaklyForcedDuffing(eps=eps, zeta=zeta, alpha=alpha, f=f, Omega=W)
    same = nv.Duffing(delta=2 * eps * zeta, alpha=1.0, beta=eps * alpha, gamma=eps * f, omega=W)
    a = solve_harmonic_balance(weak, n_harmonics=5)
    b = solve_harmonic_balance(same, n_harmonics=5)
    assert a.param == "Omega" and b.param == "omega"
    np.testing.assert_allclose(a.coefficients, b.coefficients, atol=1e-12)
    from nvlib.perturbation import Oscillator
    sys_ = Oscillator.duffing(omega0=1, alpha=alpha, mu=zeta, f=f).to_system(eps=eps, Omega=W)
    c = solve_harmonic_balance(sys_, n_harmonics=5, x0=b)       # no analytic Jacobian
    np.testing.assert_allclose(c.coefficients, b.coefficients, atol=1e-9)
    d = solve_harmonic_balance(sys_, 1.3, n_harmonics=5, x0=c)   # other Omega, seeded
    e = solve_harmonic_balance(same, 1.3, n_harmonics=5, x0=c.coefficients)
    np.testing.assert_allclose(d.coefficients, e.coefficients, atol=1e-9)


# ---------------------------------------------------------------------------------------
# SlowFlow.frequency_sweep (nvlib.perturbation.slow_flow): steady states at fixed Omega
# ---------------------------------------------------------------------------------------
def _duffing_flows():
    import sympy as sp
    from nvlib.perturbation import Oscillator, multiple_scales
    al, mu, f = sp.symbols("alpha mu f", positive=True)
    osc = Oscillator.duffing(omega0=1, alpha=al, mu=mu, f=f)
    return (multiple_scales(osc, 1, "primary").slow_flow,
            multiple_scales(osc, 2, "primary").slow_flow)


def test_frequency_sweep_first_order_is_the_closed_form_cubic():
    """mu^2 + (sigma - 3 alpha a^2/8)^2 = f^2/(4 a^2): a cubic in a^2 solved independently;
    the middle of three states is the saddle (det J < 0), the others stable (trace < 0)."""
    sf1, _ = _duffing_flows()
    P = dict(eps=0.1, mu=0.25, alpha=1.0, f=1.0)
    W = np.linspace(0.7, 1.4, 57)
    sw = sf1.steady_states(W, **P)
    assert set(np.unique(sw.n_states)) == {1, 3}
    for Wk, states in zip(sw.Omega, sw.states):
        s = (Wk - 1) / 0.1
        k = 3 / 8
        # a^2 [mu^2 + (s - k A)^2] = f^2/4 with A = a^2
        roots = np.roots([k**2, -2 * s * k, s**2 + 0.25**2, -0.25])
        A = np.sort(roots[(np.abs(roots.imag) < 1e-9) & (roots.real > 0)].real)
        np.testing.assert_allclose([st.amplitude for st in states], np.sqrt(A), rtol=1e-9)
        for st in states:
            assert np.sum(st.eigenvalues).real == pytest.approx(-2 * 0.1 * 0.25, abs=1e-12)
        if len(states) == 3:
            assert [st.stable for st in states] == [True, False, True]
    # the sweep and the amplitude-traced response curve describe the same states
    rc = sf1.response_curve(**P)
    for Wk in (0.8, 1.0, 1.3):
        np.testing.assert_allclose(sw.amplitudes_at(Wk) if Wk in sw.Omega else
                                   sf1.steady_states(Wk, **P).amplitudes_at(Wk),
                                   rc.amplitudes_at(Wk), rtol=1e-3)   # rc is sampled


def test_frequency_sweep_second_order_linear_error_is_second_order():
    """alpha = 0: the exact amplitude eps f / sqrt((1 - W^2)^2 + (2 eps mu W)^2) at fixed
    sigma is matched to O(eps) at first order and O(eps^2) at second order."""
    import sympy as sp
    from nvlib.perturbation import Oscillator, multiple_scales
    mu, f = sp.symbols("mu f", positive=True)
    lin = Oscillator.duffing(omega0=1, alpha=0, mu=mu, f=f)
    flows = [multiple_scales(lin, n, "primary").slow_flow for n in (1, 2)]
    errs = np.zeros((2, 3))
    for j, e in enumerate((0.2, 0.1, 0.05)):
        W = 1 + 0.5 * e
        exact = e / math.hypot(1 - W**2, 2 * e * 0.25 * W)
        for i, sf in enumerate(flows):
            (st,) = sf.steady_states(W, eps=e, mu=0.25, f=1.0).states[0]
            assert st.stable
            errs[i, j] = abs(st.amplitude / exact - 1)
    assert np.all(errs[1] < 0.2 * errs[0])
    np.testing.assert_allclose(errs[0, :-1] / errs[0, 1:], 2.0, rtol=0.1)
    np.testing.assert_allclose(errs[1, :-1] / errs[1, 1:], 4.0, rtol=0.15)


def test_frequency_sweep_second_order_shows_extra_roots_and_checks_input():
    _, sf2 = _duffing_flows()
    P = dict(eps=0.2, mu=0.25, alpha=1.0, f=1.0)
    sw = sf2.steady_states([1.56, 0.8, 1.0], **P)
    np.testing.assert_allclose(sw.Omega, [0.8, 1.0, 1.56])              # sorted
    assert list(sw.n_states) == [1, 1, 5]
    big = [st for st in sw.states[2] if st.amplitude > 2.5]
    assert len(big) == 4 and not any(st.stable for st in big)
    W, A, S = sw.points()
    assert W.size == A.size == S.size == 7
    assert len(sw.plot(max_amplitude=2.0)) == 1         # one state below the cap each
    assert len(sw.plot()) == 6                           # a run of 1 state, then 5 states
    with pytest.raises(ValueError, match="Omega"):
        sf2.steady_states([], **P)
    with pytest.raises(ValueError, match="Omega"):
        sf2.steady_states([np.nan], **P)
    with pytest.raises(ValueError, match="mu"):
        sf2.steady_states(1.0, eps=0.2, alpha=1.0, f=1.0)
    from nvlib.perturbation import Oscillator, multiple_scales
    free = multiple_scales(Oscillator.duffing(omega0=1), 2).slow_flow
    with pytest.raises(ValueError, match="forced"):
        free.steady_states(1.0, eps=0.1)
