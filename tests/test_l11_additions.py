"""ConservativeSDOF.period (energy quadrature), added for lectures 11 and 12: checked against
closed-form periods (linear, Duffing, pendulum, bilinear spring) and the LP series of an
asymmetric (quadratic) spring."""
import math

import numpy as np
import pytest
from scipy.special import ellipk

import nvlib as nv


def duffing_period(x):
    """u'' + u + eps u^3 = 0 released at a: T = 4 K(m) / sqrt(1 + x), m = x / (2 (1 + x)), x = eps a^2."""
    return 4 * ellipk(x / (2 * (1 + x))) / math.sqrt(1 + x)


def test_linear_oscillator_is_isochronous():
    osc = nv.ConservativeSDOF.polynomial([0.0, 4.0])          # omega0 = 2
    periods = osc.period(np.array([1e-6, 0.3, 5.0]))
    np.testing.assert_allclose(periods, math.pi, rtol=1e-11)
    assert isinstance(osc.period(0.3), float)


@pytest.mark.parametrize("eps", [0.1, 1.0, 30.0, -0.5, -0.95])
@pytest.mark.parametrize("a", [1e-3, 0.5, 1.0])
def test_duffing_against_the_elliptic_integral(eps, a):
    osc = nv.ConservativeSDOF.polynomial([0.0, 1.0, 0.0, eps])
    assert osc.period(a) == pytest.approx(duffing_period(eps * a * a), rel=1e-10)
    assert osc.period(-a) == pytest.approx(duffing_period(eps * a * a), rel=1e-10)   # symmetric


@pytest.mark.parametrize("theta0", [0.05, 1.0, 2.5, 3.1])
def test_pendulum_against_4K(theta0):
    g_over_l = 9.81
    pend = nv.ConservativeSDOF(lambda q: g_over_l * np.sin(q),
                               potential=lambda q: g_over_l * (1 - np.cos(q)))
    exact = 4 * ellipk(math.sin(theta0 / 2) ** 2) / math.sqrt(g_over_l)
    assert pend.period(theta0) == pytest.approx(exact, rel=1e-9)


def test_bilinear_spring_half_periods_add():
    """Stiffness k1 for x > 0, k2 for x < 0: T = pi/sqrt(k1) + pi/sqrt(k2) for any amplitude
    (the kink at 0 limits the quadrature to algebraic convergence)."""
    k1, k2 = 1.0, 4.0
    osc = nv.ConservativeSDOF(lambda x: np.where(x > 0, k1 * x, k2 * x),
                              potential=lambda x: np.where(x > 0, k1 * x * x, k2 * x * x) / 2)
    exact = math.pi / math.sqrt(k1) + math.pi / math.sqrt(k2)
    for x0 in (0.7, -0.2):
        assert osc.period(x0, n_nodes=400) == pytest.approx(exact, rel=1e-6)


def test_quadratic_spring_frequency_follows_the_lp_series():
    """x'' + x + alpha x^2 = 0 released at a: omega = 1 - 5 alpha^2 a^2/12 - 5 alpha^3 a^3/18
    + O(a^4) (Lindstedt-Poincare with u(0) = a); the a^3 term makes T depend on the side."""
    alpha = 0.5
    osc = nv.ConservativeSDOF.polynomial([0.0, 1.0, alpha])
    for a in (0.02, 0.04, -0.04):
        omega = 2 * math.pi / osc.period(a)
        series = 1 - 5 * alpha**2 * a**2 / 12 - 5 * alpha**3 * a**3 / 18
        assert abs(omega - series) < 0.1 * a**4
    assert osc.period(0.3) != pytest.approx(osc.period(-0.3), rel=1e-3)


def test_bad_input():
    duff = nv.ConservativeSDOF.polynomial([0.0, 1.0, 0.0, -0.1])    # saddles at +/- sqrt(10)
    with pytest.raises(ValueError, match="escapes"):
        duff.period(4.0)                                          # released beyond the saddle
    with pytest.raises(ValueError, match="equilibrium"):
        duff.period(0.0)
    with pytest.raises(ValueError, match="x_range"):
        duff.period(12.0)
    with pytest.raises(ValueError, match="x_range"):
        duff.period(1.0, x_range=(1.0, -1.0))
    with pytest.raises(ValueError, match="x0"):
        duff.period(float("nan"))
    with pytest.raises(ValueError, match="separatrix"):
        nv.ConservativeSDOF(np.sin, potential=lambda q: 1 - np.cos(q)).period(-math.pi + 1e-15)
