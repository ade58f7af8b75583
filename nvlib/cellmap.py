"""Hsu's simple cell-to-cell mapping: global analysis of a planar map on a grid of cells.

The region of the plane is divided into n_x x n_y rectangular cells; everything outside
is one more cell, the *sink*.  Each cell is represented by its centre, mapped **once** by
the point map (for a forced oscillator, one period of the stroboscopic map), and the cell
containing the image becomes the cell's image.  The result is a map of a finite set into
itself -- a functional graph -- whose structure is found exactly in linear time:

* every cell sequence ends in a cycle of cells, a *periodic group* (Hsu's P-K solution,
  K its period); the sink maps to itself and is a period-1 group of its own;
* the *domain of attraction* of a group is the set of cells whose sequence ends in it,
  and the number of steps a cell needs to get there is recorded;
* *boundary cells* have a neighbour in another domain: the cell picture of the basin
  boundaries.

One map evaluation per cell, instead of a long trajectory per grid point, makes cell
mapping cheap; the price is the discretisation: a group approximates an attractor to
about a cell, and cells near basin boundaries may be misassigned.  :meth:`CellMapping.compare`
measures the agreement with a point-to-point basin of the same grid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_grid, check_real
from .plotting import ATTRACTOR_COLORS as _EDGE
from .plotting import BASIN_COLORS as _COLORS
from .plotting import PERIOD_MARKERS as _MARKERS
from .results import Result

__all__ = ["simple_cell_mapping", "CellMapping", "PeriodicGroup", "CellBasinComparison",
           "SINK"]

#: Image index and domain label of the sink cell (everything outside the region).
SINK = -1



@dataclass(frozen=True, repr=False)
class PeriodicGroup:
    """A cycle of cells (Hsu's P-K solution) of a simple cell mapping.

    Attributes
    ----------
    cells : ndarray of int, shape (K,)
        Flat cell indices z = i_y * n_x + i_x in the order the mapping visits them,
        starting at the smallest index.
    period : int
        K, the number of cells in the cycle.
    centres : ndarray, shape (K, 2)
        Centres of those cells in the plane.
    """

    cells: np.ndarray
    period: int
    centres: np.ndarray

    def __repr__(self):
        c = self.centres.mean(axis=0)
        return f"PeriodicGroup(period={self.period}, around ({c[0]:.4g}, {c[1]:.4g}))"


@dataclass(frozen=True, repr=False)
class CellBasinComparison(Result):
    """Result of :meth:`CellMapping.compare`.

    Attributes
    ----------
    agreement : float
        Fraction of cells whose cell-mapping label equals the point-mapping label.
    mismatch : ndarray of bool, shape (n_y, n_x)
        Cells where they differ.
    group_to_attractor : tuple of int
        The basin attractor matched to each periodic group (-1: none within
        ``match_tol``, e.g. a group on an unstable cycle).
    boundary_share : float
        Fraction of the mismatched cells that lie on a basin boundary of the cell mapping
        (a neighbour with another predicted label; groups matched to the same attractor
        count as one basin); 1.0 when no cell differs.
    predicted : ndarray of int, shape (n_y, n_x)
        The cell-mapping labels translated into the basin's labels (-2 for the sink's
        domain, which corresponds to escaped points; -3 for unmatched groups).
    """

    agreement: float
    mismatch: np.ndarray
    group_to_attractor: tuple
    boundary_share: float
    predicted: np.ndarray

    @property
    def n_mismatch(self):
        return int(self.mismatch.sum())

    def __repr__(self):
        return (f"CellBasinComparison(agreement {self.agreement:.4f}, {self.n_mismatch} "
                f"mismatched cells, {self.boundary_share:.0%} of them boundary cells)")

    def plot(self, ax=None, color="tab:red", **kwargs):
        """The mismatched cells (``color``) on the cell grid, in cell indices (i_x, i_y);
        returns ``[image]``."""
        from matplotlib.colors import ListedColormap
        from .plotting import get_ax
        ax = get_ax(ax)
        img = ax.imshow(self.mismatch.astype(float), origin="lower",
                        cmap=ListedColormap(["white", color]), vmin=0.0, vmax=1.0,
                        aspect="auto", interpolation="nearest", **kwargs)
        ax.set_xlabel("cell $i_x$")
        ax.set_ylabel("cell $i_y$")
        ax.set_title(f"agreement {self.agreement:.1%}", fontsize="small")
        return [img]


@dataclass(frozen=True, repr=False)
class CellMapping(Result):
    """Result of :func:`simple_cell_mapping`.

    Cells are numbered z = i_y * n_x + i_x (i_x along the first gridded state), so a
    flat per-cell array reshaped to (n_y, n_x) is an image with y along the rows, as the
    ``labels`` of :class:`~nvlib.basins.Basin`.

    Attributes
    ----------
    x_edges, y_edges : ndarray, shapes (n_x + 1,), (n_y + 1,)
        Cell edges.
    image : ndarray of int, shape (n_x n_y,)
        Image cell of every cell; -1 (``SINK``) when the image point left the region (or
        was not finite).
    groups : tuple of PeriodicGroup
        The periodic groups inside the region, in the order they were found (scanning
        cells by index).  The sink, a period-1 group of its own, is not listed: its domain
        has label -1.
    domain : ndarray of int, shape (n_y, n_x)
        Index into ``groups`` of the group each cell's sequence ends in; -1 for the sink.
    steps_to_group : ndarray of int, shape (n_y, n_x)
        Number of mappings a cell needs to reach its group (0 for the group's own cells;
        1 for a cell mapped straight out of the region).
    boundary : ndarray of bool, shape (n_y, n_x)
        Cells with at least one neighbour (``connectivity`` 4: edge neighbours, 8: also
        diagonal) in another domain.
    connectivity : int
    state_names : tuple of str
    dims : (int, int)
        The gridded states of the mapped state vector.
    """

    x_edges: np.ndarray
    y_edges: np.ndarray
    image: np.ndarray
    groups: tuple
    domain: np.ndarray
    steps_to_group: np.ndarray
    boundary: np.ndarray
    connectivity: int
    state_names: tuple
    dims: tuple

    # -- geometry ------------------------------------------------------------------------
    @property
    def shape(self):
        """(n_y, n_x)."""
        return self.domain.shape

    @property
    def n_cells(self):
        return self.domain.size

    @property
    def x(self):
        """Cell centres along the first gridded state."""
        return 0.5 * (self.x_edges[:-1] + self.x_edges[1:])

    @property
    def y(self):
        """Cell centres along the second gridded state."""
        return 0.5 * (self.y_edges[:-1] + self.y_edges[1:])

    @property
    def cell_size(self):
        """(dx, dy)."""
        return (float(self.x_edges[1] - self.x_edges[0]), float(self.y_edges[1] - self.y_edges[0]))

    def centres(self, cells):
        """Centres (K, 2) of flat cell indices."""
        cells = np.asarray(cells, dtype=int)
        ny, nx = self.shape
        return np.column_stack([self.x[cells % nx], self.y[cells // nx]])

    def cell_of(self, x, y):
        """Flat index of the cell containing the point (x, y), or -1 (sink) outside."""
        ny, nx = self.shape
        ix = _locate(np.atleast_1d(np.asarray(x, dtype=float)), self.x_edges)
        iy = _locate(np.atleast_1d(np.asarray(y, dtype=float)), self.y_edges)
        z = np.where((ix >= 0) & (iy >= 0), iy * nx + ix, SINK)
        return int(z[0]) if np.ndim(x) == 0 and np.ndim(y) == 0 else z

    # -- summary -------------------------------------------------------------------------
    @property
    def periods(self):
        """Period of each group, shape (n_groups,)."""
        return np.array([g.period for g in self.groups], dtype=int)

    @property
    def fractions(self):
        """Share of the cells in each group's domain, shape (n_groups,)."""
        return np.array([(self.domain == k).mean() for k in range(len(self.groups))])

    @property
    def sink_fraction(self):
        """Share of the cells in the sink's domain."""
        return float((self.domain == SINK).mean())

    def __repr__(self):
        per = ", ".join(str(g.period) for g in self.groups)
        return (f"CellMapping({self.shape[1]}x{self.shape[0]} cells, {len(self.groups)} "
                f"periodic groups (periods [{per}]), sink domain {self.sink_fraction:.3f}, "
                f"boundary {self.boundary.mean():.3f})")

    # -- plotting ------------------------------------------------------------------------
    def plot(self, ax=None, colors=None, boundary_color="0.15", show_groups=True, **kwargs):
        """Domains of attraction coloured, periodic cells marked, boundary cells dark.

        The sink's domain is white.  The cells of a period-K group share a marker
        (o: 1, s: 2, ^: 3, D: 4, ...).  Returns ``[domain image, boundary image, *markers]``.
        """
        from matplotlib.colors import ListedColormap, to_rgba
        from .plotting import get_ax
        ax = get_ax(ax)
        k = len(self.groups)
        cols = [(colors[i % len(colors)] if colors else _COLORS[i % len(_COLORS)])
                for i in range(k)]
        cmap = ListedColormap(["white"] + cols)
        extent = (self.x_edges[0], self.x_edges[-1], self.y_edges[0], self.y_edges[-1])
        img = ax.imshow(self.domain + 1, origin="lower", cmap=cmap, vmin=-0.5, vmax=k + 0.5,
                        extent=extent, aspect="auto", interpolation="nearest", **kwargs)
        overlay = np.zeros(self.shape + (4,))
        overlay[self.boundary] = to_rgba(boundary_color)
        bimg = ax.imshow(overlay, origin="lower", extent=extent, aspect="auto",
                         interpolation="nearest")
        artists = [img, bimg]
        if show_groups:
            for i, g in enumerate(self.groups):
                artists += ax.plot(g.centres[:, 0], g.centres[:, 1], linestyle="none",
                                   marker=_MARKERS[(g.period - 1) % len(_MARKERS)],
                                   markersize=5, color=_EDGE[i % len(_EDGE)],
                                   markeredgecolor="k", zorder=5,
                                   label=f"group {i} (P-{g.period})")
        ax.set_xlabel(self.state_names[0])
        ax.set_ylabel(self.state_names[1])
        return artists

    # -- comparison with point mapping ---------------------------------------------------
    def compare(self, basin, match_tol=2.0):
        """Agreement with a point-to-point basin computed at the cell centres.

        Parameters
        ----------
        basin : Basin
            A :class:`~nvlib.basins.Basin` (or :class:`~nvlib.attractors.ForcedBasin`) on
            the grid of cell centres: ``basin.x == self.x`` and ``basin.y == self.y``
            (e.g. ``basin_of_attraction(sys, (cm.x[0], cm.x[-1]), (cm.y[0], cm.y[-1]),
            ..., n=(nx, ny))``).
        match_tol : float
            A group is matched to the basin attractor closest to its cells if that
            distance is at most ``match_tol`` cells (max-norm in cell units, > 0).
            Several groups may match one attractor (cell mapping often splits an
            attractor into neighbouring groups); unmatched groups (unstable cycles,
            discretisation artefacts) count as disagreement.

        Returns
        -------
        CellBasinComparison
        """
        for name in ("x", "y", "labels", "attractors"):
            if not hasattr(basin, name):
                raise ValueError(f"`basin` must be a Basin-like result with x, y, labels and "
                                 f"attractors; it has no `{name}`.")
        match_tol = check_real("match_tol", match_tol, 0, low_open=True)
        labels = np.asarray(basin.labels)
        if labels.shape != self.shape:
            raise ValueError(f"`basin.labels` must have the cell grid's shape {self.shape}, got "
                             f"{labels.shape}.")
        dx, dy = self.cell_size
        bx, by = np.asarray(basin.x, dtype=float), np.asarray(basin.y, dtype=float)
        if (np.max(np.abs(bx - self.x)) > 1e-6 * dx or np.max(np.abs(by - self.y)) > 1e-6 * dy):
            raise ValueError("`basin` must be computed at the cell centres: basin.x and basin.y "
                             f"must equal CellMapping.x and .y (ranges ({self.x[0]:g}, "
                             f"{self.x[-1]:g}) and ({self.y[0]:g}, {self.y[-1]:g})).")
        points = getattr(basin, "attractor_points", None)
        if points is None:
            points = [np.atleast_2d(np.asarray(a, dtype=float)) for a in basin.attractors]
        i, j = self.dims
        mapping = []
        for g in self.groups:
            best, best_d = -1, np.inf
            for k, pts in enumerate(points):
                pts = np.atleast_2d(pts)
                if pts.shape[1] > max(i, j):
                    px, py = pts[:, i], pts[:, j]
                else:                                  # attractors given in the plane only
                    px, py = pts[:, 0], pts[:, 1]
                d = np.maximum(np.abs(px[:, None] - g.centres[None, :, 0]) / dx,
                               np.abs(py[:, None] - g.centres[None, :, 1]) / dy).min()
                if d < best_d:
                    best, best_d = k, d
            mapping.append(best if best_d <= match_tol else -1)
        lut = np.array([(-3 if m < 0 else m) for m in mapping] + [-2], dtype=int)
        predicted = lut[self.domain]                 # domain -1 (sink) picks the last: -2
        mismatch = predicted != labels
        n_mis = int(mismatch.sum())
        # boundaries between basins (groups matched to one attractor count as one domain)
        on_boundary = _boundary(predicted, self.connectivity)
        share = 1.0 if n_mis == 0 else float((mismatch & on_boundary).sum() / n_mis)
        return CellBasinComparison(agreement=float(1 - mismatch.mean()), mismatch=mismatch,
                                   group_to_attractor=tuple(mapping), boundary_share=share,
                                   predicted=predicted)


def _locate(values, edges):
    """Index of the cell of each value (half-open cells, the last one closed); -1 outside."""
    n = edges.size - 1
    h = (edges[-1] - edges[0]) / n
    with np.errstate(invalid="ignore"):
        idx = np.floor((values - edges[0]) / h)
        idx = np.where(values == edges[-1], n - 1, idx)
        ok = (np.isfinite(idx) & (idx >= 0) & (idx < n)
              & (values >= edges[0]) & (values <= edges[-1]))
    return np.where(ok, np.nan_to_num(idx), -1).astype(int)


def _unravel(image):
    """Periodic groups, group label and steps to the group of a functional graph.

    ``image[z]`` is the image of cell z, -1 for the sink (node N, mapped to itself).
    Every cell is walked at most once: a walk from an unprocessed cell stops at a
    processed cell (and inherits its group) or when it meets itself (a new cycle).
    """
    N = image.size
    sink = N
    nxt = image.tolist()
    nxt = [sink if z < 0 else z for z in nxt]
    nxt.append(sink)
    UNSEEN = -2
    group = [UNSEEN] * (N + 1)
    steps = [0] * (N + 1)
    group[sink] = SINK
    pos = [-1] * (N + 1)                  # position on the current walk, -1 if not on it
    cycles = []
    for start in range(N):
        if group[start] != UNSEEN:
            continue
        path = []
        z = start
        while group[z] == UNSEEN and pos[z] < 0:
            pos[z] = len(path)
            path.append(z)
            z = nxt[z]
        if group[z] == UNSEEN:            # the walk closed on itself: a new periodic group
            k0 = pos[z]
            cycle = path[k0:]
            label = len(cycles)
            first = cycle.index(min(cycle))
            cycles.append(cycle[first:] + cycle[:first])
            for c in cycle:
                group[c] = label
                steps[c] = 0
            tail, base = path[:k0], 0
        else:                              # the walk ran into a processed cell
            tail, label, base = path, group[z], steps[z]
        for k, c in enumerate(reversed(tail)):
            group[c] = label
            steps[c] = base + k + 1
        for c in path:
            pos[c] = -1
    return cycles, np.array(group[:N], dtype=int), np.array(steps[:N], dtype=int)


def _boundary(domain, connectivity):
    b = np.zeros(domain.shape, dtype=bool)
    shifts = [(0, 1), (1, 0)]
    if connectivity == 8:
        shifts += [(1, 1), (1, -1)]
    ny, nx = domain.shape
    for dy, dx in shifts:
        # compare cell (r, c) with (r + dy, c + dx) where both exist
        r0, r1 = 0, ny - dy
        c0, c1 = max(0, -dx), nx - max(0, dx)
        a = domain[r0:r1, c0:c1]
        bb = domain[r0 + dy:r1 + dy, c0 + dx:c1 + dx]
        diff = a != bb
        b[r0:r1, c0:c1] |= diff
        b[r0 + dy:r1 + dy, c0 + dx:c1 + dx] |= diff
    return b


def simple_cell_mapping(step, xlim, ylim, n=(100, 100), *, base_state=None, dims=(0, 1),
                        connectivity=8, state_names=None):
    """Simple cell mapping of a planar map over a rectangular region (Hsu 1987).

    With cells of size dx x dy over ``xlim`` x ``ylim``, the cell z of centre c_z has the
    image cell

    .. math:: C(z) = \\mathrm{cell}\\big(P(\\mathbf c_z)\\big),

    the sink (-1) if P(c_z) lies outside the region.  The functional graph z -> C(z) is
    then unravelled: periodic groups, domains of attraction, steps to the group, boundary
    cells.

    Parameters
    ----------
    step : callable
        The point map ``step(X) -> X_next`` for states of shape (n_states, N), called once
        with all cell centres (e.g. a :class:`nvlib.StroboscopicMap`, or any nvlib map).  Images
        that are not finite go to the sink.
    xlim, ylim : (float, float)
        The region (increasing, finite ranges).
    n : int or (int, int)
        Cells along x and y (each >= 2).
    base_state : array_like, optional
        Full state vector into which the centres are written at ``dims`` (maps of more
        than two states; only the ``dims`` components of the image are used).  Default:
        a planar map, states (x, y).
    dims : (int, int)
        The gridded components of the state.
    connectivity : {4, 8}
        Neighbours counted for boundary cells: 4 (edge) or 8 (edge and corner).
    state_names : (str, str), optional
        Axis labels for plots.

    Returns
    -------
    CellMapping

    Raises
    ------
    ValueError
        For ``n`` < 2, reversed, empty or non-finite limits, a bad ``connectivity`` or
        ``dims``, or a ``step`` returning an array of the wrong shape.

    Notes
    -----
    Simple cell mapping and its unravelling algorithm: Hsu (1987), *Cell-to-Cell Mapping:
    A Method of Global Analysis for Nonlinear Systems*, Springer (periodic cells, P-K
    solutions, domains of attraction, the sink cell).  Here each unprocessed cell is
    followed until it meets a processed cell (it joins that cell's group, one step
    further away) or closes a cycle (a new group): every cell is visited once, so the
    cost is linear in the number of cells (about 0.05 s for 40 000 cells) on top of one
    evaluation of ``step`` on all centres.  A grid of odd size puts a cell centre on the
    origin; fixed points on cell edges or corners can split into spurious P-2 groups.

    Examples
    --------
    >>> cm = simple_cell_mapping(lambda X: 0.4 * X, (-1, 1), (-1, 1), n=11)
    >>> [g.period for g in cm.groups], cm.groups[0].centres.round(12).tolist()
    ([1], [[0.0, 0.0]])
    >>> bool((cm.domain == 0).all())
    True
    """
    if not callable(step):
        raise ValueError(f"`step` must be callable as step(X) -> X_next, got {step!r}.")
    (x0, x1), (y0, y1), (nx, ny) = check_grid(xlim, ylim, n)
    if connectivity not in (4, 8):
        raise ValueError(f"`connectivity` must be 4 or 8, got {connectivity!r}.")
    if base_state is None:
        base = np.zeros(2)
    else:
        base = check_array("base_state", base_state, ndim=1, min_size=2)
    dims = tuple(int(d) for d in dims)
    if len(dims) != 2 or dims[0] == dims[1] or not all(0 <= d < base.size for d in dims):
        raise ValueError(f"`dims` must be two different indices in [0, {base.size - 1}], "
                         f"got {dims}.")
    if state_names is None:
        state_names = (f"x{dims[0]}", f"x{dims[1]}") if base_state is not None else ("x", "y")
    x_edges = np.linspace(x0, x1, nx + 1)
    y_edges = np.linspace(y0, y1, ny + 1)
    xc = 0.5 * (x_edges[:-1] + x_edges[1:])
    yc = 0.5 * (y_edges[:-1] + y_edges[1:])
    XC, YC = np.meshgrid(xc, yc)
    states = np.repeat(base[:, None], nx * ny, axis=1)
    states[dims[0]] = XC.ravel()
    states[dims[1]] = YC.ravel()
    with np.errstate(all="ignore"):
        out = step(states.copy())
    try:
        images = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("`step` must return an array of numbers.") from None
    if images.shape != states.shape:
        raise ValueError(f"`step` must return an array of the shape of its input "
                         f"{states.shape}, got {images.shape}.")
    ix = _locate(images[dims[0]], x_edges)
    iy = _locate(images[dims[1]], y_edges)
    image = np.where((ix >= 0) & (iy >= 0), iy * nx + ix, SINK).astype(int)
    cycles, group, steps = _unravel(image)
    domain = group.reshape(ny, nx)
    groups = []
    for cyc in cycles:
        cells = np.array(cyc, dtype=int)
        groups.append(PeriodicGroup(cells=cells, period=int(cells.size),
                                    centres=np.column_stack([xc[cells % nx], yc[cells // nx]])))
    return CellMapping(x_edges=x_edges, y_edges=y_edges, image=image, groups=tuple(groups),
                       domain=domain, steps_to_group=steps.reshape(ny, nx),
                       boundary=_boundary(domain, connectivity), connectivity=connectivity,
                       state_names=tuple(state_names), dims=dims)
