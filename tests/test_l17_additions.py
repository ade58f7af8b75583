"""Lecture 17 additions: Averaging.amplitude_history is cached (the explorer and the notebook
ask for the same closed forms) and still gives the analytical decay laws."""
import sympy as sp

from nvlib.perturbation import Oscillator, a, averaging, eps, t, u, v

W0, C = sp.symbols("omega0 c", positive=True)
a0 = sp.Symbol("a_0", positive=True)


def test_cubic_damping_closed_form():
    """u'' + omega0^2 u + eps c u'^3 = 0: a' = -3 eps c omega0^2 a^3/8,
    a = a0 / sqrt(1 + 3 eps c omega0^2 a0^2 t/4)."""
    av = averaging(Oscillator.from_expression(-W0**2 * u - eps * C * v**3))
    assert sp.simplify(av.a_dot + sp.Rational(3, 8) * eps * C * W0**2 * a**3) == 0
    hist = av.amplitude_history(a0)
    assert sp.simplify(hist**2 - a0**2 / (1 + sp.Rational(3, 4) * eps * C * W0**2 * a0**2 * t)) == 0


def test_amplitude_history_is_cached_and_accepts_numbers():
    av = averaging(Oscillator.van_der_pol(omega0=1))
    assert av.amplitude_history(a0) is av.amplitude_history(a0)
    h = av.amplitude_history(sp.Rational(1, 2))             # a0 = 1/2
    assert h.subs(t, 0) == sp.Rational(1, 2)
    exact = 2 / sp.sqrt(1 + 15 * sp.exp(-eps * t))          # 4/a0^2 - 1 = 15
    assert sp.simplify(h**2 - exact**2) == 0
