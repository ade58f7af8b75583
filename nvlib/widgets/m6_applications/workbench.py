"""The workbench explorer and widget (lectures/workbench.ipynb).

``workbench_explorer(text, ...)`` is ``Explorer(nvlib.figures.workbench_figure(text, ...))``:
one slider per parameter of the typed equation.  ``workbench_widget(text)`` adds the text
box: typing a new equation (Enter) rebuilds the explorer with that equation's sliders, and
an equation that is not understood shows the parser's message instead.
"""
from __future__ import annotations

from ...figures.m6_applications.workbench import workbench_figure
from ..core import Explorer

__all__ = ["workbench_explorer", "workbench_widget"]


def workbench_explorer(text="x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)", params=None, *,
                       ranges=None, Omega_range=None, amplitude=None, x0=None):
    """Workbench · sliders for the parameters of a typed equation of motion.

    Same arguments as :func:`nvlib.figures.workbench_figure`; ``update(**values)`` redraws.
    """
    exp = Explorer(workbench_figure(text, params, ranges=ranges, Omega_range=Omega_range,
                                    amplitude=amplitude, x0=x0))
    return exp


def workbench_widget(text="x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)", params=None, **kwargs):
    """Workbench · a text box for the equation above the explorer of :func:`workbench_explorer`.

    Returns the ipywidgets box (the only place ipywidgets is imported).  The equation is
    shown typeset as understood (an ``HTMLMath`` widget, which the static book's widget
    manager typesets too, where ``display(Math(...))`` inside an ``Output`` stayed raw TeX);
    a ``ValueError`` of the parser is shown as text.
    """
    import html

    import ipywidgets as w

    from nvlib.workbench import parse_equation

    box = w.Text(value=text, description="equation", continuous_update=False,
                 layout=w.Layout(width="95%"))
    shown = w.HTMLMath()
    body = w.VBox()

    def build(change=None):
        try:
            eq = parse_equation(box.value)
            exp = workbench_explorer(box.value, params if box.value == text else None,
                                     **kwargs)
        except ValueError as err:
            shown.value = f"<pre>{html.escape(str(err))}</pre>"
            body.children = ()
            return
        shown.value = f"$${eq.latex()}$$"
        body.children = (exp.widget(),)
        build.explorer = exp

    box.observe(build, names="value")
    build()
    root = w.VBox([box, shown, body])
    root.explorer = getattr(build, "explorer", None)
    return root
