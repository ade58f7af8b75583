"""Every lecture has a live-lecture path (RISE slide metadata, tools/slide_path.py), its
checks are collapsed and off the slides, and every assert still runs under nbval."""
import re
import sys
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
import slide_path as sp  # noqa: E402

NOTEBOOKS = sp.lecture_paths()
NBVAL_SKIPS = {"nbval-skip", "skip-execution", "raises-exception", "nbval-ignore-output"}


def _types(nb):
    return [c.get("metadata", {}).get("slideshow", {}).get("slide_type") for c in nb.cells]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:3])
def test_lecture_has_a_slide_path(path):
    nb = nbformat.read(path, as_version=4)
    assert not sp.problems(nb), f"run python tools/slide_path.py: {sp.problems(nb)[:3]}"
    types = _types(nb)
    assert types[0] == "slide"
    assert 5 <= types.count("slide") <= 40
    # the explorer is shown: the cell that builds a widget is on the path
    shown = [c for c, t in zip(nb.cells, types) if t not in ("skip", "notes")]
    assert any(c.cell_type == "code" and ".widget()" in c.source for c in shown) or \
        any(c.cell_type == "code" and "nv.widgets." in c.source for c in shown)
    # solutions are never on the slides
    for c, t in zip(nb.cells, types):
        if "solution" in c.get("metadata", {}).get("tags", []):
            assert t == "skip"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:3])
def test_every_assert_runs_under_nbval(path):
    nb = nbformat.read(path, as_version=4)
    for i, c in enumerate(nb.cells):
        if c.cell_type == "code" and re.search(r"\bassert\b", c.source):
            tags = set(c.get("metadata", {}).get("tags", []))
            assert not tags & NBVAL_SKIPS, f"cell {i}: an assert in a cell nbval skips"
            first = c.source.lstrip().splitlines()[0] if c.source.strip() else ""
            assert not first.startswith("# NBVAL_SKIP"), f"cell {i}: NBVAL_SKIP on an assert"


def test_check_cells_are_collapsed_and_tagged():
    n = 0
    for path in NOTEBOOKS:
        for c in nbformat.read(path, as_version=4).cells:
            if sp.is_check(c):
                n += 1
                meta = c.metadata
                assert {"check", "hide-input"} <= set(meta["tags"])
                assert meta["jupyter"]["source_hidden"] is True
                assert meta["slideshow"]["slide_type"] == "skip"
    assert n > 100
