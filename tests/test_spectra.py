"""Amplitude spectra: exact readings of sampled cosines, windows, forced responses."""
import doctest
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib import spectra
from nvlib.spectra import amplitude_spectrum, steady_state_spectrum


def _grid(N, dt=0.01, t0=0.0):
    t = t0 + dt * np.arange(N)
    return t, 2 * math.pi / (N * dt)          # times and bin spacing (rad/s)


# -- exact readings ---------------------------------------------------------------------
@pytest.mark.parametrize("N, A, k, phi, t0", [
    (1024, 1.3, 5, 0.4, 0.0),
    (1024, 0.2, 37, -2.9, 3.7),             # phase refers to t = 0, not to the first sample
    (1024, 7.0, 511, 1.0, 0.0),             # highest bin below Nyquist
    (1000, 2.5, 1, -1.2, 12.25),            # even, not a power of two
    (999, 0.75, 250, 2.0, -4.0),            # odd N: no Nyquist bin
])
def test_pure_cosine_reads_its_amplitude_and_phase(N, A, k, phi, t0):
    t, dw = _grid(N, t0=t0)
    s = amplitude_spectrum(t, A * np.cos(k * dw * t + phi))
    assert s.omega[k] == pytest.approx(k * dw, rel=1e-14)
    assert abs(s.amplitude[k] - A) < 1e-12
    assert abs(np.angle(np.exp(1j * (s.phase[k] - phi)))) < 1e-12
    others = np.delete(s.amplitude, k)
    assert others.max() < 1e-12
    assert s.frequency[k] == pytest.approx(k * dw / (2 * math.pi), rel=1e-14)
    assert s.resolution == pytest.approx(dw, rel=1e-12) and s.n_samples == N


def test_constant_and_nyquist():
    t, _ = _grid(64)
    s = amplitude_spectrum(t, np.full(64, 2.75), detrend=None)
    assert abs(s.amplitude[0] - 2.75) < 1e-12 and s.amplitude[1:].max() < 1e-12
    neg = amplitude_spectrum(t, np.full(64, -2.75), detrend=None)
    assert abs(neg.amplitude[0] - 2.75) < 1e-12 and abs(abs(neg.phase[0]) - math.pi) < 1e-12
    assert amplitude_spectrum(t, np.full(64, 2.75)).amplitude.max() < 1e-12   # mean removed
    # the Nyquist line (-1)^n is a one-sided bin of its own: scaled by 1, not 2
    s = amplitude_spectrum(t, 0.6 * np.cos(math.pi * np.arange(64)))
    assert abs(s.amplitude[-1] - 0.6) < 1e-12 and s.amplitude[:-1].max() < 1e-12
    # DC with a tone: both read exactly
    t, dw = _grid(256)
    s = amplitude_spectrum(t, 1.5 + 0.5 * np.sin(3 * dw * t), detrend=None)
    assert abs(s.amplitude[0] - 1.5) < 1e-12 and abs(s.amplitude[3] - 0.5) < 1e-12
    assert abs(s.phase[3] + math.pi / 2) < 1e-12          # sin = cos(. - pi/2)


def test_linear_detrend_removes_a_ramp():
    t, _ = _grid(128)
    s = amplitude_spectrum(t, 3.0 - 2.0 * t, detrend="linear")
    assert s.amplitude.max() < 1e-12


def test_odd_harmonics_with_known_amplitudes():
    W = 1.3                                    # fundamental, rad/s
    T = 2 * math.pi / W
    t = np.arange(16 * 64) * (T / 64)          # 16 periods, 64 samples each
    amps = {1: 1.0, 3: 0.25, 5: 0.04}
    x = sum(a * np.cos(k * W * t + 0.1 * k) for k, a in amps.items())
    table = amplitude_spectrum(t, x).harmonic_content(W, max_order=7)
    for k, a in amps.items():
        assert abs(table.amplitude(k) - a) < 1e-12
        assert table[k].on_bin and table[k].kind == ("fundamental" if k == 1 else "superharmonic")
    for row in table:
        if (row.p, row.q) not in {(k, 1) for k in amps}:
            assert row.amplitude < 1e-12, row
    kinds = {(r.p, r.q): r.kind for r in table}
    assert kinds[(0, 1)] == "mean" and kinds[(1, 2)] == "subharmonic"
    assert kinds[(1, 3)] == "subharmonic" and kinds[(2, 3)] == "ultra-subharmonic"
    assert kinds[(3, 2)] == "ultra-subharmonic" and (2, 4) not in kinds   # lowest terms only
    assert [r.p / r.q for r in table] == sorted(r.p / r.q for r in table)
    # peaks: three lines, largest first, at 1, 3, 5 W
    peaks = amplitude_spectrum(t, x).peaks(n=10, rel_threshold=1e-6)
    assert len(peaks) == 3
    np.testing.assert_allclose([w for w, _ in peaks], [W, 3 * W, 5 * W], rtol=1e-12)
    np.testing.assert_allclose([a for _, a in peaks], [1.0, 0.25, 0.04], atol=1e-12)
    assert len(amplitude_spectrum(t, x).peaks(n=10, rel_threshold=0.1)) == 2
    assert table.as_dicts()[0]["kind"] == "mean" and "superharmonic" in str(table)
    assert [r.p for r in table.significant(1e-3)] == [1, 3, 5]


def test_off_bin_subharmonic_is_flagged():
    # 16 periods: W/3 is not a bin, W/2 is
    W = 1.0
    t = np.arange(16 * 32) * (2 * math.pi / W / 32)
    table = amplitude_spectrum(t, np.cos(W * t)).harmonic_content(W, max_order=2)
    assert table[(1, 2)].on_bin and not table[(1, 3)].on_bin


# -- windows ----------------------------------------------------------------------------
def test_hann_on_bin_exact_and_off_bin_scalloping_corrected():
    N = 1024
    t, dw = _grid(N)
    A = 1.7
    s = amplitude_spectrum(t, A * np.cos(100 * dw * t + 0.2), window="hann")
    assert s.window == "hann"
    assert abs(s.amplitude[100] - A) < 1e-12          # coherent gain corrected
    assert abs(s.phase[100] - 0.2) < 1e-12
    assert abs(s.amplitude[99] - A / 2) < 1e-12        # the hann main lobe: -6 dB neighbours
    for d in (0.1, 0.25, 0.37, 0.5):
        x = A * np.cos((100 + d) * dw * t + 0.2)
        w_raw, a_raw = amplitude_spectrum(t, x, window="hann").peaks(1)[0]
        # scalloping loss of hann: sinc(d) / (1 - d^2), at most 15.1 % (d = 1/2)
        assert a_raw == pytest.approx(A * np.sinc(d) / (1 - d * d), rel=2e-3)
        assert a_raw >= 0.84 * A
        w_ref, a_ref = amplitude_spectrum(t, x, window="hann").peaks(1, refine=True)[0]
        assert abs(a_ref - A) < 1e-3 * A
        assert abs(w_ref - (100 + d) * dw) < 1e-3 * dw
        # rectangular window: larger loss (up to 36 %), also corrected by refine
        w_rect, a_rect = amplitude_spectrum(t, x).peaks(1, refine=True)[0]
        assert abs(a_rect - A) < 2e-3 * A
        # flat-top: almost no scalloping even without correction
        assert abs(amplitude_spectrum(t, x, window="flattop").peaks(1)[0][1] - A) < 2e-3 * A


def test_custom_window_array():
    t, dw = _grid(256)
    w = np.hanning(257)[:-1]                    # periodic hann by hand
    s = amplitude_spectrum(t, np.cos(10 * dw * t), window=w)
    assert s.window == "custom" and abs(s.amplitude[10] - 1.0) < 1e-12


# -- forced responses -------------------------------------------------------------------
def test_forced_linear_oscillator_matches_steady_state():
    m, c, k, F, W = 1.0, 0.4, 4.0, 1.0, 1.5
    sdof = nv.LinearSDOF(m=m, c=c, k=k, F=F, omega=W)
    # zeta omega_n = 0.2 1/s; 80 periods = 335 s: the transient is e^-67 of its start
    s = steady_state_spectrum(sdof, [0.3, -0.2], n_transient=80, n_periods=8,
                              steps_per_period=32)
    ss = nv.steady_state(m, c, k, F, W)
    assert s.success and s.fundamental == pytest.approx(W)
    line = s.harmonic_content(max_order=5)
    assert abs(line.amplitude(1) - float(ss.amplitude)) < 1e-8
    # F sin(W t) gives X sin(W t - phi) = X cos(W t - phi - pi/2)
    assert abs(np.angle(np.exp(1j * (line[1].phase + float(ss.phase) + math.pi / 2)))) < 1e-7
    assert max(r.amplitude for r in line if r.p / r.q != 1) < 1e-8    # a linear system
    k_peak = int(np.argmax(s.amplitude))
    assert s.omega[k_peak] == pytest.approx(W) and k_peak == 8
    assert s.trajectory.t.size == 8 * 32
    assert s.trajectory.t[0] == pytest.approx(80 * 2 * math.pi / W)


def test_duffing_superharmonic_resonance():
    # x'' + 0.2 x' + x + x^3 = 2.5 cos(W t): the response amplitude ~1.25 stiffens the
    # oscillator to about omega ~ 1.7-1.8, so 3 W = 1.8 (W = 0.6) is a superharmonic
    # resonance of order 3: the 3W line is a large share of the fundamental.  At W = 0.45
    # (3 W = 1.35, off resonance) it is much weaker.
    ratios = {}
    for W in (0.6, 0.45):
        duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=2.5, omega=W)
        s = steady_state_spectrum(duff, [0.0, 0.0], n_transient=25, n_periods=6,
                                  steps_per_period=64, rtol=1e-9)
        h = s.harmonic_content(max_order=7, subharmonic_orders=(2, 3))
        a1 = h.amplitude(1)
        ratios[W] = h.amplitude(3) / a1
        # a symmetric oscillator on a T-periodic symmetric orbit: odd harmonics only ...
        assert max(h.amplitude(p) for p in (2, 4, 6)) < 1e-6 * a1
        # ... and no sub-harmonic content
        assert max(r.amplitude for r in h if r.q > 1) < 1e-6 * a1
    assert ratios[0.6] > 0.5
    assert ratios[0.45] < 0.3


def test_duffing_subharmonic_of_order_one_third():
    # x'' + 0.2 x' + x + x^3 = 8 cos(4 t): a response of period 3T coexists with the
    # T-periodic one (basins found with nvlib.attractors; checked here by its spectrum).
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=8.0, omega=4.0)
    sub = steady_state_spectrum(duff, [-3.0, -3.0], n_transient=60, n_periods=24,
                                steps_per_period=32)
    h = sub.harmonic_content(max_order=3, subharmonic_orders=(3,))
    assert h[(1, 3)].on_bin and h[(1, 3)].kind == "subharmonic"
    assert h.amplitude(1, 3) > h.amplitude(1) > 0.3          # the free oscillation at W/3
    assert h.amplitude(5, 3) > 1e-3 and h.amplitude(5, 3) > 100 * h.amplitude(2, 3)
    top = sub.peaks(2)
    assert top[0][0] == pytest.approx(4.0 / 3) and top[1][0] == pytest.approx(4.0)
    # the T-periodic response from another initial state: no 1/3 line
    per = steady_state_spectrum(duff, [-2.0, -3.0], n_transient=60, n_periods=24,
                                steps_per_period=32)
    hp = per.harmonic_content(max_order=3, subharmonic_orders=(3,))
    assert hp.amplitude(1, 3) < 1e-3 * hp.amplitude(1)


def test_escaping_response_is_reported():
    def rule(t, x, p):
        q, v = x
        return (v, q + np.cos(t))
    unstable = nv.System(rule, ("q", "v"), period=2 * math.pi)
    s = steady_state_spectrum(unstable, [1.0, 0.0], n_transient=10, n_periods=4)
    assert not s.success and s.status == "escaped" and np.isnan(s.amplitude).all()
    assert "escaped" in repr(s) and s.peaks() == []


def test_plot_returns_artists():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, dw = _grid(256)
    s = amplitude_spectrum(t, np.cos(8 * dw * t) + 0.1 * np.cos(24 * dw * t))
    fig, ax = plt.subplots()
    artists = s.plot(ax=ax, log=True, harmonics_of=8 * dw, max_harmonic=5)
    assert len(artists) == 1 + 5 and ax.get_yscale() == "log"
    assert s.plot(ax=ax) and s.harmonic_content(8 * dw, max_order=3).plot(ax=ax)
    assert "Spectrum(" in repr(s) and "HarmonicContent(" in repr(s.harmonic_content(8 * dw))


# -- bad input --------------------------------------------------------------------------
@pytest.mark.parametrize("t, x, kwargs, match", [
    (np.r_[0.0, 0.1, 0.2, 0.35, 0.4], np.zeros(5), {}, "uniformly"),
    (np.arange(8.0), np.zeros(7), {}, "same shape"),
    (np.arange(3.0), np.zeros(3), {}, "at least 4"),
    (np.arange(8.0), np.r_[np.zeros(7), np.nan], {}, "finite"),
    (np.r_[np.arange(7.0), np.nan], np.zeros(8), {}, "finite"),
    (np.arange(8.0)[::-1], np.zeros(8), {}, "increasing"),
    (np.zeros(8), np.zeros(8), {}, "increasing"),
    (np.arange(8.0), np.zeros((2, 8)), {}, "dimensional"),
    (np.arange(8.0), np.zeros(8), {"window": "kaiser"}, "window"),
    (np.arange(8.0), np.zeros(8), {"window": np.ones(5)}, "window"),
    (np.arange(8.0), np.zeros(8), {"detrend": "quadratic"}, "detrend"),
])
def test_amplitude_spectrum_bad_input(t, x, kwargs, match):
    with pytest.raises(ValueError, match=match):
        amplitude_spectrum(t, x, **kwargs)


def test_method_and_steady_state_bad_input():
    t, dw = _grid(64)
    s = amplitude_spectrum(t, np.cos(4 * dw * t))
    with pytest.raises(ValueError, match="fundamental"):
        s.harmonic_content()
    with pytest.raises(ValueError, match="fundamental"):
        s.harmonic_content(-1.0)
    with pytest.raises(ValueError, match="subharmonic_orders"):
        s.harmonic_content(dw, subharmonic_orders=(1,))
    with pytest.raises(ValueError, match="`n`"):
        s.peaks(n=0)
    with pytest.raises(ValueError, match="rel_threshold"):
        s.peaks(rel_threshold=2.0)
    with pytest.raises(ValueError, match="refine"):
        amplitude_spectrum(t, np.cos(4 * dw * t), window="blackman").peaks(refine=True)
    with pytest.raises(KeyError):
        s.harmonic_content(dw, max_order=2)[7]
    with pytest.raises(ValueError, match="periodically forced"):
        steady_state_spectrum(nv.Duffing(delta=0.1), [0.0, 0.0])
    forced = nv.Duffing(delta=0.1, gamma=0.5)
    for kwargs, match in [({"n_periods": 0}, "n_periods"), ({"steps_per_period": 3},
                          "steps_per_period"), ({"n_transient": -1}, "n_transient"),
                          ({"state": "z"}, "Unknown state")]:
        with pytest.raises(ValueError, match=match):
            steady_state_spectrum(forced, [0.0, 0.0], **kwargs)
    with pytest.raises(ValueError, match="x0"):
        steady_state_spectrum(forced, [0.0, np.nan])


def test_docstring_examples():
    assert doctest.testmod(spectra, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
