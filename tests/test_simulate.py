"""simulate(): accuracy against closed forms, escape detection, input checks."""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv


def test_forced_underdamped_response_matches_eq_1_1_19():
    sdof = nv.LinearSDOF(m=1.0, c=2.0, k=100.0, F=1.0, omega=5.0)
    traj = nv.simulate(sdof, [0.01, 0.0], 10.0)
    exact = nv.forced_response(traj.t, 1.0, 2.0, 100.0, 1.0, 5.0, 0.01, 0.0)
    assert traj.status == "completed" and traj.success
    assert np.abs(traj["x"] - exact).max() < 1e-9


def test_trajectory_fields_and_layout():
    traj = nv.simulate(nv.LinearSDOF(k=4.0), [1.0, 0.0], (0.0, 2.0), n_points=11)
    assert traj.x.shape == (2, 11) and traj.t[0] == 0 and traj.t[-1] == 2
    np.testing.assert_allclose(traj["x"], np.cos(2 * traj.t), atol=1e-10)
    np.testing.assert_allclose(traj.final_state, [math.cos(4), -2 * math.sin(4)], atol=1e-10)
    assert "completed" in repr(traj)


def test_escape_to_infinity_is_reported_without_warnings():
    # x'' = x^3 from (1, 1) blows up in finite time
    blowup = nv.System(lambda t, x, p: np.array([x[1], x[0] ** 3]), ("x", "v"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        traj = nv.simulate(blowup, [1.0, 1.0], 10.0)
    assert traj.status == "escaped" and not traj.success
    assert "escaped" in traj.message
    assert traj.t[-1] < 10.0
    assert np.all(np.isfinite(traj.x))


def test_softening_duffing_escapes_past_the_saddle():
    # x'' + x - 0.1 x^3 = 0 with energy above the separatrix level 2.5
    osc = nv.ConservativeSDOF.polynomial([0.0, 1.0, 0.0, -0.1])
    traj = nv.simulate(osc, [0.0, 2.5], 50.0, max_amplitude=100.0)
    assert traj.status == "escaped"
    inside = nv.simulate(osc, [0.0, 2.0], 50.0)
    assert inside.status == "completed"
    E = inside.energy()
    assert np.ptp(E) < 1e-7 * E[0]


def test_user_terminal_event():
    def crossing(t, x):
        return x[0]
    crossing.terminal = True
    crossing.direction = -1
    traj = nv.simulate(nv.LinearSDOF(k=1.0), [1.0, 0.0], 10.0, events=crossing)
    assert traj.status == "event"
    assert traj.t_events[0][0] == pytest.approx(math.pi / 2, abs=1e-8)


@pytest.mark.parametrize("x0, match", [
    ([1.0], "2 components"), ([1.0, 2.0, 3.0], "2 components"), ([np.nan, 0.0], "finite"),
    ([[1.0, 0.0]], "1-dimensional"),
])
def test_bad_initial_state(x0, match):
    with pytest.raises(ValueError, match=match):
        nv.simulate(nv.LinearSDOF(), x0, 1.0)


@pytest.mark.parametrize("span", [0.0, -1.0, (1.0, 1.0), (0.0, 1.0, 2.0), (0.0, np.nan)])
def test_bad_time_span(span):
    with pytest.raises(ValueError, match="t_span"):
        nv.simulate(nv.LinearSDOF(), [0.0, 0.0], span)


def test_bad_tolerance_and_t_eval():
    with pytest.raises(ValueError, match="rtol"):
        nv.simulate(nv.LinearSDOF(), [0.0, 0.0], 1.0, rtol=-1.0)
    with pytest.raises(ValueError, match="t_eval"):
        nv.simulate(nv.LinearSDOF(), [0.0, 0.0], 1.0, t_eval=[0.5, 2.0])
    with pytest.raises(ValueError, match="t_eval"):
        nv.simulate(nv.LinearSDOF(), [0.0, 0.0], 1.0, t_eval=[])


def test_stiff_method_uses_jacobian():
    vdp = nv.VanDerPol(eps=50.0)
    traj = nv.simulate(vdp, [2.0, 0.0], 100.0, method="Radau", rtol=1e-6, atol=1e-9)
    assert traj.success
    # relaxation oscillation amplitude stays near 2
    assert abs(np.abs(traj["x"][traj.t > 50]).max() - 2.0) < 0.05


def test_trajectory_plots_return_artists():
    traj = nv.simulate(nv.LinearSDOF(k=4.0, c=0.2), [1.0, 0.0], 5.0)
    assert len(traj.plot(states=["x", "v"])) == 2
    assert len(traj.phase_plot()) == 1
