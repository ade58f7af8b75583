"""Figures of Module 6, lecture 38: nonlinear normal modes, the nonlinear absorber."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..core import Choice, Figure, Slider

__all__ = ["nnm_figure", "nonlinear_absorber_figure"]

_G_REF = 0.5


def _mode_series(bb, logE_ref, n_points=121):
    """Displacements (n_dof, n_points) over one period at log10 E_ref on a monotone HB
    backbone (coefficients interpolated in log10 E)."""
    lE = np.log10(bb.energy)
    c = bb.coefficients                              # (n, m, N)
    coef = np.array([[np.interp(logE_ref, lE, c[i, k]) for k in range(c.shape[1])]
                     for i in range(c.shape[0])])
    tau = np.linspace(0.0, 2 * np.pi, n_points)
    return coef @ np.cos(np.outer(bb.harmonics, tau))


@lru_cache(maxsize=16)
def _nnm_backbones(kc, n_harmonics):
    """Both HB backbones and first-order limits of CubicTwoDOF(kc, g1 = 0.5) (cached: the
    static figure and its explorer share them)."""
    import nvlib as nv
    s = nv.CubicTwoDOF(kc=kc, g1=_G_REF)
    bbs = [nv.nnm_backbone(s, m, (1e-3, 60.0), method="harmonic_balance",
                           n_harmonics=n_harmonics, ds_max=0.3) for m in (0, 1)]
    return bbs, [nv.nnm_first_order(s, m) for m in (0, 1)]


@lru_cache(maxsize=16)
def _absorber_curve(F, k3, n_harmonics, Omega_range):
    """HB response of the lecture's absorber at one forcing (cached)."""
    import nvlib as nv
    ta = nv.TunedAbsorber(m1=1.0, k1=1.0, c1=0.01, m2=0.1, k2=0.0826, c2=0.0305, k3=k3,
                          F=F, omega=Omega_range[0])
    return nv.harmonic_balance_response(ta, Omega_range, n_harmonics=n_harmonics, dof=0,
                                        ds_max=0.05, max_steps=800)


def nnm_figure(g1=0.5, kc=1.0, log_energy=0.0, kc_values=(0.5, 1.0, 2.0), n_harmonics=5):
    r"""Lecture 38 · 6.8: backbones and modal lines of the 2-DOF system with a cubic spring.

    :math:`\ddot x_1 + x_1 + k_c(x_1 - x_2) + g_1x_1^3 = 0`,
    :math:`\ddot x_2 + x_2 + k_c(x_2 - x_1) = 0` (:class:`nvlib.CubicTwoDOF`; Kerschen et
    al. 2009 for k_c = 1, g_1 = 0.5).  Left: the frequency–energy plot of both NNMs
    (harmonic balance, :func:`nvlib.nnm_backbone`) with the first-order backbones
    (dashed, :func:`nvlib.nnm_first_order`) and the chosen energy; right: the two modes in
    the configuration space (x2 against x1) at that energy, with the linear modal lines.

    Parameters: nonlinearity g1 in [0.1, 2.5] N/m^3, coupling kc (one of ``kc_values``,
    precomputed), log10 of the energy in [-2, 1].  The backbones are computed once per
    coupling for g1 = 0.5; another g1 is the exact rescaling x -> x sqrt(0.5/g1),
    E -> 0.5 E / g1 of the same curves, so a redraw computes nothing.
    """
    kcs = tuple(float(k) for k in kc_values)
    if float(kc) not in kcs:
        raise ValueError(f"`kc` = {kc!r} must be one of `kc_values` {kcs}.")
    data = {k: _nnm_backbones(k, int(n_harmonics)) for k in kcs}
    controls = {"g1": Slider("nonlinearity g1", g1, 0.1, 2.5, 0.05),
                "kc": Choice("coupling kc", list(kcs), float(kc)),
                "log_energy": Slider("log10 energy", log_energy, -2.0, 1.0, 0.05)}
    colors = ("C0", "C3")

    def draw(axes, g1, kc, log_energy):
        ax, ax2 = axes
        bbs, lps = data[float(kc)]
        f = _G_REF / g1                               # E_phys = f E_ref, x_phys = sqrt(f) x_ref
        E = 10.0 ** log_energy
        lim, wmax = 0.0, 0.0
        for m, (bb, lp) in enumerate(zip(bbs, lps)):
            Ep = bb.energy * f
            wmax = max(wmax, float(np.interp(1.0, np.log10(Ep), bb.frequency)))
            ax.semilogx(Ep, bb.frequency, color=colors[m], label=f"NNM {m + 1} (HB)")
            ax.semilogx(Ep, lp.frequency(bb.energy), "--", color=colors[m], lw=0.9)
            w = float(np.interp(np.log10(E / f), np.log10(bb.energy), bb.frequency))
            ax.plot([E], [w], "o", color=colors[m])
            x = _mode_series(bb, np.log10(E / f)) * np.sqrt(f)
            ax2.plot(x[0], x[1], color=colors[m], label=f"NNM {m + 1}, ω = {w:.4f}")
            lim = max(lim, float(np.abs(x).max()))
        for m, lp in enumerate(lps):
            s = lp.shape
            ax2.plot([-lim * s[0], lim * s[0]], [-lim * s[1], lim * s[1]], ":", color="0.5",
                     lw=0.8)
        ax.set_xlim(1e-2, 10.0)
        ax.set_ylim(0.9 * min(lp.omega0 for lp in lps), 1.08 * wmax)
        ax.set_xlabel("energy E (J)")
        ax.set_ylabel("frequency ω (rad/s)")
        ax.set_title(f"frequency–energy plot (g1 = {g1:.2f}, kc = {kc:g})")
        ax.legend(fontsize=8, loc="upper left")
        ax2.set_xlim(-1.1 * lim, 1.1 * lim)
        ax2.set_ylim(-1.1 * lim, 1.1 * lim)
        ax2.set_aspect("equal", adjustable="box")
        ax2.set_xlabel("x1 (m)")
        ax2.set_ylabel("x2 (m)")
        ax2.set_title(f"modal curves at E = {E:.3g} J (dotted: linear modes)")
        ax2.legend(fontsize=8, loc="lower right")

    return Figure(draw, controls, ncols=2, figsize=(11.0, 4.2), name="nnm_figure",
                  lecture="Lecture 38 · 6.8")


def nonlinear_absorber_figure(Omega=0.9, F=0.02, k3=0.2, F_values=(0.005, 0.02, 0.04), n_harmonics=3,
                    Omega_range=(0.7, 1.3)):
    r"""Lecture 38 · 6.8: frequency response of a primary mass with a cubic absorber.

    :class:`nvlib.TunedAbsorber` with m1 = k1 = 1, c1 = 0.01, m2 = 0.1 (mass ratio 0.1),
    Den Hartog's tuning k2 = 0.0826, c2 = 0.0305 and a cubic absorber spring ``k3``,
    forced by F sin(Ωt).  The curves are harmonic-balance continuations with Hill
    stability (:func:`nvlib.harmonic_balance_response`, solid stable, dashed unstable),
    normalised by F; the dotted curve is the linear absorber's closed form
    (:func:`nvlib.harmonic_response`), which they approach as F -> 0.

    Parameters: a frequency cursor Omega in ``Omega_range`` (rad/s; the amplitudes there
    are marked, filled when stable); the forcing F (one of ``F_values``, precomputed) in N;
    the mass shown (primary x1 or absorber x2).
    """
    import nvlib as nv
    Fs = tuple(float(v) for v in F_values)
    if float(F) not in Fs:
        raise ValueError(f"`F` = {F!r} must be one of `F_values` {Fs}.")
    base = nv.TunedAbsorber(m1=1.0, k1=1.0, c1=0.01, m2=0.1, k2=0.0826, c2=0.0305, k3=k3,
                            omega=Omega_range[0])
    rng = (float(Omega_range[0]), float(Omega_range[1]))
    curves = {v: _absorber_curve(v, float(k3), int(n_harmonics), rng) for v in Fs}
    M, C, K = base.matrices()
    W = np.linspace(*Omega_range, 400)
    X = np.abs(nv.harmonic_response(M, C, K, [1.0, 0.0], W))
    controls = {"Omega": Slider("frequency Ω (rad/s)", Omega, Omega_range[0], Omega_range[1],
                                (Omega_range[1] - Omega_range[0]) / 200),
                "F": Choice("forcing F (N)", list(Fs), float(F)),
                "dof": Choice("mass", [("primary x1", 0), ("absorber x2", 1)], 0,
                              style="toggle")}

    def draw(ax, Omega, F, dof):
        from nvlib.continuation import branch_values_at
        from nvlib.plotting import plot_branch
        fr = curves[float(F)]
        a = np.asarray(fr.max_amplitude)[dof]
        plot_branch(fr.values, a / F, fr.stable, ax=ax, color="C0",
                    label=f"cubic absorber, k3 = {k3:g}, F = {F:g} (HB)")
        ax.plot(W, X[dof], ":", color="k", label="linear tuned absorber (closed form)")
        for sp in fr.special("fold"):
            ax.axvline(sp.value, color="0.8", lw=0.8)
        ax.axvline(Omega, color="C1", lw=0.8)
        for y, st in zip(branch_values_at(fr.values, a, Omega), fr.stable_at(Omega)):
            ax.plot([Omega], [y / F], "o", color="C1", mfc="C1" if st else "white")
        ax.set_xlabel("forcing frequency Ω (rad/s)")
        ax.set_ylabel(f"amplitude / F of x{dof + 1} (m/N)")
        ax.set_title("nonlinear absorber: primary response by harmonic balance")
        ax.legend(fontsize=8)

    return Figure(draw, controls, figsize=(8.0, 4.0), name="nonlinear_absorber_figure",
                  lecture="Lecture 38 · 6.8")

