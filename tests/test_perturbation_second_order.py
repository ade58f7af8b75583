"""Second-order multiple scales with reconstitution (lecture 3.12, Rahman & Burton 1989):
consistency with Lindstedt-Poincare, generalized averaging and exact linear results,
accuracy against simulation, and the < 5 s budget of the issue."""
import math
import time

import numpy as np
import sympy as sp

import nvlib as nv
from nvlib.perturbation import (Oscillator, a, averaging, beta, eps, lindstedt_poincare,
                                multiple_scales, normal_form, t)

R = sp.Rational
W0, AL, MU, F = sp.symbols("omega0 alpha mu f", positive=True)


def same(x, y):
    return sp.simplify(sp.expand(x - y)) == 0


def test_free_duffing_second_order_reproduces_lindstedt_poincare():
    """MMS uses the first-harmonic amplitude: omega = omega0 + 3 eps alpha a^2/(8 omega0)
    - 15 eps^2 alpha^2 a^4/(256 omega0^3); re-expressed with the initial displacement
    u(0) = a + eps alpha a^3/(32 omega0^2) it is LP's -21/256 (Nayfeh 1981, secs. 4.1, 6.1)."""
    osc = Oscillator.duffing(omega0=W0, alpha=AL)
    ms = multiple_scales(osc, 2)
    assert ms.a_dot == 0
    assert same(ms.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0)
                - R(15, 256) * eps**2 * AL**2 * a**4 / W0**3)
    assert same(ms.corrections[1], AL * a**3 / (32 * W0**2) * sp.cos(3 * (W0 * t + beta)))
    lp = lindstedt_poincare(osc, 2)
    assert same(ms.frequency_initial_amplitude(), lp.frequency)
    assert same(lp.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0)
                - R(21, 256) * eps**2 * AL**2 * a**4 / W0**3)
    # generalized averaging and the normal form agree (through the same amplitude map)
    kbm = averaging(osc, 2)
    assert same(kbm.frequency, ms.frequency)
    assert same(normal_form(osc, 2).frequency_initial_amplitude(), lp.frequency)


def test_second_order_equals_generalized_averaging_for_autonomous_oscillators():
    for osc in (Oscillator.duffing(omega0=W0, alpha=AL, mu=MU), Oscillator.van_der_pol(W0),
                Oscillator.rayleigh(W0)):
        ms, kbm = multiple_scales(osc, 2), averaging(osc, 2)
        assert same(ms.a_dot, kbm.a_dot) and same(ms.phase_dot, kbm.phase_dot)


def test_linear_damped_oscillator_is_exact_to_second_order():
    """u'' + 2 eps mu u' + omega0^2 u = 0: a = a0 exp(-eps mu t) exactly, and
    omega = sqrt(omega0^2 - eps^2 mu^2) = omega0 - eps^2 mu^2/(2 omega0) + O(eps^4)."""
    ms = multiple_scales(Oscillator.duffing(omega0=W0, alpha=0, mu=MU), 2)
    assert same(ms.a_dot, -eps * MU * a)
    exact = sp.series(sp.sqrt(W0**2 - eps**2 * MU**2), eps, 0, 3).removeO()
    assert same(ms.frequency, exact)


def test_van_der_pol_frequency_on_the_limit_cycle():
    ms = multiple_scales(Oscillator.van_der_pol(omega0=1), 2)
    assert ms.slow_flow.limit_cycle_amplitudes == (2,)
    assert same(ms.frequency.subs(a, 2), 1 - eps**2 / 16)


def test_forced_linear_oscillator_amplitude_error_is_second_order():
    """alpha = 0: the exact steady amplitude eps f / sqrt((omega0^2 - Omega^2)^2 + (2 eps mu
    Omega)^2) is reproduced with an O(eps) error at first order, O(eps^2) at second."""
    osc = Oscillator.duffing(omega0=1, alpha=0, mu=MU, f=F)
    ms1, ms2 = multiple_scales(osc, 1, "primary"), multiple_scales(osc, 2, "primary")
    errs = {1: [], 2: []}
    for e in (0.1, 0.05):
        P = dict(eps=e, mu=0.5, f=1.0)
        for s in (-1.0, 0.3, 1.5):
            W = 1 + e * s
            exact = e / math.hypot(1 - W**2, e * W)
            for k, ms in ((1, ms1), (2, ms2)):
                (st,) = [x for x in ms.slow_flow.fixed_points(
                    s, amplitudes=np.linspace(1e-3, 2, 400), **P) if x.amplitude > 0]
                errs[k].append(abs(st.amplitude / exact - 1))
    e1, e2 = np.array(errs[1]).reshape(2, 3), np.array(errs[2]).reshape(2, 3)
    assert np.all(e2 < 0.1 * e1)
    assert 1.7 < e1[0].max() / e1[1].max() < 2.3         # O(eps)
    assert e2[0].max() / e2[1].max() > 3.0                # O(eps^2)


def test_primary_resonance_second_order_is_closer_to_simulation():
    """u'' + 2 eps mu u' + u + eps alpha u^3 = eps f cos Omega t at eps = 0.1: fundamental
    amplitude of the simulated steady state against MMS at orders 1 and 2."""
    osc = Oscillator.duffing(omega0=1, alpha=AL, mu=MU, f=F)
    ms1, ms2 = multiple_scales(osc, 1, "primary"), multiple_scales(osc, 2, "primary")
    P = dict(eps=0.1, mu=0.5, alpha=1.0, f=1.0)
    rc1, rc2 = ms1.slow_flow.response_curve(**P), ms2.slow_flow.response_curve(**P)
    for W in (1.05, 1.1):
        sys = Oscillator.duffing(omega0=1, alpha=1, mu=0.5, f=1, Omega=W).to_system(eps=0.1)
        T = 2 * math.pi / W
        tt = np.linspace(50 * T, 60 * T, 2001)[:-1]
        x = nv.simulate(sys, [0.0, 0.0], (0, 60 * T), t_eval=tt)["u"]
        fund = math.hypot(2 * np.mean(x * np.cos(W * tt)), 2 * np.mean(x * np.sin(W * tt)))
        (a1,), (a2,) = rc1.amplitudes_at(W), rc2.amplitudes_at(W)
        assert abs(a2 / fund - 1) < 0.02
        assert abs(a2 / fund - 1) < 0.25 * abs(a1 / fund - 1)


def test_second_order_duffing_derivation_takes_less_than_five_seconds():
    from nvlib.perturbation.multiple_scales import _mms
    from nvlib.perturbation.oscillator import _structure
    _mms.cache_clear()
    _structure.cache_clear()
    t0 = time.perf_counter()
    ms = multiple_scales(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F), 2, "primary")
    free = multiple_scales(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU), 2)
    elapsed = time.perf_counter() - t0
    print(f"second-order Duffing (primary resonance + free damped): {elapsed:.2f} s")
    assert elapsed < 5.0
    assert ms.order == 2 and free.order == 2
    # second-order terms are present in the reconstituted equations
    assert ms.a_dot.coeff(eps, 2) != 0 and free.phase_dot.coeff(eps, 2) != 0


def test_second_order_parametric_and_superharmonic_run():
    """The machinery is not specific to the primary resonance."""
    par = multiple_scales(Oscillator.mathieu(omega0=1, f=F, mu=MU, alpha=AL), 2, "parametric")
    assert par.a_dot.coeff(eps, 2) != 0
    hard = Oscillator.duffing(omega0=1, alpha=AL, mu=MU, f=F, forcing_order=0)
    sup = multiple_scales(hard, 2, "superharmonic")
    assert sup.phase_dot.coeff(eps, 2) != 0
