r"""Method of normal forms (lecture 3.9): near-identity transformations and the Hopf normal form.

**Oscillator normal form.**  With the complex variable :math:`\zeta = (u - iv/\omega_0)/2`
(:math:`u = \zeta + \bar\zeta`, :math:`v = i\omega_0(\zeta - \bar\zeta)`) the oscillator
becomes :math:`\dot\zeta = i\omega_0\zeta - \tfrac{i}{2\omega_0}F(u, v)`.  The
near-identity transformation :math:`\zeta = \eta + \sum_k\varepsilon^k h_k(\eta, \bar\eta)`
is chosen order by order to remove every *non-resonant* monomial
:math:`\eta^m\bar\eta^n` (:math:`m - n \ne 1`): the homological equation

.. math:: i\omega_0(m - n - 1)\,h_{k,mn} = R_{k,mn}

is solved for them, and only the resonant terms :math:`\eta^{n+1}\bar\eta^n =
\eta|\eta|^{2n}` stay in :math:`\dot\eta = i\omega_0\eta + \sum_k\varepsilon^k g_k`.  With
:math:`\eta = \tfrac12 a e^{i\theta}` the normal form gives :math:`\dot a` and
:math:`\dot\theta = \omega(a)`; for the Duffing oscillator
:math:`\omega = \omega_0 + \tfrac{3\varepsilon\alpha a^2}{8\omega_0} + O(\varepsilon^2)`
(Nayfeh 1993, *Method of Normal Forms*, ch. 2; Nayfeh & Balachandran 1995, sec. 2.5).

**Hopf normal form.**  At a Hopf point of a planar system (:math:`\mathrm{tr}J = 0`,
:math:`\det J = \omega^2 > 0`) the linear coordinate change :math:`(x, y) - x^* =
T(\xi, \eta)` with :math:`\xi = x - x^*` brings the system to
:math:`\dot\xi = -\omega\eta + f(\xi, \eta)`, :math:`\dot\eta = \omega\xi + g(\xi, \eta)`,
and the normal form in polar coordinates is

.. math::
    \dot r = (d\mu + a r^2) r, \qquad \dot\theta = \omega + c\mu + b r^2,

with (Guckenheimer & Holmes 1983, Eq. 3.4.11)

.. math::
    a = \tfrac1{16}(f_{\xi\xi\xi} + f_{\xi\eta\eta} + g_{\xi\xi\eta} + g_{\eta\eta\eta})
      + \tfrac1{16\omega}[f_{\xi\eta}(f_{\xi\xi} + f_{\eta\eta})
      - g_{\xi\eta}(g_{\xi\xi} + g_{\eta\eta}) - f_{\xi\xi}g_{\xi\xi} + f_{\eta\eta}g_{\eta\eta}].

``b`` comes from the complex form :math:`c_1 = a + ib` (Kuznetsov 2004, Eq. 3.20).  The
first Lyapunov coefficient :math:`\ell_1 = a/\omega` = Re(c_1)/omega; its value depends on
the scaling of the coordinates (here: :math:`\xi = x - x^*`, so r is the amplitude of the
first state), its sign does not: a < 0 supercritical (a stable limit cycle of amplitude
:math:`\sqrt{-d\mu/a}`), a > 0 subcritical.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import (NumericFunction, check_order, conjugate, harmonics, latex_rows, short,
                       polynomial_terms, real_imag, substitute_series)
from .oscillator import check_oscillator, require_polynomial
from .slow_flow import SlowFlow
from ..results import Result

__all__ = ["normal_form", "NormalForm", "normal_form_hopf", "HopfNormalForm"]

I = sp.I
eta, etab = sp.symbols("eta etabar")
#: Bifurcation parameter of normal_form_hopf, measured from its critical value.
mu = sp.Symbol("mu", real=True)
r = sp.Symbol("r", positive=True)


@dataclass(frozen=True, repr=False)
class NormalForm(Result):
    r"""Result of :func:`normal_form`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    normal_form : sympy.Expr
        :math:`\dot\eta` (resonant terms only), in the symbols ``eta``, ``etabar``.
    transformation : sympy.Expr
        :math:`\zeta = \eta + \sum_k\varepsilon^k h_k(\eta, \bar\eta)`.
    a_dot, phase_dot : sympy.Expr
        :math:`\dot a` and :math:`\dot\beta = \dot\theta - \omega_0` with
        :math:`\eta = \tfrac12 a e^{i\theta}`.
    frequency : sympy.Expr
        :math:`\omega(a) = \omega_0 + \dot\beta`.
    displacement : sympy.Expr
        :math:`u = \zeta + \bar\zeta` at :math:`\eta = \tfrac12 a e^{i\theta}`, theta = 0
        (the peak displacement, for :meth:`frequency_initial_amplitude`).
    slow_flow : SlowFlow
    """

    oscillator: object
    order: int
    normal_form: sp.Expr
    transformation: sp.Expr
    a_dot: sp.Expr
    phase_dot: sp.Expr
    frequency: sp.Expr
    displacement: sp.Expr
    slow_flow: SlowFlow = field(hash=False)

    def __repr__(self):
        return (f"NormalForm({self.oscillator.name}, order {self.order}: omega = "
                f"{short(self.frequency)})")

    def _repr_latex_(self):
        return latex_rows([(sp.Symbol(r"\dot{\eta}"), self.normal_form),
                           (sp.Symbol(r"\zeta"), self.transformation)])

    @cached_property
    def frequency_numeric(self):
        return NumericFunction(self.frequency, (S.a,), name="omega",
                               known=self.oscillator.parameters)

    def frequency_initial_amplitude(self):
        """Frequency as a function of the peak displacement u(0) = a (the LP convention)."""
        from .multiple_scales import _reexpand
        return _reexpand(self.frequency, self.displacement, self.order)

    def plot(self, ax=None, **kwargs):
        """Backbone omega(a); see :meth:`SlowFlow.plot`."""
        return self.slow_flow.plot(ax=ax, **kwargs)


def normal_form(oscillator, order=2):
    r"""Normal form of a free oscillator by near-identity transformations.

    Parameters
    ----------
    oscillator : Oscillator
        Autonomous, polynomial nonlinearity (damping and self-excitation allowed).
    order : int
        1 to 3 (powers of epsilon).

    Returns
    -------
    NormalForm

    Raises
    ------
    ValueError
        For an order outside 1..3, a forced or non-polynomial oscillator.

    Notes
    -----
    Nayfeh (1993), *Method of Normal Forms*, ch. 2; Nayfeh & Balachandran (1995),
    sec. 2.5; lecture 19.  The amplitude ``a`` is that of :math:`\eta`; the transformation
    adds first-harmonic terms to u at higher order, so compare frequencies through
    :meth:`NormalForm.frequency_initial_amplitude`.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, normal_form, u, eps
    >>> normal_form(Oscillator.from_expression(-u - eps*u**3), 1).frequency
    3*a**2*epsilon/8 + 1
    """
    check_oscillator(oscillator)
    order = check_order(order, range(1, 4), "normal_form")
    if not oscillator.is_autonomous:
        raise ValueError("`oscillator`: normal_form needs an autonomous oscillator (no "
                         "forcing).")
    require_polynomial(oscillator, "normal_form")
    return _normal_form(oscillator, order)


@lru_cache(maxsize=32)
def _normal_form(osc, order):
    w0 = osc.omega0
    pterms = polynomial_terms(osc.rhs, S.u, S.v)
    # N(zeta) = -i F / (2 omega0) as a polynomial in u, v
    nterms = {k: sp.expand(-I * c / (2 * w0)) for k, c in pterms.items()}

    def conj(e):
        return conjugate(e, swaps=((eta, etab),))

    hs, gs = [sp.S.Zero], [sp.S.Zero]
    for k in range(1, order + 1):
        Z = [eta] + [hs[j] for j in range(1, k)] + [sp.S.Zero]
        Zb = [conj(z) for z in Z]
        U = [sp.expand(z + zb) for z, zb in zip(Z, Zb)]
        V = [sp.expand(I * w0 * (z - zb)) for z, zb in zip(Z, Zb)]
        R = substitute_series(nterms, U, V, k)[k]
        for j in range(1, k):
            l = k - j
            R -= sp.diff(hs[j], eta) * gs[l] + sp.diff(hs[j], etab) * conj(gs[l])
        R = sp.expand(R)
        g, h = sp.S.Zero, sp.S.Zero
        for (m, n), c in harmonics(R, (eta, etab)).items():
            if m - n - 1 == 0:
                g += c * eta**m * etab**n
            else:
                h += sp.expand(c / (I * w0 * (m - n - 1))) * eta**m * etab**n
        gs.append(sp.expand(g))
        hs.append(sp.expand(h))
    nf = sp.expand(I * w0 * eta + sum(S.eps**k * g for k, g in enumerate(gs)))
    trans = sp.expand(eta + sum(S.eps**k * h for k, h in enumerate(hs)))
    # polar form: eta = a/2 e^{i theta};  a'/a + i theta' = eta'/eta
    ratio = sp.expand((nf - I * w0 * eta) / eta)
    ratio = sp.expand(ratio.subs({eta: S.a / 2, etab: S.a / 2}))
    re_, im_ = real_imag(ratio)
    a_dot = sp.collect(sp.expand(S.a * re_), [S.eps], func=sp.expand)
    phase_dot = sp.collect(im_, [S.eps], func=sp.expand)
    disp = sp.expand((trans + conj(trans)).subs({eta: S.a / 2, etab: S.a / 2}))
    slow = SlowFlow(a_dot=a_dot, phase_dot=phase_dot, phase=S.beta, omega0=w0,
                    parameters=osc.parameters,
                    label=f"normal form, order {order}")
    return NormalForm(oscillator=osc, order=order, normal_form=nf, transformation=trans,
                      a_dot=a_dot, phase_dot=phase_dot, frequency=sp.expand(w0 + phase_dot),
                      displacement=disp, slow_flow=slow)


# ---------------------------------------------------------------------------------------
# Hopf normal form of a planar system
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class HopfNormalForm(Result):
    r"""Result of :func:`normal_form_hopf`.

    Attributes
    ----------
    omega : sympy.Expr
        Frequency at the Hopf point, :math:`\sqrt{\det J}`.
    a, b : sympy.Expr
        Cubic coefficients of :math:`\dot r = (d\mu + ar^2)r`,
        :math:`\dot\theta = \omega + c\mu + br^2` (a by Guckenheimer & Holmes 3.4.11).
    c1 : sympy.Expr
        :math:`a + ib` from the complex formula (Kuznetsov 2004, Eq. 3.20).
    l1 : sympy.Expr
        First Lyapunov coefficient :math:`a/\omega` in the same coordinates.
    d, c : sympy.Expr or None
        :math:`d\,\mathrm{Re}\lambda/d\mu` and :math:`d\,\mathrm{Im}\lambda/d\mu` at the
        critical value (None without a parameter).
    param, critical_value : sympy objects or None
    criticality : str
        "supercritical" (a < 0), "subcritical" (a > 0), "degenerate" (a = 0) or
        "undetermined" (the sign depends on the parameters).
    transform : sympy.Matrix
        T of (x, y) - x* = T (xi, eta).
    """

    omega: sp.Expr
    a: sp.Expr
    b: sp.Expr
    c1: sp.Expr
    l1: sp.Expr
    d: object
    c: object
    param: object
    critical_value: object
    criticality: str
    transform: sp.Matrix = field(hash=False)

    def __repr__(self):
        return (f"HopfNormalForm(omega = {short(self.omega, 30)}, a = {short(self.a, 40)}, "
                f"l1 = {short(self.l1, 40)}, "
                f"{self.criticality})")

    @property
    def normal_form(self):
        r"""``(r', theta')`` of the polar normal form, mu measured from the critical value."""
        d = self.d if self.d is not None else sp.S.Zero
        c = self.c if self.c is not None else sp.S.Zero
        return (sp.expand((d * mu + self.a * r**2) * r), sp.expand(self.omega + c * mu +
                                                                   self.b * r**2))

    @property
    def limit_cycle_amplitude(self):
        r""":math:`r = \sqrt{-d\mu/a}` (mu measured from the critical value), or None."""
        if self.d is None or self.a == 0:
            return None
        return sp.sqrt(-self.d * mu / self.a)

    def _repr_latex_(self):
        rdot, thdot = self.normal_form
        return latex_rows([(sp.Symbol(r"\dot{r}"), rdot), (sp.Symbol(r"\dot{\theta}"), thdot),
                           (sp.Symbol(r"\ell_1"), self.l1)])

    def plot(self, mu_range, ax=None, **params):
        """Bifurcation diagram: equilibrium (r = 0) and limit-cycle amplitude against mu
        (measured from the critical value); stable solid, unstable dashed."""
        from ..plotting import get_ax, plot_branch
        if self.d is None:
            raise ValueError("plot needs the bifurcation parameter (normal_form_hopf(..., "
                             "param=...)).")
        ax = get_ax(ax)
        m = np.linspace(*mu_range, 400) if np.size(mu_range) == 2 else np.asarray(mu_range)
        # a and d may depend on different parameters: accept the union of both
        known = sp.sympify(self.d).free_symbols | sp.sympify(self.a).free_symbols
        d = float(NumericFunction(self.d, (), "d", known=known)(**params))
        a = float(NumericFunction(self.a, (), "a", known=known)(**params))
        lines = plot_branch(m, np.zeros_like(m), d * m < 0, ax=ax, color="k",
                            label="equilibrium")
        if a == 0:                       # degenerate: no cubic limit-cycle branch
            rc = np.full(m.shape, np.nan)
        else:
            with np.errstate(invalid="ignore"):
                rc = np.sqrt(-d * m / a)
        ok = np.isfinite(rc)
        if ok.any():
            lines += plot_branch(m[ok], rc[ok], np.full(ok.sum(), a < 0), ax=ax,
                                 label="limit cycle")
        ax.set_xlabel("μ − μc")
        ax.set_ylabel("amplitude r")
        return lines


def normal_form_hopf(rhs, states, param=None, critical_value=None, equilibrium=None):
    r"""Hopf normal form and first Lyapunov coefficient of a planar system.

    Parameters
    ----------
    rhs : (sympy.Expr, sympy.Expr)
        :math:`\dot x = F(x, y)`, :math:`\dot y = G(x, y)` (polynomial or smooth: the
        third-order Taylor terms are used).
    states : (Symbol, Symbol)
        The state symbols (x, y).
    param : Symbol, optional
        Bifurcation parameter; gives d and c.
    critical_value : optional
        Value of ``param`` at the Hopf point; solved from tr J = 0 when omitted.
    equilibrium : (expr, expr), optional
        The equilibrium (default the origin); may depend on ``param``.

    Returns
    -------
    HopfNormalForm

    Raises
    ------
    ValueError
        If ``rhs``/``states`` are not pairs, the point is not an equilibrium, or it is not
        a Hopf point (tr J != 0 or det J <= 0) for the given or any critical value.

    Notes
    -----
    Guckenheimer & Holmes (1983), sec. 3.4, Eq. (3.4.11); Kuznetsov (2004), sec. 3.5;
    Nayfeh & Balachandran (1995), sec. 3.3; lecture 19.

    Examples
    --------
    >>> import sympy as sp
    >>> from nvlib.perturbation import normal_form_hopf
    >>> x, y, m = sp.symbols("x y m", real=True)
    >>> hopf = normal_form_hopf((y, -x + (m - x**2)*y), (x, y), param=m)
    >>> hopf.a, hopf.d, hopf.criticality
    (-1/8, 1/2, 'supercritical')
    """
    if len(tuple(rhs)) != 2 or len(tuple(states)) != 2:
        raise ValueError("`rhs` and `states` must be pairs (a planar system).")
    F = tuple(sp.sympify(e) for e in rhs)
    X = tuple(states)
    if not all(isinstance(s, sp.Symbol) for s in X):
        raise ValueError(f"`states` must be two sympy Symbols, got {states!r}.")
    if param is not None and not isinstance(param, sp.Symbol):
        raise ValueError(f"`param` must be a sympy Symbol, got {param!r}.")
    eq = ((sp.S.Zero, sp.S.Zero) if equilibrium is None
          else tuple(sp.sympify(e) for e in equilibrium))
    if len(eq) != 2:
        raise ValueError("`equilibrium` must be a pair (x*, y*).")
    return _hopf(F, X, param, None if critical_value is None else sp.sympify(critical_value),
                 eq)


@lru_cache(maxsize=32)
def _hopf(F, X, par, crit, eq):
    x, y = X
    at_eq = {x: eq[0], y: eq[1]}
    Fm = sp.Matrix(F)
    if any(sp.simplify(e.subs(at_eq)) != 0 for e in Fm):
        raise ValueError(f"`equilibrium` {eq} is not an equilibrium of `rhs`.")
    Jsym = Fm.jacobian([x, y]).subs(at_eq)
    if par is not None and crit is None:
        cands = sp.solve(sp.simplify(Jsym.trace()), par)
        cands = [c for c in cands if sp.simplify(Jsym.det().subs(par, c)).is_positive is not False]
        if not cands:
            raise ValueError("`rhs`: no critical value of the parameter with tr J = 0 and "
                             "det J > 0 (no Hopf point).")
        crit = cands[0]
    sub_c = {par: crit} if par is not None else {}
    J = sp.simplify(Jsym.subs(sub_c))
    tr, det = sp.simplify(J.trace()), sp.simplify(J.det())
    if tr != 0:
        raise ValueError(f"`rhs`: tr J = {tr} != 0 at the equilibrium: not a Hopf point.")
    if det.is_positive is False or det == 0:
        raise ValueError(f"`rhs`: det J = {det} must be positive at a Hopf point.")
    w = sp.sqrt(det)
    j11, j12 = J[0, 0], J[0, 1]
    T = sp.Matrix([[1, 0], [-j11 / j12, -w / j12]])
    xi, et = sp.symbols("xi eta_h", real=True)
    new = T * sp.Matrix([xi, et])
    eqc = [sp.sympify(e).subs(sub_c) for e in eq]
    repl = {x: eqc[0] + new[0], y: eqc[1] + new[1]}
    G = sp.simplify(T.inv()) * Fm.subs(sub_c).subs(repl, simultaneous=True)
    lin = sp.Matrix([[0, -w], [w, 0]]) * sp.Matrix([xi, et])
    at0 = {xi: 0, et: 0}
    Jn = G.jacobian([xi, et]).subs(at0)
    if sp.simplify(Jn - sp.Matrix([[0, -w], [w, 0]])) != sp.zeros(2, 2):
        raise RuntimeError("internal: canonical transformation failed")
    f = G[0] - lin[0]
    g = G[1] - lin[1]

    def D(e, *vs):
        return sp.simplify(sp.diff(e, *vs).subs(at0))

    fxx, fxy, fyy = D(f, xi, xi), D(f, xi, et), D(f, et, et)
    gxx, gxy, gyy = D(g, xi, xi), D(g, xi, et), D(g, et, et)
    a = ((D(f, xi, xi, xi) + D(f, xi, et, et) + D(g, xi, xi, et) + D(g, et, et, et)) / 16
         + (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / (16 * w))
    a = sp.simplify(a)
    # complex form: z = xi + i eta, z' = i w z + gc(z, zbar)
    z, zb = sp.symbols("z zbar")
    gc = (f + I * g).subs({xi: (z + zb) / 2, et: (z - zb) / (2 * I)}, simultaneous=True)
    z0 = {z: 0, zb: 0}

    def Dz(*vs):
        return sp.simplify(sp.diff(gc, *vs).subs(z0))

    g20, g11, g02, g21 = Dz(z, z), Dz(z, zb), Dz(zb, zb), Dz(z, z, zb)
    cj = lambda e: conjugate(e)  # noqa: E731 (parameters are real)
    c1 = sp.expand(I / (2 * w) * (g20 * g11 - 2 * g11 * cj(g11) - g02 * cj(g02) / 3) + g21 / 2)
    re_c1, im_c1 = real_imag(c1)
    re_c1, b = sp.simplify(re_c1), sp.simplify(im_c1)
    if sp.simplify(re_c1 - a) != 0:
        raise RuntimeError("internal: Guckenheimer-Holmes and complex formulas disagree")
    d = c = None
    if par is not None:
        Jp = Fm.jacobian([x, y]).subs({x: eq[0], y: eq[1]})
        d = sp.simplify(sp.diff(Jp.trace(), par).subs(sub_c) / 2)
        c = sp.simplify(sp.diff(Jp.det(), par).subs(sub_c) / (2 * w))
    if a.is_negative:
        crit_s = "supercritical"
    elif a.is_positive:
        crit_s = "subcritical"
    elif a == 0:
        crit_s = "degenerate"
    else:
        crit_s = "undetermined"
    return HopfNormalForm(omega=sp.simplify(w), a=a, b=b, c1=sp.simplify(c1),
                          l1=sp.simplify(a / w), d=d, c=c, param=par, critical_value=crit,
                          criticality=crit_s, transform=T)
