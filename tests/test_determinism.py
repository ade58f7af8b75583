"""Each lecture notebook gives the same checked numbers when it is run twice.

Every ``lectures/**/l[0-9][0-9]-*.ipynb`` is executed with nbclient in the notebook's own
folder, with a fresh IPython profile and matplotlib's default backend (``MPLBACKEND`` is removed
from the kernel's environment, so figures use the inline backend as in JupyterLab). The text
outputs (streams, ``text/plain`` results, errors) of the cells whose source contains
``# NBVAL_CHECK_OUTPUT`` must be identical between two runs; every notebook needs at least one
such cell. Python's hash seed differs between the two kernels, so results that depend on set or
dict ordering show up here.

The two runs: when ``NVLIB_NBVAL_RECORD`` names the folder where ``make test-notebooks`` kept
nbval's outputs (``tests/nbval_record.py``) and the notebook has not changed since, nbval's run
is the first one and this test executes the notebook once more; otherwise it executes it twice,
side by side in two kernels. The second run is always the **student release** of the notebook
(``tools/student_release.py``: solution cells and solution text removed), so this test also
proves that every released notebook runs without its solutions and prints the same checked
numbers; checked cells that are themselves solutions are compared only when both runs have them. Streams are compared per stream name after joining their chunks
(the kernel splits one print's text into messages differently from run to run).

Marked ``slow``; ``make test`` runs it as its own step (``-n 2``: two notebooks at a time).
Set ``NVLIB_LECTURES_DIR`` to run another folder laid out like ``lectures/``.
"""

from __future__ import annotations

import asyncio
import difflib
import json
import os
import tempfile
import time
from queue import Empty
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from nbval_record import notebook_sha256, record_file

import sys
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
import student_release  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
LECTURES = Path(os.environ.get("NVLIB_LECTURES_DIR", REPO / "lectures")).resolve()
NOTEBOOKS = sorted(
    p for p in LECTURES.glob("**/l[0-9][0-9]-*.ipynb") if ".ipynb_checkpoints" not in p.parts
)
CHECK_MARK = "# NBVAL_CHECK_OUTPUT"
CELL_TIMEOUT = 120  # seconds per cell (the slowest cell of any lecture takes a few seconds)
RUNS = 2
RECORD = os.environ.get("NVLIB_NBVAL_RECORD")

pytestmark = pytest.mark.slow


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _checked_cells(nb) -> list[tuple[int, int]]:
    """(index among all cells, index among code cells, as nbval counts) of the checked cells."""
    code = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    return [(i, k) for k, i in enumerate(code) if CHECK_MARK in _source(nb.cells[i])]


def _text_outputs(outputs) -> list[str]:
    """The text of a cell's outputs: each stream joined into one entry (at the place it first
    appears), then results and errors in order."""
    texts, streams = [], {}
    for out in outputs:
        kind = out.get("output_type")
        if kind == "stream":
            text = out.get("text", "")
            text = text if isinstance(text, str) else "".join(text)
            name = out.get("name")
            if name not in streams:
                streams[name] = len(texts)
                texts.append(f"[{name}] ")
            texts[streams[name]] += text
        elif kind in ("execute_result", "display_data"):
            text = out.get("data", {}).get("text/plain")
            if text is not None:
                texts.append(f"[{kind}] {text if isinstance(text, str) else ''.join(text)}")
        elif kind == "error":
            texts.append(f"[error] {out.get('ename')}: {out.get('evalue')}")
    return texts


def _nbval_record(path: Path, checked) -> dict | None:
    """nbval's outputs of the checked cells {code index: outputs}, if recorded for this file."""
    if not RECORD:
        return None
    try:
        target = record_file(RECORD, path, REPO)
    except ValueError:  # a lectures folder outside the repository
        return None
    if not target.exists():
        return None
    record = json.loads(target.read_text())
    cells = record.get("cells", {})
    if record.get("sha256") != notebook_sha256(path) or any(str(k) not in cells for _, k in checked):
        return None
    return {int(k): v for k, v in cells.items()}


def _kernel_env(ipython_dir: str) -> dict[str, str]:
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    env["IPYTHONDIR"] = ipython_dir
    return env


POLL_SLICE = 0.5  # seconds: longest single wait on a kernel socket


def _poll_in_slices(channel):
    """Make ``channel.get_msg(timeout)`` wait in slices of POLL_SLICE seconds.

    With several kernels on one asyncio loop, zmq's asyncio poll now and then misses the
    wake-up of a message that has arrived and returns it only when its timeout expires
    (pyzmq issue 1558): a cell then sat idle for the whole cell timeout (300 s) before
    finishing normally. A fresh poll sees a waiting message at once, so slicing the wait
    bounds that stall to POLL_SLICE.
    """
    get_msg = channel.get_msg

    async def sliced(timeout=None):
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = POLL_SLICE if deadline is None else max(0.0, deadline - time.monotonic())
            try:
                return await get_msg(timeout=min(POLL_SLICE, left))
            except Empty:
                if deadline is not None and time.monotonic() >= deadline:
                    raise

    channel.get_msg = sliced


def _student_index(nb) -> dict[int, int]:
    """{index in the full notebook: index in its student release} of the kept cells."""
    kept = [i for i, c in enumerate(nb.cells)
            if not (c.cell_type == "code" and student_release.is_solution_cell(c))]
    return {i: j for j, i in enumerate(kept)}


async def _execute(path: Path, ipython_dir: str, student: bool = False):
    nb = nbformat.read(path, as_version=4)
    if student:
        nb = student_release.strip(nb)
    client = NotebookClient(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        allow_errors=False,
        shutdown_kernel="immediate",  # a graceful shutdown sometimes waits 3-5 s for nothing
        resources={"metadata": {"path": str(path.parent)}},
    )

    def patch_channels(**_):
        _poll_in_slices(client.kc.shell_channel)
        _poll_in_slices(client.kc.iopub_channel)

    client.on_notebook_start = patch_channels  # runs once the kernel client exists
    await client.async_execute(env=_kernel_env(ipython_dir))
    return nb


async def _execute_concurrently(path: Path, tmp: Path, runs: int):
    """``runs`` executions side by side; the last one is the student release."""
    return await asyncio.gather(
        *(_execute(path, str(tmp / f"ipython-{i}"), student=(i == runs - 1))
          for i in range(runs))
    )


def test_there_are_lecture_notebooks():
    if not NOTEBOOKS:
        pytest.skip(f"no lecture notebooks under {LECTURES} "
                    f"(tests/test_notebook_structure.py fails for this)")


@pytest.mark.parametrize(
    "path", NOTEBOOKS, ids=[p.relative_to(LECTURES).as_posix() for p in NOTEBOOKS]
)
def test_checked_outputs_are_reproducible(path: Path):
    name = path.relative_to(LECTURES.parent).as_posix()
    full = nbformat.read(path, as_version=4)
    checked = _checked_cells(full)
    assert checked, f"{name}: no code cell is marked '{CHECK_MARK}'"
    to_student = _student_index(full)
    both = [(i, k) for i, k in checked if i in to_student]
    assert both, f"{name}: every '{CHECK_MARK}' cell is a solution; mark one outside them"
    recorded = _nbval_record(path, checked)

    with tempfile.TemporaryDirectory(prefix="nvlib-determinism-") as tmp:
        runs = asyncio.run(_execute_concurrently(path, Path(tmp), 1 if recorded else RUNS))

    student = runs[-1]
    assert not student_release.leaks(student), student_release.leaks(student)
    if recorded:
        pairs = [(i, recorded[k], student.cells[to_student[i]].get("outputs", []))
                 for i, k in both]
        labels = ("nbval run", "student release")
    else:
        pairs = [(i, runs[0].cells[i].get("outputs", []),
                  student.cells[to_student[i]].get("outputs", [])) for i, _ in both]
        labels = ("full run", "student release")
    problems = []
    for i, first, second in pairs:
        a, b = _text_outputs(first), _text_outputs(second)
        if not a or not b:
            problems.append(f"cell {i} is marked '{CHECK_MARK}' but printed nothing")
        elif a != b:
            diff = "\n".join(difflib.unified_diff(
                "".join(a).splitlines(), "".join(b).splitlines(),
                *labels, lineterm="", n=1))
            problems.append(f"cell {i} differs between runs:\n{diff}")
    assert not problems, f"{name}:\n" + "\n".join(problems)
