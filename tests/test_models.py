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
