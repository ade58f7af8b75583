r"""Slow flows (modulation equations) and what follows from them.

Multiple scales and averaging both end in two real equations for the amplitude and a
phase,

.. math::
    \dot a = A(a, \varphi), \qquad \dot\varphi = \Phi(a, \varphi),

with :math:`\varphi = \beta` for free oscillations (:math:`u = a\cos(\omega_0t + \beta)`)
and :math:`\varphi = \gamma` for a resonance (an autonomous slow flow).  Its fixed points
are the steady periodic responses; the eigenvalues of its Jacobian

.. math::
    J = \begin{pmatrix} \partial_a A & \partial_\varphi A \\
                        \partial_a\Phi & \partial_\varphi\Phi \end{pmatrix}

decide their stability, and the folds (:math:`\det J = 0`) are the jump points of a
frequency sweep (Nayfeh & Mook 1979, sec. 4.1.1; lecture 15).  When the equations contain
the phase only through :math:`\cos\varphi` and :math:`\sin\varphi` (all first-order
cases), eliminating it gives the frequency-response relation :math:`R(a, \sigma) = 0`,
quadratic in the detuning, solved here in closed form.  Near :math:`a = 0` the polar
form is singular; the Cartesian form :math:`p = a\cos(\gamma/p_\omega)`,
:math:`q = a\sin(\gamma/p_\omega)` gives the stability of the trivial solution (the
transition curves of a parametric resonance).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from . import _symbols as S
from ._algebra import NumericFunction, keyword_of, latex_rows, short, tidy
from ..continuation import SpecialPoint
from ..results import GridStatesCurve, ResponseCurve

__all__ = ["SlowFlow", "ResponseCurve", "SlowFlowResponse", "SteadyState", "SteadyStateSweep"]


def _is_stable(eig, tol=1e-9):
    eig = np.atleast_1d(eig)
    scale = 1.0 + np.max(np.abs(eig))
    return bool(np.all(eig.real <= tol * scale))


@dataclass(frozen=True, repr=False)
class SteadyState:
    """One fixed point of a slow flow: amplitude, phase, eigenvalues and stability."""

    amplitude: float
    phase: float
    eigenvalues: np.ndarray
    stable: bool

    def __repr__(self):
        s = "stable" if self.stable else "unstable"
        return f"SteadyState(a={self.amplitude:.6g}, phase={self.phase:.6g}, {s})"


@dataclass(frozen=True, repr=False)
class SlowFlowResponse(ResponseCurve):
    r"""A frequency-response curve computed from a slow flow (:meth:`SlowFlow.response_curve`).

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`, also
    importable as ``nvlib.perturbation.ResponseCurve``): ``param`` (``"Omega"``),
    ``values`` (= ``Omega``), ``amplitude``, ``stable``, ``special_points`` (the folds),
    ``amplitudes_at``, ``stable_at``, ``state_at`` (a :class:`SteadyState`, interpolated
    along the curve), ``fold_window``, ``peak``, ``plot``.

    Attributes
    ----------
    sigma, Omega : ndarray, shape (n_points,)
        Detuning and forcing frequency along the curve (branch order, not sorted).
    amplitude, phase : ndarray, shape (n_points,)
        Steady amplitude a and phase (gamma) at each point.
    eigenvalues : ndarray, shape (2, n_points)
        Of the slow-flow Jacobian.
    stable : ndarray of bool, shape (n_points,)
    special_points : tuple of SpecialPoint
        Folds (``kind="fold"``) where det J = 0, sorted by Omega: the jump points of up
        and down sweeps; ``u`` holds (a, phase), ``amplitude`` a.
    backbone : (ndarray, ndarray) or None
        (Omega, a) of the backbone curve.
    """

    sigma: np.ndarray
    Omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    eigenvalues: np.ndarray
    stable: np.ndarray
    special_points: tuple
    backbone: object = None
    label: str = "multiple scales"

    param = "Omega"

    @property
    def values(self):
        """The forcing frequencies, ``Omega``."""
        return self.Omega

    def __repr__(self):
        j = ", ".join(f"({sp.value:.4f}, {sp.amplitude:.4f})" for sp in self.special_points)
        return f"SlowFlowResponse({self.label}, {self.amplitude.size} points, folds [{j}])"

    def _state(self, i, s, value):
        def lerp(y):
            return y[..., i] + s * (y[..., i + 1] - y[..., i])
        eig = lerp(self.eigenvalues)
        return SteadyState(float(lerp(self.amplitude)), float(lerp(self.phase)), eig,
                           bool(self.stable[i + int(round(s))]))

    def plot(self, ax=None, x="Omega", color=None, label=None, backbone=True, annotate=False,
             **kwargs):
        """Response curve: stable solid, unstable dashed; backbone dotted; folds marked
        when ``annotate``; ``x`` = ``"Omega"`` or ``"sigma"``.  Returns the lines."""
        if x not in ("Omega", "sigma"):
            raise ValueError(f"`x` must be 'Omega' or 'sigma', got {x!r}.")
        xs = self.Omega if x == "Omega" else self.sigma
        ax, lines = self._plot_curve(ax, xs, self.amplitude, self.stable, color,
                                     label or self.label, annotate,
                                     xmap=None if x == "Omega" else self._sigma_of, **kwargs)
        if backbone and self.backbone is not None:
            bW, ba = self.backbone
            if x == "sigma":
                bW = self._sigma_of(bW)
            lines += ax.plot(bW, ba, ":", color=lines[0].get_color(), lw=0.9,
                             label="backbone")
        ax.set_xlabel("forcing frequency Ω" if x == "Omega" else "detuning σ")
        ax.set_ylabel("amplitude a")
        return lines

    def _sigma_of(self, W):
        # linear map Omega = c0 + c1 sigma, recovered from the curve itself
        c1 = np.polyfit(self.sigma, self.Omega, 1)
        return (np.asarray(W) - c1[1]) / c1[0]


@dataclass(frozen=True, repr=False)
class SteadyStateSweep(GridStatesCurve):
    r"""Steady states at a grid of forcing frequencies (:meth:`SlowFlow.steady_states`).

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`) whose
    points are every steady state at every grid frequency: ``values``, ``amplitude`` and
    ``stable`` are flat arrays of them (frequency by frequency, ascending in amplitude).
    The at-a-value queries (``amplitudes_at``, ``stable_at``, ``state_at``) answer at the
    grid frequency nearest to the value (no interpolation across frequencies); the
    ``special_points`` are folds (``kind="fold"``, ``refined=False``) midway between two
    neighbouring frequencies whose number of states differs.

    Attributes
    ----------
    Omega, sigma : ndarray, shape (n,)
        Forcing frequencies (ascending) and detunings.
    states : tuple of tuple of SteadyState
        Every steady state (positive real root a of the frequency-response relation) at
        each frequency, ascending in amplitude.  Roots of the relation that are not
        solutions of the equation of motion (spurious branches of a reconstituted
        second-order relation) are included: the sweep hides nothing.
    """

    Omega: np.ndarray
    sigma: np.ndarray
    states: tuple
    label: str = "multiple scales"

    param = "Omega"

    def __repr__(self):
        n = [len(s) for s in self.states]
        return (f"SteadyStateSweep({self.label}, {self.Omega.size} frequencies, "
                f"{min(n) if n else 0}-{max(n) if n else 0} states each)")

    def plot(self, ax=None, color=None, label=None, max_amplitude=None, **kwargs):
        """Draw the steady states: stable solid, unstable dashed.

        The k-th smallest amplitude is joined across neighbouring frequencies that have
        the same number of states, so each branch is a line and a fold is where the
        number of states changes (the line ends there).  States above ``max_amplitude``
        are left out.  Returns the list of lines.
        """
        from ..plotting import get_ax, plot_branch
        ax = get_ax(ax)
        if color is None:
            color = ax._get_lines.get_next_color()
        cap = np.inf if max_amplitude is None else float(max_amplitude)
        amps = [[s.amplitude for s in st if s.amplitude <= cap] for st in self.states]
        stab = [[s.stable for s in st if s.amplitude <= cap] for st in self.states]
        counts = np.array([len(x) for x in amps])
        lines, labelled = [], False
        i = 0
        while i < counts.size:
            j = i
            while j + 1 < counts.size and counts[j + 1] == counts[i]:
                j += 1
            for k in range(counts[i]):
                x = self.Omega[i:j + 1]
                y = np.array([amps[m][k] for m in range(i, j + 1)])
                st = np.array([stab[m][k] for m in range(i, j + 1)], dtype=bool)
                lab = None if labelled else (label or self.label)
                labelled = True
                lines += plot_branch(x, y, st, ax=ax, color=color, label=lab, **kwargs)
            i = j + 1
        ax.set_xlabel("forcing frequency Ω")
        ax.set_ylabel("amplitude a")
        return lines


@dataclass(frozen=True, repr=False)
class SlowFlow:
    r"""Amplitude and phase equations :math:`\dot a = A(a, \varphi)`, :math:`\dot\varphi = \Phi`.

    Attributes
    ----------
    a_dot, phase_dot : sympy.Expr
        Right-hand sides in real time (epsilon explicit).
    phase : sympy.Symbol
        ``beta`` (free) or ``gamma`` (resonant).
    sigma : sympy.Symbol or None
        Detuning (None for a free or non-resonant flow).
    ratio : (int, int)
        :math:`(p_\Omega, p_\omega)` of :math:`p_\Omega\Omega = p_\omega\omega_0 +
        \varepsilon^d\sigma`.
    detuning_order : int
        d.
    omega0 : sympy.Expr
    forcing_frequency : sympy.Expr or None
    definitions : tuple of (Symbol, Expr)
        Abbreviations (``Lambda``), substituted in every numeric function.
    parameters : tuple of Symbol
        Parameters of the oscillator (accepted as keywords even where unused).
    """

    a_dot: sp.Expr
    phase_dot: sp.Expr
    phase: sp.Symbol
    sigma: object = None
    ratio: tuple = (1, 1)
    detuning_order: int = 1
    omega0: sp.Expr = sp.S.One
    forcing_frequency: object = None
    definitions: tuple = ()
    label: str = "slow flow"
    parameters: tuple = ()

    def __repr__(self):
        return f"SlowFlow(a' = {short(self.a_dot)}, {self.phase}' = {short(self.phase_dot)})"

    # -- symbolic ------------------------------------------------------------------------
    @property
    def resonant(self):
        return self.sigma is not None

    @property
    def modulation(self):
        """``(Eq(a', ...), Eq(a*phase', ...))`` for display."""
        ad = sp.Symbol(r"\dot{a}")
        pd = sp.Symbol(r"\dot{" + sp.latex(self.phase) + "}")
        return (sp.Eq(ad, self.a_dot),
                sp.Eq(S.a * pd, sp.collect(sp.expand(S.a * self.phase_dot), [S.eps], func=tidy)))

    def _repr_latex_(self):
        rows = [(eq.lhs, eq.rhs) for eq in self.modulation]
        return latex_rows(rows)

    def Omega_of(self, sigma):
        r""":math:`\Omega = (p_\omega\omega_0 + \varepsilon^d\sigma)/p_\Omega` (sympy)."""
        pO, pw = self.ratio
        return (pw * self.omega0 + S.eps**self.detuning_order * sigma) / pO

    @cached_property
    def jacobian(self):
        """Jacobian of (a_dot, phase_dot) with respect to (a, phase), sympy Matrix."""
        F = sp.Matrix([self.a_dot, self.phase_dot])
        return F.jacobian([S.a, self.phase])

    @cached_property
    def _linear_in_phase(self):
        """(P, pc, ps, Q, qc, qs): a' = P + pc cos + ps sin, a phase' = Q + qc cos + qs sin."""
        ph = self.phase
        c, s = sp.Symbol("_c"), sp.Symbol("_s")
        out = []
        for e in (self.a_dot, sp.expand(S.a * self.phase_dot)):
            e = sp.expand(e)
            e = e.xreplace({sp.cos(ph): c, sp.sin(ph): s})
            if e.has(ph):
                return None
            try:
                poly = sp.Poly(e, c, s)
            except sp.PolynomialError:
                return None
            if poly.total_degree() > 1:
                return None
            out += [sp.expand(poly.coeff_monomial(1)), sp.expand(poly.coeff_monomial(c)),
                    sp.expand(poly.coeff_monomial(s))]
        return tuple(out)

    @cached_property
    def _cos_sin(self):
        """(cos phase, sin phase) at a steady state as functions of (a, sigma), or None."""
        lin = self._linear_in_phase
        if lin is None:
            return None
        P, pc, ps, Q, qc, qs = lin
        det = sp.expand(pc * qs - ps * qc)
        if det == 0:
            return None
        c = sp.together((-P * qs + ps * Q) / det)
        s = sp.together((-pc * Q + P * qc) / det)
        return c, s

    @cached_property
    def frequency_response(self):
        r"""The frequency-response relation :math:`R(a, \sigma) = 0` (sympy), or None.

        Obtained by eliminating the phase: :math:`\cos^2\varphi + \sin^2\varphi = 1` at a
        steady state; numerators cleared, factors :math:`a^k` and constants removed.
        """
        cs = self._cos_sin
        if cs is None:
            return None
        c, s = cs
        num = sp.factor(sp.numer(sp.together(c**2 + s**2 - 1)))
        keep = []
        for f in sp.Mul.make_args(num):
            base = f.base if f.is_Pow else f
            if base == S.a:
                continue                       # the trivial solution
            if not (base.has(S.a) or (self.sigma is not None and base.has(self.sigma))):
                continue                       # a constant factor
            keep.append(f)
        return sp.expand(sp.Mul(*keep)) if keep else None

    @cached_property
    def detuning_branches(self):
        r"""Closed-form branches :math:`\sigma(a)` solving the frequency-response relation."""
        rel = self.frequency_response
        if rel is None or self.sigma is None or not rel.has(self.sigma):
            return ()
        if sp.degree(rel, self.sigma) > 2:
            return ()                          # handled numerically (second order)
        sols = sp.solve(rel, self.sigma)
        return tuple(tidy_root(s) for s in sols)

    @cached_property
    def backbone(self):
        r"""Backbone :math:`\sigma_b(a)`: centre of the two branches (free-oscillation
        frequency in detuning form), or None."""
        br = self.detuning_branches
        if len(br) != 2:
            return None
        return sp.simplify((br[0] + br[1]) / 2)

    @cached_property
    def peak_amplitudes(self):
        """Amplitudes where the two branches meet (discriminant zero), sympy tuple."""
        br = self.detuning_branches
        if len(br) != 2:
            return ()
        disc = sp.numer(sp.together(sp.expand((br[0] - br[1]) ** 2)))
        try:
            roots = sp.solve(disc, S.a)
        except NotImplementedError:
            return ()
        return tuple(sp.simplify(r) for r in roots if r.is_positive is not False and r != 0)

    @property
    def peak_amplitude(self):
        """The peak amplitude (first of :attr:`peak_amplitudes`), or None."""
        pk = self.peak_amplitudes
        return pk[0] if pk else None

    @cached_property
    def cartesian(self):
        r"""Slow flow in Cartesian form :math:`(\dot p, \dot q)` with
        :math:`p = a\cos\theta`, :math:`q = a\sin\theta`, :math:`\theta = \varphi/p_\omega`
        (resonant) or :math:`\theta = \beta` (free); tuple of sympy expressions in the
        symbols ``p``, ``q``, or None when it is not polynomial."""
        p, q, r = sp.symbols("p q r", real=True)
        ct, st = sp.Symbol("_ct"), sp.Symbol("_st")
        pw = self.ratio[1] if self.resonant else 1
        th = sp.Symbol("_theta")
        ph = self.phase
        ad = sp.expand(self.a_dot.subs(ph, pw * th), trig=True)
        ap = sp.expand((S.a * self.phase_dot).subs(ph, pw * th), trig=True)
        ad = ad.xreplace({sp.cos(th): ct, sp.sin(th): st})
        ap = ap.xreplace({sp.cos(th): ct, sp.sin(th): st})
        if ad.has(th) or ap.has(th):
            return None
        # theta' = phase'/pw ;  p' = a' cos - a theta' sin ; q' = a' sin + a theta' cos
        pd = ad * ct - ap / pw * st
        qd = ad * st + ap / pw * ct
        out = []
        for e in (pd, qd):
            e = sp.expand(e.xreplace({ct: p / r, st: q / r, S.a: r}))
            e = _reduce_radius(e, r, p, q)
            if e is None:
                return None
            out.append(e)
        return tuple(out)

    @cached_property
    def trivial_jacobian(self):
        """Jacobian of the Cartesian slow flow at p = q = 0 (sympy), or None when a = 0 is
        not a fixed point (an external forcing enters the slow flow)."""
        cart = self.cartesian
        if cart is None:
            return None
        p, q = sp.symbols("p q", real=True)
        at0 = {p: 0, q: 0}
        if any(sp.simplify(e.subs(at0)) != 0 for e in cart):
            return None
        return sp.Matrix(cart).jacobian([p, q]).subs(at0)

    @cached_property
    def transition_curves(self):
        r"""Detuning values where the trivial solution changes stability, det J(0) = 0
        (sympy tuple), e.g. :math:`\sigma = \pm f/\omega_0` for the undamped Mathieu
        equation."""
        J0 = self.trivial_jacobian
        if J0 is None or self.sigma is None:
            return ()
        sols = sp.solve(sp.expand(J0.det()), self.sigma)
        return tuple(tidy_root(s) for s in sols)

    @cached_property
    def limit_cycle_amplitudes(self):
        """Free flows: amplitudes a > 0 with a' = 0 (sympy tuple; phase-independent a')."""
        if self.a_dot.has(self.phase):
            return ()
        try:
            return tuple(sp.solve(self.a_dot, S.a))
        except NotImplementedError:
            return ()

    # -- numerics --------------------------------------------------------------------------
    def _numeric(self, expr, args, name):
        return NumericFunction(expr, args, name=name, definitions=dict(self.definitions),
                               known=self.parameters)

    @cached_property
    def _num(self):
        sig = (self.sigma,) if self.sigma is not None else ()
        args = (S.a, self.phase) + sig
        J = self.jacobian
        d = {"a_dot": self._numeric(self.a_dot, args, "a_dot"),
             "phase_dot": self._numeric(self.phase_dot, args, "phase_dot"),
             "J": [[self._numeric(J[i, j], args, f"J{i}{j}") for j in range(2)]
                   for i in range(2)]}
        if self.sigma is not None:
            d["Omega"] = self._numeric(self.Omega_of(self.sigma), (self.sigma,), "Omega")
        cs = self._cos_sin
        if cs is not None and self.sigma is not None:
            d["cos"] = self._numeric(cs[0], (S.a, self.sigma), "cos")
            d["sin"] = self._numeric(cs[1], (S.a, self.sigma), "sin")
        d["branches"] = [self._numeric(b, (S.a,), f"sigma_{k}")
                         for k, b in enumerate(self.detuning_branches)]
        rel = self.frequency_response
        if rel is not None and self.sigma is not None and not d["branches"] and rel.has(self.sigma):
            coeffs = sp.Poly(rel, self.sigma).all_coeffs()
            d["sigma_coeffs"] = [self._numeric(c, (S.a,), f"c{k}") for k, c in enumerate(coeffs)]
        return d

    def _call(self, fn, *args, **params):
        return fn(*args, **{k: v for k, v in params.items() if k in fn.params})

    def _check_params(self, params):
        aliases = {"epsilon": "eps"}
        params = {aliases.get(k, k): v for k, v in params.items()}
        needed = set()
        for fn in (self._num["a_dot"], self._num["phase_dot"]):
            needed |= set(fn.params)
        if self.sigma is not None:
            needed.discard(keyword_of(self.sigma))
        needed |= {keyword_of(s) for s in self.omega0.free_symbols}
        if self.sigma is not None:
            needed.add("eps")
        missing = sorted(needed - set(params))
        if missing:
            raise ValueError(f"values are needed for the parameter(s) {missing}.")
        allowed = needed | {keyword_of(s) for s in self.parameters} | {"eps"}
        if self.sigma is not None:
            allowed.add(keyword_of(self.sigma))
        unknown = sorted(set(params) - allowed)
        if unknown:
            raise ValueError(f"Unknown parameter(s) {unknown}; the slow flow takes "
                             f"{sorted(allowed)}.")
        return params

    def jacobian_eigenvalues(self, a, phase, sigma=None, **params):
        """Eigenvalues of the slow-flow Jacobian at one point (numeric)."""
        params = self._check_params(params)
        return self._eig(a, phase, sigma, params)

    def _eig(self, a, phase, sigma, params):
        args = (a, phase) + ((sigma,) if self.sigma is not None else ())
        J = np.array([[self._call(f, *args, **params) for f in row] for row in self._num["J"]],
                     dtype=float)
        return np.linalg.eigvals(J)

    def _point(self, a, sigma, params):
        ph, eig = self._points(np.array([a]), np.array([sigma]), params)
        return float(ph[0]), eig[0]

    def _points(self, a, sigma, params):
        """Phases and Jacobian eigenvalues at arrays of steady states (vectorised)."""
        a = np.asarray(a, dtype=float)
        sigma = np.asarray(sigma, dtype=float)
        c = self._call(self._num["cos"], a, sigma, **params)
        s = self._call(self._num["sin"], a, sigma, **params)
        ph = np.arctan2(np.broadcast_to(s, a.shape), np.broadcast_to(c, a.shape))
        J = np.empty(a.shape + (2, 2))
        for i in range(2):
            for j in range(2):
                J[..., i, j] = self._call(self._num["J"][i][j], a, ph, sigma, **params)
        return ph, np.linalg.eigvals(J)

    # branches sigma_k(a): closed form (first order) or numeric roots (second order)
    def _n_branches(self):
        nb = len(self._num["branches"])
        return nb if nb else (2 if "sigma_coeffs" in self._num else 0)

    def _window(self, params):
        w0 = float(self._call(self._numeric(self.omega0, (), "omega0"), **params))
        eps = float(params["eps"])
        pw = self.ratio[1]
        return 0.5 * pw * w0 / eps**self.detuning_order

    def _numeric_roots(self, a, params):
        return self._roots_table(np.array([a]), params)[0]

    def _roots_table(self, amps, params):
        """Valid real roots sigma of the relation at each amplitude (list of arrays)."""
        amps = np.asarray(amps, dtype=float)
        C = np.array([np.broadcast_to(np.asarray(self._call(c, amps, **params), dtype=complex),
                                      amps.shape) for c in self._num["sigma_coeffs"]])
        win = self._window(params)
        out = []
        for j in range(amps.size):
            cs = C[:, j]
            nz = np.flatnonzero(cs != 0)
            if nz.size == 0 or nz[0] >= cs.size - 1:
                out.append(np.array([]))
                continue
            r = np.roots(cs[nz[0]:])
            ok = (np.abs(r.imag) <= 1e-7 * (1 + np.abs(r.real))) & (np.abs(r.real) <= win)
            out.append(np.sort(r.real[ok]))
        return out

    def _sigma_on(self, k, a, params):
        return float(self._sigma_all(k, np.array([a]), params)[0])

    def _sigma_all(self, k, amps, params):
        """sigma on branch k at an array of amplitudes (NaN where it does not exist)."""
        amps = np.asarray(amps, dtype=float)
        if self._num["branches"]:
            s = np.asarray(self._call(self._num["branches"][k], amps, **params), dtype=complex)
            s = np.broadcast_to(s, amps.shape)
            bad = ~np.isfinite(s) | (np.abs(s.imag) > 1e-9 * (1 + np.abs(s.real)))
            return np.where(bad, np.nan, s.real)
        out = np.full(amps.shape, np.nan)
        for i, r in enumerate(self._roots_table(amps, params)):
            if r.size >= 2:
                out[i] = r[0] if k == 0 else r[-1]
        return out

    def _peak(self, params):
        """Largest amplitude on the curve (where the two branches meet)."""
        if self._num["branches"]:
            return self._numeric_peak(params)
        if "sigma_coeffs" not in self._num:
            return None

        def two(x):
            return self._numeric_roots(x, params).size >= 2

        a = 1e-8
        found = False
        for _ in range(200):
            if two(a):
                found = True
            elif found:
                break
            a *= 1.25
        else:
            return None
        if not found:
            return None
        lo, hi = a / 1.25, a
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if two(mid) else (lo, mid)
            if hi - lo < 1e-14 * hi:
                break
        return lo

    def _numeric_peak(self, params):
        vals = []
        for pk in self.peak_amplitudes:
            fn = self._numeric(pk, (), "peak")
            try:
                x = complex(self._call(fn, **params))
            except (TypeError, ValueError):
                continue
            if np.isfinite(x) and abs(x.imag) < 1e-12 * (1 + abs(x.real)) and x.real > 0:
                vals.append(x.real)
        return max(vals) if vals else None

    def _default_amplitudes(self, params, n_points):
        a_pk = self._peak(params)
        if a_pk is None:
            raise ValueError("`amplitudes` must be given: no finite peak amplitude.")
        s = np.linspace(0.0, 1.0, int(n_points))
        below = np.isfinite(self._sigma_all(0, np.array([a_pk * (1 - 1e-3)]), params))[0]
        above = np.isfinite(self._sigma_all(0, np.array([a_pk * (1 + 1e-3)]), params))[0]
        if above and not below:
            # the branches meet at a threshold, not a peak (sub-harmonic resonance): the
            # curve opens upwards. Take it to twice the amplitude of its fold (the leftmost
            # point, where the stable branch begins), at least to three times the threshold
            probe = a_pk * np.geomspace(1 + 1e-6, 100.0, 400)
            lower = self._sigma_all(0, probe, params)
            a_fold = probe[np.nanargmin(lower)] if np.isfinite(lower).any() else a_pk
            return a_pk * (1 + 1e-9) + (max(3 * a_pk, 2 * a_fold) - a_pk) * s**2
        amps = a_pk * (1e-3 + (1 - 1e-3) * (1 - (1 - s) ** 2))
        amps[-1] = a_pk * (1 - 1e-9)
        return amps

    def response_curve(self, amplitudes=None, n_points=400, **params):
        r"""Numeric frequency-response curve with stability and jump points.

        The curve is traced by amplitude, which passes the folds without trouble: along
        the lower branch :math:`\sigma_-(a)` for increasing a, then back along
        :math:`\sigma_+(a)`.  First-order relations are quadratic in sigma and solved in
        closed form; second-order (reconstituted) ones are solved numerically at each a,
        keeping the roots with :math:`|\Omega - \Omega_0| \le \Omega_0/2` (the spurious
        roots of the reconstituted equations lie far from resonance).

        Parameters
        ----------
        amplitudes : array_like, optional
            Amplitudes at which the branches are evaluated.  Default: up to the peak
            amplitude (dense near it), which must then exist; when the two branches meet
            at a threshold amplitude instead (sub-harmonic resonance), from it to twice
            the amplitude of the fold (at least three times the threshold).
        n_points : int
            Points per branch for the default amplitudes.
        **params
            Values of every parameter (``eps`` included; not sigma).

        Returns
        -------
        SlowFlowResponse

        Raises
        ------
        ValueError
            For a free flow, a flow whose phase does not enter through cos and sin only,
            missing parameters, or no finite peak when ``amplitudes`` is omitted.
        """
        if self.sigma is None:
            raise ValueError("response_curve needs a resonant (forced) slow flow.")
        if self._n_branches() == 0 or "cos" not in self._num:
            raise ValueError("response_curve needs the frequency-response relation (the "
                             "phase must enter through cos and sin only).")
        params = self._check_params(params)
        amps = (self._default_amplitudes(params, n_points) if amplitudes is None
                else np.asarray(amplitudes, dtype=float))
        A_, S_, Bk = [], [], []
        for k in range(self._n_branches()):
            ss = self._sigma_all(k, amps, params)
            ok = np.isfinite(ss)
            aa, ss = amps[ok], ss[ok]
            if k % 2 == 1:
                aa, ss = aa[::-1], ss[::-1]
            A_.append(aa)
            S_.append(ss)
            Bk.append(np.full(aa.size, k))
        A_, S_, Bk = np.concatenate(A_), np.concatenate(S_), np.concatenate(Bk)
        ph, eig = self._points(A_, S_, params)
        stable = np.array([_is_stable(e) for e in eig], dtype=bool)
        W = np.asarray(self._call(self._num["Omega"], S_, **params), dtype=float)
        folds = self._folds(A_, Bk, params)
        bb = None
        if self.backbone is not None:
            fb = self._numeric(self.backbone, (S.a,), "backbone")
            sb = np.asarray(self._call(fb, amps, **params), dtype=float)
            ok = np.isfinite(sb)
            bb = (np.asarray(self._call(self._num["Omega"], sb[ok], **params), dtype=float),
                  amps[ok])
        return SlowFlowResponse(sigma=S_, Omega=W, amplitude=A_, phase=ph,
                                eigenvalues=np.asarray(eig).T, stable=stable,
                                special_points=folds, backbone=bb, label=self.label)

    def _det_on_branch(self, k, a, params):
        s = self._sigma_on(k, a, params)
        if not np.isfinite(s):
            return np.nan
        ph, eig = self._point(a, s, params)
        return float(np.real(np.prod(eig)))

    def _folds(self, A_, Bk, params):
        from scipy.optimize import brentq
        out = []
        for k in np.unique(Bk):
            k = int(k)
            idx = np.flatnonzero(Bk == k)
            ss = self._sigma_all(k, A_[idx], params)
            _, e = self._points(A_[idx], ss, params)
            dets = np.real(np.prod(e, axis=-1))
            for m in range(idx.size - 1):
                d0, d1 = dets[m], dets[m + 1]
                if np.isfinite(d0) and np.isfinite(d1) and d0 * d1 < 0:
                    a0, a1 = sorted((A_[idx[m]], A_[idx[m + 1]]))
                    ar = brentq(lambda x: self._det_on_branch(k, x, params), a0, a1,
                                xtol=1e-14, rtol=1e-12)
                    sr = self._sigma_on(k, ar, params)
                    ph, eig = self._point(ar, sr, params)
                    out.append(SpecialPoint(
                        kind="fold", index=int(idx[m]), u=np.array([float(ar), float(ph)]),
                        lam=float(self._call(self._num["Omega"], sr, **params)),
                        eigenvalues=np.asarray(eig), refined=True, amplitude=float(ar)))
        return tuple(sorted(out, key=lambda sp: (sp.lam, sp.amplitude)))

    def fixed_points(self, sigma, amplitudes=None, **params):
        """All steady states at one detuning, ascending in amplitude (numeric).

        Each branch sigma_k(a) is scanned over ``amplitudes`` (default: up to the peak)
        and every crossing of ``sigma`` refined by root finding.  The trivial state
        a = 0 is included when it is a fixed point (no external forcing in the slow flow),
        with the eigenvalues of the Cartesian Jacobian.

        Returns
        -------
        tuple of SteadyState
        """
        from scipy.optimize import brentq
        if self.sigma is None:
            raise ValueError("fixed_points needs a resonant slow flow (use "
                             "limit_cycle_amplitudes for a free one).")
        params = self._check_params(params)
        sigma = float(sigma)
        out = []
        if self._n_branches() and "cos" in self._num:
            if amplitudes is None:
                try:
                    amps = self._default_amplitudes(params, 800)
                except ValueError:
                    amps = None
            else:
                amps = np.asarray(amplitudes, dtype=float)
            if amps is not None:
                for k in range(self._n_branches()):
                    g = self._sigma_all(k, amps, params) - sigma
                    for m in range(amps.size - 1):
                        if np.isfinite(g[m]) and np.isfinite(g[m + 1]) and g[m] * g[m + 1] < 0:
                            ar = brentq(lambda x: self._sigma_on(k, x, params) - sigma,
                                        amps[m], amps[m + 1], xtol=1e-15, rtol=1e-13)
                            ph, eig = self._point(ar, sigma, params)
                            out.append(SteadyState(float(ar), ph, eig, _is_stable(eig)))
        J0 = self.trivial_jacobian
        if J0 is not None:
            J0 = J0.subs(dict(self.definitions))
            vals = {s: params[keyword_of(s)] for s in J0.free_symbols
                    if s != self.sigma and keyword_of(s) in params}
            vals[self.sigma] = sigma
            J0n = np.array(J0.subs(vals).evalf(), dtype=float)
            eig = np.linalg.eigvals(J0n)
            out.append(SteadyState(0.0, 0.0, eig, _is_stable(eig)))
        out.sort(key=lambda s: s.amplitude)
        return tuple(out)

    @cached_property
    def _amplitude_coefficients(self):
        """Numeric coefficients (in sigma) of the relation as a polynomial in a, or None."""
        rel = self.frequency_response
        if rel is None or self.sigma is None:
            return None
        try:
            poly = sp.Poly(rel, S.a)
        except sp.PolynomialError:
            return None
        coeffs = poly.all_coeffs()
        if any(c.has(self.phase) for c in coeffs):
            return None
        return [self._numeric(c, (self.sigma,), f"r{k}") for k, c in enumerate(coeffs)]

    def steady_states(self, Omega, **params):
        r"""Every steady state at each of the forcing frequencies ``Omega`` (numeric).

        At a fixed frequency, hence a fixed detuning
        :math:`\sigma = (p_\Omega\Omega - p_\omega\omega_0)/\varepsilon^d`, the
        frequency-response relation :math:`R(a, \sigma) = 0` is a polynomial in a; all
        its positive real roots are returned, each with the phase and the slow-flow
        eigenvalues.  Unlike :meth:`response_curve` (traced by amplitude, which must sort
        the roots in sigma into two branches and keeps only those near resonance), a
        sweep in frequency needs no window and no branch assignment, so it also works far
        from resonance and shows spurious roots of a reconstituted second-order relation.
        The trivial state a = 0 is not included.

        Parameters
        ----------
        Omega : float or array_like
            Forcing frequency or frequencies (rad/s).
        **params
            Values of every parameter (``eps`` included; not sigma).

        Returns
        -------
        SteadyStateSweep
            Frequencies sorted ascending.

        Raises
        ------
        ValueError
            For a free flow, a relation that is not polynomial in a, missing parameters or
            non-finite frequencies.
        """
        if self.sigma is None:
            raise ValueError("steady_states needs a resonant (forced) slow flow.")
        coeffs = self._amplitude_coefficients
        if coeffs is None or "cos" not in self._num:
            raise ValueError("steady_states needs a frequency-response relation that is "
                             "polynomial in a (the phase entering through cos and sin only).")
        params = self._check_params(params)
        W = np.sort(np.atleast_1d(np.asarray(Omega, dtype=float)).ravel())
        if W.size == 0 or not np.all(np.isfinite(W)):
            raise ValueError("`Omega` must be a non-empty array of finite frequencies.")
        pO, pw = self.ratio
        w0 = float(self._call(self._numeric(self.omega0, (), "omega0"), **params))
        sig = (pO * W - pw * w0) / float(params["eps"]) ** self.detuning_order
        C = np.array([np.broadcast_to(np.asarray(self._call(c, sig, **params), dtype=complex),
                                      W.shape) for c in coeffs])
        # roots as eigenvalues of the companion matrices, all frequencies in one call
        deg = C.shape[0] - 1
        if not np.any(np.nan_to_num(C.imag)):
            C = C.real                                   # real coefficients: faster eigvals
        lead = C[0]
        full = np.isfinite(C).all(axis=0) & (lead != 0)
        allr = [None] * W.size
        if deg >= 1 and full.any():
            comp = np.zeros((int(full.sum()), deg, deg), dtype=C.dtype)
            comp[:, 0, :] = -(C[1:, full] / lead[full]).T
            if deg > 1:
                comp[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
            for j, r in zip(np.flatnonzero(full), np.linalg.eigvals(comp)):
                allr[j] = r
        roots = []
        for j in range(W.size):
            r = allr[j]
            if r is None:
                cs = C[:, j]
                nz = np.flatnonzero(cs != 0)
                if nz.size == 0 or nz[0] >= cs.size - 1 or not np.all(np.isfinite(cs)):
                    roots.append(np.array([]))
                    continue
                r = np.roots(cs[nz[0]:])
            ok = (np.abs(r.imag) <= 1e-7 * (1 + np.abs(r.real))) & (r.real > 0)
            roots.append(np.sort(r.real[ok]))
        n = [r.size for r in roots]
        A_ = np.concatenate(roots) if roots else np.array([])
        S_ = np.repeat(sig, n)
        states = []
        if A_.size:
            ph, eig = self._points(A_, S_, params)
            scale = 1.0 + np.max(np.abs(eig), axis=-1)
            stab = np.all(eig.real <= 1e-9 * scale[:, None], axis=-1)     # as _is_stable
            flat = [SteadyState(float(x), float(p), e, bool(st))
                    for x, p, e, st in zip(A_, ph, eig, stab)]
        else:
            flat = []
        k = 0
        for m in n:
            states.append(tuple(flat[k:k + m]))
            k += m
        return SteadyStateSweep(Omega=W, sigma=sig, states=tuple(states), label=self.label)

    def to_system(self, **params):
        r"""The slow flow as a runnable nvlib System with states ``(a, phase)``.

        .. math:: \dot a = \varepsilon\,A(a, \gamma; \sigma, \ldots), \qquad
                  \dot\gamma = \varepsilon\,\Gamma(a, \gamma; \sigma, \ldots)

        (time in the original, unscaled units).  Its parameters are the slow flow's own
        -- the detuning (``sigma``), forcing, damping, nonlinearity, ``omega0``, ``eps``
        ... -- as named System parameters: ``with_params`` validates them (finite reals;
        positive or non-negative where the symbol is declared so, e.g. ``omega0`` and
        ``eps`` > 0), so the slow flow can be handed to
        :func:`nvlib.continue_equilibria` (``param="sigma"``), :func:`nvlib.simulate`,
        :func:`nvlib.find_fixed_points` ...  The Jacobian is the analytic one of the slow
        flow.

        Parameters
        ----------
        **params
            A value for every parameter of the slow flow (``epsilon`` may be spelled
            ``eps``), and for the detuning of a forced one.

        Returns
        -------
        System
            Autonomous (``period`` None), states ``("a", <phase>)``.

        Raises
        ------
        ValueError
            For a missing or unknown parameter, or a value outside its allowed range.

        Examples
        --------
        >>> import nvlib as nv
        >>> sf = nv.perturbation.multiple_scales(
        ...     nv.perturbation.Oscillator.duffing(mu=0.1, f=0.5), resonance="primary").slow_flow
        >>> s = sf.to_system(alpha=1.0, omega0=1.0, eps=0.1, sigma=0.0)
        >>> s.with_params(sigma=0.3).params["sigma"]
        0.3
        """
        from ..systems import Param, System
        params = self._check_params(params)
        fa, fp = self._num["a_dot"], self._num["phase_dot"]
        J = self._num["J"]
        sig_kw = keyword_of(self.sigma) if self.sigma is not None else None
        if sig_kw is not None and sig_kw not in params:
            raise ValueError(f"to_system needs a value for `{sig_kw}`.")
        symbols = {keyword_of(sym): sym for sym in self.parameters}
        used = {k for fn in (fa, fp, *J[0], *J[1]) for k in fn.params}
        names = sorted(used | ({sig_kw} if sig_kw else set()), key=lambda k: (k != sig_kw, k))
        specs = []
        for k in names:
            sym = symbols.get(k)
            doc = "detuning" if k == sig_kw else f"slow-flow parameter {k}"
            if sym is not None and sym.is_positive:
                specs.append(Param(k, float(params[k]), low=0.0, low_open=True, doc=doc))
            elif sym is not None and sym.is_nonnegative:
                specs.append(Param(k, float(params[k]), low=0.0, doc=doc))
            else:
                specs.append(Param(k, float(params[k]), doc=doc))
        keys = {id(fn): fn.params for fn in (fa, fp, *J[0], *J[1])}

        def call(fn, x, d):
            sval = (d[sig_kw],) if sig_kw else ()
            return fn(x[0], x[1], *sval, **{k: d[k] for k in keys[id(fn)]})

        def rule(t, x, p):
            d = p._asdict()
            return (call(fa, x, d), call(fp, x, d))

        def jacobian(t, x, p):
            d = p._asdict()
            return np.array([[float(call(fn, x, d)) for fn in row] for row in J])

        return System(rule, states=("a", self.phase.name), params={k: params[k] for k in names},
                      specs=specs, jacobian=jacobian, name=self.label)

    def plot(self, ax=None, amplitudes=None, x="Omega", **params):
        """Forced: the response curve (:meth:`response_curve`); free: the backbone
        omega(a) = omega0 + beta' against a.  Returns the artists."""
        if self.sigma is not None:
            return self.response_curve(amplitudes=amplitudes, **params).plot(ax=ax, x=x)
        from ..plotting import get_ax, plot_branch
        if self.phase_dot.has(self.phase):
            raise ValueError("plot of a free slow flow needs a phase-independent frequency.")
        ax = get_ax(ax)
        amps = np.linspace(0, 1, 200) if amplitudes is None else np.asarray(amplitudes, float)
        fn = self._numeric(self.omega0 + self.phase_dot, (S.a,), "omega")
        params = {("eps" if k == "epsilon" else k): v for k, v in params.items()}
        w = self._call(fn, amps, **params)
        lines = plot_branch(np.broadcast_to(w, amps.shape), amps, np.ones(amps.size, bool),
                            ax=ax, label=self.label)
        ax.set_xlabel("frequency ω")
        ax.set_ylabel("amplitude a")
        return lines


def tidy_root(expr):
    """Simplify a root of the frequency-response relation for display."""
    try:
        return sp.simplify(sp.expand(expr))
    except Exception:      # pragma: no cover
        return expr


def _reduce_radius(e, r, p, q):
    """Eliminate r with r**2 = p**2 + q**2; None if an odd power of r remains."""
    e = sp.expand(sp.together(e))
    num, den = sp.fraction(sp.together(e))
    out = []
    for part in (num, den):
        poly = sp.Poly(sp.expand(part), r)
        even, odd = sp.S.Zero, sp.S.Zero
        for (k,), c in poly.terms():
            if k % 2 == 0:
                even += c * (p**2 + q**2) ** (k // 2)
            else:
                odd += c * (p**2 + q**2) ** (k // 2)
        out.append((sp.expand(even), sp.expand(odd)))
    (ne, no), (de, do) = out
    if no != 0 or do != 0:
        return None
    res = sp.cancel(ne / de)
    if sp.denom(res).has(p) or sp.denom(res).has(q):
        return None
    return sp.expand(res)
