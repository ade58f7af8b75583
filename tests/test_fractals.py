"""Uncertainty exponent and box counting (nvlib.fractals) against sets of known dimension."""
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib.fractals import boundary_cells, box_counting_dimension, uncertainty_exponent

CANTOR_D = math.log(2) / math.log(3)


def cantor_label(x):
    """Label of x in [0, 1] by the parity of the level of the middle third it falls in:
    the boundary between the labels is the middle-thirds Cantor set."""
    x = np.array(x, dtype=float)
    lab = np.full(x.shape, -1)
    todo = np.ones(x.shape, bool)
    for k in range(40):
        d = np.floor(3 * x)
        hit = todo & (d == 1)
        lab[hit] = k % 2
        todo &= ~hit
        x = 3 * x - d
    return lab


def test_straight_boundary_has_alpha_one():
    res = uncertainty_exponent(lambda X: (X[0] > 0.3).astype(int), (0, 1), (0, 1),
                               n_samples=20000)
    assert res.success
    assert res.alpha == pytest.approx(1.0, abs=0.03)
    assert res.dimension == pytest.approx(1.0, abs=0.03)
    # f(eps) = 2 eps exactly in expectation (uniform samples, boundary across the box)
    big = res.counts > 200
    assert np.allclose(res.fraction[big], 2 * res.eps[big], rtol=0.15)


def test_cantor_boundary_exponent():
    res = uncertainty_exponent(lambda X: cantor_label(X[0]), (0, 1), (0, 1), n_samples=20000,
                               eps=np.logspace(-7, -2, 8))
    assert res.alpha == pytest.approx(1 - CANTOR_D, abs=0.03)        # 0.369
    assert res.dimension == pytest.approx(1 + CANTOR_D, abs=0.03)    # 1.631


def test_perturbing_the_other_state():
    res = uncertainty_exponent(lambda X: (X[1] > 0.5).astype(int), (0, 1), (0, 1),
                               n_samples=20000, direction=1)
    assert res.alpha == pytest.approx(1.0, abs=0.03)
    flat = uncertainty_exponent(lambda X: (X[1] > 0.5).astype(int), (0, 1), (0, 1),
                                n_samples=2000, direction=0)
    assert not flat.success and flat.counts.sum() == 0          # perturbing along the boundary


def test_box_counting_of_known_sets():
    n = 3**5
    i = np.arange(n)
    carpet = np.ones((n, n), bool)
    cantor = np.ones(n, bool)
    for k in range(5):
        a = (i // 3**k) % 3 == 1
        carpet &= ~(a[:, None] & a[None, :])
        cantor &= ~a
    assert box_counting_dimension(carpet, sizes=[1, 3, 9, 27]).dimension == pytest.approx(
        math.log(8) / math.log(3), abs=1e-9)
    dust = np.repeat(cantor[None, :], n, axis=0)                     # Cantor set x interval
    assert box_counting_dimension(dust, sizes=[1, 3, 9, 27]).dimension == pytest.approx(
        1 + CANTOR_D, abs=1e-9)
    assert box_counting_dimension(np.ones((64, 64), bool)).dimension == pytest.approx(2.0)
    line = np.zeros((256, 256), bool)
    line[100, :] = True
    assert box_counting_dimension(line).dimension == pytest.approx(1.0, abs=1e-9)


def test_boundary_of_a_disc_is_one_dimensional():
    yy, xx = np.mgrid[0:400, 0:400]
    disc = ((xx - 200) ** 2 + (yy - 200) ** 2 < 150**2).astype(int)
    b = boundary_cells(disc)
    assert 2 * math.pi * 150 < b.sum() < 8 * 150         # between the arc length and |dx| + |dy|
    assert box_counting_dimension(b).dimension == pytest.approx(1.0, abs=0.05)


def test_forced_two_well_smooth_boundary_below_melnikov():
    # delta = 0.25, gamma = 0.05, omega = 1: far below gamma_c = 0.188, a smooth boundary
    d = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0, gamma=0.05, omega=1.0)
    assert d.p.gamma < 0.5 * nv.two_well_melnikov_threshold(0.25, 1.0)
    res = uncertainty_exponent(d, (-1.5, 1.5), (-1.0, 1.0), n_samples=300,
                               eps=np.logspace(-3, -1, 4), n_transient=60, n_record=8,
                               max_period=2, steps_per_period=60)
    assert res.alpha == pytest.approx(1.0, abs=0.15)


def test_bad_input():
    f = lambda X: np.zeros(X.shape[1], int)          # noqa: E731
    with pytest.raises(ValueError, match="`xlim`"):
        uncertainty_exponent(f, (1, 0), (0, 1))
    with pytest.raises(ValueError, match="`eps`"):
        uncertainty_exponent(f, (0, 1), (0, 1), eps=[1e-3, -1e-3])
    with pytest.raises(ValueError, match="`n_samples`"):
        uncertainty_exponent(f, (0, 1), (0, 1), n_samples=3)
    with pytest.raises(ValueError, match="`direction`"):
        uncertainty_exponent(f, (0, 1), (0, 1), direction=2)
    with pytest.raises(ValueError, match="`system`"):
        uncertainty_exponent("duffing", (0, 1), (0, 1))
    with pytest.raises(ValueError, match="`mask`"):
        box_counting_dimension(np.zeros(10, bool))
    with pytest.raises(ValueError, match="`sizes`"):
        box_counting_dimension(np.ones((16, 16), bool), sizes=[1, 0.5])
    with pytest.raises(ValueError, match="`sizes`"):
        box_counting_dimension(np.ones((16, 16), bool), sizes=[1, 32])
    empty = box_counting_dimension(np.zeros((16, 16), bool))
    assert not empty.success and math.isnan(empty.dimension)
    with pytest.raises(ValueError, match="`labels`"):
        boundary_cells([1, 2, 3])


def test_repr_and_plot():
    import matplotlib
    matplotlib.use("Agg")
    res = uncertainty_exponent(lambda X: (X[0] > 0.3).astype(int), (0, 1), (0, 1),
                               n_samples=2000)
    assert "alpha=" in repr(res) and len(res.plot()) == 2
    bc = box_counting_dimension(np.ones((32, 32), bool))
    assert "dimension 2.000" in repr(bc) and len(bc.plot()) == 1


def test_docstring_examples():
    import doctest
    import importlib
    mod = importlib.import_module("nvlib.fractals")
    assert doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
