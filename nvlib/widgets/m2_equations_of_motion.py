"""Explorers of Module 2 -- Deriving nonlinear equations of motion (lectures 04-10).

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m2_equations_of_motion`) and has its ``lecture``.
"""
from __future__ import annotations

from .. import figures as _figures
from .core import Explorer
from .m1_introduction import equation_explorer   # also used in Lecture 10 · 2.7

__all__ = ["pendulum_truncation_explorer", "cantilever_galerkin_explorer",
           "stretched_beam_explorer", "action_explorer", "ordering_explorer",
           "spring_pendulum_explorer", "pendulum_absorber_explorer", "equation_explorer"]


def pendulum_truncation_explorer(theta0=60.0, periods=3.0, g=9.81, l=1.0):
    """Lecture 04 · 2.1: the simple pendulum against its cubic and linear truncations.

    Sliders over :func:`nvlib.figures.pendulum_truncation_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.pendulum_truncation_figure(theta0=theta0, periods=periods, g=g, l=l))


def cantilever_galerkin_explorer(mu=0.0, n_modes=3, n_quad=201, a_max=0.5):
    """Lecture 09 · 2.6: Galerkin model of the inextensible cantilever with a tip mass.

    Sliders over :func:`nvlib.figures.cantilever_galerkin_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.cantilever_galerkin_figure(mu=mu, n_modes=n_modes, n_quad=n_quad,
                                                        a_max=a_max))


def stretched_beam_explorer(bc="simply-supported", amplitude=1.5, axial_load=0.0, periods=3):
    """Lecture 06 · 2.3: free vibration of a beam with mid-plane stretching, one mode.

    Sliders over :func:`nvlib.figures.stretched_beam_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.stretched_beam_figure(bc=bc, amplitude=amplitude,
                                                   axial_load=axial_load, periods=periods))


def action_explorer(t2=0.8, k=1, theta0=1.0, g=9.81, l=1.0, eta_max=0.4, n_nodes=64):
    """Lecture 07 · 2.4: the action of varied paths of a pendulum (Hamilton's principle).

    Sliders over :func:`nvlib.figures.action_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.action_figure(t2=t2, k=k, theta0=theta0, g=g, l=l,
                                           eta_max=eta_max, n_nodes=n_nodes))


def ordering_explorer(zeta=0.5, alpha=1.0, t_span=120.0):
    """Lecture 10 · 2.7: soft (Eq. 1.3.8) against hard (Eq. 1.3.9) forcing at the same eps.

    Sliders over :func:`nvlib.figures.ordering_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.ordering_figure(zeta=zeta, alpha=alpha, t_span=t_span))


def spring_pendulum_explorer(ratio=2.0, stretch=0.05, theta0=0.005, t_span=100.0, r0=1.0,
                             dt=0.01):
    """Lecture 05 · 2.2: energy exchange of the spring pendulum near the 2:1 resonance.

    Sliders over :func:`nvlib.figures.spring_pendulum_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.spring_pendulum_figure(ratio=ratio, stretch=stretch,
                                                    theta0=theta0, t_span=t_span, r0=r0, dt=dt))


def pendulum_absorber_explorer(mu=0.1, tuning=1.0, zeta_a=0.002, theta=0.3, zeta1=0.05):
    """Lecture 08 · 2.5: pendulum vibration absorber hung from a forced spring-mass system.

    Sliders over :func:`nvlib.figures.pendulum_absorber_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.pendulum_absorber_figure(mu=mu, tuning=tuning, zeta_a=zeta_a,
                                                      theta=theta, zeta1=zeta1))
