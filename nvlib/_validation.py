"""Input checks shared by every module.

Each helper raises :class:`ValueError` whose message names the argument, the value it got
and the range it allows, so a student sees at once what to change.
"""
from __future__ import annotations

import math
from numbers import Real

import numpy as np

__all__ = ["check_real", "check_int", "check_attractor_options", "check_limit", "check_work",
           "check_harmonics", "check_iterations", "check_samples", "check_array",
           "check_state", "check_steps_per_period", "check_grid", "stack_states",
           "check_t_span", "check_tolerances", "progress_bar", "check_sign", "check_state_index",
           "check_special_point"]

#: Fewest RK4 steps per forcing period any fixed-step tool accepts (one rule for the
#: stroboscopic map, basins, sweeps, orbit diagrams and spectra): below 4 steps the step
#: is longer than a quarter period and RK4 is not even qualitatively right.
MIN_STEPS_PER_PERIOD = 4

#: Most points a grid of initial conditions may have (4000 x 4000): beyond it a basin or a
#: cell map would allocate gigabytes and run for hours; the error says so up front.
MAX_GRID_POINTS = 16_000_000

#: Most output samples of one trajectory (simulate's n_points / t_eval).
MAX_SAMPLES = 20_000_000

#: Most RK4 steps per forcing period (a step of T / 100000 is far below any tolerance).
MAX_STEPS_PER_PERIOD = 100_000

#: Highest truncation order of a Fourier or Hill series (harmonic balance, Hill's
#: determinant): its matrices have 2N + 1 rows; beyond 1000 they take gigabytes.
MAX_HARMONICS = 1000

#: Most iterations of a Newton solver or steps of a continuation one call may ask for.
MAX_ITERATIONS = 1_000_000

#: Most elementary steps (an RK4 step or a map application of one member, a point of a
#: grid) one call may ask for: the default ``max_work`` of ``integrate_ensemble``, about
#: ten minutes of compiled RK4 on one core.  Counts whose product would exceed it are
#: refused up front, naming them, instead of running for hours or allocating gigabytes.
MAX_WORK = 2e9


def _fmt_range(low, high, low_open, high_open):
    lo = "(" if (low_open or low == -math.inf) else "["
    hi = ")" if (high_open or high == math.inf) else "]"
    low_s = "-inf" if low == -math.inf else f"{low:g}"
    high_s = "inf" if high == math.inf else f"{high:g}"
    return f"{lo}{low_s}, {high_s}{hi}"


def _as_real(name, value):
    """``value`` as a float if it is a real number (a Python/numpy real or a 0-d numeric
    array); strings, booleans, complex numbers and sequences are refused, not coerced."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"`{name}` must be a real number, got the boolean {value!r}.")
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return float(value)
    if isinstance(value, (Real, np.floating, np.integer)):
        return float(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        raise ValueError(f"`{name}` must be a single real number, got {type(value).__name__} "
                         f"{value!r}.")
    raise ValueError(f"`{name}` must be a real number, got {type(value).__name__} {value!r}.")


def check_int(name, value, low=-math.inf, high=math.inf):
    """Return ``value`` as an int after checking it is a whole number in ``[low, high]``.

    A count is never rounded or truncated: 2.0 is accepted as 2, 2.5 is refused.
    """
    v = check_real(name, value, low, high)
    if v != int(v):
        raise ValueError(f"`{name}` must be a whole number in "
                         f"{_fmt_range(low, high, False, False)}, got {value!r}.")
    return int(v)


def check_work(work, names, limit=MAX_WORK, what="steps"):
    """Refuse a call whose counts ``names`` (a tuple of argument names) multiply to more
    than ``limit`` units of work (:data:`MAX_WORK` steps by default).

    Returns ``work`` (a float) when it is within the limit.
    """
    work = float(work)
    if not work <= limit:
        args = ", ".join(f"`{n}`" for n in names)
        raise ValueError(f"{args} ask{'' if len(names) > 1 else 's'} for {work:.3g} {what}, above "
                         f"the limit of {limit:.0e}: lower {'them' if len(names) > 1 else 'it'}.")
    return work


def check_limit(name, value, low=0.0):
    """Return ``value`` as a float after checking it is a real > ``low`` or +inf (a cap such
    as ``max_step`` whose default "no limit" is ``numpy.inf``)."""
    v = _as_real(name, value)
    if v == math.inf:
        return v
    return check_real(name, v, low, low_open=True)


#: Most map iterations (forcing periods) of a transient or a record.
MAX_PERIODS = 10_000_000


def check_attractor_options(n_transient, n_record, max_period, tol, merge_tol):
    """The options of a classification of attractors by iteration (``classify_attractors``,
    ``basin_of_forced``, ``uncertainty_exponent``): ``n_transient`` >= 0 and ``n_record`` >
    ``max_period`` iterations (at most :data:`MAX_PERIODS`), ``max_period`` in [1, 1000],
    positive ``tol`` and ``merge_tol``."""
    n_transient = check_int("n_transient", n_transient, 0, MAX_PERIODS)
    max_period = check_int("max_period", max_period, 1, 1000)
    n_record = check_int("n_record", n_record, max_period + 1, MAX_PERIODS)
    tol = check_real("tol", tol, 0, low_open=True)
    merge_tol = check_real("merge_tol", merge_tol, 0, low_open=True)
    return n_transient, n_record, max_period, tol, merge_tol


def check_real(name, value, low=-math.inf, high=math.inf, *, low_open=False, high_open=False):
    """Return ``value`` as a float after checking it is a finite real in the given range.

    Raises
    ------
    ValueError
        If ``value`` is not a real number, is NaN/inf, or lies outside the range.
    """
    value = _as_real(name, value)
    allowed = _fmt_range(low, high, low_open, high_open)
    if not math.isfinite(value):
        raise ValueError(f"`{name}` must be finite, got {value}; allowed range {allowed}.")
    below = value <= low if low_open else value < low
    above = value >= high if high_open else value > high
    if below or above:
        raise ValueError(f"`{name}` = {value:g} is outside the allowed range {allowed}.")
    return value


def check_array(name, value, *, ndim=None, shape=None, min_size=1, finite=True, dtype=float):
    """Return ``value`` as a numpy array after checking dimension, size and finiteness."""
    if np.dtype(dtype).kind in "fc" and not isinstance(value, np.ndarray):
        raw = _raw_kind(value)
        if raw in "USbO":
            what = {"U": "strings", "S": "strings", "b": "booleans", "O": "non-numbers"}[raw]
            raise ValueError(f"`{name}` must be an array of numbers, got {what}: {value!r}.")
    elif isinstance(value, np.ndarray) and np.dtype(dtype).kind in "fc" and value.dtype.kind in "USb":
        raise ValueError(f"`{name}` must be an array of numbers, got an array of dtype "
                         f"{value.dtype}.")
    try:
        arr = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be an array of numbers, got {value!r}.") from None
    if ndim is not None and arr.ndim not in np.atleast_1d(ndim):
        raise ValueError(f"`{name}` must be {ndim}-dimensional, got shape {arr.shape}.")
    if shape is not None and arr.shape != tuple(shape):
        raise ValueError(f"`{name}` must have shape {tuple(shape)}, got {arr.shape}.")
    if arr.size < min_size:
        raise ValueError(f"`{name}` must contain at least {min_size} value(s), got an empty array.")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"All values of `{name}` must be finite (no NaN or inf).")
    return arr


def _raw_kind(value):
    """numpy dtype kind of ``value`` read without a dtype ("f" when it cannot be read; an
    object array of numbers counts as numbers)."""
    if isinstance(value, (str, bytes)):
        return "U"
    if isinstance(value, (bool, np.bool_)):
        return "b"
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        return "f"
    if raw.dtype.kind == "O":
        flat = raw.ravel()
        if any(isinstance(v, (str, bytes, bool, np.bool_)) for v in flat):
            return "O"
        return "f"
    return raw.dtype.kind


def check_state(name, value, n_states, state_names=None):
    """Return a 1-D float state vector of length ``n_states``."""
    arr = check_array(name, value, ndim=1)
    if arr.shape[0] != n_states:
        names = f" ({', '.join(state_names)})" if state_names else ""
        raise ValueError(
            f"`{name}` must have {n_states} components{names}, got {arr.shape[0]}."
        )
    return arr


def check_steps_per_period(value, name="steps_per_period"):
    """Return ``value`` as an int after checking it is a whole number in [4, 100000].

    The one rule of every fixed-step tool that samples a forcing period (the RK4 step is
    dt = T / steps_per_period): see :data:`MIN_STEPS_PER_PERIOD` and
    :data:`MAX_STEPS_PER_PERIOD`.
    """
    return check_int(name, value, MIN_STEPS_PER_PERIOD, MAX_STEPS_PER_PERIOD)


def check_harmonics(value, name="n_harmonics", low=1):
    """Return ``value`` as an int after checking it is a whole number in
    [``low``, :data:`MAX_HARMONICS`] (a truncation order of a Fourier or Hill series)."""
    return check_int(name, value, low, MAX_HARMONICS)


def check_iterations(value, name="max_iter", low=1):
    """Return ``value`` as an int after checking it is a whole number in
    [``low``, :data:`MAX_ITERATIONS`] (a cap on Newton iterations or continuation steps)."""
    return check_int(name, value, low, MAX_ITERATIONS)


def check_samples(value, name="n_points", low=1):
    """Return ``value`` as an int after checking it is a whole number in
    [``low``, :data:`MAX_SAMPLES`] (a number of output points of a curve or a record)."""
    return check_int(name, value, low, MAX_SAMPLES)


def check_grid(xlim, ylim, n):
    """Validate a rectangular grid: increasing finite ``xlim``/``ylim``, ``n`` points per axis.

    ``n`` is an int or a pair ``(nx, ny)``, each >= 2.  Returns
    ``(x0, x1), (y0, y1), (nx, ny)`` (floats and ints).
    """
    nx, ny = (n, n) if np.ndim(n) == 0 else n
    nx, ny = check_int("n", nx, 2), check_int("n", ny, 2)
    if nx * ny > MAX_GRID_POINTS:
        raise ValueError(f"`n` = {n!r} asks for {nx * ny:.3g} grid points, above the limit of "
                         f"{MAX_GRID_POINTS:.0e} (each point is a whole trajectory): use a "
                         "coarser grid, or tile the plane into several calls.")
    x0, x1 = check_array("xlim", xlim, shape=(2,))
    y0, y1 = check_array("ylim", ylim, shape=(2,))
    if not (x1 > x0 and y1 > y0):
        raise ValueError(f"`xlim` and `ylim` must be increasing ranges (a, b) with b > a, got "
                         f"{tuple(np.ravel(xlim))} and {tuple(np.ravel(ylim))}.")
    return (float(x0), float(x1)), (float(y0), float(y1)), (nx, ny)


def stack_states(values, shape):
    """A rule's output (an array, or a tuple of arrays/scalars) as a float array of ``shape``.

    ``shape`` is ``(n_states, N)``: scalars in a tuple are broadcast to the N members (a
    rule returning ``(v, 0.0)`` for an ensemble).
    """
    if isinstance(values, np.ndarray):
        return np.broadcast_to(values.astype(float, copy=False), shape)
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), shape[1:]) for v in values])


def check_t_span(t_span):
    """``(t0, tf)`` from a time horizon: a duration ``T > 0`` (from t = 0) or a pair
    ``(t0, tf)`` with ``tf != t0`` (the ``t_span`` of the argument vocabulary)."""
    if np.ndim(t_span) == 0:
        return 0.0, check_real("t_span", t_span, 0, low_open=True)
    span = check_array("t_span", t_span, ndim=1)
    if span.size != 2:
        raise ValueError(f"`t_span` must be (t0, tf) or a positive duration, got {t_span!r}.")
    t0, tf = float(span[0]), float(span[1])
    if tf == t0:
        raise ValueError("`t_span` must have tf != t0.")
    return t0, tf


def check_tolerances(rtol, atol, tol=None):
    """``rtol`` in (0, 1), ``atol`` > 0 and, when given, ``tol`` in (0, 1), as floats."""
    out = (check_real("rtol", rtol, 0, 1, low_open=True, high_open=True),
           check_real("atol", atol, 0, low_open=True))
    if tol is None:
        return out
    return out + (check_real("tol", tol, 0, 1, low_open=True, high_open=True),)


def progress_bar(iterable, enabled, total=None, desc=None):
    """``iterable`` wrapped in a tqdm progress bar when ``enabled`` (tqdm imported then)."""
    if not enabled:
        return iterable
    from tqdm.auto import tqdm
    return tqdm(iterable, total=total, desc=desc, leave=False)


def fraction_true(mask):
    """Share of True in ``mask`` (NaN for an empty mask, without numpy's empty-mean warning)."""
    mask = np.asarray(mask)
    return float(np.count_nonzero(mask)) / mask.size if mask.size else math.nan


def check_sign(name, value):
    """Return ``value`` as the int +1 or -1 (a direction or a side); booleans, strings and
    every other value are refused, naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.integer, np.floating)) \
            or value not in (1, -1):
        raise ValueError(f"`{name}` must be +1 or -1, got {value!r}.")
    return int(value)


def check_state_index(name, value, states):
    """Return the index of a state given by its name or a (possibly negative) int index
    into ``states`` (a tuple of names); anything else is refused, naming ``name``."""
    n = len(states)
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        if not -n <= value < n:
            raise ValueError(f"`{name}` = {value} is out of range: the index of one of the "
                             f"{n} states {states} must lie in [{-n}, {n - 1}].")
        return int(value) % n
    if isinstance(value, str) and value in states:
        return states.index(value)
    raise ValueError(f"`{name}` must be a state name from {states} or an index in "
                     f"[{-n}, {n - 1}], got {value!r}.")


def check_special_point(name, value, curve, curve_name):
    """Return the special point ``value`` of the response curve ``curve`` (its argument name
    ``curve_name``): one of ``curve.special_points`` (an int is an index into them), or a
    point with ``kind``, ``index``, ``lam`` and ``u`` whose index lies within the curve's
    points and whose parameter value within the curve's range; ValueError naming ``name``
    otherwise."""
    points = tuple(getattr(curve, "special_points", ()))
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        if not points:
            raise ValueError(f"`{name}` = {value} is an index, but `{curve_name}` has no "
                             "special points.")
        return points[check_int(name, value, -len(points), len(points) - 1)]
    if not all(hasattr(value, a) for a in ("kind", "index", "lam", "u")) \
            or isinstance(value, np.ndarray):
        raise ValueError(f"`{name}` must be a SpecialPoint of `{curve_name}` (one of its "
                         f"special_points) or its index, got {type(value).__name__}.")
    values = np.asarray(curve.values, dtype=float)
    lam = float(value.lam)
    tol = 1e-9 * max(1.0, float(np.max(np.abs(values)))) if values.size else 0.0
    if not (values.size and 0 <= value.index < values.size
            and values.min() - tol <= lam <= values.max() + tol):
        span = f", from {values.min():.6g} to {values.max():.6g}" if values.size else ""
        raise ValueError(f"`{name}` ({value.kind} at {lam:.6g}, index {value.index}) does not "
                         f"lie on `{curve_name}` ({values.size} points{span}).")
    return value
