"""Lindstedt-Poincare and modified LP (lectures 3.2, 3.3, 6.1, 6.2) against published series,
the exact elliptic-integral periods and nvlib simulations."""
import math

import numpy as np
import pytest
import sympy as sp
from scipy.special import ellipk

import nvlib as nv
from nvlib.perturbation import (Oscillator, a, eps, lindstedt_poincare,
                                modified_lindstedt_poincare, tau, u)
from scipy.special import beta as beta_fn

R = sp.Rational
W0, AL, A2, A3 = sp.symbols("omega0 alpha alpha2 alpha3", positive=True)


def numerical_period(system, amplitude, n_periods=20, T_guess=2 * math.pi):
    """Mean period from upward zero crossings of u (linear interpolation; u'' ~ 0 there)."""
    t_end = (n_periods + 0.5) * T_guess
    t_eval = np.linspace(0, t_end, int(t_end / 2e-3))
    x = nv.simulate(system, [amplitude, 0.0], (0, t_end), t_eval=t_eval, rtol=1e-12,
                    atol=1e-14).x[0]
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t_eval[i] - x[i] * (t_eval[i + 1] - t_eval[i]) / (x[i + 1] - x[i])
    return (tc[-1] - tc[0]) / (tc.size - 1)


def test_duffing_to_second_and_third_order():
    lp = lindstedt_poincare(Oscillator.from_expression(-u - eps * u**3), 3)
    assert sp.expand(lp.frequency - (1 + R(3, 8) * eps * a**2 - R(21, 256) * eps**2 * a**4
                                      + R(81, 2048) * eps**3 * a**6)) == 0
    # general omega0, alpha (Nayfeh & Mook 1979, Eq. 2.3.23)
    lp = lindstedt_poincare(Oscillator.duffing(omega0=W0, alpha=AL), 2)
    expected = W0 + 3 * eps * AL * a**2 / (8 * W0) - 21 * eps**2 * AL**2 * a**4 / (256 * W0**3)
    assert sp.simplify(lp.frequency - expected) == 0
    # the solution starts from rest at u = a
    assert sp.simplify(lp.solution.subs(sp.Symbol("t", real=True), 0) - a) == 0
    u1 = AL * a**3 / (32 * W0**2) * (sp.cos(3 * tau) - sp.cos(tau))
    assert sp.simplify(lp.terms[1] - u1) == 0


def test_quadratic_cubic_both_orderings():
    """Amplitude scaling (eps alpha2 u^2 + eps^2 alpha3 u^3): omega = omega0 +
    eps^2 (9 alpha3 omega0^2 - 10 alpha2^2) a^2 / (24 omega0^3) exactly to O(eps^2).
    Eq. (1.3.7) as written (eps on both terms): omega1 = 3 alpha3 a^2/(8 omega0) and
    omega2 = -5 alpha2^2 a^2/(12 omega0^3) + O(a^3); at eps = 1 the a^2 part of the sum is
    the same combination (Nayfeh & Mook 1979, Eq. 2.3.38)."""
    amp = lindstedt_poincare(Oscillator.quadratic_cubic(W0, A2, A3, scaling="amplitude"), 2)
    combo = (9 * A3 * W0**2 - 10 * A2**2) * a**2 / (24 * W0**3)
    assert sp.simplify(amp.frequency - (W0 + eps**2 * combo)) == 0
    eq = lindstedt_poincare(Oscillator.quadratic_cubic(W0, A2, A3), 2)
    assert sp.simplify(eq.corrections[0] - 3 * A3 * a**2 / (8 * W0)) == 0
    a2_part = sp.expand(eq.frequency.subs(eps, 1)).coeff(a, 2)
    assert sp.simplify(a2_part - combo / a**2) == 0
    # the full second-order term with u(0) = a: the quadratic term makes omega depend on
    # the sign of u(0) (an a^3 term)
    assert sp.simplify(eq.corrections[1] - (-5 * A2**2 * a**2 / (12 * W0**3)
                                            + A2 * A3 * a**3 / (4 * W0**3)
                                            - 21 * A3**2 * a**4 / (256 * W0**3))) == 0


def test_pendulum_against_the_elliptic_integral_series():
    """theta'' + sin theta = 0: omega = pi/(2K(m)), m = sin^2(a/2) = 1 - a^2/16 + a^4/3072."""
    lp1 = lindstedt_poincare(Oscillator.pendulum(order=1), 1)
    assert sp.expand(lp1.frequency.subs(eps, 1) - (1 - a**2 / 16)) == 0
    lp2 = lindstedt_poincare(Oscillator.pendulum(order=2), 2)
    assert sp.expand(lp2.frequency.subs(eps, 1) - (1 - a**2 / 16 + a**4 / 3072)) == 0
    for amp in (0.2, 0.4):
        exact = math.pi / (2 * ellipk(math.sin(amp / 2) ** 2))
        e1 = abs(lp1.frequency_numeric(amp, eps=1) / exact - 1)
        e2 = abs(lp2.frequency_numeric(amp, eps=1) / exact - 1)
        assert e1 < 1e-3 * (amp / 0.4) ** 4 * 1.5    # O(a^4)
        assert e2 < 3e-5 * (amp / 0.4) ** 6           # O(a^6)
        assert e2 < e1


@pytest.mark.parametrize("model, osc, params", [
    (lambda e: nv.Duffing(alpha=1.0, beta=e), Oscillator.from_expression(-u - eps * u**3), {}),
    (lambda e: nv.QuadraticCubicOscillator(omega0=1.0, eps=e, alpha2=0.5, alpha3=1.0),
     Oscillator.quadratic_cubic(1, A2, A3), {"alpha2": 0.5, "alpha3": 1.0}),
])
def test_frequency_against_nvlib_simulation_error_is_third_order(model, osc, params):
    lp = lindstedt_poincare(osc, 2)
    errs = []
    for e in (0.08, 0.04):
        T_num = numerical_period(model(e), 1.0)
        T_lp = lp.period_numeric(1.0, eps=e, **params)
        errs.append(abs(T_lp / T_num - 1))
    assert errs[0] < 2e-4
    assert 5 < errs[0] / errs[1] < 11                   # halving eps divides it by ~8


def test_solution_follows_the_simulation_over_many_periods():
    lp = lindstedt_poincare(Oscillator.from_expression(-u - eps * u**3), 2)
    e = 0.1
    t_eval = np.linspace(0, 60, 1201)
    ref = nv.simulate(nv.Duffing(alpha=1.0, beta=e), [1.0, 0.0], (0, 60), t_eval=t_eval,
                      rtol=1e-11, atol=1e-13)["x"]
    # uniformly valid: the phase error after ~10 periods is still O(eps^3 t)
    assert np.abs(lp.solution_numeric(t_eval, 1.0, eps=e) - ref).max() < 0.02


def test_modified_lp_limit_ratio_for_strong_nonlinearity():
    """As eps a^2 -> oo: first order omega/(sqrt(eps) a) -> sqrt(3)/2 = 0.866025, exact
    pi/(2 K(1/2)) = 0.847213 (Cheung, Chen & Lau 1991): 2.2 % error."""
    duff = Oscillator.from_expression(-u - eps * u**3)
    exact = math.pi / (2 * ellipk(0.5))
    assert exact == pytest.approx(0.847213, abs=1e-6)
    m1 = modified_lindstedt_poincare(duff, 1)
    assert sp.simplify(m1.frequency - sp.sqrt(1 + R(3, 4) * eps * a**2)) == 0
    ratio1 = m1.strong_limit() / a
    assert sp.simplify(ratio1 - sp.sqrt(3) / 2) == 0
    assert float(ratio1) == pytest.approx(0.866025, abs=1e-6)
    assert 0.021 < float(ratio1) / exact - 1 < 0.023
    m2 = modified_lindstedt_poincare(duff, 2)
    assert m2.deltas == (-R(1, 24),)
    assert abs(float(m2.strong_limit() / a) / exact - 1) < 1e-3
    # classical LP diverges in the same limit
    lp = lindstedt_poincare(duff, 2)
    assert sp.limit(lp.frequency / sp.sqrt(eps), eps, sp.oo) in (sp.oo, -sp.oo)
    # and the modified LP agrees with LP for small eps
    ser = sp.series(m2.frequency, eps, 0, 3).removeO()
    assert sp.expand(ser - lp.frequency) == 0


def test_modified_lp_against_simulation_for_a_strong_spring():
    duff = Oscillator.from_expression(-u - eps * u**3)
    m1, m2 = (modified_lindstedt_poincare(duff, k) for k in (1, 2))
    e = 50.0
    w_num = 2 * math.pi / numerical_period(nv.Duffing(alpha=1.0, beta=e), 1.0, n_periods=10,
                                           T_guess=2 * math.pi / 6.2)
    assert abs(m1.frequency_numeric(1.0, eps=e) / w_num - 1) < 0.022
    assert abs(m2.frequency_numeric(1.0, eps=e) / w_num - 1) < 1e-3


def test_results_plot_and_print():
    lp = lindstedt_poincare(Oscillator.pendulum(2), 2)
    lines = lp.plot(amplitude=1.0, eps=1)
    assert len(lines) >= 1
    assert "LindstedtPoincare" in repr(lp) and lp._repr_latex_().startswith("$$")
    m = modified_lindstedt_poincare(Oscillator.from_expression(-u - eps * u**3), 2)
    assert len(m.plot(amplitude=(0, 2), eps=1.0)) >= 1
    assert "alpha_{m}" in m._repr_latex_()


def test_numeric_functions_broadcast_array_parameters():
    """Arguments and array-valued parameters broadcast together (Duffing backbone,
    omega = 1 + 3 eps a^2/8 - 21 eps^2 a^4/256 at a = 1 for several eps)."""
    from nvlib.perturbation import Oscillator, lindstedt_poincare
    lp = lindstedt_poincare(Oscillator.duffing(omega0=1, alpha=1), 2)
    e = np.array([0.1, 0.2, 0.4])
    np.testing.assert_allclose(lp.frequency_numeric(1.0, eps=e), 1 + 3 * e / 8 - 21 * e**2 / 256)
    grid = lp.frequency_numeric(np.array([[0.5], [1.0]]), eps=e)
    assert grid.shape == (2, 3)
    assert lp.frequency_numeric(1.0, eps=0.1) == pytest.approx(1 + 0.3 / 8 - 0.21 / 256)


# --------------------------------------------------------------------------------------
# Lecture 13 additions to the modified Lindstedt-Poincare method: softening nonlinearities
# and restoring forces whose omega1(a) is not a monomial, against analytical results.
# --------------------------------------------------------------------------------------
def test_softening_truncated_pendulum_is_accepted():
    """u'' + u = eps u^3/6: omega1 = -a^2/8 (negative), delta2 = -1/24 as for Duffing, and the
    small-eps expansion is the LP result 1 - eps a^2/16 - 7 eps^2 a^4/3072."""
    m = modified_lindstedt_poincare(Oscillator.pendulum(order=1), 2)
    assert sp.simplify(m.omega1 + a**2 / 8) == 0
    assert m.deltas == (-R(1, 24),)
    ser = sp.series(m.frequency, eps, 0, 3).removeO()
    assert sp.expand(ser - (1 - eps * a**2 / 16 - R(7, 3072) * eps**2 * a**4)) == 0
    # alpha_m is negative for a softening spring
    assert m.alpha.subs({a: 1, eps: 1}) < 0


def test_cubic_plus_quintic_secular_terms():
    """g = -(u^3 + u^5): omega1 = 3a^2/4 + 5a^4/8; delta2 tends to the cubic value -1/24 for
    a -> 0 and to the quintic value -13/120 for a -> oo; the series agrees with LP to
    O(eps^2) and the first correction u_1 starts at zero and has no cos(tau) resonance left."""
    osc = Oscillator.from_expression(-u - eps * (u**3 + u**5))
    m = modified_lindstedt_poincare(osc, 2)
    assert sp.simplify(m.omega1 - (R(3, 4) * a**2 + R(5, 8) * a**4)) == 0
    (d2,) = m.deltas
    assert not d2.free_symbols - {a}
    assert sp.limit(d2, a, 0) == -R(1, 24)
    assert sp.limit(d2, a, sp.oo) == -R(13, 120)
    lp = lindstedt_poincare(osc, 2)
    ser = sp.series(m.frequency, eps, 0, 3).removeO()
    assert sp.expand(ser - lp.frequency) == 0
    for term in m.terms[1:]:
        assert sp.simplify(term.subs(tau, 0)) == 0


def test_quintic_strong_limit_against_the_beta_function():
    """u'' + eps u^5 = 0 (eps -> oo): omega/(sqrt(eps) a^2) = pi/(2 sqrt3 I),
    I = B(1/6, 1/2)/6; first order sqrt(10)/4, second order sqrt(321)/24 (within 0.1 %)."""
    osc = Oscillator.from_expression(-u - eps * u**5)
    exact = math.pi / (2 * math.sqrt(3) * beta_fn(1 / 6, 1 / 2) / 6)
    m1 = modified_lindstedt_poincare(osc, 1)
    m2 = modified_lindstedt_poincare(osc, 2)
    r1 = m1.strong_limit() / a**2
    r2 = m2.strong_limit() / a**2
    assert sp.simplify(r1 - sp.sqrt(10) / 4) == 0
    assert sp.simplify(r2 - sp.sqrt(321) / 24) == 0
    assert float(r1) / exact - 1 == pytest.approx(0.0585, abs=5e-4)
    assert abs(float(r2) / exact - 1) < 1e-3
