"""Routes to chaos (nvlib.routes) against closed forms and published values."""
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib import routes

#: Period-doubling points of the logistic map (r1 = 3 and r2 = 1 + sqrt 6 exactly; the
#: others from the literature, e.g. Briggs 1991, OEIS A086181 for r3).
LOGISTIC_PD = [3.0, 1 + math.sqrt(6), 3.5440903596, 3.5644072661, 3.5687594195, 3.5696916098]
DUFFING = dict(delta=0.3, alpha=-1.0, beta=1.0, omega=1.2)


def test_feigenbaum_delta_needs_three_points():
    with pytest.raises(ValueError, match="values"):
        nv.feigenbaum_delta([3.0, 3.4])
    with pytest.raises(ValueError, match="values"):
        nv.feigenbaum_ratios([3.0])
    r = nv.feigenbaum_ratios([0.0, 1.0, 1.25, 1.3125])
    assert np.allclose(r, [4.0, 4.0]) and nv.feigenbaum_delta([0.0, 1.0, 1.25]) == 4.0


@pytest.fixture(scope="module")
def logistic_cascade():
    return nv.period_doubling_cascade(nv.LogisticMap(r=2.8), "r", [0.5], (2.8, 3.57),
                                      n_doublings=6)


def test_logistic_period_doubling_points(logistic_cascade):
    pd = logistic_cascade
    assert pd.success and list(pd.periods) == [1, 2, 4, 8, 16, 32]
    assert abs(pd.values[0] - 3.0) < 1e-10 and abs(pd.values[1] - (1 + math.sqrt(6))) < 1e-10
    assert np.allclose(pd.values, LOGISTIC_PD, atol=2e-10, rtol=0)
    assert np.allclose(pd.multipliers[0].real, -1.0, atol=1e-8)          # the condition itself
    # the last ratio (from r4, r5, r6) is within 0.1 % of Feigenbaum's delta
    assert abs(pd.delta / nv.FEIGENBAUM_DELTA - 1) < 1e-3
    assert abs(pd.ratios[0] - 4.7514) < 1e-4 and pd.ratios.size == 4


def test_logistic_superstable_points_interleave(logistic_cascade):
    """Independent cross-check: the superstable parameters R_n, where x = 1/2 lies on the
    period-2^n orbit (f^(2^n)(1/2) = 1/2), lie between successive period doublings and
    give the same delta."""
    from scipy.optimize import brentq

    def f_iter(r, n):
        x = 0.5
        for _ in range(2**n):
            x = r * x * (1 - x)
        return x - 0.5

    pd = logistic_cascade.values
    R = [2.0] + [brentq(f_iter, pd[n - 1] + 1e-12, pd[n] - 1e-12, args=(n,), xtol=1e-15)
                 for n in range(1, 6)]
    assert abs(R[1] - (1 + math.sqrt(5))) < 1e-12
    assert all(pd[n - 1] < R[n] < pd[n] for n in range(1, 6))
    assert abs(nv.feigenbaum_delta(R) / nv.FEIGENBAUM_DELTA - 1) < 2e-3


def test_duffing_cascade_delta_within_five_percent():
    duff = nv.Duffing(gamma=0.2, **DUFFING)
    pd = nv.period_doubling_cascade(duff, "gamma", [1.0, 0.0], (0.2, 0.3), n_doublings=4,
                                    steps_per_period=256)
    assert pd.success and list(pd.periods) == [1, 2, 4, 8]
    assert np.all(np.diff(pd.values) > 0) and 0.26 < pd.values[0] < 0.27
    assert abs(pd.delta / nv.FEIGENBAUM_DELTA - 1) < 0.05
    assert np.allclose(pd.multipliers[0].real, -1.0, atol=1e-7)
    # independent check of the first point: shooting with solve_ivp (DOP853) there
    orb = nv.shoot(duff.with_params(gamma=float(pd.values[0])), pd.states[:, 0])
    assert orb.success and abs(np.min(orb.floquet.multipliers.real) + 1) < 1e-4


def test_period_doubling_rejects_bad_input():
    with pytest.raises(ValueError, match="system"):
        nv.period_doubling_cascade(nv.VanDerPol(), "eps", [1.0, 0.0], (0.1, 1.0))
    with pytest.raises(ValueError, match="n_doublings"):
        nv.period_doubling_cascade(nv.LogisticMap(), "r", [0.5], (2.8, 3.57), n_doublings=0)
    with pytest.raises(ValueError, match="lam_range"):
        nv.period_doubling_cascade(nv.LogisticMap(), "r", [0.5], (2.8, 2.8))


def test_sine_circle_map_zero_tongue_closed_form():
    """The 0/1 tongue of theta -> theta + Omega - K/(2 pi) sin(2 pi theta) is exactly
    |Omega| <= K/(2 pi) (a fixed point exists iff sin(2 pi theta) = 2 pi Omega / K)."""
    K = 0.6
    Om = np.linspace(-0.15, 0.15, 601)
    st = nv.devils_staircase(nv.SineCircleMap(K=K), "Omega", Om, n_transient=2000, n_record=4000)
    lo, hi = st.plateau(0, 1)
    h = Om[1] - Om[0]
    assert abs(hi - K / (2 * np.pi)) <= h and abs(lo + K / (2 * np.pi)) <= h
    assert np.all(np.abs(st.rho[np.abs(Om) < K / (2 * np.pi) - h]) < 1e-12)
    # the staircase is monotone and odd in Omega
    assert np.all(np.diff(st.rho) >= -1e-3) and np.allclose(st.rho, -st.rho[::-1], atol=2e-3)
    half = nv.rotation_numbers(nv.SineCircleMap(K=K), {"Omega": [0.5]}, n_record=1000).rho
    assert abs(half[0] - 0.5) < 1e-12


def test_forced_van_der_pol_locking_width_against_averaging():
    """x'' - eps (1 - x^2) x' + x = F cos(Omega t): first-order averaging with the amplitude
    at its free value 2 (F << eps) gives Adler's phase equation
    beta' = -(Omega^2 - 1)/(2 Omega) - F cos(beta)/(4 Omega), locked iff
    |Omega^2 - 1| <= F/2: width F/2 in Omega; the centre is the free frequency
    1 - eps^2/16 (second order)."""
    eps, F = 0.2, 0.02
    Om = np.linspace(0.985, 1.01, 251)
    st = nv.devils_staircase(nv.ForcedVanDerPol(eps=eps, F=F), "Omega", Om, n_transient=300,
                             n_record=600)
    lo, hi = st.plateau(1, 1)
    assert abs((hi - lo) / (F / 2) - 1) < 0.05
    assert abs(0.5 * (lo + hi) - (1 - eps**2 / 16)) < 3e-4
    assert st.plateaus(max_denominator=4) == [(1, 1, lo, hi)]
    assert np.all(np.diff(st.rho) < 1e-3)                    # rho = omega/Omega falls with Omega


def test_quasi_periodic_response_has_two_incommensurate_lines():
    eps, F, Om = 0.2, 0.1, 1.2                                  # outside the 1:1 tongue
    vdp = nv.ForcedVanDerPol(eps=eps, F=F, Omega=Om)
    rho = nv.rotation_numbers(vdp, {"Omega": [Om]}, n_record=600).rho[0]
    assert 0.75 < rho < 0.9
    T = 2 * np.pi / Om
    run = nv.simulate(vdp, [2.0, 0.0], (200 * T, 456 * T), n_points=256 * 32 + 1, rtol=1e-9,
                      atol=1e-11)
    spec = nv.amplitude_spectrum(run.t[:-1], run["x"][:-1], window="hann")
    w = np.array([om for om, _ in spec.peaks(n=2, refine=True)])
    res = spec.resolution
    assert np.min(np.abs(w - Om)) < res                         # the forcing line
    assert np.min(np.abs(w - rho * Om)) < 2 * res               # the oscillator's own line
    # and their ratio is no simple fraction: rho is not within 1e-3 of p/q, q <= 10
    assert all(abs(rho - round(rho * q) / q) > 1e-3 for q in range(1, 11))


def test_rotation_numbers_numpy_fallback_matches(monkeypatch):
    vdp = nv.ForcedVanDerPol(eps=0.5, F=0.3)
    par = {"Omega": np.array([0.8, 1.0, 1.7]), "F": np.array([0.3, 0.3, 0.0])}
    fast = nv.rotation_numbers(vdp, par, n_transient=5, n_record=30).rho
    monkeypatch.setenv("NVLIB_DISABLE_NUMBA", "1")
    slow = nv.rotation_numbers(vdp, par, n_transient=5, n_record=30).rho
    assert np.allclose(fast, slow, atol=1e-9)


def test_arnold_tongues_widen_with_forcing():
    vdp = nv.ForcedVanDerPol(eps=0.2)
    tg = nv.arnold_tongues(vdp, ("Omega", "F"), (np.linspace(0.9, 1.1, 41), [0.02, 0.08]),
                           n_transient=200, n_record=240)
    lo, hi = tg.boundaries(1, 1)
    width = hi - lo
    assert tg.rho.shape == (2, 41) and width[1] > 3 * width[0]
    assert abs(width[1] / 0.04 - 1) < 0.15                      # about F/2 (grid 0.005)
    with pytest.raises(ValueError, match="param"):
        nv.arnold_tongues(vdp, "Omega", (np.ones(2), np.ones(2)))


def test_rotation_numbers_bad_input():
    with pytest.raises(ValueError, match="params"):
        nv.rotation_numbers(nv.ForcedVanDerPol(F=0.1), {"nope": [1.0]})
    with pytest.raises(ValueError, match="steps_per_period"):
        nv.rotation_numbers(nv.ForcedVanDerPol(F=0.1), {"Omega": [1.0]}, steps_per_period=2)


def test_type_one_intermittency_exponent():
    rc = 1 + math.sqrt(8)
    eps = np.geomspace(1e-7, 1e-4, 6)
    res = nv.intermittency_scaling(nv.LogisticMap(), "r", rc - eps, rc, tol=1e-2,
                                   n_iter=200_000)
    assert abs(res.exponent + 0.5) < 0.05                       # Pomeau-Manneville: -1/2
    assert np.all(np.diff(res.mean_length) < 0) and np.all(res.n_phases > 50)
    with pytest.raises(ValueError, match="critical"):
        nv.intermittency_scaling(nv.LogisticMap(), "r", [rc, rc - 1e-5], rc)


def test_two_well_duffing_attractors_merge():
    duff = nv.Duffing(gamma=0.3, **DUFFING)
    X0 = np.array([[1.0, 1.1, 0.9], [0.0, 0.1, -0.1]])
    g = np.linspace(0.296, 0.304, 17)
    m = nv.attractor_merging(duff, "gamma", g, X0, n_record=800, n_bisect=6)
    below, above = g < 0.3, g > 0.3015
    assert np.all(m.fraction[below] == 1.0) and np.all(m.switches[below] == 0)
    assert np.all(np.abs(m.fraction[above] - 0.5) < 0.15)
    assert 0.300 < m.bracket[0] < m.bracket[1] < 0.3015
    assert m.bracket[1] - m.bracket[0] < 0.0005 / 2**5


def test_chaos_survey_exponent_against_floquet():
    duff = nv.Duffing(gamma=0.3, **DUFFING)
    g = np.linspace(0.25, 0.35, 11)
    sv = nv.chaos_survey(duff, "gamma", g, [1.0, 0.0], n_transient=300, n_record=64,
                         n_lyapunov=200)
    assert sv.points.shape == (11, 64, 2) and sv.x.shape[0] == 2 and sv.spectra.shape[1] == 11
    i = sv.index(0.26)                                         # period 1 there
    orb = nv.shoot(duff.with_params(gamma=float(g[i])), sv.points[i, -1])
    lam_floquet = np.log(np.max(np.abs(orb.floquet.multipliers))) / orb.period
    assert orb.success and abs(sv.lyapunov[i] - lam_floquet) < 1e-4
    assert sv.lyapunov[sv.index(0.32)] > 0.05                  # cross-well chaos
    with pytest.raises(ValueError, match="gamma"):
        sv.index(0.5)


def test_survey_numpy_fallback_matches(monkeypatch):
    duff = nv.Duffing(gamma=0.3, **DUFFING)
    g = np.array([0.26, 0.32])
    kw = dict(n_transient=50, n_record=8, n_lyapunov=20, steps_per_period=32, sample_every=4)
    fast = nv.chaos_survey(duff, "gamma", g, [1.0, 0.0], **kw)
    monkeypatch.setenv("NVLIB_DISABLE_NUMBA", "1")
    slow = nv.chaos_survey(duff, "gamma", g, [1.0, 0.0], **kw)
    assert np.allclose(fast.lyapunov, slow.lyapunov, atol=1e-8)
    assert np.allclose(fast.points, slow.points, atol=1e-8)
