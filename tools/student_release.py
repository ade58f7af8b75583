"""The student release: the lectures without the worked solutions.

An instructor hands this copy to a class (as a folder, a zip, or through nbgitpuller) so
that students try the exercises before they see the answers::

    python tools/student_release.py              # -> build/student/ and build/student.zip
    python tools/student_release.py --out DIR

Removed from every lecture: the code cells tagged ``solution`` and, in markdown cells, each
``<details><summary>Solution…</summary> … </details>`` block (replaced by a one-line note, so
the exercise keeps its place). Everything else — the course map, the notation page, the
glossary — is copied as it is. The determinism test runs the student version of each lecture
as its second run, so every released notebook is known to run and to print the same checked
numbers as the full one.
"""
from __future__ import annotations

import re
import shutil
import sys
import zipfile
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
LECTURES = REPO / "lectures"
DEFAULT_OUT = REPO / "build" / "student"

SOLUTION_TAG = "solution"
DETAILS_RE = re.compile(
    r"<details\b[^>]*>\s*<summary\b[^>]*>\s*(?:<[^>]+>\s*)*Solution.*?</details>",
    re.DOTALL | re.IGNORECASE)
WITHHELD = "*(The worked solution is not part of the student release.)*"


def is_solution_cell(cell):
    return SOLUTION_TAG in cell.get("metadata", {}).get("tags", [])


def strip(nb):
    """A copy of notebook ``nb`` without its solutions (see the module docstring)."""
    out = nbformat.from_dict(nb)            # deep copy
    cells = []
    for cell in out.cells:
        if cell.cell_type == "code" and is_solution_cell(cell):
            continue
        if cell.cell_type == "markdown" and DETAILS_RE.search(cell.source):
            cell.source = DETAILS_RE.sub(WITHHELD, cell.source)
        cells.append(cell)
    out.cells = cells
    return out


def leaks(nb):
    """Descriptions of what in ``nb`` still looks like a solution (empty when clean)."""
    found = []
    for i, cell in enumerate(nb.cells):
        if is_solution_cell(cell):
            found.append(f"cell {i}: a cell tagged 'solution'")
        if re.search(r"<summary\b[^>]*>\s*(?:<[^>]+>\s*)*Solution", cell.source, re.I):
            found.append(f"cell {i}: a Solution <details> block")
    return found


def release(out=DEFAULT_OUT, zip_path=None):
    """Write the student copy of ``lectures/`` to ``out`` (and a zip next to it)."""
    out = Path(out)
    if out.exists():
        shutil.rmtree(out)
    for src in sorted(LECTURES.rglob("*")):
        if ".ipynb_checkpoints" in src.parts or src.is_dir():
            continue
        dst = out / src.relative_to(LECTURES)
        dst.parent.mkdir(parents=True, exist_ok=True)
        if re.fullmatch(r"l\d\d-.*\.ipynb", src.name):
            nbformat.write(strip(nbformat.read(src, as_version=4)), dst)
        else:
            shutil.copy2(src, dst)
    zip_path = Path(zip_path) if zip_path else out.with_suffix(".zip")
    with zipfile.ZipFile(zip_path, "w", zipfile.ZIP_DEFLATED) as zf:
        for f in sorted(out.rglob("*")):
            if f.is_file():
                zf.write(f, Path("lectures") / f.relative_to(out))
    return out, zip_path


def main(argv):
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else DEFAULT_OUT
    folder, zf = release(out)
    n = len(list(folder.rglob("l[0-9][0-9]-*.ipynb")))
    print(f"student release: {n} lectures in {folder} and {zf}")


if __name__ == "__main__":
    main(sys.argv[1:])
