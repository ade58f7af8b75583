"""Conservative SDOF: potential, equilibria, separatrix, speed on an energy level."""
import math

import numpy as np
import pytest

import nvlib as nv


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
