"""Conservative SDOF: potential, equilibria, separatrix, speed on an energy level."""
import math

import numpy as np
import pytest

import nvlib as nv
from scipy.special import ellipk


@pytest.fixture
def example_1_3_1():
    return nv.ConservativeSDOF.polynomial([0.0, 1.0, 0.0, -0.1])


def test_potential_eq_1_3_5(example_1_3_1):
    x = np.linspace(-5, 5, 11)
    np.testing.assert_allclose(example_1_3_1.potential(x), x**2 / 2 - x**4 / 40, rtol=1e-14)


def test_equilibria_of_example_1_3_1(example_1_3_1):
    eq = example_1_3_1.equilibria((-6, 6))
    assert [e.kind for e in eq] == ["saddle", "centre", "saddle"]
    np.testing.assert_allclose([e.x for e in eq], [-math.sqrt(10), 0.0, math.sqrt(10)], atol=1e-10)
    assert example_1_3_1.separatrix_levels((-6, 6)) == [pytest.approx(2.5)]
    # the seed's +/- sqrt(20) are the zeros of the potential, not its extrema
    assert example_1_3_1.potential(math.sqrt(20)) == pytest.approx(0.0, abs=1e-12)


def test_speed_on_energy_level_conserves_energy(example_1_3_1):
    h = 1.0
    traj = nv.simulate(example_1_3_1, [0.0, math.sqrt(2 * h)], 20.0)
    speed = example_1_3_1.velocity(traj["x"], h)
    np.testing.assert_allclose(np.abs(traj["v"]), speed, atol=1e-6)
    assert np.isnan(example_1_3_1.velocity(2.5, 1.0))   # F(2.5) = 2.15 > h


def test_numerical_potential_and_cusp():
    pend = nv.ConservativeSDOF(np.sin)
    assert pend.potential(math.pi) == pytest.approx(2.0)
    kinds = [e.kind for e in pend.equilibria((-4, 4))]
    assert kinds == ["saddle", "centre", "saddle"]
    cusp = nv.ConservativeSDOF.polynomial([0.0, 0.0, 1.0])
    assert [e.kind for e in cusp.equilibria((-1, 1))] == ["cusp"]


def test_bad_input():
    with pytest.raises(ValueError, match="restoring"):
        nv.ConservativeSDOF(3.0)
    with pytest.raises(ValueError, match="x_range"):
        nv.ConservativeSDOF(np.sin).equilibria((2, 1))
    with pytest.raises(ValueError, match="`h`"):
        nv.ConservativeSDOF(np.sin).velocity(0.0, float("nan"))


def test_portrait_plot(example_1_3_1):
    ax = example_1_3_1.plot_portrait((-6, 6), (-3, 3), levels=[0.5, 1, 2, 3])
    assert len(ax.collections) >= 2


def test_flat_minimum_is_a_centre_not_a_cusp():
    quartic = nv.ConservativeSDOF.polynomial([0.0, 0.0, 0.0, 1.0])     # x'' + x^3 = 0
    assert [e.kind for e in quartic.equilibria((-1, 1))] == ["centre"]
    flat_max = nv.ConservativeSDOF.polynomial([0.0, 0.0, 0.0, -1.0])   # x'' - x^3 = 0
    assert [e.kind for e in flat_max.equilibria((-1, 1))] == ["saddle"]


@pytest.mark.parametrize("a, alpha, omega0", [(1.0, 1.0, 1.0), (0.8, -1.0, 1.0), (0.3, 5.0, 2.0)])
def test_duffing_free_response_solves_the_equation(a, alpha, omega0):
    from scipy.integrate import solve_ivp
    T = nv.duffing_free_period(a, alpha, omega0)
    t = np.linspace(0.0, 2 * T, 401)
    u = nv.conservative.duffing_free_response(t, a, alpha, omega0)
    ref = solve_ivp(lambda t, x: [x[1], -omega0**2 * x[0] - alpha * x[0] ** 3], (0.0, 2 * T),
                    [a, 0.0], t_eval=t, rtol=1e-12, atol=1e-14, method="DOP853")
    assert np.max(np.abs(u - ref.y[0])) < 1e-9 * a
    # from rest at a: zero at a quarter period, -a at half a period
    assert abs(nv.conservative.duffing_free_response(T / 4, a, alpha, omega0)) < 1e-12 * a
    assert nv.conservative.duffing_free_response(T / 2, a, alpha, omega0) == pytest.approx(-a, abs=1e-12)


def test_duffing_free_response_linear_limit_and_bad_input():
    t = np.linspace(0.0, 10.0, 11)
    assert np.allclose(nv.conservative.duffing_free_response(t, 0.5, 0.0, 3.0), 0.5 * np.cos(3.0 * t),
                       rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="amplitude"):
        nv.conservative.duffing_free_response(t, 1.5, -1.0)       # outside the separatrix


# --------------------------------------------------------------------------------------
# ConservativeSDOF.period (energy quadrature), added for lectures 11 and 12: checked against
# closed-form periods (linear, Duffing, pendulum, bilinear spring) and the LP series of an
# asymmetric (quadratic) spring.
# --------------------------------------------------------------------------------------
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


def test_period_bad_input():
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
