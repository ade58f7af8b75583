"""Harmonic balance: one-term closed form for the Duffing oscillator, multi-harmonic by AFT.

:func:`duffing_frequency_response` is the classical one-term balance of the forced Duffing
oscillator, below; :func:`solve_harmonic_balance` and :func:`harmonic_balance_response` solve
the balance with any number of harmonics for any forced oscillator in second-order form
by the alternating frequency-time (FFT) scheme, with pseudo-arclength continuation in the
forcing frequency, Floquet stability and subharmonic (period nu T) responses.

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

from ._validation import check_array, check_real
from .continuation import SpecialPoint, branch_values_at
from .models import Duffing
from .results import ResponseCurve, Result

__all__ = ["duffing_frequency_response", "FrequencyResponse", "duffing_slow_flow_jacobian",
           "solve_harmonic_balance", "HarmonicBalanceSolution", "harmonic_balance_response",
           "HarmonicBalanceResponse"]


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
    n_points = int(check_real("n_points", n_points, 10))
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
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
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


def _check_second_order(system):
    """ValueError unless the system has states (u, v) with u' = v."""
    if system.n_states != 2:
        raise ValueError(f"`system` must be of second-order form with two states (u, v), "
                         f"u' = v; {system.name} has {system.n_states} states.")
    for t, x in ((0.3, (0.37, -0.61)), (1.7, (-1.3, 0.8))):
        with np.errstate(all="ignore"):
            f0 = np.asarray(system.rule(t, np.array(x), system.p)[0], dtype=float)
        if not np.allclose(f0, x[1], rtol=1e-12, atol=1e-12):
            raise ValueError(f"`system` must be of second-order form: the first state's rate "
                             f"must equal the second state (u' = v), {system.name} is not.")


class _AFT:
    """Residual and Jacobian of the harmonic-balance equations of u'' = g(t, u, u')."""

    def __init__(self, system, param, H, nu, N):
        self.system, self.param, self.H, self.nu, self.N = system, param, H, nu, N
        self.k = np.arange(H + 1)
        self.M = 2 * H + 1
        self._variant = (None, None)
        self._grid = (None, None)
        self.nfev = 0

    def at(self, Omega):
        if self._variant[0] != Omega:
            self._variant = (Omega, self.system.with_params(**{self.param: float(Omega)}))
        return self._variant[1]

    def grid(self, Omega):
        """Time samples and the basis (value, rate, acceleration) at one Omega."""
        if self._grid[0] != Omega:
            w = Omega / self.nu
            t = np.arange(self.N) * (2 * np.pi / w) / self.N
            kw = w * self.k[1:]
            ph = np.outer(t, kw)
            c, s = np.cos(ph), np.sin(ph)
            E = np.empty((self.N, self.M))
            E1 = np.zeros((self.N, self.M))
            E[:, 0] = 1.0
            E[:, 1::2], E[:, 2::2] = c, s
            E1[:, 1::2], E1[:, 2::2] = -kw * s, kw * c
            E2 = np.zeros((self.N, self.M))
            E2[:, 1::2], E2[:, 2::2] = -kw**2 * c, -kw**2 * s
            P = (2.0 / self.N) * E.T
            P[0] *= 0.5
            self._grid = (Omega, (t, w, E, E1, E2, P))
        return self._grid[1]

    def spectrum(self, z, w):
        """Complex one-sided spectra (rfft convention) of u, u', u''."""
        C = np.zeros(self.N // 2 + 1, dtype=complex)
        C[0] = self.N * z[0]
        C[1:self.H + 1] = 0.5 * self.N * (z[1::2] - 1j * z[2::2])
        iw = 1j * w * np.arange(C.size)
        return C, iw * C, iw**2 * C

    def _acc(self, sys_, t, u, v):
        with np.errstate(all="ignore"):
            try:
                g = sys_.rule(t, np.array([u, v]), sys_.p)[1]
                return np.broadcast_to(np.asarray(g, dtype=float), u.shape).copy()
            except (TypeError, ValueError, IndexError):
                return np.array([float(sys_.rule(ti, np.array([ui, vi]), sys_.p)[1])
                                 for ti, ui, vi in zip(t, u, v)])

    def residual(self, z, Omega):
        sys_ = self.at(Omega)
        t, w, *_ = self.grid(Omega)
        C, C1, C2 = self.spectrum(z, w)
        u, v, acc = (np.fft.irfft(X, n=self.N) for X in (C, C1, C2))
        r = acc - self._acc(sys_, t, u, v)
        self.nfev += 1
        R = np.fft.rfft(r)[:self.H + 1]
        out = np.empty(self.M)
        out[0] = R[0].real / self.N
        out[1::2] = 2.0 * R[1:].real / self.N
        out[2::2] = -2.0 * R[1:].imag / self.N
        return out, u, v

    def partials(self, sys_, t, u, v):
        """(dg/du, dg/dv) at the samples: analytic Jacobian if any, else differences."""
        jr = sys_.jacobian_function()
        if jr is not None:
            try:
                with np.errstate(all="ignore"):
                    row = jr(t, np.array([u, v]), sys_.p)[1]
                gu = np.broadcast_to(np.asarray(row[0], dtype=float), u.shape)
                gv = np.broadcast_to(np.asarray(row[1], dtype=float), u.shape)
                return gu, gv
            except (TypeError, ValueError, IndexError):
                pass
        hu = _EPS3 * np.maximum(1.0, np.abs(u))
        hv = _EPS3 * np.maximum(1.0, np.abs(v))
        gu = (self._acc(sys_, t, u + hu, v) - self._acc(sys_, t, u - hu, v)) / (2 * hu)
        gv = (self._acc(sys_, t, u, v + hv) - self._acc(sys_, t, u, v - hv)) / (2 * hv)
        return gu, gv

    def jacobian(self, z, Omega, u=None, v=None):
        sys_ = self.at(Omega)
        t, w, E, E1, E2, P = self.grid(Omega)
        if u is None:
            u, v = E @ z, E1 @ z
        gu, gv = self.partials(sys_, t, u, v)
        return P @ (E2 - gu[:, None] * E - gv[:, None] * E1)

    def fun_and_jac(self, Omega):
        def fj(z):
            r, u, v = self.residual(z, Omega)
            return r, self.jacobian(z, Omega, u, v)
        return fj


_EPS3 = np.finfo(float).eps ** (1 / 3)


def _coefficient_vector(x0, H, nu, name="x0"):
    """Initial coefficients of length 2H+1 from an array or a HarmonicBalanceSolution."""
    M = 2 * H + 1
    if x0 is None:
        return np.zeros(M)
    if isinstance(x0, HarmonicBalanceSolution):
        if nu % x0.subharmonic:
            raise ValueError(f"`{name}`: a solution with subharmonic={x0.subharmonic} cannot "
                             f"seed subharmonic={nu} (it must divide it).")
        m = nu // x0.subharmonic
        z = np.zeros(M)
        z[0] = x0.coefficients[0]
        for k in range(1, x0.n_harmonics + 1):
            if k * m <= H:
                z[2 * k * m - 1:2 * k * m + 1] = x0.coefficients[2 * k - 1:2 * k + 1]
        return z
    z = check_array(name, x0, ndim=1)
    if z.size != M:
        raise ValueError(f"`{name}` must hold 2 n_harmonics + 1 = {M} Fourier coefficients "
                         f"[c0, a1, b1, ..., a{H}, b{H}], got shape {z.shape}.")
    return z.copy()


def _check_hb_args(n_harmonics, subharmonic, n_time):
    H = check_real("n_harmonics", n_harmonics, 1)
    if H != int(H):
        raise ValueError(f"`n_harmonics` must be an integer >= 1, got {n_harmonics!r}.")
    nu = check_real("subharmonic", subharmonic, 1)
    if nu != int(nu):
        raise ValueError(f"`subharmonic` must be an integer >= 1, got {subharmonic!r}.")
    H, nu = int(H), int(nu)
    if H < nu:
        raise ValueError(f"`n_harmonics` = {H} must be >= `subharmonic` = {nu}: harmonic "
                         f"{nu} of Omega/{nu} is the forcing frequency itself.")
    if n_time is None:
        N = max(64, 8 * (H + 1))
    else:
        N = check_real("n_time", n_time, 4 * H + 2)
        if N != int(N):
            raise ValueError(f"`n_time` must be an integer >= 4 n_harmonics + 2, got {n_time!r}.")
        N = int(N)
    return H, nu, N


@dataclass(frozen=True, repr=False)
class HarmonicBalanceSolution(Result):
    r"""A periodic solution found by :func:`solve_harmonic_balance`.

    .. math::

        u(t) = c_0 + \sum_{k=1}^{H}\bigl[a_k\cos(k\omega t) + b_k\sin(k\omega t)\bigr],
        \qquad \omega = \Omega/\nu.

    Attributes
    ----------
    system : System
        The system at the forcing frequency ``Omega``.
    Omega : float
        Forcing frequency in rad/s.
    n_harmonics : int
        H, the highest harmonic of the base frequency :math:`\omega = \Omega/\nu`.
    subharmonic : int
        :math:`\nu`: the period is :math:`\nu\,2\pi/\Omega` (1 for a harmonic response).
    coefficients : ndarray, shape (2H + 1,)
        :math:`[c_0, a_1, b_1, \dots, a_H, b_H]`.
    harmonic_amplitudes : ndarray, shape (H + 1,)
        :math:`\lvert c_0\rvert` and :math:`\sqrt{a_k^2 + b_k^2}`.
    max_amplitude : float
        :math:`\max_t \lvert u(t)\rvert` (largest sample refined by Newton on u' = 0).
    success : bool
    status : str
        ``"converged"`` (residual below ``tol``), ``"not converged"`` (the root finder
        stopped without reaching it) or ``"failed"`` (the residual is not finite).
    message : str
    residual_norm : float
        :math:`\max_i\lvert R_i\rvert` of the balance equations at the solution.
    nfev : int
        Residual evaluations (each one inverse FFT, one vector-field call, one FFT).
    n_time : int
        Time samples per period of the AFT scheme.
    param : str
        Name of the forcing-frequency parameter.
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

    def __repr__(self):
        return (f"HarmonicBalanceSolution({self.param}={self.Omega:.6g}, H={self.n_harmonics}"
                + (f", period {self.subharmonic}T" if self.subharmonic > 1 else "")
                + f", max |u| = {self.max_amplitude:.6g}, status={self.status!r})")

    @property
    def period(self):
        """Period of the solution in s, :math:`\\nu\\,2\\pi/\\Omega`."""
        return self.subharmonic * 2 * np.pi / self.Omega

    @property
    def constant(self):
        """c0, the mean value."""
        return float(self.coefficients[0])

    @property
    def cos(self):
        """a_k, k = 1..H."""
        return self.coefficients[1::2].copy()

    @property
    def sin(self):
        """b_k, k = 1..H."""
        return self.coefficients[2::2].copy()

    def amplitude(self, k=1):
        """Amplitude of harmonic k (frequency k Omega / subharmonic); k = 0 gives abs(c0)."""
        k = int(check_real("k", k, 0, self.n_harmonics))
        return float(self.harmonic_amplitudes[k])

    def evaluate(self, t, derivative=0):
        """u(t) (``derivative=0``), u'(t) (1) or u''(t) (2) at times ``t`` in s."""
        if derivative not in (0, 1, 2):
            raise ValueError(f"`derivative` must be 0, 1 or 2, got {derivative!r}.")
        t = np.asarray(t, dtype=float)
        w = self.Omega / self.subharmonic
        kw = w * np.arange(1, self.n_harmonics + 1)
        ph = np.multiply.outer(t, kw)
        a, b = self.cos, self.sin
        if derivative == 0:
            return self.constant + np.cos(ph) @ a + np.sin(ph) @ b
        if derivative == 1:
            return np.cos(ph) @ (kw * b) - np.sin(ph) @ (kw * a)
        return -(np.cos(ph) @ (kw**2 * a) + np.sin(ph) @ (kw**2 * b))

    @property
    def state0(self):
        """(u(0), u'(0)): the state at t = 0, e.g. a guess for :func:`nvlib.shoot`."""
        return np.array([float(self.evaluate(0.0)), float(self.evaluate(0.0, 1))])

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
            self._cache[key] = monodromy(self.system, self.state0, self.period, rtol=rtol,
                                         atol=atol, autonomous=False)
        return self._cache[key]

    def plot(self, ax=None, periods=1.0, n_points=400, **kwargs):
        """Draw u(t) over ``periods`` periods; returns the list of lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        t = np.linspace(0.0, periods * self.period, int(n_points))
        kwargs.setdefault("label", f"harmonic balance, H = {self.n_harmonics}")
        lines = ax.plot(t, self.evaluate(t), **kwargs)
        ax.set_xlabel("t")
        ax.set_ylabel(self.system.states[0])
        return lines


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


def solve_harmonic_balance(system, Omega=None, n_harmonics=5, x0=None, *, param=None,
                     subharmonic=1, n_time=None, tol=1e-10, max_iter=200):
    r"""Periodic response of a forced oscillator by multi-harmonic balance (AFT).

    For a periodically forced system in second-order form, states :math:`(u, v)` with
    :math:`\dot u = v`, :math:`\dot v = g(t, u, v)` (e.g. :class:`~nvlib.models.Duffing`,
    g = gamma cos(Omega t) - delta v - alpha u - beta u^3), the truncated Fourier series

    .. math::

        u(t) = c_0 + \sum_{k=1}^{H}\bigl[a_k\cos k\omega t + b_k\sin k\omega t\bigr],
        \qquad \omega = \Omega/\nu,

    is required to make the residual :math:`r(t) = \ddot u - g(t, u, \dot u)` orthogonal to
    the :math:`2H + 1` basis functions (Galerkin):

    .. math::

        R_0 = \frac1{T}\int_0^{T} r\,dt = 0, \quad
        R_{a_k} = \frac2{T}\int_0^{T} r\cos k\omega t\,dt = 0, \quad
        R_{b_k} = \frac2{T}\int_0^{T} r\sin k\omega t\,dt = 0,

    :math:`T = 2\pi\nu/\Omega`.  **Alternating frequency-time (AFT)**: the integrals are
    not worked out by hand; :math:`u, \dot u, \ddot u` are synthesised on N equally spaced
    times by an inverse real FFT (:func:`numpy.fft.irfft`), g is evaluated there (one
    vectorised call of the system's rule) and :func:`numpy.fft.rfft` of the residual gives
    the :math:`R` exactly for a polynomial nonlinearity of degree d when
    :math:`N > (d + 1)H` (Cameron & Griffin 1989).  The balance equations are solved by
    :func:`scipy.optimize.root` (MINPACK ``hybr``) with the Jacobian

    .. math::

        \frac{\partial R}{\partial z_j} = \mathcal P\bigl[\ddot\phi_j
          - g_u\,\phi_j - g_v\,\dot\phi_j\bigr],

    :math:`\phi_j` the basis functions and :math:`\mathcal P` the same projection
    (:math:`g_u, g_v` from the system's analytic Jacobian, or central differences).

    ``subharmonic=nu`` looks for a response of period :math:`\nu\,2\pi/\Omega`: the
    harmonics are multiples of :math:`\Omega/\nu` and the forcing is harmonic
    :math:`\nu`.  A harmonic solution (only multiples of :math:`\nu` non-zero) also
    solves these equations, so start from a guess with a :math:`\Omega/\nu` component.

    Parameters
    ----------
    system : System
        Periodically forced, two states (u, v) with u' = v.
    Omega : float, optional
        Forcing frequency in rad/s (> 0); default the system's current value.
    n_harmonics : int
        H >= ``subharmonic``: highest harmonic of :math:`\Omega/\nu` kept.
    x0 : array_like of shape (2H + 1,) or HarmonicBalanceSolution, optional
        Initial coefficients :math:`[c_0, a_1, b_1, \dots, a_H, b_H]` (default zeros:
        Newton's first step is then the linear response).  A solution with other H is
        padded or truncated, one with subharmonic m dividing ``subharmonic`` is remapped.
    param : str, optional
        Name of the forcing-frequency parameter; default: the parameter whose value
        :math:`\Omega` gives ``system.period`` = :math:`2\pi/\Omega` (``"omega"`` for
        :class:`~nvlib.models.Duffing`, ``"Omega"`` for the Nayfeh-form models and for
        ``Oscillator.to_system`` of :mod:`nvlib.perturbation`).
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
        ``n_harmonics`` < 1 or < ``subharmonic``, ``Omega`` not > 0, a wrong ``x0`` shape,
        ``n_time`` too small or ``tol`` outside (0, 1).

    Notes
    -----
    Why hand-written: there is no maintained general-purpose harmonic-balance package for
    Python (the AFT scheme with a Newton solver is some fifty lines on top of numpy's FFT
    and scipy's root finder, and here it reuses nvlib's systems and continuation).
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
    _check_second_order(system)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    if Omega is None:
        Omega = system.params[param]
    Omega = check_real("Omega", Omega, 0, low_open=True)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    max_iter = int(check_real("max_iter", max_iter, 1))
    z0 = _coefficient_vector(x0, H, nu)
    aft = _AFT(system, param, H, nu, N)
    return _solve(aft, Omega, z0, tol, max_iter)


def _solve(aft, Omega, z0, tol, max_iter):
    from scipy.optimize import root
    H, nu = aft.H, aft.nu
    fj = aft.fun_and_jac(Omega)
    sol = None
    try:
        sol = root(fj, z0, jac=True, method="hybr",
                   options={"xtol": 1e-13, "maxfev": max_iter * (aft.M + 1)})
        z = np.asarray(sol.x, dtype=float)
    except (ValueError, np.linalg.LinAlgError, FloatingPointError) as exc:
        z = z0.copy()
        msg = f"the root finder failed: {exc}"
    r = aft.residual(z, Omega)[0]
    res = float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else np.inf
    scale = max(1.0, float(np.max(np.abs(z)))) if np.all(np.isfinite(z)) else 1.0
    if not np.isfinite(res):
        status, success = "failed", False
        msg = "the balance residual is not finite (the iterate diverged)."
    elif res <= tol * scale:
        status, success = "converged", True
        msg = f"converged, max |R| = {res:.3g}."
    else:
        status, success = "not converged", False
        why = sol.message if sol is not None else msg
        msg = f"no convergence (max |R| = {res:.3g} > tol): {why}"
    finite = np.all(np.isfinite(z))
    return HarmonicBalanceSolution(
        system=aft.at(Omega), Omega=float(Omega), n_harmonics=H, subharmonic=nu,
        coefficients=z, harmonic_amplitudes=_harmonic_amplitudes(z),
        max_amplitude=_max_abs(z, H, nu, Omega) if finite else np.nan, success=success,
        status=status, message=msg, residual_norm=res, nfev=aft.nfev, n_time=aft.N,
        param=aft.param)


@dataclass(frozen=True, repr=False)
class HarmonicBalanceResponse(ResponseCurve):
    r"""A frequency response traced by :func:`harmonic_balance_response`.

    A member of the response-curve family (:class:`nvlib.results.ResponseCurve`):
    ``param``, ``values`` (= ``Omega``), ``amplitude`` (= ``max_amplitude``), ``stable``,
    ``special_points``, ``amplitudes_at``, ``stable_at``, ``state_at`` (a
    :class:`HarmonicBalanceSolution` re-solved at the frequency from the interpolated
    coefficients), ``fold_window``, ``peak``, ``plot``.

    Attributes
    ----------
    Omega : ndarray, shape (n_points,)
        Forcing frequency along the branch (branch order, folds included).
    coefficients : ndarray, shape (2H + 1, n_points)
        Fourier coefficients :math:`[c_0, a_1, b_1, \dots]` of each point (one column
        per point).
    harmonic_amplitudes : ndarray, shape (H + 1, n_points)
    max_amplitude : ndarray, shape (n_points,)
        :math:`\max_t\lvert u(t)\rvert` at each point (also ``amplitude``).
    stable : ndarray of bool, shape (n_points,)
        From the Floquet multipliers (all False when ``stability=None``: unknown).
    multipliers : ndarray, shape (2, n_points)
        Floquet multipliers of the reconstructed orbits (NaN when not computed).
    special_points : tuple of SpecialPoint
        Folds (``kind="fold"``, where the balance Jacobian is singular and the branch
        turns back) and branch points of the balance equations, in branch order; ``u``
        holds coefficients, ``amplitude`` max abs(u(t)).
    n_harmonics, subharmonic, param : as passed
    success, status, message : from :func:`nvlib.continuation.continuation`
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

    def __post_init__(self):
        H, nu = self.n_harmonics, self.subharmonic
        object.__setattr__(self, "special_points", tuple(
            replace(sp, amplitude=_max_abs(sp.u, H, nu, sp.lam)) for sp in self.special_points))

    def __repr__(self):
        f = ", ".join(f"{w:.6g}" for w in sorted(sp.value for sp in self.special("fold")))
        return (f"HarmonicBalanceResponse(H={self.n_harmonics}, {self.Omega.size} points, "
                f"folds at {self.param} = [{f}], status={self.status!r})")

    @property
    def values(self):
        """The forcing frequencies, ``Omega``."""
        return self.Omega

    @property
    def amplitude(self):
        """max abs(u(t)) along the branch, ``max_amplitude``."""
        return self.max_amplitude

    def harmonic(self, k=1):
        """Amplitude of harmonic k along the branch (k = 0: abs(c0)), shape (n_points,)."""
        k = int(check_real("k", k, 0, self.n_harmonics))
        return self.harmonic_amplitudes[k].copy()

    def solution(self, i):
        """The :class:`HarmonicBalanceSolution` at branch point i."""
        i = int(check_real("i", i, -self.n_points, self.n_points - 1))
        z = self.coefficients[:, i]
        W = float(self.Omega[i])
        return HarmonicBalanceSolution(
            system=self.system.with_params(**{self.param: W}), Omega=W,
            n_harmonics=self.n_harmonics, subharmonic=self.subharmonic, coefficients=z.copy(),
            harmonic_amplitudes=self.harmonic_amplitudes[:, i].copy(),
            max_amplitude=float(self.max_amplitude[i]), success=True, status="converged",
            message="point of a continued branch.", residual_norm=np.nan, nfev=0,
            n_time=self.n_time, param=self.param)

    def _state(self, i, s, value):
        z = self.coefficients[:, i] + s * (self.coefficients[:, i + 1] - self.coefficients[:, i])
        aft = _AFT(self.system, self.param, self.n_harmonics, self.subharmonic,
                   self.n_time or max(64, 8 * (self.n_harmonics + 1)))
        return _solve(aft, float(value), z, 1e-10, 200)

    def _y(self, y):
        if isinstance(y, str):
            if y != "max":
                raise ValueError(f"`y` must be 'max' or a harmonic number, got {y!r}.")
            return self.max_amplitude, "max |u(t)|"
        return self.harmonic(y), f"amplitude of harmonic {int(y)}"

    def amplitudes_at(self, value, y="max"):
        """All values of ``y`` on the branch at one forcing frequency (interpolated),
        ascending: ``"max"`` (max abs(u(t))) or a harmonic number k."""
        value = self._check_value(value)
        return branch_values_at(self.Omega, self._y(y)[0], value)

    def plot(self, ax=None, y="max", color=None, label=None, annotate=True, **kwargs):
        """Draw the response: stable solid, unstable dashed; folds marked.

        ``y``: ``"max"`` (max abs(u(t))) or a harmonic number k (its amplitude).  Without
        stability (``stability=None``) the whole branch is drawn solid.
        Returns the list of artists.
        """
        from .plotting import get_ax, plot_branch
        ax = get_ax(ax)
        vals, ylabel = self._y(y)
        if label is None:
            label = f"harmonic balance, H = {self.n_harmonics}"
        known = self.multipliers.size and not np.all(np.isnan(self.multipliers))
        stable = self.stable if known else np.ones(self.n_points, dtype=bool)
        artists = plot_branch(self.Omega, vals, stable, ax=ax, color=color, label=label,
                              **kwargs)
        if annotate:
            col = artists[0].get_color() if artists else color
            for sp in self.special("fold"):
                yy = (sp.amplitude if y == "max"
                      else float(_harmonic_amplitudes(sp.u)[int(y)]))
                artists += ax.plot([sp.lam], [yy], "o", color=col, markerfacecolor="white",
                                   markersize=6, zorder=5)
        sym = "Ω" if self.param in ("omega", "Omega") else self.param
        ax.set_xlabel(f"forcing frequency {sym}")
        ax.set_ylabel(ylabel)
        return artists


def harmonic_balance_response(system, Omega_range, n_harmonics=5, x0=None, *, param=None,
                              subharmonic=1, Omega0=None, direction=+1, n_time=None,
                              stability="floquet", ds=0.01, ds_max=0.05, max_steps=2000,
                              tol=1e-10, floquet_rtol=1e-8):
    r"""Frequency response by harmonic balance and pseudo-arclength continuation.

    The balance equations :math:`\mathbf R(\mathbf z, \Omega) = \mathbf 0` of
    :func:`solve_harmonic_balance` (2H + 1 equations in the coefficients
    :math:`\mathbf z`) are followed in the forcing frequency with
    :func:`nvlib.continuation.continuation` (Keller's pseudo-arclength method on
    :math:`(\mathbf z, \Omega)`, analytic :math:`\mathbf R_{\mathbf z}`,
    :math:`\mathbf R_\Omega` by a central difference), so the branch is followed round
    its folds and the unstable middle branch is traced too.  Folds are located where
    :math:`\det\mathbf R_{\mathbf z}` and :math:`d\Omega/ds` change sign together
    (refined by Brent's method along the branch).

    **Stability** comes from Floquet theory: the orbit through the reconstructed state
    :math:`(u(0), \dot u(0))` is integrated over one period with its variational
    equation (:func:`nvlib.floquet.monodromy`, DOP853) and is stable when both
    multipliers lie inside the unit circle.  This was preferred to Hill's method (the
    eigenvalues of the quadratic eigenproblem built from the balance Jacobian), which is
    cheaper but returns 2(2H + 1) exponents of which only 2 are physical; picking them
    (by the smallest imaginary parts, or by the symmetry of the eigenvectors) fails
    intermittently near folds and for small H, and a wrong pick flips the stability.  The
    monodromy has exactly two multipliers, needs no sorting, and costs one period of
    integration (a few ms).  For a poorly converged balance (H too small) the Floquet
    stability change lies slightly off the balance fold: that mismatch is a measure of
    the truncation error.

    Parameters
    ----------
    system : System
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
    stability : {"floquet", None}
        Compute the Floquet multipliers of every point, or skip them.
    ds, ds_max : float
        Initial and largest arclength step in :math:`(\mathbf z, \Omega)`.
    max_steps : int
        Largest number of continuation steps.
    floquet_rtol : float
        Relative tolerance of the monodromy integration (multipliers to about 10 rtol).

    Returns
    -------
    HarmonicBalanceResponse
        A failure (no solution at the start, a step below the minimum) is reported by
        ``success``, ``status`` and ``message``.

    Raises
    ------
    ValueError
        For an empty, NaN or reversed ``Omega_range``, ``Omega0`` outside it, an unknown
        ``stability`` and the errors of :func:`solve_harmonic_balance`.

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
    _check_second_order(system)
    H, nu, N = _check_hb_args(n_harmonics, subharmonic, n_time)
    rng = check_array("Omega_range", Omega_range, ndim=1, finite=False)
    if rng.shape != (2,) or not np.all(np.isfinite(rng)) or not 0 < rng[0] < rng[1]:
        raise ValueError(f"`Omega_range` must be (low, high) with 0 < low < high, finite, "
                         f"got {Omega_range!r}.")
    lo, hi = float(rng[0]), float(rng[1])
    Omega0 = lo if Omega0 is None else check_real("Omega0", Omega0, lo, hi)
    if direction not in (1, -1):
        raise ValueError(f"`direction` must be +1 or -1, got {direction!r}.")
    if stability not in ("floquet", None):
        raise ValueError(f"`stability` must be 'floquet' or None, got {stability!r}.")
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    frtol = check_real("floquet_rtol", floquet_rtol, 0, 1e-3, low_open=True)
    z0 = _coefficient_vector(x0, H, nu)
    aft = _AFT(system, param, H, nu, N)
    start = _solve(aft, Omega0, z0, tol, 200)
    if not start.success:
        return _empty_response(system, H, nu, param, N,
                               f"no balance solution at the start {param} = {Omega0:g}: "
                               f"{start.message}")

    def F(z, lam):
        return aft.residual(z, lam)[0]

    def jac(z, lam):
        return aft.jacobian(z, lam)

    br = continuation(F, start.coefficients, Omega0, jac=jac, lam_range=(lo, hi),
                      kind="equilibrium", ds=ds, ds_min=min(1e-7, ds), ds_max=ds_max,
                      max_steps=max_steps, direction=direction, tol=tol * max(1.0, float(
                          np.max(np.abs(start.coefficients)))),
                      param_name=param)
    Z, W = br.u.T, br.lam
    amps = np.array([_harmonic_amplitudes(z) for z in Z]).reshape(W.size, H + 1)
    mx = np.array([_max_abs(z, H, nu, w) for z, w in zip(Z, W)])
    mult = np.full((W.size, 2), np.nan + 0j)
    stable = np.zeros(W.size, dtype=bool)
    if stability == "floquet":
        from .floquet import monodromy
        for i, (z, w) in enumerate(zip(Z, W)):
            s = aft.at(w)
            x0_ = np.array([z[0] + z[1::2].sum(), (w / nu) * (np.arange(1, H + 1) @ z[2::2])])
            fl = monodromy(s, x0_, nu * 2 * np.pi / w, rtol=frtol, atol=1e-3 * frtol,
                           autonomous=False)
            mult[i] = fl.multipliers
            stable[i] = fl.stable
    specials = [sp for sp in br.special_points if sp.kind in ("fold", "branch point")]
    return HarmonicBalanceResponse(Omega=W, coefficients=br.u.copy(),
                                   harmonic_amplitudes=amps.T, max_amplitude=mx,
                                   stable=stable, multipliers=mult.T,
                                   special_points=specials, n_harmonics=H, subharmonic=nu,
                                   param=param, success=br.success, status=br.status,
                                   message=br.reason, system=system, n_time=N)


def _empty_response(system, H, nu, param, N, message):
    e = np.zeros(0)
    return HarmonicBalanceResponse(Omega=e, coefficients=np.zeros((2 * H + 1, 0)),
                                   harmonic_amplitudes=np.zeros((H + 1, 0)), max_amplitude=e,
                                   stable=np.zeros(0, bool), multipliers=np.zeros((2, 0), complex),
                                   special_points=[], n_harmonics=H, subharmonic=nu,
                                   param=param, success=False, status="failed", message=message,
                                   system=system, n_time=N)
