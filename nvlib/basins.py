"""Basins of attraction by point-to-point mapping on a grid of initial conditions.

Every initial condition of the grid is integrated (all at once, with
:func:`nvlib.ensemble.integrate_ensemble`) and labelled by the attractor it ends near --
not by a proxy such as the sign of x.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import MAX_GRID_POINTS, check_array, check_grid, check_int, check_real, check_work
from .ensemble import integrate_ensemble
from .results import Result

__all__ = ["basin_of_attraction", "Basin"]


@dataclass(frozen=True, repr=False)
class Basin(Result):
    """Result of :func:`basin_of_attraction`.

    Attributes
    ----------
    x, y : ndarray
        Grid axes (first and second state).
    labels : ndarray of int, shape (len(y), len(x))
        Index of the attractor reached; -1 unresolved (still far from every attractor),
        -2 escaped.
    attractors : ndarray, shape (n_attractors, n_states)
    fractions : ndarray
        Share of the grid in each basin.
    """

    x: np.ndarray
    y: np.ndarray
    labels: np.ndarray
    attractors: np.ndarray
    state_names: tuple
    dims: tuple = (0, 1)

    @property
    def fractions(self):
        return np.array([(self.labels == i).mean() for i in range(len(self.attractors))])

    @property
    def unresolved_fraction(self):
        return float((self.labels < 0).mean())

    def __repr__(self):
        fr = ", ".join(f"{f:.3f}" for f in self.fractions)
        return f"Basin({self.labels.shape[1]}x{self.labels.shape[0]} grid, fractions [{fr}])"

    def plot(self, ax=None, colors=None, **kwargs):
        """Colour map of the basins with the attractors marked; returns the list of artists
        (the image first, then the attractor markers).

        Black: escaped, white: unresolved; one colour per attractor (a default palette
        of ten, or ``colors``).
        """
        from matplotlib.colors import ListedColormap
        from .plotting import get_ax, plot_fixed_point
        ax = get_ax(ax)
        k = len(self.attractors)
        palette = list(colors) if colors is not None else [
            "#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc", "#fc9272", "#c7e9c0", "#fdd0a2",
            "#dadaeb", "#9e9ac8", "#d9d9d9"]
        if k > len(palette):
            raise ValueError(f"{k} attractors but only {len(palette)} colours; pass `colors`.")
        cmap = ListedColormap(["black", "white"] + palette[:k])
        dx = (self.x[-1] - self.x[0]) / (2 * max(self.x.size - 1, 1))
        dy = (self.y[-1] - self.y[0]) / (2 * max(self.y.size - 1, 1))
        img = ax.imshow(self.labels + 2, origin="lower", cmap=cmap, vmin=-0.5, vmax=k + 1.5,
                        extent=(self.x[0] - dx, self.x[-1] + dx, self.y[0] - dy, self.y[-1] + dy),
                        aspect="auto", interpolation="nearest", **kwargs)
        i, j = getattr(self, "dims", (0, 1))
        artists = [img]
        for a in self.attractors:
            artists += plot_fixed_point(a[i], a[j], True, ax=ax)
        ax.set_xlabel(self.state_names[0])
        ax.set_ylabel(self.state_names[1])
        return artists


def _final_states(args):
    system, states, t_span, dt = args
    res = integrate_ensemble(system, states, (0.0, t_span), dt)
    return res.final_state, res.escaped


def basin_of_attraction(system, xlim, ylim, attractors, *, n=(200, 200), t_span=100.0,
                        dt=0.05, tol=0.1, base_state=None, dims=(0, 1), executor=None,
                        n_chunks=8, progress=False):
    """Label a grid of initial conditions by the point attractor each one reaches.

    Parameters
    ----------
    system : System
        An autonomous system whose attractors are fixed points.
    xlim, ylim : (float, float)
        Ranges of the two gridded states.
    attractors : array_like, shape (n_attractors, n_states)
        The attractors (e.g. stable fixed points from :func:`nvlib.find_fixed_points`).
    n : int or (int, int)
        Grid points along x and y (each >= 2).
    t_span, dt : float
        Integration time and RK4 step.
    tol : float
        A final state within this Euclidean distance of an attractor is labelled with it.
    base_state : array_like, optional
        Values of the non-gridded states (systems with more than two states).
    dims : (int, int)
        Indices of the gridded states.
    executor : concurrent.futures.Executor-like, optional
        When given, the grid is split into ``n_chunks`` column blocks integrated as
        separate jobs (e.g. a ``ProcessPoolExecutor`` or a cluster client); the system must
        then be picklable, as every nvlib model is.
    progress : bool
        Progress bar over the chunks.

    Returns
    -------
    Basin
    """
    (x0, x1), (y0, y1), (nx, ny) = check_grid(xlim, ylim, n)
    att = check_array("attractors", attractors, ndim=2)
    if att.shape[1] != system.n_states:
        raise ValueError(f"each attractor needs {system.n_states} components, got {att.shape[1]}.")
    tol = check_real("tol", tol, 0, low_open=True)
    t_span = check_real("t_span", t_span, 0, low_open=True)
    dt = check_real("dt", dt, 0, low_open=True)
    n_chunks = check_int("n_chunks", n_chunks, 1, MAX_GRID_POINTS)
    check_work(nx * ny * t_span / dt, ("n", "t_span", "dt"))
    dims = tuple(int(d) for d in dims)
    if len(dims) != 2 or dims[0] == dims[1] or not all(0 <= d < system.n_states for d in dims):
        raise ValueError(f"`dims` must be two different state indices in 0..{system.n_states - 1}, "
                         f"got {dims}.")
    xs, ys = np.linspace(x0, x1, nx), np.linspace(y0, y1, ny)
    X, Y = np.meshgrid(xs, ys)
    base = np.zeros(system.n_states) if base_state is None else system.check_state(base_state, "base_state")
    states = np.repeat(base[:, None], X.size, axis=1)
    states[dims[0]] = X.ravel()
    states[dims[1]] = Y.ravel()
    from .sweeps import map_parameters
    chunks = np.array_split(np.arange(states.shape[1]), min(n_chunks, nx * ny) if (executor or progress) else 1)
    jobs = [(system, states[:, idx], t_span, dt) for idx in chunks]
    parts = map_parameters(_final_states, jobs, executor=executor, progress=progress,
                           desc="basin")
    final = np.concatenate([p[0] for p in parts], axis=1)
    escaped = np.concatenate([p[1] for p in parts])
    dist = np.linalg.norm(final[None, :, :] - att[:, :, None], axis=1)     # (k, N)
    labels = np.where(dist.min(axis=0) < tol, dist.argmin(axis=0), -1)
    labels[escaped] = -2
    return Basin(x=xs, y=ys, labels=labels.reshape(ny, nx), attractors=att,
                 state_names=(system.states[dims[0]], system.states[dims[1]]), dims=dims)
