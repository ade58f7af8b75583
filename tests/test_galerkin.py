"""nvlib.galerkin against closed forms, independent quadratures and the beam roots.

Independent references used here: the classical closed-form cantilever shapes
cosh - cos - sigma (sinh - sin) with the root found from the tip boundary condition that
the extended Hamilton principle gives (EI w''' = M w_tt), integrated by sympy/mpmath and
by Gauss-Legendre (not the Chebyshev rule of the module); sin(n pi xi) modes integrated
symbolically; Woinowsky-Krieger's frequency-amplitude law; Table 1.2.1.
"""
import doctest
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

import nvlib as nv
import nvlib.galerkin as galerkin_module
import nvlib.mechanics as mechanics_module
from nvlib.galerkin import (MAX_MODES, GalerkinModes, ReducedModel, galerkin_modes,
                            reduce_inextensible_cantilever, reduce_stretched_beam,
                            reduce_string)


# -- independent cantilever shapes ---------------------------------------------------------
def _tip_residual(lam, mu, lib):
    """phi'''(1) + mu lam^4 phi(1) for phi = cosh - cos - s (sinh - sin) with phi''(1) = 0."""
    ch, c, sh, s = lib.cosh(lam), lib.cos(lam), lib.sinh(lam), lib.sin(lam)
    sig = (ch + c) / (sh + s)
    phi1 = ch - c - sig * (sh - s)
    d3 = lam**3 * (sh - s - sig * (ch + c))
    return d3 + mu * lam**4 * phi1


def _cantilever_reference(mu, guess):
    """(lam, alpha_geometric, alpha_inertia, participation) computed independently.

    Shapes and derivatives by sympy from the closed form, integrals by mpmath (tanh-sinh,
    25 digits) and, for the nested inertia integral, by Gauss-Legendre.
    """
    mpmath.mp.dps = 25
    lam = mpmath.findroot(lambda z: _tip_residual(z, mu, mpmath), guess)
    L = sp.Float(str(lam), 25)
    s = sp.Symbol("s")
    sig = (sp.cosh(L) + sp.cos(L)) / (sp.sinh(L) + sp.sin(L))
    phi = sp.cosh(L * s) - sp.cos(L * s) - sig * (sp.sinh(L * s) - sp.sin(L * s))
    f0, f1, f2 = (sp.lambdify(s, phi.diff(s, k), "mpmath") for k in range(3))
    norm2 = mpmath.quad(lambda z: f0(z) ** 2, [0, 1]) + mu * f0(1) ** 2
    a_geo = 2 * mpmath.quad(lambda z: f1(z) ** 2 * f2(z) ** 2, [0, 1]) / norm2**2
    part = (mpmath.quad(f0, [0, 1]) + mu * f0(1)) / mpmath.sqrt(norm2)
    # inertia: int_0^1 A(s)^2 ds + mu A(1)^2, A(s) = int_0^s phi'^2, nested Gauss-Legendre
    g1 = sp.lambdify(s, phi.diff(s) ** 2, "numpy")
    xg, wg = np.polynomial.legendre.leggauss(120)
    so, wo = (xg + 1) / 2, wg / 2
    A = np.array([np.sum(wo * si * g1(si * so)) for si in so])
    A1 = float(np.sum(wo * g1(so)))
    a_in = (np.sum(wo * A**2) + mu * A1**2) / float(norm2) ** 2
    return float(lam), float(a_geo), float(a_in), float(part)


# -- the quadrature and the modes ------------------------------------------------------------
def test_clenshaw_curtis_rule_and_running_integral():
    modes = galerkin_modes("simply-supported", 1, n_quad=17)
    xi = modes.xi
    assert xi[0] == 0.0 and xi[-1] == 1.0 and np.all(np.diff(xi) > 0)
    for p in range(17):                     # exact up to degree n - 1
        assert modes.integrate(xi**p) == pytest.approx(1 / (p + 1), rel=1e-13)
    big = galerkin_modes("simply-supported", 1)
    np.testing.assert_allclose(big.cumulative(np.cos(7 * big.xi)), np.sin(7 * big.xi) / 7,
                               atol=1e-14)
    np.testing.assert_allclose(big.cumulative(np.exp(big.xi)), np.expm1(big.xi), atol=1e-13)


@pytest.mark.parametrize("mu", [0.0, 0.5, 3.0])
def test_cantilever_modes_orthonormal_with_tip_mass(mu):
    modes = galerkin_modes("cantilever", 4, mass_ratio=mu)
    assert isinstance(modes, GalerkinModes) and "cantilever" in repr(modes)
    np.testing.assert_allclose(modes.mass_gram, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(modes.stiffness_gram / np.outer(modes.lam**2, modes.lam**2),
                               np.eye(4), atol=1e-10)
    phi, tip = modes.phi, modes.tip
    # the derivatives are derivatives: int phi^(k+1) = phi^(k)(1) - phi^(k)(0)
    for k in range(3):
        np.testing.assert_allclose(modes.integrate(phi[k + 1]), phi[k][:, -1] - phi[k][:, 0],
                                   atol=1e-9 * modes.lam.max() ** (k + 1))
    # clamped at 0; at the tip the natural conditions of the Hamilton derivation:
    # EI w'' = 0 and EI w''' = M w_tt, i.e. phi''(1) = 0 and phi'''(1) = -mu lam^4 phi(1)
    np.testing.assert_allclose(phi[0][:, 0], 0, atol=1e-12)
    np.testing.assert_allclose(phi[1][:, 0], 0, atol=1e-10)
    np.testing.assert_allclose(tip[2], 0, atol=1e-8 * modes.lam.max() ** 2)
    np.testing.assert_allclose(tip[3], -mu * modes.lam**4 * tip[0],
                               atol=1e-8 * modes.lam.max() ** 3)


def test_simply_supported_modes_are_sines():
    modes = galerkin_modes("pinned-pinned", 3, n_quad=257)
    n = np.arange(1, 4)[:, None]
    arg = n * np.pi * modes.xi
    np.testing.assert_allclose(modes.phi[0], math.sqrt(2) * np.sin(arg), atol=1e-10)
    np.testing.assert_allclose(modes.phi[1], math.sqrt(2) * n * np.pi * np.cos(arg), atol=1e-9)
    np.testing.assert_allclose(modes.slope_gram, np.diag((np.pi * np.arange(1, 4)) ** 2),
                               atol=1e-9)
    assert len(modes.plot()) == 3 and len(modes.plot(derivative=2)) == 3


@pytest.mark.parametrize("mu", [0.0, 0.2, 1.0])
def test_linear_frequencies_are_beam_roots_squared(mu):
    model = reduce_inextensible_cantilever(3, mass_ratio=mu)
    lam = nv.beam_roots("cantilever", 3, mass_ratio=mu)
    np.testing.assert_allclose(model.frequencies, lam**2, rtol=1e-6)
    # Rayleigh quotient of the shapes reproduces them (shapes and roots agree)
    m = model.modes
    np.testing.assert_allclose(np.sqrt(np.diag(m.stiffness_gram) / np.diag(m.mass_gram)),
                               lam**2, rtol=1e-9)
    if mu == 0.0:                    # Table 1.2.1, cantilever: 3.52, 22.0, 61.7
        np.testing.assert_allclose(model.frequencies, [3.52, 22.0, 61.7], rtol=2e-3)
    E, I, rho_A, L = 2.1e11, 1e-10, 0.2, 0.3
    np.testing.assert_allclose(model.dimensional_frequencies(E, I, rho_A, L),
                               lam**2 * math.sqrt(E * I / (rho_A * L**4)), rtol=1e-12)


# -- inextensible cantilever ------------------------------------------------------------------
@pytest.mark.parametrize("mu, guess", [(0.0, 1.9), (0.5, 1.4)])
def test_one_mode_cantilever_coefficients_against_independent_quadrature(mu, guess):
    lam, a_geo, a_in, part = _cantilever_reference(mu, guess)
    model = reduce_inextensible_cantilever(1, mass_ratio=mu)
    assert model.frequencies[0] == pytest.approx(lam**2, rel=1e-10)
    assert model.alpha_geometric[0] == pytest.approx(a_geo, rel=1e-9)
    assert model.alpha_inertia[0] == pytest.approx(a_in, rel=1e-9)
    assert abs(model.participation[0]) == pytest.approx(abs(part), rel=1e-9)
    # (For mu = 0 the values commonly quoted for the first mode are about 40.44 and 4.597;
    # not asserted as published values: see the report on sources.)
    if mu == 0.0:
        # closed form for the unit-norm cantilever mode: int_0^1 phi = 2 sigma / lambda
        sig = (math.cosh(lam) + math.cos(lam)) / (math.sinh(lam) + math.sin(lam))
        assert abs(model.participation[0]) == pytest.approx(2 * sig / lam, rel=1e-9)


def test_single_mode_equation_form_follows_from_the_energies():
    """T = (1 + a_i q^2) q'^2/2, V = w^2 q^2/2 + a_g q^4/4 -> the Nayfeh-Pai form."""
    t = sp.Symbol("t")
    q = sp.Function("q")(t)
    w, ag, ai = sp.symbols("omega alpha_g alpha_i", positive=True)
    eom = mechanics_module.lagrange_equations((1 + ai * q**2) * q.diff(t)**2 / 2,
                                              w**2 * q**2 / 2 + ag * q**4 / 4, [q])
    form = q.diff(t, 2) + w**2 * q + ag * q**3 + ai * (q**2 * q.diff(t, 2) + q * q.diff(t)**2)
    assert sp.simplify(eom.residuals[0] - form) == 0
    # and the model's own symbolic equations have this form with its coefficients
    model = reduce_inextensible_cantilever(1)
    sym = model.equations_of_motion()
    qq = sym.coordinates[0]
    vals = {w: math.sqrt(model.stiffness[0, 0]), ag: model.alpha_geometric[0],
            ai: model.alpha_inertia[0]}
    for qv, vv, av in [(0.4, -0.2, 0.3), (-0.1, 0.7, -2.0)]:
        got = sym.residuals[0].subs({qq.diff(t, 2): av}).subs({qq.diff(t): vv}).subs({qq: qv})
        want = form.subs(vals).subs({q.diff(t, 2): av}).subs({q.diff(t): vv}).subs({q: qv})
        assert float(got) == pytest.approx(float(want), rel=1e-9)


def test_two_mode_versus_one_mode_cantilever():
    one = reduce_inextensible_cantilever(1)
    two = reduce_inextensible_cantilever(2)
    assert two.cubic[0, 0, 0, 0] == pytest.approx(one.cubic[0, 0, 0, 0], rel=1e-12)
    assert two.inertia[0, 0, 0, 0] == pytest.approx(one.inertia[0, 0, 0, 0], rel=1e-12)
    # structure: Gamma totally symmetric, Lambda symmetric in (ij), (kl) and the pair swap
    G, Lm = two.cubic, two.inertia
    for perm in [(1, 0, 2, 3), (2, 1, 0, 3), (3, 1, 2, 0)]:
        np.testing.assert_allclose(G, G.transpose(perm), atol=1e-9 * abs(G).max())
    for perm in [(1, 0, 2, 3), (0, 1, 3, 2), (2, 3, 0, 1)]:
        np.testing.assert_allclose(Lm, Lm.transpose(perm), atol=1e-12 * abs(Lm).max())
    assert abs(G[1, 0, 0, 0]) > 1.0     # mode 1 drives mode 2 through q1^3
    # the numeric rule equals Lagrange's equations of the discretised energies (sympy)
    sys_num = two.to_system()
    sys_sym = two.equations_of_motion(tol=0.0).to_system()
    rng = np.random.default_rng(5)
    for x in rng.normal(size=(5, 4)) * 0.2:
        np.testing.assert_allclose(sys_num.rhs(0.0, x), sys_sym.rhs(0.0, x), rtol=1e-9,
                                   atol=1e-9)
    # small free vibration in mode 1: the second mode stays small and q1 agrees
    a = 0.05
    T = 4 * 2 * math.pi / one.frequencies[0]
    tr1 = nv.simulate(one.to_system(), [a, 0.0], T, n_points=801, rtol=1e-11, atol=1e-13)
    tr2 = nv.simulate(two.to_system(), [a, 0.0, 0.0, 0.0], T, n_points=801, rtol=1e-11,
                      atol=1e-13)
    assert np.max(np.abs(tr2["q2"])) < 1e-3 * a
    linear = a * np.cos(one.frequencies[0] * tr1.t)
    nonlinear_effect = np.max(np.abs(tr1["q1"] - linear))
    assert nonlinear_effect > 1e-3 * a
    assert np.max(np.abs(tr2["q1"] - tr1["q1"])) < 0.05 * nonlinear_effect
    # conservative: T + V of the two-mode model is constant
    E = two.energy(tr2.x)
    assert np.ptp(E) < 1e-8 * E[0]


def test_first_mode_hardening_higher_modes_softening():
    model = reduce_inextensible_cantilever(4)
    kappa = model.effective_nonlinearity()
    assert kappa[0] > 0 and np.all(kappa[1:] < 0)
    # backbone of mode 1 alone from a simulated free vibration: w + kappa a^2
    one = reduce_inextensible_cantilever(1)
    a = 0.05
    sys = one.to_system()
    w0 = one.frequencies[0]
    tr = nv.simulate(sys, [a, 0.0], 6 * 2 * math.pi / w0, n_points=20001, rtol=1e-12,
                     atol=1e-14)
    q = tr["q1"]
    up = np.flatnonzero((q[:-1] < 0) & (q[1:] >= 0))
    tz = tr.t[up] - q[up] * (tr.t[up + 1] - tr.t[up]) / (q[up + 1] - q[up])
    w_meas = 2 * math.pi / np.mean(np.diff(tz))
    shift = one.effective_nonlinearity()[0] * a**2
    assert w_meas - w0 == pytest.approx(shift, rel=0.05)


def test_to_system_damping_forcing_and_ensembles():
    model = reduce_inextensible_cantilever(2, mass_ratio=0.3)
    f = -0.01 * model.participation
    sys = model.to_system(damping=[0.01, 0.02], forcing=f, frequency=3.0)
    assert sys.states == ("q1", "q2", "q1_dot", "q2_dot")
    assert set(sys.params) == {"zeta1", "zeta2", "f1", "f2", "Omega"}
    assert sys.period == pytest.approx(2 * math.pi / 3.0)
    assert sys.with_params(f1=0.0, f2=0.0).period is None
    assert "ReducedModel" in repr(model) and len(model.plot()) == 2
    X = np.random.default_rng(2).normal(size=(4, 6)) * 0.1
    out = sys.rule(0.7, X, sys.p)
    assert isinstance(out, tuple) and len(out) == 4
    cols = np.array([sys.rhs(0.7, X[:, j]) for j in range(6)]).T
    np.testing.assert_allclose(np.array(out), cols, rtol=1e-12, atol=1e-14)
    # linear limit: the damped, forced first mode alone
    lin = model.to_system(damping=0.2, forcing=[1e-6, 0.0], frequency=1.0)
    w1 = model.frequencies[0]
    tr = nv.simulate(lin, [0.0, 0.0, 0.0, 0.0], 60.0, n_points=6001)
    # steady amplitude 1e-6 / sqrt((w^2 - 1)^2 + (2 zeta w)^2)
    amp = 1e-6 / math.hypot(w1**2 - 1, 2 * 0.2 * w1)
    assert np.max(np.abs(tr["q1"][-1000:])) == pytest.approx(amp, rel=1e-3)
    ens = nv.integrate_ensemble(sys, X, (0.0, 1.0), 1e-3)
    assert ens.final_state.shape == (4, 6) and np.all(np.isfinite(ens.final_state))
    np.testing.assert_allclose(sys.energy(X), model.energy(X))


# -- stretched beam and string -------------------------------------------------------------------
def test_stretched_simply_supported_beam_closed_form():
    xi = sp.Symbol("xi")
    phis = [sp.sqrt(2) * sp.sin(n * sp.pi * xi) for n in (1, 2)]
    S = sp.Matrix(2, 2, lambda i, j: sp.integrate(phis[i].diff(xi) * phis[j].diff(xi),
                                                  (xi, 0, 1)))
    assert S == sp.diag(sp.pi**2, 4 * sp.pi**2)
    kappa = sp.Rational(1, 2)
    one = reduce_stretched_beam("simply-supported", 1)
    # q'' + pi^4 q + kappa pi^4 q^3: Gamma = kappa S11^2
    assert one.alpha_geometric[0] == pytest.approx(float(kappa * S[0, 0] ** 2), rel=1e-11)
    assert one.frequencies[0] == pytest.approx(math.pi**2, rel=1e-12)
    # Woinowsky-Krieger: omega_NL / omega = 1 + (3/8)(Gamma/omega^2) a^2 = 1 + 3 a^2 / 16
    assert 3 / 8 * one.alpha_geometric[0] / one.frequencies[0] ** 2 == pytest.approx(3 / 16)
    assert one.effective_nonlinearity()[0] / one.frequencies[0] == pytest.approx(3 / 16)
    # two modes: cubic force kappa (q.S.q) (S q)
    two = reduce_stretched_beam("hinged-hinged", 2)
    Sn = np.array(S.evalf(), dtype=float)
    for q in np.random.default_rng(4).normal(size=(4, 2)):
        expect = 0.5 * (q @ Sn @ q) * (Sn @ q)
        got = np.einsum("ijkl,j,k,l->i", two.cubic, q, q, q)
        np.testing.assert_allclose(got, expect, rtol=1e-10)
    assert not np.any(two.inertia)
    # axial pre-load P: omega_n^2 = (n pi)^4 + P (n pi)^2 (simply supported)
    pre = reduce_stretched_beam("simply-supported", 3, axial_load=5.0)
    n = np.arange(1, 4) * np.pi
    np.testing.assert_allclose(pre.frequencies, np.sqrt(n**4 + 5.0 * n**2), rtol=1e-10)


def test_stretched_clamped_beam_against_gauss_legendre():
    lam = nv.beam_roots("clamped-clamped", 1)[0]
    sig = (math.cosh(lam) - math.cos(lam)) / (math.sinh(lam) - math.sin(lam))
    xg, wg = np.polynomial.legendre.leggauss(100)
    s, ws = (xg + 1) / 2, wg / 2
    phi = np.cosh(lam * s) - np.cos(lam * s) - sig * (np.sinh(lam * s) - np.sin(lam * s))
    d1 = lam * (np.sinh(lam * s) + np.sin(lam * s) - sig * (np.cosh(lam * s) - np.cos(lam * s)))
    S11 = np.sum(ws * d1**2) / np.sum(ws * phi**2)
    model = reduce_stretched_beam("clamped-clamped", 1, stretching=0.25)
    assert model.alpha_geometric[0] == pytest.approx(0.25 * S11**2, rel=1e-10)
    assert model.frequencies[0] == pytest.approx(lam**2, rel=1e-12)


def test_kirchhoff_string():
    string = reduce_string(3, stretching=2.0)
    np.testing.assert_allclose(string.frequencies, np.pi * np.arange(1, 4), rtol=1e-10)
    assert string.alpha_geometric[0] == pytest.approx(2.0 * np.pi**4, rel=1e-10)
    # eq. 1 holds kappa (s1 q1^2 + s2 q2^2) s1 q1: the q1 q2^2 term is 3 Gamma_1122
    s1, s2 = np.pi**2, 4 * np.pi**2
    assert 3 * string.cubic[0, 0, 1, 1] == pytest.approx(2.0 * s1 * s2, rel=1e-9)
    with pytest.raises(ValueError, match="c / L"):
        string.dimensional_frequencies(1, 1, 1, 1)


# -- bad input -------------------------------------------------------------------------------
def test_bad_input():
    with pytest.raises(ValueError, match="mass_ratio"):
        reduce_inextensible_cantilever(1, mass_ratio=-0.1)
    with pytest.raises(ValueError, match="mass_ratio"):
        galerkin_modes("cantilever", 2, mass_ratio=float("nan"))
    with pytest.raises(ValueError, match="mass_ratio"):
        galerkin_modes("clamped-clamped", 2, mass_ratio=0.3)
    for bad in (0, MAX_MODES + 1, 1.5, True):
        with pytest.raises(ValueError, match="n_modes"):
            reduce_inextensible_cantilever(bad)
    with pytest.raises(ValueError, match="n_quad"):
        galerkin_modes("cantilever", 1, n_quad=5)
    with pytest.raises(ValueError, match="bc"):
        reduce_stretched_beam("cantilever", 1)
    with pytest.raises(ValueError, match="bc"):
        galerkin_modes("floppy", 1)
    with pytest.raises(ValueError, match="stretching"):
        reduce_stretched_beam("simply-supported", 1, stretching=-1)
    model = reduce_inextensible_cantilever(2)
    with pytest.raises(ValueError, match="damping"):
        model.to_system(damping=-0.1)
    with pytest.raises(ValueError, match="damping"):
        model.to_system(damping=[0.1, 0.1, 0.1])
    with pytest.raises(ValueError, match="forcing"):
        model.to_system(forcing=[1.0])
    with pytest.raises(ValueError, match="frequency"):
        model.to_system(frequency=-1.0)
    assert isinstance(model, ReducedModel)


def test_docstring_examples():
    for mod in (galerkin_module, mechanics_module):
        assert doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
