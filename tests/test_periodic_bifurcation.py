"""Periodic response (lectures 25-26): limit-cycle continuation, branch switching at period
doubling and symmetry breaking, Neimark-Sacker, the Poincare map as a system, and Floquet
multipliers at the folds -- against closed forms, published values and independent methods
(simulation, quadrature, harmonic balance, scipy's Mathieu characteristic values)."""
import numpy as np
import pytest

import nvlib as nv


def half_period_image(system, u):
    """phi_{T/2}(u): the orbit half a forcing period later."""
    T = system.period
    return nv.simulate(system, u, (0.0, T / 2), t_eval=[T / 2], rtol=1e-11, atol=1e-12).final_state


def period_image(system, u, m=1):
    T = m * system.period
    return nv.simulate(system, u, (0.0, T), t_eval=[T], rtol=1e-11, atol=1e-12).final_state


# -- limit cycles of autonomous systems -------------------------------------------------
@pytest.fixture(scope="module")
def vdp_small_eps():
    return nv.continue_limit_cycles(nv.VanDerPol(eps=0.3), "eps", [2.0, 0.0], (0.02, 0.3),
                                    period_guess=6.4, phase_index="v", direction=-1,
                                    ds=0.05, ds_max=0.05)


def test_van_der_pol_amplitude_and_period_tend_to_the_lindstedt_values(vdp_small_eps):
    br = vdp_small_eps
    assert br.success and br.status == "lam_range reached" and br.kind == "periodic"
    assert br.u.shape == (3, br.n_points) and br.state_names == ("x", "v", "T")
    assert br.problem["type"] == "limit cycle"
    eps, A, T = br.lam, br.u[0], br.u[-1]
    np.testing.assert_allclose(br.u[1], 0.0, atol=1e-12)             # the section v = 0
    # Lindstedt-Poincare: omega = 1 - eps^2/16 + 17 eps^4/3072, amplitude 2 + O(eps^2)
    lp2 = 2 * np.pi * (1 + eps**2 / 16)
    assert np.all(np.abs(T - lp2) < 2 * np.pi * 3e-3 * eps**4)
    second = (T / (2 * np.pi) - 1) / eps**2
    assert abs(second[np.argmin(eps)] - 1 / 16) < 1e-5
    assert np.all(np.abs(A - 2) < 0.1 * eps**2) and abs(A[np.argmin(eps)] - 2) < 1e-4
    # one non-trivial multiplier, by Liouville exp(int eps (1 - x^2) dt) ~ exp(-2 pi eps)
    assert br.eigenvalues.shape == (1, br.n_points) and br.stable.all()
    k = int(np.argmax(eps))
    run = nv.simulate(nv.VanDerPol(eps=eps[k]), br.u[:2, k], T[k], n_points=20001,
                      rtol=1e-11, atol=1e-12)
    from scipy.integrate import trapezoid
    liouville = np.exp(trapezoid(eps[k] * (1 - run["x"] ** 2), run.t))
    assert abs(br.eigenvalues[0, k].real - liouville) < 1e-6 * liouville + 1e-9


def test_van_der_pol_period_at_eps_1_and_at_large_eps_against_simulation():
    br = nv.continue_limit_cycles(nv.VanDerPol(eps=1.0), "eps", [2.0, 0.0], (1.0, 3.0),
                                  period_guess=6.6, phase_index="v", ds=0.2, ds_max=0.5)
    assert br.success and br.lam[0] == 1.0 and br.lam[-1] == 3.0
    assert abs(br.u[-1, 0] - 6.6632868593) < 1e-8                 # published T(eps = 1)
    vdp3 = nv.VanDerPol(eps=3.0)
    osc = nv.measure_oscillation(vdp3, [2.0, 0.0], 120.0, t_transient=60.0)
    assert abs(br.u[-1, -1] / osc.period - 1) < 1e-6
    assert abs(br.u[0, -1] - osc.amplitude) < 1e-5
    assert np.all(np.diff(br.u[-1]) > 0)                          # the period grows with eps


def test_limit_cycle_born_at_a_supercritical_hopf_point_grows_like_sqrt_mu():
    import sympy as sp
    x, y, m = sp.symbols("x y mu", real=True)
    c = -1.0
    hopf = nv.perturbation.normal_form_hopf((y, -x + (m + c * x**2 - x**4) * y), (x, y), param=m)
    amp = sp.lambdify(m, hopf.limit_cycle_amplitude)              # sqrt(-d mu / l1)
    model = nv.HopfLienard(mu=0.1, c=c)
    br = nv.continue_limit_cycles(model, "mu", [0.63, 0.0], (0.002, 0.1), period_guess=6.3,
                                  phase_index="y", direction=-1, ds=0.01, ds_max=0.02)
    br = br.with_orbit_amplitudes(model)
    assert br.success and br.stable.all()
    mu = br.lam
    ratio = br.amplitude / np.array([amp(v) for v in mu])
    assert abs(ratio[np.argmin(mu)] - 1) < 2e-3                   # O(mu) corrections
    assert np.all(np.abs(ratio - 1) < 2 * mu)
    assert np.all(np.abs(br.u[-1] - 2 * np.pi) < 2 * np.pi * mu)  # the Hopf frequency 1


def test_subcritical_hopf_cycles_meet_at_a_cyclic_fold():
    # r' = r (mu/2 + c r^2/8 - r^4/16): the two cycles r^2 = c +- sqrt(c^2 + 8 mu) merge at
    # mu = -c^2/8, r^2 = c (first-order averaging).  The window stops short of the Hopf
    # point mu = 0, where the small cycle shrinks onto the equilibrium.
    c = 0.3
    model = nv.HopfLienard(mu=-0.005, c=c)
    r0 = np.sqrt(c + np.sqrt(c**2 - 8 * 0.005))
    br = nv.continue_limit_cycles(model, "mu", [r0, 0.0], (-0.05, -0.001), period_guess=6.3,
                                  phase_index="y", direction=-1, ds=0.002, ds_max=0.01)
    assert br.success and br.status == "lam_range reached"
    (fold,) = br.special_points
    assert fold.kind == "cyclic fold" and fold.refined
    assert abs(fold.lam / (-c**2 / 8) - 1) < 1e-3 and abs(fold.u[0] ** 2 / c - 1) < 1e-3
    assert abs(fold.eigenvalues[0] - 1) < 1e-6
    assert br.stable[0] and not br.stable[-1]                     # large cycle stable
    assert br.u[0, -1] < 0.2                                      # back on the small cycle


def test_limit_cycle_bad_input_raises_value_error_naming_the_argument():
    vdp = nv.VanDerPol(eps=1.0)
    with pytest.raises(ValueError, match="period_guess"):
        nv.continue_limit_cycles(vdp, "eps", [2.0, 0.0], (0.5, 1.5), period_guess=None)
    with pytest.raises(ValueError, match="period_guess"):
        nv.continue_limit_cycles(vdp, "eps", [2.0, 0.0], (0.5, 1.5), period_guess=-1.0)
    with pytest.raises(ValueError, match="state"):
        nv.continue_limit_cycles(vdp, "eps", [2.0, 0.0], (0.5, 1.5), period_guess=6.6,
                                 phase_index="w")
    with pytest.raises(ValueError, match="continue_periodic_orbits"):
        nv.continue_limit_cycles(nv.Duffing(gamma=0.1), "delta", [0.1, 0.0], (0.0, 1.0),
                                 period_guess=6.3)
    with pytest.raises(ValueError, match="continue_limit_cycles"):
        nv.continue_periodic_orbits(vdp, "eps", [2.0, 0.0], (0.5, 1.5))
    with pytest.raises(ValueError, match="stability"):
        nv.continue_limit_cycles(vdp, "eps", [2.0, 0.0], (0.5, 1.5), period_guess=6.6,
                                 stability=lambda u, lam: [0.0])


def test_limit_cycle_start_off_the_cycle_is_reported():
    with pytest.raises(ValueError, match="x0"):
        nv.continue_limit_cycles(nv.VanDerPol(eps=1.0), "eps", [0.0, 0.0], (0.5, 1.5),
                                 period_guess=6.6, phase_index="v")


# -- period doubling and the doubled orbit ------------------------------------------------
@pytest.fixture(scope="module")
def two_well():
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    br = nv.continue_periodic_orbits(duff, "gamma", [1.1, 0.4], (0.2, 0.28), ds=0.02,
                                     ds_max=0.05)
    return duff, br


def test_switch_at_period_doubling_gives_a_genuine_2T_orbit(two_well):
    duff, br = two_well
    (pd,) = br.special("period doubling")
    assert np.min(np.abs(pd.eigenvalues + 1)) < 1e-7
    br2 = nv.switch_branch(duff, br, pd, ds=0.005, ds_max=0.01, lam_range=(0.2, 0.28))
    assert br2.success and br2.problem["period_multiple"] == 2 and br2.lam.min() > pd.lam
    splits = []
    for k in range(4):
        s = duff.with_params(gamma=br2.lam[k])
        u = br2.u[:, k]
        assert np.max(np.abs(period_image(s, u, 2) - u)) < 1e-8          # 2T-periodic
        splits.append(np.linalg.norm(period_image(s, u) - u))           # not T-periodic
    splits = np.array(splits)
    assert np.all(splits > 0.05)
    c = splits**2 / (br2.lam[:4] - pd.lam)                              # split ~ sqrt(lam - lam_PD)
    assert np.ptp(c) < 0.02 * c.mean()
    # the period-2 orbit is stable just past the point (supercritical flip)
    assert br2.stable[0]
    # the 2T stroboscopic map has the same fixed point
    s = duff.with_params(gamma=br2.lam[0])
    P2 = nv.StroboscopicMap(s, steps_per_period=800, period=2 * s.period)
    fp = nv.find_fixed_point(P2, br2.u[:, 0] + 0.01)
    assert fp.success and np.max(np.abs(fp.x - br2.u[:, 0])) < 1e-7


def test_period_multiple_is_checked():
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.2, omega=1.2)
    for bad in (0, 1.5, -2, True, "2"):
        with pytest.raises(ValueError, match="period_multiple"):
            nv.continue_periodic_orbits(duff, "gamma", [1.1, 0.4], (0.2, 0.3),
                                        period_multiple=bad)


def test_switch_branch_rejects_the_wrong_kind_of_point(two_well):
    duff, br = two_well
    fold = nv.SpecialPoint(kind="cyclic fold", index=0, u=br.u[:, 0], lam=float(br.lam[0]))
    with pytest.raises(ValueError, match="special_point"):
        nv.switch_branch(duff, br, fold)
    (pd,) = br.special("period doubling")
    with pytest.raises(ValueError, match="side"):
        nv.switch_branch(duff, br, pd, side=0)
    eq = nv.continue_equilibria(nv.Duffing(delta=0.2, alpha=1.0, beta=1.0), "alpha",
                                [0.0, 0.0], (-1.0, 1.0), direction=-1)
    with pytest.raises(ValueError, match="branch"):
        nv.switch_branch(duff, eq, eq.special_points[0])


# -- symmetry breaking ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def symmetric_duffing():
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0, gamma=2.0, omega=1.0)
    orb = nv.shoot(duff, [1.44, 0.32])
    br = nv.continue_periodic_orbits(duff, "gamma", orb.x0, (2.0, 3.2), ds=0.05, ds_max=0.3)
    return duff, br


def test_symmetric_orbit_breaks_symmetry_at_a_branch_point(symmetric_duffing):
    duff, br = symmetric_duffing
    assert br.success
    (bp,) = br.special_points
    assert bp.kind == "branch point" and bp.refined
    assert np.min(np.abs(bp.eigenvalues - 1)) < 1e-6                   # a multiplier at +1
    s = duff.with_params(gamma=bp.lam)
    np.testing.assert_allclose(half_period_image(s, bp.u), -bp.u, atol=1e-7)   # symmetric
    # not a fold: the branch crosses the point with a lambda-tangent far from zero
    assert np.all(np.abs(br.tangents[-1, bp.index:bp.index + 2]) > 0.3)
    np.testing.assert_array_equal(br.stable, br.lam < bp.lam)


def test_the_asymmetric_pair_are_mirror_images(symmetric_duffing):
    duff, br = symmetric_duffing
    (bp,) = br.special_points
    a = nv.switch_branch(duff, br, bp, side=+1, ds=0.02, ds_max=0.1, lam_range=(2.0, 3.0))
    b = nv.switch_branch(duff, br, bp, side=-1, ds=0.02, ds_max=0.1, lam_range=(2.0, 3.0))
    assert a.success and b.success and a.stable.all() and b.stable.all()   # supercritical
    for k in (3, a.n_points // 2, a.n_points - 1):
        s = duff.with_params(gamma=a.lam[k])
        u = a.u[:, k]
        assert np.linalg.norm(half_period_image(s, u) + u) > 0.05      # not symmetric
        mirror = -half_period_image(s, u)                                # x -> -x, t -> t + T/2
        orbit = nv.shoot(s, mirror)
        assert orbit.success and orbit.iterations <= 1                   # a periodic orbit
        others = b.state_at(a.lam[k])                                  # ... on the other branch
        near = min(others, key=lambda o: np.linalg.norm(o - mirror))
        assert np.linalg.norm(near - mirror) < 1e-2
        assert np.max(np.abs(nv.shoot(s, near).x0 - orbit.x0)) < 1e-6


# -- Neimark-Sacker ---------------------------------------------------------------------
def test_neimark_sacker_of_the_forced_van_der_pol_and_the_torus_frequency():
    vdp = nv.ForcedVanDerPol(eps=0.2, F=0.4, Omega=1.08)
    orb = nv.shoot(vdp, [-0.9, 2.0])
    br = nv.continue_periodic_orbits(vdp, "Omega", orb.x0, (1.08, 1.16), ds=0.05, ds_max=0.15)
    (ns,) = br.special_points
    assert ns.kind == "neimark-sacker" and ns.refined
    mu = ns.eigenvalues
    assert np.all(np.abs(np.abs(mu) - 1) < 1e-6) and np.all(np.abs(mu.imag) > 0.1)
    np.testing.assert_array_equal(br.stable, br.lam < ns.lam)
    # just past the point: a quasi-periodic response whose second frequency is
    # Omega - arg(mu) / T (the rotation of the stroboscopic map per period)
    W = ns.lam + 0.01
    s = vdp.with_params(Omega=W)
    T = s.period
    run = nv.simulate(s, ns.u, (0.0, 300 * T), t_eval=np.arange(1600, 4800) * (T / 16),
                      rtol=1e-8, atol=1e-10)
    spec = nv.amplitude_spectrum(run.t, run["x"], window="hann")
    w, A = spec.omega, spec.amplitude
    away = np.abs(w - W) > 0.03
    w2 = w[away][np.argmax(A[away])]
    predicted = W - abs(np.angle(mu[0])) / (2 * np.pi / ns.lam)
    assert abs(w2 - predicted) < 0.02 * predicted


# -- the Poincare map as a system -------------------------------------------------------
def test_stroboscopic_fixed_point_is_the_shooting_orbit_and_its_multipliers():
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.2)
    orb = nv.shoot(duff, [0.5, 0.0])
    P = nv.StroboscopicMap(duff, steps_per_period=400)
    fp = nv.find_fixed_point(P, orb.x0 + 0.05)
    assert fp.success and np.max(np.abs(fp.x - orb.x0)) < 1e-7
    mu_map = np.sort_complex(fp.eigenvalues)
    mu_fl = np.sort_complex(orb.floquet.multipliers)
    np.testing.assert_allclose(mu_map, mu_fl, atol=1e-6)
    assert fp.stable == orb.stable


def test_hyperplane_map_gives_the_nontrivial_multiplier_of_a_limit_cycle():
    vdp = nv.VanDerPol(eps=1.0)
    lc = nv.shoot(vdp, [2.0, 0.0], period_guess=6.6, phase_index="v")
    P = nv.HyperplaneMap(vdp, [0.0, 1.0], 0.0, direction=-1)
    fp = nv.find_fixed_point(P, [1.9, 0.0])
    assert fp.success and np.max(np.abs(fp.x - lc.x0)) < 1e-8
    mu = np.sort(np.abs(fp.eigenvalues))
    assert mu[0] < 1e-7                                             # off the plane: projected out
    (nontrivial,) = lc.floquet.nontrivial_multipliers
    assert abs(mu[1] - abs(nontrivial)) < 1e-8
    # a start just off the plane maps onto the plane (no spurious immediate crossing)
    assert abs(P([1.9, 1e-6])[1]) < 1e-9 and P([1.9, 1e-6])[0] > 1.5


# -- Floquet multipliers at the folds and on the Mathieu transition curves ------------------
def test_multipliers_leave_at_plus_one_at_the_harmonic_balance_folds():
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.0)
    hb = nv.harmonic_balance_response(duff, (1.0, 1.5), n_harmonics=5)
    hb_folds = sorted(sp.value for sp in hb.special("fold"))
    orb = nv.shoot(duff, [0.0, 1.0])
    br = nv.continue_periodic_orbits(duff, "omega", orb.x0, (1.0, 1.5), ds=0.05, ds_max=0.1)
    folds = sorted(br.special("cyclic fold"), key=lambda sp: sp.lam)
    assert len(folds) == 2 and len(hb_folds) == 2
    np.testing.assert_allclose([sp.lam for sp in folds], hb_folds, rtol=1e-6)
    for sp in folds:
        assert np.min(np.abs(sp.eigenvalues - 1)) < 1e-6
        s = duff.with_params(omega=sp.lam)                 # the product is exp(-delta T)
        assert abs(np.prod(sp.eigenvalues).real - np.exp(-0.1 * s.period)) < 1e-8


@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("q", [0.5, 2.0])
def test_mathieu_transition_curves_have_multipliers_at_plus_or_minus_one(order, q):
    from scipy.special import mathieu_a, mathieu_b
    for a in (mathieu_a(order, q), mathieu_b(order, q)):
        hill = nv.Hill(delta=a, eps1=-2 * q, eps2=0.0, Omega=2.0)      # y'' + (a - 2q cos 2t) y = 0
        fl = nv.monodromy(hill, [1.0, 0.0])
        assert abs(np.trace(fl.monodromy) - 2 * (-1) ** order) < 1e-7
        assert np.min(np.abs(fl.multipliers - (-1) ** order)) < 1e-3
