"""nvlib.numerics (lecture 28's hand-written methods): closed-form roots, measured orders of
convergence and accuracy, energy behaviour of explicit vs symplectic schemes, input checks."""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv
from nvlib import numerics

ROOT = 2.0945514815423265            # real root of x^3 - 2x - 5 (Newton's own example)


def cubic(x):
    return x**3 - 2 * x - 5


def dcubic(x):
    return 3 * x**2 - 2


def circle_parabola(z):
    """x^2 + y^2 = 4 and y = x^2 - 1: roots (+-sqrt((1 + sqrt 13)/2), (sqrt 13 - 1)/2)."""
    x, y = z
    return np.array([x * x + y * y - 4.0, y - x * x + 1.0])


def circle_parabola_jac(z):
    x, y = z
    return np.array([[2 * x, 2 * y], [-2 * x, 1.0]])


Y_STAR = (math.sqrt(13) - 1) / 2
X_STAR = math.sqrt(Y_STAR + 1)


# -- bisection ----------------------------------------------------------------------------
def test_bisection_cubic_root_and_linear_rate_one_half():
    res = numerics.bisection(cubic, 2.0, 3.0, xtol=1e-12)
    assert res.converged and res.success and res.status == "converged"
    assert abs(res.root - ROOT) <= 1e-12
    e = res.errors()                        # bracket half-widths: exactly halved each step
    np.testing.assert_allclose(e[1:] / e[:-1], 0.5, rtol=1e-12)
    assert res.convergence_order() == pytest.approx(1.0, abs=1e-9)
    # about log2((b - a) / (2 xtol)) midpoints, and every true error within its bound
    assert res.iterations == math.ceil(math.log2(1.0 / 1e-12))
    assert np.all(res.errors(ROOT) <= e + 1e-15)
    assert res.brackets.shape == (res.iterations, 2) and "bisection" in repr(res)


def test_bisection_accepts_reversed_bracket_and_exact_end_root():
    assert abs(numerics.bisection(cubic, 3.0, 2.0).root - ROOT) < 1e-12
    res = numerics.bisection(lambda x: x - 1.0, 1.0, 4.0)
    assert res.converged and res.root == 1.0 and res.iterations == 0


def test_bisection_reports_nan_inside_bracket():
    f = lambda x: np.nan if abs(x - 0.5) < 0.1 else x - 0.5    # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = numerics.bisection(f, 0.0, 1.0)
    assert not res.converged and res.status == "diverged" and "NaN" in res.message


@pytest.mark.parametrize("args, match", [
    ((2.5, 3.0), "sign change"),             # f > 0 at both ends
    ((2.0, 2.0), "differ"),
    ((np.nan, 3.0), "`a`"),
    ((2.0, np.inf), "`b`"),
])
def test_bisection_bad_bracket(args, match):
    with pytest.raises(ValueError, match=match):
        numerics.bisection(cubic, *args)


def test_bisection_nan_at_end_and_bad_options():
    with pytest.raises(ValueError, match="`a`"):
        numerics.bisection(lambda x: math.sqrt(x) - 1 if x >= 0 else np.nan, -1.0, 4.0)
    with pytest.raises(ValueError, match="xtol"):
        numerics.bisection(cubic, 2.0, 3.0, xtol=0.0)
    with pytest.raises(ValueError, match="max_iter"):
        numerics.bisection(cubic, 2.0, 3.0, max_iter=0)
    with pytest.raises(ValueError, match="`f`"):
        numerics.bisection(3.0, 2.0, 3.0)


# -- Newton -------------------------------------------------------------------------------
@pytest.mark.parametrize("jac", [dcubic, None])
def test_newton_scalar_quadratic_convergence(jac):
    res = numerics.newton(cubic, 2.0, jac=jac)
    assert res.converged and abs(res.root - ROOT) < 1e-14
    assert res.iterations <= 6
    assert 1.8 <= res.convergence_order() <= 2.2
    assert 1.8 <= res.convergence_order(exact=ROOT) <= 2.2
    # asymptotic constant e_{k+1} / e_k^2 -> f''/(2 f') at the root
    e = res.errors(ROOT)
    C = 6 * ROOT / (2 * dcubic(ROOT))
    assert e[3] / e[2] ** 2 == pytest.approx(C, rel=0.02)


def test_newton_vector_circle_and_parabola():
    for guess, sign in (([1.0, 1.0], 1), ([-2.0, 0.5], -1)):
        for jac in (circle_parabola_jac, None):
            res = numerics.newton(circle_parabola, guess, jac=jac)
            assert res.converged and res.root.shape == (2,)
            np.testing.assert_allclose(res.root, [sign * X_STAR, Y_STAR], atol=1e-13)
            assert 1.8 <= res.convergence_order() <= 2.2
            assert res.history.shape == (res.iterations + 1, 2)


def test_newton_double_root_is_only_linear():
    # (x - 1)^2 (x + 2): double root at 1, multiplicity 2 -> rate 1 - 1/2
    f = lambda x: (x - 1.0) ** 2 * (x + 2.0)                 # noqa: E731
    df = lambda x: 2 * (x - 1.0) * (x + 2.0) + (x - 1.0) ** 2  # noqa: E731
    res = numerics.newton(f, 2.0, jac=df)
    assert res.converged and abs(res.root - 1.0) < 1e-10
    assert res.iterations > 25                                   # far more than at a simple root
    assert res.convergence_order(exact=1.0) == pytest.approx(1.0, abs=0.05)
    e = res.errors(1.0)
    assert e[-3] / e[-4] == pytest.approx(0.5, abs=0.02)


def test_newton_divergence_is_reported_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        runaway = numerics.newton(np.arctan, 1.5)               # |x| grows each step
        flat = numerics.newton(lambda x: x**2 + 1.0, 0.0, jac=lambda x: 2 * x)
        cycle = numerics.newton(lambda x: x**3 - 2 * x + 2, 0.0, jac=lambda x: 3 * x**2 - 2,
                                max_iter=20)
        overflow = numerics.newton(lambda x: math.exp(x) - 1e300, -10.0, max_iter=20)
        singular = numerics.newton(lambda z: np.array([z[0] + z[1], 2 * z[0] + 2 * z[1] - 1]),
                                   [0.0, 0.0])
    assert runaway.status == "diverged" and not runaway.success
    assert flat.status == "zero_derivative" and "f'" in flat.message
    assert cycle.status == "max_iter" and not cycle.converged
    np.testing.assert_allclose(cycle.history[:5], [0, 1, 0, 1, 0])   # the 2-cycle 0 -> 1 -> 0
    assert not overflow.converged
    assert singular.status == "zero_derivative"
    for res in (runaway, flat, cycle, overflow, singular):
        assert res.message and not res.converged


def test_newton_bad_input():
    with pytest.raises(ValueError, match="x0"):
        numerics.newton(cubic, np.nan)
    with pytest.raises(ValueError, match="x0"):
        numerics.newton(circle_parabola, [[1.0, 1.0]])
    with pytest.raises(ValueError, match="jac"):
        numerics.newton(cubic, 2.0, jac=3.0)
    with pytest.raises(ValueError, match="tol"):
        numerics.newton(cubic, 2.0, tol=-1.0)
    with pytest.raises(ValueError, match="shape"):
        numerics.newton(lambda z: z[0], [1.0, 2.0])


# -- fixed-step integration --------------------------------------------------------------
OSC = nv.LinearSDOF(m=1.0, k=1.0)                  # x'' + x = 0, exact (cos t, -sin t)


def exact_osc(t):
    return np.array([math.cos(t), -math.sin(t)])


@pytest.mark.parametrize("method, dts, order", [
    ("euler", [0.01, 0.005, 0.0025, 0.00125], 1),
    ("heun", [0.04, 0.02, 0.01, 0.005], 2),
    ("midpoint", [0.04, 0.02, 0.01, 0.005], 2),
    ("rk4", [0.2, 0.1, 0.05, 0.025], 4),
    ("symplectic_euler", [0.04, 0.02, 0.01, 0.005], 1),
    ("verlet", [0.04, 0.02, 0.01, 0.005], 2),
])
def test_measured_order_of_accuracy_on_harmonic_oscillator(method, dts, order):
    study = numerics.global_error(OSC, [1.0, 0.0], 10.0, method, dts, exact_osc)
    assert abs(study.order - order) <= 0.15
    assert numerics.METHOD_ORDERS[method] == order
    assert np.all(np.diff(study.error) < 0)
    assert study.nfev[0] == numerics.fixed_step(OSC, [1, 0], 10.0, dts[0], method).nfev


def test_rk2_schemes_differ_on_a_nonlinear_system_but_both_second_order():
    duf = nv.Duffing(alpha=1.0, beta=1.0)
    ref = nv.simulate(duf, [1.0, 0.0], 5.0, rtol=1e-13, atol=1e-14).final_state
    heun = numerics.global_error(duf, [1, 0], 5.0, "heun", [0.02, 0.01, 0.005], ref)
    mid = numerics.global_error(duf, [1, 0], 5.0, "midpoint", [0.02, 0.01, 0.005], ref)
    assert abs(heun.order - 2) < 0.15 and abs(mid.order - 2) < 0.15
    assert not np.allclose(heun.error, mid.error, rtol=1e-3)


def test_rk4_matches_the_ensemble_integrator_and_solve_ivp():
    duf = nv.Duffing(delta=0.1, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.2)
    mine = numerics.fixed_step(duf, [0.5, 0.0], 20.0, 0.01, "rk4")
    ens = nv.integrate_ensemble(duf, [0.5, 0.0], (0.0, 20.0), 0.01)
    ref = nv.simulate(duf, [0.5, 0.0], 20.0, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(mine.final_state, ens.final_state[:, 0], atol=1e-11)
    np.testing.assert_allclose(mine.final_state, ref.final_state, atol=1e-7)
    assert mine.nfev == 4 * 2000 and mine.extras["n_steps"] == 2000


def test_trajectory_layout_sampling_and_forced_system():
    traj = numerics.fixed_step(OSC, [1.0, 0.0], (1.0, 3.0), 0.1, "heun", sample_every=5)
    assert traj.status == "completed" and traj.success
    np.testing.assert_allclose(traj.t, np.linspace(1.0, 3.0, 5))
    assert traj.x.shape == (2, 5) and traj["v"].shape == (5,)
    assert traj.extras == {"method": "heun", "dt": pytest.approx(0.1), "n_steps": 20}
    # the step is adjusted so that it divides the span
    assert numerics.fixed_step(OSC, [1, 0], 1.0, 0.3).extras["dt"] == pytest.approx(1 / 3)
    # forcing: x'' + x = cos(2t) from rest, x = (cos t - cos 2t)/3
    forced = nv.LinearSDOF(k=1.0, F=1.0, omega=2.0)          # F sin(omega t)
    tr = numerics.fixed_step(forced, [0.0, 0.0], 5.0, 0.01, "rk4")
    exact = (2 * np.sin(tr.t) - np.sin(2 * tr.t)) / 3        # x'' + x = sin 2t from rest
    assert np.abs(tr["x"] - exact).max() < 1e-9
    tv = numerics.fixed_step(forced, [0.0, 0.0], 5.0, 0.001, "verlet")
    assert np.abs(tv["x"] - (2 * np.sin(tv.t) - np.sin(2 * tv.t)) / 3).max() < 1e-6


def test_tuple_rule_of_a_user_system():
    sys = nv.System(lambda t, x, p: (x[1], -p.k * x[0]), ("q", "v"), {"k": 4.0})
    tr = numerics.fixed_step(sys, [1.0, 0.0], 1.0, 0.01, "verlet")
    assert abs(tr["q"][-1] - math.cos(2.0)) < 1e-4


DUFFING = nv.Duffing(alpha=1.0, beta=1.0)          # x'' + x + x^3 = 0, V'' > 0 everywhere


def test_explicit_euler_energy_grows_monotonically():
    tr = numerics.fixed_step(DUFFING, [1.0, 0.0], 30.0, 0.01, "euler")
    E = tr.energy()
    assert tr.success and np.all(np.diff(E) > 0)
    assert E[-1] > 1.1 * E[0]
    lin = numerics.fixed_step(OSC, [1.0, 0.0], 10.0, 0.1, "euler")       # E_n = (1 + h^2)^n E_0
    np.testing.assert_allclose(lin.energy(), 0.5 * 1.01 ** np.arange(101), rtol=1e-12)


@pytest.mark.parametrize("method, bound", [("symplectic_euler", 0.1), ("verlet", 5e-3)])
def test_symplectic_energy_error_stays_bounded_over_1000_periods(method, bound):
    # period of x'' + x + x^3 = 0 from amplitude 1 is about 4.77; 1000 periods ~ 4800 s
    h = 0.1
    tr = numerics.fixed_step(DUFFING, [1.0, 0.0], 4800.0, h, method)
    assert tr.success
    dE = tr.energy() - tr.energy()[0]
    n = dE.size // 10
    first, last = np.abs(dE[:n]).max(), np.abs(dE[-n:]).max()
    assert first < bound and last < bound
    assert last < 1.05 * first                     # no secular growth
    assert np.abs(dE[-n:].mean()) < 0.75 * last    # oscillates, does not sit on one side
    rk4 = numerics.fixed_step(DUFFING, [1.0, 0.0], 4800.0, h, "rk4", sample_every=100)
    drift = np.abs(rk4.energy() - rk4.energy()[0])
    assert drift[-1] > 5 * drift[drift.size // 10]  # RK4's energy drifts (secular)


def test_escape_is_reported():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        blow = nv.System(lambda t, x, p: (x[1], x[0] ** 3), ("x", "v"))
        tr = numerics.fixed_step(blow, [1.0, 1.0], 10.0, 0.01, "rk4", max_amplitude=1e3)
        huge = numerics.fixed_step(blow, [1.0, 1.0], 10.0, 0.5, "euler", max_amplitude=1e300)
    assert tr.status == "escaped" and not tr.success and "escaped" in tr.message
    assert tr.t[-1] < 10.0 and np.all(np.isfinite(tr.x))
    assert np.abs(tr.x[:, -1]).max() > 1e3
    assert huge.status == "escaped" and np.all(np.isfinite(huge.x))


def test_fixed_step_bad_input():
    with pytest.raises(ValueError, match="method"):
        numerics.fixed_step(OSC, [1, 0], 1.0, 0.1, "rk5")
    with pytest.raises(ValueError, match="dt"):
        numerics.fixed_step(OSC, [1, 0], 1.0, 0.0)
    with pytest.raises(ValueError, match="x0"):
        numerics.fixed_step(OSC, [1, np.nan], 1.0, 0.1)
    with pytest.raises(ValueError, match="t_span"):
        numerics.fixed_step(OSC, [1, 0], (1.0, 0.0), 0.1)
    with pytest.raises(ValueError, match="sample_every"):
        numerics.fixed_step(OSC, [1, 0], 1.0, 0.1, sample_every=0)
    with pytest.raises(ValueError, match="mechanical|dq_i/dt"):
        numerics.fixed_step(nv.Lorenz(), [1, 1, 1], 1.0, 0.01, "verlet")
    swapped = nv.System(lambda t, x, p: (-x[1], x[0]), ("v", "x"))       # (v, x) order
    with pytest.raises(ValueError, match="dq_i/dt"):
        numerics.fixed_step(swapped, [0.0, 1.0], 1.0, 0.01, "symplectic_euler")


def test_convergence_order_and_global_error_checks():
    assert numerics.convergence_order([0.1, 0.05, 0.025], [1e-4, 6.25e-6, 3.90625e-7]) == \
        pytest.approx(4.0)
    with pytest.raises(ValueError, match="errors"):
        numerics.convergence_order([0.1, 0.05], [1e-3])
    with pytest.raises(ValueError, match="errors"):
        numerics.convergence_order([0.1, 0.05], [1e-3, 0.0])
    with pytest.raises(ValueError, match="step_sizes"):
        numerics.convergence_order([0.1, 0.1], [1e-3, 1e-4])
    with pytest.raises(ValueError, match="step_sizes"):
        numerics.convergence_order([0.1, -0.05], [1e-3, 1e-4])
    with pytest.raises(ValueError, match="exact"):
        numerics.global_error(OSC, [1, 0], 1.0, "rk4", [0.1, 0.05], [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="dts"):
        numerics.global_error(OSC, [1, 0], 1.0, "rk4", [0.1], exact_osc)


def test_result_plots_return_artists():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    assert numerics.newton(cubic, 2.0).plot(ax=ax, exact=ROOT)
    assert numerics.bisection(cubic, 2.0, 3.0).plot(ax=ax, ms=3)
    study = numerics.global_error(OSC, [1, 0], 5.0, "rk4", [0.2, 0.1], exact_osc)
    assert study.plot(ax=ax, marker="s") and "rk4" in repr(study)


def test_integrator_explorer_redraws_every_scheme():
    from nvlib import widgets
    exp = widgets.integrator_explorer()
    assert list(exp.controls) == ["dt", "method"]
    for method in numerics.FIXED_STEP_METHODS:
        for dt in (0.05, 2.9):
            exp.update(dt=dt, method=method)
    assert exp.to_png()[:4] == b"\x89PNG"
    # the title reports the step actually used: 11 steps of 10 pi / 11 for the 5 periods
    exp.update(dt=2.9, method="rk4")
    assert "h = 2.86" in exp.axes[0].get_title()
    with pytest.raises(ValueError, match="method"):
        widgets.integrator_explorer(method="rk45")
