"""Write one dashboard notebook per course module: the module's explorers, without code.

``dashboards/m<M>-<slug>.ipynb`` holds, for every explorer defined in
``nvlib.widgets.m<M>_*`` (in lecture order), a heading naming its lecture and a cell that
shows the explorer's widget; ``make dashboards`` serves them with Voilà (a Jupyter server
extension, so the server's token authentication applies) on 127.0.0.1, where the code is
hidden and only the sliders and figures show. ``dashboards/index.md`` lists them.

Run ``python tools/make_dashboards.py`` after adding an explorer; ``--check`` exits non-zero
when a dashboard is stale (``tests/test_dashboards.py`` runs it).
"""
from __future__ import annotations

import importlib.util
import inspect
import re
import sys
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "dashboards"

# Explorers whose arguments have no defaults: the arguments the lecture uses.
ARGS = {"energy_explorer": "nv.ConservativeSDOF.polynomial([0, 1, 0, -0.1]), "
                           "xlim=(-6, 6), vlim=(-3.5, 3.5)"}
# Extra widgets shown after the explorers of a module (name: call).
EXTRA = {6: [("workbench_widget", "Workbench · type your own equation of motion")]}
SLUGS = {1: "introduction", 2: "equations-of-motion", 3: "perturbation-methods",
         4: "stability-bifurcation", 5: "numerical-techniques", 6: "applications"}


def _course_map():
    spec = importlib.util.spec_from_file_location("course_map", REPO / "tools" / "course_map.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def explorers_by_module():
    """{module: [(lecture number, explorer name, one-line description), ...]} in lecture order."""
    sys.path.insert(0, str(REPO))
    import nvlib as nv
    out = {}
    for name, obj in sorted(vars(nv.widgets).items()):
        if not name.endswith("_explorer") or not callable(obj):
            continue
        match = re.search(r"\.m(\d)_", obj.__module__)
        doc = inspect.getdoc(obj) or ""
        lec = re.match(r"Lecture (\d\d) · \d\.\d+\s*[:·]\s*(.*)", doc.splitlines()[0] if doc else "")
        if not match or not lec:
            continue                                   # the workbench: shown as an extra
        out.setdefault(int(match.group(1)), []).append(
            (int(lec.group(1)), name, lec.group(2).rstrip(".")))
    return {m: sorted(v) for m, v in sorted(out.items())}


def dashboard(module, entries, titles, plan):
    title, _ = titles[module]
    cells = [nbformat.v4.new_markdown_cell(
        f"# Module {module} — {title} · dashboard\n\n"
        "The explorers of this module's lectures, without code: move a slider and the figure "
        "is recomputed. Each heading names the lecture that explains the figure.")]
    cells.append(nbformat.v4.new_code_cell("import nvlib as nv"))
    for lecture, name, what in entries:
        cells.append(nbformat.v4.new_markdown_cell(
            f"## Lecture {lecture:02d} · {plan.get(lecture, '')}\n\n{what}."))
        cells.append(nbformat.v4.new_code_cell(f"nv.widgets.{name}({ARGS.get(name, '')}).widget()"))
    for name, heading in EXTRA.get(module, []):
        cells.append(nbformat.v4.new_markdown_cell(f"## {heading}"))
        cells.append(nbformat.v4.new_code_cell(f"nv.widgets.{name}()"))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata = {"kernelspec": {"display_name": "Python 3", "language": "python",
                                  "name": "python3"},
                   "language_info": {"name": "python"}}
    for i, c in enumerate(nb.cells):
        c.id = f"m{module}-cell-{i:02d}"            # stable ids: a regenerated file is unchanged
    return nbformat.writes(nb) + "\n"


def render_all():
    cm = _course_map()
    files = {}
    lines = ["# Dashboards", "",
             "One Voilà page per course module with its explorers and no code "
             "(`make dashboards`, then open the URL with the token it prints).", ""]
    for module, entries in explorers_by_module().items():
        path = OUT / f"m{module}-{SLUGS[module]}.ipynb"
        files[path] = dashboard(module, entries, cm.MODULES, cm.PLAN_TITLES)
        lines.append(f"- [Module {module} — {cm.MODULES[module][0]}]({path.name}): "
                     + ", ".join(f"{name[:-len('_explorer')].replace('_', ' ')} ({lec:02d})"
                                 for lec, name, _ in entries))
    files[OUT / "index.md"] = "\n".join(lines) + "\n"
    return files


def main(argv):
    files = render_all()
    stale = [p for p, text in files.items() if not p.exists() or p.read_text() != text]
    extra = [p for p in OUT.glob("m*-*.ipynb") if p not in files]
    if "--check" in argv:
        for p in stale + extra:
            print(f"stale: {p.relative_to(REPO)}")
        return 1 if stale or extra else 0
    OUT.mkdir(exist_ok=True)
    for p in extra:
        p.unlink()
    for p in stale:
        p.write_text(files[p])
        print(f"wrote {p.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
