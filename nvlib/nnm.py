r"""Nonlinear normal modes (NNMs) of conservative multi-degree-of-freedom systems.

A nonlinear normal mode in Rosenberg's sense is a *synchronous periodic motion* of the
undamped, unforced system: every coordinate passes through zero and through its turning
point together.  Its frequency depends on the energy; the curve
:math:`\omega(E)` is the **backbone**, drawn in the frequency–energy plot (FEP).  At low
energy each NNM is the linear mode of the same index (straight line in the configuration
space :math:`(x_1, x_2)`); at higher energy the modal line bends and, where the frequency
of one NNM is commensurate with another's (e.g. :math:`3\omega_1 = \omega_2`), new families
of orbits branch off the backbone ("tongues" of internal resonance).

Two independent computations of the same family:

* :func:`nnm_backbone` with ``method="shooting"``: Newton on the symmetry condition of a
  half period, continued in :math:`\log_{10}E` by :func:`nvlib.continuation.continuation`;
* ``method="harmonic_balance"``: the cosine series
  :math:`\mathbf x(t) = \sum_k \mathbf a_k\cos k\omega t` with the frequency an unknown,
  continued in the same energy parameter.

:func:`nnm_first_order` gives the low-energy limit (linear frequency and shape) and the
first-order (Lindstedt–Poincaré / multiple scales) slope of the backbone.

References: Rosenberg (1966), *Adv. Appl. Mech.* 9; Vakakis et al. (1996), *Normal Modes
and Localization in Nonlinear Systems*; Kerschen, Peeters, Golinval & Vakakis (2009),
*Mech. Syst. Signal Process.* 23, 170–194; Peeters et al. (2009), *MSSP* 23, 195–216.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._validation import (MAX_HARMONICS, check_harmonics, check_int, check_iterations, check_real,
                          check_samples, check_sign, check_special_point, check_tolerances)
from .results import Result, ResponseCurve
from .systems import System

__all__ = ["nnm_backbone", "Backbone", "nnm_first_order", "NNMFirstOrder",
           "internal_resonance_energy", "nnm_branch_switch"]

_LN10 = np.log(10.0)


# ----------------------------------------------------------------------------- checks
def _check_conservative(system):
    """(n_dof, pos, vel) of a conservative second-order system; ValueError otherwise."""
    if not isinstance(system, System):
        raise ValueError(f"`system` must be an nvlib System, got {type(system).__name__}.")
    if not callable(getattr(system, "energy", None)):
        raise ValueError(f"`system` must have an `energy(x)` method (the conserved "
                         f"mechanical energy); {system.name} has none.")
    if system.period is not None:
        raise ValueError(f"`system` must be autonomous and unforced for NNMs; {system.name} "
                         f"is forced with period {system.period:g} s.")
    n_s = system.n_states
    if n_s % 2 or n_s < 2:
        raise ValueError(f"`system` must have states (x1, v1, x2, v2, ...); {system.name} has "
                         f"{n_s} states.")
    pos, vel = np.arange(0, n_s, 2), np.arange(1, n_s, 2)
    rng = np.random.default_rng(38)
    for _ in range(4):
        x = rng.uniform(-0.7, 0.7, n_s)
        f = system.rhs(0.0, x)
        if not np.allclose(f[pos], x[vel], rtol=1e-12, atol=1e-12):
            raise ValueError(f"`system` must be of second-order form with interleaved states "
                             f"(x_i, v_i), x_i' = v_i; {system.name}'s are {system.states}.")
        g = np.empty(n_s)
        for i in range(n_s):
            h = 1e-6
            xp, xm = x.copy(), x.copy()
            xp[i] += h
            xm[i] -= h
            g[i] = (system.energy(xp) - system.energy(xm)) / (2 * h)
        rate = float(g @ f)
        if abs(rate) > 1e-6 * max(1e-12, float(np.linalg.norm(g) * np.linalg.norm(f))):
            raise ValueError(f"`system` is not conservative: dE/dt = {rate:.3g} != 0 at "
                             f"x = {np.round(x, 3).tolist()} (damping or forcing?); NNMs are "
                             "defined for the undamped, unforced system (set the damping to 0).")
    return n_s // 2, pos, vel


def _linear_modes(system, pos, vel):
    """Linear frequencies (ascending) and shapes (columns, largest entry +1)."""
    n = pos.size
    J = system.jacobian(0.0, np.zeros(system.n_states))
    A = -J[np.ix_(vel, pos)]                       # M^-1 K
    lam, vec = np.linalg.eig(A)
    lam, vec = lam.real, vec.real
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    if np.any(lam <= 0):
        raise ValueError(f"`system` must have positive linear stiffness (all linear "
                         f"frequencies > 0); got omega^2 = {lam.tolist()}.")
    big = np.argmax(np.abs(vec), axis=0)
    vec = vec / vec[big, np.arange(n)]
    return np.sqrt(lam), vec


def _state(q, pos, vel, v=None):
    x = np.zeros(2 * pos.size)
    x[pos] = q
    if v is not None:
        x[vel] = v
    return x


# ------------------------------------------------------------------------ first order
@dataclass(frozen=True, repr=False)
class NNMFirstOrder(Result):
    r"""Low-energy limit of one NNM and the first-order slope of its backbone.

    With the mass-normalised linear mode :math:`\hat{\boldsymbol\phi}` and the modal
    coordinate :math:`q` (:math:`\mathbf x = q\hat{\boldsymbol\phi}`), the potential along
    the mode is :math:`V = \tfrac12\omega_0^2 q^2 + \tfrac14\Gamma q^4` (cubic forces), so
    the single-mode equation is :math:`\ddot q + \omega_0^2 q + \Gamma q^3 = 0`.  To first
    order (Lindstedt–Poincaré, or multiple scales) :math:`\omega = \omega_0 +
    3\Gamma a^2/(8\omega_0)` with :math:`E = \tfrac12\omega_0^2 a^2`, i.e.

    .. math:: \omega(E) = \omega_0 + \frac{3\Gamma}{4\omega_0^3}\,E + O(E^2).

    Attributes
    ----------
    mode : int
    omega0 : float
        Linear natural frequency in rad/s.
    shape : ndarray, shape (n_dof,)
        Linear mode shape, largest entry +1.
    gamma : float
        Modal cubic coefficient :math:`\Gamma` (N/m^3 per unit modal mass).
    slope : float
        :math:`d\omega/dE` at E = 0, in rad/s per J.
    """

    mode: int
    omega0: float
    shape: np.ndarray
    gamma: float
    slope: float

    _no_plot_hint = "Plot the backbone of nv.nnm_backbone with frequency(energy) beside it."

    def _repr_body(self):
        return (f"mode={self.mode}, omega0={self.omega0:.6g}, gamma={self.gamma:.6g}, "
                f"slope={self.slope:.6g}")

    def frequency(self, energy):
        """First-order backbone :math:`\\omega_0 + (3\\Gamma/4\\omega_0^3)E` in rad/s."""
        return self.omega0 + self.slope * np.asarray(energy, dtype=float)


def nnm_first_order(system, mode=0):
    r"""Linear limit of NNM ``mode`` and the first-order slope of its backbone.

    See :class:`NNMFirstOrder` for the formula.  :math:`\Gamma` is read off the potential
    along the mass-normalised mode, :math:`\Gamma = 4\,[V(\hat{\boldsymbol\phi}) -
    \omega_0^2/2]` (exact when the restoring forces are linear + cubic).

    Parameters
    ----------
    system : System
        Conservative, second-order with interleaved states and an ``energy`` method
        (e.g. :class:`nvlib.CubicTwoDOF`).
    mode : int
        0-based index of the linear mode (ascending frequency).

    Returns
    -------
    NNMFirstOrder

    Examples
    --------
    >>> import nvlib as nv
    >>> lp = nv.nnm_first_order(nv.CubicTwoDOF(), mode=0)
    >>> round(lp.omega0, 6), round(lp.gamma, 6), round(lp.slope, 6)
    (1.0, 0.125, 0.09375)
    """
    n, pos, vel = _check_conservative(system)
    mode = check_int("mode", mode, 0, n - 1)
    w, P = _linear_modes(system, pos, vel)
    phi = P[:, mode]
    m_modal = 2.0 * float(system.energy(_state(np.zeros(n), pos, vel, phi)))
    phi_hat = phi / np.sqrt(m_modal)
    V1 = float(system.energy(_state(phi_hat, pos, vel)))
    gamma = 4.0 * (V1 - 0.5 * w[mode] ** 2)
    return NNMFirstOrder(mode=mode, omega0=float(w[mode]), shape=phi.copy(), gamma=float(gamma),
                         slope=float(3.0 * gamma / (4.0 * w[mode] ** 3)))


# --------------------------------------------------------------------------- backbone
@dataclass(frozen=True, repr=False)
class Backbone(ResponseCurve):
    r"""A backbone (one NNM family) from :func:`nnm_backbone`: a response curve in the
    energy.

    ``param`` is ``"energy"``, ``values`` the energies (J) in branch order, ``amplitude``
    the turning-point displacement :math:`|x_1(0)|`; the frequency is
    :attr:`frequency`.  Every point is a symmetric periodic orbit that starts at rest at
    the turning point ``x0[:, k]``.  ``stable`` is all True: the orbits of a conservative
    system are at best neutrally stable, and stability is not classified.

    Attributes
    ----------
    system : System
    mode : int
        Index of the linear mode the family starts from.
    method : str
        ``"shooting"`` or ``"harmonic_balance"``.
    energy : ndarray, shape (n_points,)
        Mechanical energy in J.
    frequency : ndarray, shape (n_points,)
        Fundamental frequency :math:`2\pi/T` in rad/s.
    x0 : ndarray, shape (n_dof, n_points)
        Displacements at the turning point (velocities zero there).
    coefficients : ndarray, shape (n_dof, n_harm, n_points) or None
        Cosine coefficients of the harmonics ``harmonics`` (harmonic balance only).
    harmonics : ndarray or None
        The harmonic numbers k of ``coefficients``.
    special_points : tuple of SpecialPoint
        Folds in the energy (``kind="fold"``; ``value`` in J): the ends of an
        internal-resonance tongue.
    branch : Branch
        The continuation branch behind it (unknowns and :math:`\log_{10}E`).
    success, status, message
    """

    system: object
    mode: int
    method: str
    energy: np.ndarray
    frequency: np.ndarray
    x0: np.ndarray
    coefficients: object
    harmonics: object
    special_points: tuple
    branch: object
    success: bool
    status: str
    message: str
    rtol: float = 1e-10
    atol: float = 1e-12
    n_time: int = 0
    param: str = "energy"
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def _repr_body(self):
        if self.energy.size == 0:
            return f"mode={self.mode}, method={self.method!r}, empty"
        return (f"mode={self.mode}, method={self.method!r}, n_points={self.energy.size}, "
                f"E=[{self.energy.min():.3g}, {self.energy.max():.3g}] J, "
                f"omega=[{self.frequency.min():.6g}, {self.frequency.max():.6g}] rad/s, "
                f"special_points={len(self.special_points)}")

    @property
    def values(self):
        return self.energy

    @property
    def amplitude(self):
        return np.abs(self.x0[0]) if self.x0.size else np.zeros(0)

    @property
    def stable(self):
        return np.ones(self.energy.size, dtype=bool)

    @property
    def period(self):
        """Periods 2 pi / frequency in s, shape (n_points,)."""
        return 2 * np.pi / self.frequency

    def _check_value(self, value):
        return check_real("energy", value, 0, low_open=True)

    def _interp(self, arr, p):
        i = np.clip(np.floor(p).astype(int), 0, self.energy.size - 2)
        return arr[..., i] + (p - i) * (arr[..., i + 1] - arr[..., i])

    def frequency_at(self, energy):
        """Frequencies (rad/s) of every point of the family at one energy (J), in the
        order of :meth:`amplitudes_at`.  On a branch whose energy increases throughout,
        a cubic spline in log E (error far below the continuation step); otherwise
        linear interpolation along each crossing segment."""
        E = self._check_value(energy)
        if self.energy.size >= 4 and np.all(np.diff(self.energy) > 0):
            if not self.energy[0] <= E <= self.energy[-1]:
                return np.zeros(0)
            from scipy.interpolate import CubicSpline
            if "spline" not in self._cache:
                self._cache["spline"] = CubicSpline(np.log(self.energy), self.frequency)
            return np.array([float(self._cache["spline"](np.log(E)))])
        p = self._crossings(E)
        return np.array([float(self._interp(self.frequency, q)) for q in p])

    def _state(self, i, s, value):
        q = self.x0[:, i] + s * (self.x0[:, i + 1] - self.x0[:, i])
        n = q.size
        x = np.zeros(2 * n)
        x[0::2] = q
        return x

    def motion(self, i, n_points=401):
        r"""One period of point ``i`` (an index into the branch), integrated by
        :func:`nvlib.simulate` from its turning point.

        Returns
        -------
        Trajectory
            ``n_points`` samples over :math:`[0, T]`.
        """
        from .simulate import simulate
        i = check_int("i", i, -self.energy.size, self.energy.size - 1)
        key = (i % self.energy.size, check_samples(n_points, "n_points", low=2))
        if key not in self._cache:
            x0 = np.zeros(2 * self.x0.shape[0])
            x0[0::2] = self.x0[:, key[0]]
            self._cache[key] = simulate(self.system, x0, float(self.period[key[0]]),
                                        n_points=key[1], rtol=self.rtol, atol=self.atol)
        return self._cache[key]

    def periodicity_error(self, i):
        r""":math:`\max_j\lvert\varphi_T(\mathbf x_0) - \mathbf x_0\rvert_j` of point ``i``
        over a full period (the half-period symmetry used by the solver implies it)."""
        traj = self.motion(i, n_points=3)
        return float(np.max(np.abs(traj.x[:, -1] - traj.x[:, 0])))

    def index_near(self, energy, occurrence=0):
        """Index of the branch point whose energy is nearest ``energy`` along the
        ``occurrence``-th crossing of it (0 = the lowest amplitude)."""
        occurrence = check_int("occurrence", occurrence, 0, self.energy.size)
        p = self._crossings(self._check_value(energy))
        if p.size <= occurrence:
            raise ValueError(f"`energy` = {energy:g} J is reached {p.size} time(s) on the "
                             f"backbone (range [{self.energy.min():.3g}, "
                             f"{self.energy.max():.3g}] J); `occurrence` must be < {p.size}.")
        return int(round(float(p[occurrence])))

    def plot(self, ax=None, color=None, label=None, annotate=True, **kwargs):
        """Frequency–energy plot: frequency (rad/s) against energy (J, log scale)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lab = label if label is not None else f"NNM {self.mode + 1} ({self.method})"
        artists = ax.semilogx(self.energy, self.frequency, color=color, label=lab, **kwargs)
        col = artists[0].get_color()
        if annotate:
            for sp in self.special_points:
                u = np.asarray(sp.u, dtype=float)
                w = u[-1] if self.method == "harmonic_balance" else 2 * np.pi / u[-1]
                artists += ax.plot([sp.value], [w], "o", color=col, ms=4)
        ax.set_xlabel("energy E (J)")
        ax.set_ylabel("frequency ω (rad/s)")
        return artists


class _ShootingNNM:
    """Half-period symmetry residual of a conservative system, cached per point."""

    def __init__(self, system, pos, vel, rtol, atol):
        self.system, self.pos, self.vel = system, pos, vel
        self.rtol, self.atol = rtol, atol
        self._key, self._val = None, None

    def _eval(self, u, lam):
        from .floquet import simulate_variational
        key = (tuple(np.round(u, 15)), float(lam))
        if key == self._key:
            return self._val
        n = self.pos.size
        q, T = u[:n], u[n]
        x0 = _state(q, self.pos, self.vel)
        E = float(self.system.energy(x0))
        if not (T > 0 and E > 0):
            self._key, self._val = key, (np.full(n + 1, np.nan), np.full((n + 1, n + 2), np.nan))
            return self._val
        sol = simulate_variational(self.system, x0, 0.5 * T, rtol=self.rtol, atol=self.atol,
                                   max_amplitude=1e6)
        if not sol.success:
            self._key, self._val = key, (np.full(n + 1, np.nan), np.full((n + 1, n + 2), np.nan))
            return self._val
        xf, Phi = sol.final_state, sol.fundamental_matrix
        F = np.concatenate([xf[self.vel], [np.log10(E) - lam]])
        J = np.zeros((n + 1, n + 2))
        J[:n, :n] = Phi[np.ix_(self.vel, self.pos)]
        J[:n, n] = 0.5 * self.system.rhs(0.5 * T, xf)[self.vel]
        J[n, :n] = _grad_energy(self.system, x0, self.pos) / (E * _LN10)
        J[n, n + 1] = -1.0
        self._key, self._val = key, (F, J)
        return self._val

    def F(self, u, lam):
        return self._eval(u, lam)[0]

    def jac(self, u, lam):
        return self._eval(u, lam)[1]


def _grad_energy(system, x0, pos):
    g = np.empty(pos.size)
    for j, i in enumerate(pos):
        h = 1e-6 * max(1.0, abs(x0[i]))
        xp, xm = x0.copy(), x0.copy()
        xp[i] += h
        xm[i] -= h
        g[j] = (system.energy(xp) - system.energy(xm)) / (2 * h)
    return g


class _HarmonicNNM:
    r"""Cosine-series harmonic balance with the frequency an unknown and log10 E fixed."""

    def __init__(self, system, pos, vel, ks, n_time):
        self.system, self.pos, self.vel, self.ks = system, pos, vel, ks
        N = n_time
        tau = 2 * np.pi * np.arange(N) / N
        self.C = np.cos(np.outer(ks, tau))                       # (m, N)
        self.S = np.sin(np.outer(ks, tau))
        w = np.where(ks == 0, 1.0 / N, 2.0 / N)
        self.P = self.C * w[:, None]                             # projection
        self.jac_fn = system.jacobian_function()
        self.N = N

    def unpack(self, u):
        n, m = self.pos.size, self.ks.size
        return u[:n * m].reshape(n, m), u[n * m]

    def _samples(self, A, w):
        X = A @ self.C                                           # (n, N)
        V = -w * (A * self.ks) @ self.S
        Z = np.zeros((2 * self.pos.size, self.N))
        Z[self.pos], Z[self.vel] = X, V
        return Z

    def F(self, u, lam):
        A, w = self.unpack(u)
        Z = self._samples(A, w)
        acc = np.asarray(self.system.rhs(0.0, Z))[self.vel]      # (n, N)
        R = -(w ** 2) * A * self.ks ** 2 - acc @ self.P.T
        x0 = _state(A.sum(axis=1), self.pos, self.vel)
        E = float(self.system.energy(x0))
        return np.concatenate([R.ravel(), [np.log10(E) - lam if E > 0 else np.nan]])

    def jac(self, u, lam):
        n, m = self.pos.size, self.ks.size
        A, w = self.unpack(u)
        Z = self._samples(A, w)
        Jf = self._jac_samples(Z)
        Jx = Jf[np.ix_(self.vel, self.pos)]                      # (n, n, N)
        Jv = Jf[np.ix_(self.vel, self.vel)]
        # d acc_i(tau_j) / d a_{l,k} = Jx[i,l,j] cos k tau_j - w k Jv[i,l,j] sin k tau_j
        dA = (np.einsum("ilj,kj->ilkj", Jx, self.C)
              - w * np.einsum("ilj,kj->ilkj", Jv, self.S * self.ks[:, None]))
        D = np.einsum("ilkj,pj->iplk", dA, self.P)               # (n, m, n, m)
        J = np.zeros((n * m + 1, n * m + 2))
        J[:n * m, :n * m] = -D.reshape(n * m, n * m)
        J[:n * m, :n * m] -= np.diag(np.tile(w ** 2 * self.ks ** 2, n))
        dV = -(A * self.ks) @ self.S                              # dV/dw samples (n, N)
        dacc_dw = np.einsum("ilj,lj->ij", Jv, dV)
        J[:n * m, n * m] = (-2 * w * A * self.ks ** 2 - dacc_dw @ self.P.T).ravel()
        x0 = _state(A.sum(axis=1), self.pos, self.vel)
        E = float(self.system.energy(x0))
        g = _grad_energy(self.system, x0, self.pos) / (E * _LN10)
        J[n * m, :n * m] = np.repeat(g, m)
        J[n * m, n * m + 1] = -1.0
        return J

    def _jac_samples(self, Z):
        """Jacobians (n_s, n_s, N) of the rule at the N samples (one vectorised call when
        the rule's Jacobian broadcasts, else one call per sample)."""
        p = self.system.p
        n_s, N = Z.shape
        try:
            J = self.jac_fn(0.0, Z, p)
            out = np.array([[np.broadcast_to(np.asarray(e, dtype=float), (N,)) for e in row]
                            for row in J])
            if out.shape == (n_s, n_s, N):
                return out
        except (TypeError, ValueError):
            pass
        out = np.empty((n_s, n_s, N))
        for j in range(N):
            out[:, :, j] = np.asarray(self.jac_fn(0.0, Z[:, j], p), dtype=float)
        return out


def _check_energy_range(energy_range):
    try:
        rng = np.asarray(energy_range, dtype=float)
    except (TypeError, ValueError):
        rng = np.array([np.nan])
    if rng.shape != (2,) or not np.all(np.isfinite(rng)) or not 0 < rng[0] < rng[1]:
        raise ValueError(f"`energy_range` must be (low, high) in J with 0 < low < high, "
                         f"finite, got {energy_range!r}.")
    return float(rng[0]), float(rng[1])


def nnm_backbone(system, mode=0, energy_range=(1e-3, 1.0), *, method="shooting",
                 n_harmonics=9, period_multiple=1, n_time=None, ds=0.05, ds_max=0.15,
                 max_steps=400, tol=1e-10, rtol=1e-10, atol=1e-12):
    r"""Backbone of nonlinear normal mode ``mode``: the NNM family continued in energy.

    **The family and its conditions.**  The periodic orbits of a conservative system are
    not isolated: each comes in a one-parameter family (the energy), and every orbit can
    be started at any phase.  Both freedoms must be removed before Newton's method can
    converge.  Here

    * the *phase* is fixed by starting at a turning point, all velocities zero,
      :math:`\dot{\mathbf x}(0) = \mathbf 0` (Rosenberg's NNMs of a time-reversible system
      pass through such a point);
    * the *member of the family* is fixed by the energy: the continuation parameter is
      :math:`\lambda = \log_{10}E` and the extra equation is
      :math:`\log_{10}E(\mathbf x(0), \mathbf 0) - \lambda = 0`.

    Fixing the energy plays the role of the unfolding parameter of Muñoz-Almaraz et al.
    (2003) — a fictitious damping :math:`\mu\nabla E` added to make orbits isolated, which
    converges to :math:`\mu = 0` — at lower cost, and the energy is the natural abscissa
    of the frequency–energy plot.  Because the motion is time-reversible, an orbit that
    starts at rest is periodic as soon as all velocities vanish again at half the period:
    :math:`\mathbf x(-t) = \mathbf x(t)` and :math:`\mathbf x(T/2 + s) = \mathbf x(T/2 - s)`.

    ``method="shooting"``: unknowns :math:`(\mathbf x(0), T)`, equations

    .. math:: \dot{\mathbf x}(T/2;\,\mathbf x(0)) = \mathbf 0,\qquad
              \log_{10}E(\mathbf x(0)) = \lambda,

    with the Jacobian from the variational equation
    (:func:`nvlib.floquet.simulate_variational`) over the half period.

    ``method="harmonic_balance"``: :math:`\mathbf x(t) = \sum_k \mathbf a_k\cos k\omega t`
    (the cosine series is the same phase condition), unknowns :math:`(\mathbf a_k, \omega)`,
    the Galerkin projections of :math:`\ddot{\mathbf x} - \mathbf f(\mathbf x)` on
    :math:`\cos k\omega t` (alternating frequency–time, analytic Jacobian) and the same
    energy equation at :math:`t = 0`.  Odd harmonics only when the restoring force is odd
    (:math:`\mathbf f(-\mathbf x) = -\mathbf f(\mathbf x)`), else all k = 0..H.

    Both are followed by pseudo-arclength continuation
    (:func:`nvlib.continuation.continuation`), so the branch turns round the energy folds
    of an internal-resonance tongue.

    Parameters
    ----------
    system : System
        Conservative, autonomous, second-order with interleaved states
        ``(x1, v1, x2, v2, ...)`` and an ``energy(x)`` method, e.g.
        :class:`nvlib.CubicTwoDOF`.
    mode : int
        0-based index of the linear mode the backbone starts from (ascending frequency).
    energy_range : (float, float)
        Energies in J, 0 < low < high: the backbone runs from ``low`` to ``high`` (or
        stops after ``max_steps``).  It is started from the linear mode at ``low``, or,
        when the nonlinearity is not small there, at a lower energy from which a first
        continuation climbs to ``low``.
    method : {"shooting", "harmonic_balance"}
    n_harmonics : int
        Highest harmonic H of the harmonic-balance series (>= ``period_multiple``).
    period_multiple : int
        r >= 1: follow the family as orbits of r times its period, so its frequency in
        the FEP is :math:`\omega/r` and its motion sits in harmonic r of the series
        (the backbone "S_r1" of Kerschen et al., e.g. r = 3 for the 3:1 tongue); the
        harmonic balance only.
    n_time : int, optional
        Time samples per period of the AFT (default 8 (H + 1)).
    ds, ds_max : float
        Initial and largest arclength step in (unknowns, log10 E).
    max_steps : int
    tol : float
        Newton tolerance of the continuation.
    rtol, atol : float
        Integration tolerances (shooting, and :meth:`Backbone.motion`).

    Returns
    -------
    Backbone

    Raises
    ------
    ValueError
        For a system that is not conservative (damping, forcing), not second order or has
        no ``energy``; a ``mode`` that does not exist; an empty, negative or non-finite
        ``energy_range``; an unknown ``method``; bad ``n_harmonics`` or tolerances.

    Examples
    --------
    >>> import nvlib as nv
    >>> bb = nv.nnm_backbone(nv.CubicTwoDOF(), mode=0, energy_range=(1e-3, 0.1),
    ...                      method="harmonic_balance", n_harmonics=5)
    >>> round(float(bb.frequency[0]), 4), bool(bb.frequency[-1] > bb.frequency[0])
    (1.0001, True)
    """
    from .continuation import continuation
    n, pos, vel = _check_conservative(system)
    mode = check_int("mode", mode, 0, n - 1)
    lo, hi = _check_energy_range(energy_range)
    if method not in ("shooting", "harmonic_balance"):
        raise ValueError(f"`method` must be 'shooting' or 'harmonic_balance', got {method!r}.")
    r = check_int("period_multiple", period_multiple, 1)
    if r > 1 and method != "harmonic_balance":
        raise ValueError("`period_multiple` > 1 needs method='harmonic_balance'.")
    H = check_harmonics(n_harmonics, low=r)
    n_time = None if n_time is None else check_int("n_time", n_time, 2 * H + 2, 64 * MAX_HARMONICS)
    rtol, atol, tol = check_tolerances(rtol, atol, tol)
    max_steps = check_iterations(max_steps, "max_steps")
    ds = check_real("ds", ds, 0, low_open=True)
    ds_max = check_real("ds_max", ds_max, ds)
    w, P = _linear_modes(system, pos, vel)
    phi = P[:, mode]
    # V(a phi) = A a^2 + B a^4 (+ ...): start where the nonlinear part is ~1e-4 of the
    # linear one, so the linear mode is a good guess; climb to `lo` first if it is higher
    V1 = float(system.energy(_state(phi, pos, vel)))
    V2 = float(system.energy(_state(2 * phi, pos, vel)))
    A, B = (16 * V1 - V2) / 12, (V2 - 4 * V1) / 12
    E_lin = A * (1e-4 * A / abs(B)) if abs(B) > 1e-14 * abs(A) else np.inf
    E_start = min(lo, E_lin)
    a = np.sqrt(E_start / V1)
    lam0 = np.log10(E_start)
    N = 0
    if method == "shooting":
        prob = _ShootingNNM(system, pos, vel, rtol, atol)
        u0 = np.concatenate([a * phi, [2 * np.pi / w[mode]]])
    else:
        rng = np.random.default_rng(3)
        xr = rng.uniform(-1, 1, 2 * n)
        xr[vel] = 0.0
        odd = np.allclose(system.rhs(0.0, -xr), -system.rhs(0.0, xr), rtol=1e-12, atol=1e-14)
        ks = np.arange(1, H + 1, 2) if odd else np.arange(0, H + 1)
        N = 8 * (H + 1) if n_time is None else n_time
        prob = _HarmonicNNM(system, pos, vel, ks, N)
        A0 = np.zeros((n, ks.size))
        if not np.any(ks == r):
            raise ValueError(f"`period_multiple` = {r} is an even harmonic, which the odd "
                             "series of this odd system does not hold.")
        A0[:, int(np.flatnonzero(ks == r)[0])] = a * phi
        u0 = np.concatenate([A0.ravel(), [w[mode] / r]])
    if E_start < lo:
        pre = continuation(prob.F, u0, lam0, jac=prob.jac, lam_range=(lam0, np.log10(lo)),
                           kind="algebraic", ds=ds, ds_min=min(1e-7, ds), ds_max=ds_max,
                           max_steps=max_steps, tol=tol, param_name="log10 E")
        if not (pre.success and abs(pre.lam[-1] - np.log10(lo)) < 1e-9):
            raise ValueError(f"`energy_range` low end {lo:g} J could not be reached from the "
                             f"linear mode ({pre.reason}); lower it.")
        u0, lam0 = np.asarray(pre.u[:, -1], dtype=float), float(np.log10(lo))
    br = continuation(prob.F, u0, lam0, jac=prob.jac, lam_range=(lam0, np.log10(hi)),
                      kind="algebraic", ds=ds, ds_min=min(1e-7, ds), ds_max=ds_max,
                      max_steps=max_steps, tol=tol, param_name="log10 E")
    return _backbone(system, mode, method, br, n, prob if method != "shooting" else None,
                     rtol, atol, N if method == "harmonic_balance" else 0)


def _backbone(system, mode, method, br, n, prob, rtol, atol, N):
    from .continuation import SpecialPoint
    E = 10.0 ** np.asarray(br.lam, dtype=float)
    U = np.asarray(br.u, dtype=float)
    m = 0
    if method == "shooting":
        x0, freq, coef, harm = U[:n], 2 * np.pi / U[n], None, None
    else:
        m = prob.ks.size
        coef = U[:n * m].reshape(n, m, -1)
        x0, freq, harm = coef.sum(axis=1), U[n * m], prob.ks.copy()
    sps = []
    for sp in br.special_points:
        if sp.kind in ("fold", "cyclic fold", "branch point"):
            sps.append(SpecialPoint(kind="fold" if "fold" in sp.kind else sp.kind,
                                    index=sp.index, u=sp.u, lam=10.0 ** sp.lam,
                                    eigenvalues=None, refined=sp.refined,
                                    amplitude=float(abs(sp.u[0]) if method == "shooting"
                                                    else abs(sp.u[:m].sum()))))
    return Backbone(system=system, mode=mode, method=method, energy=E, frequency=freq,
                    x0=x0, coefficients=coef, harmonics=harm, special_points=tuple(sps),
                    branch=br, success=bool(br.success), status=br.status,
                    message=br.reason, rtol=rtol, atol=atol, n_time=N)


def internal_resonance_energy(low, high, ratio=3):
    r"""Energy (J) at which ``ratio`` times the frequency of backbone ``low`` equals the
    frequency of backbone ``high``: :math:`r\,\omega_{low}(E) = \omega_{high}(E)`.

    Both backbones are read along their first monotone stretch in energy (before any
    fold), by cubic splines in :math:`\log E`, and the crossing is located by
    Brent's method.  Near this energy a tongue of :math:`r{:}1` internal resonance
    branches off backbone ``low`` (the orbits of ``high`` seen with period :math:`rT`).

    Parameters
    ----------
    low, high : Backbone
    ratio : int
        The commensurability r, a whole number in [2, 1000].

    Returns
    -------
    float
        The energy, or nan when the two curves do not cross in their common range.
    """
    from scipy.optimize import brentq
    ratio = check_int("ratio", ratio, 2, MAX_HARMONICS)
    for name, b in (("low", low), ("high", high)):
        if not isinstance(b, Backbone) or b.energy.size < 2:
            raise ValueError(f"`{name}` must be a Backbone with at least 2 points.")

    from scipy.interpolate import CubicSpline

    def mono(b):
        d = np.diff(b.energy)
        k = np.flatnonzero(d <= 0)
        end = k[0] + 1 if k.size else b.energy.size
        return np.log(b.energy[:end]), b.frequency[:end]

    l1, f1 = mono(low)
    l2, f2 = mono(high)
    if min(l1.size, l2.size) < 2:
        return float("nan")
    a, b = max(l1[0], l2[0]), min(l1[-1], l2[-1])
    if not a < b:
        return float("nan")
    s1 = CubicSpline(l1, f1) if l1.size >= 4 else (lambda s: np.interp(s, l1, f1))
    s2 = CubicSpline(l2, f2) if l2.size >= 4 else (lambda s: np.interp(s, l2, f2))

    def g(s):
        return ratio * s1(s) - s2(s)

    s = np.linspace(a, b, 400)
    gs = g(s)
    k = np.flatnonzero(np.sign(gs[:-1]) != np.sign(gs[1:]))
    if k.size == 0:
        return float("nan")
    return float(np.exp(brentq(g, s[k[0]], s[k[0] + 1], xtol=1e-13)))


def nnm_branch_switch(backbone, special_point=None, *, side=+1, h=0.05, energy_range=None,
                      ds=0.02, ds_max=0.1, max_steps=400, tol=1e-10):
    r"""The NNM family that branches off a harmonic-balance backbone at a branch point.

    At a branch point :math:`\mathbf y^* = (\mathbf u^*, \log_{10}E^*)` the null space of
    the balance Jacobian :math:`[\mathbf R_{\mathbf u}\;\mathbf R_\lambda]` is
    two-dimensional; the direction :math:`\mathbf d` of the new family is its part
    orthogonal to the old tangent.  The first point solves
    :math:`\mathbf R(\mathbf y) = \mathbf 0`, :math:`\mathbf d^{\mathsf T}(\mathbf y -
    \mathbf y^*) = \pm h` by Newton, and :func:`nvlib.continuation.continuation` follows
    the new family from there.  On the 3:1 backbone (``period_multiple=3``) the branch
    point is where the out-of-phase NNM meets a 3:1 internal resonance; the new family
    (the *tongue* U31 of Kerschen et al. 2009) mixes harmonic 1 (the in-phase motion)
    into it.

    Parameters
    ----------
    backbone : Backbone
        From :func:`nnm_backbone` with ``method="harmonic_balance"``.
    special_point : SpecialPoint or int, optional
        One of ``backbone.special_points`` (or its index there) of kind ``"branch point"``;
        default the first.
    side : {+1, -1}
        Which half of the new family.
    h : float
        Distance of the first point from the branch point along d (> 0).
    energy_range : (float, float), optional
        Window in J; default a decade around the branch point on either side.
    ds, ds_max, max_steps, tol
        As for :func:`nnm_backbone`.

    Returns
    -------
    Backbone
        ``mode`` and ``method`` as ``backbone``; ``status`` says why it stopped.

    Raises
    ------
    ValueError
        For a shooting backbone, no branch point, or bad ``side``/``h``/``energy_range``.
    """
    from .continuation import continuation
    if not isinstance(backbone, Backbone) or backbone.method != "harmonic_balance":
        got = (f"a {backbone.method!r} Backbone" if isinstance(backbone, Backbone)
               else type(backbone).__name__)
        raise ValueError("`backbone` must be a Backbone of nnm_backbone(..., "
                         f"method='harmonic_balance'), got {got}.")
    bps = backbone.special("branch point")
    if special_point is None:
        if not bps:
            raise ValueError("`backbone` has no branch point to switch at.")
        special_point = bps[0]
    special_point = check_special_point("special_point", special_point, backbone, "backbone")
    if special_point.kind != "branch point":
        raise ValueError(f"`special_point` must be a SpecialPoint of kind 'branch point', got "
                         f"{special_point.kind!r}.")
    side = check_sign("side", side)
    h = check_real("h", h, 0, low_open=True)
    ds = check_real("ds", ds, 0, low_open=True)
    ds_max = check_real("ds_max", ds_max, ds)
    max_steps = check_iterations(max_steps, "max_steps")
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    E0 = float(special_point.value)
    lo, hi = _check_energy_range((E0 / 10, E0 * 10) if energy_range is None else energy_range)
    system = backbone.system
    n, pos, vel = _check_conservative(system)
    prob = _HarmonicNNM(system, pos, vel, np.asarray(backbone.harmonics), backbone.n_time)
    u_s, lam_s = np.asarray(special_point.u, dtype=float), np.log10(E0)
    y_s = np.concatenate([u_s, [lam_s]])
    J = prob.jac(u_s, lam_s)
    _, _, Vt = np.linalg.svd(J)
    null = Vt[-2:].T                                   # (n_u + 1, 2)
    k = min(max(special_point.index, 0), backbone.energy.size - 1)
    t_old = np.asarray(backbone.branch.tangents, dtype=float)[:, k]
    c = null.T @ t_old
    d = null @ np.array([-c[1], c[0]])
    d /= np.linalg.norm(d)
    y = y_s + side * h * d
    why = "Newton did not converge in 30 iterations"
    for _ in range(30):
        with np.errstate(all="ignore"):
            r = np.concatenate([prob.F(y[:-1], y[-1]), [d @ (y - y_s) - side * h]])
        if not np.all(np.isfinite(r)):
            why = "the residual is not finite (Newton diverged)"
            break
        if np.max(np.abs(r)) < tol:
            why = None
            break
        with np.errstate(all="ignore"):
            A = np.vstack([prob.jac(y[:-1], y[-1]), d])
        try:
            step = np.linalg.solve(A, r)
        except np.linalg.LinAlgError:
            why = "the bordered Jacobian is singular"
            break
        if not np.all(np.isfinite(step)):
            why = "the bordered Jacobian is singular"
            break
        y = y - step
    if why is not None:
        raise ValueError(f"`h` = {h:g} is too large or small: {why} onto the new branch; try "
                         "another `h`.")
    if not lo < 10 ** y[-1] < hi:
        raise ValueError(f"`energy_range` ({lo:g}, {hi:g}) J must contain the first point "
                         f"of the new branch, E = {10 ** y[-1]:.6g} J.")
    # continue away from the branch point
    J1 = np.vstack([prob.jac(y[:-1], y[-1]), d])
    tan = np.linalg.solve(J1, np.r_[np.zeros(J1.shape[0] - 1), 1.0])
    direction = +1 if side * tan[-1] >= 0 else -1
    br = continuation(prob.F, y[:-1], y[-1], jac=prob.jac,
                      lam_range=(np.log10(lo), np.log10(hi)), kind="algebraic", ds=ds,
                      ds_min=min(1e-7, ds), ds_max=ds_max, max_steps=max_steps, tol=tol,
                      direction=direction, param_name="log10 E")
    return _backbone(system, backbone.mode, "harmonic_balance", br, n, prob,
                     backbone.rtol, backbone.atol, backbone.n_time)
