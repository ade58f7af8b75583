r"""Module 4 figures and explorers (lecture 23 · 4.1: the trace–determinant plane).

``draw_trace_determinant(axes, c, k)`` is a plain figure (two axes: the plane and the phase
portrait); :func:`trace_determinant_explorer` wraps it in an :class:`nvlib.widgets.Explorer`
with two sliders.  Nothing here imports ipywidgets at module import: the sliders are built
only when the explorer is.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["draw_trace_determinant", "linear_phase_trajectories", "trace_determinant_explorer"]

#: Limits of the plane drawn by :func:`draw_trace_determinant` (trace, determinant).
TAU_LIM = (-3.2, 3.2)
DET_LIM = (-2.2, 4.2)
_BOX = 2.0                       # half-width of the phase portrait


def linear_phase_trajectories(A, x0, t_span, n_points=241):
    r"""Exact trajectories of :math:`\dot{\mathbf x} = \mathbf A\mathbf x` from several starts.

    The state is advanced by the matrix exponential of one step,
    :math:`\mathbf x_{j+1} = e^{\mathbf A\,\Delta t}\,\mathbf x_j` (``scipy.linalg.expm``),
    which is exact for every matrix, defective (ζ = 1) or not.

    Parameters
    ----------
    A : array_like, shape (n, n)
    x0 : array_like, shape (n, m)
        ``m`` initial states as columns.
    t_span : float
        Duration (s), > 0.
    n_points : int
        Samples, ``t = linspace(0, t_span, n_points)``.

    Returns
    -------
    t : ndarray, shape (n_points,)
    x : ndarray, shape (n_points, n, m)

    Examples
    --------
    >>> t, x = linear_phase_trajectories([[0, 1], [-1, 0]], [[1.0], [0.0]], np.pi, 3)
    >>> np.round(x[-1, :, 0], 12) + 0.0
    array([-1.,  0.])
    """
    from scipy.linalg import expm
    A = np.asarray(A, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"`A` must be a square matrix, got shape {A.shape}.")
    if x0.ndim != 2 or x0.shape[0] != A.shape[0]:
        raise ValueError(f"`x0` must have shape ({A.shape[0]}, m), got {x0.shape}.")
    if not (np.isfinite(t_span) and t_span > 0):
        raise ValueError(f"`t_span` must be a positive duration, got {t_span!r}.")
    n_points = int(n_points)
    if n_points < 2:
        raise ValueError(f"`n_points` must be >= 2, got {n_points}.")
    t = np.linspace(0.0, float(t_span), n_points)
    step = expm(A * (t[1] - t[0]))
    x = np.empty((n_points, *x0.shape))
    x[0] = x0
    for j in range(1, n_points):
        x[j] = step @ x[j - 1]
    return t, x


def _plane(ax):
    """Boundaries and region names of the trace–determinant plane (fixed limits)."""
    tt = np.linspace(*TAU_LIM, 161)
    ax.fill_between(tt, DET_LIM[0], 0.0, color="#fde0dd", lw=0)
    ax.fill_between(tt[tt <= 0], 0.0, DET_LIM[1], color="#e5f5e0", lw=0)
    ax.plot(tt, tt ** 2 / 4, color="0.35", lw=1.0)
    ax.axhline(0.0, color="0.35", lw=1.0)
    ax.plot([0.0, 0.0], [0.0, DET_LIM[1]], color="0.35", lw=1.6)
    for txt, xy in (("saddle", (0.0, -1.4)), ("stable\nfocus", (-0.9, 3.3)),
                    ("unstable\nfocus", (0.9, 3.3)), ("stable\nnode", (-2.75, 1.0)),
                    ("unstable\nnode", (2.75, 1.0)), ("centre", (0.0, 3.95))):
        ax.text(*xy, txt, ha="center", va="center", fontsize=8, color="0.3")
    ax.text(-2.35, 1.75, "Δ = τ²/4", fontsize=7, color="0.35", rotation=-42)
    ax.set_xlim(*TAU_LIM)
    ax.set_ylim(*DET_LIM)
    ax.set_xlabel("trace τ = −c")
    ax.set_ylabel("determinant Δ = k")


def draw_trace_determinant(axes, c, k, t_span=8.0):
    r"""Trace–determinant plane and phase portrait of :math:`\ddot x + c\dot x + kx = 0`.

    The explorer's drawing function, ``draw(axes, c=..., k=...)``.  With
    :math:`\mathbf A = \begin{pmatrix}0 & 1\\ -k & -c\end{pmatrix}`: :math:`\tau = -c`,
    :math:`\Delta = k`.  Left: the plane (stable half green, saddles red), the parabola
    :math:`\Delta = \tau^2/4`, the point :math:`(\tau, \Delta)` and its
    :func:`~nvlib.classify_trace_determinant` region.  Right: eight exact trajectories
    (:func:`linear_phase_trajectories`) from a circle of radius 1.5 over ``t_span``, the
    real eigen-directions (solid stable, dashed unstable) and the fixed point (filled when
    asymptotically stable).

    Parameters
    ----------
    axes : sequence of two matplotlib Axes
    c : float
        Damping per unit mass (1/s); negative values give negative damping.
    k : float
        Stiffness per unit mass (1/s²); negative values give a saddle.
    t_span : float
        Duration of the trajectories (s).

    Returns
    -------
    str
        The region name.
    """
    from matplotlib.collections import LineCollection
    from matplotlib.ticker import FixedLocator, NullLocator
    from .stability import classify_trace_determinant
    ax1, ax2 = axes
    tau, det = -float(c), float(k)
    kind = classify_trace_determinant(tau, det)
    A = np.array([[0.0, 1.0], [-det, tau]])
    lam = np.linalg.eigvals(A)
    stable = bool(np.all(lam.real < 0))
    _plane(ax1)
    ax1.plot([tau], [det], "o", ms=9, color="tab:blue", mec="k", zorder=5)
    ax1.set_title(f"c = {c:.3g}, k = {k:.3g}: {kind}", fontsize="medium")
    ang = np.linspace(0.0, 2 * math.pi, 8, endpoint=False) + 0.3
    x0 = 1.5 * np.vstack([np.cos(ang), np.sin(ang)])
    _, X = linear_phase_trajectories(A, x0, t_span)
    with np.errstate(invalid="ignore"):
        outside = np.maximum.accumulate(np.max(np.abs(X), axis=1) > 1.05 * _BOX, axis=0)
    X = np.where(outside[:, None, :], np.nan, X)
    colors = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
              "tab:pink", "tab:olive")
    segments = [np.column_stack([X[:, 0, j], X[:, 1, j]]) for j in range(X.shape[2])]
    ax2.add_collection(LineCollection(segments, colors=colors, linewidths=1.0))
    ax2.scatter(X[0, 0], X[0, 1], s=9, c=colors, zorder=4)
    if np.all(np.abs(lam.imag) < 1e-12):
        _, vecs = np.linalg.eig(A)
        s = np.linspace(-1.2 * _BOX, 1.2 * _BOX, 2)
        for lam_i, v in zip(lam.real, vecs.T):
            v = np.real(v) / np.linalg.norm(np.real(v))
            ax2.plot(s * v[0], s * v[1], color="k", lw=0.9, ls="-" if lam_i < 0 else "--")
    ax2.plot([0.0], [0.0], "o", ms=7, color="k", mfc="k" if stable else "white", zorder=5)
    lam_txt = ", ".join(f"{z.real:+.3g}{z.imag:+.3g}i" for z in sorted(lam, key=lambda z: z.imag))
    ax2.set_title(f"λ = {lam_txt}", fontsize="medium")
    ax2.set_xlim(-_BOX, _BOX)
    ax2.set_ylim(-_BOX, _BOX)
    ax2.set_xlabel("x")
    ax2.set_ylabel("v = dx/dt")
    for ax, xt, yt in ((ax1, (-3, -2, -1, 0, 1, 2, 3), (-2, 0, 2, 4)),
                       (ax2, (-2, -1, 0, 1, 2), (-2, -1, 0, 1, 2))):
        ax.xaxis.set_major_locator(FixedLocator(xt))     # fixed ticks: tick labels
        ax.yaxis.set_major_locator(FixedLocator(yt))     # dominate a redraw otherwise
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())
    return kind


def trace_determinant_explorer(c=0.5, k=1.0):
    """Lecture 23: move x'' + c x' + k x = 0 through the trace–determinant plane.

    Sliders: damping c in [-3, 3] and stiffness k in [-2, 4] (per unit mass).  The point
    (τ, Δ) = (-c, k) moves on the plane (left) and the phase portrait (right) changes type
    as it crosses Δ = 0 (saddle), τ = 0 (centre: c = 0) and the parabola Δ = τ²/4
    (critical damping, ζ = c/(2√k) = 1).  A redraw takes a few tens of ms.  The
    explorer's ``draw(axes, c=..., k=...)`` (:func:`draw_trace_determinant`, returning the
    region name) also draws the same figure on any two axes, e.g. for a static figure.

    Parameters
    ----------
    c, k : float
        Initial slider values, in [-3, 3] and [-2, 4].
    """
    from .widgets.core import Explorer, slider
    if not -3.0 <= c <= 3.0:
        raise ValueError(f"`c` = {c!r} is outside the allowed range [-3, 3].")
    if not -2.0 <= k <= 4.0:
        raise ValueError(f"`k` = {k!r} is outside the allowed range [-2, 4].")

    def draw(axes, c, k):
        return draw_trace_determinant(axes, c, k)

    controls = {"c": slider("damping c", c, -3.0, 3.0, 0.05),
                "k": slider("stiffness k", k, -2.0, 4.0, 0.05)}
    return Explorer(draw, controls, ncols=2, figsize=(9.0, 3.8))
