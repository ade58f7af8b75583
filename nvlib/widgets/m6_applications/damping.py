"""Explorers of Module 6, lectures 33-34: damping laws, their identification, negative damping.

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.damping`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["damping_decay_explorer", "relaxation_explorer"]


def damping_decay_explorer(law="viscous", eps=0.05, noise=0.01, seed=3, t_span=60.0,
                           n_points=3001):
    """Lecture 33 · 6.3: a free-decay record, its averaged envelope and the identified law.

    Controls over :func:`nvlib.figures.damping_decay_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.damping_decay_figure(law=law, eps=eps, noise=noise, seed=seed,
                                                  t_span=t_span, n_points=n_points))


def relaxation_explorer(eps=5.0, eps_max=20.0, n_eps=30):
    """Lecture 34 · 6.4: the van der Pol cycle from harmonic to relaxation oscillations.

    A slider over :func:`nvlib.figures.relaxation_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.relaxation_figure(eps=eps, eps_max=eps_max, n_eps=n_eps))
