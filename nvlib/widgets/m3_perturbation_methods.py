"""Explorers of Module 3 -- Approximate (perturbation) methods (lectures 11-22).

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m3_perturbation_methods`) and has its ``lecture``.
"""
from __future__ import annotations

from .. import figures as _figures
from .core import Explorer

__all__ = ["hopf_normal_form_explorer", "modified_lp_explorer", "multiple_scales_free_explorer",
           "straightforward_expansion_explorer", "lindstedt_poincare_explorer",
           "forced_mms_explorer", "higher_order_mms_explorer", "averaging_explorer",
           "generalized_averaging_explorer", "harmonic_balance_explorer",
           "intrinsic_hb_explorer", "incremental_hb_explorer"]


def hopf_normal_form_explorer(t_span=150.0, mu=0.05, c=-1.0):
    """Lecture 19 · 3.9: Hopf normal form of x'' - (mu + c x^2 - x^4) x' + x = 0.

    Sliders over :func:`nvlib.figures.hopf_normal_form_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.hopf_normal_form_figure(t_span=t_span, mu=mu, c=c))


def modified_lp_explorer(n_periods=4.0, steps_per_period=200):
    """Lecture 13 · 3.3: modified against classical Lindstedt-Poincaré for u'' + u + eps u^3 = 0.

    Sliders over :func:`nvlib.figures.modified_lp_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.modified_lp_figure(n_periods=n_periods,
                                                steps_per_period=steps_per_period))


def multiple_scales_free_explorer(t_max=300.0, dt=0.02):
    """Lecture 14 · 3.4: first-order multiple scales for free vibration against the simulation.

    Sliders over :func:`nvlib.figures.multiple_scales_free_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.multiple_scales_free_figure(t_max=t_max, dt=dt))


def straightforward_expansion_explorer(eps=0.1, a=1.0, order=1, t_span=80.0, dt=0.01):
    """Lecture 11 · 3.1: the straightforward expansion of u'' + u + eps u^3 = 0 and its error.

    Sliders over :func:`nvlib.figures.straightforward_expansion_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.straightforward_expansion_figure(eps=eps, a=a, order=order,
                                                              t_span=t_span, dt=dt))


def lindstedt_poincare_explorer(eps=0.5, a=1.0, order=2, system="Duffing, hardening",
                                periods=8.0, dt=0.01):
    """Lecture 12 · 3.2: Lindstedt--Poincaré frequency and solution against the exact ones.

    Sliders over :func:`nvlib.figures.lindstedt_poincare_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.lindstedt_poincare_figure(eps=eps, a=a, order=order,
                                                       system=system, periods=periods, dt=dt))


def forced_mms_explorer(f=1.25, mu=0.25, alpha=1.0):
    """Lecture 15 · 3.5: multiple-scales response curve of the Duffing primary resonance.

    Sliders over :func:`nvlib.figures.forced_mms_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.forced_mms_figure(f=f, mu=mu, alpha=alpha))


def higher_order_mms_explorer(mu=0.25, Omega_range=(0.6, 1.8), n_omega=120):
    """Lecture 22 · 3.12: first- against second-order multiple scales, with an HB reference.

    Sliders over :func:`nvlib.figures.higher_order_mms_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.higher_order_mms_figure(mu=mu, Omega_range=Omega_range,
                                                     n_omega=n_omega))


def averaging_explorer(t_max=300.0, dt=0.02):
    """Lecture 17 · 3.7: first-order averaging (Krylov-Bogoliubov) against the simulation.

    Sliders over :func:`nvlib.figures.averaging_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.averaging_figure(t_max=t_max, dt=dt))


def generalized_averaging_explorer(eps_max=1.0, n_table=20):
    """Lecture 18 · 3.8: van der Pol's limit cycle by generalized (second-order KBM) averaging.

    Sliders over :func:`nvlib.figures.generalized_averaging_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.generalized_averaging_figure(eps_max=eps_max, n_table=n_table))


def harmonic_balance_explorer(delta=0.2, alpha=1.0, beta=1.0, H_ref=21):
    """Lecture 16 · 3.6: multi-harmonic balance of the forced Duffing oscillator against H.

    Sliders over :func:`nvlib.figures.harmonic_balance_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.harmonic_balance_figure(delta=delta, alpha=alpha, beta=beta,
                                                     H_ref=H_ref))


def intrinsic_hb_explorer(q=0.5, mu_max=0.3, n_table=10):
    """Lecture 21 · 3.11: the Hopf limit cycle by intrinsic multiple-scale harmonic balance.

    Sliders over :func:`nvlib.figures.intrinsic_hb_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.intrinsic_hb_figure(q=q, mu_max=mu_max, n_table=n_table))


def incremental_hb_explorer(masses=(1.0, 1.0), damping=0.02, cubic=0.5, H_curve=3, H_ref=9):
    """Lecture 20 · 3.10: the 2-DOF chain by harmonic balance, against the number of harmonics.

    Sliders over :func:`nvlib.figures.incremental_hb_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.incremental_hb_figure(masses=masses, damping=damping, cubic=cubic,
                                                   H_curve=H_curve, H_ref=H_ref))
