"""The student release (tools/student_release.py) withholds every solution and keeps the
rest; that each released notebook runs and prints the same checked numbers is tested by
tests/test_determinism.py, whose second run is the student release."""
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))
import student_release as sr  # noqa: E402

NOTEBOOKS = sorted((REPO / "lectures").glob("m[0-9]-*/l[0-9][0-9]-*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:3])
def test_no_solution_survives_and_exercises_stay(path):
    nb = nbformat.read(path, as_version=4)
    student = sr.strip(nb)
    assert sr.leaks(nb), "the full lecture has solutions to withhold"
    assert not sr.leaks(student), sr.leaks(student)
    text = "\n".join(c.source for c in student.cells)
    assert "## Exercises" in text and "### Exercise 1" in text
    assert sr.WITHHELD in text
    removed = [c for c in nb.cells if c.cell_type == "code" and sr.is_solution_cell(c)]
    assert len(student.cells) == len(nb.cells) - len(removed)
    nbformat.validate(student)


def test_release_writes_a_folder_and_a_zip(tmp_path):
    folder, zf = sr.release(tmp_path / "student")
    released = sorted(folder.glob("m[0-9]-*/l[0-9][0-9]-*.ipynb"))
    assert len(released) == len(NOTEBOOKS)
    assert (folder / "index.ipynb").exists() and (folder / "notation.md").exists()
    with zipfile.ZipFile(zf) as z:
        names = z.namelist()
    assert "lectures/index.ipynb" in names and len(names) >= len(NOTEBOOKS) + 3
    for p in released:
        assert not sr.leaks(nbformat.read(p, as_version=4)), p
