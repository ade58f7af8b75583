"""Bad input across the public API, grouped by kind (issue 14).

Each case asserts a ``ValueError`` whose message names the argument at fault; divergent or
runaway computations must end with a status and a reason, never hang. Every test has a
timeout (pytest-timeout), so a regression to a hang fails fast instead of stalling CI.
"""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv

pytestmark = pytest.mark.timeout(120)

SDOF = nv.LinearSDOF(m=1.0, c=0.1, k=1.0)
DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=1.0, gamma=0.3, omega=1.2)


def _case(name, call, needle):
    return pytest.param(call, needle, id=name)


NON_FINITE = [
    _case("model-param-nan", lambda: nv.LinearSDOF(m=math.nan), "`m`"),
    _case("model-param-inf", lambda: nv.Duffing(delta=math.inf), "`delta`"),
    _case("simulate-x0-nan", lambda: nv.simulate(SDOF, [math.nan, 0.0], 1.0), "`x0`"),
    _case("simulate-t_span-nan", lambda: nv.simulate(SDOF, [1.0, 0.0], math.nan), "`t_span`"),
    _case("ensemble-dt-inf", lambda: nv.integrate_ensemble(SDOF, [1, 0], (0, 1), math.inf), "`dt`"),
    _case("ensemble-param-nan", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 2)), (0, 1), 0.1, params={"k": [1.0, math.nan]}), "params['k']"),
    _case("rule-nan-at-x0", lambda: nv.simulate(
        nv.System(lambda t, x, p: (x[1], math.nan), ("x", "v")), [1.0, 0.0], 1.0), "`x0`"),
    _case("spectrum-nan", lambda: nv.amplitude_spectrum(0.1 * np.arange(4), [0.0, 1.0, math.nan, 2.0]),
          "`x`"),
]

OUT_OF_RANGE = [
    _case("negative-mass", lambda: nv.LinearSDOF(m=-1.0), "`m`"),
    _case("zero-stiffness", lambda: nv.LinearSDOF(k=0.0), "`k`"),
    _case("negative-damping", lambda: nv.Duffing(delta=-0.1), "`delta`"),
    _case("forced-vdp-zero-frequency", lambda: nv.ForcedVanDerPol(Omega=0.0), "`Omega`"),
    _case("ensemble-negative-member-mass", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 3)), (0, 1), 0.1, params={"m": [1.0, -2.0, 1.0]}), "params['m'][1]"),
    _case("simulate-rtol", lambda: nv.simulate(SDOF, [1, 0], 1.0, rtol=0.0), "`rtol`"),
    _case("simulate-n_points", lambda: nv.simulate(SDOF, [1, 0], 1.0, n_points=1), "`n_points`"),
    _case("ensemble-negative-duration", lambda: nv.integrate_ensemble(SDOF, [1, 0], -1.0, 0.1),
          "`t_span`"),
    _case("ensemble-empty-span", lambda: nv.integrate_ensemble(SDOF, [1, 0], (0.0, 0.0), 0.1),
          "`t_span`"),
    _case("steps_per_period", lambda: nv.StroboscopicMap(DUFF, steps_per_period=3),
          "`steps_per_period`"),
    _case("beam-modes", lambda: nv.beam_roots("cantilever", 0), "`n_modes`"),
]

WRONG_SHAPE = [
    _case("x0-too-short", lambda: nv.simulate(SDOF, [1.0], 1.0), "`x0`"),
    _case("x0-matrix", lambda: nv.simulate(SDOF, [[1.0, 0.0]], 1.0), "`x0`"),
    _case("t_span-three", lambda: nv.simulate(SDOF, [1, 0], (0, 1, 2)), "`t_span`"),
    _case("ensemble-rows", lambda: nv.integrate_ensemble(SDOF, np.zeros((3, 4)), (0, 1), 0.1),
          "`x0`"),
    _case("ensemble-param-length", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 4)), (0, 1), 0.1, params={"k": [1.0, 2.0]}), "params['k']"),
    _case("rule-too-few-derivatives", lambda: nv.simulate(
        nv.System(lambda t, x, p: (x[1],), ("x", "v")), [1.0, 0.0], 1.0), "2 derivatives"),
    _case("ensemble-rule-too-few", lambda: nv.integrate_ensemble(
        nv.System(lambda t, x, p: (x[1],), ("x", "v")), [1.0, 0.0], (0, 1), 0.1,
        backend="numpy"), "2 derivatives"),
]

WRONG_TYPE = [
    _case("param-string", lambda: nv.LinearSDOF(m="2"), "`m`"),
    _case("param-bool", lambda: nv.LinearSDOF(k=True), "`k`"),
    _case("param-list", lambda: nv.LinearSDOF(c=[0.1]), "`c`"),
    _case("param-complex", lambda: nv.Duffing(beta=1j), "`beta`"),
    _case("with_params-string", lambda: SDOF.with_params(k="1"), "`k`"),
    _case("count-fraction", lambda: nv.simulate(SDOF, [1, 0], 1.0, n_points=100.5), "`n_points`"),
    _case("count-bool", lambda: nv.simulate(SDOF, [1, 0], 1.0, n_points=True), "`n_points`"),
    _case("sample_every-fraction", lambda: nv.integrate_ensemble(
        SDOF, [1, 0], (0, 1), 0.1, sample_every=2.5), "`sample_every`"),
    _case("steps_per_period-fraction", lambda: nv.StroboscopicMap(DUFF, steps_per_period=50.5),
          "`steps_per_period`"),
    _case("ensemble-param-strings", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 2)), (0, 1), 0.1, params={"k": ["1", "2"]}), "params['k']"),
    _case("unknown-param", lambda: nv.LinearSDOF(mass=1.0), "mass"),
]

TOO_LARGE = [
    _case("ensemble-steps", lambda: nv.integrate_ensemble(SDOF, [1, 0], (0, 1e12), 0.01),
          "`max_work`"),
    _case("ensemble-members-x-steps", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 1000)), (0, 1e5), 0.01), "`max_work`"),
    _case("ensemble-sample-memory", lambda: nv.integrate_ensemble(
        SDOF, np.zeros((2, 20000)), (0, 1e3), 0.01, sample_every=1), "`sample_every`"),
]


@pytest.mark.parametrize("call, needle", NON_FINITE + OUT_OF_RANGE + WRONG_SHAPE + WRONG_TYPE
                         + TOO_LARGE)
def test_bad_input_names_the_argument(call, needle):
    with pytest.raises(ValueError) as err:
        call()
    assert needle in str(err.value), str(err.value)


# -- divergent or runaway computations: a status and a reason, no hang ---------------------

def test_rule_nan_midway_stops_with_reason_and_keeps_samples():
    sys_ = nv.System(lambda t, x, p: (x[1], -x[0] if t < 0.5 else math.nan), ("x", "v"))
    tr = nv.simulate(sys_, [1.0, 0.0], 1.0)
    assert tr.status == "non_finite" and not tr.success
    assert "non-finite" in tr.message
    assert 0.3 < tr.t[-1] <= 0.5 + 1e-9 and np.all(np.isfinite(tr.x))
    assert np.allclose(tr.x[0], np.cos(tr.t), atol=1e-8)       # the part kept is right
    repr(tr)


def test_unbounded_simulation_hits_the_work_limit():
    tr = nv.simulate(DUFF, [1.0, 0.0], 1e9, max_nfev=20_000)
    assert tr.status == "work_limit" and not tr.success
    assert "max_nfev" in tr.message and tr.nfev <= 20_001
    repr(tr)


def test_escape_is_reported_not_overflowed():
    runaway = nv.Duffing(alpha=1.0, beta=-1.0)           # softening: escapes past x = 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")                    # no overflow warning escapes
        tr = nv.simulate(runaway, [2.0, 0.0], 50.0)
    assert tr.status == "escaped" and "escaped" in tr.message


def test_measure_oscillation_at_rest_reports_no_frequency():
    osc = nv.measure_oscillation(SDOF, [0.0, 0.0], 50.0)
    assert osc.status == "at_rest" and not osc.success
    assert math.isnan(osc.frequency) and math.isnan(osc.amplitude)
    two_well = nv.Duffing(alpha=-1.0, beta=1.0)          # released at rest in a well bottom
    assert nv.measure_oscillation(two_well, [1.0, 0.0], 30.0).status == "at_rest"
    small = nv.measure_oscillation(nv.Duffing(), [1e-6, 0.0], 50.0)   # tiny but real motion
    assert small.status == "measured" and abs(small.frequency - 1.0) < 1e-6


def test_ensemble_escape_is_flagged_per_member():
    runaway = nv.Duffing(alpha=1.0, beta=-1.0)
    run = nv.integrate_ensemble(runaway, np.array([[0.1, 3.0], [0.0, 0.0]]), (0, 20), 0.01,
                                max_amplitude=1e3)
    assert run.escaped.tolist() == [False, True]
    assert np.isfinite(run.final_state[:, 0]).all() and np.isnan(run.final_state[:, 1]).all()


def test_frequency_sweep_far_below_resonance_stops_at_the_work_limit():
    sw = nv.frequency_sweep(DUFF, [1e-6, 2e-6], max_nfev=20_000)
    assert sw.status == "work_limit" and not sw.success and sw.values.size == 0
    assert "max_nfev" in sw.message
    with pytest.raises(ValueError, match="`values`"):
        nv.frequency_sweep(DUFF, [0.0, 1.0])                 # omega = 0: no forcing period


def test_stretched_beam_beyond_buckling_is_refused_not_nan():
    below = nv.reduce_stretched_beam("simply-supported", 2, axial_load=-0.9 * np.pi**2)
    # one simply supported mode: omega^2 = pi^4 + P pi^2 (Galerkin is exact for it)
    assert np.isclose(below.frequencies[0], np.sqrt(np.pi**4 - 0.9 * np.pi**4), rtol=1e-9)
    with pytest.raises(ValueError, match="`axial_load`.*buckling load P_cr = 9.8696"):
        nv.reduce_stretched_beam("simply-supported", 2, axial_load=-1.01 * np.pi**2)


def test_to_system_respects_symbol_assumptions():
    sp = pytest.importorskip("sympy")
    t = sp.Symbol("t")
    m, k = sp.symbols("m k", positive=True)
    x = sp.Function("x")(t)
    eom = nv.mechanics.lagrange_equations(m * x.diff(t) ** 2 / 2, k * x**2 / 2, [x], time=t)
    assert eom.to_system({"m": 1.0, "k": 4.0}).params == {"k": 4.0, "m": 1.0}
    with pytest.raises(ValueError, match=r"params\['m'\].*\(0, inf\)"):
        eom.to_system({"m": 0.0, "k": 4.0})


@pytest.mark.parametrize("call, needle", [
    pytest.param(lambda: nv.basin_of_attraction(nv.Duffing(delta=0.2, alpha=-1.0),
                                                (-2, 2), (-2, 2), [[1, 0], [-1, 0]], n=10**5),
                 "`n`", id="basin-grid"),
    pytest.param(lambda: nv.basin_of_forced(DUFF, (-2, 2), (-2, 2), n=(10**4, 10**4)), "`n`",
                 id="forced-basin-grid"),
    pytest.param(lambda: nv.simulate(SDOF, [1, 0], 1.0, n_points=10**9), "`n_points`",
                 id="simulate-samples"),
])
def test_huge_sizes_are_refused_before_allocating(call, needle):
    with pytest.raises(ValueError) as err:
        call()
    assert needle in str(err.value) and "MemoryError" not in str(err.value)


def test_lyapunov_of_a_constant_series_is_flagged_not_nan():
    res = nv.largest_lyapunov_exponent(np.ones(2000), dt=0.01)
    assert not res.success and res.status == "constant signal" and math.isnan(res.exponent)
    assert "constant" in repr(res)
    with pytest.raises(ValueError, match="`lag`"):
        nv.largest_lyapunov_exponent(np.random.default_rng(0).normal(size=500), lag=1.5)


def test_monodromy_off_an_orbit_is_flagged_but_linear_systems_are_not():
    forced = nv.Duffing(delta=0.1, gamma=0.3, omega=1.2)
    off = nv.monodromy(forced, [5.0, 3.0])
    assert off.status == "not_closed" and not off.success and "not on a" in off.message
    settled = nv.simulate(forced, [0.0, 0.0], 300 * forced.period, n_points=2).final_state
    orbit = nv.shoot(forced, settled)
    assert orbit.status == "converged"
    on = nv.monodromy(forced, orbit.x0)
    assert on.success and on.status == "completed"
    # Mathieu (linear): the monodromy of x = 0 comes out from any start, no flag
    mathieu = nv.Hill(delta=1.0, eps1=-2.0, eps2=0.0, Omega=2.0)
    assert nv.monodromy(mathieu, [1.0, 0.0]).success


def test_classify_multipliers_of_nan_is_undefined_not_unstable():
    assert nv.classify_multipliers([np.nan]) == "undefined"
    assert nv.classify_multipliers([0.5, np.inf]) == "undefined"


def test_shoot_refuses_a_period_that_is_not_a_forcing_multiple():
    forced = nv.Duffing(delta=0.1, gamma=0.3, omega=1.2)
    with pytest.raises(ValueError, match="`period`.*multiple of the forcing period"):
        nv.shoot(forced, [0.3, 0.0], period=2.0)
    settled = nv.simulate(forced, [0.0, 0.0], 300 * forced.period, n_points=2).final_state
    assert nv.shoot(forced, settled, period=2 * forced.period).status == "converged"


def test_shoot_reports_collapse_and_runaway_quickly():
    vdp = nv.VanDerPol(eps=10.0)
    guess = (3 - 2 * math.log(2)) * 10.0
    orbit = nv.shoot(vdp, [2.0, 0.0], period_guess=guess)       # used to run for > 10 min
    assert orbit.status in ("converged", "period_collapsed", "runaway", "stagnated",
                            "diverged", "max_iter", "singular")
    if orbit.status == "converged":                          # then it must be the real cycle
        assert 18.5 < orbit.period < 19.5 and orbit.amplitude() > 1.9
    else:
        assert not orbit.success and orbit.message


def test_algebraic_continuation_reports_only_folds_and_branch_points():
    # x^2 + y^2 = lam, y = x (lam - 1): a plain equation, no dynamics behind it
    def F(u, lam):
        return np.array([u[0] ** 2 + u[1] ** 2 - lam, u[1] - u[0] * (lam - 1.0)])
    br = nv.continuation(F, [0.7, 0.0], 0.49, lam_range=(0.05, 4.0), kind="algebraic")
    assert br.success and br.stable.all()
    assert {sp.kind for sp in br.special_points} <= {"fold", "branch point"}
    # on x = y / (lam - 1): lam = x^2 (1 + (lam - 1)^2); along the branch F stays 0
    assert np.allclose([np.abs(F(br.u[:, i], br.lam[i])).max() for i in range(br.n_points)], 0,
                       atol=1e-8)
    with pytest.raises(ValueError, match="`kind`"):
        nv.continuation(F, [0.7, 0.0], 0.49, kind="static")


def test_poincare_section_names_its_arguments_and_reports_a_missing_return():
    lorenz = nv.Lorenz()
    with pytest.raises(ValueError, match="`n_transient`"):
        nv.poincare_section(lorenz, [1, 1, 1], 5, normal=[0, 0, 1], n_transient=-1)
    with pytest.raises(ValueError, match="`n_points`"):
        nv.poincare_section(lorenz, [1, 1, 1], 0, normal=[0, 0, 1])
    with pytest.raises(ValueError, match="`normal`"):
        nv.poincare_section(lorenz, [1, 1, 1], 5, normal=[0, 0])
    # the plane z = 1e6 is never reached from a finite start: reported, not raised about x0
    orbit = nv.poincare_section(lorenz, [1, 1, 1], 3, normal=[0, 0, 1], offset=1e6,
                                n_transient=1)
    assert orbit.status == "escaped" and "no crossing of the section" in orbit.message
    assert np.isnan(orbit.x[:, -1]).all()
