"""The live-lecture path: RISE slide metadata for every lecture.

A lecture is written to be read, but taught in a 50-minute slot. This tool marks the path
an instructor presents with RISE (``jupyterlab-rise``: *View ▸ Render as slides*): the title,
what the lecture teaches, the recap, each section's narrative, key equations, key figures
and explorer, the exercises and the summary. Checks (code cells that only assert and print) are taken off the
slides, collapsed (source hidden) and tagged ``check`` and ``hide-input``; they still run,
under nbval and in the slideshow. Solutions and references are skipped.

Rules, for a cell that has no ``slideshow`` metadata yet (a hand-set ``slide_type`` is kept,
so the path can be curated):

* ``slide``: the title cell and every ``## `` heading (except References);
* ``subslide``: every ``### `` heading and an erratum block;
* ``skip``: the setup cell, solutions, references, check cells, and printed check output
  (a ``# NBVAL_CHECK_OUTPUT`` cell that draws no figure);
* ``notes``: a markdown cell of more than 150 words that is not a heading (a long
  discussion or derivation: in RISE's speaker view, off the slides);
* ``-`` (continue the current slide): everything else.

A check cell — one with ``assert`` and no drawing (``plt.``, ``.plot(``, ``.render(``,
``.widget(``, ``display(``) — is always tagged ``check``, hidden and skipped::

    python tools/slide_path.py           # add the metadata to lectures that lack it
    python tools/slide_path.py --check   # exit 1 if a lecture lacks it (the test does this)
    python tools/slide_path.py --minutes # the estimated length of every lecture's path
    python tools/slide_path.py --curate  # shorten (or lengthen) paths outside the window
    python tools/slide_path.py --minutes l28 l30   # only the lectures named

The path is meant to take about 40 minutes (:func:`path_minutes` estimates it; the test
keeps every lecture within :data:`MINUTES_WINDOW`), leaving ten minutes of a 50-minute slot
for questions. Skipped cells are not run by the slideshow: run all cells before presenting.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
LECTURES = REPO / "lectures"

DRAWS = re.compile(r"plt\.|\.plot\(|\.render\(|\.widget\(|display\(|\bfig\b|\.imshow\(")
#: A code cell that draws a figure (matplotlib), as the path estimate counts it.
FIGURE = re.compile(r"plt\.|\.plot\(|\.render\(|\bfig\b|\.imshow\(|\.draw\(")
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


def is_check_output(cell):
    """A code cell that prints check output (first line ``# NBVAL_CHECK_OUTPUT``) and draws
    no figure: its numbers are compared between runs, not presented."""
    if cell.cell_type != "code" or not cell.source.strip():
        return False
    return cell.source.lstrip().startswith("# NBVAL_CHECK_OUTPUT") and \
        not FIGURE.search(cell.source)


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
    if "solution" in _tags(cell) or is_check(cell) or is_check_output(cell):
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


# --- the length of the path -------------------------------------------------------------

#: Speaking rate for the markdown on the path (words a minute). Conversation runs at about
#: 150; a lecturer explaining technical text to a class goes slower.
WORDS_PER_MINUTE = 120
#: A displayed equation block: read out, its terms named, a question or two.
EQUATION_MINUTES = 1.0
#: A figure cell: shown, its axes and curves named, its one point made.
FIGURE_MINUTES = 2.0
#: An explorer: a live demonstration, a few slider moves with the class predicting each.
EXPLORER_MINUTES = 5.0
#: Any other code cell on the path: run, its printed result read out.
CODE_MINUTES = 0.5
#: The window (minutes) a lecture's path should fall in: about 40 minutes of a 50-minute slot.
MINUTES_WINDOW = (30.0, 45.0)

OFF_PATH = ("skip", "notes")
DISPLAY_MATH = re.compile(r"\$\$.*?\$\$|\\begin\{(equation|align|gather|multline)\*?\}.*?"
                          r"\\end\{\1\*?\}", re.S)
EXPLORER = re.compile(r"\.widget\(|\bnv\.widgets\.")
_ASSIGNED_EXPLORER = re.compile(r"^\s*(\w+)\s*=\s*nv\.widgets\.\w+\(", re.M)


def get_slide_type(cell):
    """The cell's ``slideshow.slide_type`` (``"-"`` when it has none)."""
    return cell.get("metadata", {}).get("slideshow", {}).get("slide_type", "-")


def on_path(cell):
    """True if the slideshow shows ``cell`` (its slide type is neither skip nor notes)."""
    return get_slide_type(cell) not in OFF_PATH


def spoken(markdown):
    """``(words, equations)`` of a markdown cell as it is presented.

    Display maths (``$$…$$`` or an ``equation``/``align`` environment) counts as equation
    blocks, not words; inline maths ``$…$`` as one word; a link or image as its text; HTML
    tags as nothing. A word is a token with a letter or digit in it.
    """
    equations = len(DISPLAY_MATH.findall(markdown))
    text = DISPLAY_MATH.sub(" ", markdown)
    text = re.sub(r"<[^>]+>", " ", text)
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = re.sub(r"\$[^$]+\$", " x ", text)
    return sum(1 for t in text.split() if re.search(r"\w", t)), equations


def explorer_cells(nb):
    """Indices of the code cells that show an explorer's widget.

    A cell that calls ``.widget(`` or builds ``nv.widgets.<name>(...)`` and draws nothing,
    or whose last line is the bare name of an explorer built earlier (``explorer``).
    """
    names, out = set(), []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        code = cell.source.strip()
        last = code.splitlines()[-1].strip() if code else ""
        if (EXPLORER.search(code) and not DRAWS.search(EXPLORER.sub("", code))) or \
                last in names:
            out.append(i)
        names.update(_ASSIGNED_EXPLORER.findall(code))
    return out


def path_summary(nb):
    """What is on ``nb``'s slide path, and the minutes :func:`path_minutes` gives it.

    Returns a dict: ``slides`` (cells starting a slide or subslide), ``words`` and
    ``equations`` (markdown on the path), ``figures`` (code cells that draw a figure,
    pattern ``FIGURE``), ``explorers``, ``code`` (other code cells: computations, displayed
    derivations, printed results) and ``minutes``.
    """
    explorers = set(explorer_cells(nb))
    out = dict(slides=0, words=0, equations=0, figures=0, explorers=0, code=0)
    for i, cell in enumerate(nb.cells):
        if not on_path(cell):
            continue
        out["slides"] += get_slide_type(cell) in ("slide", "subslide")
        if cell.cell_type == "markdown":
            words, equations = spoken(cell.source)
            out["words"] += words
            out["equations"] += equations
        elif cell.cell_type == "code":
            if i in explorers:
                out["explorers"] += 1
            elif FIGURE.search(cell.source):
                out["figures"] += 1
            else:
                out["code"] += 1
    out["minutes"] = (out["words"] / WORDS_PER_MINUTE + out["equations"] * EQUATION_MINUTES
                      + out["figures"] * FIGURE_MINUTES + out["explorers"] * EXPLORER_MINUTES
                      + out["code"] * CODE_MINUTES)
    return out


def path_minutes(nb):
    """Estimated minutes to present the cells on ``nb``'s slide path.

    An instructor's rule of thumb, not a measurement: the markdown on the path is spoken at
    :data:`WORDS_PER_MINUTE` (120 words a minute: slower than conversation, as technical text
    is explained, not read), each displayed equation block adds :data:`EQUATION_MINUTES`
    (1 min: read out and its terms named), each figure cell :data:`FIGURE_MINUTES` (2 min:
    shown, axes named, its point made), each explorer :data:`EXPLORER_MINUTES` (5 min: a
    live demonstration with a few slider moves) and each other code cell
    :data:`CODE_MINUTES` (30 s: run and its result read out). Cells whose slide type is
    ``skip`` or ``notes`` cost nothing. Words, equations and figures are counted by
    :func:`spoken`, :func:`explorer_cells` and the figure pattern ``FIGURE``.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A lecture notebook with slide metadata (a cell without any counts as ``-``).

    Returns
    -------
    float
        The estimated minutes; :data:`MINUTES_WINDOW` is the range a lecture should take.

    Notes
    -----
    A slide of 240 words and one displayed equation, then a figure: 2 + 1 + 2 = 5 minutes.
    """
    return path_summary(nb)["minutes"]


# --- curating the path ---------------------------------------------------------------------

#: :func:`curate` shortens a path to about this many minutes.
CURATE_TARGET = 40.0
_HEADING = re.compile(r"^\s*(#|> \*\*Erratum)")          # headings and errata stay on
_KEEP_SECTIONS = ("## What you will learn", "## Recap", "## Summary", "## Exercises")


def _section(nb):
    """The ``## `` heading each cell falls under ("" before the first)."""
    out, current = [], ""
    for cell in nb.cells:
        if cell.cell_type == "markdown" and cell.source.lstrip().startswith("## "):
            current = cell.source.lstrip().splitlines()[0]
        out.append(current)
    return out


def curate(nb, target=CURATE_TARGET, window=MINUTES_WINDOW):
    """Bring ``nb``'s path into ``window`` by moving cells off (or back onto) it.

    A first pass, to be reviewed by hand; it changes slide types only, and leaves a path
    within ``window`` alone. Over the window, it takes off, in this order and only until
    the estimate reaches ``target``: printed check output (``# NBVAL_CHECK_OUTPUT`` cells
    that draw no figure) to ``skip``; the static figure of ``## Explore`` (the live explorer
    shows it) to ``skip``; long markdown paragraphs and captions (60 words or more, not
    headings, not in What you will learn, Recap, Exercises or Summary; those without display
    maths first, longest first) to ``notes``; other code cells that draw no figure
    (derivations, timings; not the first code cell of a slide, which shows its method) to
    ``skip``; then figures on a slide that shows more than one, schematics first, keeping one
    (:func:`_secondary_figure`), to ``skip`` and their captions to ``notes``. Under the
    window, it brings speaker notes back onto the path, shortest first, then printed check
    output. Headings, errata, the explorers, checks, solutions and the exercises' code are
    never touched.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The lecture, changed in place.
    target : float
        Minutes :func:`path_minutes` should reach when the path is too long.
    window : tuple of float
        ``(low, high)``: a path within it is left alone; below ``low`` it is lengthened.

    Returns
    -------
    list of int
        The indices of the cells whose slide type changed.
    """
    changed = []
    sections = _section(nb)
    explorers = set(explorer_cells(nb))

    def move(i, kind):
        nb.cells[i].metadata.setdefault("slideshow", {})["slide_type"] = kind
        changed.append(i)

    if window[0] <= path_minutes(nb) <= window[1]:
        return changed
    if path_minutes(nb) < window[0]:
        notes = [i for i, c in enumerate(nb.cells) if get_slide_type(c) == "notes"]
        printed = [i for i, c in enumerate(nb.cells) if is_check_output(c)]
        for i in sorted(notes, key=lambda i: len(nb.cells[i].source)) + printed:
            if path_minutes(nb) >= window[0] + 2:
                break
            move(i, "-")
        return changed

    first_code, slide_start = set(), None
    for i, cell in enumerate(nb.cells):           # the first code cell shown on each slide
        if get_slide_type(cell) in ("slide", "subslide"):
            slide_start = i
        if cell.cell_type == "code" and on_path(cell) and slide_start is not None:
            first_code.add(i)
            slide_start = None
    candidates = []
    for i, cell in enumerate(nb.cells):
        if not on_path(cell) or i in explorers or i == 0:
            continue
        sec = sections[i]
        if cell.cell_type == "code" and sec.startswith("## Exercises"):
            continue
        if cell.cell_type == "code" and not FIGURE.search(cell.source):
            if is_check_output(cell):
                candidates.append((0, i, "skip"))
            elif i not in first_code:
                candidates.append((4, i, "skip"))
        elif cell.cell_type == "code" and sec.startswith("## Explore") and \
                any(j > i for j in explorers):
            candidates.append((1, i, "skip"))
        elif cell.cell_type == "markdown" and not _HEADING.match(cell.source) and \
                not sec.startswith(_KEEP_SECTIONS):
            words, equations = spoken(cell.source)
            if words >= 60:
                candidates.append((2 + (equations > 0), -words, i, "notes"))
    for item in sorted(candidates):
        if path_minutes(nb) <= target:
            break
        move(item[-2], item[-1])
    while path_minutes(nb) > target:
        figure = _secondary_figure(nb, explorers, sections)
        if figure is None:
            break
        move(figure, "skip")
        caption = nb.cells[figure + 1] if figure + 1 < len(nb.cells) else None
        if caption is not None and caption.cell_type == "markdown" and on_path(caption) \
                and not _HEADING.match(caption.source):
            move(figure + 1, "notes")
    return changed


def _secondary_figure(nb, explorers, sections):
    """The figure :func:`curate` takes off next: one on a slide that shows several.

    Each slide (or subslide) keeps one figure. On the slide with the most figures, a
    schematic goes first (a ``*schematic*`` figure or drawing code tagged ``hide-input``:
    a sketch of the system, which the board can show), else the last figure. None when
    every slide shows one figure at most.
    """
    slides, current = {}, 0
    for i, cell in enumerate(nb.cells):
        if get_slide_type(cell) in ("slide", "subslide"):
            current = i
        if cell.cell_type == "code" and on_path(cell) and i not in explorers and \
                FIGURE.search(cell.source) and \
                not sections[i].startswith(("## Explore", "## Exercises")):
            slides.setdefault(current, []).append(i)
    crowded = [figs for figs in slides.values() if len(figs) > 1]
    if not crowded:
        return None
    figs = max(crowded, key=lambda figs: (len(figs), figs[-1]))
    sketches = [i for i in figs if "schematic" in nb.cells[i].source
                or "hide-input" in _tags(nb.cells[i])]
    return (sketches or figs)[-1]


def lecture_paths():
    return sorted(LECTURES.glob("m[0-9]-*/l[0-9][0-9]-*.ipynb"))


def minutes_table(paths):
    """The table ``--minutes`` prints: one row per lecture and the min/median/max."""
    rows = ["lecture  slides  words  equations  figures  explorers  code  minutes"]
    minutes = []
    for path in paths:
        s = path_summary(nbformat.read(path, as_version=4))
        minutes.append(s["minutes"])
        rows.append(f"{path.name[:3]:7s} {s['slides']:7d} {s['words']:6d} {s['equations']:10d} "
                    f"{s['figures']:8d} {s['explorers']:10d} {s['code']:5d} {s['minutes']:8.1f}")
    minutes.sort()
    if minutes:
        rows.append(f"min {minutes[0]:.1f}, median {minutes[len(minutes) // 2]:.1f}, "
                    f"max {minutes[-1]:.1f} minutes (window {MINUTES_WINDOW[0]:g}-"
                    f"{MINUTES_WINDOW[1]:g})")
    return "\n".join(rows)


def main(argv):
    paths = [p for p in lecture_paths()
             if not [a for a in argv if not a.startswith("--")]
             or any(p.name.startswith(a) for a in argv if not a.startswith("--"))]
    if "--minutes" in argv:
        print(minutes_table(paths))
        return 0
    check = "--check" in argv
    bad = 0
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        if "--curate" in argv:
            before = path_minutes(nb)
            if not MINUTES_WINDOW[0] <= before <= MINUTES_WINDOW[1] and curate(nb):
                nbformat.write(nb, path)
                print(f"curated {path.relative_to(REPO)}: {before:.1f} -> "
                      f"{path_minutes(nb):.1f} min")
        elif check:
            for p in problems(nb):
                print(f"{path.relative_to(REPO)}: {p}")
                bad += 1
        elif mark(nb):
            nbformat.write(nb, path)
            print(f"marked: {path.relative_to(REPO)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
