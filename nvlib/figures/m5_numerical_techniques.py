"""Figures of Module 5 -- Numerical techniques (lectures 28-30).

Fixed-step integrators, the harmonic-balance response curve with its jumps, live basins
of attraction and Poincare sections.

Every figure is built by a function ``<name>_figure(...)`` returning a
:class:`nvlib.figures.core.Figure`: ``draw(axes, **values)``, the data it needs and the
table of its parameters; ``.render(**values)`` gives a static matplotlib figure.  No
ipywidgets here: the explorers of :mod:`nvlib.widgets.m5_numerical_techniques` wrap these figures.
"""
from __future__ import annotations

import math

import numpy as np

from .core import Figure, dropdown, slider

__all__ = ["basin_figure", "poincare_figure", "integrator_figure", "response_curve_figure"]


def basin_figure(n=90, t_span=40.0):
    """Lecture 30 · 5.3: basins of the unforced two-well Duffing recomputed as damping changes.

    x'' + delta x' - x + x^3 = 0 on an ``n`` x ``n`` grid of initial conditions in
    [-2, 2]^2, each labelled by the well it settles in (the attractors are the stable
    fixed points (+/-1, 0), found once).  Smaller damping winds the basins into thinner
    spirals.
    """
    from ..basins import basin_of_attraction
    from ..models import Duffing

    def draw(ax, delta):
        duff = Duffing(delta=delta, alpha=-1.0, beta=1.0)
        basin = basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1.0, 0.0], [1.0, 0.0]], n=n,
                                    t_span=t_span, dt=0.05, tol=0.15)
        basin.plot(ax=ax)
        ax.set_title(f"δ = {delta:.3g}: basin of x = -1 (blue) and x = +1 (orange); "
                     f"unresolved {basin.unresolved_fraction:.1%}", fontsize="small")

    return Figure(draw, {"delta": slider("damping δ", 0.25, 0.05, 1.0)}, figsize=(5.6, 4.6),
                  name="basin_figure", lecture="Lecture 30 · 5.3")


def poincare_figure(n_points=600, n_transient=100, steps_per_period=100):
    """Lecture 30 · 5.3: stroboscopic Poincare section of the forced two-well Duffing.

    x'' + 0.15 x' - x + x^3 = gamma cos(omega t): move gamma through period-1, period
    doubling and the strange attractor (gamma near 0.3 at omega = 1).
    """
    from ..maps import StroboscopicMap
    from ..models import Duffing

    def draw(ax, gamma, omega):
        duff = Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=gamma, omega=omega)
        orbit = StroboscopicMap(duff, steps_per_period).iterate([1.0, 0.0], n_points,
                                                               n_transient=n_transient)
        orbit.plot(ax=ax, s=2.0)
        ax.set_xlim(-2.0, 2.0)
        ax.set_ylim(-1.5, 1.5)
        status = "" if orbit.success else " (escaped)"
        ax.set_title(f"γ = {gamma:.3g}, ω = {omega:.3g}: {n_points} section points{status}",
                     fontsize="small")

    controls = {"gamma": slider("forcing γ", 0.30, 0.01, 0.5),
                "omega": slider("frequency ω", 1.0, 0.5, 1.5)}
    return Figure(draw, controls, figsize=(5.6, 4.6), name="poincare_figure",
                  lecture="Lecture 30 · 5.3")


def integrator_figure(method="rk4", dt=0.25, periods=5):
    """Lecture 28 · 5.1: one fixed-step scheme on x'' + x = 0 against the exact solution.

    Controls: the step h (first control) and the scheme (one of
    :data:`nvlib.numerics.FIXED_STEP_METHODS`).  Left: x(t) of the scheme (its steps as
    dots when there are few) over ``periods`` periods from (x, v) = (1, 0), with the exact
    cos t; right: the energy error E_n - E_0 (E = (x^2 + v^2)/2).  Explicit Euler gains
    energy at every step, RK4 loses a little and turns unstable beyond h = 2 sqrt 2, the
    symplectic schemes keep the error bounded.  The schemes are the hand-written teaching
    versions of :mod:`nvlib.numerics`.
    """
    from matplotlib.ticker import MaxNLocator
    from ..models import LinearSDOF
    from ..numerics import FIXED_STEP_METHODS, fixed_step
    if method not in FIXED_STEP_METHODS:
        raise ValueError(f"`method` must be one of {FIXED_STEP_METHODS}, got {method!r}.")
    if not 1 <= periods <= 20:
        raise ValueError(f"`periods` = {periods!r} is outside the allowed range [1, 20].")
    osc = LinearSDOF(m=1.0, k=1.0)
    t_span = 2 * math.pi * periods
    t_fine = np.linspace(0.0, t_span, 600)

    def draw(axes, dt, method):
        ax1, ax2 = axes
        traj = fixed_step(osc, [1.0, 0.0], t_span, dt, method, max_amplitude=1e12)
        x, v = traj.x
        err = np.abs(x - np.cos(traj.t)).max()
        dE = 0.5 * (x * x + v * v) - 0.5
        ax1.plot(t_fine, np.cos(t_fine), color="0.6", lw=1.2, label="exact cos t")
        ax1.plot(traj.t, x, ".-" if traj.t.size <= 400 else "-", ms=3, lw=0.8, label=method)
        ax1.set_ylim(-2.5, 2.5)
        ax1.set_xlabel("t")
        ax1.set_ylabel("x")
        ax1.legend(loc="lower left", fontsize="small")
        ax1.set_title(y=1.0, label=f"h = {traj.extras['dt']:.3g}: max |x - cos t| = {err:.2g}"
                      + ("" if traj.success else " (escaped)"))
        ax2.plot(traj.t, dE, color="tab:red", lw=1)
        ax2.axhline(0.0, color="0.6", lw=0.8)
        ax2.set_xlabel("t")
        ax2.set_ylabel("energy error E - E0")
        for ax in axes:                   # fewer tick labels: text dominates a redraw
            ax.xaxis.set_major_locator(MaxNLocator(5))
            ax.yaxis.set_major_locator(MaxNLocator(5))
        ax2.set_title(y=1.0, label=f"{traj.nfev} rule calls, final E - E0 = {dE[-1]:.2g}")

    controls = {"dt": slider("step h", dt, 0.05, 3.0, 0.01),
                "method": dropdown(options=list(FIXED_STEP_METHODS), value=method,
                                     description="scheme", width="260px")}
    return Figure(draw, controls, ncols=2, figsize=(8.0, 3.4), name="integrator_figure",
                  lecture="Lecture 28 · 5.1")


def response_curve_figure(gamma=0.2, delta=0.1, alpha=1.0, beta=0.3, Omega_max=2.5):
    """Lecture 29 · 5.2: the Duffing response curve by harmonic balance, with its jumps.

    x'' + delta x' + alpha x + beta x^3 = gamma cos(Omega t).  Controls: forcing amplitude
    gamma and damping delta (alpha, beta fixed).  The one-term harmonic-balance curve of
    :func:`nvlib.harmonic_balance.duffing_frequency_response` is drawn stable solid and
    unstable dashed, with the backbone Omega^2 = alpha + 3 beta a^2 / 4.  At each fold an
    arrow shows where a slow sweep lands: from the fold at the larger Omega a sweep up
    drops to the lower branch, from the other one a sweep down jumps to the upper branch.
    Closed form throughout (no integration), so a redraw takes a few milliseconds.
    """
    from ..harmonic_balance import duffing_frequency_response
    from ..models import Duffing
    if not 0.01 <= gamma <= 0.5:
        raise ValueError(f"`gamma` = {gamma!r} is outside the allowed range [0.01, 0.5].")
    if not 0.05 <= delta <= 0.6:
        raise ValueError(f"`delta` = {delta!r} is outside the allowed range [0.05, 0.6].")
    if not (alpha > 0 and Omega_max > 0):
        raise ValueError(f"`alpha` and `Omega_max` must be > 0, got {alpha!r}, {Omega_max!r}.")

    def draw(ax, gamma, delta):
        duff = Duffing(delta=delta, alpha=alpha, beta=beta, gamma=gamma)
        fr = duffing_frequency_response(duff, n_points=1200)      # whole curve: no cut-off folds
        top = 1.15 * float(fr.amplitude.max())
        fr.plot(ax=ax, color="k", label="harmonic balance (stable solid, unstable dashed)")
        a = np.linspace(0.0, top, 150)
        with np.errstate(invalid="ignore"):
            ax.plot(np.sqrt(alpha + 0.75 * beta * a**2), a, ":", color="0.5", label="backbone")
        text = []
        for W, a_fold in sorted((p.value, p.amplitude) for p in fr.special("fold")):
            amps = fr.amplitudes_at(W)
            if amps.size > 1:
                land = float(amps[np.argmax(np.abs(amps - a_fold))])
                ax.annotate("", xy=(W, land), xytext=(W, a_fold),
                            arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.2})
                text.append(f"{W:.3f} ({'up' if land > a_fold else 'down'})")
            ax.plot([W], [a_fold], "o", color="tab:red", markerfacecolor="white")
        ax.set_xlim(0.0, Omega_max)
        ax.set_ylim(0.0, top)
        ax.legend(loc="upper left", fontsize="small")
        ax.set_title(f"γ = {gamma:.3g}, δ = {delta:.3g}: " + (
            "jumps at Ω = " + ", ".join(text) if text else "no jumps (single-valued curve)"),
            fontsize="medium")

    controls = {"gamma": slider("forcing γ", gamma, 0.01, 0.5),
                "delta": slider("damping δ", delta, 0.05, 0.6)}
    return Figure(draw, controls, figsize=(6.4, 4.0), name="response_curve_figure",
                  lecture="Lecture 29 · 5.2")
