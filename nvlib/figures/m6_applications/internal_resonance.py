"""Figures of Module 6, lecture 42: internal resonance of two beam modes."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..core import Choice, Figure, Slider

__all__ = ["mass_position_figure", "internal_resonance_figure"]

LECTURE = "Lecture 42 · 6.12"


@lru_cache(maxsize=4)
def _ratio_table(masses, n_positions):
    from ...beams import frequency_ratio_map
    pos = np.linspace(0.0, 1.0, n_positions)
    return pos, frequency_ratio_map(np.array(masses), pos)


def mass_position_figure(mass_ratio=8.0, position=0.1938, masses=(1.0, 3.0, 5.4, 8.0, 12.0),
                         n_positions=26):
    """Lecture 42 · 6.12: where a concentrated mass makes omega2 = 3 omega1.

    Left: omega2/omega1 of the cantilever against the mass position a = x_M/L, one curve
    per mass ratio mu = M/(rho A L) in ``masses`` (precomputed from the two-segment
    characteristic equation, :func:`nvlib.frequency_ratio_map`), the chosen one bold, the
    3:1 line and the chosen position.  Right: the first two mode shapes with the mass at
    (mu, a), from :func:`nvlib.attached_mass_modes` (one root solve per redraw).

    Parameters: ``mass_ratio`` one of ``masses``; ``position`` in [0, 1].
    """
    masses = tuple(float(m) for m in masses)
    if float(mass_ratio) not in masses:
        raise ValueError(f"`mass_ratio` = {mass_ratio!r} must be one of `masses` {masses}.")
    if not 0.0 <= position <= 1.0:
        raise ValueError(f"`position` = {position!r} is off the beam; allowed [0, 1].")
    pos, table = _ratio_table(masses, int(n_positions))

    def draw(axes, position, mass_ratio):
        from ...beams import attached_mass_modes
        ax, bx = axes
        for m, row in zip(masses, table):
            bold = m == mass_ratio
            ax.plot(pos, row, lw=2.2 if bold else 0.9, alpha=1.0 if bold else 0.5,
                    label=f"μ = {m:g}")
        ax.axhline(3.0, color="k", lw=0.8, ls=":")
        modes = attached_mass_modes(2, mass_ratio=mass_ratio, position=position)
        ax.plot([position], [modes.ratio], "ko")
        ax.set_xlabel("mass position a = x_M / L")
        ax.set_ylabel("ω₂ / ω₁")
        ax.set_ylim(1.5, 12.0)
        ax.set_title(f"ω₂/ω₁ = {modes.ratio:.4f} at a = {position:.3f}")
        ax.legend(fontsize="small", ncol=2)
        modes.plot(ax=bx)
        bx.set_title(f"μ = {mass_ratio:g}: (β₁L)², (β₂L)² = "
                     f"{modes.frequency_parameter[0]:.4f}, {modes.frequency_parameter[1]:.4f}")

    controls = {"position": Slider("position a", float(position), 0.0, 1.0, 0.002),
                "mass_ratio": Choice("mass ratio μ", list(masses), float(mass_ratio))}
    return Figure(draw, controls, ncols=2, figsize=(11.0, 4.0), name="mass_position_figure",
                  lecture=LECTURE)


def internal_resonance_figure(zeta=0.0, forcing=0.0, sigma=0.0, sigma2=0.0, a0=0.1,
                              mass_ratio=8.0, position=None, t_span=1000.0):
    """Lecture 42 · 6.12: the slow flow of the tuned cantilever, free or forced.

    The two-mode Galerkin model of the cantilever with a mass ``mass_ratio`` at
    ``position`` (default: the inner position with omega2 = 3 omega1,
    :func:`nvlib.tuned_mass_positions`) and its multiple-scales slow flow
    (:func:`nvlib.perturbation.internal_resonance`, built once).  Each redraw integrates
    the slow flow from a1 = ``a0``, a2 = 0 over [0, ``t_span``] and shows a1(t), a2(t)
    (left) and the energy share of mode 2 (right).

    Sliders: modal damping ratio ``zeta`` in [0, 0.01], base acceleration ``forcing``
    in [0, 0.006] (units L/tau^2; f_i = -forcing * participation_i), forcing detuning
    ``sigma`` = Omega - omega1 and internal detuning ``sigma2`` = omega2 - 3 omega1 in
    [-0.03, 0.03] (moving the mass detunes the modes; sigma2 stands in for it), initial
    amplitude ``a0`` in [0, 0.12].
    """
    from ...beams import tuned_mass_positions
    from ...galerkin import reduce_inextensible_cantilever
    if position is None:
        position = float(tuned_mass_positions(mass_ratio)[0])
    model = reduce_inextensible_cantilever(2, mass_ratio=mass_ratio, mass_position=position)
    ir = model.internal_resonance()
    part = model.participation
    w = np.sqrt(np.diag(model.stiffness))
    t_span = float(t_span)

    def draw(axes, zeta, forcing, sigma, sigma2, a0):
        from ...simulate import simulate
        ax, bx = axes
        s = ir.system(sigma, sigma2=sigma2, mu1=zeta * w[0], mu2=zeta * w[1],
                      f1=-forcing * part[0])
        tr = simulate(s, [a0, 0.0, 0.0, 0.0], t_span, n_points=601, rtol=1e-6, atol=1e-9)
        a = ir.amplitudes(tr.x)
        ax.plot(tr.t, a[0], label="a₁ (mode 1)")
        ax.plot(tr.t, a[1], label="a₂ (mode 2)")
        ax.set_xlabel("t (units of √(mL⁴/EI))")
        ax.set_ylabel("modal amplitude (units of L)")
        ax.legend(fontsize="small")
        E = (w[:, None] * a) ** 2
        share = E[1] / np.maximum(E.sum(axis=0), 1e-300)
        bx.plot(tr.t, share, color="C1")
        bx.set_ylim(-0.02, 1.02)
        bx.set_xlabel("t")
        bx.set_ylabel("energy share of mode 2")
        bx.set_title(f"max share {share.max():.3f}")

    controls = {"zeta": Slider("damping ζ", float(zeta), 0.0, 0.01, 0.0005),
                "forcing": Slider("base accel.", float(forcing), 0.0, 0.006, 0.0002),
                "sigma": Slider("detuning σ", float(sigma), -0.03, 0.03, 0.001),
                "sigma2": Slider("internal σ₂", float(sigma2), -0.03, 0.03, 0.001),
                "a0": Slider("initial a₁", float(a0), 0.0, 0.12, 0.005)}
    fig = Figure(draw, controls, ncols=2, figsize=(11.0, 4.0),
                 name="internal_resonance_figure", lecture=LECTURE)
    fig.model, fig.slow_flow = model, ir
    return fig
