"""Plot helpers return artists and follow the stable/unstable convention; widgets redraw."""
import subprocess
import sys

import numpy as np
import pytest

import nvlib as nv
from nvlib import plotting


def test_import_has_no_side_effects():
    code = ("import sys, numpy as np; before = np.get_printoptions(); import nvlib; "
            "heavy = [m for m in ('matplotlib', 'sympy', 'ipywidgets') if m in sys.modules]; "
            "assert not heavy, heavy; assert np.get_printoptions() == before")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_import_leaves_rcparams_alone():
    code = ("import matplotlib as mpl; before = dict(mpl.rcParams); import nvlib, nvlib.widgets; "
            "nvlib.widgets.frf_explorer().update(); assert dict(mpl.rcParams) == before")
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


EXPLORERS = {
    "free_response": lambda w: w.free_response_explorer(),
    "frf": lambda w: w.frf_explorer(),
    "absorber": lambda w: w.absorber_explorer(),
    "energy": lambda w: w.energy_explorer(nv.ConservativeSDOF.polynomial([0, 1, 0, -0.1]),
                                          (-6, 6), (-3, 3)),
    "equation": lambda w: w.equation_explorer(),
    "basin": lambda w: w.basin_explorer(n=30, t_span=20.0),
    "poincare": lambda w: w.poincare_explorer(n_points=100, n_transient=20),
    "integrator": lambda w: w.integrator_explorer(),
    "pendulum_truncation": lambda w: w.pendulum_truncation_explorer(),
    "spring_pendulum": lambda w: w.spring_pendulum_explorer(),
    "stretched_beam": lambda w: w.stretched_beam_explorer(),
    "action": lambda w: w.action_explorer(),
    "pendulum_absorber": lambda w: w.pendulum_absorber_explorer(),
    "cantilever_galerkin": lambda w: w.cantilever_galerkin_explorer(),
    "ordering": lambda w: w.ordering_explorer(),
    "response_curve": lambda w: w.response_curve_explorer(),
    "intrinsic_hb": lambda w: w.intrinsic_hb_explorer(n_table=8),
    "averaging": lambda w: w.averaging_explorer(),
    "generalized_averaging": lambda w: w.generalized_averaging_explorer(n_table=8),
    "straightforward_expansion": lambda w: w.straightforward_expansion_explorer(),
    "lindstedt_poincare": lambda w: w.lindstedt_poincare_explorer(),
    "hopf_normal_form": lambda w: w.hopf_normal_form_explorer(),
    "higher_order_mms": lambda w: w.higher_order_mms_explorer(),
    "harmonic_balance": lambda w: w.harmonic_balance_explorer(),
    "forced_mms": lambda w: w.forced_mms_explorer(),
    "modified_lp": lambda w: w.modified_lp_explorer(),
    "multiple_scales_free": lambda w: w.multiple_scales_free_explorer(),
}


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_explorers_redraw_and_render(name):
    from nvlib import widgets
    exp = EXPLORERS[name](widgets)
    exp.update()
    png1 = exp.to_png()
    assert png1[:4] == b"\x89PNG"
    # change the first control: the figure changes
    key, control = next(iter(exp.controls.items()))
    new = control.value + 0.25 * (control.max - control.value)
    exp.update(**{key: new})
    assert exp.to_png() != png1
    box = exp.widget()
    assert box.children


def test_equation_explorer_runs_every_equation():
    from nvlib import widgets
    exp = widgets.equation_explorer()
    for key in nv.COMMON_EQUATIONS:
        exp.update(equation=key)
        assert exp.axes[0].get_title().startswith(nv.COMMON_EQUATIONS[key][0].name)
    with pytest.raises(ValueError, match="equation"):
        exp.update(equation="1.3.99 nothing")


def test_slider_validation():
    from nvlib import widgets
    with pytest.raises(ValueError, match="outside"):
        widgets.slider("x", 5.0, 0.0, 1.0)
    assert widgets.damping_slider().continuous_update is False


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
