r"""Figures of Module 4 -- Stability and bifurcation (lectures 23-27).

* Lecture 23 · 4.1: :func:`trace_determinant_figure` -- the trace–determinant plane and the
  phase portrait of :math:`\ddot x + c\dot x + kx = 0` (:func:`draw_trace_determinant`).
* Lecture 24 · 4.2: :func:`bifurcation_figure` -- a normal form chosen by name, its
  closed-form diagram with a cursor at mu, the phase line (or the radial flow of Hopf) and
  the eigenvalues (:func:`draw_normal_form`); :func:`duffing_fold_figure` -- the Duffing
  response with its jump points and the fold curve with its cusp in the (sigma, f) plane
  (:func:`draw_duffing_folds`).

* Lecture 25 · 4.3: :func:`floquet_response_figure` -- the Duffing response curve with a
  frequency cursor, the Floquet multipliers of each orbit there and the orbits
  (:func:`draw_floquet_response`).
* Lecture 26 · 4.4: :func:`periodic_bifurcation_figure` -- the two-well Duffing orbit and
  its period-doubled branch against the forcing, with the multipliers and orbits at a
  cursor (:func:`draw_periodic_bifurcation`).
* Lecture 27 · 4.5: :func:`chaos_dashboard_figure` -- the orbit diagram and the largest
  Lyapunov exponent of a precomputed survey (:func:`default_chaos_survey`) with, at a
  cursor, the Poincaré section, the time series and the spectrum
  (:func:`draw_chaos_dashboard`).

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import math

import numpy as np

from ..bifurcation import DuffingSlowFlow, Hopf, ImperfectPitchfork, Pitchfork, SaddleNode, \
    Transcritical
from ..plotting import plot_branch
from .core import Figure, Slider, Choice

__all__ = ["trace_determinant_figure", "bifurcation_figure", "duffing_fold_figure",
           "draw_trace_determinant", "draw_normal_form", "draw_duffing_folds",
           "linear_phase_trajectories", "normal_form_model", "NORMAL_FORM_CHOICES",
           "floquet_response_figure", "periodic_bifurcation_figure", "draw_floquet_response",
           "draw_periodic_bifurcation", "chaos_dashboard_figure", "draw_chaos_dashboard",
           "default_chaos_survey"]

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
    from ..stability import classify_trace_determinant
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


#: Names accepted by :func:`normal_form_model` (the explorer's menu).
NORMAL_FORM_CHOICES = ("saddle-node", "transcritical", "pitchfork", "imperfect pitchfork",
                       "hopf")
_MU_RANGE = (-1.0, 1.0)


def normal_form_model(kind, mu, h=0.0, subcritical=False):
    """The normal-form model behind the explorer's menu entry ``kind``.

    ``subcritical`` picks the sign of the cubic term of the pitchfork (``c = +1``) and of
    Hopf (``l1 = +1``); ``h`` is the imperfection of the imperfect pitchfork.
    """
    sign = 1.0 if subcritical else -1.0
    if kind == "saddle-node":
        return SaddleNode(mu=mu)
    if kind == "transcritical":
        return Transcritical(mu=mu)
    if kind == "pitchfork":
        return Pitchfork(mu=mu, c=sign)
    if kind == "imperfect pitchfork":
        return ImperfectPitchfork(mu=mu, h=h)
    if kind == "hopf":
        return Hopf(mu=mu, omega=1.0, l1=sign)
    raise ValueError(f"Unknown `kind` {kind!r}; allowed: {NORMAL_FORM_CHOICES}.")


def _fixed_ticks(ax, xt, yt):
    from matplotlib.ticker import FixedLocator, NullLocator
    ax.xaxis.set_major_locator(FixedLocator(xt))      # fixed ticks: new tick labels
    ax.yaxis.set_major_locator(FixedLocator(yt))      # would dominate a redraw
    ax.xaxis.set_minor_locator(NullLocator())
    ax.yaxis.set_minor_locator(NullLocator())


def draw_normal_form(axes, mu=0.25, kind="pitchfork", h=0.0, subcritical=False):
    """Three panels for one normal form at the parameter ``mu``.

    (a) the closed-form bifurcation diagram (stable solid, unstable dashed, critical
    points open circles) with a cursor at ``mu`` and the equilibria there (filled stable,
    open unstable); (b) the phase line: the vector field x' = f(x) (for Hopf the radial
    flow r' = mu r + l1 r^3) with arrows along the axis; (c) the eigenvalues of every
    equilibrium (for Hopf those of the origin, mu +/- i, and the radial exponent -2 mu of
    the limit cycle, crosses).
    """
    ax1, ax2, ax3 = axes
    model = normal_form_model(kind, mu, h=h, subcritical=subcritical)
    hopf = kind == "hopf"
    model.diagram(_MU_RANGE, n=201).plot(ax=ax1, color="k")
    ax1.axvline(mu, color="tab:red", lw=0.8, ls=":")
    colors = ("tab:blue", "tab:orange", "tab:green")
    here = [b for b in model.branches([mu]) if np.isfinite(b.x[0])]
    for b, col in zip(here, colors):
        face = col if b.stable[0] else "white"
        ax1.plot([mu], [b.x[0]], "o", color=col, mfc=face, ms=7, zorder=6)
    ax1.set_xlim(*_MU_RANGE)
    ax1.set_ylim((-0.1, 1.6) if hopf else (-1.6, 1.6))
    ax1.set_title(f"{model.kind}: diagram", fontsize="medium")
    _fixed_ticks(ax1, (-1, -0.5, 0, 0.5, 1), (0, 0.5, 1, 1.5) if hopf else (-1.5, 0, 1.5))
    # (b) phase line
    xs = np.linspace(0.0 if hopf else -1.6, 1.6, 161)
    if hopf:
        fx = mu * xs + model.p.l1 * xs**3
    else:
        fx = np.asarray(model.rule(0.0, (xs,), model.p)[0], dtype=float) * np.ones_like(xs)
    ax2.plot(xs, fx, color="0.3", lw=1.2)
    ax2.axhline(0.0, color="0.6", lw=0.8)
    xa = np.linspace(xs[0] + 0.05, xs[-1] - 0.05, 13)
    fa = np.interp(xa, xs, fx)
    ax2.plot(xa[fa > 0], np.zeros((fa > 0).sum()), ">", color="0.45", ms=5)
    ax2.plot(xa[fa < 0], np.zeros((fa < 0).sum()), "<", color="0.45", ms=5)
    for b, col in zip(here, colors):
        ax2.plot([b.x[0]], [0.0], "o", color=col, mfc=col if b.stable[0] else "white", ms=8,
                 zorder=6)
    ax2.set_xlim(xs[0], xs[-1])
    ax2.set_ylim(-1.5, 1.5)
    ax2.set_xlabel("r" if hopf else "x")
    ax2.set_ylabel("dr/dt" if hopf else "dx/dt")
    ax2.set_title(f"phase line at μ = {mu:.3g}", fontsize="medium")
    _fixed_ticks(ax2, (0, 0.5, 1, 1.5) if hopf else (-1.5, 0, 1.5), (-1, 0, 1))
    # (c) eigenvalues
    ax3.axvline(0.0, color="0.6", lw=0.8)
    ax3.axhline(0.0, color="0.85", lw=0.6)
    if hopf:
        ax3.plot([mu, mu], [1.0, -1.0], "o", color="tab:blue",
                 mfc="tab:blue" if mu < 0 else "white", ms=7, label="origin μ ± iω")
        cyc = [b for b in here if b.name == "limit cycle"]
        for b in cyc:
            ax3.plot([b.eigenvalue[0]], [0.0], "x", color="tab:orange", ms=8, mew=2,
                     label="limit cycle (radial)")
        ax3.legend(loc="upper left", fontsize="x-small")
    else:
        for b, col in zip(here, colors):
            ax3.plot([b.eigenvalue[0]], [0.0], "o", color=col,
                     mfc=col if b.stable[0] else "white", ms=7)
    ax3.set_xlim(-2.5, 2.5)
    ax3.set_ylim(-1.5, 1.5)
    ax3.set_xlabel("Re λ")
    ax3.set_ylabel("Im λ")
    ax3.set_title("eigenvalues", fontsize="medium")
    _fixed_ticks(ax3, (-2, -1, 0, 1, 2), (-1, 0, 1))


def draw_duffing_folds(axes, f=0.3, mu=0.1, alpha=1.0, f_max=0.6):
    """Two panels for the Duffing slow flow at forcing ``f`` and damping ``mu``.

    (a) the first-order response curve a(sigma) (stable solid, unstable dashed), its jump
    points (open circles) with arrows to where a slow sweep lands, and the cusp amplitude;
    (b) the fold curve in the (sigma, f) plane up to ``f_max`` with its cusp, on the sigma
    axis of (a), the current forcing as a horizontal line and the current jump points on it.
    """
    ax1, ax2 = axes
    flow = DuffingSlowFlow(mu=mu, alpha=alpha, f=f)
    cusp = flow.cusp()
    kap = 0.375 * alpha
    a_pk = f / (2 * mu)
    lo, hi = -1.0, max(1.0, 1.15 * kap * a_pk**2)
    rc = flow.response_curve((lo, hi), n_points=600)
    rc.plot(ax=ax1, color="k", label="response (stable solid, unstable dashed)")
    folds = rc.special("fold")
    for sp in folds:
        # where a slow sweep lands: the other equilibrium at the fold's detuning
        amps = rc.amplitudes_at(sp.value)
        land = amps[np.argmax(np.abs(amps - sp.amplitude))] if amps.size else sp.amplitude
        ax1.annotate("", xy=(sp.value, land), xytext=(sp.value, sp.amplitude),
                     arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.2})
    ax1.axhline(cusp["a"], color="tab:purple", lw=0.8, ls=":", label="cusp amplitude a_c")
    ax1.set_xlim(lo, hi)
    ax1.set_ylim(0.0, 1.1 * a_pk)
    ax1.legend(loc="upper left", fontsize="x-small")
    text = ("jumps at σ = " + ", ".join(f"{sp.value:.3f}" for sp in folds)
            if folds else "no jumps (f < f_c)")
    ax1.set_title(f"f = {f:.3g}, μ = {mu:.3g}: {text}", fontsize="medium")
    fc = flow.fold_curve(max(f_max, 1.05 * cusp["f"]), n_points=300)
    fc.plot(ax=ax2, horizontal="sigma", color="tab:red")
    ax2.axhline(f, color="0.4", lw=0.8, ls="--")
    if folds:
        ax2.plot([sp.value for sp in folds], [f] * len(folds), "o", color="k",
                 mfc="white", ms=6, zorder=6)
    ax2.set_xlim(lo, hi)                              # the same sigma axis as (a)
    ax2.set_ylim(0.0, max(f_max, 1.05 * cusp["f"]))
    ax2.set_xlabel("detuning σ")
    ax2.set_ylabel("forcing f")
    ax2.set_title(f"folds: cusp at σ_c = {cusp['sigma']:.3f}, f_c = {cusp['f']:.4f}",
                  fontsize="medium")
    from matplotlib.ticker import MaxNLocator, NullLocator
    for ax in axes:                                   # few ticks: text dominates a redraw
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())


def trace_determinant_figure(c=0.5, k=1.0):
    """Lecture 23 · 4.1: move x'' + c x' + k x = 0 through the trace–determinant plane.

    Parameters: damping c in [-3, 3] and stiffness k in [-2, 4] (per unit mass).  The point
    (τ, Δ) = (-c, k) moves on the plane (left) and the phase portrait (right) changes type
    as it crosses Δ = 0 (saddle), τ = 0 (centre: c = 0) and the parabola Δ = τ²/4
    (critical damping, ζ = c/(2√k) = 1).  See :func:`draw_trace_determinant` (which
    returns the region name).
    """
    controls = {"c": Slider("damping c", c, -3.0, 3.0, 0.05),
                "k": Slider("stiffness k", k, -2.0, 4.0, 0.05)}

    def draw(axes, c, k):
        return draw_trace_determinant(axes, c, k)

    return Figure(draw, controls, ncols=2, figsize=(9.0, 3.8), name="trace_determinant_figure",
                  lecture="Lecture 23 · 4.1")


def bifurcation_figure(mu=0.25, kind="pitchfork", h=0.0, subcritical=False):
    """Lecture 24 · 4.2: the normal forms of the fixed-point bifurcations.

    Parameters: mu in [-1, 1]; the normal form (saddle-node, transcritical, pitchfork,
    imperfect pitchfork, Hopf); the imperfection h in [-0.3, 0.3] (imperfect pitchfork
    only); super- or subcritical (pitchfork and Hopf).  See :func:`draw_normal_form`.
    Closed forms only: a redraw takes a few tens of ms.
    """
    normal_form_model(kind, mu, h=h, subcritical=subcritical)          # validate
    controls = {
        "mu": Slider("μ", mu, -1.0, 1.0, 0.01, continuous_update=True),
        "kind": Choice("normal form", NORMAL_FORM_CHOICES, kind),
        "h": Slider("imperfection h", h, -0.3, 0.3, 0.01, continuous_update=True),
        "subcritical": Choice("cubic sign", [("supercritical", False), ("subcritical", True)],
                              subcritical, style="toggle"),
    }
    return Figure(draw_normal_form, controls, ncols=3, figsize=(11.0, 3.4),
                  name="bifurcation_figure", lecture="Lecture 24 · 4.2")


def duffing_fold_figure(f=0.3, mu=0.1, alpha=1.0, f_max=0.6):
    """Lecture 24 · 4.2: jump points of the Duffing response and the cusp in (sigma, f).

    Parameters: forcing f in [0.02, f_max] and damping mu in [0.02, 0.2]; ``alpha`` (fixed,
    non-zero) is the cubic coefficient.  See :func:`draw_duffing_folds`.  Closed forms only.
    """
    if not 0.02 <= f <= f_max:
        raise ValueError(f"`f` = {f!r} is outside the allowed range [0.02, {f_max}].")
    if not 0.02 <= mu <= 0.2:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [0.02, 0.2].")
    if alpha == 0:
        raise ValueError("`alpha` must be non-zero.")

    def draw(axes, f, mu):
        draw_duffing_folds(axes, f=f, mu=mu, alpha=alpha, f_max=f_max)

    controls = {"f": Slider("forcing f", f, 0.02, f_max, 0.005),
                "mu": Slider("damping μ", mu, 0.02, 0.2, 0.005)}
    return Figure(draw, controls, ncols=2, figsize=(10.0, 3.8), name="duffing_fold_figure",
                  lecture="Lecture 24 · 4.2")


# ---- Lectures 25-26: periodic response ----
def _segments_at(branch, value):
    """(k, s) for every segment k of ``branch`` crossing ``value`` (s in [0, 1] along it)."""
    lam = branch.lam
    out = []
    for k in range(lam.size - 1):
        a, b = lam[k], lam[k + 1]
        if a != b and min(a, b) <= value <= max(a, b):
            out.append((k, (value - a) / (b - a)))
    return out


def _orbit_table(system, branch, n_points=121):
    """One period of the orbit at every point of ``branch``: array (2, n_points, n_branch)."""
    from ..simulate import simulate
    m = int((branch.problem or {}).get("period_multiple", 1))
    t0 = float((branch.problem or {}).get("t0", 0.0))
    out = np.empty((2, n_points, branch.n_points))
    for k, lam in enumerate(branch.lam):
        s = system.with_params(**{branch.param: float(lam)})
        T = m * s.period
        out[:, :, k] = simulate(s, branch.u[:, k], (t0, t0 + T), n_points=n_points,
                                rtol=1e-8, atol=1e-10).x[:2]
    return out


def _orbits_at(branch, table, value, max_orbits=3):
    """The orbits of ``branch`` at parameter ``value``, interpolated between the branch
    points of each segment that crosses it: list of (x, v, stable, multipliers)."""
    out = []
    for k, th in _segments_at(branch, value)[:max_orbits]:
        xy = table[:, :, k] + th * (table[:, :, k + 1] - table[:, :, k])
        mu = branch.eigenvalues[:, k] + th * (branch.eigenvalues[:, k + 1] - branch.eigenvalues[:, k])
        out.append((xy[0], xy[1], bool(branch.stable[k if th < 0.5 else k + 1]), mu))
    return out


def _unit_circle(ax):
    th = np.linspace(0.0, 2 * np.pi, 241)
    ax.plot(np.cos(th), np.sin(th), color="0.5", lw=1.0)
    ax.axhline(0.0, color="0.85", lw=0.6)
    ax.axvline(0.0, color="0.85", lw=0.6)
    ax.set_xlim(-1.6, 1.6)
    ax.set_ylim(-1.25, 1.25)
    ax.set_aspect("equal")
    ax.set_xlabel("Re μ")
    ax.set_ylabel("Im μ")


_ORBIT_COLORS = ("tab:blue", "tab:orange", "tab:green")


def draw_floquet_response(axes, Omega, system, branch, table=None):
    """Three panels of a forced response branch at the frequency cursor ``Omega``.

    (a) the response curve (stable solid, unstable dashed) with its cyclic folds and a
    cursor; (b) the Floquet multipliers of each orbit at ``Omega`` with the unit circle;
    (c) the orbits in the phase plane (stable solid, unstable dashed).
    """
    ax1, ax2, ax3 = axes
    branch.plot(ax=ax1, color="k", annotate=False)
    for sp in branch.special_points:
        ax1.plot([sp.lam], [sp.amplitude], "o", color="k", mfc="white", ms=6, zorder=5)
    ax1.axvline(Omega, color="tab:red", lw=0.9)
    ax1.set_xlabel(f"forcing frequency {branch.param}")
    ax1.set_ylabel("amplitude")
    _unit_circle(ax2)
    if table is None:
        table = _orbit_table(system, branch)
    orbits = _orbits_at(branch, table, Omega)
    for (x, v, stable, mu), col in zip(orbits, _ORBIT_COLORS):
        _draw_orbit_at_cursor(ax2, ax3, x, v, stable, mu, col)
        a = 0.5 * (x.max() - x.min())
        ax1.plot([Omega], [a], "o", color=col, ms=6, mfc=col if stable else "white", zorder=6)
    _label_orbit_panels(axes, system, f"{branch.param} = {Omega:.3f}", len(orbits))


def _draw_orbit_at_cursor(ax_mult, ax_phase, x, v, stable, mu, color):
    """One orbit at the cursor: its phase curve (stable solid) and its multipliers."""
    from ..plotting import STABLE, UNSTABLE
    ax_phase.plot(x, v, color=color, **(STABLE if stable else UNSTABLE))
    ax_mult.plot(mu.real, mu.imag, "x" if stable else "o", color=color, ms=8, mew=2, mfc="none")


def _label_orbit_panels(axes, system, where, n_orbits):
    """Titles and sparse ticks of the (branch, multipliers, phase plane) panels."""
    from matplotlib.ticker import MaxNLocator, NullLocator
    _, ax2, ax3 = axes
    ax2.set_title(f"multipliers at {where}", fontsize="medium")
    ax3.set_xlabel(system.states[0])
    ax3.set_ylabel(system.states[1])
    ax3.set_title(f"{n_orbits} periodic orbit(s)", fontsize="medium")
    for ax in axes:
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())


def floquet_response_figure(Omega=1.2, system=None, branch=None):
    """Lecture 25 · 4.3: the Duffing response with a frequency cursor and its multipliers.

    Parameters: the cursor ``Omega`` within the range of the branch.  ``system`` defaults to
    ``Duffing(delta=0.1, alpha=1, beta=0.3, gamma=0.2)`` and ``branch`` to its periodic
    response continued over omega in [1.0, 1.5] (:func:`nvlib.continue_periodic_orbits`,
    with orbit amplitudes); pass both to reuse a branch already computed.  A redraw only
    integrates the (up to three) orbits at the cursor over one period.  See
    :func:`draw_floquet_response`.
    """
    from ..continuation import continue_periodic_orbits
    from ..models import Duffing
    from ..shooting import shoot
    if system is None:
        system = Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.0)
    if branch is None:
        orbit = shoot(system, [0.0, 1.0])
        branch = continue_periodic_orbits(system, "omega", orbit.x0, (1.0, 1.5), ds=0.05,
                                          ds_max=0.1, rtol=1e-8, atol=1e-10)
        branch = branch.with_orbit_amplitudes(system)
    lo, hi = float(branch.lam.min()), float(branch.lam.max())
    if not lo <= Omega <= hi:
        raise ValueError(f"`Omega` = {Omega!r} is outside the branch range [{lo:g}, {hi:g}].")
    controls = {"Omega": Slider("forcing frequency Ω", Omega, lo, hi, (hi - lo) / 200)}
    table = _orbit_table(system, branch)

    def draw(axes, Omega):
        draw_floquet_response(axes, Omega, system, branch, table)

    return Figure(draw, controls, ncols=3, figsize=(12.0, 3.6), name="floquet_response_figure",
                  lecture="Lecture 25 · 4.3")


def draw_periodic_bifurcation(axes, gamma, system, branches, tables=None):
    """Three panels along the branches of a forced orbit at the forcing cursor ``gamma``.

    (a) the branches (amplitude of each orbit against the parameter; stable solid, unstable
    dashed) with their special points and a cursor; (b) the multipliers of each orbit at
    ``gamma`` (of its own map: T for the period-1 orbit, 2T for the doubled one); (c) the
    orbits in the phase plane.
    """
    ax1, ax2, ax3 = axes
    _unit_circle(ax2)
    n_orbits = 0
    if tables is None:
        tables = [_orbit_table(system, br) for br in branches]
    for br, tab, col in zip(branches, tables, _ORBIT_COLORS):
        br.plot(ax=ax1, color=col, annotate=False)
        for sp in br.special_points:
            ax1.plot([sp.lam], [sp.amplitude], "o", color=col, mfc="white", ms=6, zorder=5)
        for x, v, stable, mu in _orbits_at(br, tab, gamma, max_orbits=2):
            n_orbits += 1
            _draw_orbit_at_cursor(ax2, ax3, x, v, stable, mu, col)
    ax1.axvline(gamma, color="tab:red", lw=0.9)
    ax1.set_ylabel("amplitude")
    _label_orbit_panels(axes, system, f"{branches[0].param} = {gamma:.4f}", n_orbits)


def periodic_bifurcation_figure(gamma=0.25, system=None, branches=None):
    """Lecture 26 · 4.4: move the forcing of the two-well Duffing through period doubling.

    Parameters: the forcing cursor ``gamma`` within the range of the branches.  ``system``
    defaults to ``Duffing(delta=0.3, alpha=-1, beta=1, omega=1.2)`` and ``branches`` to its
    in-well period-1 orbit continued over gamma in [0.2, 0.28] and the period-2 branch
    switched onto at its period doubling (:func:`nvlib.switch_branch`), both with orbit
    amplitudes; pass both to reuse branches already computed.  A redraw integrates the
    orbits at the cursor only.  See :func:`draw_periodic_bifurcation`.
    """
    from ..continuation import continue_periodic_orbits, switch_branch
    from ..models import Duffing
    if system is None:
        system = Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    if branches is None:
        br1 = continue_periodic_orbits(system, "gamma", [1.1, 0.4], (0.2, 0.28), ds=0.02,
                                       ds_max=0.05, rtol=1e-8, atol=1e-10)
        (pd,) = br1.special("period doubling")
        br2 = switch_branch(system, br1, pd, ds=0.005, ds_max=0.02)
        branches = (br1.with_orbit_amplitudes(system), br2.with_orbit_amplitudes(system))
    branches = tuple(branches)
    lo = min(float(b.lam.min()) for b in branches)
    hi = max(float(b.lam.max()) for b in branches)
    if not lo <= gamma <= hi:
        raise ValueError(f"`gamma` = {gamma!r} is outside the branch range [{lo:g}, {hi:g}].")
    controls = {"gamma": Slider(f"forcing {branches[0].param}", gamma, lo, hi, (hi - lo) / 200,
                                readout_format=".4f")}
    tables = [_orbit_table(system, br) for br in branches]

    def draw(axes, gamma):
        draw_periodic_bifurcation(axes, gamma, system, branches, tables)

    return Figure(draw, controls, ncols=3, figsize=(12.0, 3.6),
                  name="periodic_bifurcation_figure", lecture="Lecture 26 · 4.4")


# ---- Lecture 27: routes to chaos ----
#: The dashboard's default: the two-well Duffing x'' + 0.3x' - x + x^3 = gamma cos 1.2t
#: from the period-1 orbit in a well to cross-well chaos (lecture 27).
CHAOS_DASHBOARD_DEFAULTS = dict(delta=0.3, alpha=-1.0, beta=1.0, omega=1.2,
                                gamma_range=(0.25, 0.42), n_values=171)


def default_chaos_survey(n_values=None, n_record=96):
    """The survey behind :func:`chaos_dashboard_figure` (about 0.5 s once compiled)."""
    from ..models import Duffing
    from ..routes import chaos_survey
    d = CHAOS_DASHBOARD_DEFAULTS
    duff = Duffing(delta=d["delta"], alpha=d["alpha"], beta=d["beta"], gamma=0.3,
                   omega=d["omega"])
    n = d["n_values"] if n_values is None else int(n_values)
    return chaos_survey(duff, "gamma", np.linspace(*d["gamma_range"], n), [1.0, 0.0],
                        n_transient=300, n_record=n_record, n_lyapunov=200)


def _orbit_image(survey, state=0, n_bins=220):
    """2-D histogram (n_bins, n_values) of the section points: the orbit diagram as an
    image, drawn in a millisecond instead of a scatter of every point."""
    y = survey.points[:, :, state]
    lo, hi = np.nanmin(y), np.nanmax(y)
    pad = 0.03 * (hi - lo + 1e-12)
    edges = np.linspace(lo - pad, hi + pad, n_bins + 1)
    img = np.zeros((n_bins, survey.values.size))
    for j, row in enumerate(y):
        row = row[np.isfinite(row)]
        img[:, j] = np.histogram(row, edges)[0] > 0
    return img, (edges[0], edges[-1])


def draw_chaos_dashboard(axes, survey, value, image=None, n_periods=12):
    """Six panels at the cursor ``value`` of a :class:`nvlib.ChaosSurvey`.

    (a) the orbit diagram (section points against the parameter) with the cursor; (b) the
    largest Lyapunov exponent against the parameter; (c) the Poincaré section at the
    cursor; (d) the last ``n_periods`` forcing periods of x(t); (e) the amplitude spectrum
    of x (log scale, forcing frequency marked); (f) the phase portrait with the section
    points.  Nothing is computed: the cursor picks the nearest precomputed value (a
    ``ValueError`` naming ``value`` when it lies outside the survey).
    """
    from matplotlib.ticker import MaxNLocator, NullLocator
    lo, hi = float(survey.values[0]), float(survey.values[-1])
    if not lo <= value <= hi:
        raise ValueError(f"`value` = {value!r} is outside the precomputed range [{lo:g}, {hi:g}] "
                         f"of {survey.param}.")
    i = survey.index(value)
    v = float(survey.values[i])
    img, ylim = _orbit_image(survey) if image is None else image
    ax = axes.ravel() if hasattr(axes, "ravel") else axes
    a, b, c, d, e, f = ax[:6]
    a.imshow(img, origin="lower", aspect="auto", cmap="Greys", interpolation="nearest",
             extent=(lo, hi, ylim[0], ylim[1]), vmin=0, vmax=1)
    a.axvline(v, color="tab:red", lw=1)
    a.set_xlabel(survey.param)
    a.set_ylabel(f"{survey.states[0]} (section)")
    lam = survey.lyapunov
    b.plot(survey.values, lam, "k-", lw=0.8)
    b.axhline(0.0, color="0.6", lw=0.8)
    b.axvline(v, color="tab:red", lw=1)
    b.plot([v], [lam[i]], "o", color="tab:red", ms=4)
    b.set_xlim(lo, hi)
    b.set_xlabel(survey.param)
    b.set_ylabel("λ1 (1/s)")
    P = survey.points[i]
    c.plot(P[:, 0], P[:, 1], ".", color="k", ms=2.5)
    c.set_xlabel(survey.states[0])
    c.set_ylabel(f"{survey.states[1]} (section)")
    n_per = (survey.t.size - 1) // survey.points.shape[1]
    k = n_periods * n_per
    t, x = survey.t[-k - 1:], survey.x[:, -k - 1:, i]
    d.plot(t, x[0], "k-", lw=0.8)
    d.set_xlabel("t (s)")
    d.set_ylabel(survey.states[0])
    w, A = survey.frequencies, survey.spectra[:, i]
    keep = w <= 4 * survey.forcing_frequency
    e.semilogy(w[keep], np.maximum(A[keep], 1e-6), "k-", lw=0.8)
    e.axvline(survey.forcing_frequency, color="tab:blue", lw=0.8, ls="--")
    e.set_ylim(1e-4, 3.0)
    e.set_yticks([1e-4, 1e-2, 1.0])
    e.set_xlabel("ω (rad/s)")
    e.set_ylabel("amplitude of x")
    f.plot(x[0], x[1], "-", color="0.5", lw=0.6)
    f.plot(P[-n_periods:, 0], P[-n_periods:, 1], "o", color="tab:red", ms=3)
    f.set_xlabel("phase portrait (axes of the section)")
    box = (min(x[0].min(), P[:, 0].min()), max(x[0].max(), P[:, 0].max()),
           min(x[1].min(), P[:, 1].min()), max(x[1].max(), P[:, 1].max()))
    pad = 0.05 * max(box[1] - box[0], box[3] - box[2], 1e-9)
    for axis in (c, f):                    # the section on the axes of the whole orbit
        axis.set_xlim(box[0] - pad, box[1] + pad)
        axis.set_ylim(box[2] - pad, box[3] + pad)
    kind = "chaotic" if lam[i] > 0.01 else "periodic" if lam[i] < -0.005 else "marginal"
    b.set_title(f"λ1 = {lam[i]:+.3f} 1/s at {survey.param} = {v:.4f}: {kind}", fontsize="medium")
    from .core import plain_log_formatter
    e.yaxis.set_major_formatter(plain_log_formatter())
    f.set_xticks([])
    f.set_yticks([])
    for axis in ax[:5]:              # few ticks, no minor ones: text dominates a redraw
        for which in (axis.xaxis, axis.yaxis):
            if axis is not e or which is axis.xaxis:
                which.set_major_locator(MaxNLocator(3, min_n_ticks=2))
            which.set_minor_locator(NullLocator())
        axis.tick_params(labelsize="small")
    a.figure.subplots_adjust(left=0.07, right=0.98, bottom=0.1, top=0.93, wspace=0.32, hspace=0.5)
    return kind


def chaos_dashboard_figure(survey=None, value=0.32):
    """Lecture 27 · 4.5: orbit diagram, largest Lyapunov exponent and the response at a cursor.

    ``survey`` is a :class:`nvlib.ChaosSurvey` (default: :func:`default_chaos_survey`, the
    two-well Duffing x'' + 0.3x' - x + x^3 = gamma cos 1.2t for gamma in [0.25, 0.42]),
    computed once when the figure is built; the cursor ``value`` (within the survey's
    range) only selects what is redrawn.  See :func:`draw_chaos_dashboard`.
    """
    survey = default_chaos_survey() if survey is None else survey
    lo, hi = float(survey.values[0]), float(survey.values[-1])
    if not lo <= value <= hi:
        raise ValueError(f"`value` = {value!r} is outside the precomputed range [{lo:g}, {hi:g}] "
                         f"of {survey.param}.")
    image = _orbit_image(survey)
    step = float(np.min(np.diff(survey.values)))

    def draw(axes, value):
        return draw_chaos_dashboard(axes, survey, value, image=image)

    controls = {"value": Slider(f"cursor {survey.param}", value, lo, hi, step,
                                readout_format=".4f")}
    fig = Figure(draw, controls, nrows=2, ncols=3, figsize=(10.5, 5.4),
                 name="chaos_dashboard_figure", lecture="Lecture 27 · 4.5")
    fig.survey = survey
    return fig
