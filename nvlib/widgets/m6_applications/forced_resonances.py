"""Explorers of Module 6, lectures 36-37: super- and subharmonic resonance, forced self-sustained oscillators.

Each ``<name>_explorer(...)`` puts sliders around ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.forced_resonances`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["hard_excitation_explorer", "subharmonic_region_explorer"]


def hard_excitation_explorer(kind="subharmonic", mu=0.01, alpha3=0.05, F=None, Omega=None):
    """Lecture 36 · 6.6: a super- or subharmonic resonance of the hard-forced Duffing oscillator.

    Sliders over :func:`nvlib.figures.hard_excitation_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.hard_excitation_figure(kind=kind, mu=mu, alpha3=alpha3, F=F,
                                                    Omega=Omega))


def subharmonic_region_explorer(mu=0.01, alpha3=0.05, F=6.0, harmonic_map=None):
    """Lecture 36 · 6.6: where the 1/3 subharmonic exists in the (Ω, F) plane.

    Sliders over :func:`nvlib.figures.subharmonic_region_figure` (its docstring describes
    the figure and the arguments).
    """
    return Explorer(_figures.subharmonic_region_figure(mu=mu, alpha3=alpha3, F=F,
                                                       harmonic_map=harmonic_map))
