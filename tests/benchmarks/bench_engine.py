"""Speed of the numerical engine against the issue's budgets and a plain solve_ivp loop.

Cases (after warm-up, this machine):
  basin       unforced two-well Duffing x'' + 0.25x' - x + x^3 = 0, 200x200 initial
              conditions in [-2, 2]^2, 50 periods of T = 2 pi at dt = T/100     budget 0.5 s
  orbit       x'' + 0.3x' - x + x^3 = gamma cos 1.2t, 400 gammas in [0.2, 0.5], 200
              transient + 100 recorded periods at 100 steps a period             budget 0.1 s
  lyapunov    Lorenz spectrum over T = 1000 (dt = 0.01)                          budget 0.05 s
  tongues     Arnold tongues of x'' - 0.5(1 - x^2)x' + x = F cos(Omega t), 100 x 100
              (Omega, F) in [0.3, 2.7] x [0, 1.5], 60 transient + 120 recorded forcing
              periods at 32 RK4 steps a period, two threads                      budget 10 s
  first call  each analysis in a fresh process, compilation included             budget 2 s
              (plus the case's own budget for the heavy tongue chart)
The solve_ivp reference integrates a sample of the same trajectories one by one (RK45,
rtol 1e-6) and extrapolates to the full count.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_engine.py``.
"""
import math
import statistics
import subprocess
import sys
import time

import numpy as np

import nvlib as nv
import nvlib._fast

CASES = {
    "basin": ("nv.basin_of_attraction(nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0), (-2, 2), (-2, 2),"
              " [[-1, 0], [1, 0]], n=200, t_span=50 * 2 * math.pi, dt=2 * math.pi / 100)", 0.5),
    "orbit": ("nv.orbit_diagram(nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2),"
              " 'gamma', np.linspace(0.2, 0.5, 400), n_transient=200, n_record=100,"
              " steps_per_period=100)", 0.1),
    "lyapunov": ("nv.lyapunov_spectrum(nv.Lorenz(), [1.0, 1.0, 1.0], 1000.0, dt=0.01,"
                 " t_transient=0.0)", 0.05),
    "tongues": ("nv.arnold_tongues(nv.ForcedVanDerPol(eps=0.5), ('Omega', 'F'),"
                " (np.linspace(0.3, 2.7, 100), np.linspace(0.0, 1.5, 100)), n_transient=60,"
                " n_record=120, steps_per_period=32,"
                " executor=__import__('concurrent.futures').futures.ThreadPoolExecutor(2))", 10.0),
}


def timed(expr, repeat=5):
    env = {"nv": nv, "np": np, "math": math}
    eval(expr, env)                                              # warm-up / compile
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        eval(expr, env)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def first_call(expr):
    code = ("import time, math, numpy as np; t0 = time.perf_counter(); import nvlib as nv; "
            f"r = {expr}; print(time.perf_counter() - t0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def solve_ivp_reference():
    from scipy.integrate import solve_ivp
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    xs = np.linspace(-2, 2, 200)
    sample = [(x, v) for x in xs[::40] for v in xs[::40]]
    t0 = time.perf_counter()
    for x0 in sample:
        solve_ivp(lambda t, y: duff.rule(t, y, duff.p), (0, 100 * math.pi), x0, rtol=1e-6)
    basin = (time.perf_counter() - t0) / len(sample) * 200 * 200
    lor = nv.Lorenz()
    t0 = time.perf_counter()
    nv.simulate(lor, [1.0, 1.0, 1.0], 100.0, rtol=1e-6, atol=1e-9)
    lorenz_100 = time.perf_counter() - t0
    return basin, lorenz_100


def main():
    ok = True
    print(f"numba backend: {nv._fast.numba_available()}")
    print(f"{'case':10s} {'median s':>9s} {'budget':>7s} {'first call s':>13s}")
    results = {}
    for name, (expr, budget) in CASES.items():
        med = timed(expr)
        first = first_call(expr)
        results[name] = med
        flag = "" if (med <= budget and first <= 2.0 + (budget if budget > 1 else 0)) else "  OVER"
        ok &= not flag
        print(f"{name:10s} {med:9.3f} {budget:7.2f} {first:13.2f}{flag}")
    basin_ref, lorenz_100 = solve_ivp_reference()
    print(f"solve_ivp loop, basin (extrapolated): {basin_ref:.0f} s -> speed-up "
          f"{basin_ref / results['basin']:.0f}x")
    print(f"solve_ivp Lorenz trajectory alone, T = 100: {lorenz_100:.3f} s (no tangent vectors)")
    try:
        import pynamicalsys  # noqa: F401
        print("pynamicalsys is installed: compare by hand (not a dependency)")
    except ImportError:
        print("pynamicalsys not installed: peer comparison skipped")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
