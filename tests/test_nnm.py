"""Nonlinear normal modes (nvlib.nnm) against closed forms and each other."""
import numpy as np
import pytest

import nvlib as nv

SYS = nv.CubicTwoDOF()       # Kerschen et al. (2009): x1'' + 2x1 - x2 + 0.5 x1^3 = 0, ...


def test_linear_limit_matches_modal_analysis():
    M, C, K = SYS.matrices()
    modal = nv.modal_analysis(M, K)
    for mode in (0, 1):
        lp = nv.nnm_first_order(SYS, mode)
        assert abs(lp.omega0 - modal.frequencies[mode]) < 1e-12
        P = modal.modal_matrix[:, mode]
        assert np.allclose(lp.shape / lp.shape[0], P / P[0], atol=1e-12)
    assert np.allclose([nv.nnm_first_order(SYS, m).omega0 for m in (0, 1)], [1, np.sqrt(3)])


def test_first_order_slope_closed_form():
    # mass-normalised modes (1, +-1)/sqrt(2): Gamma = 0.5 / 4, slope 3 Gamma / (4 w^3)
    for mode, w in ((0, 1.0), (1, np.sqrt(3))):
        lp = nv.nnm_first_order(SYS, mode)
        assert lp.gamma == pytest.approx(0.125, abs=1e-9)
        assert lp.slope == pytest.approx(3 * 0.125 / (4 * w**3), rel=1e-9)


@pytest.mark.parametrize("mode", [0, 1])
def test_backbone_shooting_vs_harmonic_balance(mode):
    hb = nv.nnm_backbone(SYS, mode, (1e-3, 3.0), method="harmonic_balance", n_harmonics=9)
    sh = nv.nnm_backbone(SYS, mode, (1e-3, 3.0), method="shooting", ds_max=0.3)
    assert hb.success and sh.success
    for E in (0.01, 0.3, 2.5):
        i = sh.index_near(E)
        w_hb = hb.frequency_at(sh.energy[i])      # interpolated: compare at HB's own points
        j = hb.index_near(sh.energy[i])
        assert abs(w_hb[0] - sh.frequency[i]) < 1e-3
    # exact comparison at the HB points: shoot-free check via the symmetric residual
    for j in (5, hb.energy.size // 2, hb.energy.size - 1):
        assert hb.periodicity_error(j) < 1e-6
    # the low-energy end: linear frequency, first-order slope
    lp = nv.nnm_first_order(SYS, mode)
    slope = (hb.frequency[0] - lp.omega0) / hb.energy[0]
    assert slope == pytest.approx(lp.slope, rel=1e-3)


def test_hardening_and_low_energy_shape():
    hb = nv.nnm_backbone(SYS, 0, (1e-4, 10.0), method="harmonic_balance", n_harmonics=7)
    assert np.all(np.diff(hb.frequency) > 0)          # hardening
    assert abs(hb.x0[1, 0] / hb.x0[0, 0] - 1.0) < 1e-3   # in-phase linear mode at low E
    out = nv.nnm_backbone(SYS, 1, (1e-4, 10.0), method="harmonic_balance", n_harmonics=7)
    assert abs(out.x0[1, 0] / out.x0[0, 0] + 1.0) < 1e-3


def test_scaling_with_nonlinearity():
    # x -> s x maps g1 to g1 / s^2 and E to E s^2: omega(E; g) = omega(E g / 0.5; 0.5)
    a = nv.nnm_backbone(SYS, 0, (1e-2, 2.0), method="harmonic_balance", n_harmonics=7)
    b = nv.nnm_backbone(SYS.with_params(g1=2.0), 0, (1e-2, 2.0),
                        method="harmonic_balance", n_harmonics=7)
    E = 0.4
    assert abs(b.frequency_at(E)[0] - a.frequency_at(E)[0]) > 0.03      # a real change
    assert b.frequency_at(E)[0] == pytest.approx(a.frequency_at(4 * E)[0], abs=1e-3)  # interp.


def test_bad_input():
    with pytest.raises(ValueError, match="energy_range"):
        nv.nnm_backbone(SYS, 0, (1.0, 0.1))
    with pytest.raises(ValueError, match="energy_range"):
        nv.nnm_backbone(SYS, 0, (-1.0, 1.0))
    with pytest.raises(ValueError, match="mode"):
        nv.nnm_backbone(SYS, 2)
    with pytest.raises(ValueError, match="mode"):
        nv.nnm_first_order(SYS, -1)
    with pytest.raises(ValueError, match="system.*not conservative"):
        nv.nnm_backbone(nv.CubicTwoDOF(c1=0.1), 0)
    with pytest.raises(ValueError, match="system"):
        nv.nnm_backbone(nv.TunedAbsorber(F=1.0), 0)
    with pytest.raises(ValueError, match="method"):
        nv.nnm_backbone(SYS, 0, method="galerkin")


def test_model_rule_vectorised_jacobian_and_energy():
    s = nv.CubicTwoDOF(g2=0.2, gc=0.3, c1=0.0)
    rng = np.random.default_rng(1)
    X = rng.normal(size=(4, 5))
    batch = np.array(s.rule(0.0, X, s.p))
    for j in range(5):
        assert np.allclose(batch[:, j], s.rhs(0.0, X[:, j]))
        J = s.jacobian(0.0, X[:, j])
        Jn = np.empty((4, 4))
        for i in range(4):
            e = np.zeros(4)
            e[i] = 1e-6
            Jn[:, i] = (s.rhs(0.0, X[:, j] + e) - s.rhs(0.0, X[:, j] - e)) / 2e-6
        assert np.allclose(J, Jn, atol=1e-7)
    tr = nv.simulate(s, [1.0, 0.0, -0.5, 0.3], 20.0, rtol=1e-11, atol=1e-12)
    E = s.energy(tr.x)
    assert np.ptp(E) < 1e-8 * E[0]


def test_three_to_one_tongue_by_branch_switching():
    hb1 = nv.nnm_backbone(SYS, 0, (0.1, 600.0), method="harmonic_balance", n_harmonics=11,
                          ds_max=0.5)
    hb2 = nv.nnm_backbone(SYS, 1, (0.1, 600.0), method="harmonic_balance", n_harmonics=11,
                          ds_max=0.5)
    E31 = nv.internal_resonance_energy(hb1, hb2, 3)
    w1, w2 = hb1.frequency_at(E31)[0], hb2.frequency_at(E31)[0]
    assert abs(3 * w1 - w2) < 1e-4
    s31 = nv.nnm_backbone(SYS, 1, (0.1, 600.0), method="harmonic_balance", n_harmonics=39,
                          period_multiple=3, ds_max=0.5)
    lp2 = nv.nnm_first_order(SYS, 1)                      # S31 at omega_2 / 3
    assert s31.frequency[0] == pytest.approx(lp2.frequency(s31.energy[0]) / 3, abs=1e-4)
    bp = s31.special("branch point")[0]
    # Floquet: NNM 2 has the multipliers exp(+-2 pi i / 3) over its own period there
    x = np.zeros(4)
    x[0::2] = np.asarray(bp.u[:-1]).reshape(2, -1).sum(axis=1)
    mu = np.linalg.eigvals(nv.simulate_variational(SYS, x, 2 * np.pi / (3 * bp.u[-1]))
                           .fundamental_matrix)
    assert np.min(np.abs(mu - np.exp(2j * np.pi / 3))) < 1e-4
    tg = nv.nnm_branch_switch(s31, bp, side=1, energy_range=(1.0, 400.0), ds_max=0.5)
    assert tg.success and tg.energy.max() > 350
    assert np.abs(tg.coefficients[:, 0, -1]).max() > 5          # harmonic 1 switched on
    assert tg.periodicity_error(tg.n_points // 2) < 1e-5


def test_branch_switch_bad_input():
    hb = nv.nnm_backbone(SYS, 0, (1e-3, 0.1), method="harmonic_balance", n_harmonics=3)
    with pytest.raises(ValueError, match="branch point"):
        nv.nnm_branch_switch(hb)
    sh = nv.nnm_backbone(SYS, 0, (1e-3, 0.01), method="shooting")
    with pytest.raises(ValueError, match="backbone"):
        nv.nnm_branch_switch(sh)
    with pytest.raises(ValueError, match="period_multiple"):
        nv.nnm_backbone(SYS, 1, method="shooting", period_multiple=3)
    with pytest.raises(ValueError, match="ratio"):
        nv.internal_resonance_energy(hb, hb, ratio=1)


def test_high_energy_start_climbs_from_the_linear_mode():
    far = nv.nnm_backbone(SYS, 0, (100.0, 300.0), method="harmonic_balance", n_harmonics=11)
    near = nv.nnm_backbone(SYS, 0, (1e-2, 300.0), method="harmonic_balance", n_harmonics=11)
    assert far.energy[0] == pytest.approx(100.0) and far.success
    assert far.frequency_at(200.0)[0] == pytest.approx(near.frequency_at(200.0)[0], abs=1e-6)
