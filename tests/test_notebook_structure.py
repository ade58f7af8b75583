"""Every lecture notebook follows the course layout and is committed clean.

Checked for each ``lectures/m<d>-<slug>/l<NN>-<slug>.ipynb``, without executing it:

(a) file name and folder (module digit consistent with the lecture number);
(b) first cell: ``# Lecture NN`` and a title;
(c) ``## What you will learn``, ``## Exercises``, ``## Summary``, ``## References`` in order;
(d) at least one ``assert`` in a code cell;
(e) at least one widget (``nv.widgets.`` / ``nvlib.widgets`` / ``ipywidgets``);
(f) a ``<details><summary>Solution…`` block after ``## Exercises``;
(g) no stored outputs or execution counts;
(h) no machine-specific or bulky metadata (no widget state);
(i) valid nbformat;
and, for the book, that every lecture is listed in ``book/_toc.yml``.

Set ``NVLIB_LECTURES_DIR`` to check another folder laid out like ``lectures/``.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
LECTURES = Path(os.environ.get("NVLIB_LECTURES_DIR", REPO / "lectures")).resolve()
BOOK_TOC = REPO / "book" / "_toc.yml"

NOTEBOOKS = sorted(
    p for p in LECTURES.glob("**/l[0-9][0-9]-*.ipynb") if ".ipynb_checkpoints" not in p.parts
)

# Course-wide lecture numbers of each module (COURSE.md).
MODULE_LECTURES = {
    1: range(1, 4),
    2: range(4, 11),
    3: range(11, 23),
    4: range(23, 28),
    5: range(28, 31),
    6: range(31, 43),
}
SLUG = r"[a-z0-9]+(?:-[a-z0-9]+)*"
FOLDER_RE = re.compile(rf"m(?P<module>\d)-{SLUG}")
FILE_RE = re.compile(rf"l(?P<nn>\d\d)-{SLUG}\.ipynb")
TITLE_RE = re.compile(r"#[ \t]+Lecture[ \t]+(?P<nn>\d\d)(?![0-9])(?P<rest>.*)")
REQUIRED_HEADINGS = ("What you will learn", "Exercises", "Summary", "References")
SOLUTION_RE = re.compile(
    r"<details\b[^>]*>.*?<summary\b[^>]*>\s*(?:<[^>]+>\s*)*Solution", re.DOTALL
)
WIDGET_RE = re.compile(r"\bnv\.widgets\.|\bnvlib\.widgets\b|\bipywidgets\b")
ASSERT_RE = re.compile(r"\bassert")
NOTEBOOK_METADATA_KEYS = {"kernelspec", "language_info"}
CELL_METADATA_KEYS = {"tags", "jupyter", "editable", "deletable", "collapsed", "slideshow"}
CELL_JUPYTER_KEYS = {"source_hidden", "outputs_hidden"}


def _rel(path: Path) -> str:
    try:
        return path.relative_to(LECTURES.parent).as_posix()
    except ValueError:
        return path.as_posix()


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _load(path: Path) -> dict:
    """The notebook as stored (plain JSON, nothing normalised)."""
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _code_without_comments(cell) -> str:
    return "\n".join(
        line for line in _source(cell).splitlines() if not line.lstrip().startswith("#")
    )


def _heading_positions(nb: dict) -> dict[str, tuple[int, int]]:
    """First (cell index, line index) of each required level-2 heading."""
    found: dict[str, tuple[int, int]] = {}
    for ci, cell in enumerate(nb["cells"]):
        if cell.get("cell_type") != "markdown":
            continue
        for li, line in enumerate(_source(cell).splitlines()):
            for name in REQUIRED_HEADINGS:
                if name not in found and re.match(
                    rf"##[ \t]+{re.escape(name)}\b", line.strip(), re.IGNORECASE
                ):
                    found[name] = (ci, li)
    return found


def _has_key(obj, key: str) -> bool:
    if isinstance(obj, dict):
        return key in obj or any(_has_key(v, key) for v in obj.values())
    if isinstance(obj, list):
        return any(_has_key(v, key) for v in obj)
    return False


@pytest.fixture(params=NOTEBOOKS, ids=[_rel(p) for p in NOTEBOOKS])
def notebook(request) -> tuple[Path, dict]:
    path = request.param
    return path, _load(path)


def test_there_are_lecture_notebooks():
    assert NOTEBOOKS, (
        f"no lecture notebooks found: expected {LECTURES}/m<d>-<slug>/l<NN>-<slug>.ipynb"
    )


def test_file_name(notebook):  # (a)
    path, _ = notebook
    name = _rel(path)
    rel = path.relative_to(LECTURES)
    assert len(rel.parts) == 2, (
        f"{name}: a lecture must sit directly in a module folder, "
        f"lectures/m<d>-<slug>/l<NN>-<slug>.ipynb"
    )
    folder, file = rel.parts
    mf = FOLDER_RE.fullmatch(folder)
    assert mf, (
        f"{name}: folder {folder!r} must be m<digit>-<slug> with a lowercase-hyphen slug "
        f"(e.g. m1-introduction)"
    )
    ff = FILE_RE.fullmatch(file)
    assert ff, (
        f"{name}: file {file!r} must be l<NN>-<slug>.ipynb with a lowercase-hyphen slug "
        f"(e.g. l01-linear-nonlinear-systems.ipynb)"
    )
    module, nn = int(mf["module"]), int(ff["nn"])
    assert 1 <= nn <= 42, f"{name}: lecture number {nn:02d} is outside 01..42"
    assert module in MODULE_LECTURES, f"{name}: module m{module} does not exist (m1..m6)"
    span = MODULE_LECTURES[module]
    assert nn in span, (
        f"{name}: lecture {nn:02d} does not belong to module {module} "
        f"(M{module} has lectures {span.start:02d}-{span.stop - 1:02d})"
    )


def test_title_cell(notebook):  # (b)
    path, nb = notebook
    name = _rel(path)
    assert nb["cells"], f"{name}: notebook has no cells"
    first = nb["cells"][0]
    assert first.get("cell_type") == "markdown", (
        f"{name}: the first cell must be markdown with '# Lecture NN ...', "
        f"found a {first.get('cell_type')} cell"
    )
    lines = _source(first).strip().splitlines()
    line = lines[0].strip() if lines else ""
    m = TITLE_RE.fullmatch(line)
    assert m, f"{name}: first line of the first cell must be '# Lecture NN — Title', found {line!r}"
    expected = FILE_RE.fullmatch(path.name)
    if expected:
        assert m["nn"] == expected["nn"], (
            f"{name}: title says Lecture {m['nn']} but the file is lecture {expected['nn']}"
        )
    assert re.search(r"[A-Za-z]", m["rest"]), (
        f"{name}: the heading {line!r} needs a title after the lecture number"
    )


def test_required_sections_in_order(notebook):  # (c)
    path, nb = notebook
    name = _rel(path)
    found = _heading_positions(nb)
    missing = [h for h in REQUIRED_HEADINGS if h not in found]
    assert not missing, (
        f"{name}: missing markdown heading(s) " + ", ".join(f"'## {h}'" for h in missing)
    )
    order = sorted(REQUIRED_HEADINGS, key=lambda h: found[h])
    assert order == list(REQUIRED_HEADINGS), (
        f"{name}: headings must come in the order "
        + " < ".join(f"'## {h}'" for h in REQUIRED_HEADINGS)
        + "; found " + " < ".join(f"'## {h}'" for h in order)
    )


def test_has_assert(notebook):  # (d)
    path, nb = notebook
    code = [c for c in nb["cells"] if c.get("cell_type") == "code"]
    assert any(ASSERT_RE.search(_code_without_comments(c)) for c in code), (
        f"{_rel(path)}: no code cell contains an `assert`: check the computed numbers "
        f"against closed forms or published values"
    )


def test_has_widget(notebook):  # (e)
    path, nb = notebook
    code = [c for c in nb["cells"] if c.get("cell_type") == "code"]
    assert any(WIDGET_RE.search(_source(c)) for c in code), (
        f"{_rel(path)}: no code cell uses a widget (nv.widgets.* or ipywidgets)"
    )


def test_exercises_have_solutions(notebook):  # (f)
    path, nb = notebook
    name = _rel(path)
    found = _heading_positions(nb)
    assert "Exercises" in found, f"{name}: no '## Exercises' heading"
    ci, li = found["Exercises"]
    after = []
    for i, cell in enumerate(nb["cells"][ci:], start=ci):
        if cell.get("cell_type") != "markdown":
            continue
        text = _source(cell)
        if i == ci:
            text = "\n".join(text.splitlines()[li + 1:])
        after.append(text)
    assert any(SOLUTION_RE.search(t) for t in after), (
        f"{name}: after '## Exercises' no markdown cell has a "
        f"<details><summary>Solution…</summary>…</details> block"
    )


def test_no_outputs_stored(notebook):  # (g)
    path, nb = notebook
    dirty = [
        i for i, c in enumerate(nb["cells"])
        if c.get("cell_type") == "code"
        and (c.get("outputs") != [] or c.get("execution_count") is not None)
    ]
    assert not dirty, (
        f"{_rel(path)}: code cell(s) {dirty} (0-based) have stored outputs or an "
        f"execution_count; clear them before committing "
        f"(e.g. jupyter nbconvert --clear-output --inplace {path.name})"
    )


def test_clean_metadata(notebook):  # (h)
    path, nb = notebook
    name = _rel(path)
    meta = nb.get("metadata", {})
    extra = sorted(set(meta) - NOTEBOOK_METADATA_KEYS)
    assert not extra, (
        f"{name}: notebook metadata may only have {sorted(NOTEBOOK_METADATA_KEYS)}; "
        f"remove {extra}"
    )
    kernel = meta.get("kernelspec", {}).get("name")
    assert kernel == "python3", f"{name}: kernelspec name must be 'python3', found {kernel!r}"
    assert not _has_key(nb, "widgets"), (
        f"{name}: stored widget state ('widgets' metadata) found; save without widget state "
        f"(JupyterLab: Settings ▸ Save Widget State Automatically off) or strip it"
    )
    problems = []
    for i, cell in enumerate(nb["cells"]):
        cmeta = cell.get("metadata", {})
        bad = sorted(set(cmeta) - CELL_METADATA_KEYS)
        if bad:
            problems.append(f"cell {i}: {bad}")
        jup = cmeta.get("jupyter", {})
        bad_j = sorted(set(jup) - CELL_JUPYTER_KEYS) if isinstance(jup, dict) else [jup]
        if bad_j:
            problems.append(f"cell {i}: jupyter.{bad_j}")
    assert not problems, (
        f"{name}: cell metadata may only have {sorted(CELL_METADATA_KEYS)} "
        f"(jupyter: {sorted(CELL_JUPYTER_KEYS)}); found " + "; ".join(problems)
    )


def test_valid_nbformat(notebook):  # (i)
    path, _ = notebook
    nb = nbformat.read(path, as_version=nbformat.NO_CONVERT)
    try:
        nbformat.validate(nb)
    except nbformat.ValidationError as exc:
        pytest.fail(f"{_rel(path)}: not a valid notebook: {exc.message}")


def test_listed_in_book_toc(notebook):
    """The book builds only what _toc.yml lists: a lecture missing there would vanish."""
    path, _ = notebook
    entry = "lectures/" + path.relative_to(LECTURES).with_suffix("").as_posix()
    toc = BOOK_TOC.read_text(encoding="utf-8")
    assert re.search(rf"^\s*-?\s*file:\s*{re.escape(entry)}(\.ipynb)?\s*$", toc, re.M), (
        f"{_rel(path)}: not listed in book/_toc.yml; add '- file: {entry}' under its module "
        f"(and update the module's overview page)"
    )
