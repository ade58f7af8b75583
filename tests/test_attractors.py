"""Attractor classification of maps and basins of forced oscillators, checked independently."""
import doctest
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib import attractors as attr_mod
from nvlib.attractors import (APERIODIC, ESCAPED, Attractor, basin_of_forced,
                              classify_attractors)
from nvlib.basins import Basin
from nvlib.maps import StroboscopicMap

TWO_WELL = dict(alpha=-1.0, beta=1.0)


def _orbit(system, duration, x0, n_points=2001):
    return nv.simulate(system, x0, duration, n_points=n_points, rtol=1e-11, atol=1e-12)


# -- the unforced two-well oscillator: the answer is known ------------------------------
def test_unforced_two_well_time_2pi_map():
    duff = nv.Duffing(delta=0.25, **TWO_WELL)
    # even grid: the saddle (0, 0) is not a grid point
    b = basin_of_forced(duff, (-2, 2), (-2, 2), n=40, period=2 * math.pi, n_transient=60,
                        n_record=16)
    assert isinstance(b, Basin) and b.success and b.unresolved_fraction == 0.0
    assert b.periods.tolist() == [1, 1]
    # the wells sqrt(-alpha/beta) = +/-1: sorted by first point, -1 first
    np.testing.assert_allclose(b.attractors, [[-1.0, 0.0], [1.0, 0.0]], atol=1e-6)
    assert b.fractions.tolist() == [0.5, 0.5]
    # (x, v) -> (-x, -v) maps the grid, the flow and RK4 onto themselves and swaps the wells
    np.testing.assert_array_equal(b.labels, 1 - b.labels[::-1, ::-1])
    # the existing point-to-point basin (attractors given) agrees on the same grid
    ref = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1, 0], [1, 0]], n=40,
                                 t_span=76 * 2 * math.pi, dt=2 * math.pi / 100)
    mismatch = int((ref.labels != b.labels).sum())
    assert mismatch <= 8            # 0.5 % of the grid: boundary points at most (found: 0)
    # the generic map interface gives the same labels as the ensemble shortcut
    X, Y = np.meshgrid(b.x, b.y)
    step = StroboscopicMap(duff, period=2 * math.pi)
    cls = classify_attractors(step, np.array([X.ravel(), Y.ravel()]), n_transient=60,
                              n_record=16)
    np.testing.assert_array_equal(cls.labels.reshape(40, 40), b.labels)
    assert cls.success and cls.status == "classified"


def test_known_attractors_keep_their_labels_and_order():
    duff = nv.Duffing(delta=0.25, **TWO_WELL)
    step = StroboscopicMap(duff, 60, period=2 * math.pi)
    X0 = np.array([[-1.5, 1.5, 0.3, -0.3], [0.0, 0.0, 0.1, -0.1]])
    res = classify_attractors(step, X0, n_transient=40, n_record=10, max_period=3,
                              attractors=[[1.0, 0.0], Attractor(1, np.array([[-1.0, 0.0]]))])
    assert res.n_known == 2 and len(res.attractors) == 2
    ends = np.sign(res.final_state[0])
    np.testing.assert_array_equal(res.labels, np.where(ends > 0, 0, 1))
    again = classify_attractors(step, X0[:, ::-1], n_transient=40, n_record=10, max_period=3,
                                attractors=res)
    np.testing.assert_array_equal(again.labels, res.labels[::-1])


# -- forced hardening Duffing: two stable harmonic-balance solutions -------------------
def test_hardening_duffing_two_period_one_attractors_match_harmonic_balance():
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    fr = nv.duffing_frequency_response(duff)
    amps = fr.amplitudes_at(1.2)
    assert amps.size == 3                                 # three HB solutions at Omega = 1.2
    stable = [bool(fr.stable[np.argmin(np.abs(fr.amplitude - a) + 10 * np.abs(fr.Omega - 1.2))])
              for a in amps]
    assert stable == [True, False, True]                  # the middle one is a saddle
    b = basin_of_forced(duff, (-3, 3), (-3, 3), n=30)
    assert b.periods.tolist() == [1, 1] and b.unresolved_fraction == 0.0
    assert min(b.fractions) > 0.2                         # both basins are large
    T = 2 * math.pi / 1.2
    measured = []
    for p in b.attractors:
        orbit = _orbit(duff, T, p)
        measured.append(0.5 * (orbit["x"].max() - orbit["x"].min()))
        # a fixed point of the time-T map (to RK4's accuracy at dt = T/100)
        assert np.abs(orbit.final_state - p).max() < 1e-4
        # the orbit of the symmetric oscillator is symmetric: x(t + T/2) = -x(t)
        half = _orbit(duff, T / 2, p).final_state
        assert np.abs(half + p).max() < 1e-4
    np.testing.assert_allclose(sorted(measured), [amps[0], amps[2]], rtol=0.03)


def test_hardening_duffing_period_three_subharmonic():
    # x'' + 0.2 x' + x + x^3 = 8 cos 4t: a 1/3 sub-harmonic coexists with period-1 motions
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=8.0, omega=4.0)
    b = basin_of_forced(duff, (-3, 3), (-3, 3), n=24, n_transient=300, n_record=16,
                        max_period=6, steps_per_period=64)
    assert 3 in b.periods.tolist() and 1 in b.periods.tolist()
    k = b.periods.tolist().index(3)
    assert b.fractions[k] > 0.1
    T = 2 * math.pi / 4.0
    pts = b.attractor_points[k]
    assert pts.shape == (3, 2)
    x = pts[0]
    for i in (1, 2):                                      # visits the three points in order
        x = _orbit(duff, T, x).final_state
        assert np.abs(x - pts[i]).max() < 1e-4
    x = _orbit(duff, T, x).final_state
    assert np.abs(x - pts[0]).max() < 1e-4                # back after 3T
    assert np.abs(pts[1] - pts[0]).max() > 0.1            # and truly of period 3, not 1


# -- forced two-well Duffing ------------------------------------------------------------
def test_two_well_forced_period_two_pair():
    # delta = 0.15, gamma = 0.2, omega = 1.2: the in-well orbits have period-doubled
    duff = nv.Duffing(delta=0.15, gamma=0.2, omega=1.2, **TWO_WELL)
    b = basin_of_forced(duff, (-2, 2), (-2, 2), n=24, n_transient=200, n_record=16,
                        steps_per_period=80)
    assert b.periods.tolist() == [2, 2]
    assert b.unresolved_fraction < 0.05 and min(b.fractions) > 0.4
    T = 2 * math.pi / 1.2
    means = []
    for pts in b.attractor_points:
        one = _orbit(duff, T, pts[0]).final_state
        two = _orbit(duff, 2 * T, pts[0])
        assert np.abs(one - pts[1]).max() < 1e-4          # P(p0) = p1
        assert np.abs(two.final_state - pts[0]).max() < 1e-4   # P(P(p0)) = p0
        assert np.abs(pts[1] - pts[0]).max() > 0.05       # p1 != p0: period 2, not 1
        means.append(two["x"].mean())
    assert means[0] * means[1] < 0                        # one orbit in each well
    # symmetry x(t) -> -x(t + T/2) maps one attractor onto the other
    image = -_orbit(duff, T / 2, b.attractor_points[0][0]).final_state
    assert attr_mod.Attractor(2, b.attractor_points[1]).distance(image) < 1e-4


def test_two_well_chaotic_regime_is_aperiodic():
    # delta = 0.15, gamma = 0.3, omega = 1: a chaotic attractor (lambda_1 ~ +0.19), and a
    # coexisting large cross-well period-1 orbit takes the rest of this window
    duff = nv.Duffing(delta=0.15, gamma=0.3, omega=1.0, **TWO_WELL)
    b = basin_of_forced(duff, (-2, 2), (-2, 2), n=24)
    cls = b.classification
    assert cls.aperiodic_fraction > 0.5 and not b.success
    assert b.status == "aperiodic members" and "no period" in b.message
    assert b.periods.tolist() == [1]
    orbit = _orbit(duff, 2 * math.pi, b.attractors[0])
    assert orbit["x"].min() < -1.5 and orbit["x"].max() > 1.5     # crosses both wells
    # aperiodic members are not just slow: 200 more periods and still no period <= 8
    chaotic = cls.final_state[:, cls.labels == APERIODIC][:, :24]
    later = classify_attractors(StroboscopicMap(duff), chaotic, n_transient=200)
    assert (later.labels == APERIODIC).mean() > 0.9
    # the classic Holmes case delta = 0.25, gamma = 0.3: nothing periodic in this window
    holmes = basin_of_forced(duff.with_params(delta=0.25), (-2, 2), (-2, 2), n=12)
    assert holmes.unresolved_fraction == 1.0 and len(holmes.attractors) == 0


# -- the classification logic on simple maps ------------------------------------------
def test_spiralling_member_gets_its_true_period():
    # x -> -0.9 x converges slowly with alternating sign: after 100 iterations
    # |x_{k+1} - x_k| > tol still, but |x_{k+2} - x_k| < tol.  Period 1, not 2.
    step = lambda X: -0.9 * X
    res = classify_attractors(step, [[1.0, -0.5], [0.0, 0.2]], tol=1e-5)
    assert res.periods.tolist() == [1, 1] and res.labels.tolist() == [0, 0]
    assert [a.period for a in res.attractors] == [1]


def test_cycles_escapes_and_order_independence():
    # x -> x^2 (both components): |x| < 1 goes to 0, |x| > 1 overflows to inf (escaped)
    res = classify_attractors(lambda X: X * X, [[0.5, 2.0, -0.3], [0.1, 0.2, 3.0]],
                              n_transient=20, n_record=8, max_period=2)
    assert res.labels.tolist() == [0, ESCAPED, ESCAPED]
    assert res.escaped_fraction == pytest.approx(2 / 3) and res.success
    # a map with a fixed point and two 2-cycles; labels do not depend on member order
    step = lambda X: np.array([0.5 * X[0] + 1.0, -X[1]])
    X0 = np.array([[0.0, 3.0, 0.0, 1.0, 5.0], [0.0, 0.0, 1.0, -1.0, 2.0]])
    res = classify_attractors(step, X0, n_transient=60, n_record=8, max_period=4)
    assert [a.period for a in res.attractors] == [1, 2, 2]
    # new attractors are numbered by period, then by their canonical (smallest) first point
    assert res.labels.tolist() == [0, 0, 2, 2, 1]
    np.testing.assert_allclose(res.attractors[1].points, [[2.0, -2.0], [2.0, 2.0]], atol=1e-12)
    np.testing.assert_allclose(res.attractors[2].points, [[2.0, -1.0], [2.0, 1.0]], atol=1e-12)
    perm = [4, 2, 0, 3, 1]
    again = classify_attractors(step, X0[:, perm], n_transient=60, n_record=8, max_period=4)
    assert again.labels.tolist() == [res.labels[i] for i in perm]
    assert "AttractorClassification(5 members" in repr(res)
    assert "period=2" in repr(res.attractors[2])
    # all members escape: reported on the result
    gone = classify_attractors(lambda X: X * X, [[2.0], [3.0]], n_transient=20, n_record=3,
                               max_period=2)
    assert gone.status == "all escaped" and not gone.success


def test_per_member_parameters_stay_aligned():
    # x -> x^2 + b with b per member: b = 0 attracts to 0, b = 3/16 to 1/4 (the fixed
    # points of x^2 + 3/16 are 1/4 and 3/4; the derivative 1/2 at 1/4); x0 = 2 escapes
    b = np.array([0.0, 0.0, 3 / 16])
    res = classify_attractors(lambda X: X * X + b, [[0.5, 2.0, 0.5]], n_transient=80,
                              n_record=6, max_period=2)
    assert res.labels.tolist() == [0, ESCAPED, 1]
    np.testing.assert_allclose([a.points[0, 0] for a in res.attractors], [0.0, 0.25],
                               atol=1e-12)
    # the stroboscopic map with a per-member forcing amplitude: period 1 at gamma = 0.05,
    # period 2 at gamma = 0.2 (two-well, delta = 0.15, omega = 1.2), from the same start
    duff = nv.Duffing(delta=0.15, gamma=0.1, omega=1.2, **TWO_WELL)
    smap = StroboscopicMap(duff, steps_per_period=80)
    step = lambda X: smap.image(X, params={"gamma": [0.05, 0.2]})   # noqa: E731
    res = classify_attractors(step, [[1.0, 1.0], [0.0, 0.0]], n_transient=200, n_record=12,
                              max_period=4)
    assert res.periods.tolist() == [1, 2]


def test_escaped_members_of_an_unstable_forced_system():
    def rule(t, x, p):
        q, v = x
        return (v, q + 0.1 * np.cos(t))
    saddle = nv.System(rule, ("q", "v"), period=2 * math.pi)
    b = basin_of_forced(saddle, (-1, 1), (-1, 1), n=6, n_transient=20, n_record=4,
                        max_period=2, steps_per_period=40)
    assert (b.labels == ESCAPED).all() and b.status == "all escaped"


def test_plots_return_artists():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    duff = nv.Duffing(delta=0.15, gamma=0.2, omega=1.2, **TWO_WELL)
    b = basin_of_forced(duff, (-2, 2), (-2, 2), n=10, n_transient=150, n_record=8,
                        max_period=4, steps_per_period=60)
    fig, ax = plt.subplots()
    artists = b.plot(ax=ax)
    assert len(artists) == 1 + len(b.attractor_points)
    assert all(len(line.get_xdata()) == p for line, p in zip(artists[1:], b.periods))
    assert "ForcedBasin(10x10" in repr(b)
    assert b.classification.plot(ax=ax, state_names=("x", "v"))
    assert Basin.plot(b, ax=ax) is not None                # the parent's plot still works


# -- bad input --------------------------------------------------------------------------
def test_bad_input():
    step = lambda X: 0.5 * X
    ok = np.zeros((2, 3))
    cases = [
        (dict(step=None), "step"),
        (dict(X0=np.zeros(3)), "2-dimensional"),
        (dict(X0=np.zeros((2, 0))), "at least"),
        (dict(X0=[[0.0, np.nan], [0.0, 0.0]]), "finite"),
        (dict(n_record=4, max_period=8), "n_record"),
        (dict(max_period=0), "max_period"),
        (dict(tol=0.0), "tol"),
        (dict(merge_tol=-1.0), "merge_tol"),
        (dict(n_transient=-1), "n_transient"),
        (dict(step=lambda X: X[:1]), "shape"),
        (dict(attractors=[[1.0, 2.0, 3.0]]), "attractors"),
        (dict(attractors=[[np.nan, 0.0]]), "finite"),
    ]
    for kwargs, match in cases:
        args = dict(step=step, X0=ok)
        args.update(kwargs)
        s, x = args.pop("step"), args.pop("X0")
        with pytest.raises(ValueError, match=match):
            classify_attractors(s, x, **args)
    duff = nv.Duffing(delta=0.25, **TWO_WELL)
    forced = duff.with_params(gamma=0.1)
    with pytest.raises(ValueError, match="period"):
        basin_of_forced(duff, (-1, 1), (-1, 1))           # unforced, no period given
    with pytest.raises(ValueError, match="multiple"):
        basin_of_forced(forced, (-1, 1), (-1, 1), period=1.0)
    with pytest.raises(ValueError, match="xlim"):
        basin_of_forced(forced, (1, -1), (-1, 1))
    with pytest.raises(ValueError, match="xlim"):
        basin_of_forced(forced, (1, 1), (-1, 1))
    with pytest.raises(ValueError, match="`n`"):
        basin_of_forced(forced, (-1, 1), (-1, 1), n=1)
    with pytest.raises(ValueError, match="dims"):
        basin_of_forced(forced, (-1, 1), (-1, 1), dims=(0, 0))
    with pytest.raises(ValueError, match="steps_per_period"):
        basin_of_forced(forced, (-1, 1), (-1, 1), steps_per_period=2)
    with pytest.raises(ValueError, match="period"):
        StroboscopicMap(duff)
    for bad in (3, 10.5, 0):        # one rule: a whole number of RK4 steps >= 4
        with pytest.raises(ValueError, match="steps_per_period"):
            StroboscopicMap(forced, steps_per_period=bad)
    StroboscopicMap(forced, steps_per_period=4)


def test_docstring_examples():
    assert doctest.testmod(attr_mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0


def test_short_transient_is_run_on_until_the_members_settle():
    """Issue 14: a short n_transient left every member 'aperiodic'; the unsettled members
    are now run on and classified against the attractors found, giving the basin of a long
    transient (cross-checked against n_transient=300 without extension)."""
    d = nv.Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.1, omega=1.4)
    grid = dict(xlim=(-2, 2), ylim=(-2, 2), n=40, n_record=20)
    ref = nv.basin_of_forced(d, **grid, n_transient=300, max_transient=300)
    short = nv.basin_of_forced(d, **grid, n_transient=20)
    off = nv.basin_of_forced(d, **grid, n_transient=20, max_transient=20)
    assert off.classification.aperiodic_fraction > 0.9             # the old behaviour
    assert short.classification.aperiodic_fraction == 0.0
    assert ref.periods.tolist() == short.periods.tolist() == [1, 1]
    assert np.mean(short.labels == ref.labels) == 1.0
    assert "run on to" in short.classification.message


def test_chaotic_members_are_not_run_on_forever():
    d = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.5, omega=1.2)   # chaotic
    b = nv.basin_of_forced(d, (-1.5, 1.5), (-1, 1), n=8, n_transient=40, n_record=20,
                           steps_per_period=60)
    assert b.classification.aperiodic_fraction > 0.9
    # one extra round only: 40 + 19 + 40 + 19 periods
    assert "run on to 118 periods" in b.classification.message
