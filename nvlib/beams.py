"""Euler-Bernoulli beams: characteristic equations, roots and mode shapes (lecture 1.2).

For EI w'''' + rho A w_tt = 0 (Eq. 1.2.33) with w = phi(x) sin(omega t), the mode shape is
phi = a cosh(beta x) + b sinh(beta x) + c cos(beta x) + d sin(beta x) (Eq. 1.2.34) and
omega = (beta L)^2 sqrt(EI / (rho A L^4)) (Eq. 1.2.35).  The end conditions give a
transcendental characteristic equation in lambda = beta L, solved here numerically (sign
scan + Brent's method on a rescaled, bounded form of each equation).

Mode shapes come from the null space of the 4x4 boundary-condition matrix, written in
the well-conditioned basis {cos s, sin s, e^{-s}, e^{-(lambda - s)}}, s = lambda x / L,
instead of cosh/sinh, which lose all digits for higher modes.  A root of the
characteristic equation and a singular boundary matrix are two independent statements
of the same condition; :class:`BeamModes` keeps the residual of the second as a check.

A cantilever carrying a concentrated mass (and rotary inertia) at any x = aL (lecture
6.12) is two such segments joined by interface conditions: an 8 x 8 matrix in the same
basis (:func:`attached_mass_equation`, :func:`attached_mass_roots`,
:func:`attached_mass_modes`); :func:`frequency_ratio_map` and
:func:`tuned_mass_positions` find where the mass makes omega_2/omega_1 = 3.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._validation import check_int, check_array, check_real
from .results import Result

__all__ = ["END_CONDITIONS", "characteristic_equation", "beam_roots", "beam_modes",
           "BeamModes", "attached_mass_equation", "attached_mass_roots", "attached_mass_modes",
           "AttachedMassModes", "frequency_ratio_map", "tuned_mass_positions"]

#: Canonical names of the six end conditions of Table 1.2.1 (left end first).
END_CONDITIONS = ("simply-supported", "cantilever", "free-free", "clamped-clamped",
                  "clamped-hinged", "hinged-free")

_ENDS = {
    "simply-supported": ("pinned", "pinned"),
    "cantilever": ("clamped", "free"),
    "free-free": ("free", "free"),
    "clamped-clamped": ("clamped", "clamped"),
    "clamped-hinged": ("clamped", "pinned"),
    "hinged-free": ("pinned", "free"),
}
_ALIASES = {
    "pinned-pinned": "simply-supported", "hinged-hinged": "simply-supported",
    "clamped-free": "cantilever", "fixed-free": "cantilever",
    "fixed-fixed": "clamped-clamped", "clamped-pinned": "clamped-hinged",
    "fixed-pinned": "clamped-hinged", "fixed-hinged": "clamped-hinged",
    "clamped-roller": "clamped-hinged", "fixed-roller": "clamped-hinged",
    "pinned-free": "hinged-free",
}
_RIGID_BODY = {"free-free": 2, "hinged-free": 1}


def end_condition(bc):
    """The validated name of an end condition (one of :data:`END_CONDITIONS`, any case).

    Raises ``ValueError`` naming ``bc`` for anything else.
    """
    if not isinstance(bc, str):
        raise ValueError(f"`bc` must be a string, one of {END_CONDITIONS}, got {bc!r}.")
    key = bc.strip().lower().replace("_", "-").replace(" ", "-")
    key = _ALIASES.get(key, key)
    if key not in _ENDS:
        raise ValueError(f"Unknown end condition `bc` = {bc!r}; use one of {END_CONDITIONS} "
                         f"(aliases: {sorted(_ALIASES)}).")
    return key


def _mass_ratio(bc, mass_ratio):
    mu = check_real("mass_ratio", mass_ratio, 0.0)
    if mu > 0 and bc != "cantilever":
        raise ValueError("A tip mass (`mass_ratio` > 0) is supported for the cantilever only.")
    return mu


def characteristic_equation(bc, lam, mass_ratio=0.0):
    """Rescaled characteristic function of end condition ``bc`` at lambda = beta L.

    =================  ==========================================  ===========================
    end condition      characteristic equation                     evaluated form
    =================  ==========================================  ===========================
    simply-supported   sin(lam) = 0                                sin(lam)
    cantilever         1 + cos(lam) cosh(lam) = 0                  cos(lam) + sech(lam)
    free-free          1 - cos(lam) cosh(lam) = 0                  cos(lam) - sech(lam)
    clamped-clamped    1 - cos(lam) cosh(lam) = 0                  cos(lam) - sech(lam)
    clamped-hinged     tan(lam) = tanh(lam)                        cos(lam) tanh(lam) - sin(lam)
    hinged-free        tan(lam) = tanh(lam)                        cos(lam) tanh(lam) - sin(lam)
    =================  ==========================================  ===========================

    With a tip mass ``mass_ratio`` = M / (rho A L) on a cantilever:
    1 + cos cosh + mu lam (cos sinh - sin cosh) = 0, evaluated divided by cosh.
    """
    bc = end_condition(bc)
    mu = _mass_ratio(bc, mass_ratio)
    lam = np.asarray(lam, dtype=float)
    with np.errstate(over="ignore"):        # cosh overflows beyond lam ~ 710: sech = 0 exactly
        c, s, sech, th = np.cos(lam), np.sin(lam), 1 / np.cosh(lam), np.tanh(lam)
    if bc == "simply-supported":
        return s
    if bc == "cantilever":
        return c + sech + mu * lam * (c * th - s)
    if bc in ("free-free", "clamped-clamped"):
        return c - sech
    return c * th - s


def beam_roots(bc, n_modes=3, *, mass_ratio=0.0, include_rigid_body=False):
    """First ``n_modes`` roots lambda_n = beta_n L of the characteristic equation.

    Parameters
    ----------
    bc : str
        End condition, one of :data:`END_CONDITIONS` (aliases such as "clamped-free",
        "pinned-pinned", "clamped-roller" are accepted).
    n_modes : int
        Number of roots (>= 1).
    mass_ratio : float
        Tip mass over beam mass, M / (rho A L), cantilever only (>= 0).
    include_rigid_body : bool
        Prepend the zero roots of the rigid-body modes (two for free-free, one for
        hinged-free), as Table 1.2.1 does for the hinged-free beam.

    Returns
    -------
    ndarray
        lambda values (dimensionless); Table 1.2.1 lists lambda^2.

    Examples
    --------
    >>> beam_roots("cantilever", 2).round(4)
    array([1.8751, 4.6941])
    """
    bc = end_condition(bc)
    mu = _mass_ratio(bc, mass_ratio)
    n_modes = check_int("n_modes", n_modes, 1, 1000)
    n_rigid = _RIGID_BODY.get(bc, 0) if include_rigid_body else 0
    n_flex = max(n_modes - n_rigid, 0)
    roots = [0.0] * min(n_rigid, n_modes)
    if n_flex:
        start = 1e-4 if mu > 0 else 0.5     # a heavy tip mass pushes the first root to 0
        grid = np.concatenate([np.geomspace(start, 1.0, 200),
                               np.arange(1.0, (n_flex + 2) * math.pi, 0.01)])
        vals = characteristic_equation(bc, grid, mu)
        idx = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
        for i in idx[:n_flex]:
            from scipy.optimize import brentq
            roots.append(brentq(lambda z: float(characteristic_equation(bc, z, mu)),
                                grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14))
    return np.array(roots[:n_modes])


# -- mode shapes --------------------------------------------------------------------------
def _basis(s, k, lam):
    """k-th s-derivative of (cos s, sin s, e^{-s}, e^{-(lam - s)})."""
    cs = [np.cos(s), -np.sin(s), -np.cos(s), np.sin(s)][k]
    sn = [np.sin(s), np.cos(s), -np.sin(s), -np.cos(s)][k]
    return np.array([cs, sn, (-1) ** k * np.exp(-s), np.exp(-(lam - s))])


def _bc_rows(end, s, lam, mu=0.0):
    if end == "clamped":
        return [_basis(s, 0, lam), _basis(s, 1, lam)]
    if end == "pinned":
        return [_basis(s, 0, lam), _basis(s, 2, lam)]
    # free end, possibly carrying a tip mass: phi'' = 0, phi''' + mu lam phi = 0
    return [_basis(s, 2, lam), _basis(s, 3, lam) + mu * lam * _basis(s, 0, lam)]


def _shape_coefficients(bc, lam, mu):
    left, right = _ENDS[bc]
    B = np.array(_bc_rows(left, 0.0, lam) + _bc_rows(right, lam, lam, mu))
    _, sv, vt = np.linalg.svd(B)
    return vt[-1], sv[-1] / sv[0]


@lru_cache(maxsize=8)
def _gauss_legendre(n):
    """Gauss-Legendre nodes and weights on [-1, 1], cached (numpy's leggauss solves an
    n x n eigenproblem at every call, which dominated ``shapes(..., normalize="mass")``)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


def _rigid_shape(bc, j, xi):
    if bc == "hinged-free" or j == 1:
        return xi if bc == "hinged-free" else 2 * xi - 1
    return np.ones_like(xi)


@dataclass(frozen=True, repr=False)
class BeamModes(Result):
    """Roots and mode shapes of a beam; see :func:`beam_modes`.

    Attributes
    ----------
    bc : str
        End condition.
    mass_ratio : float
        Tip mass ratio M/(rho A L) (cantilever only).
    lam : ndarray
        beta_n L.
    frequency_parameter : ndarray
        (beta_n L)^2, the quantity of Table 1.2.1.
    residuals : ndarray
        Smallest/largest singular value of the boundary matrix at each root (~1e-15 when
        the root and the boundary conditions agree; 0 for rigid-body modes).
    """

    bc: str
    mass_ratio: float
    lam: np.ndarray
    frequency_parameter: np.ndarray
    residuals: np.ndarray
    normalize: str

    def __repr__(self):
        vals = ", ".join(f"{v:.6g}" for v in self.frequency_parameter)
        return f"BeamModes({self.bc!r}, (beta L)^2 = [{vals}])"

    def frequencies(self, E, I, rho_A, L):
        """Natural frequencies in rad/s, omega = (beta L)^2 sqrt(E I / (rho_A L^4)), Eq. 1.2.35.

        E in Pa, I in m^4, rho_A (mass per unit length) in kg/m, L in m.
        """
        E = check_real("E", E, 0, low_open=True)
        I = check_real("I", I, 0, low_open=True)
        rho_A = check_real("rho_A", rho_A, 0, low_open=True)
        L = check_real("L", L, 0, low_open=True)
        return self.frequency_parameter * math.sqrt(E * I / (rho_A * L**4))

    def shapes(self, xi, derivative=0):
        """Mode shapes phi_n(xi) at positions xi = x/L in [0, 1]; shape (n_modes, len(xi)).

        Sign and scale are fixed on an internal fine grid, so they do not depend on ``xi``:
        the first clearly non-zero value is positive, and the scale follows ``normalize``.
        ``derivative`` = k in {0, 1, 2, 3} gives the exact k-th derivative
        d^k phi_n / d xi^k of the same (signed, scaled) shapes instead, e.g. for the
        Galerkin coefficients int phi_i' phi_j' dxi of lectures 2.6 and 5.2.
        """
        xi = check_array("xi", xi, ndim=1)
        if xi.min() < 0 or xi.max() > 1:
            raise ValueError("`xi` = x/L must lie in [0, 1].")
        if isinstance(derivative, bool) or derivative not in (0, 1, 2, 3):
            raise ValueError(f"`derivative` must be 0, 1, 2 or 3, got {derivative!r}.")
        fine = np.linspace(0.0, 1.0, 4001)
        out = []
        for j, lam in enumerate(self.lam):
            ref = self._raw(j, lam, fine)
            sign = 1.0 if ref[np.argmax(np.abs(ref) > 1e-2 * np.abs(ref).max())] >= 0 else -1.0
            if self.normalize == "max":
                scale = 1.0 / np.abs(ref).max()
            else:
                nodes, weights = _gauss_legendre(200)   # exact to ~1e-15
                gl = self._raw(j, lam, (nodes + 1) / 2)
                tip = self._raw(j, lam, np.array([1.0]))[0]
                scale = 1.0 / math.sqrt(0.5 * weights @ gl**2 + self.mass_ratio * tip**2)
            out.append(sign * scale * self._raw(j, lam, xi, int(derivative)))
        return np.array(out)

    def _raw(self, j, lam, xi, derivative=0):
        if lam == 0.0:
            if derivative == 0:
                return _rigid_shape(self.bc, j, xi).astype(float)
            ends = _rigid_shape(self.bc, j, np.array([0.0, 1.0])).astype(float)
            slope = ends[1] - ends[0] if derivative == 1 else 0.0     # linear shapes
            return np.full(xi.shape, slope)
        coef, _ = _shape_coefficients(self.bc, lam, self.mass_ratio)
        return lam**derivative * (coef @ _basis(lam * xi, derivative, lam))

    def plot(self, ax=None, n_points=401, **kwargs):
        """Draw the mode shapes against x/L; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        xi = np.linspace(0, 1, n_points)
        lines = []
        for i, (phi, p) in enumerate(zip(self.shapes(xi), self.frequency_parameter)):
            lines += ax.plot(xi, phi, label=f"mode {i + 1}: (βL)² = {p:.4g}", **kwargs)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("x / L")
        ax.set_ylabel("φ(x)")
        ax.legend(fontsize="small")
        return lines


def beam_modes(bc, n_modes=4, *, mass_ratio=0.0, include_rigid_body=False, normalize="max"):
    """Roots and mode shapes of an Euler-Bernoulli beam.

    Parameters
    ----------
    bc, n_modes, mass_ratio, include_rigid_body
        As for :func:`beam_roots`.
    normalize : {"max", "mass"}
        "max": largest ``abs(phi)`` = 1; "mass": int_0^1 phi^2 dxi + mu phi(1)^2 = 1.

    Returns
    -------
    BeamModes

    Examples
    --------
    >>> modes = beam_modes("simply-supported", 3)
    >>> modes.frequency_parameter.round(2)
    array([ 9.87, 39.48, 88.83])
    """
    if normalize not in ("max", "mass"):
        raise ValueError(f"`normalize` must be 'max' or 'mass', got {normalize!r}.")
    bc = end_condition(bc)
    mu = _mass_ratio(bc, mass_ratio)
    lam = beam_roots(bc, n_modes, mass_ratio=mu, include_rigid_body=include_rigid_body)
    residuals = np.array([0.0 if l == 0 else _shape_coefficients(bc, l, mu)[1] for l in lam])
    return BeamModes(bc=bc, mass_ratio=mu, lam=lam, frequency_parameter=lam**2,
                     residuals=residuals, normalize=normalize)


# -- a cantilever carrying a concentrated mass anywhere along it ------------------------------
def _attached_args(mass_ratio, position, rotary_inertia):
    mu = check_real("mass_ratio", mass_ratio, 0.0)
    a = check_real("position", position, 0.0, 1.0)
    j = check_real("rotary_inertia", rotary_inertia, 0.0)
    return mu, a, j


def _attached_matrix(lam, mu, a, j):
    """8 x 8 matrix of the two-segment cantilever (unknowns: 4 coefficients per segment in
    the bounded basis of :func:`_basis`, segment 1 on [0, a], segment 2 on [a, 1]);
    ``lam`` a float (8, 8) or an array (N, 8, 8)."""
    lam = np.asarray(lam, dtype=float)
    la, lb = lam * a, lam * (1.0 - a)
    zero = np.zeros_like(lam)
    z = np.zeros((4,) + lam.shape)

    def B(s, k, l):
        return _basis(s + zero, k, l)

    rows = [np.concatenate([B(0.0, 0, la), z]),                    # phi(0) = 0
            np.concatenate([B(0.0, 1, la), z])]                    # phi'(0) = 0
    for k in (0, 1):                                               # phi, phi' continuous
        rows.append(np.concatenate([B(la, k, la), -B(0.0, k, lb)]))
    # [phi_ss] = -j lam^3 phi_s (rotary inertia), [phi_sss] = mu lam phi (the mass)
    rows.append(np.concatenate([-B(la, 2, la) + j * lam**3 * B(la, 1, la), B(0.0, 2, lb)]))
    rows.append(np.concatenate([-B(la, 3, la) - mu * lam * B(la, 0, la), B(0.0, 3, lb)]))
    rows.append(np.concatenate([z, B(lb, 2, lb)]))                 # free end
    rows.append(np.concatenate([z, B(lb, 3, lb)]))
    M = np.array(rows)                                             # (8, 8, ...)
    return np.moveaxis(M, (0, 1), (-2, -1)) if lam.ndim else M


def attached_mass_equation(lam, mass_ratio, position, rotary_inertia=0.0):
    r"""Characteristic function of a cantilever carrying a concentrated mass at x = a L.

    The beam :math:`\phi'''' = \lambda^4\phi` on [0, a) and (a, 1] (xi = x/L,
    :math:`\lambda = \beta L`) is clamped at 0 and free at 1; at xi = a the deflection,
    slope and (without rotary inertia) curvature are continuous and the shear force jumps
    by the mass's inertia force,

    .. math::

        [\phi''']_a = \mu\lambda^4\phi(a), \qquad [\phi'']_a = -j\lambda^4\phi'(a),

    with mu = M/(rho A L) and j = J/(rho A L^3) (rotary inertia of the attached body).
    The function returned is the determinant of the 8 x 8 boundary/interface matrix,
    written in the bounded basis (cos s, sin s, e^{-s}, e^{-(l - s)}) of each segment, so
    it stays of order one for any lambda; its zeros are the lambda_n.

    At a = 1 the roots are those of the classical tip-mass equation
    ``1 + cos cosh + mu lam (cos sinh - sin cosh) = 0``; mu = j = 0 gives the uniform
    cantilever, 1 + cos lam cosh lam = 0.

    Parameters
    ----------
    lam : float or array_like
        lambda = beta L (> 0).
    mass_ratio : float
        mu >= 0.
    position : float
        a = x_mass / L in [0, 1]; anything else raises ``ValueError`` naming ``position``.
    rotary_inertia : float
        j >= 0.

    Returns
    -------
    float or ndarray
    """
    mu, a, j = _attached_args(mass_ratio, position, rotary_inertia)
    lam_arr = np.asarray(lam, dtype=float)
    out = np.linalg.det(_attached_matrix(lam_arr.ravel(), mu, a, j))
    return out.reshape(lam_arr.shape) if lam_arr.ndim else float(out[0])


def attached_mass_roots(n_modes=2, *, mass_ratio, position, rotary_inertia=0.0):
    """First ``n_modes`` roots lambda_n = beta_n L of :func:`attached_mass_equation`.

    Examples
    --------
    >>> attached_mass_roots(2, mass_ratio=0.0, position=0.5).round(4)
    array([1.8751, 4.6941])
    """
    mu, a, j = _attached_args(mass_ratio, position, rotary_inertia)
    n_modes = check_int("n_modes", n_modes, 1, 20)
    from scipy.optimize import brentq

    def f(z):
        return float(np.linalg.det(_attached_matrix(z, mu, a, j)))

    grid = np.concatenate([np.geomspace(1e-3, 1.0, 120)[:-1],
                           np.arange(1.0, (n_modes + 2) * math.pi, 0.02)])
    vals = np.linalg.det(_attached_matrix(grid, mu, a, j))
    idx = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
    roots = [brentq(f, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14) for i in idx[:n_modes]]
    if len(roots) < n_modes:
        raise RuntimeError("attached_mass_roots: fewer roots than requested were bracketed.")
    return np.array(roots)


@dataclass(frozen=True, repr=False)
class AttachedMassModes(Result):
    """Modes of a cantilever with a concentrated mass; see :func:`attached_mass_modes`.

    Attributes
    ----------
    mass_ratio, position, rotary_inertia : float
        mu = M/(rho A L), a = x_M/L, j = J/(rho A L^3).
    lam : ndarray
        beta_n L.
    frequency_parameter : ndarray
        (beta_n L)^2: omega_n = (beta_n L)^2 sqrt(EI/(rho A L^4)).
    residuals : ndarray
        Smallest/largest singular value of the 8 x 8 matrix at each root.
    coefficients : ndarray, shape (n_modes, 8)
        Null vectors (segment 1, then segment 2), scaled so that the modes are
        mass-normalised: int_0^1 phi^2 dxi + mu phi(a)^2 + j phi'(a)^2 = 1, and signed
        with phi''(0) > 0 (rising from the clamp, as :meth:`BeamModes.shapes`).
    """

    mass_ratio: float
    position: float
    rotary_inertia: float
    lam: np.ndarray
    frequency_parameter: np.ndarray
    residuals: np.ndarray
    coefficients: np.ndarray

    def __repr__(self):
        vals = ", ".join(f"{v:.6g}" for v in self.frequency_parameter)
        return (f"AttachedMassModes(mu={self.mass_ratio:g}, a={self.position:g}, "
                f"j={self.rotary_inertia:g}, (beta L)^2 = [{vals}])")

    @property
    def ratio(self):
        """omega_2 / omega_1 (nan for a single mode)."""
        f = self.frequency_parameter
        return float(f[1] / f[0]) if f.size > 1 else float("nan")

    def frequencies(self, E, I, rho_A, L):
        """Natural frequencies in rad/s (Eq. 1.2.35); E in Pa, I in m^4, rho_A kg/m, L m."""
        E = check_real("E", E, 0, low_open=True)
        I = check_real("I", I, 0, low_open=True)
        rho_A = check_real("rho_A", rho_A, 0, low_open=True)
        L = check_real("L", L, 0, low_open=True)
        return self.frequency_parameter * math.sqrt(E * I / (rho_A * L**4))

    def shapes(self, xi, derivative=0, side="auto"):
        """Mass-normalised mode shapes d^k phi_n/dxi^k at xi in [0, 1]; (n_modes, len(xi)).

        ``side``: "auto" uses the segment each xi lies in (at xi = a the outer one, where
        the third derivative -- and the second with rotary inertia -- jumps); "left" or
        "right" evaluate the inner or outer segment's closed form everywhere (for
        quadrature on one segment).
        """
        if side not in ("auto", "left", "right"):
            raise ValueError(f"`side` must be 'auto', 'left' or 'right', got {side!r}.")
        xi = check_array("xi", xi, ndim=1)
        if xi.min() < 0 or xi.max() > 1:
            raise ValueError("`xi` = x/L must lie in [0, 1].")
        if isinstance(derivative, bool) or derivative not in (0, 1, 2, 3):
            raise ValueError(f"`derivative` must be 0, 1, 2 or 3, got {derivative!r}.")
        return np.array([_attached_shape(c, l, self.position, xi, int(derivative), side)
                         for c, l in zip(self.coefficients, self.lam)])

    def plot(self, ax=None, n_points=401, **kwargs):
        """Draw the mode shapes against x/L and mark the mass; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        xi = np.linspace(0, 1, n_points)
        lines = []
        for i, (phi, p) in enumerate(zip(self.shapes(xi), self.frequency_parameter)):
            lines += ax.plot(xi, phi, label=f"mode {i + 1}: (βL)² = {p:.4g}", **kwargs)
        ax.axhline(0, color="0.6", lw=0.8)
        lines += ax.plot([self.position], [0.0], "ks", markersize=9, label="mass")
        ax.set_xlabel("x / L")
        ax.set_ylabel("φ(x)")
        ax.legend(fontsize="small")
        return lines


def _attached_shape(coef, lam, a, xi, derivative=0, side="auto"):
    out = np.empty_like(xi)
    left = xi < a if side == "auto" else np.full(xi.shape, side == "left")
    if left.any():
        out[left] = coef[:4] @ _basis(lam * xi[left], derivative, lam * a)
    if (~left).any():
        out[~left] = coef[4:] @ _basis(lam * (xi[~left] - a), derivative, lam * (1 - a))
    return lam**derivative * out


def attached_mass_modes(n_modes=2, *, mass_ratio, position, rotary_inertia=0.0):
    r"""Frequencies and mass-normalised modes of a cantilever carrying a concentrated mass.

    Parameters
    ----------
    n_modes : int
        1..20.
    mass_ratio : float
        mu = M/(rho A L) >= 0.
    position : float
        a = x_M / L in [0, 1] (``ValueError`` naming ``position`` otherwise).
    rotary_inertia : float
        j = J/(rho A L^3) >= 0 of the attached body.

    Returns
    -------
    AttachedMassModes

    Examples
    --------
    >>> m = attached_mass_modes(2, mass_ratio=0.5, position=1.0)
    >>> bool(np.allclose(m.lam, beam_roots("cantilever", 2, mass_ratio=0.5)))
    True
    """
    mu, a, j = _attached_args(mass_ratio, position, rotary_inertia)
    lam = attached_mass_roots(n_modes, mass_ratio=mu, position=a, rotary_inertia=j)
    nodes, weights = _gauss_legendre(120)
    coefs, res = [], []
    for l in lam:
        _, sv, vt = np.linalg.svd(_attached_matrix(l, mu, a, j))
        c = vt[-1]
        res.append(sv[-1] / sv[0])
        norm = 0.0
        for lo, hi in ((0.0, a), (a, 1.0)):
            if hi > lo:
                x = lo + (hi - lo) * (nodes + 1) / 2
                norm += 0.5 * (hi - lo) * weights @ _attached_shape(c, l, a, x) ** 2
        pa = _attached_shape(c, l, a, np.array([a]))[0]
        da = _attached_shape(c, l, a, np.array([a]), 1)[0]
        c = c / math.sqrt(norm + mu * pa**2 + j * da**2)
        if _attached_shape(c, l, a, np.array([0.0]), 2, "left")[0] < 0:
            c = -c                                     # curvature at the clamp positive
        coefs.append(c)
    return AttachedMassModes(mass_ratio=mu, position=a, rotary_inertia=j, lam=lam,
                             frequency_parameter=lam**2, residuals=np.array(res),
                             coefficients=np.array(coefs))


def frequency_ratio_map(mass_ratios, positions, *, rotary_inertia=0.0):
    """omega_2/omega_1 of a cantilever with a concentrated mass, over masses and positions.

    Parameters
    ----------
    mass_ratios : array_like, shape (m,)
        mu values (>= 0).
    positions : array_like, shape (n,)
        a = x_M/L values in [0, 1].
    rotary_inertia : float
        j >= 0 (the same for every point).

    Returns
    -------
    ndarray, shape (m, n)
        (lambda_2/lambda_1)^2 at every (mu, a).
    """
    mus = check_array("mass_ratios", mass_ratios, ndim=1)
    pos = check_array("positions", positions, ndim=1)
    if mus.min() < 0:
        raise ValueError("`mass_ratios` must be >= 0.")
    if pos.min() < 0 or pos.max() > 1:
        raise ValueError(f"`positions` must lie on the beam, in [0, 1]; got "
                         f"[{pos.min():g}, {pos.max():g}].")
    out = np.empty((mus.size, pos.size))
    for i, mu in enumerate(mus):
        for k, a in enumerate(pos):
            lam = attached_mass_roots(2, mass_ratio=mu, position=a,
                                      rotary_inertia=rotary_inertia)
            out[i, k] = (lam[1] / lam[0]) ** 2
    return out


def tuned_mass_positions(mass_ratio, ratio=3.0, *, rotary_inertia=0.0, n_grid=41):
    """Positions a in [0, 1] of a concentrated mass that make omega_2/omega_1 = ``ratio``.

    Brackets sign changes of omega_2/omega_1 - ratio on ``n_grid`` positions and refines
    each with Brent's method.  An empty array means the mass cannot tune the beam (for a
    point mass on a uniform cantilever, 3:1 needs mu above about 5.4).

    Examples
    --------
    >>> tuned_mass_positions(8.0).round(4)
    array([0.1938, 0.2988])
    >>> tuned_mass_positions(1.0).size
    0
    """
    mu, _, j = _attached_args(mass_ratio, 0.5, rotary_inertia)
    r = check_real("ratio", ratio, 1.0, low_open=True)
    n_grid = check_int("n_grid", n_grid, 3, 2001)
    from scipy.optimize import brentq

    def g(a):
        lam = attached_mass_roots(2, mass_ratio=mu, position=a, rotary_inertia=j)
        return (lam[1] / lam[0]) ** 2 - r

    grid = np.linspace(0.0, 1.0, n_grid)
    vals = np.array([g(a) for a in grid])
    idx = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
    return np.array([brentq(g, grid[i], grid[i + 1], xtol=1e-13) for i in idx])
