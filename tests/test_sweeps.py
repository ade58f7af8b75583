"""Library additions made for lecture 15 (3.5): ``frequency_sweep(method="rk4")``, the
fixed-step compiled path of the frequency sweep, checked against closed forms."""
import numpy as np
import pytest

import nvlib as nv


def test_rk4_sweep_of_a_linear_oscillator_matches_the_closed_form():
    """m x'' + c x' + k x = F sin(omega t): X = F / sqrt((k - m omega^2)^2 + (c omega)^2)."""
    m, c, k, F = 1.0, 0.2, 1.0, 1.0
    sdof = nv.LinearSDOF(m=m, c=c, k=k, F=F, omega=0.5)
    w = np.linspace(0.5, 1.5, 11)
    for direction in ("up", "down"):
        sw = nv.frequency_sweep(sdof, w, direction=direction, n_transient=40, n_record=2,
                                steps_per_period=128, method="rk4")
        assert sw.success and sw.direction == direction
        exact = F / np.sqrt((k - m * sw.values**2) ** 2 + (c * sw.values) ** 2)
        # sampled extrema: relative error <= 1 - cos(pi/128) = 3e-4
        np.testing.assert_allclose(sw.amplitude, exact, rtol=5e-4)
        assert sw.states.shape == (2, w.size)


def test_rk4_sweeps_jump_near_the_multiple_scales_folds():
    """Eq. 1.3.8, x'' + x + 2 eps mu x' + eps x^3 = eps f cos(Omega t), Omega = 1 + eps sigma.

    First-order multiple scales: the folds of mu^2 + (sigma - 3A/8)^2 = f^2/(4A), A = a^2,
    solve 4 kappa^2 mu^2 A^4 - 4 kappa^2 F^2 A^3 + F^4 = 0 (kappa = 3/8, F = f/2),
    sigma = kappa A + F^2/(2 kappa A^2).  The error of the fold detuning is O(eps)."""
    eps, mu, f = 0.0125, 0.25, 1.25
    kap, Fh = 3 / 8, f / 2
    A = np.roots([4 * kap**2 * mu**2, -4 * kap**2 * Fh**2, 0.0, 0.0, Fh**4])
    A = np.sort(A.real[(np.abs(A.imag) < 1e-12) & (A.real > 0)])
    s_low, s_high = kap * A + Fh**2 / (2 * kap * A**2)        # lower fold, upper fold
    assert s_low < s_high
    model = nv.WeaklyForcedDuffing(omega_n=1.0, eps=eps, zeta=mu, alpha=1.0, f=f, Omega=1.0)
    sig = np.arange(0.0, 3.0001, 0.05)
    n_tr = int(4 / (2 * np.pi * eps * mu))                     # four decay times
    up = nv.frequency_sweep(model, 1 + eps * sig, param="Omega", n_transient=n_tr, n_record=2,
                            steps_per_period=64, method="rk4")
    down = nv.frequency_sweep(model, 1 + eps * sig, param="Omega", n_transient=n_tr,
                              n_record=2, direction="down", steps_per_period=64,
                              method="rk4", x0=[0.0, 0.0])
    jumps = []
    for sw in (up, down):
        assert sw.success
        j = int(np.argmax(np.abs(np.diff(sw.amplitude))))
        jumps.append(0.5 * (sw.values[j] + sw.values[j + 1]))
    s_up, s_down = ((np.array(jumps) - 1) / eps)
    assert abs(s_down - s_low) < 0.1 and abs(s_up - s_high) < 12 * eps * s_high
    assert up.amplitude.max() > 2.0 > down.amplitude[-1]       # hysteresis: upper branch only going up


def test_rk4_sweep_reports_an_escape_and_validates_method():
    softening = nv.Duffing(delta=0.1, alpha=1.0, beta=-1.0, gamma=2.0, omega=1.0)
    sw = nv.frequency_sweep(softening, [1.0, 1.1], n_transient=20, n_record=2, method="rk4")
    assert not sw.success and sw.values.size == 0 and "stopped at" in sw.message
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2)
    with pytest.raises(ValueError, match="method"):
        nv.frequency_sweep(duff, [1.0], method="euler")
    with pytest.raises(ValueError, match="steps_per_period"):
        nv.frequency_sweep(duff, [1.0], steps_per_period=2)
