"""The module dashboards (dashboards/, tools/make_dashboards.py) are current: one per module
with explorers, listing every explorer of that module; each cell only shows a widget."""
import json
import re
import subprocess
import sys
from pathlib import Path

import nvlib as nv

REPO = Path(__file__).resolve().parents[1]


def test_dashboards_are_current():
    run = subprocess.run([sys.executable, "tools/make_dashboards.py", "--check"], cwd=REPO,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr + "\nrun python tools/make_dashboards.py"


def test_every_explorer_is_on_its_module_dashboard():
    shown = {}
    for path in (REPO / "dashboards").glob("m*-*.ipynb"):
        module = int(path.name[1])
        code = "\n".join("".join(c["source"]) for c in json.loads(path.read_text())["cells"]
                         if c["cell_type"] == "code")
        shown[module] = set(re.findall(r"nv\.widgets\.(\w+_explorer)\(", code))
        assert all(c["outputs"] == [] for c in json.loads(path.read_text())["cells"]
                   if c["cell_type"] == "code")
    for name in nv.widgets.__all__:
        fn = getattr(nv.widgets, name)
        if name.endswith("_explorer") and (inspect_doc := (fn.__doc__ or "")).startswith("Lecture"):
            module = int(re.search(r"\.m(\d)_", fn.__module__).group(1))
            assert name in shown.get(module, set()), (name, inspect_doc[:40])
