"""Straightforward expansion (lecture 3.1): the secular terms and where the expansion fails."""
import numpy as np
import sympy as sp

import nvlib as nv
from nvlib.perturbation import Oscillator, a, eps, straightforward_expansion, t, u

DUFF = Oscillator.from_expression(-u - eps * u**3, name="unit Duffing")


def test_first_order_secular_term_of_the_duffing_oscillator():
    """u'' + u + eps u^3 = 0, u(0) = a: u1 = a^3/32 (cos 3t - cos t) - 3/8 a^3 t sin t
    (Nayfeh & Mook 1979, Eq. 2.3.4 with the initial conditions imposed)."""
    se = straightforward_expansion(DUFF, 1)
    assert se.terms[0] == a * sp.cos(t)
    u1 = sp.expand(se.terms[1])
    assert u1.coeff(sp.sin(t)).coeff(t) == -sp.Rational(3, 8) * a**3
    expected = a**3 / 32 * (sp.cos(3 * t) - sp.cos(t)) - sp.Rational(3, 8) * a**3 * t * sp.sin(t)
    assert sp.simplify(u1 - expected) == 0
    assert sp.simplify(se.secular_terms[1] + sp.Rational(3, 8) * a**3 * t * sp.sin(t)) == 0
    assert se.secular_terms[0] == 0


def test_second_order_secular_terms_are_the_expansion_of_the_frequency_shift():
    """The t^2 cos t term of u2 is the Taylor term of a cos((1 + 3 eps a^2/8) t):
    -(1/2)(3a^2/8)^2 a t^2 cos t = -9 a^5 t^2 cos t / 128."""
    se = straightforward_expansion(DUFF, 2)
    u2 = sp.expand(se.terms[2])
    assert u2.coeff(sp.cos(t)).coeff(t, 2) == -sp.Rational(9, 128) * a**5


def test_symbolic_frequency_and_nonresonant_forcing():
    w0, al, f, W = sp.symbols("omega0 alpha f Omega", positive=True)
    osc = Oscillator.duffing(omega0=w0, alpha=al, f=f, Omega=W)
    se = straightforward_expansion(osc, 1)
    u1 = sp.expand(se.terms[1])
    # the forced response f cos(Omega t)/(omega0^2 - Omega^2) and the secular term
    assert sp.simplify(u1.coeff(sp.cos(W * t)) - f / (w0**2 - W**2)) == 0
    assert sp.simplify(u1.coeff(sp.sin(w0 * t)).coeff(t) + 3 * al * a**3 / (8 * w0)) == 0


def test_agreement_with_the_numerical_solution_only_while_eps_t_is_small():
    e, amp = 0.05, 1.0
    se = straightforward_expansion(DUFF, 1)
    sys = DUFF.to_system(eps=e)
    t_eval = np.linspace(0, 150, 3001)
    ref = nv.simulate(sys, [amp, 0.0], (0, 150), t_eval=t_eval)["u"]
    approx = se.solution_numeric(t_eval, amp, eps=e)
    err = np.abs(approx - ref)
    short = t_eval <= 2.0
    assert err[short].max() < 0.5 * e**2          # O(eps^2) for eps t = O(eps)
    # the secular term grows linearly: by eps t = 5 the expansion is useless
    assert err[t_eval > 100].max() > 1.0
    # and the error grows with t (non-uniform validity)
    assert err[(t_eval > 20) & (t_eval < 30)].max() > 10 * err[short].max()


def test_second_order_is_better_for_small_times_only():
    e, amp = 0.05, 1.0
    se1, se2 = straightforward_expansion(DUFF, 1), straightforward_expansion(DUFF, 2)
    t_eval = np.linspace(0, 3, 301)
    ref = nv.simulate(DUFF.to_system(eps=e), [amp, 0.0], (0, 3), t_eval=t_eval)["u"]
    e1 = np.abs(se1.solution_numeric(t_eval, amp, eps=e) - ref).max()
    e2 = np.abs(se2.solution_numeric(t_eval, amp, eps=e) - ref).max()
    assert e2 < 0.2 * e1


def test_plot_returns_lines():
    se = straightforward_expansion(DUFF, 1)
    lines = se.plot(np.linspace(0, 20, 200), 1.0, eps=0.1)
    assert len(lines) == 2
    assert "StraightforwardExpansion" in repr(se)
    assert se._repr_latex_().startswith("$$")
