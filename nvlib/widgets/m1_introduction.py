"""Explorers of Module 1 -- Introduction (lectures 01-03).

Each ``<name>_explorer(...)`` puts sliders around the figure ``nvlib.figures.<name>_figure(...)``
(:mod:`nvlib.figures.m1_introduction`) and has its ``lecture``.
"""
from __future__ import annotations

from .. import figures as _figures
from .core import Explorer

__all__ = ["free_response_explorer", "frf_explorer", "absorber_explorer", "energy_explorer",
           "EquationExplorer", "equation_explorer"]


def free_response_explorer(m=1.0, k=100.0, t_span=3.0):
    """Lecture 01 · 1.1: total response of m x'' + c x' + k x = F sin(omega t) from rest.

    Sliders over :func:`nvlib.figures.free_response_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.free_response_figure(m=m, k=k, t_span=t_span))


def frf_explorer():
    """Lecture 02 · 1.2: magnification factor and phase against r for a chosen damping ratio.

    Sliders over :func:`nvlib.figures.frf_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.frf_figure())


def absorber_explorer():
    """Lecture 02 · 1.2: primary-mass amplitude with a tuned absorber (Eq. 1.2.20).

    Sliders over :func:`nvlib.figures.absorber_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.absorber_figure())


def energy_explorer(oscillator, xlim, vlim, h=1.0, h_range=None):
    """Lecture 03 · 1.3: potential well and the phase curve of one energy level h.

    Sliders over :func:`nvlib.figures.energy_figure` (its docstring describes the
    figure and the arguments).
    """
    return Explorer(_figures.energy_figure(oscillator=oscillator, xlim=xlim, vlim=vlim, h=h,
                                           h_range=h_range))


class EquationExplorer(Explorer):
    """Lecture 03 · 1.3: selector over the commonly used equations (1.3.7-1.3.15) with
    their parameters (also used in Lecture 10 · 2.7).

    Sliders over :class:`nvlib.figures.EquationFigure`.  ``selector`` holds the chosen
    equation, ``controls`` the sliders of its parameters (rebuilt when the choice changes);
    ``update(equation=..., **params)`` switches equation and redraws.
    """

    def __init__(self, equations=None, n_points=1200):
        spec = _figures.equation_figure(equations, n_points)
        super().__init__(spec, controls={})
        self.equations = spec.equations
        self.n_points = spec.n_points
        self.selector = spec.controls["equation"].copy()
        self._param_box = None
        self.controls = spec.parameter_controls(self.selector.value)

    @property
    def values(self):
        return {"equation": self.selector.value, **super().values}

    def _select(self, equation):
        if equation not in self.equations:
            raise ValueError(f"Unknown `equation` {equation!r}; choose from {list(self.equations)}.")
        self.selector.value = equation
        self.controls = self.spec.parameter_controls(equation)
        if self._output is not None:
            self._build_widgets()
            self._param_box.children = [self._control_box()]

    def update(self, equation=None, **values):
        if equation is not None and equation != self.selector.value:
            self._select(equation)
        return super().update(**values)

    def widget(self):
        import ipywidgets as w
        if self._output is None:
            self._output = w.Output()
            self._selector_widget = self.selector.to_widget()

            def chosen(change):
                self._select(change["new"])
                self._refresh()
            self._selector_widget.observe(chosen, names="value")
            self._build_widgets()
            self._param_box = w.VBox([self._control_box()])
            self._refresh()
        return w.VBox([self._selector_widget, self._param_box, self._output])


def equation_explorer():
    """Lecture 03 · 1.3: pick one of Eqs. 1.3.7-1.3.15, set its parameters, see the response.

    Also used in Lecture 10 · 2.7.  Sliders over :func:`nvlib.figures.equation_figure`.
    """
    return EquationExplorer()
