"""Intrinsic multiple-scale harmonic balance (lecture 3.11, Huseyin & Lin 1991): the van der
Pol limit cycle (amplitude 2, frequency 1 - eps^2/16, its third harmonic), Rayleigh's
equation, a conservative Duffing backbone, the Hopf coefficients against the normal form
(Guckenheimer-Holmes / Kuznetsov), the scaling of x'' - (mu - x^2) x' + x = 0 to van der
Pol, shooting checks and the input checks."""
import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import (Oscillator, a, eps, intrinsic_harmonic_balance,
                                normal_form_hopf, theta, u, v)

X, Y, M = sp.symbols("x y m", real=True)


def same(e1, e2):
    return sp.simplify(sp.expand(e1 - e2)) == 0


def test_van_der_pol_second_order():
    r = intrinsic_harmonic_balance(Oscillator.van_der_pol(omega0=1), 2)
    assert same(r.a_dot, eps * a / 2 * (1 - a**2 / 4))
    assert r.amplitude == (2,)
    assert same(r.limit_cycle_frequency[0], 1 - eps**2 / 16)
    # omega(a) of generalized averaging (KBM, 2nd order)
    assert same(r.frequency, 1 - eps**2 * (sp.Rational(1, 8) - a**2 / 8
                                           + 7 * a**4 / 256))
    # first harmonic is a cos(theta) exactly; O(eps) third harmonic -a^3/32 sin(3 theta)
    assert r.harmonics[1] == (a, 0)
    assert same(r.harmonics[3][1].coeff(eps, 1), -a**3 / 32)
    assert 2 not in r.harmonics and 0 not in r.harmonics       # odd symmetry
    assert same(r.solution[1].subs(eps, 0), -a * sp.sin(theta))     # v = -omega0 a sin
    assert "limit cycle a = 2" in repr(r)


def test_van_der_pol_third_order_amplitude_matches_shooting():
    r = intrinsic_harmonic_balance(Oscillator.van_der_pol(omega0=1), 3)
    assert same(r.amplitude[0], 2 + eps**2 / 64)
    assert same(r.limit_cycle_frequency[0], 1 - eps**2 / 16)
    for e in (0.1, 0.2):
        s = nv.VanDerPol(eps=e)
        orb = nv.shoot(s, [2.0, 0.0], period_guess=2 * np.pi, phase_index=1)
        assert orb.success and orb.stable
        n = 256
        tr = nv.simulate(s, orb.x0, orb.period, rtol=1e-11,
                         t_eval=np.linspace(0, orb.period, n, endpoint=False))
        a1 = abs(np.fft.rfft(tr.x[0])[1]) * 2 / n
        assert abs(a1 - r.amplitude_numeric(eps=e)) < 2e-3 * e**4
        w = 2 * np.pi / orb.period
        assert abs(w - r.limit_cycle_frequency_numeric(eps=e)) < 1e-2 * e**4


def test_rayleigh_amplitude_and_frequency():
    w0 = sp.Symbol("omega0", positive=True)
    r = intrinsic_harmonic_balance(Oscillator.rayleigh(omega0=w0), 2)
    (amp,) = r.amplitude
    assert same(amp, 2 / (sp.sqrt(3) * w0))
    # Rayleigh -> van der Pol by differentiation: omega = omega0 - eps^2/(16 omega0)
    assert same(r.limit_cycle_frequency[0], w0 - eps**2 / (16 * w0))


def test_conservative_duffing_backbone():
    w0, al = sp.Rational(3, 2), sp.Rational(1, 2)
    r = intrinsic_harmonic_balance(Oscillator.from_expression(-w0**2 * u - eps * al * u**3), 1)
    assert r.a_dot == 0 and r.amplitude == ()
    assert same(r.frequency, w0 + 3 * eps * al * a**2 / (8 * w0))


GENERIC = (M * X - Y + X**2 - X * Y + 2 * Y**2 - X**3,
           X + M * Y + X * Y - Y**3 + X**2 * Y)


def test_hopf_coefficients_agree_with_normal_form():
    r = intrinsic_harmonic_balance(GENERIC, 2, states=(X, Y), param=M)
    nf = normal_form_hopf(GENERIC, (X, Y), param=M)
    h = r.hopf_coefficients
    assert same(h["c3"], nf.a) and same(h["c1"], nf.d)
    assert same(h["b"], nf.b) and same(h["c"], nf.c)
    assert r.critical_value == 0 and r.omega0 == 1
    assert same(r.a_dot, h["c1"] * M * a + h["c3"] * a**3)
    (amp,) = r.amplitude
    assert same(amp**2, -nf.d * M / nf.a)


def test_hopf_with_moving_equilibrium_brusselator():
    B = sp.Symbol("B", real=True)
    bru = (1 - (B + 1) * X + X**2 * Y, B * X - X**2 * Y)
    r = intrinsic_harmonic_balance(bru, 2, states=(X, Y), param=B, equilibrium=(1, B))
    nf = normal_form_hopf(bru, (X, Y), param=B, equilibrium=(1, B))
    assert r.critical_value == 2 and nf.critical_value == 2
    assert same(r.hopf_coefficients["c3"], nf.a)
    assert same(r.hopf_coefficients["c1"], nf.d)
    assert same(r.hopf_coefficients["b"], nf.b)


def test_hopf_van_der_pol_scaling():
    """x = sqrt(m) X, t unchanged: X'' - m (1 - X^2) X' + X = 0, van der Pol with eps = m."""
    sysm = (Y, -X + (M - X**2) * Y)
    r2 = intrinsic_harmonic_balance(sysm, 2, states=(X, Y), param=M)
    assert same(r2.a_dot, M * a / 2 - a**3 / 8)
    assert same(r2.amplitude[0], 2 * sp.sqrt(M))
    assert r2.hopf_coefficients == {"c1": sp.Rational(1, 2), "c3": -sp.Rational(1, 8),
                                    "c": 0, "b": 0}
    r4 = intrinsic_harmonic_balance(sysm, 4, states=(X, Y), param=M)
    assert same(r4.limit_cycle_frequency[0], 1 - M**2 / 16)
    # the orbit: first state a cos(theta) + ..., second (velocity) -a sin(theta) + ...
    wf = r4.waveform(np.array([0.0, np.pi / 2]), 0.3, m=0.02)
    assert wf.shape == (2, 2)
    assert abs(wf[1, 1] + 0.3) < 0.3 * 0.05


def test_plot_branches_stable_solid_unstable_dashed():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    r = intrinsic_harmonic_balance(Oscillator.van_der_pol(omega0=1), 2)
    fig, ax = plt.subplots()
    lines = r.plot((-0.5, 0.5), ax=ax)
    styles = {(ln.get_label(), ln.get_linestyle()) for ln in lines}
    assert any(ls == "-" for _, ls in styles) and any(ls == "--" for _, ls in styles)
    # subcritical Hopf: limit cycle for mu < 0, unstable
    sub = intrinsic_harmonic_balance((Y, -X + (M + X**2) * Y), 2, states=(X, Y), param=M)
    assert same(sub.amplitude[0], 2 * sp.sqrt(-M))
    ax.clear()
    lines = sub.plot((-0.2, 0.2), ax=ax)
    cyc = [ln for ln in lines if np.nanmax(ln.get_ydata()) > 0]
    assert cyc and all(ln.get_linestyle() == "--" for ln in cyc)
    assert np.all(np.concatenate([ln.get_xdata() for ln in cyc]) <= 0)
    # supercritical: the whole cycle branch is solid, from the bifurcation point on
    sup = intrinsic_harmonic_balance((Y, -X + (M - X**2) * Y), 2, states=(X, Y), param=M)
    ax.clear()
    lines = sup.plot((-0.2, 0.2), ax=ax)
    cyc = [ln for ln in lines if np.nanmax(ln.get_ydata()) > 0]
    assert cyc and all(ln.get_linestyle() == "-" for ln in cyc)
    assert min(np.min(ln.get_xdata()) for ln in cyc) == pytest.approx(0.0, abs=1e-12)
    plt.close(fig)


@pytest.mark.parametrize("kwargs, name", [
    (dict(system=Oscillator.van_der_pol(omega0=1), order=0), "order"),
    (dict(system=Oscillator.van_der_pol(omega0=1), order=4), "order"),
    (dict(system=Oscillator.duffing(omega0=1, alpha=1, f=1, Omega=1)), "system"),
    (dict(system=Oscillator.from_expression(-u + eps * sp.sin(u))), "system"),
    (dict(system=(Y, -X)), "states"),
    (dict(system=(Y, -X + M * Y), states=(X, Y)), "param"),
    (dict(system=(Y, -X + M * Y), states=(X, Y), param=M, order=1), "order"),
    (dict(system=(Y, -X + M * Y, X), states=(X, Y), param=M), "system"),
    (dict(system=(Y + 1, -X + M * Y), states=(X, Y), param=M), "equilibrium"),
    (dict(system=(Y, X + M * Y), states=(X, Y), param=M), "system"),
    (dict(system=(Y, -X + M * Y), states=(X, Y), param=M, critical_value=1),
     "critical_value"),
    (dict(system="not a system"), "system"),
])
def test_bad_input_names_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        intrinsic_harmonic_balance(**kwargs)


def test_bad_branch_and_range():
    r = intrinsic_harmonic_balance(Oscillator.van_der_pol(omega0=1), 1)
    with pytest.raises(ValueError, match="`branch`"):
        r.amplitude_numeric(3, eps=0.1)
    with pytest.raises(ValueError, match="`param_range`"):
        r.plot([np.nan, 1.0])
