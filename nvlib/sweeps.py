"""Parameter sweeps: steady-state amplitude along a parameter, and a generic parallel map.

:func:`frequency_sweep` follows a forced system's response while a parameter is stepped
up or down, each run starting from where the previous one ended -- the numerical
counterpart of a slow sweep on a shaker, which reveals jumps and hysteresis.
:func:`map_parameters` runs independent evaluations, optionally on a
``concurrent.futures``-style executor (a process pool, a class server, a cluster client).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _fast
from ._validation import (check_int, check_array, check_real, check_steps_per_period, check_work,
                          progress_bar)
from .continuation import SpecialPoint
from .results import ResponseCurve
from .ensemble import integrate_ensemble
from .simulate import simulate

__all__ = ["frequency_sweep", "Sweep", "map_parameters"]


def map_parameters(func, values, *, executor=None, progress=False, desc=None):
    """Evaluate ``func(value)`` for every value, in order.

    Parameters
    ----------
    func : callable
        Must be picklable when the executor is a process pool.
    values : iterable
        Non-empty.
    executor : concurrent.futures.Executor-like, optional
        Anything with ``submit(fn, arg) -> future``; runs serially when omitted.
    progress : bool
        Show a progress bar (tqdm).

    Returns
    -------
    list
        Results in the order of ``values``.
    """
    values = list(values)
    if not values:
        raise ValueError("`values` must not be empty.")
    if executor is None:
        return [func(v) for v in progress_bar(values, progress, len(values), desc)]
    _fast._wait_for_warm_up()        # never fork a process pool mid numba start-up
    futures = [executor.submit(func, v) for v in values]
    return [f.result() for f in progress_bar(futures, progress, len(futures), desc)]


@dataclass(frozen=True, repr=False)
class Sweep(ResponseCurve):
    """Result of :func:`frequency_sweep` in one direction.

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`): every
    recorded point is a stable (attracting) steady state, so ``stable`` is all True; the
    jumps between branches are its ``special_points``.

    Attributes
    ----------
    param : str
        Swept parameter.
    values : ndarray, shape (n_values,)
        Parameter values in sweep order.
    amplitude : ndarray, shape (n_values,)
        Half the peak-to-peak excursion of the observed state over the recorded periods.
    states : ndarray, shape (n_states, n_values)
        State at the end of each step (the next step's initial condition), one column
        per value.
    direction : str
        "up" or "down".
    success : bool
        False if a step escaped or failed; ``message`` says where.
    message : str
    status : str
        ``"completed"`` or ``"failed"``.
    jump_ratio : float
        A step is a jump when the amplitude changes by more than this factor (up or down).
    special_points : tuple of SpecialPoint
        ``kind="jump"``: a step where the amplitude changes by more than ``jump_ratio``
        (the sweep left a branch that ended at a fold); neighbouring such steps in the
        same direction (a jump whose transient outlasts one step) count once, at the
        largest change.  ``lam`` is the
        midpoint of the two values that bracket it, ``amplitude`` the amplitude before the
        jump, ``index`` the step before it, ``u`` the state there; ``refined=False``.
    """

    param: str
    values: np.ndarray
    amplitude: np.ndarray
    states: np.ndarray
    direction: str
    success: bool
    message: str
    status: str = "completed"
    jump_ratio: float = 2.0
    special_points: tuple = None

    def __post_init__(self):
        if self.special_points is None:
            a = np.asarray(self.amplitude, dtype=float)
            sps = []
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.maximum(a[1:], a[:-1]) / np.minimum(a[1:], a[:-1])
            flagged = list(np.flatnonzero(ratio > self.jump_ratio))
            da = np.diff(a)
            picks = []
            for i in flagged:             # a jump spread over neighbouring steps is one jump
                if picks and i == picks[-1][-1] + 1 and np.sign(da[i]) == np.sign(da[i - 1]):
                    picks[-1].append(i)
                else:
                    picks.append([i])
            for run in picks:
                i = max(run, key=lambda k: abs(da[k]))
                sps.append(SpecialPoint(kind="jump", index=int(i), u=self.states[:, i].copy(),
                                        lam=float(0.5 * (self.values[i] + self.values[i + 1])),
                                        refined=False, amplitude=float(a[i])))
            object.__setattr__(self, "special_points", tuple(sps))

    @property
    def stable(self):
        """All True: a sweep only lands on attracting steady states."""
        return np.ones(np.size(self.values), dtype=bool)

    def __repr__(self):
        j = ", ".join(f"{sp.value:.6g}" for sp in self.special_points)
        return (f"Sweep({self.param} {self.direction}, {self.values.size} values, "
                f"jumps at [{j}], success={self.success})")

    def _state(self, i, s, value):
        return self.states[:, i + int(round(s))].copy()

    def plot(self, ax=None, color=None, label=None, **kwargs):
        """Draw the recorded amplitudes as markers (▲ up, ▼ down) through
        :func:`nvlib.plotting.plot_branch`; returns the lines."""
        from .plotting import get_ax, plot_branch
        ax = get_ax(ax)
        kwargs.setdefault("marker", "^" if self.direction == "up" else "v")
        kwargs.setdefault("linestyle", "none")
        kwargs.setdefault("markersize", 4)
        if label is None:
            label = f"numerical sweep {self.direction}"
        lines = plot_branch(self.values, self.amplitude, self.stable, ax=ax, color=color,
                            label=label, **kwargs)
        ax.set_xlabel(self.param)
        ax.set_ylabel("amplitude")
        return lines


def frequency_sweep(system, values, *, param="omega", x0=None, n_transient=60, n_record=10,
                    observe=0, direction="up", steps_per_period=40, rtol=1e-8,
                    progress=False, method="adaptive", jump_ratio=2.0, max_nfev=500_000):
    """Step a parameter through ``values`` and record the steady amplitude at each step.

    Parameters
    ----------
    system : System
        A periodically forced system (``system.period`` not None at every value).
    values : array_like
        Parameter values (non-empty); sorted ascending for "up", descending for "down".
    param : str
        Parameter to sweep (default the forcing frequency "omega").
    x0 : array_like, optional
        Initial state of the first step (default rest).
    n_transient, n_record : int
        Forcing periods discarded, then recorded, at every step.
    observe : str or int
        State whose amplitude is recorded.
    direction : {"up", "down"}
    steps_per_period : int
        Samples per recorded forcing period (>= 4); with ``method="rk4"`` also the
        integration steps per period.
    rtol : float
        Relative tolerance of the adaptive integration (absolute: ``rtol * 1e-3``).
    method : {"adaptive", "rk4"}
        ``"adaptive"``: :func:`nvlib.simulate` (solve_ivp) at every step.  ``"rk4"``: the
        fixed-step classical RK4 of :func:`nvlib.integrate_ensemble` with ``steps_per_period``
        steps per period (``rtol`` unused; global error about
        ``(2 pi / steps_per_period)**4``).  For a rule numba compiles (the nvlib models) a
        step then costs well under a millisecond after a one-off compilation of 1-2 s, so
        long transients and fine grids become cheap; other rules use the slower numpy path.
    jump_ratio : float
        A step whose amplitude changes by more than this factor (> 1) is reported as a
        jump in ``Sweep.special_points``.
    max_nfev : int
        Cap on the rule evaluations of one step (``method="adaptive"``): a step that needs
        more (a forcing frequency far below the natural one makes the n_transient periods
        very long) ends the sweep with ``status="work_limit"`` and a message.

    Returns
    -------
    Sweep
        ``status`` ``"completed"``, or why the sweep stopped early (``"escaped"``,
        ``"work_limit"``, ``"non_finite"``, ``"failed"``); the values swept until then are kept.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2)
    >>> sw = nv.frequency_sweep(duff, [1.2, 1.24, 1.28, 1.5], n_transient=40, n_record=3,
    ...                         x0=[0.3, 1.8])
    >>> [(sp.kind, sp.value) for sp in sw.special_points]
    [('jump', 1.26)]
    """
    values = check_array("values", values, ndim=1)
    system.check_param(param)
    if direction not in ("up", "down"):
        raise ValueError(f"`direction` must be 'up' or 'down', got {direction!r}.")
    values = np.sort(values) if direction == "up" else np.sort(values)[::-1]
    n_transient = check_int("n_transient", n_transient, 0)
    n_record = check_int("n_record", n_record, 1)
    steps_per_period = check_steps_per_period(steps_per_period)
    rtol = check_real("rtol", rtol, 0, 1, low_open=True, high_open=True)
    check_work(values.size * (n_transient + n_record) * steps_per_period,
               ("values", "n_transient", "n_record", "steps_per_period"))
    if method not in ("adaptive", "rk4"):
        raise ValueError(f"`method` must be 'adaptive' or 'rk4', got {method!r}.")
    jump_ratio = check_real("jump_ratio", jump_ratio, 1, low_open=True)
    idx = system.state_index(observe)
    x = np.zeros(system.n_states) if x0 is None else system.check_state(x0)
    amps, states = [], []
    success, message, status = True, "completed", "completed"
    max_nfev = check_int("max_nfev", max_nfev, 1)
    for val in progress_bar(values, progress, values.size, f"sweep {direction}"):
        sys_v = system.with_params(**{param: float(val)})
        T = sys_v.period
        if T is None:
            raise ValueError(f"`values`: at {param} = {val:g} {sys_v!r} has no forcing period "
                             "(a zero forcing frequency or amplitude); sweep over values at "
                             "which the system is periodically forced.")
        if method == "rk4":
            run = integrate_ensemble(sys_v, x, (0.0, (n_transient + n_record) * T),
                                     T / steps_per_period, sample_every=1)
            if not run.success:
                success, message = False, f"stopped at {param} = {val:g}: {run.message}"
                status = "escaped"
                break
            xs = run.x[idx, n_transient * steps_per_period:, 0]
            final = run.final_state[:, 0]
        else:
            traj = simulate(sys_v, x, (0.0, (n_transient + n_record) * T),
                            t_eval=np.linspace(n_transient * T, (n_transient + n_record) * T,
                                               n_record * steps_per_period + 1), rtol=rtol,
                            atol=rtol * 1e-3, max_nfev=max_nfev)
            if not traj.success:
                success, message = False, f"stopped at {param} = {val:g}: {traj.message}"
                status = traj.status
                break
            xs = traj.x[idx]
            final = traj.final_state
        amps.append(0.5 * (xs.max() - xs.min()))
        x = final
        states.append(x)
    n = len(amps)
    return Sweep(param=param, values=values[:n], amplitude=np.array(amps),
                 states=np.array(states).reshape(n, system.n_states).T, direction=direction,
                 success=success, message=message,
                 status=status, jump_ratio=jump_ratio)
