r"""Two modes in 1:3 internal resonance, mode 1 in primary resonance (lecture 6.12).

The public front end of the N-mode multiple-scales engine (:mod:`._modal`).  The modal
equations (those of :class:`nvlib.ReducedModel`)

.. math::

    \ddot q_i + \omega_i^2 q_i + \sum_{jkl}\Gamma_{ijkl}\,q_jq_kq_l
    + \sum_{jkl}\Lambda_{ijkl}\,q_j(q_k\ddot q_l + \dot q_k\dot q_l)
    = -2\mu_i\dot q_i + f_i\cos\Omega t, \qquad i = 1, 2,

with :math:`\omega_2 = 3\omega_1 + \sigma_2` and :math:`\Omega = \omega_1 + \sigma`, are
ordered with one bookkeeping :math:`\varepsilon` on the cubic terms, the damping rates
:math:`\mu_i = \zeta_i\omega_i`, the forcing and the detunings (first order; inside the
inertia term :math:`\ddot q_l \to -\omega_l^2 q_l`).  The engine puts mode 2 on the third
power of mode 1's phase generator, so that the secular terms of both equations are
coefficients of one monomial, and returns :math:`D_1A_i`.  Written for the amplitudes
rotating with the forcing, :math:`A_1 = \tilde A_1 e^{i\sigma t}`,
:math:`A_2 = \tilde A_2 e^{3i\sigma t}` (:math:`q_1 \approx \tilde A_1e^{i\Omega t} + cc`,
:math:`q_2 \approx \tilde A_2 e^{3i\Omega t} + cc`), the slow flow is autonomous:

.. math::

    \tilde A_1' &= -(\mu_1 + i\sigma)\tilde A_1 + \frac{i}{2\omega_1}\Big[
        c_{11}\tilde A_1^2\bar{\tilde A}_1 + c_{12}\tilde A_1\tilde A_2\bar{\tilde A}_2
        + c_{13}\bar{\tilde A}_1^2\tilde A_2\Big] - \frac{i f_1}{4\omega_1},\\
    \tilde A_2' &= -(\mu_2 + 3i\sigma - i\sigma_2)\tilde A_2 + \frac{i}{6\omega_1}\Big[
        c_{22}\tilde A_2^2\bar{\tilde A}_2 + c_{21}\tilde A_2\tilde A_1\bar{\tilde A}_1
        + c_{23}\tilde A_1^3\Big]

(Nayfeh & Mook 1979, sec. 6.5; Nayfeh 2000, ch. 5).  With
:math:`\tilde A_i = (x_i + i y_i)/2` the amplitudes are :math:`a_i = \sqrt{x_i^2 + y_i^2}`.
The terms :math:`c_{13}` and :math:`c_{23}` exist only because :math:`\omega_2 \approx
3\omega_1`: they exchange energy between the modes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
import sympy as sp

from .._validation import check_array, check_iterations, check_real
from ..results import Result, ResultList
from ..systems import Param, System
from ._modal import ModalScales
from ._symbols import eps

__all__ = ["internal_resonance", "InternalResonance", "InternalResonanceResponse",
           "EnergyExchange", "SimulationCheck", "harmonic_amplitude", "SLOW_FLOW_PARAMS"]

I = sp.I
#: Parameters of the slow-flow system (:meth:`InternalResonance.system`).
SLOW_FLOW_PARAMS = ("sigma", "sigma2", "mu1", "mu2", "f1")

_U = sp.symbols("u1 u2", real=True)
_V = sp.symbols("v1 v2", real=True)
#: cubic monomials of the first-order equations: u_j u_k u_l and u_j v_k v_l
_MONOMIALS = [(3, 0, 0, 0), (2, 1, 0, 0), (1, 2, 0, 0), (0, 3, 0, 0),
              (1, 0, 2, 0), (1, 0, 1, 1), (1, 0, 0, 2), (0, 1, 2, 0), (0, 1, 1, 1), (0, 1, 0, 2)]
_AMPS = sp.symbols("A1 A1bar A2 A2bar")


def _mono(e):
    return sp.Mul(*[s**k for s, k in zip(_U + _V, e)])


@lru_cache(maxsize=1)
def _derivation():
    """Secular conditions of the generic problem (symbolic coefficients), cached."""
    w1, sig, sig2 = sp.symbols("omega1 sigma sigma2", real=True)
    mu = sp.symbols("mu1 mu2", real=True)
    f1 = sp.Symbol("f1", real=True)
    c = [[sp.Symbol(f"c{i + 1}_{k}") for k in range(len(_MONOMIALS))] for i in range(2)]
    B, S = sp.symbols("B S")          # e^{i omega1 T0}, e^{i sigma T1}
    A1, Ab1, A2, Ab2 = _AMPS
    u1, u2 = _U
    v1, v2 = _V
    F = []
    for i in range(2):
        Fi = -eps * sum(ck * _mono(e) for ck, e in zip(c[i], _MONOMIALS)) \
            - 2 * eps * mu[i] * (v1, v2)[i]
        if i == 0:
            Fi += eps * f1 * (B * S + 1 / (B * S)) / 2
        else:
            Fi += -(6 * eps * w1 * sig2 + eps**2 * sig2**2) * u2
        F.append(sp.expand(Fi))

    def pterms(expr):
        out = {}
        for term in sp.Add.make_args(expr):
            powers = term.as_powers_dict()
            key = tuple(int(powers.get(x, 0)) for x in _U + _V)
            out[key] = out.get(key, sp.S.Zero) + term / _mono(key)
        return out

    eng = ModalScales([pterms(F[0]), pterms(F[1])], (B,), (w1,),
                      [(A1, Ab1, (1,), w1), (A2, Ab2, (3,), 3 * w1)],
                      {S: {1: I * sig * S}}, 1).run(last_particular=False)
    At = sp.symbols("At1 At1bar At2 At2bar")
    sub = {A1: At[0] * S, Ab1: At[1] / S, A2: At[2] * S**3, Ab2: At[3] / S**3}
    G1 = sp.expand(eng.G[(0, 1)].xreplace(sub) / S - I * sig * At[0])
    G2 = sp.expand(eng.G[(1, 1)].xreplace(sub) / S**3 - 3 * I * sig * At[2])
    if G1.has(S) or G2.has(S):
        raise RuntimeError("internal: the slow flow is not autonomous")
    params = (sig, sig2, mu[0], mu[1], f1)
    out = []
    for G in (G1, G2):
        poly = sp.Poly(G, *At)
        rows = []
        for monom, coef in poly.terms():
            const = coef.subs({p: 0 for p in params})
            lin = [sp.diff(coef, p) for p in params]
            if any(sp.diff(l, p) != 0 for l in lin for p in params):
                raise RuntimeError("internal: a slow-flow coefficient is not linear in the "
                                   "parameters")
            rows.append((monom, sp.lambdify([w1] + c[0] + c[1], [const] + lin, "numpy")))
        out.append(rows)
    return {"G": (eng.G[(0, 1)], eng.G[(1, 1)]), "autonomous": (G1, G2), "numeric": out,
            "symbols": {"omega1": w1, "c": c, "params": params, "At": At}}


def _polynomial_coefficients(omega, cubic, inertia):
    """c_{i,e} of F_i = -sum_e c_{i,e} u^e v^e (inertia with q_l'' -> -omega_l^2 q_l)."""
    out = np.zeros((2, len(_MONOMIALS)))
    index = {e: k for k, e in enumerate(_MONOMIALS)}
    for i in range(2):
        for j in range(2):
            for k in range(2):
                for l in range(2):
                    e = [0, 0, 0, 0]
                    for m in (j, k, l):
                        e[m] += 1
                    out[i, index[tuple(e)]] += cubic[i, j, k, l]
                    out[i, index[tuple(e)]] -= inertia[i, j, k, l] * omega[l] ** 2
                    e = [0, 0, 0, 0]
                    e[j] += 1
                    e[2 + k] += 1
                    e[2 + l] += 1
                    out[i, index[tuple(e)]] += inertia[i, j, k, l]
    return out


class _SlowFlowRule:
    """Picklable rule of the Cartesian slow flow (x1, y1, x2, y2)."""

    def __init__(self, tables):
        # tables[i]: list of (monomial exponents (4,), const, lin (5,)) for equation i
        self.tables = tables
        self._cache = (None, None)

    def _coefficients(self, pv):
        key, val = self._cache
        if key == pv:
            return val
        val = [[(m, const + sum(l * v for l, v in zip(lin, pv))) for m, const, lin in rows]
               for rows in self.tables]
        self._cache = (pv, val)
        return val

    _KEYS = (((1, 0, 0, 0), (2, 1, 0, 0), (1, 0, 1, 1), (0, 2, 1, 0), (0, 0, 0, 0)),
             ((0, 0, 1, 0), (1, 1, 1, 0), (0, 0, 2, 1), (3, 0, 0, 0)))

    def _explicit(self, pv):
        """The nine coefficients of the structured slow flow, or None."""
        key, val = getattr(self, "_xcache", (None, None))
        if key == pv:
            return val
        rows = self._coefficients(pv)
        val = []
        for i, keys in enumerate(self._KEYS):
            table = dict(rows[i])
            if set(table) - set(keys):
                val = None
                break
            val += [complex(table.get(m, 0.0)) for m in keys]
        self._xcache = (pv, val)
        return val

    def __call__(self, t, x, p):
        x1, y1, x2, y2 = x
        pv = (p.sigma, p.sigma2, p.mu1, p.mu2, p.f1)
        if type(x1) is float or isinstance(x1, np.floating):
            if all(type(v) is float for v in pv):
                k = self._explicit(pv)
                if k is not None:           # the structure of the module docstring
                    a1, a2 = 0.5 * complex(x1, y1), 0.5 * complex(x2, y2)
                    b1, b2 = a1.conjugate(), a2.conjugate()
                    n1, n2 = a1 * b1, a2 * b2
                    d1 = a1 * (k[0] + k[1] * n1 + k[2] * n2) + k[3] * b1 * b1 * a2 + k[4]
                    d2 = a2 * (k[5] + k[6] * n1 + k[7] * n2) + k[8] * a1 * a1 * a1
                    return (2 * d1.real, 2 * d1.imag, 2 * d2.real, 2 * d2.imag)
                A = (0.5 * complex(x1, y1), 0.5 * complex(x1, -y1),
                     0.5 * complex(x2, y2), 0.5 * complex(x2, -y2))
                out = []
                for rows in self._coefficients(pv):
                    d = 0j
                    for m, coef in rows:
                        d += coef * A[0] ** m[0] * A[1] ** m[1] * A[2] ** m[2] * A[3] ** m[3]
                    out.append(2 * d)
                return (out[0].real, out[0].imag, out[1].real, out[1].imag)
        A = (0.5 * (x1 + 1j * y1), 0.5 * (x1 - 1j * y1), 0.5 * (x2 + 1j * y2),
             0.5 * (x2 - 1j * y2))
        out = []
        for rows in self.tables:
            d = 0.0 * A[0]
            for m, const, lin in rows:
                coef = const + sum(l * v for l, v in zip(lin, pv))
                term = coef
                for Ak, n in zip(A, m):
                    if n:
                        term = term * Ak**n
                d = d + term
            out.append(2 * d)                    # x + i y = 2 A
        return (out[0].real, out[0].imag, out[1].real, out[1].imag)


@dataclass(frozen=True, repr=False)
class EnergyExchange(Result):
    """Free oscillation of the slow flow started in one mode; see
    :meth:`InternalResonance.energy_exchange`.

    Attributes
    ----------
    t : ndarray
        Times (same units as 1/omega1).
    amplitudes : ndarray, shape (2, n_points)
        a1(t), a2(t).
    energy_fraction : ndarray, shape (2, n_points)
        omega_i^2 a_i^2 / sum_j omega_j^2 a_j^2 (the linear energy share of each mode).
    period : float
        Period of the exchange (time between successive maxima of mode 2's share); nan
        if fewer than two maxima were found.
    max_transfer : float
        Largest share of the energy reached by the mode that was not excited at t = 0.
    """

    t: np.ndarray
    amplitudes: np.ndarray
    energy_fraction: np.ndarray
    period: float
    max_transfer: float

    def __repr__(self):
        return (f"EnergyExchange(period={self.period:.6g}, "
                f"max_transfer={self.max_transfer:.4f})")

    def plot(self, ax=None):
        """Energy share of each mode against time; returns the lines."""
        from ..plotting import get_ax
        ax = get_ax(ax)
        lines = []
        for i, e in enumerate(self.energy_fraction):
            lines += ax.plot(self.t, e, label=f"mode {i + 1}")
        ax.set_xlabel("t")
        ax.set_ylabel("energy share")
        ax.legend(fontsize="small")
        return lines


@dataclass(frozen=True, repr=False)
class InternalResonanceResponse(Result):
    """Frequency response of both modes: ``mode1`` and ``mode2`` are the same
    continuation :class:`nvlib.Branch` of the slow flow's fixed points, with ``amplitude``
    a1 and a2 (folds and Hopf points as ``special_points``), against the forcing
    frequency Omega = omega1 + sigma (``param`` "Omega")."""

    mode1: object
    mode2: object
    omega1: float

    @property
    def success(self):
        return bool(self.mode1.success)

    @property
    def status(self):
        return self.mode1.status

    @property
    def message(self):
        return self.mode1.message

    def __repr__(self):
        folds = [f"{sp.value:.5g}" for sp in self.mode1.special("fold")]
        return (f"InternalResonanceResponse({self.mode1.n_points} points, "
                f"Omega in [{self.mode1.values.min():.5g}, {self.mode1.values.max():.5g}], "
                f"folds at Omega = [{', '.join(folds)}])")

    def curves(self):
        """The two response curves as a :class:`nvlib.ResultList`."""
        return ResultList([self.mode1, self.mode2])

    def plot(self, ax=None):
        """a1 and a2 against Omega (stable solid, unstable dashed); returns the artists."""
        from ..plotting import get_ax
        ax = get_ax(ax)
        art = self.mode1.plot(ax=ax, label="mode 1: a₁", annotate=False)
        art += self.mode2.plot(ax=ax, label="mode 2: a₂", annotate=False)
        ax.set_xlabel("Ω")
        ax.set_ylabel("amplitude")
        ax.legend(fontsize="small")
        return art


@dataclass(frozen=True, repr=False)
class InternalResonance(Result):
    """First-order multiple-scales slow flow of two modes in 1:3 internal resonance with
    mode 1 in primary resonance; see :func:`internal_resonance` and the module docstring.

    Attributes
    ----------
    frequencies : ndarray
        (omega1, omega2).
    sigma2 : float
        Internal detuning omega2 - 3 omega1.
    mu : ndarray
        Damping rates mu_i = zeta_i omega_i.
    forcing : ndarray
        (f1, f2); f2 drives mode 2 off resonance and does not enter the first-order slow
        flow.
    coefficients : dict
        ``c11, c12, c13, c21, c22, c23`` of the module docstring (real numbers).
    modulation : tuple of sympy.Expr
        D1 A1 and D1 A2 of the engine with symbolic coefficients (display).
    """

    frequencies: np.ndarray
    sigma2: float
    mu: np.ndarray
    forcing: np.ndarray
    coefficients: dict
    modulation: tuple
    tables: tuple = field(repr=False)

    def __repr__(self):
        c = ", ".join(f"{k}={v:.5g}" for k, v in self.coefficients.items())
        return (f"InternalResonance(omega = [{self.frequencies[0]:.6g}, "
                f"{self.frequencies[1]:.6g}], sigma2 = {self.sigma2:.4g}, {c})")

    @property
    def omega1(self):
        return float(self.frequencies[0])

    @property
    def resonant(self):
        """True when the 1:3 coupling terms (c13, c23) are not both zero."""
        return bool(self.coefficients["c13"] or self.coefficients["c23"])

    # -- the slow flow as a system -----------------------------------------------------
    def system(self, sigma=0.0, **params):
        """The Cartesian slow flow as an autonomous :class:`nvlib.System`.

        States ``x1, y1, x2, y2`` (:math:`\\tilde A_i = (x_i + i y_i)/2`, amplitude
        :math:`a_i = \\sqrt{x_i^2 + y_i^2}`); parameters :data:`SLOW_FLOW_PARAMS`:
        ``sigma`` (forcing detuning Omega - omega1), ``sigma2`` (internal detuning),
        ``mu1``, ``mu2`` (damping rates >= 0) and ``f1``; defaults from this result.
        """
        values = {"sigma": sigma, "sigma2": self.sigma2, "mu1": float(self.mu[0]),
                  "mu2": float(self.mu[1]), "f1": float(self.forcing[0])}
        unknown = set(params) - set(values)
        if unknown:
            raise ValueError(f"Unknown slow-flow parameter(s) {sorted(unknown)}; "
                             f"parameters are {SLOW_FLOW_PARAMS}.")
        values.update(params)
        specs = [Param("sigma", 0.0, unit="rad/s", doc="forcing detuning Omega - omega1"),
                 Param("sigma2", 0.0, unit="rad/s", doc="internal detuning omega2 - 3 omega1"),
                 Param("mu1", 0.0, 0.0, unit="1/s", doc="damping rate of mode 1"),
                 Param("mu2", 0.0, 0.0, unit="1/s", doc="damping rate of mode 2"),
                 Param("f1", 0.0, unit="-", doc="modal force amplitude of mode 1")]
        return System(_SlowFlowRule(self.tables), ("x1", "y1", "x2", "y2"), values,
                      specs=specs, name="1:3 internal-resonance slow flow")

    @staticmethod
    def amplitudes(x):
        """(a1, a2) of slow-flow state(s) x = (x1, y1, x2, y2, ...)."""
        x = np.asarray(x, dtype=float)
        return np.array([np.hypot(x[0], x[1]), np.hypot(x[2], x[3])])

    def fixed_point(self, sigma, x0, **params):
        """A fixed point of the slow flow near ``x0`` (Newton), its eigenvalues and
        stability: returns ``(x, eigenvalues, stable)``.

        Raises
        ------
        ValueError
            When Newton's method does not converge from ``x0``.
        """
        from scipy.optimize import fsolve
        s = self.system(check_real("sigma", sigma), **params)
        x0 = s.check_state(x0, "x0")
        x, info, ier, msg = fsolve(lambda z: np.array(s.rule(0.0, z, s.p)), x0,
                                   full_output=True, xtol=1e-13)
        scale = max(float(np.max(np.abs(x))), 1e-12)
        if np.max(np.abs(s.rule(0.0, x, s.p))) > 1e-10 * max(scale, 1.0) or \
                not np.all(np.isfinite(x)):
            raise ValueError(f"No fixed point found from `x0` = {list(x0)} at sigma = "
                             f"{sigma:g}: {msg}")
        ev = np.linalg.eigvals(s.jacobian(0.0, x))
        return x, ev, bool(np.all(ev.real < 0))

    # -- frequency response ------------------------------------------------------------
    def frequency_response(self, sigma_range, *, ds=0.002, ds_max=0.004, max_steps=4000,
                           **params):
        """Fixed points of the slow flow against the forcing frequency, by continuation.

        Starts from the small-amplitude (linear) solution at ``sigma_range[0]`` and
        follows the branch with pseudo-arclength continuation (:func:`nvlib.
        continue_equilibria`) through its folds up to ``sigma_range[1]``; stability from
        the slow-flow Jacobian (Hopf points mark amplitude-modulated motions).

        Parameters
        ----------
        sigma_range : (float, float)
            Detuning window sigma = Omega - omega1, low < high.
        ds, ds_max, max_steps
            Continuation steps (arclength in (x, sigma)).
        **params
            Slow-flow parameters other than sigma (see :meth:`system`).

        Returns
        -------
        InternalResonanceResponse
        """
        from ..continuation import continue_equilibria
        lo, hi = (check_real("sigma_range", v) for v in
                  check_array("sigma_range", sigma_range, shape=(2,)))
        if not lo < hi:
            raise ValueError(f"`sigma_range` must be increasing, got {tuple(sigma_range)}.")
        ds = check_real("ds", ds, 0.0, low_open=True)
        ds_max = check_real("ds_max", ds_max, ds)
        max_steps = check_iterations(max_steps, "max_steps")
        s = self.system(lo, **params)
        w1, mu1, f1 = self.omega1, s.p.mu1, s.p.f1
        # linear response of mode 1: A1 = -i f1 / (4 w1 (mu1 + i sigma))
        A1 = -1j * f1 / (4 * w1 * (mu1 + 1j * lo))
        A2 = 1j * self.coefficients["c23"] / (6 * w1) * A1**3 / (
            s.p.mu2 + 1j * (3 * lo - s.p.sigma2))
        x0 = self.fixed_point(lo, [2 * A1.real, 2 * A1.imag, 2 * A2.real, 2 * A2.imag],
                              **params)[0]
        br = continue_equilibria(s, "sigma", x0, (lo, hi), ds=ds, ds_max=ds_max,
                                 max_steps=max_steps, direction=+1)
        a = self.amplitudes(br.u)
        shifted = [replace(p, lam=p.lam + w1) for p in br.special_points]
        base = replace(br, lam=br.lam + w1, param_name="Omega", special_points=shifted)
        return InternalResonanceResponse(mode1=replace(base, amplitude=a[0]),
                                         mode2=replace(base, amplitude=a[1]), omega1=w1)

    # -- free exchange --------------------------------------------------------------------
    def energy_exchange(self, a0, t_span, *, mode=1, seed_amplitude=0.0, n_points=2001,
                        **params):
        """Free, undamped slow flow started with amplitude ``a0`` in one mode.

        Parameters
        ----------
        a0 : float
            Initial amplitude (> 0) of the excited mode.
        t_span : float or (float, float)
            Duration.
        mode : {1, 2}
            The mode excited at t = 0.
        seed_amplitude : float
            Initial amplitude of the other mode (>= 0; mode 1 started alone drives mode 2
            through c23, mode 2 started alone needs a seed to let mode 1 grow).
        n_points : int
        **params
            Slow-flow parameters (default: no damping, no forcing).

        Returns
        -------
        EnergyExchange
        """
        from ..simulate import simulate
        a0 = check_real("a0", a0, 0.0, low_open=True)
        seed = check_real("seed_amplitude", seed_amplitude, 0.0)
        if isinstance(mode, (bool, np.bool_)) or mode not in (1, 2):
            raise ValueError(f"`mode` must be 1 or 2, got {mode!r}.")
        kw = {"mu1": 0.0, "mu2": 0.0, "f1": 0.0}
        kw.update(params)
        s = self.system(0.0, **kw)
        x0 = [a0, 0.0, seed, 0.0] if mode == 1 else [seed, 0.0, a0, 0.0]
        tr = simulate(s, x0, t_span, n_points=n_points, rtol=1e-10, atol=1e-12)
        a = self.amplitudes(tr.x)
        w = np.asarray(self.frequencies)[:, None]
        E = w**2 * a**2
        share = E / np.maximum(E.sum(axis=0), 1e-300)
        other = share[1 if mode == 1 else 0]
        period = _period_of(tr.t, other)
        return EnergyExchange(t=tr.t, amplitudes=a, energy_fraction=share, period=period,
                              max_transfer=float(other.max()))

    def confirm(self, system, sigma, x0, *, n_transient=20, n_record=10, rtol=1e-8,
                atol=1e-11):
        """Simulate the modal equations at Omega = omega1 + sigma from the slow-flow state
        and compare the amplitudes (q1 at Omega, q2 at 3 Omega); see :func:`_confirm`
        for the parameters.  Returns a :class:`SimulationCheck`.

        Examples
        --------
        >>> beam = nv.reduce_inextensible_cantilever(2, mass_ratio=8.0,
        ...                                          mass_position=0.1937965)  # doctest: +SKIP
        >>> ir = beam.internal_resonance(0.002, -0.001 * beam.participation)  # doctest: +SKIP
        >>> r = ir.frequency_response((-0.05, 0.05))                           # doctest: +SKIP
        >>> W = r.mode1.peak[0]                                                # doctest: +SKIP
        >>> ir.confirm(beam.to_system(0.002, -0.001 * beam.participation), W - ir.omega1,
        ...            r.mode1.state_at(W)[0]).relative_error < 0.05           # doctest: +SKIP
        """
        return _confirm(self, system, sigma, x0, n_transient=n_transient, n_record=n_record,
                        rtol=rtol, atol=atol)

    @staticmethod
    def initial_state(x, Omega):
        """(q1, q2, q1', q2') at t = 0 of the motion q1 = x1 cos Omega t - y1 sin Omega t,
        q2 = x2 cos 3 Omega t - y2 sin 3 Omega t given by a slow-flow state x."""
        return _initial_state(np.asarray(x, dtype=float), Omega)

    def duffing_limit(self):
        """(alpha_eff_1, alpha_eff_2): the single-mode cubic coefficients, i.e. mode i
        alone obeys the Duffing primary-resonance relation
        ``[mu^2 + (sigma - 3 alpha_eff a^2/(8 omega))^2] a^2 = (f/(2 omega))^2``."""
        return (self.coefficients["c11"] / 3, self.coefficients["c22"] / 3)

    def plot(self, ax=None):
        """The frequency response over sigma in [-0.1, 0.1] omega1; returns the artists."""
        w = self.omega1
        return self.frequency_response((-0.1 * w, 0.1 * w)).plot(ax=ax)


def _period_of(t, y):
    """Mean spacing of the interior maxima of a sampled signal (parabolic refinement)."""
    y = np.asarray(y)
    if y.size < 5 or np.ptp(y) < 1e-12:
        return float("nan")
    i = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])
                       & (y[1:-1] > y.min() + 0.5 * np.ptp(y))) + 1
    if i.size < 2:
        return float("nan")
    dt = t[1] - t[0]
    den = y[i - 1] - 2 * y[i] + y[i + 1]
    shift = np.where(den != 0, 0.5 * (y[i - 1] - y[i + 1]) / np.where(den != 0, den, 1), 0)
    tm = t[i] + shift * dt
    return float(np.mean(np.diff(tm)))


def internal_resonance(frequencies, cubic, inertia=None, *, damping=0.0, forcing=(0.0, 0.0)):
    r"""Slow flow of two modes with omega2 ~ 3 omega1, mode 1 forced near omega1.

    Parameters
    ----------
    frequencies : (float, float)
        omega1 > 0 and omega2, with 2.5 < omega2/omega1 < 3.5 (the internal detuning
        sigma2 = omega2 - 3 omega1 is part of the first-order ordering, so it must be
        small).
    cubic : array_like, shape (2, 2, 2, 2)
        Gamma_ijkl of the geometric cubic terms (``ReducedModel.cubic``).
    inertia : array_like, shape (2, 2, 2, 2), optional
        Lambda_ijkl of the inertia terms (``ReducedModel.inertia``); default none.
    damping : float or (float, float)
        Modal damping ratios zeta_i >= 0 (mu_i = zeta_i omega_i).
    forcing : (float, float)
        Modal force amplitudes f_i of f_i cos(Omega t).

    Returns
    -------
    InternalResonance

    Raises
    ------
    ValueError
        For frequencies out of the 1:3 window, malformed tensors, negative damping.

    Examples
    --------
    Two modes coupled only through the resonant terms u1^2 u2 and u1^3:

    >>> G = np.zeros((2, 2, 2, 2))
    >>> G[0, 0, 0, 1] = 1.0; G[1, 0, 0, 0] = 1.0
    >>> ir = internal_resonance((1.0, 3.0), G)
    >>> round(ir.coefficients["c13"], 6), round(ir.coefficients["c23"], 6)
    (-1.0, -1.0)
    """
    w = check_array("frequencies", frequencies, shape=(2,))
    if w[0] <= 0:
        raise ValueError(f"`frequencies`: omega1 must be > 0, got {w[0]:g}.")
    if not 2.5 < w[1] / w[0] < 3.5:
        raise ValueError(f"`frequencies`: omega2/omega1 = {w[1] / w[0]:.4g} is outside the "
                         "1:3 window (2.5, 3.5); this slow flow assumes omega2 ~ 3 omega1.")
    G = check_array("cubic", cubic, shape=(2, 2, 2, 2))
    L = np.zeros((2, 2, 2, 2)) if inertia is None else check_array(
        "inertia", inertia, shape=(2, 2, 2, 2))
    z = check_array("damping", damping, ndim=(0, 1))
    z = np.full(2, float(z)) if z.ndim == 0 else check_array("damping", damping, shape=(2,))
    if np.any(z < 0):
        raise ValueError(f"`damping` ratios must be >= 0, got {z.tolist()}.")
    f = check_array("forcing", forcing, shape=(2,))
    c = _polynomial_coefficients(w, G, L)
    d = _derivation()
    args = [w[0]] + list(c[0]) + list(c[1])
    tables = []
    for rows in d["numeric"]:
        tab = []
        for m, fn in rows:
            vals = [complex(v) for v in fn(*args)]
            tab.append((tuple(int(k) for k in m), vals[0], tuple(vals[1:])))
        tables.append(tuple(tab))
    coef = _named_coefficients(tables, w[0])
    return InternalResonance(frequencies=w, sigma2=float(w[1] - 3 * w[0]), mu=z * w,
                             forcing=f, coefficients=coef, modulation=d["G"],
                             tables=tuple(tables))


def _named_coefficients(tables, w1):
    """c11.. of the module docstring from the numeric tables."""
    def get(i, m):
        for mm, const, _ in tables[i]:
            if mm == m:
                return const
        return 0.0
    k1, k2 = 2 * w1 / 1j, 6 * w1 / 1j
    vals = {"c11": get(0, (2, 1, 0, 0)) * k1, "c12": get(0, (1, 0, 1, 1)) * k1,
            "c13": get(0, (0, 2, 1, 0)) * k1, "c22": get(1, (0, 0, 2, 1)) * k2,
            "c21": get(1, (1, 1, 1, 0)) * k2, "c23": get(1, (3, 0, 0, 0)) * k2}
    return {k: float(np.real_if_close(v).real) for k, v in vals.items()}


@dataclass(frozen=True, repr=False)
class SimulationCheck(Result):
    """Slow-flow amplitudes against a simulation of the modal equations; see
    :meth:`InternalResonance.confirm`.

    Attributes
    ----------
    Omega : float
        Forcing frequency.
    predicted, simulated : ndarray, shape (2,)
        (a1, a2): amplitude of q1 at Omega and of q2 at 3 Omega, from the slow flow and
        from a least-squares fit of the simulated steady state.
    trajectory : Trajectory
        The recorded part of the simulation.
    """

    Omega: float
    predicted: np.ndarray
    simulated: np.ndarray
    trajectory: object

    def __repr__(self):
        p = ", ".join(f"{v:.5g}" for v in self.predicted)
        s = ", ".join(f"{v:.5g}" for v in self.simulated)
        return f"SimulationCheck(Omega={self.Omega:.6g}, predicted=[{p}], simulated=[{s}])"

    @property
    def relative_error(self):
        """|simulated - predicted| / predicted for each mode."""
        return np.abs(self.simulated - self.predicted) / np.abs(self.predicted)

    def plot(self, ax=None):
        """The recorded q1(t), q2(t); returns the lines."""
        from ..plotting import get_ax
        ax = get_ax(ax)
        tr = self.trajectory
        lines = ax.plot(tr.t, tr.x[0], label="q₁") + ax.plot(tr.t, tr.x[1], label="q₂")
        ax.set_xlabel("t")
        ax.legend(fontsize="small")
        return lines


def harmonic_amplitude(t, x, frequency):
    """Amplitude sqrt(a^2 + b^2) of the least-squares fit x ~ c + a cos(w t) + b sin(w t).

    Parameters
    ----------
    t, x : array_like, shape (n,)
        Samples (a record of whole periods or many periods, so the other harmonics
        average out).
    frequency : float
        w in rad/s (> 0).
    """
    t = check_array("t", t, ndim=1)
    x = check_array("x", x, shape=t.shape)
    w = check_real("frequency", frequency, 0.0, low_open=True)
    X = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    c = np.linalg.lstsq(X, x, rcond=None)[0]
    return float(np.hypot(c[1], c[2]))


def _initial_state(x, Omega):
    x1, y1, x2, y2 = x
    return np.array([x1, x2, -Omega * y1, -3 * Omega * y2])


def _confirm(ir, system, sigma, x0, *, n_transient=20, n_record=10, rtol=1e-8,
             atol=1e-11):
    """Simulate the modal equations at Omega = omega1 + sigma from the slow-flow state.

    Parameters
    ----------
    system : System
        The two-mode equations, states (q1, q2, q1_dot, q2_dot) and a parameter
        ``Omega`` (e.g. ``ReducedModel.to_system``), with the same damping and forcing.
    sigma : float
        Detuning of the forcing.
    x0 : array_like, shape (4,)
        A fixed point (x1, y1, x2, y2) of the slow flow at sigma (e.g. from
        :meth:`InternalResonance.frequency_response` ``.mode1.state_at``); it sets the
        initial state q_i, q_i' of the simulation, so the transient is short.
    n_transient, n_record : int
        Forcing periods discarded and recorded.

    Returns
    -------
    SimulationCheck
    """
    from .._validation import check_int
    from ..simulate import simulate
    sigma = check_real("sigma", sigma)
    x_slow, _, _ = ir.fixed_point(sigma, x0)
    Om = ir.omega1 + sigma
    n_transient = check_int("n_transient", n_transient, 0)
    n_record = check_int("n_record", n_record, 1)
    s = system.with_params(Omega=Om)
    T = 2 * math.pi / Om
    tr = simulate(s, _initial_state(x_slow, Om), (0.0, (n_transient + n_record) * T),
                  t_eval=np.linspace(n_transient * T, (n_transient + n_record) * T,
                                     64 * n_record + 1), rtol=rtol, atol=atol)
    sim = np.array([harmonic_amplitude(tr.t, tr.x[0], Om),
                    harmonic_amplitude(tr.t, tr.x[1], 3 * Om)])
    return SimulationCheck(Omega=Om, predicted=ir.amplitudes(x_slow), simulated=sim,
                           trajectory=tr)

