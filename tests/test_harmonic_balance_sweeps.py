"""Harmonic balance of the forced Duffing against exact properties and simulation."""
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import nvlib as nv

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.0)


def test_every_point_satisfies_the_amplitude_equation():
    fr = nv.duffing_frequency_response(DUFF)
    W, a = fr.Omega, fr.amplitude
    kappa = W**2 - 1.0 - 0.75 * 0.3 * a**2
    np.testing.assert_allclose(a**2 * (kappa**2 + (0.1 * W) ** 2), 0.2**2, rtol=1e-9)


def test_peak_and_backbone_crossing():
    fr = nv.duffing_frequency_response(DUFF)
    W_pk, a_pk = fr.peak
    assert a_pk == pytest.approx(0.2 / (0.1 * math.sqrt(1 + 0.225 * a_pk**2 - 0.0025)), rel=1e-9)
    assert W_pk == pytest.approx(math.sqrt(1 + 0.225 * a_pk**2 - 0.005), rel=1e-6)
    # crossing of the backbone Omega^2 = 1 + 0.225 a^2: a = gamma / (delta Omega)
    kappa = fr.Omega**2 - 1 - 0.225 * fr.amplitude**2
    i = np.flatnonzero(np.diff(np.sign(kappa)))[0]
    s = kappa[i] / (kappa[i] - kappa[i + 1])
    W0 = fr.Omega[i] + s * (fr.Omega[i + 1] - fr.Omega[i])
    a0 = fr.amplitude[i] + s * (fr.amplitude[i + 1] - fr.amplitude[i])
    assert a0 == pytest.approx(0.2 / (0.1 * W0), rel=1e-4)


def test_linear_limit_reproduces_the_magnification_factor():
    zeta = 0.1
    fr = nv.duffing_frequency_response(nv.Duffing(delta=2 * zeta, alpha=1.0, beta=0.0, gamma=1.0))
    np.testing.assert_allclose(fr.amplitude, nv.magnification_factor(fr.Omega, zeta), rtol=1e-9)
    assert fr.stable.all() and fr.special_points == ()
    np.testing.assert_allclose(fr.phase, nv.phase_angle(fr.Omega, zeta), atol=1e-9)


def test_stability_and_folds():
    fr = nv.duffing_frequency_response(DUFF)
    assert [sp.kind for sp in fr.special_points] == ["fold", "fold"]
    w_up, w_down = fr.fold_window()
    assert w_up < w_down
    mid = 0.5 * (w_up + w_down)
    amps = fr.amplitudes_at(mid)
    assert amps.size == 3                         # three coexisting solutions
    # the middle one is a saddle of the slow flow: the unstable branch
    J = nv.harmonic_balance.duffing_slow_flow_jacobian
    assert np.trace(J(0.3, 0.2, 1.2, 0.1, 1.0, 0.3)) == pytest.approx(-0.1)


def test_slow_flow_jacobian_matches_finite_differences():
    d, al, be, g, W = 0.1, 1.0, 0.3, 0.2, 1.2

    def slow_flow(t, x, p):
        u, v = x
        kappa = W**2 - al - 0.75 * be * (u**2 + v**2)
        return np.array([-(kappa * v + d * W * u) / (2 * W), (kappa * u - d * W * v + g) / (2 * W)])

    x = np.array([0.4, -0.7])
    np.testing.assert_allclose(nv.harmonic_balance.duffing_slow_flow_jacobian(x[0], x[1], W, d, al, be),
                               nv.numerical_jacobian(slow_flow, 0, x, None), rtol=1e-7)


def test_sweeps_follow_the_stable_branches_and_jump():
    fr = nv.duffing_frequency_response(DUFF)
    values = np.linspace(0.9, 1.5, 13)
    up = nv.frequency_sweep(DUFF, values, direction="up", n_transient=60)
    down = nv.frequency_sweep(DUFF, values, direction="down", n_transient=60, x0=[0.0, 0.0])
    assert up.success and down.success
    w_up, w_down = fr.fold_window()
    for sweep in (up, down):
        for W, a in zip(sweep.values, sweep.amplitude):
            candidates = fr.amplitudes_at(W)
            assert np.min(np.abs(candidates - a)) < 0.03 * a       # on a HB branch
    hi_up = up.amplitude[up.values < w_down].max()
    lo_up = up.amplitude[up.values > w_down].max()
    assert hi_up > 1.0 > 0.5 > lo_up                            # jump down past the fold


def test_sweep_bad_input_and_escape():
    with pytest.raises(ValueError, match="values"):
        nv.frequency_sweep(DUFF, [])
    with pytest.raises(ValueError, match="param"):
        nv.frequency_sweep(DUFF, [1.0], param="Omega")
    with pytest.raises(ValueError, match="direction"):
        nv.frequency_sweep(DUFF, [1.0], direction="sideways")
    with pytest.raises(ValueError, match="no forcing period"):
        nv.frequency_sweep(nv.LinearSDOF(), [1.0])
    soft = nv.Duffing(delta=0.0, alpha=1.0, beta=-1.0, gamma=2.0)
    res = nv.frequency_sweep(soft, [1.0, 1.1], n_transient=20)
    assert not res.success and "escaped" in res.message


def test_hb_bad_input():
    with pytest.raises(ValueError, match="delta"):
        nv.duffing_frequency_response(nv.Duffing(delta=0.0, gamma=1.0))
    with pytest.raises(ValueError, match="Duffing"):
        nv.duffing_frequency_response(nv.LinearSDOF())


def square(x):
    return x * x


def test_map_parameters_serial_and_with_executor():
    assert nv.map_parameters(square, [1, 2, 3]) == [1, 4, 9]
    with ThreadPoolExecutor(2) as pool:
        assert nv.map_parameters(square, range(5), executor=pool) == [0, 1, 4, 9, 16]
    with pytest.raises(ValueError, match="values"):
        nv.map_parameters(square, [])
