"""Closed-form free frequencies (Duffing, pendulum) and measured oscillations, against analytical results."""
import math

import numpy as np
import pytest

import nvlib as nv


# --- closed forms -------------------------------------------------------------------------

@pytest.mark.parametrize("alpha, a", [(1.0, 1.0), (0.3, 2.0), (5.0, 0.7), (-1.0, 0.5),
                                      (-0.5, 1.2), (-2.0, 0.65)])
@pytest.mark.parametrize("omega0", [1.0, 2.5])
def test_duffing_period_matches_energy_quadrature(alpha, a, omega0):
    # u'' + omega0^2 u + alpha u^3 = 0: the energy integral by Gauss-Legendre quadrature
    well = nv.ConservativeSDOF.polynomial([0.0, omega0**2, 0.0, alpha])
    T_quad = well.period(a)
    assert nv.duffing_free_period(a, alpha, omega0) == pytest.approx(T_quad, rel=1e-11)
    assert nv.duffing_free_frequency(a, alpha, omega0) == pytest.approx(2 * math.pi / T_quad, rel=1e-11)
    # the amplitude enters through a^2 only
    assert nv.duffing_free_frequency(-a, alpha, omega0) == nv.duffing_free_frequency(a, alpha, omega0)


@pytest.mark.parametrize("omega0", [1.0, 3.0])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_duffing_frequency_small_amplitude_series(omega0, sign):
    # omega/omega0 = 1 + 3x/8 - 21x^2/256 + O(x^3), x = alpha a^2 / omega0^2
    x = sign * np.array([1e-3, 3e-3, 1e-2])
    alpha = sign * 0.8
    a = np.sqrt(x * omega0**2 / alpha)
    w = nv.duffing_free_frequency(a, alpha, omega0) / omega0
    err = w - (1 + 3 * x / 8 - 21 * x**2 / 256)
    assert np.all(np.abs(err) < 0.05 * np.abs(x) ** 3)        # next coefficient 81/2048 ~ 0.04


def test_duffing_limits_and_broadcasting():
    assert nv.duffing_free_frequency(0.0, 7.0, 2.0) == 2.0                 # linear limit
    assert nv.duffing_free_period(1.0, 0.0, 2.0) == pytest.approx(math.pi, rel=1e-15)
    # strong hardening: omega / (sqrt(alpha) a) -> pi / (2 K(1/2)) = 0.8472130848
    assert nv.duffing_free_frequency(1e6, 1.0) / 1e6 == pytest.approx(0.8472130848, rel=1e-9)
    # softening: the frequency tends to 0 at the separatrix abs(a) -> omega0/sqrt(-alpha)
    assert nv.duffing_free_frequency(1 - 1e-12, -1.0) < 0.15
    a = np.linspace(0.1, 1.0, 4)
    alpha = np.array([[1.0], [-0.5]])
    w = nv.duffing_free_frequency(a, alpha)
    assert w.shape == (2, 4)
    assert w[1, 2] == nv.duffing_free_frequency(a[2], -0.5)
    assert isinstance(nv.duffing_free_frequency(1.0, 1.0), float)


def test_pendulum_period_series_and_quadrature():
    # T omega0 / (2 pi) = 1 + theta0^2/16 + 11 theta0^4/3072 + O(theta0^6)
    th = np.array([0.05, 0.1, 0.2])
    ratio = nv.pendulum_period(th) / (2 * np.pi)
    err = ratio - (1 + th**2 / 16 + 11 * th**4 / 3072)
    np.testing.assert_allclose(err / th**6, 173 / 737280, rtol=0.02)    # the next term
    w0 = 3.0
    well = nv.ConservativeSDOF(lambda q: w0**2 * np.sin(q), potential=lambda q: w0**2 * (1 - np.cos(q)))
    for theta0 in (0.3, 1.5, 2.8, -2.0):
        assert nv.pendulum_period(theta0, w0) == pytest.approx(well.period(theta0), rel=1e-11)
    assert nv.pendulum_period(0.0, 2.0) == pytest.approx(math.pi, rel=1e-15)
    assert nv.pendulum_period(np.pi / 2) == pytest.approx(7.416298709205487, rel=1e-14)  # 4 K(1/2)


@pytest.mark.parametrize("call, name", [
    (lambda: nv.duffing_free_frequency(1.0, -1.0), "amplitude"),          # on the separatrix
    (lambda: nv.duffing_free_frequency([0.5, 2.0], -0.5), "amplitude"),   # outside it
    (lambda: nv.duffing_free_period(0.8, -4.0, 1.5), "amplitude"),
    (lambda: nv.duffing_free_frequency(1.0, 1.0, omega0=0.0), "omega0"),
    (lambda: nv.duffing_free_frequency(np.nan, 1.0), "amplitude"),
    (lambda: nv.duffing_free_frequency(1.0, np.inf), "alpha"),
    (lambda: nv.pendulum_period(np.pi), "theta0"),
    (lambda: nv.pendulum_period([0.1, -3.5]), "theta0"),
    (lambda: nv.pendulum_period(1.0, omega0=-1.0), "omega0"),
])
def test_closed_forms_reject_bad_input(call, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        call()


def test_separatrix_error_states_allowed_range():
    with pytest.raises(ValueError, match=r"abs\(amplitude\) < omega0/sqrt\(-alpha\) = 0.5"):
        nv.duffing_free_frequency(0.6, -4.0)


# --- measured oscillations ----------------------------------------------------------------

def test_linear_oscillator_period_is_exact():
    w0 = 2.0
    osc = nv.measure_oscillation(nv.LinearSDOF(m=1.0, c=0.0, k=w0**2), [1.0, 0.0], 20.0)
    assert osc.success and osc.status == "measured"
    assert osc.period == pytest.approx(2 * np.pi / w0, rel=1e-10)
    assert osc.frequency == pytest.approx(w0, rel=1e-10)
    assert osc.amplitude == pytest.approx(1.0, rel=1e-10)
    # the maximum at the release from rest is not counted: the first one is one period later
    assert osc.t_max[0] == pytest.approx(np.pi, rel=1e-10)
    np.testing.assert_allclose(osc.t_min, np.pi / 2 + np.pi * np.arange(osc.t_min.size), rtol=1e-10)
    np.testing.assert_allclose(osc.x_max, 1.0, rtol=1e-10)
    np.testing.assert_allclose(osc.x_min, -1.0, rtol=1e-10)


@pytest.mark.parametrize("alpha, a", [(1.0, 1.0), (4.0, 1.5), (-1.0, 0.8)])
def test_measured_duffing_frequency_matches_closed_form(alpha, a):
    system = nv.Duffing(delta=0.0, alpha=1.0, beta=alpha)      # u'' + u + alpha u^3 = 0
    exact = nv.duffing_free_frequency(a, alpha)
    osc = nv.measure_oscillation(system, [a, 0.0], 10.5 * 2 * np.pi / exact)
    assert osc.success and osc.t_max.size == 10
    assert abs(osc.frequency / exact - 1) < 1e-8
    assert osc.amplitude == pytest.approx(a, rel=1e-9)


def test_observe_any_state_of_any_system():
    # the angular velocity of the pendulum: a minimum T/4 after release, a maximum at 3T/4
    w0, theta0 = 1.5, 2.0
    T = nv.pendulum_period(theta0, w0)
    osc = nv.measure_oscillation(nv.Pendulum(g=w0**2, l=1.0, c=0.0), [theta0, 0.0], 6.2 * T,
                                 observe="omega")
    assert osc.success
    assert osc.period == pytest.approx(T, rel=1e-9)
    assert osc.t_min[0] == pytest.approx(0.25 * T, rel=1e-8)
    assert osc.t_max[0] == pytest.approx(0.75 * T, rel=1e-8)
    assert osc.observe == "omega"


def test_van_der_pol_limit_cycle_frequency():
    # omega = 1 - eps^2/16 + 17 eps^4/3072 + O(eps^6) on the limit cycle (omega0 = 1)
    eps = 0.1
    osc = nv.measure_oscillation(nv.VanDerPol(omega0=1.0, eps=eps), [2.0, 0.0], 300.0, t_transient=150.0)
    assert osc.success
    assert abs(osc.frequency - (1 - eps**2 / 16 + 17 * eps**4 / 3072)) < 1e-7
    assert osc.amplitude == pytest.approx(2.0, abs=2e-3)       # a = 2 + O(eps^2)
    assert np.all(osc.t_max > 150.0) and np.all(osc.t_min > 150.0)


def test_too_short_simulation_reports_failure():
    system = nv.LinearSDOF(m=1.0, c=0.0, k=1.0)
    osc = nv.measure_oscillation(system, [1.0, 0.0], 1.5 * 2 * np.pi)   # one maximum only
    assert not osc.success and osc.status == "too_few_maxima"
    assert osc.t_max.size == 1 and math.isnan(osc.period) and math.isnan(osc.frequency)
    assert "t_span" in osc.message
    # an overdamped system has no maxima at all
    osc = nv.measure_oscillation(nv.LinearSDOF(m=1.0, c=5.0, k=1.0), [1.0, 0.0], 20.0)
    assert not osc.success and osc.t_max.size == 0 and math.isnan(osc.amplitude)


def test_escaping_simulation_reports_its_status():
    inverted = nv.Duffing(delta=0.0, alpha=-1.0, beta=0.0)       # u'' - u = 0 runs away
    osc = nv.measure_oscillation(inverted, [1.0, 0.0], 50.0)
    assert not osc.success and osc.status == "escaped"


@pytest.mark.parametrize("kwargs, name", [
    ({"t_span": 0.0}, "t_span"),
    ({"t_span": -1.0}, "t_span"),
    ({"t_span": 10.0, "t_transient": 10.0}, "t_transient"),
    ({"t_span": 10.0, "t_transient": -1.0}, "t_transient"),
    ({"t_span": 10.0, "observe": 2}, "observe"),
    ({"t_span": 10.0, "observe": "w"}, "observe"),
    ({"t_span": 10.0, "rtol": 0.0}, "rtol"),
])
def test_measure_oscillation_rejects_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        nv.measure_oscillation(nv.LinearSDOF(m=1.0, c=0.0, k=1.0), [1.0, 0.0], **kwargs)


def test_result_is_frozen_and_plots():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    osc = nv.measure_oscillation(nv.LinearSDOF(m=1.0, c=0.0, k=1.0), [1.0, 0.0], 20.0, n_points=201)
    with pytest.raises(AttributeError):
        osc.period = 1.0
    assert "Oscillation('x'" in repr(osc)
    fig, ax = plt.subplots()
    artists = osc.plot(ax=ax)
    assert len(artists) == 3
    plt.close(fig)
