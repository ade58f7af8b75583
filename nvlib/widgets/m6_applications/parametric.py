"""Explorers of Module 6, lectures 39-40: parametric excitation, the sandwich beam."""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["ince_strutt_explorer", "sandwich_beam_explorer"]


def ince_strutt_explorer(mu=0.1, a=1.0, q=1.0, a_range=(-2.0, 12.0), q_max=6.0):
    """Lecture 39 · 6.9: the Ince-Strutt chart of the damped Mathieu equation.

    Sliders over :func:`nvlib.figures.ince_strutt_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.ince_strutt_figure(mu=mu, a=a, q=q, a_range=a_range, q_max=q_max))


def sandwich_beam_explorer(P0_ratio=0.0, core_shear_modulus=20.0, core_thickness=20.0, beam=None):
    """Lecture 40 · 6.10: instability regions of the sandwich beam, static load and core.

    Sliders over :func:`nvlib.figures.sandwich_beam_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.sandwich_beam_figure(P0_ratio=P0_ratio,
                                                  core_shear_modulus=core_shear_modulus,
                                                  core_thickness=core_thickness, beam=beam))
