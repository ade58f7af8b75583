r"""Free oscillations of conservative polynomial oscillators, every method on one grid
(lectures 31-32).

The oscillator released from rest at u(0) = a,

.. math:: \ddot u + \omega_0^2 u + \alpha_2 u^2 + \alpha_3 u^3 = 0, \qquad
          u(0) = a,\ \dot u(0) = 0,

(the Nayfeh form of Eq. 1.3.7 with eps = 1; alpha2 = 0 is the hardening, alpha3 > 0, or
softening, alpha3 < 0, Duffing oscillator) oscillates with a frequency omega(a) that each
method of Modules 3-5 predicts differently.  This module puts them side by side:

* the exact frequency -- complete elliptic integrals for the Duffing oscillator
  (:func:`~nvlib.conservative.duffing_free_frequency`) and energy quadrature over the
  asymmetric well otherwise (:meth:`~nvlib.conservative.ConservativeSDOF.period`);
* Lindstedt--Poincaré and multiple scales (:mod:`nvlib.perturbation`);
* one-term and multi-harmonic balance of the *free* oscillation (:func:`free_harmonic_balance`:
  the frequency is an unknown and u(0) = a closes the system -- :func:`nvlib.solve_harmonic_balance`
  needs a forcing period, so it does not apply to an autonomous orbit);
* simulation (:func:`nvlib.measure_oscillation`);

and :func:`compare_backbones` returns them, with their relative errors, as one
:class:`BackboneComparison`; :func:`well_escape` gives the barriers of the well, the largest
bounded release amplitudes and the drift (mean) of the asymmetric oscillation.

Why a module of its own: it is the one place where the exact periods of
:mod:`nvlib.conservative`, the symbolic methods of :mod:`nvlib.perturbation`, harmonic
balance and simulation meet; none of those modules should import all the others.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ._validation import (MAX_HARMONICS, check_array, check_harmonics, check_int, check_iterations,
                          check_real, check_work)
from .results import Result

__all__ = ["free_harmonic_balance", "FreeHarmonicBalance", "compare_backbones",
           "BackboneComparison", "well_escape", "WellEscape", "BACKBONE_METHODS",
           "free_oscillation_harmonics", "FreeOscillationHarmonics"]

#: Method names understood by :func:`compare_backbones`, with their labels.
BACKBONE_METHODS = {
    "exact": "exact",
    "LP1": "Lindstedt–Poincaré, 1st order",
    "LP2": "Lindstedt–Poincaré, 2nd order",
    "LP3": "Lindstedt–Poincaré, 3rd order",
    "LP4": "Lindstedt–Poincaré, 4th order",
    "MS1": "multiple scales, 1st order",
    "MS2": "multiple scales, 2nd order",
    "HB1": "harmonic balance, one term",
    "HB2": "harmonic balance, two harmonics",
    "HB": "harmonic balance, multi-harmonic",
    "simulation": "simulation",
}
_STYLE = {"exact": dict(color="k", lw=2.2), "LP1": dict(color="tab:blue", ls="--"),
          "LP2": dict(color="tab:blue", ls="-."), "LP3": dict(color="tab:purple", ls="-."),
          "LP4": dict(color="tab:blue", ls=":"),
          "MS1": dict(color="tab:orange", ls="--"), "MS2": dict(color="tab:orange", ls=":"),
          "HB1": dict(color="tab:green", ls="--"), "HB2": dict(color="tab:olive", ls="-."),
          "HB": dict(color="tab:green", ls=":"),
          "simulation": dict(color="tab:red", marker="o", ls="none", ms=4)}


def _coefficients(omega0, alpha2, alpha3):
    omega0 = check_real("omega0", omega0, 0.0, low_open=True)
    alpha2 = check_real("alpha2", alpha2)
    alpha3 = check_real("alpha3", alpha3)
    return omega0, alpha2, alpha3


def _amplitudes(amplitude):
    a = check_array("amplitude", amplitude, ndim=(0, 1))
    a = np.atleast_1d(a)
    if a.size == 0:
        raise ValueError("`amplitude` must hold at least one release amplitude, got an "
                         "empty grid.")
    if np.any(a == 0.0):
        raise ValueError("`amplitude` must be nonzero (a release from rest at u = a != 0; "
                         "a = 0 is the equilibrium).")
    return a


# ---------------------------------------------------------------------------------------
# harmonic balance of the free oscillation
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class FreeHarmonicBalance(Result):
    r"""Result of :func:`free_harmonic_balance`.

    Attributes
    ----------
    amplitude : ndarray, shape (n_points,)
        Release displacements a = u(0) (the cosine series at t = 0).
    frequency : ndarray, shape (n_points,)
        omega(a) in rad/s (NaN where the balance did not converge).
    coefficients : ndarray, shape (H + 1, n_points)
        Cosine coefficients c_0 (the mean), c_1, ..., c_H of
        u = sum_k c_k cos(k omega t) at each amplitude.
    residual : ndarray, shape (n_points,)
        Largest balance residual, relative to omega0^2 max|c_k|.
    n_harmonics : int
    params : dict
        ``omega0``, ``alpha2``, ``alpha3``.
    success, status, message
        ``status`` is ``"completed"`` or ``"not_converged"`` (some amplitudes); the
        message counts the reasons.
    point_status : tuple of str
        Per amplitude: ``"converged"``, or why Newton stopped there: ``"period_diverged"``
        (omega fell below 1e-3 of its start: the orbit reaches a separatrix, where the
        period diverges), ``"period_collapsed"`` (omega grew past 1e3 times its start),
        ``"runaway"`` (a coefficient past 1e4 abs(a)), ``"stagnated"`` (the best residual of
        6 steps not 10 % below the best before), ``"singular"``, ``"non_finite"`` or
        ``"max_iter"``.
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    coefficients: np.ndarray
    residual: np.ndarray
    n_harmonics: int
    params: dict = field(hash=False)
    success: bool = True
    status: str = "completed"
    message: str = ""
    point_status: tuple = ()

    def _repr_body(self):
        return (f"H={self.n_harmonics}, {self.amplitude.size} amplitudes in "
                f"[{self.amplitude.min():.3g}, {self.amplitude.max():.3g}]")

    @property
    def mean(self):
        """The mean c_0 of u(t) at each amplitude (the drift of an asymmetric well)."""
        return self.coefficients[0]

    @property
    def harmonic_amplitudes(self):
        """abs(c_k), shape (H + 1, n_points): row k is harmonic k (row 0 the mean)."""
        return np.abs(self.coefficients)

    def response(self, t, index=0):
        """u(t) of the solution at amplitude number ``index`` (t in s)."""
        index = check_int("index", index, -self.amplitude.size, self.amplitude.size - 1)
        t = check_array("t", t)
        k = np.arange(self.n_harmonics + 1)
        w = self.frequency[index]
        return np.cos(np.multiply.outer(t, k * w)) @ self.coefficients[:, index]

    def plot(self, ax=None, label=None, **kwargs):
        """Backbone: frequency (x) against release amplitude (y)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = ax.plot(self.frequency, self.amplitude,
                        label=label or f"harmonic balance, H = {self.n_harmonics}", **kwargs)
        ax.set_xlabel("frequency ω (rad/s)")
        ax.set_ylabel("amplitude a = u(0)")
        return lines


@lru_cache(maxsize=16)
def _cos_basis(H, N):
    theta = 2.0 * np.pi * np.arange(N) / N
    C = np.cos(np.outer(np.arange(H + 1), theta))           # (H + 1, N)
    P = C * (2.0 / N)
    P[0] *= 0.5                                             # projection onto c_0
    C.flags.writeable = False
    P.flags.writeable = False
    return C, P


def _free_hb_point(a, guess, H, N, w0, a2, a3, tol, max_iter):
    """Newton on [c_0..c_H, omega] for one release amplitude; returns (y, residual, why):
    ``why`` is "converged" or why the iteration stopped (see FreeHarmonicBalance)."""
    C, P = _cos_basis(H, N)
    k2 = np.arange(H + 1, dtype=float) ** 2
    y = guess.copy()
    scale = w0**2 * max(abs(a), 1e-300)
    w_start = max(float(guess[-1]), w0)
    res, best = np.inf, []
    for it in range(max_iter):
        c, w = y[:-1], y[-1]
        u = c @ C
        f = w0**2 * u + a2 * u * u + a3 * u * u * u
        df = w0**2 + 2 * a2 * u + 3 * a3 * u * u
        R = np.empty(H + 2)
        R[:-1] = -w**2 * k2 * c + P @ f
        R[-1] = (c.sum() - a) * w0**2
        res = np.max(np.abs(R)) / scale
        if res <= tol:
            return y, res, "converged"
        best.append(res)
        # stagnation: the best residual of the last 6 steps not 10 % below the one before
        if it >= 8 and min(best[-6:]) > 0.9 * min(best[:-6]):
            return y, res, "stagnated"
        J = np.empty((H + 2, H + 2))
        J[:-1, :-1] = (P * df) @ C.T
        J[:-1, :-1][np.diag_indices(H + 1)] -= w**2 * k2
        J[:-1, -1] = -2 * w * k2 * c
        J[-1, :-1] = w0**2
        J[-1, -1] = 0.0
        try:
            step = np.linalg.solve(J, -R)
        except np.linalg.LinAlgError:
            return y, res, "singular"
        y = y + step
        if not np.all(np.isfinite(y)):
            return y, np.inf, "non_finite"
        if y[-1] <= 1e-3 * w_start:              # omega -> 0: the period diverges
            return y, np.inf, "period_diverged"
        if y[-1] >= 1e3 * w_start:               # omega -> infinity: the period collapses
            return y, np.inf, "period_collapsed"
        if np.max(np.abs(y[:-1])) > 1e4 * abs(a):
            return y, np.inf, "runaway"
    return y, res, "converged" if res <= tol else "max_iter"


#: Readable reasons of the per-amplitude statuses of free_harmonic_balance.
_FREE_HB_REASONS = {
    "stagnated": "the residual stopped decreasing",
    "singular": "a singular Jacobian",
    "non_finite": "a non-finite iterate",
    "period_diverged": "the frequency fell towards 0 (a separatrix: the period diverges)",
    "period_collapsed": "the frequency ran away to infinity (the period collapsed)",
    "runaway": "the coefficients grew without bound",
    "max_iter": "no convergence within max_iter steps",
}


def free_harmonic_balance(amplitude, alpha3, alpha2=0.0, omega0=1.0, n_harmonics=15, *,
                          n_time=None, tol=1e-12, max_iter=50):
    r"""Free oscillation by multi-harmonic balance: frequency and Fourier coefficients.

    For :math:`\ddot u + \omega_0^2u + \alpha_2u^2 + \alpha_3u^3 = 0` released from rest
    at u(0) = a the periodic orbit is even in time, so

    .. math:: u(t) = \sum_{k=0}^{H} c_k\cos k\omega t,

    and the Galerkin residual of :math:`-\omega^2\ddot u/\omega^2 + f(u)`, projected on
    :math:`1, \cos\omega t, \dots, \cos H\omega t`, gives H + 1 equations for the H + 2
    unknowns :math:`c_0, \dots, c_H, \omega`; the release condition
    :math:`\sum_k c_k = a` closes them.  The nonlinear force is sampled on N equally spaced
    times of the period and projected back (alternating frequency-time, exact for the cubic
    when N > 4H), and the equations are solved by Newton's method with the analytic
    Jacobian, continuing along the amplitude grid in the given order.  ``n_harmonics=1``
    is the one-term balance: for alpha2 = 0, :math:`\omega^2 = \omega_0^2 + \tfrac34\alpha_3a^2`.

    Parameters
    ----------
    amplitude : float or array_like, shape (n_points,)
        Release displacements a (nonzero; negative: released on the negative side), in the
        unit of u.  Consecutive values should be close (each solve starts from the last).
    alpha3 : float
        Cubic stiffness per unit mass (rad^2/s^2 per unit of u squared); > 0 hardening.
    alpha2 : float
        Quadratic stiffness per unit mass (rad^2/s^2 per unit of u).
    omega0 : float
        Linear natural frequency in rad/s, > 0.
    n_harmonics : int
        H >= 1, the highest harmonic kept.
    n_time : int, optional
        Time samples per period, > 4H (alias-free for the cubic); default max(64, 8(H + 1)).
    tol : float
        Convergence: max residual <= tol omega0^2 abs(a), in (0, 1).
    max_iter : int
        Newton iterations per amplitude, >= 1.

    Returns
    -------
    FreeHarmonicBalance
        Non-convergence (an orbit near or beyond a separatrix) is reported by
        ``success=False`` and NaN frequencies, not raised.

    Raises
    ------
    ValueError
        For omega0 <= 0, a non-finite coefficient, an empty or non-finite amplitude grid or
        a zero amplitude, n_harmonics < 1, n_time <= 4H, tol outside (0, 1).

    Examples
    --------
    >>> hb = free_harmonic_balance(1.0, alpha3=1.0, n_harmonics=1)
    >>> round(float(hb.frequency[0]), 6)          # sqrt(1 + 3/4)
    1.322876
    >>> hb = free_harmonic_balance(1.0, alpha3=1.0, n_harmonics=15)
    >>> round(float(hb.frequency[0]), 9)          # the elliptic value pi sqrt(2) / (2 K(1/4))
    1.317776065
    """
    w0, a2, a3 = _coefficients(omega0, alpha2, alpha3)
    a = _amplitudes(amplitude)
    H = check_harmonics(n_harmonics)
    N = max(64, 8 * (H + 1)) if n_time is None else check_int("n_time", n_time, 4 * H + 1,
                                                               64 * MAX_HARMONICS)
    tol = check_real("tol", tol, 0.0, 1.0, low_open=True, high_open=True)
    max_iter = check_iterations(max_iter)
    coef = np.full((H + 1, a.size), np.nan)
    freq = np.full(a.size, np.nan)
    resid = np.full(a.size, np.nan)
    point_status = []
    y_prev = None
    for i, ai in enumerate(a):
        if y_prev is None or np.sign(y_prev[1]) != np.sign(ai):
            g = np.zeros(H + 2)
            g[0] = -a2 * ai**2 / (2 * w0**2)
            g[1] = ai - g[0]
            w2 = w0**2 + 0.75 * a3 * ai**2 - 5 * a2**2 * ai**2 / (6 * w0**2)
            g[-1] = np.sqrt(max(w2, 0.05 * w0**2))
        else:
            g = y_prev.copy()
            g[:-1] *= ai / a[i - 1]
        y, r, why = _free_hb_point(ai, g, H, N, w0, a2, a3, tol, max_iter)
        resid[i] = r
        point_status.append(why)
        if why == "converged":
            coef[:, i], freq[i] = y[:-1], y[-1]
            y_prev = y
        else:
            y_prev = None
    bad = int(np.sum(~np.isfinite(freq)))
    status = "completed" if bad == 0 else "not_converged"
    msg = ""
    if bad:
        counts = {w: point_status.count(w) for w in _FREE_HB_REASONS if w in point_status}
        why = "; ".join(f"{_FREE_HB_REASONS[w]} at {n}" for w, n in counts.items())
        msg = (f"the balance did not converge at {bad} of {a.size} amplitudes ({why}); "
               "their frequency is NaN (see point_status).")
    return FreeHarmonicBalance(amplitude=a, frequency=freq, coefficients=coef, residual=resid,
                               n_harmonics=H, params=dict(omega0=w0, alpha2=a2, alpha3=a3),
                               success=bad == 0, status=status, message=msg,
                               point_status=tuple(point_status))


# ---------------------------------------------------------------------------------------
# the perturbation methods, numerically
# ---------------------------------------------------------------------------------------
@lru_cache(maxsize=8)
def _perturbation(kind, order, quadratic):
    """Numeric omega(a) of LP/MS (symbols omega0, alpha2, alpha3) and MS's u(0) relation."""
    import sympy as sp
    from . import perturbation as P
    w0 = sp.Symbol("omega0", positive=True)
    al2, al3 = sp.Symbol("alpha2", real=True), sp.Symbol("alpha3", real=True)
    if quadratic:
        osc = P.Oscillator.quadratic_cubic(w0, al2, al3, scaling="amplitude")
    else:
        osc = P.Oscillator.quadratic_cubic(w0, 0, al3, scaling="equation")
    if kind == "LP":
        res = P.lindstedt_poincare(osc, order)
        freq, peak = res.frequency, P.a
    else:
        res = P.multiple_scales(osc, order=order)
        freq = res.frequency
        peak = sum(P.eps**k * c.subs({P.t: 0, P.beta: 0}) for k, c in enumerate(res.corrections[:order]))
    args = (P.a, w0, al2, al3)
    freq = freq.subs(P.eps, 1)
    peak = sp.expand(peak.subs(P.eps, 1))
    return (sp.lambdify(args, freq, "numpy"), sp.lambdify(args, peak, "numpy"),
            sp.lambdify(args, sp.diff(peak, P.a), "numpy"))


def _perturbation_frequency(kind, order, a, w0, a2, a3):
    quadratic = a2 != 0.0
    freq, peak, dpeak = _perturbation(kind, order, quadratic)
    bc = lambda fn, x: np.broadcast_to(np.asarray(fn(x, w0, a2, a3), dtype=float), a.shape)
    if kind == "LP":
        return bc(freq, a)
    A = a.copy()                       # MS: invert u(0) = A + u_1(A, 0) for the first harmonic
    for _ in range(60):
        step = (bc(peak, A) - a) / bc(dpeak, A)
        A = A - step
        if np.all(np.abs(step) <= 1e-15 * np.abs(a)):
            break
    return bc(freq, A)


# ---------------------------------------------------------------------------------------
# the comparison
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class BackboneComparison(Result):
    r"""Frequency against release amplitude by several methods, with their errors.

    Result of :func:`compare_backbones`.

    Attributes
    ----------
    amplitude : ndarray, shape (n_points,)
        Release displacements a = u(0).
    methods : tuple of str
        Method names (keys of :data:`BACKBONE_METHODS`), ``"exact"`` first.
    frequency : ndarray, shape (n_methods, n_points)
        omega(a) in rad/s of each method (row order of ``methods``); NaN where a method
        failed (a harmonic balance that did not converge, a simulation that escaped).
    params : dict
        ``omega0``, ``alpha2``, ``alpha3``.
    simulation_status : tuple of str
        ``Oscillation.status`` of each simulated amplitude (empty without simulation).
    hb : FreeHarmonicBalance or None
        The multi-harmonic solution (coefficients, mean), when computed.
    """

    amplitude: np.ndarray
    methods: tuple
    frequency: np.ndarray
    params: dict = field(hash=False)
    simulation_status: tuple = ()
    hb: object = None

    @property
    def success(self):
        return bool(np.all(np.isfinite(self.frequency)))

    @property
    def status(self):
        return "completed" if self.success else "incomplete"

    @property
    def message(self):
        if self.success:
            return ""
        bad = [m for m, row in zip(self.methods, self.frequency) if not np.all(np.isfinite(row))]
        return f"no frequency at some amplitudes for {bad} (see simulation_status, hb)."

    def _repr_body(self):
        p = self.params
        return (f"alpha2={p['alpha2']:g}, alpha3={p['alpha3']:g}, omega0={p['omega0']:g}; "
                f"{len(self.methods)} methods on {self.amplitude.size} amplitudes")

    def _row(self, method):
        if method not in self.methods:
            raise ValueError(f"`method` = {method!r} is not in this comparison; it has "
                             f"{self.methods}.")
        return self.methods.index(method)

    @property
    def exact(self):
        """The exact frequency, shape (n_points,)."""
        return self.frequency[self._row("exact")]

    def frequency_of(self, method):
        """omega(a) of ``method``, shape (n_points,)."""
        return self.frequency[self._row(method)]

    def error(self, method):
        """Relative error (omega_method - omega_exact) / omega_exact, shape (n_points,)."""
        return (self.frequency_of(method) - self.exact) / self.exact

    @property
    def errors(self):
        """Relative errors of every method, shape (n_methods, n_points) (exact: zeros)."""
        return (self.frequency - self.exact) / self.exact

    def max_error(self, method, a_max=None):
        """Largest abs(relative error) of ``method`` (over abs(a) <= ``a_max`` if given)."""
        err = np.abs(self.error(method))
        if a_max is not None:
            a_max = check_real("a_max", a_max, 0.0, low_open=True)
            err = err[np.abs(self.amplitude) <= a_max]
            if err.size == 0:
                raise ValueError(f"`a_max` = {a_max:g} is below every amplitude of the grid.")
        return float(np.max(err))

    def error_exponent(self, method, a_max=None):
        """Slope p of log abs(error) against log abs(a): error ~ a^p at small amplitude.

        Least squares over the amplitudes abs(a) <= ``a_max`` (all when omitted) where the
        error is finite and nonzero (at least two are needed).
        """
        err = np.abs(self.error(method))
        a = np.abs(self.amplitude)
        keep = np.isfinite(err) & (err > 0)
        if a_max is not None:
            keep &= a <= check_real("a_max", a_max, 0.0, low_open=True)
        if np.count_nonzero(keep) < 2:
            raise ValueError(f"`a_max`: fewer than two amplitudes with a nonzero error of "
                             f"{method!r} to fit an exponent.")
        return float(np.polyfit(np.log(a[keep]), np.log(err[keep]), 1)[0])

    def plot(self, ax=None, methods=None, normalise=True, label_prefix=""):
        """Backbones: frequency (x, omega/omega0 when ``normalise``) against amplitude (y)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        w0 = self.params["omega0"] if normalise else 1.0
        lines = []
        for m in methods or self.methods:
            lines += ax.plot(self.frequency_of(m) / w0, self.amplitude,
                             label=label_prefix + BACKBONE_METHODS[m], **_STYLE[m])
        ax.set_xlabel("ω/ω0" if normalise else "frequency ω (rad/s)")
        ax.set_ylabel("amplitude a = u(0)")
        return lines

    def plot_errors(self, ax=None, methods=None, label_prefix="", **kwargs):
        """abs(relative error) of each method against abs(a), log-log."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = []
        for m in methods or [m for m in self.methods if m != "exact"]:
            err = np.abs(self.error(m))
            err = np.where(err > 0, err, np.nan)
            style = dict(_STYLE[m])
            style.update(kwargs)
            lines += ax.plot(np.abs(self.amplitude), err, label=label_prefix + BACKBONE_METHODS[m],
                             **style)
        from matplotlib.ticker import NullFormatter
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())    # a narrow range labels its minor ticks
        ax.set_xlabel("amplitude |a|")
        ax.set_ylabel("|ω − ω_exact| / ω_exact")
        return lines


def _exact_frequency(a, w0, a2, a3):
    if a2 == 0.0:
        from .conservative import duffing_free_frequency
        return np.asarray(duffing_free_frequency(a, a3, w0), dtype=float)
    esc = well_escape(a3, a2, w0)
    for ai in a:
        lim = esc.max_amplitude[0] if ai < 0 else esc.max_amplitude[1]
        if not abs(ai) < abs(lim):
            raise ValueError(f"`amplitude` = {ai:g} is outside the allowed range: released "
                             f"{'below' if ai < 0 else 'above'} the centre, the orbit stays "
                             f"in the well only for abs(a) < {abs(lim):g} (it reaches the "
                             f"barrier at energy {esc.barrier:g}).")
    span = 4.0 * max(np.max(np.abs(a)), w0**2 / max(abs(a2), abs(a3), 1e-12) ** 0.5)
    osc = esc.oscillator
    T = osc.period(a, x_range=(-span, span), n_nodes=256)
    return 2 * np.pi / np.asarray(T, dtype=float)


def compare_backbones(amplitude, alpha3, alpha2=0.0, omega0=1.0, methods=None, *,
                      n_harmonics=21, simulate=True, rtol=1e-10):
    r"""Frequency of the free oscillation by every method, on one amplitude grid.

    For :math:`\ddot u + \omega_0^2u + \alpha_2u^2 + \alpha_3u^3 = 0`, u(0) = a,
    u'(0) = 0, the methods (keys of :data:`BACKBONE_METHODS`) are

    * ``"exact"``: :math:`\omega = \pi\sqrt{\omega_0^2 + \alpha_3a^2}/(2K(m))`,
      :math:`m = \alpha_3a^2/(2(\omega_0^2 + \alpha_3a^2))` for alpha2 = 0
      (:func:`~nvlib.conservative.duffing_free_frequency`); otherwise
      :math:`2\pi/T` with T by Gauss--Legendre quadrature of the energy integral over the
      asymmetric well (:meth:`~nvlib.conservative.ConservativeSDOF.period`);
    * ``"LP1"`` ... ``"LP4"``: :func:`nvlib.perturbation.lindstedt_poincare` at that
      order in epsilon; for alpha2 = 0 in the ordering :math:`\varepsilon\alpha_3u^3`
      (LP1 :math:`\omega_0 + \tfrac38\alpha_3a^2/\omega_0`, LP2 adds
      :math:`-\tfrac{21}{256}\alpha_3^2a^4/\omega_0^3`), otherwise in the ordering
      :math:`\varepsilon\alpha_2u^2 + \varepsilon^2\alpha_3u^3`, where order k adds the
      :math:`a^k` term (LP2: :math:`\omega_0 + (9\alpha_3\omega_0^2 -
      10\alpha_2^2)a^2/(24\omega_0^3)`; LP1 is then just omega0);
    * ``"MS1"``, ``"MS2"``: the multiple-scales frequency of the first-harmonic amplitude
      A, with u(0) = A + u_1(A, 0) inverted exactly for A (so MS2 and LP2 agree to the
      order kept and differ beyond; with alpha2 != 0 the inversion also yields LP3's
      a^3 term);
    * ``"HB1"``, ``"HB2"`` and ``"HB"``: :func:`free_harmonic_balance` with 1, 2 and
      ``n_harmonics`` harmonics (and the mean); with alpha2 != 0 the one-term balance
      misses the second harmonic's share of the a^2 frequency correction
      (:math:`-\alpha_2^2/(2\omega_0^3)` instead of :math:`-5\alpha_2^2/(12\omega_0^3)`),
      so its error grows like a^2, and HB2 is the first to get it right;
    * ``"simulation"``: :func:`nvlib.measure_oscillation` over 2.5 exact periods (the mean
      spacing of the maxima), rtol = ``rtol``.

    Parameters
    ----------
    amplitude : array_like, shape (n_points,)
        Release displacements a, nonzero, inside the well (for a softening spring
        abs(a) < omega0/sqrt(-alpha3); see :func:`well_escape` with alpha2 != 0).
    alpha3, alpha2 : float
        Cubic and quadratic stiffness per unit mass.
    omega0 : float
        Linear natural frequency in rad/s, > 0.
    methods : sequence of str, optional
        Default: exact, LP1, LP2, MS1, MS2, HB1, HB, simulation (alpha2 = 0) or exact, LP2,
        LP3, MS2, HB1, HB, simulation (alpha2 != 0).  Each symbolic derivation costs about
        a second of sympy the first time (LP4 with alpha2 != 0 about four), then is cached.
    n_harmonics : int
        Harmonics of ``"HB"``, >= 1.
    simulate : bool
        False drops ``"simulation"`` from the default methods.
    rtol : float
        Relative tolerance of the simulation.

    Returns
    -------
    BackboneComparison

    Raises
    ------
    ValueError
        For omega0 <= 0, non-finite coefficients, an empty, non-finite or zero amplitude, an
        amplitude outside the well (exact period undefined), an unknown method.

    Examples
    --------
    >>> cmp = compare_backbones([0.01, 0.02], alpha3=1.0, methods=("exact", "LP1", "HB"))
    >>> bool(cmp.max_error("HB") < 1e-12), round(cmp.error_exponent("LP1"), 2)
    (True, 4.0)
    """
    w0, a2, a3 = _coefficients(omega0, alpha2, alpha3)
    a = _amplitudes(amplitude)
    if a.ndim != 1:
        a = a.ravel()
    quadratic = a2 != 0.0
    if methods is None:
        methods = (("exact", "LP2", "LP3", "MS2", "HB1", "HB") if quadratic else
                   ("exact", "LP1", "LP2", "MS1", "MS2", "HB1", "HB"))
        methods += ("simulation",) if simulate else ()
    methods = tuple(methods)
    allowed = set(BACKBONE_METHODS)
    for m in methods:
        if m not in allowed:
            raise ValueError(f"`methods`: unknown method {m!r}; allowed here "
                             f"{sorted(allowed)}.")
    if "exact" not in methods:
        methods = ("exact",) + methods
    elif methods[0] != "exact":
        methods = ("exact",) + tuple(m for m in methods if m != "exact")
    n_harmonics = check_harmonics(n_harmonics)
    rtol = check_real("rtol", rtol, 0.0, 1.0, low_open=True, high_open=True)
    exact = _exact_frequency(a, w0, a2, a3)
    rows, sim_status, hb = [], (), None
    for m in methods:
        if m == "exact":
            rows.append(exact)
        elif m[:2] in ("LP", "MS"):
            rows.append(_perturbation_frequency(m[:2], int(m[2]), a, w0, a2, a3))
        elif m in ("HB1", "HB2"):
            rows.append(free_harmonic_balance(a, a3, a2, w0, int(m[2])).frequency)
        elif m == "HB":
            hb = free_harmonic_balance(a, a3, a2, w0, n_harmonics)
            rows.append(hb.frequency)
        else:
            w, sim_status = _simulated_frequency(a, exact, w0, a2, a3, rtol)
            rows.append(w)
    return BackboneComparison(amplitude=a, methods=methods, frequency=np.vstack(rows),
                              params=dict(omega0=w0, alpha2=a2, alpha3=a3),
                              simulation_status=sim_status, hb=hb)


def _simulated_frequency(a, exact, w0, a2, a3, rtol):
    from .models import QuadraticCubicOscillator
    from .simulate import measure_oscillation
    system = QuadraticCubicOscillator(omega0=w0, eps=1.0, alpha2=a2, alpha3=a3)
    out, status = np.full(a.size, np.nan), []
    for i, (ai, wi) in enumerate(zip(a, exact)):
        osc = measure_oscillation(system, [ai, 0.0], 2.5 * 2 * np.pi / wi, rtol=rtol,
                                  atol=1e-13 * abs(ai), n_points=2)
        status.append(osc.status)
        if osc.success:
            out[i] = osc.frequency
    return out, tuple(status)


# ---------------------------------------------------------------------------------------
# the well: barriers, escape, drift
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class WellEscape(Result):
    r"""The potential well of :math:`\ddot u + \omega_0^2u + \alpha_2u^2 + \alpha_3u^3 = 0`.

    Result of :func:`well_escape`.  Potential per unit mass
    :math:`F(u) = \omega_0^2u^2/2 + \alpha_2u^3/3 + \alpha_3u^4/4`.

    Attributes
    ----------
    saddles : tuple of float
        Positions of the potential maxima that bound the well around u = 0 (the nearest on
        each side; none on a side where F keeps rising), ascending.
    barrier : float
        The lower barrier energy min F(saddle) (inf when the well is closed on both sides
        by rising potential): the separatrix energy.
    max_amplitude : (float, float)
        The release amplitudes (negative side, positive side) whose energy equals the
        barrier: released from rest with a between them the motion stays in the well;
        beyond, it escapes over the lower barrier (-inf / inf where there is none).
    params : dict
    oscillator : ConservativeSDOF
        The same oscillator, for its ``period``, ``energy`` and ``plot_portrait``.
    """

    saddles: tuple
    barrier: float
    max_amplitude: tuple
    params: dict = field(hash=False)
    oscillator: object = field(hash=False, default=None)

    def _repr_body(self):
        return (f"saddles={tuple(round(s, 6) for s in self.saddles)}, "
                f"barrier={self.barrier:.6g}, bounded for a in "
                f"({self.max_amplitude[0]:.6g}, {self.max_amplitude[1]:.6g})")

    def potential(self, u):
        """F(u) per unit mass."""
        p = self.params
        u = np.asarray(u, dtype=float)
        return 0.5 * p["omega0"] ** 2 * u**2 + p["alpha2"] * u**3 / 3 + p["alpha3"] * u**4 / 4

    def plot(self, ax=None, u_range=None, amplitude=None):
        """The potential F(u), the barrier level and the saddles; with ``amplitude`` the
        energy level of that release.  ``u_range`` defaults to 1.3 times the bounded range
        (or (-2, 2) for a closed well)."""
        from .plotting import get_ax
        ax = get_ax(ax)
        if u_range is None:
            lo, hi = self.max_amplitude
            u_range = ((1.3 * lo if np.isfinite(lo) else -2.0), (1.3 * hi if np.isfinite(hi) else 2.0))
        lo, hi = check_array("u_range", u_range, shape=(2,))
        u = np.linspace(lo, hi, 401)
        artists = ax.plot(u, self.potential(u), color="k", label="F(u)")
        if np.isfinite(self.barrier):
            artists.append(ax.axhline(self.barrier, color="tab:red", lw=0.8, ls=":",
                                      label="barrier"))
            artists += ax.plot(self.saddles, [self.potential(s) for s in self.saddles], "x",
                               color="tab:red", ms=8, mew=2)
        if amplitude is not None:
            h = float(self.potential(check_real("amplitude", amplitude)))
            artists.append(ax.axhline(h, color="tab:blue", lw=1.0, label="release energy"))
        ax.set_xlabel("u")
        ax.set_ylabel("potential F(u)")
        return artists

    def is_bounded(self, amplitude):
        """True where a release from rest at ``amplitude`` stays in the well."""
        a = check_array("amplitude", amplitude)
        return (a > self.max_amplitude[0]) & (a < self.max_amplitude[1])

    def drift(self, amplitude):
        r"""Small-amplitude mean and second harmonic of the oscillation.

        First order in alpha2 (Lindstedt--Poincaré / multiple scales):
        :math:`u \approx -\alpha_2a^2/(2\omega_0^2) + a\cos\omega t +
        \alpha_2a^2/(6\omega_0^2)\cos 2\omega t`, so the mean is
        :math:`-\alpha_2a^2/(2\omega_0^2)` and the second-harmonic amplitude
        :math:`\lvert\alpha_2\rvert a^2/(6\omega_0^2)`.

        Returns
        -------
        mean, second_harmonic : ndarray (float for a scalar)
        """
        a = check_array("amplitude", amplitude)
        w0, a2 = self.params["omega0"], self.params["alpha2"]
        mean = -a2 * a**2 / (2 * w0**2)
        h2 = abs(a2) * a**2 / (6 * w0**2)
        if np.ndim(amplitude) == 0:
            return float(mean), float(h2)
        return mean, h2

    def period_near_separatrix(self, amplitude):
        r"""Leading logarithmic period as the release amplitude approaches the barrier.

        Only for the symmetric softening Duffing oscillator (alpha2 = 0, alpha3 < 0):
        with :math:`\delta = 1 - \lvert a\rvert/a_s`, :math:`a_s = \omega_0/\sqrt{-\alpha_3}`,

        .. math:: T \simeq \frac{2\sqrt2}{\omega_0}\ln\frac{4}{\delta} + O(\delta),

        from K(m) ~ ln(4/k') of the exact period; 2 sqrt(2)/omega0 = 4/lambda with
        lambda = sqrt(2) omega0 the saddle's unstable eigenvalue (two slow passes of
        ln(1/delta)/lambda per period, a half each side).
        """
        p = self.params
        if p["alpha2"] != 0.0 or not p["alpha3"] < 0.0:
            raise ValueError("`alpha3`: period_near_separatrix needs the softening Duffing "
                             "oscillator (alpha2 = 0, alpha3 < 0).")
        a = check_array("amplitude", amplitude)
        a_s = self.max_amplitude[1]
        if np.any(np.abs(a) >= a_s) or np.any(a == 0):
            raise ValueError(f"`amplitude` must satisfy 0 < abs(a) < a_s = {a_s:g}.")
        T = 2 * np.sqrt(2) / p["omega0"] * np.log(4.0 / (1.0 - np.abs(a) / a_s))
        return float(T) if np.ndim(amplitude) == 0 else T


def well_escape(alpha3, alpha2=0.0, omega0=1.0):
    r"""Barriers of the well around u = 0 and the largest bounded release amplitudes.

    The potential :math:`F(u) = \omega_0^2u^2/2 + \alpha_2u^3/3 + \alpha_3u^4/4` has its
    stationary points at u = 0 and at the roots of :math:`\omega_0^2 + \alpha_2u +
    \alpha_3u^2 = 0`.  For the softening Duffing oscillator (alpha2 = 0, alpha3 < 0) the
    saddles are :math:`\pm\omega_0/\sqrt{-\alpha_3}` at the separatrix energy
    :math:`\omega_0^4/(-4\alpha_3)`, reached by a release at the saddle itself.  With
    alpha2 != 0 the barriers differ; a release on either side escapes once its energy
    F(a) exceeds the *lower* one.

    Parameters
    ----------
    alpha3, alpha2 : float
        Cubic and quadratic stiffness per unit mass.
    omega0 : float
        Linear natural frequency in rad/s, > 0.

    Returns
    -------
    WellEscape

    Raises
    ------
    ValueError
        For omega0 <= 0 or a non-finite coefficient.

    Examples
    --------
    >>> esc = well_escape(-1.0)
    >>> esc.saddles, esc.barrier, esc.max_amplitude
    ((-1.0, 1.0), 0.25, (-1.0, 1.0))
    >>> round(well_escape(0.0, alpha2=1.0).barrier, 6)     # one saddle, u = -1: 1/2 - 1/3
    0.166667
    """
    from scipy.optimize import brentq
    from .conservative import ConservativeSDOF
    w0, a2, a3 = _coefficients(omega0, alpha2, alpha3)
    if a3 != 0.0:
        roots = np.roots([a3, a2, w0**2])
    elif a2 != 0.0:
        roots = np.array([-w0**2 / a2])
    else:
        roots = np.array([])
    roots = np.sort(roots[np.abs(roots.imag) < 1e-12 * max(1.0, np.max(np.abs(roots), initial=1))].real)
    F = lambda u: 0.5 * w0**2 * u**2 + a2 * u**3 / 3 + a3 * u**4 / 4
    neg = [r for r in roots if r < 0]
    pos = [r for r in roots if r > 0]
    saddles = tuple(float(s) for s in ([max(neg)] if neg else []) + ([min(pos)] if pos else []))
    barrier = min((F(s) for s in saddles), default=np.inf)
    lim = []
    for side, s in ((-1, max(neg) if neg else None), (1, min(pos) if pos else None)):
        if not np.isfinite(barrier):
            lim.append(side * np.inf)
            continue
        if s is not None and abs(F(s) - barrier) <= 1e-14 * max(1.0, abs(barrier)):
            lim.append(float(s))
            continue
        # the potential rises past the barrier on this side before any saddle
        hi = s if s is not None else side
        while s is None and F(hi) < barrier:
            hi *= 2.0
        lim.append(float(brentq(lambda u: F(u) - barrier, 0.0 if side > 0 else hi,
                                hi if side > 0 else 0.0, xtol=1e-15, rtol=1e-15)))
    osc = ConservativeSDOF.polynomial([0.0, w0**2, a2, a3])
    return WellEscape(saddles=saddles, barrier=float(barrier), max_amplitude=tuple(lim),
                      params=dict(omega0=w0, alpha2=a2, alpha3=a3), oscillator=osc)


# ---------------------------------------------------------------------------------------
# the simulated record: mean and harmonics
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class FreeOscillationHarmonics(Result):
    r"""Mean and harmonic amplitudes of simulated free oscillations.

    Result of :func:`free_oscillation_harmonics`.

    Attributes
    ----------
    amplitude : ndarray, shape (n_points,)
        Release displacements a.
    frequency : ndarray, shape (n_points,)
        The exact frequency omega(a) whose period the record spans (rad/s).
    mean : ndarray, shape (n_points,)
        Time average of u over the whole number of periods recorded.
    harmonics : ndarray, shape (n_harmonics + 1, n_points)
        Amplitude of harmonic k (row k; row 0 is abs(mean)) from
        :func:`nvlib.amplitude_spectrum` of the record, read at k omega.
    moments : ndarray, shape (3, n_points)
        Time averages of u, u^2, u^3 (the averaged equation of motion
        omega0^2 <u> + alpha2 <u^2> + alpha3 <u^3> = 0 holds for every periodic orbit).
    params : dict
    status : tuple of str
        The simulation's status at each amplitude.
    """

    amplitude: np.ndarray
    frequency: np.ndarray
    mean: np.ndarray
    harmonics: np.ndarray
    moments: np.ndarray
    params: dict = field(hash=False)
    statuses: tuple = ()

    @property
    def success(self):
        return all(s == "completed" for s in self.statuses)

    @property
    def status(self):
        return "completed" if self.success else "failed"

    def _repr_body(self):
        return f"{self.amplitude.size} amplitudes, {self.harmonics.shape[0] - 1} harmonics"

    def averaged_equation(self):
        """omega0^2 <u> + alpha2 <u^2> + alpha3 <u^3> at each amplitude (zero for a
        periodic orbit, since <u''> = 0 over a period)."""
        p = self.params
        return p["omega0"] ** 2 * self.moments[0] + p["alpha2"] * self.moments[1] \
            + p["alpha3"] * self.moments[2]

    def plot(self, ax=None, harmonics=(0, 2), **kwargs):
        """Mean (k = 0, as abs) and the chosen harmonic amplitudes against a."""
        from .plotting import get_ax
        ax = get_ax(ax)
        lines = []
        for k in harmonics:
            lines += ax.plot(self.amplitude, self.harmonics[k], "o",
                             label="|mean|" if k == 0 else f"harmonic {k}", **kwargs)
        ax.set_xlabel("release amplitude a")
        ax.set_ylabel("amplitude")
        return lines


def free_oscillation_harmonics(amplitude, alpha3, alpha2=0.0, omega0=1.0, *, n_periods=8,
                               steps_per_period=64, n_harmonics=4, rtol=1e-11):
    r"""Simulate free oscillations and measure their mean and harmonics.

    The oscillator :math:`\ddot u + \omega_0^2u + \alpha_2u^2 + \alpha_3u^3 = 0` is
    released from rest at each amplitude and integrated by :func:`nvlib.simulate` over
    ``n_periods`` exact periods (:func:`compare_backbones`' exact frequency), sampled
    ``steps_per_period`` times a period.  Over a whole number of periods the spectrum
    (:func:`nvlib.amplitude_spectrum`, no window, no detrending) has its lines exactly on
    bins: the mean is its k = 0 entry and harmonic k is read at k omega.

    Parameters
    ----------
    amplitude : array_like, shape (n_points,)
        Release displacements a inside the well (nonzero).
    alpha3, alpha2 : float
    omega0 : float
        rad/s, > 0.
    n_periods : int
        Periods recorded, >= 1.
    steps_per_period : int
        Samples per period, >= 4 and > 2 n_harmonics.
    n_harmonics : int
        Harmonics reported, >= 1.
    rtol : float
        Relative tolerance of the integration.

    Returns
    -------
    FreeOscillationHarmonics

    Raises
    ------
    ValueError
        As :func:`compare_backbones` for the oscillator and amplitudes; for a bad
        ``n_periods``, ``steps_per_period`` or ``n_harmonics``.

    Examples
    --------
    >>> rec = free_oscillation_harmonics([0.1], alpha3=0.0, alpha2=1.0)
    >>> bool(abs(rec.mean[0] + 0.1**2 / 2) < 5e-4)          # -alpha2 a^2 / (2 omega0^2), to O(a^3)
    True
    """
    from ._validation import check_steps_per_period
    from .models import QuadraticCubicOscillator
    from .simulate import simulate
    from .spectra import amplitude_spectrum
    w0, a2, a3 = _coefficients(omega0, alpha2, alpha3)
    a = _amplitudes(amplitude).ravel()
    n_periods = check_int("n_periods", n_periods, 1)
    n_harmonics = check_harmonics(n_harmonics)
    spp = check_steps_per_period(steps_per_period)
    check_work(n_periods * spp * a.size, ("n_periods", "steps_per_period"))
    if spp <= 2 * n_harmonics:
        raise ValueError(f"`steps_per_period` = {spp} must exceed 2 n_harmonics = "
                         f"{2 * n_harmonics} (Nyquist): lower `n_harmonics` or raise `steps_per_period`.")
    exact = _exact_frequency(a, w0, a2, a3)
    system = QuadraticCubicOscillator(omega0=w0, eps=1.0, alpha2=a2, alpha3=a3)
    H = np.full((n_harmonics + 1, a.size), np.nan)
    mean = np.full(a.size, np.nan)
    moments = np.full((3, a.size), np.nan)
    statuses = []
    for i, (ai, wi) in enumerate(zip(a, exact)):
        T = 2 * np.pi / wi
        n = n_periods * spp
        t = np.arange(n) * (T / spp)
        traj = simulate(system, [ai, 0.0], n_periods * T, t_eval=t, rtol=rtol,
                        atol=1e-13 * abs(ai))
        statuses.append(traj.status)
        if not traj.success:
            continue
        u = traj.x[0]
        spec = amplitude_spectrum(traj.t, u, detrend=None)
        mean[i] = u.mean()
        moments[:, i] = u.mean(), (u * u).mean(), (u * u * u).mean()
        H[:, i] = [spec.amplitude_at(k * wi) for k in range(n_harmonics + 1)]
    return FreeOscillationHarmonics(amplitude=a, frequency=np.asarray(exact, dtype=float),
                                    mean=mean, harmonics=H, moments=moments,
                                    params=dict(omega0=w0, alpha2=a2, alpha3=a3),
                                    statuses=tuple(statuses))
