"""Lecture 35: build and redraw times of the primary-resonance explorers (budget: every
redraw < 200 ms; the dashboard only draws what was precomputed).

A redraw is ``Explorer.update`` plus ``Explorer.to_png`` (the PNG the widget shows), with
the Agg backend.  Rows: the frequency/force-response explorer moved along each slider,
and the linked dashboard with its cursor moved over the whole range on each branch
(including branches that do not exist at the cursor: the figure falls back and says so).
The budget is checked on the CPU time (the wall clock is also shown: on a shared machine
it includes the time spent waiting for a core).
Run: ``.venv/bin/python tests/benchmarks/bench_primary_resonance.py``.
"""
import os
import statistics
import time

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

import nvlib as nv  # noqa: E402

BUDGET_MS = 200.0


def redraws(explorer, settings):
    """(median, max) wall-clock ms and median CPU ms (process time: what the redraw costs
    on an idle machine, when other jobs share the cores)."""
    explorer.update()
    explorer.to_png()                                    # warm-up
    times, cpu = [], []
    for s in settings:
        t0, c0 = time.perf_counter(), time.process_time()
        explorer.update(**s)
        explorer.to_png()
        times.append(1e3 * (time.perf_counter() - t0))
        cpu.append(1e3 * (time.process_time() - c0))
    return statistics.median(times), max(times), statistics.median(cpu), max(cpu)


def main():
    rows = []
    t0 = time.perf_counter()
    ex = nv.widgets.primary_resonance_explorer()
    build = time.perf_counter() - t0
    for key, c in ex.controls.items():
        vals = np.linspace(c.min, c.max, 9)
        rows.append((f"primary_resonance: {key}", build,
                     *redraws(ex, [{key: float(v)} for v in vals])))
        build = float("nan")
    t0 = time.perf_counter()
    data = nv.figures.default_resonance_dashboard()
    dash = nv.widgets.resonance_dashboard_explorer(data=data)
    build = time.perf_counter() - t0
    lo, hi = data.Omega_range
    for branch in ("lowest", "middle", "highest"):
        rows.append((f"resonance_dashboard: Omega, {branch}", build,
                     *redraws(dash, [{"Omega": float(w), "branch": branch}
                                     for w in np.linspace(lo, hi, 15)])))
        build = float("nan")
    print(f"{'explorer / control':40s} {'build s':>8s} {'median ms':>10s} {'max ms':>8s} "
          f"{'CPU median':>11s} {'CPU max':>8s}")
    ok = True
    for name, b, med, worst, cmed, cmax in rows:
        flag = "" if cmax < BUDGET_MS else "  OVER BUDGET"
        ok &= cmax < BUDGET_MS
        print(f"{name:40s} {b:8.2f} {med:10.1f} {worst:8.1f} {cmed:11.1f} {cmax:8.1f}{flag}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
