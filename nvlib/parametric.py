r"""Parametric excitation (lectures 39-40): Mathieu's equation by Hill and by Floquet.

Mathieu's equation in the standard form (DLMF 28.2.1), with damping,

.. math:: y'' + 2\mu y' + (a - 2q\cos 2t)\,y = 0,

has a coefficient of period :math:`\pi`.  Two independent routes give its stability:

* **Floquet** (lecture 25): the monodromy matrix :math:`\mathbf M` over one period; with
  :math:`\det\mathbf M = e^{-2\mu\pi}` the multipliers follow from
  :math:`\Delta = \operatorname{tr}\mathbf M`.  :func:`ince_strutt_chart` with
  ``method="floquet"`` integrates the fundamental matrix of every grid point in one
  compiled ensemble (:func:`nvlib.ensemble_monodromy`).
* **Hill's infinite determinant**: inserting :math:`y = e^{i\nu t}\sum_n c_n e^{2int}`
  gives an infinite tridiagonal system whose normalised determinant :math:`D(0)` yields
  the trace without any integration (Whittaker & Watson 1927, sec. 19.42):

  .. math:: \sin^2\frac{\pi\nu}{2} = D(0)\,\sin^2\frac{\pi\sqrt a}{2},\qquad
            \Delta = 2\cos\pi\nu = 2 - 4D(0)\sin^2\frac{\pi\sqrt a}{2}.

  The boundaries of the tongues (the periodic solutions, :math:`\Delta = \pm 2`) are the
  zeros of the determinant of the :math:`\pi`- and :math:`2\pi`-periodic Fourier series,
  i.e. the eigenvalues of four tridiagonal matrices: the characteristic values
  :math:`a_r(q)`, :math:`b_r(q)` (:func:`mathieu_characteristic`, compare
  :func:`scipy.special.mathieu_a`).

Damping: :math:`y = e^{-\mu t}z` turns the damped equation into the undamped one with
:math:`a \to a - \mu^2`; so the damped equation is stable iff
:math:`|\Delta(a - \mu^2, q)| < 2\cosh\mu\pi`.  To first order the principal tongue then
needs :math:`q > 2\mu` (:func:`damped_threshold`).

References: Nayfeh & Mook (1979), *Nonlinear Oscillations*, ch. 5; McLachlan (1947),
*Theory and Application of Mathieu Functions*; DLMF ch. 28; Bolotin (1964), *The Dynamic
Stability of Elastic Systems*.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._validation import (check_array, fraction_true, check_harmonics, check_int, check_real,
                          check_steps_per_period)
from .results import Result

__all__ = ["mathieu_characteristic", "hill_trace", "hill_convergence", "HillConvergence",
           "hill_trace_convergence",
           "ince_strutt_chart", "StabilityChart", "damped_threshold",
           "mathieu_parametric_amplitude", "min_hill_harmonics", "SandwichBeam",
           "InstabilityChart", "parametric_instability_chart", "bolotin_boundaries",
           "combination_boundaries"]


# ---------------------------------------------------------------------------------------
# Characteristic values: zeros of Hill's determinant of the periodic solutions
# ---------------------------------------------------------------------------------------
def _family(kind, r):
    """(family, index) of a_r / b_r among the four tridiagonal Fourier families."""
    if kind == "a":
        return ("cos_even", r // 2) if r % 2 == 0 else ("cos_odd", (r - 1) // 2)
    return ("sin_odd", (r - 1) // 2) if r % 2 == 1 else ("sin_even", r // 2 - 1)


def _family_matrix(family, q, n):
    """Symmetric tridiagonal matrices (..., n, n) whose eigenvalues are the a's or b's."""
    q = np.asarray(q, dtype=float)[..., None]
    k = np.arange(n, dtype=float)
    diag = {"cos_even": (2 * k) ** 2, "cos_odd": (2 * k + 1) ** 2,
            "sin_odd": (2 * k + 1) ** 2, "sin_even": (2 * k + 2) ** 2}[family]
    d = np.broadcast_to(diag, q.shape[:-1] + (n,)).copy()
    off = np.broadcast_to(q, q.shape[:-1] + (n - 1,)).copy()
    if family == "cos_odd":
        d[..., 0] += q[..., 0]
    elif family == "sin_odd":
        d[..., 0] -= q[..., 0]
    elif family == "cos_even":
        off[..., 0] *= math.sqrt(2.0)
    T = np.zeros(q.shape[:-1] + (n, n))
    i = np.arange(n)
    T[..., i, i] = d
    T[..., i[:-1], i[1:]] = off
    T[..., i[1:], i[:-1]] = off
    return T


def min_hill_harmonics(r):
    """Smallest truncation (terms per Fourier family) that holds a_r and b_r: r // 2 + 1."""
    return int(r) // 2 + 1


def _default_harmonics(r, q):
    return min_hill_harmonics(r) + 8 + int(math.ceil(2.0 * math.sqrt(float(np.max(np.abs(q))))))


def _check_orders(n_harmonics):
    """A 1-D sequence of truncation orders, each a whole number in [1, MAX_HARMONICS]."""
    orders = check_array("n_harmonics", n_harmonics, ndim=1)
    return np.array([check_harmonics(n) for n in orders], dtype=int)


def mathieu_characteristic(kind, r, q, *, n_harmonics=None):
    r"""Characteristic value :math:`a_r(q)` or :math:`b_r(q)` of Mathieu's equation.

    The values of :math:`a` at which :math:`y'' + (a - 2q\cos 2t)y = 0` has a periodic
    solution (period :math:`\pi` for even r, :math:`2\pi` for odd r): the zeros of Hill's
    determinant of the truncated Fourier series, computed as eigenvalues of the
    tridiagonal matrix of the series (McLachlan 1947, ch. 3; DLMF 28.6).  They bound the
    tongues of the Ince-Strutt chart: for q > 0 the equation is unstable for
    :math:`a < a_0` and :math:`b_r < a < a_r` (r >= 1).

    Parameters
    ----------
    kind : {"a", "b"}
        ``"a"``: even solutions ce_r (r >= 0); ``"b"``: odd solutions se_r (r >= 1).
    r : int
        Order.
    q : float or array_like
        Parametric amplitude (any real, finite).
    n_harmonics : int, optional
        Fourier terms kept per family (the truncation of the determinant); at least
        ``r // 2 + 1`` to hold the requested tongue.  Default: that plus
        ``8 + ceil(2 sqrt(max|q|))``, where the truncation error is below 1e-12
        (:func:`hill_convergence` shows it).

    Returns
    -------
    float or ndarray
        Same shape as ``q``.

    Raises
    ------
    ValueError
        ``kind`` not "a"/"b", r out of range, ``q`` not finite, or ``n_harmonics`` too
        small to hold the order-r tongue.

    Examples
    --------
    >>> round(float(mathieu_characteristic("a", 1, 1.0)), 6)       # scipy.special.mathieu_a(1, 1)
    1.859108
    """
    if kind not in ("a", "b"):
        raise ValueError(f"`kind` must be 'a' or 'b', got {kind!r}.")
    r = check_int("r", r, 0 if kind == "a" else 1)
    q_arr = check_array("q", q, ndim=None, min_size=1)
    need = min_hill_harmonics(r)
    if n_harmonics is None:
        n_harmonics = _default_harmonics(r, q_arr)
    else:
        n_harmonics = check_harmonics(n_harmonics)
        if n_harmonics < need:
            raise ValueError(f"`n_harmonics` = {n_harmonics} is too small to hold the tongue of "
                             f"order r = {r}: it must be >= {need} (r // 2 + 1), and a few "
                             "more for accuracy.")
    family, index = _family(kind, r)
    n = max(n_harmonics, index + 2)
    vals = np.linalg.eigvalsh(_family_matrix(family, q_arr, n))[..., index]
    # the odd families are not symmetric in q: eigvalsh needs a symmetric matrix, which
    # they are (only the first diagonal entry carries q)
    return float(vals) if np.ndim(q) == 0 else vals


# ---------------------------------------------------------------------------------------
# Hill's infinite determinant: the trace of the monodromy matrix without integration
# ---------------------------------------------------------------------------------------
def _hill_S(a, q, N):
    """D_N(0) sin^2(pi sqrt(a)/2), regular at a = 4n^2 (rows scaled by 1/(4n^2))."""
    from scipy.special import loggamma
    a = np.asarray(a, dtype=float)
    q = np.asarray(q, dtype=float)
    a, q = np.broadcast_arrays(a, q)
    n = np.arange(-N, N + 1)
    s = np.where(n == 0, 1.0, 1.0 / np.maximum(4.0 * n * n, 1.0))
    q2 = q * q
    f_prev = np.ones_like(a)
    f = (a - 4.0 * n[0] ** 2) * s[0] * np.ones_like(a)
    for i in range(1, n.size):
        f, f_prev = (a - 4.0 * n[i] ** 2) * s[i] * f - q2 * s[i - 1] * s[i] * f_prev, f
    x = np.sqrt(a.astype(complex) / 4.0)
    tail = np.exp(2 * (2 * loggamma(N + 1.0) - loggamma(N + 1.0 - x) - loggamma(N + 1.0 + x)))
    # couplings cut off beyond |n| = N: each far pivot of the normalised determinant is
    # 1 - beta_n, beta_n = q^2 / ((a - 4n^2)(a - 4(n+1)^2)), on both sides (error ~ q^4/N^7
    # instead of q^2/N^3)
    L = 120
    m = np.arange(N, N + L, dtype=float)[:, None]
    af = a.reshape(1, -1)
    beta = q2.reshape(1, -1) / ((af - 4 * m * m) * (af - 4 * (m + 1) ** 2))
    log_corr = np.sum(np.log1p(-beta), axis=0) - q2.ravel() / (48.0 * (N + L) ** 3)
    corr = np.exp(2 * log_corr).reshape(a.shape)
    return (math.pi ** 2 / 4.0) * f * tail.real * corr


def _hill_harmonics_for(a, q):
    a_max = float(np.max(a)) if np.size(a) else 0.0
    return int(math.ceil(math.sqrt(max(a_max, 0.0)) / 2.0 + 2.0 * math.sqrt(
        float(np.max(np.abs(q))))) + 12)


def hill_trace(a, q, *, n_harmonics=None):
    r"""Trace :math:`\Delta` of the monodromy matrix of Mathieu's equation, by Hill's determinant.

    .. math:: \Delta(a, q) = 2\cos\pi\nu = 2 - 4\,D(0)\,\sin^2\frac{\pi\sqrt a}{2}

    with :math:`D(0)` the determinant of the infinite system
    :math:`(a - 4n^2)c_n - q(c_{n-1} + c_{n+1}) = 0`, rows divided by :math:`a - 4n^2`,
    truncated to :math:`|n| \le N` (Whittaker & Watson 1927, sec. 19.42).  The product is
    evaluated in a form regular at :math:`a = 4n^2` (the tail of the sine's product formula
    through the gamma function), so no integration and no singular point.  The equation is
    stable for :math:`|\Delta| < 2`.

    Parameters
    ----------
    a, q : float or array_like
        Broadcast together; finite.
    n_harmonics : int, optional
        Truncation N: at least ``ceil(sqrt(max a)/2) + 2`` (the determinant must hold every
        tongue up to max a).  Default that plus ``2 sqrt(max|q|) + 9``; error below 1e-10.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> round(float(hill_trace(1.0, 0.0)), 12)                     # 2 cos(pi)
    -2.0
    """
    a = check_array("a", a, ndim=None)
    q = check_array("q", q, ndim=None)
    need = int(math.ceil(math.sqrt(max(float(np.max(a)), 0.0)) / 2.0)) + 2
    if n_harmonics is None:
        n_harmonics = max(need, _hill_harmonics_for(a, q))
    else:
        n_harmonics = check_harmonics(n_harmonics)
        if n_harmonics < need:
            raise ValueError(
                f"`n_harmonics` = {n_harmonics} is too small to hold the tongues up to "
                f"a = {float(np.max(a)):.6g}: it must be >= {need} (ceil(sqrt(a)/2) + 2).")
    return 2.0 - 4.0 * _hill_S(a, q, n_harmonics)


@dataclass(frozen=True, repr=False)
class HillConvergence(Result):
    """Convergence of a Hill's-determinant quantity with the truncation size.

    Attributes
    ----------
    n_harmonics : ndarray of int
        Truncations tried.
    values : ndarray
        The quantity at each truncation.
    reference : float
        The independent value compared with (e.g. scipy's characteristic value).
    chosen : int
        The truncation the default rule picks.
    """

    quantity: str
    n_harmonics: np.ndarray
    values: np.ndarray
    reference: float
    chosen: int
    tol: float = 1e-10

    @property
    def errors(self):
        """abs(value - reference) at each truncation."""
        return np.abs(self.values - self.reference)

    @property
    def converged_at(self):
        """Smallest truncation from which the error stays below ``tol`` (None if never)."""
        ok = np.nonzero(np.maximum.accumulate(self.errors[::-1])[::-1] < self.tol)[0]
        return int(self.n_harmonics[ok[0]]) if ok.size else None

    def __repr__(self):
        return (f"HillConvergence({self.quantity}, N={self.n_harmonics[0]}..{self.n_harmonics[-1]}"
                f", chosen={self.chosen}, final error={self.errors[-1]:.2e})")

    def plot(self, ax=None, **kwargs):
        if ax is None:
            import matplotlib.pyplot as plt
            ax = plt.figure(figsize=(5, 3.5)).gca()
        err = np.maximum(self.errors, 1e-17)
        lines = ax.semilogy(self.n_harmonics, err, "o-", label=self.quantity, **kwargs)
        ax.axvline(self.chosen, color="0.5", ls=":", lw=1)
        ax.set_xlabel("truncation N (terms kept)")
        ax.set_ylabel("|error|")
        return lines


def hill_convergence(kind, r, q, *, n_harmonics=None, reference=None):
    """Error of :func:`mathieu_characteristic` against a reference as the truncation grows.

    Parameters
    ----------
    kind, r, q : as in :func:`mathieu_characteristic` (q a scalar).
    n_harmonics : sequence of int, optional
        Truncations (default 1.. the default rule + 4, from the smallest that holds r).
    reference : float, optional
        Default :func:`scipy.special.mathieu_a` / ``mathieu_b`` (an independent algorithm).

    Returns
    -------
    HillConvergence
    """
    q = check_real("q", q)
    r = check_int("r", r, 0 if kind == "a" else 1)
    chosen = _default_harmonics(r, q)
    if n_harmonics is None:
        n_harmonics = np.arange(min_hill_harmonics(r), chosen + 5)
    n_harmonics = _check_orders(n_harmonics)
    vals = np.array([mathieu_characteristic(kind, r, q, n_harmonics=int(n)) for n in n_harmonics])
    if reference is None:
        from scipy.special import mathieu_a, mathieu_b
        reference = float((mathieu_a if kind == "a" else mathieu_b)(r, q))
    return HillConvergence(quantity=f"{kind}_{r}(q={q:g})", n_harmonics=n_harmonics,
                           values=vals, reference=float(reference), chosen=int(chosen))


def hill_trace_convergence(a, q, *, n_harmonics=None, reference=None, tol=1e-8):
    """Error of :func:`hill_trace` at one (a, q) as the truncation N grows.

    ``reference`` defaults to the trace of :func:`nvlib.monodromy` (adaptive DOP853,
    rtol 1e-12): an independent method.  Returns a :class:`HillConvergence`.
    """
    a = check_real("a", a)
    q = check_real("q", q)
    tol = check_real("tol", tol, 0, low_open=True)
    need = int(math.ceil(math.sqrt(max(a, 0.0)) / 2.0)) + 2
    chosen = max(need, _hill_harmonics_for(np.array([a]), np.array([q])))
    if n_harmonics is None:
        n_harmonics = np.arange(need, chosen + 9)
    n_harmonics = _check_orders(n_harmonics)
    vals = np.array([float(hill_trace(a, q, n_harmonics=int(n))) for n in n_harmonics])
    if reference is None:
        from .floquet import monodromy
        from .models import StandardMathieu
        M = monodromy(StandardMathieu(a=a, q=q), [1.0, 0.0], rtol=1e-12, atol=1e-14).monodromy
        reference = float(np.trace(M))
    return HillConvergence(quantity=f"trace(a={a:g}, q={q:g})", n_harmonics=n_harmonics,
                           values=vals, reference=float(reference), chosen=int(chosen),
                           tol=float(tol))


# ---------------------------------------------------------------------------------------
# The Ince-Strutt chart
# ---------------------------------------------------------------------------------------
def _radius_from_trace(trace, mu):
    """Spectral radius of M = e^{-mu pi} M_z with det M_z = 1, from tr M_z."""
    t = np.abs(trace)
    big = np.where(t > 2, (t + np.sqrt(np.maximum(t * t - 4, 0))) / 2, 1.0)
    return np.exp(-mu * math.pi) * big


@dataclass(frozen=True, repr=False)
class StabilityChart(Result):
    r"""Stability of :math:`y'' + 2\mu y' + (a - 2q\cos 2t)y = 0` on an (a, q) grid.

    Arrays of shape ``(len(q), len(a))`` (as ``np.meshgrid(a, q)``: q down the rows).

    Attributes
    ----------
    a, q : ndarray
        The grid axes.
    mu : float
        Damping.
    method : str
        ``"floquet"`` or ``"hill"``.
    spectral_radius : ndarray
        Largest multiplier modulus; stable where it is < 1.
    trace : ndarray
        Trace of the undamped monodromy at (a - mu^2, q) (the Floquet route computes it
        from the damped one: tr M e^{mu pi}).
    n_harmonics, steps_per_period : int or None
        The truncation (Hill) or the RK4 steps per period (Floquet).
    """

    a: np.ndarray
    q: np.ndarray
    mu: float
    method: str
    spectral_radius: np.ndarray
    trace: np.ndarray
    n_harmonics: int | None = None
    steps_per_period: int | None = None

    @property
    def stable(self):
        """Boolean array: every multiplier inside (or on, when mu = 0) the unit circle."""
        if self.mu == 0:
            return np.abs(self.trace) <= 2.0
        return self.spectral_radius < 1.0

    @property
    def success(self):
        return bool(np.all(np.isfinite(self.trace)))

    @property
    def status(self):
        return "completed" if self.success else "escaped"

    @property
    def message(self):
        if self.success:
            return f"{self.trace.size} grid points by {self.method}."
        return f"{int(np.sum(~np.isfinite(self.trace)))} points escaped (treated as unstable)."

    def agreement(self, other):
        """Fraction of grid points classified alike by ``self`` and ``other`` (same grid)."""
        if self.stable.shape != other.stable.shape:
            raise ValueError(f"`other` must be on the same grid, {self.stable.shape} != "
                             f"{other.stable.shape}.")
        return fraction_true(self.stable == other.stable)

    def disagreements_near_boundaries(self, other, cells=1.5):
        """True when every point classified differently lies within ``cells`` grid steps
        (in a) of a characteristic curve a_r(q) or b_r(q): the two methods then differ only
        by where a boundary cuts a cell.  Undamped charts only."""
        if self.mu != 0 or other.mu != 0:
            raise ValueError("`disagreements_near_boundaries` needs undamped charts (mu = 0): "
                             "the damped boundaries are not characteristic curves.")
        bad = np.argwhere(self.stable != other.stable)
        if bad.size == 0:
            return True
        da = float(np.min(np.diff(self.a))) if self.a.size > 1 else 1.0
        curves = self.boundaries()
        for iq, ia in bad:
            d = min(abs(self.a[ia] - c[iq]) for c in curves.values())
            if d > cells * da:
                return False
        return True

    def boundaries(self, max_order=None):
        """Characteristic curves ``{"a0": a_0(q) + mu^2, "b1": ..., ...}`` over ``self.q``
        up to the order whose tongue starts beyond the chart (undamped transition curves,
        shifted by mu^2)."""
        if max_order is None:
            max_order = int(math.ceil(math.sqrt(max(float(self.a.max()), 0.0)))) + 1
        out = {"a0": mathieu_characteristic("a", 0, self.q) + self.mu ** 2}
        for r in range(1, max_order + 1):
            out[f"b{r}"] = mathieu_characteristic("b", r, self.q) + self.mu ** 2
            out[f"a{r}"] = mathieu_characteristic("a", r, self.q) + self.mu ** 2
        return out

    def __repr__(self):
        return (f"StabilityChart({self.method}, {self.q.size} x {self.a.size}, mu={self.mu:g}, "
                f"stable fraction={fraction_true(self.stable):.3f})")

    def plot(self, ax=None, boundaries=True, cmap="Greys", **kwargs):
        """Unstable region shaded over the (q, a) plane, a horizontal; with the
        characteristic curves a_r, b_r of :func:`mathieu_characteristic`."""
        if ax is None:
            import matplotlib.pyplot as plt
            ax = plt.figure(figsize=(6, 4.5)).gca()
        arts = [ax.pcolormesh(self.a, self.q, (~self.stable).astype(float), cmap=cmap,
                              vmin=0, vmax=2.5, shading="nearest", rasterized=True, **kwargs)]
        if boundaries:
            for name, c in self.boundaries().items():
                arts += ax.plot(c, self.q, color="tab:red" if name[0] == "a" else "tab:blue",
                                lw=1)
        ax.set_xlim(self.a.min(), self.a.max())
        ax.set_ylim(self.q.min(), self.q.max())
        ax.set_xlabel("a")
        ax.set_ylabel("q")
        return arts


def _check_axis(name, values):
    arr = np.asarray(values, dtype=float) if not isinstance(values, str) else None
    if arr is None or arr.ndim != 1 or arr.size < 1:
        raise ValueError(f"`{name}` must be a non-empty 1-D array of finite numbers.")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"`{name}` must be finite (no NaN or inf).")
    return arr


def ince_strutt_chart(a, q, *, mu=0.0, method="floquet", n_harmonics=None,
                      steps_per_period=None, executor=None, progress=False):
    r"""The Ince-Strutt stability chart of the (damped) Mathieu equation on an (a, q) grid.

    .. math:: y'' + 2\mu y' + (a - 2q\cos 2t)\,y = 0

    ``method="floquet"``: the monodromy matrix of every grid point, integrated in one
    compiled RK4 ensemble (:func:`nvlib.ensemble_monodromy` on
    :class:`~nvlib.models.StandardMathieu`, two members per point); stability from its
    eigenvalues.  ``method="hill"``: the trace from Hill's infinite determinant
    (:func:`hill_trace`) at :math:`(a - \mu^2, q)`, stable iff
    :math:`|\Delta| < 2\cosh\mu\pi` -- no integration at all.

    Parameters
    ----------
    a, q : array_like, 1-D
        Grid axes (finite, non-empty).
    mu : float
        Damping (>= 0).
    method : {"floquet", "hill"}
    n_harmonics : int, optional
        Hill truncation (see :func:`hill_trace`).
    steps_per_period : int, optional
        Floquet RK4 steps per period (>= 4; default from the fastest frequency).
    executor, progress :
        Passed to :func:`nvlib.ensemble_monodromy` (Floquet).

    Returns
    -------
    StabilityChart

    Examples
    --------
    >>> ch = ince_strutt_chart([1.0, 2.5], [0.2], method="hill")
    >>> ch.stable.tolist()                                        # inside / outside tongue 1
    [[False, True]]
    """
    a = _check_axis("a", a)
    q = _check_axis("q", q)
    mu = check_real("mu", mu, 0)
    if method not in ("floquet", "hill"):
        raise ValueError(f"`method` must be 'floquet' or 'hill', got {method!r}.")
    n_harmonics = None if n_harmonics is None else check_harmonics(n_harmonics)
    steps_per_period = (None if steps_per_period is None
                        else check_steps_per_period(steps_per_period))
    A, Q = np.meshgrid(a, q)
    if method == "hill":
        trace = hill_trace(A - mu ** 2, Q, n_harmonics=n_harmonics)
        N = n_harmonics if n_harmonics is not None else max(
            int(math.ceil(math.sqrt(max(float(np.max(A - mu ** 2)), 0.0)) / 2.0)) + 2,
            _hill_harmonics_for(A - mu ** 2, Q))
        return StabilityChart(a=a, q=q, mu=mu, method="hill",
                              spectral_radius=_radius_from_trace(trace, mu), trace=trace,
                              n_harmonics=int(N))
    from .floquet import ensemble_monodromy
    from .models import StandardMathieu
    system = StandardMathieu(a=float(a[0]), q=float(q[0]), mu=mu, gamma=0.0)
    if steps_per_period is None:
        omega = math.sqrt(max(float(np.max(np.abs(a))) + 2 * float(np.max(np.abs(q))), 1.0))
        steps_per_period = max(64, int(math.ceil(math.pi * omega / 0.06)))
    M = ensemble_monodromy(system, {"a": A.ravel(), "q": Q.ravel()},
                           steps_per_period=steps_per_period, executor=executor,
                           progress=progress)
    tr = (M[0, 0] + M[1, 1]).reshape(A.shape)
    det = (M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]).reshape(A.shape)
    disc = np.sqrt((tr * tr - 4 * det).astype(complex))
    radius = np.maximum(np.abs((tr + disc) / 2), np.abs((tr - disc) / 2))
    radius = np.where(np.isfinite(radius), radius, np.inf)
    trace = np.where(np.isfinite(tr), tr * math.exp(mu * math.pi), np.inf)
    return StabilityChart(a=a, q=q, mu=mu, method="floquet", spectral_radius=radius,
                          trace=trace, steps_per_period=int(steps_per_period))


def damped_threshold(mu, *, a_window=(0.5, 1.6), n_a=801, tol=1e-10):
    r"""Smallest q at which the principal tongue of the damped Mathieu equation opens.

    Exact (to the Hill truncation): the minimum over a of the q solving
    :math:`|\Delta(a - \mu^2, q)| = 2\cosh\mu\pi` (bisection on q of the maximum over an
    a-window around 1).  First order: inside the undamped tongue the Floquet exponent is
    :math:`\tfrac12\sqrt{q^2 - (a - 1)^2}`, and damping subtracts :math:`\mu`, so

    .. math:: q_{\min} = 2\mu + O(\mu^2), \quad\text{at } a \approx 1 + \mu^2.

    (With the damping written :math:`2\zeta\sqrt a\,y'`: :math:`q_{\min} \approx 2\zeta`.)

    Parameters
    ----------
    mu : float
        Damping (> 0, < 0.5 so the first tongue is the principal one).
    a_window : (float, float)
        a-range searched.
    n_a : int
        a-samples in it.
    tol : float
        Bisection tolerance on q.

    Returns
    -------
    (q_min, a_at) : tuple of float

    Examples
    --------
    >>> qm, am = damped_threshold(0.05)
    >>> round(qm, 3)
    0.1
    """
    mu = check_real("mu", mu, 0, 0.5, low_open=True)
    n_a = check_int("n_a", n_a, 3, 100_000)
    tol = check_real("tol", tol, 0, 1, low_open=True, high_open=True)
    a_lo, a_hi = check_array("a_window", a_window, shape=(2,))
    if not a_hi > a_lo:
        raise ValueError(f"`a_window` must be an increasing range (a0, a1), got {a_window!r}.")
    a = np.linspace(float(a_lo), float(a_hi), n_a)
    bound = 2 * math.cosh(mu * math.pi)

    def excess(qq):
        return np.abs(hill_trace(a - mu ** 2, qq)) - bound

    lo, hi = 0.0, 4 * mu + 0.1
    while np.max(excess(hi)) <= 0:
        hi *= 2
    while hi - lo > tol:
        mid = (lo + hi) / 2
        if np.max(excess(mid)) > 0:
            hi = mid
        else:
            lo = mid
    a_at = float(a[int(np.argmax(excess(hi)))])
    return float(hi), a_at


# ---------------------------------------------------------------------------------------
# Nonlinear Mathieu: the bounded amplitude of principal parametric resonance
# ---------------------------------------------------------------------------------------
def mathieu_parametric_amplitude(a, q, mu=0.0, gamma=1.0, branch="upper"):
    r"""Amplitude of the principal parametric resonance of the cubic Mathieu equation.

    .. math:: y'' + 2\mu y' + (a - 2q\cos 2t)\,y + \gamma y^3 = 0

    First-order multiple scales with :math:`\omega_0 = \sqrt a` and the excitation
    frequency 2 (Nayfeh & Mook 1979, sec. 5.7.1; ``nv.perturbation.multiple_scales`` with
    ``resonance="parametric"`` gives the same detuning branches):

    .. math:: \tfrac34\gamma A^2 = 2\sqrt a\,(1 - \sqrt a) \pm \sqrt{q^2 - 4\mu^2 a}

    Parameters
    ----------
    a : float or array_like
        > 0.
    q, mu, gamma : float
        ``gamma`` non-zero, ``mu >= 0``.
    branch : {"upper", "lower"}
        The + (stable for gamma > 0) or - sign.

    Returns
    -------
    ndarray
        A (NaN where the branch does not exist).

    Examples
    --------
    >>> round(float(mathieu_parametric_amplitude(1.0, 0.1, 0.0, 1.0)), 6)
    0.365148
    """
    a = check_array("a", a, ndim=None)
    if np.any(a <= 0):
        raise ValueError("`a` must be > 0 (omega_0 = sqrt(a)).")
    q = check_real("q", q)
    mu = check_real("mu", mu, 0)
    gamma = check_real("gamma", gamma)
    if gamma == 0:
        raise ValueError("`gamma` must be non-zero (the cubic term bounds the amplitude).")
    if branch not in ("upper", "lower"):
        raise ValueError(f"`branch` must be 'upper' or 'lower', got {branch!r}.")
    s = 1.0 if branch == "upper" else -1.0
    root = np.sqrt(np.where(q * q - 4 * mu * mu * a >= 0, q * q - 4 * mu * mu * a, np.nan))
    A2 = (2 * np.sqrt(a) * (1 - np.sqrt(a)) + s * root) * 4.0 / (3.0 * gamma)
    out = np.sqrt(np.where(A2 >= 0, A2, np.nan))
    return float(out) if out.ndim == 0 else out


# ---------------------------------------------------------------------------------------
# Lecture 40: the simply supported sandwich beam under P(t) = P0 + P1 cos(Omega t)
# ---------------------------------------------------------------------------------------
def _gen_frequencies(M, K):
    """sqrt of the generalised eigenvalues of (K, M), ascending (rad/s)."""
    from scipy.linalg import eigh
    lam = eigh(K, M, eigvals_only=True)
    return np.sqrt(np.maximum(lam, 0.0))


def _check_load(beam, P0):
    """P0 (N) checked against [0, the buckling load)."""
    return check_real("P0", P0, 0, beam.buckling_load(), high_open=True)


_BEAM_FIELDS = ("length", "width", "face_thickness", "core_thickness", "face_modulus",
                "core_shear_modulus", "face_density", "core_density")


@dataclass(frozen=True)
class SandwichBeam:
    r"""Simply supported sandwich beam with thin faces, a shear-deformable core and a point mass.

    Two thin, stiff faces (thickness :math:`t_f`, modulus :math:`E_f`, density
    :math:`\rho_f`) on a light core (thickness :math:`c`, shear modulus :math:`G_c`,
    density :math:`\rho_c`), width :math:`b`, span :math:`L`, :math:`d = c + t_f` between
    the face centroids; a point mass :math:`m_p` at :math:`x_p` (an attached instrument)
    and a compressive axial load :math:`P(t) = P_0 + P_1\cos\Omega t`.  Allen's thin-face
    sandwich (Allen 1969, ch. 2, 3 and 8): bending stiffness :math:`D = E_f b t_f d^2/2`,
    shear stiffness :math:`S = G_c b d^2/c`, mass :math:`m = b(2\rho_f t_f + \rho_c c)` per
    length, rotary inertia neglected.  With the deflection :math:`w` and the rotation
    :math:`\psi` of the faces' normal,

    .. math::

        m\ddot w - S(w'' - \psi') + P(t)\,w'' = 0, \qquad D\psi'' + S(w' - \psi) = 0 .

    Galerkin with the simply supported modes :math:`w = \sum_i q_i\sin k_i x`,
    :math:`\psi = \sum_i \Psi_i\cos k_i x`, :math:`k_i = i\pi/L`, i = 1, 2; the second
    equation gives :math:`\Psi_i = S k_i q_i/(S + Dk_i^2)` exactly (static condensation of
    the core shear), and the first, with the point mass,
    :math:`\mathbf M\ddot{\mathbf q} + \mathbf C\dot{\mathbf q} + (\mathbf K - P(t)\mathbf G)
    \mathbf q = 0`:

    .. math::

        M_{ij} = \tfrac{mL}{2}\delta_{ij} + m_p\sin k_i x_p\sin k_j x_p,\quad
        K_{ij} = \tfrac L2 k_i^2 P_i\,\delta_{ij},\quad G_{ij} = \tfrac L2 k_i^2\delta_{ij},
        \quad \frac1{P_i} = \frac1{k_i^2 D} + \frac1S,

    :math:`\mathbf C = 2\zeta\omega_1\mathbf M`.  :math:`P_1` (i = 1) is the static buckling
    load (Engesser's formula, Allen 1969, eq. 8.3): the shear-soft core lowers it below the
    Euler load :math:`P_E = \pi^2 D/L^2`.  The point mass couples the two modes, which
    makes the combination resonance :math:`\Omega \approx \omega_1 + \omega_2` possible.

    Parameters
    ----------
    length, width, face_thickness, core_thickness : float
        m, > 0.
    face_modulus, core_shear_modulus : float
        Pa, > 0.
    face_density, core_density : float
        kg/m^3, > 0.
    point_mass : float
        kg, >= 0.
    mass_position : float
        x_p / L, in (0, 1).
    damping_ratio : float
        Of the first mode, in [0, 1).

    Examples
    --------
    >>> beam = SandwichBeam()
    >>> round(beam.buckling_load() / 1e3, 3)                         # kN
    12.792
    """

    length: float = 0.5
    width: float = 0.05
    face_thickness: float = 1.0e-3
    core_thickness: float = 0.02
    face_modulus: float = 70e9
    core_shear_modulus: float = 20e6
    face_density: float = 2700.0
    core_density: float = 100.0
    point_mass: float = 0.1
    mass_position: float = 0.3
    damping_ratio: float = 0.0

    def __post_init__(self):
        for name in _BEAM_FIELDS:
            object.__setattr__(self, name, check_real(name, getattr(self, name), 0,
                                                      low_open=True))
        object.__setattr__(self, "point_mass", check_real("point_mass", self.point_mass, 0))
        object.__setattr__(self, "mass_position", check_real(
            "mass_position", self.mass_position, 0, 1, low_open=True, high_open=True))
        object.__setattr__(self, "damping_ratio",
                           check_real("damping_ratio", self.damping_ratio, 0, 1, high_open=True))

    # -- section properties ----------------------------------------------------------------
    @property
    def face_distance(self):
        """d = c + t_f (m)."""
        return self.core_thickness + self.face_thickness

    @property
    def bending_stiffness(self):
        """D = E_f b t_f d^2 / 2 (N m^2)."""
        return self.face_modulus * self.width * self.face_thickness * self.face_distance ** 2 / 2

    @property
    def shear_stiffness(self):
        """S = G_c b d^2 / c (N)."""
        return self.core_shear_modulus * self.width * self.face_distance ** 2 / self.core_thickness

    @property
    def mass_per_length(self):
        """m = b (2 rho_f t_f + rho_c c) (kg/m)."""
        return self.width * (2 * self.face_density * self.face_thickness
                             + self.core_density * self.core_thickness)

    def euler_load(self, n=1):
        """P_E = (n pi / L)^2 D (N): the buckling load without core shear."""
        k = check_int("n", n, 1) * math.pi / self.length
        return k * k * self.bending_stiffness

    def buckling_load(self, n=1, *, method="closed form"):
        """Static buckling load (N): ``"closed form"`` 1/(1/P_E + 1/S) of wavenumber n, or
        ``"matrix"``: the smallest root of det(K - P G) = 0 of the two-mode model."""
        if method == "closed form":
            return 1.0 / (1.0 / self.euler_load(n) + 1.0 / self.shear_stiffness)
        if method != "matrix":
            raise ValueError(f"`method` must be 'closed form' or 'matrix', got {method!r}.")
        from scipy.linalg import eigh
        _, _, K, G = self.matrices()
        return float(eigh(K, G, eigvals_only=True)[0])

    def matrices(self):
        """(M, C, K, G) of the two-mode Galerkin model, each 2 x 2 (kg, N s/m, N/m, 1/m)."""
        L = self.length
        k = np.array([1.0, 2.0]) * math.pi / L
        phi = np.sin(k * self.mass_position * L)
        M = self.mass_per_length * L / 2 * np.eye(2) + self.point_mass * np.outer(phi, phi)
        Pn = np.array([self.buckling_load(1), self.buckling_load(2)])
        K = np.diag(L / 2 * k * k * Pn)
        G = np.diag(L / 2 * k * k)
        w1 = _gen_frequencies(M, K)[0]
        C = 2.0 * self.damping_ratio * w1 * M
        return M, C, K, G


    def natural_frequencies(self, P0=0.0):
        """Both natural frequencies (rad/s, ascending) under the static load P0 (N)."""
        M, _, K, G = self.matrices()
        return _gen_frequencies(M, K - _check_load(self, P0) * G)

    def modes(self, P0=0.0):
        """(frequencies, mass-normalised mode shapes as columns) under P0."""
        from scipy.linalg import eigh
        M, _, K, G = self.matrices()
        lam, phi = eigh(K - _check_load(self, P0) * G, M)
        return np.sqrt(lam), phi

    def system(self, P0, P1, Omega):
        """The :class:`~nvlib.models.ParametricTwoDOF` of M q'' + C q' + (K - P(t) G) q = 0."""
        from .models import ParametricTwoDOF
        return ParametricTwoDOF(**self._params(_check_load(self, P0), P1, Omega))

    def _params(self, P0, P1, Omega):
        M, C, K, G = self.matrices()
        Mi = np.linalg.inv(M)
        A, B, E = Mi @ (K - P0 * G), Mi @ C, P1 * (Mi @ G)
        out = {"Omega": Omega}
        for name, X in (("a", A), ("b", B), ("e", E)):
            for i in range(2):
                for j in range(2):
                    out[f"{name}{i + 1}{j + 1}"] = float(X[i, j])
        return out


@dataclass(frozen=True, repr=False)
class InstabilityChart(Result):
    r"""Parametric instability of :math:`\mathbf M\ddot{\mathbf q} + \mathbf C\dot{\mathbf q}
    + (\mathbf K - (P_0 + P_1\cos\Omega t)\mathbf G)\mathbf q = 0` on an (Omega, P1) grid.

    Arrays of shape ``(len(P1), len(Omega))``.  ``growth`` is the largest real part of the
    Floquet exponents (1/s); a point is unstable where the largest multiplier modulus
    exceeds 1 by more than ``tol``, i.e. ``growth * 2 pi / Omega > tol`` (so the RK4 error
    of the Floquet route, far below it, does not count as growth).
    """

    Omega: np.ndarray
    P1: np.ndarray
    P0: float
    method: str
    growth: np.ndarray
    tol: float = 1e-6
    n_harmonics: int | None = None

    @property
    def stable(self):
        """Boolean array: no multiplier beyond 1 + tol."""
        return ~(self.growth * (2 * np.pi / self.Omega) > self.tol)

    def agreement(self, other):
        """Fraction of points classified alike by ``self`` and ``other`` (same grid)."""
        if self.growth.shape != other.growth.shape:
            raise ValueError("`other` must be on the same grid.")
        return fraction_true(self.stable == other.stable)

    def __repr__(self):
        return (f"InstabilityChart({self.method}, {self.P1.size} x {self.Omega.size}, "
                f"P0={self.P0:.4g}, unstable fraction={fraction_true(~self.stable):.3f})")

    def plot(self, ax=None, Omega_scale=1.0, P_scale=1.0, cmap="Greys", **kwargs):
        """Unstable points shaded in the (Omega/Omega_scale, P1/P_scale) plane."""
        if ax is None:
            import matplotlib.pyplot as plt
            ax = plt.figure(figsize=(6, 4)).gca()
        art = ax.pcolormesh(self.Omega / Omega_scale, self.P1 / P_scale,
                            (~self.stable).astype(float), cmap=cmap, vmin=0, vmax=2.5,
                            shading="nearest", rasterized=True, **kwargs)
        ax.set_xlabel("Ω" if Omega_scale == 1 else "Ω / scale")
        ax.set_ylabel("P1" if P_scale == 1 else "P1 / scale")
        return [art]


def _hill_growth(A0, A1, Omega, H):
    """Largest Re of the Floquet exponents of y' = (A0 + 2 A1 cos Omega t) y by Hill's
    method in the real Fourier basis: y = e^{st}(Y0 + sum_j C_j cos j Omega t + S_j sin j
    Omega t), j <= H; stacks A0, A1 of shape (..., n, n), Omega (...).  Copies of one exponent
    differ by i j Omega and share its real part; the truncation's spurious eigenvalues sit
    near |Im s| = H Omega, so only those with |Im s| < 0.75 Omega are kept."""
    n = A0.shape[-1]
    m = 2 * H + 1
    batch = A0.shape[:-2]
    L = np.zeros(batch + (n * m, n * m))
    I = np.eye(n)

    def blk(i):                                   # 0: Y0, 2j-1: C_j, 2j: S_j
        return slice(i * n, (i + 1) * n)
    L[..., blk(0), blk(0)] = A0
    L[..., blk(0), blk(1)] = A1
    for j in range(1, H + 1):
        c, s_ = 2 * j - 1, 2 * j
        w = (j * Omega)[..., None, None] * I
        L[..., blk(c), blk(c)] = A0
        L[..., blk(s_), blk(s_)] = A0
        L[..., blk(c), blk(s_)] = -w
        L[..., blk(s_), blk(c)] = w
        if j == 1:
            L[..., blk(c), blk(0)] = 2 * A1
        else:
            L[..., blk(c), blk(c - 2)] = A1
            L[..., blk(s_), blk(s_ - 2)] = A1
        if j < H:
            L[..., blk(c), blk(c + 2)] = A1
            L[..., blk(s_), blk(s_ + 2)] = A1
    lam = np.linalg.eigvals(L)
    keep = np.abs(lam.imag) < 0.75 * Omega[..., None]
    return np.where(keep, lam.real, -np.inf).max(axis=-1)


def parametric_instability_chart(beam, Omega, P1, *, P0=0.0, method="floquet",
                                 n_harmonics=4, steps_per_period=None, executor=None,
                                 progress=False):
    r"""Instability regions of the sandwich beam (or any 2-DOF Mathieu-Hill system) in (Omega, P1).

    ``method="floquet"``: the monodromy of every grid point in one compiled ensemble
    (:func:`nvlib.ensemble_monodromy` on :class:`~nvlib.models.ParametricTwoDOF`, four
    members per point), exponents :math:`\ln|\rho|/T`.  ``method="hill"``: Hill's (Bolotin's)
    harmonic method, the eigenvalues of the truncated infinite matrix of
    :math:`\mathbf y = e^{st}\sum_{|j|\le H}\mathbf Y_j e^{ij\Omega t}` (Bolotin 1964,
    ch. 2), no integration.

    Parameters
    ----------
    beam : SandwichBeam
    Omega : array_like, 1-D
        Excitation frequencies (rad/s, > 0).
    P1 : array_like, 1-D
        Load amplitudes (N, >= 0).
    P0 : float
        Static load (N), 0 <= P0 < the buckling load.
    method : {"floquet", "hill"}
    n_harmonics : int
        Hill truncation H (>= 2).
    steps_per_period, executor, progress
        Of :func:`nvlib.ensemble_monodromy`.

    Returns
    -------
    InstabilityChart
    """
    if not isinstance(beam, SandwichBeam):
        raise ValueError(f"`beam` must be a SandwichBeam, got {type(beam).__name__}.")
    Omega = _check_axis("Omega", Omega)
    P1 = _check_axis("P1", P1)
    if np.any(Omega <= 0):
        raise ValueError("`Omega` must be > 0 (rad/s).")
    if np.any(P1 < 0):
        raise ValueError("`P1` must be >= 0 (N).")
    P0 = _check_load(beam, P0)
    if method not in ("floquet", "hill"):
        raise ValueError(f"`method` must be 'floquet' or 'hill', got {method!r}.")
    n_harmonics = check_harmonics(n_harmonics, low=2)
    steps_per_period = (None if steps_per_period is None
                        else check_steps_per_period(steps_per_period))
    W, P = np.meshgrid(Omega, P1)
    M, C, K, G = beam.matrices()
    Mi = np.linalg.inv(M)
    if method == "hill":
        H = n_harmonics
        z = np.zeros((2, 2))
        A0 = np.block([[z, np.eye(2)], [-Mi @ (K - P0 * G), -Mi @ C]])
        A1u = np.block([[z, z], [Mi @ G, z]]) / 2.0
        A0s = np.broadcast_to(A0, W.shape + (4, 4))
        A1s = P[..., None, None] * A1u
        growth = _hill_growth(A0s, A1s, W, H)
        return InstabilityChart(Omega=Omega, P1=P1, P0=P0, method="hill", growth=growth,
                                n_harmonics=H)
    from .floquet import ensemble_monodromy
    E1 = Mi @ G
    params = {"Omega": W.ravel()}
    for i in range(2):
        for j in range(2):
            params[f"e{i + 1}{j + 1}"] = P.ravel() * E1[i, j]
    system = beam.system(P0, 0.0, float(Omega[0]))
    Ms = ensemble_monodromy(system, params, steps_per_period=steps_per_period,
                            executor=executor, progress=progress)
    Ms = np.moveaxis(Ms, 2, 0)
    with np.errstate(all="ignore"):
        rho = np.abs(np.linalg.eigvals(np.where(np.isfinite(Ms), Ms, 0.0))).max(axis=-1)
        T = 2 * np.pi / W.ravel()
        growth = np.log(rho) / T
    growth = np.where(np.all(np.isfinite(Ms), axis=(1, 2)), growth, np.inf).reshape(W.shape)
    return InstabilityChart(Omega=Omega, P1=P1, P0=P0, method="floquet", growth=growth)


def bolotin_boundaries(beam, P1, *, P0=0.0):
    r"""Bolotin's first approximation of the principal instability regions (undamped).

    A solution of period :math:`2T` with one harmonic, :math:`\mathbf q = \mathbf a\sin\Omega t/2
    + \mathbf b\cos\Omega t/2`, exists where

    .. math:: \det\bigl(\mathbf K - (P_0 \pm \tfrac12 P_1)\mathbf G - \tfrac14\Omega^2\mathbf M\bigr) = 0

    (Bolotin 1964, sec. 2.10): for each sign and mode j, :math:`\Omega = 2\omega_j(P_0 \pm P_1/2)`.
    The region of mode j lies between them.

    Returns
    -------
    ndarray, shape (2 modes, 2 edges, len(P1))
        ``[j, 0]`` lower edge (P0 + P1/2), ``[j, 1]`` upper edge (P0 - P1/2); NaN where the
        load exceeds the buckling load.
    """
    P1 = _check_axis("P1", P1)
    P0 = _check_load(beam, P0)
    M, _, K, G = beam.matrices()
    out = np.full((2, 2, P1.size), np.nan)
    Pcr = beam.buckling_load()
    for e, sign in enumerate((1.0, -1.0)):
        for i, p in enumerate(P1):
            load = P0 + sign * p / 2
            if load < Pcr:
                out[:, e, i] = 2 * _gen_frequencies(M, K - load * G)
    return out


def combination_boundaries(beam, P1, *, P0=0.0):
    r"""First-order boundaries of the sum combination region :math:`\Omega \approx \omega_1 + \omega_2`.

    In mass-normalised modes :math:`\boldsymbol\phi_j` at :math:`P_0`, with
    :math:`g_{12} = \boldsymbol\phi_1^T\mathbf G\boldsymbol\phi_2`, multiple scales give the
    region (undamped; Nayfeh & Mook 1979, sec. 5.8)

    .. math:: |\Omega - \omega_1 - \omega_2| < \frac{P_1\,|g_{12}|}{2\sqrt{\omega_1\omega_2}} .

    Returns
    -------
    ndarray, shape (2, len(P1))
        Lower and upper edge (rad/s).
    """
    P1 = _check_axis("P1", P1)
    w, phi = beam.modes(P0)
    _, _, _, G = beam.matrices()
    g12 = float(phi[:, 0] @ G @ phi[:, 1])
    half = P1 * abs(g12) / (2 * math.sqrt(w[0] * w[1]))
    return np.array([w[0] + w[1] - half, w[0] + w[1] + half])
