r"""Figures of Module 6, lectures 39-40: parametric excitation, the sandwich beam.

* Lecture 39 · 6.9: :func:`ince_strutt_figure` -- the Ince-Strutt chart of the damped
  Mathieu equation :math:`y'' + 2\mu y' + (a - 2q\cos 2t)y = 0` (Hill's determinant,
  precomputed once; damping shifts a by :math:`\mu^2` and raises the threshold to
  :math:`|\Delta| = 2\cosh\mu\pi`) with a cursor at (a, q), and the Floquet multipliers
  there (:func:`draw_ince_strutt`).
* Lecture 40 · 6.10: :func:`sandwich_beam_figure` -- Bolotin's first-approximation
  principal regions and the first-order combination region of the two-mode sandwich beam
  under P0 + P1 cos(Omega t), against the static load and the core
  (:func:`draw_sandwich_beam`).

Nothing here imports ipywidgets.
"""
from __future__ import annotations

import math

import numpy as np

from ..core import Figure, Slider
from ...parametric import (SandwichBeam, bolotin_boundaries, combination_boundaries, hill_trace,
                           mathieu_characteristic)

__all__ = ["ince_strutt_figure", "draw_ince_strutt", "ince_strutt_table",
           "sandwich_beam_figure", "draw_sandwich_beam"]


def ince_strutt_table(a_range=(-2.0, 12.0), q_max=6.0, mu_max=0.5, n_a=281, n_q=121):
    """Precomputed data of :func:`ince_strutt_figure`: the undamped Hill trace on a grid
    extended left by ``mu_max**2`` and the characteristic curves a_r(q), b_r(q)."""
    da = (a_range[1] - a_range[0]) / (n_a - 1)
    n_ext = int(math.ceil(mu_max ** 2 / da)) + 2
    a_ext = a_range[0] - da * np.arange(n_ext, 0, -1)
    a = np.linspace(a_range[0], a_range[1], n_a)
    a_all = np.r_[a_ext, a]
    q = np.linspace(0.0, q_max, n_q)
    A, Q = np.meshgrid(a_all, q)
    trace = hill_trace(A, Q)
    r_max = int(math.ceil(math.sqrt(max(a_range[1], 0.0)))) + 1
    curves = {"a0": mathieu_characteristic("a", 0, q)}
    for r in range(1, r_max + 1):
        curves[f"b{r}"] = mathieu_characteristic("b", r, q)
        curves[f"a{r}"] = mathieu_characteristic("a", r, q)
    return {"a": a, "a_all": a_all, "q": q, "trace": trace, "da": da, "curves": curves,
            "a_range": tuple(a_range), "q_max": float(q_max)}


def _shifted_trace(table, mu):
    """Undamped trace at (a - mu^2, q) on the chart's a grid (linear interpolation)."""
    a_all, trace = table["a_all"], table["trace"]
    x = (table["a"] - mu ** 2 - a_all[0]) / table["da"]
    i = np.clip(np.floor(x).astype(int), 0, a_all.size - 2)
    w = x - i
    return trace[:, i] * (1 - w) + trace[:, i + 1] * w


def draw_ince_strutt(axes, mu, a, q, table):
    """(a) The chart with the cursor (unstable shaded, a_r red, b_r blue, the damped
    threshold q = 2 mu dotted); (b) the multipliers at the cursor and the unit circle.

    Returns the multipliers at the cursor (complex, 2)."""
    ax, bx = axes
    tr = _shifted_trace(table, mu)
    unstable = np.abs(tr) >= 2 * math.cosh(mu * math.pi)
    ax.pcolormesh(table["a"], table["q"], unstable.astype(float), cmap="Greys", vmin=0,
                  vmax=2.5, shading="nearest", rasterized=True)
    for name, c in table["curves"].items():
        ax.plot(c + mu ** 2, table["q"], color="tab:red" if name[0] == "a" else "tab:blue",
                lw=0.9)
    if mu > 0:
        ax.axhline(2 * mu, color="k", ls=":", lw=1)
    ax.plot([a], [q], "o", color="tab:orange", mec="k", ms=7)
    ax.set_xlim(*table["a_range"])
    ax.set_ylim(0, table["q_max"])
    ax.set_xlabel("a")
    ax.set_ylabel("q")
    ax.set_title(f"Ince–Strutt chart, μ = {mu:.2f} (shaded: unstable)", fontsize="medium")
    t0 = float(hill_trace(a - mu ** 2, q))
    disc = np.sqrt(complex(t0 * t0 - 4.0))
    mult = math.exp(-mu * math.pi) * np.array([(t0 + disc) / 2, (t0 - disc) / 2])
    th = np.linspace(0, 2 * np.pi, 200)
    bx.plot(np.cos(th), np.sin(th), color="0.5", lw=1)
    radius = float(np.abs(mult).max())
    bx.plot(mult.real, mult.imag, "x", color="tab:red" if radius >= 1 else "tab:green",
            ms=9, mew=2)
    lim = max(1.3, min(radius * 1.15, 8.0))
    bx.set_xlim(-lim, lim)
    bx.set_ylim(-lim, lim)
    bx.set_aspect("equal")
    bx.set_xlabel("Re ρ")
    bx.set_ylabel("Im ρ")
    bx.set_title(f"multipliers: max |ρ| = {radius:.3f}", fontsize="medium")
    return mult


def ince_strutt_figure(mu=0.1, a=1.0, q=1.0, a_range=(-2.0, 12.0), q_max=6.0):
    r"""Lecture 39 · 6.9: the Ince-Strutt chart of the damped Mathieu equation.

    :math:`y'' + 2\mu y' + (a - 2q\cos 2t)y = 0`.  Sliders: damping mu in [0, 0.5], the
    cursor a in ``a_range`` and q in [0, q_max].  The undamped trace (Hill's determinant,
    :func:`nvlib.hill_trace`) is computed once on the grid; a redraw only shifts it by
    mu^2 and compares it with 2 cosh(mu pi), so the tongues lift off the q = 0 axis, the
    principal one to q ~ 2 mu (dotted).  Right: the two Floquet multipliers at the cursor.
    """
    table = ince_strutt_table(a_range, q_max)
    controls = {"mu": Slider("damping μ", mu, 0.0, 0.5, 0.01),
                "a": Slider("a", a, a_range[0], a_range[1], 0.05),
                "q": Slider("q", q, 0.0, q_max, 0.05)}

    def draw(axes, mu, a, q):
        draw_ince_strutt(axes, mu, a, q, table)

    return Figure(draw, controls, ncols=2, figsize=(10.0, 4.0), name="ince_strutt_figure",
                  lecture="Lecture 39 · 6.9")


def draw_sandwich_beam(axes, P0_ratio, core_shear_modulus, core_thickness, beam):
    """(a) Instability regions in (Omega / omega_1(0), P1 / P_cr): Bolotin's principal
    regions of both modes (red, between the curves) and the sum combination region
    (blue); (b) the two natural frequencies against the static load, with the cursor.

    ``core_shear_modulus`` in MPa and ``core_thickness`` in mm.  Returns the beam drawn."""
    ax, bx = axes
    b = SandwichBeam(**{**beam.__dict__, "core_shear_modulus": core_shear_modulus * 1e6,
                        "core_thickness": core_thickness * 1e-3})
    Pcr = b.buckling_load()
    w_ref = b.natural_frequencies(0.0)[0]
    P0 = P0_ratio * Pcr
    P1_max = min(0.9, 2 * (1 - P0_ratio) * 0.98)
    P1 = np.linspace(0.0, P1_max, 41) * Pcr
    bb = bolotin_boundaries(b, P1, P0=P0) / w_ref
    cb = combination_boundaries(b, P1, P0=P0) / w_ref
    for j, color in ((0, "tab:red"), (1, "darkred")):
        ax.fill_betweenx(P1 / Pcr, bb[j, 0], bb[j, 1], color=color, alpha=0.25, lw=0)
        ax.plot(bb[j, 0], P1 / Pcr, color=color, lw=1)
        ax.plot(bb[j, 1], P1 / Pcr, color=color, lw=1)
    ax.fill_betweenx(P1 / Pcr, cb[0], cb[1], color="tab:blue", alpha=0.35, lw=0)
    ax.plot(cb[0], P1 / Pcr, color="tab:blue", lw=1)
    ax.plot(cb[1], P1 / Pcr, color="tab:blue", lw=1)
    ax.set_xlim(0.0, 7.0)
    ax.set_ylim(0.0, 0.9)
    ax.set_xlabel("Ω / ω1(P0 = 0)")
    ax.set_ylabel("P1 / Pcr")
    w = b.natural_frequencies(P0)
    ax.set_title(f"2ω1, ω1+ω2, 2ω2 = {2 * w[0] / w_ref:.2f}, {(w[0] + w[1]) / w_ref:.2f}, "
                 f"{2 * w[1] / w_ref:.2f}", fontsize="medium")
    r = np.linspace(0.0, 0.99, 60)
    ws = np.array([b.natural_frequencies(x * Pcr) for x in r]) / w_ref
    bx.plot(r, ws[:, 0], color="tab:red", label="ω1")
    bx.plot(r, ws[:, 1], color="darkred", label="ω2")
    bx.plot(r, np.sqrt(1 - r), "k:", lw=1, label="√(1 − P0/Pcr)")
    bx.axvline(P0_ratio, color="tab:orange")
    bx.set_xlim(0, 1)
    bx.set_ylim(0, max(4.0, float(ws[0, 1]) * 1.1))
    bx.set_xlabel("P0 / Pcr")
    bx.set_ylabel("ω / ω1(0)")
    bx.legend(fontsize="small", loc="upper right")
    bx.set_title(f"Pcr = {Pcr / 1e3:.2f} kN (Euler {b.euler_load() / 1e3:.1f} kN)",
                 fontsize="medium")
    return b


def sandwich_beam_figure(P0_ratio=0.0, core_shear_modulus=20.0, core_thickness=20.0, beam=None):
    r"""Lecture 40 · 6.10: instability regions of the sandwich beam under P0 + P1 cos(Omega t).

    Sliders: the static load P0 / P_cr in [0, 0.9], the core shear modulus G_c in [2, 200]
    MPa and the core thickness c in [5, 40] mm, of ``beam`` (default
    ``nvlib.SandwichBeam()``).  Left: Bolotin's first approximation of the principal
    regions Omega ~ 2 omega_j (between the red curves) and the first-order sum combination
    region Omega ~ omega_1 + omega_2 (blue), frequencies scaled by omega_1 at P0 = 0; right:
    both natural frequencies against P0 (omega_1 falls like sqrt(1 - P0/P_cr) when the
    point mass is small).  Closed forms only, so a redraw is instant.
    """
    beam = SandwichBeam() if beam is None else beam
    if not isinstance(beam, SandwichBeam):
        raise ValueError(f"`beam` must be a SandwichBeam, got {type(beam).__name__}.")
    controls = {"P0_ratio": Slider("static load P0/Pcr", P0_ratio, 0.0, 0.9, 0.01),
                "core_shear_modulus": Slider("core Gc (MPa)", core_shear_modulus, 2.0, 200.0, 1.0),
                "core_thickness": Slider("core c (mm)", core_thickness, 5.0, 40.0, 0.5)}

    def draw(axes, P0_ratio, core_shear_modulus, core_thickness):
        draw_sandwich_beam(axes, P0_ratio, core_shear_modulus, core_thickness, beam)

    return Figure(draw, controls, ncols=2, figsize=(11.0, 4.0), name="sandwich_beam_figure",
                  lecture="Lecture 40 · 6.10")
