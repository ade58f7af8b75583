"""Bifurcation of fixed points: normal forms, eigenvalue paths, two-parameter fold curves."""
import numpy as np
import pytest

import nvlib as nv


# ---------------------------------------------------------------------------------------
# Normal forms: closed form against the rule and against continuation
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", list(nv.NORMAL_FORMS))
def test_closed_form_branches_are_equilibria_with_the_right_stability(kind):
    model = nv.bifurcation_normal_form(kind, mu=0.0)
    mu = np.linspace(-1.0, 1.0, 41)
    diagram = model.diagram((-1.0, 1.0), n=41)
    assert diagram.success and len(diagram.branches) >= 2
    np.testing.assert_allclose(diagram.mu, mu)
    for br in model.branches(mu):
        ok = np.isfinite(br.x)
        assert ok.any()
        for m, x, stable in zip(mu[ok], br.x[ok], br.stable[ok]):
            s = model.with_params(mu=float(m))
            if kind.endswith("hopf"):     # x is the radius: check the polar equation
                ell = s.p.l1
                assert abs(m * x + ell * x**3) < 1e-12
                lam = m + 3 * ell * x**2
            else:
                assert abs(s.rhs(0.0, [x])[0]) < 1e-12
                lam = s.jacobian(0.0, [x])[0, 0]
            if abs(lam) > 1e-12:
                assert stable == (lam < 0)
    assert diagram.plot()


def test_saddle_node_continuation_reproduces_the_closed_form():
    br = nv.continue_equilibria(nv.SaddleNode(mu=1.0), "mu", [1.0], (-1.0, 1.0), direction=-1)
    assert br.success
    np.testing.assert_allclose(br.u[0] ** 2, br.lam, atol=1e-10)
    np.testing.assert_array_equal(br.stable[np.abs(br.u[0]) > 1e-6],
                                  br.u[0, np.abs(br.u[0]) > 1e-6] > 0)
    folds = br.special("fold")
    assert len(folds) == 1 and abs(folds[0].lam) < 1e-10 and abs(folds[0].u[0]) < 1e-5


def test_transcritical_continuation_exchange_of_stability():
    model = nv.Transcritical(mu=-1.0)
    trivial = nv.continue_equilibria(model, "mu", [0.0], (-1.0, 1.0))
    np.testing.assert_allclose(trivial.u[0], 0.0, atol=1e-12)
    bp = trivial.special("branch point")
    assert len(bp) == 1 and abs(bp[0].lam) < 1e-10
    np.testing.assert_array_equal(trivial.stable[np.abs(trivial.lam) > 1e-9],
                                  trivial.lam[np.abs(trivial.lam) > 1e-9] < 0)
    other = nv.continue_equilibria(model, "mu", [-1.0], (-1.0, 1.0))
    np.testing.assert_allclose(other.u[0], other.lam, atol=1e-10)
    np.testing.assert_array_equal(other.stable[np.abs(other.lam) > 1e-9],
                                  other.lam[np.abs(other.lam) > 1e-9] > 0)


@pytest.mark.parametrize("c", [-1.0, 1.0])
def test_pitchfork_continuation(c):
    model = nv.Pitchfork(mu=-1.0, c=c)
    trivial = nv.continue_equilibria(model, "mu", [0.0], (-1.0, 1.0))
    bp = trivial.special("branch point")
    assert len(bp) == 1 and abs(bp[0].lam) < 1e-10
    # the non-trivial branch x^2 = -mu/c, away from the branch point
    mu0 = 1.0 if c < 0 else -1.0
    rng = (0.1, 1.0) if c < 0 else (-1.0, -0.1)
    br = nv.continue_equilibria(model.with_params(mu=mu0), "mu", [1.0], rng,
                                direction=-1 if c < 0 else 1)
    np.testing.assert_allclose(br.u[0] ** 2, -br.lam / c, atol=1e-10)
    assert np.all(br.stable == (c < 0))        # super: stable, sub: unstable


def test_imperfect_pitchfork_fold_from_continuation_and_closed_form():
    h = 0.1
    model = nv.ImperfectPitchfork(h=h, mu=2.0)
    lower = [b for b in model.branches([2.0]) if b.name == "lower"][0].x
    br = nv.continue_equilibria(model, "mu", lower, (-1.0, 2.0), direction=-1)
    fold = br.special("fold")
    mu_f = 3 * (h / 2) ** (2 / 3)
    assert len(fold) == 1 and abs(fold[0].lam - mu_f) < 1e-9
    assert abs(fold[0].u[0] + np.sqrt(mu_f / 3)) < 1e-6
    assert model.critical_points()[0]["mu"] == pytest.approx(mu_f, rel=1e-14)
    x = br.u[0]
    np.testing.assert_allclose(h + br.lam * x - x**3, 0.0, atol=1e-10)
    lam = br.lam - 3 * x**2
    np.testing.assert_array_equal(br.stable[np.abs(lam) > 1e-8], lam[np.abs(lam) > 1e-8] < 0)


@pytest.mark.parametrize("ell", [-1.0, 1.0])
def test_hopf_normal_form_continuation_finds_the_hopf_point(ell):
    omega = 2.0
    br = nv.continue_equilibria(nv.Hopf(mu=-1.0, omega=omega, l1=ell), "mu", [0.0, 0.0],
                                (-1.0, 1.0))
    hopf = br.special("hopf")
    assert len(hopf) == 1 and abs(hopf[0].lam) < 1e-10
    assert np.max(np.abs(hopf[0].eigenvalues.imag)) == pytest.approx(omega, rel=1e-10)
    # first Lyapunov coefficient from nvlib.perturbation: sign = criticality
    sp = pytest.importorskip("sympy")
    x, y, mu = sp.symbols("x y mu")
    r2 = x**2 + y**2
    nf = nv.perturbation.normal_form_hopf((mu * x - omega * y + ell * x * r2,
                                           omega * x + mu * y + ell * y * r2), (x, y),
                                          param=mu)
    assert float(nf.a) == pytest.approx(ell) and float(nf.d) == pytest.approx(1.0)
    assert nf.criticality == ("supercritical" if ell < 0 else "subcritical")


def test_normal_form_factory_and_bad_input():
    assert nv.bifurcation_normal_form("subcritical pitchfork").kind == "subcritical pitchfork"
    assert isinstance(nv.bifurcation_normal_form("supercritical hopf", omega=3.0), nv.Hopf)
    with pytest.raises(ValueError, match="kind"):
        nv.bifurcation_normal_form("cusp")
    with pytest.raises(ValueError, match="c"):
        nv.Pitchfork(c=0.0)
    with pytest.raises(ValueError, match="mu_range"):
        nv.SaddleNode().diagram((1.0, -1.0))
    with pytest.raises(ValueError, match="mu"):
        nv.SaddleNode().branches([np.nan])


# ---------------------------------------------------------------------------------------
# Eigenvalue paths
# ---------------------------------------------------------------------------------------
def test_saddle_node_real_eigenvalue_through_zero_at_the_fold():
    values = np.linspace(1.0, 0.01, 30)
    path = nv.eigenvalue_path(nv.SaddleNode(mu=1.0), "mu", values, [1.0])
    assert path.success and path.eigenvalues.shape == (1, 30) and path.x.shape == (1, 30)
    np.testing.assert_allclose(path.eigenvalues[0].real, -2 * np.sqrt(values), rtol=1e-9)
    # Newton per value cannot pass the fold: the loss is reported
    lost = nv.eigenvalue_path(nv.SaddleNode(mu=1.0), "mu", np.linspace(1.0, -1.0, 21), [1.0])
    assert not lost.success and lost.status == "lost branch"
    # pseudo-arclength goes round it: the eigenvalue -2x changes sign at mu = 0
    arc = nv.eigenvalue_path(nv.SaddleNode(mu=1.0), "mu", [1.0, -1.0], [1.0],
                             follow="arclength")
    assert arc.success
    np.testing.assert_allclose(arc.eigenvalues[0].real, -2 * arc.x[0], atol=1e-9)
    assert arc.eigenvalues[0, 0].real < 0 < arc.eigenvalues[0, -1].real
    (c,) = arc.crossings
    assert c.kind == "real" and abs(c.value) < 1e-10 and abs(c.eigenvalue) < 1e-5
    assert np.isnan(c.speed)
    assert arc.plot()


@pytest.mark.parametrize("omega", [1.0, 2.5])
def test_hopf_complex_pair_crosses_with_unit_speed(omega):
    values = np.linspace(-1.0, 1.3, 24)
    path = nv.eigenvalue_path(nv.Hopf(mu=-1.0, omega=omega), "mu", values, [0.0, 0.0])
    lam = path.eigenvalues
    np.testing.assert_allclose(np.sort(lam.imag, axis=0), [[-omega] * 24, [omega] * 24],
                               atol=1e-12)
    np.testing.assert_allclose(lam.real, [values, values], atol=1e-12)
    (c,) = path.crossings
    assert c.kind == "complex pair"
    assert abs(c.value) < 1e-12
    assert c.eigenvalue.imag == pytest.approx(omega, rel=1e-12)
    assert c.speed == pytest.approx(1.0, abs=1e-8)          # transversality d Re/d mu = 1
    assert path.plot()
    arc = nv.eigenvalue_path(nv.Hopf(mu=-1.0, omega=omega), "mu", values, [0.0, 0.0],
                             follow="arclength")
    (ca,) = arc.crossings
    assert ca.kind == "complex pair" and abs(ca.value) < 1e-10
    assert ca.speed == pytest.approx(1.0, abs=1e-8)


def test_transcritical_real_crossing_speed():
    path = nv.eigenvalue_path(nv.Transcritical(mu=-1.0), "mu", np.linspace(-1, 1, 11) + 0.05,
                              [0.0])
    (c,) = path.crossings
    assert c.kind == "real" and abs(c.value) < 1e-12 and c.speed == pytest.approx(1.0, abs=1e-8)


def test_eigenvalue_path_bad_input():
    sn = nv.SaddleNode(mu=1.0)
    with pytest.raises(ValueError, match="values"):
        nv.eigenvalue_path(sn, "mu", [], [1.0])
    with pytest.raises(ValueError, match="values"):
        nv.eigenvalue_path(sn, "mu", [1.0, np.nan], [1.0])
    with pytest.raises(ValueError, match="param"):
        nv.eigenvalue_path(sn, "lam", [1.0], [1.0])
    with pytest.raises(ValueError, match="x0"):
        nv.eigenvalue_path(sn, "mu", [1.0], [0.5])
    with pytest.raises(ValueError, match="x0"):
        nv.eigenvalue_path(sn, "mu", [1.0, 0.5], [0.5], follow="arclength")
    with pytest.raises(ValueError, match="follow"):
        nv.eigenvalue_path(sn, "mu", [1.0], [1.0], follow="secant")


# ---------------------------------------------------------------------------------------
# Two-parameter continuation of folds and cusps
# ---------------------------------------------------------------------------------------
def test_imperfect_pitchfork_fold_curve_and_cusp():
    fc = nv.continue_folds(nv.ImperfectPitchfork(h=0.0, mu=1.0), ("h", "mu"), [1.0],
                           (-0.5, 2.0))
    assert fc.success and fc.status == "completed"
    h, mu = fc.values
    assert fc.x.shape == (1, h.size) and h.size > 20
    # fold curve 27 h^2 = 4 mu^3, and x^2 = mu/3 on it
    np.testing.assert_allclose(27 * h**2, 4 * mu**3, atol=1e-8 * max(1, np.max(mu) ** 3))
    np.testing.assert_allclose(fc.x[0] ** 2, mu / 3, atol=1e-9)
    assert h.min() < -1 and h.max() > 1                     # both sides of the cusp
    (cusp,) = fc.cusps
    assert cusp.refined and np.max(np.abs(cusp.values)) < 1e-9 and abs(cusp.x[0]) < 1e-9
    # quadratic coefficient a = -3x (up to the orientation of the null vectors, which
    # flips its sign): it changes sign there
    a = fc.quadratic_coefficient
    np.testing.assert_allclose(np.abs(a), 3 * np.abs(fc.x[0]), atol=1e-6)
    np.testing.assert_allclose(a * np.sign(a[0] * fc.x[0, 0]), 3 * fc.x[0], atol=1e-6)
    assert fc.plot()


def _duffing_cusp_closed_form():
    """Derive the cusp of a^2 [(sigma - 3 alpha a^2/8)^2 + mu^2] = f^2/4 with sympy: a triple
    root in z = a^2 (the cubic, its first and second z-derivatives vanish)."""
    sp = pytest.importorskip("sympy")
    z, s, f = sp.symbols("z sigma f", positive=True)
    mu, al = sp.symbols("mu alpha", positive=True)
    G = z * ((s - sp.Rational(3, 8) * al * z) ** 2 + mu**2) - f**2 / 4
    # fold = double root of G: discriminant zero; cusp = where the two folds merge, the
    # triple root: G = G_z = G_zz = 0
    z_c = sp.solve(sp.diff(G, z, 2), z)[0]
    s_c = [r for r in sp.solve(sp.diff(G, z).subs(z, z_c), s) if r.is_positive][0]
    f_c = [r for r in sp.solve(G.subs({z: z_c}).subs(s, s_c), f) if r.is_positive][0]
    assert sp.simplify(s_c - sp.sqrt(3) * mu) == 0
    # the cusp of the discriminant curve: disc = d disc/d sigma = 0 at the same point
    disc = sp.discriminant(sp.expand(G), z)
    at = {s: s_c, f: f_c}
    assert sp.simplify(disc.subs(at)) == 0
    assert sp.simplify(sp.diff(disc, s).subs(at)) == 0
    # f_c^2 = 256 mu^3 / (9 sqrt(3) alpha), not 32 mu^3 / (3 sqrt(3) alpha)
    assert sp.simplify(f_c**2 - 256 * mu**3 / (9 * sp.sqrt(3) * al)) == 0
    assert sp.simplify(f_c**2 - 32 * mu**3 / (3 * sp.sqrt(3) * al)) != 0
    return sp.lambdify((mu, al), (z_c.subs(s, s_c), s_c, f_c)), sp.lambdify(
        (z, s, f, mu, al), (G, sp.diff(G, z)))


@pytest.mark.parametrize("mu, alpha", [(0.1, 1.0), (0.05, 4.0)])
def test_duffing_slow_flow_jumps_and_cusp(mu, alpha):
    cusp_of, G_and_Gz = _duffing_cusp_closed_form()
    z_c, s_c, f_c = cusp_of(mu, alpha)
    flow = nv.DuffingSlowFlow(mu=mu, alpha=alpha, sigma=-0.5, f=2.5 * f_c)
    fp = nv.find_fixed_point(flow, [0.0, 0.0])
    assert fp.success
    # jump points: folds of the response curve in sigma are double roots in a^2
    br = nv.continue_equilibria(flow, "sigma", fp.x, (-0.5, 3.0))
    folds = br.special("fold")
    assert len(folds) == 2
    for sp_ in folds:
        g, gz = G_and_Gz(sp_.u @ sp_.u, sp_.lam, 2.5 * f_c, mu, alpha)
        assert abs(g) < 1e-10 and abs(gz) < 1e-8
    # fold curve in (sigma, f), continued in f with sigma free
    fc = nv.continue_folds(flow, ("sigma", "f"), fp.x, (0.5 * f_c, 4 * f_c),
                           p1_range=(-0.5, 3.0))
    assert fc.success
    sig, f = fc.values
    z = np.sum(fc.x**2, axis=0)
    g, gz = G_and_Gz(z, sig, f, mu, alpha)
    assert np.max(np.abs(g)) < 1e-9 and np.max(np.abs(gz)) < 1e-8
    assert f_c * (1 - 1e-9) <= f.min() < 1.01 * f_c          # no fold below the cusp
    (cusp,) = fc.cusps
    assert cusp.refined
    assert abs(cusp.values[0] - s_c) < 1e-9 and abs(cusp.values[1] - f_c) < 1e-9
    assert abs(cusp.x @ cusp.x - z_c) < 1e-8
    # the curve turns back in f at the cusp (continuation sees a turning point)
    assert any(abs(tp.lam - f_c) < 1e-8 for tp in fc.turning_points)


def test_continue_folds_reports_failures_and_rejects_bad_input():
    ip = nv.ImperfectPitchfork(h=0.0, mu=1.0)
    with pytest.raises(ValueError, match="params"):
        nv.continue_folds(ip, ("h", "k"), [1.0], (-0.5, 2.0))
    with pytest.raises(ValueError, match="params"):
        nv.continue_folds(ip, ("mu", "mu"), [1.0], (-0.5, 2.0))
    with pytest.raises(ValueError, match="x0"):
        nv.continue_folds(ip, ("h", "mu"), [0.5], (-0.5, 2.0))
    with pytest.raises(ValueError, match="p2_range"):
        nv.continue_folds(ip, ("h", "mu"), [1.0], (2.0, 3.0))
    # no fold at all: reported, not raised
    none = nv.continue_folds(nv.Hopf(mu=-1.0), ("mu", "omega"), [0.0, 0.0], (0.5, 2.0),
                             p1_range=(-1.0, 1.0))
    assert not none.success and none.status == "no fold" and none.values.shape == (2, 0)

    # a vector field undefined beyond mu = 1.5: the fold curve is lost there, reported
    def rule(t, x, p):
        return (p.h + p.mu * x[0] - x[0] ** 3 + 0.0 * np.sqrt(1.5 - p.mu),)
    with np.errstate(invalid="ignore"):
        sick = nv.System(rule, ("x",), {"h": 0.0, "mu": 1.0})
        lost = nv.continue_folds(sick, ("h", "mu"), [1.0], (-0.5, 2.0), max_steps=300)
    assert not lost.success and lost.status != "completed"
    assert lost.values.shape[1] > 10 and np.nanmax(lost.values[1]) <= 1.5
    assert lost.cusps and np.max(np.abs(lost.cusps[0].values)) < 1e-9


def test_continue_folds_survives_a_rule_that_raises():
    import math

    def rule(t, x, p):           # math.sqrt raises ValueError beyond mu = 1.5
        return (p.h + p.mu * x[0] - x[0] ** 3 + 0.0 * math.sqrt(1.5 - p.mu),)
    sick = nv.System(rule, ("x",), {"h": 0.0, "mu": 1.0})
    lost = nv.continue_folds(sick, ("h", "mu"), [1.0], (-0.5, 2.0), max_steps=300)
    assert not lost.success and lost.values.shape[1] > 10
    assert np.nanmax(lost.values[1]) <= 1.5
    with pytest.raises(ValueError, match="lam_range"):
        nv.continue_folds(sick, ("h", "mu"), [1.0], (-0.5, 2.0), lam_range=(0, 1))


# ---------------------------------------------------------------------------------------
# Closed forms of the Duffing response, its jump points and the cusp (lecture 24)
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [1.0, -2.0])
def test_duffing_closed_form_response_jumps_and_cusp(alpha):
    mu = 0.1
    cusp_of, G_and_Gz = _duffing_cusp_closed_form()
    z_c, s_c, f_c = cusp_of(mu, abs(alpha))
    s_c = np.sign(alpha) * s_c                        # (sigma, alpha) -> (-sigma, -alpha)
    flow = nv.DuffingSlowFlow(mu=mu, alpha=alpha, sigma=0.0, f=3 * f_c)
    c = flow.cusp()
    assert abs(c["sigma"] - s_c) < 1e-14 and abs(c["f"] - f_c) < 1e-14
    assert abs(c["a"] ** 2 - z_c) < 1e-14
    # the response curve: equilibria of the slow flow, stability from its eigenvalues
    rc = flow.response_curve((-1.0, 1.0), n_points=300)
    assert repr(rc).startswith("DuffingResponse")
    g, _ = G_and_Gz(rc.a**2, np.sign(alpha) * rc.sigma, 3 * f_c, mu, abs(alpha))
    assert np.max(np.abs(g)) < 1e-14
    assert rc.peak[1] == pytest.approx(3 * f_c / (2 * mu), rel=1e-14)
    for k in range(0, 300, 37):
        gam = np.arctan2(2 * mu * rc.a[k] / (3 * f_c),
                         -2 * rc.a[k] * (rc.sigma[k] - 0.375 * alpha * rc.a[k] ** 2) / (3 * f_c))
        x = rc.a[k] * np.array([np.cos(gam), np.sin(gam)])
        s = flow.with_params(sigma=float(rc.sigma[k]))
        assert np.max(np.abs(s.rhs(0.0, x))) < 1e-13
        ev = np.linalg.eigvals(s.jacobian(0.0, x))
        if abs(rc.det[k]) > 1e-9:
            assert rc.stable[k] == bool(np.all(ev.real < 0))
    # jump points: the folds found by continuation in sigma
    (j1, j2) = flow.jump_points()
    fp = nv.find_fixed_point(flow.with_params(sigma=-1.0), [0.0, 0.0])
    br = nv.continue_equilibria(flow.with_params(sigma=-1.0), "sigma", fp.x, (-1.0, 2.0)) \
        if alpha > 0 else nv.continue_equilibria(flow.with_params(sigma=1.0), "sigma",
                                                 nv.find_fixed_point(flow.with_params(
                                                     sigma=1.0), [0.0, 0.0]).x, (-2.0, 1.0),
                                                 direction=-1)
    folds = sorted(br.special("fold"), key=lambda sp_: sp_.lam)
    assert len(folds) == 2
    for j, sp_ in zip((j1, j2), folds):
        assert abs(j["sigma"] - sp_.lam) < 1e-8 and abs(j["a"] ** 2 - sp_.u @ sp_.u) < 1e-7
    assert rc.plot()
    # fold curve in (sigma, f): folds all along it, lowest forcing at the cusp
    fc = flow.fold_curve(4 * f_c)
    sig, f = fc.values
    z = np.sum(fc.x**2, axis=0)
    g, gz = G_and_Gz(z, np.sign(alpha) * sig, f, mu, abs(alpha))
    assert np.max(np.abs(g)) < 1e-13 and np.max(np.abs(gz)) < 1e-12
    assert f_c * (1 - 1e-12) <= f.min() < 1.001 * f_c
    assert f[0] == pytest.approx(4 * f_c) and f[-1] == pytest.approx(4 * f_c)
    (cp,) = fc.cusps
    np.testing.assert_allclose(cp.values, [s_c, f_c], rtol=1e-14)
    assert np.max(np.abs(flow.with_params(sigma=s_c, f=f_c).rhs(0.0, cp.x))) < 1e-14
    assert fc.status == "closed form" and fc.plot()
    # below the cusp: no jumps
    assert flow.with_params(f=0.99 * f_c).jump_points() == []
    assert len(flow.with_params(f=1.01 * f_c).jump_points()) == 2
    # at and just above the cusp: the two folds are born at (sigma_c, a_c), on either side
    assert flow.with_params(f=c["f"]).jump_points() == [dict(sigma=c["sigma"], a=c["a"])]
    lo_j, hi_j = flow.with_params(f=(1 + 1e-8) * f_c).jump_points()
    assert abs(lo_j["sigma"] - s_c) < 1e-8 and abs(hi_j["sigma"] - s_c) < 1e-8
    assert min(lo_j["a"], hi_j["a"]) < c["a"] < max(lo_j["a"], hi_j["a"])
    assert abs(lo_j["a"] - hi_j["a"]) < 1e-3
    for j in (lo_j, hi_j):
        g, gz = G_and_Gz(j["a"] ** 2, np.sign(alpha) * j["sigma"], (1 + 1e-8) * f_c, mu, abs(alpha))
        assert abs(g) < 1e-15 and abs(gz) < 1e-12


def test_duffing_closed_forms_reject_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        nv.DuffingSlowFlow(alpha=0.0).cusp()
    with pytest.raises(ValueError, match="mu"):
        nv.DuffingSlowFlow(mu=0.0).response_curve()
    with pytest.raises(ValueError, match="f_max"):
        nv.DuffingSlowFlow(mu=0.1).fold_curve(0.01)


# ---------------------------------------------------------------------------------------
# Lecture 24 explorers: they redraw, quickly
# ---------------------------------------------------------------------------------------
def _redraws(explorer, settings):
    """Every setting redraws the figure (redraw times: tests/benchmarks/bench_widgets.py)."""
    from matplotlib.figure import Figure
    assert isinstance(explorer.update(), Figure)
    for values in settings:
        fig = explorer.update(**values)
        assert isinstance(fig, Figure) and fig.axes
    return True


def test_bifurcation_explorer_redraws_every_normal_form():
    pytest.importorskip("ipywidgets")
    from nvlib.figures.m4_stability_bifurcation import NORMAL_FORM_CHOICES
    e = nv.widgets.bifurcation_explorer()
    settings = [dict(kind=k, mu=m, h=h, subcritical=s) for k in NORMAL_FORM_CHOICES
                for m, h, s in ((-0.6, 0.1, False), (0.0, 0.0, True), (0.7, -0.2, False))]
    assert _redraws(e, settings)
    ax_diag, ax_line, ax_eig = e.figure.axes
    # the last drawing: imperfect pitchfork replaced by Hopf at mu = 0.7, supercritical
    assert "hopf" in ax_diag.get_title() and ax_line.get_xlabel() == "r"
    with pytest.raises(ValueError, match="kind"):
        nv.widgets.bifurcation_explorer(kind="cusp")


def test_duffing_fold_explorer_redraws():
    pytest.importorskip("ipywidgets")
    e = nv.widgets.duffing_fold_explorer()
    settings = [dict(f=f, mu=m) for f in (0.05, 0.2, 0.45, 0.6) for m in (0.03, 0.1, 0.2)]
    assert _redraws(e, settings)
    e.update(f=0.3, mu=0.1)
    assert "jumps at σ = 0.364, 0.847" in e.figure.axes[0].get_title()
    e.update(f=0.1, mu=0.1)
    assert "no jumps" in e.figure.axes[0].get_title()
    with pytest.raises(ValueError, match="mu"):
        nv.widgets.duffing_fold_explorer(mu=0.5)


def test_duffing_response_is_a_response_curve_whose_states_are_equilibria():
    """The closed-form curve answers the family's protocol: at a detuning inside the fold
    window three amplitudes, stable-unstable-stable, and ``state_at`` gives (p, q) that
    are equilibria of the slow flow with those amplitudes."""
    flow = nv.DuffingSlowFlow(mu=0.1, alpha=1.0, f=0.3)
    rc = flow.response_curve((-0.5, 2.0), n_points=2000)
    assert isinstance(rc, nv.ResponseCurve) and rc.param == "sigma"
    lo, hi = rc.fold_window()
    assert [sp.value for sp in rc.special("fold")] == pytest.approx(
        [j["sigma"] for j in flow.jump_points()], abs=1e-12)
    s_mid = 0.5 * (lo + hi)
    amps = rc.amplitudes_at(s_mid)
    assert amps.size == 3 and rc.stable_at(s_mid).tolist() == [True, False, True]
    for a, pq in zip(amps, rc.state_at(s_mid)):
        assert np.hypot(*pq) == pytest.approx(a, rel=1e-3)    # amps: interpolated
        rhs = flow.with_params(sigma=s_mid).rhs(0.0, pq)
        assert np.max(np.abs(rhs)) < 1e-12                     # states: exact roots
    # the exact peak f/(2 mu) on the backbone sigma = 3 alpha a^2 / 8
    assert rc.peak == pytest.approx((0.375 * 1.5**2, 1.5), abs=1e-14)
