"""The figure object shared by the book, the slides, the handouts and the explorers.

A :class:`Figure` is a drawing function ``draw(axes, **values)`` together with the data it
needs (closed over when the figure is built) and the table of its parameters: one
:class:`Slider` or :class:`Choice` per keyword of ``draw``, with its default value and its
allowed range.  The table is plain data -- nothing here imports ipywidgets -- so the same
figure renders a static matplotlib figure in one call::

    fig = nv.figures.frf_figure().render(zeta=0.05)

and :class:`nvlib.widgets.Explorer` turns the same table into sliders.  matplotlib is
imported only when a figure is drawn or rendered.
"""
from __future__ import annotations

import copy
import math

__all__ = ["Control", "Slider", "Choice", "Figure", "slider", "int_slider", "dropdown",
           "toggle_buttons", "damping_slider", "frequency_ratio_slider", "forcing_slider",
           "nonlinearity_slider", "reset_axes", "plain_log_formatter"]


# ---------------------------------------------------------------------------------------
# Parameter tables (pure data)
# ---------------------------------------------------------------------------------------
class Control:
    """One parameter of a figure: a description, a current ``value`` and its allowed set.

    Subclasses implement :meth:`check` (validate a value) and :meth:`to_widget` (build the
    matching ipywidgets control; the only place ipywidgets is imported).
    """

    description = ""
    value = None

    def check(self, name, value):
        """Return ``value`` if allowed, else raise ``ValueError`` naming ``name``."""
        return value

    def to_widget(self):                                       # pragma: no cover - abstract
        raise NotImplementedError

    def copy(self):
        """An independent copy (each explorer keeps its own current values)."""
        return copy.copy(self)


class Slider(Control):
    """A numeric parameter in [min, max] (a float or, with ``integer=True``, an int slider).

    Parameters
    ----------
    description : str
        Label shown next to the slider.
    value, min, max : float
        Default value and allowed range, ``min <= value <= max``.
    step : float, optional
        Slider step; (max - min)/200 by default (1 for integers).
    continuous_update : bool
        Redraw while the handle moves (default False: on release).
    readout_format : str
        Format of the value read-out.
    integer : bool
        An ``IntSlider`` with integer values.
    width : str
        CSS width of the control.
    """

    def __init__(self, description, value, min, max, step=None, *, continuous_update=False,
                 readout_format=".3g", integer=False, width=None):
        if not (min <= value <= max):
            raise ValueError(f"slider {description!r}: value {value} outside [{min}, {max}].")
        self.description = description
        self.value = value
        self.min, self.max = min, max
        self.integer = bool(integer)
        self.step = (1 if integer else (max - min) / 200) if step is None else step
        self.continuous_update = continuous_update
        self.readout_format = readout_format
        self.width = width or ("260px" if integer else "320px")

    def __repr__(self):
        return f"Slider({self.description!r}, value={self.value!r}, range=[{self.min}, {self.max}])"

    def check(self, name, value):
        try:
            ok = self.min <= value <= self.max
        except TypeError:
            ok = False
        if not ok:
            raise ValueError(f"`{name}` = {value!r} is outside the allowed range "
                             f"[{self.min}, {self.max}].")
        return value

    def to_widget(self):
        import ipywidgets as w
        if self.integer:
            return w.IntSlider(value=self.value, min=self.min, max=self.max, step=self.step,
                               description=self.description,
                               continuous_update=self.continuous_update,
                               layout=w.Layout(width=self.width))
        return w.FloatSlider(value=self.value, min=self.min, max=self.max, step=self.step,
                             description=self.description,
                             continuous_update=self.continuous_update,
                             readout_format=self.readout_format,
                             style={"description_width": "initial"},
                             layout=w.Layout(width=self.width))


class Choice(Control):
    """A parameter taking one of a few values, shown as a drop-down or as toggle buttons.

    Parameters
    ----------
    description : str
        Label of the control.
    options : sequence
        The allowed values, or ``(label, value)`` pairs.
    value : optional
        Default value (the first option by default).
    style : {"dropdown", "toggle"}
        How the explorer shows it.
    width : str, optional
        CSS width of a drop-down.
    """

    def __init__(self, description, options, value=None, *, style="dropdown", width=None):
        if style not in ("dropdown", "toggle"):
            raise ValueError(f"`style` must be 'dropdown' or 'toggle', got {style!r}.")
        self.options = list(options)
        if not self.options:
            raise ValueError("`options` must not be empty.")
        self.labels = [o[0] if isinstance(o, tuple) else str(o) for o in self.options]
        self.choices = [o[1] if isinstance(o, tuple) else o for o in self.options]
        self.description = description
        self.value = self.choices[0] if value is None else self.check(description, value)
        self.style = style
        self.width = width

    def __repr__(self):
        return f"Choice({self.description!r}, value={self.value!r}, options={self.choices!r})"

    def check(self, name, value):
        if value not in self.choices:
            raise ValueError(f"`{name}` must be one of {self.choices}, got {value!r}.")
        return value

    def to_widget(self):
        import ipywidgets as w
        if self.style == "toggle":
            return w.ToggleButtons(options=self.options, value=self.value,
                                   description=self.description)
        kw = {"layout": w.Layout(width=self.width)} if self.width else {}
        return w.Dropdown(options=self.options, value=self.value,
                          description=self.description, **kw)


def slider(description, value, min, max, step=None, *, continuous_update=False,
           readout_format=".3g"):
    """A float :class:`Slider` (``continuous_update=False`` by default)."""
    return Slider(description, value, min, max, step, continuous_update=continuous_update,
                  readout_format=readout_format)


def int_slider(*, value, min, max, description, step=1, continuous_update=False, width=None):
    """An integer :class:`Slider`."""
    return Slider(description, value, min, max, step, continuous_update=continuous_update,
                  integer=True, width=width)


def dropdown(*, options, description, value=None, width=None):
    """A :class:`Choice` shown as a drop-down."""
    return Choice(description, options, value, style="dropdown", width=width)


def toggle_buttons(*, options, description, value=None):
    """A :class:`Choice` shown as toggle buttons."""
    return Choice(description, options, value, style="toggle")


def damping_slider(value=0.1, max=1.0, description="damping ratio ζ", **kw):
    """Slider for a damping ratio in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def frequency_ratio_slider(value=1.0, max=3.0, description="frequency ratio r = ω/ωn", **kw):
    """Slider for a frequency ratio in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def forcing_slider(value=1.0, max=2.0, description="force amplitude F", **kw):
    """Slider for a forcing amplitude in [0, max]."""
    return slider(description, value, 0.0, max, **kw)


def nonlinearity_slider(value=0.1, min=-1.0, max=1.0, description="nonlinearity ε", **kw):
    """Slider for a nonlinearity coefficient (may be negative: softening)."""
    return slider(description, value, min, max, **kw)


# ---------------------------------------------------------------------------------------
# Shared drawing helpers
# ---------------------------------------------------------------------------------------
def reset_axes(ax):
    """Remove what ``draw`` added but keep the axis and tick objects.

    ``Axes.clear()`` rebuilds every tick, which costs most of a redraw (about 40 ms of a
    two-panel figure); removing the artists keeps a redraw well under the 100 ms budget.
    """
    for artist in (*ax.lines, *ax.collections, *ax.patches, *ax.texts, *ax.images):
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()
    _fixed_title_position(ax)
    ax.set_prop_cycle(None)
    ax.set_autoscale_on(True)
    ax.relim()


def _fixed_title_position(ax):
    """Titles of ``ax`` at the top of the axes (plus matplotlib's title pad), fixed.

    Left to itself matplotlib re-measures every tick label of the axes at each draw to
    lift a title above ticks or labels on top (about a fifth of a redraw); the course's
    figures keep their x ticks at the bottom, where the two positions agree to the pixel
    (tested), so the measurement is turned off by giving the title its y explicitly.
    """
    ax.set_title("", y=1.0)


def plain_log_formatter():
    """Tick labels "1e-4" for a log axis: plain text renders much faster than mathtext."""
    from matplotlib.ticker import FuncFormatter
    return FuncFormatter(lambda y, _: f"1e{int(round(math.log10(y)))}" if y > 0 else "")


# ---------------------------------------------------------------------------------------
# The figure
# ---------------------------------------------------------------------------------------
class Figure:
    """A drawing ``draw(axes, **values)`` with its data and its parameter table.

    Parameters
    ----------
    draw : callable
        ``draw(axes, **values)`` draws on clean axes (``axes`` is one Axes, or an array of
        them when the layout has several panels).
    controls : dict
        ``{name: Slider or Choice}``, one entry per keyword of ``draw``; their values are
        the defaults.
    nrows, ncols, figsize
        Layout of the rendered figure (figsize in inches).
    name : str
        The name of the figure function (e.g. ``"frf_figure"``).
    lecture : str
        The lecture it belongs to, ``"Lecture NN · M.k"``.

    Examples
    --------
    >>> import nvlib as nv
    >>> fig = nv.figures.frf_figure().render(zeta=0.05)     # a matplotlib Figure
    >>> nv.figures.frf_figure().lecture
    'Lecture 02 · 1.2'
    """

    def __init__(self, draw, controls=None, *, nrows=1, ncols=1, figsize=(8.0, 3.4), name=None,
                 lecture=None):
        if not callable(draw):
            raise ValueError("`draw` must be callable as draw(axes, **values).")
        if not (isinstance(nrows, int) and isinstance(ncols, int) and nrows >= 1 and ncols >= 1):
            raise ValueError(f"`nrows`, `ncols` must be integers >= 1, got {nrows!r}, {ncols!r}.")
        self._draw = draw
        self.controls = dict(controls or {})
        self.nrows, self.ncols = nrows, ncols
        self.figsize = tuple(figsize)
        self.name = name or getattr(draw, "__name__", "figure")
        self.lecture = lecture

    def __repr__(self):
        where = f", {self.lecture}" if self.lecture else ""
        return f"<Figure {self.name}({', '.join(self.controls)}){where}>"

    @property
    def defaults(self):
        """Default value of each parameter, by name."""
        return {name: c.value for name, c in self.controls.items()}

    def values_with(self, values):
        """The defaults overridden by ``values``, each checked against its control.

        Raises ``ValueError`` for an unknown name or a value outside the allowed range.
        """
        unknown = set(values) - set(self.controls)
        if unknown:
            raise ValueError(f"unknown value(s) {sorted(unknown)} for {self.name}; "
                             f"its parameters are {list(self.controls)}.")
        out = self.defaults
        for name, v in values.items():
            out[name] = self.controls[name].check(name, v)
        return out

    def draw(self, axes, **values):
        """Draw on ``axes`` with the defaults overridden by ``values`` (not range-checked:
        a lecture may show a value beyond the slider range)."""
        vals = self.defaults
        vals.update(values)
        return self._draw(axes, **vals)

    def new_figure(self):
        """A fresh matplotlib ``Figure`` (Agg canvas, not managed by pyplot) and its axes."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure as MplFigure
        fig = MplFigure(figsize=self.figsize, dpi=80)
        fig.subplots_adjust(left=0.11, right=0.98, bottom=0.15, top=0.9, wspace=0.3)
        FigureCanvasAgg(fig)
        axes = fig.subplots(self.nrows, self.ncols, squeeze=False)
        for ax in axes.flat:
            _fixed_title_position(ax)
        return fig, (axes[0, 0] if axes.size == 1 else axes.ravel())

    def render(self, **values):
        """A static matplotlib figure drawn at the defaults overridden by ``values``.

        Values are checked against the parameter table (``ValueError`` naming the argument
        and its range).  The figure is not managed by pyplot: save it with ``savefig`` or
        display it in a notebook (``display(fig)``).
        """
        vals = self.values_with(values)
        fig, axes = self.new_figure()
        self._draw(axes, **vals)
        return fig
