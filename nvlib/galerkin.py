"""Galerkin reduction of nonlinear beams to a few modal equations (lectures 06, 09, 29).

The deflection is expanded in linear mode shapes, ``w(xi, tau) = sum_i q_i(tau) phi_i(xi)``
(xi = x/L), and the Lagrangian (or, equivalently for these conservative problems, the
weak form of the field equation) is projected onto the modes.  Every reduced model has
the form

.. math::

    \\ddot q_i + \\sum_j K_{ij} q_j + \\sum_{jkl}\\Gamma_{ijkl} q_j q_k q_l
    + \\sum_{jkl}\\Lambda_{ijkl}\\, q_j (q_k \\ddot q_l + \\dot q_k \\dot q_l)
    = -2\\zeta_i\\omega_i\\dot q_i + f_i\\cos\\Omega\\tau ,

with a linear stiffness K (diagonal, ``lambda_i**4``, for a beam without axial load), a
totally symmetric cubic stiffness Gamma (geometric nonlinearity) and the inertia
nonlinearity Lambda (zero for the stretched beam and the string).  The coefficients are
integrals of the mode shapes and their derivatives, evaluated by Clenshaw-Curtis
quadrature on Chebyshev points; the running integrals needed by the inertia term are
spectral (Chebyshev-series) integrals on the same points.

Mode shapes and their derivatives come from :mod:`nvlib.beams`
(``BeamModes.shapes(xi, derivative=k)``), i.e. the exact analytic derivatives of the
closed-form shapes -- no numerical differentiation -- renormalised with the quadrature
of this module so that the mass Gram matrix (with the tip-mass weight) is the identity
to rounding.

References
----------
Crespo da Silva & Glynn, J. Struct. Mech. 6 (1978) 437-448; Nayfeh & Pai, *Linear and
Nonlinear Structural Mechanics* (Wiley 2004), ch. 5; Nayfeh & Mook, *Nonlinear
Oscillations* (1979), sec. 7.5; Woinowsky-Krieger, J. Appl. Mech. 17 (1950) 35-36;
Trefethen, *Spectral Methods in MATLAB* (2000), ch. 12 (Clenshaw-Curtis).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ._validation import check_array, check_real
from .beams import attached_mass_modes, end_condition, beam_modes
from .results import Result
from .systems import System

__all__ = ["GalerkinModes", "ReducedModel", "ReducedSystem", "galerkin_modes",
           "attached_mass_galerkin_modes",
           "reduce_stretched_beam", "reduce_string", "reduce_inextensible_cantilever",
           "MAX_MODES"]

#: Largest number of modes accepted by the reductions.
MAX_MODES = 20


# -- Chebyshev machinery -------------------------------------------------------------------
def _chebyshev_nodes(n):
    """Chebyshev-Lobatto points on [0, 1] (increasing) and Clenshaw-Curtis weights."""
    from scipy.fft import dct
    N = n - 1
    x = -np.cos(np.pi * np.arange(n) / N)          # increasing on [-1, 1]
    moments = np.zeros(n)
    k = np.arange(0, n, 2)
    moments[k] = 2.0 / (1.0 - k.astype(float) ** 2)
    gamma = np.ones(n)
    gamma[[0, -1]] = 0.5
    w = gamma * dct(moments, type=1) / N           # weights at cos(pi j / N), j = 0..N
    return (x + 1) / 2, x, w[::-1] / 2


def _chebyshev_coefficients(values):
    """Coefficients a_k of sum a_k T_k(x) interpolating values at the increasing nodes."""
    from scipy.fft import dct
    N = values.shape[-1] - 1
    a = dct(values[..., ::-1], type=1, axis=-1) / N
    a[..., 0] /= 2
    a[..., -1] /= 2
    return a


def _cumulative(values, x):
    """Running integral int_0^xi f dxi at every node (spectral), values (..., n).

    Interpolate by a Chebyshev series (DCT-I), integrate the series term by term
    (``chebint``) and evaluate the degree-(N + 1) result back at the nodes with a DCT-I:
    ``T_k(cos(pi j/N)) = cos(pi j k/N)`` and ``T_{N+1}(cos(pi j/N)) = (-1)^j cos(pi j/N)``.
    """
    from numpy.polynomial import chebyshev as C
    from scipy.fft import dct
    N = values.shape[-1] - 1
    c = C.chebint(_chebyshev_coefficients(values), lbnd=-1, axis=-1) / 2   # dxi = dx / 2
    y = c[..., : N + 1].copy()
    y[..., 0] *= 2
    y[..., N] *= 2
    f = dct(y, type=1, axis=-1) / 2                  # at cos(pi j / N), j = 0..N
    j = np.arange(N + 1)
    f += c[..., N + 1, None] * (-1.0) ** j * np.cos(np.pi * j / N)
    return f[..., ::-1]


def _modes_count(n_modes):
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)):
        raise ValueError(f"`n_modes` must be an integer in [1, {MAX_MODES}], got {n_modes!r}.")
    if not 1 <= n_modes <= MAX_MODES:
        raise ValueError(f"`n_modes` = {n_modes} is outside the allowed range [1, {MAX_MODES}].")
    return int(n_modes)


def _quad_count(n_quad):
    if isinstance(n_quad, bool) or not isinstance(n_quad, (int, np.integer)):
        raise ValueError(f"`n_quad` must be an integer in [17, 20001], got {n_quad!r}.")
    if not 17 <= n_quad <= 20001:
        raise ValueError(f"`n_quad` = {n_quad} is outside the allowed range [17, 20001].")
    return int(n_quad)


# -- modes on the quadrature grid ------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class GalerkinModes(Result):
    """Mode shapes and derivatives on a quadrature grid, with their Gram matrices.

    Attributes
    ----------
    bc : str
        End condition (see :data:`nvlib.beams.END_CONDITIONS`).
    mass_ratio : float
        Tip mass over beam mass, mu = M/(rho A L) (cantilever only).
    lam : ndarray
        beta_i L; the nondimensional frequencies are ``lam**2``.
    xi : ndarray, shape (n_quad,)
        Chebyshev-Lobatto nodes on [0, 1] (0 and 1 included).
    weights : ndarray, shape (n_quad,)
        Clenshaw-Curtis weights: ``sum(weights * f(xi)) ~ int_0^1 f dxi``.
    phi : ndarray, shape (4, n_modes, n_quad)
        ``phi[k, i]`` is d^k phi_i / dxi^k at the nodes (k = 0..3).
    tip : ndarray, shape (4, n_modes)
        The same at xi = 1.
    mass_gram : ndarray
        ``int phi_i phi_j dxi + mu phi_i(1) phi_j(1)``: the identity.
    stiffness_gram : ndarray
        ``int phi_i'' phi_j'' dxi``: ``diag(lam**4)``.
    slope_gram : ndarray
        ``int phi_i' phi_j' dxi`` (geometric stiffness of an axial force).
    """

    bc: str
    mass_ratio: float
    lam: np.ndarray
    xi: np.ndarray
    weights: np.ndarray
    phi: np.ndarray
    tip: np.ndarray
    mass_gram: np.ndarray
    stiffness_gram: np.ndarray
    slope_gram: np.ndarray
    mass_position: float = 1.0
    rotary_inertia: float = 0.0
    split: int = 0
    at_mass: np.ndarray | None = None

    def __repr__(self):
        vals = ", ".join(f"{v:.6g}" for v in self.frequencies)
        where = "" if self.at_mass is None else \
            f", a={self.mass_position:g}, j={self.rotary_inertia:g}"
        return (f"GalerkinModes({self.bc!r}, mu={self.mass_ratio:g}{where}, "
                f"n_quad={self.xi.size}, omega = [{vals}])")

    @property
    def n_modes(self):
        return self.phi.shape[1]

    @property
    def frequencies(self):
        """Nondimensional natural frequencies omega_i = (beta_i L)^2 (Table 1.2.1)."""
        return self.lam**2

    def integrate(self, values):
        """Quadrature ``int_0^1 values dxi`` over the last axis."""
        return np.asarray(values) @ self.weights

    def cumulative(self, values):
        """Running integral ``int_0^xi values dxi'`` at every node (last axis).

        On a two-segment grid (a mass inside the span, ``split`` > 0) each segment is
        integrated spectrally on its own and the second starts from the first's end.
        """
        values = np.asarray(values, dtype=float)
        if not self.split:
            return _cumulative(values, None)
        k, a = self.split, self.mass_position
        first = a * _cumulative(values[..., :k], None)
        second = (1 - a) * _cumulative(values[..., k:], None) + first[..., -1:]
        return np.concatenate([first, second], axis=-1)

    def plot(self, ax=None, derivative=0, **kwargs):
        """Draw the (derivatives of the) mode shapes against x/L; returns the lines."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = []
        for i, om in enumerate(self.frequencies):
            lines += ax.plot(self.xi, self.phi[derivative, i],
                             label=f"mode {i + 1}: ω = {om:.4g}", **kwargs)
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_xlabel("x / L")
        ax.set_ylabel("φ" + "′" * derivative)
        ax.legend(fontsize="small")
        return lines


def galerkin_modes(bc, n_modes, *, mass_ratio=0.0, n_quad=2001):
    """Mass-normalised beam modes, their derivatives and Gram matrices on a quadrature grid.

    Parameters
    ----------
    bc : str
        End condition, as for :func:`nvlib.beam_modes`.
    n_modes : int
        Number of modes, 1..:data:`MAX_MODES`.
    mass_ratio : float
        Tip mass ratio mu = M/(rho A L) >= 0 (cantilever only).  The modes are normalised
        with the tip-mass weight, ``int phi_i phi_j dxi + mu phi_i(1) phi_j(1) = delta_ij``,
        the inner product in which the tip-mass modes are orthogonal.
    n_quad : int
        Number of Chebyshev-Lobatto nodes, 17..20001.  The shapes are entire functions,
        so the quadrature converges spectrally; 2001 resolves far more modes than
        :data:`MAX_MODES`.

    Returns
    -------
    GalerkinModes

    Raises
    ------
    ValueError
        For an unknown ``bc``, ``n_modes`` or ``n_quad`` out of range, ``mass_ratio`` < 0
        or a tip mass on a beam other than the cantilever.

    Notes
    -----
    Derivatives are the exact analytic derivatives of the closed-form shapes
    (``BeamModes.shapes(xi, derivative=k)``), not finite differences.

    Examples
    --------
    >>> modes = galerkin_modes("cantilever", 2, mass_ratio=0.5)
    >>> np.allclose(modes.mass_gram, np.eye(2))
    True
    """
    bc = end_condition(bc)
    n_modes = _modes_count(n_modes)
    mu = check_real("mass_ratio", mass_ratio, 0.0)
    n_quad = _quad_count(n_quad)
    bm = beam_modes(bc, n_modes, mass_ratio=mu, normalize="mass")
    xi, _, w = _chebyshev_nodes(n_quad)
    phi = np.array([bm.shapes(xi, derivative=k) for k in range(4)])
    scale = 1.0 / np.sqrt((phi[0] ** 2) @ w + mu * phi[0][:, -1] ** 2)
    phi = phi * scale[None, :, None]
    tip = phi[:, :, -1].copy()
    mass = (phi[0] * w) @ phi[0].T + mu * np.outer(tip[0], tip[0])
    stiff = (phi[2] * w) @ phi[2].T
    slope = (phi[1] * w) @ phi[1].T
    return GalerkinModes(bc=bc, mass_ratio=mu, lam=bm.lam, xi=xi, weights=w, phi=phi,
                         tip=tip, mass_gram=mass, stiffness_gram=stiff, slope_gram=slope)


def attached_mass_galerkin_modes(n_modes, *, mass_ratio, mass_position, rotary_inertia=0.0,
                                 n_quad=2001):
    """Galerkin modes of a cantilever carrying a concentrated mass at xi = a.

    The modes of :func:`nvlib.attached_mass_modes` on a two-segment Clenshaw-Curtis grid
    ([0, a] and [a, 1], each with its own Chebyshev-Lobatto nodes, so the kink of the
    shapes at the mass does not spoil the spectral accuracy), renormalised so that
    ``int phi_i phi_j + mu phi_i(a) phi_j(a) + j phi_i'(a) phi_j'(a) = delta_ij`` with this
    quadrature.  ``at_mass`` holds the derivatives 0..3 at xi = a (inner side).

    Raises
    ------
    ValueError
        For ``mass_position`` outside [0, 1] (off the beam), negative ``mass_ratio`` or
        ``rotary_inertia``, ``n_modes`` or ``n_quad`` out of range.

    Examples
    --------
    >>> modes = attached_mass_galerkin_modes(2, mass_ratio=1.0, mass_position=0.5)
    >>> bool(np.allclose(modes.mass_gram, np.eye(2)))
    True
    """
    n_modes = _modes_count(n_modes)
    mu = check_real("mass_ratio", mass_ratio, 0.0)
    a = check_real("mass_position", mass_position, 0.0, 1.0)
    jr = check_real("rotary_inertia", rotary_inertia, 0.0)
    n_quad = _quad_count(n_quad)
    bm = attached_mass_modes(n_modes, mass_ratio=mu, position=a, rotary_inertia=jr)
    segs = [(lo, hi, side) for lo, hi, side in ((0.0, a, "left"), (a, 1.0, "right"))
            if hi > lo]
    xs, ws, phis = [], [], []
    for lo, hi, side in segs:
        n = max(17, int(round(n_quad * (hi - lo))) | 1)
        x, _, w = _chebyshev_nodes(n)
        xs.append(lo + (hi - lo) * x)
        ws.append((hi - lo) * w)
        phis.append(np.array([bm.shapes(xs[-1], k, side=side) for k in range(4)]))
    xi, w, phi = np.concatenate(xs), np.concatenate(ws), np.concatenate(phis, axis=-1)
    side = "left" if a > 0 else "right"
    at = np.array([bm.shapes(np.array([a]), k, side=side)[:, 0] for k in range(4)])
    scale = 1.0 / np.sqrt((phi[0] ** 2) @ w + mu * at[0] ** 2 + jr * at[1] ** 2)
    phi = phi * scale[None, :, None]
    at = at * scale[None, :]
    tip = phi[:, :, -1].copy()
    mass = ((phi[0] * w) @ phi[0].T + mu * np.outer(at[0], at[0])
            + jr * np.outer(at[1], at[1]))
    stiff = (phi[2] * w) @ phi[2].T
    slope = (phi[1] * w) @ phi[1].T
    split = xs[0].size if len(segs) == 2 else 0
    return GalerkinModes(bc="cantilever", mass_ratio=mu, lam=bm.lam, xi=xi, weights=w,
                         phi=phi, tip=tip, mass_gram=mass, stiffness_gram=stiff,
                         slope_gram=slope, mass_position=a, rotary_inertia=jr, split=split,
                         at_mass=at)


# -- reduced models ---------------------------------------------------------------------------
def _sym4(G):
    """Average of a 4-index array over all 24 permutations of its indices."""
    return sum(np.transpose(G, p) for p in itertools.permutations(range(4))) / 24.0


class _ReducedRule:
    """Picklable, vectorised rule of a :class:`ReducedModel` (returns a tuple)."""

    def __init__(self, K, Gamma, Lam, omega, zeta_idx, f_idx, om_idx):
        self.K, self.Gamma, self.Lam, self.omega = K, Gamma, Lam, omega
        self.zeta_idx, self.f_idx, self.om_idx = zeta_idx, f_idx, om_idx
        self.n = K.shape[0]
        self.has_inertia = bool(np.any(Lam))
        n = self.n
        # flattened contractions (index order j, k, l), far faster than einsum per call
        self.G3 = np.ascontiguousarray(Gamma.reshape(n, n**3))
        self.L3 = np.ascontiguousarray(Lam.reshape(n, n**3))
        self.LM = np.ascontiguousarray(Lam.transpose(0, 3, 1, 2).reshape(n * n, n * n))
        # monomial tables for the scalar path (one state): python floats, no numpy calls
        cw = list(itertools.combinations_with_replacement(range(n), 3))
        pairs = list(itertools.combinations_with_replacement(range(n), 2))
        self._cubic = [[(j, k, l, float(sum(Gamma[(i,) + pp] for pp in
                                             set(itertools.permutations((j, k, l))))))
                        for j, k, l in cw] for i in range(n)]
        self._qvv = [[(j, k, l, float(sum(Lam[i, j, a, b] for a, b in {(k, l), (l, k)})))
                      for j in range(n) for k, l in pairs] for i in range(n)]
        self._mass = [[[(j, k, float(sum(Lam[i, a, b, l] for a, b in {(j, k), (k, j)})))
                        for j, k in pairs] for l in range(n)] for i in range(n)]
        self._K = K.tolist()
        self._scalar_ok = n <= 3
        self._pidx = tuple(zeta_idx) + tuple(f_idx) + (om_idx,)
        self._om = [float(w) for w in omega]

    def _fast(self, t, q, v, p):
        n = self.n
        tail = q.shape[1:]
        zeta = np.array([p[i] for i in self.zeta_idx])
        force = np.array([p[i] for i in self.f_idx])
        if q.ndim == 2:
            zeta, force = zeta.reshape(-1, 1) if zeta.ndim == 1 else zeta, \
                force.reshape(-1, 1) if force.ndim == 1 else force
            omega = self.omega[:, None]
        else:
            omega = self.omega
        qq = (q[:, None] * q[None, :]).reshape((n * n,) + tail)
        qqq = (qq[:, None] * q[None, :]).reshape((n**3,) + tail)
        rhs = (-(self.K @ q) - self.G3 @ qqq - 2 * zeta * omega * v
               + force * np.cos(p[self.om_idx] * t))
        if not self.has_inertia:
            return rhs
        vv = (v[:, None] * v[None, :]).reshape((n * n,) + tail)
        qvv = (q[:, None] * vv[None, :]).reshape((n**3,) + tail)
        rhs = rhs - self.L3 @ qvv
        M = (self.LM @ qq).reshape((n, n) + tail)
        if n == 1:
            return rhs / (1.0 + M[0])
        if n == 2:
            a, b, c, d = 1.0 + M[0, 0], M[0, 1], M[1, 0], 1.0 + M[1, 1]
            det = a * d - b * c
            return np.array([(d * rhs[0] - b * rhs[1]) / det, (a * rhs[1] - c * rhs[0]) / det])
        M = M + np.eye(n).reshape((n, n) + (1,) * len(tail))
        if q.ndim == 1:
            return np.linalg.solve(M, rhs)
        return np.linalg.solve(np.moveaxis(M, (0, 1), (-2, -1)),
                               np.moveaxis(rhs, 0, -1)[..., None])[..., 0].T

    def _scalar(self, t, q, v, p):
        n = self.n
        cs = math.cos(p[self.om_idx] * t)
        rhs = []
        for i in range(n):
            Ki = self._K[i]
            r = - 2.0 * p[self.zeta_idx[i]] * self._om[i] * v[i] + p[self.f_idx[i]] * cs
            for j in range(n):
                r -= Ki[j] * q[j]
            for j, k, l, c in self._cubic[i]:
                r -= c * q[j] * q[k] * q[l]
            for j, k, l, c in self._qvv[i]:
                r -= c * q[j] * v[k] * v[l]
            rhs.append(r)
        if not self.has_inertia:
            return rhs
        M = []
        for i in range(n):
            row = []
            for l in range(n):
                m = 1.0 if i == l else 0.0
                for j, k, c in self._mass[i][l]:
                    m += c * q[j] * q[k]
                row.append(m)
            M.append(row)
        if n == 1:
            return [rhs[0] / M[0][0]]
        if n == 2:
            (a, b), (c, d) = M
            det = a * d - b * c
            return [(d * rhs[0] - b * rhs[1]) / det, (a * rhs[1] - c * rhs[0]) / det]
        return list(np.linalg.solve(np.array(M), np.array(rhs)))

    def __call__(self, t, x, p):
        if self._scalar_ok and getattr(x, "ndim", 1) == 1 and len(x) == 2 * self.n \
                and all(type(p[i]) is float for i in self._pidx):
            xs = x.tolist() if isinstance(x, np.ndarray) else [float(z) for z in x]
            q, v = xs[:self.n], xs[self.n:]
            return tuple(v) + tuple(self._scalar(float(t), q, v, p))
        x = np.asarray(x, dtype=float)
        n = self.n
        q, v = x[:n], x[n:]
        if q.ndim <= 2 and all(np.ndim(p[i]) <= 1 for i in self.zeta_idx + self.f_idx) \
                and np.ndim(p[self.om_idx]) == 0:
            return tuple(v) + tuple(self._fast(t, q, v, p))
        zeta = np.array([p[i] for i in self.zeta_idx])
        force = np.array([p[i] for i in self.f_idx])
        zeta = zeta.reshape(zeta.shape + (1,) * (q.ndim - zeta.ndim))
        force = force.reshape(force.shape + (1,) * (q.ndim - force.ndim))
        omega = self.omega.reshape((n,) + (1,) * (q.ndim - 1))
        rhs = (-np.tensordot(self.K, q, axes=1)
               - np.einsum("ijkl,j...,k...,l...->i...", self.Gamma, q, q, q)
               - 2 * zeta * omega * v + force * np.cos(p[self.om_idx] * t))
        if not self.has_inertia:
            acc = rhs
        else:
            rhs = rhs - np.einsum("ijkl,j...,k...,l...->i...", self.Lam, q, v, v)
            M = np.eye(n).reshape((n, n) + (1,) * (q.ndim - 1)) + np.einsum(
                "ijkl,j...,k...->il...", self.Lam, q, q)
            if n == 1:
                acc = rhs / M[0]
            elif q.ndim == 1:
                acc = np.linalg.solve(M, rhs)
            else:
                acc = np.moveaxis(np.linalg.solve(np.moveaxis(M, (0, 1), (-2, -1)),
                                                  np.moveaxis(rhs, 0, -1)[..., None])[..., 0],
                                  -1, 0)
        return tuple(v) + tuple(acc)


class ReducedSystem(System):
    """The nvlib system of a :class:`ReducedModel` (see :meth:`ReducedModel.to_system`).

    States ``q1..qn, q1_dot..qn_dot``; parameters ``zeta1..zetan`` (modal damping ratios),
    ``f1..fn`` (modal force amplitudes) and ``Omega`` (forcing frequency), all in the
    nondimensional time of the model.
    """

    def __init__(self, model, rule, params, name):
        super().__init__(rule, model.state_names, params, name=name)
        object.__setattr__(self, "model", model)

    @property
    def period(self):
        """Forcing period 2 pi / Omega when a modal force is non-zero, else None."""
        p = self.p
        forced = any(getattr(p, f"f{i + 1}") != 0 for i in range(self.model.n_modes))
        return 2 * math.pi / p.Omega if forced and p.Omega > 0 else None

    def energy(self, x):
        """Kinetic plus potential energy of the model at state(s) ``x``."""
        return self.model.energy(x)


@dataclass(frozen=True, repr=False)
class ReducedModel:
    """Modal equations of a nonlinear beam or string (see the module docstring).

    Attributes
    ----------
    kind : str
        "inextensible cantilever", "stretched beam" or "string".
    modes : GalerkinModes
        The basis.
    stiffness : ndarray, shape (n, n)
        Linear stiffness K (``diag(lam**4)`` plus the axial-load term).
    cubic : ndarray, shape (n, n, n, n)
        Gamma, totally symmetric; the potential is ``q K q/2 + Gamma q q q q/4``.
    inertia : ndarray, shape (n, n, n, n)
        Lambda; the kinetic energy is ``|q'|^2/2 + Lambda_ijkl q_i q_j' q_k q_l'/2``.
    participation : ndarray, shape (n,)
        ``int phi_i dxi + mu phi_i(1)``: modal force of a uniform unit load per unit length
        on the beam and its tip mass (a transverse base acceleration a gives
        ``f_i = -a * participation_i``).
    equation : str
        The field equation that was discretised.
    """

    kind: str
    modes: GalerkinModes
    stiffness: np.ndarray
    cubic: np.ndarray
    inertia: np.ndarray
    participation: np.ndarray
    equation: str

    def __repr__(self):
        om = ", ".join(f"{v:.6g}" for v in self.frequencies)
        ag = ", ".join(f"{v:.6g}" for v in self.alpha_geometric)
        text = f"ReducedModel({self.kind!r}, {self.n_modes} mode(s), omega = [{om}], " \
               f"alpha_geometric = [{ag}]"
        if np.any(self.inertia):
            text += ", alpha_inertia = [" + ", ".join(
                f"{v:.6g}" for v in self.alpha_inertia) + "]"
        return text + ")"

    @property
    def n_modes(self):
        return self.stiffness.shape[0]

    @property
    def frequencies(self):
        """Linear natural frequencies sqrt(eig K) in nondimensional time (NaN past buckling)."""
        lam = np.linalg.eigvalsh(self.stiffness)
        with np.errstate(invalid="ignore"):
            return np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)

    @property
    def alpha_geometric(self):
        """Single-mode cubic stiffness coefficients Gamma_iiii."""
        return np.array([self.cubic[i, i, i, i] for i in range(self.n_modes)])

    @property
    def alpha_inertia(self):
        """Single-mode inertia coefficients Lambda_iiii (term q^2 q'' + q q'^2)."""
        return np.array([self.inertia[i, i, i, i] for i in range(self.n_modes)])

    def effective_nonlinearity(self):
        """Backbone coefficient kappa_i of each mode alone: omega_NL ~ omega_i + kappa_i a^2.

        From one-term harmonic balance of
        ``q'' + w^2 q + a_g q^3 + a_i (q^2 q'' + q q'^2) = 0``:
        ``kappa = (3 a_g - 2 a_i w^2) / (8 w)``; positive is hardening.
        """
        w = np.sqrt(np.diag(self.stiffness))
        return (3 * self.alpha_geometric - 2 * self.alpha_inertia * w**2) / (8 * w)

    def dimensional_frequencies(self, E, I, rho_A, L):
        """Linear frequencies in rad/s: omega_i sqrt(E I / (rho_A L^4)) (Eq. 1.2.35).

        Only for the beam models (the string's time unit is L / c).
        """
        if self.kind == "string":
            raise ValueError("The string model is scaled with the wave speed; multiply the "
                             "frequencies by c / L instead.")
        E = check_real("E", E, 0, low_open=True)
        I = check_real("I", I, 0, low_open=True)
        rho_A = check_real("rho_A", rho_A, 0, low_open=True)
        L = check_real("L", L, 0, low_open=True)
        return self.frequencies * math.sqrt(E * I / (rho_A * L**4))

    @property
    def state_names(self):
        """Names of the reduced states: q1..qn, then q1_dot..qn_dot."""
        q = [f"q{i + 1}" for i in range(self.n_modes)]
        return tuple(q + [s + "_dot" for s in q])

    def energy(self, x):
        """T + V at state(s) ``x`` of shape (2n,) or (2n, N) (nondimensional)."""
        x = np.asarray(x, dtype=float)
        n = self.n_modes
        q, v = x[:n], x[n:]
        T = 0.5 * np.sum(v * v, axis=0) + 0.5 * np.einsum(
            "ijkl,i...,j...,k...,l...->...", self.inertia, q, v, q, v)
        V = 0.5 * np.einsum("ij,i...,j...->...", self.stiffness, q, q) + 0.25 * np.einsum(
            "ijkl,i...,j...,k...,l...->...", self.cubic, q, q, q, q)
        return T + V

    def to_system(self, damping=0.0, forcing=None, frequency=1.0, name=None):
        """The reduced equations as an nvlib system (rule vectorised, returns a tuple).

        Parameters
        ----------
        damping : float or sequence
            Modal damping ratios zeta_i >= 0 (viscous term 2 zeta_i omega_i q_i').
        forcing : sequence, optional
            Modal force amplitudes f_i of ``f_i cos(Omega tau)`` (default zero), e.g.
            ``-a * model.participation`` for a base acceleration of amplitude a.
        frequency : float
            Omega >= 0, in the nondimensional time.
        name : str, optional

        Returns
        -------
        ReducedSystem
            States ``q1..qn, q1_dot..qn_dot``; parameters ``zeta1..``, ``f1..``, ``Omega``.
        """
        n = self.n_modes
        zeta = check_array("damping", damping, ndim=(0, 1))
        zeta = np.full(n, float(zeta)) if zeta.ndim == 0 else check_array(
            "damping", damping, shape=(n,))
        if np.any(zeta < 0):
            raise ValueError("`damping` ratios must be >= 0.")
        f = np.zeros(n) if forcing is None else check_array("forcing", forcing, shape=(n,))
        Om = check_real("frequency", frequency, 0.0)
        params = {f"zeta{i + 1}": float(zeta[i]) for i in range(n)}
        params.update({f"f{i + 1}": float(f[i]) for i in range(n)})
        params["Omega"] = Om
        names = list(params)
        rule = _ReducedRule(self.stiffness, self.cubic, self.inertia,
                            np.sqrt(np.diag(self.stiffness)),
                            [names.index(f"zeta{i + 1}") for i in range(n)],
                            [names.index(f"f{i + 1}") for i in range(n)],
                            names.index("Omega"))
        label = name or f"{self.kind} ({n} mode{'s' if n > 1 else ''})"
        return ReducedSystem(self, rule, params, label)

    def internal_resonance(self, damping=0.0, forcing=(0.0, 0.0)):
        """The 1:3 internal-resonance slow flow of a two-mode model (omega2 ~ 3 omega1),
        mode 1 forced near omega1: :func:`nvlib.perturbation.internal_resonance` with this
        model's frequencies, ``cubic`` and ``inertia`` (imports sympy).

        ``damping``: modal damping ratios; ``forcing``: modal force amplitudes (f1, f2),
        e.g. ``-a * model.participation`` for a base acceleration of amplitude a.
        """
        if self.n_modes != 2:
            raise ValueError(f"internal_resonance needs a two-mode model, this one has "
                             f"{self.n_modes} mode(s).")
        from .perturbation.internal_resonance import internal_resonance
        return internal_resonance(np.sqrt(np.diag(self.stiffness)), self.cubic, self.inertia,
                                  damping=damping, forcing=forcing)

    def equations_of_motion(self, tol=1e-12):
        """The reduced equations as a symbolic :class:`nvlib.mechanics.EquationsOfMotion`.

        Built by Lagrange's equations from the discretised energies (:meth:`energy`),
        coefficients as floats; entries below ``tol`` times the largest are dropped.
        Imports sympy.
        """
        import sympy as sp
        from .mechanics import lagrange_equations
        t = sp.Symbol("t")
        n = self.n_modes
        q = [sp.Function(f"q{i + 1}")(t) for i in range(n)]
        v = [qi.diff(t) for qi in q]

        def clean(a):
            a = np.where(np.abs(a) > tol * max(np.abs(a).max(), 1.0), a, 0.0)
            return a

        K, G, Lam = clean(self.stiffness), clean(self.cubic), clean(self.inertia)
        T = sum(vi**2 for vi in v) / 2
        V = sum(sp.Float(K[i, j]) * q[i] * q[j] for i in range(n) for j in range(n)) / 2
        for idx in itertools.product(range(n), repeat=4):
            i, j, k, l = idx
            if G[idx]:
                V += sp.Float(G[idx]) * q[i] * q[j] * q[k] * q[l] / 4
            if Lam[idx]:
                T += sp.Float(Lam[idx]) * q[i] * v[j] * q[k] * v[l] / 2
        return lagrange_equations(T, V, q, name=f"{self.kind} ({n} modes)")

    def plot(self, ax=None):
        """The mode shapes used (delegates to :meth:`GalerkinModes.plot`)."""
        return self.modes.plot(ax=ax)


def _participation(modes):
    at = modes.tip if modes.at_mass is None else modes.at_mass
    return modes.integrate(modes.phi[0]) + modes.mass_ratio * at[0]


_IMMOVABLE = ("simply-supported", "clamped-clamped", "clamped-hinged")


def _axially_loaded(kind, bc, n_modes, stretching, axial_load, bending, n_quad, equation):
    modes = galerkin_modes(bc, n_modes, n_quad=n_quad)
    S = modes.slope_gram
    K = bending * np.diag(modes.lam**4) + axial_load * S
    if axial_load < 0:
        # compression: the straight state loses stability where K stops being positive
        # definite, at the first critical load of the n-mode model (a generalised
        # eigenvalue problem  bending Lam^4 v = P_cr S v)
        from scipy.linalg import eigh
        p_cr = float(eigh(bending * np.diag(modes.lam**4), S, eigvals_only=True)[0])
        if -axial_load >= p_cr:
            raise ValueError(
                f"`axial_load` = {axial_load:g} is a compression beyond the first buckling "
                f"load P_cr = {p_cr:.6g} of the {n_modes}-mode {bc} model: the straight "
                f"{kind} is unstable there and has no real linear frequencies; allowed "
                f"axial_load > {-p_cr:.6g} (oscillations about a buckled state are a "
                "different model).")
    Gamma = stretching * _sym4(np.einsum("ij,kl->ijkl", S, S))
    n = modes.n_modes
    return ReducedModel(kind=kind, modes=modes, stiffness=K, cubic=Gamma,
                        inertia=np.zeros((n, n, n, n)), participation=_participation(modes),
                        equation=equation)


def reduce_stretched_beam(bc, n_modes, *, stretching=0.5, axial_load=0.0, n_quad=2001):
    """Galerkin model of a beam with mid-plane stretching (immovable ends).

    Nondimensional equation (xi = x/L, w scaled by the radius of gyration r = sqrt(I/A),
    tau = t sqrt(EI / (rho A L^4))):

    .. math::

        \\ddot w + w'''' - \\Big[P + \\kappa\\int_0^1 w'^2\\,d\\xi\\Big] w'' = f(\\xi, \\tau),

    where ``kappa = 1/2`` in these units (the axial force EA/(2L) int w_x^2 dx of the
    stretched mid-plane) and P = N0 L^2/(EI) is an axial pre-load (tension > 0).  With
    ``w = sum q_i phi_i``: ``K = diag(lam^4) + P S``, ``Gamma = kappa Sym(S (x) S)``,
    ``S_ij = int phi_i' phi_j'``.  For one simply supported mode, phi = sqrt 2 sin(pi xi),
    ``S = pi^2`` and ``q'' + pi^4 q + kappa pi^4 q^3 = f``: with kappa = 1/2 the
    frequency grows as 1 + (3/16) a^2, a the amplitude of q (in units of r); the midspan
    deflection is sqrt(2) a r, so in terms of it 1 + (3/32) (w_mid / r)^2, the small-
    amplitude form of Woinowsky-Krieger's exact (elliptic-function) result.

    Parameters
    ----------
    bc : {"simply-supported", "clamped-clamped", "clamped-hinged"}
        Both ends must be axially immovable and have w = 0.
    n_modes : int
        1..:data:`MAX_MODES`.
    stretching : float
        kappa >= 0.
    axial_load : float
        P (tension positive); compression must stay below the first buckling load
        (K positive definite), else ``ValueError``.
    n_quad : int
        Quadrature nodes.

    Returns
    -------
    ReducedModel

    Raises
    ------
    ValueError
        For an end condition with a free end, ``stretching`` < 0 or ``n_modes`` out of range.

    Examples
    --------
    >>> beam = reduce_stretched_beam("simply-supported", 1)
    >>> bool(np.isclose(beam.alpha_geometric[0], np.pi**4 / 2))
    True
    >>> round(float(beam.effective_nonlinearity()[0] / beam.frequencies[0]), 10)   # 3/16
    0.1875
    """
    bc = end_condition(bc)
    if bc not in _IMMOVABLE:
        raise ValueError(f"`bc` = {bc!r}: mid-plane stretching needs both ends fixed "
                         f"(w = 0, immovable); use one of {_IMMOVABLE}.")
    kappa = check_real("stretching", stretching, 0.0)
    P = check_real("axial_load", axial_load)
    eq = ("w'' + w'''' - [P + kappa int_0^1 w'^2 dxi] w'' = f  "
          f"(bc {bc}, kappa = {kappa:g}, P = {P:g}; w in units of r, tau = t sqrt(EI/(rho A L^4)))")
    return _axially_loaded("stretched beam", bc, _modes_count(n_modes), kappa, P, 1.0,
                           n_quad, eq)


def reduce_string(n_modes, *, stretching=0.5, n_quad=2001):
    """Galerkin model of a large-amplitude (Kirchhoff) string, fixed at both ends.

    Nondimensional equation (xi = x/L, w scaled by L, tau = c t / L with c = sqrt(T0/rho)):

    .. math:: \\ddot w - \\Big[1 + \\kappa\\int_0^1 w'^2\\,d\\xi\\Big] w'' = f,
        \\qquad \\kappa = \\frac{EA}{2 T_0},

    the tension growing with the stretch of the string.  Modes sqrt 2 sin(n pi xi),
    omega_n = n pi; one mode gives ``q'' + pi^2 q + kappa pi^4 q^3 = f``.

    Parameters
    ----------
    n_modes : int
        1..:data:`MAX_MODES`.
    stretching : float
        kappa = EA / (2 T0) >= 0.
    n_quad : int
        Quadrature nodes.

    Returns
    -------
    ReducedModel

    Examples
    --------
    >>> string = reduce_string(1, stretching=0.5)
    >>> bool(np.isclose(string.alpha_geometric[0], 0.5 * np.pi**4))
    True
    """
    kappa = check_real("stretching", stretching, 0.0)
    eq = ("w'' - [1 + kappa int_0^1 w'^2 dxi] w'' = f  "
          f"(kappa = EA/(2 T0) = {kappa:g}; w in units of L, tau = c t / L)")
    return _axially_loaded("string", "simply-supported", _modes_count(n_modes), kappa, 1.0,
                           0.0, n_quad, eq)


def reduce_inextensible_cantilever(n_modes, *, mass_ratio=0.0, mass_position=None,
                                   rotary_inertia=0.0, n_quad=2001):
    """Galerkin model of the nonlinear inextensible cantilever with a tip mass, or with a
    concentrated mass anywhere along it.

    The model
        Planar bending of a uniform, slender cantilever whose centre line does not
        stretch (Crespo da Silva & Glynn 1978; Nayfeh & Pai 2004, ch. 5), kept to cubic
        order in the deflection.  In nondimensional form (arc length s = x/L in [0, 1],
        deflection v in units of L, tau = t sqrt(EI/(m L^4)), tip mass ratio
        mu = M/(m L)), the field equation away from the tip reads

        .. math::

            \\ddot v + v'''' + \\big[v'(v'v'')'\\big]'
            + \\tfrac12\\Big[v'\\int_1^s \\frac{\\partial^2}{\\partial\\tau^2}
            \\int_0^{\\sigma} v'^2\\,d\\sigma'\\,d\\sigma\\Big]' = f(s, \\tau):

        the third term is the nonlinear curvature (geometric) stiffness, the fourth the
        inertia of the axial motion that inextensibility forces on every point,
        ``u = -1/2 int_0^s v'^2``.

    What is discretised
        Instead of the equation with its (tip-mass dependent) boundary conditions we
        discretise its Lagrangian, which gives the same Galerkin equations and carries the
        tip mass automatically:
        ``T = 1/2 int (u_t^2 + v_t^2) ds + mu/2 (u_t^2 + v_t^2)|_{s=1}`` and
        ``V = 1/2 int kappa^2 ds`` with the curvature ``kappa^2 ~ v''^2 (1 + v'^2)``.
        With ``v = sum q_i phi_i`` (modes of the cantilever with the tip mass, normalised
        with the tip weight):

        * ``Gamma = 2 Sym(G)``, ``G_ijkl = int phi_i' phi_j' phi_k'' phi_l'' ds``;
        * ``Lambda_ijkl = int A_ij A_kl ds + mu A_ij(1) A_kl(1)``,
          ``A_ij(s) = int_0^s phi_i' phi_j'``.

        For a single mode, ``q'' + omega^2 q + alpha_g q^3 + alpha_i (q^2 q'' + q q'^2)
        = f`` with ``alpha_g = 2 int phi'^2 phi''^2`` and ``alpha_i = int A^2 + mu A(1)^2``.

    Parameters
    ----------
    n_modes : int
        1..:data:`MAX_MODES`.
    mass_ratio : float
        mu >= 0.
    mass_position : float, optional
        a = x_M/L in [0, 1] of the mass (``ValueError`` naming it off the beam).  None
        (default): the mass sits at the tip and the single-segment tip-mass modes are used.
        Given, the modes come from :func:`attached_mass_galerkin_modes` (the two-segment
        characteristic equation) and the mass enters the energies at xi = a:
        ``T += mu/2 (u_t^2 + v_t^2)|_a + j/2 theta_t^2|_a`` with the rotation
        ``sin theta = v'``, i.e. ``Lambda += mu A(a) A(a) + j phi'(a)^4``.
    rotary_inertia : float
        j = J/(rho A L^3) >= 0 of the attached body (only with ``mass_position``).
    n_quad : int
        Quadrature nodes.

    Returns
    -------
    ReducedModel
        ``frequencies`` are ``(beta_i L)^2`` of the tip-mass frequency equation
        (:func:`nvlib.beam_roots`), or of :func:`nvlib.attached_mass_roots`.

    Notes
    -----
    Gravity, rotary inertia of the tip mass, torsion and out-of-plane motion are left out.
    For mu = 0 the first mode is hardening (kappa > 0 in :meth:`ReducedModel.
    effective_nonlinearity`) and the higher modes are softening, the inertia term
    dominating (Nayfeh & Pai 2004).

    Examples
    --------
    >>> model = reduce_inextensible_cantilever(1)
    >>> round(float(model.frequencies[0]), 4)
    3.516
    """
    n_modes = _modes_count(n_modes)
    mu = check_real("mass_ratio", mass_ratio, 0.0)
    jr = check_real("rotary_inertia", rotary_inertia, 0.0)
    if mass_position is None:
        if jr:
            raise ValueError("`rotary_inertia` needs `mass_position` (e.g. 1.0 for the tip).")
        modes = galerkin_modes("cantilever", n_modes, mass_ratio=mu, n_quad=n_quad)
        where = "tip"
    else:
        modes = attached_mass_galerkin_modes(n_modes, mass_ratio=mu,
                                             mass_position=mass_position,
                                             rotary_inertia=jr, n_quad=n_quad)
        where = f"position a = {modes.mass_position:g}, j = {jr:g}"
    d1, d2, w = modes.phi[1], modes.phi[2], modes.weights
    n = n_modes
    P1 = d1[:, None, :] * d1[None, :, :]              # phi_i' phi_j'
    P2 = d2[:, None, :] * d2[None, :, :]              # phi_k'' phi_l''
    G = np.einsum("ijs,kls,s->ijkl", P1, P2, w)
    Gamma = 2.0 * _sym4(G)
    A = modes.cumulative(P1)                          # (n, n, n_quad)
    A = 0.5 * (A + A.transpose(1, 0, 2))
    if modes.at_mass is None:
        Aa = A[:, :, -1]
    else:
        Aa = A[:, :, modes.split - 1] if modes.split else (
            A[:, :, 0] if modes.mass_position == 0 else A[:, :, -1])
    Lam = np.einsum("ijs,kls,s->ijkl", A, A, w) + mu * np.einsum("ij,kl->ijkl", Aa, Aa)
    if jr:
        s1 = modes.at_mass[1]
        Lam = Lam + jr * np.einsum("i,j,k,l->ijkl", s1, s1, s1, s1)
    eq = ("v'' + v'''' + [v'(v'v'')']' + 1/2 [v' int_1^s d2/dtau2 int_0^s v'^2 ds ds]' = f  "
          f"(mass ratio mu = {mu:g} at the {where}; v in units of L, tau = t sqrt(EI/(m L^4)))")
    return ReducedModel(kind="inextensible cantilever", modes=modes,
                        stiffness=np.diag(modes.lam**4), cubic=Gamma, inertia=Lam,
                        participation=_participation(modes), equation=eq)
