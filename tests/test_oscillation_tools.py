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


# --- turning points and stopping (lecture 17) --------------------------------------------

def _damped(zeta=0.05, wn=2.0):
    # x'' + 2 zeta wn x' + wn^2 x = 0 (m = 1)
    return nv.LinearSDOF(m=1.0, c=2 * zeta * wn, k=wn**2)


@pytest.mark.parametrize("dt, tol", [(None, 1e-9), (0.002, 1e-5)])
def test_viscous_turning_points_decay_exponentially(dt, tol):
    # from rest at a0, the turning points are at multiples of T_d / 2 and each half-cycle
    # multiplies the amplitude by exp(-zeta wn T_d / 2) (the log decrement over two)
    zeta, wn = 0.05, 2.0
    wd = wn * math.sqrt(1 - zeta**2)
    osc = nv.measure_oscillation(_damped(zeta, wn), [1.0, 0.0], 30.0, dt=dt)
    assert osc.status == "measured" and not osc.stopped
    n = np.arange(1, osc.t_turn.size + 1)
    np.testing.assert_allclose(osc.t_turn, n * math.pi / wd, rtol=tol, atol=tol)
    np.testing.assert_allclose(osc.a_turn, np.exp(-zeta * wn * n * math.pi / wd), rtol=tol)
    np.testing.assert_allclose(osc.x_max[1:] / osc.x_max[:-1], math.exp(-zeta * wn * 2 * math.pi / wd),
                               rtol=tol)
    assert np.all(np.sign(osc.x_turn) == (-1.0) ** n)       # minima and maxima alternate
    assert osc.period == pytest.approx(2 * math.pi / wd, rel=tol)


def test_viscous_stop_when_amplitude_falls_below_a_level():
    zeta, wn, level = 0.05, 2.0, 0.3
    wd = wn * math.sqrt(1 - zeta**2)
    step = zeta * wn * math.pi / wd                         # log decrement per half-cycle
    n_stop = math.ceil(math.log(1.0 / level) / step)
    osc = nv.measure_oscillation(_damped(zeta, wn), [1.0, 0.0], 60.0, stop_amplitude=level)
    assert osc.status == "stopped" and osc.success and osc.stopped
    assert osc.t_turn.size == n_stop
    assert osc.t_stop == pytest.approx(n_stop * math.pi / wd, rel=1e-9)
    assert abs(osc.x_stop[0]) == pytest.approx(math.exp(-n_stop * step), rel=1e-8)
    assert np.all(osc.a_turn[:-1] > level) and osc.a_turn[-1] <= level
    assert osc.trajectory.t[-1] == pytest.approx(osc.t_stop)          # integration ends there
    assert "stopped" in repr(osc)


@pytest.mark.parametrize("dt, tol", [(None, 1e-8), (0.005, 2e-3)])   # RK4: O(dt) at a switch
def test_coulomb_friction_drops_4F_over_k_per_cycle_and_sticks(dt, tol):
    # u'' + u = -eps sign(u'): F/k = eps; each half-cycle lasts pi and lowers the amplitude
    # by 2 F/k; the mass sticks at the first turning point with abs(u) <= F/k
    eps, a0 = 0.1, 1.05
    coulomb = nv.DecayLawOscillator(eps=eps, kv=0.0, kc=1.0)
    osc = nv.measure_oscillation(coulomb, [a0, 0.0], 40.0, stop_amplitude=eps, dt=dt)
    n = np.arange(1, 6)                                    # 0.85, 0.65, 0.45, 0.25, 0.05
    assert osc.status == "stopped"
    np.testing.assert_allclose(osc.a_turn, a0 - 2 * eps * n, atol=tol)
    np.testing.assert_allclose(osc.t_turn, n * math.pi, atol=tol)
    np.testing.assert_allclose(osc.x_max[:-1] - osc.x_max[1:], 4 * eps, atol=tol)   # per cycle
    assert osc.t_stop == pytest.approx(5 * math.pi, abs=tol)
    assert abs(osc.x_stop[0]) <= eps and abs(osc.x_stop[1]) < 1e-6
    assert osc.period == pytest.approx(2 * math.pi, abs=tol)


def test_coulomb_friction_never_moves_inside_the_band():
    coulomb = nv.DecayLawOscillator(eps=0.1, kv=0.0, kc=1.0)
    osc = nv.measure_oscillation(coulomb, [0.3, 0.0], 20.0, stop_amplitude=0.1)
    assert osc.status == "stopped" and osc.a_turn == pytest.approx([0.1])   # 0.3 - 0.2


def test_sampled_maxima_refines_a_cosine():
    t = np.linspace(0.0, 20.0, 401)                         # h = 0.05
    tp, xp = nv.sampled_maxima(t, 2.0 * np.cos(t - 0.3))
    np.testing.assert_allclose(tp, 0.3 + 2 * math.pi * np.arange(tp.size), atol=1e-4)
    np.testing.assert_allclose(xp, 2.0, atol=1e-5)
    assert nv.sampled_maxima(t, t)[0].size == 0
    with pytest.raises(ValueError, match="same shape"):
        nv.sampled_maxima(t, t[:-1])


@pytest.mark.parametrize("kwargs, name", [({"stop_amplitude": -0.1}, "stop_amplitude"),
                                          ({"dt": 0.0}, "dt"), ({"dt": 5.0}, "dt")])
def test_stop_and_step_arguments_are_validated(kwargs, name):
    with pytest.raises(ValueError, match=name):
        nv.measure_oscillation(_damped(), [1.0, 0.0], 10.0, **kwargs)
