"""Normal forms (lecture 3.9): near-identity transformations of oscillators and the Hopf normal
form with its first Lyapunov coefficient (Guckenheimer & Holmes 1983, Eq. 3.4.11), checked on
the normal form itself, on Lienard/van der Pol (against averaging and simulation) and on the
Brusselator (against simulation)."""
import math

import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import (Oscillator, a, averaging, eps, normal_form, normal_form_hopf,
                                u)
from nvlib.perturbation.normal_forms import eta, etab, mu
import warnings
import matplotlib.pyplot as plt
from nvlib.perturbation import normal_form_hopf

R = sp.Rational
W0, AL, MU = sp.symbols("omega0 alpha mu_d", positive=True)
x, y, m = sp.symbols("x y m", real=True)


def same(p, q):
    return sp.simplify(sp.expand(p - q)) == 0


def limit_cycle_amplitude(rule, x0, t_end, params=None):
    sys = nv.System(rule, states=("x", "y"), params=params or {})
    traj = nv.simulate(sys, x0, (0, t_end), t_eval=np.linspace(0.9 * t_end, t_end, 20001),
                       rtol=1e-10, atol=1e-12)
    return 0.5 * (traj.x[0].max() - traj.x[0].min())


# -- oscillator normal forms ---------------------------------------------------------------
def test_duffing_normal_form_keeps_only_the_resonant_term():
    nf = normal_form(Oscillator.duffing(omega0=W0, alpha=AL), 1)
    assert same(nf.normal_form, sp.I * W0 * eta + 3 * sp.I * eps * AL / (2 * W0) * eta**2 * etab)
    assert same(nf.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0))
    # the non-resonant eta^3 term is removed by h = alpha/(4 omega0^2) eta^3
    h1 = sp.expand(nf.transformation).coeff(eps, 1)
    assert same(h1.coeff(eta, 3), AL / (4 * W0**2))
    assert h1.coeff(eta, 2).coeff(etab, 1) == 0          # resonant: not in h


def test_second_order_normal_form_and_its_amplitude():
    """In the normal-form amplitude omega2 = -51/256 alpha^2 a^4/omega0^3; the transformation
    adds first harmonics, and re-expressed with u(0) it is Lindstedt-Poincare's -21/256."""
    nf = normal_form(Oscillator.duffing(omega0=W0, alpha=AL), 2)
    assert same(nf.frequency.coeff(eps, 2), -R(51, 256) * AL**2 * a**4 / W0**3)
    assert same(nf.frequency_initial_amplitude(),
                W0 + 3 * eps * AL * a**2 / (8 * W0) - R(21, 256) * eps**2 * AL**2 * a**4 / W0**3)


def test_damping_and_self_excitation_are_resonant_terms():
    nf = normal_form(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU), 1)
    assert same(nf.a_dot, -eps * MU * a)
    vdp = normal_form(Oscillator.van_der_pol(omega0=1), 2)
    assert same(vdp.a_dot.coeff(eps, 1), a / 2 - a**3 / 8)
    # on the limit cycle a = 2 the frequency is 1 - eps^2/16, as by averaging
    assert same(vdp.frequency.subs(a, 2), 1 - eps**2 / 16)


# -- Hopf normal form ----------------------------------------------------------------------
def test_first_lyapunov_coefficient_of_the_hopf_normal_form():
    """x' = mu x - y + A r^2 x - B r^2 y, y' = x + mu y + A r^2 y + B r^2 x is its own normal
    form: a = A, b = B, d = 1, c = 0, omega = 1."""
    A, B = sp.symbols("A B", real=True)
    r2 = x**2 + y**2
    hopf = normal_form_hopf((m * x - y + A * r2 * x - B * r2 * y,
                             x + m * y + A * r2 * y + B * r2 * x), (x, y), param=m)
    assert hopf.critical_value == 0 and hopf.omega == 1
    assert hopf.a == A and hopf.b == B and hopf.d == 1 and hopf.c == 0
    assert hopf.l1 == A and hopf.criticality == "undetermined"
    sup = normal_form_hopf((m * x - y - r2 * x, x + m * y - r2 * y), (x, y), param=m)
    assert sup.a == -1 and sup.criticality == "supercritical"
    assert same(sup.limit_cycle_amplitude, sp.sqrt(mu))


def test_lienard_van_der_pol_hopf_agrees_with_averaging_and_simulation():
    """x'' - (m - x^2) x' + x = 0: a = -1/8, d = 1/2 (supercritical), so r = 2 sqrt(m)."""
    hopf = normal_form_hopf((y, -x + (m - x**2) * y), (x, y), param=m)
    assert (hopf.a, hopf.d, hopf.omega, hopf.criticality) == (-R(1, 8), R(1, 2), 1,
                                                              "supercritical")
    assert same(hopf.limit_cycle_amplitude, 2 * sp.sqrt(mu))
    # averaging of u'' + u = m u' - u^2 u' gives r' = (m/2) r - r^3/8 = (d mu + a r^2) r
    osc = Oscillator.from_expression(-u + eps * (m * sp.Symbol("v", real=True)
                                                 - u**2 * sp.Symbol("v", real=True)),
                                     v=sp.Symbol("v", real=True))
    av = averaging(osc)
    assert same(av.a_dot.subs(eps, 1), (hopf.d * m + hopf.a * a**2) * a)
    mval = 0.04

    def rule(t, s, p):
        x_, y_ = s
        return (y_, -x_ + (mval - x_ * x_) * y_)
    num = limit_cycle_amplitude(rule, [0.3, 0.0], 600.0)
    assert num == pytest.approx(2 * math.sqrt(mval), rel=0.02)


def test_subcritical_example():
    hopf = normal_form_hopf((y, -x + (m + x**2) * y), (x, y), param=m)
    assert hopf.a == R(1, 8) and hopf.criticality == "subcritical"


def test_brusselator_hopf_point_and_limit_cycle():
    """x' = A - (B + 1) x + x^2 y, y' = B x - x^2 y: Hopf at B = 1 + A^2, omega = A;
    a = -(A^2 + 2)/(8 A^2) < 0 (supercritical, in coordinates with xi = x - A); the cycle
    amplitude sqrt(-d (B - Bc)/a) is checked by simulation at A = 1."""
    A, B = sp.symbols("A B", positive=True)
    hopf = normal_form_hopf((A - (B + 1) * x + x**2 * y, B * x - x**2 * y), (x, y), param=B,
                            equilibrium=(A, B / A))
    assert same(hopf.critical_value, 1 + A**2) and same(hopf.omega, A)
    assert same(hopf.a, -(A**2 + 2) / (8 * A**2)) and hopf.criticality == "supercritical"
    assert hopf.d == R(1, 2)
    dB = 0.02
    r_pred = math.sqrt(-0.5 * dB / float(hopf.a.subs(A, 1)))

    def rule(t, s, p):
        x_, y_ = s
        return (1 - (2 + dB + 1) * x_ + x_ * x_ * y_, (2 + dB) * x_ - x_ * x_ * y_)
    num = limit_cycle_amplitude(rule, [1.0 + r_pred, 2.0], 1500.0)
    assert num == pytest.approx(r_pred, rel=0.05)


@pytest.mark.parametrize("rhs, kw, word", [
    ((x + y, x - y), {}, "det J"),                            # a saddle (tr J = 0)
    ((-x - y, x - y), {}, "tr J"),                            # a stable focus
    ((y, -x), {"equilibrium": (1, 0)}, "equilibrium"),
    ((y, x), {}, "det J"),                                    # centre-less, det < 0
    ((m * x + y, -x + m * y - x**2), {"param": m, "critical_value": 1}, "tr J"),
])
def test_not_a_hopf_point_raises(rhs, kw, word):
    with pytest.raises(ValueError, match=word):
        normal_form_hopf(rhs, (x, y), **kw)


def test_hopf_result_plots_a_bifurcation_diagram():
    hopf = normal_form_hopf((y, -x + (m - x**2) * y), (x, y), param=m)
    lines = hopf.plot((-0.1, 0.1))
    styles = [ln.get_linestyle() for ln in lines]
    assert "-" in styles and "--" in styles                  # stable / unstable equilibrium
    assert "supercritical" in repr(hopf) and hopf._repr_latex_().startswith("$$")


# --------------------------------------------------------------------------------------
# Lecture 19 additions: HopfNormalForm.plot with parameters that appear only in the cubic
# coefficient, and the degenerate case a = 0 (checked against the closed-form branch
# r = sqrt(-d mu / a) of x'' - (mu + c x^2) x' + x = 0: d = 1/2, a = c/8).
# --------------------------------------------------------------------------------------
x, y, m, c = sp.symbols("x y m c", real=True)


HOPF = normal_form_hopf((y, -x + (m + c * x**2) * y), (x, y), param=m)


def test_closed_form_coefficients():
    assert HOPF.d == sp.Rational(1, 2) and sp.simplify(HOPF.a - c / 8) == 0


@pytest.mark.parametrize("cval", [-2.0, -0.5, 0.5, 1.5])
def test_plot_accepts_a_parameter_of_a_only_and_draws_the_closed_form(cval):
    fig, ax = plt.subplots()
    lines = HOPF.plot((-0.2, 0.2), ax=ax, c=cval)
    cycle = [ln for ln in lines if ln.get_label() == "limit cycle"]
    assert len(cycle) == 1
    mu_, r_ = cycle[0].get_xdata(), cycle[0].get_ydata()
    assert np.all(np.sign(mu_) * np.sign(cval) <= 0)                  # the side -d mu / a > 0
    assert np.allclose(r_, 2 * np.sqrt(-mu_ / cval), rtol=1e-12, atol=1e-14)
    assert cycle[0].get_linestyle() == ("-" if cval < 0 else "--")    # stable solid, unstable dashed
    plt.close(fig)


def test_plot_degenerate_cubic_coefficient_draws_only_the_equilibrium():
    fig, ax = plt.subplots()
    with warnings.catch_warnings():
        warnings.simplefilter("error")                               # no division warnings
        lines = HOPF.plot((-0.2, 0.2), ax=ax, c=0.0)
    assert [ln.get_label() for ln in lines if not ln.get_label().startswith("_")] == ["equilibrium"]
    plt.close(fig)


def test_plot_still_rejects_unknown_and_missing_parameters():
    with pytest.raises(ValueError, match="Unknown parameter"):
        HOPF.plot((-0.1, 0.1), c=1.0, q=2.0)
    with pytest.raises(ValueError, match="needs values"):
        HOPF.plot((-0.1, 0.1))
