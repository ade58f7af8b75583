"""Lecture 18 additions: Averaging.frequency_initial_amplitude converts the KBM amplitude
(first harmonic) into the initial displacement u(0), u'(0) = 0 of Lindstedt-Poincare.
Checked against closed forms: Duffing (-21/256), the pendulum's exact period series
(T/T0 = 1 + A^2/16 + 11 A^4/3072) and the quadratic-cubic frequency."""
import numpy as np
import pytest
import sympy as sp
from scipy.special import ellipk

from nvlib.perturbation import Oscillator, a, averaging, eps

R = sp.Rational
W0, AL, A2, A3 = sp.symbols("omega0 alpha alpha2 alpha3", positive=True)


def same(x, y):
    return sp.simplify(sp.expand(x - y)) == 0


def test_duffing_kbm_amplitude_to_initial_displacement():
    kbm = averaging(Oscillator.duffing(omega0=W0, alpha=AL), 2)
    assert same(kbm.frequency, W0 + 3 * eps * AL * a**2 / (8 * W0)
                - R(15, 256) * eps**2 * AL**2 * a**4 / W0**3)
    assert same(kbm.frequency_initial_amplitude(),
                W0 + 3 * eps * AL * a**2 / (8 * W0) - R(21, 256) * eps**2 * AL**2 * a**4 / W0**3)
    # by hand: u(0) = a + eps alpha a^3/(32 omega0^2), inverted to O(eps)
    u0 = sp.Symbol("u0", positive=True)
    a_of_u0 = u0 - eps * AL * u0**3 / (32 * W0**2)
    by_hand = sp.series(kbm.frequency.subs(a, a_of_u0), eps, 0, 3).removeO()
    assert same(by_hand.subs(u0, a), kbm.frequency_initial_amplitude())


def test_first_order_is_unchanged():
    kb = averaging(Oscillator.duffing(omega0=W0, alpha=AL), 1)
    assert same(kb.frequency_initial_amplitude(), kb.frequency)


def test_pendulum_matches_the_exact_period_series():
    """omega(A) = 1 - A^2/16 + A^4/3072 + O(A^6) from T/T0 = 2K(sin^2(A/2))/pi."""
    kbm = averaging(Oscillator.pendulum(2), 2)
    w = kbm.frequency_initial_amplitude().subs(eps, 1)
    assert same(w, 1 - a**2 / 16 + a**4 / 3072)
    for A in (0.05, 0.1, 0.2):
        exact = np.pi / (2 * ellipk(np.sin(A / 2) ** 2))
        assert abs(float(w.subs(a, A)) - exact) < 0.01 * A**6


def test_quadratic_cubic_frequency():
    """Amplitude scaling: omega = omega0 + (9 alpha3 omega0^2 - 10 alpha2^2) a^2/(24 omega0^3),
    a = u(0) (the mean shift of u1 enters u(0) but is of the same order as the result)."""
    osc = Oscillator.quadratic_cubic(omega0=W0, alpha2=A2, alpha3=A3, scaling="amplitude")
    kbm = averaging(osc, 2)
    expected = W0 + eps**2 * (9 * A3 * W0**2 - 10 * A2**2) * a**2 / (24 * W0**3)
    assert same(kbm.frequency, expected)
    assert same(kbm.frequency_initial_amplitude(), expected)   # the change of a is O(eps^3)


def test_frequency_initial_amplitude_rejects_non_conservative_and_forced():
    with pytest.raises(ValueError, match="conservative"):
        averaging(Oscillator.van_der_pol(omega0=1), 2).frequency_initial_amplitude()
    with pytest.raises(ValueError, match="free"):
        averaging(Oscillator.duffing(omega0=1, alpha=AL, mu=1, f=1), 1,
                  "primary").frequency_initial_amplitude()
