"""Averaging (Krylov-Bogoliubov) and generalized averaging (KBM), lectures 3.7, 3.8, 6.3, 6.4:
self-excited limit cycles, the viscous/quadratic/Coulomb decay laws, forced resonance
(equal to first-order multiple scales) and the van der Pol frequency 1 - eps^2/16."""
import math

import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import Oscillator, a, averaging, beta, eps, multiple_scales, t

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
