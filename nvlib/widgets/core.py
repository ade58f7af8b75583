"""The explorer: sliders around a figure of :mod:`nvlib.figures`, for class and self-study.

An :class:`Explorer` wraps a :class:`nvlib.figures.Figure` (``draw(axes, **values)`` with
its parameter table).  In a notebook, displaying an explorer shows one control per
parameter above the figure, redrawn into an ``Output`` widget as a PNG whenever a control
changes (no special matplotlib backend needed).  Outside a notebook,
``explorer.update(**values)`` redraws the figure directly -- which is how the benchmarks
time a redraw.

ipywidgets is imported only when the widget is built or displayed (``explorer.widget()``):
creating an explorer, ``update()`` and ``draw()`` never import it, so ``import nvlib`` and
the book stay light.  Sliders default to ``continuous_update=False``: an update that
integrates an ODE runs when the handle is released, not at every pixel.
"""
from __future__ import annotations

import io

import numpy as np

from ..figures import core as _fc
from ..figures.core import Figure, reset_axes

__all__ = ["slider", "damping_slider", "frequency_ratio_slider", "forcing_slider",
           "nonlinearity_slider", "Explorer"]

_reset_axes = reset_axes          # old private name


def slider(description, value, min, max, step=None, *, continuous_update=False,
           readout_format=".3g"):
    """A labelled ipywidgets ``FloatSlider`` (``continuous_update=False`` by default).

    Built from :func:`nvlib.figures.core.slider` (which checks min <= value <= max).
    """
    return _fc.slider(description, value, min, max, step, continuous_update=continuous_update,
                      readout_format=readout_format).to_widget()


def damping_slider(value=0.1, max=1.0, description="damping ratio ζ", **kw):
    """ipywidgets slider for a damping ratio in [0, max]."""
    return _fc.damping_slider(value, max, description, **kw).to_widget()


def frequency_ratio_slider(value=1.0, max=3.0, description="frequency ratio r = ω/ωn", **kw):
    """ipywidgets slider for a frequency ratio in [0, max]."""
    return _fc.frequency_ratio_slider(value, max, description, **kw).to_widget()


def forcing_slider(value=1.0, max=2.0, description="force amplitude F", **kw):
    """ipywidgets slider for a forcing amplitude in [0, max]."""
    return _fc.forcing_slider(value, max, description, **kw).to_widget()


def nonlinearity_slider(value=0.1, min=-1.0, max=1.0, description="nonlinearity ε", **kw):
    """ipywidgets slider for a nonlinearity coefficient (may be negative: softening)."""
    return _fc.nonlinearity_slider(value, min, max, description, **kw).to_widget()


class Explorer:
    """Sliders around a figure, redrawn whenever a slider moves.

    Parameters
    ----------
    draw : nvlib.figures.Figure or callable
        The figure to explore; or a function ``draw(axes, **values)`` drawing on clean axes
        (``axes`` is one Axes or an array), wrapped in a Figure with ``controls``.
    controls : dict, optional
        ``{name: control}`` overriding the figure's parameter table; a control is an
        :class:`nvlib.figures.Slider` / :class:`~nvlib.figures.Choice` (the sliders are
        built when the widget is) or an ipywidgets control.  ``name`` is the keyword passed
        to ``draw``.
    nrows, ncols, figsize
        Layout of the figure (only with a plain ``draw`` function).
    lecture : str, optional
        ``"Lecture NN · M.k"`` (only with a plain ``draw`` function).

    Attributes
    ----------
    spec : nvlib.figures.Figure
        The wrapped figure.
    figure : matplotlib.figure.Figure
        The figure redrawn by :meth:`update`; ``axes`` are its axes.
    controls : dict
        The current controls; ``values`` their values.
    lecture : str
        The lecture the explorer belongs to.

    Examples
    --------
    >>> import nvlib as nv
    >>> e = nv.widgets.frf_explorer()
    >>> e.lecture
    'Lecture 02 · 1.2'
    >>> fig = e.update(zeta=0.05)          # no ipywidgets needed for a redraw
    """

    def __init__(self, draw, controls=None, *, nrows=1, ncols=1, figsize=(8.0, 3.4),
                 lecture=None):
        if isinstance(draw, Figure):
            spec = draw
        elif callable(draw):
            spec = Figure(draw, controls, nrows=nrows, ncols=ncols, figsize=figsize,
                          lecture=lecture)
        else:
            raise ValueError("`draw` must be an nvlib.figures.Figure or callable as "
                             "draw(axes, **values).")
        self.spec = spec
        source = spec.controls if controls is None else controls
        self.controls = {name: (c.copy() if isinstance(c, _fc.Control) else c)
                         for name, c in source.items()}
        self.lecture = spec.lecture
        self.name = spec.name
        self.figure, self.axes = spec.new_figure()
        self._output = None
        self._widgets = None

    def __repr__(self):
        where = f" ({self.lecture})" if self.lecture else ""
        return f"<Explorer of {self.name}{where}: {', '.join(self.controls)}>"

    def draw(self, axes, **values):
        """Draw the figure on ``axes`` (missing values: the figure's defaults)."""
        return self.spec.draw(axes, **values)

    @property
    def values(self):
        """Current control values by name."""
        return {name: c.value for name, c in self.controls.items()}

    def update(self, **values):
        """Redraw with the control values, overridden by ``values``; returns the figure."""
        vals = self.values
        vals.update(values)
        for ax in np.atleast_1d(self.axes):
            reset_axes(ax)
        self.spec.draw(self.axes, **vals)
        return self.figure

    def to_png(self):
        """Render the current figure to PNG bytes (what the widget displays).

        zlib's fastest level: a third of the default's encoding time, the same pixels,
        about 5 % more bytes."""
        buf = io.BytesIO()
        self.figure.canvas.print_png(buf, pil_kwargs={"compress_level": 1})
        return buf.getvalue()

    # -- the widget (ipywidgets imported from here on only) -----------------------------
    def _refresh(self, change=None):
        from IPython.display import Image, display
        self.update()
        png = self.to_png()
        with self._output:
            self._output.clear_output(wait=True)
            display(Image(data=png, format="png"))

    def _observe(self, name, control):
        """The ipywidgets control of ``control``, kept in sync with it and redrawing."""
        if not isinstance(control, _fc.Control):        # already an ipywidgets control
            control.observe(self._refresh, names="value")
            return control
        widget = control.to_widget()

        def changed(change, control=control):
            control.value = change["new"]
            self._refresh()
        widget.observe(changed, names="value")
        return widget

    def _build_widgets(self):
        self._widgets = {name: self._observe(name, c) for name, c in self.controls.items()}

    def _control_box(self):
        import ipywidgets as w
        items = list(self._widgets.values())
        rows = [w.HBox(items[i:i + 3]) for i in range(0, len(items), 3)]
        return w.VBox(rows)

    def widget(self):
        """The ipywidgets box: controls above the figure."""
        import ipywidgets as w
        if self._output is None:
            self._output = w.Output()
            self._build_widgets()
            self._refresh()
        return w.VBox([self._control_box(), self._output])

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget())
