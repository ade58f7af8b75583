"""Fixed points: location and classification from Jacobian eigenvalues."""
import numpy as np
import pytest

import nvlib as nv


@pytest.mark.parametrize("kind, A", nv.FIXED_POINT_GALLERY.items())
def test_gallery_examples_are_classified_correctly(kind, A):
    fp = nv.find_fixed_point(nv.linear_flow(A), [0.3, -0.2])
    assert fp.success and fp.kind == kind
    # a singular A (marginally stable example) has a whole line of fixed points
    np.testing.assert_allclose(np.asarray(A) @ fp.x, 0.0, atol=1e-12)


@pytest.mark.parametrize("eigs, kind", [
    ([-1, -2], "stable node"), ([-1 + 2j, -1 - 2j], "stable focus"), ([1, 2], "unstable node"),
    ([1 + 1j, 1 - 1j], "unstable focus"), ([-1, 1], "saddle"), ([2j, -2j], "centre"),
    ([0, -1], "marginally stable"), ([0, 1], "non-hyperbolic unstable"), ([0, 0], "degenerate"),
    ([-1, -2, 3], "saddle"), ([1j, -1j, -0.5], "marginally stable"),
])
def test_classify_eigenvalues(eigs, kind):
    assert nv.classify_eigenvalues(eigs) == kind


def test_classify_rejects_bad_input():
    with pytest.raises(ValueError, match="eigenvalues"):
        nv.classify_eigenvalues([])
    with pytest.raises(ValueError, match="eigenvalues"):
        nv.classify_eigenvalues([np.nan, 1.0])


def test_two_well_duffing_equilibria():
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    fps = nv.find_fixed_points(duff, [[-1.2, 0.1], [0.1, 0.0], [0.9, -0.2], [1.1, 0.0]])
    assert [fp.kind for fp in fps] == ["stable focus", "saddle", "stable focus"]
    np.testing.assert_allclose([fp.x[0] for fp in fps], [-1, 0, 1], atol=1e-12)
    # eigenvalues at the wells: lambda^2 + delta lambda + 2 = 0
    np.testing.assert_allclose(sorted(fps[2].eigenvalues.imag), [-np.sqrt(2 - 0.25**2 / 4), np.sqrt(2 - 0.25**2 / 4)])
    assert fps[0].stable and not fps[1].stable and fps[1].hyperbolic


def test_pendulum_centre_and_saddle():
    pend = nv.Pendulum(g=1.0, l=1.0)
    assert nv.find_fixed_point(pend, [0.1, 0.0]).kind == "centre"
    top = nv.find_fixed_point(pend, [3.0, 0.0])
    assert top.kind == "saddle" and top.x[0] == pytest.approx(np.pi)


def test_non_convergence_is_reported_not_raised():
    no_root = nv.System(lambda t, x, p: np.array([1.0 + x[0] ** 2, x[1]]), ("x", "y"))
    fp = nv.find_fixed_point(no_root, [0.0, 0.0])
    assert not fp.success and "no fixed point" in fp.message


def test_fixed_point_plot():
    fp = nv.find_fixed_point(nv.linear_flow(nv.FIXED_POINT_GALLERY["saddle"]), [0.1, 0.1])
    artists = fp.plot()
    assert artists[0].axes.get_title() == "saddle"


def test_bad_guess():
    with pytest.raises(ValueError, match="x0"):
        nv.find_fixed_point(nv.Duffing(), [0.0])
    with pytest.raises(ValueError, match="square"):
        nv.linear_flow([[1.0, 2.0]])
