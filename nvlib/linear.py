"""Closed-form results of linear vibration theory (lectures 1.1 and 1.2).

Single degree of freedom: free response in every damping regime, steady-state amplitude
and phase, total response (Eq. 1.1.19), magnification factor (Eq. 1.2.5), transmissibility
(Eq. 1.2.14), resonance frequency and peak.  Several degrees of freedom: harmonic
response by direct solution (Eq. 1.2.20), modal analysis with modal and weighted modal
matrices, Rayleigh damping and modal superposition with mode truncation
(Eqs. 1.2.24-1.2.30).  Beams are in :mod:`nvlib.beams`.

All functions broadcast over numpy arrays of frequency ratio ``r = omega/omega_n``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_int, check_array, check_real
from .results import Result

__all__ = [
    "natural_frequency", "damping_ratio", "damping_regime", "free_response",
    "magnification_factor", "phase_angle", "steady_state", "forced_response",
    "transmissibility", "resonance_frequency", "peak_magnification",
    "harmonic_response", "modal_analysis", "ModalAnalysis", "rayleigh_damping",
    "rayleigh_coefficients", "modal_response", "ModalResponse",
]

_CRITICAL_TOL = 1e-12


def _zeta(zeta):
    return check_real("zeta", zeta, 0.0)


def _ratio(r):
    r = check_array("r", r, ndim=(0, 1, 2))
    if np.any(r < 0):
        raise ValueError("`r` (frequency ratio omega/omega_n) must be >= 0.")
    return r


def natural_frequency(m, k):
    """Undamped natural frequency ``omega_n = sqrt(k/m)`` in rad/s (m > 0 kg, k > 0 N/m)."""
    m = check_real("m", m, 0, low_open=True)
    k = check_real("k", k, 0, low_open=True)
    return math.sqrt(k / m)


def damping_ratio(m, c, k):
    """Damping ratio ``zeta = c / (2 sqrt(k m))`` (Eq. 1.1.15)."""
    m = check_real("m", m, 0, low_open=True)
    c = check_real("c", c, 0)
    k = check_real("k", k, 0, low_open=True)
    return c / (2 * math.sqrt(k * m))


def damping_regime(zeta):
    """Name of the damping regime: undamped, underdamped, critically damped or overdamped."""
    zeta = _zeta(zeta)
    if zeta == 0:
        return "undamped"
    if abs(zeta - 1) < _CRITICAL_TOL:
        return "critically damped"
    return "underdamped" if zeta < 1 else "overdamped"


def free_response(t, x0, v0, omega_n, zeta):
    """Free response of x'' + 2 zeta omega_n x' + omega_n^2 x = 0 (Eqs. 1.1.16-1.1.18).

    Handles the undamped, underdamped, critically damped and overdamped cases with their
    own closed forms.

    Parameters
    ----------
    t : array_like
        Times in s.
    x0, v0 : float
        Initial displacement (m) and velocity (m/s).
    omega_n : float
        Natural frequency in rad/s (> 0).
    zeta : float
        Damping ratio (>= 0).

    Returns
    -------
    ndarray
        Displacement at ``t``.

    Examples
    --------
    >>> float(free_response(0.0, 1.0, 0.0, 10.0, 0.1))
    1.0
    """
    t = check_array("t", t, ndim=(0, 1))
    x0 = check_real("x0", x0)
    v0 = check_real("v0", v0)
    wn = check_real("omega_n", omega_n, 0, low_open=True)
    z = _zeta(zeta)
    regime = damping_regime(z)
    if regime == "undamped":
        return x0 * np.cos(wn * t) + v0 / wn * np.sin(wn * t)
    if regime == "underdamped":
        wd = wn * math.sqrt(1 - z * z)
        return np.exp(-z * wn * t) * (x0 * np.cos(wd * t) + (v0 + z * wn * x0) / wd * np.sin(wd * t))
    if regime == "critically damped":
        return np.exp(-wn * t) * (x0 + (v0 + wn * x0) * t)
    root = wn * math.sqrt(z * z - 1)
    s1, s2 = -z * wn + root, -z * wn - root
    a = (v0 - s2 * x0) / (s1 - s2)
    return a * np.exp(s1 * t) + (x0 - a) * np.exp(s2 * t)


def magnification_factor(r, zeta):
    """Dynamic magnification X/X0 = 1/sqrt((1 - r^2)^2 + (2 zeta r)^2), Eq. (1.2.5).

    ``X0 = F/k`` is the static deflection and ``r = omega/omega_n``.
    """
    r, z = _ratio(r), _zeta(zeta)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt((1 - r**2) ** 2 + (2 * z * r) ** 2)


def phase_angle(r, zeta):
    """Phase lag phi in [0, pi] of the displacement behind the force, Eq. (1.2.5)."""
    r, z = _ratio(r), _zeta(zeta)
    return np.arctan2(2 * z * r, 1 - r**2)


@dataclass(frozen=True)
class SteadyState:
    """Steady-state response x = amplitude * sin(omega t - phase) to F sin(omega t)."""

    amplitude: np.ndarray
    phase: np.ndarray


def steady_state(m, c, k, F, omega):
    """Steady amplitude (Eq. 1.2.3) and phase lag (Eq. 1.2.4) of m x'' + c x' + k x = F sin wt.

    Returns
    -------
    SteadyState
        ``amplitude`` in m (infinite at undamped resonance) and ``phase`` in rad.
    """
    m = check_real("m", m, 0, low_open=True)
    c = check_real("c", c, 0)
    k = check_real("k", k, 0, low_open=True)
    F = check_real("F", F)
    omega = check_array("omega", omega, ndim=(0, 1))
    if np.any(omega < 0):
        raise ValueError("`omega` must be >= 0 rad/s.")
    with np.errstate(divide="ignore"):
        amp = abs(F) / np.sqrt((k - m * omega**2) ** 2 + (c * omega) ** 2)
    phase = np.arctan2(c * omega, k - m * omega**2) + (np.pi if F < 0 else 0.0)
    return SteadyState(amplitude=amp, phase=phase)


def forced_response(t, m, c, k, F, omega, x0=0.0, v0=0.0):
    """Total response (transient + steady state) to F sin(omega t), Eq. (1.1.19).

    Valid in every damping regime; at undamped resonance (c = 0, omega = omega_n) the
    secular solution ``-F t cos(omega_n t) / (2 m omega_n)`` is used.

    Returns
    -------
    ndarray
        Displacement at ``t`` in m.
    """
    t = check_array("t", t, ndim=(0, 1))
    omega = check_real("omega", omega, 0)
    m = check_real("m", m, 0, low_open=True)
    k = check_real("k", k, 0, low_open=True)
    c = check_real("c", c, 0)
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    if c == 0 and abs(omega - wn) < 1e-12 * wn:
        xp = -F / (2 * m * wn) * t * np.cos(wn * t)
        xp0, vp0 = 0.0, -F / (2 * m * wn)
    else:
        ss = steady_state(m, c, k, F, omega)
        X, phi = float(ss.amplitude), float(ss.phase)
        xp = X * np.sin(omega * t - phi)
        xp0, vp0 = -X * math.sin(phi), X * omega * math.cos(phi)
    return xp + free_response(t, x0 - xp0, v0 - vp0, wn, zeta)


def transmissibility(r, zeta):
    """Motion transmissibility ``abs(X/Y)`` for support motion, Eq. (1.2.14).

    ``abs(X/Y) = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2))``; equals 1 at
    r = sqrt(2) for every zeta (isolation begins there).
    """
    r, z = _ratio(r), _zeta(zeta)
    with np.errstate(divide="ignore"):
        return np.sqrt((1 + (2 * z * r) ** 2) / ((1 - r**2) ** 2 + (2 * z * r) ** 2))


_ZETA_PEAK_MAX = 1 / math.sqrt(2)


def resonance_frequency(omega_n, zeta):
    """Frequency of the displacement peak, omega_r = omega_n sqrt(1 - 2 zeta^2).

    Raises
    ------
    ValueError
        For zeta >= 1/sqrt(2), where the magnification factor has no peak.
    """
    wn = check_real("omega_n", omega_n, 0, low_open=True)
    z = check_real("zeta", zeta, 0, _ZETA_PEAK_MAX, high_open=True)
    return wn * math.sqrt(1 - 2 * z * z)


def peak_magnification(zeta):
    """Peak of the magnification factor, 1 / (2 zeta sqrt(1 - zeta^2)), for 0 < zeta < 1/sqrt 2."""
    z = check_real("zeta", zeta, 0, _ZETA_PEAK_MAX, low_open=True, high_open=True)
    return 1 / (2 * z * math.sqrt(1 - z * z))


# ---------------------------------------------------------------------------------------
# Several degrees of freedom
# ---------------------------------------------------------------------------------------
def _square(name, A, n=None):
    A = check_array(name, A, ndim=2)
    if A.shape[0] != A.shape[1] or (n is not None and A.shape[0] != n):
        want = f"({n}, {n})" if n else "square"
        raise ValueError(f"`{name}` must be {want}, got shape {A.shape}.")
    if not np.allclose(A, A.T, rtol=1e-10, atol=1e-12 * max(1.0, np.abs(A).max())):
        raise ValueError(f"`{name}` must be symmetric.")
    return A


def harmonic_response(M, C, K, F, omega):
    """Complex steady amplitudes X(omega) of M x'' + C x' + K x = F e^{i omega t}.

    Solves (K - omega^2 M + i omega C) X = F at every frequency (Eq. 1.2.20 for the
    absorber).  For a force F sin(omega t) the physical response is Im(X e^{i omega t}),
    so ``abs(X)`` is the amplitude of each coordinate.

    Returns
    -------
    ndarray, complex, shape (n_dof, n_omega)
    """
    M = _square("M", M)
    n = M.shape[0]
    K = _square("K", K, n)
    C = np.zeros_like(M) if C is None else _square("C", C, n)
    F = check_array("F", F, ndim=1)
    if F.size != n:
        raise ValueError(f"`F` must have {n} components, got {F.size}.")
    omega = np.atleast_1d(check_array("omega", omega, ndim=(0, 1)))
    D = K[None] - omega[:, None, None] ** 2 * M[None] + 1j * omega[:, None, None] * C[None]
    Fc = F.astype(complex)
    try:
        X = np.linalg.solve(D, np.broadcast_to(Fc, (omega.size, n))[..., None])[..., 0]
    except np.linalg.LinAlgError:          # a frequency hits an undamped resonance
        X = np.empty((omega.size, n), dtype=complex)
        for i, d in enumerate(D):
            try:
                X[i] = np.linalg.solve(d, Fc)
            except np.linalg.LinAlgError:
                X[i] = np.inf
    return X.T


@dataclass(frozen=True, repr=False)
class ModalAnalysis(Result):
    """Result of :func:`modal_analysis`.

    Attributes
    ----------
    frequencies : ndarray
        Natural frequencies omega_i in rad/s, ascending.
    eigenvalues : ndarray
        lambda_i = omega_i^2.
    modal_matrix : ndarray
        P (Eq. 1.2.26): column i is mode i scaled so its largest component is +1.
    weighted_modal_matrix : ndarray
        P~ = P Mg^{-1/2}: mass-normalised modes, P~' M P~ = I, P~' K P~ = diag(lambda).
    generalized_mass, generalized_stiffness : ndarray
        Diagonal matrices P' M P and P' K P.
    """

    frequencies: np.ndarray
    eigenvalues: np.ndarray
    modal_matrix: np.ndarray
    weighted_modal_matrix: np.ndarray
    generalized_mass: np.ndarray
    generalized_stiffness: np.ndarray
    M: np.ndarray
    K: np.ndarray

    def __repr__(self):
        w = ", ".join(f"{v:.6g}" for v in self.frequencies)
        return f"ModalAnalysis(frequencies=[{w}] rad/s)"

    def plot(self, ax=None, labels=None, **kwargs):
        """Draw the mode shapes (columns of the modal matrix) against coordinate index."""
        from .plotting import get_ax
        ax = get_ax(ax)
        n = self.modal_matrix.shape[0]
        idx = np.arange(1, n + 1)
        lines = []
        for i, w in enumerate(self.frequencies):
            lines += ax.plot(idx, self.modal_matrix[:, i], "o-",
                             label=f"mode {i + 1}, ω = {w:.4g} rad/s", **kwargs)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xticks(idx, labels if labels is not None else [f"q{i}" for i in idx])
        ax.set_ylabel("mode shape")
        ax.legend()
        return lines


def modal_analysis(M, K):
    """Natural frequencies and modes of M x'' + K x = 0 from the symmetric eigenproblem.

    Uses :func:`scipy.linalg.eigh` on (K, M); M must be symmetric positive definite and K
    symmetric positive semi-definite (a zero frequency is a rigid-body mode).

    Returns
    -------
    ModalAnalysis

    Examples
    --------
    >>> res = modal_analysis([[2.0, 1.0], [1.0, 1.0]], [[2.0, 0.0], [0.0, 1.0]])
    >>> res.frequencies ** 2          # double pendulum, g = l = 1: 2 -/+ sqrt(2)
    array([0.58578644, 3.41421356])
    """
    M = _square("M", M)
    K = _square("K", K, M.shape[0])
    try:
        import scipy.linalg
        lam, vec = scipy.linalg.eigh(K, M)
    except np.linalg.LinAlgError:
        raise ValueError("`M` must be symmetric positive definite.") from None
    if lam.min() < -1e-9 * max(1.0, abs(lam).max()):
        raise ValueError("`K` must be positive semi-definite (got a negative eigenvalue).")
    lam = np.clip(lam, 0.0, None)
    big = np.argmax(np.abs(vec), axis=0)
    P = vec / vec[big, np.arange(vec.shape[1])]
    Mg = P.T @ M @ P
    Kg = P.T @ K @ P
    Pw = P / np.sqrt(np.diag(Mg))
    return ModalAnalysis(frequencies=np.sqrt(lam), eigenvalues=lam, modal_matrix=P,
                         weighted_modal_matrix=Pw, generalized_mass=Mg,
                         generalized_stiffness=Kg, M=M, K=K)


def rayleigh_damping(M, K, alpha, beta):
    """Proportional (Rayleigh) damping matrix C = alpha M + beta K, Eq. (1.2.28)."""
    M = _square("M", M)
    K = _square("K", K, M.shape[0])
    alpha = check_real("alpha", alpha, 0)
    beta = check_real("beta", beta, 0)
    return alpha * M + beta * K


def rayleigh_coefficients(omega1, omega2, zeta1, zeta2):
    """Rayleigh coefficients (alpha, beta) giving damping ratios zeta_i at omega_i.

    Solves zeta_i = alpha / (2 omega_i) + beta omega_i / 2 for i = 1, 2.
    """
    w1 = check_real("omega1", omega1, 0, low_open=True)
    w2 = check_real("omega2", omega2, 0, low_open=True)
    if w1 == w2:
        raise ValueError("`omega1` and `omega2` must differ.")
    z1, z2 = check_real("zeta1", zeta1, 0), check_real("zeta2", zeta2, 0)
    A = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
    alpha, beta = np.linalg.solve(A, [z1, z2])
    return float(alpha), float(beta)


@dataclass(frozen=True, repr=False)
class ModalResponse(Result):
    """Result of :func:`modal_response`: physical and modal coordinates against time."""

    t: np.ndarray
    x: np.ndarray          # (n_dof, n_t) physical coordinates
    y: np.ndarray          # (n_modes, n_t) modal coordinates
    n_modes: int
    modal: ModalAnalysis
    damping_ratios: np.ndarray

    def __repr__(self):
        return f"ModalResponse({self.n_modes} of {self.modal.frequencies.size} modes, {self.t.size} points)"

    def plot(self, ax=None, **kwargs):
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = []
        for i, row in enumerate(self.x):
            lines += ax.plot(self.t, row, label=f"x{i + 1}", **kwargs)
        ax.set_xlabel("t")
        ax.legend()
        return lines


def modal_response(M, C, K, F, omega, t, x0=None, v0=None, n_modes=None):
    """Response of M x'' + C x' + K x = F sin(omega t) by modal superposition.

    Procedure 2 of lecture 1.2: with the weighted modal matrix P~, x = P~ y turns the
    equations into independent oscillators y_i'' + 2 zeta_i omega_i y_i' + omega_i^2 y_i
    = (P~' F)_i sin(omega t) (Eq. 1.2.30), each solved in closed form with
    :func:`forced_response`.  Keeping only the first ``n_modes`` modes is the normal mode
    summation method (mode truncation).

    Parameters
    ----------
    C : array_like
        Damping matrix; must be classically damped (P~' C P~ diagonal), e.g. Rayleigh.
    n_modes : int, optional
        Number of lowest modes kept (default: all).

    Raises
    ------
    ValueError
        If C couples the modes, or ``n_modes`` is not in 1..n_dof.
    """
    modal = modal_analysis(M, K)
    n = modal.M.shape[0]
    C = np.zeros((n, n)) if C is None else _square("C", C, n)
    F = check_array("F", F, ndim=1)
    if F.size != n:
        raise ValueError(f"`F` must have {n} components, got {F.size}.")
    t = check_array("t", t, ndim=1)
    x0 = np.zeros(n) if x0 is None else check_array("x0", x0, shape=(n,))
    v0 = np.zeros(n) if v0 is None else check_array("v0", v0, shape=(n,))
    n_modes = n if n_modes is None else check_int("n_modes", n_modes, 1, n)
    Pw = modal.weighted_modal_matrix
    Cm = Pw.T @ C @ Pw
    off = Cm - np.diag(np.diag(Cm))
    if np.abs(off).max() > 1e-8 * max(1.0, np.abs(Cm).max()):
        raise ValueError("`C` couples the modes (P~' C P~ is not diagonal); modal "
                         "superposition needs classical damping such as C = alpha M + beta K.")
    w = modal.frequencies
    if np.any(w[:n_modes] == 0):
        raise ValueError("modal_response does not handle rigid-body (zero-frequency) modes.")
    zetas = np.diag(Cm)[:n_modes] / (2 * w[:n_modes])
    forces = Pw.T @ F
    y0, ydot0 = Pw.T @ modal.M @ x0, Pw.T @ modal.M @ v0
    y = np.array([forced_response(t, 1.0, 2 * zetas[i] * w[i], w[i] ** 2, forces[i], omega,
                                  y0[i], ydot0[i]) for i in range(n_modes)])
    x = Pw[:, :n_modes] @ y
    return ModalResponse(t=t, x=x, y=y, n_modes=n_modes, modal=modal, damping_ratios=zetas)
