"""Newton-type solvers stop with a status and a reason (issue 14).

Each failure is constructed for real -- a system without a solution near the guess, a guess
whose iterates run away, a stagnating problem -- and the test asserts the status and that
the message says why.  The statuses follow :func:`nvlib.shoot`: ``"runaway"``,
``"stagnated"``, ``"max_iter"``, ``"singular"``, ``"non_finite"``, ``"period_collapsed"``.
Converged cases are checked against closed forms or an independent method.
"""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv
from nvlib import numerics
from nvlib.routes import _newton_orbit


def forced(g, **params):
    """x'' = g(t, x, v, p), periodically forced with frequency p.omega."""
    return nv.System(lambda t, x, p: (x[1], g(t, x[0], x[1], p)), ("x", "v"), params,
                     period=lambda p: 2 * np.pi / p.omega)


# x'' + 0.1 x' + x^2 = cos t has no periodic solution at all: the mean of x'' and x' over a
# period vanishes, so mean(x^2) = 0, x = 0, which does not solve the equation.
QUADRATIC = forced(lambda t, x, v, p: -p.delta * v - x**2 + p.gamma * np.cos(p.omega * t),
                   delta=0.1, gamma=1.0, omega=1.0)
# x'' + 0.1 x' + arctan x = 2 + 0.5 cos 2t: the mean of arctan x would have to be 2 > pi/2;
# Newton pushes the mean c0 to infinity (arctan' -> 0).
ARCTAN = forced(lambda t, x, v, p: (-p.delta * v - np.arctan(x) + p.F0
                                    + p.gamma * np.cos(p.omega * t)),
                delta=0.1, F0=2.0, gamma=0.5, omega=2.0)


# -- harmonic balance ----------------------------------------------------------------------
def test_hb_without_a_periodic_solution_stagnates():
    for x0 in (None, np.r_[0.0, 1.0, 0, 0, 0, 0, 0]):
        hb = nv.solve_harmonic_balance(QUADRATIC, 1.0, n_harmonics=3, x0=x0)
        assert not hb.success and hb.status == "stagnated"
        assert "not making good progress" in hb.message and "no periodic solution" in hb.message
        assert hb.residual_norm > 0.1                    # far above tol: no solution there


def test_hb_mean_force_beyond_the_restoring_force_runs_away():
    for x0 in (None, np.r_[1.0, 0.1, 0, 0, 0, 0, 0]):
        hb = nv.solve_harmonic_balance(ARCTAN, 2.0, n_harmonics=3, x0=x0)
        assert not hb.success and hb.status == "runaway" and "ran away" in hb.message
        assert hb.coefficients[0] > 1e4                 # the mean c0 ran off, not the harmonics
        assert np.all(np.abs(hb.coefficients[1:]) < 1.0)


def test_ihb_runaway_is_not_converged_by_the_relative_tolerance():
    # before issue 14 this ended "converged" at max |R| = 0.43: tol * max(1, |a|) with
    # |a| = 4e9 accepted the runaway
    ihb = nv.incremental_harmonic_balance(ARCTAN, 2.0, n_harmonics=3)
    assert not ihb.success and ihb.status == "runaway" and "ran away" in ihb.message
    assert ihb.history[0, -1] > 0.4                     # the residual never came down


def test_ihb_without_a_solution_stagnates_and_zero_start_is_singular():
    ihb = nv.incremental_harmonic_balance(QUADRATIC, 1.0, n_harmonics=3,
                                          x0=np.r_[0.5, 1.0, 0, 0, 0, 0, 0], max_iter=60)
    assert ihb.status == "stagnated" and "not 10 % lower" in ihb.message
    assert ihb.n_iterations < 60
    # from zeros the constant row of K_mc is 2 c0 = 0
    ihb0 = nv.incremental_harmonic_balance(QUADRATIC, 1.0, n_harmonics=3)
    assert ihb0.status == "singular" and "singular" in ihb0.message
    short = nv.incremental_harmonic_balance(nv.Duffing(delta=0.1, beta=0.3, gamma=0.2,
                                                       omega=1.2), 1.2, 3, max_iter=1)
    assert short.status == "max_iter" and not short.success


def test_hb_non_finite_force_is_reported():
    # x'' + 0.1 x' + x + 10 log(1 + x) = 30 cos t: the first Newton step swings x below -1
    lg = forced(lambda t, x, v, p: (-p.delta * v - x - 10 * np.log(1 + x)
                                    + p.gamma * np.cos(p.omega * t)),
                delta=0.1, gamma=30.0, omega=1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hb = nv.solve_harmonic_balance(lg, 1.0, n_harmonics=3)
    assert not hb.success and hb.status == "non_finite" and "not finite" in hb.message


def test_ihb_arclength_frequency_leaving_its_range():
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    prev = nv.solve_harmonic_balance(duff, 1.2, n_harmonics=3)
    up = nv.incremental_harmonic_balance(duff, n_harmonics=3, previous=prev, ds=1000.0)
    assert up.status == "period_collapsed" and "collapses" in up.message
    down = nv.incremental_harmonic_balance(duff, n_harmonics=3, previous=prev, ds=1000.0,
                                           direction=-1)
    assert down.status == "runaway" and "runs away" in down.message
    assert up.solution.Omega == down.solution.Omega == 1.2       # the last point in range
    ok = nv.incremental_harmonic_balance(duff, n_harmonics=3, previous=prev, ds=0.05)
    assert ok.success and ok.status == "converged"
    assert math.hypot(np.linalg.norm(ok.solution.coefficients - prev.coefficients),
                      ok.Omega - 1.2) == pytest.approx(0.05, rel=1e-8)


def test_hb_converged_states_the_period_found():
    """A subharmonic search (nu = 3) from zeros converges to the harmonic solution, whose
    period is one forcing period; from a guess with an Omega/3 part it finds the 3T orbit."""
    duff = nv.Duffing(delta=0.05, alpha=1.0, beta=0.2, gamma=3.0, omega=3.4)
    harm = nv.solve_harmonic_balance(duff, n_harmonics=15, subharmonic=3)
    assert harm.success and harm.period_multiple == 1
    assert "its period is 1 forcing period(s), not the 3 sought" in harm.message
    # its amplitude at Omega: the linear response corrected by the cubic, within 2 %
    assert harm.amplitude(3) == pytest.approx(3.0 / (3.4**2 - 1), rel=0.02)
    z0 = np.zeros(31)
    z0[1], z0[5] = 1.0, 3.0 / (1 - 3.4**2)
    sub = nv.solve_harmonic_balance(duff, n_harmonics=15, x0=z0, subharmonic=3)
    assert sub.success and sub.period_multiple == 3 and "period 3 forcing period" in sub.message
    assert sub.amplitude(1) > 0.1
    # independent: shooting over 3 T closes the orbit at the balance state
    orbit = nv.shoot(duff, sub.state0, period=sub.period)
    assert orbit.success and np.max(np.abs(orbit.x0 - sub.state0)) < 1e-8
    one = nv.solve_harmonic_balance(nv.Duffing(delta=0.1, beta=0.3, gamma=0.2, omega=1.2),
                                    n_harmonics=1)
    assert one.period_multiple == 1 and "period = the forcing period" in one.message


# -- fixed points ----------------------------------------------------------------------------
def test_fixed_point_at_rounding_level_is_accepted():
    """The saddle of the two-well Duffing's stroboscopic map (multiplier ~ 393): MINPACK
    stops with 'not making good progress' at |P(x) - x| = 5e-16, which is rounding level."""
    delta = 0.1
    gc = nv.two_well_melnikov_threshold(delta, 1.0)
    g = float(np.linspace(0.3 * gc, 1.5 * gc, 25)[8])
    d = nv.Duffing(delta=delta, alpha=-1.0, beta=1.0, gamma=0.0, omega=1.0).with_params(gamma=g)
    P = nv.StroboscopicMap(d, 100)
    fp = nv.find_fixed_point(P, nv.melnikov(d).section_saddle(gamma=g))
    assert fp.success and fp.status == "converged" and "rounding level" in fp.message
    assert "not making good progress" in fp.message
    assert np.max(np.abs(P(fp.x) - fp.x)) < 1e-14
    assert fp.kind == "saddle" and 300 < np.abs(fp.eigenvalues).max() < 500
    # independent: shooting with solve_ivp on the flow finds the same periodic orbit
    orbit = nv.shoot(d, fp.x)
    assert orbit.success and np.max(np.abs(orbit.x0 - fp.x)) < 1e-7
    assert np.abs(orbit.floquet.multipliers).max() == pytest.approx(
        np.abs(fp.eigenvalues).max(), rel=1e-4)


def flow(f):
    return nv.System(lambda t, x, p: (f(x[0]), -x[1]), ("a", "b"), {})


def test_fixed_point_failures_say_why():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        runaway = nv.find_fixed_point(flow(lambda a: np.arctan(a) - 2.0), [0.0, 0.0])
        complex_root = nv.find_fixed_point(flow(lambda a: a**2 + 1.0), [0.5, 0.0])
        undefined = nv.find_fixed_point(flow(lambda a: np.log(a) + 3.0), [2.0, 0.0])
    assert runaway.status == "runaway" and "ran away" in runaway.message
    assert abs(runaway.x[0]) > 1e6
    assert complex_root.status == "stagnated" and "no fixed point near" in complex_root.message
    assert undefined.status == "non_finite" and "not finite" in undefined.message
    assert undefined.kind == "unknown"
    for fp in (runaway, complex_root, undefined):
        assert not fp.success and "no fixed point found" in fp.message
    good = nv.find_fixed_point(flow(lambda a: np.log(a) + 3.0), [0.04, 0.0])
    assert good.success and good.status == "converged"
    assert good.x[0] == pytest.approx(math.exp(-3.0), rel=1e-12)


# -- the teaching Newton -----------------------------------------------------------------
def test_teaching_newton_stagnates_on_a_complex_root():
    for x0 in (0.5, 0.3, -1.7):
        res = numerics.newton(lambda x: x**2 + 1.0, x0, jac=lambda x: 2 * x)
        assert res.status == "stagnated" and not res.converged
        assert "no root near" in res.message and res.iterations < 20
        assert np.all(res.residuals >= 1.0)             # x^2 + 1 >= 1 over the reals
    vec = numerics.newton(lambda z: np.array([z[0] ** 2 + 1.0, z[1] - 1.0]), [0.5, 0.0])
    assert vec.status == "stagnated"
    # a cycle is not stagnation: it runs to max_iter and the message names it
    cycle = numerics.newton(lambda x: x**3 - 2 * x + 2, 0.0, jac=lambda x: 3 * x**2 - 2,
                            max_iter=30)
    assert cycle.status == "max_iter" and "cycle with period 2" in cycle.message
    # slow linear convergence is not stagnation either (double root, rate 1/2)
    double = numerics.newton(lambda x: (x - 1.0) ** 2 * (x + 2.0), 2.0,
                             jac=lambda x: 2 * (x - 1.0) * (x + 2.0) + (x - 1.0) ** 2)
    assert double.converged and abs(double.root - 1.0) < 1e-10


# -- Newton on periodic orbits of maps (routes) --------------------------------------------
def power(P, dP):
    """(P^p(x), D P^p(x)) of a 1-D map, as routes' iterate."""
    def it(_system, x, p):
        M = np.eye(x.size)
        with np.errstate(all="ignore"):
            for _ in range(p):
                M = np.atleast_2d(dP(x)) @ M
                x = np.atleast_1d(P(x))
        return x, M
    return it


@pytest.mark.parametrize("status, P, dP, x0, words", [
    ("runaway", lambda x: x + np.arctan(x) - 2, lambda x: 1 + 1 / (1 + x**2), 0.0, "ran away"),
    ("stagnated", lambda x: x + x**2 + 1, lambda x: 1 + 2 * x, 0.5, "not 10 % lower"),
    ("non_finite", lambda x: x + np.log(x) + 3, lambda x: 1 + 1 / x, 2.0, "escaped"),
    ("singular", lambda x: x + 1, lambda x: np.ones(1), 0.0, "multiplier +1"),
    ("max_iter", lambda x: x + x**10, lambda x: 1 + 10 * x**9, 1.0, "30 Newton steps"),
])
def test_orbit_newton_failures(status, P, dP, x0, words):
    x, M, why = _newton_orbit(power(P, dP), None, np.array([x0]), 1, 1e-12)
    assert x is None and M is None and why[0] == status and words in why[1]


def test_orbit_newton_checks_closure_and_period():
    # a Jacobian 1e7 too large: the step is below tol = 1e-6, the residual |x - 1| is not
    x, _, why = _newton_orbit(power(lambda x: 2 * x - 1, lambda x: np.full(1, 1e7)), None,
                              np.array([0.0]), 1, 1e-6)
    assert x is None and why[0] == "stagnated" and "closure residual" in why[1]
    r = 3.2
    P, dP = (lambda x: r * x * (1 - x)), (lambda x: r * (1 - 2 * x))
    # from next to the fixed point 1 - 1/r, Newton on P^2 falls back onto it
    x, _, why = _newton_orbit(power(P, dP), None, np.array([1 - 1 / r + 1e-3]), 2, 1e-12,
                              check_period=True)
    assert x is None and why[0] == "period_mismatch" and "period 1" in why[1]
    # the period-2 orbit against its closed form, multiplier 4 + 2r - r^2
    x2 = (r + 1 + math.sqrt((r + 1) * (r - 3))) / (2 * r)
    x, M, why = _newton_orbit(power(P, dP), None, np.array([x2 + 1e-2]), 2, 1e-12,
                              check_period=True)
    assert why is None and abs(x[0] - x2) < 1e-14
    assert M[0, 0] == pytest.approx(4 + 2 * r - r**2, abs=1e-12)


def test_cascade_reports_a_subcritical_doubling():
    """x -> -(1 + mu) x - x^3 flips at mu = 0 with no stable period-2 orbit after it: the
    cascade keeps lambda_1 = 0 and says why it stopped, without overflow warnings."""
    sub = nv.DiscreteMap(lambda k, x, p: (-(1 + p.mu) * x[0] - x[0] ** 3,), ("x",), {"mu": -0.5})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pd = nv.period_doubling_cascade(sub, "mu", [0.01], (-0.5, 0.5), n_doublings=2)
    assert not pd.success and pd.status == "escaped" and "subcritical" in pd.message
    assert pd.values.size == 1 and abs(pd.values[0]) < 1e-9


def test_hb_response_without_a_start_reports_the_start_failure():
    curve = nv.harmonic_balance_response(ARCTAN, (1.5, 2.5), n_harmonics=3, Omega0=2.0)
    assert not curve.success and curve.status == "runaway" and curve.n_points == 0
    assert "no balance solution at the start" in curve.message and "ran away" in curve.message


def test_failed_fixed_point_repr_names_the_status():
    fp = nv.find_fixed_point(flow(lambda a: a**2 + 1.0), [0.5, 0.0])
    assert "status='stagnated'" in repr(fp)
    assert "status" not in repr(nv.find_fixed_point(flow(lambda a: a - 1.0), [0.5, 0.0]))


def test_homoclinic_tangency_needs_no_retry_at_a_rounding_level_saddle():
    """gamma_lo is the saddle of test_fixed_point_at_rounding_level_is_accepted: before the
    rounding-level acceptance, homoclinic_tangency had to retry from shifted guesses there."""
    delta = 0.1
    gc = nv.two_well_melnikov_threshold(delta, 1.0)
    g_lo = float(np.linspace(0.3 * gc, 1.5 * gc, 25)[8])
    d = nv.Duffing(delta=delta, alpha=-1.0, beta=1.0, gamma=0.0, omega=1.0)
    r = nv.homoclinic_tangency(d, (g_lo, 1.3 * gc))
    assert r.success and r.values[0] == g_lo
    assert abs(r.relative_difference) < delta / 4          # gamma_t = gamma_c (1 + O(delta))


# ---------------------------------------------------------------------------------------
# free_harmonic_balance (frequency unknown): why an amplitude has no frequency
# ---------------------------------------------------------------------------------------
def test_free_hb_beyond_the_separatrix_reports_a_diverging_period():
    """Softening Duffing u'' + u - u^3 = 0: the separatrix is at a = 1 (the saddles at
    u = ±1); below it the balance converges, beyond it no periodic orbit exists and the
    frequency runs to 0."""
    from nvlib.free_oscillations import free_harmonic_balance
    a = np.linspace(0.5, 1.2, 15)
    hb = free_harmonic_balance(a, alpha3=-1.0)
    assert hb.status == "not_converged" and not hb.success
    st = np.array(hb.point_status)
    assert (st[a < 0.97] == "converged").all()
    assert (st[a > 1.01] == "period_diverged").all()
    assert np.isnan(hb.frequency[a > 1.01]).all()
    assert "period diverges" in hb.message and "4" in hb.message
    # the converged ones: frequency below omega0 and falling with a (softening)
    f = hb.frequency[a < 0.97]
    assert (np.diff(f) < 0).all() and f[0] < 1.0


def test_free_hb_converged_everywhere_says_so():
    from nvlib.free_oscillations import free_harmonic_balance
    hb = free_harmonic_balance([0.5, 1.0, 2.0], alpha3=1.0)
    assert hb.success and hb.point_status == ("converged",) * 3
    # the elliptic value at a = 1 (as the docstring): pi sqrt(2) / (2 K(1/4))
    assert abs(hb.frequency[1] - 1.317776065) < 1e-8


def test_free_hb_out_of_iterations_reports_max_iter():
    """One Newton step cannot converge: the status says so instead of a silent NaN."""
    from nvlib.free_oscillations import free_harmonic_balance
    hb = free_harmonic_balance(1.0, alpha3=1.0, max_iter=1)
    assert not hb.success and hb.point_status == ("max_iter",)
    assert "max_iter" in hb.message
