"""The course map (lectures/index.ipynb) and the previous/next line of every lecture.

Both are generated from the lecture notebooks themselves (titles, the explorers they call)
and from ../shared/COURSE.md's list of the 42 lectures (for those not written yet), so they
cannot drift from the lectures::

    python tools/course_map.py           # rewrite lectures/index.ipynb and the nav lines
    python tools/course_map.py --check   # exit 1 if either is out of date (the test does this)

The navigation line is the last paragraph of each lecture's title cell:
``← [Lecture 22 · …](…) · [Course map](../index.ipynb) · [Lecture 24 · …](…) →``.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
LECTURES = REPO / "lectures"
INDEX = LECTURES / "index.ipynb"
NAV_START = "←"
NAV_RE = re.compile(r"\n\n(?:←|\[Course map\]).*?(?:→|\(\.\./index\.ipynb\))\s*$", re.DOTALL)

MODULES = {
    1: ("Introduction", range(1, 4)),
    2: ("Deriving nonlinear equations of motion", range(4, 11)),
    3: ("Approximate (perturbation) methods", range(11, 23)),
    4: ("Stability and bifurcation", range(23, 28)),
    5: ("Numerical techniques", range(28, 31)),
    6: ("Applications", range(31, 43)),
}

# What each lecture is about, in a line (the course plan's topics, for the map).
PLAN_TITLES = {
    1: "Linear and nonlinear systems; free vibration of the linear oscillator",
    2: "Review of linear systems", 3: "Qualitative analysis; nonlinear phenomena",
    4: "Force and moment approach, SDOF", 5: "Force and moment approach, MDOF",
    6: "d'Alembert's principle for continuous systems", 7: "Extended Hamilton's principle",
    8: "Lagrange's principle", 9: "Galerkin's method", 10: "Ordering, scaling, bookkeeping",
    11: "Straightforward expansions", 12: "Lindstedt–Poincaré",
    13: "Modified Lindstedt–Poincaré", 14: "Multiple scales, free vibration",
    15: "Multiple scales, forced vibration", 16: "Harmonic balance", 17: "Averaging",
    18: "Generalized averaging", 19: "Normal forms", 20: "Incremental harmonic balance",
    21: "Intrinsic multiple-scale harmonic balance", 22: "Higher-order multiple scales",
    23: "Stability of fixed points", 24: "Bifurcation of fixed points",
    25: "Stability of periodic response (Floquet theory)",
    26: "Limit cycles and bifurcation of periodic response",
    27: "Quasi-periodic and chaotic response", 28: "Algebraic and differential equations",
    29: "Model reduction and continuation", 30: "Poincaré sections, basins, Lyapunov exponents",
    31: "Conservative SDOF, cubic nonlinearity", 32: "Conservative SDOF, quadratic and cubic",
    33: "Non-conservative SDOF: damping laws", 34: "Negative damping: limit cycles",
    35: "Primary resonance, cubic nonlinearity", 36: "Non-resonant hard excitation",
    37: "Quadratic and cubic nonlinearity; self-sustained oscillation",
    38: "MDOF systems: nonlinear normal modes", 39: "Parametric excitation",
    40: "Parametric instability of a sandwich beam", 41: "Magneto-elastic cantilever: chaos",
    42: "Internal resonance: two-mode interaction",
}


def lectures():
    """{number: (path, title)} of the lectures that exist, title from the '# Lecture NN · …'."""
    out = {}
    for path in sorted(LECTURES.glob("m[0-9]-*/l[0-9][0-9]-*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        first = nb.cells[0].source.splitlines()[0]
        title = first.split("·", 1)[1].strip() if "·" in first else first.lstrip("# ")
        out[int(path.name[1:3])] = (path, title)
    return out


def explorers(path):
    """Names of the nv.widgets explorers a lecture calls, in order of first use."""
    cells = json.loads(path.read_text())["cells"]
    code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    seen = []
    for name in re.findall(r"\bnv\.widgets\.(\w+)_explorer\b", code):
        if name not in seen:
            seen.append(name)
    return seen


def _rel(target, source_dir):
    if target.parent == source_dir:
        return target.name
    if source_dir == LECTURES:
        return f"{target.parent.name}/{target.name}"
    return f"../{target.parent.name}/{target.name}"


def nav_line(number, lecs):
    """The previous/next line of lecture ``number``."""
    path = lecs[number][0]
    before = [k for k in lecs if k < number]
    after = [k for k in lecs if k > number]
    parts = []
    if before:
        k = before[-1]
        parts.append(f"← [Lecture {k:02d} · {lecs[k][1]}]({_rel(lecs[k][0], path.parent)})")
    parts.append("[Course map](../index.ipynb)")
    if after:
        k = after[0]
        parts.append(f"[Lecture {k:02d} · {lecs[k][1]}]({_rel(lecs[k][0], path.parent)}) →")
    return " · ".join(parts)


def with_nav(source, line):
    """The title cell's source with its navigation paragraph replaced by ``line``."""
    body = NAV_RE.sub("", source.rstrip())
    return f"{body}\n\n{line}"


def index_notebook(lecs):
    """The course map as a notebook of markdown cells."""
    cells = [nbformat.v4.new_markdown_cell(
        "# Nonlinear vibrations — course map\n\n"
        "Forty-two lectures in six modules. Open a lecture, run it top to bottom "
        "(*Run ▸ Run All Cells*) and move the sliders of its explorers. Each lecture starts "
        "with what it teaches and its prerequisites and ends with exercises whose solutions "
        "stay folded. The library behind every figure is `nvlib` (`import nvlib as nv`); "
        "the symbols follow the [notation page](notation.md), and the terms are in the "
        "[glossary](glossary.md).\n\n"
        "*This page is generated by `tools/course_map.py` from the lectures; edit them, "
        "not it.*")]
    for m, (title, numbers) in MODULES.items():
        rows = ["| Lecture | Topic | Explorers |", "| --- | --- | --- |"]
        for k in numbers:
            if k in lecs:
                path, ltitle = lecs[k]
                exps = ", ".join(f"`{e}`" for e in explorers(path)) or "—"
                rows.append(f"| [{k:02d}]({_rel(path, LECTURES)}) | {ltitle} | {exps} |")
            else:
                rows.append(f"| {k:02d} | {PLAN_TITLES[k]} *(in preparation)* | — |")
        written = sum(k in lecs for k in numbers)
        cells.append(nbformat.v4.new_markdown_cell(
            f"## Module {m} — {title}\n\n{written} of {len(numbers)} lectures written.\n\n"
            + "\n".join(rows)))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata = {"kernelspec": {"display_name": "Python 3", "language": "python",
                                  "name": "python3"},
                   "language_info": {"name": "python"}}
    for i, cell in enumerate(nb.cells):          # stable ids: regeneration is byte-identical
        cell["id"] = f"map-{i}"
    return nb


def main(argv):
    check = "--check" in argv
    lecs = lectures()
    stale = []
    for k, (path, _) in lecs.items():
        nb = nbformat.read(path, as_version=4)
        new = with_nav(nb.cells[0].source, nav_line(k, lecs))
        if new != nb.cells[0].source:
            stale.append(path.relative_to(REPO))
            if not check:
                nb.cells[0].source = new
                nbformat.write(nb, path)
    text = nbformat.writes(index_notebook(lecs)) + "\n"
    if not INDEX.exists() or INDEX.read_text() != text:
        stale.append(INDEX.relative_to(REPO))
        if not check:
            INDEX.write_text(text)
    for p in stale:
        print(("out of date: " if check else "written: ") + str(p))
    return 1 if (check and stale) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
