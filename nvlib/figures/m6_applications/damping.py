r"""Figures of Module 6, lectures 33-34: damping laws, their identification, negative damping.

* Lecture 33 · 6.3: :func:`damping_decay_figure` -- a free-decay record of
  :math:`\ddot u + u = -\varepsilon\,D(\dot u)` (viscous, quadratic or Coulomb damping,
  :class:`~nvlib.models.DecayLawOscillator`) with measurement noise, the averaged envelope,
  and the law identified from the record (:func:`~nvlib.identification.identify_damping`).

Each ``<name>_figure`` returns a :class:`~nvlib.figures.core.Figure`; nothing here imports
ipywidgets.
"""
from __future__ import annotations

import numpy as np

from .. import core as _core
from ...identification import identify_damping
from ...models import DecayLawOscillator

Figure, Slider, Choice = _core.Figure, _core.Slider, _core.Choice

__all__ = ["damping_decay_figure", "draw_damping_decay", "decay_record", "DECAY_LAWS"]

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


def damping_decay_figure(law="viscous", eps=0.05, noise=0.01, seed=3, t_end=60.0,
                         n_points=3001):
    """Lecture 33 · 6.3: a free-decay record, its averaged envelope and the identified law.

    Left: u(t) of u'' + u = -eps D(u') released from u = 1 (D = 2u' viscous, u'|u'|
    quadratic, sign(u') Coulomb, sticking inside the dead band abs(u) <= eps), with white
    measurement noise of standard deviation ``noise`` (fixed ``seed``), and the envelope
    of first-order averaging.  Right: the peaks of abs(u) with the three fitted laws and
    the one :func:`~nvlib.identification.identify_damping` picks, with the coefficient's
    95 % interval (true values 2 eps, eps, eps).  Parameters: the law, eps in [0.01, 0.1]
    (steps of 0.01; every record is precomputed when the figure is built), noise in
    [0, 0.05].
    """
    t = np.linspace(0.0, float(t_end), int(n_points))
    grid = np.round(np.arange(0.01, 0.1001, 0.01), 2)
    records = {(name, float(e)): decay_record(name, float(e), t)
               for name in ("viscous", "coulomb") for e in grid}
    # quadratic damping has no closed form: the ten records in one compiled ensemble run
    # (RK4 at the sample step 0.02: error ~2e-8)
    from ...ensemble import integrate_ensemble
    quad = DecayLawOscillator(eps=0.05, kv=0.0, kq=1.0)
    run = integrate_ensemble(quad, np.tile([[1.0], [0.0]], grid.size), (0.0, float(t_end)),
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
