"""Package-internal: an equilibrium followed over a given grid of parameter values.

Used by :func:`nvlib.trace_determinant_path` and :func:`nvlib.eigenvalue_path`, which
need the equilibrium and its Jacobian at the very values a lecture asks for (a natural
parameter stepping with a tangent predictor).  Folds are not passed: the tracking stops
there with status "lost branch"; :func:`nvlib.continue_equilibria` goes round them.
"""
from __future__ import annotations

import math

import numpy as np

from ._validation import check_array, check_real
from .equilibria import find_fixed_point
from .systems import System

_EPS3 = np.finfo(float).eps ** (1 / 3)


def follow_equilibria(system, param, values, x0, x0_tol=1e-6):
    """Equilibrium at each value of ``param``: Newton (find_fixed_point) from a tangent
    predictor.  Returns (x (n, N), J (n, n, N), status, message, n_ok)."""
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    if not isinstance(param, str) or param not in system.params:
        raise ValueError(f"Unknown parameter `param` = {param!r}; parameters are "
                         f"{tuple(system.params)}.")
    if system.period is not None or getattr(system, "is_map", False):
        raise ValueError(f"{system!r} must be an autonomous flow (no forcing period, not a map).")
    values = check_array("values", values, ndim=1)
    x0_tol = check_real("x0_tol", x0_tol, 0, low_open=True)
    n, N = system.n_states, values.size
    first = system.with_params(**{param: float(values[0])})
    x0 = first.check_state(x0, "x0")
    res = float(np.max(np.abs(first.rhs(0.0, x0))))
    if not res <= x0_tol * (1.0 + float(np.max(np.abs(x0)))):
        raise ValueError(f"`x0` = {x0.tolist()} is not an equilibrium at {param} = "
                         f"{values[0]:g}: max |f(x0)| = {res:.3g}, allowed <= {x0_tol:g} "
                         "(relative); locate it first with nv.find_fixed_point.")
    X = np.full((n, N), np.nan)
    J = np.full((n, n, N), np.nan)
    status, msg = "completed", f"followed the equilibrium over all {N} values of {param}."
    x_prev, lam_prev, slope = x0, float(values[0]), np.zeros(n)
    k_ok = 0
    for k, lam in enumerate(values):
        lam = float(lam)
        s = system.with_params(**{param: lam})
        guess = x_prev + slope * (lam - lam_prev)
        fp = find_fixed_point(s, guess)
        L = math.hypot(float(np.linalg.norm(slope * (lam - lam_prev))), lam - lam_prev)
        if not fp.success:
            status, msg = "lost branch", (f"no equilibrium near the branch at {param} = {lam:g} "
                                          f"(last found at {param} = {lam_prev:g}): "
                                          f"{fp.message}; past a fold?")
            break
        if k > 0 and np.linalg.norm(fp.x - guess) > 0.5 * L + 1e-8 * (1 + np.linalg.norm(fp.x)):
            status, msg = "lost branch", (f"the Newton solution at {param} = {lam:g} jumped "
                                          f"away from the predicted point ({fp.x.tolist()} vs "
                                          f"{guess.tolist()}): another branch; past a fold?")
            break
        X[:, k] = fp.x
        J[:, :, k] = fp.jacobian
        k_ok = k + 1
        # tangent dx/dlam = -J^-1 f_lam for the next predictor
        h = _EPS3 * max(1.0, abs(lam))
        try:
            fa = system.with_params(**{param: lam - h}).rhs(0.0, fp.x)
            fb = system.with_params(**{param: lam + h}).rhs(0.0, fp.x)
            fl = (fb - fa) / (2 * h)
        except ValueError:
            fl = np.zeros(n)
        try:
            slope = np.linalg.solve(fp.jacobian, -fl)
        except np.linalg.LinAlgError:
            slope = np.zeros(n)
        if not np.all(np.isfinite(slope)):
            slope = np.zeros(n)
        x_prev, lam_prev = fp.x, lam
    return values, X, J, status, msg, k_ok
