"""Lecture 24 (4.2) figures and explorers: bifurcations of fixed points.

Plain figure functions ``draw_*(axes, **values)`` (matplotlib only, usable for a static
figure or a handout) and the explorers built on them with :class:`nvlib.widgets.Explorer`.
Nothing here imports ipywidgets at module import: the controls are made when an explorer
is built.

* :func:`draw_normal_form` / :func:`bifurcation_explorer`: a normal form chosen by name;
  its closed-form diagram with a cursor at mu, the phase line (or the radial flow of Hopf)
  at that mu and the eigenvalues of every equilibrium in the complex plane.
* :func:`draw_duffing_folds` / :func:`duffing_fold_explorer`: the first-order response
  curve of the forced Duffing oscillator (stable solid, unstable dashed, jump points) and
  the fold curve in the (sigma, f) plane with its cusp, both in closed form
  (:meth:`nvlib.DuffingSlowFlow.response_curve`, :meth:`~nvlib.DuffingSlowFlow.fold_curve`).
"""
from __future__ import annotations

import numpy as np

from .bifurcation import DuffingSlowFlow, Hopf, ImperfectPitchfork, Pitchfork, SaddleNode, \
    Transcritical
from .plotting import plot_branch

__all__ = ["NORMAL_FORM_CHOICES", "normal_form_model", "draw_normal_form",
           "bifurcation_explorer", "draw_duffing_folds", "duffing_fold_explorer"]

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


def bifurcation_explorer(mu=0.25, kind="pitchfork", h=0.0, subcritical=False):
    """Lecture 24: explore the normal forms of the fixed-point bifurcations.

    Controls: mu in [-1, 1]; the normal form (saddle-node, transcritical, pitchfork,
    imperfect pitchfork, Hopf); the imperfection h in [-0.3, 0.3] (imperfect pitchfork
    only); super- or subcritical (pitchfork and Hopf).  See :func:`draw_normal_form`.
    Closed forms only: a redraw takes a few tens of ms.
    """
    import ipywidgets as w
    from .widgets.core import Explorer, slider
    normal_form_model(kind, mu, h=h, subcritical=subcritical)          # validate
    controls = {
        "mu": slider("μ", mu, -1.0, 1.0, 0.01, continuous_update=True),
        "kind": w.Dropdown(options=list(NORMAL_FORM_CHOICES), value=kind,
                           description="normal form"),
        "h": slider("imperfection h", h, -0.3, 0.3, 0.01, continuous_update=True),
        "subcritical": w.ToggleButtons(options=[("supercritical", False),
                                                ("subcritical", True)], value=subcritical,
                                       description="cubic sign"),
    }
    return Explorer(draw_normal_form, controls, ncols=3, figsize=(11.0, 3.4))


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
    for j in rc.jumps:
        # where a slow sweep lands: the other equilibrium at the fold's detuning
        k = np.flatnonzero(np.diff(np.sign(rc.sigma - j["sigma"])) != 0)
        amps = rc.a[k] + (rc.a[k + 1] - rc.a[k]) * (j["sigma"] - rc.sigma[k]) / (
            rc.sigma[k + 1] - rc.sigma[k])
        land = amps[np.argmax(np.abs(amps - j["a"]))] if amps.size else j["a"]
        ax1.annotate("", xy=(j["sigma"], land), xytext=(j["sigma"], j["a"]),
                     arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.2})
    ax1.axhline(cusp["a"], color="tab:purple", lw=0.8, ls=":", label="cusp amplitude a_c")
    ax1.set_xlim(lo, hi)
    ax1.set_ylim(0.0, 1.1 * a_pk)
    ax1.legend(loc="upper left", fontsize="x-small")
    text = ("jumps at σ = " + ", ".join(f"{j['sigma']:.3f}" for j in rc.jumps)
            if rc.jumps else "no jumps (f < f_c)")
    ax1.set_title(f"f = {f:.3g}, μ = {mu:.3g}: {text}", fontsize="medium")
    fc = flow.fold_curve(max(f_max, 1.05 * cusp["f"]), n_points=300)
    fc.plot(ax=ax2, horizontal="sigma", color="tab:red")
    ax2.axhline(f, color="0.4", lw=0.8, ls="--")
    if rc.jumps:
        ax2.plot([j["sigma"] for j in rc.jumps], [f] * len(rc.jumps), "o", color="k",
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


def duffing_fold_explorer(f=0.3, mu=0.1, alpha=1.0, f_max=0.6):
    """Lecture 24: jump points of the Duffing response and the cusp in the (sigma, f) plane.

    Controls: forcing f in [0.02, f_max] and damping mu in [0.02, 0.2]; alpha fixed
    (argument).  See :func:`draw_duffing_folds`.  Closed forms only.
    """
    from .widgets.core import Explorer, slider
    if not 0.02 <= f <= f_max:
        raise ValueError(f"`f` = {f!r} is outside the allowed range [0.02, {f_max}].")
    if not 0.02 <= mu <= 0.2:
        raise ValueError(f"`mu` = {mu!r} is outside the allowed range [0.02, 0.2].")
    if alpha == 0:
        raise ValueError("`alpha` must be non-zero.")

    def draw(axes, f, mu):
        draw_duffing_folds(axes, f=f, mu=mu, alpha=alpha, f_max=f_max)

    controls = {"f": slider("forcing f", f, 0.02, f_max, 0.005),
                "mu": slider("damping μ", mu, 0.02, 0.2, 0.005)}
    return Explorer(draw, controls, ncols=2, figsize=(10.0, 3.8))
