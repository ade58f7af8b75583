r"""Method of multiple scales, first and second order, free and forced (lectures 3.4, 3.5, 3.12).

With :math:`T_n = \varepsilon^n t`, :math:`d/dt = D_0 + \varepsilon D_1 + \varepsilon^2 D_2`
and :math:`u = u_0(T_0, T_1, T_2) + \varepsilon u_1 + \varepsilon^2 u_2`, the oscillator
:math:`\ddot u + \omega_0^2 u = F(u, \dot u, t; \varepsilon)` gives

.. math::
    D_0^2 u_0 + \omega_0^2 u_0 = F_0(t), \qquad u_0 = A(T_1, T_2)e^{i\omega_0T_0}
      + \Lambda e^{i\Omega T_0} + \text{cc},\\
    D_0^2 u_k + \omega_0^2 u_k = R_k, \qquad
      [R_k]_{e^{i\omega_0T_0}} = 0 \;\Rightarrow\; D_kA = G_k(A, \bar A, T_1),

(:math:`\Lambda = F/[2(\omega_0^2 - \Omega^2)]` for a hard forcing :math:`F\cos\Omega t`
of order :math:`\varepsilon^0`).  Products of exponentials are expanded and the secular
terms collected as the coefficient of :math:`e^{i\omega_0T_0}`; at second order
:math:`D_1^2 A` is eliminated with the first-order condition.  The two conditions are
*reconstituted* (Rahman & Burton 1989) into one equation in real time,

.. math:: \frac{dA}{dt} = \varepsilon G_1 + \varepsilon^2 G_2,

and with :math:`A = \tfrac12 a e^{i\beta}` split into amplitude and phase:
:math:`\dot a + i a\dot\beta = 2e^{-i\beta}\,dA/dt`, so that
:math:`u = a\cos(\omega_0 t + \beta) + O(\varepsilon)`.

Resonances (detuning :math:`\sigma`, entering at order :math:`\varepsilon^d`,
``d = detuning_order``) and the autonomous phase :math:`\gamma`:

* ``"primary"``: :math:`\Omega = \omega_0 + \varepsilon\sigma`,
  :math:`\gamma = \varepsilon\sigma t - \beta`, :math:`u = a\cos(\Omega t - \gamma)`;
* ``"superharmonic"``: :math:`n\Omega = \omega_0 + \varepsilon\sigma`,
  :math:`\gamma = \varepsilon\sigma t - \beta`,
  :math:`u = a\cos(n\Omega t - \gamma) + 2\Lambda\cos\Omega t`;
* ``"subharmonic"``: :math:`\Omega = n\omega_0 + \varepsilon\sigma`,
  :math:`\gamma = \varepsilon\sigma t - n\beta`,
  :math:`u = a\cos[(\Omega t - \gamma)/n] + 2\Lambda\cos\Omega t`;
* ``"parametric"``: :math:`\Omega = 2\omega_0 + \varepsilon\sigma`,
  :math:`\gamma = \varepsilon\sigma t - 2\beta`, :math:`u = a\cos[(\Omega t - \gamma)/2]`.

(n = ``ratio``, default 3.)  In general :math:`p_\Omega\Omega = p_\omega\omega_0 +
\varepsilon^d\sigma` and :math:`\gamma = \varepsilon^d\sigma t - p_\omega\beta`, so that
:math:`a\dot\gamma = \varepsilon^d\sigma a - p_\omega a\dot\beta`.  This is the notation of
Nayfeh & Mook (1979), ch. 4, with the damping written :math:`2\varepsilon\mu\dot u`.

The expansion itself is done by :class:`~nvlib.perturbation._modal.ModalScales`, written
for N coupled modes (each an amplitude on a monomial of the fast generators); this module
parses one oscillator into it and turns the result into amplitude and phase.  Two modes
with an internal resonance need an input description and a four-dimensional slow flow,
not a new expansion.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import sympy as sp

from . import _symbols as S
from ._algebra import NumericFunction, check_order, harmonics, real_imag, short, tidy, to_real
from ._modal import ModalScales
from .oscillator import _structure, check_oscillator, require_polynomial
from .slow_flow import SlowFlow
from ..results import Result

__all__ = ["multiple_scales", "MultipleScales", "RESONANCES"]

I = sp.I
#: Resonance cases of :func:`multiple_scales` (None: free or non-resonant).
RESONANCES = (None, "primary", "superharmonic", "subharmonic", "parametric")

A, Ab = sp.symbols("A Abar")
T1 = sp.Symbol("T_1", real=True)


def _resonance_ratio(resonance, ratio):
    """(p_Omega, p_omega) of the relation p_Omega Omega = p_omega omega0 + eps^d sigma."""
    if resonance in ("superharmonic", "subharmonic"):
        n = 3 if ratio is None else ratio
        if not isinstance(n, int) or isinstance(n, bool) or n < 2:
            raise ValueError(f"`ratio` must be an integer >= 2 for resonance={resonance!r}, "
                             f"got {ratio!r}.")
        return (n, 1) if resonance == "superharmonic" else (1, n)
    if ratio is not None:
        raise ValueError(f"`ratio` applies only to the superharmonic and subharmonic "
                         f"resonances, got ratio={ratio!r} with resonance={resonance!r}.")
    return {None: (1, 1), "primary": (1, 1), "parametric": (1, 2)}[resonance]


class _ModulationResult(Result):
    """What the multiple-scales and averaging results share: the slow flow's modulation
    equations, display and plot, the numeric free frequency, and its conversion to the
    initial displacement (fields ``slow_flow``, ``frequency``, ``oscillator``, ``order``,
    ``corrections``)."""

    @property
    def modulation(self):
        r"""The modulation equations ``(Eq(a', ...), Eq(a*phase', ...))``."""
        return self.slow_flow.modulation

    def _repr_latex_(self):
        return self.slow_flow._repr_latex_()

    @cached_property
    def frequency_numeric(self):
        """``omega(a, **params)`` of the free oscillation (None if forced)."""
        if self.frequency is None:
            return None
        return NumericFunction(self.frequency, (S.a,), name="omega",
                               known=self.oscillator.parameters)

    def _frequency_at_turning_point(self):
        """omega in terms of u(0) = a + eps u_1(a, 0) + ... (the phase-0 turning point)."""
        theta0 = {S.t: 0, S.beta: 0}
        peak = sp.expand(sum(S.eps**k * c.subs(theta0) for k, c in enumerate(self.corrections)))
        return _reexpand(self.frequency, peak, self.order)

    def plot(self, ax=None, **kwargs):
        """Response curve (forced) or backbone (free); see :meth:`SlowFlow.plot`."""
        return self.slow_flow.plot(ax=ax, **kwargs)


@dataclass(frozen=True, repr=False)
class MultipleScales(_ModulationResult):
    r"""Result of :func:`multiple_scales`.

    Attributes
    ----------
    oscillator : Oscillator
    order : int
    resonance : str or None
    ratio : (int, int)
        :math:`(p_\Omega, p_\omega)` of :math:`p_\Omega\Omega = p_\omega\omega_0 +
        \varepsilon^d\sigma`.
    detuning : sympy.Symbol or None
        :math:`\sigma` (None when free or non-resonant).
    detuning_order : int
    complex_modulation : tuple of sympy.Expr
        :math:`G_1, G_2` of :math:`D_kA = G_k(A, \bar A, T_1)`; the forcing's slow phase
        appears as :math:`e^{i\sigma T_1/p_\Omega}`.
    a_dot, phase_dot : sympy.Expr
        Reconstituted :math:`\dot a` and :math:`\dot\beta` (free) or :math:`\dot\gamma`
        (resonant) in real time, as functions of a and the phase.
    phase : sympy.Symbol
        ``beta`` or ``gamma``.
    frequency : sympy.Expr or None
        Free oscillation: :math:`\omega(a) = \omega_0 + \dot\beta` (a = amplitude of the
        first harmonic).
    corrections : tuple of sympy.Expr
        :math:`u_0, u_1` in real form (functions of t, a and the phase).
    solution : sympy.Expr
        :math:`u_0` (order 1) or :math:`u_0 + \varepsilon u_1` (order 2).
    definitions : dict
        Abbreviations used, e.g. ``{Lambda: f/(2*(omega0**2 - Omega**2))}`` with the
        exactly resonant Omega (Nayfeh & Mook use the actual Omega; the difference is of
        higher order).
    slow_flow : SlowFlow
        Steady states, frequency response, stability, jump points and plots.
    """

    oscillator: object
    order: int
    resonance: object
    ratio: tuple
    detuning: object
    detuning_order: int
    complex_modulation: tuple
    a_dot: sp.Expr
    phase_dot: sp.Expr
    phase: sp.Symbol
    frequency: object
    corrections: tuple
    solution: sp.Expr
    definitions: dict = field(hash=False)
    slow_flow: SlowFlow = field(hash=False)

    def __repr__(self):
        res = self.resonance or ("non-resonant" if self.oscillator.forcing else "free")
        return (f"MultipleScales({self.oscillator.name}, order {self.order}, {res}: "
                f"a' = {short(self.a_dot)}, {self.phase}' = {short(self.phase_dot)})")

    def frequency_initial_amplitude(self):
        r"""Free frequency as a function of the *initial* displacement u(0) = a, u'(0) = 0.

        ``frequency`` uses the first-harmonic amplitude; Lindstedt--Poincaré uses the
        peak displacement.  With the reconstituted solution,
        :math:`u(\theta = 0) = a + \varepsilon u_1|_{\theta=0}`; inverting and expanding to
        :math:`O(\varepsilon^{\text{order}})` turns
        :math:`\omega_0 + \tfrac38\varepsilon a^2 - \tfrac{15}{256}\varepsilon^2a^4` into
        the LP result :math:`\ldots - \tfrac{21}{256}\varepsilon^2a^4` (unit Duffing).
        """
        if self.frequency is None:
            raise ValueError("frequency_initial_amplitude applies to free oscillations "
                             "(resonance=None, no forcing).")
        return self._frequency_at_turning_point()


def _reexpand(freq, peak, order):
    """omega(a) with a expressed through the peak P(a) = a + eps c1(a) + ..., to O(eps^order)."""
    Ap = sp.Dummy("A_p", positive=True)
    a_of = Ap
    for _ in range(order):
        a_of = sp.expand(Ap - (peak.subs(S.a, a_of) - a_of))
        a_of = sp.series(a_of, S.eps, 0, order + 1).removeO()
    out = sp.series(freq.subs(S.a, a_of), S.eps, 0, order + 1).removeO()
    return sp.expand(out.subs(Ap, S.a))


def multiple_scales(oscillator, order=1, resonance=None, *, ratio=None, sigma=None,
                    detuning_order=1):
    r"""Modulation equations, steady states and stability by the method of multiple scales.

    Parameters
    ----------
    oscillator : Oscillator
        Polynomial nonlinearity; damping, external (soft or hard) and parametric forcing.
    order : {1, 2}
        First order, or second order with reconstitution (Rahman & Burton 1989).
    resonance : {None, "primary", "superharmonic", "subharmonic", "parametric"}
        The frequency relation (see the module docstring); None for free vibration or a
        non-resonant forcing.
    ratio : int, optional
        n of the superharmonic (n Omega ~ omega0) or subharmonic (Omega ~ n omega0)
        resonance; default 3 (cubic nonlinearity; 2 for a quadratic one).
    sigma : sympy.Symbol, optional
        Detuning symbol (default ``sigma``).
    detuning_order : {1, 2}
        Power of epsilon multiplying sigma (2 when damping and forcing are ordered at
        eps**2 for a second-order analysis).

    Returns
    -------
    MultipleScales

    Raises
    ------
    ValueError
        For an order other than 1 or 2, an unknown resonance, a resonance the forcing
        cannot produce at this order (no forcing, the wrong kind, soft forcing for a
        superharmonic resonance, hard forcing at primary resonance), a non-polynomial
        nonlinearity, or a small divisor left by a non-resonant analysis.

    Notes
    -----
    Nayfeh & Mook (1979), secs. 4.1.1-4.1.4 and 5.2 (notation above), Nayfeh (1981),
    ch. 6; Rahman & Burton (1989), J. Sound Vib. 133, 369-379; lectures 14, 15, 22, 35,
    36 and 39.  Primary resonance of
    :math:`\ddot u + 2\varepsilon\mu\dot u + \omega_0^2u + \varepsilon\alpha u^3 =
    \varepsilon f\cos\Omega t`:
    :math:`\dot a = \varepsilon[-\mu a + \tfrac{f}{2\omega_0}\sin\gamma]`,
    :math:`a\dot\gamma = \varepsilon[\sigma a - \tfrac{3\alpha}{8\omega_0}a^3 +
    \tfrac{f}{2\omega_0}\cos\gamma]`, peak :math:`a_{max} = f/(2\mu\omega_0)`.

    Examples
    --------
    >>> import sympy as sp
    >>> from nvlib.perturbation import Oscillator, multiple_scales
    >>> mu, f = sp.symbols("mu f", positive=True)
    >>> ms = multiple_scales(Oscillator.duffing(mu=mu, f=f), resonance="primary")
    >>> ms.slow_flow.peak_amplitude
    f/(2*mu*omega0)
    """
    check_oscillator(oscillator)
    order = check_order(order, (1, 2), "multiple_scales")
    if resonance not in RESONANCES:
        raise ValueError(f"`resonance` must be one of {RESONANCES}, got {resonance!r}.")
    ratios = _resonance_ratio(resonance, ratio)
    if sigma is None:
        sigma = S.sigma
    if not isinstance(sigma, sp.Symbol):
        raise ValueError(f"`sigma` must be a sympy Symbol, got {sigma!r}.")
    if detuning_order not in (1, 2) or detuning_order > order:
        raise ValueError(f"`detuning_order` must be 1 or 2 and at most `order` = {order}, "
                         f"got {detuning_order!r}.")
    require_polynomial(oscillator, "multiple_scales")
    _check_forcing(oscillator, resonance)
    return _mms(oscillator, order, resonance, ratios, sigma, detuning_order)


def _check_forcing(osc, resonance):
    forcing = osc.forcing
    if resonance is None:
        return
    if not forcing:
        raise ValueError(f"`resonance`={resonance!r} needs a forcing, but the oscillator is "
                         "autonomous; use resonance=None for free vibration.")
    kinds = {f.kind for f in forcing}
    if resonance == "parametric":
        if "parametric" not in kinds:
            raise ValueError("`resonance`='parametric' needs a parametric term (u*cos(Omega t),"
                             f" a stiffness modulation); the forcing is {sorted(kinds)}.")
        return
    if "external" not in kinds:
        raise ValueError(f"`resonance`={resonance!r} needs an external forcing (free of u); "
                         f"the forcing is {sorted(kinds)}: use resonance='parametric'.")
    hard = any(f.order == 0 for f in forcing)
    if resonance == "primary" and hard:
        raise ValueError("`resonance`='primary' needs a soft forcing (of order eps or "
                         "higher): a hard forcing at Omega ~ omega0 makes the zeroth-order "
                         "solution unbounded (Eq. 1.3.8 is the ordering for primary "
                         "resonance).")


class _Derivation:
    """One multiple-scales derivation (internal)."""

    def __init__(self, osc, order, resonance, ratios, sigma, d):
        self.osc, self.order, self.resonance = osc, order, resonance
        self.pO, self.pw = ratios
        self.sigma, self.d = sigma, d
        st = _structure(osc)
        self.W = st["w0"]
        self.w0 = osc.omega0
        self.forced = self.W is not None
        self.resonant = resonance is not None
        self.B, self.P, self.C = S._B, S._P, S._C
        self.nu = self.w0 / self.pO
        self.definitions = {}
        self.pterms = self._map_terms(st["pterms"])

    # -- time dependence -----------------------------------------------------------------
    def _x_image(self):
        if self.resonant:
            return self.B**self.pw * self.P
        return self.C

    def _map_terms(self, pterms):
        X = S._X
        img = self._x_image() if self.forced else None
        repl = {}
        if self.resonant and isinstance(self.W, sp.Symbol):
            repl[self.W] = (self.pw * self.w0 + S.eps**self.d * self.sigma) / self.pO
        elif self.resonant and any(c.has(*self.W.free_symbols) for c in pterms.values()
                                   if self.W.free_symbols):
            raise ValueError("`oscillator`: the forcing frequency appears in the coefficients "
                             "and is not a single symbol; write it as one symbol (Omega).")
        out = {}
        for key, c in pterms.items():
            if img is not None:
                c = c.xreplace({X: img})
            if repl:
                c = c.xreplace(repl)
            out[key] = sp.expand(c)
        return out

    def fast_frequency(self, key):
        j = key[0]
        lam = j * self.nu
        if self.forced and not self.resonant:
            lam += key[1] * self.W
        return lam

    def gens(self):
        return (self.B, self.C) if (self.forced and not self.resonant) else (self.B,)

    def secular_key(self):
        return (self.pO, 0) if len(self.gens()) == 2 else (self.pO,)

    # -- zeroth order ----------------------------------------------------------------------
    def u0(self):
        """A e^{i omega0 T0} + cc plus the particular response to a hard forcing."""
        hom = A * self.B**self.pO + Ab * self.B**(-self.pO)
        F0 = self.pterms.get((0, 0), sp.S.Zero)
        F0 = sp.expand(F0.subs(S.eps, 0)) if F0.has(S.eps) else F0
        if F0 == 0:
            return hom
        parts = harmonics(F0, self.gens())
        simple = False
        slow = self.P if self.resonant else sp.S.One
        key_p, key_m = ((self.pw,), (-self.pw,)) if self.resonant else ((0, 1), (0, -1))
        if set(parts) == {key_p, key_m}:
            cp = sp.expand(parts[key_p] / slow)
            cm = sp.expand(parts[key_m] * slow)
            simple = not cp.has(self.P) and sp.expand(cp - cm) == 0
        part = sp.S.Zero
        for key, c in parts.items():
            den = sp.simplify(self.w0**2 - self.fast_frequency(key)**2)
            if den == 0:
                raise ValueError("`oscillator`: the hard forcing is exactly resonant with "
                                 "omega0; order it as a soft forcing (eps*f*cos Omega t).")
            gen = sp.Mul(*[g**e for g, e in zip(self.gens(), key)])
            if simple:
                self.definitions[S.Lambda] = sp.factor(cp / den)
                part += S.Lambda * gen * (slow if key == key_p else 1 / slow)
            else:
                part += sp.expand(c / den) * gen
        return sp.expand(hom + part)

    # -- the expansion (the N-mode engine with one mode) ---------------------------------
    def run(self):
        u0 = self.u0()
        hom = A * self.B**self.pO + Ab * self.B**(-self.pO)
        key = self.secular_key()
        gens = self.gens()
        freqs = (self.nu, self.W) if len(gens) == 2 else (self.nu,)
        slow = {}
        if self.resonant and self.forced:
            slow[self.P] = {self.d: I * self.sigma / self.pO * self.P}
        eng = ModalScales([self.pterms], gens, freqs, [(A, Ab, key, self.w0)], slow,
                          self.order, particular0=[sp.expand(u0 - hom)]).run()
        self.us = eng.us[0]
        self.G = {k: eng.G[(0, k)] for k in range(1, self.order + 1)}
        return self

    # -- results ---------------------------------------------------------------------------
    def polar(self):
        """(a_dot, a*beta_dot) in real time, functions of a and the autonomous phase."""
        Z, Wg = S._Z, S._W
        dA = sum(S.eps**k * g for k, g in self.G.items())
        e = sp.expand(2 * dA.xreplace({A: S.a * Z / 2, Ab: S.a / (2 * Z), self.P: Wg}) / Z)
        adot, abdot = sp.S.Zero, sp.S.Zero
        for (j, k), c in harmonics(e, (Z, Wg)).items():
            if j * self.pO + k * self.pw != 0 or (not self.resonant and (j or k)):
                raise RuntimeError(f"internal: non-resonant slow term {c} Z^{j} W^{k}")
            n = sp.Rational(k, self.pO)
            re_, im_ = real_imag(c)
            cg, sg = sp.cos(n * S.gamma), sp.sin(n * S.gamma)
            adot += re_ * cg - im_ * sg
            abdot += im_ * cg + re_ * sg
        return sp.expand(adot), sp.expand(abdot)

    def real_solution(self, expr):
        if self.resonant:
            GO, Gg = sp.Symbol("_GO"), sp.Symbol("_Gg")
            sub = {A: S.a / 2 * GO**self.pO * Gg, Ab: S.a / 2 * GO**(-self.pO) / Gg,
                   self.B: 1, self.P: GO**self.pw}
            e = sp.expand(expr.xreplace(sub))
            W = self.W
            return to_real(e, (GO, Gg), (W * S.t / self.pw, -S.gamma / self.pw), tidy=tidy)
        Z = S._Z
        sub = {A: S.a / 2 * Z, Ab: S.a / (2 * Z), self.B: 1}
        e = sp.expand(expr.xreplace(sub))
        if self.forced:
            return to_real(e, (Z, self.C), (self.w0 * S.t + S.beta, self.W * S.t), tidy=tidy)
        return to_real(e, (Z,), (self.w0 * S.t + S.beta,), tidy=tidy)

    def display_G(self, g):
        e = g
        if self.resonant and self.forced:
            e = e.xreplace({self.P: sp.exp(I * self.sigma * T1 / self.pO)})
        return sp.collect(sp.expand(e), [A, Ab], func=tidy)


@lru_cache(maxsize=64)
def _mms(osc, order, resonance, ratios, sigma, d):
    der = _Derivation(osc, order, resonance, ratios, sigma, d).run()
    if der.resonant:
        if not any(g.has(der.P) for g in der.G.values()):
            raise ValueError(
                f"`resonance`={resonance!r} cannot be produced by this forcing at order "
                f"{order}: the forcing does not enter the secular terms. A superharmonic or "
                "subharmonic resonance needs a hard forcing (eps**0, forcing_order=0) and a "
                "nonlinearity of the matching degree; a parametric one a u*cos(Omega t) term.")
    adot, abdot = der.polar()
    if der.resonant:
        phase = S.gamma
        a_gdot = sp.expand(S.eps**d * sigma * S.a - der.pw * abdot)
    else:
        phase = S.beta
        a_gdot = abdot
    a_dot = sp.collect(adot, [S.eps], func=sp.expand)
    phase_dot = sp.collect(sp.expand(a_gdot / S.a), [S.eps], func=sp.expand)
    frequency = None
    if not der.forced:
        if phase_dot.has(S.beta):
            raise RuntimeError("internal: free phase equation depends on beta")
        frequency = sp.expand(osc.omega0 + phase_dot)
    corrections = tuple(der.real_solution(x) for x in der.us[:2])
    solution = corrections[0] if order == 1 else corrections[0] + S.eps * corrections[1]
    slow = SlowFlow(a_dot=a_dot, phase_dot=phase_dot, phase=phase, parameters=osc.parameters,
                    sigma=sigma if der.resonant else None, ratio=ratios, detuning_order=d,
                    omega0=osc.omega0, forcing_frequency=der.W,
                    definitions=tuple(der.definitions.items()),
                    label=f"multiple scales, order {order}")
    complex_mod = tuple(der.display_G(der.G[k]) for k in sorted(der.G))
    return MultipleScales(oscillator=osc, order=order, resonance=resonance, ratio=ratios,
                          detuning=sigma if der.resonant else None, detuning_order=d,
                          complex_modulation=complex_mod, a_dot=a_dot, phase_dot=phase_dot,
                          phase=phase, frequency=frequency, corrections=corrections,
                          solution=solution, definitions=dict(der.definitions),
                          slow_flow=slow)
