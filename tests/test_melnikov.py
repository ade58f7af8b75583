"""Melnikov's method (nvlib.melnikov) against closed forms, and bad input."""
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib.melnikov import (manifold_splitting, melnikov, two_well_homoclinic_orbit,
                            two_well_melnikov_threshold)


def moon(**kw):
    p = dict(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.3, omega=1.0)
    p.update(kw)
    return nv.Duffing(**p)


def test_two_well_integrals_match_the_sech_orbit():
    m = melnikov(moon())
    assert m.saddle == pytest.approx(0.0, abs=1e-14)
    assert m.turning_point == pytest.approx(math.sqrt(2), abs=1e-13)
    assert m.saddle_rate == pytest.approx(1.0, abs=1e-8)
    assert m.damping_integral == pytest.approx(4 / 3, abs=1e-10)            # int v0^2 = 4/3
    w = np.array([0.3, 1.0, 1.4, 3.0])
    S_exact = math.sqrt(2) * math.pi * w / np.cosh(math.pi * w / 2)
    assert np.allclose(m.forcing_integral(w), S_exact, rtol=1e-7, atol=1e-10)
    # the loop itself is sqrt(2) sech t
    assert np.allclose(m.x, two_well_homoclinic_orbit(m.t), atol=1e-7)


def test_threshold_is_cosh_pi_omega_over_2_not_over_sqrt2():
    w = np.linspace(0.4, 3.0, 14)
    m = melnikov(moon())
    exact = 4 * 0.15 / (3 * math.sqrt(2) * math.pi * w) * np.cosh(math.pi * w / 2)
    wrong = 4 * 0.15 / (3 * math.sqrt(2) * math.pi * w) * np.cosh(math.pi * w / math.sqrt(2))
    assert np.allclose(m.threshold_at(w), exact, rtol=1e-7)
    assert np.allclose(two_well_melnikov_threshold(0.15, w), exact, rtol=1e-14)
    assert np.all(np.abs(m.threshold_at(w) / wrong - 1) > 0.05)
    assert m.threshold == pytest.approx(0.112953, abs=1e-6)


def test_general_two_well_and_left_loop():
    d = nv.Duffing(delta=0.1, alpha=-2.0, beta=0.5, gamma=0.3, omega=1.3)
    for side in (1, -1):
        m = melnikov(d, side=side)
        assert m.turning_point == pytest.approx(side * math.sqrt(8), abs=1e-12)
        assert m.damping_integral == pytest.approx(4 / 3 * 2**1.5 / 0.5, rel=1e-9)
        assert m.threshold == pytest.approx(two_well_melnikov_threshold(0.1, 1.3, -2.0, 0.5),
                                            rel=1e-7)


def test_asymmetric_quadratic_oscillator_loop():
    # u'' + u - u^2 = 0: saddle at 1, loop u0 = 1 - (3/2) sech^2(t/2) to u = -1/2, I = 6/5
    q = nv.QuadraticCubicOscillator(omega0=1.0, eps=1.0, alpha2=-1.0, alpha3=0.0)
    m = melnikov(q, delta=0.1, gamma=0.2, omega=0.8)
    assert m.saddle == pytest.approx(1.0, abs=1e-12)
    assert m.turning_point == pytest.approx(-0.5, abs=1e-12)
    assert m.damping_integral == pytest.approx(1.2, rel=1e-9)
    # S(w) = -int v0 sin wt = 6 pi w^2 / sinh(pi w)  (Guckenheimer & Holmes ex. 4.5)
    w = 0.8
    assert abs(m.forcing_integral()) == pytest.approx(6 * math.pi * w**2 / math.sinh(math.pi * w),
                                                      rel=1e-7)


def test_melnikov_function_and_transversality():
    m = melnikov(moon(gamma=0.05))
    t0 = np.linspace(0, 2 * np.pi, 201)
    M = m.function(t0)
    assert M.max() < 0 and not m.transverse                  # below gamma_c: no zero
    m2 = melnikov(moon(gamma=0.2))
    M2 = m2.function(t0)
    assert m2.transverse and M2.max() > 0 > M2.min()
    assert M2.max() == pytest.approx(-0.15 * 4 / 3 + 0.2 * m2.forcing_integral(), rel=1e-9)
    assert m2.function(t0, gamma=m2.threshold).max() == pytest.approx(0.0, abs=1e-12)


def test_systems_without_a_homoclinic_orbit():
    with pytest.raises(ValueError, match="no homoclinic orbit.*no maximum"):
        melnikov(nv.Duffing(alpha=1.0, beta=1.0, omega=1.0))          # hardening: one well
    with pytest.raises(ValueError, match="no homoclinic orbit.*heteroclinic"):
        melnikov(nv.Duffing(alpha=1.0, beta=-1.0, omega=1.0))         # softening
    with pytest.raises(ValueError, match="no homoclinic orbit.*heteroclinic"):
        melnikov(nv.Pendulum(), delta=0.1, gamma=0.1, omega=1.0)


def test_bad_input():
    with pytest.raises(ValueError, match="`gamma` must be given"):
        melnikov(nv.Pendulum(), delta=0.1, omega=1.0)
    with pytest.raises(ValueError, match="`omega`"):
        melnikov(moon(), omega=0.0)
    with pytest.raises(ValueError, match="`delta`"):
        melnikov(moon(), delta=-1.0)
    with pytest.raises(ValueError, match="`side`"):
        melnikov(moon(), side=2)
    with pytest.raises(ValueError, match="`x_range`"):
        melnikov(moon(), x_range=(1.0, -1.0))
    with pytest.raises(ValueError, match="`system`"):
        melnikov(nv.Lorenz(), delta=0.1, gamma=0.1, omega=1.0)
    with pytest.raises(ValueError, match="`system`"):
        melnikov("duffing")
    with pytest.raises(ValueError, match="`alpha`"):
        two_well_melnikov_threshold(0.1, 1.0, alpha=1.0)
    with pytest.raises(ValueError, match="`omega`"):
        two_well_melnikov_threshold(0.1, [1.0, -1.0])
    with pytest.raises(ValueError, match="`loop`"):
        manifold_splitting([np.zeros((2, 3))], [np.zeros((2, 3))], loop=None)


def test_manifold_splitting_of_synthetic_manifolds():
    # manifolds drawn as the loop displaced along its normal by +/- h: the gap is 2h
    m = melnikov(moon())
    x, v = m.x
    a = np.gradient(v, m.t)
    n = np.array([a, -v]) / np.hypot(a, v)
    n *= np.sign(np.sum(n * (m.x - np.array([[m.turning_point / 2], [0.0]])), axis=0))
    for h in (0.01, -0.02):
        stable, unstable = m.x + h * n, m.x - h * n
        sp = manifold_splitting([stable], [unstable], m)
        assert sp.success and sp.min_gap == pytest.approx(2 * h, abs=1e-4)
        assert sp.crossed == (h < 0)
    far = manifold_splitting([m.x + 5 * n], [m.x], m)
    assert not far.success and np.isnan(far.min_gap)


def test_repr_and_plot():
    import matplotlib
    matplotlib.use("Agg")
    m = melnikov(moon())
    assert "gamma_c=0.112953" in repr(m)
    assert len(m.plot()) == 1


@pytest.mark.parametrize("delta", [0.05, 0.15])
def test_manifolds_touch_at_the_melnikov_threshold_to_first_order(delta):
    # gamma_t = gamma_c (1 + O(delta)); measured within 1 % here, asserted within delta / 4
    d = nv.Duffing(delta=delta, alpha=-1.0, beta=1.0, gamma=0.0, omega=1.0)
    r = nv.homoclinic_tangency(d)
    assert r.success
    assert r.melnikov_value == pytest.approx(two_well_melnikov_threshold(delta, 1.0), rel=1e-7)
    assert abs(r.relative_difference) < delta / 4
    # and the gaps on either side have the predicted sign
    assert np.all(np.sign(r.gaps[r.values < 0.95 * r.value]) > 0)
    assert np.all(np.sign(r.gaps[r.values > 1.05 * r.value]) < 0)


def test_tangency_bracket_without_a_sign_change():
    d = nv.Duffing(delta=0.15, alpha=-1.0, beta=1.0, gamma=0.0, omega=1.0)
    gc = two_well_melnikov_threshold(0.15, 1.0)
    r = nv.homoclinic_tangency(d, (0.5 * gc, 0.7 * gc))
    assert not r.success and np.all(r.gaps > 0) and "widen" in r.message
    with pytest.raises(ValueError, match="`bracket`"):
        nv.homoclinic_tangency(d, (0.2, 0.1))
    with pytest.raises(ValueError, match="`bracket` must be given"):
        nv.homoclinic_tangency(d, param="omega")


def test_splitting_of_computed_manifolds_follows_melnikov():
    # gap(s) = -M(-s) / |f(q0(s))| to first order: at delta = 0.05 within 12 %
    # (away from the saddle, where the shift of the saddle orbit, O(gamma), matters)
    delta, gamma = 0.05, 0.03
    m = melnikov(nv.Duffing(delta=delta, alpha=-1.0, beta=1.0, gamma=gamma, omega=1.0))
    P = nv.StroboscopicMap(nv.Duffing(delta=delta, alpha=-1.0, beta=1.0, gamma=gamma, omega=1.0))
    W = nv.saddle_manifolds(P, [-gamma / 2, 0.0], n_iter=4, bounds=((-0.8, 2.0), (-1.0, 1.0)))
    sp = manifold_splitting(W.stable, W.unstable, m, np.linspace(-2.0, 2.0, 9))
    x0 = np.interp(sp.s, m.t, m.x[0])
    v0 = np.interp(sp.s, m.t, m.x[1])
    pred = -m.function(-sp.s) / np.hypot(v0, x0 - x0**3)
    ok = np.isfinite(sp.gap)
    assert ok.sum() == 9
    assert np.allclose(sp.gap, pred, rtol=0.12, atol=2e-3)


def test_docstring_examples():
    import doctest
    import importlib
    mod = importlib.import_module("nvlib.melnikov")
    assert doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
