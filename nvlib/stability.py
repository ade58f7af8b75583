r"""Stability of fixed points (lecture 23 · 4.1): Routh–Hurwitz, Lyapunov, trace–determinant.

Three ways of deciding whether a fixed point :math:`\mathbf x^*` of
:math:`\dot{\mathbf x} = \mathbf f(\mathbf x)` is stable:

* **Routh–Hurwitz** (:func:`routh_hurwitz`): the linearisation is asymptotically stable
  when every root of the characteristic polynomial
  :math:`a_0 s^n + a_1 s^{n-1} + \dots + a_n = \det(s\mathbf I - \mathbf A)` lies in the left
  half plane; the Routh table decides it without computing the roots, numerically or with
  symbolic coefficients;
* **Lyapunov's direct method** (:func:`lyapunov_test`): a function :math:`V` positive
  definite about :math:`\mathbf x^*` with :math:`\dot V = \nabla V\cdot\mathbf f` negative
  (semi)definite proves (asymptotic) stability of the nonlinear system, and a level set
  of :math:`V` estimates the region of attraction;
* the **trace–determinant plane** of planar systems (:func:`classify_trace_determinant`,
  :func:`trace_determinant_path`): :math:`\lambda^2 - \tau\lambda + \Delta = 0` with
  :math:`\tau = \operatorname{tr}\mathbf A`, :math:`\Delta = \det\mathbf A`.

sympy is imported only inside the functions that need it.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from ._validation import check_int, check_array, check_real
from ._tracking import follow_equilibria
from .equilibria import classify_eigenvalues, find_fixed_point
from .results import Result
from .systems import System

__all__ = ["characteristic_polynomial", "routh_hurwitz", "RouthHurwitz",
           "lyapunov_derivative", "lyapunov_test", "LyapunovTest", "Definiteness",
           "classify_trace_determinant", "trace_determinant_path", "TraceDeterminantPath",
           "TRACE_DETERMINANT_REGIONS"]

_EPS3 = np.finfo(float).eps ** (1 / 3)


def _is_sympy(obj):
    """True for a sympy object (checked by module name, so sympy is not imported)."""
    return type(obj).__module__.split(".")[0] == "sympy"


def _has_sympy(obj):
    if _is_sympy(obj):
        return True
    if isinstance(obj, (list, tuple)):
        return any(_has_sympy(o) for o in obj)
    if isinstance(obj, np.ndarray) and obj.dtype == object:
        return any(_has_sympy(o) for o in obj.ravel())
    return False


# ---------------------------------------------------------------------------------------
# Characteristic polynomial and Routh–Hurwitz
# ---------------------------------------------------------------------------------------
def characteristic_polynomial(A, s=None):
    r"""Coefficients of :math:`\det(s\mathbf I - \mathbf A) = s^n + a_1 s^{n-1} + \dots + a_n`.

    Parameters
    ----------
    A : array_like or sympy.Matrix, shape (n, n)
        Square matrix (a Jacobian). A matrix with sympy entries gives sympy coefficients.
    s : sympy.Symbol, optional
        Variable of the symbolic polynomial (default ``Symbol("s")``); unused for numbers.

    Returns
    -------
    ndarray of float, shape (n + 1,), or list of sympy expressions
        :math:`[1, a_1, \dots, a_n]`, highest power first (``numpy.roots`` order).

    Raises
    ------
    ValueError
        If ``A`` is empty, not square or not finite.

    Examples
    --------
    >>> characteristic_polynomial([[0.0, 1.0], [-4.0, -0.4]])
    array([1. , 0.4, 4. ])
    """
    return _charpoly(A, s, "A")


def _charpoly(A, s, name):
    if _has_sympy(A) or (isinstance(A, (list, tuple)) and any(_has_sympy(r) for r in A)):
        import sympy as sp
        try:
            M = sp.Matrix(A)
        except (ValueError, TypeError) as err:
            raise ValueError(f"`{name}` must be a square matrix: {err}") from None
        if M.rows == 0 or M.rows != M.cols:
            raise ValueError(f"`{name}` must be a non-empty square matrix, got shape {M.shape}.")
        s = sp.Symbol("s") if s is None else s
        return [sp.expand(c) for c in M.charpoly(s).all_coeffs()]
    A = check_array(name, A, ndim=2)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"`{name}` must be square, got shape {A.shape}.")
    return np.real_if_close(np.poly(A)).astype(float)


@dataclass(frozen=True, repr=False)
class RouthHurwitz(Result):
    r"""Result of :func:`routh_hurwitz`.

    Attributes
    ----------
    coefficients : ndarray or list of sympy.Expr
        :math:`a_0, \dots, a_n`, highest power first (sign-normalised to :math:`a_0 > 0`
        when :math:`a_0` is a negative number).
    table : ndarray, shape (n + 1, n // 2 + 1), or sympy.Matrix
        The Routh table, row k belonging to :math:`s^{n-k}`.
    first_column : ndarray or list
        Its first column (after the special-case substitutions).
    sign_changes : int or None
        Sign changes in the first column = number of roots in the right half plane
        (numeric only).
    n_imaginary : int or None
        Roots on the imaginary axis found through an auxiliary polynomial (numeric only).
    stable : bool or None
        All roots in the open left half plane; None when symbolic conditions decide.
    hurwitz_determinants : ndarray or list
        Leading principal minors :math:`\Delta_1, \dots, \Delta_n` of the Hurwitz matrix
        :math:`H_{ij} = a_{2j - i}` (1-based, :math:`a_k = 0` outside :math:`0..n`); stable iff all
        are positive (for :math:`a_0 > 0`).
    conditions : list
        Symbolic: the stability conditions as sympy inequalities, reduced (factors already
        known to be positive from earlier conditions removed), e.g. ``[a > 0, a*b - c > 0,
        c > 0]`` for :math:`s^3 + as^2 + bs + c`.  Numeric: the same as booleans.
    special_cases : list of str
        Where the epsilon method or an auxiliary polynomial was used.
    auxiliary : list
        Auxiliary polynomials (coefficients, highest power first) of rows of zeros.
    symbolic : bool
    success, status, message :
        ``status`` is ``"stable"``, ``"unstable"``, ``"marginal"`` (no root to the right, some
        on the imaginary axis) or ``"symbolic"``.
    """

    coefficients: object
    table: object
    first_column: object
    sign_changes: int | None
    n_imaginary: int | None
    stable: bool | None
    hurwitz_determinants: object
    conditions: list
    special_cases: list
    auxiliary: list
    symbolic: bool
    success: bool
    status: str
    message: str
    variable: object = None

    @property
    def n_rhp(self):
        """Number of roots in the right half plane (= ``sign_changes``)."""
        return self.sign_changes

    def __repr__(self):
        n = len(self.coefficients) - 1
        if self.symbolic:
            conds = ", ".join(str(c) for c in self.conditions)
            return f"RouthHurwitz(degree {n}, symbolic, conditions=[{conds}])"
        return (f"RouthHurwitz(degree {n}, sign_changes={self.sign_changes}, "
                f"n_imaginary={self.n_imaginary}, status={self.status!r})")

    def roots(self):
        """Roots of the polynomial by ``numpy.roots`` (numeric only; for checking)."""
        if self.symbolic:
            raise ValueError("roots() needs numeric coefficients; this result is symbolic.")
        return np.roots(self.coefficients)

    def plot(self, ax=None):
        """Roots in the complex plane with the imaginary axis (numeric only); returns artists."""
        from .plotting import get_ax
        lam = self.roots()
        ax = get_ax(ax)
        artists = [ax.axvline(0.0, color="0.5", lw=0.8), ax.axhline(0.0, color="0.8", lw=0.6)]
        artists += ax.plot(lam.real, lam.imag, "x", color="tab:red", ms=8)
        ax.set_xlabel("Re s")
        ax.set_ylabel("Im s")
        ax.set_title(f"{self.sign_changes} root(s) in the right half plane")
        return artists


def _poly_from_input(coefficients, s):
    """('numeric', array) or ('symbolic', list of sympy exprs, symbol)."""
    if _is_sympy(coefficients) and not isinstance(coefficients, (list, tuple)):
        import sympy as sp
        if isinstance(coefficients, sp.MatrixBase):
            raise ValueError("`coefficients` got a matrix; pass it as `matrix=`.")
        if isinstance(coefficients, sp.Poly):
            if len(coefficients.gens) != 1:
                raise ValueError(f"`coefficients` must be a polynomial in one variable, got "
                                 f"generators {coefficients.gens}.")
            return "symbolic", list(coefficients.all_coeffs()), coefficients.gens[0]
        expr = sp.sympify(coefficients)
        if s is None:
            free = sorted(expr.free_symbols, key=str)
            named = [x for x in free if x.name == "s"]
            if named:
                s = named[0]
            elif len(free) == 1:
                s = free[0]
            else:
                raise ValueError(f"`coefficients` = {expr} has symbols {free}: pass the "
                                 "variable as `s=`.")
        if not expr.is_polynomial(s):
            raise ValueError(f"`coefficients` = {expr} is not a polynomial in {s}.")
        try:
            poly = sp.Poly(expr, s)
        except sp.PolynomialError as err:
            raise ValueError(f"`coefficients` = {expr} is not a polynomial in {s}: {err}") from None
        return "symbolic", list(poly.all_coeffs()), s
    if _has_sympy(coefficients):
        import sympy as sp
        coeffs = [sp.sympify(c) for c in coefficients]
        if not all(c.is_number for c in coeffs):
            return "symbolic", coeffs, sp.Symbol("s") if s is None else s
        coefficients = [complex(c) for c in coeffs]
        coefficients = [c.real for c in coefficients] if all(c.imag == 0 for c in coefficients) \
            else coefficients
    arr = check_array("coefficients", coefficients, ndim=1)
    return "numeric", arr, None


def routh_hurwitz(coefficients=None, *, matrix=None, s=None, tol=1e-10, epsilon=1e-8):
    r"""Routh table and Hurwitz conditions of :math:`a_0 s^n + a_1 s^{n-1} + \dots + a_n`.

    The Routh table has the rows :math:`[a_0, a_2, a_4, \dots]`, :math:`[a_1, a_3, \dots]`
    and, below, :math:`r_{k,j} = (r_{k-1,0}\,r_{k-2,j+1} - r_{k-2,0}\,r_{k-1,j+1})/r_{k-1,0}`.
    The number of sign changes in its first column equals the number of roots with a
    positive real part; the polynomial is Hurwitz (all roots in the open left half plane)
    iff the whole first column has one sign, equivalently iff the Hurwitz determinants
    :math:`\Delta_1, \dots, \Delta_n` are positive (for :math:`a_0 > 0`).

    Special cases (Routh's rules):

    * a zero first element in a row that is not all zero is replaced by a small
      :math:`\varepsilon > 0` (``epsilon`` times the largest coefficient; a positive symbol
      ``epsilon`` in symbolic tables) and the table continued: the count of sign changes is
      that of the limit :math:`\varepsilon\to 0^+`;
    * a row of zeros: the row above holds the auxiliary polynomial :math:`P(s)` (even or odd,
      its roots symmetric about the origin, e.g. a pair :math:`\pm i\omega`); its derivative
      :math:`P'(s)` replaces the zero row.  Roots on the imaginary axis =
      :math:`\deg P - 2\times` (sign changes from the row of :math:`P` on).

    Parameters
    ----------
    coefficients : array_like of float, list of sympy.Expr, sympy.Poly or sympy.Expr
        :math:`[a_0, \dots, a_n]` highest power first (``numpy.roots`` order), or a sympy
        polynomial in ``s``.
    matrix : array_like or sympy.Matrix, shape (n, n), optional
        Instead of ``coefficients``: use :math:`\det(s\mathbf I - \mathbf A)`
        (:func:`characteristic_polynomial`).
    s : sympy.Symbol, optional
        The variable of a symbolic expression (default: the symbol named ``s``, or the only
        symbol).
    tol : float
        Numeric entries with :math:`|r| \le` ``tol`` times the size of the two rows above
        count as zero.
    epsilon : float
        Relative size of the :math:`\varepsilon` of the epsilon method.

    Returns
    -------
    RouthHurwitz

    Raises
    ------
    ValueError
        For empty or non-finite coefficients, :math:`a_0 = 0`, both or neither of
        ``coefficients`` and ``matrix``, a non-square matrix, or a sympy expression that is
        not a polynomial.

    Notes
    -----
    Routh (1877); Hurwitz (1895); Nayfeh & Balachandran (1995), sec. 2.3; Ogata, *Modern
    Control Engineering*, sec. 5.6 (special cases).

    Examples
    --------
    >>> rh = routh_hurwitz([1.0, 2.0, 3.0, 10.0])     # s^3 + 2s^2 + 3s + 10
    >>> rh.sign_changes, rh.stable
    (2, False)

    Symbolic, :math:`s^3 + as^2 + bs + c`:

    >>> import sympy as sp
    >>> a, b, c, s = sp.symbols("a b c s")
    >>> routh_hurwitz(s**3 + a*s**2 + b*s + c).conditions
    [a > 0, a*b - c > 0, c > 0]
    """
    if (coefficients is None) == (matrix is None):
        raise ValueError("Pass exactly one of `coefficients` and `matrix`.")
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    epsilon = check_real("epsilon", epsilon, 0, 1, low_open=True, high_open=True)
    if matrix is not None:
        if _has_sympy(matrix):
            import sympy as sp
            s = sp.Symbol("s") if s is None else s
        coefficients = _charpoly(matrix, s, "matrix")
        if not _has_sympy(coefficients):
            coefficients = np.asarray(coefficients, dtype=float)
    kind, coeffs, *rest = _poly_from_input(coefficients, s)
    if kind == "numeric":
        return _routh_numeric(coeffs, tol, epsilon)
    return _routh_symbolic(coeffs, rest[0])


def _hurwitz_matrix(a, zero):
    n = len(a) - 1
    H = [[zero] * n for _ in range(n)]
    for i in range(n):
        for j in range(n):
            k = 2 * (j + 1) - (i + 1)
            if 0 <= k <= n:
                H[i][j] = a[k]
    return H


def _routh_numeric(a, tol, epsilon):
    if np.iscomplexobj(a):
        raise ValueError("`coefficients` must be real.")
    if a[0] == 0:
        raise ValueError("The leading coefficient `coefficients[0]` must be non-zero.")
    if a[0] < 0:
        a = -a
    n = a.size - 1
    m = n // 2 + 1
    T = np.zeros((n + 1, m))
    T[0, :a[0::2].size] = a[0::2]
    if n >= 1:
        T[1, :a[1::2].size] = a[1::2]
    eps = epsilon * float(np.max(np.abs(a)))
    special, aux, aux_rows = [], [], []
    for i in range(1, n + 1):
        if i >= 2:
            for j in range(m - 1):
                T[i, j] = (T[i - 1, 0] * T[i - 2, j + 1] - T[i - 2, 0] * T[i - 1, j + 1]) \
                    / T[i - 1, 0]
        scale = max(float(np.max(np.abs(T[i - 1]))), float(np.max(np.abs(T[i - 2]))) if i >= 2
                    else 0.0)
        T[i, np.abs(T[i]) <= tol * scale] = 0.0
        if np.all(T[i] == 0.0):          # row of zeros: derivative of the auxiliary polynomial
            d = n - (i - 1)
            p = np.zeros(d + 1)
            p[0::2] = T[i - 1, :d // 2 + 1]
            aux.append(p)
            aux_rows.append(i - 1)
            powers = d - 2 * np.arange(m)
            T[i] = np.where(powers > 0, T[i - 1] * powers, 0.0)
            special.append(f"row {i} (s^{n - i}) all zero: auxiliary polynomial "
                           f"{np.array2string(p, precision=6)} (degree {d}), replaced by its "
                           "derivative")
        if T[i, 0] == 0.0:
            T[i, 0] = eps
            special.append(f"row {i} (s^{n - i}) starts with 0: replaced by epsilon = {eps:.3g}")
    col = T[:, 0].copy()
    signs = np.sign(col)
    changes = int(np.sum(signs[1:] != signs[:-1]))
    n_imag = 0
    if aux_rows:
        r = aux_rows[0]
        below = int(np.sum(signs[r + 1:] != signs[r:-1]))
        n_imag = int(aux[0].size - 1 - 2 * below)
    H = np.array(_hurwitz_matrix(list(a), 0.0), dtype=float).reshape(n, n)
    dets = np.array([np.linalg.det(H[:k, :k]) for k in range(1, n + 1)])
    stable = bool(changes == 0 and not special)
    status = "stable" if stable else ("unstable" if changes > 0 else "marginal")
    msg = {"stable": "all roots in the open left half plane",
           "unstable": f"{changes} root(s) in the right half plane",
           "marginal": f"no root in the right half plane, {n_imag} on the imaginary axis"}[status]
    if changes > 0 and n_imag:
        msg += f" and {n_imag} on the imaginary axis"
    return RouthHurwitz(coefficients=a, table=T, first_column=col, sign_changes=changes,
                        n_imaginary=n_imag, stable=stable, hurwitz_determinants=dets,
                        conditions=[bool(c > 0) for c in col], special_cases=special,
                        auxiliary=aux, symbolic=False, success=True, status=status,
                        message=msg)


def _reduced_conditions(dets, a0):
    """Hurwitz determinants > 0, each with the factors known positive from earlier ones
    (and even powers) removed: s^3 + a s^2 + b s + c gives a > 0, ab - c > 0, c > 0."""
    import sympy as sp
    known, out = [], []
    if not a0.is_number:
        out.append(sp.StrictGreaterThan(a0, 0))
        known.append(a0)
    for D in dets:
        num, den = sp.fraction(sp.factor(sp.together(D)))
        const, factors = sp.factor_list(num * den)     # den > 0 not assumed: same sign as num*den
        sign = sp.sign(const) if const.is_number else 1
        keep = [] if const.is_number else [const]
        for f, mult in factors:
            if mult % 2 == 0 or f.is_positive:
                continue
            if f.is_negative:
                sign *= (-1) ** mult
                continue
            if any(sp.expand(f - k) == 0 for k in known):
                continue
            if any(sp.expand(f + k) == 0 for k in known):
                sign *= (-1) ** mult
                continue
            keep.append(f)
        expr = sp.Mul(*keep) * sign
        if expr.is_number:
            if not expr > 0:
                out.append(sp.false)
            continue
        out.append(sp.StrictGreaterThan(expr, 0))
        known.append(expr)
    return out


def _routh_symbolic(coeffs, s):
    import sympy as sp
    coeffs = [sp.sympify(c) for c in coeffs]
    if not coeffs:
        raise ValueError("`coefficients` must not be empty.")
    if sp.simplify(coeffs[0]) == 0:
        raise ValueError("The leading coefficient `coefficients[0]` must be non-zero.")
    for c in coeffs:
        if c.is_number and not c.is_finite:
            raise ValueError("All `coefficients` must be finite.")
        if s in c.free_symbols:
            raise ValueError(f"`coefficients` must not contain the variable {s}.")
    if coeffs[0].is_number and coeffs[0] < 0:
        coeffs = [-c for c in coeffs]
    n = len(coeffs) - 1
    m = n // 2 + 1
    eps = sp.Symbol("epsilon", positive=True)
    T = [[sp.S.Zero] * m for _ in range(n + 1)]
    for j, c in enumerate(coeffs[0::2]):
        T[0][j] = c
    if n >= 1:
        for j, c in enumerate(coeffs[1::2]):
            T[1][j] = c
    special, aux = [], []
    for i in range(1, n + 1):
        if i >= 2:
            for j in range(m - 1):
                T[i][j] = sp.factor(sp.cancel((T[i - 1][0] * T[i - 2][j + 1]
                                               - T[i - 2][0] * T[i - 1][j + 1]) / T[i - 1][0]))
        if all(sp.simplify(e) == 0 for e in T[i]):
            d = n - (i - 1)
            p = sum(T[i - 1][k] * s ** (d - 2 * k) for k in range(d // 2 + 1))
            aux.append(sp.Poly(p, s).all_coeffs())
            T[i] = [T[i - 1][k] * (d - 2 * k) if d - 2 * k > 0 else sp.S.Zero for k in range(m)]
            special.append(f"row {i} all zero: auxiliary polynomial {p}, replaced by its "
                           "derivative")
        if sp.simplify(T[i][0]) == 0:
            T[i][0] = eps
            special.append(f"row {i} starts with 0: replaced by epsilon > 0")
    col = [T[i][0] for i in range(n + 1)]
    H = sp.Matrix(_hurwitz_matrix(coeffs, sp.S.Zero)) if n else sp.zeros(0, 0)
    dets = [sp.factor(H[:k, :k].det(method="berkowitz")) for k in range(1, n + 1)]
    conds = _reduced_conditions(dets, coeffs[0])
    stable = None
    if all(c in (sp.true, sp.false) for c in conds):
        stable = all(c == sp.true for c in conds)
    return RouthHurwitz(coefficients=coeffs, table=sp.Matrix(T), first_column=col,
                        sign_changes=None, n_imaginary=None, stable=stable,
                        hurwitz_determinants=dets, conditions=conds, special_cases=special,
                        auxiliary=aux, symbolic=True, success=True, status="symbolic",
                        message="stable iff all `conditions` hold (with a0 > 0)",
                        variable=s)


# ---------------------------------------------------------------------------------------
# Lyapunov's direct method
# ---------------------------------------------------------------------------------------
def _check_symbolic_field(V, rhs, states):
    import sympy as sp
    states = tuple(states) if isinstance(states, (list, tuple)) else (states,)
    if not states or not all(isinstance(x, sp.Symbol) for x in states):
        raise ValueError(f"`states` must be a non-empty sequence of sympy Symbols, got {states}.")
    seq = isinstance(rhs, (list, tuple)) or (_is_sympy(rhs) and hasattr(rhs, "__len__"))
    rhs = tuple(rhs) if seq else (rhs,)
    if len(rhs) != len(states):
        raise ValueError(f"`rhs` must have one component per state ({len(states)}), got "
                         f"{len(rhs)}.")
    try:
        V = sp.sympify(V)
        rhs = tuple(sp.sympify(f) for f in rhs)
    except (sp.SympifyError, TypeError) as err:
        raise ValueError(f"`V` and `rhs` must be sympy expressions: {err}") from None
    return V, rhs, states


def lyapunov_derivative(V, rhs, states):
    r"""Derivative of :math:`V` along the flow, :math:`\dot V = \nabla V\cdot\mathbf f`.

    Parameters
    ----------
    V : sympy.Expr
        Candidate Lyapunov function of the states.
    rhs : sequence of sympy.Expr
        :math:`\mathbf f(\mathbf x)`, one component per state.
    states : sequence of sympy.Symbol

    Returns
    -------
    sympy.Expr
        :math:`\sum_i \partial V/\partial x_i\, f_i`, simplified.

    Examples
    --------
    Damped pendulum :math:`\ddot\theta + c\dot\theta + \sin\theta = 0`:

    >>> import sympy as sp
    >>> th, w, c = sp.symbols("theta omega c")
    >>> lyapunov_derivative(w**2 / 2 + 1 - sp.cos(th), [w, -c*w - sp.sin(th)], [th, w])
    -c*omega**2
    """
    import sympy as sp
    V, rhs, states = _check_symbolic_field(V, rhs, states)
    return sp.simplify(sum(sp.diff(V, x) * f for x, f in zip(states, rhs)))


@dataclass(frozen=True, repr=False)
class Definiteness:
    """Sign of a function about the equilibrium and how it was decided.

    Attributes
    ----------
    kind : str
        ``"positive definite"``, ``"positive semidefinite"``, ``"negative definite"``,
        ``"negative semidefinite"``, ``"indefinite"`` or ``"zero"``.
    proven : bool
        Decided exactly (sympy) rather than by sampling.
    method : str
        ``"linear term"``, ``"even monomials"``, ``"Hessian"`` (Sylvester/eigenvalues,
        local), ``"sampling"`` or ``"counterexample"``.
    hessian_eigenvalues : ndarray
    """

    kind: str
    proven: bool
    method: str
    hessian_eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __repr__(self):
        how = "proven" if self.proven else "sampled"
        return f"{self.kind} ({how}: {self.method})"


def _negate_kind(kind):
    swap = {"positive": "negative", "negative": "positive"}
    first = kind.split()[0]
    return kind.replace(first, swap[first], 1) if first in swap else kind


def _definiteness(expr, y, fn, radius, n_grid, grid_pts, tol=1e-12):
    """Definiteness of expr(y) about y = 0 (expr already shifted, numeric coefficients)."""
    import sympy as sp
    at0 = {v: 0 for v in y}
    grad = [sp.diff(expr, v).subs(at0) for v in y]
    gvals = [complex(sp.N(g)) for g in grad]
    H = sp.Matrix(len(y), len(y), lambda i, j: sp.diff(expr, y[i], y[j]).subs(at0))
    Hn = np.array(H.evalf(), dtype=float)
    hev = np.linalg.eigvalsh((Hn + Hn.T) / 2)
    if any(abs(g) > 1e-12 for g in gvals):
        return Definiteness("indefinite", True, "linear term", hev)
    if sp.simplify(expr) == 0:
        return Definiteness("zero", True, "identically zero", hev)
    # exact certificate: a polynomial whose monomials all have even exponents and
    # coefficients of one sign is semidefinite; definite if every state has a pure power
    poly = None
    try:
        if sp.expand(expr).is_polynomial(*y):
            poly = sp.Poly(sp.expand(expr), *y)
    except sp.PolynomialError:
        poly = None
    if poly is not None:
        terms = poly.terms()
        coeffs = [float(c) for _, c in terms]
        even = all(all(e % 2 == 0 for e in mon) for mon, _ in terms)
        if even and (all(c > 0 for c in coeffs) or all(c < 0 for c in coeffs)):
            sign = "positive" if coeffs[0] > 0 else "negative"
            pure = all(any(mon[i] > 0 and sum(mon) == mon[i] for mon, _ in terms)
                       for i in range(len(y)))
            kind = f"{sign} {'definite' if pure else 'semidefinite'}"
            return Definiteness(kind, True, "even monomials", hev)
    scale = max(1.0, float(np.max(np.abs(hev)))) if hev.size else 1.0
    if np.all(hev > 1e-12 * scale):
        return Definiteness("positive definite", True, "Hessian", hev)
    if np.all(hev < -1e-12 * scale):
        return Definiteness("negative definite", True, "Hessian", hev)
    if np.any(hev > 1e-12 * scale) and np.any(hev < -1e-12 * scale):
        return Definiteness("indefinite", True, "Hessian", hev)
    # singular Hessian: sample a neighbourhood
    with np.errstate(all="ignore"):
        vals = np.broadcast_to(np.asarray(fn(*grid_pts), dtype=float), grid_pts[0].shape)
    r = np.sqrt(sum(g ** 2 for g in grid_pts))
    off = r > 1e-12 * max(1.0, radius)
    v = vals[off]
    vscale = max(float(np.nanmax(np.abs(v))), 1e-300)
    pos, neg = v > tol * vscale, v < -tol * vscale
    if pos.any() and neg.any():
        return Definiteness("indefinite", True, "counterexample", hev)
    if pos.any():
        kind = "positive semidefinite" if (~pos).any() else "positive definite"
    elif neg.any():
        kind = "negative semidefinite" if (~neg).any() else "negative definite"
    else:
        kind = "zero"
    return Definiteness(kind, False, "sampling", hev)


@dataclass(frozen=True, repr=False)
class LyapunovTest(Result):
    r"""Result of :func:`lyapunov_test`.

    Attributes
    ----------
    V, Vdot : sympy.Expr
        The candidate and its derivative along the flow (parameters substituted).
    states : tuple of sympy.Symbol
    equilibrium : ndarray
    V_definiteness, minus_Vdot_definiteness : Definiteness
        Of :math:`V - V(\mathbf x^*)` and of :math:`-\dot V` about :math:`\mathbf x^*`.
    verdict : str
        ``"asymptotically stable"``, ``"stable"`` or ``"inconclusive"``.
    lasalle : str or None
        The LaSalle check (when requested): the points where :math:`\dot V` and its Lie
        derivatives vanish, and whether only :math:`\mathbf x^*` remains.
    region_level : float
        :math:`c^*`: the connected component around :math:`\mathbf x^*` of the sublevel set
        :math:`\{V - V(\mathbf x^*) < c^*\}` is an estimate of the region of attraction
        (0 unless the verdict is asymptotic stability).
    grid : tuple of ndarray
        The sampling grid (one array per state, shape ``(n_grid,) * n``).
    region : ndarray of bool
        Grid points inside the estimate.
    success, status, message :
    """

    V: object
    Vdot: object
    states: tuple
    equilibrium: np.ndarray
    V_definiteness: Definiteness
    minus_Vdot_definiteness: Definiteness
    verdict: str
    lasalle: str | None
    region_level: float
    grid: tuple
    region: np.ndarray
    success: bool
    status: str
    message: str
    _V_values: np.ndarray = field(repr=False, default=None)
    _Vdot_values: np.ndarray = field(repr=False, default=None)

    def __repr__(self):
        return (f"LyapunovTest(verdict={self.verdict!r}, V: {self.V_definiteness!r}, "
                f"-Vdot: {self.minus_Vdot_definiteness!r}, region V < {self.region_level:.6g})")

    def plot(self, ax=None, levels=12):
        """Planar: level curves of V, the region where V̇ > 0 shaded, the region-of-attraction
        estimate V = c* in red. One state: V and V̇ against x. Returns artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        n = len(self.states)
        artists = []
        if n == 1:
            x = self.grid[0]
            artists += ax.plot(x, self._V_values, label="V")
            artists += ax.plot(x, self._Vdot_values, "--", label="V̇")
            artists.append(ax.axhline(self.region_level, color="tab:red", lw=0.8))
            ax.set_xlabel(str(self.states[0]))
            ax.legend()
            return artists
        if n != 2:
            raise ValueError(f"plot needs one or two states, this test has {n}.")
        X, Y = self.grid
        artists.append(ax.contour(X, Y, self._V_values, levels=levels, colors="0.6",
                                  linewidths=0.7))
        artists.append(ax.contourf(X, Y, (self._Vdot_values > 0).astype(float),
                                   levels=[0.5, 1.5], colors=["#fdd0a2"]))
        if self.region_level > 0 and self.region.any():
            artists.append(ax.contour(X, Y, self.region.astype(float), levels=[0.5],
                                      colors="tab:red", linewidths=1.8))
        artists += ax.plot(*self.equilibrium[:2], "o", color="k")
        ax.set_xlabel(str(self.states[0]))
        ax.set_ylabel(str(self.states[1]))
        ax.set_title(f"{self.verdict}; V < {self.region_level:.4g}")
        return artists


def _component_levels(V, origin_index):
    """Minimax level: the smallest c such that grid point k is connected to the origin
    through points with V < c (Dijkstra with max instead of +)."""
    shape = V.shape
    level = np.full(shape, np.inf)
    level[origin_index] = V[origin_index]
    heap = [(V[origin_index], origin_index)]
    ndim = len(shape)
    while heap:
        c, idx = heapq.heappop(heap)
        if c > level[idx]:
            continue
        for d in range(ndim):
            for step in (-1, 1):
                j = list(idx)
                j[d] += step
                if not 0 <= j[d] < shape[d]:
                    continue
                j = tuple(j)
                cj = max(c, V[j])
                if cj < level[j]:
                    level[j] = cj
                    heapq.heappush(heap, (cj, j))
    return level


def lyapunov_test(V, rhs, states, equilibrium=None, *, params=None, radius=1.0, n_grid=None,
                  lasalle=False, lie_order=3):
    r"""Lyapunov's direct method for a fixed point, with an estimate of its basin.

    With :math:`V(\mathbf x^*) = 0`, :math:`V > 0` near :math:`\mathbf x^*` and
    :math:`\dot V = \nabla V\cdot\mathbf f`:

    * :math:`-\dot V` positive definite: asymptotically stable;
    * :math:`-\dot V` positive semidefinite: stable; with ``lasalle=True`` asymptotically
      stable if the largest invariant set in :math:`\{\dot V = 0\}` is :math:`\{\mathbf x^*\}`
      (LaSalle's invariance principle).

    **How definiteness is decided** (of :math:`V - V(\mathbf x^*)` and of :math:`-\dot V`,
    in :math:`\mathbf y = \mathbf x - \mathbf x^*`), in this order:

    1. a non-zero gradient at :math:`\mathbf y = 0`: indefinite (proven);
    2. a polynomial whose monomials all have even exponents and coefficients of one sign:
       semidefinite, and definite if every state has a pure power term (proven, global);
    3. the Hessian at 0 (exact sympy derivatives, eigenvalues evaluated in floating point):
       all eigenvalues positive → positive definite, all negative → negative definite,
       both signs → indefinite (proven, *local*: the quadratic part dominates near 0);
    4. a singular Hessian: the function is **sampled** on the grid of the box
       :math:`|y_i| \le` ``radius``; values of both signs prove indefiniteness (a
       counterexample), otherwise the result (definite if it vanishes only at 0 on the grid,
       semidefinite if it also vanishes elsewhere) is marked ``proven=False``.

    **LaSalle** (``lasalle=True``): sympy solves :math:`\dot V = L_f\dot V = \dots =
    L_f^{k}\dot V = 0` (``k = lie_order``) for the states; a trajectory that stays in
    :math:`\{\dot V = 0\}` satisfies all of them.  If the solutions are isolated points and
    :math:`\mathbf x^*` is the only one inside the box, the invariant set is
    :math:`\{\mathbf x^*\}`.  For periodic functions sympy returns principal solutions only
    (e.g. :math:`\theta = 0, \pi`): the box should not extend beyond one period.

    **Region of attraction** (numeric, on the grid): :math:`c^*` is the largest level such
    that the connected component of :math:`\{V < c^*\}` containing :math:`\mathbf x^*`
    contains no grid point with :math:`\dot V \ge 0` (other than :math:`\mathbf x^*`; with
    LaSalle only :math:`\dot V > 0` and the other solutions of step LaSalle count) and does
    not touch the boundary of the box.  The level is exact at the other solutions (e.g.
    :math:`V` at a saddle) and otherwise accurate to the grid spacing.

    Parameters
    ----------
    V : sympy.Expr
        Candidate function of ``states``.
    rhs : sequence of sympy.Expr
        The vector field.
    states : sequence of sympy.Symbol
    equilibrium : sequence of float, optional
        :math:`\mathbf x^*` (default the origin); must satisfy :math:`\mathbf f(\mathbf x^*)
        = 0`.
    params : dict, optional
        Values of the other symbols in ``V`` and ``rhs`` (Symbol or name → float).
    radius : float
        Half-width of the sampling box around :math:`\mathbf x^*`.
    n_grid : int, optional
        Grid points per state (default 801, 201, 41 for 1, 2, 3 states).
    lasalle : bool
        Apply LaSalle's invariance principle when :math:`-\dot V` is only semidefinite.
    lie_order : int
        Number of Lie derivatives used by the LaSalle check.

    Returns
    -------
    LyapunovTest

    Raises
    ------
    ValueError
        For a point that is not an equilibrium, unknown free symbols, more than 3 states,
        or malformed input.

    Examples
    --------
    Damped pendulum, :math:`V = \tfrac12\dot\theta^2 + 1 - \cos\theta`:

    >>> import sympy as sp
    >>> th, w = sp.symbols("theta omega")
    >>> res = lyapunov_test(w**2/2 + 1 - sp.cos(th), [w, -0.5*w - sp.sin(th)], [th, w],
    ...                     radius=3.5, lasalle=True)
    >>> res.verdict, round(res.region_level, 3)       # saddle energy 2, to the grid spacing
    ('asymptotically stable', 2.0)
    """
    import sympy as sp
    V, rhs, states = _check_symbolic_field(V, rhs, states)
    n = len(states)
    if n > 3:
        raise ValueError(f"lyapunov_test samples a grid: at most 3 states, got {n}.")
    subs = {}
    for key, val in (params or {}).items():
        sym = key if isinstance(key, sp.Symbol) else sp.Symbol(str(key))
        subs[sym] = check_real(f"params[{key!r}]", val)
    V = V.subs(subs)
    rhs = tuple(f.subs(subs) for f in rhs)
    free = (V.free_symbols | set().union(*(f.free_symbols for f in rhs))) - set(states)
    if free:
        raise ValueError(f"Give values of {sorted(map(str, free))} in `params`.")
    x_eq = np.zeros(n) if equilibrium is None else check_array("equilibrium", equilibrium,
                                                               shape=(n,))
    radius = check_real("radius", radius, 0, low_open=True)
    n_grid = {1: 801, 2: 201, 3: 41}[n] if n_grid is None else check_int("n_grid", n_grid,
                                                                                 5, 5001)
    if n_grid % 2 == 0:
        n_grid += 1                      # keep the equilibrium on the grid
    at_eq = dict(zip(states, (sp.Float(v) if v != int(v) else sp.Integer(int(v))
                              for v in x_eq)))
    resid = [float(abs(sp.N(f.subs(at_eq)))) for f in rhs]
    if max(resid) > 1e-9 * max(1.0, float(np.max(np.abs(x_eq)))):
        raise ValueError(f"`equilibrium` = {x_eq.tolist()} is not an equilibrium: |f| = "
                         f"{max(resid):.3g}; allowed |f| <= 1e-9.")
    Vdot = sp.simplify(sum(sp.diff(V, x) * f for x, f in zip(states, rhs)))
    y = sp.symbols(f"y0:{n}", real=True)
    shift = {x: yi + xe for x, yi, xe in zip(states, y, at_eq.values())}
    V0 = sp.N(V.subs(at_eq))
    Vs = sp.expand(V.subs(shift) - V0) if abs(complex(V0)) > 0 else V.subs(shift)
    mVd = -Vdot.subs(shift)
    axes = [np.linspace(-radius, radius, n_grid) for _ in range(n)]
    grid_y = np.meshgrid(*axes, indexing="ij")
    fV = sp.lambdify(y, Vs, "numpy")
    fD = sp.lambdify(y, mVd, "numpy")
    V_def = _definiteness(Vs, y, fV, radius, n_grid, grid_y)
    D_def = _definiteness(sp.expand(mVd) if mVd.is_polynomial(*y) else mVd, y, fD, radius,
                          n_grid, grid_y)
    V_pd = V_def.kind == "positive definite"
    notes = []
    las = None
    others = []
    if not V_pd:
        verdict = "inconclusive"
        notes.append(f"V is {V_def!r}, not positive definite")
    elif D_def.kind == "positive definite":
        verdict = "asymptotically stable"
    elif D_def.kind in ("positive semidefinite", "zero"):
        verdict = "stable"
        if lasalle:
            las, others, only = _lasalle(Vdot, rhs, states, x_eq, radius, lie_order)
            if only:
                verdict = "asymptotically stable"
    else:
        verdict = "inconclusive"
        notes.append(f"-dV/dt is {D_def!r}")
    if not lasalle and verdict == "stable":
        notes.append("-dV/dt is only semidefinite: try lasalle=True")
    # region of attraction on the grid
    with np.errstate(all="ignore"):
        Vg = np.broadcast_to(np.asarray(fV(*grid_y), dtype=float), grid_y[0].shape).copy()
        Dg = -np.broadcast_to(np.asarray(fD(*grid_y), dtype=float), grid_y[0].shape)
    centre = (n_grid // 2,) * n
    level = _component_levels(np.where(np.isfinite(Vg), Vg, np.inf), centre)
    r = np.sqrt(sum(g ** 2 for g in grid_y))
    dscale = max(float(np.nanmax(np.abs(Dg))), 1e-300)
    if verdict == "asymptotically stable" and las is not None:
        bad = Dg > 1e-12 * dscale
    else:
        bad = Dg >= -1e-14 * dscale
    bad &= r > 0
    bad |= ~np.isfinite(Dg)
    boundary = np.zeros(Vg.shape, dtype=bool)
    for d in range(n):
        sl = [slice(None)] * n
        sl[d] = 0
        boundary[tuple(sl)] = True
        sl[d] = -1
        boundary[tuple(sl)] = True
    candidates = [level[bad | boundary].min() if (bad | boundary).any() else np.inf]
    for pt in others:
        candidates.append(float(fV(*(pt - x_eq))))
    c_star = float(min(candidates)) if verdict == "asymptotically stable" else 0.0
    c_star = max(c_star, 0.0)
    region = level < c_star
    status = "decided" if verdict != "inconclusive" else "inconclusive"
    msg = "; ".join(notes) if notes else f"{verdict}: V {V_def!r}, -dV/dt {D_def!r}"
    return LyapunovTest(V=V, Vdot=Vdot, states=states, equilibrium=x_eq, V_definiteness=V_def,
                        minus_Vdot_definiteness=D_def, verdict=verdict, lasalle=las,
                        region_level=c_star, grid=tuple(g + xe for g, xe in zip(grid_y, x_eq)),
                        region=region, success=True, status=status, message=msg,
                        _V_values=Vg, _Vdot_values=Dg)


def _lasalle(Vdot, rhs, states, x_eq, radius, order):
    import sympy as sp
    eqs = [Vdot]
    g = Vdot
    for _ in range(order):
        g = sp.simplify(sum(sp.diff(g, x) * f for x, f in zip(states, rhs)))
        eqs.append(g)
    try:
        sols = sp.solve(eqs, list(states), dict=True)
    except (NotImplementedError, ValueError, TypeError) as err:
        return f"inconclusive: sympy could not solve dV/dt = L_f dV/dt = ... = 0 ({err})", [], False
    pts = []
    for sol in sols:
        vals = [sol.get(x, x) for x in states]
        if any(sp.sympify(v).free_symbols for v in vals):
            return (f"inconclusive: dV/dt = L_f dV/dt = ... = 0 has a continuum of solutions "
                    f"{sol}"), [], False
        try:
            p = np.array([complex(sp.N(v)) for v in vals])
        except TypeError:
            return f"inconclusive: solution {sol} is not numeric", [], False
        if np.all(np.abs(p.imag) < 1e-12):
            pts.append(p.real)
    inside = [p for p in pts if np.all(np.abs(p - x_eq) <= radius * (1 + 1e-12))]
    others = [p for p in inside if np.linalg.norm(p - x_eq) > 1e-9]
    if others:
        txt = (f"the set dV/dt = 0 contains other invariant candidates in the box: "
               f"{[np.round(p, 8).tolist() for p in others]}; the region estimate stops below "
               "them")
    else:
        txt = "only the equilibrium stays in dV/dt = 0 inside the box: asymptotically stable"
    return txt, others, True


# ---------------------------------------------------------------------------------------
# Trace–determinant plane
# ---------------------------------------------------------------------------------------
#: Names of the regions and boundaries of the trace–determinant plane (planar systems).
TRACE_DETERMINANT_REGIONS = (
    "saddle", "stable node", "stable focus", "centre", "unstable focus", "unstable node",
    "stable degenerate node", "unstable degenerate node", "marginally stable",
    "non-hyperbolic unstable", "degenerate")


def classify_trace_determinant(trace, det, tol=1e-9):
    r"""Region of the trace–determinant plane of a planar linear system (vectorised).

    The eigenvalues of a 2×2 matrix with trace :math:`\tau` and determinant :math:`\Delta`
    are :math:`\lambda = \tfrac12\left(\tau \pm \sqrt{\tau^2 - 4\Delta}\right)`:

    * :math:`\Delta < 0`: ``"saddle"``;
    * :math:`0 < \Delta < \tau^2/4`: ``"stable node"`` (τ < 0) / ``"unstable node"`` (τ > 0);
    * :math:`\Delta > \tau^2/4`: ``"stable focus"`` / ``"unstable focus"``;
    * :math:`\tau = 0,\ \Delta > 0`: ``"centre"``;
    * on the parabola :math:`\Delta = \tau^2/4 > 0`: ``"stable degenerate node"`` /
      ``"unstable degenerate node"`` (a double real eigenvalue, which
      :func:`~nvlib.classify_eigenvalues` calls a node);
    * :math:`\Delta = 0`: ``"marginally stable"`` (τ < 0) / ``"non-hyperbolic unstable"``
      (τ > 0), one zero eigenvalue; :math:`\tau = \Delta = 0`: ``"degenerate"``.

    Away from the boundaries the names are those of :func:`~nvlib.classify_eigenvalues`.

    Parameters
    ----------
    trace, det : float or array_like
        :math:`\tau` (1/s) and :math:`\Delta` (1/s²); broadcast together.
    tol : float
        A boundary quantity counts as zero when it is below ``tol`` times
        :math:`\max(1, \tau^2, |\Delta|)` (for τ: its square root).

    Returns
    -------
    str or ndarray of str

    Examples
    --------
    >>> classify_trace_determinant(-0.4, 4.0)
    'stable focus'
    >>> classify_trace_determinant([-3.0, 0.0, 1.0], [2.0, 1.0, -1.0]).tolist()
    ['stable node', 'centre', 'saddle']
    """
    tau = check_array("trace", trace, ndim=None)
    det = check_array("det", det, ndim=None)
    tol = check_real("tol", tol, 0, 1, high_open=True)
    tau, det = np.broadcast_arrays(tau, det)
    scale = np.maximum(1.0, np.maximum(tau ** 2, np.abs(det)))
    disc = tau ** 2 - 4 * det
    zdet = np.abs(det) <= tol * scale
    ztau = np.abs(tau) <= tol * np.sqrt(scale)
    zdisc = np.abs(disc) <= tol * scale
    sgn = np.where(tau < 0, "stable", "unstable")
    out = np.where(disc > 0, np.char.add(sgn, " node"), np.char.add(sgn, " focus")).astype(object)
    out = np.where(zdisc, np.char.add(sgn, " degenerate node"), out)
    out = np.where(ztau & (det > 0), "centre", out)
    out = np.where(det < 0, "saddle", out)
    out = np.where(zdet, np.where(tau < 0, "marginally stable", "non-hyperbolic unstable"), out)
    out = np.where(zdet & ztau, "degenerate", out)
    out = out.astype(str)
    return str(out) if out.ndim == 0 else out


@dataclass(frozen=True, repr=False)
class TraceDeterminantPath(Result):
    r"""Result of :func:`trace_determinant_path`.

    Attributes
    ----------
    param : str
    values : ndarray, shape (N,)
    x : ndarray, shape (n_states, N)
        The equilibrium at each value (NaN after a lost branch).
    trace, det : ndarray, shape (N,)
        :math:`\tau` (1/s) and :math:`\Delta` (1/s²) of the Jacobian.
    kinds : ndarray of str, shape (N,)
        :func:`classify_trace_determinant` of each point (``"unknown"`` after a loss).
    transitions : list of dict
        Boundary crossings between consecutive values: ``value`` (located by Brent's
        method on the boundary function, Newton re-solving the equilibrium), ``boundary``
        (``"det = 0"``, ``"trace = 0"``, ``"trace^2 = 4 det"``), ``before``, ``after``.
    success, status, message :
    """

    param: str
    values: np.ndarray
    x: np.ndarray
    trace: np.ndarray
    det: np.ndarray
    kinds: np.ndarray
    transitions: list
    success: bool
    status: str
    message: str

    def __repr__(self):
        tr = ", ".join(f"{t['before']} -> {t['after']} at {self.param}={t['value']:.6g}"
                       for t in self.transitions)
        return f"TraceDeterminantPath({self.values.size} values, [{tr}], status={self.status!r})"

    def plot(self, ax=None, color="tab:blue", regions=True):
        """The plane (parabola τ² = 4Δ, the axes, region names) and the path; returns artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        ok = np.isfinite(self.trace)
        tau, det = self.trace[ok], self.det[ok]
        span = max(1.0, float(np.max(np.abs(tau))) if tau.size else 1.0) * 1.3
        dmax = max(span ** 2 / 4, float(np.max(det)) if det.size else 1.0) * 1.2
        dmin = min(-0.2 * dmax, float(np.min(det)) * 1.2 if det.size else -1.0)
        artists = []
        if regions:
            tt = np.linspace(-span, span, 301)
            artists += ax.plot(tt, tt ** 2 / 4, color="0.4", lw=1.0)
            artists.append(ax.axhline(0.0, color="0.4", lw=1.0))
            artists += ax.plot([0, 0], [0, dmax], color="0.4", lw=1.0)
            names = {"saddle": (0, 0.6 * dmin), "stable\nfocus": (-0.3 * span, 0.8 * dmax),
                     "unstable\nfocus": (0.3 * span, 0.8 * dmax),
                     "stable\nnode": (-0.85 * span, 0.08 * dmax),
                     "unstable\nnode": (0.85 * span, 0.08 * dmax),
                     "centre": (0.0, 1.02 * dmax)}
            for txt, (xt, yt) in names.items():
                artists.append(ax.text(xt, yt, txt, ha="center", va="center", fontsize=8,
                                       color="0.35"))
        artists += ax.plot(tau, det, "-o", color=color, ms=3, lw=1.5)
        if tau.size > 1:
            artists.append(ax.annotate("", xy=(tau[-1], det[-1]), xytext=(tau[-2], det[-2]),
                                       arrowprops=dict(arrowstyle="->", color=color)))
        ax.set_xlim(-span, span)
        ax.set_ylim(dmin, 1.1 * dmax)
        ax.set_xlabel("trace τ")
        ax.set_ylabel("determinant Δ")
        ax.set_title(f"path in {self.param}")
        return artists


def _boundary_functions(tau, det):
    return {"det = 0": det, "trace = 0": tau, "trace^2 = 4 det": tau ** 2 - 4 * det}


def _locate(system, param, lam_a, lam_b, x_a, fn):
    """Root of fn(J(x(lam))) between lam_a and lam_b (equilibrium re-solved by Newton)."""
    from scipy.optimize import brentq

    def g(lam):
        fp = find_fixed_point(system.with_params(**{param: lam}), x_a)
        if not fp.success:
            raise RuntimeError("lost")
        return fn(fp.jacobian)
    try:
        return float(brentq(g, lam_a, lam_b, xtol=1e-13, rtol=4 * np.finfo(float).eps))
    except (RuntimeError, ValueError):
        return None


def trace_determinant_path(system, param, values, x0, *, x0_tol=1e-6):
    r"""Follow an equilibrium of a planar system through the trace–determinant plane.

    At each value of ``param`` the equilibrium is re-solved by Newton's method
    (:func:`~nvlib.find_fixed_point`) from a tangent predictor
    :math:`\mathbf x + \Delta p\,d\mathbf x/dp`, :math:`d\mathbf x/dp = -\mathbf J^{-1}
    \partial\mathbf f/\partial p`, and :math:`\tau = \operatorname{tr}\mathbf J`,
    :math:`\Delta = \det\mathbf J` are recorded.  A Newton failure or a jump to another
    branch (at a fold) stops the path; the result says so.

    Parameters
    ----------
    system : System
        Autonomous planar system.
    param : str
        Name of the parameter swept.
    values : array_like, shape (N,)
        Its values, in order.
    x0 : array_like, shape (2,)
        The equilibrium at ``values[0]`` (its residual must be below ``x0_tol``).
    x0_tol : float
        Allowed relative residual :math:`\max_i|f_i(\mathbf x_0)|/(1 + \max_i |x_{0,i}|)`.

    Returns
    -------
    TraceDeterminantPath

    Raises
    ------
    ValueError
        For a non-planar or forced system, an unknown ``param``, empty or non-finite
        ``values``, or an ``x0`` that is not an equilibrium.

    Examples
    --------
    Damped oscillator :math:`\ddot x + 2\zeta\omega\dot x + \omega^2 x = 0`: τ = −2ζω, Δ = ω²,
    the focus becomes a node at ζ = 1.

    >>> import numpy as np, nvlib as nv
    >>> osc = nv.System(lambda t, x, p: (x[1], -2*p.zeta*p.w*x[1] - p.w**2*x[0]),
    ...                 ("x", "v"), {"zeta": 0.1, "w": 2.0})
    >>> path = trace_determinant_path(osc, "zeta", np.linspace(0.1, 2, 20), [0, 0])
    >>> [round(t["value"], 8) for t in path.transitions]
    [1.0]
    """
    if isinstance(system, System) and system.n_states != 2:
        raise ValueError(f"`system` must be planar (2 states) for the trace-determinant "
                         f"plane, {system.name} has {system.n_states}.")
    values, X, J, status, msg, k_ok = follow_equilibria(system, param, values, x0, x0_tol)
    tau = J[0, 0] + J[1, 1]
    det = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
    kinds = np.full(values.size, "unknown", dtype=object)
    if k_ok:
        kinds[:k_ok] = classify_trace_determinant(tau[:k_ok], det[:k_ok])
    kinds = kinds.astype(str)
    funcs = {"det = 0": lambda A: float(np.linalg.det(A)),
             "trace = 0": lambda A: float(np.trace(A)),
             "trace^2 = 4 det": lambda A: float(np.trace(A) ** 2 - 4 * np.linalg.det(A))}
    transitions = []
    for k in range(k_ok - 1):
        bf_a = _boundary_functions(tau[k], det[k])
        bf_b = _boundary_functions(tau[k + 1], det[k + 1])
        for name, fa in bf_a.items():
            fb = bf_b[name]
            if not ((fa < 0 <= fb) or (fa > 0 >= fb)):    # a zero at b counts, at a not
                continue
            if name == "trace^2 = 4 det" and min(det[k], det[k + 1]) < 0:
                continue
            lam = _locate(system, param, float(values[k]), float(values[k + 1]), X[:, k],
                          funcs[name])
            if lam is None:
                lam = float(values[k] + fa / (fa - fb) * (values[k + 1] - values[k]))
            after = kinds[k + 2] if (fb == 0 and k + 2 < k_ok) else kinds[k + 1]
            transitions.append(dict(value=lam, boundary=name, before=str(kinds[k]),
                                    after=str(after)))
    transitions.sort(key=lambda t: abs(t["value"] - values[0]))
    return TraceDeterminantPath(param=param, values=values, x=X, trace=tau, det=det,
                                kinds=kinds, transitions=transitions,
                                success=status == "completed", status=status, message=msg)
