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

import contextlib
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


#: zlib's fastest level: a third of the default's encoding time, same pixels, ~5 % more bytes
_PNG = {"compress_level": 1}
_FRAME_Z = 2.5           # zorder of the spines and axes (the axes' frame)


def _same(a, b):
    try:
        return bool(a == b)
    except ValueError:                    # an array somewhere in the keys: not the same
        return False


def _rgba(c):
    from matplotlib.colors import to_rgba
    try:
        return to_rgba(c)
    except ValueError:
        return repr(c)


def _text_key(t):
    """A text's look (not its position: the axis labels, offset texts and titles are
    placed by the draw itself, from the layout and the ticks)."""
    return (t.get_text(), t.get_visible(), _rgba(t.get_color()), t.get_fontsize(),
            t.get_fontweight(), t.get_fontstyle(), t.get_fontfamily()[0], t.get_rotation(),
            t.get_horizontalalignment(), t.get_verticalalignment())


def _axis_key(axis, ticks):
    """Everything of an Axis that its drawing depends on (``ticks``: updated, to draw)."""
    out = [axis.get_visible(), axis.get_label_position(), _text_key(axis.label),
           axis.get_major_formatter().get_offset() if hasattr(
               axis.get_major_formatter(), "get_offset") else None,
           _text_key(axis.offsetText)]
    for tick in ticks:
        if tick.gridline.get_visible() or tick._tickdir != "out":
            return None                   # drawn inside the axes, in between data artists
        out.append((tick.get_loc(), _text_key(tick.label1), _text_key(tick.label2),
                    tick.tick1line.get_visible(), tick.tick2line.get_visible(),
                    _rgba(tick.tick1line.get_color()), tick.tick1line.get_markersize(),
                    tick.tick1line.get_markeredgewidth()))
    return tuple(out)


class _TickMarks:
    """The tick marks of an axis, drawn over the data like the axis itself (its labels stay
    in the frame): a tick's root touches the axes' edge, where data can reach."""

    def __init__(self, axis, ticks):
        self.axis = axis
        self.lines = [line for tick in ticks if tick.get_visible()
                      for line in (tick.tick1line, tick.tick2line) if line.get_visible()]

    def get_zorder(self):
        return self.axis.get_zorder()

    def get_animated(self):
        return False

    def get_visible(self):
        return bool(self.lines) and self.axis.get_visible()

    def set_visible(self, b):
        for line in self.lines:
            line.set_visible(b)

    def draw(self, renderer):
        for line in self.lines:
            line.draw(renderer)


def _place_titles(ax, renderer):
    """Put the titles of ``ax`` where ``Axes.draw`` would, with the frame as drawn.

    matplotlib's ``_update_title_position`` also lays out every y tick label (to place the
    y offset text, which may push a title up); with the frame unchanged that text is
    already placed, so only the titles' own extents are needed.
    """
    titles = (ax.title, ax._left_title, ax._right_title)
    if ax._autotitlepos is False or not any(t.get_text() for t in titles):
        return
    fig = ax.get_figure(root=False)
    if (len(ax._twinned_axes.get_siblings(ax)) > 1
            or len(fig._align_label_groups["title"].get_siblings(ax)) > 1):
        ax._update_title_position(renderer)
        return
    if ax.xaxis.get_ticks_position() in ("top", "unknown") or \
            ax.xaxis.get_label_position() == "top":
        top = ax.xaxis.get_tightbbox(renderer).ymax
    else:
        top = ax.spines.get("outline", ax).get_window_extent().ymax
    offset = ax.yaxis.offsetText
    to_axes = ax.transAxes.inverted()
    for t in titles:
        x = t.get_position()[0]
        t.set_position((x, 1.0))
        if not t.get_text():
            continue
        if offset.get_visible() and offset.get_text():
            bb = offset.get_tightbbox(renderer)
            if bb.intersection(t.get_tightbbox(renderer), bb):
                top = bb.ymax
        if top < 0:
            return
        low = t.get_window_extent(renderer).ymin
        if low < top:
            t.set_position((x, to_axes.transform((0, top))[1]))
            low = t.get_window_extent(renderer).ymin
            if low < top:                   # matplotlib corrects once more
                t.set_position((x, to_axes.transform((0.0, 2 * top - low))[1]))
    y = max(t.get_position()[1] for t in titles)
    for t in titles:
        t.set_position((t.get_position()[0], y))


@contextlib.contextmanager
def _titles_at_top(fig):
    """Pin the titles at the top of their axes while drawing ``fig``, where matplotlib's own
    placement would put them anyway: it lays out every y tick label once more (to find
    the y offset text, absent here), about a sixth of a draw.  Axes with ticks or a label
    on top, a y offset text, twins or inset axes, or a title that would overlap the top
    keep matplotlib's placement."""
    renderer = fig.canvas.get_renderer()
    pinned = []
    try:
        for ax in fig.axes:
            titles = (ax.title, ax._left_title, ax._right_title)
            if (ax._autotitlepos is False or not ax.axison or ax.child_axes
                    or not any(t.get_text() for t in titles)
                    or ax.xaxis.get_ticks_position() in ("top", "unknown")
                    or ax.xaxis.get_label_position() == "top"
                    or len(ax._twinned_axes.get_siblings(ax)) > 1
                    or len(fig._align_label_groups["title"].get_siblings(ax)) > 1):
                continue
            ax.yaxis._update_ticks()                 # sets the formatter's offset
            if ax.yaxis.offsetText.get_visible() and ax.yaxis.get_major_formatter().get_offset():
                continue
            top = ax.get_window_extent().ymax
            for t in titles:
                t.set_position((t.get_position()[0], 1.0))
            if all(t.get_window_extent(renderer).ymin >= top for t in titles if t.get_text()):
                pinned.append((ax, ax._autotitlepos))
                ax._autotitlepos = False
        yield
    finally:
        for ax, auto in pinned:
            ax._autotitlepos = auto


def _clipped(a):
    return a.get_clip_on() and (a.get_clip_box() is not None or a.get_clip_path() is not None)


def _layout_key(fig):
    """Where the axes are and what they show (limits, scales): cheap, after autoscaling."""
    key = [fig.bbox.bounds]
    for ax in fig.axes:
        ax._unstale_viewLim()
        if ax.get_axes_locator() is None:
            ax.apply_aspect()
        key.append((ax.get_visible(), ax.get_position().bounds, tuple(ax.viewLim.bounds),
                    ax.get_xscale(), ax.get_yscale()))
    return tuple(key)


def _frame_plan(fig):
    """``(key, passes)`` for drawing ``fig`` as a saved frame plus its data artists, or None.

    ``key`` identifies the frame (everything drawn that ``draw`` functions do not add);
    ``passes`` lists, per axes and then for the figure, the artists drawn over the frame,
    in matplotlib's drawing order.  None when a frame would change what is drawn over what.
    """
    if (fig.get_layout_engine() is not None or fig.images or fig.subfigs
            or not fig.get_visible()):
        return None
    key = [fig.bbox.bounds, fig.dpi, tuple(fig.patch.get_facecolor())]
    passes = []
    for ax in fig.axes:
        if ax.child_axes or ax.get_axes_locator() is not None:
            return None
        if not ax.get_visible():
            key.append(None)
            continue
        ax._unstale_viewLim()
        ax.apply_aspect()
        data = [*ax._children, *([ax.legend_] if ax.legend_ is not None else [])]
        frame = ax.axison and ax.get_frame_on()
        for a in data:
            if a.get_visible() and a.get_zorder() < _FRAME_Z and not _clipped(a):
                return None               # would draw over the tick labels
        axes_key = [ax.get_position().bounds, tuple(ax.viewLim.bounds), ax.get_xscale(),
                    ax.get_yscale(), ax.axison, frame, tuple(ax.patch.get_facecolor()),
                    ax.patch.get_visible()]
        marks = []
        if ax.axison:
            for axis in (ax.xaxis, ax.yaxis):
                ticks = axis._update_ticks()
                k = _axis_key(axis, ticks)
                if k is None:
                    return None
                axes_key.append(k)
                marks.append(_TickMarks(axis, ticks))
        key.append(tuple(axes_key))
        spines = list(ax.spines.values()) if frame else []
        # matplotlib's order: sorted by zorder, stable in get_children order (the data
        # artists, the spines, the axes (tick marks; their labels are in the frame), the
        # titles, the legend)
        order = [*ax._children, *spines, *marks, ax.title, ax._left_title, ax._right_title,
                 *([ax.legend_] if ax.legend_ is not None else [])]
        passes.append((ax, sorted((a for a in order if not a.get_animated()),
                                  key=lambda a: a.get_zorder())))
    top = [*fig.artists, *fig.lines, *fig.patches, *fig.texts, *fig.legends]
    if any(a.get_zorder() <= 0 for a in top):    # drawn before an axes
        return None
    passes.append((fig, sorted((a for a in top if not a.get_animated()),
                               key=lambda a: a.get_zorder())))
    return tuple(key), passes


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
        self._frame = None            # (key, saved frame) of the last to_png
        self._layout = None           # the axes' places and limits at the last to_png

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

    #: Re-use the rendered axes frames (ticks, tick labels, axis labels, titles) between
    #: redraws that leave them unchanged; False: every PNG is a full matplotlib draw.
    reuse_frame = True

    def to_png(self):
        """Render the current figure to PNG bytes (what the widget displays).

        Drawing the tick labels, axis labels and titles is most of a matplotlib draw.  When
        a redraw leaves them as they were (same limits, ticks, labels and layout), the frame
        rendered last time is restored and only the data artists (everything ``draw`` added:
        lines, collections, patches, texts, legends), the spines, the tick marks and the
        titles are drawn over it, in the order matplotlib draws them -- the same pixels as
        a full draw (to rounding where one axes' labels touch another's spine).  Figures
        whose drawing order a frame would change (grid lines, inward ticks, unclipped
        artists below the axes, layout engines, images or sub-figures at figure level)
        always get a full draw; so does a redraw that moved the limits.
        """
        fig = self.figure
        canvas = fig.canvas
        # a frame only pays once the limits stay put: after a redraw that moved them (the
        # frame would differ anyway), draw in full
        layout = _layout_key(fig) if self.reuse_frame else None
        steady, self._layout = layout is not None and _same(layout, self._layout), layout
        plan = _frame_plan(fig) if steady else None
        if plan is None:
            self._frame = None
            buf = io.BytesIO()
            with _titles_at_top(fig) if self.reuse_frame else contextlib.nullcontext():
                canvas.print_png(buf, pil_kwargs=_PNG)
            return buf.getvalue()
        key, passes = plan
        if self._frame is not None and _same(self._frame[0], key):
            canvas.restore_region(self._frame[1])
        else:
            hidden = [a for _, artists in passes for a in artists if a.get_visible()]
            for a in hidden:
                a.set_visible(False)
            try:
                with _titles_at_top(fig):
                    canvas.draw()
            finally:
                for a in hidden:
                    a.set_visible(True)
            self._frame = (key, canvas.copy_from_bbox(fig.bbox))
        renderer = canvas.get_renderer()
        for owner, artists in passes:
            if owner is not fig:
                _place_titles(owner, renderer)              # as Axes.draw does
            for a in artists:
                a.draw(renderer)
        import matplotlib.image as mimage
        buf = io.BytesIO()
        mimage.imsave(buf, canvas.buffer_rgba(), format="png", origin="upper", dpi=fig.dpi,
                      pil_kwargs=_PNG)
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
