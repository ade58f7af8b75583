"""Ready-made models against hand-derived equations, energies and periods."""
import math

import numpy as np
import pytest

import nvlib as nv

ALL_MODELS = [nv.LinearSDOF, nv.TunedAbsorber, nv.Pendulum, nv.DoublePendulum, nv.Duffing,
              nv.QuadraticCubicOscillator, nv.WeaklyForcedDuffing, nv.StronglyForcedDuffing,
              nv.MultiFrequencyDuffing, nv.Rayleigh, nv.VanDerPol, nv.Hill, nv.Mathieu,
              nv.DuffingMathieu, nv.SpringPendulum]


@pytest.mark.parametrize("cls", ALL_MODELS)
def test_rules_are_vectorised_over_an_ensemble(cls):
    model = cls()
    rng = np.random.default_rng(0)
    X = rng.normal(size=(model.n_states, 7)) * 0.5
    batch = model.rule(0.3, X, model.p)
    single = np.column_stack([model.rhs(0.3, X[:, j]) for j in range(7)])
    np.testing.assert_allclose(batch, single, rtol=1e-14)


@pytest.mark.parametrize("cls", ALL_MODELS)
def test_analytic_jacobians_match_finite_differences(cls):
    model = cls()
    x = np.linspace(0.2, 0.6, model.n_states)
    np.testing.assert_allclose(model.jacobian(0.7, x),
                               nv.numerical_jacobian(model.rule, 0.7, x, model.p),
                               rtol=1e-7, atol=1e-8)


def test_linear_sdof_properties():
    sdof = nv.LinearSDOF(m=2.0, c=4.0, k=200.0)
    assert sdof.omega_n == pytest.approx(10.0)
    assert sdof.zeta == pytest.approx(4.0 / (2 * math.sqrt(400.0)))
    assert sdof.period is None
    assert nv.LinearSDOF(F=1.0, omega=4.0).period == pytest.approx(math.pi / 2)
    again = nv.LinearSDOF.from_modal(omega_n=10.0, zeta=0.05, m=2.0)
    assert again.omega_n == pytest.approx(10.0) and again.zeta == pytest.approx(0.05)


def test_equations_1_3_x_match_the_seed_forms():
    x, v, t = 0.4, -0.3, 1.1
    eq137 = nv.QuadraticCubicOscillator(omega0=2.0, eps=0.1, alpha2=3.0, alpha3=5.0)
    assert eq137.rhs(t, [x, v])[1] == pytest.approx(-4 * x - 0.1 * (3 * x**2 + 5 * x**3))
    p = dict(omega_n=2.0, eps=0.1, zeta=0.2, alpha=3.0, f=0.7, Omega=1.3)
    lhs = -4 * x - 2 * 0.1 * 0.2 * 2 * v - 0.1 * 3 * x**3
    assert nv.WeaklyForcedDuffing(**p).rhs(t, [x, v])[1] == pytest.approx(lhs + 0.1 * 0.7 * math.cos(1.3 * t))
    assert nv.StronglyForcedDuffing(**p).rhs(t, [x, v])[1] == pytest.approx(lhs + 0.7 * math.cos(1.3 * t))
    assert nv.Rayleigh(omega0=2.0, eps=0.3).rhs(t, [x, v])[1] == pytest.approx(-4 * x + 0.3 * (v - v**3))
    assert nv.VanDerPol(omega0=2.0, eps=0.3).rhs(t, [x, v])[1] == pytest.approx(-4 * x + 0.3 * (1 - x**2) * v)
    m = nv.Mathieu(omega_n=2.0, eps=0.1, f=0.5, Omega=3.0)
    assert m.rhs(t, [x, v])[1] == pytest.approx(-(4 + 2 * 0.1 * 0.5 * math.cos(3 * t)) * x)
    dm = nv.DuffingMathieu(omega_n=2.0, eps=0.1, f1=0.5, Omega1=3.0, alpha=2.0, f2=0.4, Omega2=1.5)
    assert dm.rhs(t, [x, v])[1] == pytest.approx(
        -(4 + 0.1 * math.cos(3 * t)) * x - 0.2 * x**3 + 0.04 * math.cos(1.5 * t))
    h = nv.Hill(delta=2.0, eps1=0.3, eps2=0.1, Omega=2.0)
    assert h.rhs(t, [x, v])[1] == pytest.approx(-(2 + 0.3 * math.cos(2 * t) + 0.1 * math.cos(4 * t)) * x)
    assert h.period == pytest.approx(math.pi)


def test_common_equations_cover_1_3_7_to_1_3_15():
    numbers = [key.split()[0] for key in nv.COMMON_EQUATIONS]
    assert numbers == [f"1.3.{k}" for k in range(7, 16)]


def test_double_pendulum_conserves_energy():
    dp = nv.DoublePendulum(m1=1.0, m2=0.5, l1=1.0, l2=0.7, g=9.81)
    traj = nv.simulate(dp, [1.2, 0.0, -0.8, 1.0], 20.0, rtol=1e-11, atol=1e-12)
    E = traj.energy()
    assert traj.success
    assert np.ptp(E) < 1e-7 * abs(E[0])


def test_double_pendulum_linear_modes():
    M, K = nv.DoublePendulum(g=1.0).linearized_matrices()
    res = nv.modal_analysis(M, K)
    np.testing.assert_allclose(res.frequencies, [math.sqrt(2 - math.sqrt(2)), math.sqrt(2 + math.sqrt(2))], rtol=1e-13)
    np.testing.assert_allclose(res.modal_matrix, [[1 / math.sqrt(2), -1 / math.sqrt(2)], [1, 1]], rtol=1e-12)


def test_absorber_matrices_and_cubic_spring():
    ab = nv.TunedAbsorber(m1=2.0, k1=3.0, m2=0.5, k2=0.4, c2=0.1, k3=2.0)
    M, C, K = ab.matrices()
    np.testing.assert_allclose(K, [[3.4, -0.4], [-0.4, 0.4]])
    x = np.array([0.3, 0.1, -0.2, 0.05])
    s = 0.5
    f_coupling = 0.4 * s + 2.0 * s**3 + 0.1 * 0.05
    np.testing.assert_allclose(ab.rhs(0.0, x), [0.1, (-3 * 0.3 - f_coupling) / 2, 0.05, f_coupling / 0.5])
    assert ab.absorber_frequency == pytest.approx(math.sqrt(0.8))


def test_duffing_potential_wells():
    duff = nv.Duffing(alpha=-1.0, beta=1.0)
    assert duff.potential(1.0) == pytest.approx(-0.25)
    assert duff.energy(np.array([0.0, 2.0])) == pytest.approx(2.0)


# --- the free oscillators of the perturbation lectures (moved from the explorers) --------

def test_hopf_lienard_linearisation_and_cycle():
    # at the origin: eigenvalues mu/2 +/- i sqrt(1 - mu^2/4)
    mu = 0.02
    sys_ = nv.HopfLienard(mu=mu, c=-1.0)
    lam = np.linalg.eigvals(sys_.jacobian(0.0, [0.0, 0.0]))
    np.testing.assert_allclose(sorted(lam.imag), [-math.sqrt(1 - mu**2 / 4), math.sqrt(1 - mu**2 / 4)])
    np.testing.assert_allclose(lam.real, mu / 2)
    # the stable cycle: first-order averaging r^2 = c + sqrt(c^2 + 8 mu), about 2 sqrt(mu)
    # for c = -1; reached from inside and from outside
    r_avg = math.sqrt(-1.0 + math.sqrt(1.0 + 8 * mu))
    assert sys_.cycle_amplitudes()[0] == pytest.approx(r_avg)
    assert r_avg == pytest.approx(2 * math.sqrt(mu), rel=2 * mu)
    for x0 in (0.1, 0.5):
        osc = nv.measure_oscillation(sys_, [x0, 0.0], 1200.0, t_transient=1000.0, rtol=1e-9,
                                     atol=1e-11, n_points=2)
        assert osc.amplitude == pytest.approx(r_avg, rel=mu)
        assert osc.frequency == pytest.approx(1.0, abs=mu)


def test_hopf_lienard_subcritical_cycles_and_validation():
    stable, unstable = nv.HopfLienard(mu=-0.05, c=1.0).cycle_amplitudes()
    assert stable**2 == pytest.approx(1 + math.sqrt(0.6)) and unstable**2 == pytest.approx(1 - math.sqrt(0.6))
    assert np.isnan(nv.HopfLienard(mu=-0.2, c=1.0).cycle_amplitudes()[0])    # c^2 + 8 mu < 0
    with pytest.raises(ValueError, match="mu"):
        nv.HopfLienard(mu=2.0)


def test_weak_free_oscillator_linear_case_is_exact():
    # k3 = cv = cr = 0: u'' + 2 eps mu u' + u = 0, zeta = eps mu, released from (a0, 0)
    eps, mu, a0 = 0.2, 0.5, 1.5
    z = eps * mu
    wd = math.sqrt(1 - z**2)
    t = np.linspace(0.0, 20.0, 201)
    tr = nv.simulate(nv.WeakFreeOscillator(eps=eps, mu=mu, k3=0.0), [a0, 0.0], 20.0, t_eval=t,
                     rtol=1e-11, atol=1e-13)
    exact = a0 * np.exp(-z * t) * (np.cos(wd * t) + z / wd * np.sin(wd * t))
    np.testing.assert_allclose(tr.x[0], exact, atol=1e-9)


def test_weak_free_oscillator_switches():
    u, v = 0.7, -0.4
    eps, mu = 0.3, 0.2
    f = lambda **k: nv.WeakFreeOscillator(eps=eps, mu=mu, **k).rhs(0.0, [u, v])[1]   # noqa: E731
    assert f(k3=1.0) == pytest.approx(-u - eps * (2 * mu * v + u**3))
    assert f(k3=0.0, cv=1.0) == pytest.approx(-u + eps * (-2 * mu * v + (1 - u**2) * v))
    assert f(k3=0.0, cr=1.0) == pytest.approx(-u + eps * (-2 * mu * v + v - v**3))
    m = nv.WeakFreeOscillator(eps=eps, mu=mu, k3=1.0, cv=0.5, cr=0.5)
    np.testing.assert_allclose(m.jacobian(0.0, [u, v]), nv.numerical_jacobian(m.rule, 0.0, [u, v], m.p),
                               rtol=1e-7, atol=1e-9)
    with pytest.raises(ValueError, match="eps"):
        nv.WeakFreeOscillator(eps=-0.1)


def test_decay_laws_against_closed_forms():
    eps, a0 = 0.05, 1.0
    # viscous: exact damped linear oscillator, zeta = eps
    wd = math.sqrt(1 - eps**2)
    t = np.linspace(0.0, 30.0, 301)
    tr = nv.simulate(nv.DecayLawOscillator(eps=eps, kv=1.0), [a0, 0.0], 30.0, t_eval=t,
                     rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(tr.x[0], a0 * np.exp(-eps * t) * (np.cos(wd * t) + eps / wd * np.sin(wd * t)),
                               atol=1e-9)
    # Coulomb: exact, 2 eps per half-cycle of length pi, sticking inside abs(u) <= eps
    osc = nv.measure_oscillation(nv.DecayLawOscillator(eps=eps, kv=0.0, kc=1.0), [a0, 0.0], 60.0,
                                 stop_amplitude=eps)
    n = np.arange(1, osc.t_turn.size + 1)
    np.testing.assert_allclose(osc.a_turn, a0 - 2 * eps * n, atol=1e-8)
    np.testing.assert_allclose(osc.t_turn, n * math.pi, atol=1e-8)
    assert osc.status == "stopped" and osc.a_turn[-1] <= eps < osc.a_turn[-2]
    # quadratic: the averaged law a0 / (1 + 4 eps a0 t / (3 pi)) at the turning points, O(eps)
    osc = nv.measure_oscillation(nv.DecayLawOscillator(eps=eps, kv=0.0, kq=1.0), [a0, 0.0], 60.0)
    law = a0 / (1 + 4 * eps * a0 * osc.t_turn / (3 * math.pi))
    assert np.max(np.abs(osc.a_turn / law - 1)) < eps / 10
    # van der Pol switch: the limit cycle of amplitude 2
    osc = nv.measure_oscillation(nv.DecayLawOscillator(eps=eps, kv=0.0, kp=1.0), [0.5, 0.0], 400.0,
                                 t_transient=350.0)
    assert osc.amplitude == pytest.approx(2.0, rel=eps / 5)
    with pytest.raises(ValueError, match="kc"):
        nv.DecayLawOscillator(kc=-1.0)


def test_forced_van_der_pol_reduces_to_linear_forced_response_at_eps_zero():
    # eps = 0: x'' + x = F cos(Omega t) has the steady amplitude F / |1 - Omega^2|.
    vdp = nv.ForcedVanDerPol(eps=0.0, F=0.3, Omega=0.5)
    x0 = [0.3 / (1 - 0.25), 0.0]              # exactly on the particular solution
    tr = nv.simulate(vdp, x0, 4 * vdp.period, rtol=1e-10, atol=1e-12)
    assert abs(abs(tr.x[0]).max() - 0.4) < 1e-6


def test_forced_van_der_pol_unforced_is_autonomous_with_limit_cycle_two():
    vdp = nv.ForcedVanDerPol(eps=0.05)
    assert vdp.period is None
    tr = nv.simulate(vdp, [0.5, 0.0], 400.0, rtol=1e-9)
    assert abs(abs(tr.x[0][tr.t > 300]).max() - 2.0) < 2e-3   # 2 + O(eps^2)
    with pytest.raises(ValueError, match="Omega"):
        nv.ForcedVanDerPol(Omega=0.0)
