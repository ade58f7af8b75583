r"""Method of averaging (Krylov--Bogoliubov) and generalized averaging (KBM), lectures 3.7, 3.8.

**First order (Krylov--Bogoliubov).**  For :math:`\ddot u + \omega_0^2 u = F(u, \dot u, t)`
vary the constants of the linear solution,
:math:`u = a\cos\varphi`, :math:`\dot u = -a\omega_0\sin\varphi`,
:math:`\varphi = \omega_0 t + \beta`; exactly

.. math::
    \dot a = -\frac{1}{\omega_0}F\sin\varphi, \qquad
    a\dot\beta = -\frac{1}{\omega_0}F\cos\varphi,

and to first order the right-hand sides are replaced by their averages over
:math:`\varphi` at fixed a and beta.  Near a resonance
:math:`p_\Omega\Omega = p_\omega\omega_0 + \varepsilon^d\sigma` the combination
:math:`\gamma = \varepsilon^d\sigma t - p_\omega\beta` varies slowly and survives the
average; :math:`a\dot\gamma = \varepsilon^d\sigma a - p_\omega a\dot\beta` (the notation of
:func:`~nvlib.perturbation.multiple_scales`, whose first-order result it reproduces).
Averages of polynomial terms are taken with exponentials; :math:`|\dot u|\dot u`,
:math:`\mathrm{sgn}\,\dot u` and :math:`|u|` are integrated piecewise over the quarter
periods.  Decay laws (lecture 6.3): viscous :math:`2\varepsilon\mu\dot u` gives
:math:`\dot a = -\varepsilon\mu a`; quadratic :math:`\varepsilon c\dot u|\dot u|` gives
:math:`\dot a = -\tfrac{4}{3\pi}\varepsilon c\omega_0 a^2` (equivalent viscous coefficient
:math:`\tfrac{8}{3\pi}c\omega_0 a`), so :math:`a = a_0/(1 + \tfrac{4}{3\pi}\varepsilon c
\omega_0 a_0 t)`; Coulomb :math:`\varepsilon c\,\mathrm{sgn}\,\dot u` gives
:math:`\dot a = -2\varepsilon c/(\pi\omega_0)`, a linear decay.

**Second order (generalized averaging, Krylov--Bogoliubov--Mitropolsky).**  For an
autonomous oscillator seek

.. math::
    u = a\cos\psi + \varepsilon u_1(a, \psi) + \dots,\quad
    \dot a = \varepsilon A_1(a) + \varepsilon^2 A_2(a),\quad
    \dot\psi = \omega_0 + \varepsilon B_1(a) + \varepsilon^2 B_2(a),

with :math:`u_k` free of the first harmonic; balancing :math:`\cos\psi`, :math:`\sin\psi`
at each order gives :math:`A_k, B_k`.  For van der Pol :math:`B_2 = -\tfrac18 + \tfrac{a^2}{8}
- \tfrac{7a^4}{256}`, so on the limit cycle a = 2, :math:`\omega = 1 - \varepsilon^2/16`
(Nayfeh & Mook 1979, secs. 3.2-3.3; Bogoliubov & Mitropolsky 1961).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp

from . import _symbols as S
from ._algebra import (NumericFunction, by_power, short, check_order, eps_coefficients, harmonics,
                       polynomial_terms, real_imag, substitute_series, tidy, to_real)
from .multiple_scales import RESONANCES, _check_forcing, _ModulationResult, _resonance_ratio
from .oscillator import _structure, check_oscillator
from .slow_flow import SlowFlow

__all__ = ["averaging", "Averaging"]

I = sp.I
_phi = sp.Symbol("varphi", real=True)


@dataclass(frozen=True, repr=False)
class Averaging(_ModulationResult):
    r"""Result of :func:`averaging`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    resonance : str or None
    ratio : (int, int)
    detuning : sympy.Symbol or None
    a_dot, phase_dot : sympy.Expr
        Averaged :math:`\dot a` and :math:`\dot\beta` (free) or :math:`\dot\gamma`.
    phase : sympy.Symbol
    frequency : sympy.Expr or None
        Free oscillation: :math:`\omega(a) = \omega_0 + \dot\beta`.
    coefficients : dict
        Order 2: ``{"A1": ..., "B1": ..., "A2": ..., "B2": ...}``.
    corrections : tuple of sympy.Expr
        :math:`a\cos\psi` and (order 2) :math:`u_1(a, \psi)`, with ``psi`` = omega0 t + beta.
    slow_flow : SlowFlow
    """

    oscillator: object
    order: int
    resonance: object
    ratio: tuple
    detuning: object
    a_dot: sp.Expr
    phase_dot: sp.Expr
    phase: sp.Symbol
    frequency: object
    coefficients: dict = field(hash=False)
    corrections: tuple = ()
    slow_flow: SlowFlow = field(default=None, hash=False)

    def __repr__(self):
        return (f"Averaging({self.oscillator.name}, order {self.order}: a' = {short(self.a_dot)}, "
                f"{self.phase}' = {short(self.phase_dot)})")

    @cached_property
    def a_dot_numeric(self):
        """``a'(a, phase, **params)``."""
        return NumericFunction(self.a_dot, (S.a, self.phase), name="a_dot",
                               known=self.oscillator.parameters)

    def amplitude_history(self, a0=None):
        r"""Solution :math:`a(t)` of a phase-independent amplitude equation, a(0) = a0.

        Returns the sympy expression (``a0`` defaults to the symbol ``a_0``); for the
        viscous, quadratic and Coulomb laws: :math:`a_0e^{-\varepsilon\mu t}`,
        :math:`a_0/(1 + \tfrac{4}{3\pi}\varepsilon c\omega_0a_0t)`,
        :math:`a_0 - 2\varepsilon ct/(\pi\omega_0)` (until the motion stops).
        """
        if self.a_dot.has(self.phase):
            raise ValueError("amplitude_history needs an amplitude equation independent of "
                             "the phase (free oscillation).")
        a0 = sp.Symbol("a_0", positive=True) if a0 is None else sp.sympify(a0)
        return _amplitude_history(self.a_dot, a0)

    def limit_cycle(self):
        r"""Free self-excited oscillator: ``(amplitude, frequency)`` of the limit cycle(s).

        List of pairs (sympy); at order 2 the amplitude is corrected perturbatively and
        the frequency expanded to :math:`O(\varepsilon^2)` (van der Pol: (2, 1 - eps**2/16)).
        """
        if self.frequency is None:
            raise ValueError("limit_cycle applies to free (unforced) oscillators.")
        A1 = sp.expand(self.a_dot.coeff(S.eps, 1))
        A2 = sp.expand(self.a_dot.coeff(S.eps, 2))
        out = []
        for a0 in sp.solve(A1, S.a):
            a1 = sp.simplify(-A2.subs(S.a, a0) / sp.diff(A1, S.a).subs(S.a, a0)) \
                if self.order >= 2 else 0
            amp = a0 + S.eps * a1
            w = sp.series(self.frequency.subs(S.a, amp), S.eps, 0, self.order + 1).removeO()
            out.append((sp.simplify(amp), sp.expand(w)))
        return out

    def frequency_initial_amplitude(self):
        r"""Free frequency as a function of the initial displacement u(0) = a, u'(0) = 0.

        ``frequency`` uses the KBM amplitude a, the amplitude of the first harmonic
        (the corrections :math:`u_k` hold no first harmonic).  Lindstedt--Poincaré uses
        the peak displacement.  For a conservative (reversible) oscillator
        :math:`\psi = 0` is a turning point and
        :math:`u(0) = a + \varepsilon u_1(a, 0)`; inverting this and expanding to
        :math:`O(\varepsilon^{\text{order}})` turns the KBM frequency
        :math:`\omega_0 + \tfrac38\varepsilon a^2 - \tfrac{15}{256}\varepsilon^2a^4` of the
        unit Duffing oscillator into the LP result
        :math:`\ldots - \tfrac{21}{256}\varepsilon^2a^4`.  At order 1 the two amplitudes
        coincide and ``frequency`` is returned unchanged.

        Raises
        ------
        ValueError
            For a forced oscillator, or one that is not conservative (damped or
            self-excited: its turning point is not at psi = 0 and a changes in time).
        """
        if self.frequency is None:
            raise ValueError("frequency_initial_amplitude applies to free (unforced) "
                             "oscillators.")
        if not self.oscillator.is_conservative:
            raise ValueError("frequency_initial_amplitude needs a conservative oscillator "
                             f"(F(u, -v) = F(u, v)); {self.oscillator.name} is not, so "
                             "u'(0) = 0 is not at psi = 0.")
        return self._frequency_at_turning_point()


@lru_cache(maxsize=64)
def _amplitude_history(a_dot, a0):
    """a(t) with a(0) = a0 for a' = a_dot(a) (cached: sympy's integrate/solve take ~1 s)."""
    x = sp.Symbol("x", positive=True)
    g = a_dot.subs(S.a, x)
    if sp.simplify(g) == 0:
        return a0
    integral = sp.integrate(1 / g, (x, a0, S.a))
    sols = sp.solve(sp.Eq(integral, S.t), S.a)
    good = [s for s in sols if sp.simplify(s.subs(S.t, 0) - a0) == 0]
    if not good:
        raise ValueError("amplitude_history: the amplitude equation could not be solved.")
    return sp.simplify(good[0])


def averaging(oscillator, order=1, resonance=None, *, ratio=None, sigma=None,
              detuning_order=1):
    r"""Amplitude and phase equations by first-order or generalized (second-order) averaging.

    Parameters
    ----------
    oscillator : Oscillator
        Order 1: polynomial nonlinearity, or terms in ``Abs`` and ``sign`` of u and v
        (Coulomb, quadratic damping; autonomous); external forcing and parametric terms of
        order eps or higher.  Order 2: autonomous, polynomial.
    order : {1, 2}
    resonance, ratio, sigma, detuning_order
        As in :func:`~nvlib.perturbation.multiple_scales` (order 1 only).

    Returns
    -------
    Averaging

    Raises
    ------
    ValueError
        For an order other than 1 or 2; a hard (order eps**0) forcing; a forced or
        non-polynomial oscillator at order 2; a non-polynomial term other than Abs/sign
        of u or v; a resonance the forcing cannot produce.

    Notes
    -----
    Nayfeh & Mook (1979), secs. 3.2, 4.1.6; Bogoliubov & Mitropolsky (1961); lectures 17,
    18 and 33.

    Examples
    --------
    >>> from nvlib.perturbation import Oscillator, averaging
    >>> averaging(Oscillator.van_der_pol(omega0=1)).a_dot
    epsilon*(-a**3/8 + a/2)
    """
    check_oscillator(oscillator)
    order = check_order(order, (1, 2), "averaging")
    if resonance not in RESONANCES:
        raise ValueError(f"`resonance` must be one of {RESONANCES}, got {resonance!r}.")
    ratios = _resonance_ratio(resonance, ratio)
    sigma = S.sigma if sigma is None else sigma
    if not isinstance(sigma, sp.Symbol):
        raise ValueError(f"`sigma` must be a sympy Symbol, got {sigma!r}.")
    if detuning_order not in (1, 2):
        raise ValueError(f"`detuning_order` must be 1 or 2, got {detuning_order!r}.")
    if any(f.order == 0 for f in oscillator.forcing):
        raise ValueError("`oscillator`: averaging needs every forcing to be of order eps or "
                         "higher (soft); for a hard forcing use multiple_scales.")
    if order == 2:
        if not oscillator.is_autonomous or resonance is not None:
            raise ValueError("`order`=2 (generalized averaging) supports autonomous "
                             "oscillators only; use multiple_scales(order=2) when forced.")
        if _structure(oscillator)["pterms"] is None:
            raise ValueError("`oscillator`: generalized averaging (order 2) needs a "
                             f"polynomial nonlinearity, got {oscillator.rhs}.")
        return _kbm(oscillator)
    _check_forcing(oscillator, resonance)
    return _kb(oscillator, resonance, ratios, sigma, detuning_order)


# ---------------------------------------------------------------------------------------
# first order
# ---------------------------------------------------------------------------------------
def _piecewise_average(expr, w0):
    r"""(1/2pi) integral over phi of an expression in cos/sin(phi) with Abs and sign."""
    total = sp.S.Zero
    Z = S._Z
    for k in range(4):
        lo, hi = k * sp.pi / 2, (k + 1) * sp.pi / 2
        mid = (k + sp.Rational(1, 2)) * sp.pi / 2

        def sgn(arg):
            test = arg.subs({_phi: mid, S.a: 1}).subs({s: 1 for s in w0.free_symbols})
            test = sp.nsimplify(sp.N(test, 30)) if test.is_number else test
            if not test.is_number or test == 0:
                raise ValueError(
                    "`oscillator`: averaging handles Abs(...) and sign(...) of u and v only "
                    f"(with positive amplitude and frequency); got an argument {arg}.")
            return sp.S.One if test > 0 else -sp.S.One

        piece = expr.replace(sp.sign, lambda x: sgn(x))
        piece = piece.replace(sp.Abs, lambda x: sgn(x) * x)
        piece = sp.expand(piece.subs({sp.cos(_phi): (Z + 1 / Z) / 2,
                                      sp.sin(_phi): (Z - 1 / Z) / (2 * I)}))
        piece = sp.expand(sp.expand_trig(piece)) if piece.has(_phi) else piece
        if piece.has(_phi):
            raise ValueError("`oscillator`: averaging (order 1) needs a nonlinearity that is "
                             "polynomial in u and v apart from Abs/sign factors; got "
                             f"{expr}.")
        for n, c in by_power(piece, Z).items():
            if n == 0:
                total += c * (hi - lo)
            else:
                total += c * (sp.exp(I * n * hi) - sp.exp(I * n * lo)) / (I * n)
    return sp.expand(sp.simplify(total / (2 * sp.pi)))


@lru_cache(maxsize=64)
def _kb(osc, resonance, ratios, sigma, d):
    st = _structure(osc)
    w0 = osc.omega0
    pO, pw = ratios
    orders = {k: c for k, c in osc.order_terms().items() if k <= 1}
    F = sp.expand(sum(S.eps**k * c for k, c in orders.items()))
    forced = st["w0"] is not None and F.has(S.t)
    uu = S.a * sp.cos(_phi)
    vv = -S.a * w0 * sp.sin(_phi)
    if st["pterms"] is None:
        if forced:
            raise ValueError("`oscillator`: averaging of a non-polynomial nonlinearity "
                             "supports autonomous oscillators only.")
        f = F.subs({S.u: uu, S.v: vv}, simultaneous=True)
        s_avg = _piecewise_average(sp.expand(f * sp.sin(_phi)), w0)
        c_avg = _piecewise_average(sp.expand(f * sp.cos(_phi)), w0)
        adot = sp.expand(-s_avg / w0)
        abdot = sp.expand(-c_avg / w0)
        phase = S.beta
        a_gdot = abdot
        resonant = False
    else:
        Y, Wg = sp.Symbol("_Y"), sp.Symbol("_Wg")
        resonant = resonance is not None
        _, Fx = (st["w0"], sp.expand(F)) if not forced else _time_x(F)
        if resonant:
            X_img = Y**pw * Wg
            Zs = Y**pO
            W = st["w0"]
            if isinstance(W, sp.Symbol):
                Fx = Fx.xreplace({W: (pw * w0 + S.eps**d * sigma) / pO})
            Fx = sp.expand(Fx.xreplace({S._X: X_img}))
            # keep the eps-order consistent (detuned Omega may add eps powers)
            Fx = sp.expand(sum(S.eps**k * c for k, c in
                               enumerate(eps_coefficients(Fx, 1)) if k <= 1))
            gens = (Y, Wg)
        else:
            Zs = Y
            Fx = sp.expand(Fx.xreplace({S._X: S._C}))
            gens = (Y, S._C)
        u_e = S.a * (Zs + 1 / Zs) / 2
        v_e = I * S.a * w0 * (Zs - 1 / Zs) / 2
        sin_e = (Zs - 1 / Zs) / (2 * I)
        cos_e = (Zs + 1 / Zs) / 2
        f_e = sp.expand(Fx.subs({S.u: u_e, S.v: v_e}, simultaneous=True))
        avg = {}
        for name, w in (("s", sin_e), ("c", cos_e)):
            h = harmonics(sp.expand(f_e * w), gens)
            avg[name] = sum((c * gens[1]**key[1] for key, c in h.items()
                             if key[0] == 0 and (resonant or key[1] == 0)), sp.S.Zero)
        if resonant and not any(e.has(Wg) for e in avg.values()):
            raise ValueError(
                f"`resonance`={resonance!r} cannot be produced by this forcing at first "
                "order: the forcing does not survive the average (it must be of order eps "
                "and of the matching kind; super/subharmonic resonances need hard forcing: "
                "use multiple_scales).")
        if resonant:
            conv = lambda e: to_real(sp.expand(e), (Wg,), (S.gamma / pO,), tidy=sp.expand)  # noqa
        else:
            conv = lambda e: real_imag(e)[0]  # noqa: E731
        adot = sp.expand(-conv(avg["s"]) / w0)
        abdot = sp.expand(-conv(avg["c"]) / w0)
        if resonant:
            phase = S.gamma
            a_gdot = sp.expand(S.eps**d * sigma * S.a - pw * abdot)
        else:
            phase = S.beta
            a_gdot = abdot
    a_dot = sp.collect(adot, [S.eps], func=sp.expand)
    phase_dot = sp.collect(sp.expand(a_gdot / S.a), [S.eps], func=sp.expand)
    frequency = None if forced else sp.expand(w0 + phase_dot)
    slow = SlowFlow(a_dot=a_dot, phase_dot=phase_dot, phase=phase, parameters=osc.parameters,
                    sigma=sigma if resonant else None, ratio=ratios, detuning_order=d,
                    omega0=w0, forcing_frequency=st["w0"], label="averaging, order 1")
    return Averaging(oscillator=osc, order=1, resonance=resonance, ratio=ratios,
                     detuning=sigma if resonant else None, a_dot=a_dot, phase_dot=phase_dot,
                     phase=phase, frequency=frequency, coefficients={},
                     corrections=(S.a * sp.cos(w0 * S.t + S.beta),), slow_flow=slow)


def _time_x(F):
    from .oscillator import _time_harmonics
    return _time_harmonics(F)


# ---------------------------------------------------------------------------------------
# second order (KBM)
# ---------------------------------------------------------------------------------------
@lru_cache(maxsize=32)
def _kbm(osc):
    w0 = osc.omega0
    E = S._E
    pterms = polynomial_terms(osc.rhs, S.u, S.v)
    order = 2
    Asym = [None, sp.Symbol("_A1"), sp.Symbol("_A2")]
    Bsym = [None, sp.Symbol("_B1"), sp.Symbol("_B2")]
    known = {}

    def D(e):
        return sp.expand(I * E * sp.diff(e, E))

    us = [S.a * (E + 1 / E) / 2]
    for k in range(1, order + 1):
        An = [None] + [known.get(Asym[n], Asym[n]) for n in range(1, order + 1)]
        Bn = [None] + [known.get(Bsym[n], Bsym[n]) for n in range(1, order + 1)]

        def L(n, e):
            if n == 0:
                return sp.expand(w0 * D(e))
            return sp.expand(An[n] * sp.diff(e, S.a) + Bn[n] * D(e))

        U = us + [sp.S.Zero] * (k + 1 - len(us))
        Ud = [sp.expand(sum(L(i, U[m - i]) for i in range(m + 1))) for m in range(k + 1)]
        Udd = [sp.expand(sum(L(i, Ud[m - i]) for i in range(m + 1))) for m in range(k + 1)]
        Fk = substitute_series(pterms, U, Ud, k)[k]
        R = sp.expand(Fk - Udd[k])
        sec = sp.expand(R.coeff(E, 1))
        re_, im_ = real_imag(sec)
        sol = sp.solve([re_, im_], [Asym[k], Bsym[k]], dict=True)
        if len(sol) != 1:
            raise ValueError(f"internal: generalized averaging failed at order {k}")
        known[Asym[k]] = sp.simplify(sol[0][Asym[k]])
        known[Bsym[k]] = sp.simplify(sol[0][Bsym[k]])
        R = sp.expand(R.subs({Asym[k]: known[Asym[k]], Bsym[k]: known[Bsym[k]]}))
        part = sp.S.Zero
        for n, c in by_power(R, E).items():
            if abs(n) == 1:
                if sp.simplify(c) != 0:
                    raise RuntimeError("internal: secular terms remain")
                continue
            part += sp.expand(c / (w0**2 * (1 - n**2))) * E**n
        us.append(sp.expand(part))
    A1, A2 = (tidy(known[Asym[1]]), tidy(known[Asym[2]]))
    B1, B2 = (tidy(known[Bsym[1]]), tidy(known[Bsym[2]]))
    a_dot = sp.collect(sp.expand(S.eps * A1 + S.eps**2 * A2), [S.eps], func=sp.expand)
    phase_dot = sp.collect(sp.expand(S.eps * B1 + S.eps**2 * B2), [S.eps], func=sp.expand)
    psi = w0 * S.t + S.beta
    corr = (S.a * sp.cos(psi), to_real(us[1], (E,), (psi,), tidy=tidy))
    slow = SlowFlow(a_dot=a_dot, phase_dot=phase_dot, phase=S.beta, omega0=w0,
                    parameters=osc.parameters,
                    label="generalized averaging, order 2")
    return Averaging(oscillator=osc, order=2, resonance=None, ratio=(1, 1), detuning=None,
                     a_dot=a_dot, phase_dot=phase_dot, phase=S.beta,
                     frequency=sp.expand(w0 + phase_dot),
                     coefficients={"A1": A1, "B1": B1, "A2": A2, "B2": B2},
                     corrections=corr, slow_flow=slow)
