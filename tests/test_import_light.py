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


def test_flat_names_load_on_first_use():
    """``import nvlib`` loads only the core modules; each flat name loads its own module."""
    code = ("import sys; import nvlib as nv; "
            "lazy = ['nvlib.basins', 'nvlib.harmonic_balance', 'nvlib.figures', 'nvlib.widgets', "
            "'nvlib.parametric', 'nvlib.nnm']; "
            "loaded = [m for m in lazy if m in sys.modules]; assert not loaded, loaded; "
            "f = nv.basin_of_attraction; assert 'nvlib.basins' in sys.modules; "
            "assert 'nvlib.harmonic_balance' not in sys.modules; "
            "from nvlib import ince_strutt_chart; assert 'nvlib.parametric' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_flat_name_is_its_modules_object_and_never_a_module():
    import importlib
    import types

    import nvlib as nv
    assert set(nv.__all__) <= set(dir(nv))
    for name, module in nv._MODULE_OF.items():
        value = getattr(nv, name)
        assert not isinstance(value, types.ModuleType), name
        assert value is getattr(importlib.import_module(f"nvlib.{module}"), name), name
    # the three modules named like their function stay the function
    assert callable(nv.simulate) and callable(nv.continuation) and callable(nv.melnikov)
    assert isinstance(nv.figures, types.ModuleType) and isinstance(nv.basins, types.ModuleType)
    with __import__("pytest").raises(AttributeError, match="no attribute 'nonexistent'"):
        nv.nonexistent


def test_perturbation_import_leaves_scipy_optimize_out():
    code = ("import sys; import nvlib.perturbation; "
            "assert 'scipy.optimize' not in sys.modules and 'scipy.integrate' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
