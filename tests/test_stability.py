"""Stability of fixed points: Routh-Hurwitz, Lyapunov's direct method, trace-determinant."""
import numpy as np
import pytest

import nvlib as nv


# ---------------------------------------------------------------------------------------
# Routh-Hurwitz
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("coeffs", [
    [1.0, 3.0, 3.0, 1.0],                 # (s + 1)^3
    [1.0, 2.0, 3.0, 10.0],                # two roots to the right
    [1.0, -1.0, 2.0],                     # unstable focus
    [2.0, 5.0, 9.0, 7.0, 3.0],
    [1.0, 1.0, -4.0, 2.0, 1.0, 6.0],
    [-1.0, -2.0, -1.0],                   # a0 < 0 is normalised
])
def test_sign_changes_count_right_half_plane_roots(coeffs):
    rh = nv.routh_hurwitz(coeffs)
    n_rhp = int(np.sum(np.roots(coeffs).real > 1e-9))
    assert rh.sign_changes == rh.n_rhp == n_rhp
    assert rh.stable == (n_rhp == 0)
    assert rh.table.shape == (len(coeffs), (len(coeffs) - 1) // 2 + 1)
    # Hurwitz determinants all positive iff stable
    assert bool(np.all(rh.hurwitz_determinants > 0)) == rh.stable


def test_routh_table_of_a_cubic_by_hand():
    # s^3 + 2 s^2 + 3 s + 10: rows [1, 3], [2, 10], [(6 - 10)/2 = -2, 0], [10, 0]
    rh = nv.routh_hurwitz([1.0, 2.0, 3.0, 10.0])
    np.testing.assert_allclose(rh.table, [[1, 3], [2, 10], [-2, 0], [10, 0]])
    # Hurwitz: D1 = a1, D2 = a1 a2 - a0 a3, D3 = a3 D2
    np.testing.assert_allclose(rh.hurwitz_determinants, [2.0, 6 - 10, 10 * (6 - 10)])


def test_epsilon_method_for_a_zero_first_element():
    # s^4 + s^3 + 2 s^2 + 2 s + 3: third row starts with 0 -> epsilon; 2 roots to the right
    rh = nv.routh_hurwitz([1.0, 1.0, 2.0, 2.0, 3.0])
    assert any("epsilon" in c for c in rh.special_cases)
    assert rh.sign_changes == 2 == int(np.sum(np.roots([1, 1, 2, 2, 3]).real > 0))
    assert not rh.stable and rh.status == "unstable"


@pytest.mark.parametrize("coeffs, n_rhp, n_imag", [
    ([1.0, 1.0, 1.0, 1.0], 0, 2),              # (s + 1)(s^2 + 1)
    ([1.0, 2.0, 1.0, 2.0], 0, 2),              # (s + 2)(s^2 + 1)
    ([1.0, 0.0, 4.0], 0, 2),                   # s^2 + 4
    ([1.0, 0.0, -1.0], 1, 0),                  # s^2 - 1: +-1 symmetric
    ([1.0, 1.0, 0.0], 0, 1),                   # a zero root
    ([1.0, 2.0, 6.0, 8.0, 8.0], 0, 2),         # (s^2 + 4)(s^2 + 2 s + 2)
])
def test_row_of_zeros_uses_the_auxiliary_polynomial(coeffs, n_rhp, n_imag):
    rh = nv.routh_hurwitz(coeffs)
    roots = np.roots(coeffs)
    assert n_rhp == int(np.sum(roots.real > 1e-9))
    assert n_imag == int(np.sum(np.abs(roots.real) <= 1e-9))
    assert rh.auxiliary and any("auxiliary" in c for c in rh.special_cases)
    assert rh.sign_changes == n_rhp and rh.n_imaginary == n_imag
    assert not rh.stable


def test_auxiliary_polynomial_holds_the_imaginary_roots():
    rh = nv.routh_hurwitz([1.0, 2.0, 6.0, 8.0, 8.0])
    np.testing.assert_allclose(np.sort(np.abs(np.roots(rh.auxiliary[0]))), [2.0, 2.0])


def test_matrix_input_and_characteristic_polynomial():
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-6.0, -11.0, -6.0]])  # roots -1, -2, -3
    np.testing.assert_allclose(nv.characteristic_polynomial(A), [1, 6, 11, 6], atol=1e-10)
    rh = nv.routh_hurwitz(matrix=A)
    assert rh.stable and rh.status == "stable"


def test_symbolic_cubic_conditions():
    sp = pytest.importorskip("sympy")
    a, b, c, s = sp.symbols("a b c s")
    rh = nv.routh_hurwitz(s**3 + a * s**2 + b * s + c)
    assert rh.symbolic and rh.stable is None
    assert rh.conditions == [a > 0, a * b - c > 0, c > 0]
    assert sp.simplify(rh.first_column[2] - (a * b - c) / a) == 0
    # the same from a list of coefficients and from a Poly
    assert nv.routh_hurwitz([1, a, b, c]).conditions == rh.conditions
    assert nv.routh_hurwitz(sp.Poly(s**3 + a * s**2 + b * s + c, s)).conditions == rh.conditions
    # and numeric values satisfy them iff numerically stable
    for vals in ([2.0, 3.0, 1.0], [1.0, 1.0, 2.0], [1.0, 2.0, 1.0]):
        sub = dict(zip((a, b, c), vals))
        ok = all(bool(cond.subs(sub)) for cond in rh.conditions)
        assert ok == nv.routh_hurwitz([1.0, *vals]).stable


def test_symbolic_quartic_and_matrix():
    sp = pytest.importorskip("sympy")
    a1, a2, a3, a4 = sp.symbols("a1:5")
    rh = nv.routh_hurwitz([1, a1, a2, a3, a4])
    # classical quartic: a1 > 0, a1 a2 - a3 > 0, a3 (a1 a2 - a3) - a1^2 a4 > 0, a4 > 0
    expected = [a1, a1 * a2 - a3, a3 * (a1 * a2 - a3) - a1**2 * a4, a4]
    assert len(rh.conditions) == 4
    for cond, e in zip(rh.conditions, expected):
        assert sp.expand(cond.lhs - e) == 0 and cond.rhs == 0
    k, c = sp.symbols("k c")
    rhm = nv.routh_hurwitz(matrix=sp.Matrix([[0, 1], [-k, -c]]))
    assert rhm.conditions == [c > 0, k > 0]


def test_routh_hurwitz_bad_input():
    sp = pytest.importorskip("sympy")
    s = sp.Symbol("s")
    with pytest.raises(ValueError, match="coefficients"):
        nv.routh_hurwitz([])
    with pytest.raises(ValueError, match="coefficients"):
        nv.routh_hurwitz([1.0, np.nan, 2.0])
    with pytest.raises(ValueError, match="leading coefficient"):
        nv.routh_hurwitz([0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="matrix"):
        nv.routh_hurwitz(matrix=[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    with pytest.raises(ValueError, match="not a polynomial"):
        nv.routh_hurwitz(s + 1 / s)
    with pytest.raises(ValueError, match="not a polynomial"):
        nv.routh_hurwitz(sp.sin(s) + 1)
    with pytest.raises(ValueError, match="exactly one"):
        nv.routh_hurwitz([1.0, 2.0], matrix=[[1.0]])


def test_routh_plot_returns_artists():
    assert nv.routh_hurwitz([1.0, 2.0, 3.0, 10.0]).plot()


# ---------------------------------------------------------------------------------------
# Lyapunov's direct method
# ---------------------------------------------------------------------------------------
def test_damped_pendulum_energy_is_semidefinite_and_lasalle_gives_asymptotic():
    sp = pytest.importorskip("sympy")
    th, w, c = sp.symbols("theta omega c")
    V = w**2 / 2 + 1 - sp.cos(th)
    rhs = [w, -c * w - sp.sin(th)]
    assert sp.simplify(nv.lyapunov_derivative(V, rhs, [th, w]) + c * w**2) == 0
    res = nv.lyapunov_test(V, rhs, [th, w], params={"c": 0.5}, radius=3.5)
    assert res.V_definiteness.kind == "positive definite" and res.V_definiteness.proven
    assert res.minus_Vdot_definiteness.kind == "positive semidefinite"
    assert res.minus_Vdot_definiteness.proven
    assert res.verdict == "stable" and "lasalle" in res.message
    las = nv.lyapunov_test(V, rhs, [th, w], params={c: 0.5}, radius=3.5, lasalle=True)
    assert las.verdict == "asymptotically stable"
    # region of attraction estimate: up to the saddle energy V(pi, 0) = 2 (grid: h^2)
    assert abs(las.region_level - 2.0) < 1e-3 and las.region_level <= 2.0
    assert las.plot()


def test_two_well_duffing_shifted_energy():
    sp = pytest.importorskip("sympy")
    x, v = sp.symbols("x v")
    delta = 0.3
    V = v**2 / 2 - x**2 / 2 + x**4 / 4 + sp.Rational(1, 4)     # V(+-1, 0) = 0
    rhs = [v, -delta * v + x - x**3]
    for x_eq in (1.0, -1.0):
        res = nv.lyapunov_test(V, rhs, [x, v], equilibrium=[x_eq, 0.0], radius=1.2,
                               lasalle=True)
        assert res.verdict == "asymptotically stable"
        # Hessian of V at the well: diag(3 x^2 - 1, 1) = diag(2, 1)
        np.testing.assert_allclose(np.sort(res.V_definiteness.hessian_eigenvalues), [1, 2])
        # the basin estimate stops at the saddle: V(0, 0) = 1/4
        assert abs(res.region_level - 0.25) < 1e-3 and res.region_level <= 0.25
        inside = res.region
        X, _ = res.grid
        assert np.all(np.sign(X[inside]) == np.sign(x_eq))
    with pytest.raises(ValueError, match="equilibrium"):
        nv.lyapunov_test(V, rhs, [x, v], equilibrium=[0.5, 0.0])


def test_strict_lyapunov_function_and_region_closed_form():
    sp = pytest.importorskip("sympy")
    x = sp.Symbol("x")
    # x' = -x + x^3, V = x^2/2: Vdot = -x^2 (1 - x^2) < 0 for 0 < |x| < 1 -> c* = 1/2
    res = nv.lyapunov_test(x**2 / 2, [-x + x**3], [x], radius=2.0)
    assert res.verdict == "asymptotically stable"
    assert res.minus_Vdot_definiteness.kind == "positive definite"
    assert abs(res.region_level - 0.5) < 1e-12
    # linear focus with V = x^2 + y^2: Vdot = -2(x^2 + y^2), globally (box-limited)
    y = sp.Symbol("y")
    res2 = nv.lyapunov_test(x**2 + y**2, [-x + y, -x - y], [x, y], radius=2.0)
    assert res2.verdict == "asymptotically stable"
    assert res2.minus_Vdot_definiteness.method == "even monomials"
    assert abs(res2.region_level - 4.0) < 1e-12        # touches the box |y_i| <= 2


def test_definiteness_of_indefinite_and_degenerate_candidates():
    sp = pytest.importorskip("sympy")
    x, y = sp.symbols("x y")
    rhs = [-x, -y]
    res = nv.lyapunov_test(x**2 - y**2, rhs, [x, y])
    assert res.V_definiteness.kind == "indefinite" and res.verdict == "inconclusive"
    # quartic V = x^4 + y^4: singular Hessian, certified by the even-monomial rule
    res = nv.lyapunov_test(x**4 + y**4, [-x**3, -y**3], [x, y])
    assert res.V_definiteness.kind == "positive definite" and res.V_definiteness.proven
    # x^2 y^2 + x^4 - x^3 y: not a one-sign polynomial, Hessian zero -> sampled
    res = nv.lyapunov_test(x**4 + y**4 - x**3 * y / 10, [-x, -y], [x, y])
    assert res.V_definiteness.kind == "positive definite"
    assert not res.V_definiteness.proven and res.V_definiteness.method == "sampling"
    with pytest.raises(ValueError, match="params"):
        nv.lyapunov_test(x**2 + y**2, [-sp.Symbol("k") * x, -y], [x, y])
    with pytest.raises(ValueError, match="rhs"):
        nv.lyapunov_test(x**2 + y**2, [-x], [x, y])


# ---------------------------------------------------------------------------------------
# Trace-determinant plane
# ---------------------------------------------------------------------------------------
def test_trace_determinant_names_match_classify_eigenvalues():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(400, 2, 2))
    tau = np.trace(A, axis1=1, axis2=2)
    det = np.linalg.det(A)
    kinds = nv.classify_trace_determinant(tau, det)
    assert kinds.shape == (400,)
    for k in range(400):
        assert kinds[k] == nv.classify_eigenvalues(np.linalg.eigvals(A[k]))


@pytest.mark.parametrize("tau, det, kind", [
    (0.0, 4.0, "centre"), (-2.0, 1.0, "stable degenerate node"),
    (2.0, 1.0, "unstable degenerate node"), (-1.0, 0.0, "marginally stable"),
    (1.0, 0.0, "non-hyperbolic unstable"), (0.0, 0.0, "degenerate"), (0.0, -1.0, "saddle"),
])
def test_trace_determinant_boundaries(tau, det, kind):
    assert nv.classify_trace_determinant(tau, det) == kind
    assert kind in nv.TRACE_DETERMINANT_REGIONS


def _damped_oscillator(zeta=0.1, w=2.0):
    def rule(t, x, p):
        q, v = x
        return (v, -2 * p.zeta * p.w * v - p.w**2 * q)
    return nv.System(rule, ("x", "v"), {"zeta": zeta, "w": w})


def test_damped_oscillator_path_closed_form_and_node_focus_crossing():
    w = 2.0
    values = np.linspace(-1.3, 2.2, 23)            # no grid point on -1, 0 or 1
    path = nv.trace_determinant_path(_damped_oscillator(w=w), "zeta", values, [0.0, 0.0])
    assert path.success and path.status == "completed"
    assert path.x.shape == (2, values.size)
    np.testing.assert_allclose(path.trace, -2 * values * w, atol=1e-12)
    np.testing.assert_allclose(path.det, w**2, atol=1e-12)
    got = [(t["boundary"], t["before"], t["after"]) for t in path.transitions]
    assert got == [("trace^2 = 4 det", "unstable node", "unstable focus"),
                   ("trace = 0", "unstable focus", "stable focus"),
                   ("trace^2 = 4 det", "stable focus", "stable node")]
    np.testing.assert_allclose([t["value"] for t in path.transitions], [-1, 0, 1], atol=1e-10)
    assert path.plot()


def test_trace_determinant_path_reports_a_lost_branch_and_bad_input():
    def rule(t, x, p):
        return (p.mu - x[0] ** 2, -x[1])
    sn = nv.System(rule, ("x", "y"), {"mu": 1.0})
    path = nv.trace_determinant_path(sn, "mu", np.linspace(1.0, -1.0, 21), [1.0, 0.0])
    assert not path.success and path.status == "lost branch" and "mu" in path.message
    ok = np.isfinite(path.trace)
    assert ok[:10].all() and not ok[-1]
    np.testing.assert_allclose(path.det[ok], 2 * np.sqrt(path.values[ok]), rtol=1e-9)
    with pytest.raises(ValueError, match="values"):
        nv.trace_determinant_path(sn, "mu", [], [1.0, 0.0])
    with pytest.raises(ValueError, match="values"):
        nv.trace_determinant_path(sn, "mu", [1.0, np.nan], [1.0, 0.0])
    with pytest.raises(ValueError, match="param"):
        nv.trace_determinant_path(sn, "nu", [1.0], [1.0, 0.0])
    with pytest.raises(ValueError, match="x0"):
        nv.trace_determinant_path(sn, "mu", [1.0], [0.5, 0.0])
    with pytest.raises(ValueError, match="planar"):
        nv.trace_determinant_path(nv.System(lambda t, x, p: (-x[0],), ("x",)), "mu", [1.0],
                                  [0.0])


def test_three_state_lorenz_origin_below_rho_one():
    sp = pytest.importorskip("sympy")
    x, y, z = sp.symbols("x y z")
    sigma, rho, beta = 10, 0.5, sp.Rational(8, 3)
    V = x**2 / sigma + y**2 + z**2
    rhs = [sigma * (y - x), rho * x - y - x * z, x * y - beta * z]
    # Vdot = -2 [x^2 - (1 + rho) x y + y^2 + beta z^2]: negative definite for rho < 1
    Vdot = nv.lyapunov_derivative(V, rhs, [x, y, z])
    assert sp.expand(Vdot + 2 * (x**2 - (1 + rho) * x * y + y**2 + beta * z**2)) == 0
    res = nv.lyapunov_test(V, rhs, [x, y, z], radius=2.0)
    assert res.verdict == "asymptotically stable"
    # the estimate is limited by the box only: min of V on its faces = 2^2 / sigma
    assert res.region_level == pytest.approx(0.4, abs=1e-12)


# ---------------------------------------------------------------------------------------
# Lecture 23 explorer (nvlib.figures.m4_stability_bifurcation)
# ---------------------------------------------------------------------------------------
def test_m4_figures_import_no_ipywidgets():
    import subprocess
    import sys
    code = ("import sys, nvlib.figures.m4_stability_bifurcation; "
            "assert 'ipywidgets' not in sys.modules; assert 'matplotlib' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_linear_phase_trajectories_match_closed_form():
    from nvlib.figures.m4_stability_bifurcation import linear_phase_trajectories
    # x'' + 2 x' + x = 0 (critically damped, defective A): x = (1 + t) e^-t from (1, 0)
    t, x = linear_phase_trajectories([[0.0, 1.0], [-1.0, -2.0]], [[1.0], [0.0]], 5.0, 101)
    np.testing.assert_allclose(x[:, 0, 0], (1 + t) * np.exp(-t), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(x[:, 1, 0], -t * np.exp(-t), rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match="x0"):
        linear_phase_trajectories(np.eye(2), [1.0, 0.0], 1.0)


@pytest.mark.parametrize("c, k, kind", [
    (0.5, 1.0, "stable focus"), (-0.5, 1.0, "unstable focus"), (0.0, 1.0, "centre"),
    (3.0, 1.0, "stable node"), (-3.0, 1.0, "unstable node"), (1.0, -1.0, "saddle"),
])
def test_trace_determinant_figure_classifies_like_the_eigenvalues(c, k, kind):
    import matplotlib.pyplot as plt
    from nvlib.figures.m4_stability_bifurcation import draw_trace_determinant
    fig, axes = plt.subplots(1, 2)
    assert draw_trace_determinant(axes, c, k) == kind
    assert nv.classify_eigenvalues(np.linalg.eigvals([[0.0, 1.0], [-k, -c]])) == kind
    tau, det = axes[0].lines[-1].get_data()
    assert (tau[0], det[0]) == (-c, k)


def test_trace_determinant_explorer_redraws():
    from matplotlib.figure import Figure
    e = nv.widgets.trace_determinant_explorer()      # redraw times: bench_widgets.py
    for c, k in ((0.5, 1.0), (-1.0, 2.0), (0.0, 1.0), (2.0, 1.0), (1.0, -1.5)):
        assert isinstance(e.update(c=c, k=k), Figure)
    assert e.to_png()[:8] == b"\x89PNG\r\n\x1a\n"
    assert e.widget().children                         # the ipywidgets box builds
    with pytest.raises(ValueError, match="outside"):
        nv.widgets.trace_determinant_explorer(c=5.0)
