"""The workbench figure (``workbench_figure``, lectures/workbench.ipynb): every method on a
typed equation of motion."""
from __future__ import annotations

import numpy as np

from ..core import Figure, slider

__all__ = ["workbench_figure"]


# ---------------------------------------------------------------------------------------
# The workbench (lectures/workbench.ipynb, issue 16): a typed equation of motion
# ---------------------------------------------------------------------------------------
def _default_range(name, value, forcing):
    """Slider range of a parameter typed with ``value``."""
    if forcing:
        return 0.25 * value, 2.0 * value
    if value > 0:
        return 0.0, 2.0 * value
    if value < 0:
        return 2.0 * value, -2.0 * value
    return -1.0, 1.0


def _section_box(r):
    """(x, x') half-widths of a frame holding every steady response of the (cached) response
    curves: 1.2 times the largest amplitude A and the largest Ω A, or None (free)."""
    if r.Omega is None:
        return None
    amp, vel = [], []
    for name in ("harmonic balance", "harmonic balance (from high)", "sweep up", "sweep down"):
        m = r.methods.get(name)
        if m is None or not m.applies or not len(m.result.amplitude):
            continue
        a, w = np.asarray(m.result.amplitude, float), np.asarray(m.result.values, float)
        ok = np.isfinite(a) & np.isfinite(w)
        if ok.any():
            amp.append(np.max(np.abs(a[ok])))
            vel.append(np.max(np.abs(a[ok] * w[ok])))
    if not amp or not max(amp) > 0:
        return None
    return 1.2 * max(amp), 1.2 * max(vel)


def workbench_figure(text="x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)", params=None, *,
                     ranges=None, Omega_range=None, amplitude=None, x0=None):
    """Workbench · every method on a typed equation of motion (lectures/workbench.ipynb).

    Left: the response curves of :func:`nvlib.workbench.analyze` on one axes (multiple
    scales, harmonic balance with stability, simulated up/down sweeps) with their peak
    amplitudes, or the phase portrait of a free oscillator; right: the Poincaré section at
    the current forcing frequency with the largest Lyapunov exponent.  One slider per
    parameter of the equation (default value from ``params``, else 1; range from
    ``ranges`` or around the value).  A slider move of the forcing frequency reuses the
    response curves (cached) and recomputes only the section and the exponent.
    """
    from nvlib.workbench import analyze, parse_equation
    eq = parse_equation(text)
    params = dict(params or {})
    ranges = dict(ranges or {})
    unknown = set(params) - set(eq.parameters)
    if unknown:
        raise ValueError(f"`params`: unknown parameter(s) {sorted(unknown)}; the equation has "
                         f"{list(eq.parameters)}.")
    controls = {}
    for name in eq.parameters:
        value = float(params.get(name, 1.0))
        lo, hi = ranges.get(name, _default_range(name, value, name == eq.forcing_param))
        controls[name] = slider(name, value, lo, hi)
    settings = dict(Omega_range=Omega_range, amplitude=amplitude, x0=x0)

    def draw(axes, **values):
        ax, ax2 = axes
        r = analyze(eq, values, **settings)
        r.plot(ax=ax)
        fp = eq.forcing_param
        if r.Omega_range is not None and fp in controls:
            # the curves' window and the whole slider range: the marker of the current
            # frequency moves over a fixed frame (a redraw re-renders only the data)
            lo = min(r.Omega_range[0], controls[fp].min)
            hi = max(r.Omega_range[1], controls[fp].max)
            ax.set_xlim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
        p = r["poincare"]
        if p.applies:
            pts = np.asarray(p.result.x).reshape(2, -1)
            if r.Omega is not None and np.all(np.isfinite(pts[:, -1])):   # the steady orbit
                from nvlib.ensemble import integrate_ensemble
                sys = eq.system(values).with_params(**{eq.forcing_param: r.Omega})
                # the section's compiled RK4 (T/200: within 1e-5 of a tight solve_ivp, a
                # millisecond instead of 30-120 ms of adaptive steps)
                T = 2 * np.pi / r.Omega
                orbit = integrate_ensemble(sys, pts[:, -1], 4 * T, T / 200, sample_every=1)
                orbit = orbit.x[:, :, 0]
                ax2.plot(orbit[0], orbit[1], lw=0.6, color="0.6", label="orbit (4 T)")
            ax2.plot(pts[0], pts[1], ".", ms=4, color="C4", label="section")
            box = _section_box(r)
            if box is not None:
                seen = np.hstack([pts] + ([orbit] if r.Omega is not None and
                                          np.all(np.isfinite(pts[:, -1])) else []))
                seen = seen[:, np.all(np.isfinite(seen), axis=0)]
                if seen.size and np.all(np.abs(seen) <= np.array(box)[:, None]):
                    # the same frame at every forcing frequency (a redraw then re-renders
                    # only the data over the saved frame); else matplotlib's autoscale
                    ax2.set_xlim(-box[0], box[0])
                    ax2.set_ylim(-box[1], box[1])
            ax2.legend(fontsize=7, loc="upper right")
        ly = r["lyapunov"]
        lam = f"λ₁ = {ly.result.exponents[0]:+.3f}" if ly.applies else "λ₁: n/a"
        where = f"Ω = {r.Omega:.3g}" if r.Omega is not None else "x' = 0 crossings"
        ax2.set_title(f"Poincaré section ({where}), {lam}", fontsize=9)
        ax2.set_xlabel(eq.state)
        ax2.set_ylabel(eq.state + "'")
        return r

    return Figure(draw, controls, nrows=1, ncols=2, figsize=(10.0, 3.8), name="workbench_figure",
                  lecture="Workbench")
