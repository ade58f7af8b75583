"""Explorers of Module 6, lecture 42: internal resonance of two beam modes."""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["mass_position_explorer", "internal_resonance_explorer"]


def mass_position_explorer(mass_ratio=8.0, position=0.1938, masses=(1.0, 3.0, 5.4, 8.0, 12.0),
                           n_positions=26):
    """Lecture 42 · 6.12: move a concentrated mass along the cantilever and watch ω2/ω1.

    Controls over :func:`nvlib.figures.mass_position_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.mass_position_figure(mass_ratio=mass_ratio, position=position,
                                                  masses=masses, n_positions=n_positions))


def internal_resonance_explorer(zeta=0.0, forcing=0.0, sigma=0.0, sigma2=0.0, a0=0.1,
                                mass_ratio=8.0, position=None, t_span=1000.0):
    """Lecture 42 · 6.12: the 1:3 slow flow of the tuned cantilever, free or forced.

    Sliders over :func:`nvlib.figures.internal_resonance_figure` (its docstring describes
    the figure and the arguments).
    """
    return Explorer(_figures.internal_resonance_figure(
        zeta=zeta, forcing=forcing, sigma=sigma, sigma2=sigma2, a0=a0,
        mass_ratio=mass_ratio, position=position, t_span=t_span))
