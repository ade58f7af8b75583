"""The numerical engine: compiled ensembles, maps, Poincare sections, Lyapunov exponents,
orbit diagrams -- against solve_ivp, exact results and published values."""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv
from nvlib import _fast
from nvlib.chaos import largest_lyapunov_exponent, lyapunov_spectrum, orbit_diagram
from nvlib.maps import (DiscreteMap, HenonMap, HyperplaneMap, LogisticMap, StroboscopicMap,
                        poincare_section)

needs_numba = pytest.mark.skipif(not _fast.numba_available(), reason="numba not installed")


@needs_numba
@pytest.mark.parametrize("cls", [nv.LinearSDOF, nv.TunedAbsorber, nv.Pendulum, nv.DoublePendulum,
                                 nv.Duffing, nv.QuadraticCubicOscillator, nv.WeaklyForcedDuffing,
                                 nv.StronglyForcedDuffing, nv.MultiFrequencyDuffing, nv.Rayleigh,
                                 nv.VanDerPol, nv.Hill, nv.Mathieu, nv.DuffingMathieu, nv.Lorenz,
                                 nv.SpringPendulum])
def test_every_model_compiles_and_matches_numpy(cls):
    model = cls()
    rng = np.random.default_rng(3)
    X = rng.normal(size=(model.n_states, 5)) * 0.3
    assert _fast.ensemble_kernel(model) is not None
    a = nv.integrate_ensemble(model, X, (0.0, 2.0), 0.01, backend="numba")
    b = nv.integrate_ensemble(model, X, (0.0, 2.0), 0.01, backend="numpy")
    np.testing.assert_allclose(a.final_state, b.final_state, rtol=1e-12, atol=1e-12)


def test_user_rule_that_numba_cannot_compile_falls_back():
    def rule(t, x, p):                     # builds a Python list: fine for numpy only
        return np.array([x[1], -p.k * x[0]] + [])
    sys = nv.System(rule, ("x", "v"), {"k": 4.0})
    res = nv.integrate_ensemble(sys, [[1.0], [0.0]], (0.0, 1.0), 1e-3)
    assert res.final_state[0, 0] == pytest.approx(math.cos(2.0), abs=1e-10)
    if _fast.numba_available():
        with pytest.raises(ValueError, match="cannot be compiled"):
            nv.integrate_ensemble(sys, [[1.0], [0.0]], (0.0, 1.0), 1e-3, backend="numba")


def test_user_tuple_rule_is_compiled():
    def rule(t, x, p):
        q, v = x
        return v, -p.k * q
    sys = nv.System(rule, ("q", "v"), {"k": 9.0})
    res = nv.integrate_ensemble(sys, [[1.0], [0.0]], (0.0, 1.0), 1e-3)
    assert res.final_state[0, 0] == pytest.approx(math.cos(3.0), abs=1e-10)


def test_compiled_ensemble_matches_solve_ivp_with_swept_parameter():
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2)
    gammas = np.array([0.2, 0.3, 0.4])
    T = duff.period
    res = nv.integrate_ensemble(duff, np.zeros((2, 3)), (0.0, 5 * T), T / 400, params={"gamma": gammas})
    for j, g in enumerate(gammas):
        ref = nv.simulate(duff.with_params(gamma=g), [0.0, 0.0], 5 * T, rtol=1e-12, atol=1e-13)
        np.testing.assert_allclose(res.final_state[:, j], ref.final_state, atol=1e-8)


def test_compiled_escape_is_flagged_without_warnings():
    blow = nv.System(lambda t, x, p: (x[1], x[0] * x[0] * x[0]), ("x", "v"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = nv.integrate_ensemble(blow, [[0.0, 2.0], [0.0, 2.0]], (0.0, 5.0), 0.01)
    assert list(res.escaped) == [False, True]
    assert np.isnan(res.final_state[:, 1]).all()


# -- maps -----------------------------------------------------------------------------------
def test_logistic_map_fixed_points_and_period_two():
    r = 3.2
    orbit = LogisticMap(r=r).iterate([0.3], 4, n_transient=2000)
    pair = np.sort(orbit.x[0, -2:, 0])
    # the 2-cycle of the logistic map: roots of r^2 x^2 - r(r+1) x + (r+1) = 0
    exact = np.sort(np.roots([r * r, -r * (r + 1), r + 1]).real)
    np.testing.assert_allclose(pair, exact, atol=1e-10)
    fixed = LogisticMap(r=2.5).iterate([0.3], 1, n_transient=500).x[0, -1, 0]
    assert fixed == pytest.approx(1 - 1 / 2.5, abs=1e-12)


def test_map_backends_agree_and_params_sweep():
    r = np.linspace(2.5, 3.9, 8)
    a = LogisticMap().iterate(np.full((1, 8), 0.2), 50, params={"r": r})
    b = LogisticMap().iterate(np.full((1, 8), 0.2), 50, params={"r": r}, backend="numpy")
    np.testing.assert_allclose(a.x, b.x, rtol=1e-12)


def test_user_map_and_bad_input():
    sq = DiscreteMap(lambda k, x, p: (p.c * x[0] * (1 - x[0]),), ("x",), {"c": 2.0})
    assert sq.iterate([0.3], 60).x[0, -1, 0] == pytest.approx(0.5)
    with pytest.raises(ValueError, match="x0"):
        HenonMap().iterate([0.1], 10)
    with pytest.raises(ValueError, match="n_iter"):
        HenonMap().iterate([0.1, 0.1], 0)
    with pytest.raises(ValueError, match="`r`"):
        LogisticMap(r=5.0)


def test_stroboscopic_map_of_a_linear_oscillator_is_exact():
    sdof = nv.LinearSDOF(m=1.0, c=0.4, k=4.0, F=1.0, omega=1.5)
    smap = StroboscopicMap(sdof, steps_per_period=400)
    orbit = smap.iterate([0.0, 0.0], 3, n_transient=150)
    ss = nv.steady_state(1.0, 0.4, 4.0, 1.0, 1.5)
    x_exact = -float(ss.amplitude) * math.sin(float(ss.phase))          # x at t = kT
    np.testing.assert_allclose(orbit.x[0, :, 0], x_exact, atol=1e-9)
    one = smap.image([0.1, 0.2])
    ref = nv.simulate(sdof, [0.1, 0.2], sdof.period, rtol=1e-12, atol=1e-13).final_state
    np.testing.assert_allclose(one, ref, atol=1e-9)
    with pytest.raises(ValueError, match="periodically forced"):
        StroboscopicMap(nv.VanDerPol())


def test_hyperplane_map_van_der_pol():
    vdp = nv.VanDerPol(eps=1.0)
    pmap = HyperplaneMap(vdp, [0.0, 1.0], 0.0, direction=-1)
    x = np.array([1.0, 0.0])
    for _ in range(8):
        x = pmap.image(x)
    assert x[0] == pytest.approx(2.00862, abs=2e-5)        # limit-cycle amplitude at eps = 1
    sec = poincare_section(vdp, [1.0, 0.0], 3, n_transient=5, normal=[0, 1], direction=-1)
    np.testing.assert_allclose(sec.x[0, :, 0], 2.008620, atol=2e-5)
    with pytest.raises(ValueError, match="normal"):
        HyperplaneMap(vdp, [0.0, 0.0])


# -- Lyapunov exponents ---------------------------------------------------------------------
def test_lorenz_spectrum_published_values_and_sum_rule():
    spec = lyapunov_spectrum(nv.Lorenz(), [1.0, 1.0, 1.0], 1000.0, dt=0.01, t_transient=10.0)
    np.testing.assert_allclose(spec.exponents, [0.9056, 0.0, -14.5723], atol=0.02)
    assert spec.sum == pytest.approx(-(10 + 1 + 8 / 3), abs=2e-4)
    assert 2.0 < spec.kaplan_yorke_dimension < 2.1          # ~2.06 for Lorenz


def test_lorenz_spectrum_without_analytic_jacobian():
    lor = nv.Lorenz()
    plain = nv.System(nv.Lorenz.rule, lor.states, lor.params)
    spec = lyapunov_spectrum(plain, [1.0, 1.0, 1.0], 300.0, dt=0.01, t_transient=10.0)
    ref = lyapunov_spectrum(lor, [1.0, 1.0, 1.0], 300.0, dt=0.01, t_transient=10.0)
    np.testing.assert_allclose(spec.exponents, ref.exponents, atol=1e-6)


def test_damped_linear_oscillator_exponents_are_exact():
    # x'' + 2 zeta wn x' + wn^2 x = 0, underdamped: both exponents -zeta wn
    sdof = nv.LinearSDOF(m=1.0, c=0.4, k=4.0)
    spec = lyapunov_spectrum(sdof, [1.0, 0.0], 200.0, dt=0.01)
    np.testing.assert_allclose(spec.exponents, [-0.2, -0.2], atol=5e-3)
    assert spec.sum == pytest.approx(-0.4, abs=1e-8)      # RK4 with dt = 0.01: det error O(h^4)


def test_henon_and_logistic_maps():
    spec = lyapunov_spectrum(HenonMap(), [0.1, 0.1], 1_000_000, t_transient=1000)
    np.testing.assert_allclose(spec.exponents, [0.4192, -1.6232], atol=2e-3)
    assert spec.sum == pytest.approx(math.log(0.3), abs=1e-9)       # ln |det J| = ln b
    log = lyapunov_spectrum(LogisticMap(r=4.0), [0.3], 1_000_000, t_transient=1000)
    assert log.exponents[0] == pytest.approx(math.log(2.0), abs=2e-3)


def test_lyapunov_reports_escape():
    blow = nv.System(lambda t, x, p: (x[1], x[0] * x[0] * x[0]), ("x", "v"))
    spec = lyapunov_spectrum(blow, [1.0, 1.0], 10.0)
    assert not spec.success and np.isnan(spec.exponents).all() and "escaped" in spec.message


def test_rosenstein_on_logistic_and_lorenz_series():
    series = LogisticMap(r=4.0).iterate([0.3], 5000, n_transient=100).x[0, :, 0]
    res = largest_lyapunov_exponent(series, 1.0, embedding_dimension=1, min_separation=0,
                                    horizon=10, fit_range=(0, 4))
    assert res.exponent == pytest.approx(math.log(2.0), rel=0.05)
    traj = nv.simulate(nv.Lorenz(), [1.0, 1.0, 1.0], (0.0, 300.0), n_points=30001)
    res = largest_lyapunov_exponent(traj["x"][2000:], 0.01, embedding_dimension=5, lag=10,
                                    horizon=300)
    assert res.exponent == pytest.approx(0.9056, rel=0.15)
    with pytest.raises(ValueError, match="too short"):
        largest_lyapunov_exponent(np.arange(20.0), embedding_dimension=5, lag=5)


# -- orbit diagrams -----------------------------------------------------------------------
def test_logistic_orbit_diagram_periods():
    od = orbit_diagram(LogisticMap(), "r", [2.8, 3.2, 3.5, 3.55], n_transient=5000, n_record=64)
    assert list(od.n_distinct(tol=1e-6)) == [1, 2, 4, 8]


def test_forced_duffing_orbit_diagram_matches_single_runs():
    f = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2)
    gammas = np.array([0.20, 0.28, 0.37])
    od = orbit_diagram(f, "gamma", gammas, x0=[1.0, 0.0], n_transient=100, n_record=8)
    for i, g in enumerate(gammas):
        single = StroboscopicMap(f.with_params(gamma=g)).iterate([1.0, 0.0], 7, n_transient=100)
        np.testing.assert_allclose(od.points[i], single.x[:, :, 0].T, atol=1e-12)
    assert od.n_distinct()[0] == 1                  # gamma = 0.2: period-1 in one well


def test_orbit_diagram_over_the_forcing_frequency_runs_each_value():
    f = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    od = orbit_diagram(f, "omega", [1.0, 1.4], x0=[1.0, 0.0], n_transient=50, n_record=4)
    assert od.points.shape == (2, 4, 2)
    with pytest.raises(ValueError, match="values"):
        orbit_diagram(f, "gamma", [])
    with pytest.raises(ValueError, match="autonomous"):
        orbit_diagram(nv.VanDerPol(), "eps", [0.1, 0.2])


def test_fixed_point_finder_accepts_maps():
    # Henon fixed point: x = (-(1 - b) + sqrt((1 - b)^2 + 4a)) / (2a), y = b x
    a, b = 1.4, 0.3
    fp = nv.find_fixed_point(HenonMap(a=a, b=b), [0.6, 0.2])
    x = (-(1 - b) + math.sqrt((1 - b) ** 2 + 4 * a)) / (2 * a)
    np.testing.assert_allclose(fp.x, [x, b * x], atol=1e-12)
    assert fp.kind == "saddle" and not fp.stable
    # logistic map: x* = 1 - 1/r, multiplier 2 - r
    fp = nv.find_fixed_point(LogisticMap(r=2.5), [0.5])
    assert fp.x[0] == pytest.approx(0.6) and fp.eigenvalues[0].real == pytest.approx(-0.5)
    assert fp.kind == "stable node" and fp.stable
    # a periodic orbit of a forced oscillator is a fixed point of its stroboscopic map
    sdof = nv.LinearSDOF(m=1.0, c=0.4, k=4.0, F=1.0, omega=1.5)
    fp = nv.find_fixed_point(StroboscopicMap(sdof, steps_per_period=400), [0.0, 0.0])
    ss = nv.steady_state(1.0, 0.4, 4.0, 1.0, 1.5)
    X, phi = float(ss.amplitude), float(ss.phase)
    np.testing.assert_allclose(fp.x, [-X * math.sin(phi), X * 1.5 * math.cos(phi)], atol=1e-9)
    assert fp.stable
    np.testing.assert_allclose(np.abs(fp.eigenvalues), math.exp(-0.2 * sdof.period), rtol=1e-6)


@needs_numba
def test_division_by_zero_in_a_compiled_rule_is_an_escape_not_an_exception():
    sing = nv.System(lambda t, x, p: (x[1], -1.0 / x[0]), ("x", "v"))
    res = nv.integrate_ensemble(sing, [[0.0, 1.0], [0.0, 0.0]], (0.0, 0.5), 0.01, backend="numba")
    assert res.escaped[0] and not res.escaped[1]
