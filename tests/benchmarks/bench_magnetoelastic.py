"""Speed of a 300 x 300 basin of the two-well Duffing oscillator (issue 13), budget 2 s.

x'' + 0.15 x' - x + x^3 = 0.1 cos(1.4 t) on (x, v) in [-2, 2]^2 (below the Melnikov
threshold 0.147: two period-1 attractors, one per well, smooth boundary), and at
gamma = 0.25, omega = 1 (above it: two in-well orbits and a cross-well period-3 orbit,
fractal boundary).  RK4 at 100 steps per period on the compiled kernels.  Timed:

  full      ``nv.basin_of_forced`` with its defaults (every member 132 periods + run-on)
  capture   ``capture_tol=1e-3``: attractors from a ~1000-point sub-grid, then members
            retired when two successive section points are within 1e-3 of an attractor

Also reported: the unresolved share at the defaults (the known issue of issue 13 at
delta = 0.15, gamma = 0.1, omega = 1.4) and the share of labels on which the two agree.
Exit code 1 when the capture path exceeds the budget: wall time, or the process CPU time
when the load average exceeds the number of cores (other jobs then decide the wall time).
Run: ``.venv/bin/python tests/benchmarks/bench_magnetoelastic.py``.
"""
import os
import sys

import numpy as np

import nvlib as nv
from _timing import timed  # noqa: E402

BUDGET = 2.0
GRID = dict(xlim=(-2.0, 2.0), ylim=(-2.0, 2.0), n=300)


def main():
    load = os.getloadavg()[0]
    busy = load > (os.cpu_count() or 1)
    over = False
    print(f"load average {load:.1f} on {os.cpu_count()} cores")
    print(f"{'case':>26} {'path':>8} {'wall s':>7} {'cpu s':>6} {'unresolved':>10} {'agree':>7}")
    for g, w in ((0.1, 1.4), (0.25, 1.0)):
        d = nv.Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=g, omega=w)
        full, tw_f, tc_f = timed(lambda: nv.basin_of_forced(d, **GRID), repeat=1)
        fast, tw, tc = timed(lambda: nv.basin_of_forced(d, **GRID, capture_tol=1e-3))
        agree = float(np.mean(full.labels == fast.labels))
        name = f"gamma={g}, omega={w}"
        print(f"{name:>26} {'full':>8} {tw_f:7.2f} {tc_f:6.2f} {full.unresolved_fraction:10.4f}")
        print(f"{name:>26} {'capture':>8} {tw:7.2f} {tc:6.2f} {fast.unresolved_fraction:10.4f} "
              f"{agree:7.4f}")
        over |= (tc if busy else tw) > BUDGET
    print("budget", "EXCEEDED" if over else "met", f"({BUDGET} s for the capture path)")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
