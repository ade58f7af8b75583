"""Explorers of Module 4 -- Stability and bifurcation (lectures 23-27).

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m4_stability_bifurcation`) and has its ``lecture``.
"""
from __future__ import annotations

from .. import figures as _figures
from .core import Explorer

__all__ = ["trace_determinant_explorer", "bifurcation_explorer", "duffing_fold_explorer",
           "floquet_response_explorer", "periodic_bifurcation_explorer",
           "chaos_dashboard_explorer"]


def trace_determinant_explorer(c=0.5, k=1.0):
    """Lecture 23 · 4.1: move x'' + c x' + k x = 0 through the trace–determinant plane.

    Sliders over :func:`nvlib.figures.trace_determinant_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.trace_determinant_figure(c=c, k=k))


def bifurcation_explorer(mu=0.25, kind="pitchfork", h=0.0, subcritical=False):
    """Lecture 24 · 4.2: the normal forms of the fixed-point bifurcations.

    Controls over :func:`nvlib.figures.bifurcation_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.bifurcation_figure(mu=mu, kind=kind, h=h, subcritical=subcritical))


def duffing_fold_explorer(f=0.3, mu=0.1, alpha=1.0, f_max=0.6):
    """Lecture 24 · 4.2: jump points of the Duffing response and the cusp in (sigma, f).

    Sliders over :func:`nvlib.figures.duffing_fold_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.duffing_fold_figure(f=f, mu=mu, alpha=alpha, f_max=f_max))


# ---- Lectures 25-26: periodic response ----
def floquet_response_explorer(Omega=1.2, system=None, branch=None):
    """Lecture 25 · 4.3: the Duffing response with a frequency cursor and its multipliers.

    A slider over :func:`nvlib.figures.floquet_response_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.floquet_response_figure(Omega=Omega, system=system, branch=branch))


def periodic_bifurcation_explorer(gamma=0.25, system=None, branches=None):
    """Lecture 26 · 4.4: move the forcing of the two-well Duffing through period doubling.

    A slider over :func:`nvlib.figures.periodic_bifurcation_figure` (its docstring describes
    the figure and the arguments).
    """
    return Explorer(_figures.periodic_bifurcation_figure(gamma=gamma, system=system,
                                                         branches=branches))


# ---- Lecture 27: routes to chaos ----
def chaos_dashboard_explorer(survey=None, value=0.32):
    """Lecture 27 · 4.5: orbit diagram, largest Lyapunov exponent and the response at a cursor.

    A cursor slider over :func:`nvlib.figures.chaos_dashboard_figure` (its docstring
    describes the figure and the arguments); the survey is computed once, a redraw only
    draws.
    """
    return Explorer(_figures.chaos_dashboard_figure(survey=survey, value=value))
