"""Redraw time of every lecture explorer with the Agg backend (budget: median < 150 ms;
the course asks for well under 200 ms; most explorers take 40-100 ms).

A redraw is what happens when a slider moves: ``Explorer.update`` (recompute and redraw
the artists) plus ``Explorer.to_png`` (render the PNG the widget shows).  Median of 15
redraws after one warm-up, each with a different control value.
Run: ``make bench`` or ``.venv/bin/python tests/benchmarks/bench_widgets.py``.
"""
import os
import statistics
import sys
import time

os.environ.setdefault("MPLBACKEND", "Agg")

import nvlib as nv  # noqa: E402
from nvlib import widgets  # noqa: E402

BUDGET_MS = 150.0

EXPLORERS = {
    "l01 free_response_explorer": widgets.free_response_explorer,
    "l02 frf_explorer": widgets.frf_explorer,
    "l02 absorber_explorer": widgets.absorber_explorer,
    "l03 energy_explorer": lambda: widgets.energy_explorer(
        nv.ConservativeSDOF.polynomial([0, 1, 0, -0.1]), (-6, 6), (-3.5, 3.5), h=1.0),
    "l03 equation_explorer": widgets.equation_explorer,
    "l04 pendulum_truncation_explorer": widgets.pendulum_truncation_explorer,
    "l05 spring_pendulum_explorer": widgets.spring_pendulum_explorer,
    "l06 stretched_beam_explorer": widgets.stretched_beam_explorer,
    "l07 action_explorer": widgets.action_explorer,
    "l08 pendulum_absorber_explorer": widgets.pendulum_absorber_explorer,
    "l09 cantilever_galerkin_explorer": widgets.cantilever_galerkin_explorer,
    "l10 ordering_explorer": widgets.ordering_explorer,
    "l28 integrator_explorer": widgets.integrator_explorer,
    "l29 response_curve_explorer": widgets.response_curve_explorer,
    "l30 basin_explorer": widgets.basin_explorer,
    "l30 poincare_explorer": widgets.poincare_explorer,
    "l21 intrinsic_hb_explorer": widgets.intrinsic_hb_explorer,
    "l17 averaging_explorer": widgets.averaging_explorer,
    "l18 generalized_averaging_explorer": widgets.generalized_averaging_explorer,
    "l11 straightforward_expansion_explorer": widgets.straightforward_expansion_explorer,
    "l12 lindstedt_poincare_explorer": widgets.lindstedt_poincare_explorer,
    "l19 hopf_normal_form_explorer": widgets.hopf_normal_form_explorer,
    "l22 higher_order_mms_explorer": widgets.higher_order_mms_explorer,
    "l16 harmonic_balance_explorer": widgets.harmonic_balance_explorer,
    "l15 forced_mms_explorer": widgets.forced_mms_explorer,
    "l13 modified_lp_explorer": widgets.modified_lp_explorer,
    "l14 multiple_scales_free_explorer": widgets.multiple_scales_free_explorer,
}


def time_redraws(explorer, n=15):
    key, control = next(iter(explorer.controls.items()))
    lo, hi = control.min, control.max
    explorer.update()
    explorer.to_png()                                    # warm-up
    times = []
    for i in range(n):
        value = lo + (hi - lo) * (0.2 + 0.6 * i / max(n - 1, 1))
        t0 = time.perf_counter()
        explorer.update(**{key: value})
        explorer.to_png()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times), 1e3 * max(times)


def main():
    worst = 0.0
    print(f"{'explorer':36s} {'median ms':>10s} {'max ms':>8s}")
    for name, make in sorted(EXPLORERS.items()):  # keys start with the lecture number
        med, mx = time_redraws(make())
        worst = max(worst, med)
        print(f"{name:36s} {med:10.1f} {mx:8.1f}")
    exp = widgets.equation_explorer()
    for key in nv.COMMON_EQUATIONS:
        exp.update(equation=key)
        med, mx = time_redraws(exp, n=5)
        worst = max(worst, med)
        print(f"{'  equation ' + key[:25]:36s} {med:10.1f} {mx:8.1f}")
    verdict = "within" if worst < BUDGET_MS else "OVER"
    print(f"slowest median redraw {worst:.1f} ms: {verdict} the {BUDGET_MS:.0f} ms budget")
    return 0 if worst < BUDGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
