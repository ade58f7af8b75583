"""The live-lecture path: RISE slide metadata for every lecture.

A lecture is written to be read, but taught in about 50 minutes. This tool marks the path
an instructor presents with RISE (``jupyterlab-rise``: *View ▸ Render as slides*): the title,
what the lecture teaches, the recap, each section's narrative, figures and explorer, the
exercises and the summary. Checks (code cells that only assert and print) are taken off the
slides, collapsed (source hidden) and tagged ``check`` and ``hide-input``; they still run,
under nbval and in the slideshow. Solutions and references are skipped.

Rules, for a cell that has no ``slideshow`` metadata yet (a hand-set ``slide_type`` is kept,
so the path can be curated):

* ``slide``: the title cell and every ``## `` heading (except References);
* ``subslide``: every ``### `` heading and an erratum block;
* ``skip``: the setup cell, solutions, references, and check cells;
* ``notes``: a markdown cell of more than 150 words that is not a heading (a long
  discussion or derivation: in RISE's speaker view, off the slides);
* ``-`` (continue the current slide): everything else.

A check cell — one with ``assert`` and no drawing (``plt.``, ``.plot(``, ``.render(``,
``.widget(``, ``display(``) — is always tagged ``check``, hidden and skipped::

    python tools/slide_path.py           # add the metadata to lectures that lack it
    python tools/slide_path.py --check   # exit 1 if a lecture lacks it (the test does this)
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
LECTURES = REPO / "lectures"

DRAWS = re.compile(r"plt\.|\.plot\(|\.render\(|\.widget\(|display\(|\bfig\b|\.imshow\(")
SETUP = re.compile(r"^\s*import numpy as np\s*$", re.M)
#: A markdown paragraph longer than this (words, not a heading) goes to the speaker notes.
LONG_WORDS = 150


def _tags(cell):
    return cell.get("metadata", {}).get("tags", [])


def is_check(cell):
    """A code cell that checks (asserts) and draws nothing."""
    if cell.cell_type != "code" or "solution" in _tags(cell):
        return False
    code = "\n".join(l for l in cell.source.splitlines() if not l.lstrip().startswith("#"))
    return bool(re.search(r"\bassert\b", code)) and not DRAWS.search(code)


def slide_type(cell, index):
    """The slide type the rules give ``cell`` (at position ``index``)."""
    src = cell.source.lstrip()
    if cell.cell_type == "markdown":
        if index == 0:
            return "slide"
        if src.startswith("## References"):
            return "skip"
        if re.match(r"<details\b", src) and "Solution" in src[:200]:
            return "skip"
        if src.startswith("## "):
            return "slide"
        if src.startswith("### ") or src.startswith("> **Erratum"):
            return "subslide"
        if len(src.split()) > LONG_WORDS:
            return "notes"                 # a long discussion: the speaker's notes
        return "-"
    if "solution" in _tags(cell) or is_check(cell):
        return "skip"
    if SETUP.search(cell.source) and len(cell.source.splitlines()) <= 6:
        return "skip"
    return "-"


def mark(nb):
    """Add the missing slide metadata (and the check tags) to ``nb``; True if it changed."""
    changed = False
    for i, cell in enumerate(nb.cells):
        meta = cell.setdefault("metadata", {})
        if is_check(cell):
            tags = list(meta.get("tags", []))
            for t in ("check", "hide-input"):
                if t not in tags:
                    tags.append(t)
                    changed = True
            meta["tags"] = tags
            if not meta.get("jupyter", {}).get("source_hidden"):
                meta.setdefault("jupyter", {})["source_hidden"] = True
                changed = True
            if meta.get("slideshow", {}).get("slide_type") != "skip":
                meta["slideshow"] = {"slide_type": "skip"}
                changed = True
        elif "slideshow" not in meta:
            meta["slideshow"] = {"slide_type": slide_type(cell, i)}
            changed = True
    return changed


def problems(nb):
    """What is missing from ``nb``'s slide path (empty when complete)."""
    out = []
    for i, cell in enumerate(nb.cells):
        st = cell.get("metadata", {}).get("slideshow", {}).get("slide_type")
        if st is None:
            out.append(f"cell {i}: no slide_type")
        if is_check(cell) and ("check" not in _tags(cell) or st != "skip"):
            out.append(f"cell {i}: a check cell not tagged 'check' and skipped")
    return out


def lecture_paths():
    return sorted(LECTURES.glob("m[0-9]-*/l[0-9][0-9]-*.ipynb"))


def main(argv):
    check = "--check" in argv
    bad = 0
    for path in lecture_paths():
        nb = nbformat.read(path, as_version=4)
        if check:
            for p in problems(nb):
                print(f"{path.relative_to(REPO)}: {p}")
                bad += 1
        elif mark(nb):
            nbformat.write(nb, path)
            print(f"marked: {path.relative_to(REPO)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
