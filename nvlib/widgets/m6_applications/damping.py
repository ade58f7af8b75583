"""Explorers of Module 6, lectures 33-34: damping laws, their identification, negative damping.

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m6_applications.damping`) and has its ``lecture``.
"""
from __future__ import annotations

from ... import figures as _figures
from ..core import Explorer

__all__ = ["damping_decay_explorer"]


def damping_decay_explorer(law="viscous", eps=0.05, noise=0.01, seed=3, t_end=60.0,
                           n_points=3001):
    """Lecture 33 · 6.3: a free-decay record, its averaged envelope and the identified law.

    Controls over :func:`nvlib.figures.damping_decay_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.damping_decay_figure(law=law, eps=eps, noise=noise, seed=seed,
                                                  t_end=t_end, n_points=n_points))
