r"""Identifying the damping law of a free-decay record (lecture 33 · 6.3).

A lightly damped oscillator x'' + D(x') + omega^2 x = 0 released at amplitude a0 decays
with an envelope a(t) whose shape tells the damping law (first-order averaging, lecture 17):

==========================  =========================  ==================================
law, D(x') per mass         envelope a(t)              linear in t
==========================  =========================  ==================================
viscous, c x'               a0 exp(-c t / 2)           ln a, slope -c/2
quadratic, c2 x' abs(x')    a0 / (1 + a0 b t)          1/a, slope b = 4 c2 omega / (3 pi)
Coulomb, F sign(x')         a0 - r t                   a, slope -r, r = 2 F / (pi omega)
==========================  =========================  ==================================

:func:`identify_damping` takes a record (a :class:`~nvlib.simulate.Trajectory` or sampled
arrays t, x, with noise), extracts the envelope (each peak of abs(x), refined by a local
least-squares parabola), fits the three laws to the peak amplitudes by nonlinear least
squares, picks the law with the smallest residual and returns the coefficient with a
confidence interval (Student t on the fit's covariance) as a :class:`DampingIdentification`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._validation import check_array, check_int, check_real
from .results import Result

__all__ = ["identify_damping", "DampingIdentification", "DecayFit", "decay_peaks",
           "DAMPING_LAWS"]

#: The damping laws fitted, in the order of the fits.
DAMPING_LAWS = ("viscous", "quadratic", "coulomb")

_COEFFICIENT = {"viscous": "c (x'' + c x' + omega^2 x = 0), 1/s",
                "quadratic": "c2 (x'' + c2 x' abs(x') + omega^2 x = 0), 1/(unit of x)",
                "coulomb": "F (x'' + F sign(x') + omega^2 x = 0), unit of x / s^2"}


def _envelope(law, t, a0, rate):
    if law == "viscous":
        return a0 * np.exp(-rate * t)
    if law == "quadratic":
        return a0 / (1.0 + a0 * rate * t)
    return a0 - rate * t


def _to_coefficient(law, rate, omega):
    """Coefficient of the equation of motion from the envelope's rate."""
    if law == "viscous":
        return 2.0 * rate                      # a ~ exp(-c t / 2)
    if law == "quadratic":
        return 3.0 * math.pi * rate / (4.0 * omega)   # 1/a = 1/a0 + b t
    return 0.5 * math.pi * omega * rate        # r = 2 F / (pi omega)


@dataclass(frozen=True, repr=False)
class DecayFit(Result):
    """One damping law fitted to the peak amplitudes (see :func:`identify_damping`).

    Attributes
    ----------
    law : str
        ``"viscous"``, ``"quadratic"`` or ``"coulomb"``.
    a0 : float
        Fitted initial amplitude (at the record's first time), unit of x.
    rate : float
        Fitted envelope rate: c/2 (1/s), b = 4 c2 omega / (3 pi) (1/(unit of x · s)) or
        r = 2 F / (pi omega) (unit of x / s).
    rate_interval : (float, float)
        Its confidence interval.
    coefficient : float
        The coefficient of the equation of motion (per unit mass; see ``unit``).
    interval : (float, float)
        Its confidence interval.
    rss : float
        Residual sum of squares of the amplitudes, (unit of x)^2.
    rms : float
        Root-mean-square residual, unit of x.
    unit : str
        What the coefficient is.
    """

    law: str
    a0: float
    rate: float
    rate_interval: tuple
    coefficient: float
    interval: tuple
    rss: float
    rms: float
    unit: str

    _no_plot_hint = "DampingIdentification.plot draws every fitted law against the peaks."

    def _repr_body(self):
        return (f"{self.law}: coefficient={self.coefficient:.6g} in "
                f"[{self.interval[0]:.6g}, {self.interval[1]:.6g}], rms={self.rms:.3g}")

    def envelope(self, t, t0=0.0):
        """The fitted envelope at times ``t`` (s), the record starting at ``t0``."""
        return _envelope(self.law, np.asarray(t, dtype=float) - t0, self.a0, self.rate)


@dataclass(frozen=True, repr=False)
class DampingIdentification(Result):
    """Result of :func:`identify_damping`.

    Attributes
    ----------
    law : str
        The law with the smallest residual: ``"viscous"``, ``"quadratic"`` or ``"coulomb"``.
    coefficient : float
        Its coefficient of the equation of motion per unit mass (``unit`` says which).
    interval : (float, float)
        The ``confidence`` interval of the coefficient.
    confidence : float
        Confidence level of the intervals (0.95 by default).
    omega : float
        Oscillation frequency from the peak times, rad/s.
    t_peaks, a_peaks : ndarray
        The envelope: times (s) and amplitudes abs(x) of the peaks used.
    fits : dict
        ``{law: DecayFit}`` for every law fitted.
    t0 : float
        Start of the record (s); the fitted envelopes are functions of t - t0.
    unit : str
        What ``coefficient`` is.
    """

    law: str
    coefficient: float
    interval: tuple
    confidence: float
    omega: float
    t_peaks: np.ndarray
    a_peaks: np.ndarray
    fits: dict = field(default_factory=dict)
    t0: float = 0.0
    unit: str = ""
    success: bool = True
    status: str = "identified"
    message: str = ""

    def _repr_body(self):
        return (f"{self.law}: coefficient={self.coefficient:.6g} in "
                f"[{self.interval[0]:.6g}, {self.interval[1]:.6g}] ({self.confidence:.0%}), "
                f"{self.t_peaks.size} peaks")

    @property
    def fit(self):
        """The :class:`DecayFit` of the chosen law."""
        return self.fits[self.law]

    @property
    def residuals(self):
        """``{law: rms residual}`` of every fitted law (unit of x)."""
        return {law: f.rms for law, f in self.fits.items()}

    def contains(self, value):
        """True when ``value`` lies in the confidence interval of the coefficient."""
        return bool(self.interval[0] <= value <= self.interval[1])

    def plot(self, ax=None, **kwargs):
        """Peaks (markers) and the fitted envelopes, the chosen law solid; returns artists."""
        from .plotting import get_ax
        ax = get_ax(ax)
        artists = ax.plot(self.t_peaks, self.a_peaks, "o", ms=3, color="k", label="peaks |x|",
                          **kwargs)
        tt = np.linspace(self.t_peaks[0], self.t_peaks[-1], 200)
        colors = {"viscous": "tab:blue", "quadratic": "tab:orange", "coulomb": "tab:green"}
        for law, f in self.fits.items():
            chosen = law == self.law
            artists += ax.plot(tt, f.envelope(tt, self.t0), "-" if chosen else "--",
                               lw=2.0 if chosen else 1.0, color=colors.get(law),
                               label=f"{law} (rms {f.rms:.2g})" + (" ✓" if chosen else ""))
        ax.set_xlabel("t")
        ax.set_ylabel("amplitude")
        return artists


def _record(t, x, observe):
    from .simulate import Trajectory
    if isinstance(t, Trajectory):
        if x is not None:
            raise ValueError("`x` must be None when `t` is a Trajectory (its samples are used).")
        if not t.success and t.status != "stuck":
            raise ValueError(f"`t` is a failed Trajectory (status {t.status!r}).")
        x = t[observe]
        t = t.t
    if x is None:
        raise ValueError("`x` is missing: pass the samples x beside the times t, or a Trajectory.")
    try:
        t_arr = np.asarray(t, dtype=float)
        x_arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("`t` and `x` must be arrays of numbers.") from None
    for name, arr in (("t", t_arr), ("x", x_arr)):
        if arr.ndim != 1:
            raise ValueError(f"`{name}` must be one-dimensional, got shape {arr.shape}.")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"`{name}` contains NaN or inf: clean the record first (all "
                             "samples must be finite).")
    if t_arr.shape != x_arr.shape:
        raise ValueError(f"`t` and `x` must have the same length, got {t_arr.size} and {x_arr.size}.")
    if t_arr.size < 20:
        raise ValueError(f"`x` is too short: {t_arr.size} samples, at least 20 are needed.")
    if np.any(np.diff(t_arr) <= 0):
        raise ValueError("`t` must increase strictly.")
    return t_arr, x_arr


def decay_peaks(t, x=None, *, observe=0):
    """The envelope of a free-decay record: the peaks of abs(x), refined by least squares.

    The record oscillates about x = 0; a peak is the sample where abs(x) is largest between
    two zero crossings (clustered by the dominant period of the FFT), kept while it stands
    10 noise levels above the noise; each is refined by least squares,
    x = A cos(omega tau) + B sin(omega tau) through the samples within a sixteenth of a period
    on either side (which averages out measurement noise), amplitude hypot(A, B).

    Parameters
    ----------
    t : array_like, shape (n,) or Trajectory
        Sample times in s (increasing), or a simulated record.
    x : array_like, shape (n,), optional
        Samples (omit for a Trajectory).
    observe : int or str
        The state of a Trajectory used as x.

    Returns
    -------
    (t_peaks, a_peaks, omega) : ndarray, ndarray, float
        Peak times (s, on the grid of half periods pi/omega), peak amplitudes and the
        frequency omega (rad/s) from the straight line through the peak times (the
        spectrum's peak first sets the half period).

    Raises
    ------
    ValueError
        For NaN in the record, fewer than 20 samples or fewer than 4 peaks.
    """
    t, x = _record(t, x, observe)
    return _peaks(t, x)[:3]


def _peaks(t, x):
    """decay_peaks of a checked record, with the standard error of omega."""
    h = float(np.median(np.diff(t)))
    # the dominant frequency (zero-padded FFT) sets the half period, robust to noise
    n_fft = 1 << int(math.ceil(math.log2(16 * t.size)))
    spec = np.abs(np.fft.rfft(x - x.mean(), n_fft))
    spec[0] = 0.0
    k = int(np.argmax(spec))
    if k == 0 or k >= spec.size - 1:
        raise ValueError("`x` does not oscillate (no dominant frequency).")
    ym, y0, yp = spec[k - 1], spec[k], spec[k + 1]    # parabola through the spectral peak
    shift = 0.5 * (ym - yp) / (ym - 2 * y0 + yp) if ym - 2 * y0 + yp < 0 else 0.0
    w_dom = 2.0 * math.pi * (k + shift) / (n_fft * h)
    half = math.pi / w_dom
    # noise level from second differences (white noise: var(d2 x) = 6 sigma^2)
    sigma = float(np.median(np.abs(np.diff(x, 2)))) / (0.6745 * math.sqrt(6.0))
    s = np.sign(x)
    cross = np.flatnonzero(s[:-1] * s[1:] < 0)
    tc = t[cross]
    if tc.size:                                   # noise makes clusters of crossings: one each
        keep = np.r_[True, np.diff(tc) > 0.3 * half]
        tc = tc[keep]
    if tc.size < 5:
        raise ValueError(f"`x` is too short: {tc.size} zero crossings, at least 5 "
                         "(about two cycles) are needed.")
    w = max(2, int(round(0.125 * math.pi / (w_dom * h))))  # a sixteenth of a period
    tp, ap = [], []
    for lo, hi in zip(tc[:-1], tc[1:]):          # one peak between successive crossings
        i = np.flatnonzero((t > lo) & (t < hi))
        if i.size < 3:
            continue
        k = i[np.argmax(np.abs(x[i]))]
        j = np.arange(max(k - w, 0), min(k + w + 1, t.size))
        # least squares x = A cos(w tau) + B sin(w tau) about the sample: exact for a
        # sinusoid; Coulomb's kink at the turning point only adds an odd part (to B)
        ph = w_dom * (t[j] - t[k])
        (A, B), *_ = np.linalg.lstsq(np.column_stack([np.cos(ph), np.sin(ph)]), x[j], rcond=None)
        if A * x[k] > 0:                          # recentre on the refined peak, refit with
            k = int(np.clip(np.searchsorted(t, t[k] + math.atan(B / A) / w_dom), w, t.size - w - 1))
            j = np.arange(k - w, k + w + 1)       # the odd kink of dry friction,
            ph = w_dom * (t[j] - t[k])            # sgn(tau)(1 - cos tau), as a third term
            basis = np.column_stack([np.cos(ph), np.sin(ph), np.sign(ph) * (1 - np.cos(ph))])
            (A, B, _C), *_ = np.linalg.lstsq(basis, x[j], rcond=None)
            # after recentring the peak is within half a sample of t[k]: its amplitude is
            # abs(A) to O((omega h)^2); hypot(A, B) would add B's noise as a bias B^2/2A
            amp = abs(A)
        else:
            amp = math.hypot(A, B)
        tp.append(t[k] + math.atan(B / A) / w_dom if A * x[k] > 0 else t[k])
        ap.append(amp)
    tp, ap = np.asarray(tp), np.asarray(ap)
    above = np.flatnonzero(ap <= 10.0 * sigma)   # the envelope ends where noise takes over
    if above.size:
        tp, ap = tp[:above[0]], ap[:above[0]]
    if tp.size < 4:
        raise ValueError(f"`x` is too short: {tp.size} peaks, at least 4 are needed.")
    # successive peaks of abs(x) are half a period pi/omega apart (exactly for viscous and
    # Coulomb damping): omega from the straight line through the refined peak times, and
    # the peaks put on that line (noise in the single times averages out).
    n = np.round((tp - tp[0]) / (math.pi / w_dom))
    (slope, icpt), cov = np.polyfit(n, tp, 1, cov="unscaled")
    res = tp - (icpt + n * slope)
    s2 = float(res @ res) / max(n.size - 2, 1)
    w_dom = math.pi / slope
    tp = icpt + n * slope
    omega_sd = w_dom * math.sqrt(s2 * cov[0, 0]) / slope
    return tp, ap, w_dom, omega_sd


def identify_damping(t, x=None, *, observe=0, laws=DAMPING_LAWS, confidence=0.95, omega=None):
    r"""Identify the damping law of a free-decay record and its coefficient.

    The envelope (:func:`decay_peaks`) is fitted, by nonlinear least squares on the
    amplitudes, with each law of first-order averaging (t measured from the record's
    start t0, omega the oscillation frequency):

    .. math:: a = a_0 e^{-c t/2}, \qquad a = \frac{a_0}{1 + \frac{4 c_2 \omega}{3\pi} a_0 t},
              \qquad a = a_0 - \frac{2F}{\pi\omega} t

    (viscous, quadratic, Coulomb, for x'' + D(x') + omega^2 x = 0 with D = c x',
    c2 x' abs(x'), F sign(x')).  The law with the smallest residual is chosen; its coefficient
    comes with a Student-t confidence interval from the covariance of the fit.

    Parameters
    ----------
    t : array_like or Trajectory
        Sample times in s (increasing), or a simulated record (then ``x`` is omitted).
    x : array_like, optional
        The measured displacement samples (any unit), a free decay about x = 0.
    observe : int or str
        State of a Trajectory used as x.
    laws : sequence of str
        Laws to fit, a subset of ``("viscous", "quadratic", "coulomb")``.
    confidence : float
        Confidence level of the intervals, in (0, 1).
    omega : float, optional
        The frequency (rad/s) if known; by default from the peak times.

    Returns
    -------
    DampingIdentification
        ``law``, ``coefficient``, ``interval``, ``fits`` of every law, ``.plot()``.

    Raises
    ------
    ValueError
        Naming ``x`` (or ``t``) for a record with NaN, too short (fewer than 20 samples,
        5 zero crossings or 4 peaks) or not decaying (the last peaks not below the first);
        naming ``laws`` or ``confidence`` for bad options.

    Notes
    -----
    Measured on 40 seeded records of each law (eps = 0.05 in
    :class:`~nvlib.models.DecayLawOscillator`, 60 time units, 1 % white noise): the law is
    right 40/40 times for each; the 95 % interval holds the true coefficient 35/40
    (viscous), 36/40 (quadratic) and 35/40 (Coulomb) times -- a little under its nominal
    level, so read it as a 90 % interval.  Quadratic damping carries the first-order error
    of averaging, O(eps) relative (far smaller in practice).

    Examples
    --------
    >>> import numpy as np, nvlib as nv
    >>> t = np.linspace(0, 60, 6001)
    >>> x = np.exp(-0.05 * t) * np.cos(t)          # c = 0.1
    >>> res = nv.identify_damping(t, x)
    >>> res.law, round(res.coefficient, 4)
    ('viscous', 0.1)
    """
    from scipy.optimize import curve_fit
    from scipy.stats import t as student_t
    confidence = check_real("confidence", confidence, 0.0, 1.0, low_open=True, high_open=True)
    if isinstance(laws, str):
        laws = (laws,)
    laws = tuple(laws)
    if not laws or any(law not in DAMPING_LAWS for law in laws):
        raise ValueError(f"`laws` must be a non-empty subset of {DAMPING_LAWS}, got {laws!r}.")
    t_arr, x_arr = _record(t, x, observe)
    tp, ap, omega_est, omega_sd = _peaks(t_arr, x_arr)
    omega_rel = omega_sd / omega_est      # relative standard error of omega
    if omega is not None:
        omega_est = check_real("omega", omega, 0.0, low_open=True)
        omega_rel = 0.0
    n3 = max(1, tp.size // 3)
    if not np.mean(ap[-n3:]) < 0.98 * np.mean(ap[:n3]):
        raise ValueError(f"`x` is not decaying: the last {n3} peaks average "
                         f"{np.mean(ap[-n3:]):.4g}, not below the first {n3} "
                         f"({np.mean(ap[:n3]):.4g}); a free-decay record is needed.")
    t0 = float(t_arr[0])
    tau = tp - t0
    dof = max(tp.size - 2, 1)
    q = float(student_t.ppf(0.5 + 0.5 * confidence, dof))
    fits = {}
    span = tau[-1] - tau[0]
    for law in laws:
        # linearised start: ln a, 1/a or a linear in t
        y = {"viscous": np.log(np.maximum(ap, 1e-300)), "quadratic": 1.0 / ap,
             "coulomb": ap}[law]
        slope, icpt = np.polyfit(tau, y, 1)
        if law == "viscous":
            p0 = (math.exp(icpt), max(-slope, 1e-6 / span))
        elif law == "quadratic":
            p0 = (1.0 / icpt if icpt > 0 else ap[0], max(slope, 1e-6 / (span * ap[0])))
        else:
            p0 = (icpt, max(-slope, 1e-9))

        def model(tt, a0, rate, law=law):
            return _envelope(law, tt, a0, rate)
        try:
            popt, pcov = curve_fit(model, tau, ap, p0=p0, maxfev=5000)
        except (RuntimeError, ValueError):
            popt, pcov = np.asarray(p0, float), np.full((2, 2), np.inf)
        res = ap - model(tau, *popt)
        rss = float(res @ res)
        sd = math.sqrt(pcov[1, 1]) if np.isfinite(pcov[1, 1]) else math.inf
        lo, hi = popt[1] - q * sd, popt[1] + q * sd
        coef = _to_coefficient(law, popt[1], omega_est)
        # the peaks sit on the grid of half periods pi/omega, so the fit measures the decay
        # per half cycle and omega converts it: c ~ omega, c2 independent of omega (it
        # cancels), F ~ omega^2 -- the coefficient's relative error adds omega's that often
        power = {"viscous": 1.0, "quadratic": 0.0, "coulomb": 2.0}[law]
        rel = math.hypot(sd / abs(popt[1]), power * omega_rel) if popt[1] != 0 else math.inf
        ci = (coef - q * rel * abs(coef), coef + q * rel * abs(coef))
        fits[law] = DecayFit(law=law, a0=float(popt[0]), rate=float(popt[1]),
                             rate_interval=(float(lo), float(hi)), coefficient=float(coef),
                             interval=(float(ci[0]), float(ci[1])), rss=rss,
                             rms=math.sqrt(rss / tp.size), unit=_COEFFICIENT[law])
    best = min(fits, key=lambda k: fits[k].rss)
    f = fits[best]
    ranking = ", ".join(f"{k} {v.rms:.3g}" for k, v in sorted(fits.items(), key=lambda kv: kv[1].rss))
    return DampingIdentification(
        law=best, coefficient=f.coefficient, interval=f.interval, confidence=confidence,
        omega=float(omega_est), t_peaks=tp, a_peaks=ap, fits=fits, t0=t0, unit=f.unit,
        message=(f"{best} damping fits {tp.size} peaks best (rms residuals: {ranking}); "
                 f"coefficient {f.coefficient:.6g} in [{f.interval[0]:.6g}, "
                 f"{f.interval[1]:.6g}] at {confidence:.0%}."))
