r"""Figures of Module 6, lectures 36-37: super- and subharmonic resonance, forced self-sustained oscillators.

* Lecture 36 · 6.6: :func:`hard_excitation_figure` -- the first-order response curve of the
  superharmonic (3Ω ≈ ω0) or subharmonic (Ω ≈ 3ω0) resonance of
  :math:`\ddot x + 2\mu\dot x + \omega_0^2x + \alpha_3x^3 = F\cos\Omega t` with a frequency
  cursor and the predicted line spectrum there (:func:`draw_hard_excitation`);
  :func:`subharmonic_region_figure` -- the existence region of the 1/3 subharmonic in the
  (Ω, F) plane in closed form, over a simulated :class:`~nvlib.hard_excitation.HarmonicMap`
  when one is given (:func:`draw_subharmonic_region`).

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import numpy as np

from ...hard_excitation import hard_resonance
from ..core import Choice, Figure, Slider

__all__ = ["hard_excitation_figure", "draw_hard_excitation", "subharmonic_region_figure",
           "draw_subharmonic_region", "HARD_EXCITATION_DEFAULTS", "quadratic_resonance_figure",
           "QUADRATIC_DEFAULTS", "entrainment_figure", "draw_entrainment"]

#: Parameters of lecture 36: omega0 = 1, mu = 0.01, alpha3 = 0.05; F = 1 for the
#: superharmonic, F = 6 for the subharmonic.
HARD_EXCITATION_DEFAULTS = dict(mu=0.01, alpha3=0.05, F={"superharmonic": 1.0, "subharmonic": 6.0},
                                Omega={"superharmonic": 0.34, "subharmonic": 3.2})
_RANGE = {"superharmonic": (0.30, 0.40), "subharmonic": (2.95, 3.45),
          ("superharmonic", 2): (0.46, 0.56), ("subharmonic", 2): (1.92, 2.16)}


def _window(kind, n):
    return _RANGE[kind] if n == 3 else _RANGE[(kind, 2)]


def draw_hard_excitation(axes, kind, mu, alpha3, F, Omega, n_points=121, n=3, alpha2=0.0):
    """Draw the response curve with a cursor at ``Omega`` (left) and the first-order line
    spectrum of the largest stable state there (right) on two axes (``n`` = 3: cubic,
    2: quadratic with ``alpha2``)."""
    ax, axs = axes
    res = hard_resonance(kind, n, mu=mu, alpha2=alpha2, alpha3=alpha3, F=F)
    W = np.linspace(*_window(kind, n), n_points)
    res.response_curve(W).plot(ax=ax, color="C0", label="multiple scales")
    states = res.steady_states(Omega)
    for s in states:
        ax.plot([Omega], [s.amplitude], "o", color="C3" if s.stable else "0.5",
                markerfacecolor="C3" if s.stable else "white", zorder=5)
    ax.axvline(Omega, color="0.6", lw=0.8)
    line = f"{n}Ω" if kind == "superharmonic" else f"Ω/{n}"
    ax.set_ylabel(f"amplitude a of the {line} line")
    ax.set_xlim(*_window(kind, n))
    top = max([s.amplitude for s in states] + [0.1])
    quad = f"α₂ = {alpha2:.3g}, " if n == 2 else ""
    ax.set_title(f"{kind}: μ = {mu:.3g}, {quad}α₃ = {alpha3:.3g}, F = {F:.3g}", fontsize=9)
    ax.set_ylim(0, max(ax.get_ylim()[1], 1.1 * top))
    stable = [s for s in states if s.stable]
    best = stable[-1] if stable else states[0]
    ratios = [1.0, float(n)] if kind == "superharmonic" else [1 / n, 1.0]
    amps = ([2 * abs(best.Lambda), best.amplitude] if kind == "superharmonic"
            else [best.amplitude, 2 * abs(best.Lambda)])
    axs.stem(ratios, amps, basefmt=" ")
    axs.set_xlim(0, 3.5)
    axs.set_ylim(0, 1.15 * max(max(amps), 1e-3))
    axs.set_xticks([1 / n, 1, 2, 3])
    axs.set_xticklabels([f"1/{n}", "1", "2", "3"])
    axs.set_xlabel("frequency / Ω")
    axs.set_ylabel("line amplitude")
    axs.set_title(f"spectrum at Ω = {Omega:.4g} ({'stable' if best.stable else 'trivial'} state)",
                  fontsize=9)


def hard_excitation_figure(kind="subharmonic", mu=0.01, alpha3=0.05, F=None, Omega=None):
    """Lecture 36 · 6.6: a super- or subharmonic resonance of the hard-forced Duffing oscillator.

    Sliders on the damping ``mu``, the cubic coefficient ``alpha3`` (hardening > 0,
    softening < 0), the forcing ``F`` and a frequency cursor ``Omega``; ``kind`` chooses
    the resonance (defaults of F and Omega: :data:`HARD_EXCITATION_DEFAULTS`).  Left: the
    first-order multiple-scales response (:func:`nvlib.hard_resonance`; stable solid,
    unstable dashed, the trivial subharmonic state a = 0 included); right: the predicted
    lines of the largest stable state at the cursor.  A redraw solves the closed-form
    frequency-response relation on 121 frequencies.
    """
    d = HARD_EXCITATION_DEFAULTS
    kind = Choice("resonance", ["superharmonic", "subharmonic"], kind).value
    F = d["F"][kind] if F is None else F
    Omega = d["Omega"][kind] if Omega is None else Omega
    lo, hi = _RANGE[kind]
    controls = {
        "mu": Slider("damping μ", mu, 0.002, 0.05, 0.001, readout_format=".3f"),
        "alpha3": Slider("cubic α₃", alpha3, -0.1, 0.1, 0.005, readout_format=".3f"),
        "F": Slider("forcing F", F, 0.2, 12.0, 0.1, readout_format=".2f"),
        "Omega": Slider("cursor Ω / window centre", Omega / (lo + hi) * 2, 0.9, 1.1, 0.002,
                        readout_format=".3f"),
        "kind": Choice("resonance", ["superharmonic", "subharmonic"], kind, style="toggle"),
    }

    def draw(axes, kind, mu, alpha3, F, Omega):
        a, b = _RANGE[kind]
        W = np.clip(Omega * (a + b) / 2, a, b)
        if alpha3 == 0:
            alpha3 = 1e-4
        draw_hard_excitation(axes, kind, mu, alpha3, F, W)

    return Figure(draw, controls, ncols=2, figsize=(10.0, 3.6), name="hard_excitation_figure",
                  lecture="Lecture 36 · 6.6")


def draw_subharmonic_region(ax, mu, alpha3, harmonic_map=None, F=None, W_range=(2.9, 3.5),
                            F_max=16.0):
    """The closed-form existence region of the 1/3 subharmonic (its boundary F±(Ω) and
    tip), over the simulated map when given; a horizontal line at ``F``."""
    res = hard_resonance("subharmonic", 3, mu=mu, alpha3=alpha3, F=1.0)
    if harmonic_map is not None:
        harmonic_map.plot(ax=ax, vmin=0)
    W = np.linspace(*W_range, 400)
    lo, hi = res.existence_boundary(W)
    ax.plot(W, lo, color="C0", lw=1.6, label="multiple scales F±(Ω)")
    ax.plot(W, hi, color="C0", lw=1.6)
    tip = res.threshold_frequency()
    ax.axvline(tip, color="C0", ls=":", lw=1.0, label=f"tip Ω = 3ω₀ + √63 μ = {tip:.4f}"
               if alpha3 > 0 else f"tip Ω = {tip:.4f}")
    if F is not None:
        ax.axhline(F, color="C3", lw=0.9, label=f"F = {F:g}")
    ax.set_xlim(*W_range)
    ax.set_ylim(0, F_max)
    ax.set_xlabel("forcing frequency Ω")
    ax.set_ylabel("forcing amplitude F")
    ax.legend(fontsize=7, loc="upper left")


def subharmonic_region_figure(mu=0.01, alpha3=0.05, F=6.0, harmonic_map=None):
    """Lecture 36 · 6.6: where the 1/3 subharmonic exists in the (Ω, F) plane.

    Sliders on ``mu``, ``alpha3`` and a forcing line ``F``: the closed-form region of
    first-order multiple scales (:meth:`nvlib.HardResonance.existence_boundary`).  A
    simulated ``harmonic_map`` (:func:`nvlib.harmonic_map`, its 1/3 line as a colour map)
    is drawn underneath only at its own parameters (the sliders' defaults), so a redraw
    never simulates.
    """
    if harmonic_map is not None and (harmonic_map.ratio.numerator, harmonic_map.ratio.denominator) != (1, 3):
        raise ValueError("`harmonic_map` must map the 1/3 line (ratio=(1, 3)).")
    mu0, al0 = mu, alpha3
    controls = {
        "mu": Slider("damping μ", mu, 0.002, 0.03, 0.001, readout_format=".3f"),
        "alpha3": Slider("cubic α₃", alpha3, 0.01, 0.2, 0.005, readout_format=".3f"),
        "F": Slider("forcing F", F, 0.5, 16.0, 0.1, readout_format=".2f"),
    }

    def draw(ax, mu, alpha3, F):
        same = abs(mu - mu0) < 1e-12 and abs(alpha3 - al0) < 1e-12
        draw_subharmonic_region(ax, mu, alpha3, harmonic_map if same else None, F)

    return Figure(draw, controls, figsize=(6.4, 4.2), name="subharmonic_region_figure",
                  lecture="Lecture 36 · 6.6")


# ---- Lecture 37: quadratic resonances, forced van der Pol ----
#: Parameters of lecture 37's quadratic resonances: mu = 0.01, alpha2 = 0.05, alpha3 = 0.02;
#: F = 0.6 (superharmonic, 2 Omega ~ omega0) and F = 3 (subharmonic, Omega ~ 2 omega0).
QUADRATIC_DEFAULTS = dict(mu=0.01, alpha2=0.05, alpha3=0.02,
                          F={"superharmonic": 0.6, "subharmonic": 3.0},
                          Omega={"superharmonic": 0.5, "subharmonic": 2.04})


def quadratic_resonance_figure(kind="subharmonic", mu=0.01, alpha2=0.05, alpha3=0.02, F=None,
                               Omega=None):
    """Lecture 37 · 6.7: the Ω ≈ 2ω0 subharmonic and Ω ≈ ω0/2 superharmonic of a quadratic spring.

    :math:`\\ddot x + 2\\mu\\dot x + \\omega_0^2x + \\alpha_2x^2 + \\alpha_3x^3 = F\\cos\\Omega t`:
    sliders on ``mu``, ``alpha2``, ``alpha3`` (the cubic term limits the subharmonic), ``F``
    and a frequency cursor; ``kind`` chooses the resonance (defaults:
    :data:`QUADRATIC_DEFAULTS`).  Left: first-order multiple scales
    (:func:`nvlib.hard_resonance` with n = 2); right: the predicted lines at the cursor.
    """
    d = QUADRATIC_DEFAULTS
    kind = Choice("resonance", ["superharmonic", "subharmonic"], kind).value
    F = d["F"][kind] if F is None else F
    Omega = d["Omega"][kind] if Omega is None else Omega
    lo, hi = _window(kind, 2)
    controls = {
        "mu": Slider("damping μ", mu, 0.002, 0.05, 0.001, readout_format=".3f"),
        "alpha2": Slider("quadratic α₂", alpha2, 0.01, 0.1, 0.005, readout_format=".3f"),
        "alpha3": Slider("cubic α₃", alpha3, 0.005, 0.1, 0.005, readout_format=".3f"),
        "F": Slider("forcing F", F, 0.1, 6.0, 0.05, readout_format=".2f"),
        "Omega": Slider("cursor Ω / window centre", Omega / (lo + hi) * 2, 0.95, 1.05, 0.001,
                        readout_format=".3f"),
        "kind": Choice("resonance", ["superharmonic", "subharmonic"], kind, style="toggle"),
    }

    def draw(axes, kind, mu, alpha2, alpha3, F, Omega):
        a, b = _window(kind, 2)
        draw_hard_excitation(axes, kind, mu, alpha3, F, np.clip(Omega * (a + b) / 2, a, b),
                             n=2, alpha2=alpha2)

    return Figure(draw, controls, ncols=2, figsize=(10.0, 3.6),
                  name="quadratic_resonance_figure", lecture="Lecture 37 · 6.7")


def draw_entrainment(axes, eps, F, Omega, tongues=None, W_range=(0.8, 1.2), F_max=0.4):
    """Left: the locking region of the forced van der Pol oscillator by averaging in the
    (Ω, F) plane, over simulated ``tongues`` when given, with the point (Ω, F); right: the
    locked amplitudes against Ω at this F (stable solid, unstable dashed)."""
    from ...plotting import plot_branch
    from ...hard_excitation import entrainment
    ax, ax2 = axes
    ent = entrainment(eps)
    if tongues is not None:
        tongues.plot(ax=ax, fractions=((1, 1),), vmin=0.8, vmax=1.2)
    W = np.linspace(*W_range, 401)
    ax.plot(W, ent.locking_boundary(W), color="C1", lw=1.6, label="averaging: locking boundary")
    locked = bool(ent.locked(Omega, F))
    ax.plot([Omega], [F], "o", color="C3", mfc="C3" if locked else "white", zorder=5,
            label="locked" if locked else "quasi-periodic")
    ax.set_xlim(*W_range)
    ax.set_ylim(0, F_max)
    ax.set_xlabel("forcing frequency Ω")
    ax.set_ylabel("forcing amplitude F")
    ax.legend(fontsize=7, loc="upper center")
    ax.set_title(f"ε = {eps:.3g}: entrainment region", fontsize=9)
    Wr = np.linspace(*W_range, 161)
    n_max = 3
    amp = np.full((n_max, Wr.size), np.nan)
    stab = np.zeros((n_max, Wr.size), bool)
    for j, w in enumerate(Wr):
        for k, s in enumerate(ent.states(w, F)[:n_max]):
            amp[k, j], stab[k, j] = s["amplitude"], s["stable"]
    counts = np.isfinite(amp).sum(axis=0)                  # join roots across equal counts
    cut = np.flatnonzero(np.diff(counts)) + 1
    for i0, i1 in zip(np.r_[0, cut], np.r_[cut, counts.size]):
        for k in range(counts[i0]):
            plot_branch(Wr[i0:i1], amp[k, i0:i1], stab[k, i0:i1], ax=ax2, color="C0")
    ax2.axvline(Omega, color="0.6", lw=0.8)
    ax2.axhline(2.0, color="0.6", lw=0.8, ls=":")
    ax2.set_xlim(*W_range)
    ax2.set_ylim(0, 3.5)
    ax2.set_xlabel("forcing frequency Ω")
    ax2.set_ylabel("locked amplitude a")
    ax2.set_title(f"F = {F:.3g}: {'locked' if locked else 'no stable locked state'} at Ω = "
                  f"{Omega:.3f}", fontsize=9)


def entrainment_figure(eps=0.1, F=0.1, Omega=1.05, tongues=None):
    """Lecture 37 · 6.7: entrainment of the forced van der Pol oscillator.

    :math:`\\ddot x - \\varepsilon(1 - x^2)\\dot x + x = F\\cos\\Omega t`: sliders on the
    self-excitation ``eps``, the forcing ``F`` and ``Omega``.  Left: the locking region of
    first-order averaging (:meth:`nvlib.Entrainment.locking_boundary`), drawn over
    simulated ``tongues`` (:func:`nvlib.arnold_tongues`, the rotation number as colour) at
    their own ``eps`` only; right: the locked amplitudes against Ω at this F.  A redraw
    solves the averaged cubic on 161 frequencies (no simulation).
    """
    eps0 = eps
    controls = {
        "eps": Slider("self-excitation ε", eps, 0.02, 0.3, 0.005, readout_format=".3f"),
        "F": Slider("forcing F", F, 0.0, 0.4, 0.005, readout_format=".3f"),
        "Omega": Slider("forcing Ω", Omega, 0.8, 1.2, 0.002, readout_format=".3f"),
    }

    def draw(axes, eps, F, Omega):
        same = abs(eps - eps0) < 1e-12
        draw_entrainment(axes, eps, F, Omega, tongues if same else None)

    return Figure(draw, controls, ncols=2, figsize=(10.0, 3.6), name="entrainment_figure",
                  lecture="Lecture 37 · 6.7")
