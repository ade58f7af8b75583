r"""The description every perturbation method takes: a weakly nonlinear oscillator.

.. math::

    \ddot u + \omega_0^2 u = F(u, \dot u, t; \varepsilon)
      = \varepsilon F_1(u, \dot u, t) + \varepsilon^2 F_2(u, \dot u, t) + \dots
        \;[+\, F_0(t)]

The bookkeeping parameter :math:`\varepsilon` marks the order of every nonlinear, damping
and parametric term; the only term allowed at :math:`\varepsilon^0` is a *hard* external
forcing :math:`F_0(t)` (Eq. 1.3.9), all others must carry a power of epsilon (Eq. 1.3.8 is
the soft ordering).  Time enters through :math:`\cos(n\Omega t + \phi)` and
:math:`\sin(n\Omega t + \phi)` of one forcing frequency :math:`\Omega`: a term free of
``u`` and ``v`` is an external forcing, a term proportional to ``u`` a parametric one.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from numbers import Number

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import by_power, keyword_of, latex_rows, polynomial_terms, short

__all__ = ["Oscillator", "Forcing"]

_DAMPING_LAWS = ("viscous", "quadratic", "coulomb")


def _as_expr(name, value, default=None, *, positive=False):
    """sympify a parameter; floats become exact rationals; None gives ``default``."""
    if value is None:
        return default
    if isinstance(value, bool):
        raise ValueError(f"`{name}` must be a number or a sympy expression, got {value!r}.")
    if isinstance(value, (Number, np.number)) and not isinstance(value, sp.Basic):
        if isinstance(value, (complex, np.complexfloating)) or not np.isfinite(float(value)):
            raise ValueError(f"`{name}` must be a finite real number, got {value!r}.")
        if isinstance(value, (float, np.floating)):
            value = sp.nsimplify(float(value), rational=True)
        elif float(value).is_integer():
            value = sp.Integer(int(value))
        else:
            value = sp.nsimplify(value, rational=True)
    try:
        expr = sp.sympify(value)
    except (sp.SympifyError, TypeError):
        raise ValueError(f"`{name}` must be a number or a sympy expression, "
                         f"got {value!r}.") from None
    if positive and expr.is_positive is False:
        raise ValueError(f"`{name}` must be positive, got {expr}.")
    return expr


@dataclass(frozen=True)
class Forcing:
    """One time-dependent term of the right-hand side.

    Attributes
    ----------
    kind : {"external", "parametric", "other"}
        ``external``: free of u and v; ``parametric``: proportional to u (a stiffness
        modulation); ``other``: any other product with u, v (e.g. ``v cos Omega t``).
    frequency : sympy.Expr
        Frequency of the harmonic, an integer multiple of the base frequency.
    order : int
        Power of epsilon that multiplies it (0: hard forcing).
    term : sympy.Expr
        The term as it appears in the right-hand side.
    """

    kind: str
    frequency: sp.Expr
    order: int
    term: sp.Expr


@dataclass(frozen=True, repr=False)
class Oscillator:
    r"""One-degree-of-freedom oscillator :math:`\ddot u + \omega_0^2 u = F(u, \dot u, t)`.

    Build it with a helper (:meth:`duffing`, :meth:`quadratic_cubic`, :meth:`van_der_pol`,
    :meth:`rayleigh`, :meth:`mathieu`, :meth:`pendulum`, :meth:`damped`) or from any
    expression (:meth:`from_expression`, :meth:`small_amplitude`).  Instances are
    immutable and hashable, so derivations on them are cached.

    Parameters
    ----------
    omega0 : number or sympy expression
        Linear natural frequency (rad/s), positive.
    rhs : sympy expression
        :math:`F(u, v, t; \varepsilon)` in the canonical symbols ``u``, ``v`` (velocity),
        ``t`` and ``eps`` of :mod:`nvlib.perturbation`.
    name : str
        Label for ``repr`` and plots.

    Raises
    ------
    ValueError
        If ``omega0`` is not positive, or the right-hand side has a term of order
        :math:`\varepsilon^0` that depends on u or v, is not a polynomial in eps, or depends
        on time other than through cos/sin of integer multiples of one frequency.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, u, v, eps
    >>> osc = Oscillator.from_expression(-u - eps * u**3)
    >>> osc.omega0, osc.rhs
    (1, -epsilon*u**3)
    """

    omega0: sp.Expr
    rhs: sp.Expr
    name: str = "oscillator"

    def __post_init__(self):
        w0 = _as_expr("omega0", self.omega0, positive=True)
        if w0 is None or w0.free_symbols & {S.u, S.v, S.t, S.eps}:
            raise ValueError("`omega0` must be a positive constant (number or parameter "
                             f"symbol), got {self.omega0!r}.")
        if (w0**2).is_positive is False or w0.is_zero:
            raise ValueError(f"`omega0**2` must be positive, got {w0**2}.")
        rhs = _as_expr("rhs", self.rhs)
        if rhs is None:
            raise ValueError("`rhs` must be a sympy expression in u, v, t and eps.")
        rhs = sp.expand(rhs)
        object.__setattr__(self, "omega0", w0)
        object.__setattr__(self, "rhs", rhs)
        _structure(self)      # validates the time dependence and the eps ordering

    # -- construction helpers ------------------------------------------------------------
    @classmethod
    def from_expression(cls, acceleration, *, u=None, v=None, t=None, eps=None,
                        omega0=None, name="oscillator"):
        r"""Oscillator from the acceleration :math:`\ddot u = g(u, \dot u, t; \varepsilon)`.

        The linear stiffness is read from the term of order :math:`\varepsilon^0`:
        :math:`g = -\omega_0^2 u + F`, and :math:`\omega_0^2` must be positive.

        Parameters
        ----------
        acceleration : sympy expression
            :math:`\ddot u`, e.g. ``-omega0**2*u - eps*alpha*u**3 - 2*eps*mu*v``.
        u, v, t, eps : sympy Symbol, optional
            The symbols used in ``acceleration`` for displacement, velocity, time and the
            bookkeeping parameter (default: the canonical ones of nvlib.perturbation).
        omega0 : optional
            Natural frequency, if it should not be read as ``sqrt(omega0**2)``.

        Raises
        ------
        ValueError
            For a non-positive :math:`\omega_0^2`, or a term of order
            :math:`\varepsilon^0` other than :math:`-\omega_0^2 u` and an external forcing.

        Examples
        --------
        >>> from nvlib.perturbation import Oscillator, u, v, eps
        >>> Oscillator.from_expression(-4*u + eps*(1 - u**2)*v).omega0
        2
        """
        expr = _as_expr("acceleration", acceleration)
        if expr is None:
            raise ValueError("`acceleration` must be a sympy expression.")
        repl = {}
        for user, canon, label in ((u, S.u, "u"), (v, S.v, "v"), (t, S.t, "t"),
                                   (eps, S.eps, "eps")):
            if user is not None:
                if not isinstance(user, sp.Symbol):
                    raise ValueError(f"`{label}` must be a sympy Symbol, got {user!r}.")
                repl[user] = canon
        expr = sp.expand(expr.xreplace(repl))
        zeroth = sp.expand(expr.subs(S.eps, 0))
        k = -sp.expand(zeroth).coeff(S.u, 1).subs({S.u: 0, S.v: 0})
        rest = sp.expand(zeroth + k * S.u)
        if rest.has(S.u) or rest.has(S.v):
            raise ValueError(
                "`acceleration`: the terms of order eps**0 must be -omega0**2*u plus an "
                f"external forcing of t only, got {zeroth}. Mark the nonlinear, damping and "
                "parametric terms with eps (or use Oscillator.small_amplitude).")
        if k == 0 or k.is_positive is False:
            raise ValueError(f"`acceleration`: omega0**2 = {k} must be positive (the linear "
                             "stiffness of order eps**0 is -omega0**2*u).")
        if omega0 is None:
            omega0 = _sqrt_of_square(k)
        else:
            omega0 = _as_expr("omega0", omega0, positive=True)
            if sp.simplify(omega0**2 - k) != 0:
                raise ValueError(f"`omega0` = {omega0} does not match the linear stiffness "
                                 f"omega0**2 = {k} of `acceleration`.")
        return cls(omega0=omega0, rhs=sp.expand(expr + k * S.u), name=name)

    @classmethod
    def small_amplitude(cls, acceleration, degree, *, u=None, v=None, step=None,
                        name="oscillator"):
        r"""Oscillator from a non-polynomial restoring force, expanded for small amplitude.

        :math:`\ddot u = g(u, \dot u)` is Taylor-expanded in (u, v) to total ``degree``;
        a term of degree m gets the bookkeeping factor :math:`\varepsilon^{(m-1)/s}`
        (``s = step``), i.e. the scaling :math:`u = \varepsilon^{1/s}\hat u`.  ``step=2``
        needs every nonlinear term to have odd degree (pendulum: :math:`\varepsilon
        u^3/6 - \varepsilon^2 u^5/120`); the default is 2 when that holds, else 1
        (:math:`\varepsilon\alpha_2 u^2 + \varepsilon^2\alpha_3 u^3`).  Set ``eps = 1``
        afterwards to read the physical result.

        Raises
        ------
        ValueError
            If ``degree < 2``, ``step`` is not 1 or 2 (or 2 with an even-degree term), or
            the linear part is not :math:`-\omega_0^2 u` with :math:`\omega_0^2 > 0`.
        """
        if not isinstance(degree, (int, np.integer)) or isinstance(degree, bool) or degree < 2:
            raise ValueError(f"`degree` must be an integer >= 2, got {degree!r}.")
        expr = _as_expr("acceleration", acceleration)
        repl = {}
        if u is not None:
            repl[u] = S.u
        if v is not None:
            repl[v] = S.v
        expr = expr.xreplace(repl)
        if expr.has(S.t) or expr.has(S.eps):
            raise ValueError("`acceleration` of small_amplitude must depend on u and v only "
                             "(no t, no eps): the bookkeeping is added here.")
        lam = sp.Dummy("lambda")
        ser = sp.series(expr.subs({S.u: lam * S.u, S.v: lam * S.v}), lam, 0, degree + 1)
        parts = by_power(ser.removeO(), lam)
        if parts.get(0, 0) != 0:
            raise ValueError("`acceleration` must vanish at u = v = 0 (an equilibrium at 0).")
        lin = sp.expand(parts.get(1, 0))
        k = -lin.coeff(S.u)
        if sp.expand(lin + k * S.u) != 0:
            raise ValueError(f"`acceleration`: the linear part must be -omega0**2*u, got {lin} "
                             "(linear damping has no small-amplitude ordering; add it with "
                             "from_expression).")
        odd = all(m % 2 == 1 for m, c in parts.items() if m >= 2 and c != 0)
        if step is None:
            step = 2 if odd else 1
        if step not in (1, 2) or (step == 2 and not odd):
            raise ValueError(f"`step` must be 1, or 2 when all nonlinear terms have odd "
                             f"degree; got {step!r}.")
        rhs = sum(sp.expand(c) * S.eps ** ((m - 1) // step)
                  for m, c in parts.items() if m >= 2)
        return cls.from_expression(lin + rhs, name=name)

    @classmethod
    def duffing(cls, omega0=None, alpha=None, mu=0, f=0, Omega=None, forcing_order=1,
                name="Duffing"):
        r"""Damped, forced Duffing oscillator (Eqs. 1.3.8 and 1.3.9).

        .. math::
            \ddot u + 2\varepsilon\mu\dot u + \omega_0^2 u + \varepsilon\alpha u^3
              = \varepsilon^k f\cos\Omega t

        with ``k = forcing_order`` (1: soft forcing for primary resonance, 0: hard forcing
        for super- and subharmonic resonances).  ``None`` gives the symbols ``omega0``,
        ``alpha`` and ``Omega``; give ``mu``, ``f`` as symbols or numbers.  With nvlib's
        :class:`~nvlib.models.WeaklyForcedDuffing`, ``omega0 = omega_n``, ``mu = zeta
        omega_n``.
        """
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        al = _as_expr("alpha", alpha, sp.Symbol("alpha", real=True))
        mu = _as_expr("mu", mu)
        f = _as_expr("f", f)
        W = _as_expr("Omega", Omega, S.Omega, positive=True)
        if forcing_order not in (0, 1, 2):
            raise ValueError(f"`forcing_order` must be 0, 1 or 2, got {forcing_order!r}.")
        rhs = (-2 * S.eps * mu * S.v - S.eps * al * S.u**3
               + S.eps**forcing_order * f * sp.cos(W * S.t))
        return cls(omega0=w0, rhs=rhs, name=name)

    @classmethod
    def quadratic_cubic(cls, omega0=None, alpha2=None, alpha3=None, scaling="equation",
                        name="quadratic-cubic oscillator"):
        r"""Free oscillator with quadratic and cubic stiffness, Eq. (1.3.7).

        ``scaling="equation"`` (Eq. 1.3.7 as written):
        :math:`\ddot u + \omega_0^2 u + \varepsilon\alpha_2 u^2 + \varepsilon\alpha_3 u^3 = 0`.
        ``scaling="amplitude"`` (small amplitude, :math:`u = \varepsilon\hat u` in
        :math:`\ddot u + \omega_0^2 u + \alpha_2 u^2 + \alpha_3 u^3 = 0`):
        :math:`\ddot u + \omega_0^2 u + \varepsilon\alpha_2 u^2 + \varepsilon^2\alpha_3 u^3 = 0`,
        the ordering in which the quadratic term competes with the cubic one.
        """
        if scaling not in ("equation", "amplitude"):
            raise ValueError(f"`scaling` must be 'equation' or 'amplitude', got {scaling!r}.")
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        a2 = _as_expr("alpha2", alpha2, sp.Symbol("alpha2", real=True))
        a3 = _as_expr("alpha3", alpha3, sp.Symbol("alpha3", real=True))
        e3 = S.eps if scaling == "equation" else S.eps**2
        return cls(omega0=w0, rhs=-S.eps * a2 * S.u**2 - e3 * a3 * S.u**3, name=name)

    @classmethod
    def van_der_pol(cls, omega0=None, name="van der Pol"):
        r"""van der Pol oscillator, Eq. (1.3.12).

        :math:`\ddot u + \omega_0^2 u = \varepsilon(1 - u^2)\dot u`; limit cycle a -> 2.
        """
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        return cls(omega0=w0, rhs=S.eps * (1 - S.u**2) * S.v, name=name)

    @classmethod
    def rayleigh(cls, omega0=None, name="Rayleigh"):
        r"""Rayleigh oscillator, Eq. (1.3.11).

        :math:`\ddot u + \omega_0^2 u - \varepsilon(\dot u - \dot u^3) = 0`; limit cycle
        :math:`a \to 2/(\sqrt3\,\omega_0)`.
        """
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        return cls(omega0=w0, rhs=S.eps * (S.v - S.v**3), name=name)

    @classmethod
    def mathieu(cls, omega0=None, f=None, Omega=None, mu=0, alpha=0, name="Mathieu"):
        r"""Damped Mathieu(-Duffing) oscillator, Eq. (1.3.14) with damping and cubic term.

        .. math::
            \ddot u + 2\varepsilon\mu\dot u + (\omega_0^2 + 2\varepsilon f\cos\Omega t)u
              + \varepsilon\alpha u^3 = 0
        """
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        f = _as_expr("f", f, sp.Symbol("f", real=True))
        W = _as_expr("Omega", Omega, S.Omega, positive=True)
        mu = _as_expr("mu", mu)
        al = _as_expr("alpha", alpha)
        rhs = (-2 * S.eps * mu * S.v - 2 * S.eps * f * S.u * sp.cos(W * S.t)
               - S.eps * al * S.u**3)
        return cls(omega0=w0, rhs=rhs, name=name)

    @classmethod
    def pendulum(cls, order=2, name="pendulum"):
        r"""Simple pendulum :math:`\ddot\theta + \sin\theta = 0` for small amplitude.

        :math:`\sin\theta` is expanded to degree ``2*order + 1`` and the term
        :math:`\theta^{2k+1}` carries :math:`\varepsilon^k`:
        :math:`\ddot u + u = \varepsilon u^3/6 - \varepsilon^2 u^5/120 + \dots`
        (see :meth:`small_amplitude`).  With ``eps = 1``, ``a`` is the angular amplitude.
        """
        if not isinstance(order, (int, np.integer)) or isinstance(order, bool) or order < 1:
            raise ValueError(f"`order` must be an integer >= 1, got {order!r}.")
        return cls.small_amplitude(-sp.sin(S.u), 2 * int(order) + 1, step=2, name=name)

    @classmethod
    def damped(cls, law="viscous", omega0=None, c=None, name=None):
        r"""Free oscillator with one damping law (lecture 6.3).

        ``"viscous"``: :math:`\ddot u + \omega_0^2 u + 2\varepsilon c\dot u = 0`;
        ``"quadratic"``: :math:`\ddot u + \omega_0^2 u + \varepsilon c\,\dot u|\dot u| = 0`;
        ``"coulomb"``: :math:`\ddot u + \omega_0^2 u + \varepsilon c\,\mathrm{sgn}\,\dot u = 0`.
        """
        if law not in _DAMPING_LAWS:
            raise ValueError(f"`law` must be one of {_DAMPING_LAWS}, got {law!r}.")
        w0 = _as_expr("omega0", omega0, sp.Symbol("omega0", positive=True), positive=True)
        c = _as_expr("c", c, sp.Symbol("c", positive=True))
        rhs = {"viscous": -2 * S.eps * c * S.v,
               "quadratic": -S.eps * c * S.v * sp.Abs(S.v),
               "coulomb": -S.eps * c * sp.sign(S.v)}[law]
        return cls(omega0=w0, rhs=rhs, name=name or f"{law} damping")

    # -- properties ----------------------------------------------------------------------
    @property
    def omega0_squared(self):
        return self.omega0**2

    @property
    def parameters(self):
        """Parameter symbols (everything except u, v, t), sorted by name; eps included."""
        syms = (self.rhs.free_symbols | self.omega0.free_symbols) - {S.u, S.v, S.t}
        return tuple(sorted(syms, key=lambda s: s.name))

    @property
    def forcing(self):
        """Tuple of :class:`Forcing` terms (empty for an autonomous oscillator)."""
        return _structure(self)["forcing"]

    @property
    def forcing_frequency(self):
        """Base frequency of the time dependence (None if autonomous)."""
        return _structure(self)["w0"]

    @property
    def is_autonomous(self):
        return not self.rhs.has(S.t)

    @property
    def is_polynomial(self):
        """True when F is a polynomial in u and v (what most methods need)."""
        return _structure(self)["pterms"] is not None

    @property
    def is_conservative(self):
        """Autonomous and reversible: F(u, -v) = F(u, v) (no damping or self-excitation)."""
        if not self.is_autonomous:
            return False
        return sp.expand(self.rhs - self.rhs.subs(S.v, -S.v)) == 0

    @property
    def max_eps_order(self):
        """Highest power of eps in F."""
        return _structure(self)["max_order"]

    def order_terms(self):
        """``{k: F_k}``: the right-hand side split by powers of eps."""
        return dict(_structure(self)["orders"])

    @property
    def equation(self):
        """The equation of motion as a sympy ``Eq`` (u as a function of t)."""
        uf = sp.Function("u")(S.t)
        lhs = uf.diff(S.t, 2) + self.omega0**2 * uf
        rhs = self.rhs.subs({S.v: uf.diff(S.t)}).subs({S.u: uf})
        return sp.Eq(lhs, rhs)

    def _repr_latex_(self):
        eq = self.equation
        return latex_rows([(eq.lhs, eq.rhs)])

    def __repr__(self):
        return f"Oscillator({self.name}: u'' + {self.omega0**2}*u = {short(self.rhs, 70)})"

    # -- numerics ------------------------------------------------------------------------
    def to_system(self, **values):
        """A runnable nvlib :class:`~nvlib.systems.System` with states ``(u, v)``.

        Every parameter (see :attr:`parameters`; ``eps`` for epsilon) must be given a
        value.  Use it to integrate the same equation the perturbation result describes.

        Examples
        --------
        >>> import nvlib as nv
        >>> from nvlib.perturbation import Oscillator
        >>> sys = Oscillator.van_der_pol(omega0=1).to_system(eps=0.1)
        >>> traj = nv.simulate(sys, 10.0, [2.0, 0.0])
        """
        from ..systems import System
        names = [keyword_of(s) for s in self.parameters]
        values = {("eps" if k == "epsilon" else k): val for k, val in values.items()}
        missing = [n for n in names if n not in values]
        unknown = sorted(set(values) - set(names))
        if missing or unknown:
            raise ValueError(f"to_system needs exactly the parameters {names}; missing "
                             f"{missing}, unknown {unknown}.")
        acc = -self.omega0**2 * S.u + self.rhs
        fn = sp.lambdify((S.t, S.u, S.v) + self.parameters, acc, modules="numpy")

        def rule(t, x, p):
            u_, v_ = x
            return (v_, fn(t, u_, v_, *p))

        W = self.forcing_frequency
        period = None
        if W is not None:
            Wn = float(W.subs({s: values[keyword_of(s)] for s in W.free_symbols}))
            if Wn > 0:
                # the period follows the parameters (frequency sweeps through with_params)
                W_fn = sp.lambdify(self.parameters, W, modules="numpy")

                def period(p):
                    return 2 * np.pi / float(W_fn(*p))
        return System(rule, states=("u", "v"), params={n: values[n] for n in names},
                      name=self.name, period=period)


def _sqrt_of_square(k):
    if isinstance(k, sp.Pow) and k.exp == 2:
        return k.base
    return sp.sqrt(k)


def _time_harmonics(rhs):
    """Replace cos/sin of multiples of one frequency by the generator _X; return (w0, expr)."""
    atoms = [f for f in rhs.atoms(sp.cos, sp.sin) if f.has(S.t)]
    if not atoms:
        if rhs.has(S.t):
            raise ValueError("`rhs` may depend on t only through cos(n*Omega*t + phi) and "
                             f"sin(n*Omega*t + phi); got {rhs}.")
        return None, rhs
    info = []
    for f in atoms:
        arg = sp.expand(f.args[0])
        w = arg.coeff(S.t)
        phi = sp.expand(arg - w * S.t)
        if w == 0 or w.has(S.t) or phi.has(S.t) or w.free_symbols & {S.u, S.v, S.eps}:
            raise ValueError(f"`rhs`: the time dependence must be cos/sin of (Omega*t + phi) "
                             f"with constant Omega and phi, got {f}.")
        info.append((f, w, phi))
    w_ref = info[0][1]
    ratios = []
    for _, w, _ in info:
        r = sp.nsimplify(sp.simplify(w / w_ref))
        if not r.is_Rational:
            raise ValueError("`rhs`: only one forcing frequency Omega (and its integer "
                             f"multiples) is supported, got {w_ref} and {w}.")
        ratios.append(r)
    num = int(np.gcd.reduce([abs(int(r.p)) for r in ratios]))
    den = int(np.lcm.reduce([int(r.q) for r in ratios]))
    base = sp.simplify(w_ref * sp.Rational(num, den))
    repl = {}
    for (f, w, phi), r in zip(info, ratios):
        n = int(r * den / num)
        ep = sp.exp(sp.I * phi)
        em = sp.exp(-sp.I * phi)
        if f.func is sp.cos:
            repl[f] = (ep * S._X**n + em * S._X**(-n)) / 2
        else:
            repl[f] = (ep * S._X**n - em * S._X**(-n)) / (2 * sp.I)
    out = sp.expand(rhs.xreplace(repl))
    if out.has(S.t):
        raise ValueError("`rhs` may depend on t only through cos(n*Omega*t + phi) and "
                         f"sin(n*Omega*t + phi); got {rhs}.")
    return base, out


@lru_cache(maxsize=256)
def _structure(osc):
    """Parsed form of the right-hand side (cached): orders, forcing, polynomial terms."""
    rhs = osc.rhs
    bad = rhs.free_symbols & {S.Lambda}
    if bad:
        raise ValueError("`rhs` must not use the reserved symbol Lambda (hard-forcing "
                         "amplitude of multiple_scales).")
    try:
        orders = by_power(rhs, S.eps)
    except ValueError:
        raise ValueError(f"`rhs` must be a polynomial in eps, got {rhs}.") from None
    if min(orders) < 0:
        raise ValueError(f"`rhs` must be a polynomial in eps (no negative powers), got {rhs}.")
    orders = {k: sp.expand(c) for k, c in orders.items() if c != 0}
    F0 = orders.get(0, sp.S.Zero)
    if F0.has(S.u) or F0.has(S.v):
        raise ValueError(
            f"`rhs`: the terms of order eps**0 may only be an external forcing, got {F0}. "
            "Every nonlinear, damping and parametric term needs a power of eps.")
    if F0 != 0 and not F0.has(S.t):
        raise ValueError(f"`rhs`: a constant force of order eps**0 ({F0}) shifts the "
                         "equilibrium; move the origin there first.")
    w0, expr_x = _time_harmonics(rhs)
    forcing = []
    pterms = None
    try:
        pterms = polynomial_terms(expr_x, S.u, S.v)
    except ValueError:
        pterms = None
    if w0 is not None:
        for k, Fk in orders.items():
            for term in sp.Add.make_args(sp.expand(Fk)):
                if not term.has(S.t):
                    continue
                dep = term.free_symbols & {S.u, S.v}
                if not dep:
                    kind = "external"
                elif dep == {S.u} and sp.degree(term, S.u) == 1:
                    kind = "parametric"
                else:
                    kind = "other"
                trig = [f for f in term.atoms(sp.cos, sp.sin) if f.has(S.t)]
                freq = sp.expand(trig[0].args[0]).coeff(S.t) if trig else w0
                forcing.append(Forcing(kind=kind, frequency=freq, order=k, term=term))
    return {"orders": orders, "w0": w0, "expr_x": expr_x, "pterms": pterms,
            "forcing": tuple(forcing), "max_order": max(orders) if orders else 0}


def require_polynomial(osc, method):
    """The polynomial terms {(m, n): c(X, eps)} or a ValueError naming the method."""
    pt = _structure(osc)["pterms"]
    if pt is None:
        raise ValueError(
            f"`oscillator`: {method} needs a nonlinearity that is polynomial in u and v, "
            f"got {osc.rhs}. Expand it first (Oscillator.small_amplitude), or use averaging "
            "(order 1), which also handles |v|, sign(v) and |u| terms.")
    return pt


def check_oscillator(osc):
    if not isinstance(osc, Oscillator):
        raise ValueError(f"`oscillator` must be an nvlib.perturbation.Oscillator, got "
                         f"{type(osc).__name__}.")
    return osc
