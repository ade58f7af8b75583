"""Deriving nonlinear equations of motion symbolically (Module 2, lectures 04-10).

Energy methods, done by sympy and turned into runnable nvlib systems:

* :func:`lagrange_equations` -- Lagrange's equation with a dissipation function and
  generalized forces (Eqs. 1.1.12-1.1.13), built on :mod:`sympy.physics.mechanics`;
* :func:`equations_of_motion` -- the same container from equations written by hand
  (Newton / d'Alembert, force-and-moment approach, Eq. 1.1.7);
* :class:`EquationsOfMotion` -- ``M(q, t) q'' = f(q, q', t)`` with accelerations,
  linearisation (M, C, K), Taylor truncation ("sin q -> q - q^3/6"), equilibria, LaTeX and
  :meth:`~EquationsOfMotion.to_system`, which generates a vectorised nvlib
  :class:`~nvlib.systems.System` with ``sympy.lambdify``;
* :func:`euler_lagrange_field` -- the extended Hamilton principle for a continuous system
  (Eqs. 1.1.8-1.1.11): the field equation(s) and the boundary terms of the integration by
  parts, from which the natural boundary conditions follow;
* ordering and scaling (lecture 10): :func:`nondimensionalize`, :func:`bookkeeping`,
  :func:`collect_orders`;
* :func:`compare_models` -- an exact and a truncated model integrated side by side.

Importing this module imports sympy (about 0.5 s), so ``nvlib/__init__`` must expose it
lazily (``import nvlib`` stays free of sympy).  :mod:`sympy.physics.mechanics` is imported
only inside :func:`lagrange_equations`, the vlatex printer only in
:meth:`EquationsOfMotion.latex`.

Coordinates are functions of time, e.g. ``theta = sympy.physics.mechanics.dynamicsymbols(
"theta")`` or ``sympy.Function("x")(t)``; parameters are ordinary sympy symbols.

References
----------
Seed (Dwivedy), Eqs. 1.1.7-1.1.13, 1.2.33, 1.3.8, 1.3.9.  Meirovitch, *Principles and
Techniques of Vibrations* (1997), ch. 2 and 7; Nayfeh & Mook, *Nonlinear Oscillations*
(1979), ch. 1; Nayfeh, *Introduction to Perturbation Techniques* (1981), ch. 4.
"""
from __future__ import annotations

import keyword
import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from numbers import Real

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef

from ._validation import check_real
from .results import Result

__all__ = [
    "EquationsOfMotion", "Linearization", "FieldEquations", "ModelComparison",
    "lagrange_equations", "equations_of_motion", "euler_lagrange_field",
    "nondimensionalize", "bookkeeping", "collect_orders", "compare_models",
]

#: Above this number of coordinates :meth:`EquationsOfMotion.to_system` solves
#: ``M q'' = f`` numerically at every call instead of symbolically (expression swell).
SYMBOLIC_SOLVE_MAX_DOF = 3


# =========================================================================================
# input checks
# =========================================================================================
def _expr(name, value, *, allow_none=False):
    """``value`` as a sympy expression; plain numbers are accepted, strings are not."""
    if value is None and allow_none:
        return None
    if isinstance(value, sp.Expr):
        return value
    if isinstance(value, (Real, np.integer, np.floating)) and not isinstance(value, bool):
        return sp.sympify(value)
    raise ValueError(f"`{name}` must be a sympy expression (or a number), got "
                     f"{type(value).__name__} {value!r}.")


def _time_of(name, funcs, time):
    """Check that every item of ``funcs`` is an undefined function of one symbol: time."""
    if time is not None and not isinstance(time, sp.Symbol):
        raise ValueError(f"`time` must be a sympy Symbol, got {time!r}.")
    for f in funcs:
        if not (isinstance(f, AppliedUndef) and len(f.args) == 1
                and isinstance(f.args[0], sp.Symbol)):
            raise ValueError(
                f"`{name}` must be functions of time such as dynamicsymbols('q') or "
                f"Function('q')(t), got {f!r}.")
        if time is None:
            time = f.args[0]
        elif f.args[0] != time:
            raise ValueError(f"`{name}`: {f!r} is not a function of the time {time}.")
    return time


def _coordinates(coordinates, time=None, name="coordinates"):
    if isinstance(coordinates, sp.Basic):
        coordinates = [coordinates]
    try:
        coords = tuple(coordinates)
    except TypeError:
        raise ValueError(f"`{name}` must be a sequence of functions of time, "
                         f"got {coordinates!r}.") from None
    if not coords:
        raise ValueError(f"`{name}` must contain at least one coordinate.")
    time = _time_of(name, coords, time)
    if len(set(coords)) != len(coords):
        raise ValueError(f"`{name}` must be distinct, got {coords}.")
    return coords, time


def _doit_derivatives(expr):
    """Evaluate derivatives of products such as Derivative(eps*x(t), t) after a subs."""
    return expr.replace(lambda e: isinstance(e, sp.Derivative), lambda e: e.doit())


def _is_zero(expr):
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    return sp.simplify(expr) == 0


def _param_name(symbol):
    name = re.sub(r"\W", "_", symbol.name).strip("_") or "p"
    if name[0].isdigit():
        name = "p" + name
    if keyword.iskeyword(name):
        name += "_"
    return name


# =========================================================================================
# EquationsOfMotion
# =========================================================================================
@dataclass(frozen=True, eq=False, repr=False)
class Linearization:
    """Linear equations ``M y'' + C y' + K y = F(t)`` about an equilibrium.

    Returned by :meth:`EquationsOfMotion.linearize`; ``M, C, K = lin`` unpacks the three
    matrices.  ``y`` is the deviation of the coordinates from ``about``.

    Attributes
    ----------
    M, C, K : sympy.ImmutableMatrix
        Mass, damping and stiffness matrices: ``M = M(q0)``, ``C = -df/dq'``,
        ``K = -df/dq`` at ``(q0, q' = 0)``.
    F : sympy.ImmutableMatrix
        ``f(q0, 0, t)``: the explicit excitation left at the equilibrium (zero for an
        autonomous system).
    about : dict
        The equilibrium ``{q_k: q0_k}``.
    """

    M: sp.ImmutableMatrix
    C: sp.ImmutableMatrix
    K: sp.ImmutableMatrix
    F: sp.ImmutableMatrix
    about: dict
    coordinates: tuple
    time: sp.Symbol = sp.Symbol("t")

    def __iter__(self):
        return iter((self.M, self.C, self.K))

    def __repr__(self):
        about = ", ".join(f"{q.func.__name__}={v}" for q, v in self.about.items())
        return f"Linearization({len(self.coordinates)} DOF about {about})"

    @property
    def parameters(self):
        """Free symbols of M, C, K and F other than time, sorted by name."""
        syms = set()
        for mat in (self.M, self.C, self.K, self.F):
            syms |= mat.free_symbols
        return tuple(sorted(syms - {self.time}, key=lambda s: s.name))

    def numeric(self, params=None):
        """M, C and K as float arrays for parameter values ``params`` (name or symbol -> value).

        Keys that only appear in F are ignored, so the dict of :meth:`EquationsOfMotion.
        to_system` can be reused.
        """
        syms = set()
        for mat in (self.M, self.C, self.K):
            syms |= mat.free_symbols
        if self.time in syms:
            raise ValueError("M, C or K depend on time (parametric system): no constant "
                             "matrices.")
        values = _param_values(sorted(syms, key=lambda s: s.name), params, strict=False)
        return tuple(np.array(mat.subs(values).evalf(), dtype=float)
                     for mat in (self.M, self.C, self.K))

    def eigenvalues(self, params=None):
        """Undamped eigenvalues omega^2 of ``K phi = omega^2 M phi``, ascending (rad^2/s^2)."""
        from scipy.linalg import eigh, eigvals
        M, _, K = self.numeric(params)
        try:
            return np.sort(eigh(K, M, eigvals_only=True))
        except np.linalg.LinAlgError:
            return np.sort(np.real(eigvals(K, M)))

    def frequencies(self, params=None):
        """Undamped natural frequencies sqrt(omega^2) in rad/s (NaN where omega^2 < 0: unstable)."""
        lam = self.eigenvalues(params)
        with np.errstate(invalid="ignore"):
            return np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)


def _param_values(symbols, params, *, strict=True):
    """Map ``params`` (keys: symbols, their names or sanitised names) onto ``symbols``."""
    params = dict(params or {})
    by_name = {}
    for s in symbols:
        by_name[s.name] = s
        by_name[_param_name(s)] = s
    values, used = {}, set()
    for key, val in params.items():
        sym = key if isinstance(key, sp.Symbol) and key in symbols else by_name.get(str(key))
        if sym is None:
            if strict:
                raise ValueError(f"Unknown parameter {key!r} in `params`; the parameters are "
                                 f"{[s.name for s in symbols]}.")
            continue
        # the symbol's assumptions are its allowed range (a length declared positive=True
        # must not be given 0)
        if sym.is_positive:
            values[sym] = check_real(f"params[{sym.name!r}]", val, 0, low_open=True)
        elif sym.is_nonnegative:
            values[sym] = check_real(f"params[{sym.name!r}]", val, 0)
        elif sym.is_negative:
            values[sym] = check_real(f"params[{sym.name!r}]", val, high=0, high_open=True)
        else:
            values[sym] = check_real(f"params[{sym.name!r}]", val)
        used.add(sym)
    missing = [s.name for s in symbols if s not in values]
    if missing:
        raise ValueError(f"`params` must give a value for every parameter; missing {missing}.")
    return values


@dataclass(frozen=True, eq=False, repr=False)
class EquationsOfMotion:
    """Equations of motion ``M(q, t) q'' = f(q, q', t)`` of a discrete system.

    Built by :func:`lagrange_equations` or :func:`equations_of_motion`.  The k-th equation
    is ``(M q'')_k - f_k = 0``; row k belongs to coordinate k.

    Attributes
    ----------
    coordinates : tuple
        Generalized coordinates q_k(t) (sympy functions of ``time``).
    mass_matrix : sympy.ImmutableMatrix
        M(q, t), n x n.
    forcing : sympy.ImmutableMatrix
        f(q, q', t), n x 1: everything that is not an inertia term, with sign such that
        M q'' = f.
    time : sympy.Symbol
        The independent variable.
    name : str
        Label passed on to :meth:`to_system`.

    Examples
    --------
    >>> import sympy as sp
    >>> from sympy.physics.mechanics import dynamicsymbols
    >>> th = dynamicsymbols("theta"); m, g, l = sp.symbols("m g l", positive=True)
    >>> eom = lagrange_equations(m*l**2*th.diff()**2/2, m*g*l*(1 - sp.cos(th)), [th])
    >>> eom.accelerations()
    (-g*sin(theta(t))/l,)
    >>> eom.taylor(3).accelerations()
    (g*(theta(t)**2 - 6)*theta(t)/(6*l),)
    """

    coordinates: tuple
    mass_matrix: sp.ImmutableMatrix
    forcing: sp.ImmutableMatrix
    time: sp.Symbol
    name: str = ""
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    # -- basic views -------------------------------------------------------------------
    @property
    def n_dof(self):
        """Number of coordinates."""
        return len(self.coordinates)

    @property
    def speeds(self):
        """The generalized velocities q_k'(t)."""
        return tuple(q.diff(self.time) for q in self.coordinates)

    @property
    def accelerations_symbols(self):
        """The second derivatives q_k''(t) as sympy objects."""
        return tuple(q.diff(self.time, 2) for q in self.coordinates)

    @property
    def residuals(self):
        """Expressions ``(M q'')_k - f_k`` (each equal to zero on a motion)."""
        qdd = sp.Matrix(self.accelerations_symbols)
        return tuple(self.mass_matrix * qdd - self.forcing)

    @property
    def equations(self):
        """The equations as ``sympy.Eq(residual_k, 0)``."""
        return tuple(sp.Eq(r, 0) for r in self.residuals)

    @property
    def parameters(self):
        """Free symbols other than time, sorted by name: the parameters of :meth:`to_system`."""
        syms = (self.mass_matrix.free_symbols | self.forcing.free_symbols) - {self.time}
        return tuple(sorted(syms, key=lambda s: s.name))

    def __repr__(self):
        names = ", ".join(q.func.__name__ for q in self.coordinates)
        pars = ", ".join(s.name for s in self.parameters)
        label = f"{self.name}: " if self.name else ""
        return f"EquationsOfMotion({label}{self.n_dof} DOF [{names}]; parameters [{pars}])"

    def subs(self, *args, **kwargs):
        """New equations with ``sympy.subs`` applied to M and f (e.g. parameter values)."""
        M = sp.ImmutableMatrix(_doit_derivatives(self.mass_matrix.subs(*args, **kwargs)))
        f = sp.ImmutableMatrix(_doit_derivatives(self.forcing.subs(*args, **kwargs)))
        return EquationsOfMotion(self.coordinates, M, f, self.time, self.name)

    # -- solved form -------------------------------------------------------------------
    def accelerations(self, simplify=True):
        """Solve ``M q'' = f`` for the accelerations (tuple of expressions, cached).

        ``simplify=False`` skips ``sympy.simplify`` (much faster for 2-3 coupled DOF).
        """
        key = ("acc", bool(simplify))
        if key not in self._cache:
            if self.n_dof == 1:
                sol = [self.forcing[0] / self.mass_matrix[0, 0]]
            else:
                sol = list(self.mass_matrix.LUsolve(self.forcing))
            if simplify:
                sol = [sp.simplify(s) for s in sol]
            self._cache[key] = tuple(sol)
        return self._cache[key]

    # -- linearisation -----------------------------------------------------------------
    def _about(self, about):
        if about is None:
            return {q: sp.Integer(0) for q in self.coordinates}
        if isinstance(about, dict):
            unknown = [k for k in about if k not in self.coordinates]
            if unknown:
                raise ValueError(f"`about` has keys {unknown} that are not coordinates "
                                 f"{self.coordinates}.")
            return {q: sp.sympify(about.get(q, 0)) for q in self.coordinates}
        values = list(about) if not isinstance(about, sp.Basic) else [about]
        if len(values) != self.n_dof:
            raise ValueError(f"`about` must give {self.n_dof} coordinate values, got "
                             f"{len(values)}.")
        return {q: sp.sympify(v) for q, v in zip(self.coordinates, values)}

    def _at_rest(self, expr, about):
        """Substitute q = q0, q' = 0 (derivatives first)."""
        rest = {qd: 0 for qd in self.speeds}
        return expr.xreplace(rest).xreplace(about)

    def linearize(self, about=None):
        """Linear equations ``M y'' + C y' + K y = F(t)`` about an equilibrium ``q0``.

        Parameters
        ----------
        about : dict or sequence, optional
            Equilibrium ``{q_k: value}`` or the values in coordinate order (speeds are
            zero); default all coordinates zero.

        Returns
        -------
        Linearization
            ``M, C, K = eom.linearize()`` unpacks the matrices.

        Raises
        ------
        ValueError
            If ``f(q0, 0, t)`` is a non-zero constant (``about`` is not an equilibrium).
        """
        about = self._about(about)
        f = sp.Matrix(self.forcing)
        qs, vs = self.coordinates, self.speeds
        K = -f.jacobian(sp.Matrix(qs))
        C = -f.jacobian(sp.Matrix(vs))
        simp = lambda m: sp.ImmutableMatrix(m.applyfunc(sp.simplify))  # noqa: E731
        M = simp(self._at_rest(sp.Matrix(self.mass_matrix), about))
        K = simp(self._at_rest(K, about))
        C = simp(self._at_rest(C, about))
        F = simp(self._at_rest(f, about))
        if any(self.time not in entry.free_symbols and entry != 0 for entry in F):
            raise ValueError(f"`about` = {about} is not an equilibrium: f(q0, 0) = "
                             f"{list(F)} is not zero.")
        return Linearization(M=M, C=C, K=K, F=F, about=about, coordinates=self.coordinates,
                             time=self.time)

    def equilibria(self):
        """Equilibria: solutions of ``f(q, 0) = 0`` by ``sympy.solve`` (list of dicts).

        Raises ValueError for an explicitly time-dependent system.
        """
        rest = {qd: 0 for qd in self.speeds}
        dummies = [sp.Dummy(q.func.__name__) for q in self.coordinates]
        f0 = sp.Matrix(self.forcing).xreplace(rest).xreplace(dict(zip(self.coordinates, dummies)))
        if self.time in f0.free_symbols:
            raise ValueError("The forcing depends explicitly on time: there are no equilibria.")
        if self.n_dof == 1:
            # solve factor by factor: sympy.solve misses roots of sums such as
            # sin q cos q - a sin q (q = pi) that it finds for each factor
            sols = []
            expr = sp.factor(sp.trigsimp(f0[0]))
            try:
                factors = [fac for fac, _ in sp.factor_list(expr)[1]]
            except sp.PolynomialError:          # radicals, e.g. sqrt(h**2 + x**2)
                factors = list(sp.Mul.make_args(expr))
            for fac in factors:
                if fac.has(dummies[0]):
                    sols += [s for s in sp.solve(fac, dummies, dict=True) if s not in sols]
        else:
            sols = sp.solve([sp.factor(e) for e in f0], dummies, dict=True)
        back = dict(zip(dummies, self.coordinates))
        return [{back[k]: v for k, v in s.items()} for s in sols]

    # -- truncation --------------------------------------------------------------------
    def taylor(self, order, about=None):
        """Equations Taylor-truncated to total ``order`` in coordinates, speeds and accelerations.

        Every coordinate is written ``q = q0 + eps y`` (``q0`` from ``about``, default 0),
        speeds and accelerations get one factor eps, the residuals ``M q'' - f`` are
        expanded to ``eps**order`` and eps is set to 1.  The new equations use the same
        coordinate symbols for the deviations y.  At order 3 ``sin q`` becomes
        ``q - q**3/6`` and ``cos(q1 - q2) q1''`` becomes ``(1 - (q1 - q2)**2/2) q1''``.

        Parameters
        ----------
        order : int
            Highest total order kept (>= 1); 1 gives the linearised equations.
        about : dict or sequence, optional
            Expansion point, as in :meth:`linearize`.
        """
        if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1:
            raise ValueError(f"`order` must be an integer >= 1, got {order!r}.")
        about = self._about(about)
        key = ("taylor", int(order), tuple(about.items()))
        if key in self._cache:
            return self._cache[key]
        eps = sp.Dummy("eps")
        repl = {}
        for q, qd, qdd in zip(self.coordinates, self.speeds, self.accelerations_symbols):
            repl[qdd] = eps * qdd
            repl[qd] = eps * qd
            repl[q] = about[q] + eps * q
        new = []
        for r in self.residuals:
            r = r.xreplace(repl)
            terms, dr = [], r
            for k in range(int(order) + 1):
                terms.append(dr.subs(eps, 0) / math.factorial(k))
                dr = sp.diff(dr, eps)
            new.append(sp.expand(sp.Add(*terms)))
        eom = equations_of_motion(new, self.coordinates, time=self.time,
                                  name=f"{self.name} (order {order})" if self.name else "")
        self._cache[key] = eom
        return eom

    # -- printing ----------------------------------------------------------------------
    def latex(self):
        """LaTeX of the equations (dots for time derivatives when time is ``t``)."""
        from sympy.physics.vector import vlatex
        printer = vlatex if self.time == sp.Symbol("t") else sp.latex
        rows = [printer(r) + " &= 0" for r in self.residuals]
        return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"

    def _repr_latex_(self):
        return "$$" + self.latex() + "$$"

    # -- numerical system --------------------------------------------------------------
    def _state_maps(self):
        qs = [sp.Dummy(q.func.__name__) for q in self.coordinates]
        vs = [sp.Dummy(q.func.__name__ + "_dot") for q in self.coordinates]
        dmap = dict(zip(self.speeds, vs))
        qmap = dict(zip(self.coordinates, qs))
        return qs, vs, lambda e: e.xreplace(dmap).xreplace(qmap)

    def to_system(self, params=None, name=None, *, period=None, jacobian=True):
        """A runnable nvlib :class:`~nvlib.systems.System` of these equations.

        States are ``(q_1, ..., q_n, q_1_dot, ..., q_n_dot)`` named after the coordinate
        functions; the parameters are the remaining free symbols (:attr:`parameters`),
        with names made identifiers (``lambda`` -> ``lambda_``).  The rule and Jacobian
        are generated with ``sympy.lambdify(..., modules="numpy", cse=True)``; the rule
        returns a tuple and works on a state of shape ``(2n,)`` or ``(2n, N)`` (an
        ensemble).  Up to :data:`SYMBOLIC_SOLVE_MAX_DOF` coordinates ``M q'' = f`` is
        solved symbolically, above that numerically at every call (no analytic Jacobian).

        Parameters
        ----------
        params : dict
            A finite value for **every** parameter (keys: symbols or their names).
        name : str, optional
            Name of the system (default: :attr:`name` or "EquationsOfMotion").
        period : float or sympy expression, optional
            Forcing period in s for a periodically forced system, e.g. ``2*pi/omega``;
            an expression in the parameters is re-evaluated whenever they change
            (``with_params``), so frequency sweeps get the right period.
        jacobian : bool
            Generate the analytic Jacobian (default).  ``False`` skips it -- for 3 coupled
            DOF its differentiation and lambdification take most of the build time (about
            3 s for a pendulum absorber with a flexible link); :meth:`System.jacobian`
            then falls back to central differences.

        Raises
        ------
        ValueError
            Missing, unknown or non-finite parameter values; equations that still contain
            an unknown function of time other than the coordinates.

        Notes
        -----
        The generated rule is a plain numpy function that numba can compile, so
        :func:`nvlib.integrate_ensemble` uses its fast kernel; being generated code it
        cannot be pickled (process pools of :func:`nvlib.map_parameters` need a
        thread pool or the serial path).
        """
        from .systems import System

        symbols = self.parameters
        values = _param_values(symbols, params)
        pnames = [_param_name(s) for s in symbols]
        if len(set(pnames)) != len(pnames):
            raise ValueError(f"Parameter names {[s.name for s in symbols]} collide after "
                             f"making them identifiers: {pnames}.")
        if isinstance(period, sp.Basic) and period.free_symbols & set(symbols):
            # the period follows the parameters (a frequency sweep via with_params)
            period_fn = sp.lambdify(list(symbols), period, modules="numpy")
            period = _PeriodOf(period_fn)
        elif period is not None:
            if isinstance(period, sp.Basic):
                period = float(sp.sympify(period).subs(values).evalf())
            period = check_real("period", period, 0, low_open=True)
        key = ("lambdified", bool(jacobian))
        if key not in self._cache:
            self._cache[key] = self._lambdify(symbols, jacobian=bool(jacobian))
        rule, jac, states = self._cache[key]
        return System(rule, states, {pn: values[s] for pn, s in zip(pnames, symbols)},
                      jacobian=jac, name=name or self.name or "EquationsOfMotion",
                      period=period)

    def _lambdify(self, symbols, jacobian=True):
        """(rule, jacobian or None, state names), generated once per instance and flag."""
        t = self.time
        qs, vs, to_state = self._state_maps()
        M = sp.Matrix(self.mass_matrix).applyfunc(to_state)
        f = sp.Matrix(self.forcing).applyfunc(to_state)
        leftover = [a for a in (M.atoms(AppliedUndef) | f.atoms(AppliedUndef))]
        if leftover or M.has(sp.Derivative) or f.has(sp.Derivative):
            raise ValueError(f"The equations contain functions of time {leftover} that are not "
                             f"coordinates; substitute them (e.g. a prescribed base motion) "
                             f"with eom.subs(...) first.")
        states = [q.func.__name__ for q in self.coordinates]
        states = states + [s + "_dot" for s in states]
        args = (t, tuple(qs + vs), tuple(symbols))
        n = self.n_dof
        jac = None
        if n <= SYMBOLIC_SOLVE_MAX_DOF:
            if ("acc", True) in self._cache:
                acc = [to_state(a) for a in self._cache[("acc", True)]]
            elif n == 1:
                acc = [f[0] / M[0, 0]]
            else:
                acc = list(M.LUsolve(f))
            rhs = tuple(vs) + tuple(acc)
            rule = sp.lambdify(args, rhs, modules="numpy", cse=True)
            if jacobian:
                J = sp.Matrix(rhs).jacobian(sp.Matrix(qs + vs))
                jac = sp.lambdify(args, tuple(tuple(row) for row in J.tolist()),
                                  modules="numpy", cse=True)
        else:
            rule = _NumericSolveRule(sp.lambdify(args, tuple(tuple(r) for r in M.tolist()),
                                                 modules="numpy", cse=True),
                                     sp.lambdify(args, tuple(f), modules="numpy", cse=True), n)
        return rule, jac, tuple(states)


class _NumericSolveRule:
    """rule(t, x, p) solving M(x) a = f(x) numerically (vectorised over an ensemble)."""

    def __init__(self, mass, force, n):
        self.mass, self.force, self.n = mass, force, n

    def __call__(self, t, x, p):
        x = np.asarray(x, dtype=float)
        n = self.n
        shape = x.shape[1:]
        M = np.empty((n, n) + shape)
        for i, row in enumerate(self.mass(t, x, p)):
            for j, val in enumerate(row):
                M[i, j] = val
        f = np.empty((n,) + shape)
        for i, val in enumerate(self.force(t, x, p)):
            f[i] = val
        if shape:
            acc = np.linalg.solve(np.moveaxis(M, (0, 1), (-2, -1)),
                                  np.moveaxis(f, 0, -1)[..., None])[..., 0]
            acc = np.moveaxis(acc, -1, 0)
        else:
            acc = np.linalg.solve(M, f)
        return tuple(x[n:]) + tuple(acc)


# =========================================================================================
# builders
# =========================================================================================
def equations_of_motion(expressions, coordinates, *, time=None, name=""):
    """:class:`EquationsOfMotion` from equations ``E_k(q, q', q'', t) = 0`` written by hand.

    Use it for the force-and-moment (Newton / d'Alembert) approach of lectures 04-06:
    each ``E_k`` must be linear in the accelerations, ``E = M(q, t) q'' - f(q, q', t)``.

    Parameters
    ----------
    expressions : sequence of sympy expressions or Eq
        One equation per coordinate (``Eq(lhs, rhs)`` means ``lhs - rhs = 0``).
    coordinates : sequence
        The coordinates q_k(t), in the order of the equations.
    time : sympy.Symbol, optional
        Independent variable (default: the argument of the coordinates).

    Examples
    --------
    >>> import sympy as sp
    >>> t = sp.Symbol("t"); x = sp.Function("x")(t); m, k = sp.symbols("m k")
    >>> equations_of_motion([m*x.diff(t, 2) + k*x], [x]).accelerations()
    (-k*x(t)/m,)
    """
    coords, time = _coordinates(coordinates, time)
    if isinstance(expressions, (sp.Basic, sp.Eq)):
        expressions = [expressions]
    exprs = []
    for i, e in enumerate(expressions):
        if isinstance(e, sp.Equality):
            e = e.lhs - e.rhs
        exprs.append(_expr(f"expressions[{i}]", e))
    if len(exprs) != len(coords):
        raise ValueError(f"`expressions` must hold one equation per coordinate: got "
                         f"{len(exprs)} for {len(coords)} coordinates.")
    qdd = [q.diff(time, 2) for q in coords]
    M = sp.Matrix([[sp.diff(e, a) for a in qdd] for e in exprs])
    if any(M.has(a) for a in qdd) or any(
            e.has(q.diff(time, 3)) for e in exprs for q in coords):
        raise ValueError("`expressions` must be linear in the accelerations q'' and contain "
                         "no higher derivatives.")
    zero = {a: 0 for a in qdd}
    f = sp.Matrix([-e.xreplace(zero) for e in exprs])
    if any(M[i, i] == 0 for i in range(len(coords))) or (
            len(coords) <= 3 and sp.expand(M.det()) == 0):
        raise ValueError("The equations do not determine the accelerations (singular mass "
                         "matrix); check `expressions` and the order of `coordinates`.")
    return EquationsOfMotion(tuple(coords), sp.ImmutableMatrix(M), sp.ImmutableMatrix(f),
                             time, name)


def lagrange_equations(T, V, coordinates, *, dissipation=None, forces=None, time=None,
                       frame=None, name=""):
    """Lagrange's equations with dissipation and generalized forces (Eq. 1.1.12).

    .. math::

        \\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k} - \\frac{\\partial L}{\\partial q_k}
        + \\frac{\\partial D}{\\partial \\dot q_k} = Q_k, \\qquad L = T - V.

    The conservative part is formed by :class:`sympy.physics.mechanics.LagrangesMethod`
    from ``L = T - V``.  Forces given as ``(point, vector)`` or ``(frame, torque)`` pairs
    go into its ``forcelist`` (it projects them on the partial velocities, Eq. 1.1.13).
    The Rayleigh dissipation function and generalized forces given as expressions are
    added to its forcing vector as ``Q_k - dD/dq'_k``.

    Parameters
    ----------
    T, V : sympy expressions
        Kinetic and potential energy (J) in terms of the coordinates and their first
        derivatives.
    coordinates : sequence
        Generalized coordinates, functions of time (``dynamicsymbols("theta")``).
    dissipation : sympy expression, optional
        Rayleigh dissipation function D (W), e.g. ``c*x.diff(t)**2/2``.
    forces : sequence, optional
        Either the n generalized forces Q_k (expressions, in coordinate order) or a
        ``forcelist`` of ``(Point, Vector)`` / ``(ReferenceFrame, Vector)`` pairs, whose
        points need velocities in ``frame``.
    time : sympy.Symbol, optional
        Time (default: the argument of the coordinates).
    frame : ReferenceFrame, optional
        Inertial frame for a ``forcelist``; default the frame of the first force vector.
    name : str, optional
        Label of the result.

    Returns
    -------
    EquationsOfMotion

    Raises
    ------
    ValueError
        If ``T``, ``V`` or ``dissipation`` is not a sympy expression, a coordinate is not a
        function of time, ``forces`` has the wrong length or kind, or the kinetic energy
        does not give a usable mass matrix.

    Examples
    --------
    Spring-mass-damper with a harmonic force (Eq. 1.1.14):

    >>> import sympy as sp
    >>> from sympy.physics.mechanics import dynamicsymbols
    >>> t = sp.Symbol("t"); x = dynamicsymbols("x")
    >>> m, c, k, F, w = sp.symbols("m c k F omega", positive=True)
    >>> eom = lagrange_equations(m*x.diff(t)**2/2, k*x**2/2, [x],
    ...                          dissipation=c*x.diff(t)**2/2, forces=[F*sp.sin(w*t)])
    >>> eom.equations[0]
    Eq(-F*sin(omega*t) + c*Derivative(x(t), t) + k*x(t) + m*Derivative(x(t), (t, 2)), 0)
    """
    T = _expr("T", T)
    V = _expr("V", V)
    D = _expr("dissipation", dissipation, allow_none=True)
    coords, time = _coordinates(coordinates, time)
    n = len(coords)
    Q, forcelist = None, None
    if forces is not None:
        forces = list(forces) if not isinstance(forces, sp.Basic) else [forces]
        if all(isinstance(fc, tuple) and len(fc) == 2 for fc in forces) and forces:
            forcelist = forces
        else:
            if len(forces) != n:
                raise ValueError(f"`forces` must hold one generalized force per coordinate "
                                 f"({n}), or (point, vector) pairs; got {len(forces)} items.")
            Q = tuple(_expr(f"forces[{i}]", fc) for i, fc in enumerate(forces))
    speeds = [q.diff(time) for q in coords]
    if not any(T.has(v) for v in speeds):
        raise ValueError("`T` must depend on the generalized velocities q'(t) of the "
                         f"coordinates {coords}.")
    if forcelist is None:
        return _lagrange_cached(T, V, coords, D, Q, time, name)
    return _lagrange(T, V, coords, D, Q, forcelist, frame, time, name)


@lru_cache(maxsize=128)
def _lagrange_cached(T, V, coords, D, Q, time, name):
    return _lagrange(T, V, coords, D, Q, None, None, time, name)


def _lagrange(T, V, coords, D, Q, forcelist, frame, time, name):
    from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols
    t0 = dynamicsymbols._t
    # LagrangesMethod differentiates with respect to dynamicsymbols._t: map time onto it
    if time != t0:
        if t0 in (T.free_symbols | V.free_symbols):
            raise ValueError(f"The energies use both {time} (time) and {t0}; rename {t0}.")
        fwd = {time: t0}
        T, V = T.subs(fwd), V.subs(fwd)
        D = None if D is None else D.subs(fwd)
        Q = None if Q is None else tuple(q.subs(fwd) for q in Q)
        coords_t = tuple(c.subs(fwd) for c in coords)
    else:
        coords_t = coords
    if forcelist is not None:
        if frame is None:
            vec = forcelist[0][1]
            try:
                frame = vec.args[0][1]
            except (AttributeError, IndexError):
                raise ValueError("`forces`: cannot find the frame of the first force vector; "
                                 "pass `frame=`.") from None
        lm = LagrangesMethod(T - V, list(coords_t), forcelist=forcelist, frame=frame)
    else:
        lm = LagrangesMethod(T - V, list(coords_t))
    lm.form_lagranges_equations()
    M = sp.Matrix(lm.mass_matrix)
    f = sp.Matrix(lm.forcing)
    speeds = [q.diff(t0) for q in coords_t]
    for k, v in enumerate(speeds):
        if D is not None:
            f[k] -= sp.diff(D, v)
        if Q is not None:
            f[k] += Q[k]
    if time != t0:
        back = {t0: time}
        M, f = M.subs(back), f.subs(back)
    if any(M[i, i] == 0 for i in range(M.rows)):
        raise ValueError("`T` gives a mass matrix with a zero diagonal entry: every "
                         "coordinate needs a kinetic-energy term.")
    return EquationsOfMotion(tuple(coords), sp.ImmutableMatrix(M), sp.ImmutableMatrix(f),
                             time, name)


# =========================================================================================
# continuous systems: extended Hamilton principle
# =========================================================================================
@dataclass(frozen=True, eq=False, repr=False)
class FieldEquations:
    """Field equations and boundary terms of a 1-D continuous system, 0 <= x <= L.

    Returned by :func:`euler_lagrange_field`.  Stationarity of the action gives, for every
    admissible variation,

    .. math::

        \\int_{t_1}^{t_2}\\Big[\\int_0^L \\sum_i (f_i - R_i[w])\\,\\delta w_i\\,dx
        + \\sum_{\\text{ends}}\\sum_{i,k} B^{end}_{ik}\\,\\partial_x^k \\delta w_i\\Big]dt = 0,

    so the field equations are ``R_i[w] = f_i`` and, at each end, every coefficient
    ``B_ik`` whose variation ``d^k(delta w_i)/dx^k`` is not prescribed must vanish: the
    natural boundary conditions.

    Attributes
    ----------
    fields : tuple
        The fields w_i(x, t).
    field_equations : tuple of sympy.Eq
        ``Eq(R_i, f_i)``; R_i is minus the Euler-Lagrange expression (inertia and
        stiffness terms with a positive sign, e.g. ``EI w'''' + rho A w_tt`` for a beam).
    boundary_terms : dict
        ``{0: {(w_i, k): B}, L: {(w_i, k): B}}``: the coefficient B multiplying the k-th
        x-derivative of delta w_i at that end (B is written in terms of x; evaluate it at
        the end), including the end Lagrangians.
    x, t, length : sympy.Symbol
        Space, time and the length L.
    """

    fields: tuple
    field_equations: tuple
    boundary_terms: dict
    x: sp.Symbol
    t: sp.Symbol
    length: sp.Expr
    lagrangian_density: sp.Expr

    def __repr__(self):
        names = ", ".join(w.func.__name__ for w in self.fields)
        return f"FieldEquations([{names}] on 0 <= {self.x} <= {self.length})"

    @property
    def field_equation(self):
        """The field equation of a single-field system (use :attr:`field_equations` otherwise)."""
        if len(self.fields) != 1:
            raise ValueError(f"There are {len(self.fields)} fields; use `field_equations`.")
        return self.field_equations[0]

    def variation(self, w, k=0):
        """The symbol used for the k-th x-derivative of delta w (a function delta_w(x, t))."""
        dw = sp.Function("delta_" + w.func.__name__)(self.x, self.t)
        return dw if k == 0 else dw.diff(self.x, k)

    def _end(self, end):
        end = sp.sympify(end)
        if end == 0:
            return sp.Integer(0)
        if end == self.length:
            return self.length
        raise ValueError(f"`end` must be 0 or {self.length}, got {end}.")

    def boundary_expression(self, end):
        """The boundary virtual work at ``end``: sum of B times the variations, at x = end
        (an unevaluated ``sympy.Subs``; ``.doit()`` evaluates it)."""
        end = self._end(end)
        terms = [B * self.variation(w, k) for (w, k), B in self.boundary_terms[end].items()]
        return sp.Subs(sp.Add(*terms), self.x, end)

    def natural_boundary_conditions(self, end, prescribed=()):
        """Natural boundary conditions at ``end``: ``Eq(Subs(B, x, end), 0)`` for each free B.

        Parameters
        ----------
        end : 0 or L
        prescribed : iterable
            The variations fixed by geometric conditions at this end: derivative orders k
            (single field; 0 means w given, 1 the slope given) or ``(w_i, k)`` pairs.
            A clamped beam end prescribes (0, 1), a pinned end (0,), a free end nothing.
        """
        end = self._end(end)
        fixed = set()
        for item in prescribed:
            if isinstance(item, tuple):
                fixed.add(item)
            else:
                if len(self.fields) != 1:
                    raise ValueError("`prescribed` must hold (field, k) pairs for several "
                                     "fields.")
                fixed.add((self.fields[0], int(item)))
        out = []
        for key, B in self.boundary_terms[end].items():
            if key not in fixed and not _is_zero(B):
                out.append(sp.Eq(sp.Subs(B, self.x, end), 0))
        return tuple(out)

    def latex(self):
        rows = [sp.latex(eq) for eq in self.field_equations]
        return r"\begin{aligned}" + r" \\ ".join(rows) + r"\end{aligned}"

    def _repr_latex_(self):
        return "$$" + self.latex() + "$$"


def _derivative_orders(expr, w, x, t):
    """{(a, b): D} for every derivative D = d^(a+b) w / dx^a dt^b in expr (and w itself)."""
    out = {}
    if expr.has(w):
        out[(0, 0)] = w
    for d in expr.atoms(sp.Derivative):
        if d.expr != w:
            continue
        counts = dict(d.variable_count)
        if set(counts) - {x, t}:
            raise ValueError(f"{d} differentiates with respect to something other than "
                             f"{x} and {t}.")
        out[(int(counts.get(x, 0)), int(counts.get(t, 0)))] = d
    return out


def euler_lagrange_field(lagrangian_density, w, x, t, *, length=None,
                         distributed_forces=None, end_lagrangians=None):
    """Field equation(s) and boundary terms from the extended Hamilton principle.

    For a Lagrangian density :math:`\\mathcal L(w, w_t, w_x, w_{xx}, w_{xt}, ...)` and a
    non-conservative distributed load f (virtual work :math:`\\int f\\,\\delta w\\,dx`),
    Eqs. 1.1.8-1.1.11 give, after integrating by parts in t (variations vanish at t1, t2)
    and in x (boundary terms kept),

    .. math::

        R[w] \\equiv -\\sum_{a,b} (-1)^{a+b}\\,\\partial_x^a\\partial_t^b
        \\frac{\\partial\\mathcal L}{\\partial(\\partial_x^a\\partial_t^b w)} = f,

    and the boundary terms
    :math:`\\big[\\sum_{a,b}\\sum_{j<a}(-1)^{j+b}\\,\\partial_x^j\\partial_t^b
    (\\partial\\mathcal L/\\partial w_{a,b})\\;\\partial_x^{a-1-j}\\delta w\\big]_0^L`.
    The field equation is computed with :func:`sympy.calculus.euler.euler_equations`.

    Parameters
    ----------
    lagrangian_density : sympy expression
        Kinetic minus potential energy per unit length, e.g. for the Euler-Bernoulli beam
        ``rhoA/2*w.diff(t)**2 - EI/2*w.diff(x, 2)**2``.
    w : function or sequence of functions
        The field(s) w(x, t) (e.g. ``[w, u]`` for transverse and axial displacement).
    x, t : sympy.Symbol
        Space and time.
    length : sympy expression, optional
        L, the right end (default ``Symbol("L", positive=True)``).
    distributed_forces : expression or sequence, optional
        Non-conservative load per unit length on each field (default 0).
    end_lagrangians : dict, optional
        ``{0: l0, L: lL}``: Lagrangians of lumped elements at an end, written with the
        fields as if at that end (evaluate at x = end), e.g. a tip mass
        ``M/2*w.diff(t)**2``, an end spring ``-k/2*w**2``, an end force ``F*w``.

    Returns
    -------
    FieldEquations

    Raises
    ------
    ValueError
        For a density that is not a sympy expression, fields that are not functions of
        (x, t), or keys of ``end_lagrangians`` other than 0 and L.

    Examples
    --------
    >>> import sympy as sp
    >>> x, t = sp.symbols("x t"); EI, rA = sp.symbols("EI rhoA", positive=True)
    >>> w = sp.Function("w")(x, t)
    >>> beam = euler_lagrange_field(rA/2*w.diff(t)**2 - EI/2*w.diff(x, 2)**2, w, x, t)
    >>> beam.field_equation
    Eq(EI*Derivative(w(x, t), (x, 4)) + rhoA*Derivative(w(x, t), (t, 2)), 0)
    >>> beam.natural_boundary_conditions(beam.length)        # free end: M = 0, V = 0
    (Eq(Subs(-EI*Derivative(w(x, t), (x, 2)), x, L), 0),
     Eq(Subs(EI*Derivative(w(x, t), (x, 3)), x, L), 0))
    """
    from sympy.calculus.euler import euler_equations

    dens = _expr("lagrangian_density", lagrangian_density)
    for nm, s in (("x", x), ("t", t)):
        if not isinstance(s, sp.Symbol):
            raise ValueError(f"`{nm}` must be a sympy Symbol, got {s!r}.")
    fields = [w] if isinstance(w, sp.Basic) else list(w)
    if not fields:
        raise ValueError("`w` must hold at least one field.")
    for f in fields:
        if not (isinstance(f, AppliedUndef) and set(f.args) == {x, t} and len(f.args) == 2):
            raise ValueError(f"`w` must be functions of ({x}, {t}) such as "
                             f"Function('w')(x, t), got {f!r}.")
    L = sp.Symbol("L", positive=True) if length is None else _expr("length", length)
    if distributed_forces is None:
        loads = [sp.Integer(0)] * len(fields)
    else:
        loads = ([distributed_forces] if isinstance(distributed_forces, (sp.Basic, Real))
                 else list(distributed_forces))
        if len(loads) != len(fields):
            raise ValueError(f"`distributed_forces` must give one load per field "
                             f"({len(fields)}), got {len(loads)}.")
        loads = [_expr(f"distributed_forces[{i}]", v) for i, v in enumerate(loads)]
    ends = {sp.Integer(0): sp.Integer(0), L: sp.Integer(0)}
    for key, val in dict(end_lagrangians or {}).items():
        k = sp.sympify(key)
        if k != 0 and k != L:
            raise ValueError(f"`end_lagrangians` keys must be 0 or {L}, got {key!r}.")
        ends[sp.Integer(0) if k == 0 else L] = _expr(f"end_lagrangians[{key!r}]", val)

    for f in fields:
        if not dens.has(f):
            raise ValueError(f"`lagrangian_density` does not depend on the field {f}.")
    el = euler_equations(dens, fields, [x, t])
    equations = tuple(sp.Eq(sp.expand(-e.lhs), f) for e, f in zip(el, loads))

    boundary = {sp.Integer(0): {}, L: {}}
    for w_i in fields:
        for (a, b), D in _derivative_orders(dens, w_i, x, t).items():
            if a == 0:
                continue
            P = sp.diff(dens, D)
            R = (-1) ** b * (sp.diff(P, t, b) if b else P)
            for j in range(a):
                k = a - 1 - j
                coef = (-1) ** j * (sp.diff(R, x, j) if j else R)
                for end, sign in ((L, 1), (sp.Integer(0), -1)):
                    boundary[end][(w_i, k)] = boundary[end].get((w_i, k), 0) + sign * coef
        for end, lag in ends.items():
            for (a, b), D in _derivative_orders(lag, w_i, x, t).items():
                P = sp.diff(lag, D)
                coef = (-1) ** b * (sp.diff(P, t, b) if b else P)
                boundary[end][(w_i, a)] = boundary[end].get((w_i, a), 0) + coef
    boundary = {end: {key: sp.expand(val) for key, val in terms.items()}
                for end, terms in boundary.items()}
    return FieldEquations(fields=tuple(fields), field_equations=equations,
                          boundary_terms=boundary, x=x, t=t, length=L,
                          lagrangian_density=dens)


# =========================================================================================
# ordering and scaling
# =========================================================================================
def _split(expr_or_eq, name):
    if isinstance(expr_or_eq, sp.Equality):
        return expr_or_eq.lhs, expr_or_eq.rhs
    return _expr(name, expr_or_eq), None


def nondimensionalize(expr_or_eom, substitutions, time_scale, *, time=None, new_time=None,
                      normalize=True):
    """Rewrite equations in scaled variables: ``x = X x_hat(tau)``, ``t = T tau``.

    Each derivative ``d^k x/dt^k`` becomes ``(X / T^k) d^k x_hat/dtau^k`` and an explicit
    ``t`` becomes ``T tau``; substitutions of parameters (``k: m*omega**2``) are applied
    too.  With ``normalize`` each equation is divided by the constant part of the
    coefficient of its highest derivative, so that it reads ``x_hat'' + ... = ...``.

    Parameters
    ----------
    expr_or_eom : sympy expression, Eq or EquationsOfMotion
    substitutions : dict
        ``{x(t): X*x_hat(tau), param: expression, ...}``; the new functions must be
        functions of one symbol, the new time.
    time_scale : sympy expression or number
        T in ``t = T tau``; for ``tau = omega_n t`` pass ``1/omega_n``.
    time : sympy.Symbol, optional
        Old time (default: the argument of the substituted functions, else ``t``).
    new_time : sympy.Symbol, optional
        New time (default: the argument of the new functions, else ``tau``).
    normalize : bool
        Divide by the leading coefficient (see above).

    Returns
    -------
    Same kind as ``expr_or_eom``; an EquationsOfMotion gets the new coordinates and time.

    Examples
    --------
    >>> import sympy as sp
    >>> t, tau = sp.symbols("t tau"); x = sp.Function("x")(t); u = sp.Function("u")(tau)
    >>> m, k, X = sp.symbols("m k X", positive=True)
    >>> nondimensionalize(m*x.diff(t, 2) + k*x, {x: X*u}, sp.sqrt(m/k))
    u(tau) + Derivative(u(tau), (tau, 2))
    """
    if not isinstance(substitutions, dict) or not substitutions:
        raise ValueError("`substitutions` must be a non-empty dict {old: new}.")
    T = _expr("time_scale", time_scale)
    if T.is_number and not (T.is_positive):
        raise ValueError(f"`time_scale` must be positive, got {T}.")
    funcs = {k: _expr(f"substitutions[{k!r}]", v) for k, v in substitutions.items()}
    old_funcs = [k for k in funcs if isinstance(k, AppliedUndef)]
    if time is None:
        if isinstance(expr_or_eom, EquationsOfMotion):
            time = expr_or_eom.time
        elif old_funcs:
            time = _time_of("substitutions", old_funcs, None)
        else:
            time = sp.Symbol("t")
    else:
        _time_of("substitutions", old_funcs, time)
    new_funcs = []
    for v in funcs.values():
        new_funcs += [a for a in v.atoms(AppliedUndef)]
    if new_time is None:
        new_time = _time_of("substitutions", new_funcs, None) if new_funcs else sp.Symbol("tau")
    else:
        _time_of("substitutions", new_funcs, new_time)

    def convert(e):
        derivs = {}
        for d in e.atoms(sp.Derivative):
            if d.expr in funcs and isinstance(d.expr, AppliedUndef):
                k = int(dict(d.variable_count).get(time, 0))
                derivs[d] = sp.diff(funcs[d.expr], new_time, k) / T**k
        e = e.xreplace(derivs)
        e = e.xreplace({k: v for k, v in funcs.items() if isinstance(k, AppliedUndef)})
        e = e.subs(time, T * new_time)
        others = {k: v for k, v in funcs.items() if not isinstance(k, AppliedUndef)}
        if others:
            e = _doit_derivatives(e.subs(others))
        return e

    def lead(e, func):
        """Constant part of the coefficient of the highest derivative of func in e."""
        e = sp.expand(e)
        orders = [int(dict(d.variable_count).get(new_time, 0)) for d in e.atoms(sp.Derivative)
                  if d.expr == func]
        target = func.diff(new_time, max(orders)) if orders else func
        c = e.coeff(target)
        zero = {f: 0 for f in new_funcs}
        c0 = _doit_derivatives(c.xreplace({d: 0 for d in c.atoms(sp.Derivative)}).xreplace(zero))
        return c0 if c0 != 0 else sp.Integer(1)

    if isinstance(expr_or_eom, EquationsOfMotion):
        eom = expr_or_eom
        new_coords = []
        for q in eom.coordinates:
            if q not in funcs:
                raise ValueError(f"`substitutions` must give every coordinate; {q} is missing.")
            inner = funcs[q].atoms(AppliedUndef)
            if len(inner) != 1:
                raise ValueError(f"`substitutions`[{q}] must contain exactly one new function, "
                                 f"got {funcs[q]}.")
            new_coords.append(inner.pop())
        rows = [convert(r) for r in eom.residuals]
        if normalize:
            rows = [sp.expand(r / lead(r, c)) for r, c in zip(rows, new_coords)]
        return equations_of_motion(rows, new_coords, time=new_time, name=eom.name)

    lhs, rhs = _split(expr_or_eom, "expr_or_eom")
    lhs = convert(lhs)
    rhs = None if rhs is None else convert(rhs)
    if normalize and new_funcs:
        c = lead(lhs - (rhs or 0), new_funcs[0])
        lhs = sp.expand(lhs / c)
        rhs = None if rhs is None else sp.expand(rhs / c)
    return lhs if rhs is None else sp.Eq(lhs, rhs)


def _order(value, name):
    if isinstance(value, bool):
        raise ValueError(f"`{name}` must be a number, got {value!r}.")
    if isinstance(value, (int, np.integer)):
        return sp.Integer(int(value))
    if isinstance(value, sp.Rational):
        return value
    if isinstance(value, float) and value.is_integer():
        return sp.Integer(int(value))
    raise ValueError(f"`{name}` must be an integer or a sympy Rational, got {value!r}.")


def bookkeeping(expr, eps, orders):
    """Attach the bookkeeping parameter: multiply chosen parameters or terms by eps**k.

    Parameters
    ----------
    expr : sympy expression, Eq or EquationsOfMotion
    eps : sympy.Symbol
        The bookkeeping parameter.
    orders : dict
        ``{key: k}``.  A key that is a symbol, a function of time or a derivative is
        substituted, ``key -> eps**k * key`` (scaling a parameter, or an amplitude
        ``x -> eps x`` with its derivatives); any other expression must be one of the
        additive terms of (the expanded) ``expr`` and that term is multiplied by eps**k.

    Examples
    --------
    The weakly forced Duffing equation, Eq. 1.3.8:

    >>> import sympy as sp
    >>> t = sp.Symbol("t"); x = sp.Function("x")(t)
    >>> w, z, a, f, W, eps = sp.symbols("omega_n zeta alpha f Omega epsilon")
    >>> duff = sp.Eq(x.diff(t, 2) + w**2*x + 2*z*w*x.diff(t) + a*x**3, f*sp.cos(W*t))
    >>> bookkeeping(duff, eps, {z: 1, a: 1, f: 1})
    Eq(alpha*epsilon*x(t)**3 + 2*epsilon*omega_n*zeta*Derivative(x(t), t)
       + omega_n**2*x(t) + Derivative(x(t), (t, 2)), epsilon*f*cos(Omega*t))
    """
    if not isinstance(eps, sp.Symbol):
        raise ValueError(f"`eps` must be a sympy Symbol, got {eps!r}.")
    if not isinstance(orders, dict) or not orders:
        raise ValueError("`orders` must be a non-empty dict {parameter or term: power}.")
    atoms, terms = {}, {}
    for key, val in orders.items():
        k = _order(val, f"orders[{key!r}]")
        key = _expr("orders (key)", key)
        if isinstance(key, (sp.Symbol, AppliedUndef, sp.Derivative)):
            atoms[key] = eps**k * key
        else:
            terms[sp.expand(key)] = eps**k
    if isinstance(expr, EquationsOfMotion):
        if terms:
            raise ValueError("For EquationsOfMotion `orders` may only scale symbols and "
                             "coordinates; use bookkeeping on its residuals for terms.")
        return expr.subs(atoms)

    def apply(e):
        if e is None:
            return None
        if terms:
            e = sp.expand(e)
            parts = list(sp.Add.make_args(e))
            found = set()
            for i, p in enumerate(parts):
                if p in terms:
                    parts[i] = terms[p] * p
                    found.add(p)
                elif -p in terms:
                    parts[i] = terms[-p] * p
                    found.add(-p)
            e = sp.Add(*parts)
            return e, found
        return e, set()

    lhs, rhs = _split(expr, "expr")
    lhs, f1 = apply(lhs)
    rhs, f2 = apply(rhs) if rhs is not None else (None, set())
    missing = set(terms) - f1 - f2
    if missing:
        raise ValueError(f"`orders`: the terms {sorted(map(str, missing))} are not additive "
                         f"terms of the expanded expression.")
    if atoms:
        lhs = _doit_derivatives(lhs.subs(atoms))
        rhs = None if rhs is None else _doit_derivatives(rhs.subs(atoms))
    return lhs if rhs is None else sp.Eq(lhs, rhs)


def collect_orders(expr, eps, max_order, expansion=None):
    """Coefficients of eps**0 ... eps**max_order after substituting an expansion.

    Parameters
    ----------
    expr : sympy expression or Eq
        ``Eq(lhs, rhs)`` is treated as ``lhs - rhs``.
    eps : sympy.Symbol
    max_order : int
        Highest power kept (>= 0).
    expansion : dict, optional
        ``{x(t): x0(t) + eps*x1(t) + ...}`` (derivatives follow automatically).

    Returns
    -------
    dict
        ``{k: coefficient}``, each expanded; the problem at order k is ``coefficient = 0``.

    Examples
    --------
    >>> import sympy as sp
    >>> t, eps = sp.symbols("t epsilon"); x, x0, x1 = [sp.Function(n)(t) for n in "x x0 x1".split()]
    >>> collect_orders(x.diff(t, 2) + x + eps*x**3, eps, 1, {x: x0 + eps*x1})
    {0: x0(t) + Derivative(x0(t), (t, 2)), 1: x0(t)**3 + x1(t) + Derivative(x1(t), (t, 2))}
    """
    if not isinstance(eps, sp.Symbol):
        raise ValueError(f"`eps` must be a sympy Symbol, got {eps!r}.")
    if isinstance(max_order, bool) or not isinstance(max_order, (int, np.integer)) \
            or max_order < 0:
        raise ValueError(f"`max_order` must be an integer >= 0, got {max_order!r}.")
    lhs, rhs = _split(expr, "expr")
    e = lhs - rhs if rhs is not None else lhs
    if expansion:
        if not isinstance(expansion, dict):
            raise ValueError("`expansion` must be a dict {x(t): x0(t) + eps*x1(t) + ...}.")
        e = _doit_derivatives(e.subs({k: _expr(f"expansion[{k!r}]", v)
                                      for k, v in expansion.items()}))
    e = sp.expand(e)
    out = {}
    if e.is_polynomial(eps):
        poly = sp.Poly(e, eps)
        for k in range(int(max_order) + 1):
            out[k] = sp.expand(poly.coeff_monomial(eps**k))
    else:
        d = e
        for k in range(int(max_order) + 1):
            out[k] = sp.expand(d.subs(eps, 0) / math.factorial(k))
            d = sp.diff(d, eps)
    return out


# =========================================================================================
# exact vs truncated
# =========================================================================================
@dataclass(frozen=True, repr=False)
class ModelComparison(Result):
    """Two models integrated from the same state; see :func:`compare_models`.

    Attributes
    ----------
    t : ndarray
        Sample times (s).
    exact, approximate : Trajectory
        The two responses.
    error : ndarray, shape (n_states, n_points)
        ``approximate.x - exact.x``.
    max_error : ndarray
        Largest absolute error of each state.
    success : bool
    message : str
    """

    t: np.ndarray
    exact: object
    approximate: object
    error: np.ndarray
    max_error: np.ndarray
    success: bool
    message: str

    def __repr__(self):
        errs = ", ".join(f"{s}: {e:.3g}" for s, e in zip(self.exact.states, self.max_error))
        return f"ModelComparison(max |error| {errs})"

    def plot(self, ax=None, state=0):
        """Both responses of one state and their difference (dashed); returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        i = self.exact.system.state_index(state)
        name = self.exact.states[i]
        lines = ax.plot(self.t, self.exact.x[i], label=f"{self.exact.system.name}")
        lines += ax.plot(self.t, self.approximate.x[i], "--",
                         label=f"{self.approximate.system.name}")
        lines += ax.plot(self.t, self.error[i], ":", color="0.4", label="difference")
        ax.set_xlabel("t")
        ax.set_ylabel(name)
        ax.legend(fontsize="small")
        return lines


def compare_models(exact_system, truncated_system, x0, t_span, **simulate_kwargs):
    """Integrate an exact and an approximate model from ``x0`` and return the difference.

    Parameters
    ----------
    exact_system, truncated_system : System
        Systems with the same states (e.g. ``eom.to_system(p)`` and
        ``eom.taylor(3).to_system(p)``).
    x0 : array_like
        Initial state.
    t_span : float
        Duration (s).
    **simulate_kwargs
        Passed to :func:`nvlib.simulate` (``n_points``, ``rtol``, ...).

    Returns
    -------
    ModelComparison
    """
    from .simulate import simulate
    if tuple(exact_system.states) != tuple(truncated_system.states):
        raise ValueError(f"The systems must have the same states, got {exact_system.states} "
                         f"and {truncated_system.states}.")
    t_span = check_real("t_span", t_span, 0, low_open=True)
    kwargs = dict(simulate_kwargs)
    t_eval = kwargs.pop("t_eval", None)
    a = simulate(exact_system, x0, t_span, t_eval=t_eval, **kwargs)
    kwargs.pop("n_points", None)
    b = simulate(truncated_system, x0, t_span, t_eval=a.t, **kwargs)
    n = min(a.x.shape[1], b.x.shape[1])
    err = b.x[:, :n] - a.x[:, :n]
    ok = a.success and b.success
    msg = "both integrations completed" if ok else f"exact: {a.message}; approximate: {b.message}"
    return ModelComparison(t=a.t[:n], exact=a, approximate=b, error=err,
                           max_error=np.max(np.abs(err), axis=1), success=ok, message=msg)


class _PeriodOf:
    """``period(p)`` of a generated system: a lambdified expression of the parameters."""

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, p):
        return float(self.fn(*p))
