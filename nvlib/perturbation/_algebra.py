"""Shared symbolic machinery: Laurent polynomials in phase generators, eps-series, numerics.

Every perturbation method here works with *exponential* harmonics.  A generator symbol
``g`` stands for ``exp(i theta)`` of one phase (``theta = omega0 t``, ``tau``, ``beta`` ...);
an expression is a Laurent polynomial in the generators whose coefficients hold the
amplitudes and parameters.  Products of harmonics are then plain polynomial products,
``d/dtheta`` is ``i g d/dg``, secular terms are the coefficient of one monomial, the
particular solution of ``(D^2 + omega0^2) y = c g^n`` is one division, and the real form
is recovered at the end by pairing ``g^n`` with ``g^-n``.  Nothing here knows about one
degree of freedom: a second mode is one more amplitude symbol and one more generator.
"""
from __future__ import annotations

import keyword
import re
from collections import defaultdict

import numpy as np
import sympy as sp

from ._symbols import eps as EPS

I = sp.I


# ---------------------------------------------------------------------------------------
# splitting expressions
# ---------------------------------------------------------------------------------------
def terms_of(expr):
    """Additive terms of ``expand(expr)``."""
    return sp.Add.make_args(sp.expand(expr))


def by_power(expr, x, *, expanded=False):
    """``{n: coefficient of x**n}`` of a Laurent polynomial in ``x`` (integer n)."""
    out = defaultdict(lambda: sp.S.Zero)
    for term in (sp.Add.make_args(expr) if expanded else terms_of(expr)):
        c, n = term.as_coeff_exponent(x)
        if c.has(x) or not (n.is_Integer):
            raise _NotLaurent(x, term)
        out[int(n)] += c
    return dict(out)


def harmonics(expr, gens, *, expanded=False):
    """``{(n1, n2, ...): coefficient}`` of a Laurent polynomial in the generators."""
    out = defaultdict(lambda: sp.S.Zero)
    for term in (sp.Add.make_args(expr) if expanded else terms_of(expr)):
        key = []
        c = term
        for g in gens:
            c, n = c.as_coeff_exponent(g)
            if not n.is_Integer:
                raise _NotLaurent(g, term)
            key.append(int(n))
        if any(c.has(g) for g in gens):
            raise _NotLaurent(gens, term)
        out[tuple(key)] += c
    return dict(out)


class _NotLaurent(ValueError):
    def __init__(self, x, term):
        super().__init__(f"internal: {term} is not a Laurent monomial in {x}")


def is_zero(expr):
    """Robust zero test for sums of rational functions (expand, then cancel)."""
    e = sp.expand(expr)
    if e == 0:
        return True
    return sp.cancel(sp.together(e)) == 0


def eps_coefficients(expr, order, eps=EPS):
    """``[c0, c1, ..., c_order]`` of the Taylor expansion of ``expr`` in ``eps``.

    Polynomials in eps are split term by term; other dependence (eps in a denominator,
    from a detuned forcing frequency for instance) is expanded with ``sympy.series``.
    Raises ValueError if the expression is singular at eps = 0.
    """
    expr = sp.expand(expr)
    if not expr.has(eps):
        return [expr] + [sp.S.Zero] * order
    try:
        parts = by_power(expr, eps, expanded=True)
        if min(parts) < 0:
            raise ValueError("negative power")
    except ValueError:
        ser = sp.series(expr, eps, 0, order + 1).removeO()
        parts = by_power(ser, eps)
        if parts and min(parts) < 0:
            raise ValueError(f"the expression {expr} is singular at eps = 0") from None
    return [sp.expand(parts.get(k, sp.S.Zero)) for k in range(order + 1)]


# ---------------------------------------------------------------------------------------
# truncated eps-series (lists of coefficients)
# ---------------------------------------------------------------------------------------
def series_mul(s1, s2, order):
    out = []
    for k in range(order + 1):
        acc = sp.S.Zero
        for i in range(k + 1):
            j = k - i
            if i < len(s1) and j < len(s2) and s1[i] != 0 and s2[j] != 0:
                acc += sp.expand(s1[i] * s2[j])
        out.append(acc)
    return out


def series_powers(s, n, order):
    """``[s**0, s**1, ..., s**n]`` as truncated series."""
    powers = [[sp.S.One] + [sp.S.Zero] * order]
    for _ in range(n):
        powers.append(series_mul(powers[-1], s, order))
    return powers


def polynomial_terms(expr, u, v):
    """``{(m, n): coefficient}`` of ``expr`` as a polynomial in ``u`` and ``v``.

    Raises ValueError (naming the oscillator's nonlinearity) when it is not polynomial.
    """
    try:
        poly = sp.Poly(sp.expand(expr), u, v)
    except sp.PolynomialError:
        raise ValueError("not polynomial") from None
    out = {}
    for (m, n), c in poly.terms():
        if c.has(u) or c.has(v):
            raise ValueError("not polynomial")
        out[(m, n)] = c
    return out


def substitute_series(pterms, U, V, order, eps=EPS):
    """eps-series of ``F(U, V)`` with ``F = sum c_mn(eps) u^m v^n`` and series U, V."""
    return substitute_series_multi(pterms, [U, V], order, eps)


def substitute_series_multi(pterms, series, order, eps=EPS):
    """eps-series of ``sum_e c_e(eps) prod_j x_j**e_j`` for variables given as eps-series.

    ``pterms`` maps exponent tuples (one entry per variable) to coefficients; ``series``
    holds one truncated series per variable.
    """
    nvar = len(series)
    maxdeg = [max((e[j] for e in pterms), default=0) for j in range(nvar)]
    powers = [series_powers(series[j], maxdeg[j], order) for j in range(nvar)]
    total = [sp.S.Zero] * (order + 1)
    for e, c in pterms.items():
        prod = eps_coefficients(c, order, eps)
        for j, ej in enumerate(e):
            if ej:
                prod = series_mul(prod, powers[j][ej], order)
        total = [x + y for x, y in zip(total, prod)]
    return [sp.expand(x) for x in total]


# ---------------------------------------------------------------------------------------
# conjugation, real form
# ---------------------------------------------------------------------------------------
def conjugate(expr, swaps=(), inverse=()):
    """Complex conjugate assuming real parameters.

    ``swaps`` are pairs of symbols exchanged (A <-> Abar), ``inverse`` generators g -> 1/g
    (``g = exp(i theta)`` with real theta).
    """
    repl = {I: -I}
    for x, y in swaps:
        repl[x] = y
        repl[y] = x
    for g in inverse:
        repl[g] = 1 / g
    return expr.xreplace(repl)


def real_imag(expr):
    """``(re, im)`` of an expression whose symbols are all real.

    Terms linear in ``I`` after expansion are split directly (fast path); anything else
    (``exp(I*phi)`` ...) goes through ``as_real_imag``.
    """
    expr = sp.expand(expr)
    re_, im_ = sp.S.Zero, sp.S.Zero
    for term in sp.Add.make_args(expr):
        if not term.has(I):
            re_ += term
            continue
        co = term.coeff(I)
        if co != 0 and not co.has(I) and sp.expand(co * I - term) == 0:
            im_ += co
        else:
            r, i_ = term.as_real_imag()
            re_ += r
            im_ += i_
    return sp.expand(re_), sp.expand(im_)


def to_real(expr, gens, phases, tidy=None):
    """Real trigonometric form of a real-valued Laurent polynomial in ``gens``.

    ``gens[i]`` stands for ``exp(I*phases[i])``.  Each pair ``c g^n + c' g^-n`` becomes
    ``(c + c') cos(n theta) + i (c - c') sin(n theta)``.
    """
    tidy = tidy or (lambda e: e)
    groups = harmonics(expr, gens)
    out = sp.S.Zero
    seen = set()
    for key in sorted(groups, key=lambda k: (sum(abs(x) for x in k), k)):
        if key in seen:
            continue
        neg = tuple(-x for x in key)
        seen.add(key)
        seen.add(neg)
        c = groups[key]
        if all(x == 0 for x in key):
            out += tidy(real_imag(c)[0])
            continue
        # orient so that the first non-zero index is positive
        first = next(x for x in key if x != 0)
        if first < 0:
            key, neg = neg, key
        c, cn = groups.get(key, sp.S.Zero), groups.get(neg, sp.S.Zero)
        theta = sum(n * ph for n, ph in zip(key, phases))
        cos_c = sp.expand(c + cn)
        sin_c = sp.expand(I * (c - cn))
        out += tidy(cos_c) * sp.cos(theta) + tidy(sin_c) * sp.sin(theta)
    return out


def tidy(expr):
    """Compact display form (factor each coefficient; cheap on the small sums here)."""
    expr = sp.expand(expr)
    if expr == 0:
        return sp.S.Zero
    try:
        return sp.factor(expr)
    except Exception:      # pragma: no cover - factor is robust on these polynomials
        return expr


def collect_tidy(expr, syms):
    """Collect ``expr`` in powers of ``syms`` with factored coefficients."""
    expr = sp.expand(expr)
    return sp.collect(expr, syms, evaluate=True, func=tidy)


# ---------------------------------------------------------------------------------------
# numerics
# ---------------------------------------------------------------------------------------
def keyword_of(sym):
    """Keyword under which a parameter symbol is given to numeric functions."""
    if sym == EPS:
        return "eps"
    name = re.sub(r"\W", "_", sym.name)
    if not name.isidentifier() or keyword.iskeyword(name):
        name = name + "_"
    return name


class NumericFunction:
    """A lambdified sympy expression called as ``f(*args, **params)``.

    Positional arguments are the independent variables (amplitude, time ...), keywords
    the parameters, by name (``eps`` for the bookkeeping parameter epsilon).  Arrays
    broadcast; every parameter must be given.

    Attributes
    ----------
    expr : sympy.Expr
        The expression evaluated.
    args : tuple of Symbol
    params : tuple of str
        Keyword names of the parameters.
    """

    def __init__(self, expr, args, name="f", definitions=None, fixed=None, known=()):
        expr = sp.sympify(expr)
        if definitions:
            expr = expr.subs(definitions)
        if fixed:
            expr = expr.subs(fixed)
        self.expr = expr
        self.name = name
        self.args = tuple(args)
        free = sorted(expr.free_symbols - set(self.args), key=lambda s: s.name)
        self._param_syms = tuple(free)
        self.params = tuple(keyword_of(s) for s in free)
        # parameters of the problem that this expression happens not to contain
        self._known = frozenset(keyword_of(s) if isinstance(s, sp.Symbol) else s
                                for s in known)
        self._f = sp.lambdify(self.args + self._param_syms, expr, modules="numpy")

    def __call__(self, *args, **params):
        if len(args) != len(self.args):
            names = ", ".join(str(s) for s in self.args)
            raise ValueError(f"{self.name} takes {len(self.args)} positional argument(s) "
                             f"({names}), got {len(args)}.")
        aliases = {"epsilon": "eps"}
        params = {aliases.get(k, k): val for k, val in params.items()}
        unknown = sorted(set(params) - set(self.params) - self._known)
        if unknown:
            raise ValueError(f"Unknown parameter(s) {unknown} for {self.name}; it takes "
                             f"{list(self.params)}.")
        missing = [p for p in self.params if p not in params]
        if missing:
            raise ValueError(f"{self.name} needs values for the parameter(s) {missing}.")
        values = [np.asarray(x, dtype=float) for x in args]
        pvals = [params[p] if np.isscalar(params[p]) else np.asarray(params[p], dtype=float)
                 for p in self.params]
        with np.errstate(all="ignore"):
            out = self._f(*values, *pvals)
        out = np.asarray(out)
        if out.dtype.kind == "c" and np.allclose(out.imag, 0):
            out = out.real
        # arguments and array-valued parameters broadcast together
        shape = np.broadcast_shapes(*(np.shape(x) for x in (*values, *pvals)))
        out = np.broadcast_to(out, shape) if out.shape != shape else out
        return out.item() if out.ndim == 0 else np.array(out)

    def __repr__(self):
        args = ", ".join(str(s) for s in self.args)
        return f"NumericFunction({self.name}({args}; {', '.join(self.params)}))"


def check_order(order, allowed, method):
    """Validate ``order`` (an int in ``allowed``) for ``method``."""
    ok = (isinstance(order, (int, np.integer)) and not isinstance(order, bool)
          and int(order) in allowed)
    if not ok:
        lo, hi = min(allowed), max(allowed)
        values = f"{lo}" if lo == hi else (f"{lo} or {hi}" if hi == lo + 1
                                           else f"an integer from {lo} to {hi}")
        raise ValueError(f"`order` must be {values} for {method}, got {order!r}.")
    return int(order)


def short(expr, width=60):
    """``str(expr)`` cut to ``width`` characters (for short reprs)."""
    text = str(expr)
    return text if len(text) <= width else text[:width - 3] + "..."


def latex_rows(rows):
    """``$$\\begin{aligned} lhs &= rhs \\\\ ... \\end{aligned}$$`` of (lhs, rhs) pairs."""
    body = r" \\ ".join(f"{sp.latex(l)} &= {sp.latex(r)}" for l, r in rows)
    return r"$$\begin{aligned}" + body + r"\end{aligned}$$"
