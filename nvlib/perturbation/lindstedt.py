r"""Lindstedt--Poincaré and the modified Lindstedt--Poincaré method (lectures 3.2, 3.3).

**Lindstedt--Poincaré.**  For a conservative oscillator :math:`\ddot u + \omega_0^2 u =
F(u, \dot u; \varepsilon)` (autonomous, :math:`F(u, -v) = F(u, v)`) strain time,
:math:`\tau = \omega t`, and expand both the solution and the frequency,

.. math::
    \omega^2 u'' + \omega_0^2 u = F(u, \omega u'), \qquad
    u = \sum_k \varepsilon^k u_k(\tau), \quad \omega = \omega_0 + \sum_k \varepsilon^k\omega_k .

At order k, :math:`\omega_0^2(u_k'' + u_k) = R_k`; the coefficient of
:math:`\cos\tau` in :math:`R_k` must vanish (no secular term), which is linear in
:math:`\omega_k`.  Initial conditions :math:`u(0) = a`, :math:`u'(0) = 0`
(:math:`u_0 = a\cos\tau`, :math:`u_k(0) = 0`): ``a`` is the *initial (peak)
displacement*.  For :math:`\ddot u + u + \varepsilon u^3 = 0`,
:math:`\omega = 1 + \tfrac38\varepsilon a^2 - \tfrac{21}{256}\varepsilon^2 a^4`
(Nayfeh & Mook 1979, sec. 2.3.2; Nayfeh 1981, sec. 4.1.2).

**Modified Lindstedt--Poincaré** (Cheung, Chen & Lau 1991).  For
:math:`\ddot u + \omega_0^2 u = \varepsilon g(u)` with *large* epsilon write
:math:`\omega^2 = (\omega_0^2 + \varepsilon\omega_1)(1 + \delta_2\alpha_m^2 + \delta_3\alpha_m^3
+ \dots)` and expand in the new parameter

.. math::
    \alpha_m = \frac{\varepsilon\omega_1}{\omega_0^2 + \varepsilon\omega_1} \in [0, 1),

which stays below 1 for every epsilon.  Dividing the equation by
:math:`\omega_0^2 + \varepsilon\omega_1` gives
:math:`(1 + \sum_{k\ge2}\delta_k\alpha_m^k)u'' + (1 - \alpha_m)u = (\alpha_m/\omega_1)g(u)`;
the secular condition at order :math:`\alpha_m` fixes :math:`\omega_1(a)`, those at
:math:`\alpha_m^k` fix :math:`\delta_k`.  For the Duffing oscillator the first order,
:math:`\omega^2 = \omega_0^2 + \tfrac34\varepsilon a^2`, stays within 2.2 % of the exact
frequency for all :math:`\varepsilon a^2` (:math:`\omega/(\sqrt\varepsilon a) \to
\sqrt{3}/2 = 0.866025` against 0.847213), while classical LP diverges.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import (NumericFunction, by_power, short, check_order, is_zero, latex_rows,
                       polynomial_terms,
                       series_mul, substitute_series, tidy, to_real)
from .oscillator import check_oscillator, require_polynomial
from ..results import Result

__all__ = ["lindstedt_poincare", "modified_lindstedt_poincare", "LindstedtPoincare",
           "ModifiedLindstedtPoincare", "alpha_m"]

I = sp.I
E = S._E
#: The expansion parameter of the modified LP method (alpha in Cheung, Chen & Lau 1991).
alpha_m = sp.Symbol("alpha_m", positive=True)


def _D(e):
    """d/dtau of a Laurent polynomial in E = exp(i tau)."""
    return sp.expand(I * E * sp.diff(e, E))


def _particular_tau(R, scale):
    """Periodic solution of scale*(y'' + y) = R without the first harmonic."""
    out = sp.S.Zero
    for n, c in by_power(R, E).items():
        if abs(n) == 1:
            continue
        out += sp.expand(c / (scale * (1 - n**2))) * E**n
    return sp.expand(out)


def _zero_at_start(y):
    """Add c cos(tau) so that y(0) = 0 (y is even in tau, so y'(0) = 0 already)."""
    return sp.expand(y - y.subs(E, 1) * (E + 1 / E) / 2)


def _require_conservative(osc, method):
    if not osc.is_autonomous:
        raise ValueError(f"`oscillator`: {method} needs an autonomous oscillator (no "
                         "forcing); use multiple_scales for a forced response.")
    if not osc.is_conservative:
        raise ValueError(f"`oscillator`: {method} needs a conservative oscillator, F(u, -v) "
                         f"= F(u, v); {osc.rhs} has damping or self-excitation. Use "
                         "multiple_scales or averaging.")


def _backbone_plot(freq_fn, amplitude, ax, params, label, x_is_ratio=False):
    from ..plotting import get_ax, plot_branch
    ax = get_ax(ax)
    amp = np.asarray(amplitude, dtype=float)
    if amp.ndim == 0 or amp.size == 2:
        lo, hi = (0.0, float(amp)) if amp.ndim == 0 else (float(amp[0]), float(amp[1]))
        amp = np.linspace(lo, hi, 200)
    w = freq_fn(amp, **params)
    lines = plot_branch(w, amp, np.ones(amp.size, bool), ax=ax, label=label)
    ax.set_xlabel("frequency ω")
    ax.set_ylabel("amplitude a")
    return lines


@dataclass(frozen=True, repr=False)
class LindstedtPoincare(Result):
    r"""Result of :func:`lindstedt_poincare`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    frequency : sympy.Expr
        :math:`\omega(a) = \omega_0 + \sum_k \varepsilon^k\omega_k(a)`, ``a`` the initial
        (peak) displacement.
    corrections : tuple of sympy.Expr
        :math:`\omega_1, \dots, \omega_n`.
    terms : tuple of sympy.Expr
        :math:`u_0(\tau), \dots, u_n(\tau)` (cosine series in ``tau``).
    solution : sympy.Expr
        :math:`u(t) = \sum_k\varepsilon^k u_k(\omega t)`.
    """

    oscillator: object
    order: int
    frequency: sp.Expr
    corrections: tuple
    terms: tuple
    solution: sp.Expr

    def __repr__(self):
        return (f"LindstedtPoincare({self.oscillator.name}, order {self.order}: "
                f"omega = {short(self.frequency)})")

    def _repr_latex_(self):
        rows = [(sp.Symbol("omega"), self.frequency)]
        rows += [(sp.Symbol(f"u_{k}"), term) for k, term in enumerate(self.terms)]
        return latex_rows(rows)

    @cached_property
    def frequency_numeric(self):
        """``omega(a, **params)`` in rad/s."""
        return NumericFunction(self.frequency, (S.a,), name="omega",
                               known=self.oscillator.parameters)

    @cached_property
    def period_numeric(self):
        """``T(a, **params) = 2 pi / omega``."""
        return NumericFunction(2 * sp.pi / self.frequency, (S.a,), name="T",
                               known=self.oscillator.parameters)

    @cached_property
    def solution_numeric(self):
        """``u(t, a, **params)``."""
        return NumericFunction(self.solution, (S.t, S.a), name="u",
                               known=self.oscillator.parameters)

    def plot(self, amplitude=1.0, ax=None, label=None, **params):
        """Backbone curve: frequency against amplitude (x = omega, y = a).

        ``amplitude`` is the largest amplitude, a (lo, hi) pair or an array of amplitudes.
        """
        return _backbone_plot(self.frequency_numeric, amplitude, ax, params,
                              label or f"Lindstedt–Poincaré, order {self.order}")


def lindstedt_poincare(oscillator, order=2):
    r"""Frequency--amplitude relation and periodic solution by Lindstedt--Poincaré.

    Parameters
    ----------
    oscillator : Oscillator
        Conservative (autonomous, F(u, -v) = F(u, v)) with polynomial nonlinearity.
    order : int
        1 to 6 (the power of epsilon kept in omega and u).

    Returns
    -------
    LindstedtPoincare

    Raises
    ------
    ValueError
        For an order outside 1..6, forcing, damping/self-excitation, or a non-polynomial
        nonlinearity (use :meth:`Oscillator.small_amplitude` for ``sin u``).

    Notes
    -----
    ``a`` is u(0) with u'(0) = 0.  The two-term result for the quadratic-cubic
    oscillator depends on the ordering: with ``Oscillator.quadratic_cubic(scaling=
    "amplitude")`` (:math:`\varepsilon\alpha_2u^2 + \varepsilon^2\alpha_3u^3`),
    :math:`\omega = \omega_0 + \varepsilon^2(9\alpha_3\omega_0^2 - 10\alpha_2^2)a^2/(24\omega_0^3)`;
    with Eq. (1.3.7) as written (epsilon on both) the same combination is the
    :math:`a^2` part of :math:`\omega_1 + \omega_2` at eps = 1.  Nayfeh & Mook (1979),
    sec. 2.3.2; Nayfeh (1981), sec. 4.1; lectures 12 and 32.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, lindstedt_poincare, u, eps
    >>> lindstedt_poincare(Oscillator.from_expression(-u - eps*u**3), 2).frequency
    -21*a**4*epsilon**2/256 + 3*a**2*epsilon/8 + 1
    """
    check_oscillator(oscillator)
    order = check_order(order, range(1, 7), "lindstedt_poincare")
    require_polynomial(oscillator, "lindstedt_poincare")
    _require_conservative(oscillator, "lindstedt_poincare")
    return _lp(oscillator, order)


@lru_cache(maxsize=64)
def _lp(osc, order):
    pterms = polynomial_terms(osc.rhs, S.u, S.v)
    w0 = osc.omega0
    ws = [w0] + [sp.Symbol(f"_w{k}") for k in range(1, order + 1)]
    solved = {}
    us = [S.a * (E + 1 / E) / 2]
    for k in range(1, order + 1):
        omega = [sp.expand(x.subs(solved)) for x in ws[:k + 1]] + [sp.S.Zero] * (order - k)
        U = us + [sp.S.Zero] * (order + 1 - len(us))
        DU = [_D(x) for x in U]
        D2U = [_D(x) for x in DU]
        V = series_mul(omega, DU, k)
        F = substitute_series(pterms, U, V, k)[k]
        lhs = series_mul(series_mul(omega, omega, k), D2U, k)[k]
        R = sp.expand(F - lhs)
        sec = sp.expand(R.coeff(E, 1))
        sol = sp.solve(sec, ws[k], dict=True)
        if len(sol) != 1:
            raise ValueError("`oscillator`: the secular condition cannot be solved for the "
                             f"frequency correction at order {k} ({sec} = 0).")
        solved[ws[k]] = sp.expand(sol[0][ws[k]])
        R = sp.expand(R.subs(ws[k], solved[ws[k]]))
        if not is_zero(R.coeff(E, -1)) or not is_zero(R.coeff(E, 1)):
            raise ValueError("`oscillator`: secular terms remain after the frequency "
                             "correction (is the oscillator conservative?).")
        us.append(_zero_at_start(_particular_tau(R, w0**2)))
    corrections = tuple(tidy(solved[w]) for w in ws[1:])
    frequency = w0 + sum(S.eps**k * c for k, c in enumerate(corrections, start=1))
    frequency = sp.expand(frequency)
    terms = tuple(to_real(x, (E,), (S.tau,), tidy=tidy) for x in us)
    sol_tau = sum(S.eps**k * x for k, x in enumerate(terms))
    solution = sol_tau.subs(S.tau, frequency * S.t)
    return LindstedtPoincare(oscillator=osc, order=order, frequency=frequency,
                             corrections=corrections, terms=terms, solution=solution)


# ---------------------------------------------------------------------------------------
# modified Lindstedt-Poincare
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ModifiedLindstedtPoincare(Result):
    r"""Result of :func:`modified_lindstedt_poincare`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    omega1 : sympy.Expr
        :math:`\omega_1(a)` in :math:`\omega^2 = (\omega_0^2 + \varepsilon\omega_1)(\dots)`.
    deltas : tuple of sympy.Expr
        :math:`\delta_2, \dots, \delta_n` (numbers or functions of the parameters).
    alpha : sympy.Expr
        :math:`\alpha_m(a, \varepsilon) = \varepsilon\omega_1/(\omega_0^2 + \varepsilon\omega_1)`.
    factor : sympy.Expr
        :math:`1 + \sum_k\delta_k\alpha_m^k` in the symbol ``alpha_m``.
    frequency_squared, frequency : sympy.Expr
        :math:`\omega^2` and :math:`\omega` as functions of a and epsilon.
    terms : tuple of sympy.Expr
        :math:`u_0(\tau), \dots, u_n(\tau)`, the solution :math:`\sum\alpha_m^k u_k`.
    """

    oscillator: object
    order: int
    omega1: sp.Expr
    deltas: tuple
    alpha: sp.Expr
    factor: sp.Expr
    frequency_squared: sp.Expr
    frequency: sp.Expr
    terms: tuple

    def __repr__(self):
        return (f"ModifiedLindstedtPoincare({self.oscillator.name}, order {self.order}: "
                f"omega**2 = {short(self.frequency_squared)})")

    def _repr_latex_(self):
        w2 = (self.oscillator.omega0**2 + S.eps * self.omega1) * self.factor
        return latex_rows([(sp.Symbol("omega") ** 2, w2), (alpha_m, self.alpha)])

    @cached_property
    def frequency_numeric(self):
        """``omega(a, **params)``."""
        return NumericFunction(self.frequency, (S.a,), name="omega",
                               known=self.oscillator.parameters)

    def strong_limit(self):
        r""":math:`\lim_{\varepsilon\to\infty}\omega/\sqrt{\varepsilon}` (sympy), the
        strongly nonlinear limit (divide by ``a`` for the Duffing ratio 0.866025)."""
        return sp.simplify(sp.limit(self.frequency / sp.sqrt(S.eps), S.eps, sp.oo))

    def plot(self, amplitude=1.0, ax=None, label=None, **params):
        """Backbone curve omega(a) (x = omega, y = a)."""
        return _backbone_plot(self.frequency_numeric, amplitude, ax, params,
                              label or f"modified LP, order {self.order}")


def modified_lindstedt_poincare(oscillator, order=1):
    r"""Frequency of a strongly nonlinear oscillator by the modified LP method.

    Parameters
    ----------
    oscillator : Oscillator
        :math:`\ddot u + \omega_0^2 u = \varepsilon g(u)`: one power of epsilon, no
        velocity dependence, polynomial g.
    order : int
        1 to 4 (powers of :math:`\alpha_m` kept).

    Returns
    -------
    ModifiedLindstedtPoincare

    Raises
    ------
    ValueError
        For an order outside 1..4, forcing, velocity dependence, a non-polynomial g or
        terms of several orders in epsilon.

    Notes
    -----
    Cheung, Chen & Lau (1991), Int. J. Non-Linear Mech. 26, 367-378; lecture 13.  For
    :math:`\ddot u + u + \varepsilon u^3 = 0` order 2 gives
    :math:`\omega^2 = (1 + \tfrac34\varepsilon a^2)(1 - \alpha_m^2/24)` whose small-epsilon
    expansion reproduces the LP result to :math:`O(\varepsilon^2)`.  A softening g
    (:math:`\omega_1 < 0`, e.g. the truncated pendulum :math:`\varepsilon u^3/6`) is
    accepted, but then :math:`\alpha_m < 0` and the expansion holds only while
    :math:`\omega_0^2 + \varepsilon\omega_1 > 0`: the uniform validity needs a hardening g.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, modified_lindstedt_poincare, u, eps
    >>> modified_lindstedt_poincare(Oscillator.from_expression(-u - eps*u**3)).frequency
    sqrt(3*a**2*epsilon/4 + 1)
    """
    check_oscillator(oscillator)
    order = check_order(order, range(1, 5), "modified_lindstedt_poincare")
    require_polynomial(oscillator, "modified_lindstedt_poincare")
    _require_conservative(oscillator, "modified_lindstedt_poincare")
    orders = oscillator.order_terms()
    if set(orders) != {1} or orders[1].has(S.v):
        raise ValueError("`oscillator`: modified_lindstedt_poincare needs u'' + omega0**2 u "
                         f"= eps*g(u) (one power of eps, no velocity), got {oscillator.rhs}.")
    return _mlp(oscillator, order)


@lru_cache(maxsize=32)
def _mlp(osc, order):
    g = osc.order_terms()[1]
    gterms = polynomial_terms(g, S.u, S.v)
    # omega1 stays a symbol until the end: it only ever divides (a monomial 1/_omega1), so
    # every expression remains a Laurent polynomial in E.  Substituting a non-monomial
    # omega1(a) early lets sympy.expand merge E**-n into a sum in the denominator (wrong
    # secular terms for g = u^3 + u^5); and a negative omega1 (softening g) is allowed.
    W1 = sp.Symbol("_omega1", real=True, nonzero=True)
    deltas = [None, None] + [sp.Symbol(f"_delta{k}") for k in range(2, order + 1)]
    solved = {}
    omega1 = None
    us = [S.a * (E + 1 / E) / 2]
    for k in range(1, order + 1):
        U = [x.subs(solved) for x in us] + [sp.S.Zero] * (order + 1 - len(us))
        Gk1 = substitute_series(gterms, U, [sp.S.Zero] * (order + 1), k - 1, eps=alpha_m)[k - 1]
        R = U[k - 1] + Gk1 / W1
        for j in range(2, k + 1):
            R -= deltas[j] * _D(_D(U[k - j]))
        R = sp.expand(R.subs(solved))
        sec = sp.expand(R.coeff(E, 1))
        unknown = W1 if k == 1 else deltas[k]
        sol = sp.solve(sec, unknown, dict=True)
        if len(sol) != 1:
            raise ValueError("`oscillator`: the modified LP secular condition has no unique "
                             f"solution at order {k} ({sec} = 0); is g(u) odd and nonlinear?")
        if k == 1:
            omega1 = sp.simplify(sol[0][W1])
        else:
            solved[unknown] = sp.expand(sol[0][unknown])     # a polynomial in 1/_omega1
            R = sp.expand(R.subs(solved))
        us.append(_zero_at_start(_particular_tau(R, 1)))
    omega1 = tidy(omega1)
    dvals = tuple(sp.simplify(solved[deltas[k]].subs(W1, omega1)) for k in range(2, order + 1))
    w0sq = osc.omega0**2
    alpha = S.eps * omega1 / (w0sq + S.eps * omega1)
    factor = sp.S.One + sum(d * alpha_m**k for k, d in enumerate(dvals, start=2))
    freq2 = (w0sq + S.eps * omega1) * factor.subs(alpha_m, alpha)
    terms = tuple(to_real(x, (E,), (S.tau,), tidy=lambda c: tidy(c.subs(W1, omega1)))
                  for x in us)
    return ModifiedLindstedtPoincare(oscillator=osc, order=order, omega1=omega1, deltas=dvals,
                                     alpha=alpha, factor=factor, frequency_squared=freq2,
                                     frequency=sp.sqrt(freq2), terms=terms)
