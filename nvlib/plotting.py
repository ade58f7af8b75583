"""Plotting helpers with one look across the course.

Every function takes ``ax=`` (a new figure is made only when it is omitted), returns the
artists it drew, never calls ``plt.show()`` and changes no global matplotlib state.
Convention: **stable branches solid, unstable branches dashed**; stable fixed points
filled markers, unstable ones open.
"""
from __future__ import annotations

import numpy as np

from ._validation import check_array

__all__ = ["get_ax", "STABLE", "UNSTABLE", "BASIN_COLORS", "ATTRACTOR_COLORS", "PERIOD_MARKERS",
           "plot_branch", "plot_fixed_point",
           "plot_vector_field", "plot_energy_contours", "plot_time_series",
           "draw_spring", "draw_damper", "draw_mass", "draw_ground", "draw_force",
           "draw_pendulum", "draw_block"]

#: Line style of stable branches.
STABLE = {"linestyle": "-"}
#: Line style of unstable branches.
UNSTABLE = {"linestyle": "--"}
#: Light fill colours of basins (domain k gets colour k, cycling).
BASIN_COLORS = ("#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc", "#fc9272", "#c7e9c0", "#fdd0a2",
                "#d9d9d9", "#9e9ac8", "#fb6a4a")
#: Dark colours of the attractors drawn on those basins (same order as BASIN_COLORS).
ATTRACTOR_COLORS = ("#08519c", "#a63603", "#006d2c", "#54278f", "#a50f15", "#238b45",
                    "#d94801", "#525252", "#3f007d", "#67000d")
#: Marker of a periodic attractor by its period (1: circle, 2: square, ...; cycling).
PERIOD_MARKERS = ("o", "s", "^", "D", "v", "p", "h", "*")


def get_ax(ax=None):
    """Return ``ax`` or, when it is None, the axes of a new pyplot figure."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt
    return plt.subplots()[1]


def plot_branch(x, y, stable, ax=None, color=None, label=None, **kwargs):
    """Draw a solution branch: stable parts solid, unstable parts dashed.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        Points along the branch (e.g. forcing frequency and amplitude), in branch order.
    stable : array_like of bool, shape (n,)
        Stability of each point.
    color, label : optional
        One colour and one legend entry for the whole branch.
    **kwargs
        Passed to ``ax.plot``; a ``linestyle`` given here replaces the stable/unstable
        styles (e.g. ``marker="o", linestyle="none"`` for sampled points).

    Returns
    -------
    list of Line2D
    """
    x = check_array("x", x, ndim=1, finite=False)
    y = check_array("y", y, ndim=1, finite=False)
    stable = np.asarray(stable, dtype=bool)
    if not (x.shape == y.shape == stable.shape):
        raise ValueError(f"`x`, `y` and `stable` must have the same shape, got "
                         f"{x.shape}, {y.shape}, {stable.shape}.")
    ax = get_ax(ax)
    if color is None:
        color = ax._get_lines.get_next_color()
    lines = []
    # split into runs of equal stability; neighbouring runs share their boundary point
    edges = np.flatnonzero(np.diff(stable.astype(int))) + 1
    starts = np.concatenate([[0], edges])
    stops = np.concatenate([edges, [x.size]])
    labelled = False
    for a, b in zip(starts, stops):
        seg = slice(a, min(b + 1, x.size))
        style = STABLE if stable[a] else UNSTABLE
        lab = label if (label is not None and not labelled) else None
        labelled = labelled or lab is not None
        lines += ax.plot(x[seg], y[seg], color=color, label=lab, **{**style, **kwargs})
    return lines


def plot_fixed_point(x, y, stable, ax=None, color="k", size=7, **kwargs):
    """Mark a fixed point: filled when stable, open when unstable."""
    ax = get_ax(ax)
    face = color if stable else "white"
    return ax.plot([x], [y], "o", color=color, markerfacecolor=face, markersize=size,
                   zorder=5, **kwargs)


def plot_vector_field(system, xlim, ylim, ax=None, t=0.0, density=1.2, states=(0, 1),
                      n=60, **kwargs):
    """Streamlines of a planar system's vector field at time ``t`` (phase portrait).

    Returns the ``StreamplotSet``.
    """
    if system.n_states != 2:
        raise ValueError(f"plot_vector_field needs a planar system, {system.name} has "
                         f"{system.n_states} states.")
    ax = get_ax(ax)
    xs = np.linspace(*xlim, n)
    ys = np.linspace(*ylim, n)
    X, Y = np.meshgrid(xs, ys)
    with np.errstate(all="ignore"):
        U, V = system.rule(t, np.array([X, Y]), system.p)
    U = np.broadcast_to(U, X.shape)
    V = np.broadcast_to(V, X.shape)
    kwargs.setdefault("color", "0.55")
    kwargs.setdefault("linewidth", 0.7)
    kwargs.setdefault("arrowsize", 0.8)
    sp = ax.streamplot(X, Y, U, V, density=density, **kwargs)
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)
    ax.set_xlabel(system.states[states[0]] if isinstance(states[0], int) else states[0])
    ax.set_ylabel(system.states[states[1]] if isinstance(states[1], int) else states[1])
    return sp


def plot_energy_contours(energy, xlim, vlim, levels, ax=None, n=301, highlight=None,
                         xlabel="x", ylabel="v", **kwargs):
    """Phase portrait of a conservative system as level curves of its energy.

    Parameters
    ----------
    energy : callable
        ``energy(state)`` for a state array of shape ``(2, ...)``.
    levels : array_like
        Energy levels to draw.
    highlight : array_like, optional
        Levels drawn thicker and in red (separatrices).

    Returns
    -------
    list of ContourSet
    """
    ax = get_ax(ax)
    X, V = np.meshgrid(np.linspace(*xlim, n), np.linspace(*vlim, n))
    E = energy(np.array([X, V]))
    kwargs.setdefault("colors", "tab:blue")
    kwargs.setdefault("linewidths", 0.9)
    sets = [ax.contour(X, V, E, levels=np.sort(np.atleast_1d(levels)), **kwargs)]
    if highlight is not None and len(np.atleast_1d(highlight)):
        sets.append(ax.contour(X, V, E, levels=np.sort(np.atleast_1d(highlight)),
                               colors="tab:red", linewidths=1.8))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return sets


def plot_time_series(t, y, ax=None, xlabel="t", ylabel="x", **kwargs):
    """Plot one signal against time; returns the lines."""
    ax = get_ax(ax)
    lines = ax.plot(t, y, **kwargs)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return lines


# ---------------------------------------------------------------------------------------
# Schematics of lumped models (springs, dampers, masses, supports)
# ---------------------------------------------------------------------------------------
def _segment(start, end, name="end"):
    p0 = check_array("start", start, shape=(2,))
    p1 = check_array(name, end, shape=(2,))
    length = float(np.hypot(*(p1 - p0)))
    if length == 0:
        raise ValueError(f"`start` and `{name}` must be different points.")
    u = (p1 - p0) / length
    return p0, u, np.array([-u[1], u[0]]), length


def draw_spring(start, end, ax=None, n_coils=5, width=0.1, lead=0.2, color="k", lw=1.2,
                **kwargs):
    """Draw a zig-zag spring from ``start`` to ``end`` (points in data coordinates).

    ``width`` is the half-width of the zig-zag and ``lead`` the fraction of the length
    drawn straight at each end.  Returns the line.
    """
    p0, u, n, length = _segment(start, end)
    if not 0 <= lead < 0.5:
        raise ValueError(f"`lead` must be in [0, 0.5), got {lead!r}.")
    n_coils = int(n_coils)
    if n_coils < 1:
        raise ValueError(f"`n_coils` must be >= 1, got {n_coils!r}.")
    s = np.concatenate([[0.0], np.linspace(lead, 1 - lead, 2 * n_coils + 1), [1.0]]) * length
    off = np.zeros_like(s)
    off[2:-2] = width * np.where(np.arange(1, s.size - 3) % 2 == 1, 1.0, -1.0)
    pts = p0 + np.outer(s, u) + np.outer(off, n)
    ax = get_ax(ax)
    return ax.plot(pts[:, 0], pts[:, 1], color=color, lw=lw, **kwargs)


def draw_damper(start, end, ax=None, width=0.1, color="k", lw=1.2, **kwargs):
    """Draw a viscous damper (dashpot: cylinder, piston and rods) from ``start`` to ``end``.

    Returns the lines.
    """
    p0, u, n, length = _segment(start, end)

    def at(s, w=0.0):
        return p0 + s * length * u + w * n

    polylines = [
        [at(0.0), at(0.35)],                                                # rod to cylinder
        [at(0.65, width), at(0.35, width), at(0.35, -width), at(0.65, -width)],  # cylinder
        [at(0.55, 0.75 * width), at(0.55, -0.75 * width)],                  # piston
        [at(0.55), at(1.0)],                                                # piston rod
    ]
    ax = get_ax(ax)
    lines = []
    for line in polylines:
        xy = np.array(line)
        lines += ax.plot(xy[:, 0], xy[:, 1], color=color, lw=lw, **kwargs)
    return lines


def draw_mass(center, width, height, ax=None, label=None, facecolor="0.88", edgecolor="k",
              fontsize=None, **kwargs):
    """Draw a rigid block (rectangle centred at ``center``) with an optional label.

    Returns the rectangle patch.
    """
    from matplotlib.patches import Rectangle
    c = check_array("center", center, shape=(2,))
    if width <= 0 or height <= 0:
        raise ValueError(f"`width` and `height` must be > 0, got {width!r}, {height!r}.")
    ax = get_ax(ax)
    patch = Rectangle((c[0] - width / 2, c[1] - height / 2), width, height,
                      facecolor=facecolor, edgecolor=edgecolor, **kwargs)
    ax.add_patch(patch)
    if label is not None:
        ax.text(c[0], c[1], label, ha="center", va="center", fontsize=fontsize)
    return patch


def draw_ground(start, end, ax=None, side=1, n_hatch=8, hatch=0.08, color="k", lw=1.2):
    """Draw a fixed support: a line from ``start`` to ``end`` hatched on one side.

    ``side`` = +1 hatches to the right of the direction start -> end (below a ground
    drawn left to right), -1 to the left.  Returns the lines.
    """
    p0, u, n, length = _segment(start, end)
    if side not in (1, -1):
        raise ValueError(f"`side` must be +1 or -1, got {side!r}.")
    ax = get_ax(ax)
    lines = ax.plot([p0[0], p0[0] + length * u[0]], [p0[1], p0[1] + length * u[1]],
                    color=color, lw=lw)
    for s in np.linspace(0.0, length, int(n_hatch) + 1)[1:]:
        a = p0 + s * u
        b = a - hatch * u - side * hatch * n
        lines += ax.plot([a[0], b[0]], [a[1], b[1]], color=color, lw=0.8 * lw)
    return lines


def draw_force(start, vector, ax=None, label=None, color="tab:red", inertial=False,
               offset=(4, 4), fontsize=9, lw=1.4):
    r"""Draw one force of a free-body diagram: an arrow from ``start`` along ``vector``.

    Applied forces are drawn solid; with ``inertial=True`` the arrow is dashed, the
    look used for d'Alembert's inertia forces (-m a, e.g. m l theta'' or the centrifugal
    m Omega^2 R sin(theta)), so that a diagram reads as the balance
    sum F + (-m a) = 0 (lecture 2.1).  The label sits at the tip, shifted by ``offset``
    points.

    Parameters
    ----------
    start : array_like, shape (2,)
        Point of application, in data coordinates.
    vector : array_like, shape (2,)
        The arrow, tip minus tail, in data coordinates (its length is the drawing scale
        of the force, not a physical unit); must be non-zero.
    ax : matplotlib Axes, optional
        Target axes (a new figure when omitted).
    label : str, optional
        Text at the tip, e.g. ``"mg"``.
    color : str
        Arrow and label colour.
    inertial : bool
        Dashed arrow for an inertia (d'Alembert) force.
    offset : (float, float)
        Label offset from the tip in points.
    fontsize, lw : float
        Label size and arrow line width.

    Returns
    -------
    list
        The arrow annotation, and the label text when there is one.

    Raises
    ------
    ValueError
        If ``start`` or ``vector`` is not a finite 2-vector, or ``vector`` is zero.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from nvlib import plotting
    >>> arts = plotting.draw_force((0.0, -1.0), (0.0, -0.4), label="mg")
    >>> arts[1].get_text()
    'mg'
    """
    p0 = check_array("start", start, shape=(2,))
    d = check_array("vector", vector, shape=(2,))
    if not np.any(d):
        raise ValueError("`vector` must be non-zero: a force arrow needs a direction.")
    tip = p0 + d
    ax = get_ax(ax)
    arrow = ax.annotate("", xy=tuple(tip), xytext=tuple(p0),
                        arrowprops=dict(arrowstyle="-|>", color=color, lw=lw,
                                        linestyle="--" if inertial else "-",
                                        shrinkA=0, shrinkB=0))
    artists = [arrow]
    if label is not None:
        artists.append(ax.annotate(label, tuple(tip), textcoords="offset points", xytext=offset,
                                   color=color, fontsize=fontsize))
    return artists


def draw_pendulum(pivot, theta, length, ax=None, bob=0.07, color="k", bob_color="tab:blue",
                  angle_label="θ"):
    r"""Draw a simple pendulum hanging from ``pivot`` at angle ``theta`` (rad) from the
    downward vertical: the ceiling, the rod, the bob, the vertical and the angle's arc.

    Returns the position of the bob (x, y).
    """
    from matplotlib.patches import Arc, Circle
    p = check_array("pivot", pivot, shape=(2,))
    if not length > 0 or not bob > 0:
        raise ValueError(f"`length` and `bob` must be > 0, got {length!r}, {bob!r}.")
    ax = get_ax(ax)
    tip = p + length * np.array([np.sin(theta), -np.cos(theta)])
    draw_ground(p + [0.3 * length, 0.0], p - [0.3 * length, 0.0], ax=ax, n_hatch=6,
                hatch=0.06 * length, color=color)
    ax.plot([p[0], p[0]], [p[1], p[1] - 1.12 * length], color="0.55", ls=":", lw=1)
    ax.plot([p[0], tip[0]], [p[1], tip[1]], color=color, lw=1.5)
    ax.add_patch(Circle(tuple(tip), bob * length, facecolor=bob_color, edgecolor=color, zorder=3))
    deg = float(np.degrees(theta))
    ax.add_patch(Arc(tuple(p), 0.6 * length, 0.6 * length, angle=-90.0,
                     theta1=min(0.0, deg), theta2=max(0.0, deg), color=color, lw=1))
    if angle_label:
        mid = np.radians(-90.0 + deg / 2)
        ax.text(p[0] + 0.38 * length * np.cos(mid), p[1] + 0.38 * length * np.sin(mid),
                angle_label, ha="center", va="center")
    return tip


def draw_block(center, width, height, ax=None, label=None, facecolor="0.95", fontsize=12):
    """Draw a box of a block diagram (rounded rectangle) with a label; returns the patch."""
    from matplotlib.patches import FancyBboxPatch
    c = check_array("center", center, shape=(2,))
    if width <= 0 or height <= 0:
        raise ValueError(f"`width` and `height` must be > 0, got {width!r}, {height!r}.")
    ax = get_ax(ax)
    patch = FancyBboxPatch((c[0] - width / 2, c[1] - height / 2), width, height,
                           boxstyle="round,pad=0.02", facecolor=facecolor, edgecolor="k", lw=1.3)
    ax.add_patch(patch)
    if label is not None:
        ax.text(c[0], c[1], label, ha="center", va="center", fontsize=fontsize)
    return patch
