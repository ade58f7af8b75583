"""Wall-clock execution time of every lecture notebook (budget: < 20 s each on 2 cores).

Each notebook is executed once with nbclient in a fresh kernel, the way nbval and the
book run it, and timed in wall-clock and in the kernel's CPU time (on a loaded machine the
CPU time is the fairer figure).  Run: ``make bench`` or
``.venv/bin/python tests/benchmarks/bench_notebooks.py [l25 l26 ...]`` (only the lectures
whose file names start with the given prefixes).
"""
import pathlib
import sys
import time

import nbformat
from nbclient import NotebookClient

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUDGET_S = 20.0


CPU_PROBE = "import time as _t; print(_t.process_time())"


def run(path):
    """(wall s, kernel CPU s) of one execution."""
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(CPU_PROBE))
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    t0 = time.perf_counter()
    client.execute()
    wall = time.perf_counter() - t0
    out = nb.cells[-1].outputs
    cpu = float(out[0]["text"]) if out and "text" in out[0] else float("nan")
    return wall, cpu


def main(prefixes=()):
    paths = sorted((ROOT / "lectures").rglob("l[0-9][0-9]-*.ipynb"))
    paths = [p for p in paths if ".ipynb_checkpoints" not in p.parts
             and (not prefixes or p.name.startswith(tuple(prefixes)))]
    worst = 0.0
    for path in paths:
        seconds, cpu = run(path)
        worst = max(worst, seconds)
        flag = "" if seconds < BUDGET_S else "  OVER BUDGET"
        print(f"{path.relative_to(ROOT)}: {seconds:6.1f} s wall, {cpu:6.1f} s kernel CPU{flag}")
    print(f"slowest notebook {worst:.1f} s (budget {BUDGET_S:.0f} s)")
    return 0 if worst < BUDGET_S else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
