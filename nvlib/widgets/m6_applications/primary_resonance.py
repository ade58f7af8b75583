"""Explorers of Module 6, lecture 35: primary resonance of the Duffing oscillator, the linked dashboard."""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["primary_resonance_explorer", "resonance_dashboard_explorer"]


def primary_resonance_explorer(delta=0.05, beta=0.1, gamma=0.1, Omega=1.1):
    """Lecture 35 · 6.5: frequency- and force-response curves, multiple scales against
    one-term harmonic balance, on damping, nonlinearity (hardening/softening) and forcing.

    Sliders over :func:`nvlib.figures.primary_resonance_figure` (its docstring describes
    the figure and the arguments).
    """
    return Explorer(_figures.primary_resonance_figure(delta=delta, beta=beta, gamma=gamma,
                                                      Omega=Omega))


def resonance_dashboard_explorer(data=None, Omega=1.1, branch="highest"):
    """Lecture 35 · 6.5: the linked dashboard -- a cursor on Omega and a branch selector
    drive the time history, spectrum, Poincaré section and basin.

    Controls over :func:`nvlib.figures.resonance_dashboard_figure` (its docstring
    describes the figure and the arguments); everything is precomputed, a redraw only
    draws.
    """
    return Explorer(_figures.resonance_dashboard_figure(data=data, Omega=Omega, branch=branch))
