"""Stable and unstable manifolds of saddles of stroboscopic maps (nvlib.manifolds)."""
import numpy as np
import pytest

import nvlib as nv


def test_backward_ensemble_inverts_forward():
    sys_ = nv.Duffing(delta=0.2, alpha=-1, beta=1, gamma=0.3, omega=1.2)
    x0 = np.array([[0.3, -1.0], [0.1, 0.4]])
    fwd = nv.integrate_ensemble(sys_, x0, (0.5, 0.5 + 3.0), 0.001).final_state
    back = nv.integrate_ensemble(sys_, fwd, (3.5, 0.5), 0.001).final_state
    np.testing.assert_allclose(back, x0, atol=1e-9)


def test_linear_saddle_manifolds_are_the_eigenlines():
    """x'' - x = g cos t: saddle orbit x = -g/2 cos t, multipliers exp(-+2 pi), manifolds
    the straight lines through it along (1, -1) (stable) and (1, 1) (unstable)."""
    g = 0.4
    P = nv.StroboscopicMap(nv.Duffing(delta=0.0, alpha=-1, beta=0.0, gamma=g, omega=1),
                           steps_per_period=400)
    W = nv.saddle_manifolds(P, [0.0, 0.0], bounds=((-3, 3), (-3, 3)), n_iter=6)
    np.testing.assert_allclose(W.saddle, [-g / 2, 0.0], atol=1e-9)
    np.testing.assert_allclose(W.multipliers, np.exp([-2 * np.pi, 2 * np.pi]), rtol=1e-6)
    for branches, normal in ((W.stable, (1, 1)), (W.unstable, (1, -1))):
        for br in branches:
            pts = br[:, np.all(np.isfinite(br), axis=0)] - W.saddle[:, None]
            assert pts.shape[1] > 20
            off_line = np.abs(normal[0] * pts[0] + normal[1] * pts[1]) / np.sqrt(2)
            assert off_line.max() < 1e-6
            assert np.hypot(*pts).max() > 2.5            # grown out to the bounds
    assert W.crossings() == 0
    assert W.min_distance(exclude=1.0) > 1.4      # two orthogonal lines: r sqrt2


def _two_well(gamma):
    return nv.StroboscopicMap(nv.Duffing(delta=0.25, alpha=-1, beta=1, gamma=gamma, omega=1),
                              steps_per_period=200)


@pytest.mark.parametrize("gamma, tangled", [(0.12, False), (0.26, True)])
def test_two_well_tangle_on_either_side_of_melnikov(gamma, tangled):
    """Melnikov: gamma_c = 4 delta cosh(pi w/2) / (3 sqrt2 pi w) = 0.188 at delta = 0.25,
    w = 1; below it the manifolds stay apart, above they cross (a homoclinic tangle)."""
    gc = 4 * 0.25 * np.cosh(np.pi / 2) / (3 * np.sqrt(2) * np.pi)
    assert (gamma > gc) == tangled
    # the saddle orbit near the origin from the linear forced response about x = 0
    A = -gamma / (2 + 0.25 ** 2 / 8)
    W = nv.saddle_manifolds(_two_well(gamma), [A, -A / 8], bounds=((-2, 2), (-1.5, 1.5)),
                            n_iter=12, max_points=8000)
    assert (W.crossings() > 0) == tangled
    assert (W.min_distance() < 0.01) == tangled


def test_stable_manifold_separates_the_basins():
    """Inside the fold window of a hardening Duffing: points just either side of W^s of
    the saddle orbit end on the two different stable orbits."""
    sys_ = nv.Duffing(delta=0.1, alpha=1, beta=0.3, gamma=0.4, omega=1.42)
    P = nv.StroboscopicMap(sys_, steps_per_period=200)
    saddle = nv.shoot(sys_, [-1.5, 1.0])
    assert saddle.success and not saddle.stable
    W = nv.saddle_manifolds(P, saddle.x0, which="stable", bounds=((-4, 4), (-4, 4)))
    assert W.unstable == () and len(W.stable) == 2
    br = W.stable[0]
    br = br[:, np.all(np.isfinite(br), axis=0)]
    idx = np.linspace(br.shape[1] // 4, br.shape[1] - 2, 6).astype(int)
    tang = br[:, idx + 1] - br[:, idx - 1]
    normal = np.array([-tang[1], tang[0]]) / np.hypot(*tang)
    ends = [P.iterate(br[:, idx] + s * 0.02 * normal, 60).x[:, -1] for s in (1, -1)]
    small = nv.shoot(sys_, [-0.4, 0.1]).x0
    big = nv.shoot(sys_, [1.3, 2.5]).x0
    assert np.linalg.norm(small - big) > 1
    for a, b in zip(ends[0].T, ends[1].T):
        near = [min(np.linalg.norm(e - small), np.linalg.norm(e - big)) for e in (a, b)]
        assert max(near) < 1e-3
        assert (np.linalg.norm(a - small) < 1e-3) != (np.linalg.norm(b - small) < 1e-3)


def test_bad_input():
    P = _two_well(0.1)
    with pytest.raises(ValueError, match="`x0`.*not a saddle|not a saddle"):
        nv.saddle_manifolds(P, [1.0, 0.0])            # a well: a stable focus
    with pytest.raises(ValueError, match="`which`"):
        nv.saddle_manifolds(P, [0, 0], which="both ways")
    with pytest.raises(ValueError, match="`bounds`"):
        nv.saddle_manifolds(P, [0, 0], bounds=((1, -1), (0, 1)))
    with pytest.raises(ValueError, match="`x0`"):
        nv.saddle_manifolds(P, [0, 0, 0])
    with pytest.raises(ValueError, match="`system`"):
        nv.saddle_manifolds(nv.Lorenz(), [0, 0, 0])
    with pytest.raises(ValueError, match="inverse"):
        nv.saddle_manifolds(nv.HenonMap(), [0.6, 0.2])
    with pytest.raises(ValueError, match="`n_iter`"):
        nv.saddle_manifolds(P, [0, 0], n_iter=0)
