"""Averaging (Krylov-Bogoliubov) and generalized averaging (KBM), lectures 3.7, 3.8, 6.3, 6.4:
self-excited limit cycles, the viscous/quadratic/Coulomb decay laws, forced resonance
(equal to first-order multiple scales) and the van der Pol frequency 1 - eps^2/16."""
import math

import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import Oscillator, a, averaging, beta, eps, multiple_scales, t
from nvlib.perturbation import Oscillator, a, averaging, eps, t, u, v
from scipy.special import ellipk
from nvlib.perturbation import Oscillator, a, averaging, eps

R = sp.Rational
W0, AL, MU, F, C = sp.symbols("omega0 alpha mu f c", positive=True)
a0 = sp.Symbol("a_0", positive=True)


def same(x, y):
    return sp.simplify(sp.expand(x - y)) == 0


def peaks(x, t_eval):
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    return t_eval[i], x[i]


def test_van_der_pol_amplitude_two_and_its_transient():
    av = averaging(Oscillator.van_der_pol(omega0=W0))
    assert same(av.a_dot, eps * a / 2 * (1 - a**2 / 4)) and av.phase_dot == 0
    assert av.limit_cycle() == [(2, W0)]
    hist = av.amplitude_history()
    expected = 2 * a0 * sp.exp(eps * t / 2) / sp.sqrt(4 + a0**2 * (sp.exp(eps * t) - 1))
    assert same(hist**2, expected**2)       # (sympy cannot take sqrt(1/x) = 1/sqrt(x))
    e = 0.05
    t_eval = np.linspace(0, 150, 15001)
    x = nv.simulate(nv.VanDerPol(omega0=1.0, eps=e), [0.2, 0.0], (0, 150), t_eval=t_eval)["x"]
    tp, xp = peaks(x, t_eval)
    env = sp.lambdify((t,), hist.subs({a0: 0.2, eps: e}))(tp)
    np.testing.assert_allclose(xp, env, rtol=0.03)


def test_rayleigh_amplitude():
    av = averaging(Oscillator.rayleigh(omega0=W0))
    ((amp, freq),) = av.limit_cycle()
    assert same(amp, 2 / (sp.sqrt(3) * W0)) and freq == W0


def test_decay_laws_viscous_quadratic_coulomb():
    """Viscous 2 eps c u': a' = -eps c a, a = a0 exp(-eps c t).
    Quadratic eps c u'|u'|: a' = -(4/(3 pi)) eps c omega0 a^2 (equivalent viscous coefficient
    8 c omega0 a/(3 pi)), a = a0/(1 + 4 eps c omega0 a0 t/(3 pi)).
    Coulomb eps c sgn u': a' = -2 eps c/(pi omega0), a = a0 - 2 eps c t/(pi omega0)."""
    vis = averaging(Oscillator.damped("viscous", omega0=W0, c=C))
    assert same(vis.a_dot, -eps * C * a) and vis.phase_dot == 0
    assert same(vis.amplitude_history(), a0 * sp.exp(-eps * C * t))
    quad = averaging(Oscillator.damped("quadratic", omega0=W0, c=C))
    assert same(quad.a_dot, -4 * eps * C * W0 * a**2 / (3 * sp.pi)) and quad.phase_dot == 0
    c_eq = 8 * C * W0 * a / (3 * sp.pi)                   # equivalent viscous damping
    assert same(quad.a_dot, -eps * c_eq * a / 2)
    assert same(quad.amplitude_history(), a0 / (1 + 4 * eps * C * W0 * a0 * t / (3 * sp.pi)))
    coul = averaging(Oscillator.damped("coulomb", omega0=W0, c=C))
    assert same(coul.a_dot, -2 * eps * C / (sp.pi * W0)) and coul.phase_dot == 0
    assert same(coul.amplitude_history(), a0 - 2 * eps * C * t / (sp.pi * W0))
    # written with from_expression and user symbols, the same result
    x, xd = sp.symbols("x xd", real=True)
    alt = Oscillator.from_expression(-W0**2 * x - eps * C * sp.sign(xd), u=x, v=xd)
    assert same(averaging(alt).a_dot, coul.a_dot)


def test_decay_laws_against_simulation():
    e, c = 0.05, 1.0
    t_eval = np.linspace(0, 60, 60001)
    # quadratic damping: algebraic decay
    quad = averaging(Oscillator.damped("quadratic", omega0=1, c=c))
    x = nv.simulate(Oscillator.damped("quadratic", omega0=1, c=c).to_system(eps=e), [1.0, 0.0],
                    (0, 60), t_eval=t_eval)["u"]
    tp, xp = peaks(x, t_eval)
    law = sp.lambdify((t,), quad.amplitude_history().subs({a0: 1.0, eps: e}))
    np.testing.assert_allclose(xp, law(tp), rtol=0.01)
    # Coulomb friction: each cycle loses 4 eps c / omega0^2 (the averaged rate times 2 pi)
    # (integrated while the amplitude is well above the sticking limit eps c / omega0^2)
    coul = Oscillator.damped("coulomb", omega0=1, c=c)
    t_eval = np.linspace(0, 26, 26001)
    x = nv.simulate(coul.to_system(eps=e), [1.0, 0.0], (0, 26), t_eval=t_eval,
                    max_step=0.01)["u"]
    tp, xp = peaks(x, t_eval)
    assert xp.size >= 4
    drops = -np.diff(xp)
    np.testing.assert_allclose(drops, 4 * e * c, rtol=0.01)
    rate = float(-averaging(coul).a_dot.subs(eps, e))
    assert rate * 2 * math.pi == pytest.approx(4 * e * c, rel=1e-12)


@pytest.mark.parametrize("osc, res", [
    (Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F), "primary"),
    (Oscillator.mathieu(omega0=W0, f=F, mu=MU, alpha=AL), "parametric"),
    (Oscillator.duffing(omega0=W0, alpha=AL, mu=MU), None),
    (Oscillator.van_der_pol(omega0=W0), None),
])
def test_first_order_averaging_equals_first_order_multiple_scales(osc, res):
    av, ms = averaging(osc, 1, res), multiple_scales(osc, 1, res)
    assert av.phase == ms.phase
    assert same(av.a_dot, ms.a_dot) and same(av.phase_dot, ms.phase_dot)


def test_forced_averaging_gives_the_same_response_curve():
    osc = Oscillator.duffing(omega0=1, alpha=AL, mu=MU, f=F)
    P = dict(eps=0.02, mu=0.2, alpha=1.0, f=1.2)
    rc_a = averaging(osc, 1, "primary").slow_flow.response_curve(**P)
    rc_m = multiple_scales(osc, 1, "primary").slow_flow.response_curve(**P)
    np.testing.assert_allclose([(sp.value, sp.amplitude) for sp in rc_a.special_points],
                               [(sp.value, sp.amplitude) for sp in rc_m.special_points], rtol=1e-10)
    assert averaging(osc, 1, "primary").slow_flow.peak_amplitude == F / (2 * MU)


def test_generalized_averaging_van_der_pol_frequency():
    """KBM: B2 = -1/8 + a^2/8 - 7 a^4/256 (omega0 = 1); on a = 2, omega = 1 - eps^2/16."""
    av = averaging(Oscillator.van_der_pol(omega0=1), 2)
    assert av.coefficients["A2"] == 0 and av.coefficients["B1"] == 0
    assert same(av.coefficients["B2"], -R(1, 8) + a**2 / 8 - R(7, 256) * a**4)
    ((amp, freq),) = av.limit_cycle()
    assert amp == 2 and same(freq, 1 - eps**2 / 16)
    # the period of nv.VanDerPol at eps = 0.1 (exact expansion: 1 - eps^2/16 + 17 eps^4/3072)
    e = 0.1
    t_end = 40 * 2 * math.pi
    t_eval = np.linspace(10 * 2 * math.pi, t_end, 150001)
    x = nv.simulate(nv.VanDerPol(omega0=1.0, eps=e), [2.0, 0.0], (0, t_end), t_eval=t_eval,
                    rtol=1e-12, atol=1e-12)["x"]
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t_eval[i] - x[i] * (t_eval[i + 1] - t_eval[i]) / (x[i + 1] - x[i])
    w_num = 2 * math.pi * (tc.size - 1) / (tc[-1] - tc[0])
    w_kbm = float(freq.subs(eps, e))
    assert abs(w_kbm / w_num - 1) < 1e-4
    assert abs(1.0 / w_num - 1) > 5e-4                    # first order (omega = 1) is worse


def test_generalized_averaging_duffing_and_the_corrections():
    av = averaging(Oscillator.duffing(omega0=W0, alpha=AL), 2)
    assert same(av.coefficients["B2"], -R(15, 256) * AL**2 * a**4 / W0**3)
    psi = W0 * t + beta
    assert same(av.corrections[1], AL * a**3 / (32 * W0**2) * sp.cos(3 * psi))


def test_averaging_results_print_and_plot():
    av = averaging(Oscillator.duffing(omega0=1, alpha=AL, mu=MU, f=F), 1, "primary")
    assert "Averaging" in repr(av) and av._repr_latex_().startswith("$$")
    assert len(av.plot(eps=0.02, mu=0.2, alpha=1.0, f=1.2)) >= 2
    free = averaging(Oscillator.duffing(omega0=1, alpha=AL), 2)
    assert len(free.plot(amplitudes=np.linspace(0, 1, 50), eps=0.1, alpha=1.0)) == 1
    with pytest.raises(ValueError, match="phase"):
        av.amplitude_history()


# --------------------------------------------------------------------------------------
# Lecture 17 additions: Averaging.amplitude_history is cached (the explorer and the notebook
# ask for the same closed forms) and still gives the analytical decay laws.
# --------------------------------------------------------------------------------------
W0, C = sp.symbols("omega0 c", positive=True)


a0 = sp.Symbol("a_0", positive=True)


def test_cubic_damping_closed_form():
    """u'' + omega0^2 u + eps c u'^3 = 0: a' = -3 eps c omega0^2 a^3/8,
    a = a0 / sqrt(1 + 3 eps c omega0^2 a0^2 t/4)."""
    av = averaging(Oscillator.from_expression(-W0**2 * u - eps * C * v**3))
    assert sp.simplify(av.a_dot + sp.Rational(3, 8) * eps * C * W0**2 * a**3) == 0
    hist = av.amplitude_history(a0)
    assert sp.simplify(hist**2 - a0**2 / (1 + sp.Rational(3, 4) * eps * C * W0**2 * a0**2 * t)) == 0


def test_amplitude_history_is_cached_and_accepts_numbers():
    av = averaging(Oscillator.van_der_pol(omega0=1))
    assert av.amplitude_history(a0) is av.amplitude_history(a0)
    h = av.amplitude_history(sp.Rational(1, 2))             # a0 = 1/2
    assert h.subs(t, 0) == sp.Rational(1, 2)
    exact = 2 / sp.sqrt(1 + 15 * sp.exp(-eps * t))          # 4/a0^2 - 1 = 15
    assert sp.simplify(h**2 - exact**2) == 0


# --------------------------------------------------------------------------------------
# Lecture 18 additions: Averaging.frequency_initial_amplitude converts the KBM amplitude
# (first harmonic) into the initial displacement u(0), u'(0) = 0 of Lindstedt-Poincare.
# Checked against closed forms: Duffing (-21/256), the pendulum's exact period series
# (T/T0 = 1 + A^2/16 + 11 A^4/3072) and the quadratic-cubic frequency.
# --------------------------------------------------------------------------------------
W0, AL, A2, A3 = sp.symbols("omega0 alpha alpha2 alpha3", positive=True)


def test_duffing_kbm_amplitude_to_initial_displacement():
    kbm = averaging(Oscillator.duffing(omega0=W0, alpha=AL), 2)
    assert same(kbm.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0)
                - R(15, 256) * eps**2 * AL**2 * a**4 / W0**3)
    assert same(kbm.frequency_initial_amplitude(),
                W0 + 3 * eps * AL * a**2 / (8 * W0) - R(21, 256) * eps**2 * AL**2 * a**4 / W0**3)
    # by hand: u(0) = a + eps alpha a^3/(32 omega0^2), inverted to O(eps)
    u0 = sp.Symbol("u0", positive=True)
    a_of_u0 = u0 - eps * AL * u0**3 / (32 * W0**2)
    by_hand = sp.series(kbm.frequency.subs(a, a_of_u0), eps, 0, 3).removeO()
    assert same(by_hand.subs(u0, a), kbm.frequency_initial_amplitude())


def test_first_order_is_unchanged():
    kb = averaging(Oscillator.duffing(omega0=W0, alpha=AL), 1)
    assert same(kb.frequency_initial_amplitude(), kb.frequency)


def test_pendulum_matches_the_exact_period_series():
    """omega(A) = 1 - A^2/16 + A^4/3072 + O(A^6) from T/T0 = 2K(sin^2(A/2))/pi."""
    kbm = averaging(Oscillator.pendulum(2), 2)
    w = kbm.frequency_initial_amplitude().subs(eps, 1)
    assert same(w, 1 - a**2 / 16 + a**4 / 3072)
    for A in (0.05, 0.1, 0.2):
        exact = np.pi / (2 * ellipk(np.sin(A / 2) ** 2))
        assert abs(float(w.subs(a, A)) - exact) < 0.01 * A**6


def test_quadratic_cubic_frequency():
    """Amplitude scaling: omega = omega0 + (9 alpha3 omega0^2 - 10 alpha2^2) a^2/(24 omega0^3),
    a = u(0) (the mean shift of u1 enters u(0) but is of the same order as the result)."""
    osc = Oscillator.quadratic_cubic(omega0=W0, alpha2=A2, alpha3=A3, scaling="amplitude")
    kbm = averaging(osc, 2)
    expected = W0 + eps**2 * (9 * A3 * W0**2 - 10 * A2**2) * a**2 / (24 * W0**3)
    assert same(kbm.frequency, expected)
    assert same(kbm.frequency_initial_amplitude(), expected)   # the change of a is O(eps^3)


def test_frequency_initial_amplitude_rejects_non_conservative_and_forced():
    with pytest.raises(ValueError, match="conservative"):
        averaging(Oscillator.van_der_pol(omega0=1), 2).frequency_initial_amplitude()
    with pytest.raises(ValueError, match="free"):
        averaging(Oscillator.duffing(omega0=1, alpha=AL, mu=1, f=1), 1,
                  "primary").frequency_initial_amplitude()
