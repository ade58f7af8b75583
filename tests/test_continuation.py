"""Continuation against normal forms with known bifurcation points, the logistic map and
the harmonic-balance response curve of the Duffing oscillator."""
import math
import warnings

import numpy as np
import pytest

import nvlib as nv
from nvlib.continuation import (Branch, SpecialPoint, continuation, continue_equilibria,
                                continue_periodic_orbits)


def saddle_node(u, lam):
    return np.array([lam - u[0] ** 2])


def pitchfork(u, lam):
    return np.array([lam * u[0] - u[0] ** 3])


def hopf_normal_form(u, lam):
    x, y = u
    r2 = x * x + y * y
    return np.array([lam * x - y - x * r2, x + lam * y - y * r2])


def logistic(u, r):
    return np.array([r * u[0] * (1 - u[0]) - u[0]])


# -- folds ------------------------------------------------------------------------------
def test_saddle_node_fold_by_arclength_turns_round():
    br = continuation(saddle_node, [1.0], 1.0, direction=-1, lam_range=(-1.0, 1.0))
    assert br.success and br.status == "lam_range reached"
    np.testing.assert_allclose(br.lam, br.u[0] ** 2, atol=1e-9)     # on the branch
    assert br.lam.min() > -1e-9                                          # no solution below 0
    assert br.u[0, 0] == pytest.approx(1.0) and br.u[0, -1] == pytest.approx(-1.0)
    assert br.lam[-1] == 1.0                                             # ends on the bound
    folds = br.special_points
    assert [sp.kind for sp in folds] == ["fold"]
    fold = folds[0]
    assert abs(fold.lam) < 1e-6 and abs(fold.u[0]) < 1e-3 and fold.refined
    # F_u = -2u: the upper branch is stable, the lower one unstable
    away = np.abs(br.u[0]) > 1e-8
    np.testing.assert_array_equal(br.stable[away], br.u[0, away] > 0)
    assert br.tangents.shape == (2, br.n_points)
    np.testing.assert_allclose(np.linalg.norm(br.tangents, axis=0), 1.0, rtol=1e-12)


def test_natural_continuation_stops_at_the_fold_with_a_reason():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        br = continuation(saddle_node, [1.0], 1.0, direction=-1, lam_range=(-1.0, 1.0),
                          method="natural")
    assert not br.success and br.status == "lost branch"
    assert "fold" in br.reason and "arclength" in br.reason and br.message == br.reason
    assert np.all(br.u[0] > 0)                    # never jumped to the lower branch
    np.testing.assert_allclose(br.lam, br.u[0] ** 2, atol=1e-9)
    assert br.lam.min() < 1e-3                       # got close to the fold
    (fold,) = br.special_points
    assert fold.kind == "fold" and not fold.refined and 0 <= fold.lam < 1e-3


def test_s_shaped_branch_has_two_folds():
    # x' = lam + x - x^3: folds where 1 - 3x^2 = 0, lam = -/+ 2 / (3 sqrt 3)
    br = continuation(lambda u, lam: np.array([lam + u[0] - u[0] ** 3]), [-1.5], -1.5,
                      lam_range=(-1.5, 1.5))
    assert br.status == "lam_range reached"
    lam_f = 2 / (3 * math.sqrt(3))
    assert [sp.kind for sp in br.special_points] == ["fold", "fold"]
    np.testing.assert_allclose([sp.lam for sp in br.special_points], [lam_f, -lam_f], atol=1e-6)
    np.testing.assert_allclose([sp.u[0] for sp in br.special_points],
                               [-1 / math.sqrt(3), 1 / math.sqrt(3)], atol=1e-6)
    # the middle part (between the folds) is the unstable one
    x_f = 1 / math.sqrt(3)
    mid = np.abs(br.u[0]) < x_f - 1e-6
    outer = np.abs(br.u[0]) > x_f + 1e-6
    assert not br.stable[mid].any() and br.stable[outer].all()


# -- bifurcations -----------------------------------------------------------------------
@pytest.mark.parametrize("method", ["arclength", "natural"])
@pytest.mark.parametrize("with_jac", [False, True])
def test_pitchfork_branch_point_on_the_trivial_branch(method, with_jac):
    jac = (lambda u, lam: np.array([[lam - 3 * u[0] ** 2]])) if with_jac else None
    br = continuation(pitchfork, [0.0], -1.0, lam_range=(-1.0, 1.0), method=method, jac=jac)
    assert br.success
    np.testing.assert_allclose(br.u, 0.0, atol=1e-12)
    (bp,) = br.special_points
    assert bp.kind == "branch point" and abs(bp.lam) < 1e-6
    np.testing.assert_array_equal(br.stable, br.lam < 0)


def test_hopf_point_of_the_normal_form():
    br = continuation(hopf_normal_form, [0.0, 0.0], -0.5, lam_range=(-0.5, 0.5))
    assert br.success
    (hopf,) = br.special_points
    assert hopf.kind == "hopf" and abs(hopf.lam) < 1e-6
    # eigenvalues lam +/- i: the emerging oscillation has frequency 1 rad/s
    np.testing.assert_allclose(np.sort(hopf.eigenvalues.imag), [-1.0, 1.0], atol=1e-6)
    np.testing.assert_allclose(br.eigenvalues.real, np.vstack([br.lam, br.lam]), atol=1e-8)
    np.testing.assert_array_equal(br.stable, br.lam < 0)


@pytest.mark.parametrize("method", ["arclength", "natural"])
@pytest.mark.parametrize("user_stability", [False, True])
def test_logistic_map_period_doubling_at_r_3(method, user_stability):
    stab = (lambda u, r: [r * (1 - 2 * u[0])]) if user_stability else None
    br = continuation(logistic, [0.5], 2.0, lam_range=(2.0, 3.5), kind="map", method=method,
                      stability=stab)
    assert br.success and br.lam[-1] == 3.5
    np.testing.assert_allclose(br.u[0], 1 - 1 / br.lam, atol=1e-9)    # x* = 1 - 1/r
    np.testing.assert_allclose(br.eigenvalues[0].real, 2 - br.lam, atol=1e-6)
    (pd,) = br.special_points
    assert pd.kind == "period doubling" and pd.lam == pytest.approx(3.0, abs=1e-6)
    assert pd.u[0] == pytest.approx(2 / 3, abs=1e-6)
    np.testing.assert_array_equal(br.stable, br.lam < 3)


def test_logistic_transcritical_is_a_branch_point_of_the_map():
    # trivial fixed point u = 0, multiplier r: through +1 at r = 1 without a fold
    br = continuation(logistic, [0.0], 0.5, lam_range=(0.5, 1.5), kind="map")
    (bp,) = br.special_points
    assert bp.kind == "branch point" and abs(bp.lam - 1.0) < 1e-6


def test_delayed_logistic_map_neimark_sacker_at_a_2():
    # x' = a x (1 - y), y' = x: fixed point x* = y* = 1 - 1/a, multipliers on |mu| = 1
    # at a = 2, mu = exp(+/- i pi/3)
    def delayed(u, a):
        x, y = u
        return np.array([a * x * (1 - y) - x, x - y])
    br = continuation(delayed, [0.4, 0.4], 1.5, kind="map", lam_range=(1.5, 2.5))
    (ns,) = br.special_points
    assert ns.kind == "neimark-sacker" and ns.lam == pytest.approx(2.0, abs=1e-6)
    np.testing.assert_allclose(np.sort_complex(ns.eigenvalues),
                               [np.exp(-1j * np.pi / 3), np.exp(1j * np.pi / 3)], atol=1e-6)
    np.testing.assert_array_equal(br.stable, br.lam < 2)


def test_trivial_multiplier_can_be_excluded():
    # a stability function that also returns a trivial multiplier 1 (as for autonomous orbits)
    br = continuation(logistic, [0.5], 2.0, lam_range=(2.0, 3.5), kind="periodic",
                      stability=lambda u, r: [1.0, r * (1 - 2 * u[0])], exclude_trivial=True)
    assert [sp.kind for sp in br.special_points] == ["period doubling"]
    assert br.special_points[0].lam == pytest.approx(3.0, abs=1e-6)
    assert br.eigenvalues.shape == (1, br.n_points)


def test_closed_branch_and_max_steps():
    circle = continuation(lambda u, lam: np.array([u[0] ** 2 + lam**2 - 1]), [0.5], 0.0)
    assert circle.success and circle.status == "completed"
    np.testing.assert_allclose(circle.u[0] ** 2 + circle.lam**2, 1.0, atol=1e-9)
    np.testing.assert_allclose(sorted(sp.lam for sp in circle.special_points), [-1.0, 1.0],
                               atol=1e-6)                 # two folds of lam on the circle
    short = continuation(saddle_node, [1.0], 1.0, max_steps=5)
    assert short.status == "max_steps" and short.n_points == 6 and short.success


# -- system wrappers --------------------------------------------------------------------
def test_continue_equilibria_duffing_pitchfork_in_alpha():
    duff = nv.Duffing(delta=0.2, alpha=1.0, beta=1.0)
    br = continue_equilibria(duff, "alpha", [0.0, 0.0], (-1.0, 1.0), direction=-1)
    assert br.success and br.param_name == "alpha" and br.state_names == ("x", "v")
    (bp,) = br.special_points
    assert bp.kind == "branch point" and abs(bp.lam) < 1e-6
    np.testing.assert_array_equal(br.stable, br.lam > 0)


def test_continue_equilibria_hopf_of_a_system_and_the_parameter_range():
    hopf = nv.System(lambda t, x, p: hopf_normal_form(x, p.mu), ("x", "y"), {"mu": -0.4})
    br = continue_equilibria(hopf, "mu", [0.0, 0.0], (-0.4, 0.4))
    (sp,) = br.special_points
    assert sp.kind == "hopf" and abs(sp.lam) < 1e-6
    # van der Pol: eps >= 0, so the window is cut at eps = 0 (where the focus becomes a centre)
    vdp = continue_equilibria(nv.VanDerPol(eps=0.5), "eps", [0.0, 0.0], (-1.0, 1.0), direction=-1)
    assert vdp.status == "lam_range reached" and vdp.lam.min() == 0.0
    assert not vdp.stable[vdp.lam > 0].any()


def test_duffing_response_curve_by_periodic_orbit_continuation():
    # continue the T-periodic response in the forcing frequency through both folds and
    # compare with one-term harmonic balance (accurate here: 3rd harmonic ~1 % of a)
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=0.6)
    hb = nv.duffing_frequency_response(duff)
    W0 = 0.6
    a0 = hb.amplitudes_at(W0)[0]
    kappa = W0**2 - 1 - 0.225 * a0**2
    den = kappa**2 + (0.1 * W0) ** 2
    guess = [-0.2 * kappa / den, W0 * 0.2 * 0.1 * W0 / den]          # x(0) = u, v(0) = W v
    br = continue_periodic_orbits(duff, "omega", guess, (0.6, 2.0), ds=0.05, ds_max=0.2)
    assert br.success and br.status == "lam_range reached" and br.kind == "periodic"
    assert br.lam[0] == 0.6 and br.lam[-1] == 2.0
    folds = br.special_points
    assert [sp.kind for sp in folds] == ["cyclic fold", "cyclic fold"]
    hb_folds = [sp.value for sp in hb.special_points]
    np.testing.assert_allclose(sorted(sp.lam for sp in folds), hb_folds, rtol=0.02)
    for sp in folds:                                 # a Floquet multiplier at +1
        assert np.min(np.abs(sp.eigenvalues - 1.0)) < 1e-5
    # stability along the branch agrees with HB; compare (u, v) = (x(0), v(0)/W)
    hb_uv = np.column_stack([hb.amplitude * np.cos(hb.phase), hb.amplitude * np.sin(hb.phase)])
    lo, hi = hb_folds
    checked = 0
    for (x, v), W, stable in zip(br.u.T, br.lam, br.stable):
        if min(abs(W - lo), abs(W - hi)) < 0.02:
            continue                                 # too close to a fold to pair points
        dist = ((hb.Omega - W) / 0.01) ** 2 + np.sum((hb_uv - [x, v / W]) ** 2, axis=1) / 0.05**2
        i = int(np.argmin(dist))
        assert stable == hb.stable[i]
        checked += 1
    assert checked > 15
    # stable -> (fold) unstable -> (fold) stable, changing exactly at the folds
    changes = np.flatnonzero(np.diff(br.stable.astype(int)))
    assert list(changes) == [sp.index for sp in folds]
    # every point is a periodic orbit: shooting from it converges at once
    from nvlib.shooting import shoot
    k = folds[0].index + 2                           # an unstable point
    orbit = shoot(duff.with_params(omega=br.lam[k]), br.u[:, k])
    assert orbit.success and orbit.iterations <= 1 and not orbit.stable


def test_natural_continuation_of_the_duffing_response_stops_at_the_upper_fold():
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2, omega=1.0)
    hb = nv.duffing_frequency_response(duff)
    a0 = hb.amplitudes_at(1.0)[0]
    kappa = 1 - 1 - 0.225 * a0**2
    den = kappa**2 + 0.1**2
    br = continue_periodic_orbits(duff, "omega", [-0.2 * kappa / den, 0.2 * 0.1 / den],
                                  (1.0, 1.5), method="natural", ds=0.02, ds_max=0.05)
    assert not br.success and br.status == "lost branch" and "fold" in br.reason
    w_fold = max(sp.value for sp in hb.special_points)
    assert br.lam[-1] == pytest.approx(w_fold, rel=0.02)
    assert np.all(np.diff(br.lam) > 0) and br.stable.all()  # stayed on the upper branch


def test_period_doubling_of_the_two_well_duffing_orbit():
    # the in-well orbit of x'' + 0.3 x' - x + x^3 = gamma cos 1.2 t doubles its period as
    # gamma grows; at the detected point the monodromy (computed afresh, without the
    # parameter sensitivity) has a multiplier -1
    from nvlib.floquet import monodromy
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=1.0, gamma=0.1, omega=1.2)
    settled = nv.simulate(duff, [1.0, 0.0], 100 * duff.period, t_eval=[100 * duff.period])
    br = continue_periodic_orbits(duff, "gamma", settled.final_state, (0.1, 0.4), ds=0.02,
                                  ds_max=0.05)
    assert br.success
    (pd,) = br.special_points
    assert pd.kind == "period doubling" and pd.refined and 0.1 < pd.lam < 0.4
    fl = monodromy(duff.with_params(gamma=pd.lam), pd.u)
    np.testing.assert_allclose(fl.final_state, pd.u, atol=1e-8)     # a periodic orbit
    assert np.min(np.abs(fl.multipliers + 1.0)) < 1e-6
    np.testing.assert_array_equal(br.stable, br.lam < pd.lam)


# -- failures, input checks, plot -------------------------------------------------------
def test_a_start_off_the_branch_is_a_value_error_naming_x0():
    with pytest.raises(ValueError, match="`x0` is not on"):
        continuation(lambda u, lam: np.array([u[0] ** 2 + 1.0]), [0.3], 0.0)


def test_bad_input_raises_value_error_naming_the_argument():
    with pytest.raises(ValueError, match="x0"):
        continuation(saddle_node, [], 1.0)
    with pytest.raises(ValueError, match="x0"):
        continuation(saddle_node, [np.nan], 1.0)
    with pytest.raises(ValueError, match="lam0"):
        continuation(saddle_node, [1.0], np.nan)
    with pytest.raises(ValueError, match="ds"):
        continuation(saddle_node, [1.0], 1.0, ds=0.0)
    with pytest.raises(ValueError, match="ds"):
        continuation(saddle_node, [1.0], 1.0, ds=-0.01)
    with pytest.raises(ValueError, match="ds"):
        continuation(saddle_node, [1.0], 1.0, ds=1.0, ds_max=0.1)
    with pytest.raises(ValueError, match="method"):
        continuation(saddle_node, [1.0], 1.0, method="newton")
    with pytest.raises(ValueError, match="kind"):
        continuation(saddle_node, [1.0], 1.0, kind="torus")
    with pytest.raises(ValueError, match="lam0"):
        continuation(saddle_node, [1.0], 1.0, lam_range=(2.0, 3.0))
    with pytest.raises(ValueError, match="lam_range"):
        continuation(saddle_node, [1.0], 1.0, lam_range=(3.0, 2.0))
    with pytest.raises(ValueError, match="direction"):
        continuation(saddle_node, [1.0], 1.0, direction=0)
    with pytest.raises(ValueError, match="F"):
        continuation(lambda u, lam: np.zeros(3), [1.0], 1.0)
    with pytest.raises(ValueError, match="F"):
        continuation("F", [1.0], 1.0)
    with pytest.raises(ValueError, match="param"):
        continue_equilibria(nv.Duffing(), "omega_n", [0.0, 0.0], (0.0, 1.0))
    with pytest.raises(ValueError, match="continue_periodic_orbits"):
        continue_equilibria(nv.Duffing(gamma=0.3), "alpha", [0.0, 0.0], (0.0, 2.0))
    with pytest.raises(ValueError, match="not periodically forced"):
        continue_periodic_orbits(nv.Duffing(), "omega", [0.0, 0.0], (0.5, 2.0))


def test_branch_repr_and_plot():
    br = continuation(saddle_node, [1.0], 1.0, direction=-1, lam_range=(-1.0, 1.0))
    assert isinstance(br, Branch) and isinstance(br.special_points[0], SpecialPoint)
    text = repr(br)
    assert text.startswith("Branch(") and "fold" in text and len(text) < 250
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    artists = br.plot(ax=ax)
    styles = {a.get_linestyle() for a in artists if hasattr(a, "get_linestyle")}
    assert {"-", "--"} <= styles                       # stable solid, unstable dashed
    assert any(getattr(a, "get_text", lambda: "")() == "fold" for a in artists)
    assert br.plot(norm="l2") and br.plot(norm=np.abs(br.u[0]))
    with pytest.raises(ValueError, match="component"):
        br.plot(component=3)


def test_branch_values_at_finds_every_crossing():
    """An S-shaped branch x = y^3 - 3y, traced in y, crosses x = 0 at y = 0, +-sqrt(3);
    linear interpolation of a fine polyline gives them to O(h^2)."""
    y = np.linspace(-2.5, 2.5, 5001)
    x = y**3 - 3 * y
    np.testing.assert_allclose(nv.branch_values_at(x, y, 0.0), [-np.sqrt(3), 0.0, np.sqrt(3)],
                               atol=1e-5)
    assert nv.branch_values_at(x, y, 5.0).size == 1              # beyond the folds
    assert nv.branch_values_at(x, y, 100.0).size == 0            # the branch never gets there
    assert nv.branch_values_at([1.0, 1.0], [0.0, 1.0], 1.0).size == 0  # vertical segment: skipped
