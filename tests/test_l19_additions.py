"""Lecture 19 additions: HopfNormalForm.plot with parameters that appear only in the cubic
coefficient, and the degenerate case a = 0 (checked against the closed-form branch
r = sqrt(-d mu / a) of x'' - (mu + c x^2) x' + x = 0: d = 1/2, a = c/8)."""
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp

from nvlib.perturbation import normal_form_hopf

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
