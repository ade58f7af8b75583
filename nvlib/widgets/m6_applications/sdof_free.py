"""Explorers of Module 6, lectures 31-32: conservative oscillators with cubic, quadratic and cubic nonlinearity.

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.sdof_free`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["duffing_backbone_explorer", "quadratic_cubic_explorer"]


def duffing_backbone_explorer(alpha=0.5, amplitude=0.8):
    """Lecture 31 · 6.1: backbones of the hardening and softening Duffing oscillator.

    Sliders over :func:`nvlib.figures.duffing_backbone_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.duffing_backbone_figure(alpha=alpha, amplitude=amplitude))


def quadratic_cubic_explorer(alpha2=0.5, alpha3=0.0, amplitude=0.6):
    """Lecture 32 · 6.2: the asymmetric well, the backbone and the drift.

    Sliders over :func:`nvlib.figures.quadratic_cubic_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.quadratic_cubic_figure(alpha2=alpha2, alpha3=alpha3,
                                                    amplitude=amplitude))
