"""Speed of harmonic balance with stability (issue 11), and the Python peers side by side.

Cases (after warm-up, median of 3, this machine):
  duffing   x'' + 0.1x' + x + 0.3x^3 = 0.2 cos(W t), W in [0.8, 2], 7 harmonics, Hill
            stability, about 200 points                                         budget 1 s
  chain     2-DOF chain, cubic spring to ground, both resonances (W in [0.3, 2.4]), 5
            harmonics, Hill stability, about 300 points                         budget 2 s
Peers: pyHarm (``pip install pyharm-os``), ``harmonicbalance`` and ``mousai`` are looked
for and skipped when not installed (they are not test dependencies); the side-by-side run
on the same Duffing response (time, folds, peak) still needs an adapter per peer.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_harmonic_balance.py``.
Exit code 1 when a budget is exceeded: wall time, or the process CPU time when the load
average exceeds the number of cores (other jobs then decide the wall time).
"""
import importlib.util
import os
import statistics
import sys
import time

import numpy as np

import nvlib as nv

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=0.8)
CHAIN = nv.ForcedMDOF.chain([1, 1], [1, 1], [0.02, 0.02], cubic=[0.5, 0], forcing=[0.1, 0],
                            Omega=0.3)


def timed(f, repeat=3):
    """(result, median wall time, median process CPU time) after one warm-up."""
    f()
    out, wall, cpu = None, [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = f()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return out, statistics.median(wall), statistics.median(cpu)


def cases():
    yield ("duffing", 1.0, lambda: nv.harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=7,
                                                                ds_max=0.025))
    yield ("chain", 2.0, lambda: nv.harmonic_balance_response(CHAIN, (0.3, 2.4), n_harmonics=5,
                                                              ds_max=0.065))


def peers():
    """Which peers are importable.  No adapter is written yet: a peer that is installed is
    listed, not run (the comparison of time, folds and peak is left to do)."""
    rows = []
    for mod, label in (("pyHarm", "pyHarm (pyharm-os)"), ("harmonicbalance", "harmonicbalance"),
                       ("mousai", "mousai")):
        found = importlib.util.find_spec(mod) is not None
        rows.append((label, "installed (no adapter yet)" if found else "not installed: skipped"))
    return rows


def main():
    ok = True
    load = os.getloadavg()[0]
    busy = load > (os.cpu_count() or 1)
    print(f"load average {load:.2f} on {os.cpu_count()} cores"
          + (": machine busy, budgets checked on the process CPU time" if busy else ""))
    for name, budget, f in cases():
        fr, wall, cpu = timed(f)
        t = cpu if busy else wall
        folds = ", ".join(f"{sp.value:.6f}" for sp in sorted(fr.special("fold"),
                                                             key=lambda sp: sp.value))
        flag = "ok" if t < budget else "OVER BUDGET"
        print(f"{name:8s} {fr.n_points:4d} points  wall {wall:6.3f} s  cpu {cpu:6.3f} s  "
              f"(budget {budget:.1f} s, {flag})  folds [{folds}]")
        ok &= t < budget
    ref, wall, cpu = timed(lambda: nv.harmonic_balance_response(DUFF, (0.8, 2.0),
                                                               n_harmonics=5, ds_max=0.03))
    print(f"nvlib    5 harmonics, {ref.n_points} points, wall {wall:.3f} s, cpu {cpu:.3f} s "
          "with Hill stability")
    for label, text in peers():
        print(f"  {label:16s} {text}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
