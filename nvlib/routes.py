r"""Routes to chaos (lecture 27): period doubling, torus breakdown, intermittency, crisis.

* :func:`period_doubling_cascade` -- the period-doubling points of a cascade located on the
  multiplier condition: the period-:math:`2^{k-1}` orbit (a fixed point of the
  :math:`2^{k-1}`-th iterate of a map, or of the stroboscopic map of a forced oscillator)
  is followed by Newton's method in the parameter, and the parameter where
  :math:`\det(\mathbf M + \mathbf I) = 0` (a multiplier at -1) is found by Brent's
  method; :func:`feigenbaum_delta` and :func:`feigenbaum_ratios` turn the points into
  Feigenbaum's ratio :math:`\delta_k = (\lambda_k - \lambda_{k-1})/(\lambda_{k+1} - \lambda_k)`.
* :func:`rotation_numbers` -- the mean phase advance per forcing period over
  :math:`2\pi` of a forced oscillator (angle in the :math:`(x, \dot x/\omega)` plane), or
  the mean advance per iterate of a circle-map lift, for an ensemble of parameter values
  in one compiled run; :func:`devils_staircase` (one parameter) and :func:`arnold_tongues`
  (two) build on it.  :class:`SineCircleMap` is the standard model map.
* :func:`intermittency_scaling` -- lengths of the laminar phases near a saddle-node of a
  periodic orbit (type-I intermittency) and the exponent of their mean against the
  distance to the critical parameter.
* :func:`attractor_merging` -- fraction of section points in each potential well and well
  switches against a parameter; locates the merging crisis of two symmetric attractors.
* :func:`chaos_survey` -- everything a dashboard shows, computed once: orbit diagram,
  largest Lyapunov exponent, time series and spectra, against a parameter.

References: Feigenbaum (1978); Pomeau & Manneville (1980); Grebogi, Ott & Yorke (1983);
Nayfeh & Balachandran (1995), chs. 5-7; Moon (1987); Strogatz (2015), chs. 8 and 10.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._validation import (check_int, check_array, check_real, check_steps_per_period, check_work,
                          progress_bar)
from .maps import MapModel
from .results import Result
from .systems import Param

__all__ = ["period_doubling_cascade", "PeriodDoublingCascade", "feigenbaum_delta",
           "feigenbaum_ratios", "FEIGENBAUM_DELTA", "SineCircleMap", "rotation_numbers",
           "RotationNumbers", "devils_staircase", "DevilsStaircase", "arnold_tongues",
           "ArnoldTongues", "intermittency_scaling", "IntermittencyScaling",
           "attractor_merging", "AttractorMerging", "chaos_survey", "ChaosSurvey"]

#: Feigenbaum's constant delta (Feigenbaum 1978; digits from Briggs 1991).
FEIGENBAUM_DELTA = 4.669201609102990


# ---------------------------------------------------------------------------------------
# Feigenbaum ratios
# ---------------------------------------------------------------------------------------
def feigenbaum_ratios(values):
    r"""Successive ratios :math:`\delta_k = (\lambda_k - \lambda_{k-1})/(\lambda_{k+1} - \lambda_k)`.

    Parameters
    ----------
    values : array_like, shape (n,)
        Period-doubling (or superstable) parameter values in cascade order, n >= 3.

    Returns
    -------
    ndarray, shape (n - 2,)
        :math:`\delta_2, \dots, \delta_{n-1}`; they tend to Feigenbaum's
        :math:`\delta = 4.6692\ldots` and the last one is the best estimate.

    Raises
    ------
    ValueError
        For fewer than three points, or two equal successive points.
    """
    lam = check_array("values", values, ndim=1)
    if lam.size < 3:
        raise ValueError(f"`values` needs at least 3 points of the cascade to form a ratio, "
                         f"got {lam.size}.")
    gaps = np.diff(lam)
    if np.any(gaps == 0):
        raise ValueError("`values` must not contain two equal successive points.")
    return gaps[:-1] / gaps[1:]


def feigenbaum_delta(values):
    r"""Feigenbaum's :math:`\delta` from the last three points of a cascade.

    :math:`\delta \approx (\lambda_{n-1} - \lambda_{n-2})/(\lambda_n - \lambda_{n-1})`, the
    last of :func:`feigenbaum_ratios`.

    Parameters
    ----------
    values : array_like, shape (n,)
        Period-doubling points :math:`\lambda_1, \lambda_2, \dots` (n >= 3).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For fewer than three points.

    Examples
    --------
    >>> import numpy as np
    >>> round(feigenbaum_delta([3.0, 1 + np.sqrt(6), 3.5440903596]), 4)
    4.7514
    """
    return float(feigenbaum_ratios(values)[-1])


# ---------------------------------------------------------------------------------------
# Period doubling on the multiplier condition
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class PeriodDoublingCascade(Result):
    r"""Result of :func:`period_doubling_cascade`.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n_found,)
        The period-doubling points :math:`\lambda_1, \lambda_2, \dots`: at
        :math:`\lambda_k` the orbit of period ``periods[k-1]`` has a multiplier -1.
    periods : ndarray of int, shape (n_found,)
        :math:`2^{k-1}` (iterates, or forcing periods).
    states : ndarray, shape (n_states, n_found)
        A point of that orbit at :math:`\lambda_k` (on the section).
    multipliers : ndarray, shape (n_states, n_found)
        Its multipliers there (one of them -1 to the solver tolerance).
    success, status, message
        False when fewer than ``n_doublings`` points were found in ``lam_range``:
        ``status`` is ``"incomplete"`` (no multiplier -1 in the range) or the reason
        Newton's method lost the orbit, as for :func:`nvlib.shoot` (``"runaway"``,
        ``"stagnated"``, ``"singular"``, ``"non_finite"``, ``"max_iter"``, or
        ``"period_mismatch"`` when the period-2p Newton fell back onto the period-p
        orbit); ``message`` says where and why.
    """

    param: str
    values: np.ndarray
    periods: np.ndarray
    states: np.ndarray
    multipliers: np.ndarray
    success: bool = True
    status: str = "completed"
    message: str = ""

    @property
    def ratios(self):
        """:func:`feigenbaum_ratios` of the points (empty for fewer than three)."""
        return feigenbaum_ratios(self.values) if self.values.size >= 3 else np.array([])

    @property
    def delta(self):
        """The last ratio, the estimate of Feigenbaum's delta (NaN for fewer than three)."""
        return float(self.ratios[-1]) if self.values.size >= 3 else math.nan

    def __repr__(self):
        pts = ", ".join(f"{v:.6f}" for v in self.values)
        tail = "" if self.success else f", status={self.status!r}"
        return f"PeriodDoublingCascade({self.param}: [{pts}], delta {self.delta:.4f}{tail})"

    def plot(self, ax=None, **kwargs):
        """The ratios delta_k against k with Feigenbaum's value; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        k = np.arange(2, self.values.size)
        kwargs.setdefault("marker", "o")
        lines = ax.plot(k, self.ratios, **kwargs)
        lines.append(ax.axhline(FEIGENBAUM_DELTA, color="0.5", ls="--", lw=0.8))
        ax.set_xlabel("k")
        ax.set_ylabel("δ_k")
        return lines


class _Iterate:
    """The p-th iterate of a map, or the flow over p forcing periods by fixed-step RK4,
    with its Jacobian (the monodromy matrix), at any value of one parameter."""

    def __init__(self, system, param, steps_per_period):
        from .maps import StroboscopicMap
        self.param = param
        if isinstance(system, StroboscopicMap):
            steps_per_period, system = system.steps_per_period, system.flow
        self.is_map = bool(getattr(system, "is_map", False))
        if not self.is_map and system.period is None:
            raise ValueError(f"`system` must be a map or a periodically forced system; "
                             f"{system.name} has no forcing period.")
        self.system = system
        self.steps = check_steps_per_period(steps_per_period)
        if not self.is_map:
            from . import _fast
            # n tangent vectors never renormalised are the columns of the monodromy
            # matrix: the one-vector ensemble kernel of the Lyapunov survey (all parameters
            # per member) run on n copies of the state, else the tangent kernel
            self.members = _fast.phase_tangent_kernel(system, tuple(system.p._fields),
                                                      angle=False, tangent=True)
            self.kernel = None if self.members is not None else \
                _fast.tangent_kernel(system, system.n_states)

    def at(self, value):
        return self.system.with_params(**{self.param: float(value)})

    def __call__(self, sys_, x, p):
        """(P^p(x), D P^p(x)) at the parameters of ``sys_``."""
        if self.is_map:                # an escaping orbit gives inf/NaN: callers hold errstate
            return self._map_power(sys_, x, p)
        return self._flow_power(sys_, x, p, sys_.n_states)

    @staticmethod
    def _map_power(sys_, x, p):
        n = sys_.n_states
        rule, jac, pp = sys_.rule, sys_.jacobian_function(), sys_.p
        M = np.eye(n)
        x = np.array(x, dtype=float)
        for k in range(p):
            if jac is None:
                J = np.asarray(sys_.jacobian(k, x), dtype=float).reshape(n, n)
            elif n == 1:
                J = jac(k, x, pp)[0][0]
            else:
                J = np.array(jac(k, x, pp), dtype=float)
            x = np.array(rule(k, x, pp), dtype=float).reshape(n)
            M = J * M if n == 1 else J @ M
        return x, np.atleast_2d(M)

    def _flow_power(self, sys_, x, p, n):
        T = sys_.period
        h = T / self.steps
        m = p * self.steps
        if self.members is not None:
            X = np.repeat(np.asarray(x, float)[:, None], n, axis=1)
            Q = np.eye(n)
            PV = np.repeat(np.array(sys_.p, dtype=float)[:, None], n, axis=1)
            esc = np.zeros(n, dtype=bool)
            self.members(X, Q, sys_.p, PV, np.full(n, h), np.ones(n), 0, m, 0, m + 1,
                         np.zeros(n), np.zeros(n), 1e12, esc)
            if esc.any():
                return np.full(n, np.nan), np.full((n, n), np.nan)
            return X[:, 0].copy(), Q
        xx = np.array(x, dtype=float)
        Q = np.eye(n)
        done = self.kernel(xx, Q, sys_.p, 0.0, h, m, m + 1, np.zeros(n), 1e12)
        if done < m:
            return np.full(n, np.nan), np.full((n, n), np.nan)
        return xx, Q

    def settle(self, sys_, x, n):
        """x after n iterates (forcing periods): onto the attractor."""
        if self.is_map:
            x = np.array(x, dtype=float)
            with np.errstate(all="ignore"):   # an escaping orbit ends at inf/NaN, reported
                for k in range(n):             # plain loop: no kernel to compile for a few
                    x = np.array(sys_.rule(k, x, sys_.p), dtype=float).reshape(x.shape)
            return x
        from .ensemble import integrate_ensemble
        T = sys_.period
        # the parameter as a (one-member) sweep: the kernel compiled for sweeps of it
        run = integrate_ensemble(sys_, np.asarray(x, float), (0.0, n * T), T / self.steps,
                                 params={self.param: [sys_.params[self.param]]})
        return run.final_state[:, 0]


_EPS = float(np.finfo(float).eps)


def _newton_orbit(it, sys_, x, p, tol, max_iter=30, check_period=False):
    """Newton's method on P^p(x) - x = 0: (x, M, None), or (None, None, (status, reason)).

    Converged: the step is below tol max(1, |x|) and the closure residual max abs(P^p(x)
    - x) below max(10 tol, 1e3 eps max(1, max abs(M))) max(1, |x|) (rounding of P^p
    grows with the multipliers; measured up to 26 eps max abs(M) on 8 periods of 256 RK4
    steps); with ``check_period`` (p even) also
    P^(p/2)(x) != x, so that the orbit has period p and not a divisor of it.  Failures, as
    for :func:`nvlib.shoot`: ``"non_finite"`` (the orbit escaped), ``"singular"``
    (a multiplier +1), ``"runaway"`` (abs(x) beyond 100 times the start), ``"stagnated"``
    (the residual fell by less than 10 % in 7 steps), ``"max_iter"``,
    ``"period_mismatch"``.
    """
    with np.errstate(all="ignore"):        # an escaping map orbit: inf/NaN, reported
        return _newton_orbit_steps(it, sys_, x, p, tol, max_iter, check_period)


def _newton_orbit_steps(it, sys_, x, p, tol, max_iter, check_period):
    n = x.size
    eye = np.eye(n)
    scale0 = max(1.0, float(np.abs(x).max()))
    history = []
    for _ in range(max_iter):
        y, M = it(sys_, x, p)
        r = y - x
        res = float(np.abs(r).max())                 # NaN/inf when the orbit escaped
        if not math.isfinite(res):
            return None, None, ("non_finite", f"the orbit from x = {np.round(x, 6).tolist()} "
                                "escaped within the period (P^p is not finite)")
        history.append(res)
        if len(history) >= 8 and res > 0.9 * history[-8]:
            return None, None, ("stagnated", f"Newton stagnated: the residual went from "
                                f"{history[-8]:.3g} to {res:.3g} in 7 steps, not 10 % lower "
                                f"(no period-{p} orbit near the guess)")
        try:
            dx = np.linalg.solve(M - eye, -r)
        except np.linalg.LinAlgError:
            return None, None, ("singular", "M - I is singular (a multiplier +1: a fold or a "
                                "branch point of the orbit)")
        x = x + dx
        xs = max(1.0, float(np.abs(x).max()))
        if xs > 1e2 * scale0:
            return None, None, ("runaway", f"the iterate ran away to max |x| = {xs:.3g} (100 "
                                f"times the start): no period-{p} orbit near the guess")
        if float(np.abs(dx).max()) <= tol * xs:
            y, M = it(sys_, x, p)
            res = float(np.abs(y - x).max())
            if not math.isfinite(res):
                return None, None, ("non_finite", "the converged orbit escaped")
            bound = max(10 * tol, 1e3 * _EPS * max(1.0, float(np.abs(M).max()))) * xs
            if not res <= bound:
                return None, None, ("stagnated", f"the Newton step is below tol but the "
                                    f"closure residual {res:.3g} is not (> {bound:.3g})")
            if check_period and p % 2 == 0:
                gap = float(np.abs(it(sys_, x, p // 2)[0] - x).max())
                if gap <= 1e3 * tol * xs:
                    return None, None, ("period_mismatch", f"Newton converged to an orbit of "
                                        f"period {p // 2} (or a divisor), not {p}")
            return x, M, None
    return None, None, ("max_iter", f"no convergence in {max_iter} Newton steps")


def period_doubling_cascade(system, param, x0, lam_range, *, n_doublings=4, steps_per_period=256,
                            n_scan=100, tol=1e-12, n_settle=400, progress=False):
    r"""Locate the first period-doubling points of a cascade on the multiplier condition.

    Level k follows the orbit of period :math:`p = 2^{k-1}` -- a fixed point of
    :math:`\mathbf P^p`, the p-th iterate of a map or the stroboscopic map over p forcing
    periods (fixed-step RK4 with its variational equation, compiled) -- by Newton's method
    on :math:`\mathbf P^p(\mathbf x) - \mathbf x = 0` while the parameter steps along
    ``lam_range``, until

    .. math:: g(\lambda) = \det\big(\mathbf M_p(\lambda) + \mathbf I\big), \qquad
              \mathbf M_p = \partial \mathbf P^p / \partial \mathbf x,

    changes sign (a real multiplier passes through -1); Brent's method then solves
    :math:`g = 0`.  The next level starts on the new, doubled orbit, reached by iterating
    from the old one a little past :math:`\lambda_k`; its scan step is the last gap
    divided by Feigenbaum's delta (only a step size: the points do not depend on it).

    Parameters
    ----------
    system : map, StroboscopicMap or periodically forced System
    param : str
        The parameter varied.
    x0 : array_like, shape (n_states,)
        A state near the stable period-1 orbit at ``lam_range[0]`` (it is iterated onto it).
    lam_range : (float, float)
        Start (the period-1 orbit stable there) and end of the search; may decrease.
    n_doublings : int
        Number of period-doubling points sought (1 ... 12).
    steps_per_period : int
        RK4 steps per forcing period (flows; ignored for maps, taken from a
        StroboscopicMap).  The points carry the RK4 error, O(steps_per_period^-4).
    n_scan : int
        Steps of the first scan across ``lam_range``.
    tol : float
        Newton tolerance (relative step); Brent's method stops at ``tol`` relative in lambda.
    n_settle : int
        Iterates (forcing periods) of each orbit period used to settle on a new orbit.

    Returns
    -------
    PeriodDoublingCascade

    Examples
    --------
    >>> import nvlib as nv
    >>> pd = nv.period_doubling_cascade(nv.LogisticMap(r=2.8), "r", [0.5], (2.8, 3.57),
    ...                                 n_doublings=2)
    >>> [round(float(v), 10) for v in pd.values]
    [3.0, 3.4494897428]
    """
    from scipy.optimize import brentq
    system.check_param(param)
    check_steps_per_period(steps_per_period)
    it = _Iterate(system, param, steps_per_period)
    base = it.system
    x = base.check_state(x0).copy()
    lo, hi = (float(v) for v in check_array("lam_range", lam_range, shape=(2,)))
    if lo == hi:
        raise ValueError("`lam_range` must have two different ends.")
    n_doublings = check_int("n_doublings", n_doublings, 1, 12)
    n_scan = check_int("n_scan", n_scan, 2, 100_000)
    tol = check_real("tol", tol, 0, low_open=True)
    n_settle = check_int("n_settle", n_settle, 1, 1_000_000)
    check_work(n_scan * n_settle * (1 if getattr(system, "is_map", False) else steps_per_period),
               ("n_scan", "n_settle", "steps_per_period"))
    sign = 1.0 if hi > lo else -1.0
    inside = (lambda v: lo <= v <= hi) if sign > 0 else (lambda v: hi <= v <= lo)
    found, states, mults = [], [], []
    lam_s, step, p = lo, (hi - lo) / n_scan, 1
    x = it.settle(it.at(lam_s), x, n_settle)
    message, fail = "", None
    for _ in progress_bar(range(n_doublings), progress, n_doublings, "period doubling"):
        s0 = it.at(lam_s)
        xs, M, why = _newton_orbit(it, s0, x, p, tol, check_period=True)
        if xs is None:
            fail = why[0]
            message = f"no period-{p} orbit found at {param} = {lam_s:.8g}: {why[1]}"
            break
        g_prev, lam_prev, x_prev = np.linalg.det(M + np.eye(M.shape[0])), lam_s, xs
        bracket = None
        lam = lam_s
        for _ in range(40 * n_scan):
            lam = lam + step
            if not inside(lam):
                break
            xn, Mn, why = _newton_orbit(it, it.at(lam), x_prev, p, tol)
            if xn is None:
                fail = why[0]
                message = (f"the period-{p} orbit was lost at {param} = {lam:.8g} before a "
                           f"multiplier -1: {why[1]}")
                break
            gn = np.linalg.det(Mn + np.eye(Mn.shape[0]))
            if np.sign(gn) != np.sign(g_prev):
                bracket = (lam_prev, lam, x_prev)
                break
            g_prev, lam_prev, x_prev = gn, lam, xn
        if bracket is None:
            message = message or (f"no multiplier -1 of the period-{p} orbit in {param} in "
                                  f"{tuple(lam_range)}")
            break
        a, b, xa = bracket
        memo = {"x": xa}

        class _Lost(Exception):
            pass

        def g(v):
            xv, Mv, why_ = _newton_orbit(it, it.at(v), memo["x"], p, tol)
            if xv is None:
                raise _Lost(why_)
            memo["x"], memo["M"] = xv, Mv
            return np.linalg.det(Mv + np.eye(Mv.shape[0]))

        try:
            lam_k = brentq(g, min(a, b), max(a, b), xtol=tol * max(1.0, abs(a)), rtol=1e-15)
            g(lam_k)
        except _Lost as lost:
            fail = lost.args[0][0]
            message = (f"the period-{p} orbit was lost inside the bracket ({a:.8g}, {b:.8g}) "
                       f"of {param}: {lost.args[0][1]}")
            break
        found.append(lam_k)
        states.append(memo["x"].copy())
        mults.append(np.sort_complex(np.linalg.eigvals(memo["M"])))
        # the doubled orbit: settle on it a little past lambda_k, from the old orbit
        gap = (lam_k - found[-2]) / FEIGENBAUM_DELTA if len(found) >= 2 else 2 * step
        lam_s = lam_k + 0.3 * gap
        w, V = np.linalg.eig(memo["M"])
        v = np.real(V[:, np.argmin(np.abs(w + 1))])
        x = it.settle(it.at(lam_s), memo["x"] + 1e-3 * v * max(1.0, np.abs(memo["x"]).max()),
                      n_settle * 2 * p)
        if len(found) < n_doublings and not np.all(np.isfinite(x)):
            fail = "escaped"
            message = (f"the orbit escaped while settling past {param} = {lam_k:.8g} (at "
                       f"{lam_s:.8g}): no stable period-{2 * p} orbit born there (a "
                       "subcritical doubling?)")
            break
        p *= 2
        step = gap / 10 if len(found) >= 2 else step / 4
    n_found = len(found)
    ok = n_found == n_doublings
    n = base.n_states
    return PeriodDoublingCascade(
        param=param, values=np.array(found), periods=2 ** np.arange(n_found),
        states=np.array(states).T if states else np.empty((n, 0)),
        multipliers=np.array(mults).T if mults else np.empty((n, 0)),
        success=ok, status="completed" if ok else (fail or "incomplete"),
        message=f"{n_found} period-doubling points" + ("" if ok else f"; {message}"))


# ---------------------------------------------------------------------------------------
# Rotation numbers: sine-circle map and forced oscillators
# ---------------------------------------------------------------------------------------
class SineCircleMap(MapModel):
    r"""Sine-circle map (lift) :math:`\theta_{k+1} = \theta_k + \Omega - \frac{K}{2\pi}\sin 2\pi\theta_k`.

    The standard model of mode locking (Arnold 1965): for :math:`K < 1` it is an invertible
    circle map; its rotation number :math:`\rho = \lim (\theta_k - \theta_0)/k` is locked
    to a rational p/q on tongues that grow from :math:`\Omega = p/q` at K = 0, the 0/1
    tongue being exactly :math:`|\Omega| \le K/(2\pi)`.  At K = 1 the tongues fill a set
    of full measure (the devil's staircase is complete) and beyond it the map is not
    invertible and may be chaotic.  The state is the lift (not reduced mod 1), so the
    rotation number is the mean advance.
    """

    states = ("theta",)
    parameters = (Param("Omega", 0.0, doc="bare rotation (winding) number"),
                  Param("K", 0.5, low=0.0, doc="nonlinearity (coupling) strength"))

    @staticmethod
    def rule(k, x, p):
        (th,) = x
        return (th + p.Omega - p.K / (2.0 * np.pi) * np.sin(2.0 * np.pi * th),)

    @staticmethod
    def jacobian_rule(k, x, p):
        return ((1.0 - p.K * np.cos(2.0 * np.pi * x[0]),),)


@dataclass(frozen=True, repr=False)
class RotationNumbers(Result):
    r"""Result of :func:`rotation_numbers`.

    Attributes
    ----------
    rho : ndarray, shape (N,)
        Rotation number of each member: mean phase advance per forcing period over
        :math:`2\pi` (flows) or mean advance of the lift per iterate (maps); NaN where the
        member escaped.
    params : dict
        The per-member parameter values, each of shape (N,).
    n_record : int
        Periods (iterates) averaged over; the rounding error of rho is about
        1/(2 pi n_record) for a flow.
    escaped : ndarray of bool, shape (N,)
    """

    rho: np.ndarray
    params: dict
    n_record: int
    escaped: np.ndarray

    @property
    def success(self):
        return not bool(self.escaped.any())

    @property
    def status(self):
        """``"completed"``, or ``"escaped"`` when a member escaped."""
        return "completed" if self.success else "escaped"

    @property
    def message(self):
        n = int(self.escaped.sum())
        return "all members stayed bounded" if n == 0 else f"{n} members escaped"

    def __repr__(self):
        return f"RotationNumbers({self.rho.size} members, {self.n_record} periods)"

    def plot(self, ax=None, **kwargs):
        """rho against the first swept parameter; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        name, vals = next(iter(self.params.items()))
        kwargs.setdefault("lw", 1.0)
        lines = ax.plot(vals, self.rho, **kwargs)
        ax.set_xlabel(name)
        ax.set_ylabel("rotation number ρ")
        return lines


def _member_params(system, params, N=None):
    """Validated per-member parameter arrays (dict name -> (N,) array) and N."""
    if not params:
        raise ValueError("`params` must give at least one parameter with per-member values.")
    arrs = {}
    for key, val in params.items():
        system.check_param(key, "params")
        arrs[key] = check_array(f"params[{key!r}]", val, ndim=(0, 1))
    sizes = {a.size for a in arrs.values() if a.ndim == 1}
    if len(sizes) > 1:
        raise ValueError(f"the arrays of `params` must have one length, got {sorted(sizes)}.")
    N = sizes.pop() if sizes else 1
    out = {k: np.broadcast_to(a, (N,)).astype(float).copy() for k, a in arrs.items()}
    for i in {0, N - 1} | ({N // 2} if N > 2 else set()):
        system.with_params(**{k: float(v[i]) for k, v in out.items()})       # validate
    return out, N


def _member_periods(system, params, N):
    """Forcing period of every member (s)."""
    keys = list(params)
    T = np.empty(N)
    cache = {}
    for j in range(N):
        vals = tuple(float(params[k][j]) for k in keys)
        if vals not in cache:
            s = system.with_params(**dict(zip(keys, vals)))
            Tj = s.period
            if Tj is None:          # zero forcing amplitude: the period of its frequency
                freq = next((k for k in ("Omega", "omega") if k in s.params), None)
                if freq is None or s.params[freq] <= 0:
                    raise ValueError(f"member {j} of `params` makes {system.name} autonomous "
                                     "(no forcing period and no parameter 'Omega'/'omega').")
                Tj = 2 * np.pi / s.params[freq]
            cache[vals] = Tj
        T[j] = cache[vals]
    return T


def _phase_run(job):
    """Run the phase/tangent kernel (or its numpy twin) on one chunk of members."""
    (system, swept, PV, X, Qv, H, W, k0, n_steps, n_skip, every, angle, tangent, i_x, i_v,
     max_amp) = job
    from . import _fast
    N = X.shape[1]
    theta, logs, escaped = np.zeros(N), np.zeros(N), np.zeros(N, dtype=bool)
    kern = _fast.phase_tangent_kernel(system, swept, angle=angle, tangent=tangent, i_x=i_x, i_v=i_v)
    if kern is not None:
        kern(X, Qv, system.p, PV if swept else np.zeros((1, N)), H, W, k0, n_steps, n_skip,
             every, theta, logs, max_amp, escaped)
        return X, Qv, theta, logs, escaped
    return _phase_run_numpy(system, swept, PV, X, Qv, H, W, k0, n_steps, n_skip, every,
                            angle, tangent, i_x, i_v, max_amp)


def _phase_run_numpy(system, swept, PV, X, Qv, H, W, k0, n_steps, n_skip, every, angle,
                     tangent, i_x, i_v, max_amp):
    """The same algorithm vectorised over members with numpy (fallback)."""
    from ._validation import stack_states
    n, N = X.shape
    vals = system.params
    for i, k in enumerate(swept):
        vals[k] = PV[i]
    p = type(system.p)(**vals)
    jac = system.jacobian_function()
    if tangent and jac is None:
        from .systems import numerical_jacobian

        def jac(t, x, p_):
            return np.stack([numerical_jacobian(system.rule, t[j], x[:, j], p_)
                             for j in range(x.shape[1])], axis=-1)

    def f(t, x):
        return stack_states(system.rule(t, x, p), (n, N))

    def J(t, x):
        rows = jac(t, x, p)
        return np.array([[np.broadcast_to(np.asarray(e, float), (N,)) for e in row]
                         for row in rows])

    def Jq(t, x, q):
        return np.einsum("ijm,jm->im", J(t, x), q)

    theta, logs = np.zeros(N), np.zeros(N)
    escaped = np.zeros(N, dtype=bool)
    ang = np.arctan2(-X[i_v] / W, X[i_x])
    with np.errstate(all="ignore"):
        for step in range(n_steps):
            t = (k0 + step) * H
            k1 = f(t, X)
            k2 = f(t + H / 2, X + H / 2 * k1)
            k3 = f(t + H / 2, X + H / 2 * k2)
            k4 = f(t + H, X + H * k3)
            if tangent:
                d1 = Jq(t, X, Qv)
                d2 = Jq(t + H / 2, X + H / 2 * k1, Qv + H / 2 * d1)
                d3 = Jq(t + H / 2, X + H / 2 * k2, Qv + H / 2 * d2)
                d4 = Jq(t + H, X + H * k3, Qv + H * d3)
                Qv = Qv + H / 6 * (d1 + 2 * d2 + 2 * d3 + d4)
            X = X + H / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            if angle:
                new = np.arctan2(-X[i_v] / W, X[i_x])
                d = (new - ang + np.pi) % (2 * np.pi) - np.pi
                ang = new
                if step >= n_skip:
                    theta += np.where(escaped, 0.0, d)
            if tangent and (step + 1) % every == 0:
                nrm = np.sqrt(np.sum(Qv**2, axis=0))
                if step >= n_skip:
                    logs += np.where(escaped, 0.0, np.log(nrm))
                Qv = Qv / nrm
            escaped |= ~np.all(np.abs(X) <= max_amp, axis=0)
    return X, Qv, theta, logs, escaped


def _run_members(system, params, X, Qv, T, steps_per_period, n_transient, n_record, *,
                 angle, tangent, omega, i_x, i_v, executor, progress, max_amplitude, desc):
    """Split the members into chunks (for ``executor``) and run the kernel on each."""
    from .sweeps import map_parameters
    N = X.shape[1]
    # every parameter is read per member, whichever are swept: one compiled kernel per
    # system and kind, shared by staircases, tongue charts and surveys
    swept = tuple(system.p._fields)
    PV = np.array([np.broadcast_to(params.get(k, system.params[k]), (N,)) for k in swept],
                  dtype=float)
    H = T / steps_per_period
    W = np.broadcast_to(np.asarray(omega, float), (N,)).astype(float)
    n_chunks = 1 if executor is None else min(N, 8)
    edges = np.linspace(0, N, n_chunks + 1).astype(int)
    jobs = [(system, swept, PV[:, a:b].copy(), X[:, a:b].copy(), Qv[:, a:b].copy(), H[a:b].copy(),
             W[a:b].copy(), 0, (n_transient + n_record) * steps_per_period,
             n_transient * steps_per_period, steps_per_period, angle, tangent, i_x, i_v,
             float(max_amplitude)) for a, b in zip(edges[:-1], edges[1:])]
    parts = map_parameters(_phase_run, jobs, executor=executor, progress=progress, desc=desc)
    return tuple(np.concatenate([pt[i] for pt in parts], axis=-1) for i in range(5))


def rotation_numbers(system, params, x0=None, *, n_transient=200, n_record=600,
                     steps_per_period=32, omega=None, state=0, executor=None, progress=False,
                     max_amplitude=1e6):
    r"""Rotation numbers of an ensemble of parameter values, in one compiled run.

    *Forced oscillator* (``system.period`` not None): the phase angle
    :math:`\phi = \operatorname{atan2}(-\dot x/\omega, x)` of the response in the
    :math:`(x, \dot x/\omega)` plane is unwrapped at every RK4 step (steps of a quarter
    turn at most, so no advance is lost) and

    .. math:: \rho = \frac{\phi(t_0 + n T) - \phi(t_0)}{2\pi\, n}, \qquad T = 2\pi/\Omega,

    the mean phase advance of the oscillator per forcing period over :math:`2\pi` (a
    response locked p:q, p turns in q periods, has :math:`\rho = p/q` exactly; the free
    oscillator :math:`\omega_0/\Omega`).  Each member has its own step :math:`T/`
    ``steps_per_period``, so the forcing frequency may be swept.  *Map* (a circle-map
    lift such as :class:`SineCircleMap`): :math:`\rho = (\theta_n - \theta_0)/n`.

    Parameters
    ----------
    system : periodically forced System or map
    params : dict of array_like
        Per-member parameter values, each of shape (N,) (scalars are broadcast).
    x0 : array_like, shape (n_states,) or (n_states, N), optional
        Initial state(s); default (1, 0) for a flow's (x, v), 0 for a map.
    n_transient, n_record : int
        Forcing periods (iterates) discarded, then averaged over.  Locked members have
        :math:`|\rho - p/q| \lesssim 1/(2\pi n_{record})`, quasi-periodic ones wander
        by the same amount, so the plateau edges are resolved to about that.
    steps_per_period : int
        RK4 steps per forcing period (>= 4; 32 keeps the RK4 phase error of the forced
        van der Pol below 1e-5 per period for eps <= 1).
    omega : float or array_like, optional
        Frequency scaling the velocity in the phase plane; default the system's parameter
        ``omega0`` if it has one, else 1.
    state : int
        Index of the position (the velocity is the next state); maps: the lift.
    executor, progress
        Run chunks of members on a ``concurrent.futures``-style executor (threads run in
        parallel: the compiled kernel releases the GIL); progress bar.

    Returns
    -------
    RotationNumbers

    Examples
    --------
    >>> import nvlib as nv
    >>> res = nv.rotation_numbers(nv.SineCircleMap(K=0.5), {"Omega": [0.05, 0.5]})
    >>> [round(float(r), 6) for r in res.rho]
    [0.0, 0.5]
    """
    par, N = _member_params(system, params)
    n_transient = check_int("n_transient", n_transient, 0)
    n_record = check_int("n_record", n_record, 1)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    n = system.n_states
    is_map = getattr(system, "is_map", False)
    steps = check_steps_per_period(steps_per_period)
    check_work(N * (n_transient + n_record) * (1 if is_map else steps),
               ("params", "n_transient", "n_record", "steps_per_period"))
    if x0 is None:
        X = np.zeros((n, N))
        if not is_map:
            X[int(state)] = 1.0
    else:
        X = check_array("x0", x0, ndim=(1, 2))
        X = np.repeat(X[:, None], N, axis=1) if X.ndim == 1 else X.copy()
        if X.shape != (n, N):
            raise ValueError(f"`x0` must have shape ({n},) or ({n}, {N}), got {X.shape}.")
    if is_map:
        every_param = {k: par.get(k, np.full(N, v)) for k, v in system.params.items()}
        orbit = system.iterate(X, n_record, n_transient=n_transient, sample_every=n_record,
                               params=every_param, max_amplitude=max_amplitude)
        rho = (orbit.x[int(state), -1] - orbit.x[int(state), 0]) / n_record
        return RotationNumbers(rho=np.where(orbit.escaped, np.nan, rho), params=par,
                               n_record=n_record, escaped=orbit.escaped)
    steps = check_steps_per_period(steps_per_period)
    i_x = system.state_index(state)
    if i_x + 1 >= n:
        raise ValueError(f"`state` = {state!r}: the velocity must be the next state.")
    if omega is None:
        omega = par.get("omega0", system.params.get("omega0", 1.0))
    omega = np.broadcast_to(check_array("omega", omega, ndim=(0, 1)), (N,))
    if np.any(omega <= 0):
        raise ValueError("`omega` must be > 0.")
    T = _member_periods(system, par, N)
    _, _, theta, _, esc = _run_members(system, par, X, np.zeros((n, N)), T, steps, n_transient,
                                       n_record, angle=True, tangent=False, omega=omega,
                                       i_x=i_x, i_v=i_x + 1, executor=executor,
                                       progress=progress, max_amplitude=max_amplitude,
                                       desc="rotation numbers")
    rho = theta / (2 * np.pi * n_record)
    return RotationNumbers(rho=np.where(esc, np.nan, rho), params=par, n_record=n_record,
                           escaped=esc)


def _near_fraction(rho, max_denominator, tol):
    """(p, q) of the simplest fraction within tol of each rho, or (0, 0)."""
    P, Q = np.zeros(rho.shape, int), np.zeros(rho.shape, int)
    done = ~np.isfinite(rho)
    for q in range(1, max_denominator + 1):
        p = np.rint(rho * q)
        hit = ~done & (np.abs(rho - p / q) <= tol)
        P[hit], Q[hit] = p[hit].astype(int), q
        done |= hit
    return P, Q


@dataclass(frozen=True, repr=False)
class DevilsStaircase(Result):
    """Result of :func:`devils_staircase`: rotation number against one parameter.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n_values,)
    rho : ndarray, shape (n_values,)
    tol : float
        Members within ``tol`` of a fraction p/q count as locked to it.
    fixed : dict
        The other parameters (as the system had them).
    """

    param: str
    values: np.ndarray
    rho: np.ndarray
    tol: float
    fixed: dict = field(default_factory=dict)

    def __repr__(self):
        return (f"DevilsStaircase({self.param}: {self.values.size} values, "
                f"{len(self.plateaus())} plateaus)")

    def locked(self, p, q):
        """Boolean mask of the values locked to rho = p/q."""
        return np.abs(self.rho - p / q) <= self.tol

    def plateau(self, p, q):
        """(first, last) value of the widest run locked to p/q, or None."""
        m = self.locked(p, q)
        if not m.any():
            return None
        edges = np.flatnonzero(np.diff(np.r_[0, m.astype(int), 0]))
        runs = edges.reshape(-1, 2)
        a, b = runs[np.argmax(runs[:, 1] - runs[:, 0])]
        return float(self.values[a]), float(self.values[b - 1])

    def plateaus(self, max_denominator=5, min_points=3):
        """[(p, q, first, last)] of the locked plateaus with q <= max_denominator and at
        least ``min_points`` values, in order of the parameter."""
        P, Q = _near_fraction(self.rho, max_denominator, self.tol)
        out = []
        i = 0
        while i < self.values.size:
            j = i
            while j + 1 < self.values.size and Q[j + 1] and (P[j + 1], Q[j + 1]) == (P[i], Q[i]):
                j += 1
            if Q[i] and j - i + 1 >= min_points:
                from math import gcd
                g = gcd(int(P[i]), int(Q[i])) or 1
                out.append((int(P[i]) // g, int(Q[i]) // g, float(self.values[i]),
                            float(self.values[j])))
            i = j + 1
        return out

    def plot(self, ax=None, annotate=True, **kwargs):
        """rho against the parameter, plateaus labelled p/q; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("color", "k")
        kwargs.setdefault("lw", 1.0)
        lines = ax.plot(self.values, self.rho, **kwargs)
        if annotate:
            for p, q, a, b in self.plateaus():
                ax.annotate(f"{p}/{q}", ((a + b) / 2, p / q), xytext=(0, 4),
                            textcoords="offset points", ha="center", fontsize=7, color="tab:red")
        ax.set_xlabel(self.param)
        ax.set_ylabel("rotation number ρ")
        return lines


def devils_staircase(system, param, values, x0=None, *, n_transient=200, n_record=600,
                     steps_per_period=32, tol=None, executor=None, progress=False):
    r"""Rotation number against one parameter: the devil's staircase of mode locking.

    :func:`rotation_numbers` over ``values``; the staircase is flat (locked, rational
    :math:`\rho = p/q`) on the plateaus and rises through irrational (quasi-periodic)
    values between them.

    Parameters
    ----------
    system, x0, n_transient, n_record, steps_per_period, executor, progress
        As :func:`rotation_numbers`.
    param : str
    values : array_like, shape (n_values,)
    tol : float, optional
        Locking tolerance in rho (default 0.25/n_record for a flow, 1e-9 for a map).  A
        response locked p:q returns to its phase every q periods, so with ``n_record`` a
        multiple of q its rho is p/q to the residual of the transient; choose
        ``n_record`` divisible by the denominators of interest (120, 240, 600 ...).

    Returns
    -------
    DevilsStaircase
    """
    values = check_array("values", values, ndim=1)
    res = rotation_numbers(system, {param: values}, x0, n_transient=n_transient,
                           n_record=n_record, steps_per_period=steps_per_period,
                           executor=executor, progress=progress)
    is_map = getattr(system, "is_map", False)
    tol = (1e-9 if is_map else 0.25 / res.n_record) if tol is None else \
        check_real("tol", tol, 0, low_open=True)
    fixed = {k: v for k, v in system.params.items() if k != param}
    return DevilsStaircase(param=param, values=values, rho=res.rho, tol=tol, fixed=fixed)


@dataclass(frozen=True, repr=False)
class ArnoldTongues(Result):
    """Result of :func:`arnold_tongues`: rotation number on a grid of two parameters.

    Attributes
    ----------
    param : (str, str)
        The two parameters (horizontal, vertical).
    values : (ndarray, ndarray)
        Their grids, shapes (n1,) and (n2,).
    rho : ndarray, shape (n2, n1)
        ``rho[i, j]`` at ``param[1] = values[1][i]``, ``param[0] = values[0][j]``.
    tol : float
    """

    param: tuple
    values: tuple
    rho: np.ndarray
    tol: float

    def __repr__(self):
        return f"ArnoldTongues({self.param[0]} x {self.param[1]}: {self.rho.shape[1]} x {self.rho.shape[0]})"

    def locked(self, p, q):
        """Boolean mask (n2, n1) of the grid points locked to p/q."""
        return np.abs(self.rho - p / q) <= self.tol

    def boundaries(self, p, q):
        """(lower, upper) edges in ``param[0]`` of the p/q tongue for each ``values[1]``
        (the extreme locked grid values of the run containing the most points; NaN rows
        where nothing is locked), two arrays of shape (n2,)."""
        lo, hi = np.full(self.rho.shape[0], np.nan), np.full(self.rho.shape[0], np.nan)
        v1 = self.values[0]
        for i, row in enumerate(self.locked(p, q)):
            if row.any():
                edges = np.flatnonzero(np.diff(np.r_[0, row.astype(int), 0])).reshape(-1, 2)
                a, b = edges[np.argmax(edges[:, 1] - edges[:, 0])]
                lo[i], hi[i] = v1[a], v1[b - 1]
        return lo, hi

    def plot(self, ax=None, fractions=((1, 1), (1, 2), (1, 3), (2, 1), (2, 3), (3, 2)), **kwargs):
        """rho as a colour map with the listed tongues outlined; returns the artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("cmap", "viridis")
        kwargs.setdefault("shading", "nearest")
        art = [ax.pcolormesh(self.values[0], self.values[1], self.rho, **kwargs)]
        for p, q in fractions:
            m = self.locked(p, q)
            if m.any() and not m.all():
                art.append(ax.contour(self.values[0], self.values[1], m.astype(float), [0.5],
                                      colors="w", linewidths=0.8))
                i, j = np.unravel_index(np.argmax(m[::-1]), m.shape)
                i = m.shape[0] - 1 - i
                art.append(ax.annotate(f"{p}/{q}", (self.values[0][j], self.values[1][i]),
                                       xytext=(0, 3), textcoords="offset points",
                                       ha="center", va="bottom", color="w", fontsize=7))
        ax.set_xlabel(self.param[0])
        ax.set_ylabel(self.param[1])
        return art


def arnold_tongues(system, param, values, x0=None, *, n_transient=60, n_record=120,
                   steps_per_period=32, tol=None, executor=None, progress=False):
    r"""Arnold tongues: rotation numbers on a grid of two parameters, one compiled run.

    Parameters
    ----------
    system, x0, n_transient, n_record, steps_per_period, executor, progress
        As :func:`rotation_numbers` (all n1 x n2 grid points are one ensemble).
    param : (str, str)
        Horizontal and vertical parameters, e.g. ``("Omega", "F")``.
    values : (array_like, array_like)
        Their grids, shapes (n1,) and (n2,).
    tol : float, optional
        Locking tolerance in rho (default 0.25/n_record for a flow, 1e-9 for a map).  A
        response locked p:q returns to its phase every q periods, so with ``n_record`` a
        multiple of q its rho is p/q to the residual of the transient; choose
        ``n_record`` divisible by the denominators of interest (120, 240, 600 ...).

    Returns
    -------
    ArnoldTongues
    """
    if not (isinstance(param, (tuple, list)) and len(param) == 2):
        raise ValueError(f"`param` must be two parameter names, got {param!r}.")
    if not (isinstance(values, (tuple, list)) and len(values) == 2):
        raise ValueError("`values` must be two grids (values of param[0], values of param[1]).")
    v1 = check_array("values[0]", values[0], ndim=1)
    v2 = check_array("values[1]", values[1], ndim=1)
    G1, G2 = np.meshgrid(v1, v2)
    res = rotation_numbers(system, {param[0]: G1.ravel(), param[1]: G2.ravel()}, x0,
                           n_transient=n_transient, n_record=n_record,
                           steps_per_period=steps_per_period, executor=executor,
                           progress=progress)
    is_map = getattr(system, "is_map", False)
    tol = (1e-9 if is_map else 0.25 / res.n_record) if tol is None else \
        check_real("tol", tol, 0, low_open=True)
    return ArnoldTongues(param=tuple(param), values=(v1, v2), rho=res.rho.reshape(G1.shape),
                         tol=tol)


# ---------------------------------------------------------------------------------------
# Type-I intermittency
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class IntermittencyScaling(Result):
    r"""Result of :func:`intermittency_scaling`.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n_values,)
    critical : float
        The saddle-node parameter :math:`\lambda_c`.
    distance : ndarray, shape (n_values,)
        :math:`|\lambda_c - \lambda|`.
    mean_length : ndarray, shape (n_values,)
        Mean laminar length (in periods of the orbit, i.e. iterates / ``period``).
    n_phases : ndarray of int, shape (n_values,)
        Number of complete laminar phases averaged.
    exponent, prefactor : float
        Least-squares fit :math:`\langle \ell\rangle = C\,|\lambda_c - \lambda|^{\beta}`
        (type-I theory: :math:`\beta = -1/2`).
    """

    param: str
    values: np.ndarray
    critical: float
    distance: np.ndarray
    mean_length: np.ndarray
    n_phases: np.ndarray
    exponent: float
    prefactor: float

    def __repr__(self):
        return f"IntermittencyScaling({self.param}: exponent {self.exponent:.4f})"

    def plot(self, ax=None, **kwargs):
        """log-log mean laminar length against the distance, with the fit; returns lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("marker", "o")
        kwargs.setdefault("ls", "none")
        lines = ax.loglog(self.distance, self.mean_length, **kwargs)
        d = np.geomspace(self.distance.min(), self.distance.max(), 50)
        lines += ax.loglog(d, self.prefactor * d ** self.exponent, "r-", lw=1,
                           label=f"slope {self.exponent:.3f}")
        ax.set_xlabel(f"|{self.param}_c − {self.param}|")
        ax.set_ylabel("mean laminar length")
        ax.legend(fontsize="small")
        return lines


def _laminar_lengths(near):
    """Lengths of the complete runs of True in a boolean series (first and last dropped)."""
    edges = np.flatnonzero(np.diff(np.r_[0, near.astype(np.int8), 0]))
    runs = edges.reshape(-1, 2)
    lengths = runs[:, 1] - runs[:, 0]
    if runs.size and runs[0, 0] == 0:
        lengths = lengths[1:]
    if runs.size and runs[-1, 1] == near.size:
        lengths = lengths[:-1]
    return lengths


def intermittency_scaling(system, param, values, critical, x0=None, *, period=3, tol=1e-3,
                          n_iter=200_000, n_transient=1000, min_length=2):
    r"""Laminar phases of type-I intermittency and the scaling of their mean length.

    Just before a saddle-node of a period-``period`` orbit of a map (for the logistic map
    the period-3 window at :math:`r_c = 1 + \sqrt 8`), an orbit spends long *laminar*
    phases near the ghost of the orbit, :math:`|x_{k+p} - x_k| <` ``tol``, separated by
    chaotic bursts.  The passage through the narrow channel of the p-th iterate near its
    tangency takes a time :math:`\propto (\lambda_c - \lambda)^{-1/2}` (Pomeau &
    Manneville 1980).  All ``values`` are iterated as one compiled ensemble.

    Parameters
    ----------
    system : map
    param : str
    values : array_like, shape (n_values,)
        Parameter values on one side of ``critical`` (all distinct from it).
    critical : float
        The saddle-node (tangency) parameter.
    x0 : array_like, optional
        Initial state (default 0.3 in every state).
    period : int
        Period of the orbit born at the tangency.
    tol : float
        Channel half-width defining "laminar".
    n_iter, n_transient : int
        Iterates recorded, after the transient.
    min_length : int
        Runs shorter than this many periods are bursts passing by, not laminar phases.

    Returns
    -------
    IntermittencyScaling
    """
    if not getattr(system, "is_map", False):
        raise ValueError("`system` must be a map (for a flow, pass its StroboscopicMap).")
    values = check_array("values", values, ndim=1, min_size=2)
    critical = check_real("critical", critical)
    if np.any(values == critical):
        raise ValueError("`values` must not contain `critical` itself.")
    period = check_int("period", period, 1)
    tol = check_real("tol", tol, 0, low_open=True)
    n_iter = check_int("n_iter", n_iter, 10 * period)
    min_length = check_int("min_length", min_length, 1, n_iter)
    N = values.size
    X = np.full((system.n_states, N), 0.3) if x0 is None else \
        np.repeat(check_array("x0", x0, ndim=1)[:, None], N, axis=1)
    orbit = system.iterate(X, n_iter, n_transient=check_int("n_transient", n_transient, 0),
                           params={param: values})
    x = orbit.x[0]                                              # (n_iter + 1, N)
    near = np.abs(x[period:] - x[:-period]) < tol
    mean, count = np.full(N, np.nan), np.zeros(N, int)
    for j in range(N):
        ell = _laminar_lengths(near[:, j]) / period
        ell = ell[ell >= min_length]
        count[j] = ell.size
        if ell.size:
            mean[j] = ell.mean()
    dist = np.abs(critical - values)
    ok = np.isfinite(mean) & (count >= 5)
    if ok.sum() < 2:
        raise ValueError("fewer than two `values` gave 5 or more laminar phases: increase "
                         "`n_iter` or move `values` closer to `critical`.")
    slope, icpt = np.polyfit(np.log(dist[ok]), np.log(mean[ok]), 1)
    return IntermittencyScaling(param=param, values=values, critical=critical, distance=dist,
                                mean_length=mean, n_phases=count, exponent=float(slope),
                                prefactor=float(np.exp(icpt)))


# ---------------------------------------------------------------------------------------
# Crisis: merging of symmetric attractors
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class AttractorMerging(Result):
    r"""Result of :func:`attractor_merging`.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n_values,)
    fraction : ndarray, shape (n_values,)
        Fraction of the section points in the well (side of ``threshold``) where each
        member's record starts, averaged over the members: 1 while every attractor is
        confined to one well, about 1/2 once they have merged.
    switches : ndarray of int, shape (n_values,)
        Number of well changes between successive section points, summed over members.
    mean_residence : ndarray, shape (n_values,)
        Mean number of forcing periods between switches (inf where there is none).
    merging : float
        Estimate of the merging (crisis) parameter: the midpoint of ``bracket``.
    bracket : (float, float)
        Last value with no switch and first value after it with switches (refined by
        bisection when ``n_bisect`` > 0); NaN when no switch or no confined value is seen.
    n_record : int
    """

    param: str
    values: np.ndarray
    fraction: np.ndarray
    switches: np.ndarray
    mean_residence: np.ndarray
    merging: float
    bracket: tuple
    n_record: int

    def __repr__(self):
        return f"AttractorMerging({self.param}: merging at {self.merging:.6g})"

    def plot(self, ax=None, **kwargs):
        """Fraction of section points in the starting well against the parameter."""
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("color", "k")
        lines = ax.plot(self.values, self.fraction, **kwargs)
        if np.isfinite(self.merging):
            lines.append(ax.axvline(self.merging, color="tab:red", ls="--", lw=0.8))
        ax.set_xlabel(self.param)
        ax.set_ylabel("fraction in the starting well")
        return lines


def _well_stats(system, param, values, X0, n_transient, n_record, steps, state, threshold):
    from .maps import StroboscopicMap
    m = X0.shape[1]
    vals = np.repeat(values, m)
    X = np.tile(X0, (1, values.size))
    orbit = StroboscopicMap(system, steps).iterate(X, n_record, n_transient=n_transient,
                                                   params={param: vals})
    right = orbit.x[state] > threshold                         # (n_samples, N * m)
    same = right == right[:1]                                  # in the well the record starts in
    frac = same.reshape(right.shape[0], values.size, m).mean(axis=(0, 2))
    sw = np.sum(right[1:] != right[:-1], axis=0).reshape(values.size, m).sum(axis=1)
    return frac, sw


def attractor_merging(system, param, values, x0, *, n_transient=200, n_record=1000,
                      steps_per_period=64, state=0, threshold=0.0, n_bisect=0,
                      executor=None, progress=False):
    r"""Merging of two symmetric attractors (one per potential well) as a parameter grows.

    Members start in one well (``x0``); on the stroboscopic section, the fraction of
    points in the well where the record starts stays 1 while each well has its own
    attractor and drops to about 1/2 once they have merged into one cross-well attractor
    (an interior/merging crisis, Grebogi, Ott & Yorke 1983).  Just beyond the crisis the
    orbit switches wells intermittently, with mean residence times that grow without
    bound as the parameter comes down to the crisis value.  Values run as one compiled
    ensemble; the bracket (last confined value, first switching value) is then halved
    ``n_bisect`` times.

    Parameters
    ----------
    system : periodically forced System
        With a symmetric pair of wells at ``state`` = +/- something (the two-well Duffing).
    param : str
        The swept parameter; it must not change the forcing period.
    values : array_like, shape (n_values,)
        Increasing values.
    x0 : array_like, shape (n_states,) or (n_states, m)
        Start(s) in the right-hand well.
    n_transient, n_record : int
        Forcing periods discarded, then recorded.  A switch rarer than about one in
        ``n_record`` periods is not seen, so the bracket is an upper estimate of the crisis
        by the value where the mean residence equals ``n_record``.
    steps_per_period : int
    state : int
    threshold : float
        Position of the barrier between the wells.
    n_bisect : int
        Bisection steps refining the bracket.

    Returns
    -------
    AttractorMerging
    """
    values = check_array("values", values, ndim=1, min_size=2)
    if np.any(np.diff(values) <= 0):
        raise ValueError("`values` must be increasing.")
    system.check_param(param)
    if system.period is None:
        raise ValueError(f"{system.name} is not periodically forced.")
    X0 = check_array("x0", x0, ndim=(1, 2))
    X0 = X0[:, None] if X0.ndim == 1 else X0
    if X0.shape[0] != system.n_states:
        raise ValueError(f"`x0` must have {system.n_states} rows, got {X0.shape[0]}.")
    n_transient = check_int("n_transient", n_transient, 0)
    n_record = check_int("n_record", n_record, 1)
    steps = check_steps_per_period(steps_per_period)
    n_bisect = check_int("n_bisect", n_bisect, 0, 60)
    check_work((values.size + n_bisect) * X0.shape[1] * (n_transient + n_record) * steps,
               ("values", "x0", "n_transient", "n_record", "steps_per_period"))
    state = system.state_index(state)
    threshold = check_real("threshold", threshold)
    from .sweeps import map_parameters
    chunks = np.array_split(values, 1 if executor is None else min(values.size, 8))
    parts = map_parameters(lambda v: _well_stats(system, param, v, X0, n_transient, n_record,
                                                 steps, state, threshold), chunks,
                           executor=executor, progress=progress, desc="attractor merging") \
        if executor is None else \
        map_parameters(_well_job, [(system, param, v, X0, n_transient, n_record, steps, state,
                                    threshold) for v in chunks], executor=executor,
                       progress=progress, desc="attractor merging")
    frac = np.concatenate([p[0] for p in parts])
    sw = np.concatenate([p[1] for p in parts])
    bracket = (math.nan, math.nan)
    first = np.flatnonzero(sw > 0)
    if first.size and first[0] > 0:
        k = first[0]
        a, b = float(values[k - 1]), float(values[k])
        for _ in range(n_bisect):
            mid = 0.5 * (a + b)
            _, s_mid = _well_stats(system, param, np.array([mid]), X0, n_transient, n_record,
                                   steps, state, threshold)
            a, b = (a, mid) if s_mid[0] > 0 else (mid, b)
        bracket = (a, b)
    residence = np.where(sw > 0, n_record * X0.shape[1] / np.maximum(sw, 1), np.inf)
    return AttractorMerging(param=param, values=values, fraction=frac, switches=sw,
                            mean_residence=residence, merging=0.5 * (bracket[0] + bracket[1]),
                            bracket=bracket, n_record=n_record)


def _well_job(job):
    return _well_stats(*job)


# ---------------------------------------------------------------------------------------
# Survey for the dashboard
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ChaosSurvey(Result):
    r"""Result of :func:`chaos_survey`: what a chaos dashboard shows, per parameter value.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n_values,)
        Increasing parameter values.
    points : ndarray, shape (n_values, n_record, n_states)
        Stroboscopic section points (as :attr:`nvlib.OrbitDiagram.points`).
    lyapunov : ndarray, shape (n_values,)
        Largest Lyapunov exponent (1/s) of the attractor at each value.
    t : ndarray, shape (n_samples,)
        Times of the recorded time series (s, from the end of the transient).
    x : ndarray, shape (n_states, n_samples, n_values)
        Time series (state axis, sample axis, member axis last).
    frequencies : ndarray, shape (n_freq,)
        Angular frequencies (rad/s) of the spectra.
    spectra : ndarray, shape (n_freq, n_values)
        One-sided amplitude spectra of state 0 (Hann window).
    states : tuple
    escaped : ndarray of bool, shape (n_values,)
    """

    param: str
    values: np.ndarray
    points: np.ndarray
    lyapunov: np.ndarray
    t: np.ndarray
    x: np.ndarray
    frequencies: np.ndarray
    spectra: np.ndarray
    states: tuple
    escaped: np.ndarray
    forcing_frequency: float

    def __repr__(self):
        return f"ChaosSurvey({self.param}: {self.values.size} values in [{self.values[0]:g}, {self.values[-1]:g}])"

    def index(self, value):
        """Index of the precomputed value nearest ``value``.

        Raises
        ------
        ValueError
            When ``value`` lies outside [values[0], values[-1]].
        """
        v = check_real("value", value)
        lo, hi = float(self.values[0]), float(self.values[-1])
        if not lo <= v <= hi:
            raise ValueError(f"`{self.param}` = {v:g} is outside the precomputed range "
                             f"[{lo:g}, {hi:g}] of this survey.")
        return int(np.argmin(np.abs(self.values - v)))

    def plot(self, ax=None, state=0, **kwargs):
        """The orbit diagram (section points against the parameter); returns ``[scatter]``."""
        from .plotting import get_ax
        ax = get_ax(ax)
        P = np.repeat(self.values, self.points.shape[1])
        kwargs.setdefault("s", 0.3)
        kwargs.setdefault("color", "k")
        kwargs.setdefault("linewidths", 0)
        art = ax.scatter(P, self.points[:, :, state].ravel(), **kwargs)
        ax.set_xlabel(self.param)
        ax.set_ylabel(f"{self.states[state]} on the section")
        return [art]


def chaos_survey(system, param, values, x0, *, n_transient=300, n_record=128,
                 steps_per_period=64, sample_every=4, n_lyapunov=200, executor=None,
                 progress=False):
    r"""Orbit diagram, largest Lyapunov exponent, time series and spectra against a parameter.

    One compiled ensemble integrates every value past its transient and records
    ``n_record`` forcing periods (the section points, a time series sampled every
    ``sample_every`` steps and its Hann-windowed amplitude spectrum); a
    second compiled run carries one tangent vector per value over ``n_lyapunov`` periods,
    renormalised every period, for the largest Lyapunov exponent
    :math:`\lambda_1 = \frac1{t}\sum \ln\lVert\mathbf q\rVert` (Benettin's method with one
    vector).  Everything a dashboard redraws is then in the result.

    Parameters
    ----------
    system : periodically forced System with an analytic Jacobian
    param : str
        Swept parameter (must not change the forcing period).
    values : array_like, shape (n_values,)
        Increasing values.
    x0 : array_like, shape (n_states,)
    n_transient, n_record : int
        Forcing periods discarded, then recorded.
    steps_per_period : int
        RK4 steps per forcing period.
    sample_every : int
        RK4 steps between samples of the time series; must divide ``steps_per_period``.
    n_lyapunov : int
        Periods averaged for the exponent (after the transient).
    executor, progress
        For the exponent run, as :func:`rotation_numbers`.

    Returns
    -------
    ChaosSurvey
    """
    from .ensemble import integrate_ensemble
    values = check_array("values", values, ndim=1, min_size=2)
    if np.any(np.diff(values) <= 0):
        raise ValueError("`values` must be increasing.")
    system.check_param(param)
    if system.period is None:
        raise ValueError(f"{system.name} is not periodically forced.")
    periods = {system.with_params(**{param: float(v)}).period for v in (values[0], values[-1])}
    if len(periods) != 1:
        raise ValueError(f"`param` = {param!r} changes the forcing period; sweep another one.")
    T = periods.pop()
    steps = check_steps_per_period(steps_per_period)
    every = check_int("sample_every", sample_every, 1)
    if steps % every or steps // every < 2:
        raise ValueError(f"`sample_every` = {every} must divide `steps_per_period` = {steps} "
                         "(at least two samples a period).")
    sp = steps // every
    n_transient = check_int("n_transient", n_transient, 0)
    n_record = check_int("n_record", n_record, 4)
    n_lyapunov = check_int("n_lyapunov", n_lyapunov, 1)
    N = values.size
    check_work(N * (n_transient + n_record + n_lyapunov) * steps,
               ("values", "n_transient", "n_record", "n_lyapunov", "steps_per_period"))
    X = np.repeat(system.check_state(x0)[:, None], N, axis=1)
    dt = T / steps
    pv = {param: values}
    if n_transient:
        X = integrate_ensemble(system, X, (0.0, n_transient * T), dt, params=pv).final_state
    start = X.copy()
    rec = integrate_ensemble(system, X, (n_transient * T, (n_transient + n_record) * T), dt,
                             sample_every=every, params=pv)
    x = rec.x
    esc = rec.escaped.copy()
    points = np.transpose(x[:, ::sp, :], (2, 1, 0))[:, 1:, :]      # (N, n_record, n)
    from scipy.signal import get_window
    sig = x[0, 1:, :]                                             # (n_record * sp, N)
    w = get_window("hann", sig.shape[0])[:, None]
    spec = np.abs(np.fft.rfft((sig - sig.mean(axis=0)) * w, axis=0)) * 2 / w.sum()
    freqs = 2 * np.pi * np.fft.rfftfreq(sig.shape[0], d=T / sp)
    Q = np.zeros_like(start)
    Q[0] = 1.0
    _, _, _, logs, esc2 = _run_members(system, pv, start, Q, np.full(N, T), steps, 10, n_lyapunov,
                                       angle=False, tangent=True, omega=1.0, i_x=0, i_v=1,
                                       executor=executor, progress=progress,
                                       max_amplitude=1e6, desc="Lyapunov")
    lyap = logs / (n_lyapunov * T)
    esc |= esc2
    return ChaosSurvey(param=param, values=values, points=points,
                       lyapunov=np.where(esc, np.nan, lyap), t=rec.t - rec.t[0], x=x,
                       frequencies=freqs, spectra=spec, states=system.states, escaped=esc,
                       forcing_frequency=2 * np.pi / T)
