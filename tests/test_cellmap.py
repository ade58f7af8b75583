"""Simple cell mapping: exact cell dynamics of simple maps, and agreement with point mapping."""
import doctest
import math
import time

import numpy as np
import pytest

import nvlib as nv
from nvlib import cellmap as cm_mod
from nvlib.attractors import basin_of_forced
from nvlib.maps import StroboscopicMap
from nvlib.cellmap import SINK, _unravel, simple_cell_mapping


def _linear(A):
    A = np.asarray(A, dtype=float)
    return lambda X: A @ X


# -- linear maps: one attracting fixed point -------------------------------------------
def test_contracting_linear_map_has_one_group_and_one_domain():
    # ||A||_inf = 0.45 < 1/2: a centre k cells from the origin maps to within 0.45 k cells,
    # so (odd grid, origin at a centre) every cell sequence ends in the origin's cell
    A = [[0.3, 0.15], [-0.2, 0.25]]
    assert max(abs(np.linalg.eigvals(A))) < 1
    n = 21
    cm = simple_cell_mapping(_linear(A), (-1, 1), (-1, 1), n=n)
    assert len(cm.groups) == 1
    g = cm.groups[0]
    assert g.period == 1 and g.cells.tolist() == [cm.cell_of(0.0, 0.0)]
    np.testing.assert_allclose(g.centres, [[0.0, 0.0]], atol=1e-12)
    assert (cm.domain == 0).all() and not cm.boundary.any() and cm.sink_fraction == 0.0
    assert cm.fractions.tolist() == [1.0]
    assert cm.steps_to_group[n // 2, n // 2] == 0
    # distance in cells at most halves each step: 10 cells -> 0 in at most 5 steps
    assert 1 <= cm.steps_to_group[0, 0] and cm.steps_to_group.max() <= 5
    assert cm.image[cm.cell_of(0.0, 0.0)] == cm.cell_of(0.0, 0.0)


def test_negative_eigenvalues_fixed_point_and_an_edge_artefact():
    # x -> -0.4 x: images never fall on a cell edge (0.4 k != m + 1/2), one P-1 group
    cm = simple_cell_mapping(lambda X: -0.4 * X, (-1, 1), (-1, 1), n=15)
    assert [g.period for g in cm.groups] == [1] and (cm.domain == 0).all()
    # x -> -0.5 x on an even grid: the fixed point sits on a cell corner; the four cells
    # around it map diagonally onto each other and form two spurious P-2 groups
    cm2 = simple_cell_mapping(lambda X: -0.5 * X, (-1, 1), (-1, 1), n=10)
    assert sorted(g.period for g in cm2.groups) == [2, 2]
    corner = {cm2.cell_of(x, y) for x in (-0.05, 0.05) for y in (-0.05, 0.05)}
    assert set(np.concatenate([g.cells for g in cm2.groups]).tolist()) == corner


def test_true_two_cycle_gives_a_period_two_group():
    # x -> -0.5 sign(x) - 0.3 (x - 0.5 sign(x)) has the attracting 2-cycle {0.5, -0.5}
    # (multiplier 0.09); y -> 0.5 y.  Grid: 0.5 and -0.5 are cell centres in x, 0 in y.
    def step(X):
        x, y = X
        s = np.sign(x)
        return np.array([-0.5 * s - 0.3 * (x - 0.5 * s), 0.5 * y])
    cm = simple_cell_mapping(step, (-1, 1), (-1, 1), n=(30, 21))
    assert len(cm.groups) == 1 and cm.groups[0].period == 2
    np.testing.assert_allclose(sorted(cm.groups[0].centres[:, 0]), [-0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(cm.groups[0].centres[:, 1], 0.0, atol=1e-12)
    assert (cm.domain == 0).all()


def test_steps_to_group_of_a_shift_into_the_sink():
    # every centre moves one cell to the left: column i reaches the sink in i + 1 steps
    nx, ny = 12, 3
    dx = 2.0 / nx
    cm = simple_cell_mapping(lambda X: np.array([X[0] - dx, X[1]]), (-1, 1), (0, 1),
                             n=(nx, ny))
    assert len(cm.groups) == 0 and (cm.domain == SINK).all() and cm.sink_fraction == 1.0
    np.testing.assert_array_equal(cm.steps_to_group, np.tile(np.arange(1, nx + 1), (ny, 1)))
    assert (cm.image.reshape(ny, nx)[:, 0] == SINK).all()
    np.testing.assert_array_equal(cm.image.reshape(ny, nx)[:, 1:],
                                  np.arange(nx * ny).reshape(ny, nx)[:, :-1])


def test_expelling_map_sends_everything_to_the_sink():
    cm = simple_cell_mapping(lambda X: 3.0 * X + 10.0, (-1, 1), (-1, 1), n=20)
    assert (cm.domain == SINK).all() and (cm.image == SINK).all() and not cm.groups
    assert (cm.steps_to_group == 1).all() and not cm.boundary.any()
    # non-finite images go to the sink too
    # (cells x > 0 -> NaN; the others -> (-0.75, -0.75), the centre of cell 0)
    cm = simple_cell_mapping(lambda X: np.where(X[0] > 0, np.nan, 0.0 * X - 0.75), (-1, 1),
                             (-1, 1), n=(4, 2))
    assert (cm.domain[:, 2:] == SINK).all() and (cm.domain[:, :2] == 0).all()
    assert cm.groups[0].cells.tolist() == [0]


# -- the two-well Duffing oscillator: cell mapping against point mapping --------------
def test_two_well_domains_match_point_mapping():
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    step = StroboscopicMap(duff, period=2 * math.pi)
    # 82 cells in x put +/-1 at cell centres; 81 in y puts v = 0 at a centre row; the
    # saddle (0, 0) lies on a cell edge
    n = (82, 81)
    cm = simple_cell_mapping(step, (-2, 2), (-2, 2), n=n, state_names=("x", "v"))
    assert [g.period for g in cm.groups] == [1, 1]
    wells = sorted(tuple(np.round(g.centres[0], 12)) for g in cm.groups)
    assert wells == [(-1.0, 0.0), (1.0, 0.0)]
    assert abs(cm.fractions[0] - cm.fractions[1]) < 0.01 and cm.sink_fraction == 0.0
    basin = nv.basin_of_attraction(duff, (cm.x[0], cm.x[-1]), (cm.y[0], cm.y[-1]),
                                   [[-1, 0], [1, 0]], n=n, t_span=60.0)
    cmp = cm.compare(basin)
    assert sorted(cmp.group_to_attractor) == [0, 1]
    assert cmp.agreement >= 0.95                     # found: 0.9955 (30 of 6642 cells)
    assert cmp.boundary_share >= 0.75                # found: 87 % on basin boundaries
    assert (cm.boundary[cmp.mismatch]).mean() >= 0.75
    # the same against the attractor-finding point mapping on the same grid
    fb = basin_of_forced(duff, (cm.x[0], cm.x[-1]), (cm.y[0], cm.y[-1]), n=n,
                         period=2 * math.pi, n_transient=40, n_record=8, max_period=2)
    assert cm.compare(fb).agreement >= 0.95


def test_two_well_on_other_grids():
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    step = StroboscopicMap(duff, 60, period=2 * math.pi)
    # odd x odd: the saddle is a cell centre and shows up as an (unstable) P-1 group whose
    # domain is essentially itself; compare() leaves it unmatched
    cm = simple_cell_mapping(step, (-2, 2), (-2, 2), n=41)
    saddle = [g for g in cm.groups if np.allclose(g.centres, 0.0)]
    assert len(cm.groups) == 3 and len(saddle) == 1 and saddle[0].period == 1
    basin = nv.basin_of_attraction(duff, (cm.x[0], cm.x[-1]), (cm.y[0], cm.y[-1]),
                                   [[-1, 0], [1, 0]], n=41, t_span=60.0)
    cmp = cm.compare(basin)
    assert sorted(cmp.group_to_attractor) == [-1, 0, 1] and cmp.agreement > 0.95
    # even x even: v = 0 is a cell edge; the spiral focus at (+/-1, 0) splits into P-2
    # groups straddling it, several per attractor -- still the same basins
    cm = simple_cell_mapping(step, (-2, 2), (-2, 2), n=60)
    assert all(g.period == 2 for g in cm.groups) and len(cm.groups) >= 2
    basin = nv.basin_of_attraction(duff, (cm.x[0], cm.x[-1]), (cm.y[0], cm.y[-1]),
                                   [[-1, 0], [1, 0]], n=60, t_span=60.0)
    cmp = cm.compare(basin)
    assert set(cmp.group_to_attractor) == {0, 1} and cmp.agreement > 0.95


def test_unravelling_is_linear_time():
    # 40 000 cells: a random functional graph and one long chain into the sink
    rng = np.random.default_rng(0)
    image = rng.integers(-1, 40_000, 40_000)
    t0 = time.perf_counter()
    cycles, group, steps = _unravel(image)
    elapsed = time.perf_counter() - t0
    assert elapsed < 1.0                              # measured: about 0.03 s
    # consistency: a cell is in a cycle iff steps == 0, and image keeps the group
    in_cycle = np.zeros(image.size, bool)
    in_cycle[np.concatenate(cycles) if cycles else []] = True
    np.testing.assert_array_equal(in_cycle, steps == 0)
    inside = image >= 0
    np.testing.assert_array_equal(group[inside], group[image[inside]])
    assert (group[~inside] == SINK).all() and (steps[~inside] == 1).all()
    ok = inside & ~in_cycle
    np.testing.assert_array_equal(steps[ok], steps[image[ok]] + 1)
    chain = np.arange(1, 40_001)
    chain[-1] = -1
    _, group, steps = _unravel(chain)
    assert (group == SINK).all() and steps[0] == 40_000 and steps[-1] == 1


def test_geometry_plot_and_repr():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # fixed points (+/-1.1, 0) at cell centres (x -> 0.4 x + 0.66 sign x, y -> 0.3 y)
    def step(X):
        return np.array([0.4 * X[0] + 0.66 * np.sign(X[0]), 0.3 * X[1]])
    cm = simple_cell_mapping(step, (-2, 2), (-1.1, 1.1), n=(20, 11))
    assert cm.shape == (11, 20) and cm.n_cells == 220
    assert cm.cell_size == pytest.approx((0.2, 0.2))
    assert cm.cell_of(-1.99, -1.09) == 0 and cm.cell_of(2.0, 1.1) == 219
    assert cm.cell_of(2.5, 0.0) == SINK
    np.testing.assert_allclose(cm.centres([0, 219]), [[-1.9, -1.0], [1.9, 1.0]])
    assert len(cm.groups) == 2 and cm.fractions.tolist() == [0.5, 0.5]
    np.testing.assert_allclose(sorted(g.centres[0, 0] for g in cm.groups), [-1.1, 1.1])
    # the basin boundary x = 0 is a cell edge: the two columns beside it are boundary cells
    np.testing.assert_array_equal(cm.boundary.any(axis=0), np.isin(np.arange(20), [9, 10]))
    fig, ax = plt.subplots()
    artists = cm.plot(ax=ax)
    assert len(artists) == 2 + len(cm.groups)
    assert "CellMapping(20x11 cells, 2 periodic groups" in repr(cm)
    assert "PeriodicGroup(period=1" in repr(cm.groups[0])


# -- bad input --------------------------------------------------------------------------
def test_bad_input():
    step = lambda X: 0.5 * X
    for kwargs, match in [
        (dict(n=1), "`n`"), (dict(n=(10, 1)), "`n`"),
        (dict(xlim=(1, 1)), "increasing"), (dict(xlim=(1, -1)), "increasing"),
        (dict(ylim=(0, np.nan)), "finite"), (dict(xlim=(0, 1, 2)), "shape"),
        (dict(connectivity=6), "connectivity"), (dict(dims=(0, 0)), "dims"),
        (dict(dims=(0, 2)), "dims"), (dict(base_state=[0.0, 0.0, 0.0], dims=(0, 3)), "dims"),
    ]:
        args = dict(xlim=(-1, 1), ylim=(-1, 1), n=10)
        args.update(kwargs)
        with pytest.raises(ValueError, match=match):
            simple_cell_mapping(step, args.pop("xlim"), args.pop("ylim"), **args)
    for bad, match in [(lambda X: X[:, :-1], "shape"), (lambda X: np.vstack([X, X]), "shape"),
                       (lambda X: "image", "numbers"), (None, "callable")]:
        with pytest.raises(ValueError, match=match):
            simple_cell_mapping(bad, (-1, 1), (-1, 1), n=5)
    cm = simple_cell_mapping(step, (-1, 1), (-1, 1), n=5)
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    wrong_grid = nv.basin_of_attraction(duff, (-1, 1), (-1, 1), [[1, 0]], n=5, t_span=1.0)
    with pytest.raises(ValueError, match="cell centres"):
        cm.compare(wrong_grid)
    other_shape = nv.basin_of_attraction(duff, (-1, 1), (-1, 1), [[1, 0]], n=6, t_span=1.0)
    with pytest.raises(ValueError, match="shape"):
        cm.compare(other_shape)
    with pytest.raises(ValueError, match="Basin-like"):
        cm.compare(object())


def test_higher_dimensional_map_through_base_state():
    # a 3-state map gridded in states (0, 2); state 1 stays at its base value
    def step(X):
        return np.array([0.4 * X[0], X[1], -0.4 * X[2]])
    cm = simple_cell_mapping(step, (-1, 1), (-1, 1), n=9, base_state=[0.0, 7.0, 0.0],
                             dims=(0, 2))
    assert [g.period for g in cm.groups] == [1] and (cm.domain == 0).all()
    assert cm.state_names == ("x0", "x2")


def test_docstring_examples():
    assert doctest.testmod(cm_mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
