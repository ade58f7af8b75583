r"""Numerical continuation: follow a solution branch of F(u, lam) = 0 as lam varies.

A branch of solutions of :math:`\mathbf F(\mathbf u, \lambda) = \mathbf 0`,
:math:`\mathbf F:\mathbb R^n\times\mathbb R\to\mathbb R^n`, is a curve in
:math:`(\mathbf u, \lambda)` space.  Three kinds of problems share this form:

* ``kind="equilibrium"``: fixed points of :math:`\dot{\mathbf u} = \mathbf F(\mathbf u,
  \lambda)`; stability from the eigenvalues of :math:`\mathbf F_{\mathbf u}`;
* ``kind="map"``: fixed points of a map, :math:`\mathbf F = \mathbf g(\mathbf u, \lambda)
  - \mathbf u`; stability from the multipliers, eigenvalues of
  :math:`\mathbf g_{\mathbf u} = \mathbf F_{\mathbf u} + \mathbf I`;
* ``kind="periodic"``: periodic orbits, :math:`\mathbf F = \boldsymbol\varphi_T(\mathbf u)
  - \mathbf u` (stroboscopic map of a forced system); stability from the Floquet
  multipliers, eigenvalues of the monodromy matrix :math:`\mathbf F_{\mathbf u} +
  \mathbf I`.

:func:`continuation` traces a branch by natural-parameter continuation (step
:math:`\lambda`, correct :math:`\mathbf u`) or by pseudo-arclength continuation (step
along the curve, correct both), detects folds and bifurcations on the way and refines
their location.  :func:`continue_equilibria` and :func:`continue_periodic_orbits` build
:math:`\mathbf F` from an nvlib :class:`~nvlib.systems.System` and one of its parameters.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, replace

import numpy as np

from ._validation import (check_array, check_int, check_iterations, check_real, check_samples,
                          check_sign, check_special_point, check_state_index)
from .floquet import simulate_variational
from .results import ResponseCurve
from .systems import System

__all__ = ["continuation", "continue_equilibria", "continue_periodic_orbits", "continue_limit_cycles",
           "switch_branch", "branch_values_at", "Branch",
           "SpecialPoint"]

_METHODS = ("arclength", "natural")
_KINDS = ("equilibrium", "periodic", "map", "algebraic")
_SUCCESS = ("completed", "lam_range reached", "max_steps")
_EPS3 = np.finfo(float).eps ** (1 / 3)


# ---------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------
def branch_values_at(x, y, x0):
    """All values of ``y`` where the polyline ``(x, y)`` of a branch crosses ``x = x0``.

    A branch traced round its folds takes several values at one abscissa (a response
    curve has up to three amplitudes at one forcing frequency); each segment of the
    polyline that spans ``x0`` contributes one linearly interpolated value.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        The branch, in the order it was traced.
    x0 : float
        The abscissa.

    Returns
    -------
    ndarray
        The distinct values (rounded to 1e-10), ascending; empty when the branch does not
        reach ``x0``.

    Examples
    --------
    >>> branch_values_at([0.0, 2.0, 1.0, 3.0], [0.0, 2.0, 3.0, 5.0], 1.5)
    array([1.5, 2.5, 3.5])
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    x_a, x_b, y_a, y_b = x[:-1], x[1:], y[:-1], y[1:]
    spans = (np.minimum(x_a, x_b) <= x0) & (x0 <= np.maximum(x_a, x_b)) & (x_a != x_b)
    s = (x0 - x_a[spans]) / (x_b[spans] - x_a[spans])
    return np.unique(np.round(y_a[spans] + s * (y_b[spans] - y_a[spans]), 10))


@dataclass(frozen=True, repr=False)
class SpecialPoint:
    """A fold, bifurcation or jump point of a response curve or :class:`Branch`.

    Attributes
    ----------
    kind : str
        ``"fold"``, ``"branch point"``, ``"hopf"`` (equilibria); ``"cyclic fold"``,
        ``"branch point"``, ``"period doubling"``, ``"neimark-sacker"`` (periodic orbits);
        ``"fold"``, ``"branch point"``, ``"period doubling"``, ``"neimark-sacker"`` (maps);
        ``"jump"`` (a simulated sweep leaving a branch).
    index : int
        The special point lies between branch points ``index`` and ``index + 1``
        (for a natural-continuation fold: at the last point, ``index``).
    u : ndarray, shape (n,)
        State (or unknowns, e.g. Fourier coefficients) at the special point.
    lam : float
        Parameter value at the special point (also available as ``value``).
    eigenvalues : ndarray or None
        Eigenvalues (equilibria) or multipliers (maps, periodic orbits) there; for a Hopf
        point the imaginary part of the critical pair is the frequency of the emerging
        oscillation in rad/s.
    refined : bool
        True when located by a root finder on the branch (to about 1e-10 in arclength);
        False when only bracketed (linear interpolation, or the failure point of natural
        continuation).
    amplitude : float
        The response amplitude there, as the curve that owns the point measures it (nan
        until the owner fills it in).
    """

    kind: str
    index: int
    u: np.ndarray
    lam: float
    eigenvalues: np.ndarray | None = None
    refined: bool = True
    amplitude: float = float("nan")

    @property
    def value(self):
        """The parameter value, ``lam``."""
        return self.lam

    def __repr__(self):
        u = ", ".join(f"{v:.6g}" for v in np.atleast_1d(self.u))
        a = f", amplitude={self.amplitude:.6g}" if np.isfinite(self.amplitude) else ""
        return (f"SpecialPoint({self.kind!r}, lam={self.lam:.8g}{a}, u=[{u}], "
                f"index={self.index})")


@dataclass(frozen=True, repr=False)
class Branch(ResponseCurve):
    """A solution branch traced by :func:`continuation`.

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`):
    ``param``, ``values`` (= ``lam``), ``amplitude``, ``stable``, ``special_points``,
    ``amplitudes_at``, ``stable_at``, ``state_at`` (the interpolated unknowns ``u``),
    ``fold_window``, ``peak``.

    Attributes
    ----------
    u : ndarray, shape (n, n_points)
        Solutions along the branch, in branch order: one column per point (the unknowns
        first, as every nvlib result; ``u[0]`` is the first unknown along the branch).
    lam : ndarray, shape (n_points,)
        Parameter values.
    stable : ndarray of bool, shape (n_points,)
        Stability of each point (see ``kind``).
    eigenvalues : ndarray, shape (m, n_points)
        Eigenvalues (equilibria) or multipliers (maps, periodic orbits) at each point;
        a list (one array per point) when their number varies.
    tangents : ndarray, shape (n + 1, n_points)
        Unit tangents :math:`(\\dot{\\mathbf u}, \\dot\\lambda)` of the branch.
    special_points : tuple of SpecialPoint
        Folds and bifurcations in branch order, with ``amplitude`` filled in.
    status : str
        Why the continuation stopped: ``"lam_range reached"``, ``"completed"`` (the
        branch closed on itself), ``"max_steps"``, ``"step too small"`` (pseudo-arclength
        could not continue with ``ds >= ds_min``: the branch is lost there), ``"lost
        branch"`` (natural continuation failed, usually at a fold), ``"stagnated"`` (the
        corrector's residual stalled above ``tol`` at the noise level of F),
        ``"escaped"`` (the branch ran past ``max_amplitude``), for limit cycles
        (:func:`continue_limit_cycles`) ``"period_diverged"``, ``"period_collapsed"`` and
        ``"equilibrium"``, or ``"failed"`` (:func:`switch_branch` could not leave the old
        branch; a start off any branch raises ``ValueError`` naming ``x0``).  The points
        computed before the stop are kept.
    reason : str
        Readable explanation of ``status`` (also available as ``message``).
    success : bool
        True for the first three statuses.
    method, kind : str
        As passed to :func:`continuation`.
    param_name : str
        Name of the parameter (axis label; also ``param``).
    state_names : tuple of str or None
        Names of the components of ``u``.
    amplitude : ndarray, shape (n_points,), optional
        The amplitude of each point; default the first unknown ``u[0]``.  For periodic
        orbits :meth:`with_orbit_amplitudes` sets it to half the peak-to-peak excursion.
    problem : dict or None
        How the wrapper that traced the branch built its equations, for
        :func:`switch_branch` and :meth:`with_orbit_amplitudes`: ``{"type": "forced",
        "t0", "period_multiple", "rtol", "atol", "max_amplitude"}``
        (:func:`continue_periodic_orbits`) or ``{"type": "limit cycle", "phase_index",
        "phase_value", ...}`` (:func:`continue_limit_cycles`, whose ``u`` holds the state
        at the section and, as its last row ``u[-1]``, the period in s); None for a branch
        of :func:`continuation` itself or of :func:`continue_equilibria`.
    """

    u: np.ndarray
    lam: np.ndarray
    stable: np.ndarray
    eigenvalues: object
    tangents: np.ndarray
    special_points: tuple
    status: str
    reason: str
    success: bool
    method: str
    kind: str
    param_name: str = "λ"
    state_names: tuple | None = None
    amplitude: np.ndarray | None = None
    problem: dict | None = None

    def __post_init__(self):
        u = np.asarray(self.u, dtype=float)
        if self.amplitude is None:
            amp = u[0].copy() if u.ndim == 2 and u.shape[0] else np.zeros(self.lam.size)
            object.__setattr__(self, "amplitude", amp)
        specials = tuple(self.special_points)
        object.__setattr__(self, "special_points", specials)
        filled = tuple(replace(sp, amplitude=self._amplitude_of(sp)) for sp in specials)
        object.__setattr__(self, "special_points", filled)

    def _amplitude_of(self, sp):
        if self.n_points < 2:
            return float(self.amplitude[0]) if self.n_points else float("nan")
        i = min(max(sp.index, 0), self.n_points - 2)
        a = np.append(self.u[:, i], self.lam[i])
        b = np.append(self.u[:, i + 1], self.lam[i + 1])
        p = np.append(sp.u, sp.lam)
        th = np.clip(np.linalg.norm(p - a) / max(np.linalg.norm(b - a), 1e-300), 0, 1)
        return float(self.amplitude[i] + th * (self.amplitude[i + 1] - self.amplitude[i]))

    @property
    def message(self):
        """Same as ``reason``."""
        return self.reason

    @property
    def param(self):
        """Name of the parameter, ``param_name``."""
        return self.param_name

    @property
    def values(self):
        """The parameter values, ``lam``."""
        return self.lam

    def _state(self, i, s, value):
        return self.u[:, i] + s * (self.u[:, i + 1] - self.u[:, i])

    def with_orbit_amplitudes(self, system, component=0, n_points=257):
        """The branch of periodic orbits with ``amplitude`` = half the peak-to-peak
        excursion of one state over one period (each orbit integrated from ``u`` with
        :func:`nvlib.simulate` at its parameter value).

        Parameters
        ----------
        system : System
            The system continued (``with_params(**{param: value})`` gives each point).
        component : int or str
            State whose excursion is measured.
        n_points : int
            Samples per period.

        Returns
        -------
        Branch
        """
        from .simulate import simulate
        if not isinstance(system, System):
            raise ValueError(f"`system` must be the nvlib System the branch was traced for, got "
                             f"{type(system).__name__}.")
        if self.param_name not in system.params:
            raise ValueError(f"`system` has no parameter {self.param_name!r} (the branch's); "
                             f"its parameters are {tuple(system.params)}.")
        k = check_state_index("component", component, system.states)
        n_points = check_samples(n_points, "n_points", low=3)
        prob = self.problem or {}
        limit_cycle = prob.get("type") == "limit cycle"
        m = int(prob.get("period_multiple", 1))
        t0 = float(prob.get("t0", 0.0))
        n = system.n_states
        if self.u.shape[0] < n:
            raise ValueError(f"`system` has {n} states, more than the branch's {self.u.shape[0]} "
                             "unknowns: pass the system the branch was traced for.")
        out = []
        for i, W in enumerate(self.lam):
            s = system.with_params(**{self.param_name: float(W)})
            if limit_cycle:
                T = float(self.u[n, i])
            elif s.period is None:
                raise ValueError(f"`system` is not periodically forced at {self.param_name} = "
                                 f"{W:g}: with_orbit_amplitudes needs periodic orbits.")
            else:
                T = m * s.period
            x = simulate(s, self.u[:n, i], (t0, t0 + T), n_points=int(n_points)).x[k]
            out.append(0.5 * (x.max() - x.min()))
        clean = tuple(replace(sp, amplitude=float("nan")) for sp in self.special_points)
        return replace(self, amplitude=np.array(out), special_points=clean)

    def __repr__(self):
        sp = ", ".join(f"{p.kind} at {self.param_name}={p.lam:.6g}" for p in self.special_points)
        rng = (f"{self.param_name} in [{self.lam.min():.6g}, {self.lam.max():.6g}], "
               if self.lam.size else "")
        return (f"Branch({self.kind}, {self.method}, {self.n_points} points, {rng}"
                f"special=[{sp}], status={self.status!r})")

    def _values(self, component, norm):
        if norm is None:
            idx = component
            if isinstance(component, str):
                if self.state_names is None or component not in self.state_names:
                    raise ValueError(f"Unknown `component` {component!r}; states are "
                                     f"{self.state_names}.")
                idx = self.state_names.index(component)
            if not -self.u.shape[0] <= int(idx) < self.u.shape[0]:
                raise ValueError(f"`component` = {component} out of range for "
                                 f"{self.u.shape[0]} components.")
            label = self.state_names[idx] if self.state_names else f"u[{idx}]"
            return (lambda v: v[idx]), label
        if isinstance(norm, str):
            if norm == "l2":
                return (lambda v: float(np.linalg.norm(v))), "‖u‖"
            if norm == "max":
                return (lambda v: float(np.max(np.abs(v)))), "max |u_i|"
            raise ValueError(f"`norm` must be None, 'l2', 'max', a callable or an array, "
                             f"got {norm!r}.")
        if callable(norm):
            return norm, getattr(norm, "__name__", "norm(u)")
        return None, "value"

    def plot(self, component=None, ax=None, norm=None, color=None, label=None,
             annotate=True, **kwargs):
        """Draw the branch against the parameter: stable solid, unstable dashed.

        Parameters
        ----------
        component : int or str, optional
            Component of ``u`` on the vertical axis (when ``norm`` is None); default the
            branch's ``amplitude`` (which is ``u[0]`` unless set).
        ax : matplotlib Axes, optional
        norm : None, "l2", "max", callable or array_like, optional
            Vertical coordinate instead of a component: the Euclidean or max norm of
            ``u``, ``norm(u)`` for each point, or precomputed values (one per point, e.g.
            orbit amplitudes).
        annotate : bool
            Mark the special points and write their kind.

        Returns
        -------
        list of matplotlib artists
        """
        from .plotting import get_ax, plot_branch
        ax = get_ax(ax)
        if component is None and norm is None:
            func, ylabel = None, ("amplitude" if self.state_names is None
                                  else self._values(0, None)[1])
            y = np.asarray(self.amplitude, dtype=float)
        else:
            func, ylabel = self._values(0 if component is None else component, norm)
            if func is None:
                y = check_array("norm", norm, ndim=1, finite=False)
                if y.size != self.n_points:
                    raise ValueError(f"`norm` values must have one entry per point "
                                     f"({self.n_points}), got {y.size}.")
            else:
                y = np.array([func(v) for v in self.u.T], dtype=float)
        artists = plot_branch(self.lam, y, self.stable, ax=ax, color=color, label=label,
                              **kwargs)
        color = artists[0].get_color() if artists else color
        if annotate:
            for sp in self.special_points:
                if func is not None:
                    ys = func(sp.u)
                else:       # interpolate the plotted values along the segment
                    i = min(sp.index, self.n_points - 2)
                    a = np.append(self.u[:, i], self.lam[i])
                    b = np.append(self.u[:, i + 1], self.lam[i + 1])
                    p = np.append(sp.u, sp.lam)
                    th = np.clip(np.linalg.norm(p - a) / max(np.linalg.norm(b - a), 1e-300), 0, 1)
                    ys = y[i] + th * (y[i + 1] - y[i])
                artists += ax.plot([sp.lam], [ys], "o", color=color, markerfacecolor="white",
                                   markersize=7, zorder=5)
                artists.append(ax.annotate(sp.kind, (sp.lam, ys), textcoords="offset points",
                                           xytext=(6, 6), fontsize=8, color=color))
        ax.set_xlabel(self.param_name)
        ax.set_ylabel(ylabel)
        return artists


# ---------------------------------------------------------------------------------------
# The tracer
# ---------------------------------------------------------------------------------------
class _Failure(Exception):
    """A corrector failure; ``kind`` is ``"stagnated"`` when Newton's residual stalled at the
    noise level (corrections below sqrt(tol)), else None."""

    def __init__(self, message, kind=None):
        super().__init__(message)
        self.kind = kind


def _crosses(a, b):
    """Sign change between consecutive test-function values (a zero at ``b`` counts)."""
    if not (np.isfinite(a) and np.isfinite(b)):
        return False
    return (a < 0 <= b) or (a > 0 >= b)


class _Tracer:
    """Newton correctors, tangents, spectra and test functions for one problem."""

    def __init__(self, F, jac, n, kind, stability, exclude_trivial, tol, max_newton):
        self.F, self.jac, self.n, self.kind = F, jac, n, kind
        self.stability, self.exclude_trivial = stability, exclude_trivial
        self.tol, self.max_newton = tol, max_newton

    # -- evaluations -------------------------------------------------------------------
    def residual(self, u, lam):
        with np.errstate(all="ignore"):
            r = np.asarray(self.F(u, lam), dtype=float)
        if r.shape != (self.n,):
            raise ValueError(f"`F` must return an array of shape ({self.n},), got {r.shape}.")
        return r

    def jacobian(self, u, lam):
        n = self.n
        if self.jac is not None:
            with np.errstate(all="ignore"):
                J = np.asarray(self.jac(u, lam), dtype=float)
            if J.shape == (n, n + 1):
                return J[:, :n], J[:, n]
            if J.shape == (n, n):
                return J, self._dF_dlam(u, lam)
            raise ValueError(f"`jac` must return F_u of shape ({n}, {n}) or [F_u | F_lam] of "
                             f"shape ({n}, {n + 1}), got {J.shape}.")
        cols = []
        for j in range(n):
            h = _EPS3 * max(1.0, abs(u[j]))
            e = np.zeros(n)
            e[j] = h
            cols.append((self.residual(u + e, lam) - self.residual(u - e, lam)) / (2 * h))
        return np.column_stack(cols), self._dF_dlam(u, lam)

    def _dF_dlam(self, u, lam):
        h = _EPS3 * max(1.0, abs(lam))
        return (self.residual(u, lam + h) - self.residual(u, lam - h)) / (2 * h)

    # -- Newton correctors -------------------------------------------------------------
    def correct(self, y_pred, t=None, lam_fixed=None, max_dist=np.inf):
        """Newton from ``y_pred`` on F = 0 plus the arclength condition t.(y - y_pred) = 0
        (``t`` given) or with lam fixed at ``lam_fixed``.

        Returns (y, iterations, Fu, Flam); raises _Failure with a reason.
        """
        n, tol = self.n, self.tol
        y = np.array(y_pred, dtype=float)
        if lam_fixed is not None:
            y[n] = lam_fixed
        dy_norm = dy_prev = np.inf
        history, noise = [], math.sqrt(tol)
        for it in range(self.max_newton + 1):
            u, lam = y[:n].copy(), float(y[n])
            r = self.residual(u, lam)
            if not np.all(np.isfinite(r)):
                raise _Failure(f"F is not finite at lam = {lam:.6g}")
            Fu, Fl = self.jacobian(u, lam)
            if not (np.all(np.isfinite(Fu)) and np.all(np.isfinite(Fl))):
                raise _Failure(f"the Jacobian is not finite at lam = {lam:.6g}")
            g = float(t @ (y - y_pred)) if t is not None else 0.0
            res = max(float(np.max(np.abs(r))), abs(g))
            scale = 1.0 + float(np.max(np.abs(y)))
            small_step = dy_norm <= tol * scale
            if res <= tol or (small_step and res <= noise):
                return y, it, Fu, Fl
            history.append((res, dy_norm))
            # stagnation: the residual fell by less than 10 % in 3 iterations while the
            # corrections are at the noise level -- F is noisier than tol
            if it >= 3 and res > 0.9 * history[-4][0] \
                    and max(d for _, d in history[-3:]) <= noise * scale:
                raise _Failure(f"Newton stagnated at max |F| = {res:.3g} > tol = {tol:.3g} "
                               f"(corrections of {dy_norm:.2g}, at the noise level of F)",
                               kind="stagnated")
            if it == self.max_newton:
                raise _Failure(f"Newton did not converge in {self.max_newton} iterations "
                               f"(max |F| = {res:.3g})")
            if t is not None:
                A = np.vstack([np.column_stack([Fu, Fl]), t])
                b = -np.append(r, g)
            else:
                A, b = Fu, -r
            try:
                with np.errstate(all="ignore"):
                    dy = np.linalg.solve(A, b)
            except np.linalg.LinAlgError:
                dy = np.linalg.lstsq(A, b, rcond=None)[0]
            if not np.all(np.isfinite(dy)):
                raise _Failure("singular Newton matrix")
            if t is not None:
                y += dy
            else:
                y[:n] += dy
            dy_prev, dy_norm = dy_norm, float(np.max(np.abs(dy)))
            if it >= 2 and dy_norm > dy_prev and dy_norm > noise * scale:
                raise _Failure("Newton is not contracting")
            if np.linalg.norm(y - y_pred) > max_dist:
                raise _Failure("the corrector diverged from the predicted point")

    def tangent(self, Fu, Fl, t_ref=None, direction=1):
        """Unit null vector of [F_u | F_lam], oriented along ``t_ref`` (or ``direction``)."""
        n = self.n
        A = np.column_stack([Fu, Fl])
        t = None
        if t_ref is not None:
            try:
                z = np.linalg.solve(np.vstack([A, t_ref]), np.append(np.zeros(n), 1.0))
                if np.all(np.isfinite(z)) and np.linalg.norm(z) > 0:
                    t = z / np.linalg.norm(z)
            except np.linalg.LinAlgError:
                t = None
        if t is None:
            t = np.linalg.svd(A)[2][-1]
        if t_ref is not None:
            if t @ t_ref < 0:
                t = -t
        elif t[n] * direction < 0:
            t = -t
        return t

    # -- stability and test functions --------------------------------------------------
    def spectrum(self, u, lam, Fu):
        if self.stability is not None:
            ev = np.atleast_1d(np.asarray(self.stability(u, lam), dtype=complex)).ravel()
        elif self.kind in ("equilibrium", "algebraic"):
            ev = np.linalg.eigvals(Fu).astype(complex)
        else:
            ev = np.linalg.eigvals(Fu + np.eye(self.n)).astype(complex)
        if self.exclude_trivial and ev.size:
            ev = np.delete(ev, int(np.argmin(np.abs(ev - 1.0))))
        key = -ev.real if self.kind == "equilibrium" else -np.abs(ev)
        return ev[np.lexsort((-ev.imag, key))]

    def is_stable(self, ev):
        if self.kind == "algebraic":
            return True                    # no dynamics: stability is not defined
        if not np.all(np.isfinite(ev)):
            return False
        if self.kind == "equilibrium":
            return bool(np.all(ev.real < 0))
        return bool(np.all(np.abs(ev) < 1))

    def tests(self, ev, t):
        """Test functions whose sign changes mark special points."""
        out = {"tlam": float(t[-1])}
        complex_ = np.abs(ev.imag) > 1e-8 * np.maximum(1.0, np.abs(ev))
        if self.kind == "algebraic":       # folds and branch points only
            out["real"] = float(np.prod(ev).real)
            out["n_unstable"] = 0
            out["neg"] = 1.0
            return out
        if self.kind == "equilibrium":
            out["real"] = float(np.prod(ev).real)
            out["n_unstable"] = int(np.sum(ev.real > 0))
            c = ev[complex_]
            out["complex"] = float(c[np.argmin(np.abs(c.real))].real) if c.size else np.nan
        else:
            out["real"] = float(np.prod(ev - 1.0).real)
            out["neg"] = float(np.prod(ev + 1.0).real)
            out["n_unstable"] = int(np.sum(np.abs(ev) > 1))
            c = ev[complex_]
            out["complex"] = (float(np.abs(c[np.argmin(np.abs(np.abs(c) - 1))]) - 1)
                              if c.size else np.nan)
        return out

    def names(self):
        if self.kind == "equilibrium":
            return {"fold": "fold", "complex": "hopf"}
        if self.kind == "periodic":
            return {"fold": "cyclic fold", "complex": "neimark-sacker"}
        return {"fold": "fold", "complex": "neimark-sacker"}


class _Point:
    __slots__ = ("y", "t", "ev", "tests", "stable", "Fu", "Fl")

    def __init__(self, y, t, ev, tests, stable, Fu=None, Fl=None):
        self.y, self.t, self.ev, self.tests, self.stable = y, t, ev, tests, stable
        self.Fu, self.Fl = Fu, Fl


def _make_point(tr, y, Fu, Fl, t_ref, direction=1):
    t = tr.tangent(Fu, Fl, t_ref, direction)
    ev = tr.spectrum(y[:-1].copy(), float(y[-1]), Fu)
    return _Point(y.copy(), t, ev, tr.tests(ev, t), tr.is_stable(ev), Fu, Fl)


def _events(tr, a, b, method):
    """Special points between consecutive points a and b: list of (name, test key)."""
    names = tr.names()
    ta, tb = a.tests, b.tests
    fold = method == "arclength" and _crosses(ta["tlam"], tb["tlam"])
    real = _crosses(ta["real"], tb["real"])
    neg = tr.kind not in ("equilibrium", "algebraic") and _crosses(ta["neg"], tb["neg"])
    out = []
    if real and fold:           # det F_u and the tangent turn together: a fold
        out.append((names["fold"], "tlam"))
    elif real:                  # det F_u changes sign, the tangent does not: branch point
        out.append(("branch point", "real"))
    elif fold:                  # the tangent turns, det F_u does not: the bordered
        out.append(("branch point", "tlam"))   # determinant changed sign (pitchfork turn)
    if neg:
        out.append(("period doubling", "neg"))
    if abs(tb["n_unstable"] - ta["n_unstable"]) - int(real) - int(neg) >= 2:
        out.append((names["complex"], "complex"))
    return out


def _refine(tr, a, b, key, method, refine):
    """Locate the zero of test function ``key`` between points a and b.

    Arclength: points y(s) on the hyperplanes t_a.(y - y_a) = s, s in [0, s_b];
    natural: points at fixed lam between lam_a and lam_b.  Brent's method on s.
    Returns (y, eigenvalues, refined).
    """
    fa, fb = a.tests[key], b.tests[key]
    n = tr.n
    if method == "arclength":
        S = float(a.t @ (b.y - a.y))
    else:
        S = float(b.y[n] - a.y[n])
    found = {}

    def point(s):
        if method == "arclength":
            y_p = a.y + s * a.t
            y, _, Fu, Fl = tr.correct(y_p, t=a.t, max_dist=abs(S) + 1e-12)
        else:
            th = s / S
            y_p = a.y + th * (b.y - a.y)
            y, _, Fu, Fl = tr.correct(y_p, lam_fixed=a.y[n] + s, max_dist=abs(S) + 1e-12)
        p = _make_point(tr, y, Fu, Fl, a.t)
        # at a branch point the tangent is not defined (two branches cross): do not test it
        if key != "real" and p.t @ a.t < 0.7:
            raise _Failure("the corrector left the branch segment")
        found[s] = p
        return p

    def psi(s):
        if s == 0.0:
            return fa
        if s == S:
            return fb
        v = point(s).tests[key]
        if not np.isfinite(v):
            raise _Failure("test function undefined")
        return v

    if refine and key == "real" and np.isfinite(fa) and np.isfinite(fb) and fa * fb < 0 \
            and S != 0:
        # a branch point: the bordered corrector is singular at the point itself, so do
        # not converge onto it -- bracket it by the Illinois method to 1e-3 of the segment,
        # then interpolate linearly between the two (well-conditioned) bracketing points
        try:
            s_lo, g_lo, s_hi, g_hi, side = 0.0, fa, S, fb, 0
            p_lo = p_hi = None
            for _ in range(30):
                if abs(s_hi - s_lo) <= 1e-3 * abs(S):
                    break
                s_new = s_lo - g_lo * (s_hi - s_lo) / (g_hi - g_lo)
                s_new = min(max(s_new, min(s_lo, s_hi)), max(s_lo, s_hi))
                q = point(s_new)
                g = q.tests[key]
                if not np.isfinite(g):
                    raise _Failure("test function undefined")
                if g * g_lo > 0:
                    s_lo, g_lo, p_lo = s_new, g, q
                    if side == -1:
                        g_hi *= 0.5
                    side = -1
                else:
                    s_hi, g_hi, p_hi = s_new, g, q
                    if side == 1:
                        g_lo *= 0.5
                    side = 1
            s_root = s_lo - g_lo * (s_hi - s_lo) / (g_hi - g_lo)
            d = 1e-3 * abs(S)                  # two points well away from the singular one
            p_lo, p_hi = point(s_root - d), point(s_root + d)
            ga, gb = p_lo.tests[key], p_hi.tests[key]
            if not ga * gb < 0:
                raise _Failure("the test function has no sign change around its root")
            th = ga / (ga - gb)
            y = p_lo.y + th * (p_hi.y - p_lo.y)
            Fu, _ = tr.jacobian(y[:n].copy(), float(y[n]))
            return y, tr.spectrum(y[:n].copy(), float(y[n]), Fu), True
        except (_Failure, ValueError, np.linalg.LinAlgError, ZeroDivisionError):
            pass
    if refine and np.isfinite(fa) and np.isfinite(fb) and fa * fb <= 0 and S != 0:
        try:
            if fb == 0:
                return b.y.copy(), b.ev.copy(), True
            from scipy.optimize import brentq
            s = brentq(psi, 0.0, S, xtol=1e-12, rtol=4 * np.finfo(float).eps, maxiter=60)
            p = found.get(s) or point(s)
            return p.y, p.ev, True
        except (_Failure, ValueError, RuntimeError, np.linalg.LinAlgError):
            # the bordered corrector is singular at a branch point itself: accept the
            # closest point Brent reached when its test value is tiny
            # closest point Brent reached: interpolate linearly between two well-conditioned
            # points on either side of it (the test function is smooth there)
            good = [(abs(p.tests[key]), s_) for s_, p in found.items()
                    if np.isfinite(p.tests[key])]
            if key == "real" and good:
                best, s_ = min(good)
                if best <= 1e-3 * max(abs(fa), abs(fb)):
                    try:
                        d = 1e-3 * abs(S)
                        lo_, hi_ = point(s_ - d), point(s_ + d)
                        ga, gb = lo_.tests[key], hi_.tests[key]
                        if ga * gb <= 0 and ga != gb:
                            th = ga / (ga - gb)
                            y = lo_.y + th * (hi_.y - lo_.y)
                            Fu, _ = tr.jacobian(y[:n].copy(), float(y[n]))
                            return y, tr.spectrum(y[:n].copy(), float(y[n]), Fu), True
                    except (_Failure, ValueError, np.linalg.LinAlgError):
                        pass
    th = fa / (fa - fb) if (np.isfinite(fa) and np.isfinite(fb) and fa != fb) else 0.5
    th = min(max(th, 0.0), 1.0)
    return a.y + th * (b.y - a.y), None, False


# ---------------------------------------------------------------------------------------
# Public entry point
# ---------------------------------------------------------------------------------------
def _check_range(lam_range, lam0):
    rng = check_array("lam_range", lam_range, shape=(2,), finite=False)
    if np.any(np.isnan(rng)) or not rng[0] < rng[1]:
        raise ValueError(f"`lam_range` must be (low, high) with low < high (infinite bounds "
                         f"allowed), got {lam_range!r}.")
    if not rng[0] <= lam0 <= rng[1]:
        raise ValueError(f"`lam0` = {lam0:g} lies outside `lam_range` = "
                         f"({rng[0]:g}, {rng[1]:g}).")
    return float(rng[0]), float(rng[1])


def continuation(F, x0, lam0, *, jac=None, method="arclength", ds=0.01, ds_min=1e-6,
                 ds_max=0.1, lam_range=(-np.inf, np.inf), max_steps=500, direction=+1,
                 tol=1e-10, max_newton=12, stability=None, kind="equilibrium",
                 exclude_trivial=False, refine=True, param_name="λ", state_names=None,
                 max_amplitude=None):
    r"""Trace a solution branch of :math:`\mathbf F(\mathbf u, \lambda) = \mathbf 0`.

    **Natural-parameter continuation** (``method="natural"``) steps the parameter,
    :math:`\lambda_{k+1} = \lambda_k \pm \Delta s`, predicts :math:`\mathbf u` by the
    secant through the last two points (the tangent
    :math:`-\mathbf F_{\mathbf u}^{-1}\mathbf F_\lambda` at the first) and corrects it by
    Newton's method on :math:`\mathbf F(\mathbf u, \lambda_{k+1}) = \mathbf 0`.  It cannot
    pass a fold, where :math:`\mathbf F_{\mathbf u}` is singular and the branch turns
    back: there it stops with ``status="lost branch"`` (a step that would jump to another
    branch is rejected, never accepted silently).

    **Pseudo-arclength continuation** (``method="arclength"``, Keller's method) treats
    :math:`\mathbf y = (\mathbf u, \lambda)` alike.  The unit tangent
    :math:`\dot{\mathbf y}_k` spans the null space of
    :math:`[\mathbf F_{\mathbf u}\;\mathbf F_\lambda]`; the predictor is
    :math:`\mathbf y_k + \Delta s\,\dot{\mathbf y}_k` and the corrector solves, by Newton,

    .. math::

        \mathbf F(\mathbf y) = \mathbf 0, \qquad
        \dot{\mathbf y}_k^{\mathsf T}(\mathbf y - \mathbf y_k) - \Delta s = 0,

    whose bordered Jacobian :math:`\begin{bmatrix}\mathbf F_{\mathbf u} & \mathbf
    F_\lambda\\ \dot{\mathbf u}_k^{\mathsf T} & \dot\lambda_k\end{bmatrix}` stays regular
    at folds, so the branch is followed round them.

    The step adapts: it grows by 1.5 (up to ``ds_max``) after a corrector that needed at
    most 3 iterations, shrinks after a slow one, and is halved and retried when the
    corrector fails, moves more than ds/2 from the predictor or turns the tangent by more
    than about 37 degrees; below ``ds_min`` the continuation stops and says why.

    **Special points** are detected by sign changes of test functions between consecutive
    points and located by Brent's method along the branch (``refine=True``):

    * fold: the :math:`\lambda`-component of the tangent changes sign (arclength);
    * a real eigenvalue through 0 (equilibria), i.e. :math:`\det\mathbf F_{\mathbf u}`
      changes sign, or a real multiplier through +1 (maps, periodic orbits): a
      ``"fold"`` (``"cyclic fold"`` for periodic orbits) when it coincides with the turn
      of the tangent, otherwise a ``"branch point"`` (pitchfork, transcritical);
    * a multiplier through -1: ``"period doubling"`` (maps, periodic orbits);
    * a complex pair through the imaginary axis (``"hopf"``) or the unit circle
      (``"neimark-sacker"``): the number of unstable eigenvalues changes by 2.

    Parameters
    ----------
    F : callable
        ``F(u, lam) -> array of shape (n,)`` with ``u`` of shape ``(n,)``.
    x0 : array_like, shape (n,)
        Guess of a solution at ``lam0`` (corrected by Newton first).
    lam0 : float
        Starting parameter value.
    jac : callable, optional
        ``jac(u, lam)`` returning :math:`\mathbf F_{\mathbf u}` (n, n) or
        :math:`[\mathbf F_{\mathbf u}\,|\,\mathbf F_\lambda]` (n, n + 1); missing parts by
        central differences (step :math:`\epsilon^{1/3}\max(1, \lvert z\rvert)`).
    method : {"arclength", "natural"}
    ds, ds_min, ds_max : float
        Initial, smallest and largest step, ``0 < ds_min <= ds <= ds_max``: arclength in
        the Euclidean norm of :math:`(\mathbf u, \lambda)` ("arclength"), or the parameter
        step ("natural").
    lam_range : (float, float)
        The continuation stops on reaching either bound (the last point lies on it).
    max_steps : int
        Largest number of continuation steps.
    direction : {+1, -1}
        Initial direction: towards increasing (+1) or decreasing (-1) :math:`\lambda`.
    tol : float
        Newton tolerance on :math:`\max_i\lvert F_i\rvert` (a correction below
        ``tol`` relative with :math:`\lvert\mathbf F\rvert \le \sqrt{\text{tol}}` is also
        accepted, for F with numerical noise).
    max_newton : int
        Largest number of Newton iterations per corrector.
    stability : callable, optional
        ``stability(u, lam) -> eigenvalues`` (equilibria) or multipliers (maps, periodic
        orbits).  Default: eigenvalues of :math:`\mathbf F_{\mathbf u}` (equilibria) or of
        :math:`\mathbf F_{\mathbf u} + \mathbf I` (maps and periodic orbits).
    kind : {"equilibrium", "periodic", "map", "algebraic"}
        Equilibria are stable when every eigenvalue has a negative real part; maps and
        periodic orbits when every multiplier lies inside the unit circle.  ``"algebraic"``:
        a plain equation F(u, lambda) = 0 with no dynamics behind it (a harmonic-balance
        residual, an equilibrium condition solved for its own sake): only folds and branch
        points are reported, and ``stable`` is all True (not defined).
    exclude_trivial : bool
        Drop the multiplier closest to +1 before the stability tests (periodic orbits of
        autonomous systems); alternatively let ``stability`` return the others only.
    refine : bool
        Locate special points by Brent's method (else by linear interpolation).
    param_name : str
        Parameter name for plots.
    state_names : sequence of str, optional
        Names of the components of ``u`` for plots.
    max_amplitude : float, optional
        Escape threshold: the branch stops with ``status="escaped"`` at the first point
        with :math:`\max_i\lvert u_i\rvert` above it, or :math:`\lvert\lambda\rvert`
        above it on a side where ``lam_range`` is unbounded (the branch runs off to
        infinity).  Default :math:`10^6\max(1, \max_i\lvert x_{0,i}\rvert,
        \lvert\lambda_0\rvert)`.

    Returns
    -------
    Branch
        Failures (no solution at the start, a lost branch, a step below ``ds_min``) are
        reported with ``success=False``, ``status`` and ``reason``; nothing is raised.
        The statuses of a failure: ``"step too small"`` (arclength: no step down to
        ``ds_min`` is accepted -- the branch is lost there), ``"lost branch"`` (natural:
        the same, usually at a fold), ``"stagnated"`` (the corrector's residual stalls
        above ``tol`` with corrections at the noise level for every step down to
        ``ds_min``: F is noisier than ``tol``), ``"escaped"`` (see ``max_amplitude``).
        The points computed until then are kept.

    Raises
    ------
    ValueError
        For an empty or non-finite ``x0``, a non-finite ``lam0``, ``ds <= 0`` or
        outside ``[ds_min, ds_max]``, an unknown ``method`` or ``kind``, a bad
        ``lam_range`` or ``direction``, or ``F`` returning the wrong shape.

    Notes
    -----
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, ch. 4 (predictors,
    correctors, step control) and ch. 5 (test functions, branch points); Allgower & Georg
    (1990), *Numerical Continuation Methods*, ch. 2 and 8; Kuznetsov (2004),
    *Elements of Applied Bifurcation Theory*, ch. 10; Nayfeh & Balachandran (1995),
    *Applied Nonlinear Dynamics*, sec. 6.1.  The fold/branch-point distinction rests on
    :math:`\det\mathbf F_{\mathbf u} = \dot\lambda\,\det
    \begin{bmatrix}\mathbf F_{\mathbf u} & \mathbf F_\lambda\\ \dot{\mathbf y}^{\mathsf T}
    \end{bmatrix}` (Cramer's rule): the first factor changes sign at a fold, the second at
    a simple branch point.  Each step is assumed to cross at most one special point of
    each kind; keep ``ds_max`` small compared with their spacing.

    Examples
    --------
    The saddle-node :math:`\dot x = \lambda - x^2`, followed round its fold:

    >>> import numpy as np
    >>> from nvlib.continuation import continuation
    >>> br = continuation(lambda u, lam: np.array([lam - u[0]**2]), [1.0], 1.0,
    ...                   direction=-1, lam_range=(-1.0, 1.0))
    >>> fold = br.special("fold")[0]
    >>> br.status, abs(fold.lam) < 1e-8, bool(br.stable[0]), bool(br.stable[-1])
    ('lam_range reached', True, True, False)
    """
    args = dict(locals())
    return _trace(monitor=None, **args)


def _trace(F, x0, lam0, *, jac, method, ds, ds_min, ds_max, lam_range, max_steps, direction,
           tol, max_newton, stability, kind, exclude_trivial, refine, param_name, state_names,
           max_amplitude, monitor):
    """The body of :func:`continuation`; ``monitor`` (or None) is an object with
    ``check(y)`` -> None or (status, reason) to stop after an accepted point, and
    ``explain(points, status, reason)`` -> (status, reason) for a failed end."""
    if not callable(F):
        raise ValueError(f"`F` must be callable as F(u, lam), got {F!r}.")
    x0 = np.atleast_1d(check_array("x0", x0, ndim=(0, 1)))
    lam0 = check_real("lam0", lam0)
    if max_amplitude is None:
        max_amplitude = 1e6 * max(1.0, float(np.max(np.abs(x0))), abs(lam0))
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if method not in _METHODS:
        raise ValueError(f"`method` must be one of {_METHODS}, got {method!r}.")
    if kind not in _KINDS:
        raise ValueError(f"`kind` must be one of {_KINDS}, got {kind!r}.")
    ds_min = check_real("ds_min", ds_min, 0, low_open=True)
    ds_max = check_real("ds_max", ds_max, ds_min)
    ds = check_real("ds", ds, 0, low_open=True)
    if not ds_min <= ds <= ds_max:
        raise ValueError(f"`ds` = {ds:g} must lie in [ds_min, ds_max] = [{ds_min:g}, {ds_max:g}].")
    lo, hi = _check_range(lam_range, lam0)
    max_steps = check_iterations(max_steps, "max_steps")
    direction = check_sign("direction", direction)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    max_newton = check_int("max_newton", max_newton, 1, 1000)
    if jac is not None and not callable(jac):
        raise ValueError("`jac` must be callable as jac(u, lam) or None.")
    if stability is not None and not callable(stability):
        raise ValueError("`stability` must be callable as stability(u, lam) or None.")
    n = x0.size
    tr = _Tracer(F, jac, n, kind, stability, bool(exclude_trivial), tol, max_newton)
    tr.residual(x0, lam0)                       # shape check: raises for a wrong F
    labels = dict(param_name=str(param_name),
                  state_names=None if state_names is None else tuple(state_names))

    def finish(points, specials, status, reason):
        if monitor is not None and status not in _SUCCESS:
            status, reason = monitor.explain([p.y for p in points], status, reason)
        N = len(points)
        ev = [p.ev for p in points]
        same = len({e.size for e in ev}) <= 1
        eig = np.array(ev, dtype=complex).reshape(N, -1).T if same and N else ev
        return Branch(u=np.array([p.y[:n] for p in points]).reshape(N, n).T,
                      lam=np.array([p.y[n] for p in points], dtype=float),
                      stable=np.array([p.stable for p in points], dtype=bool),
                      eigenvalues=eig,
                      tangents=np.array([p.t for p in points]).reshape(N, n + 1).T,
                      special_points=specials, status=status, reason=reason,
                      success=status in _SUCCESS, method=method, kind=kind, **labels)

    # starting point
    try:
        y0, _, Fu, Fl = tr.correct(np.append(x0, lam0), lam_fixed=lam0)
    except _Failure as exc:
        raise ValueError(f"`x0` is not on (or near) a branch: no solution of F(u, lam0) = 0 "
                         f"was found from it at lam0 = {lam0:g} ({exc}). Start from a "
                         "solution, e.g. one found by a solver or a simulation.") from None
    points = [_make_point(tr, y0, Fu, Fl, None, direction)]
    specials = []

    def accept(p):
        """Append p (and its special points); (status, reason) when the branch must stop
        there (escape, or the monitor's verdict), else None."""
        a = points[-1]
        points.append(p)
        for name, key in _events(tr, a, p, method):
            y, ev, refined = _refine(tr, a, p, key, method, refine)
            specials.append(SpecialPoint(kind=name, index=len(points) - 2, u=y[:n].copy(),
                                         lam=float(y[n]), eigenvalues=ev, refined=refined))
        big = float(np.max(np.abs(p.y[:n])))
        lam_p = float(p.y[n])
        if big > max_amplitude or (abs(lam_p) > max_amplitude
                                   and (lam_p > 0 and hi == np.inf or lam_p < 0 and lo == -np.inf)):
            what = (f"max |u_i| = {big:.3g}" if big > max_amplitude
                    else f"|{param_name}| = {abs(lam_p):.3g}")
            return "escaped", (f"the branch runs off to infinity: {what} exceeds max_amplitude = "
                               f"{max_amplitude:.3g} at {param_name} = {lam_p:.8g} (the points "
                               "up to there are kept).")
        return None if monitor is None else monitor.check(p.y)

    def boundary_point(a, y_far):
        """The branch point at the lam bound crossed between a and y_far, or None."""
        bound = hi if y_far[n] > hi else lo
        if abs(bound - a.y[n]) <= 1e-14 * max(1.0, abs(bound)):
            return None
        th = (bound - a.y[n]) / (y_far[n] - a.y[n])
        try:
            y, _, Fu_, Fl_ = tr.correct(a.y + th * (y_far - a.y), lam_fixed=bound,
                                        max_dist=np.linalg.norm(y_far - a.y) + 1e-12)
        except _Failure:
            return None
        return _make_point(tr, y, Fu_, Fl_, a.t)

    def in_range(lam):
        return lo <= lam <= hi

    status, reason = "max_steps", f"stopped after max_steps = {max_steps} steps."
    step = ds
    if method == "arclength":
        y_start, t_start = points[0].y.copy(), points[0].t.copy()
        max_dist = 0.0
        steps = 0
        while steps < max_steps:
            a = points[-1]
            y_p = a.y + step * a.t
            why = why_kind = None
            if not in_range(y_p[n]):
                p = boundary_point(a, y_p)
                if p is not None and (p.t @ a.t) > 0.8:
                    stop = accept(p)
                    status, reason = stop or ("lam_range reached",
                                              f"reached {param_name} = {p.y[n]:g}.")
                    break
            try:
                y, its, Fu, Fl = tr.correct(y_p, t=a.t, max_dist=4 * step)
                if np.linalg.norm(y - y_p) > 0.5 * step + 1e-12:
                    raise _Failure("the corrector moved too far from the predictor")
                p = _make_point(tr, y, Fu, Fl, a.t)
                if p.t @ a.t < 0.8:
                    raise _Failure("the tangent turned too sharply")
            except _Failure as exc:
                why, why_kind = str(exc), exc.kind
            if why is not None:
                step *= 0.5
                if step < ds_min:
                    status = "step too small"
                    reason = (f"the step fell below ds_min = {ds_min:g} at {param_name} = "
                              f"{a.y[n]:.8g}: the branch is lost there (last failure: {why}).")
                    if why_kind == "stagnated":
                        status, reason = "stagnated", _stagnation_reason(param_name, a.y[n],
                                                                         ds_min, why)
                    break
                continue
            if not in_range(p.y[n]):
                q = boundary_point(a, p.y)
                stop = accept(q) if q is not None else None
                status, reason = stop or ("lam_range reached",
                                          f"reached {param_name} = {points[-1].y[n]:g}.")
                break
            stop = accept(p)
            steps += 1
            if stop:
                status, reason = stop
                break
            d0 = float(np.linalg.norm(p.y - y_start))
            max_dist = max(max_dist, d0)
            if steps > 3 and max_dist > 4 * ds_max and d0 < step and p.t @ t_start > 0.8:
                status, reason = "completed", "the branch closed on itself (returned to the start)."
                break
            if its <= 3:
                step = min(1.5 * step, ds_max)
            elif its >= max(5, max_newton // 2):
                step = max(0.7 * step, ds_min)
    else:
        steps = 0
        slope = None
        while steps < max_steps:
            a = points[-1]
            lam_new = a.y[n] + direction * step
            clipped = not in_range(lam_new)
            if clipped:
                lam_new = hi if lam_new > hi else lo
                if abs(lam_new - a.y[n]) <= 1e-14 * max(1.0, abs(lam_new)):
                    status, reason = "lam_range reached", f"reached {param_name} = {lam_new:g}."
                    break
            if slope is None:
                try:
                    slope = np.linalg.solve(a.Fu, -a.Fl)
                except np.linalg.LinAlgError:
                    slope = np.zeros(n)
                if not np.all(np.isfinite(slope)):
                    slope = np.zeros(n)
            dlam = lam_new - a.y[n]
            u_p = a.y[:n] + slope * dlam
            L = math.hypot(float(np.linalg.norm(slope * dlam)), dlam)
            why = why_kind = None
            try:
                y, its, Fu, Fl = tr.correct(np.append(u_p, lam_new), lam_fixed=lam_new,
                                            max_dist=4 * L)
                if np.linalg.norm(y[:n] - u_p) > 0.5 * L + 1e-12:
                    raise _Failure("the corrector jumped away from the predictor")
                p = _make_point(tr, y, Fu, Fl, a.t)
                if a.t[n] != 0 and np.sign(p.t[n]) != np.sign(a.t[n]):
                    raise _Failure("the step passed a fold (the branch turns back)")
            except _Failure as exc:
                why, why_kind = str(exc), exc.kind
            if why is not None:
                step *= 0.5
                if step < ds_min:
                    status = "lost branch"
                    near_fold = abs(a.t[n]) < 0.1
                    if why_kind == "stagnated" and not near_fold:
                        status, reason = "stagnated", _stagnation_reason(param_name, a.y[n],
                                                                         ds_min, why)
                        break
                    reason = (f"natural-parameter continuation cannot go beyond {param_name} = "
                              f"{a.y[n]:.8g}: Newton fails for every step down to ds_min = "
                              f"{ds_min:g} (last failure: {why}).")
                    grew = float(np.max(np.abs(a.y[:n]))) / max(1.0, float(np.max(np.abs(x0))))
                    if near_fold and grew > 1e3:
                        reason += (f" The branch is nearly perpendicular to the {param_name} axis "
                                   f"there (dlam/ds = {a.t[n]:.2g}) and max |u| grew {grew:.3g} "
                                   f"times from the start: it runs off to infinity as "
                                   f"{param_name} -> {a.y[n]:.8g} (or turns back at a fold; "
                                   "method='arclength' tells which).")
                    elif near_fold:
                        reason += (f" The branch is nearly perpendicular to the {param_name} axis "
                                   f"there (dlam/ds = {a.t[n]:.2g}): it turns back at a fold; "
                                   "use method='arclength' to follow it round.")
                        specials.append(SpecialPoint(kind=tr.names()["fold"],
                                                     index=len(points) - 1, u=a.y[:n].copy(),
                                                     lam=float(a.y[n]), eigenvalues=a.ev,
                                                     refined=False))
                    break
                continue
            stop = accept(p)
            steps += 1
            slope = (p.y[:n] - a.y[:n]) / dlam
            if stop:
                status, reason = stop
                break
            if clipped:
                status, reason = "lam_range reached", f"reached {param_name} = {lam_new:g}."
                break
            if its <= 3:
                step = min(1.5 * step, ds_max)
            elif its >= max(5, max_newton // 2):
                step = max(0.7 * step, ds_min)
    return finish(points, specials, status, reason)


def _continuation_options(kw, **fixed):
    """The keywords of :func:`continuation`: its defaults, updated by ``kw`` and ``fixed``
    (an unknown keyword is a TypeError, as for a direct call)."""
    import inspect
    sig = inspect.signature(continuation)
    unknown = set(kw) - set(sig.parameters)
    if unknown:
        raise TypeError(f"continuation() got unexpected keyword argument(s) {sorted(unknown)}")
    opts = {k: p.default for k, p in sig.parameters.items()
            if p.kind is p.KEYWORD_ONLY}
    opts.update(kw)
    opts.update(fixed)
    return opts


def _stagnation_reason(param_name, lam, ds_min, why):
    return (f"the corrector stagnated at {param_name} = {lam:.8g} for every step down to "
            f"ds_min = {ds_min:g}: {why}. F is noisier than `tol` there (an integration "
            "tolerance too loose for it?): raise `tol` or tighten rtol/atol.")


# ---------------------------------------------------------------------------------------
# Wrappers for nvlib systems
# ---------------------------------------------------------------------------------------
def _system_param(system, param, lam_range):
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    system.check_param(param)
    lam0 = system.params[param]
    lo, hi = _check_range(lam_range, lam0)
    spec = system.param_spec(param)
    if spec is not None:          # stay where the parameter is valid
        if spec.low > lo:
            lo = spec.low + (1e-12 * max(1.0, abs(spec.low)) if spec.low_open else 0.0)
        if spec.high < hi:
            hi = spec.high - (1e-12 * max(1.0, abs(spec.high)) if spec.high_open else 0.0)
    return lam0, (lo, hi)


class _Variants:
    """``system.with_params(param=lam)`` with a small cache; None where lam is invalid."""

    def __init__(self, system, param):
        self.system, self.param = system, param
        self.cache = OrderedDict()

    def __call__(self, lam):
        lam = float(lam)
        if lam not in self.cache:
            try:
                self.cache[lam] = self.system.with_params(**{self.param: lam})
            except ValueError:
                self.cache[lam] = None
            if len(self.cache) > 16:
                self.cache.popitem(last=False)
        return self.cache[lam]

    def neighbours(self, lam):
        """Variants at lam -/+ h for a central difference (one-sided at a bound)."""
        h = _EPS3 * max(1.0, abs(lam))
        a, b = self(lam - h), self(lam + h)
        if a is not None and b is not None:
            return a, b, 2 * h
        if b is not None:
            return self(lam), b, h
        if a is not None:
            return a, self(lam), h
        return None, None, h


def continue_equilibria(system, param, x0, lam_range, **kw):
    r"""Continue the equilibria of an autonomous system in one of its parameters.

    Solves :math:`\mathbf F(\mathbf x, \lambda) = \mathbf f(\mathbf x; p = \lambda) =
    \mathbf 0` with :func:`continuation` (``kind="equilibrium"``), starting at the
    system's current value of ``param``; the Jacobian is ``system.jacobian`` (analytic or
    central differences) with :math:`\partial\mathbf f/\partial\lambda` by a central
    difference, and stability comes from its eigenvalues.

    Parameters
    ----------
    system : System
        Autonomous (``system.period is None``).
    param : str
        Name of the parameter to vary; the start is ``system.params[param]``.
    x0 : array_like, shape (n_states,)
        Guess of an equilibrium at the start.
    lam_range : (float, float)
        Parameter window; it is narrowed to the parameter's allowed range.
    \*\*kw
        Passed to :func:`continuation` (``method``, ``ds``, ``ds_max``, ``direction``,
        ``max_steps`` ...).

    Returns
    -------
    Branch

    Raises
    ------
    ValueError
        For an unknown ``param``, a forced system, a malformed ``x0`` or ``lam_range``.

    Notes
    -----
    Seydel (2010), ch. 2 and 5; Kuznetsov (2004), ch. 10.

    Examples
    --------
    The hanging equilibrium of a pendulum-like Duffing oscillator loses stability at
    alpha = 0 (pitchfork):

    >>> import nvlib as nv
    >>> from nvlib.continuation import continue_equilibria
    >>> br = continue_equilibria(nv.Duffing(delta=0.2, alpha=1.0, beta=1.0), "alpha",
    ...                          [0.0, 0.0], (-1.0, 1.0), direction=-1)
    >>> [(sp.kind, round(sp.lam, 8)) for sp in br.special_points]
    [('branch point', 0.0)]
    """
    for key in ("jac", "kind", "param_name", "state_names"):
        if key in kw:
            raise ValueError(f"`{key}` is set by continue_equilibria; do not pass it.")
    lam0, lam_range = _system_param(system, param, lam_range)
    if system.period is not None:
        raise ValueError(f"{system!r} is periodically forced (period {system.period:g} s): "
                         "its equilibria are not defined; use continue_periodic_orbits.")
    x0 = system.check_state(x0, "x0")
    at = _Variants(system, param)
    nan = np.full(system.n_states, np.nan)

    def F(u, lam):
        s = at(lam)
        return nan if s is None else s.rhs(0.0, u)

    def jac(u, lam):
        s = at(lam)
        if s is None or not np.all(np.isfinite(u)):
            return np.full((system.n_states, system.n_states + 1), np.nan)
        a, b, h = at.neighbours(lam)
        Fl = nan if a is None else (b.rhs(0.0, u) - a.rhs(0.0, u)) / h
        return np.column_stack([s.jacobian(0.0, u), Fl])

    return continuation(F, x0, lam0, jac=jac, lam_range=lam_range, kind="equilibrium",
                        param_name=param, state_names=system.states, **kw)


def continue_periodic_orbits(system, param, x0, lam_range, *, t0=0.0, period_multiple=1,
                             rtol=1e-10, atol=1e-12, max_amplitude=1e6, **kw):
    r"""Continue the periodic response of a periodically forced system in a parameter.

    A :math:`T`-periodic orbit is a fixed point of the stroboscopic map, so the branch
    solves

    .. math::

        \mathbf F(\mathbf u, \lambda) = \boldsymbol\varphi_{T(\lambda)}(\mathbf u;
        \lambda) - \mathbf u = \mathbf 0,

    with :math:`\mathbf u` the state at :math:`t_0` and :math:`T(\lambda)` the forcing
    period at :math:`\lambda` (it changes when :math:`\lambda` is the forcing
    frequency).  Each evaluation integrates, in one DOP853 run, the state, the variational
    equation (:math:`\mathbf F_{\mathbf u} = \mathbf M - \mathbf I`, :math:`\mathbf M` the
    monodromy matrix of :mod:`nvlib.floquet`) and the parameter sensitivity
    :math:`\dot{\mathbf s} = \mathbf J\mathbf s + \partial\mathbf f/\partial\lambda`,
    :math:`\mathbf s(t_0) = \mathbf 0`, with :math:`\partial\mathbf f/\partial\lambda` by a
    central difference of the vector field; then

    .. math::

        \mathbf F_\lambda = \mathbf s(t_0 + T) + \mathbf f(t_0 + T, \mathbf x(t_0 + T))\,
        \frac{dT}{d\lambda}.

    Stability comes from the Floquet multipliers (eigenvalues of :math:`\mathbf M`):
    cyclic folds, period doublings and Neimark-Sacker points are detected on the way.

    Parameters
    ----------
    system : System
        Periodically forced (``system.period`` not None), e.g. :class:`~nvlib.models.Duffing`
        with ``gamma != 0``.
    param : str
        Parameter to vary (e.g. ``"omega"``); the start is ``system.params[param]``.
    x0 : array_like, shape (n_states,)
        Guess of the state of a periodic orbit at ``t0`` (corrected first), e.g. from
        harmonic balance :math:`x(t_0) \approx u, \dot x(t_0) \approx \Omega v` for
        :math:`x \approx u\cos\Omega t + v\sin\Omega t`, or from :func:`nvlib.shooting.shoot`.
    lam_range : (float, float)
        Parameter window (narrowed to the parameter's allowed range).
    t0 : float
        Phase of the stroboscopic section in s.
    period_multiple : int
        m >= 1: continue the fixed points of the m-th iterate of the stroboscopic map
        (:math:`T = m\,T_{\text{forcing}}`, as ``StroboscopicMap(period=m T)``), i.e. the
        period-m (subharmonic, period-doubled) responses; their multipliers are those of
        the mT map.
    rtol, atol : float
        Integration tolerances.
    max_amplitude : float
        Trajectories leaving ``abs(x_i) <= max_amplitude`` make F undefined there; a branch
        whose orbit states leave it stops with ``status="escaped"``.
    \*\*kw
        Passed to :func:`continuation` (``method``, ``ds``, ``ds_max``, ``direction``,
        ``tol`` ...); ``tol`` defaults to ``10 rtol`` when ``rtol`` > 1e-10, above the
        integration noise.

    Returns
    -------
    Branch
        With ``kind="periodic"``; ``u`` holds the orbit states at ``t0``; ``problem``
        records ``t0`` and ``period_multiple`` (for :func:`switch_branch`).  A start that
        is not near an orbit raises ``ValueError`` naming ``x0``.

    Raises
    ------
    ValueError
        For an unknown ``param``, an unforced system, ``period_multiple`` not a whole
        number >= 1, or malformed input.

    Notes
    -----
    Seydel (2010), sec. 7.3-7.6; Nayfeh & Balachandran (1995), sec. 6.3; Parker & Chua
    (1989), ch. 5.  Integrations are cached so that F, its Jacobian and the multipliers
    at one point cost one run; a correction step costs one run.

    Examples
    --------
    >>> import nvlib as nv
    >>> from nvlib.continuation import continue_periodic_orbits
    >>> duff = nv.Duffing(delta=0.2, alpha=1.0, beta=0.1, gamma=0.1, omega=0.5)
    >>> br = continue_periodic_orbits(duff, "omega", [0.13, 0.0], (0.5, 0.6))
    >>> br.status, bool(br.stable.all())
    ('lam_range reached', True)
    """
    for key in ("jac", "kind", "param_name", "state_names"):
        if key in kw:
            raise ValueError(f"`{key}` is set by continue_periodic_orbits; do not pass it.")
    lam0, lam_range = _system_param(system, param, lam_range)
    if system.period is None:
        raise ValueError(f"{system!r} is not periodically forced (system.period is None); "
                         "continue_periodic_orbits needs a forcing period (for a limit cycle "
                         "of an autonomous system use continue_limit_cycles).")
    x0 = system.check_state(x0, "x0")
    problem = _forced_settings(t0, period_multiple, rtol, atol, max_amplitude)
    F, jac = _forced_problem(system, param, problem)
    if problem["rtol"] > 1e-10:
        kw.setdefault("tol", 10 * problem["rtol"])          # above the integration noise
    kw.setdefault("max_amplitude", problem["max_amplitude"])
    br = continuation(F, x0, lam0, jac=jac, lam_range=lam_range, kind="periodic",
                      param_name=param, state_names=system.states, **kw)
    return replace(br, problem=problem)


def _check_multiple(period_multiple):
    # an m T orbit is integrated over m periods per Newton step: 4096 is far beyond any
    # cascade that can be resolved (Feigenbaum: the 12th doubling is 1e-8 away)
    return check_int("period_multiple", period_multiple, 1, 4096)


def _forced_settings(t0, period_multiple, rtol, atol, max_amplitude):
    return {"type": "forced", "t0": check_real("t0", t0),
            "period_multiple": _check_multiple(period_multiple),
            "rtol": check_real("rtol", rtol, 0, 1, low_open=True, high_open=True),
            "atol": check_real("atol", atol, 0, low_open=True),
            "max_amplitude": check_real("max_amplitude", max_amplitude, 0, low_open=True)}


def _forced_problem(system, param, problem):
    """F(u, lam) = phi_{mT}(u) - u and [F_u | F_lam] for a forced system (cached runs)."""
    t0, m = problem["t0"], problem["period_multiple"]
    rtol, atol, max_amplitude = problem["rtol"], problem["atol"], problem["max_amplitude"]
    n = system.n_states
    at = _Variants(system, param)
    cache = OrderedDict()
    bad = (np.full(n, np.nan), np.full((n, n + 1), np.nan))

    def evaluate(u, lam):
        key = (np.asarray(u, dtype=float).tobytes(), float(lam))
        if key in cache:
            return cache[key]
        s = at(lam)
        a, b, h = at.neighbours(lam)
        out = bad
        if s is not None and s.period is not None and a is not None \
                and a.period is not None and b.period is not None and np.all(np.isfinite(u)):
            T = m * s.period
            def dfdp(t, x, a=a, b=b, h=h):       # df/dlam, central difference
                return (b.rhs(t, x) - a.rhs(t, x)) / h
            flow = simulate_variational(s, u, (t0, t0 + T), dfdp=dfdp, rtol=rtol, atol=atol,
                                        max_amplitude=max_amplitude)
            if flow.success:
                dT = m * (b.period - a.period) / h
                Fl = flow.sensitivity + s.rhs(t0 + T, flow.final_state) * dT
                out = (flow.final_state - u,
                       np.column_stack([flow.fundamental_matrix - np.eye(n), Fl]))
        cache[key] = out
        if len(cache) > 8:
            cache.popitem(last=False)
        return out

    return (lambda u, lam: evaluate(u, lam)[0]), (lambda u, lam: evaluate(u, lam)[1])


# ---------------------------------------------------------------------------------------
# Limit cycles of autonomous systems
# ---------------------------------------------------------------------------------------
def _limit_cycle_problem(system, param, problem):
    """F(w, lam) for w = (x, T): [phi_T(x) - x ; x_k - c], its Jacobian and multipliers."""
    k, c = problem["phase_index"], problem["phase_value"]
    rtol, atol, max_amplitude = problem["rtol"], problem["atol"], problem["max_amplitude"]
    n = system.n_states
    at = _Variants(system, param)
    cache = OrderedDict()
    bad = (np.full(n + 1, np.nan), np.full((n + 1, n + 2), np.nan), np.full(n - 1, np.nan + 0j))

    def evaluate(w, lam):
        w = np.asarray(w, dtype=float)
        key = (w.tobytes(), float(lam))
        if key in cache:
            return cache[key]
        s = at(lam)
        a, b, h = at.neighbours(lam)
        out = bad
        x, T = w[:n], float(w[n])
        ok = s is not None and a is not None and b is not None and np.all(np.isfinite(w)) and T > 0
        if ok and np.max(np.abs(s.rhs(0.0, x))) <= 1e-8 * max(1.0, float(np.max(np.abs(x)))):
            ok = False          # an equilibrium solves the equations for every T: not a cycle
        if ok:
            def dfdp(t, x_, a=a, b=b, h=h):
                return (b.rhs(t, x_) - a.rhs(t, x_)) / h
            flow = simulate_variational(s, x, (0.0, T), dfdp=dfdp, rtol=rtol, atol=atol,
                                        max_amplitude=max_amplitude)
            if flow.success:
                M = flow.fundamental_matrix
                J = np.zeros((n + 1, n + 2))
                J[:n, :n] = M - np.eye(n)
                J[:n, n] = s.rhs(T, flow.final_state)
                J[n, k] = 1.0
                J[:n, n + 1] = flow.sensitivity
                mu = np.linalg.eigvals(M).astype(complex)
                mu = np.delete(mu, int(np.argmin(np.abs(mu - 1.0))))      # the trivial one
                out = (np.append(flow.final_state - x, x[k] - c), J, mu)
        cache[key] = out
        if len(cache) > 8:
            cache.popitem(last=False)
        return out

    return ((lambda w, lam: evaluate(w, lam)[0]), (lambda w, lam: evaluate(w, lam)[1]),
            (lambda w, lam: evaluate(w, lam)[2]))


class _CycleMonitor:
    """Stops a branch of limit cycles whose period leaves ``period_range``, and explains a
    failed end: a cycle shrinking onto an equilibrium, or a period growing without bound."""

    def __init__(self, system, param, n, T0, period_range, speed0):
        self.system, self.param, self.n, self.T0 = system, param, n, T0
        self.T_lo, self.T_hi = period_range
        self.speed0 = speed0
        self.at = _Variants(system, param)

    def speed(self, y):
        s = self.at(y[self.n + 1])
        return float("nan") if s is None else float(np.linalg.norm(s.rhs(0.0, y[:self.n])))

    def check(self, y):
        T, lam, p = float(y[self.n]), float(y[self.n + 1]), self.param
        prev, self.prev = getattr(self, "prev", None), y.copy()
        if prev is not None:
            # a cycle shrinking to a point: the speed on the section falls towards 0, and a
            # step may jump across the equilibrium onto the mirror crossing of the section
            sa, sb = self.speed(prev), self.speed(y)
            low = min(sa, sb)
            th = np.linspace(0.05, 0.95, 19)
            inner = [self.speed(prev + c * (y - prev)) for c in th] if low < 0.1 * self.speed0 \
                else [np.inf]
            sm = float(np.min(inner))
            if low < 1e-2 * self.speed0 or sm < 0.1 * low:
                lam_h = (prev[self.n + 1] + th[int(np.argmin(inner))] * (lam - prev[self.n + 1])
                         if sm < 0.1 * low else lam)
                return "equilibrium", (
                    f"the cycle shrinks onto an equilibrium near {p} = {lam_h:.6g} (T = "
                    f"{T:.6g} s): the speed on the section fell from {self.speed0:.3g} to "
                    f"{min(low, sm):.3g}. A Hopf point ends the family there; "
                    "continue_equilibria follows the equilibrium.")
        if T > self.T_hi:
            return "period_diverged", (
                f"the period grew to T = {T:.6g} s at {p} = {lam:.8g}, above period_range's "
                f"{self.T_hi:.4g} s ({T / self.T0:.3g} times the start): the cycle approaches a "
                "homoclinic orbit (or a saddle-node on the cycle, an infinite-period "
                "bifurcation); the points up to there are kept.")
        if T < self.T_lo:
            return "period_collapsed", (
                f"the period collapsed to T = {T:.3g} s at {p} = {lam:.8g}, below period_range's "
                f"{self.T_lo:.3g} s (the start had {self.T0:.6g} s): the period collapses "
                "towards 0, the cycle traversed ever faster; the points up to there are kept.")
        return None

    def explain(self, ys, status, reason):
        n, p = self.n, self.param
        y = ys[-1]
        speed = self.speed(y)
        if np.isfinite(speed) and speed < 1e-2 * self.speed0:
            return "equilibrium", (
                f"the cycle shrinks onto an equilibrium at {p} = {y[n + 1]:.8g}: the speed "
                f"on the section fell from {self.speed0:.3g} to {speed:.3g} (a Hopf point "
                "ends the family; continue_equilibria follows the equilibrium). " + reason)
        T = np.array([z[n] for z in ys])
        lam = np.array([z[n + 1] for z in ys])
        if T.size >= 2 and T[-1] > 3 * T.min() and T[-1] > T[-2]:
            dT = (T[-1] - T[-2]) / T[-1]
            dlam = abs(lam[-1] - lam[-2]) / max(1.0, abs(lam[-1]))
            if dT > 10 * dlam:
                return "period_diverged", (
                    f"the period grows without bound as {p} -> {lam[-1]:.8g} (T = {T[-1]:.6g} s, "
                    f"{T[-1] / T.min():.3g} times its least value on the branch): the cycle "
                    "approaches a homoclinic orbit (or a saddle-node on the cycle). " + reason)
        return status, reason


def continue_limit_cycles(system, param, x0, lam_range, *, period_guess, phase_index=0,
                          rtol=1e-10, atol=1e-12, max_amplitude=1e6, period_range=None, **kw):
    r"""Continue the limit cycles of an autonomous system in one of its parameters.

    The unknowns are the state :math:`\mathbf x` where the cycle crosses the section
    :math:`x_k = c` (``k`` = ``phase_index``, ``c`` = its value in ``x0``) and the period
    :math:`T`; the branch solves, as :func:`nvlib.shooting.shoot` does at one parameter
    value,

    .. math::

        \mathbf F(\mathbf x, T, \lambda) = \begin{bmatrix}
            \boldsymbol\varphi_T(\mathbf x; \lambda) - \mathbf x \\ x_k - c \end{bmatrix}
        = \mathbf 0, \qquad
        \mathbf F_{(\mathbf x, T)} = \begin{bmatrix} \mathbf M - \mathbf I &
            \mathbf f(\boldsymbol\varphi_T(\mathbf x)) \\ \mathbf e_k^{\mathsf T} & 0
            \end{bmatrix},

    with :math:`\mathbf M` the monodromy matrix and :math:`\mathbf F_\lambda =
    (\mathbf s(T), 0)` from the parameter sensitivity, all from one
    :func:`~nvlib.floquet.simulate_variational` run per point.  Stability comes from the
    Floquet multipliers **without** the trivial one (+1, a shift along the cycle):
    ``Branch.eigenvalues`` holds the n - 1 others, so cyclic folds (a multiplier through
    +1 with the branch turning), branch points, period doublings and Neimark-Sacker
    points of the cycle are detected by :func:`continuation` as for forced orbits.

    Parameters
    ----------
    system : System
        Autonomous (``system.period is None``).
    param : str
        Parameter to vary; the start is ``system.params[param]``.
    x0 : array_like, shape (n_states,)
        Guess of a point of the cycle on the section (e.g. ``[2, 0]`` for van der Pol with
        ``phase_index="v"``: the turning point x = max).
    lam_range : (float, float)
        Parameter window (narrowed to the parameter's allowed range).
    period_guess : float
        Guess of the period in s (> 0).
    phase_index : int or str
        The state held fixed by the phase condition; choose a section the cycle crosses
        transversally over the whole window (``v = 0`` at a turning point of an
        oscillator).
    rtol, atol : float
        Integration tolerances.
    max_amplitude : float
        Trajectories leaving ``abs(x_i) <= max_amplitude`` make F undefined there; a branch
        whose section state leaves it stops with ``status="escaped"``.
    period_range : (float, float), optional
        The periods (s) a cycle of the branch may have, ``0 < low < period_guess < high``
        (``high`` may be ``numpy.inf``: no limit); default ``(period_guess / 100, 100 period_guess)`` (the rule of
        :func:`nvlib.shoot`).  A period above ``high`` stops the branch with
        ``status="period_diverged"`` (the cycle approaches a homoclinic orbit or an
        infinite-period bifurcation: T grows without bound at a finite parameter value),
        one below ``low`` with ``"period_collapsed"``.
    \*\*kw
        Passed to :func:`continuation` (``method``, ``ds``, ``ds_max``, ``direction`` ...);
        ``tol`` defaults to ``10 rtol`` when ``rtol`` > 1e-10, above the integration noise.

    Returns
    -------
    Branch
        ``kind="periodic"``; ``u`` has shape ``(n_states + 1, n_points)``: the state on
        the section (``u[:n]``) and the period in s (``u[-1]``, named ``"T"`` in
        ``state_names``); ``amplitude`` defaults to ``u[0]`` (use
        :meth:`Branch.with_orbit_amplitudes` for half the peak-to-peak excursion).
        Besides the statuses of :func:`continuation`, a branch that stops early says
        why: ``"period_diverged"``, ``"period_collapsed"`` (see ``period_range``), or
        ``"equilibrium"`` (the corrector fails where the cycle shrinks onto an
        equilibrium, at a Hopf point: the speed on the section fell below 1/100 of the
        start's); a failure where T grows without bound (T above 3 times its least value
        and growing over the last step 10 times faster than the parameter, relatively) is
        reported as ``"period_diverged"`` too.  The points computed until then are kept.

    Raises
    ------
    ValueError
        For a forced system, a missing or non-positive ``period_guess``, an unknown
        ``param`` or ``phase_index``, malformed ``x0`` or ``lam_range``, and a start that is
        not near a cycle (naming ``x0``).

    Notes
    -----
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, sec. 7.3-7.5;
    Kuznetsov (2004), *Elements of Applied Bifurcation Theory*, sec. 10.3.

    Examples
    --------
    The van der Pol cycle for eps from 1 to 1.2 (T(1) = 6.66329):

    >>> import nvlib as nv
    >>> br = nv.continue_limit_cycles(nv.VanDerPol(eps=1.0), "eps", [2.0, 0.0], (1.0, 1.2),
    ...                               period_guess=6.6, phase_index="v")
    >>> br.status, round(float(br.u[-1, 0]), 5), bool(br.stable.all())
    ('lam_range reached', 6.66329, True)
    """
    for key in ("jac", "kind", "param_name", "state_names", "stability", "exclude_trivial"):
        if key in kw:
            raise ValueError(f"`{key}` is set by continue_limit_cycles; do not pass it.")
    lam0, lam_range = _system_param(system, param, lam_range)
    if system.period is not None:
        raise ValueError(f"{system!r} is periodically forced (period {system.period:g} s): "
                         "use continue_periodic_orbits for its periodic response.")
    x0 = system.check_state(x0, "x0")
    if period_guess is None:
        raise ValueError("`period_guess` is required: the period of a limit cycle is an "
                         "unknown; give a guess in s (> 0).")
    T0 = check_real("period_guess", period_guess, 0, low_open=True)
    if period_range is None:
        period_range = (T0 / 100, 100 * T0)
    T_lo, T_hi = check_array("period_range", period_range, shape=(2,), finite=False)
    if not (np.isfinite(T_lo) and 0 < T_lo < T0 < T_hi):
        raise ValueError(f"`period_range` must be (low, high) in s with 0 < low < "
                         f"period_guess = {T0:g} < high, got {period_range!r}.")
    k = check_state_index("phase_index", phase_index, system.states)
    problem = {"type": "limit cycle", "phase_index": k, "phase_value": float(x0[k]),
               "t0": 0.0, "period_multiple": 1,
               "rtol": check_real("rtol", rtol, 0, 1, low_open=True, high_open=True),
               "atol": check_real("atol", atol, 0, low_open=True),
               "max_amplitude": check_real("max_amplitude", max_amplitude, 0, low_open=True)}
    F, jac, mult = _limit_cycle_problem(system, param, problem)
    if problem["rtol"] > 1e-10:
        kw.setdefault("tol", 10 * problem["rtol"])          # above the integration noise
    kw.setdefault("max_amplitude", problem["max_amplitude"])
    monitor = _CycleMonitor(system, param, system.n_states, T0, (float(T_lo), float(T_hi)),
                            float(np.linalg.norm(system.rhs(0.0, x0))))
    try:
        br = _trace(F, np.append(x0, T0), lam0, monitor=monitor,
                    **_continuation_options(kw, jac=jac, stability=mult, lam_range=lam_range,
                                            kind="periodic", param_name=param,
                                            state_names=tuple(system.states) + ("T",)))
    except ValueError as exc:
        if "`x0` is not on" not in str(exc):
            raise
        raise ValueError(
            f"`x0` = {x0} with `period_guess` = {T0:g} is not close to a limit cycle crossing "
            f"{system.states[k]} = {x0[k]:g}, or is an equilibrium (try nvlib.shoot first): "
            f"{exc}") from None
    return replace(br, problem=problem)


# ---------------------------------------------------------------------------------------
# Branch switching
# ---------------------------------------------------------------------------------------
_SWITCHABLE = ("period doubling", "branch point")


def switch_branch(system, branch, special_point, *, h=None, side=+1, lam_range=None, **kw):
    r"""The branch that bifurcates at a period-doubling or branch point of a forced orbit.

    ``branch`` is a branch of :func:`continue_periodic_orbits` (fixed points of the
    m-th iterate :math:`\mathbf P^m` of the stroboscopic map), ``special_point`` one of
    its ``special_points`` at :math:`\mathbf y^* = (\mathbf u^*, \lambda^*)`:

    * ``"period doubling"``: a multiplier at -1.  The old orbit is also a fixed point of
      :math:`\mathbf P^{2m}`, whose multiplier there is :math:`(-1)^2 = +1`: a pitchfork
      of the doubled map, from which the period-2m orbit branches;
    * ``"branch point"``: a multiplier at +1 without a fold (e.g. the symmetry-breaking
      pitchfork of a symmetric orbit); the new branch solves the same :math:`\mathbf P^m`.

    At such a point the null space of :math:`[\mathbf F_{\mathbf u}\;\mathbf F_\lambda]`
    is two-dimensional: it holds the old tangent and the direction :math:`\mathbf d` of
    the new branch (the part of the null space orthogonal to the old tangent, from the
    SVD).  The first point of the new branch solves, by Newton,

    .. math::

        \mathbf F(\mathbf u, \lambda) = \mathbf 0, \qquad
        \mathbf d^{\mathsf T}(\mathbf y - \mathbf y^*) = \pm h,

    and :func:`continuation` traces the new branch from there, away from the point.

    Parameters
    ----------
    system : System
        The system ``branch`` was traced for.
    branch : Branch
        A ``kind="periodic"`` branch of :func:`continue_periodic_orbits`.
    special_point : SpecialPoint or int
        One of ``branch.special_points`` (or its index there), of kind
        ``"period doubling"`` or ``"branch point"``.
    h : float, optional
        Distance from the point along :math:`\mathbf d` (> 0); default
        ``0.02 max(1, |u*|)``.
    side : {+1, -1}
        Which of the two halves of the new branch (for a symmetry-breaking pitchfork the
        two mirror-image orbits; for period doubling the same orbit shifted by one period).
    lam_range : (float, float), optional
        Window of the new branch; default the range of ``branch``.
    \*\*kw
        Passed to :func:`continuation` (``ds``, ``ds_max``, ``max_steps``, ``method`` ...).

    Returns
    -------
    Branch
        The new branch, ``problem["period_multiple"]`` doubled for period doubling; it
        starts at distance ``h`` from the bifurcation point.  A failure to leave the old
        branch is reported with ``status="failed"``.

    Raises
    ------
    ValueError
        For a ``special_point`` of another kind (e.g. ``"cyclic fold"``), a branch not of
        :func:`continue_periodic_orbits`, ``h`` not > 0 or ``side`` not +1/-1.

    Notes
    -----
    Seydel (2010), *Practical Bifurcation and Stability Analysis*, sec. 5.6 and 7.6;
    Kuznetsov (2004), *Elements of Applied Bifurcation Theory*, sec. 10.3.2; Doedel's
    AUTO uses the same bordered start.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    >>> br = nv.continue_periodic_orbits(duff, "gamma", [1.1, 0.4], (0.2, 0.3))
    >>> pd = br.special("period doubling")[0]
    >>> br2 = nv.switch_branch(duff, br, pd)
    >>> br2.problem["period_multiple"], br2.success
    (2, True)
    """
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    if not isinstance(branch, Branch):
        raise ValueError(f"`branch` must be an nvlib Branch, got {type(branch).__name__}.")
    special_point = check_special_point("special_point", special_point, branch, "branch")
    if special_point.kind not in _SWITCHABLE:
        raise ValueError(f"`special_point` must be of kind {_SWITCHABLE}, got "
                         f"{special_point.kind!r}: a {special_point.kind} has no other branch "
                         "to switch to.")
    prob = branch.problem
    if branch.kind != "periodic" or prob is None or prob.get("type") != "forced":
        raise ValueError("`branch` must come from continue_periodic_orbits (forced periodic "
                         "orbits); got a branch of kind "
                         f"{branch.kind!r}{'' if prob is None else ' / ' + prob.get('type')}.")
    side = check_sign("side", side)
    param = branch.param_name
    n = system.n_states
    if branch.u.shape[0] != n or param not in system.params:
        raise ValueError(f"`system` ({n} states, parameters {tuple(system.params)}) is not the "
                         f"one `branch` was traced for ({branch.u.shape[0]} unknowns, "
                         f"parameter {param!r}).")
    if "tol" in kw:
        kw["tol"] = check_real("tol", kw["tol"], 0, 1, low_open=True, high_open=True)
    u_s = np.asarray(special_point.u, dtype=float)
    lam_s = float(special_point.lam)
    if h is None:
        h = 0.02 * max(1.0, float(np.max(np.abs(u_s))))
    h = check_real("h", h, 0, low_open=True)
    if lam_range is None:
        lam_range = (float(branch.lam.min()), float(branch.lam.max()))
    lo, hi = _check_range(lam_range, lam_s)
    doubled = special_point.kind == "period doubling"
    new = dict(prob, period_multiple=prob["period_multiple"] * (2 if doubled else 1))
    base = system.with_params(**{param: lam_s})
    F, jac = _forced_problem(base, param, new)
    kw.setdefault("tol", max(1e-10, 10 * new["rtol"]))      # Newton above the integration noise
    tr = _Tracer(F, jac, n, "periodic", None, False, kw["tol"], 30)
    y_s = np.append(u_s, lam_s)
    Fu, Fl = tr.jacobian(u_s, lam_s)

    def failed(reason):
        return Branch(u=np.zeros((n, 0)), lam=np.zeros(0), stable=np.zeros(0, dtype=bool),
                      eigenvalues=np.zeros((n, 0), dtype=complex),
                      tangents=np.zeros((n + 1, 0)), special_points=[], status="failed",
                      reason=reason, success=False, method="arclength", kind="periodic",
                      param_name=param, state_names=system.states, problem=new)

    if not (np.all(np.isfinite(Fu)) and np.all(np.isfinite(Fl))):
        return failed(f"the orbit at the {special_point.kind} could not be integrated.")
    V = np.linalg.svd(np.column_stack([Fu, Fl]))[2][-2:]          # 2-D null space
    i = min(max(special_point.index, 0), branch.n_points - 1)
    t_old = np.asarray(branch.tangents[:, i], dtype=float)
    c = V @ t_old
    d = V.T @ np.array([-c[1], c[0]])
    d /= np.linalg.norm(d)
    if d[np.argmax(np.abs(d[:n]))] < 0:
        d = -d
    try:
        y1, _, _, _ = tr.correct(y_s + side * h * d, t=d, max_dist=4 * h)
    except _Failure as exc:
        return failed(f"no point of the new branch at distance h = {h:g} from the "
                      f"{special_point.kind} at {param} = {lam_s:.8g}: {exc}; try a smaller h.")
    if np.linalg.norm(y1 - y_s) < 0.5 * h:
        return failed(f"the corrector fell back onto the old branch; try another h.")
    lam1 = float(y1[n])
    lam1 = min(max(lam1, lo), hi)
    direction = 1 if lam1 >= lam_s else -1
    br = continuation(F, y1[:n], lam1, jac=jac, lam_range=(lo, hi), kind="periodic",
                      direction=direction, param_name=param, state_names=system.states, **kw)
    return replace(br, problem=new)
