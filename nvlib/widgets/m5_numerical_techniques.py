"""Explorers of Module 5 -- Numerical techniques (lectures 28-30).

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m5_numerical_techniques`) and has its ``lecture``.
"""
from __future__ import annotations

from .. import figures as _figures
from .core import Explorer

__all__ = ["basin_explorer", "poincare_explorer", "integrator_explorer", "response_curve_explorer"]


def basin_explorer(n=90, t_span=40.0):
    """Lecture 30 · 5.3: basins of the unforced two-well Duffing recomputed as damping changes.

    Sliders over :func:`nvlib.figures.basin_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.basin_figure(n=n, t_span=t_span))


def poincare_explorer(n_points=600, n_transient=100, steps_per_period=100):
    """Lecture 30 · 5.3: stroboscopic Poincare section of the forced two-well Duffing.

    Sliders over :func:`nvlib.figures.poincare_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.poincare_figure(n_points=n_points, n_transient=n_transient,
                                             steps_per_period=steps_per_period))


def integrator_explorer(method="rk4", dt=0.25, periods=5):
    """Lecture 28 · 5.1: one fixed-step scheme on x'' + x = 0 against the exact solution.

    Sliders over :func:`nvlib.figures.integrator_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.integrator_figure(method=method, dt=dt, periods=periods))


def response_curve_explorer(gamma=0.2, delta=0.1, alpha=1.0, beta=0.3, Omega_max=2.5):
    """Lecture 29 · 5.2: the Duffing response curve by harmonic balance, with its jumps.

    Sliders over :func:`nvlib.figures.response_curve_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.response_curve_figure(gamma=gamma, delta=delta, alpha=alpha,
                                                   beta=beta, Omega_max=Omega_max))
