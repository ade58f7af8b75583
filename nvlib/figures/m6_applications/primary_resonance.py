"""Figures of Module 6, lecture 35: primary resonance of the Duffing oscillator, the linked dashboard.

* :func:`primary_resonance_figure` -- frequency-response (multiple scales and one-term
  harmonic balance) beside the force-response at a chosen frequency, with their folds;
  sliders on damping, nonlinearity (hardening beta > 0, softening beta < 0) and forcing.
* :func:`resonance_dashboard_figure` -- the linked dashboard: a cursor on Omega and a
  branch selector drive the time history, the spectrum, the Poincaré section and the
  basin (all precomputed by :func:`nvlib.resonance_dashboard`).
"""
from __future__ import annotations

import numpy as np

from .. import core as _core
from ..core import Figure, Slider, Choice

__all__ = ["primary_resonance_figure", "resonance_dashboard_figure",
           "default_resonance_dashboard", "LECTURE35_SYSTEM"]

LECTURE = "Lecture 35 · 6.5"
#: The lecture's oscillator x'' + 0.05 x' + x + 0.1 x^3 = 0.1 cos(Omega t).
LECTURE35_SYSTEM = dict(delta=0.05, alpha=1.0, beta=0.1, gamma=0.1)


def _mms_slow_flow():
    from ...resonance import duffing_mms_slow_flow
    return duffing_mms_slow_flow()


def _few_ticks(axes, n=4):
    from matplotlib.ticker import MaxNLocator, NullLocator
    for ax in axes:
        for which in (ax.xaxis, ax.yaxis):
            which.set_major_locator(MaxNLocator(n, min_n_ticks=2))
            which.set_minor_locator(NullLocator())
        ax.tick_params(labelsize="small")


def draw_primary_resonance(axes, delta=0.05, beta=0.1, gamma=0.1, Omega=1.1, alpha=1.0):
    """Frequency response (left) and force response at ``Omega`` (right) of
    x'' + delta x' + alpha x + beta x^3 = gamma cos(Omega t): multiple scales (black) and
    one-term harmonic balance (blue), stable solid, unstable dashed, folds circled."""
    from ...harmonic_balance import duffing_frequency_response
    from ...models import Duffing
    from ...resonance import duffing_force_response
    a0, a1 = axes[0], axes[1]
    duff = Duffing(delta=delta, alpha=alpha, beta=beta, gamma=gamma, omega=Omega)
    w0 = float(np.sqrt(alpha))
    top, note = 0.0, ""
    try:
        hb = duffing_frequency_response(duff, (0.5 * w0, 1.6 * w0), n_points=300)
    except ValueError:          # softening too strong for the forcing: no bounded peak
        hb, note = None, "; 1-term HB: no bounded peak (escape)"
    if hb is not None:
        hb.plot(ax=a0, color="tab:blue", label="harmonic balance, 1 term", annotate=True)
        top = max(top, float(np.nanmax(hb.amplitude)))
    if delta > 0:
        from ...resonance import mms_parameters
        rc = _mms_slow_flow().response_curve(n_points=150, **mms_parameters(duff))
        keep = (rc.Omega > 0.5 * w0) & (rc.Omega < 1.6 * w0)
        from ...plotting import plot_branch
        plot_branch(rc.Omega[keep], rc.amplitude[keep], rc.stable[keep], ax=a0, color="k",
                    label="multiple scales")
        for sp in rc.special("fold"):
            a0.plot([sp.value], [sp.amplitude], "o", color="k", mfc="white", ms=5)
        top = max(top, float(np.nanmax(rc.amplitude[keep])) if keep.any() else 0.0)
    a0.axvline(Omega, color="tab:red", lw=0.8)
    a0.set_xlim(0.5 * w0, 1.6 * w0)
    a0.set_ylim(0, 1.1 * max(top, 1e-3))
    a0.set_xlabel("forcing frequency Ω (rad/s)")
    a0.set_ylabel("amplitude a")
    kind = "hardening" if beta > 0 else "softening" if beta < 0 else "linear"
    a0.set_title(f"frequency response ({kind}, γ = {gamma:.3g}){note}", fontsize="medium")
    a0.legend(fontsize="x-small", loc="upper left")
    g_hi = 2.0 * gamma
    for method, col in (("mms", "k"), ("hb1", "tab:blue")):
        try:
            fr = duffing_force_response(duff, (0.0, g_hi), method=method, n_points=200)
        except ValueError:                     # undamped at exact resonance: no curve
            continue
        fr.plot(ax=a1, color=col, label=None)
    a1.axvline(gamma, color="tab:red", lw=0.8)
    a1.set_xlim(0, g_hi)
    a1.set_ylim(0, 1.1 * max(top, 1e-3))
    a1.set_xlabel("forcing amplitude γ")
    a1.set_ylabel("amplitude a")
    a1.set_title(f"force response at Ω = {Omega:.3g} rad/s", fontsize="medium")
    _few_ticks((a0, a1))
    return hb


def primary_resonance_figure(delta=0.05, beta=0.1, gamma=0.1, Omega=1.1):
    """Lecture 35 · 6.5: frequency- and force-response curves of the forced Duffing
    oscillator x'' + delta x' + x + beta x^3 = gamma cos(Omega t).

    Left: amplitude against Omega by first-order multiple scales (black) and one-term
    harmonic balance (blue); right: amplitude against the forcing at the cursor
    frequency, by both.  Folds are circled (their jumps bound the hysteresis).  Sliders:
    damping ``delta``, nonlinearity ``beta`` (negative: softening), forcing ``gamma`` and
    the frequency ``Omega`` of the force response.
    """
    _mms_slow_flow()

    def draw(axes, delta, beta, gamma, Omega):
        return draw_primary_resonance(axes, delta=delta, beta=beta, gamma=gamma, Omega=Omega)

    controls = {"delta": Slider("damping δ", delta, 0.01, 0.3, 0.005),
                "beta": Slider("nonlinearity β", beta, -0.1, 0.3, 0.005),
                "gamma": Slider("forcing γ", gamma, 0.01, 0.3, 0.005),
                "Omega": Slider("Ω (force response)", Omega, 0.6, 1.5, 0.005)}
    return Figure(draw, controls, nrows=1, ncols=2, figsize=(10.0, 3.8),
                  name="primary_resonance_figure", lecture=LECTURE)


# ---------------------------------------------------------------------------------------
# The linked dashboard
# ---------------------------------------------------------------------------------------
def default_resonance_dashboard(n_omega=51, basin_n=50, manifolds=True, response=None):
    """The dashboard data of the lecture's oscillator over 0.95 <= Omega <= 1.2 rad/s
    (:func:`nvlib.resonance_dashboard`; ``response`` a frequency response to reuse)."""
    from ...models import Duffing
    from ...resonance import resonance_dashboard
    duff = Duffing(**LECTURE35_SYSTEM, omega=1.1)
    return resonance_dashboard(duff, (0.95, 1.2), n_omega=n_omega, basin_n=basin_n,
                               basin_lim=(-2.6, 2.6), basin_transient=80,
                               manifolds=manifolds, response=response)


def _branch_of(data, Omega, branch):
    """(row, note): the requested branch, or the nearest existing one and why."""
    try:
        return data.solution_index(Omega, branch), ""
    except ValueError as err:
        if "`Omega`" in str(err):
            raise
        k = data.index(Omega)
        n = int(data.n_solutions[k])
        if n == 0:
            return None, f"no solution at Ω = {data.Omega[k]:.4f}"
        return 0, f"no {branch} solution at Ω = {data.Omega[k]:.4f} (only {n}): showing the one"


def draw_resonance_dashboard(axes, data, Omega, branch="highest", curve=None, n_show=8):
    """Six panels of a :class:`nvlib.ResonanceDashboard` at the cursor ``Omega``.

    (a) the frequency-response curve with the cursor and the solutions there (the
    selected one red); (b) x(t) simulated from the selected solution; (c) its amplitude
    spectrum (harmonics of Omega); (d) its Poincaré (stroboscopic) points; (e) the basins
    at the nearest precomputed frequency, with the saddle's stable manifold; (f) the
    phase portrait.  Nothing is computed; ``Omega`` outside the range -> ``ValueError``;
    a branch that does not exist at the cursor is replaced by the one that does, and the
    title says so.
    """
    ax = axes.ravel() if hasattr(axes, "ravel") else axes
    a, b, c, d, e, f = ax[:6]
    k = data.index(Omega)
    W = float(data.Omega[k])
    j, note = _branch_of(data, Omega, branch)
    x_c, a_c, s_c = curve if curve is not None else _curve_lines(data)
    from ...plotting import plot_branch
    plot_branch(x_c, a_c, s_c, ax=a, color="k")
    a.axvline(W, color="tab:red", lw=0.8)
    n = int(data.n_solutions[k])
    for i in range(n):
        st = bool(data.stable[i, k])
        a.plot([W], [data.amplitudes[i, k]], "o", ms=7 if i == j else 4,
               color="tab:red" if i == j else "0.4", mfc=None if st else "white")
    a.set_xlabel("Ω (rad/s)")
    a.set_ylabel("amplitude max|x|")
    a.set_title(note or f"Ω = {W:.4f}: {n} solution(s)", fontsize="small")
    if j is None:
        return None
    stable = bool(data.stable[j, k])
    tau, X = data.tau, data.x[:, :, j, k]
    sl = slice(-n_show * (tau.size - 1) // int(round(tau[-1])) - 1, None) if stable else slice(None)
    b.plot(tau[sl][::1 if stable else 2], X[0, sl][::1 if stable else 2], "k-", lw=0.8)
    b.set_xlabel("t / T")
    b.set_ylabel("x")
    b.set_title("stable: steady" if stable else "saddle: a run 0.1 % off it leaves", fontsize="small")
    h, A = data.harmonic, data.spectra[:, j, k]
    keep = (h > 0) & (h <= 7.5)
    c.semilogy(h[keep], np.maximum(A[keep], 1e-7), "k-", lw=0.8)
    c.set_ylim(1e-6, 5.0)
    c.set_yticks([1e-6, 1e-3, 1.0])
    c.yaxis.set_major_formatter(_core.plain_log_formatter())
    c.set_xlabel("ω / Ω")
    c.set_ylabel("amplitude of x")
    P = data.section[:, :, j, k]
    d.plot(P[0], P[1], ".", color="tab:red", ms=4)
    d.plot(P[0, :1], P[1, :1], "s", color="k", ms=5)
    d.set_xlabel("x (t = nT)")
    d.set_ylabel("v (t = nT)")
    d.set_title("Poincaré section (■ start)", fontsize="small")
    box = (np.nanmin(X[0]), np.nanmax(X[0]), np.nanmin(X[1]), np.nanmax(X[1]))
    pad = 0.08 * max(box[1] - box[0], box[3] - box[2], 1e-9)
    for axis in (d, f):                    # the section on the axes of the whole run
        axis.set_xlim(box[0] - pad, box[1] + pad)
        axis.set_ylim(box[2] - pad, box[3] + pad)
    ib = data.basin_index(Omega)
    basin = data.basins[ib]
    basin.plot(ax=e)
    if data.manifolds and data.manifolds[ib] is not None:
        for piece in data.manifolds[ib]:
            e.plot(piece[0], piece[1], "-", color="k", lw=1.0)
    e.plot(P[0, :1], P[1, :1], "*", color="tab:red", ms=9)
    e.set_title(f"basins at Ω = {data.basin_Omega[ib]:.4f} (nearest)", fontsize="small")
    lo, hi = float(basin.x[0]), float(basin.x[-1])
    e.set_xlim(lo, hi)
    e.set_ylim(float(basin.y[0]), float(basin.y[-1]))
    last = slice(-(tau.size - 1) // int(round(tau[-1])) * 2 - 1, None)
    f.plot(X[0, last], X[1, last], "-", color="0.4", lw=0.8)
    f.plot(P[0, -1:], P[1, -1:], "o", color="tab:red", ms=4)
    f.set_xlabel("phase portrait (axes of the section)")
    f.set_title("last 2 periods", fontsize="small")
    f.set_xticks([])
    f.set_yticks([])
    _few_ticks((a, b, d, e), n=3)
    c.set_xticks([1, 3, 5, 7])
    from matplotlib.ticker import NullLocator
    c.xaxis.set_minor_locator(NullLocator())
    c.yaxis.set_minor_locator(NullLocator())
    c.tick_params(labelsize="small")
    a.figure.subplots_adjust(left=0.07, right=0.98, bottom=0.1, top=0.93, wspace=0.35,
                             hspace=0.5)
    return j


def _curve_lines(data):
    r = data.response
    return (np.asarray(r.values), np.asarray(r.amplitude), np.asarray(r.stable))


def resonance_dashboard_figure(data=None, Omega=1.1, branch="highest"):
    """Lecture 35 · 6.5: the linked primary-resonance dashboard.

    ``data`` is a :class:`nvlib.ResonanceDashboard` (default
    :func:`default_resonance_dashboard`: the lecture's oscillator, 51 cursor
    frequencies, basins on a 50 x 50 grid at 9 frequencies, stable manifolds), computed
    once when the figure is built.  The cursor ``Omega`` snaps to the nearest cursor
    frequency (``ValueError`` outside the computed range); ``branch`` ("lowest",
    "middle", "highest") picks one of the coexisting solutions.  See
    :func:`draw_resonance_dashboard`.
    """
    data = default_resonance_dashboard() if data is None else data
    lo, hi = data.Omega_range
    data.index(Omega)                       # ValueError naming Omega outside the range
    curve = _curve_lines(data)

    def draw(axes, Omega, branch):
        return draw_resonance_dashboard(axes, data, Omega, branch, curve=curve)

    step = float(np.min(np.diff(data.Omega)))
    controls = {"Omega": Slider("cursor Ω", Omega, lo, hi, step, readout_format=".4f"),
                "branch": Choice("branch", ["lowest", "middle", "highest"], branch,
                                 style="toggle")}
    fig = Figure(draw, controls, nrows=2, ncols=3, figsize=(10.5, 5.6),
                 name="resonance_dashboard_figure", lecture=LECTURE)
    fig.data = data
    return fig
