"""Lecture 33: damping identification and dry friction with sticking, against closed forms."""
import math

import numpy as np
import pytest

import nvlib as nv

EPS = 0.05


def _record(law, seed, noise=0.01):
    kw = {"viscous": dict(kv=1.0), "quadratic": dict(kv=0.0, kq=1.0),
          "coulomb": dict(kv=0.0, kc=1.0)}[law]
    m = nv.DecayLawOscillator(eps=EPS, **kw)
    extra = {"static_friction": EPS} if law == "coulomb" else {}
    tr = nv.simulate(m, [1.0, 0.0], 60.0, n_points=3001, **extra)
    rng = np.random.default_rng(seed)
    return tr.t, tr.x[0] + noise * rng.standard_normal(tr.t.size)


# true coefficients of x'' + D(x') + x = 0: c = 2 eps kv, c2 = eps kq, F = eps kc
TRUE = {"viscous": 2 * EPS, "quadratic": EPS, "coulomb": EPS}


@pytest.mark.parametrize("law", ["viscous", "quadratic", "coulomb"])
def test_identify_damping_picks_the_law_and_brackets_the_coefficient(law):
    t, x = _record(law, seed=2)
    res = nv.identify_damping(t, x)
    assert res.law == law
    assert res.contains(TRUE[law]), (res.interval, TRUE[law])
    assert res.interval[1] - res.interval[0] < 0.05 * TRUE[law]      # a useful interval
    assert res.omega == pytest.approx(1.0, abs=1e-2)
    # the other laws fit clearly worse
    others = [f.rms for k, f in res.fits.items() if k != law]
    assert min(others) > 3 * res.fit.rms


@pytest.mark.parametrize("law", ["viscous", "quadratic", "coulomb"])
def test_identify_damping_noise_free_is_accurate(law):
    t, x = _record(law, seed=0, noise=0.0)
    res = nv.identify_damping(t, x)
    assert res.law == law
    # viscous and Coulomb: the averaged law is exact; quadratic: first order in eps
    tol = {"viscous": 1e-3, "quadratic": 5e-3, "coulomb": 2e-3}[law]
    assert res.coefficient == pytest.approx(TRUE[law], rel=tol)


def test_identify_damping_of_an_analytic_viscous_decay_and_a_trajectory():
    t = np.linspace(0.0, 80.0, 8001)
    zeta = 0.02
    wd = math.sqrt(1 - zeta**2)
    x = np.exp(-zeta * t) * np.cos(wd * t)
    res = nv.identify_damping(t, x)
    assert res.law == "viscous"
    assert res.coefficient == pytest.approx(2 * zeta, rel=1e-4)
    assert res.omega == pytest.approx(wd, rel=1e-5)
    tr = nv.simulate(nv.LinearSDOF(m=1, c=2 * zeta, k=1), [1.0, 0.0], 80.0, n_points=8001)
    res = nv.identify_damping(tr)
    assert res.law == "viscous" and res.coefficient == pytest.approx(2 * zeta, rel=1e-4)
    assert "viscous" in repr(res) and res.plot()


def test_identify_damping_bad_records():
    t = np.linspace(0.0, 60.0, 3001)
    x = np.exp(-0.05 * t) * np.cos(t)
    with pytest.raises(ValueError, match="`x`.*NaN"):
        nv.identify_damping(t, np.where(t > 30, np.nan, x))
    with pytest.raises(ValueError, match="`x` is too short"):
        nv.identify_damping(t[:10], x[:10])
    with pytest.raises(ValueError, match="`x` is too short"):
        nv.identify_damping(t[:300], x[:300])              # 6 s: under two cycles
    with pytest.raises(ValueError, match="`x` is not decaying"):
        nv.identify_damping(t, np.cos(t))
    with pytest.raises(ValueError, match="`x` is not decaying"):
        nv.identify_damping(t, np.exp(0.02 * t) * np.cos(t))
    with pytest.raises(ValueError, match="`t`"):
        nv.identify_damping(t[::-1], x)
    with pytest.raises(ValueError, match="`laws`"):
        nv.identify_damping(t, x, laws=("hysteretic",))
    with pytest.raises(ValueError, match="`confidence`"):
        nv.identify_damping(t, x, confidence=1.5)


@pytest.mark.parametrize("a0, fs", [(1.0, 0.05), (1.03, 0.05), (0.8, 0.12), (-0.7, 0.05)])
def test_sticking_against_the_exact_coulomb_decay(a0, fs):
    m = nv.DecayLawOscillator(eps=EPS, kv=0.0, kc=1.0)            # F/k = eps = 0.05
    tr = nv.simulate(m, [a0, 0.0], 40.0, static_friction=fs)
    n, t_stuck, u_stuck = m.coulomb_sticking(a0, fs)
    # closed form: the amplitude drops by 2F/k a half cycle (4F/k a cycle), each lasting pi
    assert n == math.ceil((abs(a0) - fs) / (2 * EPS) - 1e-12)
    assert tr.status == "stuck" and tr.success
    assert tr.t_stuck == pytest.approx(t_stuck, abs=1e-6)
    assert tr.final_state[0] == pytest.approx(u_stuck, abs=1e-7)
    assert abs(tr.final_state[0]) <= fs + 1e-9 and tr.final_state[1] == 0.0
    # it stays there: every sample after t_stuck is the stuck state
    after = tr.t >= t_stuck
    assert np.all(tr.x[0, after] == tr.final_state[0])
    assert tr.t[-1] == pytest.approx(40.0)


def test_sticking_at_rest_inside_the_band_and_breakaway_under_forcing():
    m = nv.DecayLawOscillator(eps=EPS, kv=0.0, kc=1.0)
    tr = nv.simulate(m, [0.04, 0.0], 10.0, static_friction=0.05)
    assert tr.status == "stuck" and tr.t_stuck == 0.0 and np.all(tr.x[0] == 0.04)
    # a time-dependent force that exceeds static friction breaks the mass free (stick-slip)
    sys = nv.System(lambda t, x, p: (x[1], -x[0] - 0.05 * np.sign(x[1]) + 0.2 * np.sin(t)),
                    states=("x", "v"))
    tr = nv.simulate(sys, [0.0, 0.0], 3.0, static_friction=0.1)
    assert tr.extras["t_slip"][0] == pytest.approx(math.asin(0.5), abs=1e-8)
    assert tr.x[0, -1] != 0.0


def test_sticking_bad_input():
    m = nv.DecayLawOscillator(eps=EPS, kv=0.0, kc=1.0)
    with pytest.raises(ValueError, match="static_friction"):
        nv.simulate(m, [1.0, 0.0], 10.0, static_friction=-0.1)
    with pytest.raises(ValueError, match="velocity"):
        nv.simulate(m, [1.0, 0.0], 10.0, static_friction=0.1, velocity="w")
    with pytest.raises(ValueError, match="kc"):
        nv.DecayLawOscillator(kc=-1.0)
    with pytest.raises(ValueError, match="static_friction"):
        m.coulomb_sticking(1.0, 0.01)                 # below the kinetic level
    with pytest.raises(ValueError, match="kv"):
        nv.DecayLawOscillator(eps=EPS, kv=1.0, kc=1.0).averaged_amplitude(1.0, 1.0)


def test_averaged_amplitude_closed_forms():
    t = np.array([0.0, 10.0])
    assert nv.DecayLawOscillator(eps=0.1, kv=1.0).averaged_amplitude(t, 1.0)[1] == pytest.approx(math.exp(-1))
    assert nv.DecayLawOscillator(eps=0.1, kv=0, kq=1.0).averaged_amplitude(t, 1.0)[1] == pytest.approx(
        1 / (1 + 4 / (3 * math.pi)))
    assert nv.DecayLawOscillator(eps=0.1, kv=0, kc=1.0).averaged_amplitude(t, 1.0)[1] == pytest.approx(
        1 - 2 / math.pi)


def test_free_decay_closed_forms_against_simulation():
    t = np.linspace(0.0, 30.0, 1501)
    m = nv.DecayLawOscillator(eps=EPS, kv=0.0, kc=1.0)
    tr = nv.simulate(m, [0.93, 0.0], 30.0, t_eval=t, static_friction=0.08)
    assert np.max(np.abs(m.free_decay(t, 0.93, 0.08) - tr.x[0])) < 1e-7
    rev = tr.extras["t_reversal"]
    np.testing.assert_allclose(rev, math.pi * np.arange(1, rev.size + 1), atol=1e-7)
    v = nv.DecayLawOscillator(eps=EPS, kv=1.0)
    tr = nv.simulate(v, [1.0, 0.0], 30.0, t_eval=t, rtol=1e-11, atol=1e-13)
    assert np.max(np.abs(v.free_decay(t, 1.0) - tr.x[0])) < 1e-8


def test_identify_damping_of_a_stuck_trajectory_and_the_peaks():
    m = nv.DecayLawOscillator(eps=EPS, kv=0.0, kc=1.0)
    tr = nv.simulate(m, [1.0, 0.0], 60.0, n_points=3001, static_friction=EPS)
    res = nv.identify_damping(tr, observe="u")
    assert res.law == "coulomb" and res.coefficient == pytest.approx(EPS, rel=2e-3)
    tp, ap, omega = nv.decay_peaks(tr)
    # exact Coulomb turning points: a_n = 1 - 2 n eps at t_n = n pi (while above the noise cut)
    n = np.round(tp / math.pi)
    np.testing.assert_allclose(ap, 1 - 2 * EPS * n, atol=2e-3)
    assert omega == pytest.approx(1.0, abs=2e-3)
