r"""Intrinsic multiple-scale harmonic balance (lecture 3.11; Huseyin & Lin 1991).

A planar system near a Hopf point (or a weakly nonlinear self-excited oscillator) is put
in the canonical form

.. math:: \dot\xi = -\omega_0\eta + \sum_k\varepsilon^kP_k(\xi, \eta), \qquad
          \dot\eta = \omega_0\xi + \sum_k\varepsilon^kQ_k(\xi, \eta).

The periodic (and slowly drifting) solution is sought as a harmonic series in the one
intrinsic fast phase :math:`\theta` whose coefficients depend on the slowly varying
amplitude :math:`a`,

.. math::
    \xi = a\cos\theta + \sum_{k\ge1}\varepsilon^k\xi_k(a, \theta), \quad
    \eta = a\sin\theta + \sum_{k\ge1}\varepsilon^k\eta_k(a, \theta),

    \dot\theta = \omega(a) = \omega_0 + \sum_k\varepsilon^k\omega_k(a), \qquad
    \dot a = \sum_k\varepsilon^kA_k(a),

so that :math:`d/dt = \omega(a)\,\partial_\theta + \dot a\,\partial_a` (the intrinsic
time :math:`\theta` and the slow time of the amplitude).  Balancing each harmonic
:math:`e^{in\theta}` at each power of :math:`\varepsilon` gives, for :math:`n \ne \pm1`,
the harmonics of :math:`(\xi_k, \eta_k)`; the first harmonic is resonant and its two
solvability conditions give :math:`A_k` and :math:`\omega_k`.  The amplitude is *defined*
as that of the first harmonic of :math:`\xi` (the corrections :math:`\xi_k` carry no
:math:`\cos\theta, \sin\theta`).

Near a Hopf point of :math:`\dot{\mathbf x} = \mathbf F(\mathbf x; p)` the scaling
:math:`\mathbf x - \mathbf x^* = \varepsilon T(\xi, \eta)`, :math:`p - p_c =
\varepsilon^2\mu_2` makes the equation of the form above, and the second order gives the
amplitude equation :math:`\dot a = a(c_1\mu + c_3a^2)` and
:math:`\omega = \omega_0 + c\mu + b a^2` (:math:`c_3` = the Guckenheimer–Holmes
coefficient of :func:`~nvlib.perturbation.normal_form_hopf`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import (NumericFunction, by_power, check_order, latex_rows, polynomial_terms,
                       short)
from .oscillator import Oscillator, check_oscillator
from ..results import Result

__all__ = ["intrinsic_harmonic_balance", "IntrinsicHarmonicBalance", "theta"]

I = sp.I
#: The intrinsic fast phase of :func:`intrinsic_harmonic_balance`.
theta = sp.Symbol("theta", real=True)
_W = sp.Symbol("_W")                       # e^{i theta}
_MU2 = sp.Symbol("_mu2", real=True)        # scaled parameter (p - pc) / eps**2
_XI, _ETA = sp.symbols("_xi _eta", real=True)


@dataclass(frozen=True, repr=False)
class IntrinsicHarmonicBalance(Result):
    r"""Result of :func:`intrinsic_harmonic_balance`.

    Attributes
    ----------
    kind : {"oscillator", "hopf"}
    order : int
        Highest power of epsilon balanced.
    omega0 : sympy.Expr
        Linear frequency at the critical point (rad/s).
    states : tuple of Symbol
        ``(u, v)`` for an oscillator, the given states for a planar system.
    param, critical_value : sympy objects or None
        Bifurcation parameter p and p_c (Hopf); the results use p (i.e. p - p_c enters).
    a_dot : sympy.Expr
        Amplitude equation :math:`\dot a(a)` (eps kept for an oscillator; eps = 1 and
        :math:`\mu_2 = p - p_c` for a Hopf system).
    frequency : sympy.Expr
        :math:`\omega(a) = \dot\theta`.
    harmonics : dict
        ``{n: (c_n, s_n)}``: the first state is
        :math:`\sum_n c_n\cos n\theta + s_n\sin n\theta` (functions of a).
    solution : tuple of sympy.Expr
        Both states as functions of theta and a.
    amplitude : tuple of sympy.Expr
        Limit-cycle amplitudes (positive roots of a_dot, expanded consistently in eps,
        or in p - p_c for a Hopf system).
    limit_cycle_frequency : tuple of sympy.Expr
        :math:`\omega` on each limit cycle.
    hopf_coefficients : dict or None
        ``{"c1": d(a_dot/a)/dmu, "c3": a**3 coefficient, "c": dω/dmu, "b": a**2
        coefficient of ω}`` (Hopf, order >= 2).
    corrections : tuple
        ``(A_k, omega_k, (xi_k, eta_k))`` per order (canonical coordinates, before eps = 1).
    """

    kind: str
    order: int
    omega0: sp.Expr
    states: tuple
    param: object
    critical_value: object
    a_dot: sp.Expr
    frequency: sp.Expr
    harmonics: dict = field(hash=False)
    solution: tuple = ()
    amplitude: tuple = ()
    limit_cycle_frequency: tuple = ()
    hopf_coefficients: object = field(default=None, hash=False)
    corrections: tuple = field(default=(), hash=False)

    def __repr__(self):
        amp = ", ".join(short(x, 30) for x in self.amplitude) or "none"
        return (f"IntrinsicHarmonicBalance({self.kind}, order {self.order}: "
                f"a' = {short(self.a_dot, 40)}, limit cycle a = {amp})")

    def _repr_latex_(self):
        rows = [(sp.Symbol(r"\dot{a}"), self.a_dot), (sp.Symbol(r"\omega"), self.frequency)]
        rows += [(sp.Symbol(r"a_{\mathrm{lc}}"), x) for x in self.amplitude]
        return latex_rows(rows)

    @property
    def _args(self):
        return (S.eps,) if self.kind == "oscillator" else (self.param,)

    @cached_property
    def _numeric(self):
        known = set().union(*(sp.sympify(e).free_symbols for e in
                              (self.a_dot, self.frequency, *self.solution)))
        known -= {S.a, theta}
        mk = lambda e, args, name: NumericFunction(e, args, name=name, known=known)  # noqa
        return {
            "a_dot": mk(self.a_dot, (S.a,), "a_dot"),
            "slope": mk(sp.diff(self.a_dot, S.a), (S.a,), "a_dot_slope"),
            "frequency": mk(self.frequency, (S.a,), "frequency"),
            "solution": [mk(e, (theta, S.a), f"state{i}") for i, e in enumerate(self.solution)],
            "amplitude": [mk(e, (), "amplitude") for e in self.amplitude],
            "lc_frequency": [mk(e, (), "frequency") for e in self.limit_cycle_frequency],
        }

    def amplitude_numeric(self, branch=0, **params):
        """Limit-cycle amplitude (float or array; nan where it does not exist)."""
        self._check_branch(branch)
        with np.errstate(invalid="ignore"):
            val = np.asarray(np.real_if_close(
                self._numeric["amplitude"][branch](**params)), dtype=complex)
        out = np.where(np.abs(val.imag) < 1e-12, val.real, np.nan)
        return out if out.ndim else float(out)

    def frequency_numeric(self, a, **params):
        r""":math:`\omega(a)` in rad/s."""
        return self._numeric["frequency"](a, **params)

    def limit_cycle_frequency_numeric(self, branch=0, **params):
        r""":math:`\omega` on the limit cycle (rad/s)."""
        self._check_branch(branch)
        return self._numeric["lc_frequency"][branch](**params)

    def waveform(self, theta_values, a, **params):
        """Both states on the approximate orbit, shape (2, len(theta_values))."""
        th = np.asarray(theta_values, dtype=float)
        return np.array([np.broadcast_to(f(th, a, **params), th.shape).astype(float)
                         for f in self._numeric["solution"]])

    def _check_branch(self, branch):
        if not isinstance(branch, (int, np.integer)) or not 0 <= branch < len(self.amplitude):
            raise ValueError(f"`branch` must be an integer from 0 to "
                             f"{len(self.amplitude) - 1}, got {branch!r}.")

    def plot(self, param_range, ax=None, branch=0, **params):
        """Bifurcation diagram: limit-cycle amplitude against eps (oscillator) or the
        parameter (Hopf), with the equilibrium a = 0; stable solid, unstable dashed."""
        from ..plotting import get_ax, plot_branch
        if np.size(param_range) == 2:
            x = np.linspace(float(param_range[0]), float(param_range[1]), 401)
        else:
            x = np.asarray(param_range, dtype=float)
        if x.ndim != 1 or x.size < 2 or not np.all(np.isfinite(x)):
            raise ValueError("`param_range` must be (lo, hi) or a 1-D array of finite values.")
        ax = get_ax(ax)
        key = S.eps.name if self.kind == "oscillator" else self.param.name
        key = "eps" if key == "epsilon" else key
        lin = np.array([float(self._numeric["slope"](1e-9, **{key: xi}, **params))
                        for xi in x])
        lines = plot_branch(x, np.zeros_like(x), lin < 0, ax=ax, color="k",
                            label="equilibrium")
        if self.amplitude:
            amp = np.array([self.amplitude_numeric(branch, **{key: xi}, **params)
                            for xi in x], dtype=float)
            ok = np.isfinite(amp) & (amp >= 0)
            if ok.any():
                slope = np.array([float(self._numeric["slope"](ai, **{key: xi}, **params))
                                  for ai, xi in zip(amp[ok], x[ok])])
                stable = slope < 0
                born = np.flatnonzero(amp[ok] == 0)      # the bifurcation point itself:
                rest = np.flatnonzero(amp[ok] != 0)      # take the stability of its neighbour
                if born.size and rest.size:
                    near = rest[np.argmin(np.abs(rest[None, :] - born[:, None]), axis=1)]
                    stable[born] = stable[near]
                lines += plot_branch(x[ok], amp[ok], stable, ax=ax, color="C0",
                                     label=f"limit cycle (IMSHB, order {self.order})")
        ax.set_xlabel("ε" if self.kind == "oscillator" else str(self.param))
        ax.set_ylabel("amplitude a")
        return lines


def intrinsic_harmonic_balance(system, order=2, *, states=None, param=None,
                               critical_value=None, equilibrium=None):
    r"""Limit cycle and amplitude equation by intrinsic multiple-scale harmonic balance.

    Parameters
    ----------
    system : Oscillator or (sympy.Expr, sympy.Expr)
        An autonomous, polynomial :class:`Oscillator`
        (:math:`\ddot u + \omega_0^2u = \varepsilon F_1(u, \dot u) + \dots`), or the
        right-hand side :math:`(\dot x, \dot y)` of a planar system with a Hopf point.
    order : int
        Powers of epsilon balanced: 1 to 3 for an oscillator, 2 to 4 for a Hopf system
        (where the amplitude is O(eps) and p - p_c = O(eps**2)).
    states : (Symbol, Symbol)
        State symbols of a planar system (not used for an oscillator).
    param : Symbol
        Bifurcation parameter p of a planar system (required there).
    critical_value : optional
        p_c; solved from tr J = 0 (with det J > 0) when omitted.
    equilibrium : (expr, expr), optional
        The equilibrium x*(p) (default the origin).

    Returns
    -------
    IntrinsicHarmonicBalance

    Raises
    ------
    ValueError
        For an order out of range, a forced or non-polynomial oscillator, non-pair
        ``system``/``states``, a missing or non-Symbol ``param``, a point that is not an
        equilibrium or not a Hopf point.

    Notes
    -----
    Huseyin & Lin (1991), Int. J. Non-Linear Mech. 26, 727-740; Yu & Huseyin (1986);
    lecture 21.  The amplitude a is that of the first harmonic of the first state; the
    canonical coordinates are those of :func:`~nvlib.perturbation.normal_form_hopf`.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, intrinsic_harmonic_balance
    >>> imshb = intrinsic_harmonic_balance(Oscillator.van_der_pol(omega0=1), 2)
    >>> imshb.amplitude, imshb.limit_cycle_frequency
    ((2,), (1 - epsilon**2/16,))
    """
    if isinstance(system, Oscillator):
        check_oscillator(system)
        order = check_order(order, range(1, 4), "intrinsic_harmonic_balance (oscillator)")
        if not system.is_autonomous:
            raise ValueError("`system`: intrinsic_harmonic_balance needs an autonomous "
                             "oscillator (no forcing).")
        if not system.is_polynomial:
            raise ValueError("`system`: intrinsic_harmonic_balance needs a nonlinearity that "
                             f"is polynomial in u and v, got {system.rhs}.")
        return _oscillator_case(system, order)
    try:
        rhs = tuple(sp.sympify(e) for e in system)
    except (TypeError, sp.SympifyError):
        raise ValueError("`system` must be an Oscillator or a pair of sympy expressions, "
                         f"got {system!r}.") from None
    if len(rhs) != 2:
        raise ValueError(f"`system` must be a pair (x', y') of a planar system, got "
                         f"{len(rhs)} expressions.")
    order = check_order(order, range(2, 5), "intrinsic_harmonic_balance (Hopf system)")
    if states is None or len(tuple(states)) != 2 or not all(
            isinstance(s, sp.Symbol) for s in states):
        raise ValueError(f"`states` must be two sympy Symbols, got {states!r}.")
    if not isinstance(param, sp.Symbol):
        raise ValueError(f"`param` must be a sympy Symbol, got {param!r}.")
    eq = ((sp.S.Zero, sp.S.Zero) if equilibrium is None
          else tuple(sp.sympify(e) for e in equilibrium))
    if len(eq) != 2:
        raise ValueError("`equilibrium` must be a pair (x*, y*).")
    crit = None if critical_value is None else sp.sympify(critical_value)
    return _hopf_case(rhs, tuple(states), param, crit, eq, order)


# ---------------------------------------------------------------------------------------
# the engine: canonical planar system, harmonics in W = e^{i theta}
# ---------------------------------------------------------------------------------------
def _fourier(expr):
    return by_power(sp.expand(expr), _W)


def _from_fourier(coeffs):
    return sp.Add(*[c * _W**n for n, c in coeffs.items()])


def _balance(w0, G, order):
    r"""Solve the harmonic balance of xi' = -w0 eta + P, eta' = w0 xi + Q.

    G : {k: (P_k, Q_k)} polynomials in _XI, _ETA of order eps**k (k >= 1).
    Returns A_k, omega_k (k = 1..order) and z_k = (xi_k, eta_k) as Laurent polynomials.
    """
    a = S.a
    z = [(a * (_W + 1 / _W) / 2, a * (_W - 1 / _W) / (2 * I))]
    A, Om = [None], [None]
    # monomials of P_m, Q_m: terms[i][m] = {(p, q): c}
    terms = [{m: polynomial_terms(G[m][i], _XI, _ETA) if G[m][i] != 0 else {} for m in G}
             for i in range(2)]
    degx = max([p for i in range(2) for m in G for (p, q) in terms[i][m]] + [0])
    degy = max([q for i in range(2) for m in G for (p, q) in terms[i][m]] + [0])
    # truncated eps-series of xi**p and eta**q, extended one order at a time
    powx = [[sp.S.One]] + [[] for _ in range(degx)]
    powy = [[sp.S.One]] + [[] for _ in range(degy)]
    for pw in (powx, powy):
        for j in range(1, order + 1):
            pw[0].append(sp.S.Zero)

    def extend(pw, comp, j):
        for p in range(1, len(pw)):
            pw[p].append(sp.expand(sum((comp[i] * pw[p - 1][j - i] for i in range(j + 1)
                                        if comp[i] != 0 and pw[p - 1][j - i] != 0),
                                       sp.S.Zero)))

    def forcing(i, k):
        out = sp.S.Zero
        for m, mono in terms[i].items():
            if m > k:
                continue
            for (p, q), c in mono.items():
                out += c * sum((powx[p][r] * powy[q][k - m - r] for r in range(k - m + 1)
                                if powx[p][r] != 0 and powy[q][k - m - r] != 0), sp.S.Zero)
        return sp.expand(out)

    def d_theta(e):
        return sp.expand(I * _W * sp.diff(e, _W))

    for k in range(1, order + 1):
        extend(powx, [zz[0] for zz in z], k - 1)
        extend(powy, [zz[1] for zz in z], k - 1)
        Rx, Ry = forcing(0, k), forcing(1, k)
        for j in range(1, k):         # known slow/fast derivative terms
            Rx -= Om[j] * d_theta(z[k - j][0]) + A[j] * sp.diff(z[k - j][0], a)
            Ry -= Om[j] * d_theta(z[k - j][1]) + A[j] * sp.diff(z[k - j][1], a)
        Fx, Fy = _fourier(Rx), _fourier(Ry)
        P1, Pm1 = Fx.get(1, 0), Fx.get(-1, 0)
        Q1, Qm1 = Fy.get(1, 0), Fy.get(-1, 0)
        # first-harmonic solvability: Q1 - i P1 = omega_k a - i A_k
        re_ = sp.expand((Q1 - I * P1 + Qm1 + I * Pm1) / 2)
        im_ = sp.expand((Q1 - I * P1 - Qm1 - I * Pm1) / (2 * I))
        Om_k, A_k = sp.expand(re_ / a), sp.expand(-im_)
        A.append(A_k)
        Om.append(Om_k)
        # remove the unknown parts from the first harmonic (they use z0)
        Fx[1] = sp.expand(P1 - Om_k * I * a / 2 - A_k / 2)
        Fx[-1] = sp.expand(Pm1 + Om_k * I * a / 2 - A_k / 2)
        Fy[1] = sp.expand(Q1 - Om_k * a / 2 + I * A_k / 2)
        Fy[-1] = sp.expand(Qm1 - Om_k * a / 2 - I * A_k / 2)
        X, Y = {}, {}
        for n in sorted(set(Fx) | set(Fy)):
            rx, ry = Fx.get(n, 0), Fy.get(n, 0)
            if abs(n) == 1:           # normalization: no first harmonic in xi_k
                X[n], Y[n] = sp.S.Zero, sp.expand(rx / w0)
            else:
                X[n] = sp.expand((I * n * rx - ry) / (w0 * (1 - n**2)))
                Y[n] = sp.expand((rx + I * n * ry) / (w0 * (1 - n**2)))
        z.append((_from_fourier(X), _from_fourier(Y)))
    return A, Om, z


def _real_harmonics(expr):
    """{n: (c_n, s_n)} of a real Laurent polynomial in _W."""
    F = _fourier(expr)
    out = {}
    for n in sorted({abs(m) for m in F}):
        if n == 0:
            c, s = F.get(0, 0), sp.S.Zero
        else:
            c = F.get(n, 0) + F.get(-n, 0)
            s = I * (F.get(n, 0) - F.get(-n, 0))
        c, s = sp.expand(c), sp.expand(s)
        if c != 0 or s != 0:
            out[n] = (c, s)
    return out


def _to_theta(harm):
    return sp.Add(*[c * sp.cos(n * theta) + s * sp.sin(n * theta)
                    for n, (c, s) in harm.items()])


def _positive_roots(expr):
    roots = []
    for r in sp.solve(sp.expand(expr), S.a):
        r = sp.simplify(r)
        if r == 0 or r.could_extract_minus_sign() or r.is_real is False:
            continue
        if r.is_number and not (r.is_real and r > 0):
            continue
        roots.append(r)
    return roots


def _cycle_series(A, order):
    """Positive roots of sum eps^k A_k(a), expanded a = a0 + eps a1 + ..."""
    ks = [k for k in range(1, order + 1) if sp.simplify(A[k]) != 0]
    if not ks:
        return []
    k0 = ks[0]
    lead = sp.expand(A[k0] / S.a)
    out = []
    for a0 in _positive_roots(lead):
        corr = [a0]
        dA = sp.diff(A[k0], S.a).subs(S.a, a0)
        if sp.simplify(dA) == 0:
            continue                  # non-hyperbolic: no regular expansion
        cs = sp.symbols(f"_c1:{order - k0 + 1}")
        trial = a0 + sum(S.eps**j * cs[j - 1] for j in range(1, order - k0 + 1))
        total = sum(S.eps**(k - k0) * A[k] for k in range(k0, order + 1))
        ser = sp.expand(total.subs(S.a, trial))          # polynomial in a, hence in eps
        sol = {}
        for j in range(1, order - k0 + 1):
            eqj = sp.expand(ser.coeff(S.eps, j).subs(sol))
            sol[cs[j - 1]] = sp.simplify(sp.solve(eqj, cs[j - 1])[0])
            corr.append(sol[cs[j - 1]])
        out.append(sp.expand(sum(S.eps**j * c for j, c in enumerate(corr))))
    return out


def _on_cycle(freq, amp, n_terms):
    full = sp.expand(freq.subs(S.a, amp))            # omega(a) is polynomial in a
    return sp.expand(sum(S.eps**k * full.coeff(S.eps, k) for k in range(n_terms + 1)))


@lru_cache(maxsize=32)
def _oscillator_case(osc, order):
    w0 = osc.omega0
    # u = xi, v = -w0 eta:  xi' = -w0 eta, eta' = w0 xi - F/w0
    F = sp.expand(osc.rhs.subs({S.u: _XI, S.v: -w0 * _ETA}, simultaneous=True))
    G = {k: (sp.S.Zero, sp.expand(-F.coeff(S.eps, k) / w0)) for k in range(1, order + 1)}
    A, Om, z = _balance(w0, G, order)
    a_dot = sp.expand(sum(S.eps**k * A[k] for k in range(1, order + 1)))
    freq = sp.expand(w0 + sum(S.eps**k * Om[k] for k in range(1, order + 1)))
    xi = sp.expand(sum(S.eps**k * z[k][0] for k in range(order + 1)))
    eta = sp.expand(sum(S.eps**k * z[k][1] for k in range(order + 1)))
    harm = _real_harmonics(xi)
    sol = (_to_theta(harm), sp.expand(-w0 * _to_theta(_real_harmonics(eta))))
    amps = tuple(_cycle_series(A, order))
    lcf = tuple(_on_cycle(freq, am, order) for am in amps)
    return IntrinsicHarmonicBalance(
        kind="oscillator", order=order, omega0=w0, states=(S.u, S.v), param=None,
        critical_value=None, a_dot=a_dot, frequency=freq, harmonics=harm, solution=sol,
        amplitude=amps, limit_cycle_frequency=lcf, hopf_coefficients=None,
        corrections=tuple((A[k], Om[k], z[k]) for k in range(1, order + 1)))


def _taylor_eps(expr, order):
    expr = sp.expand(expr)
    if expr.is_polynomial(S.eps):
        return {k: sp.expand(expr.coeff(S.eps, k)) for k in range(order + 2)}
    ser = sp.expand(sp.series(expr, S.eps, 0, order + 2).removeO())
    return {k: sp.expand(ser.coeff(S.eps, k)) for k in range(order + 2)}


@lru_cache(maxsize=32)
def _hopf_case(rhs, X, par, crit, eq, order):
    x, y = X
    Fm = sp.Matrix(rhs)
    at_eq = {x: eq[0], y: eq[1]}
    if any(sp.simplify(e.subs(at_eq, simultaneous=True)) != 0 for e in Fm):
        raise ValueError(f"`equilibrium` {eq} is not an equilibrium of `system`.")
    Jsym = Fm.jacobian([x, y]).subs(at_eq, simultaneous=True)
    if crit is None:
        cands = sp.solve(sp.simplify(Jsym.trace()), par)
        cands = [c for c in cands
                 if sp.simplify(Jsym.det().subs(par, c)).is_positive is not False]
        if not cands:
            raise ValueError("`system`: no critical value of the parameter with tr J = 0 "
                             "and det J > 0 (no Hopf point).")
        crit = cands[0]
    J = sp.simplify(Jsym.subs(par, crit))
    tr, det = sp.simplify(J.trace()), sp.simplify(J.det())
    if tr != 0:
        raise ValueError(f"`critical_value`: tr J = {tr} != 0 there: not a Hopf point.")
    if det == 0 or det.is_positive is False:
        raise ValueError(f"`system`: det J = {det} must be positive at a Hopf point.")
    w0 = sp.sqrt(det)
    j11, j12 = J[0, 0], J[0, 1]
    if j12 == 0:
        raise ValueError("`system`: J[0, 1] = 0 at the Hopf point; swap the states.")
    T = sp.Matrix([[1, 0], [-j11 / j12, -w0 / j12]])
    Tinv = sp.simplify(T.inv())
    pval = crit + S.eps**2 * _MU2
    base = [sp.sympify(e).subs(par, pval) for e in eq]
    new = T * sp.Matrix([_XI, _ETA])
    repl = {x: base[0] + S.eps * new[0], y: base[1] + S.eps * new[1]}
    Fz = Tinv * Fm.subs(par, pval).subs(repl, simultaneous=True) / S.eps
    ser = [_taylor_eps(Fz[i], order) for i in range(2)]
    lin0 = sp.expand(ser[0][0] + w0 * _ETA), sp.expand(ser[1][0] - w0 * _XI)
    if sp.simplify(lin0[0]) != 0 or sp.simplify(lin0[1]) != 0:
        raise RuntimeError("internal: canonical transformation failed")
    G = {k: (ser[0][k], ser[1][k]) for k in range(1, order + 1)}
    A, Om, z = _balance(w0, G, order)
    back = {_MU2: par - crit, S.eps: 1}
    cycles = _cycle_series(A, order)
    amps = [sp.expand(am.subs(back)) for am in cycles]
    freq_eps = sp.expand(w0 + sum(S.eps**k * Om[k] for k in range(1, order + 1)))
    lcf = tuple(sp.expand(_on_cycle(freq_eps, am, order).subs(back)) for am in cycles)
    a_dot = sp.expand(sum(S.eps**k * A[k] for k in range(1, order + 1)).subs(back))
    freq = sp.expand(freq_eps.subs(back))
    zx = sum(S.eps**k * z[k][0] for k in range(order + 1))
    zy = sum(S.eps**k * z[k][1] for k in range(order + 1))
    st = T * sp.Matrix([zx, zy])
    sol = []
    harm = None
    for i in range(2):
        e = sp.expand(st[i].subs(back))
        h = _real_harmonics(e)
        if i == 0:
            harm = h
        sol.append(sp.expand(sp.sympify(eq[i]) + _to_theta(h)))
    a2 = sp.expand(A[2]) if order >= 2 else sp.S.Zero
    coeffs = {"c1": sp.simplify(sp.diff(a2, _MU2).subs(S.a, 1)),
              "c3": sp.simplify(sp.expand(a2.subs(_MU2, 0)).coeff(S.a, 3)),
              "c": sp.simplify(sp.diff(Om[2], _MU2)),
              "b": sp.simplify(sp.expand(Om[2].subs(_MU2, 0)).coeff(S.a, 2))}
    return IntrinsicHarmonicBalance(
        kind="hopf", order=order, omega0=sp.simplify(w0), states=X, param=par,
        critical_value=crit, a_dot=a_dot, frequency=freq, harmonics=harm,
        solution=tuple(sol), amplitude=tuple(amps), limit_cycle_frequency=lcf,
        hopf_coefficients=coeffs,
        corrections=tuple((A[k], Om[k], z[k]) for k in range(1, order + 1)))
