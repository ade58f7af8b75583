"""Continuation that cannot go on says why (issue 14): each failure is constructed for real
and its status and reason are checked, with the branch computed so far kept.

* a branch running off to infinity (x' = lam - x^2 continued the wrong way): "escaped";
* a corrector whose residual has a noise floor above ``tol``: "stagnated";
* a fold that natural continuation cannot pass: "lost branch"; an arclength corrector that
  cannot get anywhere: "step too small";
* a family of limit cycles whose period grows without bound at a saddle-node on the cycle
  (closed form T = 2 pi / sqrt(mu^2 - 1)): "period_diverged"; one whose period collapses
  (T = 2 pi tau -> 0): "period_collapsed";
* a Hopf family continued towards its Hopf point, where the cycle shrinks onto the
  equilibrium (HopfLienard: Hopf at mu = 0 with T -> 2 pi): "equilibrium".
"""
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib.continuation import continuation

pytestmark = pytest.mark.timeout(60)


def test_a_branch_running_to_infinity_is_reported_as_escaped():
    # x' = lam - x^2 from the fold's upper branch towards growing lam: x = sqrt(lam) -> inf
    br = continuation(lambda u, lam: np.array([lam - u[0] ** 2]), [1.0], 1.0, direction=1,
                      ds_max=50.0, max_amplitude=1e3)
    assert not br.success and br.status == "escaped"
    assert "infinity" in br.reason and "max_amplitude" in br.reason
    assert br.lam[-1] > 1e3 and br.lam[-2] <= 1e3 and br.n_points > 10
    assert np.allclose(br.u[0], np.sqrt(br.lam), rtol=1e-8)      # the branch kept is right
    # the state itself running away, at a finite lam (a pole x = 1 / (1 - lam))
    pole = continuation(lambda u, lam: np.array([u[0] * (1.0 - lam) - 1.0]), [1.0], 0.0,
                        ds_max=20.0, max_amplitude=100.0)
    assert pole.status == "escaped" and "max |u_i|" in pole.reason
    assert 100.0 < pole.u[0, -1] and pole.lam[-1] < 1.0
    assert np.allclose(pole.u[0], 1.0 / (1.0 - pole.lam), rtol=1e-8)


def test_natural_continuation_towards_a_pole_says_the_branch_runs_off():
    pole = continuation(lambda u, lam: np.array([u[0] * (1.0 - lam) - 1.0]), [1.0], 0.0,
                        method="natural", ds_max=0.1)
    assert pole.status == "lost branch" and "runs off to infinity" in pole.reason
    assert not pole.special("fold")                 # a pole, not a fold
    assert 1.0 - 1e-3 < pole.lam[-1] < 1.0
    assert np.allclose(pole.u[0], 1.0 / (1.0 - pole.lam), rtol=1e-8)


def test_the_default_escape_threshold_is_stated_relative_to_the_start():
    br = continuation(lambda u, lam: np.array([lam - u[0] ** 2]), [1.0], 1.0, ds_max=1e4,
                      max_steps=400)
    assert br.status == "escaped" and "1e+06" in br.reason
    assert 1e6 < br.lam[-1] < 1e8


def _noisy(u, lam):
    """u = lam, with a deterministic noise floor of 1e-7 (far above tol = 1e-10) beyond lam
    = 0.5, as a residual computed by a too loose integration would have."""
    noise = (math.sin(u[0] * 12.9898e6) * 43758.5453) % 1.0 - 0.5
    return np.array([u[0] - lam + (1e-7 * noise if lam > 0.5 else 0.0)])


@pytest.mark.parametrize("method", ["arclength", "natural"])
def test_a_corrector_stagnating_on_a_noise_floor_is_reported(method):
    br = continuation(_noisy, [0.0], 0.0, lam_range=(-1.0, 1.0), method=method,
                      jac=lambda u, lam: np.array([[1.0, -1.0]]))
    assert not br.success and br.status == "stagnated"
    assert "stagnated" in br.reason and "tol" in br.reason and "noise" in br.reason
    assert 0.45 < br.lam[-1] < 0.6                              # stopped at the noise floor
    assert np.allclose(br.u[0], br.lam, atol=1e-6)             # the branch kept is right


def test_natural_continuation_at_a_fold_stays_a_lost_branch():
    # lam = x^3 - x has a fold at x = -1/sqrt(3), lam = 2/(3 sqrt(3)): natural cannot pass
    br = continuation(lambda u, lam: np.array([u[0] ** 3 - u[0] - lam]), [-1.2], -0.5,
                      method="natural", lam_range=(-1.0, 1.0))
    lam_fold = 2 / (3 * math.sqrt(3))
    assert br.status == "lost branch" and "fold" in br.reason
    assert lam_fold - 1e-3 < br.lam[-1] < lam_fold


def test_an_arclength_corrector_that_cannot_proceed_stops_with_step_too_small():
    # F is undefined beyond lam = 0.3 (NaN): no step, however small, gets past it
    def F(u, lam):
        return np.array([u[0] - lam]) if lam < 0.3 else np.array([np.nan])

    br = continuation(F, [0.0], 0.0, lam_range=(-1.0, 1.0))
    assert not br.success and br.status == "step too small"
    assert "ds_min" in br.reason and "lost" in br.reason and "not finite" in br.reason
    assert 0.3 - 1e-5 < br.lam[-1] < 0.3


def _snic(mu):
    """x' = x(1 - r^2) - y(mu - y), y' = y(1 - r^2) + x(mu - y): the unit circle is invariant
    with theta' = mu - sin(theta), a cycle of period 2 pi / sqrt(mu^2 - 1) for mu > 1 that
    ends in a saddle-node on the cycle at mu = 1 (the period grows without bound)."""
    def rule(t, x, p):
        X, Y = x
        r2 = X * X + Y * Y
        w = p.mu - Y
        return (X * (1 - r2) - Y * w, Y * (1 - r2) + X * w)
    return nv.System(rule, ("x", "y"), {"mu": mu})


def test_a_period_growing_without_bound_is_reported_as_period_diverged():
    T0 = 2 * np.pi / math.sqrt(1.2 ** 2 - 1)
    br = nv.continue_limit_cycles(_snic(1.2), "mu", [1.0, 0.0], (0.5, 3.0), period_guess=T0,
                                  phase_index="y", direction=-1, ds=1.0, ds_max=8.0,
                                  period_range=(1.0, 25.0), rtol=1e-6, atol=1e-8)
    assert not br.success and br.status == "period_diverged"
    assert "homoclinic" in br.reason and "25 s" in br.reason
    T, mu = br.u[-1], br.lam
    assert T[-1] > 25.0 and T[-2] <= 25.0 and 1.0 < mu[-1] < 1.05
    # the branch kept is the closed form
    assert np.allclose(T, 2 * np.pi / np.sqrt(mu ** 2 - 1), rtol=1e-4)


def test_a_period_collapsing_towards_zero_is_reported_as_period_collapsed():
    # the unit circle traversed at angular speed 1 / tau: T = 2 pi tau -> 0 as tau -> 0
    def rule(t, x, p):
        X, Y = x
        g = 1 - X * X - Y * Y
        return (X * g - Y / p.tau, Y * g + X / p.tau)

    fast = nv.System(rule, ("x", "y"), {"tau": 0.5})
    br = nv.continue_limit_cycles(fast, "tau", [1.0, 0.0], (1e-3, 2.0), period_guess=np.pi,
                                  phase_index="y", direction=-1, ds=0.05, ds_max=0.5,
                                  period_range=(0.1, 20.0), rtol=1e-7, atol=1e-9)
    assert not br.success and br.status == "period_collapsed"
    assert "collapse" in br.reason and "0.1 s" in br.reason
    assert br.u[-1, -1] < 0.1 <= br.u[-1, -2]
    assert np.allclose(br.u[-1], 2 * np.pi * br.lam, rtol=1e-6)       # T = 2 pi tau


def test_a_hopf_family_shrinking_onto_its_equilibrium_is_reported():
    # HopfLienard (c = -1): cycles of radius r^2 = -1 + sqrt(1 + 8 mu), Hopf at mu = 0, T -> 2 pi
    r = math.sqrt(-1 + math.sqrt(1 + 8 * 0.2))
    br = nv.continue_limit_cycles(nv.HopfLienard(mu=0.2, c=-1.0), "mu", [-r, 0.0], (-0.5, 0.5),
                                  period_guess=6.3, phase_index="y", direction=-1,
                                  rtol=1e-8, atol=1e-10)
    assert not br.success and br.status == "equilibrium"
    assert "Hopf" in br.reason and "equilibrium" in br.reason
    mu_h = float(br.reason.split("near mu = ")[1].split()[0])
    assert abs(mu_h) < 5e-3
    assert abs(br.u[-1, -1] - 2 * np.pi) < 1e-2
    assert br.lam.min() < 1e-2 and br.lam.max() == pytest.approx(0.2)


def test_a_period_range_that_excludes_the_guess_is_refused():
    with pytest.raises(ValueError, match="`period_range`"):
        nv.continue_limit_cycles(nv.VanDerPol(eps=1.0), "eps", [2.0, 0.0], (1.0, 1.2),
                                 period_guess=6.6, phase_index="v", period_range=(7.0, 20.0))


def test_a_failed_end_of_a_cycle_branch_is_explained():
    """When the corrector gives up (step too small) instead of crossing a limit, the last
    points say why: closed-form points of the saddle-node-on-the-cycle family (T -> inf at
    mu = 1) and of a Hopf family whose cycle has shrunk to 1e-4 of its start."""
    import sys
    monitor_cls = sys.modules["nvlib.continuation"]._CycleMonitor
    mu = np.array([1.2, 1.05, 1.01, 1.002])
    T = 2 * np.pi / np.sqrt(mu ** 2 - 1)
    ys = [np.array([1.0, 0.0, T_, mu_]) for T_, mu_ in zip(T, mu)]
    m = monitor_cls(_snic(1.2), "mu", 2, T[0], (T[0] / 100, 100 * T[0]), 1.0)
    status, reason = m.explain(ys, "step too small", "the step fell below ds_min.")
    assert status == "period_diverged" and "without bound" in reason and "ds_min" in reason
    # the same points with a period that stays bounded are left as they were
    flat = [np.array([1.0, 0.0, 10.0 + 0.1 * k, 1.2 - 0.05 * k]) for k in range(4)]
    assert m.explain(flat, "step too small", "r") == ("step too small", "r")
    hl = nv.HopfLienard(mu=0.2, c=-1.0)
    m = monitor_cls(hl, "mu", 2, 6.3, (0.063, 630.0), 0.78)
    tiny = [np.array([-1e-4, 0.0, 2 * np.pi, 1e-8])]
    status, reason = m.explain(tiny, "step too small", "r")
    assert status == "equilibrium" and "Hopf" in reason


def test_switch_branch_that_cannot_leave_the_old_branch_reports_failed():
    # period doubling of the two-well Duffing orbit at gamma ~ 0.2656; h = 3 is far beyond
    # the reach of the new branch's corrector
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    br = nv.continue_periodic_orbits(duff, "gamma", [1.1, 0.4], (0.2, 0.28), ds=0.02,
                                     ds_max=0.05)
    (pd,) = br.special("period doubling")
    far = nv.switch_branch(duff, br, pd, h=3.0)
    assert not far.success and far.status == "failed" and far.n_points == 0
    assert "h = 3" in far.reason and "smaller h" in far.reason
    assert far.problem["period_multiple"] == 2
