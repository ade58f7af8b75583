"""``import nvlib`` stays light: no scipy.integrate (nor sympy, matplotlib, ipywidgets).

scipy.integrate alone was most of a 1 s import; every module imports it (and
scipy.optimize, scipy.linalg, scipy.fft) inside the functions that need it.
"""
import subprocess
import sys

HEAVY = ("scipy.integrate", "scipy.optimize", "sympy", "matplotlib", "ipywidgets")


def test_import_nvlib_leaves_heavy_modules_out():
    code = ("import sys; import nvlib; "
            f"heavy = [m for m in {HEAVY!r} if m in sys.modules]; "
            "assert not heavy, heavy")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_lazy_imports_still_work():
    code = ("import sys, numpy as np, nvlib as nv; "
            "tr = nv.simulate(nv.LinearSDOF(), [1.0, 0.0], 1.0); assert tr.success; "
            "assert 'scipy.integrate' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
