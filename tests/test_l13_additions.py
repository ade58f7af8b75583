"""Lecture 13 additions to the modified Lindstedt-Poincare method: softening nonlinearities
and restoring forces whose omega1(a) is not a monomial, against analytical results."""
import math

import pytest
import sympy as sp
from scipy.special import beta as beta_fn

from nvlib.perturbation import (Oscillator, a, eps, lindstedt_poincare,
                                modified_lindstedt_poincare, tau, u)

R = sp.Rational


def test_softening_truncated_pendulum_is_accepted():
    """u'' + u = eps u^3/6: omega1 = -a^2/8 (negative), delta2 = -1/24 as for Duffing, and the
    small-eps expansion is the LP result 1 - eps a^2/16 - 7 eps^2 a^4/3072."""
    m = modified_lindstedt_poincare(Oscillator.pendulum(order=1), 2)
    assert sp.simplify(m.omega1 + a**2 / 8) == 0
    assert m.deltas == (-R(1, 24),)
    ser = sp.series(m.frequency, eps, 0, 3).removeO()
    assert sp.expand(ser - (1 - eps * a**2 / 16 - R(7, 3072) * eps**2 * a**4)) == 0
    # alpha_m is negative for a softening spring
    assert m.alpha.subs({a: 1, eps: 1}) < 0


def test_cubic_plus_quintic_secular_terms():
    """g = -(u^3 + u^5): omega1 = 3a^2/4 + 5a^4/8; delta2 tends to the cubic value -1/24 for
    a -> 0 and to the quintic value -13/120 for a -> oo; the series agrees with LP to
    O(eps^2) and the first correction u_1 starts at zero and has no cos(tau) resonance left."""
    osc = Oscillator.from_expression(-u - eps * (u**3 + u**5))
    m = modified_lindstedt_poincare(osc, 2)
    assert sp.simplify(m.omega1 - (R(3, 4) * a**2 + R(5, 8) * a**4)) == 0
    (d2,) = m.deltas
    assert not d2.free_symbols - {a}
    assert sp.limit(d2, a, 0) == -R(1, 24)
    assert sp.limit(d2, a, sp.oo) == -R(13, 120)
    lp = lindstedt_poincare(osc, 2)
    ser = sp.series(m.frequency, eps, 0, 3).removeO()
    assert sp.expand(ser - lp.frequency) == 0
    for term in m.terms[1:]:
        assert sp.simplify(term.subs(tau, 0)) == 0


def test_quintic_strong_limit_against_the_beta_function():
    """u'' + eps u^5 = 0 (eps -> oo): omega/(sqrt(eps) a^2) = pi/(2 sqrt3 I),
    I = B(1/6, 1/2)/6; first order sqrt(10)/4, second order sqrt(321)/24 (within 0.1 %)."""
    osc = Oscillator.from_expression(-u - eps * u**5)
    exact = math.pi / (2 * math.sqrt(3) * beta_fn(1 / 6, 1 / 2) / 6)
    m1 = modified_lindstedt_poincare(osc, 1)
    m2 = modified_lindstedt_poincare(osc, 2)
    r1 = m1.strong_limit() / a**2
    r2 = m2.strong_limit() / a**2
    assert sp.simplify(r1 - sp.sqrt(10) / 4) == 0
    assert sp.simplify(r2 - sp.sqrt(321) / 24) == 0
    assert float(r1) / exact - 1 == pytest.approx(0.0585, abs=5e-4)
    assert abs(float(r2) / exact - 1) < 1e-3
