"""Many trajectories at once: fixed-step RK4 across an ensemble.

Used where hundreds or thousands of initial conditions (or parameter values) must be
integrated together -- basins, orbit diagrams, Poincare sections.  A fixed step (dt = T/N
for a forced system of period T) keeps every member on the same time grid, which
stroboscopic sampling needs.  Accuracy is checked against :func:`nvlib.simulate`.

Two backends run the same classical RK4:

* ``"numba"`` -- a kernel compiled for the system's rule (:mod:`nvlib._fast`), members in
  the innermost loop; used automatically for the models shipped with nvlib and for any
  user rule numba can compile (unpack the state tuple, return a tuple, use numpy/math
  scalar functions).
* ``"numpy"`` -- the rule is called once per stage with the whole ensemble, an array of
  shape ``(n_states, N)``; works for every vectorised rule, about 10x slower.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import check_int, check_array, check_real, check_t_span, stack_states
from .results import Result

__all__ = ["integrate_ensemble", "EnsembleResult"]


class MemberStatus(Result):
    """``success``/``status``/``message`` of a result whose ``escaped`` (N,) flags the members
    that left the integrator's box or became non-finite (shared by ensembles and map orbits)."""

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
        return "all members stayed bounded" if n == 0 else f"{n} of {self.escaped.size} members escaped"


@dataclass(frozen=True, repr=False)
class EnsembleResult(MemberStatus):
    """Result of :func:`integrate_ensemble`.

    Attributes
    ----------
    t : ndarray, shape (n_samples,)
        Sample times (``t0`` and every ``sample_every`` steps).
    x : ndarray, shape (n_states, n_samples, N)
        Samples of every member: state axis first, then the sample (time) axis, then the
        member axis (the layout rule of CONTRIBUTING.md), so ``x[0]`` is the first state
        of every member at every sample and ``x[:, :, j]`` member ``j``'s trajectory in the
        layout of :class:`~nvlib.simulate.Trajectory` ``.x``.
    escaped : ndarray of bool, shape (N,)
        Members that left ``|x_i| <= max_amplitude`` (frozen from then on, NaN after).
    final_state : ndarray, shape (n_states, N)
    """

    t: np.ndarray
    x: np.ndarray
    escaped: np.ndarray
    final_state: np.ndarray

    def __repr__(self):
        return (f"EnsembleResult({self.final_state.shape[1]} members, {self.t.size} samples, "
                f"{self.message})")

    def plot(self, ax=None, state=0, members=None, **kwargs):
        """One state of every member (or of ``members``, an index or slice) against time.

        ``state`` is the index of the state (the result does not carry state names).
        Returns the list of lines, one per member.
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        y = self.x[int(state)]
        if members is not None:
            y = y[:, members]
        kwargs.setdefault("color", "k")
        kwargs.setdefault("lw", 0.6)
        kwargs.setdefault("alpha", 0.5 if np.ndim(y) > 1 and np.shape(y)[1] > 1 else 1.0)
        lines = ax.plot(self.t, y, **kwargs)
        ax.set_xlabel("t")
        ax.set_ylabel(f"state {int(state)}")
        return lines


#: Largest sample array :func:`integrate_ensemble` allocates (bytes).
MAX_SAMPLE_BYTES = 2 * 2**30


def integrate_ensemble(system, x0, t_span, dt, *, sample_every=None, params=None,
                       max_amplitude=1e6, backend="auto", max_work=2e9):
    """Integrate an ensemble with classical RK4 at a fixed step.

    Parameters
    ----------
    system : System
        Its rule must accept states of shape ``(n_states, N)`` (all nvlib models do).
    x0 : array_like, shape (n_states, N) or (n_states,)
        Initial states, one column per member.
    t_span : float or (float, float)
        Duration (from t = 0) or start and end time; the end is reached with
        ``round(abs(tf - t0)/dt)`` steps.  ``tf < t0`` integrates backward in time (the
        inverse of a stroboscopic map, stable manifolds).
    dt : float
        Step in s (> 0).  The step is adjusted slightly so that it divides the span.
    sample_every : int, optional
        Store every this many steps (default: only the start and the end).
    params : dict of array_like, optional
        Per-member parameter values (each of shape (N,)) overriding the system's, for
        sweeps over a parameter.
    max_amplitude : float
        Members leaving this box are flagged in ``escaped`` and set to NaN.
    backend : {"auto", "numba", "numpy"}
        "auto" uses the compiled kernel when the rule compiles, else numpy.
    max_work : float
        Cap on RK4 steps x members (default 2e9, about a minute compiled): a larger run
        raises ``ValueError`` up front instead of locking the kernel in one uninterruptible
        compiled call.  Sample storage is capped at 2 GiB (raise ``sample_every``).

    Returns
    -------
    EnsembleResult
    """
    n = system.n_states
    x = check_array("x0", x0, ndim=(1, 2))
    if x.ndim == 1:
        x = x[:, None]
    if x.shape[0] != n:
        raise ValueError(f"`x0` must have {n} rows (states {system.states}), got {x.shape[0]}.")
    x = x.copy()
    N = x.shape[1]
    system.check_rule(0.0 if np.ndim(t_span) == 0 else float(np.ravel(t_span)[0]), x[:, 0],
                      finite=False)               # the number of derivatives, once
    t0, tf = check_t_span(t_span)
    dt = check_real("dt", dt, 0, low_open=True)
    n_steps = max(1, int(round(abs(tf - t0) / dt)))
    max_work = check_real("max_work", max_work, 1)
    if n_steps * N > max_work:
        raise ValueError(
            f"The run needs {n_steps:.3g} RK4 steps x {N} members = {n_steps * N:.3g} "
            f"member-steps, above `max_work` = {max_work:.3g} (about a minute of compiled "
            "work): shorten `t_span`, enlarge `dt`, split the ensemble, or pass a larger "
            "`max_work`.")
    h = (tf - t0) / n_steps
    every = n_steps if sample_every is None else check_int("sample_every", sample_every, 1)
    n_samples = n_steps // every + 2
    if n * n_samples * N * 8 > MAX_SAMPLE_BYTES:
        raise ValueError(
            f"Storing {n_samples} samples of {n} states for {N} members needs "
            f"{n * n_samples * N * 8 / 2**30:.3g} GiB (limit "
            f"{MAX_SAMPLE_BYTES / 2**30:.0f} GiB): pass a larger `sample_every`.")
    max_amplitude = check_real("max_amplitude", max_amplitude, 0, low_open=True)
    if backend not in ("auto", "numba", "numpy"):
        raise ValueError(f"`backend` must be 'auto', 'numba' or 'numpy', got {backend!r}.")
    swept, sweep_values = [], []
    values = system.params
    if params:
        for key, val in params.items():
            system.check_param(key, "params")
            arr = check_array(f"params[{key!r}]", val, ndim=(0, 1))
            if arr.ndim == 1 and arr.size != N:
                raise ValueError(f"`params[{key!r}]` must have {N} values, got {arr.size}.")
            spec = system.param_spec(key)
            if spec is not None:
                spec.validate_array(val, f"params[{key!r}]")
            swept.append(key)
            sweep_values.append(np.broadcast_to(arr, (N,)).astype(float))
            values[key] = np.broadcast_to(arr, (N,)).astype(float)
    sample_steps = list(range(every, n_steps + 1, every))
    if not sample_steps or sample_steps[-1] != n_steps:
        sample_steps.append(n_steps)
    times = t0 + h * np.array([0] + sample_steps, dtype=float)
    samples = np.empty((n, times.size, N))
    samples[:, 0] = x
    escaped = np.zeros(N, dtype=bool)

    kernel = None
    if backend != "numpy":
        from ._fast import ensemble_kernel
        kernel = ensemble_kernel(system, tuple(swept))
        if kernel is None and backend == "numba":
            raise ValueError(f"backend='numba' requested but the rule of {system.name} cannot "
                             "be compiled (or numba is not installed).")
    if kernel is not None:
        PV = np.array(sweep_values) if swept else np.zeros((1, N))
        ns = kernel(x, system.p, PV, t0, h, n_steps, every, samples, max_amplitude, escaped)
        samples = samples[:, : ns + 1]
    else:
        p = type(system.p)(**values)
        rule = system.rule
        shape = (n, N)
        k = 1
        with np.errstate(all="ignore"):
            for step in range(1, n_steps + 1):
                t = t0 + (step - 1) * h
                k1 = stack_states(rule(t, x, p), shape)
                k2 = stack_states(rule(t + h / 2, x + h / 2 * k1, p), shape)
                k3 = stack_states(rule(t + h / 2, x + h / 2 * k2, p), shape)
                k4 = stack_states(rule(t + h, x + h * k3, p), shape)
                x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
                if step % 16 == 0 or step == n_steps:
                    bad = ~np.all(np.abs(x) <= max_amplitude, axis=0)
                    if bad.any():
                        escaped |= bad
                        x[:, bad] = np.nan
                if step % every == 0 or step == n_steps:
                    samples[:, k] = x
                    k += 1
        samples = samples[:, :k]
    times = times[: samples.shape[1]]
    return EnsembleResult(t=times, x=samples, escaped=escaped,
                          final_state=samples[:, -1].copy())
