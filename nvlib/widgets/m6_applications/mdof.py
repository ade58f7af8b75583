"""Explorers of Module 6, lecture 38: nonlinear normal modes, the nonlinear absorber."""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["nnm_explorer", "nonlinear_absorber_explorer"]


def nnm_explorer(g1=0.5, kc=1.0, log_energy=0.0, kc_values=(0.5, 1.0, 2.0), n_harmonics=5):
    """Lecture 38 · 6.8: backbones and modal lines of the 2-DOF system with a cubic spring.

    Sliders over :func:`nvlib.figures.nnm_figure` (its docstring describes the figure and
    the arguments).
    """
    return Explorer(_figures.nnm_figure(g1=g1, kc=kc, log_energy=log_energy,
                                        kc_values=kc_values, n_harmonics=n_harmonics))


def nonlinear_absorber_explorer(Omega=0.9, F=0.02, k3=0.2, F_values=(0.005, 0.02, 0.04), n_harmonics=3,
                      Omega_range=(0.7, 1.3)):
    """Lecture 38 · 6.8: frequency response of a primary mass with a cubic absorber.

    Controls over :func:`nvlib.figures.nonlinear_absorber_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.nonlinear_absorber_figure(Omega=Omega, F=F, k3=k3, F_values=F_values,
                                             n_harmonics=n_harmonics, Omega_range=Omega_range))
