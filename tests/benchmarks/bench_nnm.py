"""Speed of the nonlinear-normal-mode backbones of lecture 38 (Kerschen et al. 2009 system).

Cases (after warm-up, median of 3):
  hb        both backbones by harmonic balance, E in [1e-3, 10] J, 9 harmonics  budget 1 s
  shooting  both backbones by shooting continuation, same range                 budget 6 s
  tongue    the 3:1 family (39 harmonics, E in [0.1, 600] J) and one half of its
            tongue by branch switching                                          budget 4 s
Printed: wall and process CPU time, points, and the largest frequency gap between shooting
and harmonic balance.  Exit code 1 when a budget is exceeded (CPU time when the load
average exceeds the number of cores).
Run: ``.venv/bin/python tests/benchmarks/bench_nnm.py``.
"""
import os
import sys

import nvlib as nv
from _timing import timed  # noqa: E402

SYS = nv.CubicTwoDOF()


def hb():
    return [nv.nnm_backbone(SYS, m, (1e-3, 10.0), method="harmonic_balance", n_harmonics=9,
                            ds_max=0.08) for m in (0, 1)]


def shooting():
    return [nv.nnm_backbone(SYS, m, (1e-3, 10.0), method="shooting", ds_max=1.0)
            for m in (0, 1)]


def tongue():
    s31 = nv.nnm_backbone(SYS, 1, (0.1, 600.0), method="harmonic_balance", n_harmonics=39,
                          period_multiple=3, ds_max=0.5)
    return nv.nnm_branch_switch(s31, side=1, energy_range=(1.0, 600.0), ds_max=0.5)


def main():
    loaded = os.getloadavg()[0] > (os.cpu_count() or 1)
    ok = True
    results = {}
    for name, f, budget in (("hb", hb, 1.0), ("shooting", shooting, 6.0), ("tongue", tongue, 4.0)):
        out, wall, cpu = timed(f)
        results[name] = out
        n = sum(b.n_points for b in out) if isinstance(out, list) else out.n_points
        t = cpu if loaded else wall
        flag = "" if t <= budget else "  OVER BUDGET"
        ok &= t <= budget
        print(f"{name:9s} points {n:4d}  wall {wall:6.3f} s  cpu {cpu:6.3f} s  budget {budget} s{flag}")
    gap = max(max(abs(a.frequency_at(E)[0] - w) for E, w in zip(b.energy[1:-1], b.frequency[1:-1]))
              for a, b in zip(results["hb"], results["shooting"]))
    print(f"largest shooting - HB frequency gap: {gap:.2e} rad/s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
