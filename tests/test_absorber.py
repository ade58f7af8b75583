"""Nonlinear (cubic) vibration absorber: HB continuation against shooting and closed form."""
import numpy as np
import pytest

import nvlib as nv

TA = nv.TunedAbsorber(m1=1.0, k1=1.0, c1=0.01, m2=0.1, k2=0.0826, c2=0.0305, k3=0.2,
                      F=0.02, omega=0.7)


def test_small_forcing_is_the_linear_absorber():
    ta = TA.with_params(F=1e-3)
    fr = nv.harmonic_balance_response(ta, (0.7, 1.3), n_harmonics=3, dof=0, ds_max=0.05)
    X = np.abs(nv.harmonic_response(*ta.matrices(), [1.0, 0.0], fr.values)[0])
    assert np.max(np.abs(fr.amplitude / 1e-3 / X - 1)) < 2e-3
    # and the linear closed form itself: X1 = F (k2 - m2 w^2 + i c2 w) / det
    w = 0.95
    M, C, K = ta.matrices()
    D = K - w**2 * M + 1j * w * C
    X1 = (D[1, 1]) / (D[0, 0] * D[1, 1] - D[0, 1] * D[1, 0])
    assert abs(abs(X1) - abs(nv.harmonic_response(M, C, K, [1.0, 0.0], w)[0]).item()) < 1e-12


def test_hb_against_shooting_and_monodromy():
    fr = nv.harmonic_balance_response(TA, (0.7, 1.3), n_harmonics=7, dof=0, ds_max=0.05)
    assert fr.success
    for W in (0.8, 0.95, 1.15):
        for sol, st in zip(fr.state_at(W), fr.stable_at(W)):
            orb = nv.shoot(TA.with_params(omega=W), sol.state0)
            assert orb.success
            assert np.max(np.abs(orb.x0 - sol.state0)) < 1e-6
            assert orb.stable == st
            assert np.all(np.abs(orb.floquet.multipliers) < 1)


def test_nonlinearity_detunes_the_absorber():
    fr = nv.harmonic_balance_response(TA, (0.7, 1.3), n_harmonics=3, dof=0, ds_max=0.05)
    X = np.abs(nv.harmonic_response(*TA.matrices(), [1.0, 0.0], fr.values)[0])
    assert fr.peak[1] / 0.02 > 1.2 * X.max()          # the hardening spring breaks equal peaks


def test_fold_window_stability_by_monodromy():
    # a stiffer absorber spring: a fold pair, the middle branch unstable
    ta = TA.with_params(k3=2.0, F=0.01, omega=0.85)
    fr = nv.harmonic_balance_response(ta, (0.85, 1.0), n_harmonics=9, dof=0, ds_max=0.02)
    lo, hi = fr.fold_window()
    assert 0.91 < lo < hi < 0.94
    W = 0.5 * (lo + hi)
    sols, stab = fr.state_at(W), fr.stable_at(W)
    assert stab.tolist() == [True, False, True]
    for sol, st in zip(sols, stab):
        orb = nv.shoot(ta.with_params(omega=W), sol.state0)
        assert orb.success
        assert np.max(np.abs(orb.x0 - sol.state0)) < 1e-4      # H = 9 truncation
        assert orb.stable == st
        assert (np.abs(orb.floquet.multipliers).max() > 1) == (not st)
