"""Wall-clock execution time and kernel memory of every lecture notebook (budget: < 20 s
each on 2 cores).

Each notebook is executed once with nbclient in a fresh kernel, the way nbval and the
book run it, and timed in wall-clock and in the kernel's CPU time (on a loaded machine the
CPU time is the fairer figure).  The kernel's peak resident memory after the lecture
(``ru_maxrss``) is what one student's kernel needs on a class server: the largest is
reported, and the README's "Teaching with JupyterHub" turns it into a class's memory.  Run: ``make bench`` or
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


CPU_PROBE = ("import time as _t, resource as _r; "
             "print(_t.process_time(), _r.getrusage(_r.RUSAGE_SELF).ru_maxrss)")


def run(path):
    """(wall s, kernel CPU s, kernel peak memory MiB) of one execution."""
    nb = nbformat.read(path, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(CPU_PROBE))
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    t0 = time.perf_counter()
    client.execute()
    wall = time.perf_counter() - t0
    out = nb.cells[-1].outputs
    cpu, rss = (float(v) for v in out[0]["text"].split()) if out and "text" in out[0] else (
        float("nan"), float("nan"))
    return wall, cpu, rss / 1024.0                  # ru_maxrss is in KiB on Linux


def main(prefixes=()):
    paths = sorted((ROOT / "lectures").rglob("l[0-9][0-9]-*.ipynb"))
    paths = [p for p in paths if ".ipynb_checkpoints" not in p.parts
             and (not prefixes or p.name.startswith(tuple(prefixes)))]
    worst, biggest = 0.0, (0.0, "")
    for path in paths:
        seconds, cpu, mib = run(path)
        worst = max(worst, seconds)
        biggest = max(biggest, (mib, path.name))
        flag = "" if seconds < BUDGET_S else "  OVER BUDGET"
        print(f"{path.relative_to(ROOT)}: {seconds:6.1f} s wall, {cpu:6.1f} s kernel CPU, "
              f"{mib:6.0f} MiB kernel peak{flag}")
    print(f"slowest notebook {worst:.1f} s (budget {BUDGET_S:.0f} s); largest kernel "
          f"{biggest[0]:.0f} MiB ({biggest[1]})")
    return 0 if worst < BUDGET_S else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
