"""Harmonic balance: one-term closed form for the Duffing oscillator, multi-harmonic by AFT.

:func:`duffing_frequency_response` is the classical one-term balance of the forced Duffing
oscillator, below; :func:`solve_harmonic_balance`, :func:`harmonic_balance_response` and
:func:`harmonic_balance_branch` solve the balance with any number of harmonics for forced
structures of one or N degrees of freedom (a second-order :class:`~nvlib.systems.System`,
or a :class:`ForcedMDOF` given by its matrices and a nonlinear force) by one alternating
frequency-time engine with an analytic Jacobian and frequency derivative, with
pseudo-arclength continuation in the forcing frequency or any other parameter (the forcing
amplitude), stability by Hill's method (or the monodromy) and subharmonic (period nu T)
responses.  :func:`incremental_harmonic_balance` is Lau and Cheung's incremental form
(lecture 3.10).

For x'' + delta x' + alpha x + beta x^3 = gamma cos(Omega t) and x ~ u cos(Omega t) +
v sin(Omega t) with slowly varying (u, v), averaging gives the slow flow

    u' = -[kappa v + delta Omega u] / (2 Omega),
    v' =  [kappa u - delta Omega v + gamma] / (2 Omega),
    kappa = Omega^2 - alpha - 3 beta (u^2 + v^2) / 4.

Its fixed points are the harmonic-balance solutions, with amplitude a = sqrt(u^2 + v^2)
satisfying a^2 [kappa^2 + (delta Omega)^2] = gamma^2, and the eigenvalues of its
Jacobian decide their stability (Nayfeh & Mook 1979, ch. 4).  The response curve is
traced by amplitude, which passes through the folds without trouble: for each a,
Omega^2 solves a quadratic.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ._validation import (MAX_HARMONICS, check_array, check_harmonics, check_int, check_iterations,
                          check_real, check_samples)
from .continuation import SpecialPoint, branch_values_at
from .models import Duffing
from .results import ResponseCurve, Result

__all__ = ["duffing_frequency_response", "FrequencyResponse", "duffing_slow_flow_jacobian",
           "solve_harmonic_balance", "HarmonicBalanceSolution", "harmonic_balance_response",
           "HarmonicBalanceResponse", "ForcedMDOF", "harmonic_balance_branch",
           "harmonic_balance_residual", "incremental_harmonic_balance",
           "IncrementalHarmonicBalance"]


def duffing_slow_flow_jacobian(u, v, Omega, delta, alpha, beta):
    """Jacobian of the averaged (u, v) equations, shape (..., 2, 2)."""
    u, v, W = np.broadcast_arrays(*(np.asarray(z, dtype=float) for z in (u, v, Omega)))
    kappa = W**2 - alpha - 0.75 * beta * (u**2 + v**2)
    dk_du, dk_dv = -1.5 * beta * u, -1.5 * beta * v
    J = np.empty(u.shape + (2, 2))
    J[..., 0, 0] = -(dk_du * v + delta * W) / (2 * W)
    J[..., 0, 1] = -(dk_dv * v + kappa) / (2 * W)
    J[..., 1, 0] = (dk_du * u + kappa) / (2 * W)
    J[..., 1, 1] = (dk_dv * u - delta * W) / (2 * W)
    return J


@dataclass(frozen=True, repr=False)
class FrequencyResponse(ResponseCurve):
    r"""The one-term harmonic-balance response curve of a forced Duffing oscillator.

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`):
    ``param`` (``"omega"``), ``values`` (= ``Omega``), ``amplitude``, ``stable``,
    ``special_points`` (the two folds, refined), ``amplitudes_at``, ``stable_at``,
    ``state_at`` (a one-harmonic :class:`HarmonicBalanceSolution` solved exactly at the
    frequency), ``fold_window``, ``peak``, ``plot``.

    Attributes
    ----------
    Omega : ndarray, shape (n_points,)
        Forcing frequency in rad/s along the branch (in branch order, not sorted).
    amplitude : ndarray, shape (n_points,)
        Response amplitude a of x = a cos(Omega t - phase).
    phase : ndarray, shape (n_points,)
        Phase lag of x = a cos(Omega t - phase) behind the force, in [0, pi].
    stable : ndarray of bool, shape (n_points,)
        Stability from the eigenvalues of the averaged (u, v) equations.
    eigenvalues : ndarray, shape (2, n_points)
        Those eigenvalues (1/s).
    special_points : tuple of SpecialPoint
        The folds (``kind="fold"``, where d Omega / d a is infinite and the stability
        changes), sorted by frequency; ``u`` holds the coefficients (u, v) of
        x = u cos(Omega t) + v sin(Omega t).
    system : Duffing
    """

    Omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    stable: np.ndarray
    eigenvalues: np.ndarray
    special_points: tuple
    system: Duffing

    param = "omega"

    @property
    def values(self):
        """The forcing frequencies, ``Omega``."""
        return self.Omega

    def __repr__(self):
        j = ", ".join(f"({sp.value:.4f}, {sp.amplitude:.4f})" for sp in self.special_points)
        return f"FrequencyResponse({self.system!r}, {self.Omega.size} points, folds [{j}])"

    def _coefficients(self, W, a):
        """(u, v) of x = u cos Wt + v sin Wt with amplitude a on the curve, Eq. (29.4)."""
        p = self.system.p
        kappa = W**2 - p.alpha - 0.75 * p.beta * a**2
        den = kappa**2 + (p.delta * W) ** 2
        return -p.gamma * kappa / den, p.gamma * p.delta * W / den

    def _exact_amplitude(self, W, a_guess):
        """The amplitude on the curve at W nearest to ``a_guess`` (root of the cubic in a^2)."""
        p = self.system.p
        k0 = W**2 - p.alpha
        c = [0.5625 * p.beta**2, -1.5 * p.beta * k0, k0**2 + (p.delta * W) ** 2, -p.gamma**2]
        r = np.roots(np.trim_zeros(c, "f"))
        A = r.real[(np.abs(r.imag) <= 1e-9 * (1 + np.abs(r.real))) & (r.real > 0)]
        if A.size == 0:
            return float(a_guess)
        a = np.sqrt(A)
        return float(a[np.argmin(np.abs(a - a_guess))])

    def _state(self, i, s, value):
        a_i = self.amplitude[i] + s * (self.amplitude[i + 1] - self.amplitude[i])
        a = self._exact_amplitude(value, a_i)
        u, v = self._coefficients(value, a)
        return HarmonicBalanceSolution(
            system=self.system.with_params(omega=float(value)), Omega=float(value),
            n_harmonics=1, subharmonic=1, coefficients=np.array([0.0, u, v]),
            harmonic_amplitudes=np.array([0.0, a]), max_amplitude=a, success=True,
            status="converged", message="one-term harmonic balance (closed form).",
            residual_norm=0.0, nfev=0, n_time=0, param="omega")

    def stable_at(self, value):
        """Stability of each solution at ``value`` (order of :meth:`amplitudes_at`), from
        the slow-flow eigenvalues at the exact one-term solution there."""
        p = self.system.p
        out = []
        for sol in self.state_at(value):
            J = duffing_slow_flow_jacobian(sol.coefficients[1], sol.coefficients[2], value,
                                           p.delta, p.alpha, p.beta)
            out.append(bool(np.all(np.linalg.eigvals(J).real < 0)))
        return np.array(out, dtype=bool)

    def plot(self, ax=None, color="k", label="harmonic balance", annotate=False, **kwargs):
        """Draw the branch, stable solid and unstable dashed (folds marked when
        ``annotate``); returns the list of artists."""
        ax, lines = self._plot_curve(ax, self.Omega, self.amplitude, self.stable, color,
                                     label, annotate, **kwargs)
        ax.set_xlabel("forcing frequency Ω")
        ax.set_ylabel("amplitude a")
        return lines


def _one_term_folds(W, A, side, d, al, be, g, sign):
    """Folds of the one-term response: G_A = 0 on the curve G(A, Omega^2) = 0 (refined)."""
    from scipy.optimize import brentq

    def x_of(a, sd):
        K = al + 0.75 * be * a**2
        B = 2 * K - d**2
        root = np.sqrt(max(B**2 - 4 * (K**2 - (g / a) ** 2), 0.0))
        return 0.5 * (B - root) if sd == 0 else 0.5 * (B + root)

    def h(a, sd):
        x = x_of(a, sd)
        k = x - al - 0.75 * be * a**2
        return k**2 + d**2 * x - 1.5 * be * a**2 * k

    hv = np.array([h(a, sd) for a, sd in zip(A, side)])
    out = []
    for i in np.flatnonzero((side[:-1] == side[1:]) & (np.sign(hv[:-1]) * np.sign(hv[1:]) < 0)):
        sd = int(side[i])
        a_f = brentq(h, min(A[i], A[i + 1]), max(A[i], A[i + 1]), args=(sd,), xtol=1e-15,
                     rtol=4 * np.finfo(float).eps)
        W_f = float(np.sqrt(x_of(a_f, sd)))
        kappa = W_f**2 - al - 0.75 * be * a_f**2
        den = kappa**2 + (d * W_f) ** 2
        u, v = -g * kappa / den, g * d * W_f / den
        eig = np.linalg.eigvals(duffing_slow_flow_jacobian(u, v, W_f, d, al, be))
        out.append(SpecialPoint(kind="fold", index=int(i), u=sign * np.array([u, v]), lam=W_f,
                                eigenvalues=eig, refined=True, amplitude=float(a_f)))
    return tuple(sorted(out, key=lambda sp: sp.lam))


def duffing_frequency_response(system, Omega_range=None, n_points=2000):
    """Frequency response of a forced :class:`~nvlib.models.Duffing` by harmonic balance.

    Parameters
    ----------
    system : Duffing
        Needs ``delta > 0`` (a bounded peak), ``alpha > 0`` and ``gamma != 0``.
    Omega_range : (float, float), optional
        Frequency window kept (default: 0 to twice the peak frequency).
    n_points : int
        Points along the amplitude parameterisation.

    Returns
    -------
    FrequencyResponse
        With the folds refined to round-off: where G(A, Omega^2) = A[kappa^2 +
        (delta Omega)^2] - gamma^2 = 0 and dG/dA = 0 (A = a^2), found by Brent's method
        on each side of the peak.

    Examples
    --------
    >>> import nvlib as nv
    >>> fr = nv.duffing_frequency_response(nv.Duffing(delta=0.1, alpha=1.0, beta=0.3,
    ...                                               gamma=0.2))
    >>> [(sp.kind, round(sp.value, 6)) for sp in fr.special_points]
    [('fold', 1.168333), ('fold', 1.255992)]

    Notes
    -----
    Two exact properties serve as checks (tests and lecture 1.3): where the curve crosses
    the backbone Omega^2 = alpha + 3 beta a^2 / 4 (kappa = 0), a = gamma / (delta Omega);
    and the largest amplitude satisfies a = gamma / (delta sqrt(alpha + 3 beta a^2/4 -
    delta^2/4)) at Omega^2 = alpha + 3 beta a^2/4 - delta^2/2, which for beta = 0 is the
    linear peak 1/(2 zeta sqrt(1 - zeta^2)) of lecture 1.2.
    """
    if not isinstance(system, Duffing):
        raise ValueError("`system` must be an nvlib Duffing model.")
    d, al, be, g = system.p.delta, system.p.alpha, system.p.beta, abs(system.p.gamma)
    if d <= 0 or al <= 0 or g == 0:
        raise ValueError("duffing_frequency_response needs delta > 0, alpha > 0 and gamma != 0 "
                         f"(got delta={d:g}, alpha={al:g}, gamma={system.p.gamma:g}).")
    n_points = check_samples(n_points, "n_points", 10)
    # Largest amplitude: the quadratic for Omega^2 has a double root there, which gives
    # a = g / (d sqrt(K - d^2/4)), K = al + 3 be a^2 / 4 (solved by fixed-point iteration).
    a_pk = g / (d * np.sqrt(max(al - d**2 / 4, 1e-12)))
    for _ in range(500):
        K_pk = al + 0.75 * be * a_pk**2 - d**2 / 4
        if K_pk <= 0:
            raise ValueError("duffing_frequency_response: no bounded peak for these parameters "
                             "(softening too strong for the forcing).")
        a_new = g / (d * np.sqrt(K_pk))
        if abs(a_new - a_pk) < 1e-14 * a_pk:
            break
        a_pk = a_new
    a_min = 1e-3 * g / al
    # dense near the peak, where the two sides meet
    s = np.linspace(0, 1, n_points)
    a = a_min + (a_pk - a_min) * (1 - (1 - s) ** 2)
    K = al + 0.75 * be * a**2
    B = 2 * K - d**2
    disc = B**2 - 4 * (K**2 - (g / a) ** 2)
    disc = np.clip(disc, 0.0, None)
    left = 0.5 * (B - np.sqrt(disc))
    right = 0.5 * (B + np.sqrt(disc))
    W = np.concatenate([np.sqrt(np.clip(left, 0, None)), np.sqrt(right)[::-1]])
    A = np.concatenate([a, a[::-1]])
    side = np.concatenate([np.zeros(a.size, int), np.ones(a.size, int)])
    keep = W > 0
    if Omega_range is None:
        Omega_range = (0.0, 3.0 * np.sqrt(max(al + 0.75 * be * a_pk**2, al)))
    lo, hi = Omega_range
    if not hi > lo >= 0:
        raise ValueError(f"`Omega_range` must be (lo, hi) with 0 <= lo < hi, got {Omega_range!r}.")
    keep &= (W >= lo) & (W <= hi)
    W, A, side = W[keep], A[keep], side[keep]
    kappa = W**2 - al - 0.75 * be * A**2
    den = kappa**2 + (d * W) ** 2
    u = -g * kappa / den
    v = g * d * W / den
    J = duffing_slow_flow_jacobian(u, v, W, d, al, be)
    eig = np.linalg.eigvals(J)
    stable = np.all(eig.real < 0, axis=-1)
    # u, v were computed for the force |gamma| cos(Omega t); the lag behind the actual force
    # gamma cos(Omega t) is the same for either sign of gamma
    phase = np.arctan2(v, u)
    folds = _one_term_folds(W, A, side, d, al, be, g, np.sign(system.p.gamma))
    return FrequencyResponse(Omega=W, amplitude=A, phase=phase, stable=stable,
                             eigenvalues=eig.T, special_points=folds, system=system)


# ---------------------------------------------------------------------------------------
# Multi-harmonic balance by alternating frequency-time (AFT)
# ---------------------------------------------------------------------------------------
_PREFERRED_FORCING = ("omega", "Omega", "Omega1", "Omega2")


def _forcing_param(system, param):
    """Name of the forcing-frequency parameter (given, or found from ``system.period``)."""
    from .systems import System
    if isinstance(system, ForcedMDOF):
        if param not in (None, "Omega"):
            raise ValueError(f"`param` of a ForcedMDOF's forcing frequency is 'Omega', got "
                             f"{param!r}.")
        return "Omega"
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System or a ForcedMDOF, got "
                         f"{type(system).__name__}.")
    params = system.params
    if param is not None:
        if param not in params:
            raise ValueError(f"Unknown parameter `param` = {param!r}; parameters are "
                             f"{tuple(params)}.")
        return param
    T = system.period
    if T is None:
        raise ValueError(f"{system!r} is not periodically forced (system.period is None): "
                         "harmonic balance needs a forcing period; pass `param` to name the "
                         "forcing-frequency parameter.")
    cands = [k for k, v in params.items()
             if v > 0 and abs(2 * np.pi / v - T) <= 1e-9 * T]
    pref = [k for k in cands if k in _PREFERRED_FORCING]
    if len(pref) == 1:
        return pref[0]
    if len(cands) == 1:
        return cands[0]
    raise ValueError(f"Cannot tell the forcing-frequency parameter of {system!r} from its "
                     f"period {T:g} (candidates {cands}); pass `param`.")


def _square(name, A, n=None):
    A = check_array(name, A, ndim=(0, 1, 2))
    A = np.atleast_2d(A)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"`{name}` must be a square matrix, got shape {A.shape}.")
    if n is not None and A.shape[0] != n:
        raise ValueError(f"`{name}` has shape {A.shape} but `mass` is {n} x {n}: the "
                         "matrices must all have the size of the number of degrees of freedom.")
    return A


class ForcedMDOF:
    r"""A forced N-degree-of-freedom structure with a smooth nonlinear force,

    .. math::

        \mathbf M\ddot{\mathbf x} + \mathbf C\dot{\mathbf x} + \mathbf K\mathbf x
        + \mathbf f_{nl}(\mathbf x, \dot{\mathbf x})
        = A\,\mathrm{Re}\sum_{k=1}^{K}\mathbf F_k e^{ik\Omega t}.

    Built by ``ForcedMDOF(mass, damping, stiffness, forcing, nonlinear_force=None,
    nonlinear_jacobian=None, Omega=1.0, amplitude=1.0)``.  The frequency ``Omega`` (rad/s)
    and the amplitude factor ``amplitude`` are its two parameters (``params``,
    ``with_params``); harmonic balance continues in either.

    Parameters
    ----------
    mass, damping, stiffness : array_like, shape (n, n)
        M symmetric positive definite; C and K of the same size.
    forcing : array_like, shape (n,) or (n, K), real or complex
        Complex amplitude of harmonic k of Omega in column k - 1 (a real vector:
        :math:`\mathbf F\cos\Omega t`; :math:`-i\mathbf F`: :math:`\mathbf F\sin\Omega t`).
    nonlinear_force : callable, optional
        ``f(x, v)`` with x, v of shape (n, N) (N time samples) returning (n, N);
        vectorised numpy.
    nonlinear_jacobian : callable, optional
        ``(x, v) -> (df/dx, df/dv)``, each of shape (n, n, N) (or broadcastable);
        central differences without it.
    Omega : float
        Forcing frequency in rad/s.
    amplitude : float
        Factor A of the forcing.
    name : str

    Examples
    --------
    A 2-DOF chain, cubic spring to ground at mass 1, forced at mass 1:

    >>> import numpy as np, nvlib as nv
    >>> chain = nv.ForcedMDOF(np.eye(2), 0.02 * np.eye(2), [[2, -1], [-1, 2]], [0.1, 0],
    ...                       nonlinear_force=lambda x, v: np.array([0.5 * x[0]**3, 0 * x[1]]))
    >>> chain.n_dof, chain.params
    (2, {'Omega': 1.0, 'amplitude': 1.0})
    """

    def __init__(self, mass, damping, stiffness, forcing, nonlinear_force=None,
                 nonlinear_jacobian=None, Omega=1.0, amplitude=1.0, name="ForcedMDOF"):
        self.mass, self.damping, self.stiffness, self.forcing = mass, damping, stiffness, forcing
        self.nonlinear_force, self.nonlinear_jacobian = nonlinear_force, nonlinear_jacobian
        self.Omega, self.amplitude, self.name = Omega, amplitude, str(name)
        self._fo = None
        self._validate()

    def _validate(self):
        M = _square("mass", self.mass)
        n = M.shape[0]
        if not np.allclose(M, M.T, rtol=1e-12, atol=1e-14 * np.max(np.abs(M))):
            raise ValueError("`mass` must be symmetric (M = M^T).")
        if np.any(np.linalg.eigvalsh(M) <= 0):
            raise ValueError("`mass` must be positive definite.")
        C = _square("damping", self.damping, n)
        K = _square("stiffness", self.stiffness, n)
        f = np.asarray(self.forcing)
        if f.ndim == 1:
            f = f[:, None]
        if f.ndim != 2 or f.shape[0] != n or f.shape[1] < 1:
            raise ValueError(f"`forcing` must have shape ({n},) or ({n}, K) (one column per "
                             f"harmonic of Omega), got shape {np.shape(self.forcing)}.")
        f = f.astype(complex)
        if not np.all(np.isfinite(f)):
            raise ValueError("`forcing` must be finite.")
        for name, fn in (("nonlinear_force", self.nonlinear_force),
                         ("nonlinear_jacobian", self.nonlinear_jacobian)):
            if fn is not None and not callable(fn):
                raise ValueError(f"`{name}` must be callable as {name}(x, v) or None.")
        if self.nonlinear_force is not None:
            x = np.zeros((n, 3))
            q = np.asarray(self.nonlinear_force(x, x), dtype=float)
            if np.broadcast_shapes(q.shape, (n, 3)) != (n, 3):
                raise ValueError(f"`nonlinear_force(x, v)` must return shape (n, N) = ({n}, 3) "
                                 f"for x of shape ({n}, 3), got {q.shape}.")
        check_real("Omega", self.Omega, 0, low_open=True)
        check_real("amplitude", self.amplitude)
        self.mass, self.damping, self.stiffness, self.forcing = M, C, K, f
        self.Omega, self.amplitude = float(self.Omega), float(self.amplitude)

    @classmethod
    def chain(cls, masses, springs, dampers, cubic=0.0, forcing=None, *, Omega=1.0,
              amplitude=1.0, name="chain"):
        r"""A chain of masses fixed at the left: spring (and damper) i joins mass i - 1
        (the wall for i = 0) and mass i, with the restoring force
        :math:`k_i s + k_{3,i} s^3` of its stretch :math:`s = x_i - x_{i-1}`.

        Parameters
        ----------
        masses, springs, dampers : array_like, shape (n,)
        cubic : float or array_like, shape (n,)
            Cubic coefficients :math:`k_{3,i}` of the springs (exact Jacobian).
        forcing : array_like, shape (n,) or (n, K), optional
            As for :class:`ForcedMDOF`; default a unit force cos(Omega t) on mass 1.

        Examples
        --------
        >>> import nvlib as nv
        >>> ch = nv.ForcedMDOF.chain([1, 1], [1, 1], [0.02, 0.02], cubic=[0.5, 0])
        >>> ch.stiffness.tolist()
        [[2.0, -1.0], [-1.0, 1.0]]
        """
        m = check_array("masses", masses, ndim=1)
        n = m.size
        k = check_array("springs", springs, ndim=1)
        c = check_array("dampers", dampers, ndim=1)
        k3 = np.broadcast_to(np.asarray(cubic, dtype=float), (n,)).copy() if np.ndim(cubic) == 0 \
            else check_array("cubic", cubic, ndim=1)
        for name_, v in (("springs", k), ("dampers", c), ("cubic", k3)):
            if v.size != n:
                raise ValueError(f"`{name_}` must have one entry per mass ({n}), got {v.size}.")
        B = np.eye(n) - np.eye(n, k=-1)          # stretches s = B x
        K, C = B.T @ np.diag(k) @ B, B.T @ np.diag(c) @ B
        if forcing is None:
            forcing = np.eye(n)[0]
        nl = bool(np.any(k3 != 0))

        def force(x, v):
            s = np.tensordot(B, x, axes=1)
            return np.tensordot(B.T, k3.reshape((n,) + (1,) * (s.ndim - 1)) * s**3, axes=1)

        def jac(x, v):
            s = np.tensordot(B, x, axes=1)
            d = 3 * k3.reshape((n,) + (1,) * (s.ndim - 1)) * s**2      # (n, N)
            Jx = np.einsum("ai,a...,aj->ij...", B, d, B)
            return Jx, np.zeros_like(Jx)

        return cls(np.diag(m), C, K, forcing, force if nl else None, jac if nl else None,
                   Omega=Omega, amplitude=amplitude, name=name)

    def __repr__(self):
        return (f"ForcedMDOF(n_dof={self.n_dof}, Omega={self.Omega:g}, "
                f"amplitude={self.amplitude:g})")

    @property
    def n_dof(self):
        """Number of degrees of freedom n."""
        return self.mass.shape[0]

    @property
    def params(self):
        """{"Omega": ..., "amplitude": ...}."""
        return {"Omega": self.Omega, "amplitude": self.amplitude}

    @property
    def period(self):
        """Forcing period 2 pi / Omega in s."""
        return 2 * np.pi / self.Omega

    @property
    def states(self):
        n = self.n_dof
        return tuple(f"x{i + 1}" for i in range(n)) + tuple(f"v{i + 1}" for i in range(n))

    def with_params(self, **changes):
        """A copy with other ``Omega`` and/or ``amplitude``."""
        bad = set(changes) - {"Omega", "amplitude"}
        if bad:
            raise ValueError(f"Unknown parameter(s) {sorted(bad)}; a ForcedMDOF has "
                             "'Omega' and 'amplitude'.")
        kw = dict(Omega=self.Omega, amplitude=self.amplitude)
        kw.update(changes)
        return ForcedMDOF(self.mass, self.damping, self.stiffness, self.forcing,
                          self.nonlinear_force, self.nonlinear_jacobian, name=self.name, **kw)

    def forcing_coefficients(self, H, nu=1):
        """The forcing as (n, 2H + 1) Fourier coefficients on the harmonics of Omega / nu
        (ValueError when ``H`` cannot represent it)."""
        n, K = self.forcing.shape
        used = [k for k in range(K) if np.any(self.forcing[:, k] != 0)]
        top = (max(used) + 1) * nu if used else 0
        if top > H:
            raise ValueError(f"`forcing` acts on harmonic {max(used) + 1} of Omega, harmonic "
                             f"{top} of Omega/{nu}, which `n_harmonics` = {H} cannot represent "
                             f"(need n_harmonics >= {top}).")
        F = np.zeros((n, 2 * H + 1))
        for k in used:
            j = (k + 1) * nu
            F[:, 2 * j - 1] = self.forcing[:, k].real
            F[:, 2 * j] = -self.forcing[:, k].imag
        return F

    def _first_order(self):
        if getattr(self, "_fo", None) is None:
            Mi = np.linalg.inv(self.mass)
            k = np.arange(1, self.forcing.shape[1] + 1)
            self._fo = (Mi, Mi @ self.stiffness, Mi @ self.damping, k,
                        Mi @ self.forcing.real, Mi @ self.forcing.imag)
        return self._fo

    def rule(self, t, x, p):
        """First-order rule of the states (x_1..x_n, v_1..v_n) (vectorised)."""
        n = self.n_dof
        Mi, MK, MC, k, Fr, Fi = self._first_order()
        x = np.asarray(x, dtype=float)
        X, V = x[:n], x[n:]
        ph = np.multiply.outer(np.asarray(t, dtype=float), k * p.Omega)
        # Re(F e^{i ph}) = Re F cos ph - Im F sin ph, premultiplied by M^-1
        f = p.amplitude * (np.cos(ph) @ Fr.T - np.sin(ph) @ Fi.T)          # (..., n)
        f = np.moveaxis(np.asarray(f), -1, 0)
        if X.ndim > 1 and f.ndim == 1:
            f = f[:, None]
        acc = f - MK @ X - MC @ V
        if self.nonlinear_force is not None:
            Xs = X if X.ndim > 1 else X[:, None]
            Vs = V if V.ndim > 1 else V[:, None]
            q = np.broadcast_to(np.asarray(self.nonlinear_force(Xs, Vs), dtype=float), Xs.shape)
            acc = acc - Mi @ (q if X.ndim > 1 else q[:, 0])
        return np.concatenate([V, acc])

    def jacobian_rule(self, t, x, p):
        """Jacobian of :meth:`rule`: (2n, 2n) at one state, (2n, 2n, N) for states of
        shape (2n, N); from ``nonlinear_jacobian`` (or differences of the force)."""
        n = self.n_dof
        Mi, MK, MC, *_ = self._first_order()
        x = np.asarray(x, dtype=float)
        single = x.ndim == 1
        X, V = x[:n].reshape(n, -1), x[n:].reshape(n, -1)
        N = X.shape[1]
        if self.nonlinear_force is None:
            jx = jv = np.zeros((n, n, N))
        elif self.nonlinear_jacobian is not None:
            a, b = self.nonlinear_jacobian(X, V)
            jx = np.broadcast_to(np.asarray(a, dtype=float), (n, n, N))
            jv = np.broadcast_to(np.asarray(b, dtype=float), (n, n, N))
        else:
            q = self.nonlinear_force
            jx, jv = np.zeros((n, n, N)), np.zeros((n, n, N))
            for l in range(n):
                for Y, out, first in ((X, jx, True), (V, jv, False)):
                    h = _EPS3 * np.maximum(1.0, np.abs(Y[l]))
                    Yp, Ym = Y.copy(), Y.copy()
                    Yp[l] += h
                    Ym[l] -= h
                    d = (np.asarray(q(Yp, V), float) - np.asarray(q(Ym, V), float)) if first \
                        else (np.asarray(q(X, Yp), float) - np.asarray(q(X, Ym), float))
                    out[:, l] = d / (2 * h)
        J = np.zeros((2 * n, 2 * n, N))
        J[:n, n:] = np.eye(n)[:, :, None]
        J[n:, :n] = -MK[:, :, None] - np.einsum("ij,jlN->ilN", Mi, jx)
        J[n:, n:] = -MC[:, :, None] - np.einsum("ij,jlN->ilN", Mi, jv)
        return J[:, :, 0] if single else J

    def to_system(self):
        """The same equations as an nvlib :class:`~nvlib.systems.System` with states
        (x1..xn, v1..vn), parameters Omega and amplitude and an analytic Jacobian (for
        shooting, simulation, Floquet and continuation of periodic orbits)."""
        from .systems import System
        return System(self.rule, self.states, {"Omega": self.Omega, "amplitude": self.amplitude},
                      jacobian=self.jacobian_rule, name=self.name,
                      period=lambda p: 2 * np.pi / p.Omega)


def _second_order_layout(system):
    """Position and velocity state indices (pos, vel) of a second-order system.

    States come in pairs with x_i' = v_i (interleaved ``(x1, v1, x2, v2)`` or blocked
    ``(x1, x2, v1, v2)``); ValueError otherwise."""
    n_s = system.n_states
    if n_s % 2 or n_s == 0:
        raise ValueError(f"`system` must be of second-order form, states (x_i, v_i) with "
                         f"x_i' = v_i; {system.name} has {n_s} states.")
    rng = np.random.default_rng(7)
    cand = None
    for t in (0.3, 1.7):
        x = rng.uniform(-1.3, 1.3, n_s)
        with np.errstate(all="ignore"):
            f = np.array([np.asarray(fi, dtype=float) for fi in system.rule(t, x, system.p)],
                         dtype=float).ravel()
        if f.shape != (n_s,):
            break
        pairs = {}
        for j in range(n_s):
            hit = [k for k in range(n_s) if k != j and abs(f[j] - x[k]) <= 1e-12]
            if len(hit) == 1:
                pairs[j] = hit[0]
        cand = pairs if cand is None else {j: k for j, k in pairs.items() if cand.get(j) == k}
    if cand is None or len(cand) != n_s // 2 or set(cand) & set(cand.values()):
        raise ValueError(f"`system` must be of second-order form: the rate of each position "
                         f"state must equal a velocity state (x_i' = v_i, u' = v); "
                         f"{system.name} is not.")
    pos = np.array(sorted(cand), dtype=int)
    return pos, np.array([cand[j] for j in pos], dtype=int)


def _check_second_order(system):
    """ValueError unless the system has second-order form (kept for the 1-DOF API)."""
    return _second_order_layout(system)


class _RuleForce:
    """q(t, x, v) = -g(t, x, v) of a second-order System x'' = g (the velocity rates).

    When the rule depends on the forcing frequency Omega only through Omega t (checked
    once), g on the scaled grid t_j = nu tau_j / Omega does not depend on Omega at all:
    one system serves every frequency and dq/dOmega at fixed coefficients is zero.
    Otherwise the system is rebuilt per frequency (a small cache) and dq/dOmega is a
    central difference."""

    def __init__(self, system, param, pos, vel, nu, N):
        self.system, self.param, self.pos, self.vel = system, param, pos, vel
        self.n, self.nu, self.N = len(pos), nu, N
        self.tau = 2 * np.pi * np.arange(N) / N
        W = float(system.params.get(param, 0.0)) if param is not None else 0.0
        self.Omega_ref = W if W > 0 else 1.0
        self.ref = system.with_params(**{param: self.Omega_ref}) if param is not None else system
        self._variants = {}
        self.jr = system.jacobian_function()
        self.invariant = param is None or self._is_invariant()

    def _is_invariant(self):
        rng = np.random.default_rng(11)
        X = rng.uniform(-1, 1, (self.n, self.N))
        V = rng.uniform(-1, 1, (self.n, self.N))
        W2 = 1.37 * self.Omega_ref
        try:
            a = self._g(self.ref, self.times(self.Omega_ref), X, V)
            b = self._g(self.at(W2), self.times(W2), X, V)
        except (ValueError, TypeError):          # a parameter range forbids W2
            return False
        return bool(np.allclose(a, b, rtol=1e-11, atol=1e-11 * (1 + np.max(np.abs(a)))))

    def times(self, Omega):
        return self.tau * (self.nu / Omega)

    def at(self, Omega):
        Omega = float(Omega)
        s = self._variants.get(Omega)
        if s is None:
            if len(self._variants) > 16:
                self._variants.clear()
            s = self._variants[Omega] = self.system.with_params(**{self.param: Omega})
        return s

    def _sys_t(self, Omega):
        if self.invariant:
            return self.ref, self.times(self.Omega_ref)
        return self.at(Omega), self.times(Omega)

    def _state(self, X, V):
        S = np.empty((2 * self.n, X.shape[-1]))
        S[self.pos], S[self.vel] = X, V
        return S

    def _g(self, sys_, t, X, V):
        S = self._state(X, V)
        with np.errstate(all="ignore"):
            try:
                f = sys_.rule(t, S, sys_.p)
                return np.array([np.broadcast_to(np.asarray(f[j], dtype=float), t.shape)
                                 for j in self.vel])
            except (TypeError, ValueError, IndexError):
                out = np.empty((self.n, t.size))
                for m in range(t.size):
                    f = sys_.rule(t[m], S[:, m], sys_.p)
                    out[:, m] = [float(f[j]) for j in self.vel]
                return out

    def value(self, Omega, X, V):
        sys_, t = self._sys_t(Omega)
        return -self._g(sys_, t, X, V)

    def partials(self, Omega, X, V):
        """(dq/dx, dq/dv), each (n, n, N)."""
        sys_, t = self._sys_t(Omega)
        n, N = self.n, t.size
        if self.jr is not None:
            try:
                with np.errstate(all="ignore"):
                    J = self.jr(t, self._state(X, V), sys_.p)
                Qx, Qv = np.empty((n, n, N)), np.empty((n, n, N))
                for i, r in enumerate(self.vel):
                    row = J[r]
                    for l in range(n):
                        Qx[i, l] = row[self.pos[l]]
                        Qv[i, l] = row[self.vel[l]]
                return -Qx, -Qv
            except (TypeError, ValueError, IndexError):
                pass
        Qx, Qv = np.empty((n, n, N)), np.empty((n, n, N))
        for l in range(n):
            for Y, out, which in ((X, Qx, 0), (V, Qv, 1)):
                h = _EPS3 * np.maximum(1.0, np.abs(Y[l]))
                Yp, Ym = Y.copy(), Y.copy()
                Yp[l] += h
                Ym[l] -= h
                if which == 0:
                    d = self._g(sys_, t, Yp, V) - self._g(sys_, t, Ym, V)
                else:
                    d = self._g(sys_, t, X, Yp) - self._g(sys_, t, X, Ym)
                out[:, l] = -d / (2 * h)
        return Qx, Qv

    def explicit_dOmega(self, Omega, X, V):
        """dq/dOmega at fixed samples (zero for an Omega t dependence), or None."""
        if self.invariant:
            return None
        h = _EPS3 * max(1.0, abs(Omega))
        return -(self._g(self.at(Omega + h), self.times(Omega + h), X, V)
                 - self._g(self.at(Omega - h), self.times(Omega - h), X, V)) / (2 * h)


class _MatrixForce:
    """q = f_nl(x, v) of a :class:`ForcedMDOF` (no explicit time dependence)."""

    invariant = True

    def __init__(self, mdof):
        self.mdof, self.n = mdof, mdof.n_dof

    def value(self, Omega, X, V):
        if self.mdof.nonlinear_force is None:
            return np.zeros_like(X)
        with np.errstate(all="ignore"):
            q = np.asarray(self.mdof.nonlinear_force(X, V), dtype=float)
        return np.broadcast_to(q, X.shape)

    def partials(self, Omega, X, V):
        n, N = X.shape
        if self.mdof.nonlinear_force is None:
            z = np.zeros((n, n, N))
            return z, z
        if self.mdof.nonlinear_jacobian is not None:
            with np.errstate(all="ignore"):
                jx, jv = self.mdof.nonlinear_jacobian(X, V)
            return (np.broadcast_to(np.asarray(jx, dtype=float), (n, n, N)),
                    np.broadcast_to(np.asarray(jv, dtype=float), (n, n, N)))
        Qx, Qv = np.empty((n, n, N)), np.empty((n, n, N))
        for l in range(n):
            for Y, out, which in ((X, Qx, 0), (V, Qv, 1)):
                h = _EPS3 * np.maximum(1.0, np.abs(Y[l]))
                Yp, Ym = Y.copy(), Y.copy()
                Yp[l] += h
                Ym[l] -= h
                d = (self.value(Omega, Yp, V) - self.value(Omega, Ym, V)) if which == 0 else \
                    (self.value(Omega, X, Yp) - self.value(Omega, X, Ym))
                out[:, l] = d / (2 * h)
        return Qx, Qv

    def explicit_dOmega(self, Omega, X, V):
        return None


class _AFT:
    r"""Residual, Jacobian and frequency derivative of the balance of N degrees of freedom,

    .. math:: \mathbf M\ddot{\mathbf x} + \mathbf C\dot{\mathbf x} + \mathbf K\mathbf x
              + \mathbf q(t, \mathbf x, \dot{\mathbf x}) - s\,\mathbf f(t) = \mathbf 0,

    with x_i = sum_k a_ik cos k tau + b_ik sin k tau, tau = omega t, omega = Omega/nu.
    The unknowns are DOF-major: z = [Z_0, Z_1, ...], Z_i = [c0, a1, b1, ..., aH, bH] of
    DOF i.  The basis is sampled on tau (independent of Omega): the linear part is the
    exact block operator omega^2 M (x) D^2 + omega C (x) D + K (x) I, the nonlinear part
    goes through the time samples (AFT) with the projection P; the same pieces give the
    Jacobian, d/dOmega and Hill's matrices without rebuilding anything.
    """

    def __init__(self, system, param, H, nu, N):
        self.system, self.param, self.H, self.nu, self.N = system, param, H, nu, N
        L = self.L = 2 * H + 1
        if isinstance(system, ForcedMDOF):
            self.force = _MatrixForce(system)
            n = self.n = system.n_dof
            self.mass, self.damping, self.stiffness = system.mass, system.damping, system.stiffness
            self.fhat = system.forcing_coefficients(H, nu)
            self.scale = system.amplitude
            self.pos = self.vel = None
        else:
            self.pos, self.vel = _second_order_layout(system)
            n = self.n = len(self.pos)
            self.force = _RuleForce(system, param, self.pos, self.vel, nu, N)
            self.mass, self.damping = np.eye(n), np.zeros((n, n))
            self.stiffness = np.zeros((n, n))
            self.fhat = np.zeros((n, L))
            self.scale = 0.0
        self.M = n * L                       # number of unknowns (2H + 1 for one DOF)
        self.k = np.arange(H + 1)
        tau = 2 * np.pi * np.arange(N) / N
        ph = np.outer(tau, self.k[1:])
        E = np.empty((N, L))
        E[:, 0] = 1.0
        E[:, 1::2], E[:, 2::2] = np.cos(ph), np.sin(ph)
        D = np.zeros((L, L))                 # d/dtau on the coefficients
        for k in range(1, H + 1):
            D[2 * k - 1, 2 * k] = k          # a_k' = k b_k
            D[2 * k, 2 * k - 1] = -k         # b_k' = -k a_k
        P = (2.0 / N) * E.T
        P[0] *= 0.5
        self.E, self.D, self.P, self.E1 = E, D, P, E @ D
        self.EP = (P, self.E, self.E1)
        D2 = D @ D
        self.Km = np.kron(self.mass, D2)
        self.Kc = np.kron(self.damping, D)
        self.Kk = np.kron(self.stiffness, np.eye(L))
        self.Im = np.kron(self.mass, np.eye(L))
        self.Km1 = np.kron(self.mass, D)
        self.EE1 = np.vstack([E, self.E1])
        self.Im_inv = None if np.array_equal(self.mass, np.eye(n)) else np.kron(
            np.linalg.inv(self.mass), np.eye(L))
        self.Ic = np.kron(self.damping, np.eye(L))
        self._last = (None, None, None)
        self._variant = (None, None)
        self.nfev = 0

    # -- systems at a frequency ----------------------------------------------------------
    def at(self, Omega):
        if self._variant[0] != Omega:
            self._variant = (Omega, self.system.with_params(**{self.param: float(Omega)}))
        return self._variant[1]

    # -- the balance -------------------------------------------------------------------
    def samples(self, z, Omega):
        w = Omega / self.nu
        Z = z.reshape(self.n, self.L)
        return Z, Z @ self.E.T, w * (Z @ self.E1.T), w

    def residual(self, z, Omega):
        """(R, X, V): the balance residual and the displacement/velocity samples (n, N)."""
        Z, X, V, w = self.samples(z, Omega)
        Q = self.force.value(Omega, X, V)
        self.nfev += 1
        R = (w * w) * (self.Km @ z) + w * (self.Kc @ z) + self.Kk @ z + (Q @ self.P.T).ravel()
        if self.scale:
            R -= self.scale * self.fhat.ravel()
        return R, X, V

    def _galerkin(self, Qa, B):
        """Blocks P diag(Qa[i, l]) B as one (nL, nL) matrix."""
        n, L = self.n, self.L
        if n == 1:
            return (self.P * Qa[0, 0]) @ B
        G = (self.P[None, None] * Qa[:, :, None, :]) @ B
        return G.transpose(0, 2, 1, 3).reshape(n * L, n * L)

    def jacobian(self, z, Omega, X=None, V=None, with_Omega=False):
        """R_z (and, with ``with_Omega``, [R_z | R_Omega]) at (z, Omega), analytically."""
        w = Omega / self.nu
        Z = z.reshape(self.n, self.L)
        if X is None:
            X, V = Z @ self.E.T, w * (Z @ self.E1.T)
        Qx, Qv = self.force.partials(Omega, X, V)
        J = (w * w) * self.Km + w * self.Kc + self.Kk
        n, L = self.n, self.L
        if n == 1:
            qx, qv = Qx[0, 0], Qv[0, 0]
            J = J + self.P @ (qx[:, None] * self.E + (w * qv)[:, None] * self.E1)
        else:                                 # [P qx | P w qv] @ [E; E1], one product
            PQ = np.concatenate([self.P[None, None] * Qx[:, :, None, :],
                                 self.P[None, None] * (w * Qv)[:, :, None, :]], axis=-1)
            G = PQ @ self.EE1
            J = J + G.transpose(0, 2, 1, 3).reshape(n * L, n * L)
        if not with_Omega:
            return J
        V1 = Z @ self.E1.T                                    # dV/domega
        dQ = (Qv[0, 0] * V1) if n == 1 else np.einsum("ilt,lt->it", Qv, V1)
        ex = self.force.explicit_dOmega(Omega, X, V)
        dR = ((2 * w * (self.Km @ z) + self.Kc @ z + (dQ @ self.P.T).ravel()) / self.nu)
        if ex is not None:
            dR = dR + (ex @ self.P.T).ravel()
        return np.column_stack([J, dR])

    def fun_and_jac(self, Omega):
        def fj(z):
            r, X, V = self.residual(z, Omega)
            return r, self.jacobian(z, Omega, X, V)
        return fj

    # -- Hill's method -----------------------------------------------------------------
    def hill(self, z, Omega, J=None):
        r"""Floquet exponents of the balance solution by Hill's method.

        Returns (exponents (2n,), all eigenvalues, centre index of each)."""
        w = Omega / self.nu
        Z = z.reshape(self.n, self.L)
        X, V = Z @ self.E.T, w * (Z @ self.E1.T)
        Qx, Qv = self.force.partials(Omega, X, V)
        if J is None:
            J = ((w * w) * self.Km + w * self.Kc + self.Kk + self._galerkin(Qx, self.E)
                 + w * self._galerkin(Qv, self.E1))
        D1 = 2 * w * self.Km1 + self.Ic + self._galerkin(Qv, self.E)
        return _hill_exponents(J, D1, self.Im_inv, self.n, self.H, w)


def _hill_exponents(D0, D1, D2inv, n, H, w):
    r"""Physical Floquet exponents of (lam^2 D2 + lam D1 + D0) p = 0 (``D2inv`` the
    inverse of D2 = M (x) I, None for the identity).

    The 2 n (2H + 1) eigenvalues of the truncated Hill problem are, up to truncation
    error, the 2n Floquet exponents and their copies shifted by i k omega (the same
    solution written with another Fourier index origin).  Of each family we keep the
    member whose eigenvector is **centred**: the mean harmonic index
    m = sum_k k (|p_{+k}|^2 - |p_{-k}|^2) / sum |p|^2 of its complex-exponential
    coefficients is the smallest in magnitude (a copy shifted by i k omega has its
    eigenvector shifted by -k).  Centred eigenvectors are the ones the truncation
    resolves best; the criterion does not care how large the imaginary part is (a
    Floquet exponent near i omega_0 with omega_0 > omega/2 is still picked correctly,
    where "smallest |Im|" would pick a less accurate copy).  Exponents already picked
    are not picked again as a copy (lam - lam' a non-zero multiple of i omega): near a
    period doubling both members of a pair have |Im| = omega/2 and a plain ranking could
    take one multiplier twice.
    """
    m = D0.shape[0]
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -D0 if D2inv is None else -D2inv @ D0
    A[m:, m:] = -D1 if D2inv is None else -D2inv @ D1
    lam, vec = np.linalg.eig(A)
    p = vec[:m].reshape(n, 2 * H + 1, 2 * m)
    c0 = np.abs(p[:, 0]) ** 2
    a, b = p[:, 1::2], p[:, 2::2]
    wp = np.abs(a - 1j * b) ** 2 / 4
    wm = np.abs(a + 1j * b) ** 2 / 4
    k = np.arange(1, H + 1)[None, :, None]
    tot = c0.sum(0) + wp.sum((0, 1)) + wm.sum((0, 1))
    centre = (k * (wp - wm)).sum((0, 1)) / np.where(tot > 0, tot, 1.0)
    order = np.lexsort((np.abs(lam.imag), np.abs(centre)))
    picked = []
    for j in order:
        lj = lam[j]
        dup = False
        for q in picked:
            s = (lj - lam[q]).imag / w
            r = round(s)
            if r != 0 and abs(s - r) < 1e-6 and abs((lj - lam[q]).real) < 1e-6 * (1 + abs(lj)):
                dup = True
                break
        if not dup:
            picked.append(j)
        if len(picked) == 2 * n:
            break
    ex = lam[picked]
    # fold each exponent into the strip |Im| <= omega/2 (same multiplier)
    ex = ex - 1j * w * np.round(ex.imag / w)
    return ex[np.lexsort((ex.imag, -ex.real))], lam, centre


_EPS3 = np.finfo(float).eps ** (1 / 3)


def _coefficient_vector(x0, H, nu, name="x0", n=1):
    """Initial coefficients, n (2H + 1) of them (DOF-major), from an array (flat or
    (n, 2H + 1)) or a HarmonicBalanceSolution (padded/truncated, subharmonics remapped)."""
    L = 2 * H + 1
    if x0 is None:
        return np.zeros(n * L)
    if isinstance(x0, HarmonicBalanceSolution):
        if nu % x0.subharmonic:
            raise ValueError(f"`{name}`: a solution with subharmonic={x0.subharmonic} cannot "
                             f"seed subharmonic={nu} (it must divide it).")
        if x0.n_dof != n:
            raise ValueError(f"`{name}`: a solution with {x0.n_dof} degrees of freedom cannot "
                             f"seed a system with {n}.")
        m = nu // x0.subharmonic
        C = np.asarray(x0.coefficients).reshape(n, -1)
        Z = np.zeros((n, L))
        Z[:, 0] = C[:, 0]
        for k in range(1, x0.n_harmonics + 1):
            if k * m <= H:
                Z[:, 2 * k * m - 1:2 * k * m + 1] = C[:, 2 * k - 1:2 * k + 1]
        return Z.ravel()
    z = check_array(name, x0, ndim=(1, 2))
    if z.ndim == 2 and z.shape[0] == n and z.shape[1] % 2 == 1 and z.shape[1] != L:
        Z = np.zeros((n, L))                  # another number of harmonics: pad / truncate
        m = min(L, z.shape[1])
        Z[:, :m] = z[:, :m]
        return Z.ravel()
    if z.size != n * L:
        what = (f"2 n_harmonics + 1 = {L} Fourier coefficients [c0, a1, b1, ..., a{H}, b{H}]"
                if n == 1 else f"n_dof x (2 n_harmonics + 1) = {n} x {L} Fourier coefficients")
        raise ValueError(f"`{name}` must hold {what}, got shape {z.shape}.")
    return z.ravel().copy()


def _check_hb_args(n_harmonics, subharmonic, n_time):
    H = check_harmonics(n_harmonics)
    nu = check_int("subharmonic", subharmonic, 1, MAX_HARMONICS)
    if H < nu:
        raise ValueError(f"`n_harmonics` = {H} must be >= `subharmonic` = {nu}: harmonic "
                         f"{nu} of Omega/{nu} is the forcing frequency itself.")
    if n_time is None:
        N = max(64, 8 * (H + 1))
    else:
        N = check_int("n_time", n_time, 1, 64 * MAX_HARMONICS)
        if N < 4 * H + 2:
            raise ValueError(f"`n_time` = {n_time!r} must be an integer >= 4 n_harmonics + 2 = "
                             f"{4 * H + 2}: fewer time samples alias the harmonics of a cubic "
                             f"term (N > (degree + 1) H is needed).")
        N = int(N)
    return H, nu, N


@dataclass(frozen=True, repr=False)
class HarmonicBalanceSolution(Result):
    r"""A periodic solution found by :func:`solve_harmonic_balance`.

    .. math::

        u(t) = c_0 + \sum_{k=1}^{H}\bigl[a_k\cos(k\omega t) + b_k\sin(k\omega t)\bigr],
        \qquad \omega = \Omega/\nu,

    one such series per degree of freedom.

    Attributes
    ----------
    system : System or ForcedMDOF
        The system at the forcing frequency ``Omega``.
    Omega : float
        Forcing frequency in rad/s.
    n_harmonics : int
        H, the highest harmonic of the base frequency :math:`\omega = \Omega/\nu`.
    subharmonic : int
        :math:`\nu`: the period is :math:`\nu\,2\pi/\Omega` (1 for a harmonic response).
    coefficients : ndarray, shape (2H + 1,), or (n_dof, 2H + 1) for several DOFs
        :math:`[c_0, a_1, b_1, \dots, a_H, b_H]` (of each DOF).
    harmonic_amplitudes : ndarray, shape (H + 1,) or (n_dof, H + 1)
        :math:`\lvert c_0\rvert` and :math:`\sqrt{a_k^2 + b_k^2}`.
    max_amplitude : float, or ndarray (n_dof,)
        :math:`\max_t \lvert u(t)\rvert` (largest sample refined by Newton on u' = 0).
    success : bool
    status : str
        ``"converged"`` (residual below ``tol``; the message states the period found),
        ``"max_iter"`` (the evaluation budget ran out), ``"stagnated"`` (the root finder
        stopped making progress above ``tol``: a non-zero local minimum of the residual),
        ``"runaway"`` (an iterate grew past 10^4 times the scale of the guess and of its
        first Newton correction), ``"non_finite"`` (the residual is not finite) or
        ``"failed"`` (the root finder raised).  The statuses mean what they mean for
        :func:`nvlib.shoot`.
    message : str
    residual_norm : float
        :math:`\max_i\lvert R_i\rvert` of the balance equations at the solution.
    nfev : int
        Residual evaluations.
    n_time : int
        Time samples per period of the AFT scheme.
    param : str
        Name of the forcing-frequency parameter.
    n_dof : int
        Number of degrees of freedom.
    period_multiple : int
        The period of the solution found, in forcing periods: :math:`\nu`, or a divisor
        of it when the harmonics of :math:`\Omega/\nu` that make the period
        :math:`\nu T` vanish (e.g. the harmonic solution of a subharmonic search).
    """

    system: object
    Omega: float
    n_harmonics: int
    subharmonic: int
    coefficients: np.ndarray
    harmonic_amplitudes: np.ndarray
    max_amplitude: float
    success: bool
    status: str
    message: str
    residual_norm: float
    nfev: int
    n_time: int
    param: str
    _cache: dict = field(default_factory=dict, repr=False, compare=False)
    n_dof: int = 1
    period_multiple: int = 1

    def __repr__(self):
        mx = np.atleast_1d(self.max_amplitude)
        return (f"HarmonicBalanceSolution({self.param}={self.Omega:.6g}, H={self.n_harmonics}"
                + (f", {self.n_dof} DOF" if self.n_dof > 1 else "")
                + (f", period {self.subharmonic}T" if self.subharmonic > 1 else "")
                + f", max |u| = {', '.join(f'{m:.6g}' for m in mx)}, status={self.status!r})")

    @property
    def period(self):
        """Period of the solution in s, :math:`\\nu\\,2\\pi/\\Omega` (the period sought; the
        solution's own period is ``period_multiple`` forcing periods, see the message)."""
        return self.subharmonic * 2 * np.pi / self.Omega

    def _Z(self):
        return np.asarray(self.coefficients).reshape(self.n_dof, -1)

    def _out(self, a):
        return a[0] if self.n_dof == 1 else a

    @property
    def constant(self):
        """c0, the mean value (one per DOF for several)."""
        c = self._Z()[:, 0].copy()
        return float(c[0]) if self.n_dof == 1 else c

    @property
    def cos(self):
        """a_k, k = 1..H (shape (n_dof, H) for several DOFs)."""
        return self._out(self._Z()[:, 1::2].copy())

    @property
    def sin(self):
        """b_k, k = 1..H (shape (n_dof, H) for several DOFs)."""
        return self._out(self._Z()[:, 2::2].copy())

    def amplitude(self, k=1):
        """Amplitude of harmonic k (frequency k Omega / subharmonic); k = 0 gives abs(c0);
        one per DOF for several."""
        k = int(check_real("k", k, 0, self.n_harmonics))
        a = np.asarray(self.harmonic_amplitudes).reshape(self.n_dof, -1)[:, k]
        return float(a[0]) if self.n_dof == 1 else a.copy()

    def evaluate(self, t, derivative=0):
        """u(t) (``derivative=0``), u'(t) (1) or u''(t) (2) at times ``t`` in s; shape of
        ``t``, with a leading DOF axis for several DOFs."""
        if derivative not in (0, 1, 2):
            raise ValueError(f"`derivative` must be 0, 1 or 2, got {derivative!r}.")
        t = np.asarray(t, dtype=float)
        w = self.Omega / self.subharmonic
        kw = w * np.arange(1, self.n_harmonics + 1)
        ph = np.multiply.outer(t, kw)
        Z = self._Z()
        out = []
        for z in Z:
            a, b = z[1::2], z[2::2]
            if derivative == 0:
                out.append(z[0] + np.cos(ph) @ a + np.sin(ph) @ b)
            elif derivative == 1:
                out.append(np.cos(ph) @ (kw * b) - np.sin(ph) @ (kw * a))
            else:
                out.append(-(np.cos(ph) @ (kw**2 * a) + np.sin(ph) @ (kw**2 * b)))
        return out[0] if self.n_dof == 1 else np.array(out)

    def _layout(self):
        if isinstance(self.system, ForcedMDOF):
            n = self.n_dof
            return np.arange(n), np.arange(n, 2 * n)
        return _second_order_layout(self.system)

    @property
    def state0(self):
        """The state at t = 0 in the system's state order (u(0), u'(0) for one DOF), e.g.
        a guess for :func:`nvlib.shoot`."""
        pos, vel = self._layout()
        x = np.empty(2 * self.n_dof)
        x[pos] = np.atleast_1d(self.evaluate(0.0))
        x[vel] = np.atleast_1d(self.evaluate(0.0, 1))
        return x

    def ode_system(self):
        """The system as an nvlib System (``to_system()`` of a ForcedMDOF)."""
        return _ode_of(self.system)

    def floquet(self, rtol=1e-9, atol=1e-11):
        """Floquet multipliers of the orbit through :attr:`state0` (one period integrated).

        Returns
        -------
        FloquetResult
            From :func:`nvlib.floquet.monodromy` over the period :attr:`period`.
        """
        key = (rtol, atol)
        if key not in self._cache:
            from .floquet import monodromy
            self._cache[key] = monodromy(self.ode_system(), self.state0, self.period, rtol=rtol,
                                         atol=atol, autonomous=False)
        return self._cache[key]

    def hill(self):
        """Floquet exponents by Hill's method from the balance Jacobian (no integration),
        shape (2 n_dof,); see :func:`harmonic_balance_response`."""
        if "hill" not in self._cache:
            aft = _AFT(self.system, self.param, self.n_harmonics, self.subharmonic,
                       self.n_time)
            self._cache["hill"] = aft.hill(np.asarray(self.coefficients, float).ravel(),
                                           self.Omega)[0]
        return self._cache["hill"].copy()

    def plot(self, ax=None, periods=1.0, n_points=400, **kwargs):
        """Draw u(t) (every DOF) over ``periods`` periods; returns the list of lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        t = np.linspace(0.0, periods * self.period, int(n_points))
        kwargs.setdefault("label", f"harmonic balance, H = {self.n_harmonics}")
        y = np.atleast_2d(self.evaluate(t))
        lines = []
        lab = kwargs.pop("label")
        for i, yi in enumerate(y):
            lines += ax.plot(t, yi, label=lab if self.n_dof == 1 else f"{lab}, x{i + 1}",
                             **kwargs)
        ax.set_xlabel("t")
        ax.set_ylabel("x" if self.n_dof > 1 or isinstance(self.system, ForcedMDOF)
                      else self.system.states[0])
        return lines


def _ode_of(system):
    return system.to_system() if isinstance(system, ForcedMDOF) else system


def _max_abs(z, H, nu, Omega):
    """max_t abs(u(t)): the largest of 32 (H + 1) samples, refined by Newton on u'(t) = 0."""
    n = max(256, 32 * (H + 1))
    C = np.zeros(n // 2 + 1, dtype=complex)
    C[0] = n * z[0]
    C[1:H + 1] = 0.5 * n * (z[1::2] - 1j * z[2::2])
    y = np.fft.irfft(C, n=n)
    i = int(np.argmax(np.abs(y)))
    w = Omega / nu
    kw = w * np.arange(1, H + 1)
    a, b = z[1::2], z[2::2]
    t = i * (2 * np.pi / w) / n
    best = abs(y[i])
    for _ in range(3):
        c, s = np.cos(kw * t), np.sin(kw * t)
        d1 = float(c @ (kw * b) - s @ (kw * a))
        d2 = float(-(c @ (kw**2 * a) + s @ (kw**2 * b)))
        if d2 == 0:
            break
        t -= d1 / d2
    val = abs(float(z[0] + np.cos(kw * t) @ a + np.sin(kw * t) @ b))
    return max(val, best) if abs(val - best) < 1e-2 * max(best, 1e-300) else best


def _harmonic_amplitudes(z):
    return np.concatenate([[abs(z[0])], np.hypot(z[1::2], z[2::2])])


def _solution(aft, Omega, z, success, status, msg, res, tol=1e-10):
    n, H, nu = aft.n, aft.H, aft.nu
    Z = z.reshape(n, -1)
    finite = np.all(np.isfinite(z))
    amps = np.array([_harmonic_amplitudes(r) for r in Z])
    mx = np.array([_max_abs(r, H, nu, Omega) if finite else np.nan for r in Z])
    one = n == 1
    return HarmonicBalanceSolution(
        system=aft.at(Omega), Omega=float(Omega), n_harmonics=H, subharmonic=nu,
        coefficients=z if one else Z, harmonic_amplitudes=amps[0] if one else amps,
        max_amplitude=float(mx[0]) if one else mx, success=success, status=status,
        message=msg, residual_norm=res, nfev=aft.nfev, n_time=aft.N, param=aft.param,
        n_dof=n, period_multiple=_period_multiple(n, nu, z, tol) if finite else nu)


def solve_harmonic_balance(system, Omega=None, n_harmonics=5, x0=None, *, param=None,
                           subharmonic=1, n_time=None, tol=1e-10, max_iter=200):
    r"""Periodic response of a forced oscillator by multi-harmonic balance (AFT).

    For a periodically forced system in second-order form -- states :math:`(u, v)` with
    :math:`\dot u = v`, :math:`\dot v = g(t, u, v)` (e.g. :class:`~nvlib.models.Duffing`),
    states in pairs :math:`(x_i, v_i)` for several degrees of freedom (e.g.
    :class:`~nvlib.models.TunedAbsorber`), or a :class:`ForcedMDOF`
    :math:`\mathbf M\ddot{\mathbf x} + \mathbf C\dot{\mathbf x} + \mathbf K\mathbf x +
    \mathbf f_{nl}(\mathbf x, \dot{\mathbf x}) = \mathbf f(t)` -- each coordinate is the
    truncated Fourier series

    .. math::

        u(t) = c_0 + \sum_{k=1}^{H}\bigl[a_k\cos k\omega t + b_k\sin k\omega t\bigr],
        \qquad \omega = \Omega/\nu,

    and the residual :math:`r(t)` of the equations of motion is required to be orthogonal
    to the :math:`2H + 1` basis functions (Galerkin):

    .. math::

        R_0 = \frac1{T}\int_0^{T} r\,dt = 0, \quad
        R_{a_k} = \frac2{T}\int_0^{T} r\cos k\omega t\,dt = 0, \quad
        R_{b_k} = \frac2{T}\int_0^{T} r\sin k\omega t\,dt = 0,

    :math:`T = 2\pi\nu/\Omega`.  **Alternating frequency-time (AFT)**: the linear terms
    are exact in the coefficients; the nonlinear force is evaluated on N equally spaced
    times of the period (one vectorised call) and projected back, exactly for a polynomial
    nonlinearity of degree d when :math:`N > (d + 1)H` (Cameron & Griffin 1989).  The
    balance equations are solved by :func:`scipy.optimize.root` (MINPACK ``hybr``) with
    the analytic Jacobian

    .. math::

        \frac{\partial R}{\partial z_j} = \mathcal P\bigl[\mathbf M\ddot\phi_j
          + (\mathbf C + \mathbf q_v)\dot\phi_j + (\mathbf K + \mathbf q_x)\phi_j\bigr],

    :math:`\phi_j` the basis functions and :math:`\mathcal P` the same projection
    (:math:`\mathbf q_x, \mathbf q_v` from the system's analytic Jacobian, or central
    differences).

    ``subharmonic=nu`` looks for a response of period :math:`\nu\,2\pi/\Omega`: the
    harmonics are multiples of :math:`\Omega/\nu` and the forcing is harmonic
    :math:`\nu`.  A harmonic solution (only multiples of :math:`\nu` non-zero) also
    solves these equations, so start from a guess with a :math:`\Omega/\nu` component.

    Parameters
    ----------
    system : System or ForcedMDOF
        Periodically forced, second-order form.
    Omega : float, optional
        Forcing frequency in rad/s (> 0); default the system's current value.
    n_harmonics : int
        H >= ``subharmonic``: highest harmonic of :math:`\Omega/\nu` kept.
    x0 : array_like or HarmonicBalanceSolution, optional
        Initial coefficients :math:`[c_0, a_1, b_1, \dots, a_H, b_H]` of each DOF (shape
        (2H + 1,) for one DOF, (n_dof, 2H + 1) or flat for several; default zeros:
        Newton's first step is then the linear response).  A solution with other H is
        padded or truncated, one with subharmonic m dividing ``subharmonic`` is remapped.
    param : str, optional
        Name of the forcing-frequency parameter; default: the parameter whose value
        :math:`\Omega` gives ``system.period`` = :math:`2\pi/\Omega` (``"omega"`` for
        :class:`~nvlib.models.Duffing`, ``"Omega"`` for the Nayfeh-form models, for
        ``Oscillator.to_system`` of :mod:`nvlib.perturbation` and for a ForcedMDOF).
    subharmonic : int
        :math:`\nu` >= 1.
    n_time : int, optional
        Time samples per period (>= 4H + 2); default max(64, 8(H + 1)), alias-free for
        nonlinearities up to degree 7.
    tol : float
        Convergence: :math:`\max_i\lvert R_i\rvert \le` tol :math:`\cdot\max(1,
        \max_i\lvert z_i\rvert)`.
    max_iter : int
        Largest number of residual evaluations of the root finder, times (2H + 2).

    Returns
    -------
    HarmonicBalanceSolution
        Non-convergence is reported by ``success=False`` and ``status``, not raised.

    Raises
    ------
    ValueError
        For a system not of second-order form or not forced, an unknown ``param``,
        ``n_harmonics`` < 1 or < ``subharmonic``, a ForcedMDOF ``forcing`` on a harmonic
        that ``n_harmonics`` cannot represent, ``Omega`` not > 0, a wrong ``x0`` shape,
        ``n_time`` too small (aliasing) or ``tol`` outside (0, 1).

    Notes
    -----
    References: Nayfeh & Mook (1979), sec. 4.1.3 and 4.2 (one-term HB); Cameron & Griffin
    (1989), *J. Appl. Mech.* 56, 149-154 (AFT); Krack & Gross (2019), *Harmonic Balance
    for Nonlinear Vibration Problems*, ch. 2-4.  With H = 1 and the Duffing cubic the
    result is the classical one-term balance of :func:`duffing_frequency_response`
    exactly; for smooth nonlinearities the error decreases geometrically with H.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    >>> hb = nv.solve_harmonic_balance(duff, 1.2, n_harmonics=5)
    >>> hb.status, round(hb.amplitude(1), 6), round(hb.amplitude(3), 6)
    ('converged', 0.496631, 0.000775)
    """
    param = _forcing_param(system, param)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    if Omega is None:
        Omega = system.params[param]
    Omega = check_real("Omega", Omega, 0, low_open=True)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    max_iter = check_iterations(max_iter)
    aft = _AFT(system, param, H, nu, N)
    z0 = _coefficient_vector(x0, H, nu, n=aft.n)
    return _solve(aft, Omega, z0, tol, max_iter)


def _newton(aft, Omega, z0, tol, n_iter):
    """Plain Newton from a non-zero guess: (z, R) when it converges while contracting,
    else None (the caller falls back to MINPACK's hybrid method)."""
    z = z0.copy()
    prev = np.inf
    for _ in range(n_iter + 1):
        r, X, V = aft.residual(z, Omega)
        res = float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else np.inf
        if res <= tol * max(1.0, float(np.max(np.abs(z)))):
            try:                               # one more step: round-off, as MINPACK's xtol
                z1 = z - np.linalg.solve(aft.jacobian(z, Omega, X, V), r)
                r1 = aft.residual(z1, Omega)[0]
                if np.max(np.abs(r1)) <= res:
                    return z1, r1
            except np.linalg.LinAlgError:
                pass
            return z, r
        if not res < 0.5 * prev:
            return None
        prev = res
        try:
            z = z - np.linalg.solve(aft.jacobian(z, Omega, X, V), r)
        except np.linalg.LinAlgError:
            return None
    return None


#: an iterate larger than this many times the scale of the guess and of its first Newton
#: correction (the linear response from a zero guess) is a runaway: no solution near it
_RUNAWAY = 1e4


class _Stop(Exception):
    """Raised inside the root finder's residual to end a runaway or non-finite iteration."""

    def __init__(self, status, message, z):
        super().__init__(message)
        self.status, self.message, self.z = status, message, z


def _runaway_scale(aft, Omega, z0):
    """(scale, R(z0), J(z0)): scale = max(1, max abs(z0), max abs(first Newton correction
    from z0)), the size a solution near the guess can be expected to have (from zeros, the
    linear response)."""
    r, X, V = aft.residual(z0, Omega)
    J = aft.jacobian(z0, Omega, X, V)
    big = 0.0
    with np.errstate(all="ignore"):
        try:
            dz = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            try:
                dz = np.linalg.lstsq(J, -r, rcond=None)[0]
            except (np.linalg.LinAlgError, ValueError):
                dz = np.zeros(1)
    if np.all(np.isfinite(dz)):
        big = float(np.max(np.abs(dz)))
    return max(1.0, float(np.max(np.abs(z0))), big), r, J


def _runaway_message(zmax, scale):
    return (f"the iterate ran away to max |z| = {zmax:.3g}, more than {_RUNAWAY:.0e} times "
            f"the scale {scale:.3g} of the guess and its first Newton correction: no periodic "
            "solution near the guess (e.g. a mean force the restoring force cannot balance).")


def _period_multiple(n, nu, z, tol):
    """The solution's period in forcing periods: nu / g, g the greatest common divisor of
    nu and the harmonics (of Omega/nu) whose amplitude exceeds 1e3 tol max(1, max abs(z))."""
    from math import gcd
    if nu == 1:
        return 1
    Z = np.asarray(z, float).reshape(n, -1)
    amp = np.max(np.hypot(Z[:, 1::2], Z[:, 2::2]), axis=0)
    thr = 1e3 * tol * max(1.0, float(np.max(np.abs(z))))
    g = nu
    for k in np.flatnonzero(amp > thr) + 1:
        g = gcd(g, int(k))
    return nu // g


def _solve(aft, Omega, z0, tol, max_iter):
    from scipy.optimize import root
    sol = None
    msg = ""
    stop = None
    fast = _newton(aft, Omega, z0, tol, min(8, max_iter)) if np.any(z0 != 0) else None
    if fast is not None:
        z = fast[0]
    else:
        scale0, r0, J0 = _runaway_scale(aft, Omega, z0)
        limit = _RUNAWAY * scale0
        fj0 = aft.fun_and_jac(Omega)
        first = [True]

        def fj(z_):                                   # cheap checks: every iterate
            zmax = float(np.abs(z_).max())
            if not zmax <= limit:
                raise _Stop("runaway", _runaway_message(zmax, scale0), z_.copy())
            if first[0] and np.array_equal(z_, z0):       # hybr starts where we looked
                first[0] = False
                r_, J_ = r0, J0
            else:
                r_, J_ = fj0(z_)
            if not np.isfinite(r_).all():
                raise _Stop("non_finite", "the balance residual is not finite at an iterate "
                            f"with max |z| = {zmax:.3g} (the nonlinear force overflows or is "
                            "undefined there).", z_.copy())
            return r_, J_

        try:
            sol = root(fj, z0, jac=True, method="hybr",
                       options={"xtol": 1e-13, "maxfev": max_iter * (aft.M + 1)})
            z = np.asarray(sol.x, dtype=float)
        except _Stop as exc:
            stop, z = exc, exc.z
        except (ValueError, np.linalg.LinAlgError, FloatingPointError) as exc:
            z = z0.copy()
            msg = f"the root finder failed: {exc}"
    if stop is not None:
        with np.errstate(all="ignore"):
            r = aft.residual(z, Omega)[0]
        res = float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else np.inf
        return _solution(aft, Omega, z, False, stop.status, stop.message, res)
    r = aft.residual(z, Omega)[0]
    res = float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else np.inf
    scale = max(1.0, float(np.max(np.abs(z)))) if np.all(np.isfinite(z)) else 1.0
    if not np.isfinite(res):
        status, success = "non_finite", False
        msg = "the balance residual is not finite (the iterate diverged)."
    elif res <= tol * scale:
        status, success = "converged", True
        msg = f"converged, max |R| = {res:.3g}" + _period_note(aft, z, tol)
    elif sol is None:
        status, success = "failed", False
        msg = f"no convergence (max |R| = {res:.3g} > tol): {msg}"
    elif sol.status == 2:
        status, success = "max_iter", False
        msg = (f"no convergence in {sol.nfev} residual evaluations (max |R| = {res:.3g} > "
               f"tol): raise `max_iter`.")
    else:
        status, success = "stagnated", False
        said = (" ".join(sol.message.split()) if sol.status != 1 else
                "its step test passed, the residual test did not.")
        msg = (f"Newton (MINPACK hybr) stagnated at max |R| = {res:.3g} > tol = "
               f"{tol * scale:.3g}: {said} The residual has a non-zero local minimum "
               "here: no periodic solution near the guess.")
    return _solution(aft, Omega, z, success, status, msg, res, tol)


def _period_note(aft, z, tol):
    """The period check of a converged solution, as the end of its message."""
    m = _period_multiple(aft.n, aft.nu, z, tol)
    nu = aft.nu
    if m == nu:
        return (f"; period {nu} forcing period(s)." if nu > 1 else
                "; period = the forcing period.")
    return (f"; its period is {m} forcing period(s), not the {nu} sought (subharmonic={nu}): "
            f"the harmonics of Omega/{nu} that are not multiples of {nu // m} vanish, e.g. the "
            f"harmonic solution; start from a guess with an Omega/{nu} component.")


@dataclass(frozen=True, repr=False)
class HarmonicBalanceResponse(ResponseCurve):
    r"""A response curve traced by :func:`harmonic_balance_response` (in the forcing
    frequency) or :func:`harmonic_balance_branch` (in any parameter).

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`):
    ``param``, ``values``, ``amplitude`` (= ``max_amplitude`` of DOF ``dof``), ``stable``,
    ``special_points``, ``amplitudes_at``, ``stable_at``, ``state_at`` (a
    :class:`HarmonicBalanceSolution` re-solved at the value from the interpolated
    coefficients), ``fold_window``, ``peak``, ``plot``.

    Attributes
    ----------
    Omega : ndarray, shape (n_points,)
        Forcing frequency at each point (branch order, folds included).
    coefficients : ndarray, shape (2H + 1, n_points), or (n_dof, 2H + 1, n_points)
        Fourier coefficients :math:`[c_0, a_1, b_1, \dots]` of each point.
    harmonic_amplitudes : ndarray, shape (H + 1, n_points) or (n_dof, H + 1, n_points)
    max_amplitude : ndarray, shape (n_points,) or (n_dof, n_points)
        :math:`\max_t\lvert x_i(t)\rvert` at each point.
    stable : ndarray of bool, shape (n_points,)
        From the Floquet exponents (all False when ``stability=None``: unknown).
    multipliers : ndarray, shape (2 n_dof, n_points)
        Floquet multipliers, :math:`e^{\lambda T}` of Hill's exponents or from the
        monodromy (NaN when not computed).
    exponents : ndarray, shape (2 n_dof, n_points)
        Hill's Floquet exponents (NaN unless ``stability="hill"``).
    special_points : tuple of SpecialPoint
        Folds (``kind="fold"``, where the balance Jacobian is singular and the branch
        turns back) and branch points of the balance equations, in branch order; ``u``
        holds the (flat) coefficients, ``amplitude`` max abs(x_dof(t)).
    n_harmonics, subharmonic, param : as passed
    success, status, message : from :func:`nvlib.continuation.continuation`, or (an
        empty curve) the status and reason of the failed balance at the start point
    n_dof : int
    dof : int
        The DOF whose amplitude is ``amplitude`` (0-based).
    lam : ndarray or None
        Values of ``param`` when it is not the forcing frequency (else None and
        ``values`` is ``Omega``).
    forcing_param : str
        Name of the forcing frequency parameter.
    """

    Omega: np.ndarray
    coefficients: np.ndarray
    harmonic_amplitudes: np.ndarray
    max_amplitude: np.ndarray
    stable: np.ndarray
    multipliers: np.ndarray
    special_points: tuple
    n_harmonics: int
    subharmonic: int
    param: str
    success: bool
    status: str
    message: str
    system: object = None
    n_time: int = 0
    n_dof: int = 1
    dof: int = 0
    exponents: np.ndarray = None
    lam: np.ndarray = None
    forcing_param: str = None

    def __post_init__(self):
        H, nu = self.n_harmonics, self.subharmonic
        L = 2 * H + 1
        fixed_W = None if self.lam is None or not self.Omega.size else float(self.Omega[0])
        object.__setattr__(self, "special_points", tuple(
            replace(sp, amplitude=_max_abs(np.asarray(sp.u)[self.dof * L:(self.dof + 1) * L],
                                           H, nu, sp.lam if fixed_W is None else fixed_W))
            for sp in self.special_points))

    def __repr__(self):
        f = ", ".join(f"{w:.6g}" for w in sorted(sp.value for sp in self.special("fold")))
        return (f"HarmonicBalanceResponse(H={self.n_harmonics}, "
                + (f"{self.n_dof} DOF, " if self.n_dof > 1 else "")
                + f"{self.Omega.size} points, folds at {self.param} = [{f}], "
                f"status={self.status!r})")

    @property
    def values(self):
        """The continued parameter's values (the forcing frequencies ``Omega`` for a
        frequency response)."""
        return self.Omega if self.lam is None else self.lam

    @property
    def amplitude(self):
        """max abs(x(t)) of DOF ``dof`` along the branch."""
        return self.max_amplitude if self.n_dof == 1 else self.max_amplitude[self.dof]

    def harmonic(self, k=1, dof=None):
        """Amplitude of harmonic k of DOF ``dof`` (default ``self.dof``) along the branch
        (k = 0: abs(c0)), shape (n_points,)."""
        k = int(check_real("k", k, 0, self.n_harmonics))
        if self.n_dof == 1:
            return self.harmonic_amplitudes[k].copy()
        d = self.dof if dof is None else int(check_real("dof", dof, 0, self.n_dof - 1))
        return self.harmonic_amplitudes[d, k].copy()

    def _flat(self, i):
        return np.asarray(self.coefficients).reshape(-1, self.n_points)[:, i]

    def _system_at(self, i, value=None):
        fp = self.forcing_param or self.param
        ch = {fp: float(self.Omega[i])}
        if self.lam is not None:
            ch[self.param] = float(self.lam[i] if value is None else value)
        return self.system.with_params(**ch)

    def solution(self, i):
        """The :class:`HarmonicBalanceSolution` at branch point i."""
        i = int(check_real("i", i, -self.n_points, self.n_points - 1))
        z = self._flat(i).copy()
        W = float(self.Omega[i])
        one = self.n_dof == 1
        return HarmonicBalanceSolution(
            system=self._system_at(i), Omega=W,
            n_harmonics=self.n_harmonics, subharmonic=self.subharmonic,
            coefficients=z if one else z.reshape(self.n_dof, -1),
            harmonic_amplitudes=self.harmonic_amplitudes[..., i].copy(),
            max_amplitude=(float(self.max_amplitude[i]) if one
                           else self.max_amplitude[:, i].copy()),
            success=True, status="converged", message="point of a continued branch.",
            residual_norm=np.nan, nfev=0, n_time=self.n_time,
            param=self.forcing_param or self.param, n_dof=self.n_dof,
            period_multiple=_period_multiple(self.n_dof, self.subharmonic, z, 1e-10))

    def _state(self, i, s, value):
        z = self._flat(i) + s * (self._flat(i + 1) - self._flat(i))
        N = self.n_time or max(64, 8 * (self.n_harmonics + 1))
        if self.lam is None:
            aft = _AFT(self.system, self.param, self.n_harmonics, self.subharmonic, N)
            return _solve(aft, float(value), z, 1e-10, 200)
        sys_ = self._system_at(i, value)
        aft = _AFT(sys_, self.forcing_param, self.n_harmonics, self.subharmonic, N)
        return _solve(aft, float(self.Omega[i]), z, 1e-10, 200)

    def _y(self, y, dof=None):
        d = self.dof if dof is None else int(check_real("dof", dof, 0, self.n_dof - 1))
        if isinstance(y, str):
            if y != "max":
                raise ValueError(f"`y` must be 'max' or a harmonic number, got {y!r}.")
            if self.n_dof == 1:
                return self.max_amplitude, "max |u(t)|"
            return self.max_amplitude[d], f"max |x{d + 1}(t)|"
        return self.harmonic(y, dof=d), f"amplitude of harmonic {int(y)}"

    def amplitudes_at(self, value, y="max"):
        """All values of ``y`` on the branch at one parameter value (interpolated),
        ascending: ``"max"`` (max abs(u(t))) or a harmonic number k."""
        value = self._check_value(value)
        return branch_values_at(self.values, self._y(y)[0], value)

    def plot(self, ax=None, y="max", color=None, label=None, annotate=True, dof=None,
             **kwargs):
        """Draw the response: stable solid, unstable dashed; folds marked.

        ``y``: ``"max"`` (max abs(u(t))) or a harmonic number k (its amplitude), of DOF
        ``dof`` (default ``self.dof``).  Without stability (``stability=None``) the whole
        branch is drawn solid.  Returns the list of artists.
        """
        from .plotting import get_ax, plot_branch
        ax = get_ax(ax)
        vals, ylabel = self._y(y, dof)
        d = self.dof if dof is None else int(dof)
        if label is None:
            label = f"harmonic balance, H = {self.n_harmonics}"
        known = self.multipliers.size and not np.all(np.isnan(self.multipliers))
        stable = self.stable if known else np.ones(self.n_points, dtype=bool)
        artists = plot_branch(self.values, vals, stable, ax=ax, color=color, label=label,
                              **kwargs)
        if annotate:
            col = artists[0].get_color() if artists else color
            L = 2 * self.n_harmonics + 1
            for sp in self.special("fold"):
                zz = np.asarray(sp.u)[d * L:(d + 1) * L]
                W = sp.lam if self.lam is None else float(self.Omega[0])
                yy = (_max_abs(zz, self.n_harmonics, self.subharmonic, W) if y == "max"
                      else float(_harmonic_amplitudes(zz)[int(y)]))
                artists += ax.plot([sp.lam], [yy], "o", color=col, markerfacecolor="white",
                                   markersize=6, zorder=5)
        if self.lam is None:
            sym = "Ω" if self.param in ("omega", "Omega") else self.param
            ax.set_xlabel(f"forcing frequency {sym}")
        else:
            ax.set_xlabel(self.param)
        ax.set_ylabel(ylabel)
        return artists


def _stability_arrays(aft, Z, W, stability, frtol, fixed_sys=None):
    """(stable, multipliers (2n, N), exponents (2n, N)) along the branch."""
    n, npt = aft.n, W.size
    mult = np.full((2 * n, npt), np.nan + 0j)
    expo = np.full((2 * n, npt), np.nan + 0j)
    stable = np.zeros(npt, dtype=bool)
    if stability == "hill":
        for i in range(npt):
            ex = aft.hill(Z[:, i], W[i])[0]
            expo[:, i] = ex
            T = aft.nu * 2 * np.pi / W[i]
            mult[:, i] = np.exp(ex * T)
            stable[i] = bool(np.all(ex.real < 0))
    elif stability == "floquet":
        from .floquet import monodromy
        for i in range(npt):
            sol = _solution(aft, W[i], Z[:, i], True, "converged", "", 0.0)
            s = sol.ode_system()
            fl = monodromy(s, sol.state0, aft.nu * 2 * np.pi / W[i], rtol=frtol,
                           atol=1e-3 * frtol, autonomous=False)
            mult[:, i] = fl.multipliers
            stable[i] = fl.stable
    return stable, mult, expo


def _response(aft, br, stability, frtol, system, param, dof, lam=None, Omega_fixed=None,
              forcing_param=None):
    n, H, nu = aft.n, aft.H, aft.nu
    Z = br.u
    W = br.lam if lam is None else np.full(br.lam.size, float(Omega_fixed))
    npt = W.size
    Zr = Z.reshape(n, 2 * H + 1, npt)
    amps = np.array([[_harmonic_amplitudes(Zr[d, :, i]) for i in range(npt)]
                     for d in range(n)]).reshape(n, npt, H + 1).transpose(0, 2, 1)
    mx = np.array([[_max_abs(Zr[d, :, i], H, nu, W[i]) for i in range(npt)]
                   for d in range(n)]).reshape(n, npt)
    if lam is None:
        stable, mult, expo = _stability_arrays(aft, Z, W, stability, frtol)
    else:
        stable = np.zeros(npt, bool)
        mult = np.full((2 * n, npt), np.nan + 0j)
        expo = np.full((2 * n, npt), np.nan + 0j)
        if stability is not None:
            for i in range(npt):
                a_i = lam(br.lam[i])
                s, m, e = _stability_arrays(a_i, Z[:, i:i + 1], W[i:i + 1], stability, frtol)
                stable[i], mult[:, i], expo[:, i] = s[0], m[:, 0], e[:, 0]
    specials = [sp for sp in br.special_points if sp.kind in ("fold", "branch point")]
    one = n == 1
    return HarmonicBalanceResponse(
        Omega=W, coefficients=Z.copy() if one else Zr.copy(),
        harmonic_amplitudes=amps[0] if one else amps, max_amplitude=mx[0] if one else mx,
        stable=stable, multipliers=mult, special_points=specials, n_harmonics=H,
        subharmonic=nu, param=param, success=br.success, status=br.status,
        message=br.reason, system=system, n_time=aft.N, n_dof=n, dof=dof, exponents=expo,
        lam=None if lam is None else br.lam.copy(), forcing_param=forcing_param)


def _check_steps(ds, ds_max, max_steps):
    """``ds`` > 0, ``ds_max`` >= ``ds`` and ``max_steps`` of a continued response curve."""
    ds = check_real("ds", ds, 0, low_open=True)
    return ds, check_real("ds_max", ds_max, ds), check_iterations(max_steps, "max_steps")


def _check_stability_args(stability, floquet_rtol):
    if stability not in ("hill", "floquet", None):
        raise ValueError(f"`stability` must be 'hill', 'floquet' or None, got {stability!r}.")
    return check_real("floquet_rtol", floquet_rtol, 0, 1e-3, low_open=True)


def harmonic_balance_response(system, Omega_range, n_harmonics=5, x0=None, *, param=None,
                              subharmonic=1, Omega0=None, direction=+1, n_time=None,
                              stability="hill", dof=0, ds=0.01, ds_max=0.05, max_steps=2000,
                              tol=1e-10, floquet_rtol=1e-8):
    r"""Frequency response by harmonic balance and pseudo-arclength continuation.

    The balance equations :math:`\mathbf R(\mathbf z, \Omega) = \mathbf 0` of
    :func:`solve_harmonic_balance` (n (2H + 1) equations in the coefficients
    :math:`\mathbf z`) are followed in the forcing frequency with
    :func:`nvlib.continuation.continuation` (Keller's pseudo-arclength method on
    :math:`(\mathbf z, \Omega)`), with the analytic :math:`\mathbf R_{\mathbf z}` and the
    analytic frequency derivative

    .. math::

        \mathbf R_\Omega = \frac1\nu\Bigl[2\omega\,(\mathbf M\otimes\mathbf D^2)\mathbf z
          + (\mathbf C\otimes\mathbf D)\mathbf z
          + \mathcal P\bigl(\mathbf q_v\,\mathbf x_\tau\bigr)\Bigr]

    (D the derivative in :math:`\tau = \omega t` on the coefficients): on the grid
    :math:`\tau_j` the nonlinear force does not depend on :math:`\Omega` when the system's
    rule depends on it only through :math:`\Omega t` (checked once; otherwise a central
    difference of that term).  The branch is followed round its folds and the unstable
    middle branch is traced too; folds are located where :math:`\det\mathbf R_{\mathbf
    z}` and :math:`d\Omega/ds` change sign together (refined by Brent's method along the
    branch, exact to the corrector tolerance).

    **Stability by Hill's method** (``stability="hill"``, default): with
    :math:`\mathbf y = e^{\lambda t}\mathbf p(t)` in the variational equation
    :math:`\mathbf M\ddot{\mathbf y} + (\mathbf C + \mathbf q_v)\dot{\mathbf y}
    + (\mathbf K + \mathbf q_x)\mathbf y = \mathbf 0` and :math:`\mathbf p` expanded in
    the same harmonics, the Galerkin projection gives the quadratic eigenproblem

    .. math::

        \bigl[\mathbf R_{\mathbf z} + \lambda\,\boldsymbol\Delta_1
          + \lambda^2\,\mathbf M\otimes\mathbf I\bigr]\mathbf p = \mathbf 0,\qquad
        \boldsymbol\Delta_1 = 2\omega\,\mathbf M\otimes\mathbf D + \mathbf C\otimes\mathbf I
          + \mathcal P[\mathbf q_v\,\cdot\,],

    whose matrices are pieces of the Jacobian the solver already has (no integration).
    Of its 2n(2H + 1) eigenvalues, 2n are the Floquet exponents; the others are copies
    :math:`\lambda + ik\omega` with eigenvectors shifted by k harmonics.  The 2n kept are
    those whose eigenvectors are **most centred** on the harmonic index 0 (smallest mean
    index of the complex Fourier coefficients, Lazarus & Thomas 2010), each family once;
    this is where the truncation is most accurate and, unlike "smallest imaginary part",
    it does not hesitate between two copies with :math:`|\mathrm{Im}\,\lambda| = \omega/2`
    near a period doubling.  Stable when every kept exponent has a negative real part;
    ``multipliers`` are :math:`e^{\lambda T}`.  ``stability="floquet"`` integrates the
    monodromy of each point instead (:func:`nvlib.floquet.monodromy`, slower; the
    cross-check), ``None`` skips stability.

    Parameters
    ----------
    system : System or ForcedMDOF
        As for :func:`solve_harmonic_balance`.
    Omega_range : (float, float)
        Window of forcing frequencies, 0 < low < high (rad/s).
    n_harmonics : int
        H >= ``subharmonic``.
    x0 : array_like or HarmonicBalanceSolution, optional
        Guess of the coefficients at the start (see :func:`solve_harmonic_balance`).
    param, subharmonic, n_time, tol
        As for :func:`solve_harmonic_balance`.
    Omega0 : float, optional
        Starting frequency inside ``Omega_range``; default its low end.
    direction : {+1, -1}
        Start towards increasing (+1) or decreasing (-1) Omega.
    stability : {"hill", "floquet", None}
    dof : int
        Degree of freedom (0-based) whose amplitude is the curve's ``amplitude``.
    ds, ds_max : float
        Initial and largest arclength step in :math:`(\mathbf z, \Omega)`.
    max_steps : int
        Largest number of continuation steps.
    floquet_rtol : float
        Relative tolerance of the monodromy integration (``stability="floquet"``).

    Returns
    -------
    HarmonicBalanceResponse
        A failure (no solution at the start, a step below the minimum) is reported by
        ``success``, ``status`` and ``message``.

    Raises
    ------
    ValueError
        For an empty, NaN or reversed ``Omega_range``, ``Omega0`` outside it, an unknown
        ``stability``, a ``dof`` out of range and the errors of
        :func:`solve_harmonic_balance`.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2)
    >>> fr = nv.harmonic_balance_response(duff, (0.8, 2.0), n_harmonics=3)
    >>> [round(sp.value, 4) for sp in fr.special("fold")]
    [1.2579, 1.1686]
    >>> bool(fr.stable[0]), bool(fr.stable[-1])
    (True, True)
    """
    from .continuation import continuation
    param = _forcing_param(system, param)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    ds, ds_max, max_steps = _check_steps(ds, ds_max, max_steps)
    rng = check_array("Omega_range", Omega_range, ndim=1, finite=False)
    if rng.shape != (2,) or not np.all(np.isfinite(rng)) or not 0 < rng[0] < rng[1]:
        raise ValueError(f"`Omega_range` must be (low, high) with 0 < low < high, finite, "
                         f"got {Omega_range!r}.")
    lo, hi = float(rng[0]), float(rng[1])
    Omega0 = lo if Omega0 is None else check_real("Omega0", Omega0, lo, hi)
    if direction not in (1, -1):
        raise ValueError(f"`direction` must be +1 or -1, got {direction!r}.")
    frtol = _check_stability_args(stability, floquet_rtol)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    aft = _AFT(system, param, H, nu, N)
    dof = int(check_real("dof", dof, 0, aft.n - 1))
    z0 = _coefficient_vector(x0, H, nu, n=aft.n)
    start = _solve(aft, Omega0, z0, tol, 200)
    if not start.success:
        return _empty_response(system, H, nu, param, N, aft.n,
                               f"no balance solution at the start {param} = {Omega0:g}: "
                               f"{start.message}", start.status)

    def F(z, lam):
        return aft.residual(z, lam)[0]

    def jac(z, lam):
        return aft.jacobian(z, lam, with_Omega=True)

    z_start = np.asarray(start.coefficients, float).ravel()
    br = continuation(F, z_start, Omega0, jac=jac, lam_range=(lo, hi),
                      kind="equilibrium", ds=ds, ds_min=min(1e-7, ds), ds_max=ds_max,
                      max_steps=max_steps, direction=direction,
                      tol=tol * max(1.0, float(np.max(np.abs(z_start)))), param_name=param)
    return _response(aft, br, stability, frtol, system, param, dof)


def harmonic_balance_branch(system, param, lam_range, x0=None, *, Omega=None, n_harmonics=5,
                            subharmonic=1, lam0=None, direction=+1, n_time=None,
                            stability="hill", dof=0, ds=0.01, ds_max=0.05, max_steps=2000,
                            tol=1e-10, floquet_rtol=1e-8):
    r"""Harmonic-balance solutions continued in any parameter at a fixed forcing frequency.

    The forcing-amplitude response (``param="amplitude"`` of a :class:`ForcedMDOF`,
    ``"gamma"`` of a :class:`~nvlib.models.Duffing`, ...) by the same continuation and
    stability as :func:`harmonic_balance_response` (a frequency ``param`` is passed on
    to it).  For a ForcedMDOF the derivative in ``amplitude`` is the forcing vector
    itself (exact); for a System's parameter it is a central difference.

    Parameters
    ----------
    system : System or ForcedMDOF
    param : str
        The continued parameter.
    lam_range : (float, float)
        Its interval; the continuation starts at ``lam0`` (default the low end).
    x0 : array_like or HarmonicBalanceSolution, optional
    Omega : float, optional
        Forcing frequency (default the system's).
    n_harmonics, subharmonic, n_time, stability, dof, ds, ds_max, max_steps, tol, floquet_rtol
        As for :func:`harmonic_balance_response`.
    lam0 : float, optional
    direction : {+1, -1}

    Returns
    -------
    HarmonicBalanceResponse
        ``values`` (= ``lam``) are the parameter values, ``Omega`` constant.

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.05, omega=1.2)
    >>> br = nv.harmonic_balance_branch(duff, "gamma", (0.05, 0.4), n_harmonics=3)
    >>> len(br.special("fold"))
    2
    """
    from .continuation import continuation
    fp = _forcing_param(system, None)
    if param == fp:
        return harmonic_balance_response(
            system, lam_range, n_harmonics, x0, param=fp, subharmonic=subharmonic,
            Omega0=lam0, direction=direction, n_time=n_time, stability=stability, dof=dof,
            ds=ds, ds_max=ds_max, max_steps=max_steps, tol=tol, floquet_rtol=floquet_rtol)
    if param not in system.params:
        raise ValueError(f"Unknown parameter `param` = {param!r}; parameters are "
                         f"{tuple(system.params)}.")
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    ds, ds_max, max_steps = _check_steps(ds, ds_max, max_steps)
    lo, hi = (float(v) for v in check_array("lam_range", lam_range, ndim=1))
    if not lo < hi:
        raise ValueError(f"`lam_range` must be (low, high) with low < high, got {lam_range!r}.")
    lam0 = lo if lam0 is None else check_real("lam0", lam0, lo, hi)
    W = float(system.params[fp] if Omega is None else check_real("Omega", Omega, 0,
                                                                  low_open=True))
    frtol = _check_stability_args(stability, floquet_rtol)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    cache = {}

    def engine(lam):
        lam = float(lam)
        a = cache.get(lam)
        if a is None:
            if len(cache) > 8:
                cache.clear()
            a = cache[lam] = _AFT(system.with_params(**{param: lam, fp: W}), fp, H, nu, N)
        return a

    a0 = engine(lam0)
    dof = int(check_real("dof", dof, 0, a0.n - 1))
    start = _solve(a0, W, _coefficient_vector(x0, H, nu, n=a0.n), tol, 200)
    if not start.success:
        return _empty_response(system, H, nu, param, N, a0.n,
                               f"no balance solution at {param} = {lam0:g}: {start.message}",
                               start.status)
    analytic = isinstance(system, ForcedMDOF) and param == "amplitude"

    def F(z, lam):
        return engine(lam).residual(z, W)[0]

    def jac(z, lam):
        a = engine(lam)
        J = a.jacobian(z, W)
        if analytic:
            return np.column_stack([J, -a.fhat.ravel()])
        return J

    z_start = np.asarray(start.coefficients, float).ravel()
    br = continuation(F, z_start, lam0, jac=jac, lam_range=(lo, hi), kind="equilibrium",
                      ds=ds, ds_min=min(1e-7, ds), ds_max=ds_max, max_steps=max_steps,
                      direction=direction,
                      tol=tol * max(1.0, float(np.max(np.abs(z_start)))), param_name=param)
    return _response(a0, br, stability, frtol, system, param, dof, lam=engine,
                     Omega_fixed=W, forcing_param=fp)


def _empty_response(system, H, nu, param, N, n, message, status="failed"):
    e = np.zeros(0)
    one = n == 1
    return HarmonicBalanceResponse(
        Omega=e, coefficients=np.zeros((2 * H + 1, 0) if one else (n, 2 * H + 1, 0)),
        harmonic_amplitudes=np.zeros((H + 1, 0) if one else (n, H + 1, 0)),
        max_amplitude=e if one else np.zeros((n, 0)), stable=np.zeros(0, bool),
        multipliers=np.zeros((2 * n, 0), complex), special_points=[], n_harmonics=H,
        subharmonic=nu, param=param, success=False, status=status, message=message,
        system=system, n_time=N, n_dof=n, exponents=np.zeros((2 * n, 0), complex))


# ---------------------------------------------------------------------------------------
# Incremental harmonic balance (Lau & Cheung)
# ---------------------------------------------------------------------------------------
def harmonic_balance_residual(system, Omega, x, n_harmonics=5, *, param=None, subharmonic=1,
                              n_time=None):
    r"""The balance residual :math:`\mathbf R(\mathbf z, \Omega)` of
    :func:`solve_harmonic_balance` at the coefficients ``x`` (flat, DOF-major), for
    checks and teaching (e.g. a Jacobian by differences).

    Returns
    -------
    ndarray, shape (n_dof (2H + 1),)

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    >>> sol = nv.solve_harmonic_balance(duff, 1.2, n_harmonics=3)
    >>> bool(abs(nv.harmonic_balance_residual(duff, 1.2, sol.coefficients, 3)).max() < 1e-10)
    True
    """
    param = _forcing_param(system, param)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    Omega = check_real("Omega", Omega, 0, low_open=True)
    aft = _AFT(system, param, H, nu, N)
    z = _coefficient_vector(x, H, nu, name="x", n=aft.n)
    return aft.residual(z, Omega)[0]


@dataclass(frozen=True, repr=False)
class IncrementalHarmonicBalance(Result):
    r"""The outcome of :func:`incremental_harmonic_balance`: the converged solution and
    the record of the incremental (Newton) iterations.

    Attributes
    ----------
    solution : HarmonicBalanceSolution
        At the converged frequency.
    Omega : float
        Converged forcing frequency (moved by the arclength form).
    history : ndarray, shape (3, n_iterations + 1)
        Per iterate: max abs(R) (the corrective vector), max abs of the increment
        (0 for the start), the frequency.
    iterates : ndarray, shape (n_unknowns + 1, n_iterations + 1)
        The coefficients and the frequency of every iterate.
    jacobian : ndarray, shape (n_unknowns, n_unknowns)
        Lau and Cheung's incremental stiffness :math:`\mathbf K_{mc}` at the solution,
        assembled by quadrature of the incremental equation in time.
    dR_dOmega : ndarray, shape (n_unknowns,)
        :math:`\mathbf R_{mc}`, the derivative of the residual in Omega (so that the
        increments satisfy :math:`\mathbf K_{mc}\Delta\mathbf a = -\mathbf R -
        \mathbf R_{mc}\Delta\Omega`).
    arclength : float or None
        The arc length of the step (None for the frequency-incremental form).
    success, status, message : convergence of the iterations: ``status`` is
        ``"converged"`` (max abs(R) below ``tol``, and in the arclength form the arc
        length met; the message states the period found), ``"max_iter"``,
        ``"stagnated"`` (max abs(R) fell by less than 10 % in 7 iterations),
        ``"runaway"`` (the coefficients grew past 10^4 times the start and the first
        increment, or Omega fell below 1/100 of the previous point's: the period runs
        away), ``"period_collapsed"`` (Omega above 100 times the previous point's; for
        these two, ``solution`` is the last point evaluated with Omega in range),
        ``"singular"`` (K_mc singular) or ``"non_finite"``, as for :func:`nvlib.shoot`.
    """

    solution: object
    Omega: float
    history: np.ndarray
    iterates: np.ndarray
    jacobian: np.ndarray
    dR_dOmega: np.ndarray
    arclength: object
    success: bool
    status: str
    message: str

    def __repr__(self):
        return (f"IncrementalHarmonicBalance(Omega={self.Omega:.6g}, "
                f"{self.history.shape[1] - 1} iterations, status={self.status!r})")

    @property
    def n_iterations(self):
        return self.history.shape[1] - 1

    def plot(self, ax=None, **kwargs):
        """Residual of each iterate on a log scale (quadratic convergence); returns lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        r = np.maximum(self.history[0], 1e-17)
        kwargs.setdefault("marker", "o")
        lines = ax.semilogy(np.arange(r.size), r, **kwargs)
        ax.set_xlabel("iteration")
        ax.set_ylabel("max |R|")
        return lines


def _ihb_matrices(aft, z, Omega):
    r"""Lau-Cheung's K_mc, R and R_mc by quadrature of the incremental equation.

    With x = Phi a (Phi the harmonics sampled on tau), x' = omega Phi_tau a,
    x'' = omega^2 Phi_tautau a, the incremental equation
    omega^2 M dx'' + omega (C + q_v) dx' + (K + q_x) dx = -r - r_Omega dOmega
    is multiplied by each weight function and summed over the samples."""
    n, L = aft.n, aft.L
    w = Omega / aft.nu
    Phi, Phi1 = aft.E, aft.E1                  # (N, L)
    Phi2 = aft.E1 @ aft.D
    Wt = aft.P                                 # (L, N) quadrature weights of the Galerkin sums
    Z = z.reshape(n, L)
    X, V, A = Z @ Phi.T, w * (Z @ Phi1.T), w * w * (Z @ Phi2.T)
    Qx, Qv = aft.force.partials(Omega, X, V)
    q = aft.force.value(Omega, X, V)
    f = aft.scale * (aft.fhat @ Phi.T) if aft.scale else 0.0
    r = aft.mass @ A + aft.damping @ V + aft.stiffness @ X + q - f      # (n, N)
    K = np.zeros((n * L, n * L))
    for i in range(n):
        for l in range(n):
            op = (w * w * aft.mass[i, l] * Phi2 + w * (aft.damping[i, l] + Qv[i, l][:, None])
                  * Phi1 + (aft.stiffness[i, l] + Qx[i, l][:, None]) * Phi)
            K[i * L:(i + 1) * L, l * L:(l + 1) * L] = Wt @ op
    dr = (2 * w * (aft.mass @ (Z @ Phi2.T)) + aft.damping @ (Z @ Phi1.T)
          + np.einsum("ilt,lt->it", Qv, Z @ Phi1.T)) / aft.nu
    ex = aft.force.explicit_dOmega(Omega, X, V)
    if ex is not None:
        dr = dr + ex
    return K, (r @ Wt.T).ravel(), (dr @ Wt.T).ravel()


def incremental_harmonic_balance(system, Omega=None, n_harmonics=5, x0=None, *, param=None,
                                 subharmonic=1, n_time=None, previous=None, ds=None,
                                 direction=+1, tol=1e-10, max_iter=30):
    r"""Incremental harmonic balance (Lau & Cheung 1981): Newton increments on the Fourier
    coefficients, at a fixed frequency or with arclength control.

    The equations of motion, written in :math:`\tau = \omega t` (:math:`\omega = \Omega/\nu`),
    are linearised about the current iterate :math:`(\mathbf x_0 = \Phi\mathbf a_0,
    \Omega_0)`: with :math:`\mathbf x = \mathbf x_0 + \Delta\mathbf x`,
    :math:`\Omega = \Omega_0 + \Delta\Omega`,

    .. math::

        \omega^2\mathbf M\Delta\mathbf x'' + \omega(\mathbf C + \mathbf q_v)\Delta\mathbf x'
        + (\mathbf K + \mathbf q_x)\Delta\mathbf x = -\mathbf r - \mathbf r_\Omega\Delta\Omega,

    ( ' = d/dtau, r the residual of the iterate).  The Galerkin (Ritz) average of this
    equation over the harmonics gives Lau and Cheung's incremental relation

    .. math:: \mathbf K_{mc}\,\Delta\mathbf a = -\mathbf R - \mathbf R_{mc}\,\Delta\Omega .

    **Frequency-incremental form** (default): :math:`\Delta\Omega = 0`, iterate
    :math:`\Delta\mathbf a = -\mathbf K_{mc}^{-1}\mathbf R` at the fixed ``Omega``.
    **Arclength form** (``previous`` and ``ds`` given): :math:`\Omega` is an unknown too,
    with the arc-length constraint :math:`\lVert\mathbf a - \mathbf a_p\rVert^2 +
    (\Omega - \Omega_p)^2 = \Delta s^2` from the previous point p, linearised in each
    iteration: this is what passes a fold, where :math:`\mathbf K_{mc}` is singular.

    :math:`\mathbf K_{mc}` is the Jacobian :math:`\partial\mathbf R/\partial\mathbf a` of
    the harmonic-balance residual and :math:`\mathbf R_{mc} = \partial\mathbf
    R/\partial\Omega`: the incremental method *is* Newton's method on the balance
    equations (here assembled independently, by quadrature in time; the lecture checks
    both against differences of :func:`harmonic_balance_residual`).

    Parameters
    ----------
    system : System or ForcedMDOF
    Omega : float, optional
        The frequency (default the system's, or the starting guess of the arclength form).
    n_harmonics, param, subharmonic, n_time : as for :func:`solve_harmonic_balance`
    x0 : array_like or HarmonicBalanceSolution, optional
        Starting coefficients (the predictor of the arclength form, with ``Omega``: e.g.
        the secant through the last two points); default zeros, or in the arclength
        form the tangent predictor :math:`\mathbf K_{mc}\mathbf t_a = -\mathbf
        R_{mc}t_\Omega` from ``previous``.
    previous : HarmonicBalanceSolution, optional
        The last point of the curve (arclength form).
    ds : float, optional
        Arc length from ``previous`` (with ``previous``), > 0.
    direction : {+1, -1}
        Sense of the tangent predictor (increasing or decreasing Omega at the start).
    tol : float
        Convergence on max abs(R) (relative to max(1, max abs(a))).
    max_iter : int

    Returns
    -------
    IncrementalHarmonicBalance

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    >>> ihb = nv.incremental_harmonic_balance(duff, 1.2, n_harmonics=3)
    >>> ihb.status, round(ihb.solution.amplitude(1), 6)
    ('converged', 0.496631)
    """
    param = _forcing_param(system, param)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    if Omega is None:
        Omega = previous.Omega if previous is not None else system.params[param]
    Omega = check_real("Omega", Omega, 0, low_open=True)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    max_iter = check_iterations(max_iter)
    aft = _AFT(system, param, H, nu, N)
    arc = previous is not None or ds is not None
    if arc:
        if previous is None or ds is None:
            raise ValueError("the arclength form needs both `previous` and `ds`.")
        if not isinstance(previous, HarmonicBalanceSolution):
            raise ValueError("`previous` must be a HarmonicBalanceSolution.")
        ds = check_real("ds", ds, 0, low_open=True)
        zp = _coefficient_vector(previous, H, nu, name="previous", n=aft.n)
        Wp = previous.Omega
    W = float(Omega)
    if x0 is not None:
        z = _coefficient_vector(x0, H, nu, n=aft.n)
    elif arc:
        # tangent predictor from the previous point: K_mc t_a = -R_mc t_W, towards +Omega
        K, _, Rw = _ihb_matrices(aft, zp, Wp)
        t = np.append(np.linalg.lstsq(K, -Rw, rcond=None)[0], 1.0)
        t *= np.sign(direction) / np.linalg.norm(t)
        z, W = zp + ds * t[:-1], Wp + ds * t[-1]
    else:
        z = np.zeros(aft.M)
    its, hist = [np.append(z, W)], []
    status, msg = "max_iter", f"no convergence in {max_iter} iterations."
    step = 0.0
    scale0 = max(1.0, float(np.max(np.abs(z))))        # grows to the first increment below
    K = None
    z_ok, W_ok = (zp, Wp) if arc else (z, W)           # the last point evaluated
    for it in range(max_iter + 1):
        if arc and not 1e-2 * Wp <= W <= 1e2 * Wp:     # Omega leaves its range: stop first
            if W > 1e2 * Wp:
                status, msg = "period_collapsed", (
                    f"the frequency ran from {Wp:.6g} to {W:.3g}: the period 2 pi nu/Omega "
                    "collapses; no solution near the predictor, use a smaller `ds`.")
            else:
                status, msg = "runaway", (
                    f"the frequency fell from {Wp:.6g} to {W:.3g}: the period 2 pi nu/Omega "
                    "runs away; no solution near the predictor, use a smaller `ds`.")
            hist.append((np.nan, step, W))
            z, W = z_ok, W_ok
            break
        K, R, Rw = _ihb_matrices(aft, z, W)
        z_ok, W_ok = z, W
        g = (float((z - zp) @ (z - zp) + (W - Wp) ** 2 - ds**2)) if arc else 0.0
        res = float(np.max(np.abs(R))) if np.all(np.isfinite(R)) else np.inf
        hist.append((res, step, W))
        if not np.isfinite(res):
            status, msg = "non_finite", "the residual is not finite (the iterates diverged)."
            break
        conv = res <= tol * max(1.0, float(np.max(np.abs(z))))
        if arc:
            conv = conv and abs(g) <= tol * ds
        if conv:
            status, msg = "converged", (f"converged in {it} iterations, max |R| = {res:.3g}"
                                        + _period_note(aft, z, tol))
            break
        if it >= 1 and float(np.max(np.abs(z))) > _RUNAWAY * scale0:
            status, msg = "runaway", _runaway_message(float(np.max(np.abs(z))), scale0)
            break
        if it >= 7 and res > 0.9 * hist[-8][0]:
            status, msg = "stagnated", (
                f"the increments stagnated: max |R| went from {hist[-8][0]:.3g} to "
                f"{res:.3g} in 7 iterations, not 10 % lower (no solution near the start, or "
                "a poor start).")
            break
        if it == max_iter:
            status, msg = "max_iter", (f"no convergence in {max_iter} iterations "
                                       f"(max |R| = {res:.3g}).")
            break
        try:
            if arc:
                A = np.block([[K, Rw[:, None]], [2 * (z - zp)[None, :],
                                                 np.array([[2 * (W - Wp)]])]])
                d = np.linalg.solve(A, -np.append(R, g))
                dz, dW = d[:-1], float(d[-1])
            else:
                dz, dW = np.linalg.solve(K, -R), 0.0
        except np.linalg.LinAlgError:
            status, msg = "singular", "singular incremental stiffness K_mc (a fold: use ds)."
            break
        if it == 0:
            scale0 = max(scale0, float(np.max(np.abs(dz))))
        z, W = z + dz, W + dW
        step = float(max(np.max(np.abs(dz)), abs(dW)))
        its.append(np.append(z, W))
    if K is None:                                      # stopped at the predictor
        K, _, Rw = _ihb_matrices(aft, z, W)
    sol = _solution(aft, W, z, status == "converged", status, msg, hist[-1][0], tol)
    return IncrementalHarmonicBalance(
        solution=sol, Omega=float(W), history=np.array(hist).T,
        iterates=np.array(its[:len(hist)]).T, jacobian=K, dR_dOmega=Rw,
        arclength=ds if arc else None, success=status == "converged", status=status,
        message=msg)
