"""Compiled kernels: fixed-step RK4 for ensembles and for tangent (variational) dynamics.

Why hand-written: numba cannot compile a numpy rule that builds arrays per call fast
enough (allocation-bound, slower than numpy itself), and no well-kept library offers an
ensemble RK4 over a user's rule.  What is fast is a kernel that keeps every member's state
in registers and loops over members innermost (TOOLING.md: ~2 ns per member-step).  The
kernel source is generated once per (rule, number of states, swept parameters) and
compiled with numba; the model rules of :mod:`nvlib.models` are written so that numba can
inline them: they unpack the state tuple and return a tuple.

Everything here is optional: without numba, or for a rule numba cannot type, callers fall
back to the numpy implementation (same algorithm, vectorised over members).  Set the
environment variable ``NVLIB_DISABLE_NUMBA=1`` to force the fallback.
"""
from __future__ import annotations

import os
import threading

import numpy as np

__all__ = ["numba_available", "warm_up", "ensemble_kernel", "tangent_kernel", "map_kernel",
           "map_tangent_kernel"]

_LOCK = threading.Lock()
_UNSUPPORTED = set()          # rules numba failed to compile
_CACHE = {}
_WARM_UP = None               # the background warm-up thread, if one was started


def _numba_disabled():
    return os.environ.get("NVLIB_DISABLE_NUMBA", "") not in ("", "0")


def _start_compiler():
    """numba's one-off start-up: the import (~0.4 s here) and the first load of its CPU
    target's typing and lowering registries, which imports scipy.linalg for BLAS (~0.5 s);
    afterwards a kernel from the on-disk cache loads in a few milliseconds."""
    try:
        from numba.core.registry import cpu_target
        cpu_target.target_context.refresh()
        cpu_target.typing_context.refresh()
    except Exception:          # pragma: no cover - numba missing or broken: callers fall back
        pass


def warm_up(background=False):
    """Pay numba's fixed start-up cost now, so the first compiled analysis is fast.

    The first compiled analysis of a process (a basin, an orbit diagram, a Lyapunov
    spectrum, ...) spends about 0.9 s on this machine importing numba and loading its
    compiler's registries before the cached kernel itself loads in milliseconds. Nothing in
    nvlib can shorten that start-up, but it can be moved: ``warm_up(background=True)``
    runs it on a daemon thread while the kernel is idle (the reader is reading), and every
    compiled path waits for that thread before it uses numba (so two threads never
    initialise numba at once, and no process pool forks in the middle of it).

    ``import nvlib`` starts the background warm-up by itself when the environment variable
    ``NVLIB_WARM_UP=1`` is set (``make lab`` sets it; a class server can set it in the
    kernel's environment). Without numba, or with ``NVLIB_DISABLE_NUMBA=1``, it does nothing.

    Parameters
    ----------
    background : bool, optional
        Run on a daemon thread and return at once (default False: run now).

    Returns
    -------
    threading.Thread or None
        The warm-up thread when ``background`` is true and one was started.

    Examples
    --------
    >>> import nvlib as nv
    >>> nv.warm_up()        # ~1 s once; later compiled calls skip it
    """
    global _WARM_UP
    if _numba_disabled():
        return None
    if not background:
        _wait_for_warm_up()
        _start_compiler()
        return None
    with _LOCK:
        if _WARM_UP is None:
            _WARM_UP = threading.Thread(target=_start_compiler, name="nvlib-warm-up",
                                        daemon=True)
            _WARM_UP.start()
        return _WARM_UP


def _wait_for_warm_up():
    thread = _WARM_UP
    if thread is not None and thread is not threading.current_thread():
        thread.join()


def numba_available():
    """True when numba can be imported and is not disabled by NVLIB_DISABLE_NUMBA
    (waits for a background :func:`warm_up` first)."""
    if _numba_disabled():
        return False
    _wait_for_warm_up()
    try:
        import numba  # noqa: F401
    except Exception:          # pragma: no cover - numba missing or broken
        return False
    return True


def _jit_inline(func):
    import numba
    return numba.njit(inline="always", cache=False, error_model="numpy")(func)


def _tuple_of(template, n):
    """Source of the tuple ``(template(0), ..., template(n-1))`` (a 1-tuple for n = 1), with
    ``template`` a format string in ``i``, e.g. ``"x[{i}]"``."""
    return "(" + ", ".join(template.format(i=i) for i in range(n)) + ("," if n == 1 else "") + ")"


def _tuple(name, n):
    return _tuple_of(name + "{i}", n)


def _vars(name, n):
    return ", ".join(f"{name}{i}" for i in range(n)) + ("," if n == 1 else "")


def _params_expr(fields, swept):
    """Source of the per-member parameter tuple: swept fields read from PV[k, j]."""
    args = []
    for i, f in enumerate(fields):
        args.append(f"PV[{swept.index(f)}, j]" if f in swept else f"p[{i}]")
    return "Params(" + ", ".join(args) + ")"


def _ensemble_source(n, fields, swept):
    x = _vars("x", n)
    lines = [
        "def kernel(X, p, PV, t0, h, n_steps, every, samples, max_amp, escaped):",
        "    N = X.shape[1]",
        "    h2 = 0.5 * h",
        "    h6 = h / 6.0",
        "    ns = 0",
        "    for step in range(n_steps):",
        "        t = t0 + step * h",
        "        th = t + h2",
        "        t1 = t + h",
        "        for j in range(N):",
        f"            pj = {_params_expr(fields, swept) if swept else 'p'}",
    ]
    lines += [f"            x{i} = X[{i}, j]" for i in range(n)]
    lines += [f"            {_vars('a', n)} = rule(t, {_tuple('x', n)}, pj)"]
    lines += [f"            {_vars('b', n)} = rule(th, " + _tuple_of("x{i} + h2 * a{i}", n) + ", pj)"]
    lines += [f"            {_vars('c', n)} = rule(th, " + _tuple_of("x{i} + h2 * b{i}", n) + ", pj)"]
    lines += [f"            {_vars('d', n)} = rule(t1, " + _tuple_of("x{i} + h * c{i}", n) + ", pj)"]
    lines += [f"            X[{i}, j] = x{i} + h6 * (a{i} + 2.0 * b{i} + 2.0 * c{i} + d{i})" for i in range(n)]
    # escape check in a separate pass every 16 steps: a branch in the member loop costs 4x
    ok = " and ".join(f"abs(X[{i}, j]) <= max_amp" for i in range(n))      # False for NaN too
    lines += [
        "        if (step + 1) % 16 == 0 or (step + 1) % every == 0 or step + 1 == n_steps:",
        "            for j in range(N):",
        f"                if not ({ok}):",
        "                    escaped[j] = True",
    ]
    lines += [f"                    X[{i}, j] = np.nan" for i in range(n)]
    lines += _store_sample_lines("(step + 1) % every == 0 or step + 1 == n_steps")
    del x
    return "\n".join(lines)


def _store_sample_lines(condition):
    """Source lines ending a step of the ensemble and map kernels: when ``condition``
    holds, copy X into the next sample, ``samples[:, ns, :]`` (layout (n, n_samples, N));
    then return the count of samples written."""
    return [
        f"        if {condition}:",
        "            ns += 1",
        "            for i in range(X.shape[0]):",
        "                for j in range(N):",
        "                    samples[i, ns, j] = X[i, j]",
        "    return ns",
    ]


def _compile(source, name, namespace):
    """exec the generated source and jit it.  (Whole-array assignments such as
    ``samples[k] = X`` are written as loops: numba takes ~3 s to compile the former.)

    From the on-disk cache (:func:`_disk_kernel`) when the rule can be written out."""
    import numba
    kern = _disk_kernel(source, name, namespace)
    if kern is not None:
        return kern
    exec(compile(source, f"<nvlib generated {name}>", "exec"), namespace)
    return numba.njit(cache=False, error_model="numpy")(namespace[name])


# ---------------------------------------------------------------------------------------
# On-disk cache of the generated kernels
# ---------------------------------------------------------------------------------------
# numba can cache a compiled function only if it lives in a real file.  The generated
# kernel, the rule it inlines (and the Jacobian) are therefore written, as source, into one
# module per kernel under the cache folder, named by a hash of that source, and compiled
# with ``cache=True``: a fresh process then loads the machine code instead of compiling
# again (seconds saved on the first basin, orbit diagram or Lyapunov spectrum).  A rule
# whose source cannot be recovered or that uses anything but numpy, math, builtins and
# number constants (a closure, a lambda inside an expression, another module's helper)
# takes the in-memory path as before.  NVLIB_DISABLE_KERNEL_CACHE=1 turns the cache off;
# NVLIB_CACHE_DIR moves it (default ~/.cache/nvlib/kernels).

def _cache_dir():
    if os.environ.get("NVLIB_DISABLE_KERNEL_CACHE", "") not in ("", "0"):
        return None
    d = os.environ.get("NVLIB_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "nvlib", "kernels")
    try:
        os.makedirs(d, exist_ok=True)
        if not os.access(d, os.W_OK):
            return None
    except OSError:
        return None
    return d


def _function_source(func, name):
    """Source lines defining ``name`` as ``func`` (from its own source), or None."""
    import ast
    import builtins
    import inspect
    import math
    import textwrap
    func = getattr(func, "py_func", func)
    code = getattr(func, "__code__", None)
    if code is None or code.co_freevars:
        return None
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    except (OSError, TypeError, SyntaxError, IndentationError):
        return None
    defs = [n for n in tree.body if isinstance(n, ast.FunctionDef)]
    if len(defs) != 1 or defs[0].name != func.__name__:
        return None
    fn = defs[0]
    fn.decorator_list, fn.name = [], name
    local = {a.arg for a in fn.args.args + fn.args.kwonlyargs}
    local |= {n.id for n in ast.walk(fn) if isinstance(n, ast.Name)
              and isinstance(n.ctx, ast.Store)}
    header = []
    for gname in sorted({n.id for n in ast.walk(fn) if isinstance(n, ast.Name)
                         and isinstance(n.ctx, ast.Load)} - local):
        if gname in func.__globals__:
            v = func.__globals__[gname]
        elif hasattr(builtins, gname):
            continue
        else:
            return None
        if v is np:
            header.append(f"{gname} = np")
        elif v is math:
            header.append(f"import math as {gname}")
        elif isinstance(v, (bool, int, float)) and not isinstance(v, np.ndarray):
            header.append(f"{gname} = {v!r}")
        elif getattr(np, getattr(v, "__name__", ""), None) is v:
            header.append(f"{gname} = np.{v.__name__}")
        elif getattr(math, getattr(v, "__name__", ""), None) is v:
            header.append(f"import math as _math\n{gname} = _math.{v.__name__}")
        else:
            return None
    return "\n".join(header + [ast.unparse(fn)])


def _disk_kernel(source, kernel_name, namespace, *, helpers=(), nogil=False):
    """``kernel_name`` of the generated ``source`` compiled from a cached module, or None.

    ``namespace`` holds what the source refers to: "rule" and optionally "jac" (jitted or
    plain functions) and "Params" (a parameter class of :mod:`nvlib.systems`)."""
    if not numba_available():
        return None
    folder = _cache_dir()
    if folder is None:
        return None
    try:
        import hashlib
        import importlib.util
        import sys
        import numba
        parts = ["import numpy as np", "import numba", ""]
        for fname in ("rule", "jac"):
            if fname in namespace:
                body = _function_source(namespace[fname], "_" + fname)
                if body is None:
                    return None
                parts += [body, f"{fname} = numba.njit(inline='always', cache=True, "
                                f"error_model='numpy')(_{fname})", ""]
        if "Params" in namespace:
            cls = namespace["Params"]
            if cls.__module__ != "nvlib.systems" or not cls.__qualname__.startswith("_Params__"):
                return None
            parts += [f"from nvlib.systems import {cls.__qualname__} as Params", ""]
        parts += [source, ""]
        for h in helpers:
            parts += [f"{h} = numba.njit(inline='always', cache=True, error_model='numpy')({h})"]
        parts += [f"{kernel_name} = numba.njit(cache=True, nogil={bool(nogil)}, "
                  f"error_model='numpy')({kernel_name})", ""]
        text = "\n".join(parts)
        tag = hashlib.sha1((text + numba.__version__ + sys.version).encode()).hexdigest()[:20]
        modname = f"nvlib_kernel_{tag}"
        if modname in sys.modules:
            return getattr(sys.modules[modname], kernel_name)
        path = os.path.join(folder, modname + ".py")
        if not os.path.exists(path):
            tmp = f"{path}.{os.getpid()}.tmp"
            with open(tmp, "w") as f:
                f.write(text)
            os.replace(tmp, path)                # atomic: concurrent writers agree
        spec = importlib.util.spec_from_file_location(modname, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[modname] = module
        try:
            spec.loader.exec_module(module)
        except Exception:
            del sys.modules[modname]
            raise
        return getattr(module, kernel_name)
    except Exception:                           # noqa: BLE001 - the in-memory path remains
        return None


def _cached_kernel(key, rule, build):
    """The kernel cached under ``key``, built (and compiled) once by ``build(jitted rule)``;
    None, remembered for ``rule``, when numba cannot compile it."""
    with _LOCK:
        if rule in _UNSUPPORTED:
            return None
        if key not in _CACHE:
            try:
                _CACHE[key] = build(_jit_inline(rule))
            except Exception:
                _UNSUPPORTED.add(rule)
                return None
        return _CACHE[key]


def ensemble_kernel(system, swept=()):
    """Compiled RK4 ensemble kernel for ``system`` (or None when it cannot be compiled).

    Signature of the returned function::

        kernel(X, p, PV, t0, h, n_steps, every, samples, max_amp, escaped) -> n_samples

    ``X`` (n, N) is advanced in place; ``PV`` (len(swept), N) holds per-member values of
    the swept parameters; ``samples`` (n, n_samples_max, N) receives ``X`` every ``every``
    steps and at the end (``samples[:, 0]`` is left to the caller).
    """
    def trial(kern, n, n_swept):
        # zero steps: the rule is not evaluated, so a rule singular at x = 0 (e.g. 1/r of a
        # spring pendulum, which numba would raise ZeroDivisionError for) is not mistaken
        # for an uncompilable one
        kern(np.zeros((n, 1)), system.p, np.zeros((n_swept, 1)), 0.0, 1e-3, 0, 1,
             np.zeros((n, 2, 1)), 1e300, np.zeros(1, dtype=np.bool_))

    return _member_kernel("ensemble", system, swept, trial, lambda fields, swept_:
                          _ensemble_source(system.n_states, fields, swept_))


def _member_kernel(kind, system, swept, trial, source):
    """A compiled kernel looping over members (ensemble RK4, map iteration), or None.

    ``source(fields, swept)`` generates its code; it is compiled once per (kind, rule,
    n_states, parameter fields, swept) and checked by one ``trial(kernel, n, n_swept)``
    call, so that typing errors surface here (and the rule is remembered as unsupported)
    rather than in the caller.  None when numba is missing or cannot compile the rule.
    """
    if not numba_available():
        return None
    fields, swept = tuple(system.p._fields), tuple(swept)

    def build(rule):
        ns = {"np": np, "rule": rule, "Params": type(system.p)}
        kern = _compile(source(fields, swept), "kernel", ns)
        trial(kern, system.n_states, max(len(swept), 1))
        return kern

    return _cached_kernel((kind, system.rule, system.n_states, fields, swept), system.rule, build)


#: Modified Gram-Schmidt on the columns of Q, adding the log-norms to ``logs`` (source lines,
#: shared by the flow and map tangent kernels).
_MGS_SOURCE = (
    "def mgs(Q, logs):",
    "    n, k = Q.shape",
    "    for c in range(k):",
    "        for d in range(c):",
    "            dot = 0.0",
    "            for i in range(n):",
    "                dot += Q[i, d] * Q[i, c]",
    "            for i in range(n):",
    "                Q[i, c] -= dot * Q[i, d]",
    "        nrm = 0.0",
    "        for i in range(n):",
    "            nrm += Q[i, c] * Q[i, c]",
    "        nrm = np.sqrt(nrm)",
    "        logs[c] += np.log(nrm)",
    "        for i in range(n):",
    "            Q[i, c] /= nrm",
)


def _tangent_source(n, k, has_jac):
    """Source of an RK4 step of (x, Q): x' = f(x), Q' = J(x) Q, with MGS renormalisation."""
    xt, st = _tuple_of("x[{i}]", n), _tuple_of("xs[{i}]", n)
    L = [
        "def stage(t, x, Q, p, fx, fQ, eps):",
        f"    f = rule(t, {xt}, p)",
    ]
    L += [f"    fx[{i}] = f[{i}]" for i in range(n)]
    if has_jac:
        L += [f"    J = jac(t, {xt}, p)"]
        L += ["    for c in range(Q.shape[1]):"]
        for i in range(n):
            terms = " + ".join(f"J[{i}][{m}] * Q[{m}, c]" for m in range(n))
            L += [f"        fQ[{i}, c] = {terms}"]
    else:   # directional central differences of the rule
        L += ["    xs = np.empty_like(x)", "    xm = np.empty_like(x)"]
        L += ["    for c in range(Q.shape[1]):",
              "        for i in range(x.shape[0]):",
              "            xs[i] = x[i] + eps * Q[i, c]",
              "            xm[i] = x[i] - eps * Q[i, c]"]
        L += [f"        fp = rule(t, {st}, p)"]
        L += ["        fm = rule(t, " + _tuple_of("xm[{i}]", n) + ", p)"]
        L += [f"        fQ[{i}, c] = (fp[{i}] - fm[{i}]) / (2.0 * eps)" for i in range(n)]
    L += [
        "",
        *_MGS_SOURCE,
        "",
        "def kernel(x, Q, p, t0, h, n_steps, renorm_every, logs, max_amp):",
        "    n, k = Q.shape",
        "    kx = np.empty((4, n))",
        "    kQ = np.empty((4, n, k))",
        "    xs = np.empty(n)",
        "    Qs = np.empty((n, k))",
        "    h2 = 0.5 * h",
        "    eps = 1e-7",
        "    for step in range(n_steps):",
        "        t = t0 + step * h",
        "        stage(t, x, Q, p, kx[0], kQ[0], eps)",
        "        for s, (hs, ts) in enumerate(((h2, t + h2), (h2, t + h2), (h, t + h))):",
        "            for i in range(n):",
        "                xs[i] = x[i] + hs * kx[s, i]",
        "                for c in range(k):",
        "                    Qs[i, c] = Q[i, c] + hs * kQ[s, i, c]",
        "            stage(ts, xs, Qs, p, kx[s + 1], kQ[s + 1], eps)",
        "        for i in range(n):",
        "            x[i] += h / 6.0 * (kx[0, i] + 2.0 * kx[1, i] + 2.0 * kx[2, i] + kx[3, i])",
        "            for c in range(k):",
        "                Q[i, c] += h / 6.0 * (kQ[0, i, c] + 2.0 * kQ[1, i, c] + 2.0 * kQ[2, i, c] + kQ[3, i, c])",
        "        if (step + 1) % renorm_every == 0:",
        "            mgs(Q, logs)",
        "        for i in range(n):",
        "            if not abs(x[i]) <= max_amp:",
        "                return step + 1",
        "    return n_steps",
    ]
    return "\n".join(L)


def tangent_kernel(system, k=None, *, compiled=True):
    """RK4 kernel for the state and ``k`` tangent vectors, with Gram-Schmidt renormalisation.

    ``kernel(x, Q, p, t0, h, n_steps, renorm_every, logs, max_amp) -> steps_done`` advances
    ``x`` (n,) and ``Q`` (n, k) in place and adds log-norms to ``logs`` (k,) at each
    renormalisation.  With ``compiled=False`` (or without numba) the same source runs as
    plain Python: slow but identical.
    """
    n = system.n_states
    k = n if k is None else int(k)
    use_numba = compiled and numba_available() and system.rule not in _UNSUPPORTED
    key = ("tangent", system.rule, system.jacobian_function(), n, k, use_numba)

    def trial(kern):
        kern(np.zeros(n) + 0.1, np.eye(n)[:, :k].copy(), system.p, 0.0, 1e-4, 1, 1,
             np.zeros(k), 1e300)

    return _generated_kernel(key, system, _tangent_source(n, k, system.has_jacobian),
                             ("stage", "mgs"), trial, use_numba, "tangent")


def _generated_kernel(key, system, source, helpers, trial, use_numba, label):
    """The function ``kernel`` of generated ``source`` (with ``rule`` and, if the system has
    one, ``jac`` in its namespace), cached under ``key``: compiled by numba, ``helpers``
    inlined, when ``use_numba`` and a ``trial(kernel)`` call succeeds; else the same source
    as plain Python (shared by the flow and map tangent kernels)."""
    jac = system.jacobian_function()
    with _LOCK:
        if key in _CACHE:
            return _CACHE[key]
        if use_numba:
            try:
                import numba
                ns = {"np": np, "rule": system.rule}
                if jac is not None:
                    ns["jac"] = jac
                kern = _disk_kernel(source, "kernel", ns, helpers=helpers)
                if kern is None:
                    ns = {"np": np, "rule": _jit_inline(system.rule)}
                    if jac is not None:
                        ns["jac"] = _jit_inline(jac)
                    exec(compile(source, f"<nvlib generated {label}>", "exec"), ns)
                    for name in helpers:
                        ns[name] = numba.njit(inline="always", error_model="numpy")(ns[name])
                    kern = numba.njit(ns["kernel"], error_model="numpy")
                trial(kern)
                _CACHE[key] = kern
                return kern
            except Exception:
                pass
        ns = {"np": np, "rule": system.rule}
        if jac is not None:
            ns["jac"] = jac
        exec(compile(source, f"<nvlib generated {label}>", "exec"), ns)
        _CACHE[key] = ns["kernel"]
        return ns["kernel"]


def _map_source(n):
    xt = _tuple_of("X[{i}, j]", n)
    L = [
        "def kernel(X, p, PV, n_iter, every, samples, max_amp, escaped, k0):",
        "    N = X.shape[1]",
        "    ns = 0",
        "    for it in range(n_iter):",
        "        for j in range(N):",
        "            if escaped[j]:",
        "                continue",
        "            pj = PARAMS",
        f"            y = rule(k0 + it, {xt}, pj)",
    ]
    ok = " and ".join(f"abs(y[{i}]) <= max_amp" for i in range(n))
    L += [f"            if {ok}:"]
    L += [f"                X[{i}, j] = y[{i}]" for i in range(n)]
    L += ["            else:", "                escaped[j] = True"]
    L += [f"                X[{i}, j] = np.nan" for i in range(n)]
    L += _store_sample_lines("(it + 1) % every == 0 or it + 1 == n_iter")
    return "\n".join(L)


def map_kernel(mapping, swept=()):
    """Compiled iteration kernel for a discrete map (or None), like :func:`ensemble_kernel`."""
    def trial(kern, n, n_swept):
        kern(np.zeros((n, 1)) + 0.1, mapping.p, np.zeros((n_swept, 1)) + 0.5, 1, 1,
             np.zeros((n, 2, 1)), 1e300, np.zeros(1, dtype=np.bool_), 0)

    def source(fields, swept_):
        return _map_source(mapping.n_states).replace(
            "PARAMS", _params_expr(fields, swept_) if swept_ else "p")

    return _member_kernel("map", mapping, swept, trial, source)


def _map_tangent_source(n, has_jac):
    xt = _tuple_of("x[{i}]", n)
    L = [
        *_MGS_SOURCE,
        "",
        "def kernel(x, Q, p, n_iter, logs, k0, max_amp):",
        "    n, k = Q.shape",
        "    T = np.empty((n, k))",
        "    for it in range(n_iter):",
        f"        xt = {xt}",
    ]
    if has_jac:
        L += ["        J = jac(k0 + it, xt, p)"]
        L += ["        for c in range(k):"]
        for i in range(n):
            L += [f"            T[{i}, c] = " + " + ".join(f"J[{i}][{m}] * Q[{m}, c]" for m in range(n))]
    else:
        L += ["        eps = 1e-7",
              "        xp = np.empty(n)",
              "        xm = np.empty(n)",
              "        for c in range(k):",
              "            for i in range(n):",
              "                xp[i] = x[i] + eps * Q[i, c]",
              "                xm[i] = x[i] - eps * Q[i, c]",
              "            fp = rule(k0 + it, " + _tuple_of("xp[{i}]", n) + ", p)",
              "            fm = rule(k0 + it, " + _tuple_of("xm[{i}]", n) + ", p)"]
        L += [f"            T[{i}, c] = (fp[{i}] - fm[{i}]) / (2.0 * eps)" for i in range(n)]
    L += ["        y = rule(k0 + it, xt, p)"]
    L += [f"        x[{i}] = y[{i}]" for i in range(n)]
    L += ["        for i in range(n):",
          "            for c in range(k):",
          "                Q[i, c] = T[i, c]",
          "        mgs(Q, logs)",
          "        for i in range(n):",
          "            if not abs(x[i]) <= max_amp:",
          "                return it + 1",
          "    return n_iter"]
    return "\n".join(L)


def map_tangent_kernel(mapping, k=None):
    """Iterate a map and ``k`` tangent vectors with Gram-Schmidt after every step.

    ``kernel(x, Q, p, n_iter, logs, k0, max_amp) -> iterations_done``; compiled when numba
    can type the map's rule, else the same source as plain Python.
    """
    n = mapping.n_states
    k = n if k is None else int(k)
    use_numba = numba_available() and mapping.rule not in _UNSUPPORTED and \
        not getattr(mapping, "_python_only", False)
    key = ("map-tangent", mapping.rule, mapping.jacobian_function(), n, k, use_numba)

    def trial(kern):
        kern(np.zeros(n) + 0.1, np.eye(n)[:, :k].copy(), mapping.p, 1, np.zeros(k), 0, 1e300)

    return _generated_kernel(key, mapping, _map_tangent_source(n, mapping.has_jacobian),
                             ("mgs",), trial, use_numba, "map tangent")


# ---------------------------------------------------------------------------------------
# Lecture 27 (routes to chaos): per-member-step ensemble RK4 with phase-angle accumulation
# and/or one tangent vector (largest Lyapunov exponent).  Self-contained block.
# ---------------------------------------------------------------------------------------
def _phase_tangent_source(n, fields, swept, angle, tangent, i_x, i_v):
    """Source of ``kernel(X, Qv, p, PV, H, W, k0, n_steps, n_skip, every, theta, logs,
    max_amp, escaped)``: members in the outer loop (each with its own step ``H[j]``, so
    members may have different forcing periods), steps inside with the state in locals.

    ``angle``: accumulate into ``theta[j]`` the unwrapped increments of the phase angle
    atan2(-x_v / W[j], x_x) of every step from ``n_skip`` on.  ``tangent``: advance the
    tangent vector ``Qv[:, j]`` with the Jacobian ``jac`` (RK4 stages of q' = J q),
    normalise it every ``every`` steps and add the log-norms (from ``n_skip`` on) to
    ``logs[j]``.  Time of step s is ``(k0 + s) * H[j]``.
    """
    pj = _params_expr(fields, swept) if swept else "p"
    xs = [f"x{i}" for i in range(n)]
    L = [
        "def kernel(X, Qv, p, PV, H, W, k0, n_steps, n_skip, every, theta, logs, max_amp, escaped):",
        "    N = X.shape[1]",
        "    for j in range(N):",
        "        if escaped[j]:",
        "            continue",
        f"        pj = {pj}",
        "        h = H[j]",
        "        h2 = 0.5 * h",
        "        h6 = h / 6.0",
        "        w = W[j]",
    ]
    L += [f"        x{i} = X[{i}, j]" for i in range(n)]
    if tangent:
        L += [f"        q{i} = Qv[{i}, j]" for i in range(n)]
    L += ["        ang0 = np.arctan2(-x%d / w, x%d) if n_skip == 0 else 0.0" % (i_v, i_x),
          "        turns = 0",
          "        lg = 0.0",
          "        for step in range(n_steps):",
          "            t = (k0 + step) * h",
          "            th = t + h2",
          "            t1 = t + h"]

    def stage(label, tt, xin, qin):
        out = [f"            {_vars(label, n)} = rule({tt}, " + _tuple_of(xin, n) + ", pj)"]
        if tangent:
            out += [f"            J{label} = jac({tt}, " + _tuple_of(xin, n) + ", pj)"]
            for i in range(n):
                terms = " + ".join(f"J{label}[{i}][{m}] * ({qin.format(i=m)})" for m in range(n))
                out += [f"            d{label}{i} = {terms}"]
        return out

    L += stage("a", "t", "x{i}", "q{i}")
    L += stage("b", "th", "x{i} + h2 * a{i}", "q{i} + h2 * da{i}")
    L += stage("c", "th", "x{i} + h2 * b{i}", "q{i} + h2 * db{i}")
    L += stage("d", "t1", "x{i} + h * c{i}", "q{i} + h * dc{i}")
    if angle:
        L += [f"            x_old = x{i_x}", f"            v_old = x{i_v}"]
    L += [f"            x{i} = x{i} + h6 * (a{i} + 2.0 * b{i} + 2.0 * c{i} + d{i})" for i in range(n)]
    if tangent:
        L += [f"            q{i} = q{i} + h6 * (da{i} + 2.0 * db{i} + 2.0 * dc{i} + dd{i})"
              for i in range(n)]
    if angle:
        # the principal angle atan2(-v/w, x) jumps by 2 pi only where v changes sign with
        # x < 0: count those jumps (atan2 only in such steps, twice a turn), and add the
        # principal angles at the ends -- exact, as long as a step turns by less than pi
        L += [f"            if (x{i_v} > 0.0) != (v_old > 0.0) and step >= n_skip:",
              f"                dth = np.arctan2(-x{i_v} / w, x{i_x}) - np.arctan2(-v_old / w, x_old)",
              "                if dth > np.pi:",
              "                    turns -= 1",
              "                elif dth < -np.pi:",
              "                    turns += 1",
              "            if step + 1 == n_skip:",
              f"                ang0 = np.arctan2(-x{i_v} / w, x{i_x})"]
    if tangent:
        L += ["            if (step + 1) % every == 0:",
              "                nrm = np.sqrt(" + " + ".join(f"q{i} * q{i}" for i in range(n)) + ")",
              "                if step >= n_skip:",
              "                    lg += np.log(nrm)"]
        L += [f"                q{i} = q{i} / nrm" for i in range(n)]
    ok = " and ".join(f"abs({v}) <= max_amp" for v in xs)
    L += [f"            if not ({ok}):",
          "                escaped[j] = True",
          "                break"]
    L += [f"        X[{i}, j] = x{i}" for i in range(n)]
    if tangent:
        L += [f"        Qv[{i}, j] = q{i}" for i in range(n)]
    L += [(f"        theta[j] += np.arctan2(-x{i_v} / w, x{i_x}) - ang0 + 2.0 * np.pi * turns"
           if angle else "        theta[j] += 0.0"),
          "        logs[j] += lg",
          "    return N"]
    return "\n".join(L)


def phase_tangent_kernel(system, swept=(), *, angle=True, tangent=False, i_x=0, i_v=1):
    """Compiled ensemble RK4 with a step per member, accumulating the phase angle in the
    (x, v/w) plane and/or the stretching of one tangent vector (or None without numba,
    for a rule numba cannot compile, or -- with ``tangent`` -- a system without an
    analytic Jacobian).  Signature and arrays: see :func:`_phase_tangent_source`; compiled
    with ``nogil=True`` so that chunks of members can run on threads.
    """
    if not numba_available() or system.rule in _UNSUPPORTED:
        return None
    jac = system.jacobian_function()
    if tangent and jac is None:
        return None
    n, fields, swept = system.n_states, tuple(system.p._fields), tuple(swept)
    key = ("phase-tangent", system.rule, jac if tangent else None, n, fields, swept,
           bool(angle), bool(tangent), int(i_x), int(i_v))
    with _LOCK:
        if key in _CACHE:
            return _CACHE[key]
        try:
            import numba
            src = _phase_tangent_source(n, fields, swept, angle, tangent, int(i_x), int(i_v))
            plain = {"np": np, "rule": system.rule, "Params": type(system.p)}
            if tangent:
                plain["jac"] = jac
            kern = _disk_kernel(src, "kernel", plain, nogil=True)
            if kern is None:
                ns = {"np": np, "rule": _jit_inline(system.rule), "Params": type(system.p)}
                if tangent:
                    ns["jac"] = _jit_inline(jac)
                exec(compile(src, "<nvlib generated phase-tangent>", "exec"), ns)
                kern = numba.njit(nogil=True, cache=False, error_model="numpy")(ns["kernel"])
            m = max(len(swept), 1)
            kern(np.zeros((n, 1)) + 0.1, np.ones((n, 1)), system.p, np.zeros((m, 1)) + 0.5,
                 np.full(1, 1e-3), np.ones(1), 0, 1, 0, 1, np.zeros(1), np.zeros(1), 1e300,
                 np.zeros(1, dtype=np.bool_))
        except Exception:
            _CACHE[key] = None
            return None
        _CACHE[key] = kern
        return kern
