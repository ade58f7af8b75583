"""Harmonic balance for N degrees of freedom (lecture 3.10): the linear 2-DOF response in
closed form, the matrix form against a System's rule, the analytic Jacobian and frequency
derivative against differences, agreement with shooting at converged harmonics, Hill's
exponents against the monodromy on stable and unstable branches, folds against the
continuation of periodic orbits, continuation in the forcing amplitude, bad input."""
import numpy as np
import pytest

import nvlib as nv
from nvlib.harmonic_balance import _AFT

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=0.8)
CHAIN = nv.ForcedMDOF.chain([1, 1], [1, 1], [0.02, 0.02], cubic=[0.5, 0], forcing=[0.1, 0],
                            Omega=0.3)


def test_linear_two_dof_is_exact_with_one_harmonic():
    """[K - W^2 M + i W C] X = F: the balance of a linear structure is its closed form."""
    M = np.diag([1.0, 2.0])
    K = np.array([[3.0, -1.0], [-1.0, 1.0]])
    C = 0.05 * K
    F = np.array([1.0, 0.5 - 0.2j])             # complex amplitudes of e^{i W t}
    lin = nv.ForcedMDOF(M, C, K, F, Omega=0.9)
    X = np.linalg.solve(K - 0.9**2 * M + 1j * 0.9 * C, F)
    for H in (1, 4):
        hb = nv.solve_harmonic_balance(lin, n_harmonics=H)
        assert hb.success and hb.coefficients.shape == (2, 2 * H + 1)
        np.testing.assert_allclose(hb.cos[:, 0], X.real, rtol=1e-12)
        np.testing.assert_allclose(hb.sin[:, 0], -X.imag, rtol=1e-12)
        np.testing.assert_allclose(hb.amplitude(1), np.abs(X), rtol=1e-12)
        assert np.all(hb.harmonic_amplitudes[:, 2:] < 1e-14)
    # Hill's exponents of a linear structure are its damped eigenvalues
    ev = np.linalg.eigvals(np.block([[np.zeros((2, 2)), np.eye(2)],
                                     [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]))
    ex = hb.hill()
    w = 0.9
    fold = lambda z: z - 1j * w * np.round(z.imag / w)          # same multiplier
    np.testing.assert_allclose(np.sort_complex(fold(ex)), np.sort_complex(fold(ev)), atol=1e-10)


def test_matrix_form_equals_the_rule_of_a_system():
    """TunedAbsorber (cubic coupling spring, F sin W t) as a System's rule and as matrices."""
    ta = nv.TunedAbsorber(m1=1, k1=1, c1=0.03, m2=0.5, k2=0.6, c2=0.02, k3=0.4, F=0.1,
                          omega=0.9)
    K = np.array([[1.6, -0.6], [-0.6, 0.6]])
    C = np.array([[0.05, -0.02], [-0.02, 0.02]])

    def fnl(x, v):
        s = x[0] - x[1]
        return np.array([0.4 * s**3, -0.4 * s**3])

    md = nv.ForcedMDOF(np.diag([1.0, 0.5]), C, K, [-0.1j, 0], nonlinear_force=fnl,
                       Omega=0.9)
    a = nv.solve_harmonic_balance(ta, n_harmonics=7)
    b = nv.solve_harmonic_balance(md, n_harmonics=7)
    assert a.success and b.success and a.n_dof == b.n_dof == 2
    np.testing.assert_allclose(a.coefficients, b.coefficients, atol=1e-12)
    # the state layouts differ (x1, v1, x2, v2) vs (x1, x2, v1, v2): same orbit
    np.testing.assert_allclose(a.state0[[0, 2, 1, 3]], b.state0, atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(a.hill()), np.sort_complex(b.hill()), atol=1e-9)


@pytest.mark.parametrize("system", [DUFF, CHAIN], ids=["duffing", "chain"])
def test_analytic_jacobian_and_frequency_derivative(system):
    param = "omega" if system is DUFF else "Omega"
    aft = _AFT(system, param, 5, 1, 64)
    rng = np.random.default_rng(3)
    z = 0.3 * rng.standard_normal(aft.M)
    W = 1.1
    J = aft.jacobian(z, W, with_Omega=True)
    h = 1e-6
    num = np.column_stack([(aft.residual(z + h * e, W)[0] - aft.residual(z - h * e, W)[0])
                           / (2 * h) for e in np.eye(aft.M)])
    np.testing.assert_allclose(J[:, :-1], num, atol=1e-7)
    dW = (aft.residual(z, W + h)[0] - aft.residual(z, W - h)[0]) / (2 * h)
    np.testing.assert_allclose(J[:, -1], dW, atol=1e-7)


def test_two_dof_balance_agrees_with_shooting_at_converged_harmonics():
    """Upper branch of the first resonance (strongly nonlinear, max x1 ~ 1.7) and the
    second resonance: the balance with H = 13 is the periodic orbit to 1e-6, and the
    error falls geometrically with H."""
    fr = nv.harmonic_balance_response(CHAIN, (0.3, 2.4), n_harmonics=3, stability=None,
                                      ds_max=0.05)
    ode = CHAIN.to_system()
    for W in (0.72, 1.68):
        errs = []
        for H in (5, 9, 13):
            sol = nv.solve_harmonic_balance(CHAIN, W, n_harmonics=H, x0=fr.state_at(W)[-1])
            orbit = nv.shoot(ode.with_params(Omega=W), sol.state0)
            assert sol.success and orbit.success
            traj = orbit.trajectory(401)
            errs.append(float(np.max(np.abs(sol.evaluate(traj.t) - traj.x[:2]))))
        assert errs[-1] < 1e-6, errs
        assert errs[0] > errs[1] > errs[2] or errs[0] < 1e-8
        # Hill's multipliers are the monodromy's of the exact orbit
        mu = np.sort(np.abs(np.exp(sol.hill() * 2 * np.pi / W)))
        np.testing.assert_allclose(mu, np.sort(np.abs(orbit.floquet.multipliers)), atol=1e-7)


def _stability_changes(fr):
    return fr.values[np.flatnonzero(np.diff(fr.stable.astype(int)))]


def test_hill_and_monodromy_agree_on_every_point_of_a_duffing_branch():
    hill = nv.harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=9)
    mono = nv.harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=9, stability="floquet",
                                        floquet_rtol=1e-10)
    assert hill.n_points == mono.n_points
    assert (~hill.stable).sum() > 10                    # the unstable middle branch
    np.testing.assert_array_equal(hill.stable, mono.stable)
    np.testing.assert_allclose(np.sort(np.abs(hill.multipliers), 0),
                               np.sort(np.abs(mono.multipliers), 0), atol=1e-5)
    # the stability changes exactly at the balance folds: Hill's exponent 0 is det R_z = 0
    for sp in hill.special("fold"):
        ex = nv.solve_harmonic_balance(DUFF, sp.value, n_harmonics=9,
                                       x0=sp.u).hill()
        assert np.min(np.abs(ex)) < 1e-6


def test_hill_and_monodromy_agree_on_a_two_dof_branch_and_folds_match_orbits():
    """First resonance of the chain, H = 9: Hill's stability is the monodromy's (one
    period integrated from the balance's state) at every 8th point and next to each fold,
    on the stable and unstable branches; the folds are cyclic folds of the orbits."""
    W0, W1 = 0.64, 0.8
    seed = nv.harmonic_balance_response(CHAIN, (0.3, W1), n_harmonics=3, stability=None,
                                        ds_max=0.1).state_at(W0)[0]
    hill = nv.harmonic_balance_response(CHAIN, (W0, W1), n_harmonics=9, x0=seed, ds_max=0.1)
    assert hill.success and len(hill.special("fold")) == 2 and (~hill.stable).sum() > 5
    near = {j for sp in hill.special("fold") for j in (sp.index - 1, sp.index + 2)}
    idx = sorted(set(range(0, hill.n_points, 8)) | near)
    mono = np.array([hill.solution(i).floquet().stable for i in idx])
    np.testing.assert_array_equal(hill.stable[idx], mono)
    assert not mono.all() and mono.any()
    # the upper fold (the jump down) is a cyclic fold of nv.continue_periodic_orbits,
    # started by shooting from the balance point just before it (a few steps: slow)
    sp = max(hill.special("fold"), key=lambda f: f.value)
    sol = hill.solution(sp.index)
    ode = CHAIN.to_system().with_params(Omega=sol.Omega)
    orbit = nv.shoot(ode, sol.state0)
    assert orbit.success
    at_fold = nv.solve_harmonic_balance(CHAIN, sp.value, n_harmonics=9,
                                        x0=np.reshape(sp.u, (2, -1)))
    dist = float(np.hypot(np.linalg.norm(at_fold.state0 - orbit.x0), sp.value - sol.Omega))
    br = nv.continue_periodic_orbits(ode, "Omega", orbit.x0, (W0, W1), ds=0.6 * dist,
                                     ds_max=2 * dist, max_steps=5)
    folds = [f.lam for f in br.special("cyclic fold")]
    assert len(folds) == 1 and abs(folds[0] - sp.value) < 1e-6


def test_amplitude_continuation_folds_match_the_one_term_closed_form():
    """H = 1, Duffing at fixed Omega: gamma^2 = a^2 [(W^2 - alpha - 3 beta a^2/4)^2 +
    (delta W)^2]; the folds in gamma are where d(gamma^2)/d(a^2) = 0 (a quadratic)."""
    W, d, al, be = 1.3, 0.1, 1.0, 0.3
    duff = nv.Duffing(delta=d, alpha=al, beta=be, gamma=0.02, omega=W)
    br = nv.harmonic_balance_branch(duff, "gamma", (0.02, 0.5), n_harmonics=1)
    assert br.success and br.param == "gamma" and np.all(br.Omega == W)
    k = W**2 - al
    # g2(A) = A [(k - c A)^2 + e], c = 3 be / 4, e = (d W)^2; g2'(A) = 0:
    c, e = 0.75 * be, (d * W) ** 2
    A = np.roots([3 * c**2, -4 * c * k, k**2 + e])
    g_fold = sorted(np.sqrt(a * ((k - c * a) ** 2 + e)) for a in A.real)
    np.testing.assert_allclose(sorted(sp.value for sp in br.special("fold")), g_fold,
                               atol=1e-8)
    # the middle branch is unstable
    assert list(br.stable_at(0.35)) == [True, False, True]
    # a ForcedMDOF in its amplitude factor: exact derivative, same folds
    md = nv.ForcedMDOF([[1.0]], [[d]], [[al]], [1.0], lambda x, v: be * x**3, Omega=W,
                       amplitude=0.02)
    br2 = nv.harmonic_balance_branch(md, "amplitude", (0.02, 0.5), n_harmonics=1)
    np.testing.assert_allclose(sorted(sp.value for sp in br2.special("fold")), g_fold,
                               atol=1e-8)


def test_bad_input_names_the_argument():
    I2 = np.eye(2)
    with pytest.raises(ValueError, match="stiffness"):
        nv.ForcedMDOF(I2, I2, np.eye(3), [1, 0])
    with pytest.raises(ValueError, match="damping"):
        nv.ForcedMDOF(I2, np.ones((2, 3)), I2, [1, 0])
    with pytest.raises(ValueError, match="mass"):
        nv.ForcedMDOF([[1.0, 0.2], [0.0, 1.0]], I2, I2, [1, 0])        # not symmetric
    with pytest.raises(ValueError, match="mass"):
        nv.ForcedMDOF([[1.0, 0.0], [0.0, -1.0]], I2, I2, [1, 0])       # not definite
    with pytest.raises(ValueError, match="forcing"):
        nv.ForcedMDOF(I2, I2, I2, [1, 0, 0])
    lin = nv.ForcedMDOF(I2, 0.1 * I2, 2 * I2, [1, 0])
    with pytest.raises(ValueError, match="n_harmonics"):
        nv.solve_harmonic_balance(lin, 1.0, n_harmonics=0)
    with pytest.raises(ValueError, match="n_time"):
        nv.solve_harmonic_balance(lin, 1.0, n_harmonics=5, n_time=16)   # aliasing
    two = nv.ForcedMDOF(I2, 0.1 * I2, 2 * I2, [[1, 0, 0.5], [0, 0, 0]])  # harmonic 3
    with pytest.raises(ValueError, match="forcing"):
        nv.solve_harmonic_balance(two, 1.0, n_harmonics=2)
    with pytest.raises(ValueError, match="x0"):
        nv.solve_harmonic_balance(lin, 1.0, n_harmonics=3, x0=np.zeros(7))
    with pytest.raises(ValueError, match="dof"):
        nv.harmonic_balance_response(lin, (0.5, 1.0), n_harmonics=1, dof=2)
    with pytest.raises(ValueError, match="param"):
        nv.harmonic_balance_branch(lin, "gamma", (0.0, 1.0))


def test_incremental_harmonic_balance_is_newton_on_the_balance_residual():
    """Lau-Cheung's K_mc and R_mc (assembled by quadrature in time) are the derivatives
    of the balance residual; the fixed-frequency iterates are Newton's; the arclength
    form passes the upper fold onto the unstable branch and stays on the curve."""
    duff = DUFF.with_params(omega=1.2)
    H = 5
    ihb = nv.incremental_harmonic_balance(duff, 1.2, n_harmonics=H)
    assert ihb.success and ihb.n_iterations <= 6
    z = ihb.solution.coefficients
    res = lambda x, W=1.2: nv.harmonic_balance_residual(duff, W, x, n_harmonics=H)
    h = 1e-6
    J = np.column_stack([(res(z + h * e) - res(z - h * e)) / (2 * h) for e in np.eye(z.size)])
    np.testing.assert_allclose(ihb.jacobian, J, atol=1e-8)
    np.testing.assert_allclose(ihb.dR_dOmega, (res(z, 1.2 + h) - res(z, 1.2 - h)) / (2 * h),
                               atol=1e-8)
    ref = nv.solve_harmonic_balance(duff, 1.2, n_harmonics=H)
    np.testing.assert_allclose(z, ref.coefficients, atol=1e-10)
    # quadratic convergence: each residual below the square of the one before (scaled)
    r = ihb.history[0]
    assert np.all(r[2:-1] < 10 * r[1:-2] ** 2 / r[0])
    # arclength steps from the upper branch round the fold at 1.2579
    curve = nv.harmonic_balance_response(DUFF, (0.8, 2.0), n_harmonics=H)
    fold = max(sp.value for sp in curve.special("fold"))
    prev = nv.solve_harmonic_balance(duff, 1.2, n_harmonics=H, x0=curve.state_at(1.2)[-1])
    before, Ws, stab = None, [], []
    for _ in range(14):
        kw = {} if before is None else dict(x0=2 * prev.coefficients - before.coefficients)
        W0 = None if before is None else 2 * prev.Omega - before.Omega
        st = nv.incremental_harmonic_balance(duff, W0, H, previous=prev, ds=0.1, **kw)
        assert st.success
        before, prev = prev, st.solution
        Ws.append(st.Omega)
        stab.append(bool(np.all(prev.hill().real < 0)))
        assert np.min(np.abs(curve.amplitudes_at(st.Omega) - prev.max_amplitude)) < 1e-3
    assert fold - 1e-3 < max(Ws) < fold + 1e-12 and Ws[-1] < max(Ws) - 0.005
    assert stab[0] and not stab[-1]
    with pytest.raises(ValueError, match="ds"):
        nv.incremental_harmonic_balance(duff, 1.2, H, previous=prev)
