"""The on-disk cache of the generated numba kernels (nvlib._fast): a fresh process loads
the compiled kernel of a built-in model or of a student's module-level rule instead of
compiling it again; rules whose source cannot be written out fall back to compiling in
memory. Checked by numba's own counters (cache hits and misses), not by timing."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import nvlib as nv
from nvlib import _fast

pytestmark = [pytest.mark.timeout(300),
              pytest.mark.skipif(not _fast.numba_available(), reason="numba not available")]
REPO = Path(__file__).resolve().parents[1]

SCRIPT = r'''
import json, numpy as np, nvlib as nv
from nvlib import _fast
def student_rule(t, x, p):
    x0, v = x
    return (v, -p.k * x0 - 0.1 * v - x0 * x0 * x0)
duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.0)
nv.integrate_ensemble(duff, np.zeros((2, 4)) + 0.1, (0, 1), 0.01)
nv.lyapunov_spectrum(duff, [1.0, 0.0], 5.0, dt=0.01)
student = nv.System(student_rule, ("x", "v"), {"k": 1.0})
nv.integrate_ensemble(student, np.zeros((2, 4)) + 0.1, (0, 1), 0.01)
hits = misses = 0
for k in _fast._CACHE.values():
    st = getattr(k, "stats", None)
    if st is not None:
        hits += sum(st.cache_hits.values()); misses += sum(st.cache_misses.values())
print(json.dumps({"hits": hits, "misses": misses}))
'''


def _run(cache_dir):
    env = dict(os.environ, NVLIB_CACHE_DIR=str(cache_dir / "kernels"), PYTHONPATH=str(REPO))
    env.pop("NVLIB_DISABLE_KERNEL_CACHE", None)
    script = cache_dir / "student.py"                 # a file: the rule's source is readable
    script.write_text(SCRIPT)
    out = subprocess.run([sys.executable, str(script)], env=env, capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_a_fresh_process_loads_the_compiled_kernels(tmp_path):
    first = _run(tmp_path)
    assert first["misses"] >= 3 and first["hits"] == 0          # compiled and written
    assert len(list((tmp_path / "kernels").glob("nvlib_kernel_*.py"))) >= 3
    second = _run(tmp_path)
    assert second["hits"] >= 3 and second["misses"] == 0        # loaded, nothing compiled


def _module_rule(t, x, p):
    return (x[1], -math.sin(x[0]) - p.c * x[1])


def test_function_source_writes_out_what_it_can():
    src = _fast._function_source(nv.Duffing.rule, "_rule")
    assert src.splitlines()[-1].strip().startswith("return") and "def _rule(t, x, p)" in src
    assert "import math as math" in _fast._function_source(_module_rule, "_rule")
    scale = 2.0
    closure = lambda t, x, p: (x[1], -scale * x[0])              # noqa: E731
    assert _fast._function_source(closure, "_rule") is None      # a lambda, a closure

    def uses_helper(t, x, p):
        return (x[1], -_module_rule(t, x, p)[1])
    assert _fast._function_source(uses_helper, "_rule") is None  # another function


def test_uncacheable_rule_still_compiles_in_memory(tmp_path, monkeypatch):
    monkeypatch.setenv("NVLIB_CACHE_DIR", str(tmp_path))
    k = 3.0
    sys_ = nv.System(lambda t, x, p: (x[1], -k * x[0]), ("x", "v"))
    run = nv.integrate_ensemble(sys_, np.array([[1.0], [0.0]]), (0, 1.0), 1e-3)
    assert abs(run.final_state[0, 0] - math.cos(math.sqrt(3.0))) < 1e-9
    assert not list(tmp_path.glob("nvlib_kernel_*.py"))


def test_parameter_classes_pickle_across_processes():
    import pickle
    p = nv.Duffing(delta=0.2).p
    out = subprocess.run([sys.executable, "-c", "import pickle, sys; "
                          "print(pickle.loads(sys.stdin.buffer.read()))"],
                         input=pickle.dumps(p), capture_output=True, check=True,
                         env=dict(os.environ, PYTHONPATH=str(REPO))).stdout
    assert out.decode().strip() == repr(p)
