"""Speed of lecture 42's pieces (internal resonance of the tuned cantilever).

Cases (median of 3 after a warm-up, except the first-call derivation):
  derivation   the engine's symbolic 1:3 slow flow, in a fresh process         budget 8 s
  roots        the 8 x 8 attached-mass characteristic equation, two roots       budget 0.02 s
  model        two-mode Galerkin model with the mass inside the span           budget 0.3 s
  response     frequency response of both modes by continuation                budget 3 s
  redraw       internal_resonance_explorer / mass_position_explorer redraws    budget 0.2 s
Run: ``.venv/bin/python tests/benchmarks/bench_internal_resonance.py``.
"""
import statistics
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import nvlib as nv  # noqa: E402

A_IN = 0.19379647578036616


def timed(fn, repeat=3):
    fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def main():
    code = ("import time; t0 = time.perf_counter(); "
            "from nvlib.perturbation.internal_resonance import _derivation; _derivation(); "
            "print(time.perf_counter() - t0)")
    first = float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                 check=True).stdout.split()[-1])
    beam = nv.reduce_inextensible_cantilever(2, mass_ratio=8.0, mass_position=A_IN)
    ir = beam.internal_resonance(0.001, -0.003 * beam.participation)
    ir_exp = nv.widgets.internal_resonance_explorer()
    mp_exp = nv.widgets.mass_position_explorer()
    rows = [
        ("derivation", first, 8.0),
        ("roots", timed(lambda: nv.attached_mass_roots(2, mass_ratio=8.0, position=A_IN)), 0.02),
        ("model", timed(lambda: nv.reduce_inextensible_cantilever(
            2, mass_ratio=8.0, mass_position=A_IN)), 0.3),
        ("response", timed(lambda: ir.frequency_response((-0.08, 0.12)), 1), 3.0),
        ("redraw ir", timed(lambda: ir_exp.update(a0=0.12, sigma=0.03, sigma2=-0.03)), 0.2),
        ("redraw mass", timed(lambda: mp_exp.update(position=0.4)), 0.2),
    ]
    for name, t, budget in rows:
        print(f"{name:12s} {t:8.3f} s   budget {budget:g} s   {'ok' if t <= budget else 'SLOW'}")


if __name__ == "__main__":
    main()
