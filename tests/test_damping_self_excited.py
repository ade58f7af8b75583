"""Lecture 34: relaxation period and the Froude pendulum, against asymptotics and closed forms."""
import math

import numpy as np
import pytest

import nvlib as nv


def test_airy_constant_is_the_first_zero_of_ai():
    from scipy.special import ai_zeros, airy
    assert nv.AIRY_ALPHA == pytest.approx(-ai_zeros(1)[0][0], abs=1e-13)
    assert abs(airy(-nv.AIRY_ALPHA)[0]) < 1e-12


def test_van_der_pol_period_published_and_relaxation_asymptotics():
    t1 = nv.shoot(nv.VanDerPol(eps=1.0), [2.0, 0.0], period_guess=6.66, phase_index=1)
    assert t1.period == pytest.approx(6.6632868593, abs=1e-8)
    eps = np.array([10.0, 20.0])
    T = []
    for e in eps:
        orb = nv.shoot(nv.VanDerPol(eps=e), [2.0, 0.0], period_guess=nv.relaxation_period(e),
                       phase_index=1)
        osc = nv.measure_oscillation(nv.VanDerPol(eps=e), [2.0, 0.0], 2.6 * orb.period,
                                     t_transient=0.5 * orb.period, method="LSODA", rtol=1e-10)
        assert orb.success and osc.period == pytest.approx(orb.period, rel=1e-7)
        T.append(orb.period)
    err2 = np.array(T) - nv.relaxation_period(eps, terms=2)
    err3 = np.array(T) - nv.relaxation_period(eps, terms=3)
    # the neglected -(2/3) ln(eps)/eps + O(1/eps) bounds the two-term error; it shrinks
    assert np.all(np.abs(err2) < (2 / 3) * np.log(eps) / eps + 2 / eps)
    assert abs(err2[1]) < abs(err2[0]) and np.all(np.abs(err3) < 2 / eps)
    assert nv.relaxation_period(1e6, terms=1) == pytest.approx((3 - 2 * math.log(2)) * 1e6)


def test_relaxation_period_bad_input():
    with pytest.raises(ValueError, match="eps"):
        nv.relaxation_period(-1.0)
    with pytest.raises(ValueError, match="terms"):
        nv.relaxation_period(10.0, terms=4)


def test_froude_amplitude_small_swings_and_energy_balance():
    # small swings: the energy balance reduces to averaging, 3 pi / (8 gamma omega0)
    big = 40.0
    assert nv.froude_amplitude(big) == pytest.approx(3 * math.pi / (8 * big), rel=1e-3)
    assert nv.froude_amplitude(2.0, omega0=2.0, method="averaging") == pytest.approx(3 * math.pi / 32)
    # the balance itself: closed forms of the two cycle integrals checked by quadrature
    from scipy.integrate import quad
    a = nv.froude_amplitude(0.8)
    w = lambda th: math.sqrt(max(2 * (math.cos(th) - math.cos(a)), 0.0))
    i2 = 4 * quad(w, 0, a)[0]                            # oint theta'^2 dt
    i3 = 4 * quad(lambda th: w(th) ** 2, 0, a)[0]        # oint |theta'|^3 dt
    assert i2 == pytest.approx(0.8 * i3, rel=1e-6)
    # simulation at small eps agrees with the energy balance, not with averaging
    osc = nv.measure_oscillation(nv.FroudePendulum(eps=0.05, gamma=0.8), [1.6, 0.0], 200.0,
                                 t_transient=150.0)
    assert osc.amplitude == pytest.approx(a, rel=2e-3)
    assert abs(osc.amplitude - nv.froude_amplitude(0.8, method="averaging")) > 0.2


def test_froude_amplitude_bad_input():
    with pytest.raises(ValueError, match="gamma"):
        nv.froude_amplitude(0.6)                       # below 2/pi: over the top
    with pytest.raises(ValueError, match="gamma"):
        nv.froude_amplitude(-1.0)
    with pytest.raises(ValueError, match="method"):
        nv.froude_amplitude(1.0, method="exact")
    with pytest.raises(ValueError, match="gamma"):
        nv.FroudePendulum(gamma=-1.0)


def test_van_der_pol_and_rayleigh_cycle_amplitudes_by_averaging():
    eps = 0.05
    osc = nv.measure_oscillation(nv.VanDerPol(eps=eps), [0.5, 0.0], 300.0, t_transient=250.0)
    assert osc.amplitude == pytest.approx(2.0, abs=eps / 5)
    osc = nv.measure_oscillation(nv.Rayleigh(eps=eps), [0.5, 0.0], 300.0, t_transient=250.0)
    assert osc.amplitude == pytest.approx(2 / math.sqrt(3), abs=eps / 5)
