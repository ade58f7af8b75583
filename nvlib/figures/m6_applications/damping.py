r"""Figures of Module 6, lectures 33-34: damping laws, their identification, negative damping.

* Lecture 33 · 6.3: :func:`damping_decay_figure` -- a free-decay record of
  :math:`\ddot u + u = -\varepsilon\,D(\dot u)` (viscous, quadratic or Coulomb damping,
  :class:`~nvlib.models.DecayLawOscillator`) with measurement noise, the averaged envelope,
  and the law identified from the record (:func:`~nvlib.identification.identify_damping`).
* Lecture 34 · 6.4: :func:`relaxation_figure` -- the van der Pol limit cycle from nearly
  harmonic to relaxation oscillations: time history, phase plane and the period against
  eps with the small-eps (Lindstedt) and large-eps (relaxation) asymptotics.

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import numpy as np

from .. import core as _core
from ...identification import identify_damping
from ...models import DecayLawOscillator

Figure, Slider, Choice = _core.Figure, _core.Slider, _core.Choice

__all__ = ["damping_decay_figure", "draw_damping_decay", "decay_record", "DECAY_LAWS",
           "relaxation_figure", "draw_relaxation", "relaxation_cycles"]

#: The laws of the explorer: name -> the DecayLawOscillator coefficients (times eps).
DECAY_LAWS = {"viscous": {"kv": 1.0}, "quadratic": {"kq": 1.0}, "coulomb": {"kc": 1.0}}
_COLORS = {"viscous": "tab:blue", "quadratic": "tab:orange", "coulomb": "tab:green"}


def decay_record(law, eps, t, a0=1.0):
    """Noise-free record u(t) of the damping law ``law`` at strength ``eps`` from u = a0.

    ``DecayLawOscillator(eps, **DECAY_LAWS[law]).free_decay``: exact for viscous and
    Coulomb damping (sticking at the first turning point inside abs(u) <= eps), integrated
    for quadratic damping.
    """
    if law not in DECAY_LAWS:
        raise ValueError(f"`law` must be one of {list(DECAY_LAWS)}, got {law!r}.")
    kw = {"kv": 0.0, "kq": 0.0, "kc": 0.0, **DECAY_LAWS[law]}
    return DecayLawOscillator(eps=eps, **kw).free_decay(t, a0)


def draw_damping_decay(axes, records, t, noise_unit, law, eps, noise):
    """Draw a decay record with noise and its identification on two axes; returns the
    :class:`~nvlib.identification.DampingIdentification` (or the ValueError's text)."""
    ax1, ax2 = axes
    for ax in axes:
        _core.reset_axes(ax)
    x = records[(law, eps)] + noise * noise_unit
    kw = {"kv": 0.0, "kq": 0.0, "kc": 0.0, **DECAY_LAWS[law]}
    env = DecayLawOscillator(eps=eps, **kw).averaged_amplitude(t, 1.0)
    ax1.plot(t, x, color="0.35", lw=0.7, label="record u(t)")
    ax1.plot(t, env, color=_COLORS[law], lw=1.5, label="averaged envelope ±a(t)")
    ax1.plot(t, -env, color=_COLORS[law], lw=1.5)
    if law == "coulomb":
        ax1.axhspan(-eps, eps, color="tab:red", alpha=0.12, lw=0, label="dead band |u| ≤ ε")
    ax1.set_xlabel("t")
    ax1.set_ylabel("u")
    ax1.set_ylim(-1.15, 1.15)
    ax1.legend(fontsize="x-small", loc="upper right")
    ax1.set_title(f"{law} damping, ε = {eps:.2f}, noise {noise:.3f}", fontsize="medium")
    try:
        res = identify_damping(t, x)
    except ValueError as err:
        ax2.text(0.5, 0.5, str(err), ha="center", va="center", wrap=True, fontsize="small",
                 transform=ax2.transAxes)
        return str(err)
    res.plot(ax=ax2)
    lo, hi = res.interval
    ax2.set_title(f"identified: {res.law}, coefficient {res.coefficient:.4f} "
                  f"∈ [{lo:.4f}, {hi:.4f}]", fontsize="medium")
    ax2.legend(fontsize="x-small", loc="upper right")
    ax2.set_ylim(0.0, 1.1)
    return res


def damping_decay_figure(law="viscous", eps=0.05, noise=0.01, seed=3, t_span=60.0,
                         n_points=3001):
    """Lecture 33 · 6.3: a free-decay record, its averaged envelope and the identified law.

    Left: u(t) of u'' + u = -eps D(u') released from u = 1 (D = 2u' viscous, u' abs(u')
    quadratic, sign(u') Coulomb, sticking inside the dead band abs(u) <= eps), with white
    measurement noise of standard deviation ``noise`` (fixed ``seed``), and the envelope
    of first-order averaging.  Right: the peaks of abs(u) with the three fitted laws and
    the one :func:`~nvlib.identification.identify_damping` picks, with the coefficient's
    95 % interval (true values 2 eps, eps, eps).  Parameters: the law, eps in [0.01, 0.1]
    (steps of 0.01; every record is precomputed when the figure is built), noise in
    [0, 0.05].
    """
    t = np.linspace(0.0, float(t_span), int(n_points))
    grid = np.round(np.arange(0.01, 0.1001, 0.01), 2)
    records = {(name, float(e)): decay_record(name, float(e), t)
               for name in ("viscous", "coulomb") for e in grid}
    # quadratic damping has no closed form: the ten records in one compiled ensemble run
    # (RK4 at the sample step 0.02: error ~2e-8)
    from ...ensemble import integrate_ensemble
    quad = DecayLawOscillator(eps=0.05, kv=0.0, kq=1.0)
    run = integrate_ensemble(quad, np.tile([[1.0], [0.0]], grid.size), (0.0, float(t_span)),
                             t[1] - t[0], sample_every=1, params={"eps": grid})
    xq = np.asarray(run.x)
    xq = xq[0] if xq.shape[0] == 2 else xq[:, 0]          # (n_samples, members)
    for k, e in enumerate(grid):
        records[("quadratic", float(e))] = np.asarray(xq[: t.size, k], dtype=float)
    noise_unit = np.random.default_rng(seed).standard_normal(t.size)
    controls = {"eps": Slider("strength ε", eps, 0.01, 0.1, 0.01, readout_format=".2f"),
                "noise": Slider("noise σ", noise, 0.0, 0.05, 0.005, readout_format=".3f"),
                "law": Choice("damping law", list(DECAY_LAWS), law, style="toggle")}

    def draw(axes, eps, noise, law):
        e = float(np.round(np.clip(eps, 0.01, 0.1), 2))
        return draw_damping_decay(axes, records, t, noise_unit, law, e, noise)

    return Figure(draw, controls, ncols=2, figsize=(11.0, 3.8), name="damping_decay_figure",
                  lecture="Lecture 33 · 6.3")


def relaxation_cycles(eps_values, t_span=150.0, dt=0.008, t_transient=None):
    """Van der Pol cycles for many eps at once (one compiled RK4 ensemble run from (2, 0)).

    Returns ``(t, x, periods)``: sample times (every 4 steps), states of shape
    (2, n_samples, n_eps) and the periods from the mean spacing of the sampled maxima of x
    after ``t_transient`` (default t_span / 3), NaN with fewer than two maxima.
    """
    from ...ensemble import integrate_ensemble
    from ...models import VanDerPol
    from ...simulate import sampled_maxima
    eps_values = np.asarray(eps_values, dtype=float)
    run = integrate_ensemble(VanDerPol(eps=1.0), np.tile([[2.0], [0.0]], eps_values.size),
                             float(t_span), dt, sample_every=4, params={"eps": eps_values})
    t = np.asarray(run.t, dtype=float)
    x = np.asarray(run.x, dtype=float)
    if x.shape[:2] != (2, t.size):
        x = np.moveaxis(x, 0, 1)
    t_tr = t_span / 3 if t_transient is None else t_transient
    periods = np.full(eps_values.size, np.nan)
    late = t > t_tr
    for k in range(eps_values.size):
        tp, _ = sampled_maxima(t[late], x[0, late, k])
        if tp.size >= 2:
            periods[k] = (tp[-1] - tp[0]) / (tp.size - 1)
    return t, x, periods


def draw_relaxation(axes, eps_grid, t, x, periods, eps):
    """Draw the van der Pol cycle at the grid value nearest ``eps``: x(t) over two periods,
    the phase plane and T/eps against eps with its asymptotes; returns the index used."""
    from ...self_excited import relaxation_period
    ax1, ax2, ax3 = axes
    for ax in axes:
        _core.reset_axes(ax)
    k = int(np.argmin(np.abs(np.log(eps_grid) - np.log(eps))))
    e, T = eps_grid[k], periods[k]
    sel = t > t[-1] - 2.0 * T if np.isfinite(T) else t > t[-1] / 2
    ax1.plot((t[sel] - t[sel][0]) / T, x[0, sel, k], color="k", lw=1.2)
    ax1.set_xlabel("t / T")
    ax1.set_ylabel("x")
    ax1.set_ylim(-2.4, 2.4)
    ax1.set_title(f"ε = {e:.3g}: T = {T:.4f}", fontsize="medium")
    ax2.plot(x[0, sel, k], x[1, sel, k] / max(1.0, e), color="tab:blue", lw=1.2)
    ax2.set_xlabel("x")
    ax2.set_ylabel("v / max(1, ε)")
    ax2.set_title("phase plane", fontsize="medium")
    ee = np.geomspace(eps_grid[0], eps_grid[-1], 200)
    ax3.plot(eps_grid, periods / eps_grid, "o", ms=3, color="k", label="simulated")
    small = ee < 1.5
    ax3.plot(ee[small], 2 * np.pi * (1 + ee[small] ** 2 / 16) / ee[small], color="tab:orange",
             label="Lindstedt 2π(1 + ε²/16)")
    big = ee > 2.0
    ax3.plot(ee[big], relaxation_period(ee[big]) / ee[big], color="tab:green",
             label="(3 − 2 ln 2) + 3α ε^(−4/3)")
    ax3.axhline(3 - 2 * np.log(2), color="0.6", ls=":", lw=1)
    ax3.plot([e], [T / e], "o", ms=8, mfc="none", mec="tab:red")
    ax3.set_xscale("log")
    ax3.set_yscale("log")
    ax3.set_xlabel("ε")
    ax3.set_ylabel("T / ε")
    ax3.legend(fontsize="x-small")
    return k


def relaxation_figure(eps=5.0, eps_max=20.0, n_eps=30):
    """Lecture 34 · 6.4: the van der Pol cycle from harmonic to relaxation oscillations.

    x'' - eps (1 - x^2) x' + x = 0 on a geometric grid of ``n_eps`` values of eps in
    [0.1, eps_max], all integrated at build time in one compiled ensemble run
    (:func:`relaxation_cycles`); the slider picks the nearest grid value.  Left: two
    periods of x(t); middle: the cycle in the phase plane; right: T/eps against eps with
    Lindstedt's 2 pi (1 + eps^2/16) and the relaxation asymptotics
    (:func:`nvlib.relaxation_period`).
    """
    eps_grid = np.geomspace(0.1, float(eps_max), int(n_eps))
    # three periods of the slowest cycle (T < 1.614 eps + 8), the first one discarded
    t, x, periods = relaxation_cycles(eps_grid, t_span=max(40.0, 3.2 * (1.614 * eps_max + 8)))
    controls = {"eps": Slider("ε", eps, 0.1, float(eps_max), 0.1, readout_format=".3g")}

    def draw(axes, eps):
        return draw_relaxation(axes, eps_grid, t, x, periods, eps)

    return Figure(draw, controls, ncols=3, figsize=(12.0, 3.6), name="relaxation_figure",
                  lecture="Lecture 34 · 6.4")
