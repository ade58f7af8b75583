"""Floquet multipliers against matrix exponentials, Liouville's formula, Mathieu's
characteristic values (Abramowitz & Stegun, Table 20.1) and exactly solvable orbits."""
import math
import warnings

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.special import mathieu_a, mathieu_b

import nvlib as nv
from nvlib.floquet import CROSSINGS, FloquetResult, classify_multipliers, monodromy


def mathieu(a, q):
    """y'' + (a - 2q cos 2t) y = 0 as Hill's equation: delta = a, eps1 = -2q, Omega = 2."""
    return nv.Hill(delta=a, eps1=-2 * q, eps2=0.0, Omega=2.0)


def damped_mathieu(a, q, c):
    """y'' + c y' + (a - 2q cos 2t) y = 0, no analytic Jacobian (central differences)."""
    def rule(t, x, p):
        y, v = x
        return (v, -p.c * v - (p.a - 2 * p.q * np.cos(2 * t)) * y)     # a tuple on purpose
    return nv.System(rule, ("y", "v"), {"a": a, "q": q, "c": c}, period=math.pi)


# -- constant coefficients --------------------------------------------------------------
def test_constant_coefficients_give_the_matrix_exponential():
    m, c, k = 2.0, 0.6, 18.0
    sdof = nv.LinearSDOF(m=m, c=c, k=k, F=1.0, omega=2.5)       # F != 0: it has a period
    T = 2 * math.pi / 2.5
    fl = monodromy(sdof, [0.3, -0.1])
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    assert fl.success and fl.period == pytest.approx(T, rel=1e-15)
    np.testing.assert_allclose(fl.monodromy, expm(A * T), atol=1e-9)
    lam = np.linalg.eigvals(A)
    expected = np.exp(lam * T)
    for mu in expected:                     # same set (order by modulus is a tie here)
        assert np.min(np.abs(fl.multipliers - mu)) < 1e-9
    np.testing.assert_allclose(fl.exponents.real, -c / (2 * m), atol=1e-9)
    # Liouville: det M = exp(int tr J dt) = exp(-c T / m)
    assert np.linalg.det(fl.monodromy) == pytest.approx(math.exp(-c / m * T), abs=1e-9)
    assert fl.stable and fl.crossing == "stable" and not fl.autonomous
    assert fl.trivial_index is None


def test_numerical_jacobian_path_of_a_three_state_system():
    A = np.array([[-0.2, 1.0, 0.0], [-1.0, -0.2, 0.5], [0.0, 0.3, -1.0]])
    sys3 = nv.System(lambda t, x, p: A @ x, ("a", "b", "c"), period=2.0)   # no jacobian
    fl = monodromy(sys3, [1.0, 2.0, 3.0])
    np.testing.assert_allclose(fl.monodromy, expm(2.0 * A), atol=1e-8)
    assert np.all(np.diff(np.abs(fl.multipliers)) <= 1e-12)     # sorted by modulus


# -- Mathieu's equation -----------------------------------------------------------------
@pytest.mark.parametrize("a", [0.2, 0.9, 2.0, 3.3])
def test_mathieu_without_modulation_is_a_rotation(a):
    # q = 0: y'' + a y = 0, M is a rotation by sqrt(a) pi, trace 2 cos(sqrt(a) pi)
    fl = monodromy(mathieu(a, 0.0), [1.0, 0.0])
    assert np.trace(fl.monodromy) == pytest.approx(2 * math.cos(math.sqrt(a) * math.pi), abs=1e-9)
    np.testing.assert_allclose(np.abs(fl.multipliers), 1.0, atol=1e-9)


# Characteristic values for q = 1 (Abramowitz & Stegun Table 20.1): period-pi solutions
# (a0, b2, a2) give trace +2, period-2pi solutions (b1, a1) give trace -2.
PUBLISHED_Q1 = [(-0.455139, 2.0), (3.917025, 2.0), (4.371301, 2.0),
                (-0.110249, -2.0), (1.859108, -2.0)]


@pytest.mark.parametrize("a, trace", PUBLISHED_Q1)
def test_mathieu_trace_at_published_characteristic_values(a, trace):
    fl = monodromy(mathieu(a, 1.0), [1.0, 0.0])
    assert fl.period == pytest.approx(math.pi)
    assert np.trace(fl.monodromy) == pytest.approx(trace, abs=1e-5)
    assert np.linalg.det(fl.monodromy) == pytest.approx(1.0, abs=1e-9)   # Liouville, undamped


@pytest.mark.parametrize("func, order, trace", [(mathieu_a, 0, 2), (mathieu_b, 1, -2),
                                                 (mathieu_a, 1, -2), (mathieu_b, 2, 2),
                                                 (mathieu_a, 2, 2)])
def test_mathieu_trace_at_scipy_characteristic_values(func, order, trace):
    a = func(order, 1.0)                    # the same values to more digits
    fl = monodromy(mathieu(a, 1.0), [1.0, 0.0])
    assert np.trace(fl.monodromy) == pytest.approx(trace, abs=1e-8)


@pytest.mark.parametrize("a, crossing, sign", [(1.0, "-1", -1), (0.5, "-1", -1),
                                                (4.1, "+1", +1)])
def test_inside_an_instability_tongue(a, crossing, sign):
    # b1 < a < a1 (first tongue, from a = 1) and b2 < a < a2 (second, from a = 4) at q = 1
    fl = monodromy(mathieu(a, 1.0), [1.0, 0.0])
    mu = fl.multipliers
    assert abs(mu[0]) > 1.0 + 1e-3 and abs(mu[0].imag) < 1e-12
    assert np.sign(mu[0].real) == sign
    assert mu[0] * mu[1] == pytest.approx(1.0, abs=1e-9)        # reciprocal pair
    assert fl.crossing == crossing and not fl.stable
    assert fl.exponents[0].real == pytest.approx(math.log(abs(mu[0])) / math.pi, rel=1e-12)


def test_stable_zone_of_the_undamped_mathieu_equation_is_on_the_circle():
    fl = monodromy(mathieu(2.5, 1.0), [1.0, 0.0])               # a1 < 2.5 < b2
    np.testing.assert_allclose(np.abs(fl.multipliers), 1.0, atol=1e-9)
    assert fl.crossing == "complex pair" and not fl.stable     # marginal, not asymptotic


@pytest.mark.parametrize("a, q, c", [(1.0, 1.0, 0.1), (2.5, 1.0, 0.3), (4.1, 1.0, 0.05)])
def test_damped_mathieu_liouville_and_exact_transformation(a, q, c):
    # y = exp(-c t / 2) z turns the damped equation into Mathieu's with a - c^2/4:
    # mu_damped = exp(-c pi / 2) mu_undamped(a - c^2 / 4); det M = exp(-c pi) (Liouville)
    fl = monodromy(damped_mathieu(a, q, c), [0.4, -0.2])
    ref = monodromy(mathieu(a - c**2 / 4, q), [0.4, -0.2])
    assert np.linalg.det(fl.monodromy) == pytest.approx(math.exp(-c * math.pi), abs=1e-9)
    np.testing.assert_allclose(fl.multipliers, math.exp(-c * math.pi / 2) * ref.multipliers,
                               atol=1e-8)


def test_damping_stabilises_the_edge_of_the_tongue():
    inside = monodromy(damped_mathieu(1.0, 1.0, 0.2), [1.0, 0.0])
    assert inside.crossing == "-1" and not inside.stable
    calm = monodromy(damped_mathieu(2.5, 1.0, 0.2), [1.0, 0.0])
    assert calm.stable and calm.crossing == "stable"
    assert calm.spectral_radius == pytest.approx(math.exp(-0.1 * math.pi), rel=1e-8)


# -- autonomous orbit with known multipliers --------------------------------------------
def hopf_oscillator():
    """r' = r (1 - r^2), theta' = 1: limit cycle r = 1 of period 2 pi, radial rate -2."""
    def rule(t, x, p):
        x_, y = x
        r2 = x_ * x_ + y * y
        return np.array([x_ - y - x_ * r2, x_ + y - y * r2])
    return nv.System(rule, ("x", "y"))


def test_limit_cycle_multipliers_trivial_one_and_the_radial_one():
    fl = monodromy(hopf_oscillator(), [1.0, 0.0], 2 * math.pi)
    assert fl.autonomous
    np.testing.assert_allclose(fl.final_state, [1.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(np.sort(fl.multipliers.real), [math.exp(-4 * math.pi), 1.0],
                               atol=1e-9)
    assert fl.multipliers[fl.trivial_index] == pytest.approx(1.0, abs=1e-9)
    assert fl.nontrivial_multipliers[0] == pytest.approx(math.exp(-4 * math.pi), abs=1e-9)
    assert fl.stable and fl.crossing == "stable"
    # the same orbit, declared non-autonomous, is only marginally stable (multiplier 1)
    forced_view = monodromy(hopf_oscillator(), [1.0, 0.0], 2 * math.pi, autonomous=False)
    assert not forced_view.stable and forced_view.crossing == "+1"


# -- classification ---------------------------------------------------------------------
@pytest.mark.parametrize("mu, kwargs, kind", [
    ([0.5, -0.2], {}, "stable"),
    ([0.3 + 0.4j, 0.3 - 0.4j], {}, "stable"),
    ([1.0, 0.3], {}, "+1"),
    ([2.7, 0.1], {}, "+1"),
    ([-1.0, 0.4], {}, "-1"),
    ([-3.0, 0.2], {}, "-1"),
    ([0.6 + 0.8j, 0.6 - 0.8j], {}, "complex pair"),
    ([0.9 + 0.9j, 0.9 - 0.9j, 0.1], {}, "complex pair"),
    ([1.5, 0.9 + 0.9j, 0.9 - 0.9j], {}, "+1"),          # the largest one decides
    ([1.0, 0.3], {"exclude_trivial": True}, "stable"),
    ([1.0, -1.2], {"exclude_trivial": True}, "-1"),
    ([1.0], {"exclude_trivial": True}, "stable"),
    ([np.nan, 0.5], {}, "undefined"),
    ([np.inf, 0.5], {}, "undefined"),
    ([0.9999999, 0.2], {}, "+1"),                        # within tol of the circle
    ([0.9999999, 0.2], {"tol": 1e-9}, "stable"),
])
def test_classify_multipliers(mu, kwargs, kind):
    assert classify_multipliers(mu, **kwargs) == kind
    assert kind in CROSSINGS


def test_classify_rejects_bad_input():
    with pytest.raises(ValueError, match="mu"):
        classify_multipliers([])
    with pytest.raises(ValueError, match="tol"):
        classify_multipliers([0.5], tol=0.0)
    with pytest.raises(ValueError, match="tol"):
        classify_multipliers([0.5], tol=1.5)


# -- failures, input checks, repr and plot ----------------------------------------------
def test_escape_is_reported_not_raised():
    blow_up = nv.System(lambda t, x, p: [x[0] ** 2], ("x",), period=2.0)   # x = 1/(1 - t)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fl = monodromy(blow_up, [1.0])
    assert not fl.success and fl.status == "escaped" and "escaped" in fl.message
    assert fl.crossing == "undefined" and not fl.stable
    assert np.all(np.isnan(fl.multipliers))


def test_bad_input_raises_value_error_naming_the_argument():
    sdof = nv.LinearSDOF(c=0.1, F=1.0)
    with pytest.raises(ValueError, match="period"):
        monodromy(sdof, [0.0, 0.0], period=0.0)
    with pytest.raises(ValueError, match="period"):
        monodromy(sdof, [0.0, 0.0], period=-1.0)
    with pytest.raises(ValueError, match="period"):
        monodromy(nv.VanDerPol(), [2.0, 0.0])               # autonomous: period required
    with pytest.raises(ValueError, match="x0"):
        monodromy(sdof, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="x0"):
        monodromy(sdof, [np.nan, 0.0])
    with pytest.raises(ValueError, match="rtol"):
        monodromy(sdof, [0.0, 0.0], rtol=0.0)
    with pytest.raises(ValueError, match="system"):
        monodromy("duffing", [0.0, 0.0])


def test_repr_and_plot():
    fl = monodromy(mathieu(1.0, 1.0), [1.0, 0.0])
    assert isinstance(fl, FloquetResult)
    text = repr(fl)
    assert text.startswith("FloquetResult(") and "'-1'" in text and len(text) < 200
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    artists = fl.plot(ax=ax)
    assert artists and all(a.axes is ax for a in artists)
    auto = monodromy(hopf_oscillator(), [1.0, 0.0], 2 * math.pi)
    assert len(auto.plot()) >= 4                            # circle, ticks, trivial, others
