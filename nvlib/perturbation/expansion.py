r"""Straightforward (regular) expansion and the secular terms it produces (lecture 3.1).

For :math:`\ddot u + \omega_0^2 u = F(u, \dot u, t; \varepsilon)` the expansion
:math:`u = u_0 + \varepsilon u_1 + \varepsilon^2 u_2 + \dots` in powers of epsilon at
fixed t gives the hierarchy

.. math::
    \ddot u_0 + \omega_0^2 u_0 = F_0(t), \qquad
    \ddot u_k + \omega_0^2 u_k = R_k(u_0, \dots, u_{k-1}, t),

solved here with :math:`u(0) = a`, :math:`\dot u(0) = 0`, i.e. :math:`u_0 = a\cos\omega_0 t`
(plus the particular response to a hard forcing) and :math:`u_k(0) = \dot u_k(0) = 0`.
Every harmonic of :math:`R_k` at :math:`\pm\omega_0` forces the oscillator at resonance and
produces a *secular* term growing like :math:`t^m` -- for
:math:`\ddot u + u + \varepsilon u^3 = 0`, :math:`u_1 \ni -\tfrac38 a^3 t\sin t` --
so the expansion is valid only while :math:`\varepsilon t \ll 1` (Nayfeh & Mook 1979,
sec. 2.3.1; Nayfeh 1981, sec. 4.1).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import (NumericFunction, check_order, harmonics, latex_rows, substitute_series,
                       tidy, to_real)
from .oscillator import _structure, check_oscillator, require_polynomial
from ..results import Result

__all__ = ["straightforward_expansion", "StraightforwardExpansion"]

I = sp.I
_MAX_ORDER = 4


def _solve_polynomial_particular(p_coeffs, lam, w0sq):
    """Polynomial q(t) with q'' + 2 i lam q' + (w0^2 - lam^2) q = p(t) (undetermined coeffs)."""
    kappa = sp.simplify(w0sq - lam**2)
    deg = len(p_coeffs) - 1
    if kappa != 0:
        c = [sp.S.Zero] * (deg + 3)
        for m in range(deg, -1, -1):
            c[m] = sp.expand((p_coeffs[m] - (m + 2) * (m + 1) * c[m + 2]
                              - 2 * I * lam * (m + 1) * c[m + 1]) / kappa)
        return sum(c[m] * S.t**m for m in range(deg + 1))
    if sp.simplify(lam) == 0:            # w0 = 0 cannot happen (omega0 > 0)
        raise ValueError("internal: zero frequency at resonance")
    c = [sp.S.Zero] * (deg + 4)
    for m in range(deg, -1, -1):
        c[m + 1] = sp.expand((p_coeffs[m] - (m + 2) * (m + 1) * c[m + 2])
                             / (2 * I * lam * (m + 1)))
    return sum(c[m] * S.t**m for m in range(1, deg + 2))


@dataclass(frozen=True, repr=False)
class StraightforwardExpansion(Result):
    r"""Result of :func:`straightforward_expansion`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    terms : tuple of sympy.Expr
        :math:`u_0(t), u_1(t), \dots, u_n(t)` in real form, functions of ``t`` and ``a``.
    solution : sympy.Expr
        :math:`\sum_k \varepsilon^k u_k(t)`.
    secular_terms : tuple of sympy.Expr
        The part of each :math:`u_k` that grows with t (terms with a factor :math:`t^m`,
        m >= 1); zero where there is none.
    amplitude : sympy.Symbol
        The initial displacement ``a`` (u(0) = a, u'(0) = 0).
    """

    oscillator: object
    order: int
    terms: tuple
    solution: sp.Expr
    secular_terms: tuple
    amplitude: sp.Symbol = S.a

    def __repr__(self):
        n = sum(1 for s in self.secular_terms if s != 0)
        return (f"StraightforwardExpansion({self.oscillator.name}, order {self.order}, "
                f"{n} order(s) with secular terms)")

    def _repr_latex_(self):
        rows = [(sp.Symbol(f"u_{k}"), term) for k, term in enumerate(self.terms)]
        return latex_rows(rows)

    @cached_property
    def solution_numeric(self):
        """``u(t, a, **params)`` of the truncated expansion."""
        return NumericFunction(self.solution, (S.t, S.a), name="u",
                               known=self.oscillator.parameters)

    def plot(self, t, a, ax=None, numerical=True, **params):
        """Plot the expansion against t (and the numerical solution when ``numerical``).

        Parameters
        ----------
        t : array_like
            Times.
        a : float
            Initial displacement.
        numerical : bool
            Also integrate the oscillator with :func:`nvlib.simulate` from (a, 0).
        **params
            Values of every parameter, ``eps`` included.

        Returns
        -------
        list of Line2D
        """
        from ..plotting import get_ax
        ax = get_ax(ax)
        t = np.asarray(t, dtype=float)
        lines = ax.plot(t, self.solution_numeric(t, a, **params),
                        label=f"expansion to O(ε^{self.order})")
        if numerical:
            from ..simulate import simulate
            sys = self.oscillator.to_system(**params)
            traj = simulate(sys, [a, 0.0], (0.0, float(t[-1])), t_eval=t)
            lines += ax.plot(traj.t, traj["u"], "k", lw=0.8, label="numerical")
        ax.set_xlabel("t")
        ax.set_ylabel("u")
        return lines


def straightforward_expansion(oscillator, order=1):
    r"""Regular expansion :math:`u = u_0 + \varepsilon u_1 + \dots`, secular terms exposed.

    Parameters
    ----------
    oscillator : Oscillator
        Polynomial nonlinearity; forcing allowed (non-resonant harmonics are divided by
        :math:`\omega_0^2 - \lambda^2`, resonant ones produce secular terms).
    order : int
        1 to 4.

    Returns
    -------
    StraightforwardExpansion

    Raises
    ------
    ValueError
        For an order outside 1..4 or a non-polynomial nonlinearity.

    Notes
    -----
    Initial conditions u(0) = a, u'(0) = 0.  Nayfeh & Mook (1979), sec. 2.3.1;
    Nayfeh (1981), ch. 4; lecture 11 (3.1).

    Examples
    --------
    >>> import sympy as sp
    >>> from nvlib.perturbation import Oscillator, straightforward_expansion, u, t, a, eps
    >>> se = straightforward_expansion(Oscillator.from_expression(-u - eps*u**3), 1)
    >>> sp.expand(se.terms[1]).coeff(sp.sin(t)).coeff(t)
    -3*a**3/8
    """
    check_oscillator(oscillator)
    order = check_order(order, range(1, _MAX_ORDER + 1), "straightforward_expansion")
    require_polynomial(oscillator, "straightforward_expansion")
    return _expansion(oscillator, order)


@lru_cache(maxsize=64)
def _expansion(osc, order):
    st = _structure(osc)
    pterms = st["pterms"]
    w0 = osc.omega0
    W = st["w0"] if st["w0"] is not None else sp.S.Zero
    E, X, t = S._E, S._X, S.t

    def ddt(e):
        return sp.expand(sp.diff(e, t) + I * w0 * E * sp.diff(e, E) + I * W * X * sp.diff(e, X))

    def particular(R):
        out = sp.S.Zero
        for (j, k), coef in harmonics(R, (E, X)).items():
            lam = j * w0 + k * W
            p = sp.Poly(coef, t).all_coeffs()[::-1]
            out += _solve_polynomial_particular(p, lam, w0**2) * E**j * X**k
        return sp.expand(out)

    def fix_initial(y, y0):
        at0 = {t: 0, E: 1, X: 1}
        c1 = y0 - y.subs(at0)
        c2 = -ddt(y).subs(at0) / w0
        return sp.expand(y + c1 * (E + 1 / E) / 2 + c2 * (E - 1 / E) / (2 * I))

    us = []
    for k in range(order + 1):
        U = us + [sp.S.Zero] * (order + 1 - len(us))
        V = [ddt(x) for x in U]
        R = substitute_series(pterms, U, V, k)[k]
        y = particular(R)
        us.append(fix_initial(y, S.a if k == 0 else 0))

    gens, phases = (E, X), (w0 * t, W * t)
    terms, secular = [], []
    for y in us:
        terms.append(to_real(y, gens, phases, tidy=tidy))
        grow = sp.S.Zero
        for (j, kk), coef in harmonics(y, (E, X)).items():
            grow += sp.expand(coef - coef.subs(t, 0)) * E**j * X**kk
        secular.append(to_real(grow, gens, phases, tidy=tidy) if grow != 0 else sp.S.Zero)
    solution = sum(S.eps**k * term for k, term in enumerate(terms))
    return StraightforwardExpansion(oscillator=osc, order=order, terms=tuple(terms),
                                    solution=solution, secular_terms=tuple(secular))
