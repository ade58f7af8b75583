r"""Primary resonance of the forced Duffing oscillator (lecture 35): force-response curves,
their folds in closed form, a check that a curve separates two basins, and the
precomputation behind the linked dashboard.

The oscillator is :class:`nvlib.Duffing`,

.. math:: \ddot x + \delta\dot x + \alpha x + \beta x^3 = \gamma\cos\Omega t,
   \qquad \alpha > 0,

and the one-term response is :math:`x \approx a\cos(\Omega t - \varphi)`.  Two one-term
theories give the relation between a, the forcing :math:`\gamma` and :math:`\Omega`:

* multiple scales (first order, bookkeeping :math:`\varepsilon = 1`; :math:`\omega_0 =
  \sqrt\alpha`, :math:`\mu = \delta/2`, :math:`\sigma = \Omega - \omega_0`,
  :math:`\kappa = 3\beta/(8\omega_0)`)

  .. math:: \gamma^2 = 4\omega_0^2 a^2\left[\mu^2 + (\sigma - \kappa a^2)^2\right];

* harmonic balance with one harmonic (:math:`c = 3\beta/4`, :math:`D = \alpha - \Omega^2`)

  .. math:: \gamma^2 = a^2\left[(D + c a^2)^2 + \delta^2\Omega^2\right].

At a fixed frequency both give :math:`\gamma` explicitly as a function of a, so a
force-response curve is traced by amplitude through its folds.  With
:math:`\rho = a^2` the folds are the roots of :math:`d\gamma^2/d\rho = 0`, a quadratic:

.. math:: 3\kappa^2\rho^2 - 4\kappa\sigma\rho + \sigma^2 + \mu^2 = 0 \quad\text{(MMS)},\qquad
          3c^2\rho^2 + 4cD\rho + D^2 + \delta^2\Omega^2 = 0 \quad\text{(HB)},

real (two folds, a hysteresis loop in the forcing) only when
:math:`\sigma^2 > 3\mu^2` with :math:`\kappa\sigma > 0` (MMS), or
:math:`D^2 > 3\delta^2\Omega^2` with :math:`cD < 0` (HB).  A point is stable exactly where
:math:`d\gamma/da > 0` (the slow-flow determinant is proportional to :math:`d\gamma^2/d\rho`
and its trace is :math:`-2\mu < 0`).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ._validation import (MAX_STEPS_PER_PERIOD, check_array, check_harmonics, check_int, check_real,
                          check_samples, check_work)
from .continuation import SpecialPoint
from .results import Result, ResponseCurve

__all__ = ["duffing_mms_slow_flow", "mms_parameters", "ForceResponse", "duffing_force_response", "force_response_folds", "duffing_cusp",
           "BasinSeparation", "curve_separates_basins", "ResonanceDashboard",
           "resonance_dashboard"]

_METHODS = ("mms", "hb1")
_BRANCHES = ("lowest", "middle", "highest")


@functools.lru_cache(maxsize=1)
def duffing_mms_slow_flow():
    r"""First-order multiple-scales slow flow of the soft-forced Duffing oscillator
    :math:`\ddot u + 2\varepsilon\mu\dot u + \omega_0^2u + \varepsilon\alpha u^3 =
    \varepsilon f\cos\Omega t` at primary resonance (:mod:`nvlib.perturbation`, derived
    symbolically once per process and cached).

    Returns
    -------
    nvlib.perturbation.SlowFlow
        Evaluate it for an :class:`nvlib.Duffing` with :func:`mms_parameters`.

    Examples
    --------
    >>> import nvlib as nv
    >>> sf = nv.duffing_mms_slow_flow()
    >>> duff = nv.Duffing(delta=0.05, alpha=1.0, beta=0.1, gamma=0.1)
    >>> round(sf.response_curve(**nv.mms_parameters(duff)).peak[1], 6)
    2.0
    """
    import sympy as sp
    from . import perturbation as pt
    osc = pt.Oscillator.duffing(mu=sp.Symbol("mu", positive=True),
                                f=sp.Symbol("f", positive=True))
    return pt.multiple_scales(osc, order=1, resonance="primary").slow_flow


def mms_parameters(system, **changes):
    """Keywords of :func:`duffing_mms_slow_flow`'s numeric methods for an
    :class:`nvlib.Duffing` x'' + delta x' + alpha x + beta x^3 = gamma cos(omega t):
    eps = 1 (bookkeeping), omega0 = sqrt(alpha), mu = delta/2, alpha = beta, f = gamma;
    ``changes`` override the result (e.g. ``f=0.05``)."""
    d, al, be, g, _ = _duffing(system)
    out = dict(eps=1.0, omega0=math.sqrt(al), mu=d / 2, alpha=be, f=g)
    unknown = set(changes) - set(out)
    if unknown:
        raise ValueError(f"unknown slow-flow parameter(s) {sorted(unknown)}; they are {list(out)}.")
    out.update(changes)
    return out


def _duffing(system, Omega=None):
    """(delta, alpha, beta, gamma, Omega) of a Duffing-type system, validated."""
    missing = [p for p in ("delta", "alpha", "beta", "gamma", "omega") if p not in system.params]
    if missing:
        raise ValueError(f"`system` must be a forced Duffing oscillator with parameters delta, "
                         f"alpha, beta, gamma, omega (nv.Duffing); {system!r} lacks {missing}.")
    p = system.params
    d, al, be, g = (float(p[k]) for k in ("delta", "alpha", "beta", "gamma"))
    if not al > 0:
        raise ValueError(f"`system`: alpha must be > 0 for a primary resonance about "
                         f"omega0 = sqrt(alpha), got alpha = {al!r}.")
    if not d >= 0:
        raise ValueError(f"`system`: delta must be >= 0, got {d!r}.")
    W = float(p["omega"]) if Omega is None else check_real("Omega", Omega, 0, low_open=True)
    if not W > 0:
        raise ValueError(f"`Omega` must be > 0, got {W!r}.")
    return d, al, be, g, W


def _check_method(method):
    if method not in _METHODS:
        raise ValueError(f"`method` must be one of {_METHODS}, got {method!r}.")
    return method


def _coefficients(method, d, al, be, W):
    """(s0, s1, k) with gamma^2 = q a^2 [s1^2 + (s0 + k a^2)^2]: the relation in one form."""
    if method == "mms":
        w0 = math.sqrt(al)
        # gamma^2 = 4 w0^2 a^2 [mu^2 + (sigma - kappa a^2)^2]
        return 4 * al, d / 2, -(W - w0), 3 * be / (8 * w0)
    return 1.0, d * W, al - W * W, 0.75 * be


def _gamma_of(method, a, d, al, be, W):
    q, s1, s0, k = _coefficients(method, d, al, be, W)
    rho = a * a
    return a * np.sqrt(q * (s1 * s1 + (s0 + k * rho) ** 2))


def force_response_folds(system, Omega=None, method="mms"):
    r"""The folds of the one-term force-response curve at one frequency, in closed form.

    Parameters
    ----------
    system : nv.Duffing
        alpha > 0, delta >= 0 (gamma unused).
    Omega : float, optional
        Forcing frequency in rad/s (default the system's ``omega``).
    method : {"mms", "hb1"}
        First-order multiple scales or one-term harmonic balance (module docstring).

    Returns
    -------
    list of (gamma, a)
        The folds, ascending in amplitude (empty when the curve has none: the response is
        single-valued in the forcing).  With :math:`\rho = a^2` they solve
        :math:`3k^2\rho^2 + 4ks_0\rho + s_0^2 + s_1^2 = 0` (:math:`k = \kappa`,
        :math:`s_0 = -\sigma`, :math:`s_1 = \mu` for MMS; :math:`k = 3\beta/4`,
        :math:`s_0 = \alpha - \Omega^2`, :math:`s_1 = \delta\Omega` for HB).

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, omega=1.2)
    >>> [(round(g, 4), round(a, 4)) for g, a in nv.force_response_folds(duff)]
    [(0.2199, 0.8069), (0.1323, 1.3112)]
    """
    d, al, be, _, W = _duffing(system, Omega)
    _check_method(method)
    q, s1, s0, k = _coefficients(method, d, al, be, W)
    if k == 0:
        return []
    disc = s0 * s0 - 3 * s1 * s1
    if disc <= 0:
        return []
    out = []
    for sgn in (-1, 1):
        rho = (-2 * s0 + sgn * math.sqrt(disc)) / (3 * k)
        if rho > 0:
            a = math.sqrt(rho)
            out.append((float(_gamma_of(method, a, d, al, be, W)), a))
    return sorted(out, key=lambda ga: ga[1])


def duffing_cusp(system):
    r"""The cusp of the first-order multiple-scales response: the smallest forcing with
    coexisting solutions, and the frequency where they first appear.

    Folds of the force-response need :math:`\sigma^2 > 3\mu^2`; at
    :math:`\sigma_c = \sqrt3\,\mu\,\operatorname{sign}\beta` the two folds merge at
    :math:`\rho_c = 2\sigma_c/(3\kappa)`, so

    .. math:: \gamma_c^2 = 4\omega_0^2\rho_c\cdot\tfrac43\mu^2
                      = \frac{32\sqrt3\,\omega_0^2\mu^3}{9\lvert\kappa\rvert}.

    Returns
    -------
    (Omega_c, gamma_c) : (float, float)
        rad/s and the forcing unit; ``gamma_c`` is inf for beta = 0 (no folds).

    Examples
    --------
    >>> import nvlib as nv
    >>> W_c, g_c = nv.duffing_cusp(nv.Duffing(delta=0.1, alpha=1.0, beta=0.3))
    >>> round(W_c, 6), round(g_c, 6)
    (1.086603, 0.08272)
    """
    d, al, be, _, _ = _duffing(system, 1.0)
    w0, mu = math.sqrt(al), d / 2
    if be == 0:
        return w0, math.inf
    kappa = 3 * be / (8 * w0)
    sig = math.sqrt(3) * mu * math.copysign(1.0, be)
    return w0 + sig, math.sqrt(32 * math.sqrt(3) * al * mu ** 3 / (9 * abs(kappa)))


@dataclass(frozen=True, repr=False)
class ForceResponse(ResponseCurve):
    r"""One-term force-response curve: amplitude against the forcing at a fixed frequency.

    A :class:`~nvlib.results.ResponseCurve` (``param = "gamma"``, ``values`` the forcing,
    ``amplitude`` a of :math:`x \approx a\cos(\Omega t - \varphi)`), traced by amplitude
    through its folds (:func:`duffing_force_response`).

    Attributes
    ----------
    values, amplitude, phase : ndarray, shape (n_points,)
        Forcing gamma, amplitude a and phase (MMS: gamma of u = a cos(Omega t - gamma);
        HB: phi), in branch order (ascending a).
    stable : ndarray of bool, shape (n_points,)
    eigenvalues : ndarray, shape (2, n_points)
        Eigenvalues of the slow flow at each point (1/s).
    special_points : tuple of SpecialPoint
        The folds (closed form, ``refined=True``).
    Omega : float
        The fixed forcing frequency (rad/s).
    method : str
        ``"mms"`` or ``"hb1"``.
    """

    values: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    stable: np.ndarray
    eigenvalues: np.ndarray
    special_points: tuple
    Omega: float
    method: str
    param: str = "gamma"

    def __repr__(self):
        f = ", ".join(f"{sp.value:.6g}" for sp in self.special_points)
        return (f"ForceResponse({self.method}, Omega = {self.Omega:.6g}, {self.n_points} points, "
                f"folds at gamma = [{f}])")

    def _state(self, i, s, value):
        a = self.amplitude[i] + s * (self.amplitude[i + 1] - self.amplitude[i])
        ph = self.phase[i] + s * (self.phase[i + 1] - self.phase[i])
        return np.array([a, ph])

    def initial_states(self, value):
        """State (x, v) at t = 0 on each solution at forcing ``value``, ascending in
        amplitude: :math:`(a\\cos\\varphi, a\\Omega\\sin\\varphi)`; list of ndarray (2,)."""
        return [np.array([a * math.cos(ph), a * self.Omega * math.sin(ph)])
                for a, ph in self.state_at(value)]

    def plot(self, ax=None, color=None, label=None, annotate=True, **kwargs):
        """Amplitude against the forcing (stable solid, unstable dashed), folds circled."""
        if label is None:
            label = {"mms": "multiple scales", "hb1": "harmonic balance (1 term)"}[self.method]
        artists = super().plot(ax=ax, color=color, label=label, annotate=annotate, **kwargs)
        ax = artists[0].axes
        ax.set_xlabel("forcing amplitude γ")
        return artists


def duffing_force_response(system, forcing_range, *, Omega=None, method="mms", n_points=400):
    r"""One-term force-response curve of the forced Duffing oscillator at a fixed frequency.

    The relation of the module docstring gives the forcing explicitly,
    :math:`\gamma(a) = a\sqrt{q\,[s_1^2 + (s_0 + k a^2)^2]}`, so the curve is sampled in
    amplitude from a = 0 to the largest amplitude reached at the top of
    ``forcing_range``, with the closed-form folds (:func:`force_response_folds`) inserted
    as points.  Stability from the slow-flow eigenvalues: MMS
    :math:`\lambda = -\mu \pm\sqrt{-(\sigma - \kappa a^2)(\sigma - 3\kappa a^2)}`; HB the
    averaged (u, v) equations (:func:`nvlib.harmonic_balance.duffing_slow_flow_jacobian`).

    Parameters
    ----------
    system : nv.Duffing
        alpha > 0, delta >= 0 (its gamma is not used).
    forcing_range : (float, float)
        0 <= low < high: the forcing interval drawn (the curve starts at the smallest
        amplitude reaching ``low``).
    Omega : float, optional
        Forcing frequency in rad/s (default the system's ``omega``).
    method : {"mms", "hb1"}
    n_points : int
        Amplitude samples (>= 10).

    Returns
    -------
    ForceResponse

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, omega=1.2)
    >>> fr = nv.duffing_force_response(duff, (0.0, 0.4))
    >>> fr.amplitudes_at(0.2).round(4).tolist(), fr.stable_at(0.2).tolist()
    ([0.5968, 1.0081, 1.4776], [True, False, True])
    """
    d, al, be, _, W = _duffing(system, Omega)
    _check_method(method)
    lo, hi = (float(v) for v in check_array("forcing_range", forcing_range, shape=(2,)))
    if not 0 <= lo < hi:
        raise ValueError(f"`forcing_range` must be (low, high) with 0 <= low < high, got "
                         f"{forcing_range!r}.")
    n_points = check_samples(n_points, "n_points", 10)
    q, s1, s0, k = _coefficients(method, d, al, be, W)

    def roots(g):   # amplitudes with gamma(a) = g: a cubic in rho
        c = np.roots([q * k * k, 2 * q * k * s0, q * (s0 * s0 + s1 * s1), -g * g]) if k \
            else np.array([g * g / (q * (s0 * s0 + s1 * s1))]) if (s0 or s1) else np.array([])
        r = c.real[(np.abs(c.imag) < 1e-9 * (1 + np.abs(c.real))) & (c.real > 0)]
        return np.sqrt(np.sort(r))

    top = roots(hi)
    if top.size == 0:
        raise ValueError(f"`forcing_range`: no response below gamma = {hi:g} at Omega = {W:g} "
                         "(undamped and exactly at resonance?); widen it or change Omega.")
    a_hi = float(top[-1])
    low = roots(lo) if lo > 0 else np.array([0.0])
    a_lo = float(low[0]) if low.size else 0.0
    folds = force_response_folds(system, W, method)
    a = np.linspace(a_lo, a_hi, n_points)
    a = np.unique(np.concatenate([a, [fa for _, fa in folds if a_lo < fa < a_hi]]))
    if a[0] == 0.0 and a.size > 1:
        a = a[1:]                                     # a = 0 has no phase
    g = _gamma_of(method, a, d, al, be, W)
    if method == "mms":
        w0 = math.sqrt(al)
        sig, mu, kap = W - w0, d / 2, 3 * be / (8 * w0)
        rho = a * a
        sin_p = 2 * w0 * mu * a / g
        cos_p = -2 * w0 * a * (sig - kap * rho) / g
        phase = np.arctan2(sin_p, cos_p)
        root = np.sqrt((-(sig - kap * rho) * (sig - 3 * kap * rho)).astype(complex))
        eig = np.array([-mu - root, -mu + root])
    else:
        from .harmonic_balance import duffing_slow_flow_jacobian
        rho = a * a
        cos_p = (al - W * W + 0.75 * be * rho) * a / g
        sin_p = d * W * a / g
        phase = np.arctan2(sin_p, cos_p)
        J = duffing_slow_flow_jacobian(a * cos_p, a * sin_p, W, d, al, be)
        eig = np.sort_complex(np.linalg.eigvals(J)).T
    stable = np.all(eig.real < 0, axis=0)
    sps = []
    for gf, af in folds:
        if a[0] <= af <= a[-1]:
            i = int(np.clip(np.searchsorted(a, af), 0, a.size - 2))
            sps.append(SpecialPoint(kind="fold", index=i, u=np.array([af]), lam=float(gf),
                                    refined=True, amplitude=float(af)))
    return ForceResponse(values=g, amplitude=a, phase=phase, stable=stable, eigenvalues=eig,
                         special_points=tuple(sps), Omega=W, method=method)


# ---------------------------------------------------------------------------------------
# A curve as a basin boundary
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class BasinSeparation(Result):
    """Result of :func:`curve_separates_basins`.

    Attributes
    ----------
    fraction : float
        Share of the checked curve points whose two offset neighbours lie in different
        basins (1 for a curve that is the boundary everywhere).
    n_checked : int
        Curve points whose two neighbours both fell in classified cells of the grid.
    labels : ndarray of int, shape (2, n_checked)
        Basin labels on the two sides.
    offset : float
        Distance of the neighbours from the curve (state units, after scaling).
    """

    fraction: float
    n_checked: int
    labels: np.ndarray
    offset: float

    def __repr__(self):
        return (f"BasinSeparation(fraction {self.fraction:.3f} of {self.n_checked} points, "
                f"offset {self.offset:.3g})")

    def plot(self, ax=None, **kwargs):
        raise NotImplementedError("BasinSeparation has no natural figure; plot the basin and "
                                  "the curve instead.")


def curve_separates_basins(basin, curve, offset=None):
    """Check that a curve (e.g. a saddle's stable manifold) is the boundary of two basins.

    At every point of ``curve`` two neighbours are taken at ``offset`` along the curve's
    normal, one on each side, and looked up in the basin's grid (nearest cell).  On a
    basin boundary the two lie in different basins.

    Parameters
    ----------
    basin : Basin or ForcedBasin
        ``x``, ``y`` axes and ``labels`` of shape (len(y), len(x)).
    curve : array_like, shape (2, n) or list of them
        Points of the curve in the basin's two coordinates (several pieces allowed, as the
        two branches of a stable manifold); NaN columns split a piece (gaps).
    offset : float, optional
        Normal distance in the coordinates scaled by the grid extent (default 2.5 cells).

    Returns
    -------
    BasinSeparation
        Points whose neighbours leave the grid or fall on unclassified cells (label < 0)
        are not counted.

    Examples
    --------
    >>> import numpy as np, nvlib as nv
    >>> b = nv.Basin(x=np.linspace(-1, 1, 21), y=np.linspace(-1, 1, 21),
    ...              labels=(np.linspace(-1, 1, 21)[None, :] > 0).repeat(21, 0).astype(int),
    ...              attractors=np.zeros((2, 2)), state_names=("x", "y"))
    >>> nv.curve_separates_basins(b, np.array([[0.0, 0.0], [-0.8, 0.8]])).fraction
    1.0
    """
    x, y, lab = np.asarray(basin.x, float), np.asarray(basin.y, float), np.asarray(basin.labels)
    pieces = curve if isinstance(curve, (list, tuple)) else [curve]
    sx, sy = x[-1] - x[0], y[-1] - y[0]
    cell = max((x[1] - x[0]) / sx, (y[1] - y[0]) / sy)
    h = 2.5 * cell if offset is None else check_real("offset", offset, 0, low_open=True)
    sides = []
    segments = []
    for c in pieces:
        c = check_array("curve", c, ndim=2, finite=False)
        if c.shape[0] != 2 or c.shape[1] < 2:
            raise ValueError(f"`curve` pieces must have shape (2, n) with n >= 2, got {c.shape}.")
        ok = np.all(np.isfinite(c), axis=0)            # NaN gaps (points outside a region)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
        segments += [c[:, i:j] for i, j in zip(edges[::2], edges[1::2]) if j - i >= 2]
    for c in segments:
        X, Y = (c[0] - x[0]) / sx, (c[1] - y[0]) / sy          # unit square
        tx, ty = np.gradient(X), np.gradient(Y)
        norm = np.hypot(tx, ty)
        ok = norm > 0
        nx_, ny_ = -ty[ok] / norm[ok], tx[ok] / norm[ok]
        for sgn in (1, -1):
            px, py = X[ok] + sgn * h * nx_, Y[ok] + sgn * h * ny_
            ix = np.rint(px * (x.size - 1)).astype(int)
            iy = np.rint(py * (y.size - 1)).astype(int)
            inside = (ix >= 0) & (ix < x.size) & (iy >= 0) & (iy < y.size)
            L = np.full(ix.shape, -9)
            L[inside] = lab[iy[inside], ix[inside]]
            sides.append((sgn, L))
    left = np.concatenate([L for s, L in sides if s == 1])
    right = np.concatenate([L for s, L in sides if s == -1])
    keep = (left >= 0) & (right >= 0)
    labels = np.vstack([left[keep], right[keep]])
    n = int(keep.sum())
    frac = float(np.mean(labels[0] != labels[1])) if n else float("nan")
    return BasinSeparation(fraction=frac, n_checked=n, labels=labels, offset=float(h))


# ---------------------------------------------------------------------------------------
# The dashboard's precomputation
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class ResonanceDashboard(Result):
    r"""Everything the linked primary-resonance dashboard draws, computed once
    (:func:`resonance_dashboard`).

    Attributes
    ----------
    system : System
        The forced Duffing oscillator.
    response : HarmonicBalanceResponse
        The multi-harmonic frequency-response curve (Hill stability).
    Omega : ndarray, shape (n_omega,)
        The cursor grid (rad/s); a cursor snaps to the nearest.
    amplitudes : ndarray, shape (3, n_omega)
        Amplitude (max abs x) of the solutions at each grid frequency, ascending (NaN
        where fewer than three coexist).
    stable : ndarray of bool, shape (3, n_omega)
    n_solutions : ndarray of int, shape (n_omega,)
    tau : ndarray, shape (n_samples,)
        Time in forcing periods, t / T, of the simulated histories.
    x : ndarray, shape (2, n_samples, 3, n_omega)
        (x, v) simulated from each balance solution's state at t = 0 (NaN where absent; an
        unstable one's run starts 1e-3 (relative) off it): a stable solution stays, a
        saddle's run leaves it.
    section : ndarray, shape (2, n_periods + 1, 3, n_omega)
        The stroboscopic (Poincaré) points, one per period, of the same runs.
    harmonic : ndarray, shape (n_freq,)
        Spectrum frequencies in multiples of Omega.
    spectra : ndarray, shape (n_freq, 3, n_omega)
        Amplitude spectra of x over the last ``n_record`` periods.
    basin_Omega : ndarray, shape (n_basins,)
        Frequencies of the precomputed basins.
    basins : tuple of ForcedBasin
        Basins in (x, v) at t = 0 mod T, one per ``basin_Omega``.
    manifolds : tuple
        Per basin, the saddle's stable manifold pieces (list of (2, n) arrays) or None
        (no saddle there, or none computed).
    """

    system: object
    response: object
    Omega: np.ndarray
    amplitudes: np.ndarray
    stable: np.ndarray
    n_solutions: np.ndarray
    tau: np.ndarray
    x: np.ndarray
    section: np.ndarray
    harmonic: np.ndarray
    spectra: np.ndarray
    basin_Omega: np.ndarray
    basins: tuple
    manifolds: tuple = ()

    def __repr__(self):
        return (f"ResonanceDashboard(Omega in [{self.Omega[0]:.4g}, {self.Omega[-1]:.4g}], "
                f"{self.Omega.size} cursor values, {len(self.basins)} basins)")

    @property
    def Omega_range(self):
        """(low, high) of the cursor grid, rad/s."""
        return float(self.Omega[0]), float(self.Omega[-1])

    def index(self, Omega):
        """Index of the grid frequency nearest to ``Omega``; ``ValueError`` naming
        ``Omega`` outside the computed range."""
        lo, hi = self.Omega_range
        W = check_real("Omega", Omega)
        if not lo <= W <= hi:
            raise ValueError(f"`Omega` = {Omega!r} is outside the computed range "
                             f"[{lo:g}, {hi:g}] rad/s of this dashboard.")
        return int(np.argmin(np.abs(self.Omega - W)))

    def solution_index(self, Omega, branch):
        """Row (0-2) of the ``branch`` ("lowest", "middle", "highest") solution at the grid
        frequency nearest to ``Omega``.

        Raises ``ValueError`` naming ``branch`` when it does not exist there (a middle
        solution exists only inside the fold window) or is not one of the three names.
        """
        if branch not in _BRANCHES:
            raise ValueError(f"`branch` must be one of {_BRANCHES}, got {branch!r}.")
        k = self.index(Omega)
        n = int(self.n_solutions[k])
        if n == 0:
            raise ValueError(f"`branch`: no solution was found at Omega = {self.Omega[k]:.4g}.")
        if branch == "middle" and n < 3:
            raise ValueError(f"`branch` = 'middle' does not exist at Omega = "
                             f"{self.Omega[k]:.4g}: only {n} solution(s) there (the middle, "
                             f"unstable one lives inside the fold window "
                             f"{self._window_text()}).")
        return {"lowest": 0, "middle": 1, "highest": n - 1}[branch]

    def _window_text(self):
        w = self.response.fold_window()
        return "(none)" if w is None else f"[{w[0]:.4g}, {w[1]:.4g}]"

    def basin_index(self, Omega):
        """Index of the precomputed basin nearest to ``Omega`` (snapped)."""
        W = self.Omega[self.index(Omega)]
        return int(np.argmin(np.abs(self.basin_Omega - W)))

    def plot(self, ax=None, **kwargs):
        """The frequency-response curve with the cursor grid's solutions marked."""
        artists = self.response.plot(ax=ax, **kwargs)
        ax = artists[0].axes
        for j in range(3):
            artists += ax.plot(self.Omega, self.amplitudes[j], ".", color="0.5", ms=2)
        return artists


def _grid_solutions(response, W):
    """States (x, v) at t = 0, amplitudes and stability of the balance solutions at W."""
    sols = response.state_at(W)
    amps = response.amplitudes_at(W)
    st = response.stable_at(W)
    out = []
    for s, a, ok in zip(sols, amps, st):
        if s is not None and getattr(s, "success", True):
            out.append((np.asarray(s.state0, float), float(a), bool(ok)))
    out = out[:1] + out[1:-1][:1] + out[-1:] if len(out) > 3 else out
    return out


def resonance_dashboard(system, Omega_range, *, n_harmonics=5, n_omega=61, basin_Omega=None,
                        basin_n=60, basin_lim=None, n_periods=80, n_record=16,
                        steps_per_period=64, basin_transient=80, manifolds=False,
                        response=None, executor=None, progress=False):
    r"""Precompute the linked dashboard of a primary resonance (lecture 35).

    1. The frequency-response curve by multi-harmonic balance continued over
       ``Omega_range`` (:func:`nvlib.harmonic_balance_response`, Hill stability).
    2. At each of ``n_omega`` cursor frequencies, every balance solution (up to three,
       ascending in amplitude) is simulated from its state at t = 0 for ``n_periods``
       forcing periods (:func:`nvlib.integrate_ensemble`, compiled RK4 with
       ``steps_per_period`` steps): its time history, its stroboscopic points and the
       amplitude spectrum of the last ``n_record`` periods.
    3. Basins of attraction (:func:`nvlib.basin_of_forced`, compiled RK4 at 40 steps per
       period, periods 1 and 2 recognised) at ``basin_Omega``
       (default: 5 frequencies across the range and 4 inside the fold window).
    4. Optionally (``manifolds=True``) the stable manifold of the saddle at each basin
       frequency where three solutions coexist (:func:`nvlib.saddle_manifolds`).

    Parameters
    ----------
    system : nv.Duffing
        The forced oscillator (alpha > 0, delta >= 0).
    Omega_range : (float, float)
        0 < low < high, rad/s.
    n_harmonics : int
        Harmonics of the balance (>= 1).
    n_omega : int
        Cursor frequencies (>= 2).
    basin_Omega : array_like, optional
        Frequencies of the basins, inside ``Omega_range``.
    basin_n : int
        Basin grid points per axis (>= 10).
    basin_lim : (float, float), optional
        Range of both basin axes, x and v (default +/- 1.6 Omega_high times the largest
        amplitude).
    n_periods, n_record : int
        Periods simulated, and the last periods used for the spectrum (n_record <= n_periods).
    steps_per_period : int
        RK4 steps per forcing period (>= 16).
    basin_transient : int
        Transient periods of the basin runs.
    manifolds : bool
        Compute the saddles' stable manifolds (:func:`nvlib.saddle_manifolds`, about
        0.1-0.3 s each).
    response : HarmonicBalanceResponse, optional
        A frequency response already continued over (at least) ``Omega_range``, reused
        instead of step 1.
    executor, progress
        As for :func:`nvlib.map_parameters` (the basins).

    Returns
    -------
    ResonanceDashboard

    Examples
    --------
    >>> import nvlib as nv
    >>> duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    >>> dash = nv.resonance_dashboard(duff, (1.0, 1.4), n_omega=9, basin_Omega=[1.2],
    ...                               basin_n=20)
    >>> dash.n_solutions.tolist()
    [1, 1, 1, 1, 3, 3, 1, 1, 1]
    """
    from .ensemble import integrate_ensemble
    from .harmonic_balance import harmonic_balance_response
    from .attractors import basin_of_forced
    from .sweeps import map_parameters
    _duffing(system)
    lo, hi = (float(v) for v in check_array("Omega_range", Omega_range, shape=(2,)))
    if not 0 < lo < hi:
        raise ValueError(f"`Omega_range` must be (low, high) with 0 < low < high, got "
                         f"{Omega_range!r}.")
    if float(system.params["gamma"]) == 0:
        raise ValueError("`system`: gamma must be non-zero (a forced oscillator).")
    n_harmonics = check_harmonics(n_harmonics)
    n_omega = check_int("n_omega", n_omega, 2, 100_000)
    basin_n = check_int("basin_n", basin_n, 10, 4000)
    n_periods = check_int("n_periods", n_periods, 2)
    n_record = check_int("n_record", n_record, 1, n_periods)
    spp = check_int("steps_per_period", steps_per_period, 16, MAX_STEPS_PER_PERIOD)
    basin_transient = check_int("basin_transient", basin_transient, 1)
    check_work(n_omega * n_periods * spp, ("n_omega", "n_periods", "steps_per_period"))
    check_work(basin_n**2 * basin_transient * spp, ("basin_n", "basin_transient", "steps_per_period"))
    if response is None:
        resp = harmonic_balance_response(system, (lo, hi), n_harmonics=n_harmonics, ds_max=0.05)
    else:
        resp = response
        v = np.asarray(resp.values, dtype=float)
        if resp.param not in ("omega", "Omega") or not (v.min() <= lo and hi <= v.max()):
            raise ValueError(f"`response` must be a frequency response covering `Omega_range` "
                             f"= ({lo:g}, {hi:g}); it spans {resp.param} in "
                             f"[{v.min():g}, {v.max():g}].")
    if not resp.n_points:
        raise ValueError(f"no balance solution in `Omega_range` = {Omega_range!r}: "
                         f"{resp.message}")
    Wg = np.linspace(lo, hi, n_omega)
    ns = n_periods * spp + 1
    amps = np.full((3, n_omega), np.nan)
    stab = np.zeros((3, n_omega), dtype=bool)
    nsol = np.zeros(n_omega, dtype=int)
    X = np.full((2, ns, 3, n_omega), np.nan)
    n_f = n_record * spp // 2 + 1
    spectra = np.full((n_f, 3, n_omega), np.nan)
    for k, W in enumerate(Wg):
        sols = _grid_solutions(resp, W)
        nsol[k] = len(sols)
        if not sols:
            continue
        # an unstable solution's run starts a little off it (1e-3 relative), so it leaves
        x0 = np.array([s[0] * (1.0 if s[2] else 1.0 + 1e-3) for s in sols]).T
        T = 2 * np.pi / W
        run = integrate_ensemble(system.with_params(omega=float(W)), x0, (0.0, n_periods * T),
                                 T / spp, sample_every=1)
        for j, (_, a, ok) in enumerate(sols):
            amps[j, k], stab[j, k] = a, ok
            X[:, :, j, k] = run.x[:, :, j]
            rec = run.x[0, -n_record * spp - 1:-1, j]
            if np.all(np.isfinite(rec)):
                spectra[:, j, k] = np.abs(np.fft.rfft(rec - rec.mean())) * 2 / rec.size
    harmonic = np.arange(n_f) / n_record
    section = X[:, ::spp]
    # basins
    win = resp.fold_window()
    if basin_Omega is None:
        bW = list(np.linspace(lo, hi, 5))
        if win is not None:
            a_, b_ = max(win[0], lo), min(win[1], hi)
            bW += list(a_ + (b_ - a_) * (np.arange(4) + 0.5) / 4)
        bW = np.unique(np.round(bW, 12))
    else:
        bW = np.sort(check_array("basin_Omega", basin_Omega, ndim=1))
        if bW[0] < lo or bW[-1] > hi:
            raise ValueError(f"`basin_Omega` must lie inside `Omega_range` [{lo:g}, {hi:g}], "
                             f"got [{bW[0]:g}, {bW[-1]:g}].")
    if basin_lim is None:
        r = 1.6 * float(np.nanmax(amps)) * max(1.0, hi)
        basin_lim = (-r, r)
    basin_lim = tuple(float(v) for v in check_array("basin_lim", basin_lim, shape=(2,)))

    def one(W):
        return basin_of_forced(system.with_params(omega=float(W)), basin_lim, basin_lim,
                               n=basin_n, n_transient=basin_transient, n_record=8,
                               steps_per_period=40, max_period=2)

    basins = tuple(map_parameters(one, bW, executor=executor, progress=progress,
                                  desc="basins"))
    mans = ()
    if manifolds:
        mans = tuple(_saddle_manifold(system, resp, W, basin_lim) for W in bW)
    return ResonanceDashboard(system=system, response=resp, Omega=Wg, amplitudes=amps,
                              stable=stab, n_solutions=nsol, tau=np.arange(ns) / spp, x=X,
                              section=section, harmonic=harmonic, spectra=spectra,
                              basin_Omega=bW, basins=basins, manifolds=mans)


def _saddle_manifold(system, resp, W, lim):
    """Stable-manifold pieces of the saddle at W (None when there is no saddle)."""
    from .manifolds import saddle_manifolds
    from .maps import StroboscopicMap
    sols = _grid_solutions(resp, W)
    if len(sols) != 3 or sols[1][2]:
        return None
    P = StroboscopicMap(system.with_params(omega=float(W)), 100)
    try:
        man = saddle_manifolds(P, sols[1][0], which="stable", bounds=(lim, lim))
    except ValueError:                # the balance's middle solution is not a map saddle
        return None
    return [np.asarray(b) for b in man.stable]
