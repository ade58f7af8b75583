"""Time response: one trajectory of a :class:`~nvlib.systems.System` with scipy's solve_ivp.

This is the single way nvlib integrates one trajectory; analyses that need many
trajectories at once use :mod:`nvlib.ensemble`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._validation import MAX_SAMPLES, check_int, check_array, check_limit, check_real, check_t_span
from .results import Result

__all__ = ["simulate", "Trajectory", "measure_oscillation", "Oscillation", "sampled_maxima"]


@dataclass(frozen=True, repr=False)
class Trajectory(Result):
    """Result of :func:`simulate`.

    Attributes
    ----------
    t : ndarray, shape (n_points,)
        Sample times in s.
    x : ndarray, shape (n_states, n_points)
        States at the sample times (the layout of ``solve_ivp``).
    states : tuple of str
        State names; ``traj["v"]`` returns one row of ``x``.
    system : System
        The integrated system.
    success : bool
        False when the solver failed or the trajectory escaped.
    status : str
        ``"completed"``, ``"event"`` (a terminal user event fired), ``"escaped"``
        (a state left ``|x_i| <= max_amplitude``) or ``"failed"``.
    message : str
        Human-readable reason.
    t_events : list of ndarray or None
        Times of user events, as in ``solve_ivp``.
    t_stuck : float
        With ``static_friction``: the time in s at which the mass stuck for good
        (``status="stuck"``); NaN otherwise.
    """

    t: np.ndarray
    x: np.ndarray
    states: tuple
    system: object
    success: bool
    status: str
    message: str
    t_events: list | None = None
    nfev: int = 0
    extras: dict = field(default_factory=dict)
    t_stuck: float = float("nan")

    def __getitem__(self, name):
        return self.x[self.system.state_index(name)]

    @property
    def final_state(self):
        """State at the last sample."""
        return self.x[:, -1].copy()

    def __repr__(self):
        span = f"t=[{self.t[0]:g}, {self.t[-1]:g}]" if self.t.size else "no samples"
        return f"Trajectory({self.system!r}, {span}, {self.t.size} points, status={self.status!r})"

    def plot(self, states=None, ax=None, **kwargs):
        """Plot states against time; returns the list of lines.

        Parameters
        ----------
        states : sequence of str or int, optional
            States to draw (default: the first).
        ax : matplotlib Axes, optional
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        states = [self.states[0]] if states is None else list(states)
        lines = []
        for name in states:
            label = kwargs.pop("label", None) if len(states) == 1 else name
            lines += ax.plot(self.t, self[name], label=label, **kwargs)
        ax.set_xlabel("t")
        ax.set_ylabel(", ".join(str(s) for s in states))
        return lines

    def phase_plot(self, x=0, y=1, ax=None, **kwargs):
        """Plot state ``y`` against state ``x``; returns the list of lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = ax.plot(self[x], self[y], **kwargs)
        ax.set_xlabel(self.states[self.system.state_index(x)])
        ax.set_ylabel(self.states[self.system.state_index(y)])
        return lines

    def energy(self):
        """System energy along the trajectory (if the system defines ``energy``)."""
        if not hasattr(self.system, "energy"):
            raise ValueError(f"{self.system.name} defines no energy function.")
        return self.system.energy(self.x)


#: Default cap on the evaluations of a rule in one :func:`simulate` call (about 5-15 s of
#: work in Python); ``max_nfev=`` raises it.
MAX_NFEV = 1_000_000


class _Stop(Exception):
    """Raised inside the right-hand side to end solve_ivp with a reason."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status, self.message = status, message


def simulate(system, x0, t_span, *, t_eval=None, n_points=2001, method="DOP853",
             rtol=1e-9, atol=1e-12, max_step=np.inf, max_amplitude=1e6, events=None,
             max_nfev=MAX_NFEV, static_friction=None, velocity=-1):
    r"""Integrate ``system`` from ``x0`` over ``t_span`` with :func:`scipy.integrate.solve_ivp`.

    Parameters
    ----------
    system : System
        Any nvlib system.
    x0 : array_like, shape (n_states,)
        Initial state (finite).
    t_span : float or (float, float)
        Duration ``T`` (from t = 0) or interval ``(t0, tf)`` in s.
    t_eval : array_like, optional
        Output times; default ``n_points`` evenly spaced samples.
    method : str
        A solve_ivp method. DOP853 (default) is accurate for smooth oscillators; use
        "LSODA" or "Radau" for stiff problems such as van der Pol at large eps.
    rtol, atol : float
        Solver tolerances.
    max_amplitude : float
        The integration stops, with ``status="escaped"``, as soon as a state leaves
        ``|x_i| <= max_amplitude``: a trajectory escaping to infinity is reported instead
        of overflowing.
    events : callable or list of callables, optional
        Passed to solve_ivp, with signature ``event(t, x)``.
    max_nfev : int
        Cap on the evaluations of the rule (default :data:`MAX_NFEV`): a run that needs
        more (a horizon of 1e9 periods, a stiff system on an explicit method) stops with
        ``status="work_limit"`` and a message saying how to raise it, instead of running
        for hours.
    static_friction : float, optional
        Dry friction with *sticking* (lecture 33): the static (breakaway) friction force
        per unit mass, >= 0, in the unit of the acceleration d(velocity)/dt.  The
        friction law itself stays in the rule, written with ``sign(v)`` (kinetic
        friction), so that the rule at ``v = 0`` is the applied force alone (sign(0) = 0).
        The integration then runs from one velocity reversal to the next; at each
        reversal the applied force a = f_v(t, x; v = 0) is compared with the static
        friction, and for ``|a| <= static_friction`` the mass *sticks*: it stays at rest
        at that position, instead of chattering about v = 0 as the plain rule does.  For an
        autonomous system it stays for good (``status="stuck"``, ``t_stuck``); a
        time-dependent force breaks it free where ``|a|`` exceeds the static friction
        again (stick-slip; the sticking and slipping times are in
        ``extras["t_stick"]``, ``extras["t_slip"]``; the velocity reversals -- the
        turning points -- in ``extras["t_reversal"]`` and ``extras["x_reversal"]``, the
        latter of shape (n_states, n_reversals)).  Coulomb's law x'' + x + F sign(x')
        = 0 sticks at the first turning point inside the dead band
        :math:`|x| \le F_s/k`.
    velocity : int or str
        With ``static_friction``: the velocity state (index or name; default the last).

    Returns
    -------
    Trajectory
        ``status`` is ``"completed"``, ``"event"``, ``"escaped"``, ``"non_finite"`` (the
        rule returned NaN or inf: the samples up to the last finite state are kept),
        ``"work_limit"``, ``"failed"`` (the solver gave up) or, with ``static_friction``,
        ``"stuck"`` (``t_stuck`` the time it stuck, NaN otherwise).

    Raises
    ------
    ValueError
        For a malformed ``x0`` (wrong length, NaN), ``t_span`` or tolerance, and for a rule
        that at the initial state returns the wrong number of derivatives or a non-finite
        one.

    Examples
    --------
    >>> import nvlib as nv
    >>> traj = nv.simulate(nv.LinearSDOF(m=1, c=0.2, k=4), [1.0, 0.0], 10.0)
    >>> traj.status, traj.x.shape
    ('completed', (2, 2001))

    Coulomb friction of force 0.1 on a unit spring, released from 1.03: the amplitude drops
    by 0.2 a half-cycle of length pi and the mass sticks at the fifth reversal, at -0.03.

    >>> coulomb = nv.DecayLawOscillator(eps=0.1, kv=0.0, kc=1.0)
    >>> traj = nv.simulate(coulomb, [1.03, 0.0], 30.0, static_friction=0.1)
    >>> traj.status, round(traj.t_stuck, 6), round(float(traj.final_state[0]), 9)
    ('stuck', 15.707963, -0.03)
    """
    max_step = check_limit("max_step", max_step)
    if static_friction is not None:
        return _simulate_with_sticking(system, x0, t_span, static_friction, velocity,
                                       t_eval=t_eval, n_points=n_points, method=method,
                                       rtol=rtol, atol=atol, max_step=max_step,
                                       max_amplitude=max_amplitude, events=events,
                                       max_nfev=max_nfev)
    x0 = system.check_state(x0)
    t0, tf = check_t_span(t_span)
    rtol = check_real("rtol", rtol, 0, low_open=True)
    atol = check_real("atol", atol, 0, low_open=True)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if np.any(np.abs(x0) > max_amplitude):
        raise ValueError(f"`x0` exceeds `max_amplitude` = {max_amplitude:g}.")
    if t_eval is None:
        n_points = check_int("n_points", n_points, 2, MAX_SAMPLES)
        t_eval = np.linspace(t0, tf, n_points)
    else:
        t_eval = check_array("t_eval", t_eval, ndim=1)
        if t_eval.size > MAX_SAMPLES:
            raise ValueError(f"`t_eval` has {t_eval.size:.3g} times, above {MAX_SAMPLES:.0e}.")
        lo, hi = min(t0, tf), max(t0, tf)
        if t_eval.min() < lo - 1e-12 * abs(hi) or t_eval.max() > hi + 1e-12 * abs(hi):
            raise ValueError("`t_eval` must lie within `t_span`.")

    max_nfev = check_int("max_nfev", max_nfev, 1)
    system.check_rule(t0, x0)
    rule, p = system.rule, system.p
    calls = [0]
    last_finite = [t0, x0]

    def fun(t, x):
        calls[0] += 1
        if calls[0] > max_nfev:
            raise _Stop("work_limit",
                        f"Stopped after max_nfev = {max_nfev} evaluations of the rule at "
                        f"t = {last_finite[0]:.6g} of {tf:g}: pass a larger `max_nfev` (or a "
                        "shorter `t_span`, or a stiff method such as 'LSODA' if the system "
                        "is stiff).")
        f = rule(t, x, p)
        total = f.sum() if isinstance(f, np.ndarray) else sum(f)
        if total - total != 0:                    # NaN or inf in f (cheap test, per call)
            if np.all(np.isfinite(x)):
                raise _Stop("non_finite",
                            f"The rule returned a non-finite derivative at t = {t:.6g}, "
                            f"x = {np.array2string(np.asarray(x), precision=6)}: the model "
                            "is undefined there (a singularity, or an overflow inside it).")
        else:
            last_finite[:] = t, x
        return f

    def escape(t, x):
        return max_amplitude - np.max(np.abs(x))
    escape.terminal = True

    user_events = [] if events is None else (list(events) if isinstance(events, (list, tuple)) else [events])
    options = {}
    if system.has_jacobian and method in ("Radau", "BDF", "LSODA"):
        jac_rule = system.jacobian_function()
        options["jac"] = lambda t, x: jac_rule(t, x, p)

    from scipy.integrate import solve_ivp
    dense = None
    try:
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            sol = solve_ivp(fun, (t0, tf), x0, method=method, t_eval=t_eval, rtol=rtol,
                            atol=atol, max_step=max_step, events=[escape] + user_events,
                            **options)
    except _Stop as stop:
        dense = stop
    if dense is not None:
        # Rerun to the last finite time to keep the samples before the stop (cheap: it is
        # at most the work already done), then report why the run ended.
        t_end = float(last_finite[0])
        keep = t_eval[(t_eval - t_end) * np.sign(tf - t0) <= 0] if t_eval.size else t_eval
        t, x = np.array([t0]), x0[:, None]
        if keep.size and t_end != t0 and dense.status == "non_finite":
            calls[0] = -max_nfev                  # budget for the rerun
            try:
                with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                    part = solve_ivp(fun, (t0, t_end), x0, method=method, t_eval=keep,
                                     rtol=rtol, atol=atol, max_step=max_step, **options)
                t, x = part.t, part.y
            except _Stop:
                pass
        return Trajectory(t=np.asarray(t, dtype=float),
                          x=np.asarray(x, dtype=float).reshape(system.n_states, -1),
                          states=system.states, system=system, success=False,
                          status=dense.status, message=dense.message, t_events=None,
                          nfev=int(abs(calls[0])), extras={})

    t = np.asarray(sol.t, dtype=float)
    x = np.asarray(sol.y, dtype=float).reshape(system.n_states, t.size)
    escaped = sol.status == 1 and sol.t_events[0].size > 0
    finite = np.all(np.isfinite(x))
    if escaped:
        t_esc = float(sol.t_events[0][0])
        status, success = "escaped", False
        message = (f"The trajectory escaped: a state left |x_i| <= {max_amplitude:g} at "
                   f"t = {t_esc:.6g} (integration stopped there).")
        if t.size == 0 or t[-1] < t_esc:          # keep the escape point itself
            t = np.append(t, t_esc)
            x = np.column_stack([x, sol.y_events[0][0]])
    elif sol.status == -1 or not finite:
        status, success = "failed", False
        message = f"The solver failed: {sol.message}"
        keep = np.all(np.isfinite(x), axis=0)
        t, x = t[keep], x[:, keep]
    elif sol.status == 1:
        status, success, message = "event", True, "A terminal event stopped the integration."
    else:
        status, success, message = "completed", True, "The integration reached the end of t_span."
    t_events = list(sol.t_events[1:]) if user_events else None
    extras = {"y_events": list(sol.y_events[1:])} if user_events else {}
    return Trajectory(t=t, x=x, states=system.states, system=system, success=success,
                      status=status, message=message, t_events=t_events, nfev=sol.nfev,
                      extras=extras)


def _simulate_with_sticking(system, x0, t_span, static_friction, velocity, *, t_eval, n_points,
                            method, rtol, atol, max_step, max_amplitude, events, max_nfev):
    """:func:`simulate` from one velocity reversal to the next, sticking where static
    friction holds (see ``static_friction`` there)."""
    static_friction = check_real("static_friction", static_friction, 0.0)
    if events is not None:
        raise ValueError("`events` cannot be combined with `static_friction` (the reversals "
                         "are the events); pass events=None.")
    if isinstance(velocity, (bool, np.bool_)):
        raise ValueError(f"`velocity` must be a state index or name, got {velocity!r}.")
    if isinstance(velocity, (int, np.integer)) and -system.n_states <= int(velocity) < system.n_states:
        iv = int(velocity) % system.n_states
    elif isinstance(velocity, str) and velocity in system.states:
        iv = system.states.index(velocity)
    else:
        raise ValueError(f"`velocity` must be a state index -{system.n_states} .. "
                         f"{system.n_states - 1} or one of the names {', '.join(system.states)}, "
                         f"got {velocity!r}.")
    x = system.check_state(x0).astype(float)
    t0, tf = check_t_span(t_span)
    if tf <= t0:
        raise ValueError("`t_span` must run forward, t0 < tf, with `static_friction`.")
    if t_eval is None:
        grid = np.linspace(t0, tf, check_int("n_points", n_points, 2, MAX_SAMPLES))
    else:
        grid = check_array("t_eval", t_eval, ndim=1)
    rule, p = system.rule, system.p
    tiny = 1e-10 * max(1.0, float(np.max(np.abs(x))))

    def applied(t, y):                            # the force at rest: f_v with v = 0
        y = np.array(y, dtype=float)
        y[iv] = 0.0
        return float(rule(t, y, p)[iv]), y

    first = grid[np.abs(grid - t0) <= 1e-12 * max(1.0, abs(t0))][:1]  # samples: the grid only
    ts, xs = [first], [np.repeat(x[:, None], first.size, axis=1)]
    t_stick, t_slip, t_rev, x_rev = [], [], [], []
    status, message, success, nfev = "completed", "The integration reached the end of t_span.", True, 0
    t_stuck = float("nan")
    state, direction = "moving", None
    if abs(x[iv]) <= tiny and abs(applied(t0, x)[0]) <= static_friction:
        state = "stuck"
    while t0 < tf:
        if state == "stuck":
            a, y = applied(t0, x)
            t_stick.append(t0)
            later = grid[(grid > t0) & (grid <= tf)]
            # breakaway: the first sample where the applied force exceeds static friction
            forces = np.array([applied(tk, y)[0] for tk in later]) if later.size else later
            free = np.flatnonzero(np.abs(forces) > static_friction)
            if free.size == 0:
                ts.append(later)
                xs.append(np.repeat(y[:, None], later.size, axis=1))
                status, t_stuck = "stuck", t0
                message = (f"The mass stuck at t = {t0:.6g} s in the state "
                           f"{np.array2string(y, precision=6)}: the applied force {a:.6g} is "
                           f"within the static friction {static_friction:g}.")
                break
            from scipy.optimize import brentq
            k = free[0]
            lo = t0 if k == 0 else later[k - 1]
            t_free = brentq(lambda tt: abs(applied(tt, y)[0]) - static_friction, lo, later[k],
                            xtol=1e-12)
            held = later[later < t_free]
            ts.append(held)
            xs.append(np.repeat(y[:, None], held.size, axis=1))
            t_slip.append(t_free)
            t0, x, state, direction = t_free, y, "moving", None
        if direction is None:
            a0 = float(rule(t0, x, p)[iv])
            direction = np.sign(x[iv]) if abs(x[iv]) > tiny else np.sign(a0)
        s = direction
        if s == 0:                                # at rest with no force: nothing moves
            state = "stuck"
            continue

        def reversal(t, y, s=s):
            return float(y[iv]) - s * tiny
        reversal.terminal, reversal.direction = True, -s
        seg = simulate(system, x, (t0, tf), t_eval=grid[(grid > t0) & (grid <= tf)],
                       method=method, rtol=rtol, atol=atol, max_step=max_step,
                       max_amplitude=max_amplitude, events=[reversal], max_nfev=max_nfev)
        nfev += seg.nfev
        ts.append(seg.t)
        xs.append(seg.x)
        if seg.status != "event":
            status, message, success = seg.status, seg.message, seg.success
            break
        te = float(seg.t_events[0][0])
        ye = np.asarray(seg.extras["y_events"][0][0], dtype=float)
        if te <= t0:
            status, success = "failed", False
            message = f"No progress past the velocity reversal at t = {te:.6g} s."
            break
        t_rev.append(te)
        x_rev.append(applied(te, ye)[1])
        if abs(applied(te, ye)[0]) <= static_friction:
            t0, x, state = te, applied(te, ye)[1], "stuck"
        else:                                     # the next half-cycle runs the other way
            t0, x, direction = te, ye, -s
    t = np.concatenate(ts)
    X = np.concatenate(xs, axis=1)
    return Trajectory(t=t, x=X, states=system.states, system=system, success=success,
                      status=status, message=message, t_events=None, nfev=nfev,
                      extras={"t_stick": np.array(t_stick), "t_slip": np.array(t_slip),
                              "t_reversal": np.array(t_rev),
                              "x_reversal": np.array(x_rev).reshape(-1, system.n_states).T,
                              "static_friction": static_friction},
                      t_stuck=t_stuck)


@dataclass(frozen=True, repr=False)
class Oscillation(Result):
    """Result of :func:`measure_oscillation`: the extrema of one state of one simulation.

    Attributes
    ----------
    t_max : ndarray
        Times of the maxima of the observed state in s, in time order.
    x_max : ndarray
        Values of the observed state at those maxima.
    t_min : ndarray
        Times of its minima in s.
    x_min : ndarray
        Values at the minima.
    period : float
        Mean spacing of the maxima, (t_max[-1] - t_max[0]) / (len(t_max) - 1), in s;
        NaN with fewer than two maxima or a failed simulation.
    frequency : float
        2 pi / period in rad/s (NaN with the period).
    amplitude : float
        Half the peak-to-peak excursion, (mean(x_max) - mean(x_min)) / 2, in the unit of
        the observed state (NaN without a maximum and a minimum).
    observe : str
        Name of the observed state.
    trajectory : Trajectory
        The simulation the extrema were located on (it ends at ``t_stop`` when the
        oscillation stopped).
    success : bool
        True when at least two maxima were found on a successful simulation, or when the
        oscillation stopped (``status="stopped"``).
    status : str
        ``"measured"``, ``"stopped"``, ``"too_few_maxima"``, ``"at_rest"`` (the state
        does not move: no frequency is reported) or the status of a failed
        simulation (``"escaped"``, ``"failed"``).
    message : str
        Human-readable reason.
    t_turn : ndarray
        Times of all turning points (maxima and minima merged, in time order) in s.
    x_turn : ndarray
        The observed state at the turning points; ``a_turn = abs(x_turn)`` are the
        amplitudes about x = 0.
    t_stop : float
        Time of the turning point at which the oscillation stopped (the first with
        ``abs(x) <= stop_amplitude``), in s; NaN when it did not stop.
    x_stop : ndarray or None
        The full state at ``t_stop`` (None when it did not stop).
    stop_amplitude : float
        The threshold used (NaN when none was given).
    """

    t_max: np.ndarray
    x_max: np.ndarray
    t_min: np.ndarray
    x_min: np.ndarray
    period: float
    frequency: float
    amplitude: float
    observe: str
    trajectory: Trajectory
    success: bool
    status: str
    message: str
    t_turn: np.ndarray = field(default_factory=lambda: np.empty(0))
    x_turn: np.ndarray = field(default_factory=lambda: np.empty(0))
    t_stop: float = float("nan")
    x_stop: np.ndarray | None = None
    stop_amplitude: float = float("nan")

    def __repr__(self):
        stop = f", stopped at t={self.t_stop:.6g}" if self.stopped else ""
        return (f"Oscillation({self.observe!r}: {self.t_max.size} maxima, "
                f"frequency={self.frequency:.8g}, amplitude={self.amplitude:.6g}{stop}, "
                f"status={self.status!r})")

    @property
    def a_turn(self):
        """Amplitudes at the turning points, ``abs(x_turn)`` (about x = 0)."""
        return np.abs(self.x_turn)

    @property
    def stopped(self):
        """True when the oscillation stopped at ``t_stop``."""
        return bool(np.isfinite(self.t_stop))

    def plot(self, ax=None, **kwargs):
        """Plot the observed state against time with its maxima and minima marked.

        Returns the list of artists (the line, then the two marker sets).
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        traj = self.trajectory
        artists = ax.plot(traj.t, traj[self.observe], **kwargs)
        artists += ax.plot(self.t_max, self.x_max, "v", color="tab:red", ms=4, label="maxima")
        artists += ax.plot(self.t_min, self.x_min, "^", color="tab:green", ms=4, label="minima")
        ax.set_xlabel("t")
        ax.set_ylabel(self.observe)
        return artists


def sampled_maxima(t, x):
    """Local maxima of a uniformly sampled signal, refined by a parabola through three samples.

    For a maximum at sample k (x[k-1] < x[k] >= x[k+1]) the parabola through the three
    samples peaks at s = (x[k-1] - x[k+1]) / (2 (x[k-1] - 2 x[k] + x[k+1])) steps from
    t[k], with the value x[k] - (x[k-1] - x[k+1]) s / 4; exact for a parabola, error
    O(h^3) for a smooth signal sampled at step h.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniform sample times (n >= 3).
    x : array_like, shape (n,)
        Samples.

    Returns
    -------
    (t_peak, x_peak) : ndarrays
        Times and values of the refined maxima (empty when there is none).

    Examples
    --------
    >>> import numpy as np, nvlib as nv
    >>> t = np.linspace(0, 10, 1001)
    >>> tp, xp = nv.sampled_maxima(t, np.cos(t))
    >>> round(float(tp[0]), 6), round(float(xp[0]), 6)
    (6.283185, 1.0)
    """
    t = check_array("t", t, ndim=1)
    x = check_array("x", x, ndim=1)
    if x.shape != t.shape or t.size < 3:
        raise ValueError(f"`t` and `x` must have the same shape (n,), n >= 3; got {t.shape}, "
                         f"{x.shape}.")
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    if i.size == 0:
        return np.empty(0), np.empty(0)
    xm, x0, xp = x[i - 1], x[i], x[i + 1]
    den = xm - 2 * x0 + xp
    s = np.where(den < 0, 0.5 * (xm - xp) / np.where(den < 0, den, -1.0), 0.0)
    h = t[1] - t[0]
    return t[i] + s * h, x0 - 0.25 * (xm - xp) * s


def _rates(system, t, X, i):
    """d x_i / dt = f_i(t, x) on the samples X (n_states, n): vectorised, else one by one."""
    rule, p = system.rule, system.p
    try:
        r = np.asarray(rule(t, X, p)[i], dtype=float)
        if r.shape == t.shape:
            return r
    except Exception:                                          # noqa: BLE001 - fallback
        pass
    return np.array([float(rule(tk, X[:, k], p)[i]) for k, tk in enumerate(t)])


def _ensemble_member(run, n_states):
    """Samples (n_states, n_samples) of the single member of an ensemble run."""
    x = np.asarray(run.x)[..., 0]
    if x.shape == (run.t.size, n_states):                       # (samples, states)
        return x.T
    return x                                                     # (states, samples)


def _fixed_step_turns(system, x0, t_span, dt, i, t_start, stop):
    """RK4 at step ``dt`` (compiled when possible); turning points by linear interpolation."""
    from .ensemble import integrate_ensemble
    x0 = system.check_state(x0)
    run = integrate_ensemble(system, x0, (0.0, t_span), dt, sample_every=1, max_amplitude=1e6)
    t = np.asarray(run.t, dtype=float)
    X = _ensemble_member(run, system.n_states)
    r = _rates(system, t, X, i)
    k = np.flatnonzero(r[:-1] * r[1:] < 0)
    s = r[k] / (r[k] - r[k + 1])
    tt = t[k] + s * (t[k + 1] - t[k])
    xt = X[i, k] + s * (X[i, k + 1] - X[i, k])
    is_max = r[k] > 0
    keep = tt > t_start
    tt, xt, is_max, k, s = tt[keep], xt[keep], is_max[keep], k[keep], s[keep]
    t_stop, x_stop = float("nan"), None
    if stop is not None:
        hit = np.flatnonzero(np.abs(xt) <= stop)
        if hit.size:
            j = hit[0]
            t_stop = float(tt[j])
            x_stop = X[:, k[j]] + s[j] * (X[:, k[j] + 1] - X[:, k[j]])
            tt, xt, is_max = tt[: j + 1], xt[: j + 1], is_max[: j + 1]
            before = t < t_stop
            t, X = np.append(t[before], t_stop), np.column_stack([X[:, before], x_stop])
    ok = bool(run.success) and np.all(np.isfinite(X))
    traj = Trajectory(t=t, x=X, states=system.states, system=system, success=ok,
                      status="completed" if ok else "escaped",
                      message=("Fixed-step RK4 reached the end of t_span." if ok else
                               "The trajectory escaped |x_i| <= 1e6 (fixed-step RK4)."),
                      nfev=4 * max(1, int(round(t_span / dt))), extras={"dt": dt})
    return traj, tt, xt, is_max, t_stop, x_stop


def _adaptive_turns_until_stop(system, x0, t_span, i, t_start, stop, n_points, method, rtol,
                               atol):
    """solve_ivp half-cycle by half-cycle, each ended by a terminal turning-point event.

    A half-cycle in direction s = sign(f_i) ends where the rate f_i has fallen to
    s * tiny (tiny = 1e-10 max(1, abs(x0_i))), just before the turning point: the time
    and the state there differ from the turning point by O(tiny) and O(tiny^2), and the
    next half-cycle starts on the approach side, so that a law that switches at f_i = 0
    (dry friction) is integrated through its switch, not stopped on it.
    """
    x = system.check_state(x0).astype(float)
    rule, p = system.rule, system.p
    grid = np.linspace(0.0, t_span, max(int(n_points), 2))
    tiny = 1e-10 * max(1.0, abs(float(x[i])))
    t0 = 0.0
    ts, xs = [], []
    tt, xt, is_max = [], [], []
    t_stop, x_stop = float("nan"), None
    traj = None
    f = np.asarray(rule(t0, x, p), dtype=float)
    r0 = float(f[i])
    if abs(r0) <= tiny:                           # released at a turning point: look ahead
        h = 1e-6 * max(1.0, t_span)
        r0 = float(rule(t0 + h, x + h * f, p)[i])
    s = 1.0 if r0 > 0 else -1.0                   # direction of the first half-cycle
    while t0 < t_span and r0 != 0.0:              # (r0 = 0: at rest, nothing moves)

        def turn(t, y, s=s):
            return float(rule(t, y, p)[i]) - s * tiny
        turn.terminal, turn.direction = True, -s
        t_eval = grid[grid > t0] if ts else grid
        seg = simulate(system, x, (t0, t_span), t_eval=t_eval, method=method, rtol=rtol,
                       atol=atol, events=[turn])
        traj = seg
        ts.append(seg.t)
        xs.append(seg.x)
        if seg.status != "event":
            break
        te, ye = float(seg.t_events[0][0]), np.asarray(seg.extras["y_events"][0][0], float)
        if te <= t0:
            break
        if te > t_start:
            tt.append(te)
            xt.append(float(ye[i]))
            is_max.append(s > 0)
            if abs(ye[i]) <= stop:
                t_stop, x_stop = te, ye
                ts.append(np.array([te]))
                xs.append(ye[:, None])
                break
        t0, x, s = te, ye, -s                     # the next half-cycle runs the other way
    if traj is None:                              # at rest from the start
        traj = simulate(system, x, t_span, t_eval=grid, method=method, rtol=rtol, atol=atol)
        ts, xs = [traj.t], [traj.x]
    t = np.concatenate(ts)
    X = np.concatenate(xs, axis=1)
    ok = traj.success
    status = traj.status if not ok else ("event" if np.isfinite(t_stop) else "completed")
    full = Trajectory(t=t, x=X, states=system.states, system=system, success=ok, status=status,
                      message=traj.message if not ok else (
                          "Stopped at the turning point t_stop." if np.isfinite(t_stop)
                          else "The integration reached the end of t_span."))
    return (full, np.array(tt), np.array(xt), np.array(is_max, dtype=bool), t_stop, x_stop)


def _at_rest(x):
    """True when a signal's peak-to-peak is round-off (below 1e-9 of its size, or 1e-12)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0 or not np.all(np.isfinite(x)):
        return False
    return float(np.ptp(x)) <= 1e-9 * max(float(np.max(np.abs(x))), 1e-3)


def measure_oscillation(system, x0, t_span, *, observe=0, rtol=1e-11, atol=1e-12, t_transient=0.0,
                        n_points=2001, method="DOP853", stop_amplitude=None, dt=None):
    r"""Maxima, minima, turning points, period and frequency of one state of an oscillation.

    The system is integrated once from ``x0`` over (0, t_span).  An extremum (turning
    point) of the observed state x_i is a zero of its rate of change, the i-th component
    of the rule,

    .. math:: \frac{\mathrm d x_i}{\mathrm d t} = f_i(t, \mathbf x) = 0 ,

    a maximum where f_i crosses zero downwards, a minimum where it crosses upwards.  This
    works for any system, not only for the states (u, v) of a second-order oscillator.  The
    period is the mean spacing of the maxima, the frequency 2 pi / period.

    With ``stop_amplitude`` the oscillation *stops* at the first turning point with
    ``abs(x_i) <= stop_amplitude``: the integration ends there (``status="stopped"``,
    ``t_stop``, ``x_stop``).  For dry (Coulomb) friction of force F on a spring k,
    ``stop_amplitude = F/k`` is exactly the sticking condition -- at a turning point inside
    the band the spring force no longer overcomes static friction and the mass stays at
    ``x_stop`` for good; each half-cycle lowers the amplitude by 2F/k (4F/k per cycle).
    For a smooth damping law it reports when the amplitude has decayed below the level.

    Parameters
    ----------
    system : System
        Any nvlib system.
    x0 : array_like, shape (n_states,)
        Initial state at t = 0.
    t_span : float
        Duration of the simulation in s, > 0; it must hold at least two maxima after
        ``t_transient`` for a period.
    observe : int or str
        The observed state (index or name).
    rtol, atol : float
        Solver tolerances (tight by default: the event times inherit the accuracy of the
        solution).
    t_transient : float
        Transient in s: extrema at t <= t_transient are ignored, 0 <= t_transient < t_span.  An extremum
        at the start itself (a release from rest) is never counted.
    n_points : int
        Samples of the stored trajectory, evenly spaced on [0, t_span] (used by
        ``.plot()``; 2 is fastest).
    method : str
        A solve_ivp method (see :func:`simulate`).
    stop_amplitude : float, optional
        Level >= 0 in the unit of the observed state: the oscillation stops at the first
        turning point (after ``t_transient``) with ``abs(x_i) <= stop_amplitude``.  The
        adaptive integration then proceeds half-cycle by half-cycle (one solve_ivp call per
        turning point, each ended by a terminal event just before it).
    dt : float, optional
        Integrate instead with classical RK4 at this fixed step (compiled by
        :func:`integrate_ensemble` when the rule compiles; ``rtol``, ``atol``, ``method``
        and ``n_points`` are then unused: every step is stored), locating the turning points
        by linear interpolation of the sign change of f_i between samples (error O(dt^2)).
        Much faster for explorers, and it steps through a non-smooth law (dry friction)
        where an adaptive solver slows to a crawl.  0 < dt <= t_span / 10.

    Returns
    -------
    Oscillation
        With ``success=False`` and status ``"too_few_maxima"`` when fewer than two maxima
        are found (``t_span`` too short, or no oscillation) and it did not stop, or with
        the status of the simulation when it escaped or failed.

    Raises
    ------
    ValueError
        For a bad ``t_span``, ``t_transient``, ``observe``, tolerance, ``stop_amplitude``,
        ``dt`` or ``x0``.

    Examples
    --------
    >>> import nvlib as nv
    >>> osc = nv.measure_oscillation(nv.LinearSDOF(m=1, c=0, k=4), [1.0, 0.0], 10.0)
    >>> osc.success, round(osc.period, 9), round(osc.amplitude, 9)
    (True, 3.141592654, 1.0)

    Coulomb friction (F/k = 0.1): the amplitude drops by 0.2 a half-cycle and sticks.

    >>> coulomb = nv.DecayLawOscillator(eps=0.1, kv=0.0, kc=1.0)
    >>> osc = nv.measure_oscillation(coulomb, [1.0, 0.0], 40.0, stop_amplitude=0.1)
    >>> osc.status, osc.a_turn.round(9).tolist(), round(osc.t_stop, 6)
    ('stopped', [0.8, 0.6, 0.4, 0.2, 0.0], 15.707963)
    """
    t_span = check_real("t_span", t_span, 0.0, low_open=True)
    t_transient = check_real("t_transient", t_transient, 0.0, t_span, high_open=True)
    if stop_amplitude is not None:
        stop_amplitude = check_real("stop_amplitude", stop_amplitude, 0.0)
    if dt is not None:
        dt = check_real("dt", dt, 0.0, t_span / 10, low_open=True)
    if isinstance(observe, (bool, np.bool_)):
        raise ValueError(f"`observe` must be a state index or name, got {observe!r}.")
    if isinstance(observe, (int, np.integer)):
        if not 0 <= int(observe) < system.n_states:
            raise ValueError(f"`observe` = {observe} is outside the allowed range "
                             f"0 .. {system.n_states - 1} (states {', '.join(system.states)}).")
        i = int(observe)
    elif isinstance(observe, str) and observe in system.states:
        i = system.states.index(observe)
    else:
        raise ValueError(f"`observe` must be a state index 0 .. {system.n_states - 1} or one "
                         f"of the names {', '.join(system.states)}, got {observe!r}.")
    t_start = t_transient if t_transient > 0 else 1e-12 * t_span
    t_stop, x_stop = float("nan"), None
    if dt is not None or stop_amplitude is not None:
        if dt is not None:
            traj, tt, xt, is_max, t_stop, x_stop = _fixed_step_turns(
                system, x0, t_span, dt, i, t_start, stop_amplitude)
        else:
            traj, tt, xt, is_max, t_stop, x_stop = _adaptive_turns_until_stop(
                system, x0, t_span, i, t_start, stop_amplitude, n_points, method, rtol, atol)
        t_max, x_max = tt[is_max], xt[is_max]
        t_min, x_min = tt[~is_max], xt[~is_max]
    else:
        rule, p = system.rule, system.p

        def rate(t, x):
            return float(rule(t, x, p)[i])

        def maximum(t, x):
            return rate(t, x)
        maximum.direction = -1.0

        def minimum(t, x):
            return rate(t, x)
        minimum.direction = 1.0

        traj = simulate(system, x0, t_span, n_points=n_points, method=method, rtol=rtol,
                        atol=atol, events=[maximum, minimum])

        def picked(k):
            t = np.asarray(traj.t_events[k], dtype=float)
            if t.size == 0:
                return np.empty(0), np.empty(0)
            y = np.asarray(traj.extras["y_events"][k], dtype=float).reshape(t.size, -1)
            keep = t > t_start
            return t[keep], y[keep, i]

        t_max, x_max = picked(0)
        t_min, x_min = picked(1)
        tt = np.concatenate([t_max, t_min])
        xt = np.concatenate([x_max, x_min])
        order = np.argsort(tt, kind="stable")
        tt, xt = tt[order], xt[order]
    amplitude = (0.5 * (x_max.mean() - x_min.mean()) if t_max.size and t_min.size
                 else float("nan"))
    period = frequency = float("nan")
    if traj.success and t_max.size >= 2:
        period = float((t_max[-1] - t_max[0]) / (t_max.size - 1))
        frequency = 2.0 * np.pi / period
    if not traj.success:
        success, status = False, traj.status
        message = f"The simulation did not complete: {traj.message}"
    elif np.isfinite(t_stop):
        success, status = True, "stopped"
        message = (f"The oscillation stopped at t = {t_stop:.6g} s, at the turning point "
                   f"{system.states[i]} = {x_stop[i]:.6g} (|x| <= {stop_amplitude:g}), after "
                   f"{tt.size} turning point(s)"
                   + ("." if t_max.size >= 2 else "; too few maxima for a period."))
    elif _at_rest(traj.x[i]):
        success, status = False, "at_rest"
        period = frequency = amplitude = float("nan")
        message = (f"No oscillation: {system.states[i]!r} stays at {traj.x[i][-1]:.6g} "
                   "(peak-to-peak below 1e-9 of its size); the extrema found are round-off.")
    elif t_max.size < 2:
        success, status = False, "too_few_maxima"
        message = (f"Only {t_max.size} maximum/maxima of {system.states[i]!r} found in "
                   f"({t_transient:g}, {t_span:g}] s: at least two are needed (increase `t_span`).")
    else:
        success, status = True, "measured"
        message = f"Period from the mean spacing of {t_max.size} maxima."
    return Oscillation(t_max=t_max, x_max=x_max, t_min=t_min, x_min=x_min, period=period,
                       frequency=frequency, amplitude=float(amplitude),
                       observe=system.states[i], trajectory=traj, success=success,
                       status=status, message=message, t_turn=tt, x_turn=xt, t_stop=t_stop,
                       x_stop=x_stop,
                       stop_amplitude=float("nan") if stop_amplitude is None else stop_amplitude)
