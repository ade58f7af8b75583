"""The workbench (issue 16): typed equations against the built-in models."""
import math

import numpy as np
import pytest

import nvlib as nv

wb = nv.workbench

DUFFING = "x'' + 0.2 x' + x + x^3 = 0.3 cos(0.9 t)"
VDP = "x'' - 0.5 (1 - x^2) x' + x = 0"
PENDULUM = "x'' + 0.1 x' + sin(x) = 0"


def _simulate_both(typed, model, x0, T=40.0):
    a = nv.simulate(typed, x0, T, rtol=1e-12, atol=1e-14, n_points=401)
    b = nv.simulate(model, x0, T, rtol=1e-12, atol=1e-14, n_points=401)
    return np.max(np.abs(a.x - b.x))


def test_forced_duffing_matches_model():
    eq = wb.parse_equation(DUFFING)
    assert eq.parameters == () and eq.forcing_param == "Omega"
    typed = eq.system()
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=0.3, omega=0.9)
    assert typed.period == pytest.approx(duff.period, rel=1e-15)
    assert _simulate_both(typed, duff, [0.3, -0.1]) < 1e-8
    np.testing.assert_allclose(typed.jacobian(0.7, [0.4, 0.2]), duff.jacobian(0.7, [0.4, 0.2]),
                               atol=1e-14)
    hb_t = nv.solve_harmonic_balance(typed, 0.9, 5)
    hb_m = nv.solve_harmonic_balance(duff, 0.9, 5)
    assert hb_t.success and hb_m.success
    assert abs(hb_t.max_amplitude - hb_m.max_amplitude) < 1e-8
    np.testing.assert_allclose(hb_t.coefficients, hb_m.coefficients, atol=1e-8)


def test_forcing_parameter_duffing_sweeps_like_model():
    eq = wb.parse_equation("x'' + 0.2 x' + x + x^3 = 0.3 cos(W t)")
    typed = eq.system({"W": 1.2})
    assert eq.forcing_param == "W"
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=0.3, omega=1.2)
    assert typed.with_params(W=1.5).period == pytest.approx(2 * math.pi / 1.5)
    vals = np.linspace(0.8, 1.6, 5)
    s_t = nv.frequency_sweep(typed, vals, param="W", n_transient=20, n_record=4)
    s_m = nv.frequency_sweep(duff, vals, param="omega", n_transient=20, n_record=4)
    np.testing.assert_allclose(s_t.amplitude, s_m.amplitude, rtol=1e-6)


def test_van_der_pol_matches_model():
    eq = wb.parse_equation(VDP)
    cl = eq.classify(amplitude=2.0)
    assert cl.autonomous and cl.polynomial and cl.self_excited
    assert cl.omega0 == pytest.approx(1.0) and cl.linear_damping == pytest.approx(-0.5)
    typed, model = eq.system(), nv.VanDerPol(eps=0.5)
    assert typed.period is None
    assert _simulate_both(typed, model, [0.1, 0.0]) < 1e-8
    o_t = nv.measure_oscillation(typed, [2.0, 0.0], 80.0, t_transient=40.0)
    o_m = nv.measure_oscillation(model, [2.0, 0.0], 80.0, t_transient=40.0)
    assert abs(o_t.period - o_m.period) < 1e-8
    assert abs(o_t.amplitude - o_m.amplitude) < 1e-8


def test_pendulum_matches_model():
    eq = wb.parse_equation(PENDULUM)
    cl = eq.classify(amplitude=1.0)
    assert not cl.polynomial and not cl.forced
    typed, model = eq.system(), nv.Pendulum(g=1.0, l=1.0, c=0.1)
    assert _simulate_both(typed, model, [2.0, 0.0]) < 1e-8
    o_t = nv.measure_oscillation(typed, [1.0, 0.0], 30.0)
    o_m = nv.measure_oscillation(model, [1.0, 0.0], 30.0)
    assert abs(o_t.period - o_m.period) < 1e-8
    with pytest.raises(ValueError, match="non-polynomial"):
        eq.oscillator()


def test_pendulum_analysis_says_why_not():
    r = wb.analyze(PENDULUM, amplitude=1.0)
    ms = r["multiple scales"]
    assert not ms.applies and "non-polynomial" in ms.reason
    assert not r["harmonic balance"].applies and "forcing" in r["harmonic balance"].reason
    kinds = sorted(fp.kind for fp in r["equilibria"].result)
    assert any("saddle" in k for k in kinds) and any("stable" in k for k in kinds)
    xs = sorted(round(float(fp.x[0]), 6) for fp in r["equilibria"].result)
    assert any(abs(abs(x) - round(math.pi, 6)) < 1e-6 for x in xs)
    assert r["lyapunov"].result.exponents[0] < 0


def test_van_der_pol_limit_cycle_by_multiple_scales_and_simulation():
    r = wb.analyze("x'' - 0.1 (1 - x^2) x' + x = 0", amplitude=2.0, x0=(0.5, 0.0))
    amp = r.agreement
    assert amp["multiple scales"] == pytest.approx(2.0, abs=1e-9)      # a = 2 at first order
    assert amp["simulation"] == pytest.approx(2.0, abs=0.02)


def test_forced_analysis_agrees_and_caches():
    eq = wb.parse_equation("x'' + 0.1 x' + x + 0.1 x^3 = 0.1 cos(W t)")
    r = wb.analyze(eq, {"W": 1.1}, Omega_range=(0.7, 1.5), amplitude=1.0)
    assert r.classification.weakly_nonlinear
    for name in ("equilibria", "multiple scales", "harmonic balance", "sweep up", "sweep down",
                 "poincare", "lyapunov"):
        assert r[name].applies, (name, r[name].reason)
    a = r.agreement
    # HB (5 harmonics) against the simulated up sweep, and first-order MS within a few %
    assert a["harmonic balance"] == pytest.approx(a["sweep up"], rel=0.02)
    assert a["sweep up vs HB"] < 0.02 and a["sweep down vs HB"] < 0.02
    assert a["multiple scales"] == pytest.approx(a["harmonic balance"], rel=0.05)
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.1, gamma=0.1, omega=1.1)
    # the same continuation on the built-in model (the workbench's step settings)
    hb_m = nv.harmonic_balance_response(duff, (0.7, 1.5), n_harmonics=5,
                                        **wb.HB_CONTINUATION)
    hb_t = r["harmonic balance"].result
    assert abs(a["harmonic balance"] - float(np.max(hb_m.amplitude))) < 1e-8
    np.testing.assert_allclose(hb_t.amplitudes_at(1.2), hb_m.amplitudes_at(1.2), atol=1e-8)
    r2 = wb.analyze(eq, {"W": 1.2}, Omega_range=(0.7, 1.5), amplitude=1.0)
    assert r2["harmonic balance"].result is r["harmonic balance"].result      # reused
    assert r2["sweep up"].result is r["sweep up"].result
    assert r2.seconds < 2.0
    assert "harmonic balance" in r.summary() and repr(r).startswith("WorkbenchAnalysis(")
    assert len(repr(r)) < 200


def test_oscillator_and_latex():
    eq = wb.parse_equation("x'' + 0.1 x' + 4 x + 0.5 x^3 = 0.3 cos(W t)")
    osc = eq.oscillator({"W": 2.0})
    assert osc.omega0 == 2
    assert "\\ddot{x}" in eq.latex() and "\\dot{x}" in eq.latex()
    assert "\\cos" in eq.latex()
    dots = wb.parse_equation("ẍ + 0.1 ẋ + x = 0")
    assert dots.acceleration == wb.parse_equation("x'' + 0.1 x' + x = 0").acceleration


def test_parameters_and_values():
    eq = wb.parse_equation("m x'' + c x' + k x + b x^3 = F cos(W t)")
    assert eq.parameters == ("m", "c", "k", "b", "F", "W")
    with pytest.raises(ValueError, match="params"):
        eq.system({"m": 1.0})
    with pytest.raises(ValueError, match="unknown parameter"):
        eq.system({"m": 1, "c": 0, "k": 1, "b": 1, "F": 1, "W": 1, "z": 2})
    sys = eq.system({"m": 2.0, "c": 0.2, "k": 2.0, "b": 0.0, "F": 0.0, "W": 1.0})
    np.testing.assert_allclose(sys.rhs(0.0, [1.0, 1.0]), [1.0, -1.1])


def test_docstring_examples():
    import doctest
    import nvlib.workbench as mod
    assert doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0


def test_free_backbone_frequency_agrees_with_simulation():
    r = wb.analyze("x'' + x + 0.1 x^3 = 0", amplitude=1.0, x0=(1.0, 0.0))
    a = r.agreement
    assert a["simulation"] == pytest.approx(1.0, abs=1e-6)
    # first-order backbone 1 + 3/8 beta a^2 against the simulated frequency, O(beta^2)
    assert a["frequency (multiple scales)"] == pytest.approx(1.0375, abs=1e-6)
    assert a["frequency (simulation)"] == pytest.approx(a["frequency (multiple scales)"],
                                                        abs=2e-3)
    exact = 2 * math.pi / nv.duffing_free_period(1.0, alpha=0.1)
    assert a["frequency (simulation)"] == pytest.approx(exact, abs=1e-6)


def test_basins_on_request():
    eq = wb.parse_equation("x'' + 0.1 x' + x + 0.3 x^3 = F cos(W t)")
    r = wb.analyze(eq, {"F": 0.2, "W": 1.2}, Omega_range=(0.6, 2.0), basins=20)
    assert len(r["basins"].result.attractors) == 2          # between the folds 1.17-1.26
    assert not wb.analyze(eq, {"F": 0.2, "W": 1.2}, Omega_range=(0.6, 2.0))["basins"].applies
    free = wb.analyze("x'' + 0.1 x' + x = 0", basins=True)
    assert "forcing" in free["basins"].reason
    with pytest.raises(ValueError, match="basins"):
        wb.analyze(eq, {"F": 0.2, "W": 1.2}, basins=1)


def test_non_smooth_and_two_well_equations_never_raise():
    coulomb = wb.analyze("x'' + 0.1 sign(x') + x = F cos(W t)", {"F": 0.05, "W": 1.0})
    assert "non-smooth" in coulomb["harmonic balance"].reason
    assert coulomb["sweep up"].applies and coulomb["lyapunov"].applies
    two_well = wb.analyze("x'' + 0.25 x' - x + x^3 = 0.3 cos(W t)", {"W": 1.0})
    assert "not positive" in two_well["multiple scales"].reason
    kinds = sorted(fp.kind for fp in two_well["equilibria"].result)
    assert kinds.count("saddle") == 1 and len(kinds) == 3


def test_equation_is_immutable_hashable_and_pickles():
    import pickle
    eq = wb.parse_equation("ẍ + 0.1 ẋ + x = 0.2 cos(W t)")
    again = pickle.loads(pickle.dumps(eq))
    assert again == eq and hash(again) == hash(eq) and again.acceleration == eq.acceleration
    with pytest.raises(AttributeError, match="immutable"):
        eq.text = "x'' = 0"
    cl = eq.classify({"W": 1.0})
    assert pickle.loads(pickle.dumps(cl)) == cl and "forced" in repr(cl)


def test_workbench_widget_typesets_the_equation_and_shows_parser_errors():
    """The equation is an HTMLMath widget (typeset in JupyterLab and in the static book,
    where display(Math(...)) in an Output stayed raw TeX); a parse error is shown as text."""
    pytest.importorskip("ipywidgets")
    from nvlib.widgets import workbench_widget

    root = workbench_widget("x'' + 0.1 x' + x + 0.5 x^3 = 0", amplitude=1.0)
    box, shown, body = root.children
    assert type(shown).__name__ == "HTMLMath"
    assert shown.value == r"$$\ddot{x} + 0.1 \dot{x} + 0.5 x^{3} + x = 0$$"
    assert len(body.children) == 1 and root.explorer is not None
    box.value = "x'' + = 0"
    assert shown.value.startswith("<pre>`text`:") and "column 7" in shown.value
    assert body.children == ()


def _lyapunov_against_reference(text, params, W, n_periods):
    """(λ₁ of the workbench, full reference spectrum) at forcing frequency W: the reference
    is nv.lyapunov_spectrum over ``n_periods`` T at dt = T/128 from another point of the
    same attractor (the 100th of the workbench's Poincaré section)."""
    eq = wb.parse_equation(text)
    r = wb.analyze(eq, dict(params, W=W))
    assert r["lyapunov"].applies and r["poincare"].applies
    lam = r["lyapunov"].result.exponents[0]
    start = np.asarray(r["poincare"].result.x).reshape(2, -1)[:, 100]
    T = 2 * np.pi / W
    sys = eq.system(dict(params, W=W))
    ref = nv.lyapunov_spectrum(sys, list(start), n_periods * T, dt=T / 128)
    assert ref.success
    return lam, ref.exponents


@pytest.mark.parametrize("W", [0.25, 0.6, 1.0, 1.6, 2.0])
def test_lyapunov_of_a_periodic_forced_duffing(W):
    # the explorer's default equation over its slider range: a periodic attractor, where
    # λ₁ + λ₂ = -δ exactly (the divergence of the flow), so -δ/2 <= λ₁ < 0
    delta = 0.1
    lam, ref = _lyapunov_against_reference(
        "x'' + 0.1 x' + x + 0.5 x^3 = 0.3 cos(W t)", {}, W, 400)
    assert ref.sum() == pytest.approx(-delta, abs=1e-4)
    assert -delta / 2 - 2e-3 <= lam < 0 and ref[0] < 0
    assert lam == pytest.approx(ref[0], abs=3e-3)


@pytest.mark.parametrize("gamma", [0.3, 0.4])
def test_lyapunov_of_the_chaotic_two_well_duffing(gamma):
    # chaotic: a finite-time λ₁ scatters about the limit; over the workbench's 200 T the
    # scatter is about 0.01 (std over 20 starting points of the attractor), so 0.04
    lam, ref = _lyapunov_against_reference(
        "x'' + 0.25 x' - x + x^3 = g cos(W t)", {"g": gamma}, 1.0, 2000)
    assert ref.sum() == pytest.approx(-0.25, abs=1e-4)
    assert ref[0] > 0.05 and lam > 0                         # the sign shown is right
    assert lam == pytest.approx(ref[0], abs=0.04)


def test_generated_rule_source_does_not_depend_on_the_session():
    # the on-disk numba kernel cache is keyed by the rule's source: sympy's dummy
    # counter (advanced by any earlier work of the process) must not enter it
    import inspect
    import sympy as sp
    text = "x'' + 0.3 x' + x + 0.2 x^3 = 0.1 cos(W t)"
    first = [inspect.getsource(f) for f in wb._lambdified(wb.parse_equation(text))[:2]]
    wb._lambdified.cache_clear()
    sp.lambdify(((sp.Symbol("y"), sp.Symbol("z")),), sp.Symbol("y"))     # uses dummies
    again = [inspect.getsource(f) for f in wb._lambdified(wb.parse_equation(text))[:2]]
    assert first == again and "_Dummy" not in first[0] + first[1]
    rule = wb.parse_equation(text).system({"W": 1.0}).rule
    assert rule(0.0, (1.0, 0.0), (1.0,))[1] == pytest.approx(-1.2 + 0.1)


def test_workbench_redraw_reuses_the_frame_with_the_pixels_of_a_full_draw():
    # both frames stay fixed as the forcing frequency moves (the curves' window widened to
    # the slider range; the section's box from the response curves), so a redraw draws
    # only the data: its pixels must be those of a full print_png
    import io

    from PIL import Image

    def pixels(png):
        return np.asarray(Image.open(io.BytesIO(png))).astype(int)

    exp = nv.widgets.workbench_explorer()
    c = exp.controls["W"]
    exp.update()
    exp.to_png()
    for W in (c.min, c.max, 0.5 * (c.min + c.max), 1.25):
        exp.update(W=W)
        fast = pixels(exp.to_png())
        assert exp.frame_reused, W
        buf = io.BytesIO()
        exp.figure.canvas.print_png(buf)
        diff = np.abs(fast - pixels(buf.getvalue()))
        assert diff.max() <= 48 and int((diff.max(axis=2) > 2).sum()) < 20, W
