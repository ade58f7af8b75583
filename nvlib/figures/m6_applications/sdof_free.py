r"""Figures of Module 6, lectures 31-32: conservative oscillators with cubic, quadratic and cubic nonlinearity.

* Lecture 31 · 6.1: :func:`duffing_backbone_figure` -- the backbones of the hardening or
  softening Duffing oscillator (exact, Lindstedt--Poincaré 1st and 2nd order, one-term
  harmonic balance) with a cursor at the release amplitude, the potential with the energy
  level and the saddles, and the time history (exact cn against the one-term
  approximation, or the simulated escape above the saddle) (:func:`draw_duffing_backbone`).
* Lecture 32 · 6.2: :func:`quadratic_cubic_figure` -- the asymmetric well of
  u'' + omega0^2 u + alpha2 u^2 + alpha3 u^3 = 0 with its barriers, the backbone on both
  sides of the centre (multi-harmonic balance against the second-order formula), and the
  time history with its drifted mean (:func:`draw_quadratic_cubic`).

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..core import Figure, Slider

__all__ = ["duffing_backbone_figure", "draw_duffing_backbone", "quadratic_cubic_figure",
           "draw_quadratic_cubic"]


@lru_cache(maxsize=64)
def _duffing_backbones(alpha, omega0, a_max):
    """Exact, LP1, LP2 and one-term backbones up to a_max or just below the saddle (cached)."""
    from ...free_oscillations import compare_backbones, well_escape
    top = min(a_max, 0.995 * well_escape(alpha, 0.0, omega0).max_amplitude[1])
    grid = np.linspace(top / 60, top, 60)
    return compare_backbones(grid, alpha, 0.0, omega0, methods=("exact", "LP1", "LP2", "HB1"))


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
    from ...free_oscillations import well_escape
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, LinearLocator, NullLocator
    ax1, ax2, ax3 = axes
    alpha, a = float(alpha), float(amplitude)
    esc = well_escape(alpha, 0.0, omega0)
    a_s = esc.max_amplitude[1]
    _duffing_backbones(alpha, omega0, a_max).plot(ax=ax1)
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


@lru_cache(maxsize=64)
def _qc_backbone(a2, a3, omega0, a_max):
    """(grid, frequency) on each side of the centre, by 12-harmonic balance (cached)."""
    from ...free_oscillations import free_harmonic_balance, well_escape
    out = []
    for side, lim in zip((-1, 1), well_escape(a3, a2, omega0).max_amplitude):
        end = min(a_max, 0.97 * abs(lim))
        grid = side * np.linspace(end / 25, end, 25)
        freq = free_harmonic_balance(grid, a3, a2, omega0, 12).frequency
        grid.flags.writeable = False
        freq.flags.writeable = False
        out.append((grid, freq))
    return tuple(out)


def draw_quadratic_cubic(axes, alpha2, alpha3, amplitude, omega0=1.0, a_max=1.5):
    r"""Well, backbone and time history of :math:`\ddot u + \omega_0^2u + \alpha_2u^2 + \alpha_3u^3 = 0`.

    Left: the potential, its barrier(s) (:func:`nvlib.well_escape`) and the energy of the
    release from rest at u = ``amplitude``.  Middle: the backbone for releases on both
    sides of the centre (negative amplitudes: released below it) by multi-harmonic balance
    (:func:`nvlib.free_harmonic_balance`, H = 12; cached per (alpha2, alpha3)) against the second-order formula
    :math:`\omega_0 + (9\alpha_3\omega_0^2 - 10\alpha_2^2)a^2/(24\omega_0^3)`, with the
    cursor and the bounded range.  Right: over three linear periods, the balance's u(t)
    with its mean c_0 (solid line) against the first-order drift
    :math:`-\alpha_2a^2/(2\omega_0^2)` (dashed); outside the well, the simulated motion
    over the barrier (:func:`nvlib.simulate`).

    Returns
    -------
    str
        ``"bounded"``, ``"rest"`` or the simulation's status.
    """
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, LinearLocator, NullLocator
    from ...free_oscillations import free_harmonic_balance, well_escape
    ax1, ax2, ax3 = axes
    a2, a3, a = float(alpha2), float(alpha3), float(amplitude)
    esc = well_escape(a3, a2, omega0)
    lo, hi = esc.max_amplitude
    # the well
    u_lim = 2.5
    u = np.linspace(-u_lim, u_lim, 301)
    F = esc.potential(u)
    ax1.plot(u, F, color="k")
    if np.isfinite(esc.barrier):
        ax1.axhline(esc.barrier, color="tab:red", lw=0.8, ls=":")
        ax1.plot(esc.saddles, [esc.potential(x) for x in esc.saddles], "x", color="tab:red",
                 ms=8, mew=2)
    h = float(esc.potential(a))
    bounded = lo < a < hi
    ax1.axhline(h, color="tab:blue" if bounded else "tab:red", lw=1.0)
    ax1.plot([a], [h], "o", color="k", ms=6, zorder=5)
    top = max(1.5 * h, 1.3 * esc.barrier if np.isfinite(esc.barrier) else 0.0, 0.3)
    ax1.set_ylim(-0.1 * min(top, 2.0), min(top, 2.0))
    ax1.set_xlim(-u_lim, u_lim)
    ax1.set_xlabel("u")
    ax1.set_ylabel("potential F(u)")
    ax1.set_title("bounded for a in (%.3g, %.3g)" % (max(lo, -99), min(hi, 99)), fontsize="medium")
    # backbone on both sides
    kappa = (9 * a3 * omega0**2 - 10 * a2**2) / (24 * omega0**3)
    for side, (grid, freq) in zip((-1, 1), _qc_backbone(a2, a3, omega0, a_max)):
        ax2.plot(freq / omega0, grid, color="k", lw=2,
                 label="harmonic balance, H = 12" if side > 0 else None)
        ax2.plot((omega0 + kappa * grid**2) / omega0, grid, color="tab:blue", ls="--",
                 label="ω0 + (9α3ω0² − 10α2²)a²/(24ω0³)" if side > 0 else None)
    for lim in (lo, hi):
        if abs(lim) <= a_max:
            ax2.axhline(lim, color="tab:red", lw=0.8, ls=":")
    ax2.set_xlim(0.4, 1.6)
    ax2.set_ylim(-1.6, 1.6)
    ax2.set_xlabel("ω/ω0")
    ax2.set_ylabel("release amplitude a")
    ax2.legend(fontsize="x-small", loc="lower left", frameon=False)
    T0 = 2 * np.pi / omega0
    t = np.linspace(0.0, 3 * T0, 400)
    status = "bounded"
    if a == 0.0:
        ax2.set_title("a = 0: at rest", fontsize="medium")
        ax3.plot(t, 0 * t, color="k")
        status = "rest"
    elif bounded:
        sol = free_harmonic_balance(a, a3, a2, omega0, 12)
        if sol.success:
            w = float(sol.frequency[0])
            ax2.plot([w / omega0], [a], "o", color="k", ms=7, zorder=5)
            ax2.set_title(f"ω/ω0 = {w / omega0:.4f} at a = {a:.3g}", fontsize="medium")
            ax3.plot(t, sol.response(t), color="k", lw=2)
            ax3.axhline(float(sol.mean[0]), color="k", lw=1)
        else:
            ax2.set_title(f"a = {a:.3g}: too close to the barrier", fontsize="medium")
        ax3.axhline(-a2 * a**2 / (2 * omega0**2), color="tab:blue", ls="--", lw=1)
        ax3.set_title("u(t), its mean (solid) and −α2a²/(2ω0²) (dashed)", fontsize="medium")
    else:
        from ...models import QuadraticCubicOscillator
        from ...simulate import simulate
        ax2.set_title(f"a = {a:.3g}: outside the well", fontsize="medium")
        traj = simulate(QuadraticCubicOscillator(omega0=omega0, eps=1.0, alpha2=a2, alpha3=a3),
                        [a, 0.0], 3 * T0, n_points=400, max_amplitude=50.0)
        ax3.plot(traj.t, traj.x[0], color="tab:red")
        ax3.set_title(f"over the barrier, simulated: {traj.status}", fontsize="medium")
        status = traj.status
    ax3.set_xlim(0.0, 3 * T0)
    ax3.set_ylim(-3.0, 3.0)
    ax3.set_xlabel("t (s)")
    ax3.set_ylabel("u")
    for ax, xt in ((ax1, (-2, -1, 0, 1, 2)), (ax2, (0.5, 1.0, 1.5)), (ax3, (0, 5, 10, 15))):
        ax.xaxis.set_major_locator(FixedLocator(xt))
        ax.yaxis.set_major_locator(LinearLocator(5))
        ax.yaxis.set_major_formatter(FormatStrFormatter("%.2g"))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())
    return status


def quadratic_cubic_figure(alpha2=0.5, alpha3=0.0, amplitude=0.6):
    """Lecture 32 · 6.2: the asymmetric well, the backbone and the drift.

    Parameters: the quadratic stiffness alpha2 in [-1, 1], the cubic stiffness alpha3 in
    [-1, 1] (negative: softening, a second barrier) and the release amplitude a in
    [-1.5, 1.5] (negative: released below the centre) of
    u'' + u + alpha2 u^2 + alpha3 u^3 = 0 (omega0 = 1).  See :func:`draw_quadratic_cubic`.
    At alpha3 = 10 alpha2^2 / 9 the second-order correction vanishes and the backbone is
    vertical near the centre.
    """
    controls = {"alpha2": Slider("quadratic stiffness α2", alpha2, -1.0, 1.0, 0.05),
                "alpha3": Slider("cubic stiffness α3", alpha3, -1.0, 1.0, 0.05),
                "amplitude": Slider("release amplitude a", amplitude, -1.5, 1.5, 0.05)}

    def draw(axes, alpha2, alpha3, amplitude):
        return draw_quadratic_cubic(axes, alpha2, alpha3, amplitude)

    return Figure(draw, controls, ncols=3, figsize=(12.0, 3.6), name="quadratic_cubic_figure",
                  lecture="Lecture 32 · 6.2")
