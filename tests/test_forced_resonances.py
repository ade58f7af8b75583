"""nvlib.hard_excitation (lectures 36-37): hard-forcing resonances and forced van der Pol
entrainment against closed forms, and bad input."""
import math

import numpy as np
import pytest

import nvlib as nv

MU, AL = 0.01, 0.05


def _B(st):
    return 0.5 * st.amplitude * np.exp(1j * st.phase)


def test_model_rule():
    osc = nv.HardForcedOscillator(omega0=2.0, mu=0.1, alpha2=0.3, alpha3=0.5, F=1.5, Omega=3.0)
    x, v, t = 0.7, -0.4, 0.9
    acc = 1.5 * math.cos(3 * t) - 0.2 * v - 4 * x - 0.3 * x**2 - 0.5 * x**3
    assert np.allclose(osc.rhs(t, [x, v]), [v, acc])
    assert osc.period == pytest.approx(2 * math.pi / 3)


@pytest.mark.parametrize("kind,n,kw,W", [("superharmonic", 3, dict(alpha3=AL, F=1.0), 0.34),
                                         ("subharmonic", 3, dict(alpha3=AL, F=6.0), 3.2),
                                         ("superharmonic", 2, dict(alpha2=0.05, alpha3=0.02, F=0.5), 0.51),
                                         ("subharmonic", 2, dict(alpha2=0.05, alpha3=0.02, F=3.0), 2.02)])
def test_steady_states_are_fixed_points(kind, n, kw, W):
    res = nv.hard_resonance(kind, n, mu=MU, **kw)
    states = res.steady_states(W)
    assert states and any(s.amplitude > 0 for s in states)
    for s in states:
        assert abs(res.slow_flow(_B(s), W)) < 1e-10
        L = float(res.Lambda(W))
        assert s.Lambda == pytest.approx(L)
        assert s.x0[0] == pytest.approx(s.amplitude * math.cos(s.phase) + 2 * L)


def test_superharmonic_peak_on_backbone():
    # Lambda at the resonant Omega: a_max = alpha Lambda^3/(mu omega0) on
    # sigma = 3 alpha (8 Lambda^2 + a^2)/(8 omega0)  (Nayfeh & Mook 4.1.40)
    res = nv.hard_resonance("superharmonic", mu=MU, alpha3=AL, F=1.0, Lambda_at="resonance")
    L = 9 / 16
    a_max = AL * L**3 / MU
    sig = 3 * AL * (8 * L**2 + a_max**2) / 8
    W = (1 + sig) / 3
    amps = res.steady_states(W)
    assert max(s.amplitude for s in amps) == pytest.approx(a_max, rel=1e-6)


def test_superharmonic_matches_primary_form_far_from_peak():
    # far below resonance a ~ alpha Lambda^3 / (omega0 |sigma - 3 alpha Lambda^2/omega0|)
    res = nv.hard_resonance("superharmonic", mu=1e-4, alpha3=AL, F=1.0, Lambda_at="resonance")
    L = 9 / 16
    W = 0.25
    sig = 3 * W - 1
    (s,) = res.steady_states(W)
    approx = AL * L**3 / abs(sig - 3 * AL * L**2 - 3 * AL * s.amplitude**2 / 8)
    assert s.amplitude == pytest.approx(approx, rel=1e-4) and s.stable


def test_subharmonic_threshold_closed_form():
    # Eq. 15.7: sigma_min = 63 alpha Lambda^2/(8 omega0) + 2 mu^2 omega0/(alpha Lambda^2)
    F = 6.0
    res = nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=F, Lambda_at="resonance")
    L = -F / 16
    smin = 63 * AL * L**2 / 8 + 2 * MU**2 / (AL * L**2)
    above, below = res.steady_states(3 + smin + 1e-6), res.steady_states(3 + smin - 1e-6)
    assert len(above) == 3 and len(below) == 1 and below[0].amplitude == 0
    trivial, lower, upper = above
    assert trivial.stable and upper.stable
    lo, mid, hi = res.steady_states(3 + 2 * smin)
    assert not mid.stable and hi.stable and lo.stable


def test_existence_boundary_and_tip():
    res = nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=1.0)
    tip = res.threshold_frequency()
    assert tip == pytest.approx(3 + math.sqrt(63) * MU)
    lo, hi = res.existence_boundary(3.2)
    for F, inside in ((0.98 * lo, False), (1.02 * lo, True), (0.98 * hi, True), (1.02 * hi, False)):
        assert bool(res.exists(3.2, F)) is inside
    assert np.isnan(res.existence_boundary(tip - 1e-4)[0])
    # the two boundaries meet at the tip: Lambda^2 = 4 omega0 sqrt(63) mu / (63 alpha)
    lo_t, hi_t = res.existence_boundary(tip + 1e-9)
    L2 = 4 * math.sqrt(63) * MU / (63 * AL)
    assert lo_t == pytest.approx(hi_t, rel=1e-3)
    assert lo_t == pytest.approx(2 * (tip**2 - 1) * math.sqrt(L2), rel=1e-3)
    soft = nv.hard_resonance("subharmonic", mu=MU, alpha3=-AL, F=1.0)
    assert soft.threshold_frequency() == pytest.approx(3 - math.sqrt(63) * MU)
    assert bool(soft.exists(2.8, 6.0)) and not bool(soft.exists(3.2, 6.0))


def test_quadratic_cases_closed_form():
    a2, a3, F, W = 0.05, 0.02, 3.0, 2.02
    sub = nv.hard_resonance("subharmonic", 2, mu=MU, alpha2=a2, alpha3=a3, F=F)
    L = F / (2 * (1 - W**2))
    sig = W - 2
    root = math.sqrt((a2 * L)**2 - MU**2)
    r = [(8 / (3 * a3)) * (sig / 2 + sgn * root - 3 * a3 * L**2) for sgn in (1, -1)]
    expect = sorted(math.sqrt(x) for x in r if x > 0)
    got = [s.amplitude for s in sub.steady_states(W) if s.amplitude > 0]
    assert np.allclose(got, expect, rtol=1e-8)
    F = 0.5
    sup = nv.hard_resonance("superharmonic", 2, mu=MU, alpha2=a2, alpha3=0.0, F=F,
                            Lambda_at="resonance")
    L = F / (2 * (1 - 0.25))
    # like primary resonance with f = 2 alpha2 Lambda^2: peak alpha2 Lambda^2/(mu omega0)
    peak = max(max(s.amplitude for s in sup.steady_states(w)) for w in np.linspace(0.49, 0.52, 3001))
    assert peak == pytest.approx(a2 * L**2 / MU, rel=1e-4)


def test_response_curve_and_coefficients():
    res = nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=6.0)
    rc = res.response_curve(np.linspace(3.0, 3.4, 81))
    assert isinstance(rc, nv.ResponseCurve) and rc.n_states.max() == 3 and rc.n_states.min() == 1
    (fold,) = rc.special("fold")
    assert 3.0 < fold.value < 3.4 and fold.amplitude > 0
    st = res.stable_response(3.2)
    z = st.coefficients(5)
    assert z[1] == pytest.approx(st.amplitude * math.cos(st.phase))
    assert z[5] == pytest.approx(2 * st.Lambda)
    hb = nv.solve_harmonic_balance(res.system(3.2), 3.2, n_harmonics=9, x0=st.coefficients(9),
                                   subharmonic=3)
    assert hb.success and abs(hb.amplitude(1) / st.amplitude - 1) < 0.03
    assert abs(hb.amplitude(3) / (2 * abs(st.Lambda)) - 1) < 0.03


def test_harmonic_map_small_grid():
    res = nv.hard_resonance("subharmonic", mu=0.02, alpha3=0.2, F=4.0)
    m = nv.harmonic_map(res.system(3.3), ([3.1, 3.3], [4.0]), x0_amplitude=3.0, n_transient=150)
    assert m.exists.tolist() == [[False, True]] and m.success
    assert abs(m.component[0, 1] / res.stable_response(3.3).amplitude - 1) < 0.05
    pred = res.exists(*np.meshgrid(*m.values))
    assert m.agreement(pred) == 1.0 and m.mismatch_distance(pred) == 0
    with pytest.raises(ValueError, match="`n_record`"):
        nv.harmonic_map(res.system(3.3), ([3.3], [4.0]), n_record=5)
    with pytest.raises(ValueError, match="`values"):
        nv.harmonic_map(res.system(3.3), [3.3])
    with pytest.raises(ValueError, match="`predicted`"):
        m.agreement(np.zeros((2, 2), bool))


def test_entrainment_closed_form():
    ent = nv.entrainment(0.1)
    # the lower of the saddle-node (rho+ in [2/3, 1]) and Hopf (rho = 1/2) curves
    W = np.linspace(0.9, 1.1, 2001)
    D, _ = ent.scaled(W, 0.0)
    Fb = ent.locking_boundary(W)
    G = (Fb / (2 * 0.1))**2
    assert np.all(np.diff(G[W > 1]) > 0) and ent.locking_boundary(1.0) == 0.0
    k = np.argmin(np.abs(D - 0.5))          # at |Delta| = 1/2: saddle-node rho+ = 5/6
    assert G[k] == pytest.approx(2 * (5 / 6)**2 / 6, abs=2e-3)
    # just above the boundary a stable locked state exists, just below none
    for w in (0.97, 1.02, 1.06):
        fb = ent.locking_boundary(w)
        assert any(s["stable"] for s in ent.states(w, 1.001 * fb))
        assert not any(s["stable"] for s in ent.states(w, 0.999 * fb))
    big = np.abs(D) > 0.6
    assert np.allclose(G[big], 0.5 * (D[big]**2 + 0.25))
    # a locked state satisfies the averaged equations
    s = ent.locked_state(1.03, 0.2)
    a, phi, Om = s["amplitude"], s["phase"], 1.03
    assert abs(0.05 * a * (1 - a * a / 4) - 0.2 / 2 * math.sin(phi)) < 1e-12
    assert abs(-(Om - 1) * a - 0.2 / 2 * math.cos(phi)) < 1e-12
    # far outside the tongue the free oscillation runs at omega0: rho -> omega0 / Omega
    assert ent.rotation_number(1.2, 1e-3) == pytest.approx(1 / 1.2, abs=1e-6)
    assert ent.rotation_number(1.0, 0.05) == 1.0
    assert bool(ent.locked(1.03, 0.2)) and not bool(ent.locked(1.1, 0.05))
    with pytest.raises(ValueError, match="`Omega`.*`F`"):
        ent.locked_state(1.1, 0.05)


def test_bad_input():
    with pytest.raises(ValueError, match="`kind`"):
        nv.hard_resonance("primary", mu=MU, alpha3=AL, F=1.0)
    with pytest.raises(ValueError, match="`n`"):
        nv.hard_resonance("subharmonic", 4, mu=MU, alpha3=AL, F=1.0)
    with pytest.raises(ValueError, match="`alpha3`"):
        nv.hard_resonance("subharmonic", mu=MU, F=1.0)
    with pytest.raises(ValueError, match="`alpha2`"):
        nv.hard_resonance("superharmonic", 2, mu=MU, alpha3=AL, F=1.0)
    with pytest.raises(ValueError, match="`alpha3`"):
        nv.hard_resonance("subharmonic", 2, mu=MU, alpha2=AL, F=1.0)
    with pytest.raises(ValueError, match="`F`"):
        nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=0.0)
    with pytest.raises(ValueError, match="`mu`"):
        nv.hard_resonance("subharmonic", mu=-1.0, alpha3=AL, F=1.0)
    with pytest.raises(ValueError, match="`Lambda_at`"):
        nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=1.0, Lambda_at="x")
    sub = nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=6.0)
    with pytest.raises(ValueError, match="`Omega`"):
        sub.steady_states(1.0)
    with pytest.raises(ValueError, match="`Omega`.*`F`.*exists for F in"):
        nv.hard_resonance("subharmonic", mu=MU, alpha3=AL, F=1.0).stable_response(3.2)
    with pytest.raises(ValueError, match="needs Omega >="):
        sub.stable_response(3.05)
    with pytest.raises(ValueError, match="`eps`"):
        nv.entrainment(0.0)


def test_compare_regions():
    pred = np.zeros((6, 6), bool)
    pred[:, 3:] = True
    sim = pred.copy()
    assert nv.compare_regions(sim, pred) == (1.0, 0)
    sim[2, 2] = True                                    # next to the boundary
    agree, far = nv.compare_regions(sim, pred)
    assert agree == pytest.approx(35 / 36) and far == 0
    sim[0, 0] = True                                    # two cells from the boundary cells
    assert nv.compare_regions(sim, pred)[1] == 2
    with pytest.raises(ValueError, match="`simulated`"):
        nv.compare_regions(sim[:3], pred)


def test_rotation_number_array_and_bad_input():
    ent = nv.entrainment(0.1)
    W = np.array([0.9, 1.0, 1.12])
    rho = ent.rotation_number(W, 0.1)
    assert rho.shape == (3,) and rho[1] == 1.0 and rho[0] > 1 > rho[2]
    with pytest.raises(ValueError, match="`Omega`"):
        ent.rotation_number([-1.0], 0.1)


def test_harmonic_map_executor_matches_serial():
    from concurrent.futures import ThreadPoolExecutor
    sys_ = nv.HardForcedOscillator(mu=0.02, alpha3=0.2)
    grid = ([3.2, 3.3, 3.4], [2.0, 4.0])
    serial = nv.harmonic_map(sys_, grid, x0_amplitude=3.0, n_transient=60)
    with ThreadPoolExecutor(2) as ex:
        threaded = nv.harmonic_map(sys_, grid, x0_amplitude=3.0, n_transient=60, executor=ex)
    assert np.array_equal(serial.component, threaded.component)
    assert serial.component.shape == (2, 3)
