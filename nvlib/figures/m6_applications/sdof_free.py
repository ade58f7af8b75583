r"""Figures of Module 6, lectures 31-32: conservative oscillators with cubic, quadratic and cubic nonlinearity.

* Lecture 31 · 6.1: :func:`duffing_backbone_figure` -- the backbones of the hardening or
  softening Duffing oscillator (exact, Lindstedt--Poincaré 1st and 2nd order, one-term
  harmonic balance) with a cursor at the release amplitude, the potential with the energy
  level and the saddles, and the time history (exact cn against the one-term
  approximation, or the simulated escape above the saddle) (:func:`draw_duffing_backbone`).

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import numpy as np

from ..core import Figure, Slider

__all__ = ["duffing_backbone_figure", "draw_duffing_backbone"]


def draw_duffing_backbone(axes, alpha, amplitude, omega0=1.0, a_max=1.5):
    r"""Backbones, potential and time history of :math:`\ddot u + \omega_0^2u + \alpha u^3 = 0`.

    Left: frequency against release amplitude by the exact elliptic formula, LP1, LP2 and
    one-term harmonic balance (:func:`nvlib.compare_backbones`, closed forms only), up to
    ``a_max`` or just below the saddle; the cursor marks ``amplitude``.  Middle: the
    potential :math:`\omega_0^2u^2/2 + \alpha u^4/4`, the energy level of the release and
    the saddles (:func:`nvlib.well_escape`).  Right: over three linear periods, the exact
    response :math:`a\,\mathrm{cn}` (:func:`nvlib.duffing_free_response`) against LP1's
    :math:`a\cos\omega_{LP1}t`; above the saddle, the simulated trajectory escaping
    (:func:`nvlib.simulate`, reported ``status="escaped"``).

    Returns
    -------
    str
        ``"bounded"`` or the simulation's status (``"escaped"``).
    """
    from ...conservative import duffing_free_frequency, duffing_free_response
    from ...free_oscillations import compare_backbones, well_escape
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, LinearLocator, NullLocator
    ax1, ax2, ax3 = axes
    alpha, a = float(alpha), float(amplitude)
    esc = well_escape(alpha, 0.0, omega0)
    a_s = esc.max_amplitude[1]
    top = min(a_max, 0.995 * a_s)
    grid = np.linspace(top / 60, top, 60)
    cmp = compare_backbones(grid, alpha, 0.0, omega0, methods=("exact", "LP1", "LP2", "HB1"))
    cmp.plot(ax=ax1)
    bounded = abs(a) < a_s
    if np.isfinite(a_s):
        ax1.axhline(a_s, color="tab:red", lw=0.8, ls=":")
    if bounded:
        w = duffing_free_frequency(a, alpha, omega0)
        ax1.plot([w / omega0], [a], "o", color="k", ms=7, zorder=5)
        ax1.set_title(f"α = {alpha:.3g}: ω/ω0 = {w / omega0:.4f} at a = {a:.3g}",
                      fontsize="medium")
    else:
        ax1.set_title(f"α = {alpha:.3g}: a = {a:.3g} is above the saddle", fontsize="medium")
    ax1.set_ylim(0.0, 1.6)
    ax1.set_xlim(0.4, 1.8)
    ax1.legend(fontsize="x-small", loc="upper right" if alpha < 0 else "upper left",
               frameon=False)
    # potential and energy
    u_lim = 2.0
    u = np.linspace(-u_lim, u_lim, 301)
    F = esc.potential(u)
    h = float(esc.potential(a))
    ax2.plot(u, F, color="k")
    ax2.axhline(h, color="tab:blue" if bounded else "tab:red", lw=1.2)
    for s in esc.saddles:
        ax2.plot([s], [esc.barrier], "x", color="tab:red", ms=8, mew=2)
    ax2.plot([a], [h], "o", color="k", ms=6, zorder=5)
    ax2.set_ylim(-0.25, max(np.ceil(12.5 * h) / 10, 0.35))
    ax2.set_xlabel("u")
    ax2.set_ylabel("potential F(u)")
    ax2.set_title(("inside the well" if bounded else "released outside the well")
                  + (f": barrier {esc.barrier:.3g}" if np.isfinite(esc.barrier) else ""),
                  fontsize="medium")
    # time history
    T0 = 2 * np.pi / omega0
    t = np.linspace(0.0, 3 * T0, 400)
    if bounded:
        ax3.plot(t, duffing_free_response(t, a, alpha, omega0), color="k", lw=2)
        w1 = omega0 + 3 * alpha * a**2 / (8 * omega0)
        ax3.plot(t, a * np.cos(w1 * t), color="tab:blue", ls="--")
        ax3.set_title("exact (black) and LP1 (dashed)", fontsize="medium")
        ax3.set_ylim(-1.6, 1.6)
        status = "bounded"
    else:
        from ...models import Duffing
        from ...simulate import simulate
        traj = simulate(Duffing(delta=0.0, alpha=omega0**2, beta=alpha), [a, 0.0], 3 * T0,
                        n_points=400, max_amplitude=3 * u_lim)
        ax3.plot(traj.t, traj.x[0], color="tab:red")
        ax3.set_title(f"simulated: {traj.status}", fontsize="medium")
        ax3.set_ylim(-6.0, 6.0)
        status = traj.status
    ax3.set_xlim(0.0, 3 * T0)
    ax3.set_xlabel("t (s)")
    ax3.set_ylabel("u")
    ax2.set_xlim(-u_lim, u_lim)
    for ax, xt in ((ax1, (0.5, 1.0, 1.5)), (ax2, (-2, -1, 0, 1, 2)), (ax3, (0, 5, 10, 15))):
        ax.xaxis.set_major_locator(FixedLocator(xt))     # fixed tick counts: a redraw
        ax.yaxis.set_major_locator(LinearLocator(5))     # reuses the tick objects
        ax.yaxis.set_major_formatter(FormatStrFormatter("%.2g"))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())
    return status


def duffing_backbone_figure(alpha=0.5, amplitude=0.8):
    """Lecture 31 · 6.1: backbones of the hardening and softening Duffing oscillator.

    Parameters: the cubic stiffness alpha in [-1, 1] (negative: softening, saddles at
    +/- 1/sqrt(-alpha)) and the release amplitude a in [0.05, 1.5] of
    u'' + u + alpha u^3 = 0 (omega0 = 1).  See :func:`draw_duffing_backbone`; closed forms
    only (and a short simulation above the saddle), a redraw takes a few tens of ms.
    """
    controls = {"alpha": Slider("cubic stiffness α", alpha, -1.0, 1.0, 0.05),
                "amplitude": Slider("release amplitude a", amplitude, 0.05, 1.5, 0.05)}

    def draw(axes, alpha, amplitude):
        return draw_duffing_backbone(axes, alpha, amplitude)

    return Figure(draw, controls, ncols=3, figsize=(12.0, 3.6), name="duffing_backbone_figure",
                  lecture="Lecture 31 · 6.1")
