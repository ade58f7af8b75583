"""The early-capture path of basin_of_forced (capture_tol) against the full method."""
import numpy as np
import pytest

import nvlib as nv


def two_well(**kw):
    p = dict(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.1, omega=1.4)
    p.update(kw)
    return nv.Duffing(**p)


def test_capture_agrees_with_the_full_method_on_a_smooth_boundary():
    d = two_well()                                         # gamma < gamma_c = 0.147
    full = nv.basin_of_forced(d, (-2, 2), (-2, 2), n=60)
    fast = nv.basin_of_forced(d, (-2, 2), (-2, 2), n=60, capture_tol=1e-3)
    assert fast.unresolved_fraction == 0.0 and fast.success
    assert np.array_equal(full.labels, fast.labels)
    assert np.allclose(np.array(full.attractor_points), np.array(fast.attractor_points), atol=1e-6)
    # symmetric system: the two wells' basins are images under (x, v) -> (-x, -v)
    assert abs(fast.fractions[0] - fast.fractions[1]) < 0.05
    assert "early capture" in fast.message


def test_capture_keeps_given_attractors_and_finds_a_period_three_orbit():
    d = two_well(gamma=0.25, omega=1.0)
    full = nv.basin_of_forced(d, (-2, 2), (-2, 2), n=30)
    assert sorted(full.periods.tolist()) == [1, 1, 3]
    given = [full.attractor_points[2]]                       # the period-3 orbit first
    fast = nv.basin_of_forced(d, (-2, 2), (-2, 2), n=30, capture_tol=1e-3, attractors=given)
    assert fast.periods.tolist() == [3, 1, 1]
    assert np.allclose(fast.attractor_points[0], full.attractor_points[2], atol=1e-6)


def test_capture_leaves_chaotic_members_aperiodic():
    d = two_well(gamma=0.3, omega=1.0)                       # Moon's strange attractor
    opts = dict(n=8, n_transient=40, n_record=20)
    full = nv.basin_of_forced(d, (-1.5, 1.5), (-1, 1), **opts)
    b = nv.basin_of_forced(d, (-1.5, 1.5), (-1, 1), capture_tol=1e-3, **opts)
    assert b.unresolved_fraction > 0.8 and not b.success        # a small in-well orbit too
    assert b.unresolved_fraction == full.unresolved_fraction


def test_bad_capture_tol():
    with pytest.raises(ValueError, match="`capture_tol`"):
        nv.basin_of_forced(two_well(), (-2, 2), (-2, 2), n=4, capture_tol=0.0)


@pytest.mark.parametrize("lim", [(-2.0, 2.0), (-3.0, 3.0)])
def test_defaults_resolve_every_cell_at_the_reported_parameters(lim):
    # issue 13 reported unresolved cells at delta = 0.15, gamma = 0.1, omega = 1.4 with the
    # default tolerance; the run-on of unsettled members resolves all of them
    b = nv.basin_of_forced(two_well(), lim, lim, n=60)
    assert b.unresolved_fraction == 0.0 and b.periods.tolist() == [1, 1]
    assert abs(b.fractions[0] - 0.5) < 0.03                   # one in-well orbit per well
    assert b.attractors[0][0] * b.attractors[1][0] < 0
