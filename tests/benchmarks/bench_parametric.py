"""Speed of the parametric-excitation charts (lecture 39) against the issue's budget.

Cases (after warm-up, this machine):
  floquet   Ince-Strutt chart of y'' + (a - 2q cos 2t) y = 0 by Floquet, 200 x 200 (a, q)
            in [-5, 25] x [0, 25]: the monodromy of all 40 000 points in one compiled RK4
            ensemble (two members per point, steps chosen from the fastest frequency)
                                                                          budget 5 s
  hill      the same chart by Hill's determinant (no integration)       budget 5 s
  first     the Floquet chart in a fresh process, import and kernel load included
                                                                          budget 5 s + 2 s
The two charts must classify at least 99.9 % of the points alike.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_parametric.py``.
"""
import statistics
import subprocess
import sys
import time

import numpy as np

import nvlib as nv

GRID = "np.linspace(-5, 25, 200), np.linspace(0, 25, 200)"
CASES = {
    "floquet": (f"nv.ince_strutt_chart({GRID}, method='floquet')", 5.0),
    "hill": (f"nv.ince_strutt_chart({GRID}, method='hill')", 5.0),
}


def timed(expr, repeat=3):
    env = {"nv": nv, "np": np}
    out = eval(expr, env)                                        # warm-up / compile
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        eval(expr, env)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def first_call(expr):
    code = ("import time, numpy as np; t0 = time.perf_counter(); import nvlib as nv; "
            f"r = {expr}; print(time.perf_counter() - t0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main():
    ok = True
    print(f"{'case':10s} {'median s':>9s} {'budget':>7s}")
    charts = {}
    for name, (expr, budget) in CASES.items():
        med, charts[name] = timed(expr)
        flag = "" if med <= budget else "  OVER"
        ok &= not flag
        print(f"{name:10s} {med:9.3f} {budget:7.2f}{flag}")
    first = first_call(CASES["floquet"][0])
    flag = "" if first <= 7.0 else "  OVER"
    ok &= not flag
    print(f"{'first':10s} {first:9.3f} {7.0:7.2f}{flag}")
    agree = charts["floquet"].agreement(charts["hill"])
    print(f"agreement Floquet / Hill: {agree:.5f}")
    ok &= agree >= 0.999
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
