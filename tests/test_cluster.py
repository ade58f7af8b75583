"""Heavy sweeps run on a dask.distributed cluster as on a local pool (issue 15).

``executor=`` takes anything with ``submit(fn, *args) -> future`` and ``future.result()``:
a ``concurrent.futures`` pool, or a ``dask.distributed.Client`` (a class server or a cluster).
Checked here against a ``LocalCluster`` in worker processes (so the work is pickled and sent,
as to remote machines): the results equal the serial ones exactly.
"""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import nvlib as nv

distributed = pytest.importorskip("distributed")
pytestmark = pytest.mark.timeout(240)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def _energy(v):                        # module level: picklable for the worker processes
    return float(nv.simulate(nv.Duffing(delta=0.1, gamma=0.3, omega=v), [0.1, 0.0],
                             30.0).x[0, -1])


def test_map_parameters_on_a_cluster_equals_serial(client):
    values = [0.8, 1.0, 1.2, 1.4]
    serial = nv.map_parameters(_energy, values)
    assert nv.map_parameters(_energy, values, executor=client) == serial
    with ThreadPoolExecutor(2) as pool:
        assert nv.map_parameters(_energy, values, executor=pool) == serial


def test_orbit_diagram_on_a_cluster_equals_serial(client):
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2)
    gammas = np.linspace(0.26, 0.30, 6)
    kw = dict(n_transient=30, n_record=8, steps_per_period=40)
    serial = nv.orbit_diagram(duff, "gamma", gammas, [1.0, 0.0], **kw)
    remote = nv.orbit_diagram(duff, "gamma", gammas, [1.0, 0.0], executor=client, **kw)
    assert np.array_equal(serial.points, remote.points, equal_nan=True)


def test_basin_on_a_cluster_equals_serial(client):
    two_well = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    wells = [[1.0, 0.0], [-1.0, 0.0]]
    kw = dict(n=24, t_span=40.0, n_chunks=4)
    serial = nv.basin_of_attraction(two_well, (-2, 2), (-2, 2), wells, **kw)
    remote = nv.basin_of_attraction(two_well, (-2, 2), (-2, 2), wells, executor=client, **kw)
    assert np.array_equal(serial.labels, remote.labels)
    assert set(np.unique(serial.labels)) >= {0, 1}
