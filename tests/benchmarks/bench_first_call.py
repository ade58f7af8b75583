"""The first compiled analysis in a fresh Jupyter kernel, numba's start-up included (issue 11).

Each case starts a new IPython kernel (jupyter_client), runs the import cell
``import math, numpy as np, nvlib as nv`` and then the analysis cell, and reports the
wall-clock time of the analysis cell (what a student waits for), in three ways:

* ``cold``: the analysis cell right after the import cell, no warm-up;
* ``warm``: the kernel started with ``NVLIB_WARM_UP=1`` (as ``make lab`` does), the analysis
  cell run 3 s after the import cell (a reader between two cells), so numba has started in
  the background;
* ``import+cold``: the import cell and the analysis cell together (the budget's reading).

The warm case also prints what the analysis itself costs once everything is loaded (the
same cell run a second time). The generated kernels come from the on-disk cache
(``~/.cache/nvlib/kernels``), warmed by one untimed run of each case first.
Budget (issue 11): the first compiled analysis < 1 s including compilation.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_first_call.py``.
"""
import os
import statistics
import sys
import time

from jupyter_client.manager import start_new_kernel

IMPORT = "import math, numpy as np, nvlib as nv"
USER_RULE = '''
def my_rule(t, x, p):
    return (x[1], -p.d * x[1] + x[0] - x[0] ** 3)
my_system = nv.System(my_rule, ("x", "v"), {"d": 0.25}, name="MyTwoWell")
'''
CASES = {
    "basin (built-in)": ("nv.basin_of_attraction(nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0),"
                         " (-2, 2), (-2, 2), [[-1, 0], [1, 0]], n=100, t_span=30 * math.pi,"
                         " dt=math.pi / 50)"),
    "orbit diagram": ("nv.orbit_diagram(nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.3,"
                      " omega=1.2), 'gamma', np.linspace(0.2, 0.5, 100), n_transient=100,"
                      " n_record=50, steps_per_period=64)"),
    "lyapunov (Lorenz)": ("nv.lyapunov_spectrum(nv.Lorenz(), [1.0, 1.0, 1.0], 200.0, dt=0.01,"
                          " t_transient=0.0)"),
    "basin (user rule)": (USER_RULE + "nv.basin_of_attraction(my_system, (-2, 2), (-2, 2),"
                          " [[-1, 0], [1, 0]], n=100, t_span=30 * math.pi, dt=math.pi / 50)"),
}
BUDGET_S = 1.0


def _run(kc, code):
    t0 = time.perf_counter()
    reply = kc.execute_interactive(code, timeout=300, output_hook=lambda msg: None)
    elapsed = time.perf_counter() - t0
    if reply["content"]["status"] != "ok":
        raise RuntimeError(f"cell failed: {reply['content'].get('evalue')}")
    return elapsed


def one(case, warm):
    env = {k: v for k, v in os.environ.items() if k != "NVLIB_WARM_UP"}
    env["MPLBACKEND"] = "Agg"
    if warm:
        env["NVLIB_WARM_UP"] = "1"
    km, kc = start_new_kernel(kernel_name="python3", env=env)
    try:
        t_import = _run(kc, IMPORT)
        if warm:
            time.sleep(3.0)
        t_first = _run(kc, CASES[case])
        t_again = _run(kc, CASES[case])
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)
    return t_import, t_first, t_again


def main(argv):
    runs = 3
    print(f"{'case':20s} {'cold s':>7s} {'warm s':>7s} {'import+cold':>12s} {'again s':>8s}")
    worst = 0.0
    for case in CASES:
        one(case, warm=False)                        # fill the on-disk kernel cache
        cold = [one(case, warm=False) for _ in range(runs)]
        warm = [one(case, warm=True) for _ in range(runs)]
        c = statistics.median(r[1] for r in cold)
        w = statistics.median(r[1] for r in warm)
        ic = statistics.median(r[0] + r[1] for r in cold)
        again = statistics.median(r[2] for r in warm)
        worst = max(worst, w)
        flag = "" if w < BUDGET_S else "  OVER"
        print(f"{case:20s} {c:7.2f} {w:7.2f} {ic:12.2f} {again:8.3f}{flag}")
    print(f"median of {runs} kernels each; budget {BUDGET_S:.1f} s for the warm first call")
    return 0 if worst < BUDGET_S else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
