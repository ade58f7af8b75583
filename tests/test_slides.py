"""Every lecture has a live-lecture path (RISE slide metadata, tools/slide_path.py) of about
40 minutes by the path estimate, its checks are collapsed and off the slides, and every
assert still runs under nbval."""
import re
import sys
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
import slide_path as sp  # noqa: E402

NOTEBOOKS = sp.lecture_paths()
#: The estimated minutes (sp.path_minutes) every lecture's path must fall within: about 40
#: minutes of a 50-minute slot.
WINDOW = (30.0, 45.0)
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
    # the explorer is shown: a cell that shows a widget is on the path
    assert any(types[i] not in ("skip", "notes") for i in sp.explorer_cells(nb))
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


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:3])
def test_path_takes_about_forty_minutes(path):
    nb = nbformat.read(path, as_version=4)
    minutes = sp.path_minutes(nb)
    assert WINDOW[0] <= minutes <= WINDOW[1], \
        f"{minutes:.1f} min on the path: curate it (python tools/slide_path.py --minutes)"
    # checks and solutions never on the path, errata always, whatever the curation did
    for i, c in enumerate(nb.cells):
        if sp.is_check(c) or "solution" in c.get("metadata", {}).get("tags", []):
            assert not sp.on_path(c), f"cell {i}: a check or solution on the path"
        if c.cell_type == "markdown" and c.source.lstrip().startswith("> **Erratum"):
            assert sp.on_path(c), f"cell {i}: an erratum off the path"


def _cell(kind, source, slide_type="-"):
    make = nbformat.v4.new_markdown_cell if kind == "md" else nbformat.v4.new_code_cell
    return make(source, metadata={"slideshow": {"slide_type": slide_type}})


def test_path_minutes_of_a_synthetic_notebook():
    words = " ".join(["word"] * 237)
    nb = nbformat.v4.new_notebook(cells=[
        # 1 + 237 + 2 (inline maths and a link's text) = 240 words, one display: 2 + 1 min
        _cell("md", f"## Title\n\n{words} $a^2$ [link](x.ipynb)\n\n$$x^2 = 1$$", "slide"),
        _cell("code", "fig, ax = plt.subplots()\nax.plot([0, 1])"),         # figure: 2 min
        _cell("code", "y = np.sqrt(2)\nprint(y)"),                           # code: 0.5 min
        _cell("code", "nv.widgets.free_response_explorer()"),                 # explorer: 5 min
        _cell("md", words + " $$y$$", "notes"),                               # off the path
        _cell("code", "fig, ax = plt.subplots()", "skip"),                    # off the path
        _cell("md", "### More\n\n" + " ".join(["w"] * 119), "subslide"),      # 120 words: 1 min
    ])
    s = sp.path_summary(nb)
    assert (s["slides"], s["words"], s["equations"], s["figures"], s["explorers"], s["code"]) \
        == (2, 360, 1, 1, 1, 1)
    expected = 360 / 120 + 1 * 1.0 + 1 * 2.0 + 1 * 5.0 + 1 * 0.5
    assert sp.path_minutes(nb) == pytest.approx(expected) == pytest.approx(11.5)
    # the constants the docstring states
    assert (sp.WORDS_PER_MINUTE, sp.EQUATION_MINUTES, sp.FIGURE_MINUTES,
            sp.EXPLORER_MINUTES, sp.CODE_MINUTES) == (120, 1.0, 2.0, 5.0, 0.5)


def test_explorer_shown_by_its_bare_name():
    nb = nbformat.v4.new_notebook(cells=[
        _cell("code", "explorer = nv.widgets.a_explorer()\nfig, ax = plt.subplots()\n"
                      "explorer.draw(ax)"),                                   # a static figure
        _cell("code", "explorer"),                                            # the widget
        _cell("code", "nv.widgets.b_explorer().widget()"),
    ])
    assert sp.explorer_cells(nb) == [1, 2]
    s = sp.path_summary(nb)
    assert (s["figures"], s["explorers"]) == (1, 2)


def test_curate_shortens_a_long_path_and_keeps_the_explorer():
    text = " ".join(["word"] * 300)
    cells = [_cell("md", "# Lecture", "slide")]
    for k in range(5):
        cells += [_cell("md", f"## {k}. Section\n\n{text}", "slide"),
                  _cell("code", "fig, ax = plt.subplots()"),
                  _cell("code", "fig, ax = plt.subplots()"),
                  _cell("code", "fig, ax = plt.subplots()"),
                  _cell("md", "**Figure.** " + " ".join(["c"] * 80)),
                  _cell("code", "# NBVAL_CHECK_OUTPUT\nprint(1)")]
    cells += [_cell("md", "## Explore", "slide"), _cell("code", "nv.widgets.a_explorer()")]
    nb = nbformat.v4.new_notebook(cells=cells)
    before = sp.path_minutes(nb)
    assert before > WINDOW[1]
    sp.curate(nb)
    assert sp.path_minutes(nb) <= sp.CURATE_TARGET < before
    types = [sp.get_slide_type(c) for c in nb.cells]
    assert types.count("slide") == 7 and types[-1] == "-"           # headings, the explorer
    assert all(types[6 * k + 2] == "-" for k in range(5))           # each first figure
    assert all(types[6 * k + 5] == "notes" for k in range(5))       # the captions
    assert all(types[6 * k + 6] == "skip" for k in range(5))        # the printed checks
    assert types.count("skip") == 5 + 4                             # and four figures


def test_new_cells_get_their_slide_type_by_the_rules():
    make = nbformat.v4
    printed = make.new_code_cell("# NBVAL_CHECK_OUTPUT\nprint(f'{x:.6f}')")
    drawn = make.new_code_cell("# NBVAL_CHECK_OUTPUT\nfig, ax = plt.subplots()")
    assert sp.is_check_output(printed) and not sp.is_check_output(drawn)
    assert sp.slide_type(printed, 5) == "skip" and sp.slide_type(drawn, 5) == "-"
    long_text = make.new_markdown_cell(" ".join(["word"] * (sp.LONG_WORDS + 1)))
    assert sp.slide_type(long_text, 5) == "notes"
    assert sp.slide_type(make.new_markdown_cell("## 2. A section"), 5) == "slide"
