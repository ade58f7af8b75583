"""Figures of Module 6, lecture 41: the magneto-elastic cantilever (two-well Duffing), Melnikov, chaos.

* :func:`melnikov_figure` -- for x'' + δx' - x + x³ = γ cos ωt: (a) the Melnikov threshold
  γc(ω) at the current damping (the corrected cosh(πω/2) and the erratum's cosh(πω/√2)),
  with the point (ω, γ); (b) the Melnikov function M(t0) over one forcing period; (c) the
  stroboscopic Poincaré section at the nearest point of a precomputed (δ, γ, ω) grid.

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import math

import numpy as np

from ..core import Figure, Slider

__all__ = ["melnikov_figure", "draw_melnikov", "two_well_sections"]

LECTURE = "Lecture 41 · 6.11"


def two_well_sections(deltas=(0.1, 0.15, 0.25), gammas=tuple(np.round(np.linspace(0.05, 0.5, 10), 3)),
                      omegas=(0.6, 0.8, 1.0, 1.2, 1.4, 1.6), *, n_transient=150, n_record=300,
                      steps_per_period=64, x0=(1.0, 0.0)):
    """Stroboscopic sections of the two-well Duffing oscillator on a (δ, γ, ω) grid.

    One ensemble per frequency (all (δ, γ) pairs as members with per-member parameters),
    started at ``x0``, ``n_transient`` periods discarded, ``n_record`` points kept.

    Returns
    -------
    dict
        ``deltas``, ``gammas``, ``omegas`` (arrays) and ``points`` of shape
        (n_delta, n_gamma, n_omega, 2, n_record) (NaN where a member escaped).
    """
    import nvlib as nv
    d = np.asarray(deltas, dtype=float)
    g = np.asarray(gammas, dtype=float)
    w = np.asarray(omegas, dtype=float)
    D, G = np.meshgrid(d, g, indexing="ij")
    pts = np.full((d.size, g.size, w.size, 2, n_record), np.nan)
    X0 = np.repeat(np.asarray(x0, dtype=float)[:, None], D.size, axis=1)
    for k, om in enumerate(w):
        P = nv.StroboscopicMap(nv.Duffing(delta=float(d[0]), alpha=-1.0, beta=1.0,
                                          gamma=float(g[0]), omega=float(om)), steps_per_period)
        orb = P.iterate(X0, n_record - 1, n_transient=n_transient,
                        params={"delta": D.ravel(), "gamma": G.ravel()})
        pts[:, :, k] = np.moveaxis(orb.x.reshape(2, n_record, d.size, g.size), (2, 3), (0, 1))
    return {"deltas": d, "gammas": g, "omegas": w, "points": pts}


def _threshold(delta, omega, wrong=False):
    arg = math.pi * omega / (math.sqrt(2) if wrong else 2.0)
    return 4 * delta / (3 * math.sqrt(2) * math.pi * omega) * np.cosh(arg)


_W = np.linspace(0.3, 2.2, 200)


def draw_melnikov(axes, delta, gamma, omega, loop, sections, S_grid=None):
    """Three panels at (δ, γ, ω): threshold curve, M(t0), nearest precomputed section.

    ``loop`` is the :class:`nvlib.Melnikov` of the two-well oscillator (its integrals do
    not depend on δ, γ, ω); ``sections`` the dict of :func:`two_well_sections`; ``S_grid``
    the forcing integral S(ω) on the frequencies drawn (computed when omitted).
    """
    a, b, c = (axes.ravel() if hasattr(axes, "ravel") else axes)[:3]
    w = _W
    S_grid = np.abs(loop.forcing_integral(w)) if S_grid is None else S_grid
    gc_num = delta * loop.damping_integral / S_grid
    a.plot(w, gc_num, "k-", lw=1.5, label="γc, cosh(πω/2)")
    a.plot(w, _threshold(delta, w, wrong=True), color="tab:orange", ls="--", lw=1,
           label="erratum cosh(πω/√2)")
    gc = float(loop.threshold_at(omega, delta=delta))
    above = gamma > gc
    a.plot([omega], [gamma], "o", color="tab:red" if above else "tab:blue", ms=7, mec="k")
    a.set_ylim(0, 0.6)
    a.set_xlim(w[0], w[-1])
    a.set_xlabel("ω")
    a.set_ylabel("γ")
    a.legend(loc="upper left", fontsize="small")
    a.set_title(f"δ = {delta:.3g}: γc(ω = {omega:.3g}) = {gc:.4f}", fontsize="medium")

    t0 = np.linspace(0, 2 * np.pi / omega, 200)
    S = float(loop.forcing_integral(omega))
    M = -delta * loop.damping_integral + gamma * S * np.sin(omega * t0)
    b.plot(t0, M, color="tab:red" if above else "tab:blue")
    b.axhline(0, color="0.5", lw=0.8)
    b.set_xlim(t0[0], t0[-1])
    lim = max(0.05, 1.1 * float(np.max(np.abs(M))))
    b.set_ylim(-lim, lim)
    b.set_xlabel("t0")
    b.set_ylabel("M(t0)")
    b.set_title("simple zeros: tangle" if above else "no zero: manifolds apart",
                fontsize="medium")

    i = int(np.argmin(np.abs(sections["deltas"] - delta)))
    j = int(np.argmin(np.abs(sections["gammas"] - gamma)))
    k = int(np.argmin(np.abs(sections["omegas"] - omega)))
    P = sections["points"][i, j, k]
    c.plot(P[0], P[1], ".", color="k", ms=1.5)
    c.set_xlim(-2, 2)
    c.set_ylim(-1.6, 1.6)
    c.set_xlabel("x")
    c.set_ylabel("v (section)")
    n_dist = np.unique(np.round(P[:, np.all(np.isfinite(P), axis=0)].T, 5), axis=0).shape[0]
    c.set_title(f"section at δ={sections['deltas'][i]:g}, γ={sections['gammas'][j]:g}, "
                f"ω={sections['omegas'][k]:g}: {n_dist if n_dist < 50 else 'many'} points",
                fontsize="small")
    return [a, b, c]


def melnikov_figure(delta=0.15, gamma=0.3, omega=1.0, sections=None):
    """Lecture 41 · 6.11: Melnikov threshold, Melnikov function and Poincaré section.

    For x'' + δx' - x + x³ = γ cos ωt: (a) γc(ω) at the current δ, by :func:`nvlib.melnikov`
    on the numerically found homoclinic loop (solid; the closed form
    (4δ/(3√2πω)) cosh(πω/2) is the same curve) and the erratum's cosh(πω/√2) (dashed),
    with the point (ω, γ), red above the threshold; (b) M(t0) over one forcing period --
    simple zeros above γc; (c) the Poincaré section at the nearest point of the grid of
    ``sections`` (default :func:`two_well_sections`, computed once when the figure is built,
    about a second).  Redraws compute nothing heavy.
    """
    import nvlib as nv
    loop = nv.melnikov(nv.Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.0))
    sections = two_well_sections() if sections is None else sections
    S_grid = np.abs(loop.forcing_integral(_W))

    def draw(axes, delta, gamma, omega):
        return draw_melnikov(axes, delta, gamma, omega, loop, sections, S_grid)

    controls = {"delta": Slider("damping δ", delta, 0.02, 0.4, 0.01),
                "gamma": Slider("forcing γ", gamma, 0.0, 0.5, 0.005),
                "omega": Slider("frequency ω", omega, 0.4, 2.0, 0.02)}
    fig = Figure(draw, controls, ncols=3, figsize=(12.0, 3.8), name="melnikov_figure",
                 lecture=LECTURE)
    fig.loop, fig.sections = loop, sections
    return fig
