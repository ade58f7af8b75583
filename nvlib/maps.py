"""Discrete maps, and Poincare maps derived from flows.

A map x_{k+1} = g(k, x_k, p) is a system too: it has named states and validated parameters
and its rule follows the same signature with the iteration count in place of time.  Maps
derived from a flow -- the stroboscopic map of a periodically forced oscillator
(:class:`StroboscopicMap`), the first-return map to a hyperplane of an autonomous one
(:class:`HyperplaneMap`) -- are maps like any other: the orbit diagram, the basin and
attractor tools, the fixed-point finder and the Lyapunov tools all accept them.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ._validation import (MAX_SAMPLES, check_array, check_int, check_real, check_steps_per_period,
                          check_work, stack_states)
from .ensemble import MemberStatus
from .systems import Model, Param, System

__all__ = ["DiscreteMap", "MapModel", "HenonMap", "LogisticMap", "StroboscopicMap",
           "HyperplaneMap", "MapOrbit", "poincare_section"]


@dataclass(frozen=True, repr=False)
class MapOrbit(MemberStatus):
    """Iterates of a map (or a Poincare section of a flow).

    Attributes
    ----------
    k : ndarray, shape (n_samples,)
        Iteration numbers of the samples.
    x : ndarray, shape (n_states, n_samples, N)
        States; ``N`` members (N = 1 for a single orbit).  State axis first, then the
        sample axis, then the member axis, as :attr:`nvlib.EnsembleResult.x`.
    escaped : ndarray of bool, shape (N,)
    """

    k: np.ndarray
    x: np.ndarray
    escaped: np.ndarray
    states: tuple
    reason: str = ""

    @property
    def message(self):
        """How many members escaped, and why a member can (``reason``, e.g. no return to
        a Poincare section)."""
        base = MemberStatus.message.fget(self)
        return f"{base} ({self.reason})" if self.reason and self.escaped.any() else base

    def __getitem__(self, name):
        i = self.states.index(name) if isinstance(name, str) else int(name)
        return self.x[i].squeeze()

    def __repr__(self):
        return f"MapOrbit({self.x.shape[2]} members, {self.k.size} samples, {self.message})"

    def plot(self, x=0, y=1, ax=None, **kwargs):
        """Scatter of the iterates (a Poincare section); returns ``[scatter]``."""
        from .plotting import get_ax
        ax = get_ax(ax)
        i = self.states.index(x) if isinstance(x, str) else x
        j = self.states.index(y) if isinstance(y, str) else y
        kwargs.setdefault("s", 1.0)
        kwargs.setdefault("color", "k")
        art = ax.scatter(self.x[i].ravel(), self.x[j].ravel(), **kwargs)
        ax.set_xlabel(self.states[i])
        ax.set_ylabel(self.states[j])
        return [art]


class _MapMethods:
    """Map behaviour shared by :class:`DiscreteMap` and :class:`MapModel`."""

    is_map = True

    @property
    def period(self):
        return None

    def image(self, x, k=0):
        """g(k, x): one application of the map (x of shape (n,) or (n, N))."""
        x = np.asarray(x, dtype=float)
        return np.array(stack_states(self.rule(k, x, self.p), x.shape), dtype=float)

    def __call__(self, X):
        """``P(X)``, the image of states of shape (n,) or (n, N): a map is its own step
        function, so it can be passed wherever a callable ``step(X)`` is expected
        (:func:`nvlib.classify_attractors`, :func:`nvlib.simple_cell_mapping`)."""
        return self.image(X)

    def iterate(self, x0, n_iter, *, n_transient=0, sample_every=1, params=None,
                max_amplitude=1e6, backend="auto"):
        """Iterate from ``x0`` (n,) or (n, N): ``n_transient`` silent steps, then ``n_iter``.

        ``params`` gives per-member parameter values (arrays of shape (N,)), e.g. for an
        orbit diagram.  Members leaving ``abs(x_i) <= max_amplitude`` are flagged.

        Returns
        -------
        MapOrbit
            ``n_iter // sample_every + 1`` samples, the first at ``k = n_transient``.
        """
        x = check_array("x0", x0, ndim=(1, 2))
        x = (x[:, None] if x.ndim == 1 else x).copy()
        if x.shape[0] != self.n_states:
            raise ValueError(f"`x0` must have {self.n_states} rows, got {x.shape[0]}.")
        n_iter, n_transient, every = _check_iteration(n_iter, n_transient, sample_every, x.shape[1])
        return _iterate_map(self, x, n_iter, n_transient, every, params or {},
                            check_real("max_amplitude", max_amplitude, 0, low_open=True), backend)


def _check_iteration(n_iter, n_transient, sample_every, n_members, steps=1):
    """Validated ``(n_iter, n_transient, sample_every)`` of an iteration of ``n_members``
    states, ``steps`` integration steps per iterate: whole numbers, and a total work and a
    number of samples within the library's limits."""
    n_iter = check_int("n_iter", n_iter, 1)
    n_transient = check_int("n_transient", n_transient, 0)
    every = check_int("sample_every", sample_every, 1, n_iter)
    check_work((n_iter + n_transient) * n_members * steps, ("n_iter", "n_transient"))
    check_work((n_iter // every + 1) * n_members, ("n_iter", "sample_every"), MAX_SAMPLES,
               "samples")
    return n_iter, n_transient, every


def _iterate_map(mapping, x, n_iter, n_transient, every, params, max_amp, backend):
    N = x.shape[1]
    swept, PV, values = [], [], mapping.params
    for key, val in params.items():
        if key not in values:
            raise ValueError(f"Unknown parameter {key!r} in `params`.")
        arr = np.broadcast_to(check_array(f"params[{key!r}]", val, ndim=(0, 1)), (N,)).astype(float)
        swept.append(key)
        PV.append(arr)
        values[key] = arr
    escaped = np.zeros(N, dtype=bool)
    kernel = None
    if backend != "numpy" and not getattr(mapping, "_python_only", False):
        from ._fast import map_kernel
        kernel = map_kernel(mapping, tuple(swept))
    n_samples = n_iter // every + 1
    samples = np.empty((mapping.n_states, n_samples + 1, N))
    PVa = np.array(PV) if swept else np.zeros((1, N))
    if kernel is not None:
        if n_transient:
            kernel(x, mapping.p, PVa, n_transient, n_transient, samples, max_amp, escaped, 0)
        samples[:, 0] = x
        ns = kernel(x, mapping.p, PVa, n_iter, every, samples, max_amp, escaped, n_transient)
        samples = samples[:, : ns + 1]
    else:
        p = type(mapping.p)(**values)
        k_out = 0
        with np.errstate(all="ignore"):
            for it in range(n_transient + n_iter):
                if it == n_transient:
                    samples[:, 0] = x
                x = np.array(stack_states(mapping.rule(it, x, p), x.shape), dtype=float)
                bad = ~np.all(np.abs(x) <= max_amp, axis=0)
                if bad.any():
                    escaped |= bad
                    x[:, bad] = np.nan
                done = it + 1 - n_transient
                if done > 0 and (done % every == 0 or done == n_iter):
                    k_out += 1
                    samples[:, k_out] = x
        samples = samples[:, : k_out + 1]
    ks = n_transient + np.minimum(np.arange(samples.shape[1]) * every, n_iter)
    return MapOrbit(k=ks, x=samples, escaped=escaped, states=mapping.states)


class DiscreteMap(_MapMethods, System):
    """A user-defined map x_{k+1} = rule(k, x, p), with named states and parameters.

    Examples
    --------
    >>> sq = DiscreteMap(lambda k, x, p: (p.c * x[0] * (1 - x[0]),), ("x",), {"c": 2.0})
    >>> float(sq.iterate([0.3], 50).x[0, -1, 0])
    0.5
    """


class MapModel(_MapMethods, Model):
    """Base class of ready-made maps (parameter table like :class:`~nvlib.systems.Model`)."""


class HenonMap(MapModel):
    """Henon map x' = 1 - a x^2 + y, y' = b x; chaotic at a = 1.4, b = 0.3.

    Lyapunov exponents there: about 0.4192 and -1.6232, summing to ln b exactly (the
    Jacobian determinant is -b).
    """

    states = ("x", "y")
    parameters = (Param("a", 1.4, doc="nonlinearity"), Param("b", 0.3, doc="contraction"))

    @staticmethod
    def rule(k, x, p):
        x, y = x
        return (1.0 - p.a * x * x + y, p.b * x)

    @staticmethod
    def jacobian_rule(k, x, p):
        return ((-2.0 * p.a * x[0], 1.0), (p.b, 0.0))


class LogisticMap(MapModel):
    """Logistic map x' = r x (1 - x); chaotic at r = 4 with Lyapunov exponent ln 2."""

    states = ("x",)
    parameters = (Param("r", 4.0, low=0.0, high=4.0, doc="growth rate"),)

    @staticmethod
    def rule(k, x, p):
        (x,) = x
        return (p.r * x * (1.0 - x),)

    @staticmethod
    def jacobian_rule(k, x, p):
        return ((p.r * (1.0 - 2.0 * x[0]),),)


class StroboscopicMap(DiscreteMap):
    r"""Stroboscopic (period-T) map of a periodically forced system: nvlib's only one.

    .. math:: \mathbf x_{k+1} = \mathbf P(\mathbf x_k) = \boldsymbol\varphi_{t_0 + T}
              \big(\mathbf x_k;\, t_0\big),

    the state one map period T (s) after ``x_k`` at phase ``t0``, integrated by fixed-step
    classical RK4 with dt = T / ``steps_per_period`` (:func:`nvlib.integrate_ensemble`,
    vectorised over members and compiled).  It is a map like any other (named states, the
    flow's validated parameters, ``with_params``) and a callable ``P(X)`` on states of
    shape (n,) or (n, N), so the attractor classification, cell mapping, orbit diagram,
    fixed-point and Lyapunov tools all take it.

    Parameters
    ----------
    system : System
        Periodically forced (``system.period`` not None), or any system when ``period``
        is given.
    steps_per_period : int
        RK4 steps per map period, a whole number >= 4 (the one rule of nvlib's fixed-step
        tools); dt = T / steps_per_period.
    t0 : float
        Phase of the section (time of the first sample), s.
    period : float, optional
        Map period T in s: default the forcing period; for a forced system a whole multiple
        m of it (the m-th iterate, whose fixed points include the period-m responses);
        required for an autonomous system (e.g. 2 pi to sample an unforced oscillator).
    max_amplitude : float
        Members leaving ``abs(x_i) <= max_amplitude`` come back as NaN and are reported as
        escaped.

    Attributes
    ----------
    flow : System
        The system integrated.

    The map's period T (s) is the property :attr:`map_period`.

    Raises
    ------
    ValueError
        For a system with no forcing period and no ``period``, a ``period`` that is not a
        whole multiple of the forcing period, or ``steps_per_period`` not a whole number >= 4.

    Examples
    --------
    The undamped linear oscillator sampled once per natural period returns to its start:

    >>> import numpy as np, nvlib as nv
    >>> P = nv.StroboscopicMap(nv.LinearSDOF(), period=2 * np.pi, steps_per_period=400)
    >>> np.round(P([1.0, 0.0]), 6)
    array([ 1., -0.])
    """

    _python_only = True

    def __init__(self, system, steps_per_period=100, t0=0.0, *, period=None, max_amplitude=1e6):
        if not isinstance(system, System):
            raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
        T = _map_period(system, period)
        steps = check_steps_per_period(steps_per_period)
        t0 = check_real("t0", t0)
        max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)

        def rule(k, x, p):
            return self._advance(np.asarray(x, dtype=float), 1, p)

        super().__init__(rule, system.states, system.params, name=f"Stroboscopic({system.name})")
        for key, val in dict(flow=system, steps_per_period=steps, t0=t0, max_amplitude=max_amplitude,
                             _period_arg=period).items():
            object.__setattr__(self, key, val)

    @property
    def map_period(self):
        """Period T of the map in s (follows the forcing period under ``with_params``)."""
        return _map_period(self.flow, self._period_arg)

    def _flow_with(self, p):
        flow = self.flow
        return flow if p == flow.p else flow.with_params(**p._asdict())

    def _advance(self, x, n_periods, p, params=None):
        from .ensemble import integrate_ensemble
        flow = self._flow_with(p)
        T = _map_period(flow, self._period_arg)
        X = x[:, None] if x.ndim == 1 else x
        res = integrate_ensemble(flow, X, (self.t0, self.t0 + n_periods * T), T / self.steps_per_period,
                                 params=params, max_amplitude=self.max_amplitude)
        return res.final_state if x.ndim == 2 else res.final_state[:, 0]

    def image(self, x, k=0, *, params=None):
        """P(x) for x of shape (n,) or (n, N); NaN for members that escaped.

        ``params`` gives per-member parameter values of the flow (arrays of shape (N,)),
        e.g. to classify the attractor reached at N forcing amplitudes in one ensemble.
        """
        x = check_array("x", x, ndim=(1, 2), finite=False)
        return self._advance(x, 1, self.p, params=params)

    def with_params(self, **changes):
        return StroboscopicMap(self.flow.with_params(**changes), self.steps_per_period, self.t0,
                               period=self._period_arg, max_amplitude=self.max_amplitude)

    def iterate(self, x0, n_iter, *, n_transient=0, sample_every=1, params=None,
                max_amplitude=None, backend="auto"):
        """Poincare section: one ensemble integration sampled once per period (fast).

        ``max_amplitude`` defaults to the map's own.
        """
        from .ensemble import integrate_ensemble
        x = check_array("x0", x0, ndim=(1, 2))
        x = x[:, None] if x.ndim == 1 else x
        n_iter, n_transient, every = _check_iteration(n_iter, n_transient, sample_every, x.shape[1],
                                                      self.steps_per_period)
        max_amplitude = self.max_amplitude if max_amplitude is None else max_amplitude
        flow = self.flow
        if params and any(_map_period(flow.with_params(**{k: float(np.min(v))}), self._period_arg) !=
                          _map_period(flow.with_params(**{k: float(np.max(v))}), self._period_arg)
                          for k, v in params.items()):
            raise ValueError("per-member `params` must not change the forcing period "
                             "(members would need different time steps).")
        T = self.map_period
        dt = T / self.steps_per_period
        N = x.shape[1]
        escaped = np.zeros(N, dtype=bool)
        if n_transient:
            run = integrate_ensemble(flow, x, (self.t0, self.t0 + n_transient * T), dt,
                                     params=params, max_amplitude=max_amplitude, backend=backend)
            x, escaped = run.final_state, run.escaped.copy()
        # the record, for the members still bounded (escaped ones stay NaN)
        alive = np.flatnonzero(~escaped)
        n_samples = n_iter // every + 1 + (n_iter % every != 0)
        samples = np.full((self.n_states, n_samples, N), np.nan)
        if alive.size:
            sub = params and {k: (np.asarray(v, float)[alive] if np.ndim(v) else v)
                              for k, v in params.items()}
            t_start = self.t0 + n_transient * T
            res = integrate_ensemble(flow, x[:, alive], (t_start, t_start + n_iter * T), dt,
                                     sample_every=self.steps_per_period * every, params=sub or None,
                                     max_amplitude=max_amplitude, backend=backend)
            samples = samples[:, : res.x.shape[1]]
            samples[:, :, alive] = res.x
            escaped[alive[res.escaped]] = True
        ks = n_transient + np.arange(samples.shape[1]) * every
        return MapOrbit(k=np.minimum(ks, n_transient + n_iter), x=samples, escaped=escaped,
                        states=self.states)


def _map_period(system, period):
    """Map period T in s: the forcing period, or ``period`` (a whole multiple of it)."""
    T_sys = system.period
    if period is None:
        if T_sys is None:
            raise ValueError(f"{system!r} is not periodically forced (no forcing period): "
                             "give the map `period` (> 0 s), or use HyperplaneMap for a "
                             "section of an autonomous flow.")
        return float(T_sys)
    T = check_real("period", period, 0, low_open=True)
    if T_sys is not None:
        ratio = T / T_sys
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise ValueError(f"`period` = {T:g} must be a positive integer multiple of the "
                             f"forcing period {T_sys:g} s.")
    return T


class HyperplaneMap(DiscreteMap):
    """First-return (Poincare) map of an autonomous flow to the plane n . x = c.

    Each application integrates with :func:`nvlib.simulate` until the trajectory crosses
    the plane in the given direction (a solve_ivp event, located to solver accuracy).

    Parameters
    ----------
    system : System
    normal : array_like, shape (n_states,)
        Normal vector n of the section.
    offset : float
        c in n . x = c.
    direction : {+1, -1}
        Count crossings with n . x increasing (+1) or decreasing (-1).
    t_max : float
        Give up (NaN image) when no crossing happens within this time.
    rtol : float
        Relative tolerance of the integration (atol = rtol / 100).

    Notes
    -----
    A start on the plane, or within ``1e-4`` (relative) of it, does not count as a crossing:
    its image is the next return, so the map is smooth across the plane and its Jacobian
    at a fixed point (by finite differences, e.g. in :func:`nvlib.find_fixed_point`) has
    the ``n - 1`` non-trivial Floquet multipliers of the periodic orbit and one zero
    eigenvalue (the direction off the plane is projected out).

    Examples
    --------
    The van der Pol cycle (eps = 1) crosses v = 0 downwards at its maximum x = 2.00862:

    >>> import nvlib as nv
    >>> P = nv.HyperplaneMap(nv.VanDerPol(eps=1.0), [0.0, 1.0], direction=-1)
    >>> fp = nv.find_fixed_point(P, [1.9, 0.0])
    >>> round(float(fp.x[0]), 5), round(float(abs(fp.eigenvalues).min()), 6)
    (2.00862, 0.0)
    """

    _python_only = True

    def __init__(self, system, normal, offset=0.0, direction=1, t_max=1e3, rtol=1e-10):
        normal = check_array("normal", normal, shape=(system.n_states,))
        if not np.any(normal):
            raise ValueError("`normal` must not be the zero vector.")
        if isinstance(direction, (bool, np.bool_)) or direction not in (1, -1):
            raise ValueError(f"`direction` must be +1 or -1, got {direction!r}.")
        offset = check_real("offset", offset)
        t_max = check_real("t_max", t_max, 0, low_open=True)
        rtol = check_real("rtol", rtol, 0, 1, low_open=True, high_open=True)

        def rule(k, x, p):
            x = np.asarray(x, dtype=float)
            if x.ndim == 2:
                return np.column_stack([self._return(x[:, j], p) for j in range(x.shape[1])])
            return self._return(x, p)

        super().__init__(rule, system.states, system.params, name=f"Section({system.name})")
        for key, val in dict(flow=system, normal=normal, offset=offset, direction=direction,
                             t_max=t_max, rtol=rtol).items():
            object.__setattr__(self, key, val)

    def with_params(self, **changes):
        return HyperplaneMap(self.flow.with_params(**changes), self.normal, self.offset,
                             self.direction, self.t_max, self.rtol)

    def _return(self, x0, p):
        from .simulate import simulate
        if not np.all(np.isfinite(x0)):
            return np.full(x0.shape, np.nan)              # an earlier return never came
        flow = self.flow if p == self.flow.p else self.flow.with_params(**p._asdict())
        n, c = self.normal, self.offset

        def section(t, x):
            return float(n @ x) - c
        g0 = section(0.0, x0)
        scale = max(1.0, abs(c), float(np.abs(x0).max())) * float(np.linalg.norm(n))
        # a start on the plane, or within the band of a finite-difference step of it
        # (derivatives of the map at its fixed point), would register an immediate crossing:
        # skip it and stop at the next one, so that P is smooth across the plane
        near = abs(g0) <= 1e-4 * scale
        section.terminal = 2 if near else 1
        section.direction = self.direction
        t_skip = 1e-9 * max(1.0, self.t_max)
        if near and g0 != 0.0:
            speed = abs(float(n @ flow.rhs(0.0, x0)))
            t_skip += 10.0 * abs(g0) / speed if speed > 0 else 0.0
        traj = simulate(flow, x0, self.t_max, n_points=2, rtol=self.rtol, atol=self.rtol * 1e-2,
                        events=section)
        times, states = traj.t_events[0], traj.extras["y_events"][0]
        keep = times > t_skip
        if keep.any():
            return states[keep][0]
        return np.full(x0.shape, np.nan)


def poincare_section(system, x0, n_points, *, n_transient=100, steps_per_period=100,
                     normal=None, offset=0.0, direction=1):
    """Poincare section of one trajectory: stroboscopic if forced, else a hyperplane.

    Returns
    -------
    MapOrbit
    """
    n_points = check_int("n_points", n_points, 1, MAX_SAMPLES)
    n_transient = check_int("n_transient", n_transient, 0)
    steps_per_period = check_steps_per_period(steps_per_period)
    offset = check_real("offset", offset)
    check_work((n_points + n_transient) * (steps_per_period if system.period is not None else 1),
               ("n_points", "n_transient", "steps_per_period"))
    if system.period is not None:
        return StroboscopicMap(system, steps_per_period).iterate(x0, n_points, n_transient=n_transient)
    if normal is None:
        raise ValueError("an autonomous system needs a section: give `normal` (and `offset`).")
    pmap = HyperplaneMap(system, normal, offset, direction)
    orbit = pmap.iterate(x0, n_points, n_transient=n_transient, backend="numpy")
    # a return that never comes is NaN, flagged as escaped: say which it can be
    return replace(orbit, reason=f"no crossing of the section n.x = {pmap.offset:g} "
                                 f"(direction {direction:+d}) within t_max = {pmap.t_max:g}, "
                                 "or a state beyond max_amplitude")
