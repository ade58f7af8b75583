"""pytest plugin for ``make test-notebooks``: keep what nbval's run printed in checked cells.

nbval executes every lecture notebook once. With ``NVLIB_NBVAL_RECORD=<dir>`` set (and the
plugin loaded with ``-p nbval_record``, ``tests/`` on ``PYTHONPATH``), the text outputs of each
code cell marked ``# NBVAL_CHECK_OUTPUT`` that passed are written to
``<dir>/<notebook path with / replaced by __>.json`` together with the SHA-256 of the notebook
file. ``tests/test_determinism.py`` then needs only one more execution per notebook: it
compares its run with nbval's (two runs, two kernels, two hash seeds), and falls back to two
runs of its own when a record is missing or the notebook has changed since.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest

CHECK_MARK = "# NBVAL_CHECK_OUTPUT"


def notebook_sha256(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def record_file(record_dir, notebook: Path, root: Path) -> Path:
    rel = notebook.resolve().relative_to(root.resolve()).as_posix()
    return Path(record_dir) / (rel.replace("/", "__") + ".json")


def _plain(outputs) -> list[dict]:
    """nbval's NotebookNode outputs as plain dicts (only what the comparison reads)."""
    plain = []
    for out in outputs:
        kind = out.get("output_type")
        item = {"output_type": kind}
        if kind == "stream":
            item.update(name=out.get("name"), text=out.get("text", ""))
        elif kind in ("execute_result", "display_data"):
            text = out.get("data", {}).get("text/plain")
            item["data"] = {} if text is None else {"text/plain": text}
        elif kind == "error":
            item.update(ename=out.get("ename"), evalue=out.get("evalue"))
        plain.append(item)
    return plain


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    record_dir = os.environ.get("NVLIB_NBVAL_RECORD")
    cell = getattr(item, "cell", None)
    outputs = getattr(item, "test_outputs", None)
    if (not record_dir or call.when != "call" or cell is None or outputs is None
            or CHECK_MARK not in cell.source or not outcome.get_result().passed):
        return
    notebook = Path(str(item.fspath))
    target = record_file(record_dir, notebook, Path(str(item.config.rootdir)))
    target.parent.mkdir(parents=True, exist_ok=True)
    # --dist loadfile keeps a notebook on one worker, so this read-modify-write is not shared
    record = json.loads(target.read_text()) if target.exists() else {}
    if record.get("sha256") != notebook_sha256(notebook):
        record = {"sha256": notebook_sha256(notebook), "cells": {}}
    record["cells"][str(item.cell_num)] = _plain(outputs)
    target.write_text(json.dumps(record, indent=1))
