"""Classify initial conditions by the periodic attractor of a map they settle on.

For a periodically forced oscillator the natural map is the stroboscopic (Poincaré) map
P: x(t0) -> x(t0 + T), T the forcing period.  A T-periodic response is a fixed point of P,
a sub-harmonic of period mT (order 1/m) a cycle of m points, and a chaotic or
quasi-periodic response is no cycle at all.  :func:`classify_attractors` iterates any
vectorised map over an ensemble of initial states, finds for every member the period of
the cycle it ends on, identifies members that reach the same cycle and labels them;
:func:`basin_of_forced` applies it to a grid of initial conditions of a forced planar
system and returns a basin of attraction (a :class:`~nvlib.basins.Basin`), for any mix of
periodic attractors -- not only the fixed points :func:`~nvlib.basins.basin_of_attraction`
handles.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import (check_attractor_options, check_array, check_grid, check_int, check_real,
                          check_work, fraction_true)
from .plotting import ATTRACTOR_COLORS as _EDGE
from .plotting import BASIN_COLORS as _COLORS
from .plotting import PERIOD_MARKERS as _MARKERS
from .basins import Basin
from .maps import StroboscopicMap
from .results import Result

__all__ = ["classify_attractors", "AttractorClassification", "Attractor", "basin_of_forced",
           "ForcedBasin", "ESCAPED", "APERIODIC"]

#: Label of members with no period <= max_period (chaotic, quasi-periodic or not settled).
APERIODIC = -1
#: Label of members that escaped (non-finite state, or left the integrator's box).
ESCAPED = -2



# ---------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class Attractor:
    """A periodic attractor of a map: the ``period`` points of its cycle.

    Attributes
    ----------
    period : int
        Number m of iterations of the map after which the cycle repeats (1: fixed point;
        for a stroboscopic map, a response of period m T, a sub-harmonic of order 1/m).
    points : ndarray, shape (m, n_states)
        The cycle in the order the map visits it, starting (canonical order) at the point
        with the smallest first state (ties broken by the next states).
    """

    period: int
    points: np.ndarray

    def distance(self, x):
        """Max-norm distance of state(s) ``x`` (shape (n,) or (n, N)) to the nearest point."""
        x = np.asarray(x, dtype=float)
        one = x.ndim == 1
        x = x[:, None] if one else x
        d = np.abs(self.points[:, :, None] - x[None, :, :]).max(axis=1).min(axis=0)
        return float(d[0]) if one else d

    def __repr__(self):
        first = ", ".join(f"{v:.4g}" for v in self.points[0])
        return f"Attractor(period={self.period}, first point ({first}))"


@dataclass(frozen=True, repr=False)
class AttractorClassification(Result):
    """Result of :func:`classify_attractors`.

    Attributes
    ----------
    labels : ndarray of int, shape (N,)
        Index into ``attractors`` of the attractor each member reached; -1 (``APERIODIC``)
        no period <= max_period was found (chaotic, quasi-periodic or not yet settled);
        -2 (``ESCAPED``) the state became non-finite (e.g. escaped in the integrator).
    attractors : tuple of Attractor
        Known attractors (those passed in, in their order) first, then the new ones
        sorted by period and by their first point.
    periods : ndarray of int, shape (N,)
        Period detected for each member (0 when none).
    x0 : ndarray, shape (n_states, N)
        The initial states.
    final_state : ndarray, shape (n_states, N)
        State of each member after the last iteration.
    n_known : int
        How many of ``attractors`` were given by the caller.
    success : bool
        True when every member reached a periodic attractor or escaped, and not all escaped.
    status : str
        ``"classified"``, ``"aperiodic members"`` or ``"all escaped"``.
    message : str
    """

    labels: np.ndarray
    attractors: tuple
    periods: np.ndarray
    x0: np.ndarray
    final_state: np.ndarray
    n_known: int
    success: bool
    status: str
    message: str

    @property
    def fractions(self):
        """Share of the members in each attractor's basin, shape (n_attractors,)."""
        return np.array([fraction_true(self.labels == i) for i in range(len(self.attractors))])

    @property
    def aperiodic_fraction(self):
        """Share of members labelled -1."""
        return fraction_true(self.labels == APERIODIC)

    @property
    def escaped_fraction(self):
        """Share of members labelled -2."""
        return fraction_true(self.labels == ESCAPED)

    def __repr__(self):
        per = ", ".join(str(a.period) for a in self.attractors)
        fr = ", ".join(f"{f:.3f}" for f in self.fractions)
        return (f"AttractorClassification({self.labels.size} members, {len(self.attractors)} "
                f"attractors (periods [{per}]), fractions [{fr}], "
                f"aperiodic {self.aperiodic_fraction:.3f}, escaped {self.escaped_fraction:.3f})")

    def plot(self, ax=None, dims=(0, 1), state_names=None, size=6):
        """Initial states coloured by label, with the attractors' points marked.

        Period-m points share a marker (o: 1, s: 2, ^: 3, D: 4, ...); aperiodic members
        are grey, escaped ones black.  Returns the list of artists.
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        i, j = dims
        c = [_color(k) if k >= 0 else ("black" if k == ESCAPED else "0.7")
             for k in self.labels]
        artists = [ax.scatter(self.x0[i], self.x0[j], c=c, s=size, marker="s",
                              linewidths=0)]
        artists += _mark_attractors(ax, self.attractors, dims)
        if state_names is not None:
            ax.set_xlabel(state_names[0])
            ax.set_ylabel(state_names[1])
        return artists


@dataclass(frozen=True, repr=False)
class ForcedBasin(Basin):
    """Result of :func:`basin_of_forced`: a :class:`~nvlib.basins.Basin` of periodic attractors.

    Attributes
    ----------
    x, y : ndarray
        Grid axes (the two gridded states).
    labels : ndarray of int, shape (len(y), len(x))
        Attractor index; -1 aperiodic/unsettled, -2 escaped (as in ``Basin``).
    attractors : ndarray, shape (n_attractors, n_states)
        The first (canonical) point of each attractor, as ``Basin.attractors``.
    state_names : tuple of str
    periods : ndarray of int, shape (n_attractors,)
        Period of each attractor in map iterations (forcing periods).
    attractor_points : tuple of ndarray
        All m points of each attractor, shape (m, n_states).
    dims : (int, int)
        Indices of the gridded states.
    period : float
        Period of the stroboscopic map in s.
    classification : AttractorClassification
        The per-member result (flattened grid, row-major in y).
    """

    periods: np.ndarray = None
    attractor_points: tuple = ()
    dims: tuple = (0, 1)
    period: float = None
    classification: AttractorClassification = None

    @property
    def success(self):
        return self.classification.success

    @property
    def status(self):
        return self.classification.status

    @property
    def message(self):
        return self.classification.message

    def __repr__(self):
        fr = ", ".join(f"{f:.3f}" for f in self.fractions)
        per = ", ".join(str(int(p)) for p in self.periods)
        return (f"ForcedBasin({self.labels.shape[1]}x{self.labels.shape[0]} grid, periods [{per}], "
                f"fractions [{fr}], unresolved {self.unresolved_fraction:.3f})")

    def plot(self, ax=None, colors=None, **kwargs):
        """Colour map of the basins with every point of every attractor marked.

        One colour per attractor (white: aperiodic or unsettled, black: escaped); the m
        points of a period-m attractor share one marker (o: 1, s: 2, ^: 3, D: 4, ...), drawn
        in a darker shade of the basin's colour.  Returns ``[image, *marker lines]``.
        """
        from matplotlib.colors import ListedColormap
        from .plotting import get_ax
        ax = get_ax(ax)
        k = len(self.attractor_points)
        basin_colors = [(colors[i % len(colors)] if colors else _color(i)) for i in range(k)]
        cmap = ListedColormap(["black", "white"] + basin_colors)
        img = ax.imshow(self.labels + 2, origin="lower", cmap=cmap, vmin=-0.5, vmax=k + 1.5,
                        extent=_extent(self.x, self.y), aspect="auto",
                        interpolation="nearest", **kwargs)
        atts = [Attractor(int(p), pts) for p, pts in zip(self.periods, self.attractor_points)]
        artists = [img] + _mark_attractors(ax, atts, self.dims)
        ax.set_xlabel(self.state_names[0])
        ax.set_ylabel(self.state_names[1])
        return artists


def _color(i):
    return _COLORS[i % len(_COLORS)]


def _extent(x, y):
    """imshow extent with the grid points at the pixel centres."""
    hx = 0.5 * (x[-1] - x[0]) / max(x.size - 1, 1)
    hy = 0.5 * (y[-1] - y[0]) / max(y.size - 1, 1)
    return (x[0] - hx, x[-1] + hx, y[0] - hy, y[-1] + hy)


def _mark_attractors(ax, attractors, dims):
    i, j = dims
    artists = []
    for k, att in enumerate(attractors):
        marker = _MARKERS[(att.period - 1) % len(_MARKERS)]
        artists += ax.plot(att.points[:, i], att.points[:, j], linestyle="none", marker=marker,
                           markersize=7, color=_EDGE[k % len(_EDGE)], markeredgecolor="k",
                           zorder=5, label=f"attractor {k} (period {att.period})")
    return artists


# ---------------------------------------------------------------------------------------
# Core: period detection and identification on a record of iterates
# ---------------------------------------------------------------------------------------
def _canonical(points):
    """Rotate a cycle (m, n) to start at its lexicographically smallest point."""
    order = np.lexsort(points.T[::-1])
    return np.roll(points, -int(order[0]), axis=0)


def _as_known(attractors, n):
    if attractors is None:
        return []
    if isinstance(attractors, AttractorClassification):
        attractors = attractors.attractors
    out = []
    for k, a in enumerate(attractors):
        if isinstance(a, Attractor):
            pts = np.asarray(a.points, dtype=float)
        else:
            pts = check_array(f"attractors[{k}]", a, ndim=(1, 2))
            pts = pts[None, :] if pts.ndim == 1 else pts
        if pts.ndim != 2 or pts.shape[1] != n:
            raise ValueError(f"`attractors[{k}]` must have shape (m, {n}) or ({n},) "
                             f"(points of an m-cycle of {n} states), got {pts.shape}.")
        if not np.all(np.isfinite(pts)):
            raise ValueError(f"All values of `attractors[{k}]` must be finite.")
        out.append(Attractor(period=pts.shape[0], points=_canonical(pts)))
    return out




def _classify_record(record, escaped, x0, known, max_period, tol, merge_tol):
    """Labels from a record of iterates, shape (n_record, n, N)."""
    n_rec, n, N = record.shape
    escaped = escaped | ~np.all(np.isfinite(record), axis=(0, 1))
    periods = np.zeros(N, dtype=int)
    residual = np.full(N, np.inf)
    todo = ~escaped
    for m in range(1, max_period + 1):
        if not todo.any():
            break
        cols = np.flatnonzero(todo)
        dev = np.abs(record[m:, :, cols] - record[:-m, :, cols]).max(axis=(0, 1))
        hit = dev < tol
        periods[cols[hit]] = m
        residual[cols[hit]] = dev[hit]
        todo[cols[hit]] = False
    # A member still spiralling into a fixed point with a multiplier near -1 (or near a
    # cube root of unity ...) passes the test for m = 2 (3 ...) before it passes m = 1:
    # reduce m to its smallest divisor d under which the m points repeat within merge_tol.
    for m in range(2, max_period + 1):
        cols = np.flatnonzero(periods == m)
        if not cols.size:
            continue
        last = record[n_rec - m:, :, cols]
        for d in (d for d in range(1, m) if m % d == 0):
            spread = np.abs(last[d:] - last[:-d]).max(axis=(0, 1))
            low = spread < merge_tol
            periods[cols[low]] = d
            cols, last = cols[~low], last[:, :, ~low]
            if not cols.size:
                break

    labels = np.full(N, APERIODIC, dtype=int)
    labels[escaped] = ESCAPED
    attractors = list(known)
    # members against the known attractors first
    for k, att in enumerate(known):
        cols = np.flatnonzero((periods == att.period) & (labels == APERIODIC))
        if cols.size:
            d = att.distance(record[-1][:, cols])
            labels[cols[d < merge_tol]] = k
    # then group the remaining periodic members, one representative at a time
    found = []
    for m in range(1, max_period + 1):
        cols = np.flatnonzero((periods == m) & (labels == APERIODIC))
        while cols.size:
            rep = cols[np.argmin(residual[cols])]          # the best-converged member
            pts = _canonical(record[n_rec - m:, :, rep].copy())
            att = Attractor(period=m, points=pts)
            d = att.distance(record[-1][:, cols])
            members = cols[d < merge_tol]
            if members.size == 0:                         # cannot happen for rep itself
                members = np.array([rep])
            found.append((att, members))
            labels[members] = -10 - len(found)            # provisional, unique
            cols = np.setdiff1d(cols, members, assume_unique=True)
    # deterministic numbering of the new attractors: by period, then by first point
    order = sorted(range(len(found)), key=lambda i: (found[i][0].period,
                                                     tuple(found[i][0].points[0])))
    for new_index, i in enumerate(order):
        att, members = found[i]
        labels[members] = len(known) + new_index
        attractors.append(att)

    success, status, message = _summary(labels, attractors, len(known), max_period)
    return AttractorClassification(labels=labels, attractors=tuple(attractors),
                                   periods=periods, x0=x0, final_state=record[-1].copy(),
                                   n_known=len(known), success=success, status=status,
                                   message=message)


def _summary(labels, attractors, n_known, max_period, extra=""):
    """(success, status, message) of a classification from its labels."""
    N = labels.size
    n_aper = int((labels == APERIODIC).sum())
    n_esc = int((labels == ESCAPED).sum())
    periods_found = ", ".join(str(a.period) for a in attractors[n_known:]) or "none"
    if n_esc == N:
        status, success = "all escaped", False
    elif n_aper:
        status, success = "aperiodic members", False
    else:
        status, success = "classified", True
    message = (f"{len(attractors)} attractor(s) ({n_known} given, new of period "
               f"{periods_found}); {n_aper} of {N} members show no period <= {max_period} "
               f"(chaotic, quasi-periodic or not yet settled); {n_esc} escaped{extra}.")
    return success, status, message


# ---------------------------------------------------------------------------------------
# Public functions
# ---------------------------------------------------------------------------------------
def classify_attractors(step, X0, *, n_transient=100, n_record=32, max_period=8, tol=1e-6,
                        merge_tol=1e-4, attractors=None):
    """Label each initial state by the periodic attractor of the map ``step`` it reaches.

    Every member is iterated ``n_transient`` times, then ``n_record`` more iterates
    x_0 ... x_{R-1} are recorded.  Its period is the smallest m <= ``max_period`` with

    .. math:: \\max_{0 \\le k < R - m} \\lVert x_{k+m} - x_k \\rVert_\\infty < \\mathrm{tol},

    and its attractor is the cycle of its last m recorded points.  Members whose final
    point lies within ``merge_tol`` (max-norm) of a point of the same-period cycle of
    another member share that attractor.

    Parameters
    ----------
    step : callable
        ``step(X) -> X_next`` for an array of states of shape (n, N), returning the same
        shape (an array or a sequence of n rows): any nvlib map, e.g. a
        :class:`~nvlib.maps.StroboscopicMap` (per-member parameters:
        ``lambda X: P.image(X, params={"gamma": values})``), or a plain function.  It is
        always called with all N members in their order (so per-member parameters stay
        aligned).  A non-finite image marks a member as escaped; from then on it is fed
        its (finite) initial state and its image is ignored.
    X0 : array_like, shape (n, N)
        Initial states, one column per member (finite).
    n_transient : int
        Iterations discarded (>= 0).  A periodic attractor with Floquet multiplier of
        modulus rho is reached to within tol after about log(tol)/log(rho) iterations.
    n_record : int
        Iterations recorded (> max_period; 2 max_period or more is advisable).
    max_period : int
        Largest period looked for (>= 1).
    tol : float
        Absolute tolerance of the periodicity test, in the units of the states.
    merge_tol : float
        Distance below which two cycles are the same attractor (> 0, larger than tol).
    attractors : sequence, optional
        Known attractors to match against, each an :class:`Attractor`, an array (m, n)
        of the m points of an m-cycle, or an array (n,) of a fixed point; they keep labels
        0, 1, ... in the given order.  An :class:`AttractorClassification` may be passed to
        reuse its attractors (consistent labels across parameter values or grids).

    Returns
    -------
    AttractorClassification

    Raises
    ------
    ValueError
        For a malformed ``X0`` (not 2-D, empty, NaN), a bad option, or a ``step`` that
        returns an array of the wrong shape.

    Notes
    -----
    This is the point-to-point mapping of global analysis, with the attractors found
    rather than given: Hsu (1987), *Cell-to-Cell Mapping* (its point-mapping
    background), and Nayfeh & Balachandran (1995), *Applied Nonlinear Dynamics* (basins of
    attraction of coexisting periodic solutions of forced oscillators).  A period-m cycle of the
    stroboscopic map is a sub-harmonic response of period m T.  Members near a basin
    boundary follow the stable manifold of a saddle cycle for long and may remain
    unsettled (-1) after ``n_transient`` iterations.

    Examples
    --------
    >>> step = lambda X: np.array([0.5 * X[0] + 1.0, -X[1]])   # a fixed point and 2-cycles
    >>> res = classify_attractors(step, [[0.0, 0.0], [0.0, 1.0]], n_transient=60)
    >>> [a.period for a in res.attractors], res.labels.tolist()
    ([1, 2], [0, 1])
    """
    if not callable(step):
        raise ValueError(f"`step` must be callable as step(X) -> X_next, got {step!r}.")
    x0 = check_array("X0", X0, ndim=2)
    n, N = x0.shape
    n_transient, n_record, max_period, tol, merge_tol = check_attractor_options(
        n_transient, n_record, max_period, tol, merge_tol)
    check_work((n_transient + n_record) * N, ("n_transient", "n_record", "X0"),
               what="map applications")
    known = _as_known(attractors, n)

    X = x0.copy()
    escaped = np.zeros(N, dtype=bool)

    def advance(X):
        # ``step`` always sees all N members, in order (a step with per-member parameters
        # stays aligned); escaped members are fed their finite initial state instead of
        # NaN and their images are discarded
        if escaped.any():
            X = np.where(escaped, x0, X)
        with np.errstate(all="ignore"):
            Y = _image(step, X)
        Y[:, escaped] = np.nan
        bad = ~np.all(np.isfinite(Y), axis=0)
        escaped[bad] = True
        Y[:, bad] = np.nan
        return Y

    for _ in range(n_transient):
        X = advance(X)
    record = np.empty((n_record, n, N))
    record[0] = X
    for k in range(1, n_record):
        X = advance(X)
        record[k] = X
    return _classify_record(record, escaped, x0, known, max_period, tol, merge_tol)


def _image(step, X):
    Y = np.asarray(step(X), dtype=float)
    if Y.shape != X.shape:
        raise ValueError(f"`step` must return an array of the shape of its input {X.shape}, "
                         f"got {Y.shape}.")
    return Y


def _settle(smap, cls, states, n_transient, n_record, max_transient, max_period, tol,
            merge_tol):
    """Run the unsettled (aperiodic) members on in rounds and classify them again."""
    import dataclasses
    chunk = max(n_transient, 40)
    limit = (5 * chunk if max_transient is None
             else check_int("max_transient", max_transient, n_transient))
    done = n_transient + n_record - 1
    labels, periods = cls.labels.copy(), cls.periods.copy()
    final, attractors = cls.final_state.copy(), cls.attractors
    rounds = 0
    while (labels == APERIODIC).any() and done + chunk + n_record - 1 <= limit + n_record - 1:
        cols = np.flatnonzero(labels == APERIODIC)
        orbit = smap.iterate(final[:, cols], n_record - 1, n_transient=chunk)
        more = _classify_record(np.moveaxis(orbit.x, 0, 1), orbit.escaped.copy(),
                                states[:, cols], attractors, max_period, tol, merge_tol)
        labels[cols], periods[cols] = more.labels, more.periods
        final[:, cols], attractors = more.final_state, more.attractors
        done += chunk + n_record - 1
        rounds += 1
        if (more.labels != APERIODIC).sum() < 0.01 * cols.size:
            break                      # (nearly) none settled: chaotic or quasi-periodic
    if not rounds:
        return cls
    extra = (f"; unsettled members were run on to {done} periods "
             f"(max_transient = {limit})")
    success, status, message = _summary(labels, attractors, cls.n_known, max_period, extra)
    return dataclasses.replace(cls, labels=labels, periods=periods, final_state=final,
                               attractors=attractors, success=success, status=status,
                               message=message)


def basin_of_forced(system, xlim, ylim, *, n=(100, 100), n_transient=100, n_record=32,
                    steps_per_period=100, max_period=8, tol=1e-6, merge_tol=1e-4,
                    attractors=None, base_state=None, dims=(0, 1), period=None, t0=0.0,
                    max_amplitude=1e6, max_transient=None, capture_tol=None):
    """Basins of the periodic attractors of a forced system on a grid of initial conditions.

    Every grid point is a member of an ensemble iterated by the stroboscopic map
    :class:`~nvlib.maps.StroboscopicMap` (RK4 at dt = T / ``steps_per_period``): first
    ``n_transient`` silent periods, then ``n_record`` iterates, one per period.  The record is classified
    as in :func:`classify_attractors`.

    Parameters
    ----------
    system : System
        A periodically forced system (or any system with ``period`` given), whose rule
        accepts states of shape (n_states, N).
    xlim, ylim : (float, float)
        Ranges of the two gridded states (increasing).
    n : int or (int, int)
        Grid points along x and y (each >= 2).
    n_transient, n_record, max_period, tol, merge_tol, attractors
        As in :func:`classify_attractors` (iterations are forcing periods).
    steps_per_period : int
        RK4 steps per period (a whole number >= 4, as for :class:`~nvlib.maps.StroboscopicMap`).
    base_state : array_like, optional
        Values of the non-gridded states (systems with more than two states).
    dims : (int, int)
        Indices of the gridded states.
    period : float, optional
        Map period in s (default the forcing period; required for autonomous systems,
        e.g. 2 pi to use the unforced oscillator as a map).
    t0 : float
        Phase of the stroboscopic section in s.
    max_amplitude : float
        Members leaving ``abs(x_i) <= max_amplitude`` are escaped (-2).
    max_transient : int, optional
        Members that have not settled after ``n_transient`` periods (weak damping, a
        point near the basin boundary, a short ``n_transient``) are run on, in rounds of
        ``max(n_transient, 40)`` periods, and classified again against the attractors
        already found, until they settle or ``max_transient`` periods in all have passed
        (default ``5 * max(n_transient, 40)``; ``max_transient=n_transient`` turns this off),
        or until a round settles fewer than 1 % of them (members on a chaotic or
        quasi-periodic attractor never settle).  Only the unsettled members are integrated
        further; the message says how far.
    capture_tol : float, optional
        Early capture (the fast path, off by default): the attractors are first found on a
        coarse sub-grid (about 1000 points, the full method); then the whole grid is
        integrated in rounds of 4 periods and a member is labelled and retired as soon as
        its last two section points both lie within ``capture_tol`` (max-norm) of a point
        of a known attractor -- well inside the attractor's immediate basin for a small
        tolerance, so it can only converge there.  Members not captured within
        ``n_transient + n_record`` periods (near a boundary, on a chaotic attractor, or on
        an attractor the sub-grid missed) are then classified by the full method.  A member
        typically needs 20-40 periods instead of ``n_transient + n_record``: a 300 x 300
        basin of the two-well Duffing oscillator takes about a quarter of the time.
        ``final_state`` of a captured member is its state when captured.

    Returns
    -------
    ForcedBasin
        A :class:`~nvlib.basins.Basin` (labels grid of shape (len(y), len(x)), axes,
        first points of the attractors) with ``periods``, ``attractor_points`` and the
        full ``classification``.

    Notes
    -----
    Coexisting periodic attractors of the forced Duffing oscillator and their basins:
    Nayfeh & Balachandran (1995), *Applied Nonlinear Dynamics*; the grid-of-points
    (point-to-point) approach is the reference Hsu (1987) compares cell mapping with.
    Cost: (n_transient + n_record) x steps_per_period RK4 steps of the whole grid.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)        # unforced: period given
    >>> b = basin_of_forced(duff, (-2, 2), (-2, 2), n=10, n_transient=30, n_record=4,
    ...                     max_period=2, period=2 * np.pi, steps_per_period=50)
    >>> b.periods.tolist(), b.fractions.tolist()
    ([1, 1], [0.5, 0.5])
    """
    smap = StroboscopicMap(system, steps_per_period, t0, period=period,
                           max_amplitude=max_amplitude)
    T = smap.map_period
    (x0, x1), (y0, y1), (nx, ny) = check_grid(xlim, ylim, n)
    n_transient, n_record, max_period, tol, merge_tol = check_attractor_options(
        n_transient, n_record, max_period, tol, merge_tol)
    check_work(nx * ny * (n_transient + n_record) * smap.steps_per_period,
               ("n", "n_transient", "n_record", "steps_per_period"))
    dims = tuple(system.state_index(d) for d in dims)
    if len(dims) != 2 or dims[0] == dims[1]:
        raise ValueError(f"`dims` must name two different states, got {dims}.")
    known = _as_known(attractors, system.n_states)

    xs, ys = np.linspace(x0, x1, nx), np.linspace(y0, y1, ny)
    X, Y = np.meshgrid(xs, ys)
    base = (np.zeros(system.n_states) if base_state is None
            else system.check_state(base_state, "base_state"))
    states = np.repeat(base[:, None], X.size, axis=1)
    states[dims[0]] = X.ravel()
    states[dims[1]] = Y.ravel()

    if capture_tol is not None:
        capture_tol = check_real("capture_tol", capture_tol, 0, low_open=True)
        cls = _captured_classification(smap, states, (nx, ny), known, n_transient, n_record,
                                       max_transient, max_period, tol, merge_tol, capture_tol)
        return _forced_basin(system, cls, xs, ys, nx, ny, dims, T)

    # n_transient silent periods, then n_record iterates sampled once per period (one
    # ensemble integration each); members that escape come back as NaN
    orbit = smap.iterate(states, n_record - 1, n_transient=n_transient)
    record = np.moveaxis(orbit.x, 0, 1)                    # (n_record, n, members)
    cls = _classify_record(record, orbit.escaped.copy(), states, known, max_period, tol,
                           merge_tol)
    cls = _settle(smap, cls, states, n_transient, n_record, max_transient, max_period, tol,
                  merge_tol)
    return _forced_basin(system, cls, xs, ys, nx, ny, dims, T)


def _forced_basin(system, cls, xs, ys, nx, ny, dims, T):
    att = cls.attractors
    first = (np.array([a.points[0] for a in att]) if att
             else np.empty((0, system.n_states)))
    return ForcedBasin(x=xs, y=ys, labels=cls.labels.reshape(ny, nx), attractors=first,
                       state_names=(system.states[dims[0]], system.states[dims[1]]),
                       periods=np.array([a.period for a in att], dtype=int),
                       attractor_points=tuple(a.points for a in att), dims=dims, period=T,
                       classification=cls)


def _captured_classification(smap, states, shape, known, n_transient, n_record, max_transient,
                             max_period, tol, merge_tol, capture_tol, rounds_of=4):
    """The fast path of :func:`basin_of_forced`: attractors from a coarse sub-grid, then
    early capture of the members of the whole grid, the rest by the full method."""
    import dataclasses
    nx, ny = shape
    n, N = states.shape
    # 1. the attractors, from a sub-grid of about 1000 points (full method)
    stride = max(1, int(round(math.sqrt(N / 1000.0))))
    sub = np.arange(N).reshape(ny, nx)[::stride, ::stride].ravel()
    orbit = smap.iterate(states[:, sub], n_record - 1, n_transient=n_transient)
    coarse = _classify_record(np.moveaxis(orbit.x, 0, 1), orbit.escaped.copy(), states[:, sub],
                              known, max_period, tol, merge_tol)
    coarse = _settle(smap, coarse, states[:, sub], n_transient, n_record, max_transient,
                     max_period, tol, merge_tol)
    attractors = list(coarse.attractors)
    # 2. early capture on the whole grid
    labels = np.full(N, APERIODIC, dtype=int)
    periods = np.zeros(N, dtype=int)
    final = states.copy()
    alive = np.arange(N)
    X = states.copy()
    budget = n_transient + n_record
    done = 0
    while alive.size and done < budget:
        m = min(rounds_of, budget - done)
        orb = smap.iterate(X, 1, n_transient=m - 1) if m > 1 else None
        if orb is None:
            nxt = smap.iterate(X, 1)
            prev, last, esc = nxt.x[:, 0], nxt.x[:, 1], nxt.escaped
        else:
            prev, last, esc = orb.x[:, 0], orb.x[:, 1], orb.escaped
        done += m
        hit = np.zeros(alive.size, dtype=bool)
        labels[alive[esc]] = ESCAPED
        final[:, alive[esc]] = np.nan
        for k, att in enumerate(attractors):
            cand = np.flatnonzero(~hit & ~esc)
            if not cand.size:
                break
            near = ((att.distance(last[:, cand]) < capture_tol)
                    & (att.distance(prev[:, cand]) < capture_tol))
            cols = cand[near]
            labels[alive[cols]] = k
            periods[alive[cols]] = att.period
            final[:, alive[cols]] = last[:, cols]
            hit[cols] = True
        keep = ~hit & ~esc
        alive, X = alive[keep], last[:, keep]
    n_captured = int(N - alive.size)
    # 3. the rest: the full method from where they are, against the attractors known
    if alive.size:
        orbit = smap.iterate(X, n_record - 1)
        rest = _classify_record(np.moveaxis(orbit.x, 0, 1), orbit.escaped.copy(),
                                states[:, alive], attractors, max_period, tol, merge_tol)
        rest = _settle(smap, rest, states[:, alive], n_transient, n_record, max_transient,
                       max_period, tol, merge_tol)
        labels[alive], periods[alive] = rest.labels, rest.periods
        final[:, alive] = rest.final_state
        attractors = list(rest.attractors)
    # deterministic numbering of the attractors not given: by period, then first point
    n_known = len(known)
    new = sorted(range(n_known, len(attractors)),
                 key=lambda i: (attractors[i].period, tuple(attractors[i].points[0])))
    remap = np.arange(len(attractors))
    remap[new] = np.arange(n_known, len(attractors))
    ok = labels >= 0
    labels[ok] = remap[labels[ok]]
    attractors = attractors[:n_known] + [attractors[i] for i in new]
    extra = (f"; early capture (capture_tol = {capture_tol:g}): {n_captured} of {N} members "
             f"captured, the rest classified in full")
    success, status, message = _summary(labels, attractors, n_known, max_period, extra)
    return AttractorClassification(labels=labels, attractors=tuple(attractors), periods=periods,
                                   x0=states, final_state=final, n_known=n_known,
                                   success=success, status=status, message=message)
