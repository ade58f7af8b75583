"""Explorers of Module 6, lectures 36-37: super- and subharmonic resonance, forced self-sustained oscillators.

Each ``<name>_explorer(...)`` puts sliders around ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.forced_resonances`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["hard_excitation_explorer", "subharmonic_region_explorer",
           "quadratic_resonance_explorer", "entrainment_explorer"]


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


def quadratic_resonance_explorer(kind="subharmonic", mu=0.01, alpha2=0.05, alpha3=0.02, F=None,
                                 Omega=None):
    """Lecture 37 · 6.7: the Ω ≈ 2ω0 subharmonic and Ω ≈ ω0/2 superharmonic of a quadratic spring.

    Sliders over :func:`nvlib.figures.quadratic_resonance_figure` (its docstring describes
    the figure and the arguments).
    """
    return Explorer(_figures.quadratic_resonance_figure(kind=kind, mu=mu, alpha2=alpha2,
                                                        alpha3=alpha3, F=F, Omega=Omega))


def entrainment_explorer(eps=0.1, F=0.1, Omega=1.05, tongues=None):
    """Lecture 37 · 6.7: entrainment of the forced van der Pol oscillator.

    Sliders over :func:`nvlib.figures.entrainment_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.entrainment_figure(eps=eps, F=F, Omega=Omega, tongues=tongues))
