"""Amplitude spectra of sampled responses, and the harmonic content of a forced response.

A steady periodic response of a nonlinear oscillator forced at Omega is a Fourier series

.. math:: x(t) = \\sum_k A_k \\cos(\\omega_k t + \\varphi_k),

whose lines sit at multiples of Omega (super-harmonics, from the nonlinearity), at
Omega/m (sub-harmonics of order 1/m) or at (p/q) Omega (ultra-subharmonics).  A chaotic
response has a broad-band spectrum instead.  :func:`amplitude_spectrum` computes the
one-sided amplitude spectrum of a uniformly sampled signal with :mod:`scipy.fft`,
scaled so that every line reads its amplitude A_k directly; :func:`steady_state_spectrum`
integrates a periodically forced system past its transient and samples an integer number
of forcing periods, so that every harmonic of Omega falls exactly on a frequency bin.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ._validation import check_int, check_array, check_real, check_steps_per_period, check_work
from .results import Result

__all__ = ["amplitude_spectrum", "steady_state_spectrum", "Spectrum", "HarmonicComponent",
           "HarmonicContent"]

_WINDOWS = ("boxcar", "hann", "hamming", "blackman", "flattop")
_DETRENDS = ("mean", "linear", None)


# ---------------------------------------------------------------------------------------
# Result types
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class HarmonicComponent:
    """One row of :meth:`Spectrum.harmonic_content`: the line at (p/q) x fundamental.

    Attributes
    ----------
    p, q : int
        The ratio p/q in lowest terms (q = 1 for the fundamental and super-harmonics).
    omega : float
        Target frequency (p/q) * fundamental in rad/s.
    bin_omega : float
        Centre of the frequency bin read (the nearest one), rad/s.
    amplitude, phase : float
        Amplitude (units of the signal) and phase (rad) at that bin.
    kind : str
        ``"mean"`` (p = 0), ``"fundamental"`` (1/1), ``"superharmonic"`` (p/1, p > 1),
        ``"subharmonic"`` (1/q, q > 1) or ``"ultra-subharmonic"`` (p/q, p, q > 1).
    on_bin : bool
        True when the target frequency coincides with a bin (to 1e-6 of the resolution);
        otherwise the amplitude is that of the nearest bin and suffers leakage.
    """

    p: int
    q: int
    omega: float
    bin_omega: float
    amplitude: float
    phase: float
    kind: str
    on_bin: bool

    @property
    def ratio(self):
        """The frequency ratio p/q as a :class:`fractions.Fraction`."""
        return Fraction(self.p, self.q)

    def as_dict(self):
        """The row as a plain ``dict``."""
        return {"p": self.p, "q": self.q, "ratio": f"{self.p}/{self.q}", "omega": self.omega,
                "bin_omega": self.bin_omega, "amplitude": self.amplitude, "phase": self.phase,
                "kind": self.kind, "on_bin": self.on_bin}

    def __repr__(self):
        return (f"HarmonicComponent({self.p}/{self.q}, {self.kind}, omega={self.omega:.4g}, "
                f"amplitude={self.amplitude:.4g})")


@dataclass(frozen=True, repr=False)
class HarmonicContent(Result):
    """Table of the spectral lines at rational multiples of a fundamental frequency.

    Iterating gives the :class:`HarmonicComponent` rows, ordered by frequency;
    ``content[3]`` or ``content[(1, 3)]`` picks the row of ratio 3/1 or 1/3.

    Attributes
    ----------
    fundamental : float
        The reference frequency Omega in rad/s (usually the forcing frequency).
    rows : tuple of HarmonicComponent
    """

    fundamental: float
    rows: tuple

    def __iter__(self):
        return iter(self.rows)

    def __len__(self):
        return len(self.rows)

    def __getitem__(self, ratio):
        key = Fraction(*ratio) if isinstance(ratio, tuple) else Fraction(ratio)
        for row in self.rows:
            if row.ratio == key:
                return row
        raise KeyError(f"no component of ratio {key} in the table (ratios "
                       f"{', '.join(str(r.ratio) for r in self.rows)}).")

    def amplitude(self, p, q=1):
        """Amplitude of the line at (p/q) * fundamental."""
        return self[(p, q)].amplitude

    def as_dicts(self):
        """The table as a list of ``dict`` (one per row), e.g. for ``pandas.DataFrame``."""
        return [row.as_dict() for row in self.rows]

    def significant(self, rel_threshold=1e-3):
        """Rows whose amplitude is at least ``rel_threshold`` times the largest one."""
        rel_threshold = check_real("rel_threshold", rel_threshold, 0, 1)
        top = max((r.amplitude for r in self.rows), default=0.0)
        return [r for r in self.rows if r.amplitude >= rel_threshold * top and r.amplitude > 0]

    def __repr__(self):
        return f"HarmonicContent(fundamental={self.fundamental:.6g} rad/s, {len(self.rows)} rows)"

    def __str__(self):
        lines = [f"{'ratio':>7}  {'omega':>10}  {'amplitude':>11}  kind"]
        for r in self.rows:
            flag = "" if r.on_bin else "  (off-bin)"
            lines.append(f"{r.p:>3}/{r.q:<3}  {r.omega:>10.5g}  {r.amplitude:>11.4e}  "
                         f"{r.kind}{flag}")
        return "\n".join(lines)

    def plot(self, ax=None, log=True, **kwargs):
        """Stem plot of the amplitudes against the ratio p/q; returns the stem container."""
        from .plotting import get_ax
        ax = get_ax(ax)
        ratios = [r.p / r.q for r in self.rows]
        amps = [r.amplitude for r in self.rows]
        stems = ax.stem(ratios, amps, **kwargs)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel("ω / Ω")
        ax.set_ylabel("amplitude")
        return stems


@dataclass(frozen=True, repr=False)
class Spectrum(Result):
    """One-sided amplitude spectrum of a real, uniformly sampled signal.

    The signal is represented as ``x(t) ~ sum_k amplitude[k] cos(omega[k] t + phase[k])``
    with ``t`` the absolute sample time (the phase refers to t = 0, not to the first
    sample).

    Attributes
    ----------
    omega : ndarray, shape (n_bins,)
        Bin frequencies 2 pi k / (N dt), k = 0 ... N // 2, in rad/s.
    amplitude : ndarray, shape (n_bins,)
        Amplitude of each line in the units of the signal (see
        :func:`amplitude_spectrum` for the scaling).
    phase : ndarray, shape (n_bins,)
        Phase in rad, in (-pi, pi]; meaningless where the amplitude is at round-off level.
    n_samples : int
        Number of samples N.
    dt : float
        Sample spacing in s.
    window : str
        Window applied before the transform ("boxcar" means none).
    detrend : str or None
        Trend removed before windowing ("mean", "linear" or None).
    fundamental : float or None
        Forcing frequency in rad/s when known (set by :func:`steady_state_spectrum`); the
        default of :meth:`harmonic_content`.
    trajectory : Trajectory or None
        The sampled steady-state trajectory (:func:`steady_state_spectrum` only).
    success, status, message
        ``status`` is "completed", or "escaped"/"failed" when the integration of
        :func:`steady_state_spectrum` did not reach the end (amplitudes are then NaN).
    """

    omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    n_samples: int
    dt: float
    window: str = "boxcar"
    detrend: str | None = "mean"
    fundamental: float | None = None
    trajectory: object = None
    success: bool = True
    status: str = "completed"
    message: str = "Spectrum computed."

    @property
    def frequency(self):
        """Bin frequencies in Hz (omega / 2 pi)."""
        return self.omega / (2 * math.pi)

    @property
    def resolution(self):
        """Bin spacing 2 pi / (N dt) in rad/s."""
        return 2 * math.pi / (self.n_samples * self.dt)

    @property
    def duration(self):
        """Length N dt of the analysed record in s."""
        return self.n_samples * self.dt

    def __repr__(self):
        if not self.success:
            return f"Spectrum({self.omega.size} bins, status={self.status!r})"
        k = int(np.argmax(self.amplitude))
        return (f"Spectrum({self.omega.size} bins, dω={self.resolution:.4g} rad/s, "
                f"window={self.window!r}, peak {self.amplitude[k]:.4g} at ω={self.omega[k]:.4g})")

    def _bin_of(self, omega):
        return int(round(omega / self.resolution))

    def amplitude_at(self, omega):
        """Amplitude of the bin nearest to ``omega`` (rad/s)."""
        omega = check_real("omega", omega, 0, self.omega[-1] + 0.5 * self.resolution)
        return float(self.amplitude[min(self._bin_of(omega), self.omega.size - 1)])

    # -- peaks ---------------------------------------------------------------------------
    def peaks(self, n=10, rel_threshold=1e-3, *, refine=False):
        """The largest local maxima of the amplitude spectrum.

        Parameters
        ----------
        n : int
            Number of peaks returned at most (>= 1).
        rel_threshold : float
            Peaks below ``rel_threshold`` times the largest amplitude are ignored
            (in [0, 1]).
        refine : bool
            Interpolate between the peak bin and its larger neighbour to estimate the
            frequency and amplitude of a tone that falls between bins. Exact for an isolated
            tone in the limit of a long record; available for the rectangular ("boxcar")
            and "hann" windows.  For the hann window the correction removes its scalloping
            loss (up to 15 %, 1.42 dB, half-way between bins) to about 1e-3.

        Returns
        -------
        list of (float, float)
            ``(omega, amplitude)`` pairs, largest amplitude first.

        Notes
        -----
        For a tone at k + d bins (abs(d) <= 1/2) the window's spectrum fixes the ratio
        r = A[k+1] / A[k] of the two largest bins: d = r / (1 + r) for the rectangular
        window and d = (2 r - 1) / (1 + r) for hann; the amplitude is then A[k] divided by
        the window's normalised response at d, sinc(d) and sinc(d) / (1 - d^2).
        """
        n = check_int("n", n, 1)
        rel_threshold = check_real("rel_threshold", rel_threshold, 0, 1)
        if refine and self.window not in ("boxcar", "hann"):
            raise ValueError(f"`refine` needs the 'boxcar' or 'hann' window, the spectrum "
                             f"was computed with {self.window!r}.")
        a = self.amplitude
        if not self.success or a.size < 2:
            return []
        left = np.concatenate([[-np.inf], a[:-1]])
        right = np.concatenate([a[1:], [-np.inf]])
        is_peak = (a > left) & (a >= right) & (a >= rel_threshold * a.max()) & (a > 0)
        idx = np.flatnonzero(is_peak)
        idx = idx[np.argsort(a[idx], kind="stable")[::-1]][:n]
        out = []
        for k in idx:
            w, amp = float(self.omega[k]), float(a[k])
            if refine and 0 < k < a.size - 1:
                side = 1 if a[k + 1] >= a[k - 1] else -1
                r = a[k + side] / a[k]
                if self.window == "hann":
                    d = (2 * r - 1) / (1 + r)
                    gain = np.sinc(d) / (1 - d * d)
                else:
                    d = r / (1 + r)
                    gain = np.sinc(d)
                w += side * d * self.resolution
                amp /= gain
            out.append((float(w), float(amp)))
        return out

    # -- harmonic content ----------------------------------------------------------------
    def harmonic_content(self, fundamental=None, max_order=10, subharmonic_orders=(2, 3)):
        """Amplitudes of the lines at rational multiples (p/q) of a fundamental.

        Parameters
        ----------
        fundamental : float, optional
            Omega in rad/s (> 0); default :attr:`fundamental` (the forcing frequency of
            :func:`steady_state_spectrum`).
        max_order : int
            Largest multiple p/q <= ``max_order`` listed (>= 1).
        subharmonic_orders : sequence of int
            Denominators q (>= 2) of the sub- and ultra-subharmonics listed: for each q the
            ratios p/q in lowest terms.  ``()`` lists the mean and super-harmonics only.

        Returns
        -------
        HarmonicContent
            Rows for the mean (0), the fundamental (1), super-harmonics (p > 1),
            sub-harmonics (1/q) and ultra-subharmonics (p/q, p, q > 1), in increasing
            frequency, up to ``max_order`` times Omega and below the Nyquist frequency.

        Notes
        -----
        A line at (p/q) Omega falls exactly on a bin only when the record spans a multiple
        of q forcing periods (:func:`steady_state_spectrum` with ``n_periods`` a multiple of
        q); otherwise the row is flagged ``on_bin=False`` and leaks into neighbouring bins.
        The names follow Nayfeh & Mook (1979), *Nonlinear Oscillations*, ch. 4: a
        super-harmonic resonance of order p when the free-oscillation frequency is near
        p Omega, a sub-harmonic of order 1/q near Omega / q, an ultra-subharmonic near
        (p/q) Omega.

        Examples
        --------
        >>> t = np.arange(256) * (2 * np.pi / 32)            # 8 periods of Omega = 1
        >>> table = amplitude_spectrum(t, np.cos(t) + 0.1 * np.cos(3 * t)).harmonic_content(1.0)
        >>> round(table.amplitude(3), 12), round(table.amplitude(1, 2), 12)
        (0.1, 0.0)
        """
        if fundamental is None:
            if self.fundamental is None:
                raise ValueError("`fundamental` must be given (rad/s > 0): this spectrum has "
                                 "no stored forcing frequency.")
            fundamental = self.fundamental
        W = check_real("fundamental", fundamental, 0, low_open=True)
        max_order = check_int("max_order", max_order, 1)
        orders = tuple(check_int("subharmonic_orders", q, 2) for q in subharmonic_orders)
        ratios = {Fraction(0, 1)}
        for q in (1,) + orders:
            for p in range(1, max_order * q + 1):
                ratios.add(Fraction(p, q))
        nyquist = self.omega[-1] + 0.5 * self.resolution
        rows = []
        for ratio in sorted(ratios):
            target = float(ratio) * W
            if target > self.omega[-1] + 1e-9 * nyquist:
                continue
            k = min(self._bin_of(target), self.omega.size - 1)
            p, q = ratio.numerator, ratio.denominator
            if p == 0:
                kind = "mean"
            elif q == 1:
                kind = "fundamental" if p == 1 else "superharmonic"
            else:
                kind = "subharmonic" if p == 1 else "ultra-subharmonic"
            rows.append(HarmonicComponent(
                p=p, q=q, omega=target, bin_omega=float(self.omega[k]),
                amplitude=float(self.amplitude[k]), phase=float(self.phase[k]), kind=kind,
                on_bin=bool(abs(target - self.omega[k]) <= 1e-6 * self.resolution)))
        return HarmonicContent(fundamental=W, rows=tuple(rows))

    # -- plotting ------------------------------------------------------------------------
    def plot(self, ax=None, log=False, harmonics_of=None, max_harmonic=None, **kwargs):
        """Draw the amplitude against omega; returns the list of artists.

        Parameters
        ----------
        ax : matplotlib Axes, optional
        log : bool
            Logarithmic amplitude axis (shows weak harmonics and broad-band chaos).
        harmonics_of : float, optional
            Mark k * ``harmonics_of`` (rad/s), k = 1, 2, ... with dotted vertical lines.
        max_harmonic : int, optional
            Highest multiple marked (default: all within the frequency axis).
        """
        from .plotting import get_ax
        ax = get_ax(ax)
        kwargs.setdefault("lw", 1.0)
        amp = self.amplitude
        if log:
            floor = max(amp.max(), np.finfo(float).tiny) * 1e-16
            artists = ax.semilogy(self.omega, np.maximum(amp, floor), **kwargs)
        else:
            artists = ax.plot(self.omega, amp, **kwargs)
        if harmonics_of is not None:
            W = check_real("harmonics_of", harmonics_of, 0, low_open=True)
            k_max = int(self.omega[-1] // W)
            if max_harmonic is not None:
                k_max = min(k_max, check_int("max_harmonic", max_harmonic, 1))
            for k in range(1, k_max + 1):
                artists.append(ax.axvline(k * W, color="0.6", ls=":", lw=0.8, zorder=0))
        ax.set_xlabel("ω (rad/s)")
        ax.set_ylabel("amplitude")
        return artists


# ---------------------------------------------------------------------------------------
# Computation
# ---------------------------------------------------------------------------------------
def _window_values(window, N):
    if window is None:
        return "boxcar", np.ones(N)
    if isinstance(window, str):
        name = window.lower()
        if name in ("rect", "rectangular", "none"):
            name = "boxcar"
        if name not in _WINDOWS:
            raise ValueError(f"`window` must be None or one of {_WINDOWS}, got {window!r}.")
        if name == "boxcar":
            return name, np.ones(N)
        from scipy.signal import get_window
        # periodic (DFT-even) windows: an on-bin tone then reads its exact amplitude
        return name, np.asarray(get_window(name, N, fftbins=True), dtype=float)
    w = check_array("window", window, ndim=1)
    if w.size != N:
        raise ValueError(f"`window` as an array must have the signal's length {N}, got {w.size}.")
    if not w.sum() > 0:
        raise ValueError("`window` as an array must have a positive sum (its coherent gain).")
    return "custom", w


def amplitude_spectrum(t, x, *, window=None, detrend="mean"):
    """One-sided amplitude spectrum of a uniformly sampled real signal.

    With X_k the discrete Fourier transform of the windowed samples w_n x_n, n = 0 ... N-1,

    .. math:: A_k = c_k \\frac{|X_k|}{\\sum_n w_n}, \\qquad
              \\omega_k = \\frac{2\\pi k}{N\\,\\Delta t}, \\qquad
              k = 0 \\dots \\lfloor N/2 \\rfloor,

    with c_k = 2 except c_0 = 1 and, for even N, c_{N/2} = 1 (Nyquist).  Dividing by the
    window's sum is its coherent-gain correction.  So ``A cos(w t + phi)`` sampled over an
    integer number of its periods reads exactly A at its bin (and phase phi), and a constant
    c reads abs(c) at omega = 0 when ``detrend=None``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times in s: uniformly spaced, increasing, N >= 4.
    x : array_like, shape (N,)
        Samples of the signal (any unit; the amplitudes carry it).
    window : None, str or array_like, optional
        None (rectangular), "hann", "hamming", "blackman", "flattop" (periodic versions
        from :func:`scipy.signal.get_window`) or an array of N weights.  A tone that falls
        between bins reads low by the window's scalloping loss: up to 36 % rectangular,
        15 % hann, about 0.1 % flattop; ``Spectrum.peaks(refine=True)`` corrects it.
    detrend : {"mean", "linear", None}
        Remove the mean (default) or a least-squares line before windowing.

    Returns
    -------
    Spectrum

    Raises
    ------
    ValueError
        If ``t`` is not uniformly spaced and increasing, the shapes differ, fewer than 4
        samples are given, values are NaN/inf, or ``window``/``detrend`` is unknown.

    Notes
    -----
    Fourier spectra distinguish periodic (discrete lines at harmonics of the forcing and,
    for sub-harmonic responses, at its fractions), quasi-periodic (lines at combinations
    of incommensurate frequencies) and chaotic (broad-band) motions: Nayfeh &
    Balachandran (1995), *Applied Nonlinear Dynamics*, chs. 5 and 7.  The phase refers to
    t = 0: ``phase[k] = angle(X_k) - omega_k t[0]``.

    Examples
    --------
    >>> t = np.arange(64) * (2 * np.pi / 16)              # 4 periods of omega = 1 rad/s
    >>> s = amplitude_spectrum(t, 2.0 * np.cos(t + 0.3))
    >>> k = int(np.argmax(s.amplitude))
    >>> [round(float(v[k]), 12) for v in (s.omega, s.amplitude, s.phase)]
    [1.0, 2.0, 0.3]
    """
    t = check_array("t", t, ndim=1)
    x = check_array("x", x, ndim=1)
    if t.shape != x.shape:
        raise ValueError(f"`t` and `x` must have the same shape, got {t.shape} and {x.shape}.")
    N = t.size
    if N < 4:
        raise ValueError(f"`t` and `x` need at least 4 samples, got {N}.")
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (N - 1)
    if not dt > 0 or np.any(steps <= 0):
        raise ValueError("`t` must be strictly increasing.")
    if np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise ValueError(f"`t` must be uniformly spaced (relative spread of the steps "
                         f"{np.max(np.abs(steps - dt)) / dt:.2e} > 1e-6); resample first.")
    if detrend not in _DETRENDS:
        raise ValueError(f"`detrend` must be 'mean', 'linear' or None, got {detrend!r}.")
    name, w = _window_values(window, N)
    y = x.copy()
    if detrend == "mean":
        y -= y.mean()
    elif detrend == "linear":
        n = np.arange(N, dtype=float)
        y -= np.polyval(np.polyfit(n, y, 1), n)
    import scipy.fft
    X = scipy.fft.rfft(w * y)
    scale = np.full(X.size, 2.0)
    scale[0] = 1.0
    if N % 2 == 0:
        scale[-1] = 1.0
    amplitude = scale * np.abs(X) / w.sum()
    omega = 2 * math.pi * np.arange(X.size) / (N * dt)
    phase = np.angle(X * np.exp(-1j * omega * t[0]))
    return Spectrum(omega=omega, amplitude=amplitude, phase=phase, n_samples=N, dt=float(dt),
                    window=name, detrend=detrend)


def steady_state_spectrum(system, x0, *, n_transient=100, n_periods=64, steps_per_period=64,
                          state=0, rtol=1e-10, atol=1e-12, window=None, detrend="mean",
                          method="DOP853"):
    """Spectrum of the steady response of a periodically forced system.

    Integrates ``system`` from ``x0`` with :func:`nvlib.simulate` for ``n_transient``
    forcing periods T, then samples ``n_periods`` further periods at
    ``steps_per_period`` points per period (the end point excluded), so that the record
    spans exactly ``n_periods`` T and every harmonic k Omega = 2 pi k / T falls on bin
    ``k * n_periods``.

    Parameters
    ----------
    system : System
        A periodically forced system (``system.period`` not None, e.g. a Duffing model
        with gamma != 0).
    x0 : array_like, shape (n_states,)
        Initial state.
    n_transient : int
        Forcing periods discarded (>= 0).  The transient must have decayed: it dies like
        exp(-zeta omega_n t) for a linear oscillator.
    n_periods : int
        Periods analysed (>= 1).  Use a multiple of q to read a sub-harmonic of order 1/q on
        a bin (e.g. 48 or 96 for both 1/2 and 1/3), and of the response period in general.
    steps_per_period : int
        Samples per forcing period (>= 4); harmonics up to ``steps_per_period / 2``
        times Omega are resolved.
    state : int or str
        The state analysed (default the first, usually the displacement).
    rtol, atol : float
        Tolerances of the integration.
    window, detrend
        Passed to :func:`amplitude_spectrum`.
    method : str
        solve_ivp method.

    Returns
    -------
    Spectrum
        With ``fundamental`` = 2 pi / T and ``trajectory`` the sampled record (a
        :class:`~nvlib.simulate.Trajectory`).  If the integration escapes or fails,
        ``success`` is False and the amplitudes are NaN.

    Notes
    -----
    The spectrum identifies super-harmonic (k Omega), sub-harmonic (Omega / m) and
    ultra-subharmonic (p Omega / q) components of the forced Duffing oscillator (Nayfeh &
    Mook 1979, ch. 4; Nayfeh & Balachandran 1995, ch. 5).  With the whole record at steady
    state and sampled over integer periods, no window is needed: leakage vanishes.

    Examples
    --------
    >>> import nvlib as nv
    >>> sdof = nv.LinearSDOF(m=1.0, c=0.4, k=4.0, F=1.0, omega=1.5)
    >>> s = steady_state_spectrum(sdof, [0.0, 0.0], n_transient=60, n_periods=8)
    >>> X = float(nv.steady_state(1.0, 0.4, 4.0, 1.0, 1.5).amplitude)
    >>> abs(s.harmonic_content().amplitude(1) - X) < 1e-8
    True
    """
    from .simulate import simulate
    T = system.period
    if T is None:
        raise ValueError(f"`system` must be periodically forced (system.period not None); "
                         f"{system!r} is autonomous or unforced.")
    x0 = system.check_state(x0)
    n_transient = check_int("n_transient", n_transient, 0)
    n_periods = check_int("n_periods", n_periods, 1)
    spp = check_steps_per_period(steps_per_period)
    check_work((n_transient + n_periods) * spp, ("n_transient", "n_periods", "steps_per_period"))
    k = system.state_index(state)
    N = n_periods * spp
    t_start = n_transient * T
    t_eval = t_start + T * np.arange(N) / spp
    t_end = t_start + n_periods * T
    traj = simulate(system, x0, (0.0, t_end), t_eval=t_eval, rtol=rtol, atol=atol,
                    method=method)
    W = 2 * math.pi / T
    if not traj.success or traj.t.size != N:
        n_bins = N // 2 + 1
        nan = np.full(n_bins, np.nan)
        dt = T / spp
        return Spectrum(omega=2 * math.pi * np.arange(n_bins) / (N * dt), amplitude=nan,
                        phase=nan.copy(), n_samples=N, dt=dt, fundamental=W, trajectory=traj,
                        window=_window_values(window, N)[0], detrend=detrend,
                        success=False,
                        status=traj.status if traj.status != "completed" else "failed",
                        message=traj.message)
    spec = amplitude_spectrum(traj.t, traj.x[k], window=window, detrend=detrend)
    return Spectrum(omega=spec.omega, amplitude=spec.amplitude, phase=spec.phase,
                    n_samples=spec.n_samples, dt=spec.dt, window=spec.window,
                    detrend=spec.detrend, fundamental=W, trajectory=traj,
                    message=f"Steady state of {system!r}: {n_periods} forcing periods after "
                            f"{n_transient} transient ones.")
