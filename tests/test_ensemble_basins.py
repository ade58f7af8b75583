"""Ensemble RK4 against solve_ivp, basins classified by the attractor reached."""
import warnings

import numpy as np
import pytest

import nvlib as nv


def test_ensemble_matches_simulate_and_rk4_order():
    duff = nv.Duffing(delta=0.1, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2)
    x0 = np.array([[0.5, -1.0, 1.5], [0.0, 0.3, -0.2]])
    errs = []
    for dt in (0.02, 0.01):
        ens = nv.integrate_ensemble(duff, x0, (0.0, 10.0), dt)
        err = max(np.abs(ens.final_state[:, j] - nv.simulate(duff, x0[:, j], 10.0, rtol=1e-12,
                                                              atol=1e-13).final_state).max()
                  for j in range(3))
        errs.append(err)
    assert errs[1] < 1e-7
    order = np.log2(errs[0] / errs[1])
    assert 3.5 < order < 4.5                      # classical RK4


def test_per_member_parameters():
    lin = nv.LinearSDOF(m=1.0, k=1.0)
    k = np.array([1.0, 4.0, 9.0])
    ens = nv.integrate_ensemble(lin, np.tile([[1.0], [0.0]], 3), (0.0, 1.0), 1e-3, params={"k": k})
    np.testing.assert_allclose(ens.final_state[0], np.cos(np.sqrt(k)), atol=1e-10)


def test_sampling():
    ens = nv.integrate_ensemble(nv.LinearSDOF(), [1.0, 0.0], (0.0, 1.0), 0.01, sample_every=10)
    assert ens.x.shape == (2, 11, 1)          # (n_states, n_samples, n_members)
    np.testing.assert_allclose(ens.x[0, :, 0], np.cos(ens.t), atol=1e-8)   # k = m = 1
    np.testing.assert_allclose(ens.t, np.linspace(0, 1, 11))


def test_escaping_members_are_flagged_without_warnings():
    blow = nv.System(lambda t, x, p: np.array([x[1], x[0] ** 3]), ("x", "v"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ens = nv.integrate_ensemble(blow, [[0.0, 2.0], [0.0, 2.0]], (0.0, 5.0), 0.01)
    assert list(ens.escaped) == [False, True] and not ens.success
    assert "1 of 2" in ens.message


@pytest.mark.parametrize("kwargs, match", [
    (dict(x0=[[1.0], [0.0], [0.0]]), "rows"), (dict(x0=[np.nan, 0.0]), "finite"),
    (dict(dt=0.0), "dt"), (dict(t_span=(1.0, 1.0)), "t_span"),   # tf < t0 integrates backward
    (dict(params={"q": [1.0]}), "Unknown parameter"), (dict(params={"k": [1.0, 2.0]}), "values"),
])
def test_bad_input(kwargs, match):
    args = dict(x0=[1.0, 0.0], t_span=(0.0, 1.0), dt=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        nv.integrate_ensemble(nv.LinearSDOF(), **args)


def test_two_well_basin_is_symmetric_and_checked_by_simulate():
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    wells = [fp.x for fp in nv.find_fixed_points(duff, [[-1, 0], [1, 0]])]
    # an odd grid would contain the saddle (0, 0) itself, which stays unresolved for ever
    on_saddle = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), wells, n=41, t_span=60.0)
    assert on_saddle.labels[20, 20] == -1 and on_saddle.unresolved_fraction == 1 / 41**2
    basin = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), wells, n=40, t_span=60.0, dt=0.05)
    assert basin.unresolved_fraction == 0.0
    fr = basin.fractions
    assert abs(fr[0] - fr[1]) < 1e-12 and fr.sum() == pytest.approx(1.0)
    # point symmetry (x, v) -> (-x, -v) of the two-well oscillator swaps the basins
    np.testing.assert_array_equal(basin.labels, 1 - basin.labels[::-1, ::-1])
    rng = np.random.default_rng(1)
    for i, j in rng.integers(0, 40, size=(8, 2)):
        end = nv.simulate(duff, [basin.x[j], basin.y[i]], 60.0).final_state
        assert np.argmin([np.linalg.norm(end - w) for w in wells]) == basin.labels[i, j]


def test_basin_bad_grid():
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    with pytest.raises(ValueError, match="xlim"):
        nv.basin_of_attraction(duff, (1, -1), (-1, 1), [[1, 0]])
    with pytest.raises(ValueError, match="`n`"):
        nv.basin_of_attraction(duff, (-1, 1), (-1, 1), [[1, 0]], n=1)
    with pytest.raises(ValueError, match="attractor"):
        nv.basin_of_attraction(duff, (-1, 1), (-1, 1), [[1, 0, 0]])


def test_basin_with_an_executor_equals_serial():
    from concurrent.futures import ThreadPoolExecutor
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    args = dict(n=20, t_span=40.0, dt=0.05)
    serial = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1, 0], [1, 0]], **args)
    with ThreadPoolExecutor(2) as pool:
        parallel = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1, 0], [1, 0]],
                                          executor=pool, n_chunks=3, **args)
    np.testing.assert_array_equal(serial.labels, parallel.labels)


def test_basin_plot_colours_dims_and_sampling_checks():
    from matplotlib.colors import to_hex
    b = nv.Basin(x=np.arange(6.0), y=np.array([0.0, 1.0]), labels=np.tile(np.arange(6) - 1, (2, 1)),
                 attractors=np.zeros((5, 2)), state_names=("x", "v"))
    img = b.plot()[0]                                 # the image, then the markers
    colours = {to_hex(c) for c in img.to_rgba(img.get_array())[0]}
    assert len(colours) == 6                          # unresolved + five distinct basins
    with pytest.raises(ValueError, match="dims"):
        nv.basin_of_attraction(nv.TunedAbsorber(), (-1, 1), (-1, 1), [[0, 0, 0, 0]], dims=(0, 0))
    with pytest.raises(ValueError, match="sample_every"):
        nv.integrate_ensemble(nv.LinearSDOF(), [1.0, 0.0], (0.0, 1.0), 0.1, sample_every=1.5)


def test_hb_phase_is_the_lag_behind_the_force_for_either_sign():
    plus = nv.duffing_frequency_response(nv.Duffing(delta=0.1, beta=0.3, gamma=0.2))
    minus = nv.duffing_frequency_response(nv.Duffing(delta=0.1, beta=0.3, gamma=-0.2))
    np.testing.assert_allclose(plus.phase, minus.phase)
    assert 0 < plus.phase.min() and plus.phase.max() < np.pi
