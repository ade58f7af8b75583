"""Shooting against the closed-form linear steady state, harmonic balance of the Duffing
oscillator and the published van der Pol limit cycle; failures reported, not raised."""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv
from nvlib.shooting import PeriodicOrbit, shoot

DUFF = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.0)
HB = nv.duffing_frequency_response(DUFF)


def hb_guess(W, a, d=0.1, al=1.0, be=0.3, g=0.2):
    """State at t = 0 of x = u cos Wt + v sin Wt on the harmonic-balance solution of amplitude a."""
    kappa = W**2 - al - 0.75 * be * a**2
    den = kappa**2 + (d * W) ** 2
    u, v = -g * kappa / den, g * d * W / den
    return np.array([u, W * v])


def hb_stable(W, a):
    """Slow-flow stability of the HB point nearest (W, a)."""
    i = np.argmin(((HB.Omega - W) / W) ** 2 + ((HB.amplitude - a) / a) ** 2)
    return bool(HB.stable[i])


# -- linear: the closed form ------------------------------------------------------------
def test_forced_linear_oscillator_matches_the_closed_form_steady_state():
    m, c, k, F, w = 1.5, 0.4, 6.0, 2.0, 1.7
    sdof = nv.LinearSDOF(m=m, c=c, k=k, F=F, omega=w)
    orbit = shoot(sdof, [0.0, 0.0])
    assert orbit.success and orbit.status == "converged"
    assert 1 <= orbit.iterations <= 2                 # linear: Newton is exact in one step
    ss = nv.steady_state(m, c, k, F, w)
    X, phi = float(ss.amplitude), float(ss.phase)
    # x = X sin(w t - phi): x(0) = -X sin(phi), v(0) = X w cos(phi)
    np.testing.assert_allclose(orbit.x0, [-X * math.sin(phi), X * w * math.cos(phi)], atol=1e-9)
    assert orbit.amplitude() == pytest.approx(X, rel=1e-9)
    assert orbit.period == pytest.approx(2 * math.pi / w, rel=1e-15)
    # Floquet multipliers of the linear system: exp(lambda T), modulus exp(-c T / 2m)
    np.testing.assert_allclose(np.abs(orbit.floquet.multipliers),
                               math.exp(-c / (2 * m) * orbit.period), rtol=1e-9)
    assert orbit.stable and not orbit.autonomous and orbit.residual_norm < 1e-10


# -- Duffing: harmonic balance ----------------------------------------------------------
@pytest.mark.parametrize("W, n_orbits", [(0.8, 1), (1.2, 3), (1.22, 3), (1.6, 1)])
def test_duffing_orbits_match_harmonic_balance(W, n_orbits):
    duff = DUFF.with_params(omega=W)
    amps = HB.amplitudes_at(W)
    assert amps.size == n_orbits
    orbits = [shoot(duff, hb_guess(W, a)) for a in amps]
    for a, orbit in zip(amps, orbits):
        assert orbit.success, orbit.message
        assert orbit.amplitude() == pytest.approx(a, rel=0.02)           # one-term HB: ~2 %
        assert orbit.stable == hb_stable(W, a)
    x0s = np.array([o.x0 for o in orbits])
    if n_orbits == 3:                                   # three distinct coexisting orbits
        assert np.min(np.linalg.norm(x0s[:, None] - x0s[None], axis=-1)
                      + 10 * np.eye(3)) > 0.1
        low, mid, high = orbits
        assert low.stable and high.stable and not mid.stable
        mu = mid.floquet.multipliers
        assert abs(mu[0].imag) < 1e-12 and mu[0].real > 1.0        # a saddle: real mu > 1
        assert mid.floquet.crossing == "+1"
        for o in orbits:                                 # Liouville: det M = exp(-delta T)
            assert np.prod(o.floquet.multipliers).real == pytest.approx(
                math.exp(-0.1 * o.period), rel=1e-9)


def test_duffing_orbit_is_an_attractor_of_the_simulation():
    # independent of Newton: the stable large orbit at W = 1.2 is where a long run settles
    duff = DUFF.with_params(omega=1.2)
    orbit = shoot(duff, hb_guess(1.2, HB.amplitudes_at(1.2)[-1]))
    traj = nv.simulate(duff, orbit.x0 + [0.05, -0.05], 200 * orbit.period,
                       t_eval=[200 * orbit.period])
    np.testing.assert_allclose(traj.final_state, orbit.x0, atol=1e-6)


# -- van der Pol: the published limit cycle ---------------------------------------------
T_VDP = 6.6632868593231          # eps = 1 (e.g. Strogatz; many independent computations)
A_VDP = 2.0086198608748


@pytest.mark.parametrize("guess, phase, T0", [([2.0, 0.0], "v", 6.5), ([0.0, 2.5], 0, 7.0)])
def test_van_der_pol_limit_cycle(guess, phase, T0):
    vdp = nv.VanDerPol(eps=1.0)
    orbit = shoot(vdp, guess, period_guess=T0, phase_index=phase)
    assert orbit.success and orbit.autonomous, orbit.message
    assert orbit.period == pytest.approx(T_VDP, abs=1e-5)
    assert orbit.amplitude() == pytest.approx(A_VDP, abs=1e-3)
    fl = orbit.floquet
    assert fl.multipliers[fl.trivial_index] == pytest.approx(1.0, abs=1e-6)
    # the other multiplier is exp(int div f dt) = exp(int eps (1 - x^2) dt) (Liouville)
    traj = orbit.trajectory(n_points=4001)
    x = traj["x"][:-1]
    integral = 1.0 * (1 - x**2).mean() * orbit.period
    other = fl.nontrivial_multipliers[0]
    assert abs(other.imag) < 1e-12 and 0 < other.real < 1
    assert other.real == pytest.approx(math.exp(integral), rel=1e-6)
    assert orbit.stable and fl.crossing == "stable"


def test_trajectory_is_cached_and_plot_returns_artists():
    orbit = shoot(nv.VanDerPol(eps=1.0), [2.0, 0.0], period_guess=6.5, phase_index="v")
    assert orbit.trajectory() is orbit.trajectory()
    assert isinstance(orbit, PeriodicOrbit)
    text = repr(orbit)
    assert text.startswith("PeriodicOrbit(") and "converged" in text and len(text) < 200
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    artists = orbit.plot(ax=ax)
    assert len(artists) == 2 and artists[0].get_linestyle() == "-"
    mid = shoot(DUFF.with_params(omega=1.2), hb_guess(1.2, HB.amplitudes_at(1.2)[1]))
    assert mid.plot(ax=ax)[0].get_linestyle() == "--"        # unstable: dashed


# -- failures are reported --------------------------------------------------------------
def no_warnings(func, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return func(*args, **kwargs)


def test_undamped_resonance_has_no_periodic_orbit():
    # x'' + x = cos t: the response grows like t sin t, M = I, so M - I is singular
    orbit = no_warnings(shoot, nv.LinearSDOF(c=0.0, k=1.0, F=1.0, omega=1.0), [0.0, 0.0])
    assert not orbit.success and not orbit.stable
    assert orbit.status == "singular" and "+1" in orbit.message


def test_escaping_trajectory_is_reported():
    soft = nv.Duffing(delta=0.0, alpha=1.0, beta=-1.0, gamma=2.0)      # escapes the well
    orbit = no_warnings(shoot, soft, [0.0, 0.0])
    assert not orbit.success and orbit.status == "escaped" and "escaped" in orbit.message


def test_autonomous_system_without_a_cycle_is_reported():
    # a damped oscillator has no periodic orbit through x = 1
    orbit = no_warnings(shoot, nv.LinearSDOF(c=0.5, k=1.0), [1.0, 0.0], period_guess=6.0,
                        phase_index=0)
    assert not orbit.success and orbit.status in ("diverged", "max_iter", "singular")
    assert orbit.message
    # a drift x' = 1 never returns
    drift = nv.System(lambda t, x, p: [1.0], ("x",))
    orbit = no_warnings(shoot, drift, [0.0], period_guess=1.0, max_iter=10)
    assert not orbit.success


def test_autonomous_shooting_onto_an_equilibrium_is_not_success():
    # started at the equilibrium of the damped oscillator (v = 0 section through it)
    orbit = no_warnings(shoot, nv.LinearSDOF(c=0.5, k=1.0), [0.0, 0.0], period_guess=6.0,
                        phase_index=1)
    assert not orbit.success and orbit.status in ("equilibrium", "singular")


def test_bad_input_raises_value_error_naming_the_argument():
    duff = DUFF.with_params(omega=1.2)
    with pytest.raises(ValueError, match="x0"):
        shoot(duff, [0.0])
    with pytest.raises(ValueError, match="x0"):
        shoot(duff, [np.nan, 0.0])
    with pytest.raises(ValueError, match="period"):
        shoot(duff, [0.0, 0.0], period=0.0)
    with pytest.raises(ValueError, match="period_guess"):
        shoot(nv.VanDerPol(), [2.0, 0.0])
    with pytest.raises(ValueError, match="period_guess"):
        shoot(nv.VanDerPol(), [2.0, 0.0], period_guess=-6.0)
    with pytest.raises(ValueError, match="not both"):
        shoot(nv.VanDerPol(), [2.0, 0.0], period=6.0, period_guess=6.0)
    with pytest.raises(ValueError, match="out of range"):
        shoot(nv.VanDerPol(), [2.0, 0.0], period_guess=6.0, phase_index=5)
    with pytest.raises(ValueError, match="max_iter"):
        shoot(duff, [0.0, 0.0], max_iter=0)
    with pytest.raises(ValueError, match="tol"):
        shoot(duff, [0.0, 0.0], tol=-1.0)
