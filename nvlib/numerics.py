"""Teaching versions of the numerical methods of lecture 5.1 (roots and time stepping).

Lecture 28 (course lecture 5.1) *rolls the key algorithms by hand once*: bisection and
Newton-Raphson for algebraic equations, and the fixed-step Euler / Runge-Kutta /
symplectic family for differential equations.  This module holds those hand-written
versions so that the notebook can show every iterate, count every function evaluation and
*measure* orders of convergence and accuracy.  They are written for clarity, not speed.

After that lecture the course uses the production tools: :func:`scipy.optimize.brentq`,
:func:`scipy.optimize.newton` and :func:`scipy.optimize.root` (through
:func:`nvlib.find_fixed_point`) for roots, and :func:`nvlib.simulate` (over
:func:`scipy.integrate.solve_ivp`, adaptive and stiff solvers) and
:func:`nvlib.integrate_ensemble` (compiled fixed-step RK4) for time response.  Nothing
else in nvlib calls this module.

What is here: ``bisection``, ``newton`` -> :class:`RootResult` (iterates, residuals, status, measured
order of convergence); ``fixed_step`` -> :class:`~nvlib.simulate.Trajectory` with one of
:data:`FIXED_STEP_METHODS`; ``convergence_order`` (slope of log error against log step)
and ``global_error`` -> :class:`OrderStudy` for an order-of-accuracy study.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_int, check_array, check_real, check_t_span
from .results import Result
from .simulate import Trajectory
from .systems import numerical_jacobian

__all__ = ["RootResult", "bisection", "newton", "FIXED_STEP_METHODS", "METHOD_ORDERS",
           "fixed_step", "convergence_order", "OrderStudy", "global_error"]

_EPS = np.finfo(float).eps


# ---------------------------------------------------------------------------------------
# Roots of algebraic equations
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class RootResult(Result):
    """Result of :func:`bisection` or :func:`newton`.

    Attributes
    ----------
    root : float or ndarray
        The last iterate (a float for a scalar problem, an array of shape (n,) for a
        system).
    iterations : int
        Newton steps taken, or midpoints evaluated by bisection.
    history : ndarray
        The iterates: for Newton ``x_0, x_1, ...`` (shape ``(iterations + 1,)``, or
        ``(iterations + 1, n)`` for a system); for bisection the midpoints (shape
        ``(iterations,)``).
    residuals : ndarray
        ``|f(x_k)|`` (the Euclidean norm for a system) at each entry of ``history``.
    converged : bool
        True when the stopping test was met; ``success`` is the same flag.
    status : str
        ``"converged"``, ``"max_iter"`` (no convergence within ``max_iter``),
        ``"diverged"`` (NaN/inf, or the residual grew for several iterations in a row),
        ``"stagnated"`` (the residual stuck for 8 steps while the steps do not shrink) or
        ``"zero_derivative"`` (Newton met f'(x) = 0 or a singular Jacobian).
    message : str
        Human-readable reason.
    method : str
        ``"bisection"`` or ``"newton"``.
    brackets : ndarray, shape (iterations + 1, 2) or None
        The bracket [a_k, b_k] whose midpoint is ``history[k]`` (bisection only).
    """

    root: object
    iterations: int
    history: np.ndarray
    residuals: np.ndarray
    converged: bool
    status: str
    message: str
    method: str
    brackets: np.ndarray | None = None

    @property
    def success(self):
        """Same as ``converged``."""
        return self.converged

    def __repr__(self):
        if np.ndim(self.root) == 0:
            where = f"root={float(self.root):.12g}"
        else:
            where = "root=[" + ", ".join(f"{v:.10g}" for v in np.ravel(self.root)) + "]"
        return (f"RootResult(method={self.method!r}, {where}, iterations={self.iterations}, "
                f"status={self.status!r})")

    def errors(self, exact=None):
        """Error of each iterate.

        Parameters
        ----------
        exact : float or array_like, optional
            The true root.  Without it the error is measured against the final iterate
            (so the last entry, zero, is dropped) -- except for bisection, where the
            half-width of the bracket, the guaranteed bound on ``|x_k - x*|``, is used
            (the distance of the midpoints from the root is not monotone).

        Returns
        -------
        ndarray
            ``|x_k - x*|`` (Euclidean norm for a system).
        """
        hist = np.asarray(self.history, dtype=float)
        if exact is None:
            if self.brackets is not None:
                return 0.5 * np.abs(self.brackets[:, 1] - self.brackets[:, 0])
            ref, hist = np.asarray(self.root, dtype=float), hist[:-1]
        else:
            ref = check_array("exact", exact, ndim=(0, 1))
        diff = hist - ref
        return np.abs(diff) if diff.ndim == 1 else np.linalg.norm(diff, axis=1)

    def convergence_order(self, exact=None, n_pairs=3):
        """Measured order q of convergence, from ``e_{k+1} ~ C e_k^q``.

        The order is the least-squares slope of ``log e_{k+1}`` against ``log e_k`` over
        the last ``n_pairs`` pairs of the final strictly decreasing run of errors above the
        round-off floor (``64 eps max(1, |x*|)``), i.e. over the asymptotic regime.
        Newton's method gives q = 2 at a simple root and q = 1 (with C = 1/2) at a
        double root; bisection gives q = 1 with C = 1/2.

        Parameters
        ----------
        exact : float or array_like, optional
            True root; see :meth:`errors`.
        n_pairs : int
            Number of (e_k, e_{k+1}) pairs used (>= 2 gives a slope; default 3).

        Returns
        -------
        float
            q, or NaN when fewer than two usable pairs are left (e.g. convergence in one
            step, or no convergence).
        """
        n_pairs = check_int("n_pairs", n_pairs, 1)
        e = self.errors(exact)
        scale = max(1.0, float(np.max(np.abs(np.asarray(self.root, dtype=float)))))
        floor = 64 * _EPS * scale
        good = np.isfinite(e) & (e > floor)
        # the last run of consecutive usable, strictly decreasing errors
        end = len(e)
        while end > 0 and not good[end - 1]:
            end -= 1
        start = end - 1
        while start > 0 and good[start - 1] and e[start - 1] > e[start]:
            start -= 1
        run = e[max(start, 0):end]
        if run.size < 3:
            return math.nan
        run = run[-(n_pairs + 1):] if n_pairs + 1 < run.size else run
        if run.size < 3:
            # two points give a ratio, not an order: use the last three
            run = e[end - 3:end]
        x, y = np.log(run[:-1]), np.log(run[1:])
        return float(np.polyfit(x, y, 1)[0])

    def plot(self, ax=None, exact=None, **kwargs):
        """Semi-log plot of the error (and residual) against the iteration; returns lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        e = self.errors(exact)
        kwargs.setdefault("label", self.method)
        kwargs.setdefault("marker", "o")
        lines = ax.semilogy(np.arange(e.size), np.where(e > 0, e, np.nan), **kwargs)
        ax.set_xlabel("iteration k")
        ax.set_ylabel("error |x_k - x*|")
        return lines


def _as_float(value):
    """A user function's value as a float array; NaN when it is not numeric."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return np.asarray(np.nan)


def _safe_call(func, x):
    """Evaluate ``func(x)``; overflow or division by zero in plain Python gives inf/NaN."""
    try:
        return _as_float(func(x))
    except (OverflowError, ZeroDivisionError):
        return np.asarray(np.inf)


def bisection(f, a, b, *, xtol=1e-12, max_iter=200):
    """Root of a scalar function in a bracket [a, b] by repeated halving.

    Each step evaluates ``f`` at the midpoint ``m = (a + b)/2`` and keeps the half in which
    ``f`` changes sign, so the bracket half-width -- a guaranteed bound on the error of the
    midpoint -- halves every step: linear convergence with rate C = 1/2,
    ``e_{k+1} = e_k / 2``, needing ``log2((b - a)/(2 xtol))`` steps.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``, continuous on [a, b].
    a, b : float
        Ends of the bracket (finite, distinct, either order); ``f(a)`` and ``f(b)`` must
        have opposite signs (or one of them be zero).
    xtol : float
        Stop when the bracket half-width is at most ``xtol`` (> 0), or when the bracket
        cannot be halved any more in floating point.
    max_iter : int
        Maximum number of halvings (>= 1).

    Returns
    -------
    RootResult
        ``brackets`` holds each bracket.  A NaN value of ``f`` at a midpoint stops the
        iteration with ``status="diverged"`` (reported, not raised).

    Raises
    ------
    ValueError
        For a non-finite ``a`` or ``b``, ``a == b``, ``f(a)`` or ``f(b)`` NaN, no sign
        change between them, or a bad ``xtol``/``max_iter``.

    Notes
    -----
    A teaching version, written by hand so that lecture 28 can show every bracket; the
    course then uses :func:`scipy.optimize.brentq` (bisection safeguarded by inverse
    quadratic interpolation, as :func:`nvlib.beam_roots` does).

    Examples
    --------
    >>> from nvlib import numerics
    >>> res = numerics.bisection(lambda x: x**3 - 2 * x - 5, 2.0, 3.0)
    >>> round(res.root, 10), res.status
    (2.0945514815, 'converged')
    """
    if not callable(f):
        raise ValueError(f"`f` must be callable as f(x), got {f!r}.")
    a = check_real("a", a)
    b = check_real("b", b)
    if a == b:
        raise ValueError(f"`a` and `b` must differ to form a bracket, got a = b = {a:g}.")
    a, b = min(a, b), max(a, b)
    xtol = check_real("xtol", xtol, 0, low_open=True)
    max_iter = check_int("max_iter", max_iter, 1)
    with np.errstate(all="ignore"):
        fa, fb = float(_safe_call(f, a)), float(_safe_call(f, b))
    for name, x, fx in (("a", a, fa), ("b", b, fb)):
        if math.isnan(fx):
            raise ValueError(f"f(`{name}`) = f({x:g}) is NaN; choose a bracket where f is defined.")
    if fa == 0.0 or fb == 0.0:
        r = a if fa == 0.0 else b
        return RootResult(root=r, iterations=0, history=np.array([r]), residuals=np.array([0.0]),
                          converged=True, status="converged",
                          message="An end of the bracket is an exact root.", method="bisection",
                          brackets=np.array([[r, r]]))
    if np.sign(fa) == np.sign(fb):
        raise ValueError(f"`a` and `b` must bracket a sign change of f: f({a:g}) = {fa:.6g} and "
                         f"f({b:g}) = {fb:.6g} have the same sign.")
    mids, res, brackets = [], [], []
    status, message = "max_iter", f"The bracket half-width is still above xtol after {max_iter} halvings."
    with np.errstate(all="ignore"):
        for _ in range(max_iter):
            m = a + 0.5 * (b - a)
            fm = float(_safe_call(f, m))
            mids.append(m)
            res.append(abs(fm))
            brackets.append((a, b))
            if math.isnan(fm):
                status, message = "diverged", f"f is NaN at the midpoint x = {m:.6g}."
                break
            if fm == 0.0:
                status, message = "converged", "The midpoint is an exact root."
                break
            if 0.5 * (b - a) <= xtol:
                status, message = "converged", f"Bracket half-width {0.5 * (b - a):.3g} <= xtol."
                break
            if not a < m < b:
                status, message = "converged", "The bracket cannot be halved further in floating point."
                break
            if np.sign(fm) == np.sign(fa):
                a, fa = m, fm
            else:
                b = m
    return RootResult(root=float(mids[-1]), iterations=len(mids), history=np.array(mids),
                      residuals=np.array(res), converged=status == "converged", status=status,
                      message=message, method="bisection", brackets=np.array(brackets))


def _scalar_derivative(f, x, fx):
    h = _EPS ** (1 / 3) * max(1.0, abs(x))
    return float((_safe_call(f, x + h) - _safe_call(f, x - h)) / (2 * h))


def _cycle_period(hist, n=4):
    """The period p <= n of a cycle the last 2p iterates repeat exactly (to 1e-12), or 0."""
    h = np.array(hist[-2 * n - 1:], dtype=float).reshape(len(hist[-2 * n - 1:]), -1)
    for p in range(1, n + 1):
        if len(h) >= 2 * p + 1:
            scale = max(1.0, float(np.abs(h[-2 * p - 1:]).max()))
            if np.all(np.abs(h[-p - 1:] - h[-2 * p - 1:-p]) <= 1e-12 * scale):
                return p
    return 0


def _stagnated(res, steps, hist, scale):
    """Stagnation: in the last 8 steps the best residual fell by less than 10 % and the
    steps did not shrink (the largest of the last 4 at least half the largest of the 4
    before), and the iterates are not an exact cycle (that is reported at max_iter)."""
    if len(steps) < 8 or _cycle_period(hist):
        return False
    return (min(res[-8:]) > 0.9 * min(res[:-8])
            and max(steps[-4:]) >= 0.5 * max(steps[-8:-4]))


def newton(f, x0, *, jac=None, tol=1e-12, max_iter=50):
    """Newton-Raphson iteration for f(x) = 0, scalar or vector.

    Scalar: ``x_{k+1} = x_k - f(x_k) / f'(x_k)``.  Vector (``x0`` an array of shape
    (n,), ``f: R^n -> R^n``): solve ``J(x_k) dx = -f(x_k)`` and set ``x_{k+1} = x_k + dx``.
    Near a simple root the error obeys ``e_{k+1} ~ (f''/2f') e_k^2`` (quadratic
    convergence); at a multiple root of multiplicity m it is only linear with rate
    ``1 - 1/m``.

    Parameters
    ----------
    f : callable
        ``f(x) -> float`` (scalar) or ``f(x) -> array (n,)`` (vector).
    x0 : float or array_like, shape (n,)
        Initial guess (finite).
    jac : callable, optional
        ``jac(x) -> f'(x)`` (scalar) or the ``(n, n)`` Jacobian matrix.  Default: central
        differences with step ``eps**(1/3) max(1, |x|)``.
    tol : float
        Converged when the Newton step is at most ``tol * max(1, |x|)`` (> 0) or
        ``f(x) = 0`` exactly.
    max_iter : int
        Maximum number of Newton steps (>= 1).

    Returns
    -------
    RootResult
        Divergence is reported on the result, not raised: ``status="diverged"`` for a
        NaN/inf iterate or residual, or a residual that grew in each of 6 successive
        steps; ``"stagnated"`` when in the last 8 steps the best residual fell by less
        than 10 % while the steps did not shrink (no root nearby, e.g. x^2 + 1 = 0);
        ``"zero_derivative"`` for f'(x) = 0 or a singular Jacobian; ``"max_iter"``
        when the iteration neither converged nor diverged (e.g. a cycle, which the
        message names).

    Raises
    ------
    ValueError
        For a non-finite ``x0``, a ``jac`` that is not callable, or a bad ``tol`` /
        ``max_iter``.

    Notes
    -----
    A teaching version, written by hand so that lecture 28 can record every iterate and
    measure the order of convergence; the course then uses :func:`scipy.optimize.newton`
    (scalar) and :func:`scipy.optimize.root` (systems, used by
    :func:`nvlib.find_fixed_point`).

    Examples
    --------
    >>> from nvlib import numerics
    >>> res = numerics.newton(lambda x: x**3 - 2 * x - 5, 2.0, jac=lambda x: 3 * x**2 - 2)
    >>> round(res.root, 12), res.iterations
    (2.094551481542, 5)
    """
    if not callable(f):
        raise ValueError(f"`f` must be callable as f(x), got {f!r}.")
    if jac is not None and not callable(jac):
        raise ValueError(f"`jac` must be callable as jac(x) or None, got {jac!r}.")
    tol = check_real("tol", tol, 0, low_open=True)
    max_iter = check_int("max_iter", max_iter, 1)
    x = check_array("x0", x0, ndim=(0, 1))
    vector = x.ndim == 1
    x = x.copy() if vector else float(x)

    def residual(fx):
        return float(np.linalg.norm(fx)) if vector else abs(float(fx))

    hist, res, steps = [np.array(x, dtype=float)], [], []
    status, message = "max_iter", f"No convergence within {max_iter} Newton steps."
    growing = 0
    with np.errstate(all="ignore"):
        fx = _safe_call(f, x)
        if vector and fx.shape != x.shape:
            raise ValueError(f"`f` must return an array of shape {x.shape} for `x0` of that "
                             f"shape, got {fx.shape}.")
        res.append(residual(fx))
        for _ in range(max_iter):
            r = res[-1]
            if not math.isfinite(r):
                status, message = "diverged", "The residual became NaN or infinite."
                break
            if r == 0.0:
                status, message = "converged", "f(x) = 0 exactly."
                break
            if vector:
                J = (_as_float(jac(x)) if jac is not None
                     else numerical_jacobian(lambda t, z, p: _safe_call(f, z), 0.0, x, None))
                if J.shape != (x.size, x.size) or not np.all(np.isfinite(J)):
                    status, message = "diverged", "The Jacobian is not finite (or has the wrong shape)."
                    break
                try:
                    dx = np.linalg.solve(J, -fx)
                except np.linalg.LinAlgError:
                    status, message = "zero_derivative", "The Jacobian is singular."
                    break
                if np.linalg.cond(J) > 1 / _EPS:
                    status, message = "zero_derivative", "The Jacobian is singular to machine precision."
                    break
                step = float(np.linalg.norm(dx))
                scale = max(1.0, float(np.linalg.norm(x)))
            else:
                d = float(_as_float(jac(x))) if jac is not None else _scalar_derivative(f, x, fx)
                if d == 0.0 or not math.isfinite(d):
                    status, message = "zero_derivative", f"f'(x) = {d:g} at x = {x:.6g}: no Newton step."
                    break
                dx = -float(fx) / d
                step, scale = abs(dx), max(1.0, abs(x))
            x = x + dx
            if vector:
                x = np.asarray(x, dtype=float)
            fx = _safe_call(f, x)
            hist.append(np.array(x, dtype=float))
            res.append(residual(fx))
            if not (math.isfinite(res[-1]) and np.all(np.isfinite(x))):
                status, message = "diverged", "The iterate or the residual became NaN or infinite."
                break
            if step <= tol * scale:
                status, message = "converged", f"Newton step {step:.3g} <= tol * max(1, |x|)."
                break
            growing = growing + 1 if res[-1] > res[-2] else 0
            if growing >= 6:
                status, message = "diverged", "The residual grew in 6 successive steps."
                break
            steps.append(step)
            if _stagnated(res, steps, hist, scale):
                status, message = "stagnated", (
                    f"Stagnated: the best residual of the last 8 steps, {min(res[-8:]):.3g}, "
                    f"is not 10 % below the best before, {min(res[:-8]):.3g}, while the steps "
                    f"do not shrink (last {step:.3g}): no root near the iterates (e.g. "
                    "x^2 + 1 = 0 over the reals).")
                break
    if status == "max_iter":
        p = _cycle_period(hist)
        if p:
            message += f" The iterates cycle with period {p}."
    history = np.array(hist)
    root = history[-1].copy() if vector else float(history[-1])
    return RootResult(root=root, iterations=len(hist) - 1, history=history,
                      residuals=np.array(res), converged=status == "converged", status=status,
                      message=message, method="newton")


# ---------------------------------------------------------------------------------------
# Fixed-step time integration
# ---------------------------------------------------------------------------------------
#: The schemes of :func:`fixed_step`.
FIXED_STEP_METHODS = ("euler", "heun", "midpoint", "rk4", "symplectic_euler", "verlet")
#: Their orders of accuracy (global error ~ dt^order).
METHOD_ORDERS = {"euler": 1, "heun": 2, "midpoint": 2, "rk4": 4, "symplectic_euler": 1,
                 "verlet": 2}
_STAGES = {"euler": 1, "heun": 2, "midpoint": 2, "rk4": 4, "symplectic_euler": 1, "verlet": 2}


def _check_mechanical(system, t0, x0):
    n = system.n_states
    if n % 2:
        raise ValueError(f"`method` 'symplectic_euler'/'verlet' needs a mechanical system with "
                         f"states (q1, v1, q2, v2, ...); {system.name} has {n} states.")
    with np.errstate(all="ignore"):
        probe = x0 + np.linspace(0.31, 0.73, n)           # a generic state besides x0
        for state in (x0, probe):
            dq = system.rhs(t0, state)[0::2]
            if not np.allclose(dq, state[1::2], rtol=1e-12, atol=1e-12):
                raise ValueError(
                    f"`method` 'symplectic_euler'/'verlet' needs dq_i/dt = v_i with states "
                    f"ordered (q1, v1, q2, v2, ...); {system.name} {system.states} is not of "
                    "that form.")


def fixed_step(system, x0, t_span, dt, method="rk4", *, sample_every=1, max_amplitude=1e6):
    """Integrate ``system`` at a fixed step with a hand-written one-step scheme.

    For ``x' = f(t, x)`` and step ``h``:

    ======================  =======================================================  =====
    method                  one step                                                 order
    ======================  =======================================================  =====
    ``euler``               x + h f(t, x)                                            1
    ``heun``                k1 = f(t, x), k2 = f(t+h, x+h k1); x + h (k1+k2)/2       2
    ``midpoint``            k1 = f(t, x), k2 = f(t+h/2, x+h k1/2); x + h k2          2
    ``rk4``                 classical Runge-Kutta, 4 stages                          4
    ``symplectic_euler``    v += h a(t, q, v), then q += h v (new v)                 1
    ``verlet``              velocity Verlet: half kick, drift, half kick             2
    ======================  =======================================================  =====

    The last two are for mechanical systems with states ordered (q1, v1, q2, v2, ...) and
    ``dq_i/dt = v_i`` (every nvlib oscillator); the accelerations ``a`` are the odd rows
    of the system's rule.  For a separable Hamiltonian (forces independent of velocity)
    they are symplectic: the energy error stays bounded, oscillating, over arbitrarily
    long times, while the explicit Runge-Kutta schemes drift.  With velocity-dependent
    forces (damping) Verlet uses the half-step velocity in the second kick, which is only
    first-order accurate in the damping term.

    Parameters
    ----------
    system : System
    x0 : array_like, shape (n_states,)
        Initial state (finite).
    t_span : float or (float, float)
        Duration ``T`` from t = 0, or ``(t0, tf)`` with ``tf > t0``.
    dt : float
        Step (> 0); adjusted slightly so that ``round((tf - t0)/dt)`` steps reach ``tf``
        exactly (the step used is ``traj.extras["dt"]``).
    method : str
        One of :data:`FIXED_STEP_METHODS`.
    sample_every : int
        Keep every this many steps (the final step is always kept).
    max_amplitude : float
        The integration stops with ``status="escaped"`` as soon as a state leaves
        ``|x_i| <= max_amplitude`` or becomes NaN/inf (the escaping state is kept when it
        is finite), as in :func:`nvlib.simulate`.

    Returns
    -------
    Trajectory
        ``nfev`` counts the evaluations of the rule; ``extras`` holds ``method``, ``dt``
        and ``n_steps``.

    Raises
    ------
    ValueError
        For an unknown ``method``, a non-mechanical system with a symplectic method, a bad
        ``x0`` / ``t_span`` / ``dt`` / ``sample_every`` / ``max_amplitude``.

    Notes
    -----
    A teaching version, written by hand so that lecture 28 can measure orders of accuracy
    and energy drift scheme by scheme; the course then integrates with :func:`nvlib.simulate`
    (:func:`scipy.integrate.solve_ivp`: ``RK45``, ``DOP853``, ``Radau``, ``LSODA``) and,
    for ensembles, the compiled RK4 of :func:`nvlib.integrate_ensemble` (the same
    classical RK4 as ``method="rk4"`` here).

    Examples
    --------
    >>> import nvlib as nv
    >>> from nvlib import numerics
    >>> traj = numerics.fixed_step(nv.LinearSDOF(k=1.0), [1.0, 0.0], 1.0, 0.1, "rk4")
    >>> round(float(traj["x"][-1]), 6), traj.nfev
    (0.540303, 40)
    """
    if method not in FIXED_STEP_METHODS:
        raise ValueError(f"`method` must be one of {FIXED_STEP_METHODS}, got {method!r}.")
    x0 = system.check_state(x0)
    t0, tf = check_t_span(t_span)
    if tf <= t0:
        raise ValueError(f"`t_span` must be increasing (t0, tf) with tf > t0, got {t_span!r}.")
    dt = check_real("dt", dt, 0, low_open=True)
    every = check_int("sample_every", sample_every, 1)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if np.any(np.abs(x0) > max_amplitude):
        raise ValueError(f"`x0` exceeds `max_amplitude` = {max_amplitude:g}.")
    n_steps = max(1, int(round((tf - t0) / dt)))
    h = (tf - t0) / n_steps
    if method in ("symplectic_euler", "verlet"):
        _check_mechanical(system, t0, x0)

    rule, p = system.rule, system.p
    asarray = np.asarray

    def f(t, x):
        return asarray(rule(t, x, p), dtype=float)

    def step_euler(t, x):
        return x + h * f(t, x)

    def step_heun(t, x):
        k1 = f(t, x)
        k2 = f(t + h, x + h * k1)
        return x + (0.5 * h) * (k1 + k2)

    def step_midpoint(t, x):
        k1 = f(t, x)
        return x + h * f(t + 0.5 * h, x + (0.5 * h) * k1)

    def step_rk4(t, x):
        k1 = f(t, x)
        k2 = f(t + 0.5 * h, x + (0.5 * h) * k1)
        k3 = f(t + 0.5 * h, x + (0.5 * h) * k2)
        k4 = f(t + h, x + h * k3)
        return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def step_symplectic_euler(t, x):
        new = x.copy()
        new[1::2] = x[1::2] + h * f(t, x)[1::2]          # kick with the old position
        new[0::2] = x[0::2] + h * new[1::2]              # drift with the new velocity
        return new

    def step_verlet(t, x):
        half = x.copy()
        half[1::2] = x[1::2] + (0.5 * h) * f(t, x)[1::2]
        half[0::2] = x[0::2] + h * half[1::2]
        half[1::2] = half[1::2] + (0.5 * h) * f(t + h, half)[1::2]
        return half

    step = {"euler": step_euler, "heun": step_heun, "midpoint": step_midpoint,
            "rk4": step_rk4, "symplectic_euler": step_symplectic_euler,
            "verlet": step_verlet}[method]

    n_keep = n_steps // every + 2
    times = np.empty(n_keep)
    states = np.empty((n_keep, system.n_states))
    times[0], states[0] = t0, x0
    k, x, done = 1, x0.copy(), 0
    status, success = "completed", True
    message = "The integration reached the end of t_span."
    with np.errstate(all="ignore"):
        for i in range(1, n_steps + 1):
            x = step(t0 + (i - 1) * h, x)
            done = i
            out = not np.all(np.abs(x) <= max_amplitude)      # also True for NaN
            if out or i % every == 0 or i == n_steps:
                if np.all(np.isfinite(x)):
                    times[k], states[k] = t0 + i * h, x
                    k += 1
            if out:
                status, success = "escaped", False
                message = (f"The trajectory escaped: a state left |x_i| <= {max_amplitude:g} "
                           f"(or became NaN/inf) at t = {t0 + i * h:.6g} (integration stopped "
                           "there).")
                break
    return Trajectory(t=times[:k].copy(), x=states[:k].T.copy(), states=system.states,
                      system=system, success=success, status=status, message=message,
                      nfev=_STAGES[method] * done,
                      extras={"method": method, "dt": h, "n_steps": done})


# ---------------------------------------------------------------------------------------
# Order of accuracy
# ---------------------------------------------------------------------------------------
def convergence_order(step_sizes, errors):
    """Order of accuracy: least-squares slope of ``log(error)`` against ``log(step)``.

    For a method of order p the global error behaves like ``C h^p`` once ``h`` is small
    enough (and the error is above round-off), so the points lie on a line of slope p in
    a log-log plot.

    Parameters
    ----------
    step_sizes, errors : array_like, shape (n,)
        At least two positive, finite values each, with at least two distinct steps.

    Returns
    -------
    float
        The slope p.

    Examples
    --------
    >>> from nvlib import numerics
    >>> round(numerics.convergence_order([0.1, 0.05, 0.025], [1e-2, 2.5e-3, 6.25e-4]), 6)
    2.0
    """
    h = check_array("step_sizes", step_sizes, ndim=1, min_size=2)
    e = check_array("errors", errors, ndim=1, min_size=2)
    if e.size != h.size:
        raise ValueError(f"`errors` must have as many values as `step_sizes` ({h.size}), got {e.size}.")
    if np.any(h <= 0):
        raise ValueError("All `step_sizes` must be positive.")
    if np.any(e <= 0):
        raise ValueError("All `errors` must be positive (an error of 0 has no logarithm).")
    if np.ptp(h) == 0:
        raise ValueError("`step_sizes` must contain at least two different values.")
    return float(np.polyfit(np.log(h), np.log(e), 1)[0])


@dataclass(frozen=True, repr=False)
class OrderStudy(Result):
    """Result of :func:`global_error`: global error at ``t_span`` against the step.

    Attributes
    ----------
    method : str
    dt : ndarray
        Steps actually used (see :func:`fixed_step`).
    error : ndarray
        Max-norm error of the state at ``t_span``.
    nfev : ndarray of int
        Rule evaluations of each run.
    order : float
        :func:`convergence_order` of (dt, error).
    """

    method: str
    dt: np.ndarray
    error: np.ndarray
    nfev: np.ndarray
    order: float

    def __repr__(self):
        return f"OrderStudy(method={self.method!r}, {self.dt.size} steps, order={self.order:.3f})"

    def plot(self, ax=None, **kwargs):
        """Log-log plot of error against step; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("label", f"{self.method} (slope {self.order:.2f})")
        kwargs.setdefault("marker", "o")
        lines = ax.loglog(self.dt, self.error, **kwargs)
        ax.set_xlabel("step h")
        ax.set_ylabel("global error at t_span")
        return lines


def global_error(system, x0, t_span, method, dts, exact):
    """Global error of :func:`fixed_step` at ``t_span`` for several steps.

    Parameters
    ----------
    system : System
    x0 : array_like
        Initial state.
    t_span : float
        Integration from t = 0 to ``t_span`` (> 0).
    method : str
        One of :data:`FIXED_STEP_METHODS`.
    dts : array_like
        Steps (> 0), at least two different.
    exact : callable or array_like
        ``exact(t) -> state`` (shape (n_states,)) or the exact state at ``t_span``.

    Returns
    -------
    OrderStudy
        Errors are ``max_i |x_i(t_span) - exact_i|``; ``order`` their log-log slope.

    Raises
    ------
    ValueError
        For bad arguments, or a run that escapes or ends with zero error.

    Examples
    --------
    >>> import nvlib as nv
    >>> from nvlib import numerics
    >>> osc = nv.LinearSDOF(k=1.0)
    >>> exact = lambda t: [np.cos(t), -np.sin(t)]
    >>> study = numerics.global_error(osc, [1, 0], 5.0, "heun", [0.02, 0.01, 0.005], exact)
    >>> round(study.order, 1)
    2.0
    """
    if method not in FIXED_STEP_METHODS:
        raise ValueError(f"`method` must be one of {FIXED_STEP_METHODS}, got {method!r}.")
    dts = check_array("dts", dts, ndim=1, min_size=2)
    if np.any(dts <= 0):
        raise ValueError("All `dts` must be positive.")
    t_span = check_real("t_span", t_span, 0, low_open=True)
    x0 = system.check_state(x0)
    ref = exact(t_span) if callable(exact) else exact
    ref = check_array("exact", ref, ndim=1)
    if ref.size != system.n_states:
        raise ValueError(f"`exact` must give {system.n_states} state components, got {ref.size}.")
    used, errs, nfev = [], [], []
    for dt in dts:
        traj = fixed_step(system, x0, t_span, float(dt), method)
        if not traj.success:
            raise ValueError(f"The run with dt = {dt:g} did not complete ({traj.status}); use "
                             "smaller `dts`.")
        used.append(traj.extras["dt"])
        errs.append(float(np.max(np.abs(traj.final_state - ref))))
        nfev.append(traj.nfev)
    used, errs = np.array(used), np.array(errs)
    return OrderStudy(method=method, dt=used, error=errs, nfev=np.array(nfev),
                      order=convergence_order(used, errs))
