"""Time response: one trajectory of a :class:`~nvlib.systems.System` with scipy's solve_ivp.

This is the single way nvlib integrates one trajectory; analyses that need many
trajectories at once use :mod:`nvlib.ensemble`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._validation import check_array, check_real

__all__ = ["simulate", "Trajectory", "measure_oscillation", "Oscillation"]


@dataclass(frozen=True, repr=False)
class Trajectory:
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

    def __getitem__(self, name):
        return self.x[self.system.state_index(name)]

    @property
    def final_state(self):
        """State at the last sample."""
        return self.x[:, -1].copy()

    def __repr__(self):
        return (f"Trajectory({self.system!r}, t=[{self.t[0]:g}, {self.t[-1]:g}], "
                f"{self.t.size} points, status={self.status!r})")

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


def _time_span(t_span):
    if np.ndim(t_span) == 0:
        t0, tf = 0.0, check_real("t_span", t_span, 0, low_open=True)
    else:
        span = check_array("t_span", t_span, ndim=1)
        if span.size != 2:
            raise ValueError(f"`t_span` must be (t0, tf) or a positive duration, got {t_span!r}.")
        t0, tf = float(span[0]), float(span[1])
        if tf == t0:
            raise ValueError("`t_span` must have tf != t0.")
    return t0, tf


def simulate(system, x0, t_span, *, t_eval=None, n_points=2001, method="DOP853",
             rtol=1e-9, atol=1e-12, max_step=np.inf, max_amplitude=1e6, events=None):
    """Integrate ``system`` from ``x0`` over ``t_span`` with :func:`scipy.integrate.solve_ivp`.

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

    Returns
    -------
    Trajectory

    Raises
    ------
    ValueError
        For a malformed ``x0`` (wrong length, NaN), ``t_span`` or tolerance.

    Examples
    --------
    >>> import nvlib as nv
    >>> traj = nv.simulate(nv.LinearSDOF(m=1, c=0.2, k=4), [1.0, 0.0], 10.0)
    >>> traj.status, traj.x.shape
    ('completed', (2, 2001))
    """
    x0 = system.check_state(x0)
    t0, tf = _time_span(t_span)
    rtol = check_real("rtol", rtol, 0, low_open=True)
    atol = check_real("atol", atol, 0, low_open=True)
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if np.any(np.abs(x0) > max_amplitude):
        raise ValueError(f"`x0` exceeds `max_amplitude` = {max_amplitude:g}.")
    if t_eval is None:
        n_points = int(check_real("n_points", n_points, 2))
        t_eval = np.linspace(t0, tf, n_points)
    else:
        t_eval = check_array("t_eval", t_eval, ndim=1)
        lo, hi = min(t0, tf), max(t0, tf)
        if t_eval.min() < lo - 1e-12 * abs(hi) or t_eval.max() > hi + 1e-12 * abs(hi):
            raise ValueError("`t_eval` must lie within `t_span`.")

    rule, p = system.rule, system.p

    def fun(t, x):
        return rule(t, x, p)

    def escape(t, x):
        return max_amplitude - np.max(np.abs(x))
    escape.terminal = True

    user_events = [] if events is None else (list(events) if isinstance(events, (list, tuple)) else [events])
    options = {}
    if system.has_jacobian and method in ("Radau", "BDF", "LSODA"):
        jac_rule = system.jacobian_function()
        options["jac"] = lambda t, x: jac_rule(t, x, p)

    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        from scipy.integrate import solve_ivp
        sol = solve_ivp(fun, (t0, tf), x0, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
                        max_step=max_step, events=[escape] + user_events, **options)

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


@dataclass(frozen=True, repr=False)
class Oscillation:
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
        NaN unless ``success``.
    frequency : float
        2 pi / period in rad/s (NaN unless ``success``).
    amplitude : float
        Half the peak-to-peak excursion, (mean(x_max) - mean(x_min)) / 2, in the unit of
        the observed state (NaN without a maximum and a minimum).
    observe : str
        Name of the observed state.
    trajectory : Trajectory
        The simulation the extrema were located on.
    success : bool
        True when at least two maxima were found on a successful simulation.
    status : str
        ``"measured"``, ``"too_few_maxima"`` or the status of a failed simulation
        (``"escaped"``, ``"failed"``).
    message : str
        Human-readable reason.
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

    def __repr__(self):
        return (f"Oscillation({self.observe!r}: {self.t_max.size} maxima, "
                f"frequency={self.frequency:.8g}, amplitude={self.amplitude:.6g}, "
                f"status={self.status!r})")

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


def measure_oscillation(system, x0, t_span, *, observe=0, rtol=1e-11, atol=1e-12, t_transient=0.0,
                        n_points=2001, method="DOP853"):
    r"""Maxima, minima, period and frequency of one state of a simulated oscillation.

    The system is integrated once with :func:`simulate` from ``x0`` over (0, t_span).  An
    extremum of the observed state x_i is a zero of its rate of change, the i-th component
    of the rule,

    .. math:: \frac{\mathrm d x_i}{\mathrm d t} = f_i(t, \mathbf x) = 0 ,

    located by the event finder of solve_ivp (a maximum where f_i crosses zero downwards,
    a minimum where it crosses upwards).  This works for any system, not only for the
    states (u, v) of a second-order oscillator.  The period is the mean spacing of the
    maxima, the frequency 2 pi / period.

    Parameters
    ----------
    system : System
        Any nvlib system.
    x0 : array_like, shape (n_states,)
        Initial state at t = 0.
    t_span : float
        Duration of the simulation in s, > 0; it must hold at least two maxima after
        ``t_transient``.
    observe : int or str
        The observed state (index or name).
    rtol, atol : float
        Solver tolerances (tight by default: the event times inherit the accuracy of the
        solution).
    t_transient : float
        Transient in s: extrema at t <= t_transient are ignored, 0 <= t_transient < t_span.  An extremum
        at the start itself (a release from rest) is never counted.
    n_points : int
        Samples of the stored trajectory (used by ``.plot()`` only; 2 is fastest).
    method : str
        A solve_ivp method (see :func:`simulate`).

    Returns
    -------
    Oscillation
        With ``success=False`` and status ``"too_few_maxima"`` when fewer than two maxima
        are found (``t_span`` too short, or no oscillation), or with the status of the
        simulation when it escaped or failed.

    Raises
    ------
    ValueError
        For a bad ``t_span``, ``t_transient``, ``observe``, tolerance or ``x0``.

    Examples
    --------
    >>> import nvlib as nv
    >>> osc = nv.measure_oscillation(nv.LinearSDOF(m=1, c=0, k=4), [1.0, 0.0], 10.0)
    >>> osc.success, round(osc.period, 9), round(osc.amplitude, 9)
    (True, 3.141592654, 1.0)
    """
    t_span = check_real("t_span", t_span, 0.0, low_open=True)
    t_transient = check_real("t_transient", t_transient, 0.0, t_span, high_open=True)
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
    rule, p = system.rule, system.p

    def rate(t, x):
        return float(rule(t, x, p)[i])

    def maximum(t, x):
        return rate(t, x)
    maximum.direction = -1.0

    def minimum(t, x):
        return rate(t, x)
    minimum.direction = 1.0

    traj = simulate(system, x0, t_span, n_points=n_points, method=method, rtol=rtol, atol=atol,
                    events=[maximum, minimum])
    t_start = t_transient if t_transient > 0 else 1e-12 * t_span

    def picked(k):
        t = np.asarray(traj.t_events[k], dtype=float)
        if t.size == 0:
            return np.empty(0), np.empty(0)
        y = np.asarray(traj.extras["y_events"][k], dtype=float).reshape(t.size, -1)
        keep = t > t_start
        return t[keep], y[keep, i]

    t_max, x_max = picked(0)
    t_min, x_min = picked(1)
    amplitude = (0.5 * (x_max.mean() - x_min.mean()) if t_max.size and t_min.size
                 else float("nan"))
    period = frequency = float("nan")
    if not traj.success:
        success, status = False, traj.status
        message = f"The simulation did not complete: {traj.message}"
    elif t_max.size < 2:
        success, status = False, "too_few_maxima"
        message = (f"Only {t_max.size} maximum/maxima of {system.states[i]!r} found in "
                   f"({t_transient:g}, {t_span:g}] s: at least two are needed (increase `t_span`).")
    else:
        period = float((t_max[-1] - t_max[0]) / (t_max.size - 1))
        frequency = 2.0 * np.pi / period
        success, status = True, "measured"
        message = f"Period from the mean spacing of {t_max.size} maxima."
    return Oscillation(t_max=t_max, x_max=x_max, t_min=t_min, x_min=x_min, period=period,
                       frequency=frequency, amplitude=float(amplitude),
                       observe=system.states[i], trajectory=traj, success=success,
                       status=status, message=message)
