"""nv.warm_up: numba's start-up moved off the first compiled analysis (issue 11)."""
import os
import subprocess
import sys

CODE_ENV = ("import sys, threading, nvlib as nv, nvlib._fast as f; "
            "t = f._WARM_UP; assert t is not None and t.daemon and t.name == 'nvlib-warm-up'; "
            "t.join(); assert 'numba' in sys.modules; "
            "r = nv.lyapunov_spectrum(nv.Lorenz(), [1.0, 1.0, 1.0], 20.0, dt=0.01, "
            "t_transient=0.0); assert r.success; "
            "assert abs(sum(r.exponents) + 41.0 / 3.0) < 1e-3, r.exponents")


def _run(code, **env):
    full = {k: v for k, v in os.environ.items() if k not in ("NVLIB_WARM_UP", "NVLIB_DISABLE_NUMBA")}
    full.update(env)
    subprocess.run([sys.executable, "-c", code], check=True, env=full)


def test_environment_variable_starts_the_background_warm_up():
    # the sum of the Lorenz exponents is the trace of the Jacobian, -(sigma + 1 + beta)
    _run(CODE_ENV, NVLIB_WARM_UP="1")


def test_no_warm_up_and_no_numba_import_by_default():
    _run("import sys, nvlib, nvlib._fast as f; assert f._WARM_UP is None; "
         "assert 'numba' not in sys.modules")


def test_explicit_warm_up_and_disabled_numba():
    _run("import sys, nvlib as nv, nvlib._fast as f; "
         "th = nv.warm_up(background=True); assert th is nv.warm_up(background=True); "
         "assert f.numba_available() and not th.is_alive(); nv.warm_up()")
    _run("import sys, nvlib as nv; assert nv.warm_up(background=True) is None; "
         "assert 'numba' not in sys.modules", NVLIB_DISABLE_NUMBA="1")
