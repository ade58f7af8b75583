"""Explorers of Module 6, lecture 41: the magneto-elastic cantilever (two-well Duffing), Melnikov, chaos.

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.magnetoelastic`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["melnikov_explorer"]


def melnikov_explorer(delta=0.15, gamma=0.3, omega=1.0, sections=None):
    """Lecture 41 · 6.11: damping, forcing and frequency against the Melnikov threshold.

    Sliders over :func:`nvlib.figures.melnikov_figure` (its docstring describes the figure
    and the arguments); the Poincaré sections are precomputed on a (δ, γ, ω) grid.
    """
    return Explorer(_figures.melnikov_figure(delta=delta, gamma=gamma, omega=omega,
                                             sections=sections))
