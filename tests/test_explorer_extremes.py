"""Every explorer is safe at every end of every slider (issue 14).

Each explorer of the lectures is built once (with the small arguments of test_widgets) and
redrawn with each slider at its minimum, middle and maximum (the others at their defaults),
every option of each choice alone and with each slider at either end, and all sliders at
their minima and at their maxima together.
No exception, no warning, no "nan" in a title, label or text, and no line that is all NaN.
`make bench` (bench_widgets.py) times the same grid, pairwise corners included.
"""
import math
import re
import warnings

import numpy as np
import pytest

from nvlib.figures.core import Choice, Slider

from test_widgets import EXPLORERS, USES

pytestmark = pytest.mark.timeout(300)


def test_every_lecture_explorer_is_exercised():
    missing = sorted(n for n in USES if n[:-len("_explorer")] not in EXPLORERS)
    assert not missing, f"add these explorers to test_widgets.EXPLORERS: {missing}"


def extreme_settings(controls):
    """The settings of the grid described in the module docstring (dicts of overrides)."""
    sliders = {k: c for k, c in controls.items() if isinstance(c, Slider)}
    out = []
    for key, c in sliders.items():
        mid = (c.min + c.max) / 2
        out += [{key: c.min}, {key: round(mid) if c.integer else mid}, {key: c.max}]
    for key, c in controls.items():
        if isinstance(c, Choice):                  # each other option, alone and at the
            for v in c.choices:                    # ends of every slider
                if v != c.value:
                    out.append({key: v})
                out += [{key: v, k: s.min} for k, s in sliders.items()]
                out += [{key: v, k: s.max} for k, s in sliders.items()]
    if len(sliders) > 1:
        out += [{k: c.min for k, c in sliders.items()}, {k: c.max for k, c in sliders.items()}]
    return out


def _texts(fig):
    for ax in fig.axes:
        yield ax.get_title()
        yield ax.get_xlabel()
        yield ax.get_ylabel()
        yield from (t.get_text() for t in ax.texts)
        legend = ax.get_legend()
        if legend is not None:
            yield from (t.get_text() for t in legend.get_texts())
    if fig._suptitle is not None:
        yield fig._suptitle.get_text()


def _check_drawing(fig, where):
    for text in _texts(fig):
        assert not re.search(r"\bnan\b", text.lower()), f"{where}: text {text!r}"
    for ax in fig.axes:
        for line in ax.lines:
            y = np.asarray(line.get_ydata(), dtype=float)
            if y.size:
                assert np.isfinite(y).any(), f"{where}: an all-NaN line {line.get_label()!r}"


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_explorer_at_slider_extremes(name):
    from nvlib import widgets
    exp = EXPLORERS[name](widgets)
    defaults = {k: c.value for k, c in exp.controls.items()}
    for setting in extreme_settings(exp.controls):
        values = {**defaults, **setting}
        where = f"{name}({', '.join(f'{k}={v!r}' for k, v in setting.items())})"
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                fig = exp.update(**values)
            except Exception as exc:                      # noqa: BLE001 - reported
                pytest.fail(f"{where} raised {type(exc).__name__}: {exc}")
        _check_drawing(fig, where)


def test_equation_selector_at_every_equations_slider_extremes():
    """The equation selector swaps its sliders with the equation: check each equation's."""
    from nvlib import widgets
    exp = widgets.equation_explorer()
    for equation in exp.spec.equations:
        controls = exp.spec.parameter_controls(equation)
        for setting in extreme_settings(controls):
            where = f"equation={equation!r}, {setting}"
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                try:
                    fig = exp.update(equation=equation, **setting)
                except Exception as exc:                  # noqa: BLE001 - reported
                    pytest.fail(f"{where} raised {type(exc).__name__}: {exc}")
            _check_drawing(fig, where)
