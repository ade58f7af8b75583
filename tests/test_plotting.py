"""Plot helpers return artists and follow the stable/unstable convention; importing nvlib
stays light."""
import subprocess
import sys

import numpy as np
import pytest

import nvlib as nv
from nvlib import plotting


def test_import_has_no_side_effects():
    code = ("import sys, numpy as np; before = np.get_printoptions(); import nvlib; "
            "heavy = [m for m in ('matplotlib', 'sympy', 'ipywidgets') if m in sys.modules]; "
            "assert not heavy, heavy; assert np.get_printoptions() == before; "
            "nvlib.figures, nvlib.widgets; "
            "heavy = [m for m in ('matplotlib', 'sympy', 'ipywidgets') if m in sys.modules]; "
            "assert not heavy, heavy")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_plot_branch_styles():
    x = np.linspace(0, 1, 11)
    stable = x < 0.5
    lines = plotting.plot_branch(x, x**2, stable, label="branch")
    styles = [ln.get_linestyle() for ln in lines]
    assert styles == ["-", "--"]
    # neighbouring segments share their boundary point: the curve has no gap
    assert lines[0].get_xdata()[-1] == lines[1].get_xdata()[0]
    assert len({ln.get_color() for ln in lines}) == 1
    assert [ln.get_label() for ln in lines].count("branch") == 1
    with pytest.raises(ValueError, match="same shape"):
        plotting.plot_branch(x, x, stable[:-1])


def test_vector_field_needs_planar_system():
    with pytest.raises(ValueError, match="planar"):
        plotting.plot_vector_field(nv.TunedAbsorber(), (-1, 1), (-1, 1))
    sp = plotting.plot_vector_field(nv.Pendulum(), (-4, 4), (-3, 3))
    assert sp.lines is not None


def test_result_plots_return_artists():
    assert len(nv.duffing_frequency_response(nv.Duffing(delta=0.1, beta=0.3, gamma=0.2)).plot()) >= 2
    assert len(nv.beam_modes("cantilever", 3).plot()) == 3
    assert len(nv.modal_analysis(np.eye(2), [[2, -1], [-1, 2]]).plot()) == 2


def test_draw_force_arrow_tip_label_and_inertial_style():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    arrow, text = plotting.draw_force((1.0, 2.0), (0.5, -0.25), ax=ax, label="N")
    assert np.allclose(arrow.xy, (1.5, 1.75)) and np.allclose(arrow.xyann, (1.0, 2.0))
    assert text.get_text() == "N" and np.allclose(text.xy, (1.5, 1.75))
    assert arrow.arrow_patch.get_linestyle() == "-"
    (dashed,) = plotting.draw_force((0.0, 0.0), (1.0, 0.0), ax=ax, inertial=True)
    assert dashed.arrow_patch.get_linestyle() == "--"
    with pytest.raises(ValueError, match="vector"):
        plotting.draw_force((0.0, 0.0), (0.0, 0.0), ax=ax)
    plt.close(fig)
