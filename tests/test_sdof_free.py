"""Lectures 31-32: free conservative oscillators, every method against closed forms."""
import math

import numpy as np
import pytest
from scipy.special import ellipk

import nvlib as nv


# --- exact periods ------------------------------------------------------------------------
def test_elliptic_period_closed_form_and_quadrature():
    # T = 4 K(m) / sqrt(w0^2 + alpha a^2), m = alpha a^2 / (2 (w0^2 + alpha a^2))
    for a, al, w0 in ((1.0, 1.0, 1.0), (0.7, -1.0, 1.0), (2.0, 0.3, 2.5), (1.5, -0.2, 1.2)):
        w2 = w0**2 + al * a**2
        T = 4 * ellipk(al * a**2 / (2 * w2)) / math.sqrt(w2)
        assert abs(nv.duffing_free_period(a, al, w0) - T) < 1e-13 * T
        quad = nv.ConservativeSDOF.polynomial([0.0, w0**2, 0.0, al]).period(a)
        assert abs(quad - T) < 1e-10 * T
    assert abs(nv.duffing_free_period(1.0, 1.0) - 4 * ellipk(0.25) / math.sqrt(2)) < 1e-14


def test_small_amplitude_series_both_signs():
    x = np.array([1e-3, -1e-3, 1e-2])
    w = nv.duffing_free_frequency(np.sqrt(np.abs(x)), np.sign(x))
    series = 1 + 3 * x / 8 - 21 * x**2 / 256 + 81 * x**3 / 2048
    assert np.all(np.abs(w - series) < 0.03 * np.abs(x) ** 4 + 1e-15)   # next: -6549 x^4/262144


def test_period_near_separatrix_is_logarithmic():
    esc = nv.well_escape(-1.0, omega0=2.0)
    a_s = esc.max_amplitude[1]
    assert abs(a_s - 2.0) < 1e-14
    for d in (1e-3, 1e-5, 1e-7):   # below ~1e-8 w0^2 + alpha a^2 loses digits to cancellation
        a = a_s * (1 - d)
        T = nv.duffing_free_period(a, -1.0, 2.0)
        assert abs(T - 2 * math.sqrt(2) / 2.0 * math.log(4 / d)) < 2 * d
        assert abs(esc.period_near_separatrix(a) - 2 * math.sqrt(2) / 2.0 * math.log(4 / d)) < 1e-8


# --- free harmonic balance --------------------------------------------------------------------
def test_one_term_balance_closed_forms():
    a = np.linspace(0.1, 1.0, 5)
    hb = nv.free_harmonic_balance(a, alpha3=0.7, omega0=1.3, n_harmonics=1)
    assert hb.success
    assert np.allclose(hb.frequency, np.sqrt(1.3**2 + 0.75 * 0.7 * a**2), rtol=1e-12, atol=0)
    # with a quadratic term the one-term balance keeps the mean c0:
    # w0^2 c0 + a2 (c0^2 + c1^2/2) + a3 (c0^3 + 3 c0 c1^2 / 2) = 0
    q = nv.free_harmonic_balance(0.2, alpha3=0.5, alpha2=0.8, n_harmonics=1)
    c0, c1 = q.coefficients[:, 0]
    assert abs(c0 + c1 - 0.2) < 1e-14
    assert abs(c0 + 0.8 * (c0**2 + c1**2 / 2) + 0.5 * (c0**3 + 1.5 * c0 * c1**2)) < 1e-12


def test_multi_harmonic_balance_is_the_elliptic_frequency():
    a = np.linspace(0.05, 0.95, 10)
    for al in (1.0, -1.0):
        hb = nv.free_harmonic_balance(a, alpha3=al, n_harmonics=25)
        assert hb.success
        assert np.allclose(hb.frequency, nv.duffing_free_frequency(a, al), rtol=1e-10, atol=0)
        assert np.max(np.abs(hb.mean)) < 1e-14                  # symmetric: no drift
    # the response is a cn: compare at a few times
    hb = nv.free_harmonic_balance(0.8, alpha3=1.0, n_harmonics=25)
    t = np.linspace(0.0, 5.0, 7)
    assert np.max(np.abs(hb.response(t) - nv.duffing_free_response(t, 0.8, 1.0))) < 1e-10


def test_free_balance_agrees_with_nvlib_forced_balance_residual():
    """Independent check of the AFT: nvlib's harmonic-balance residual vanishes there."""
    def rule(t, x, p):
        u, v = x
        return (v, -p.omega0**2 * u - p.alpha2 * u * u - p.alpha3 * u * u * u)

    H = 9
    sys = nv.System(rule, ("u", "v"), {"omega0": 1.2, "alpha2": 0.4, "alpha3": 0.3, "Omega": 1.0})
    hb = nv.free_harmonic_balance(0.5, alpha3=0.3, alpha2=0.4, omega0=1.2, n_harmonics=H)
    z = np.zeros(2 * H + 1)
    z[0] = hb.coefficients[0, 0]
    z[1::2] = hb.coefficients[1:, 0]
    r = nv.harmonic_balance_residual(sys, hb.frequency[0], z, H, param="Omega")
    assert np.max(np.abs(r)) < 1e-11


def test_free_balance_reports_non_convergence_beyond_the_saddle():
    hb = nv.free_harmonic_balance([0.5, 1.2], alpha3=-1.0, n_harmonics=9)
    assert not hb.success and hb.status == "not_converged"
    assert np.isfinite(hb.frequency[0]) and np.isnan(hb.frequency[1])


# --- the comparison -------------------------------------------------------------------------
def test_comparison_errors_scale_as_the_series():
    a = np.geomspace(0.01, 0.1, 6)
    cmp = nv.compare_backbones(a, alpha3=1.0, simulate=False)
    x = a**2
    assert np.allclose(cmp.frequency_of("LP1"), 1 + 3 * x / 8, rtol=1e-14)
    assert np.allclose(cmp.frequency_of("LP2"), 1 + 3 * x / 8 - 21 * x**2 / 256, rtol=1e-14)
    small = x <= 1e-3
    assert np.allclose(cmp.error("LP1")[small] / x[small] ** 2, 21 / 256, rtol=2e-3)
    assert np.allclose(cmp.error("HB1")[small] / x[small] ** 2, 3 / 256, rtol=2e-3)
    assert abs(cmp.error_exponent("LP2") - 6) < 0.02
    assert cmp.max_error("HB") < 1e-13
    assert np.array_equal(cmp.frequency_of("MS1"), cmp.frequency_of("LP1"))


def test_comparison_simulation():
    cmp = nv.compare_backbones([0.3, 0.9], alpha3=-1.0, methods=("exact", "simulation"))
    assert cmp.simulation_status == ("measured", "measured")
    assert cmp.max_error("simulation") < 1e-6


def test_quadratic_cubic_exact_by_quadrature_matches_elliptic_limit():
    # a tiny quadratic term: the exact frequency tends to the elliptic one
    w_q = nv.compare_backbones([0.6], alpha3=0.5, alpha2=1e-7, methods=("exact",)).exact[0]
    assert abs(w_q - nv.duffing_free_frequency(0.6, 0.5)) < 1e-6


# --- the well -------------------------------------------------------------------------------------
def test_well_escape_softening_duffing():
    w0, al = 1.5, -0.4
    esc = nv.well_escape(al, omega0=w0)
    us = w0 / math.sqrt(-al)
    assert np.allclose(esc.saddles, (-us, us), rtol=1e-14)
    assert abs(esc.barrier - w0**4 / (-4 * al)) < 1e-12
    assert esc.is_bounded([0.9 * us, -0.9 * us]).all() and not esc.is_bounded(1.01 * us)
    out = nv.measure_oscillation(nv.Duffing(delta=0.0, alpha=w0**2, beta=al), [1.01 * us, 0.0], 40.0)
    assert out.status == "escaped"


def test_well_escape_asymmetric():
    # u'' + u + u^2 = 0: one saddle at u = -1, barrier 1/6; on the positive side the
    # release with F(a) = 1/6 is the root of a^2/2 + a^3/3 = 1/6, a = 1/2
    esc = nv.well_escape(0.0, alpha2=1.0)
    assert esc.saddles == (-1.0,) and abs(esc.barrier - 1 / 6) < 1e-15
    assert abs(esc.max_amplitude[0] + 1.0) < 1e-15 and abs(esc.max_amplitude[1] - 0.5) < 1e-14
    mean, h2 = esc.drift(0.1)
    assert abs(mean + 0.005) < 1e-15 and abs(h2 - 0.01 / 6) < 1e-15
    hard = nv.well_escape(1.0)                                       # no saddle at all
    assert hard.saddles == () and hard.barrier == math.inf


# --- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("call, name", [
    (lambda: nv.duffing_free_period(0.5, 1.0, omega0=-1.0), "omega0"),
    (lambda: nv.duffing_free_period(1.2, -1.0), "amplitude"),
    (lambda: nv.duffing_free_period(np.nan, 1.0), "amplitude"),
    (lambda: nv.compare_backbones([], alpha3=1.0), "amplitude"),
    (lambda: nv.compare_backbones([0.5, np.nan], alpha3=1.0), "amplitude"),
    (lambda: nv.compare_backbones([0.5], alpha3=np.nan), "alpha3"),
    (lambda: nv.compare_backbones([0.5], alpha3=1.0, omega0=-2.0), "omega0"),
    (lambda: nv.compare_backbones([1.1], alpha3=-1.0), "amplitude"),
    (lambda: nv.compare_backbones([0.6], alpha3=0.0, alpha2=1.0), "amplitude"),
    (lambda: nv.compare_backbones([0.0], alpha3=1.0), "amplitude"),
    (lambda: nv.compare_backbones([0.5], alpha3=1.0, methods=("exact", "LP7")), "methods"),
    (lambda: nv.free_harmonic_balance([], alpha3=1.0), "amplitude"),
    (lambda: nv.free_harmonic_balance(0.5, alpha3=1.0, n_harmonics=0), "n_harmonics"),
    (lambda: nv.free_harmonic_balance(0.5, alpha3=1.0, n_harmonics=4, n_time=10), "n_time"),
    (lambda: nv.well_escape(-1.0, omega0=0.0), "omega0"),
    (lambda: nv.well_escape(-1.0).period_near_separatrix(1.0), "amplitude"),
    (lambda: nv.well_escape(0.0, alpha2=1.0).period_near_separatrix(0.1), "alpha3"),
])
def test_bad_input_names_the_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_comparison_queries_name_their_argument():
    cmp = nv.compare_backbones([0.1, 0.2], alpha3=1.0, methods=("exact", "LP1"))
    with pytest.raises(ValueError, match="method"):
        cmp.error("HB")
    with pytest.raises(ValueError, match="a_max"):
        cmp.max_error("LP1", a_max=0.01)
    assert "alpha3=1" in repr(cmp)


# --- lecture 32: quadratic and cubic ------------------------------------------------------
def test_quadratic_cubic_exact_frequency_matches_the_second_order_formula():
    # omega = omega0 + (9 alpha3 omega0^2 - 10 alpha2^2) a^2 / (24 omega0^3) + c3 a^3,
    # c3 = 2 alpha2 kappa / (3 omega0^2) (energy argument); symmetric average removes a^3
    a = 0.01
    for w0, a2, a3 in ((1.0, 0.5, 0.0), (2.0, 1.0, 0.6), (1.0, -0.4, -0.3)):
        w = nv.compare_backbones([a, -a], alpha3=a3, alpha2=a2, omega0=w0, methods=("exact",)).exact
        kappa = (9 * a3 * w0**2 - 10 * a2**2) / (24 * w0**3)
        assert abs((w.mean() - w0) / a**2 - kappa) < 1e-4 * max(abs(kappa), 0.1)
        assert abs((w[0] - w[1]) / (2 * a**3) - 2 * a2 * kappa / (3 * w0**2)) < 2e-3 * max(abs(kappa), 0.1)


def test_quadratic_cubic_perturbation_orders():
    a = np.geomspace(0.02, 0.1, 5)
    cmp = nv.compare_backbones(a, alpha3=-0.1, alpha2=0.5,
                               methods=("exact", "LP2", "LP3", "MS2", "HB1", "HB2", "HB"))
    kappa = (9 * -0.1 - 10 * 0.25) / 24
    assert np.allclose(cmp.frequency_of("LP2"), 1 + kappa * a**2, rtol=1e-14)
    assert abs(cmp.error_exponent("LP2") - 3) < 0.1
    assert abs(cmp.error_exponent("HB1") - 2) < 0.1
    for m in ("LP3", "MS2", "HB2"):
        assert abs(cmp.error_exponent(m) - 4) < 0.1
    assert cmp.max_error("HB") < 1e-10


def test_combination_residual_is_fourth_order():
    a2 = 0.6
    a = np.array([0.015, 0.02])
    cmp = nv.compare_backbones(a, alpha3=10 * a2**2 / 9, alpha2=a2, methods=("exact", "LP2"))
    assert np.all(cmp.frequency_of("LP2") == 1.0)
    assert np.allclose((cmp.exact - 1) / a**4, 35 / 54 * a2**4, rtol=0.03)


def test_simulated_drift_and_harmonics():
    a2, a3 = 0.5, -0.1
    amps = np.array([-0.3, 0.05, 0.3])
    rec = nv.free_oscillation_harmonics(amps, alpha3=a3, alpha2=a2)
    hb = nv.free_harmonic_balance(amps, alpha3=a3, alpha2=a2, n_harmonics=21)
    assert rec.success
    assert np.allclose(rec.mean, hb.mean, atol=1e-9, rtol=0)
    assert np.allclose(rec.harmonics[:3], np.abs(hb.coefficients[:3]), atol=1e-9, rtol=0)
    assert np.max(np.abs(rec.averaged_equation())) < 1e-9
    mean, h2 = nv.well_escape(a3, a2).drift(0.05)
    assert abs(rec.mean[1] / mean - 1) < 0.03 and abs(rec.harmonics[2][1] / h2 - 1) < 0.03


@pytest.mark.parametrize("kwargs, name", [
    (dict(n_periods=0), "n_periods"),
    (dict(steps_per_period=3), "steps_per_period"),
    (dict(steps_per_period=8, n_harmonics=4), "steps_per_period"),
    (dict(n_harmonics=0), "n_harmonics"),
])
def test_harmonics_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        nv.free_oscillation_harmonics([0.1], alpha3=0.0, alpha2=1.0, **kwargs)


def test_harmonics_refuse_an_amplitude_outside_the_well():
    with pytest.raises(ValueError, match="amplitude"):
        nv.free_oscillation_harmonics([0.6], alpha3=0.0, alpha2=1.0)
