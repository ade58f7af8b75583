"""Closed-form linear results against identities and independent derivations."""
import math

import numpy as np
import pytest

import nvlib as nv


@pytest.mark.parametrize("zeta", [0.0, 0.2, 1.0, 3.0])
def test_free_response_solves_the_ode(zeta):
    wn, x0, v0 = 10.0, 0.02, -0.5
    t = np.linspace(0, 1.5, 30001)
    x = nv.free_response(t, x0, v0, wn, zeta)
    assert x[0] == pytest.approx(x0)
    dx = np.gradient(x, t, edge_order=2)
    ddx = np.gradient(dx, t, edge_order=2)
    assert dx[0] == pytest.approx(v0, rel=1e-4)
    residual = ddx + 2 * zeta * wn * dx + wn**2 * x
    assert np.abs(residual[5:-5]).max() < 1e-3 * wn**2 * max(abs(x0), abs(v0) / wn)


def test_free_response_is_continuous_through_critical_damping():
    t = np.linspace(0, 2, 50)
    crit = nv.free_response(t, 1.0, 0.0, 5.0, 1.0)
    for z in (1 - 1e-7, 1 + 1e-7):
        np.testing.assert_allclose(nv.free_response(t, 1.0, 0.0, 5.0, z), crit, atol=1e-6)


def test_damping_regimes():
    assert [nv.damping_regime(z) for z in (0, 0.5, 1, 2)] == \
        ["undamped", "underdamped", "critically damped", "overdamped"]
    with pytest.raises(ValueError, match="`zeta`"):
        nv.damping_regime(-0.1)


def test_magnification_factor_and_phase():
    assert nv.magnification_factor(0.0, 0.3) == pytest.approx(1.0)
    for zeta in (0.05, 0.2, 0.5, 1.0):
        assert nv.magnification_factor(1.0, zeta) == pytest.approx(1 / (2 * zeta))
        assert nv.phase_angle(1.0, zeta) == pytest.approx(math.pi / 2)
    assert nv.phase_angle(50.0, 0.01) == pytest.approx(math.pi, abs=1e-3)
    assert np.isinf(nv.magnification_factor(1.0, 0.0))


@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.3, 0.6])
def test_resonance_peak_location_and_height(zeta):
    r = np.linspace(0.0, 2.0, 400001)
    H = nv.magnification_factor(r, zeta)
    i = np.argmax(H)
    assert r[i] == pytest.approx(nv.resonance_frequency(1.0, zeta), abs=1e-5)
    assert nv.resonance_frequency(1.0, zeta) == pytest.approx(math.sqrt(1 - 2 * zeta**2))
    assert H[i] == pytest.approx(nv.peak_magnification(zeta), rel=1e-9)
    assert nv.peak_magnification(zeta) == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)))


def test_no_peak_beyond_one_over_root_two():
    with pytest.raises(ValueError, match="zeta"):
        nv.resonance_frequency(1.0, 0.75)
    with pytest.raises(ValueError, match="zeta"):
        nv.peak_magnification(0.0)


def test_transmissibility_is_one_at_root_two_for_every_zeta():
    zetas = np.linspace(0, 2, 41)
    values = [nv.transmissibility(math.sqrt(2), z) for z in zetas]
    np.testing.assert_allclose(values, 1.0, rtol=1e-12)
    # damping lowers T below sqrt(2) and raises it above
    assert nv.transmissibility(0.9, 0.1) > nv.transmissibility(0.9, 0.5)
    assert nv.transmissibility(3.0, 0.1) < nv.transmissibility(3.0, 0.5)


def test_steady_state_matches_dimensionless_form():
    m, c, k, F = 2.0, 3.0, 800.0, 5.0
    omega = np.linspace(1, 40, 30)
    ss = nv.steady_state(m, c, k, F, omega)
    r, zeta = omega / math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    np.testing.assert_allclose(ss.amplitude, F / k * nv.magnification_factor(r, zeta), rtol=1e-12)
    np.testing.assert_allclose(ss.phase, nv.phase_angle(r, zeta), rtol=1e-12)


def test_forced_response_initial_conditions_and_undamped_resonance():
    t = np.linspace(0, 5, 11)
    x = nv.forced_response(t, 1.0, 0.5, 25.0, 2.0, 3.0, x0=0.1, v0=-0.2)
    assert x[0] == pytest.approx(0.1)
    # undamped resonance grows linearly: x = -F t cos(wn t)/(2 m wn) + free part
    res = nv.forced_response(t, 1.0, 0.0, 25.0, 2.0, 5.0)
    expected = -2.0 / 10.0 * t * np.cos(5 * t) + 2.0 / 10.0 / 5.0 * np.sin(5 * t)
    np.testing.assert_allclose(res, expected, atol=1e-12)


def test_forced_response_matches_simulation_overdamped():
    # lecture 1.1, exercise 2: m = 1, k = 100, c = 100 (zeta = 5), F = 1
    for omega in (2.0, 10.0, 20.0):
        sdof = nv.LinearSDOF(m=1, c=100, k=100, F=1, omega=omega)
        traj = nv.simulate(sdof, [0.0, 0.0], 5.0, method="Radau", rtol=1e-10, atol=1e-13)
        exact = nv.forced_response(traj.t, 1, 100, 100, 1, omega)
        assert np.abs(traj["x"] - exact).max() < 1e-8


@pytest.mark.parametrize("fn, args", [
    (nv.magnification_factor, ([], 0.1)), (nv.transmissibility, ([np.nan], 0.1)),
    (nv.magnification_factor, ([-1.0], 0.1)), (nv.steady_state, (1, 0, 1, 1, [])),
])
def test_bad_frequency_arrays(fn, args):
    with pytest.raises(ValueError):
        fn(*args)


@pytest.mark.parametrize("args, name", [((0.0, 1.0), "m"), ((-1.0, 1.0), "m"), ((1.0, 0.0), "k")])
def test_natural_frequency_rejects_nonphysical(args, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        nv.natural_frequency(*args)


def test_absorber_antiresonance():
    ab = nv.TunedAbsorber(m1=1.0, k1=1.0, m2=0.2, k2=0.25)
    M, C, K = ab.matrices()
    w_a = ab.absorber_frequency
    X = nv.harmonic_response(M, C, K, [1.0, 0.0], [0.5, w_a, 1.5])
    assert abs(X[0, 1]) < 1e-12
    # the absorber then carries the force alone: k2 X2 = -F
    assert X[1, 1].real == pytest.approx(-1.0 / 0.25)


def test_harmonic_response_singular_frequency_is_infinite():
    X = nv.harmonic_response(np.eye(1), None, np.eye(1), [1.0], [0.5, 1.0])
    assert np.isfinite(X[0, 0]) and np.isinf(X[0, 1])


def chain(n, m=1.0, k=1.0):
    M = m * np.eye(n)
    K = k * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    K[-1, -1] = k
    return M, K


def test_modal_analysis_of_a_chain():
    M, K = chain(3)
    res = nv.modal_analysis(M, K)
    # fixed-free chain of n equal springs and masses: omega_j = 2 sin((2j-1) pi / (2(2n+1)))
    j = np.arange(1, 4)
    np.testing.assert_allclose(res.frequencies, 2 * np.sin((2 * j - 1) * np.pi / 14), rtol=1e-12)
    Pw = res.weighted_modal_matrix
    np.testing.assert_allclose(Pw.T @ M @ Pw, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(Pw.T @ K @ Pw, np.diag(res.eigenvalues), atol=1e-12)
    off = res.generalized_mass - np.diag(np.diag(res.generalized_mass))
    assert np.abs(off).max() < 1e-12
    assert np.allclose(np.abs(res.modal_matrix).max(axis=0), 1.0)


def test_modal_analysis_rejects_bad_matrices():
    with pytest.raises(ValueError, match="positive definite"):
        nv.modal_analysis(-np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="symmetric"):
        nv.modal_analysis(np.eye(2), [[1, 2], [0, 1]])
    with pytest.raises(ValueError, match="shape"):
        nv.modal_analysis(np.eye(2), np.eye(3))


def test_rayleigh_coefficients_reproduce_damping_ratios():
    alpha, beta = nv.rayleigh_coefficients(2.0, 10.0, 0.02, 0.05)
    for w, z in ((2.0, 0.02), (10.0, 0.05)):
        assert alpha / (2 * w) + beta * w / 2 == pytest.approx(z)
    M, K = chain(3)
    C = nv.rayleigh_damping(M, K, alpha, beta)
    np.testing.assert_allclose(C, alpha * M + beta * K)


def test_modal_superposition_equals_direct_integration():
    M, K = chain(3, m=2.0, k=50.0)
    C = nv.rayleigh_damping(M, K, 0.1, 0.002)
    F = np.array([0.0, 0.0, 1.0])
    omega = 3.0
    Minv = np.linalg.inv(M)

    def rule(t, x, p):
        q, v = x[:3], x[3:]
        return np.concatenate([v, Minv @ (F * math.sin(omega * t) - C @ v - K @ q)])

    full = nv.System(rule, [f"q{i}" for i in range(3)] + [f"v{i}" for i in range(3)])
    x0 = np.array([0.01, 0.0, -0.01])
    traj = nv.simulate(full, np.concatenate([x0, np.zeros(3)]), 10.0, n_points=501)
    modal = nv.modal_response(M, C, K, F, omega, traj.t, x0=x0)
    assert np.abs(modal.x - traj.x[:3]).max() < 1e-9
    truncated = nv.modal_response(M, C, K, F, omega, traj.t, x0=x0, n_modes=1)
    err = np.abs(truncated.x - traj.x[:3]).max()
    assert 1e-6 < err < np.abs(traj.x[:3]).max()


def test_modal_response_rejects_nonproportional_damping():
    M, K = chain(2)
    C = np.array([[1.0, 0.0], [0.0, 0.0]])
    with pytest.raises(ValueError, match="couples the modes"):
        nv.modal_response(M, C, K, [1.0, 0.0], 1.0, np.linspace(0, 1, 5))
    with pytest.raises(ValueError, match="n_modes"):
        nv.modal_response(M, None, K, [1.0, 0.0], 1.0, np.linspace(0, 1, 5), n_modes=3)
