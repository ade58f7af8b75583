"""nvlib.mechanics against hand-derived equations, closed forms and nvlib's hand-written models.

Every expected equation below is written out by hand in the test (Newton or Lagrange
done on paper), never taken from an earlier nvlib output.
"""
import math

import numpy as np
import pytest
import sympy as sp
from sympy.physics.mechanics import Point, ReferenceFrame, dynamicsymbols

import nvlib as nv
from nvlib.mechanics import (EquationsOfMotion, bookkeeping, collect_orders, compare_models,
                             equations_of_motion, euler_lagrange_field, lagrange_equations,
                             nondimensionalize)

t = sp.Symbol("t")
m, g, l, k, c, F, w = sp.symbols("m g l k c F omega", positive=True)


def same(a, b):
    return sp.simplify(sp.expand(a - b)) == 0


# -- fixtures (derivations cached for the module) ------------------------------------------
@pytest.fixture(scope="module")
def pendulum():
    th = dynamicsymbols("theta")
    return th, lagrange_equations(m * l**2 * th.diff(t)**2 / 2, m * g * l * (1 - sp.cos(th)),
                                  [th], name="pendulum")


@pytest.fixture(scope="module")
def double_pendulum():
    th1, th2 = dynamicsymbols("theta1 theta2")
    m1, m2, l1, l2 = sp.symbols("m1 m2 l1 l2", positive=True)
    x1, y1 = l1 * sp.sin(th1), -l1 * sp.cos(th1)
    x2, y2 = x1 + l2 * sp.sin(th2), y1 - l2 * sp.cos(th2)
    T = (m1 * (x1.diff(t)**2 + y1.diff(t)**2) + m2 * (x2.diff(t)**2 + y2.diff(t)**2)) / 2
    V = m1 * g * y1 + m2 * g * y2
    return (th1, th2, m1, m2, l1, l2), lagrange_equations(T, V, [th1, th2])


@pytest.fixture(scope="module")
def spring_pendulum():
    r, th = dynamicsymbols("r theta")
    l0 = sp.Symbol("l0", positive=True)
    T = m * (r.diff(t)**2 + r**2 * th.diff(t)**2) / 2
    V = k * (r - l0)**2 / 2 - m * g * r * sp.cos(th)
    return (r, th, l0), lagrange_equations(T, V, [r, th])


# -- SDOF ---------------------------------------------------------------------------------
def test_pendulum_equation_and_cubic_truncation(pendulum):
    th, eom = pendulum
    assert isinstance(eom, EquationsOfMotion) and eom.n_dof == 1
    # theta'' + (g/l) sin(theta) = 0
    assert same(eom.accelerations()[0], -g / l * sp.sin(th))
    assert same(eom.equations[0].lhs / (m * l**2),
                th.diff(t, 2) + g / l * sp.sin(th))
    cubic = eom.taylor(3)
    assert same(cubic.accelerations()[0], -g / l * (th - th**3 / 6))
    assert same(eom.taylor(1).accelerations()[0], -g / l * th)
    assert same(eom.taylor(5).accelerations()[0], -g / l * (th - th**3 / 6 + th**5 / 120))
    assert eom.parameters == (g, l, m)
    assert "theta" in repr(eom) and "pendulum" in repr(eom)
    assert r"\ddot{\theta}" in eom.latex() and eom._repr_latex_().startswith("$$")


def test_pendulum_system_matches_hand_written_model(pendulum):
    _, eom = pendulum
    sys = eom.to_system({"m": 2.0, g: 9.81, "l": 0.5}, name="derived pendulum")
    ref = nv.Pendulum(g=9.81, l=0.5)
    assert sys.states == ("theta", "theta_dot") and sys.name == "derived pendulum"
    rng = np.random.default_rng(1)
    for x in rng.normal(size=(5, 2)) * 2:
        np.testing.assert_allclose(sys.rhs(0, x), ref.rhs(0, x), rtol=0, atol=1e-12)
        np.testing.assert_allclose(sys.jacobian(0, x), ref.jacobian(0, x), atol=1e-12)
    # vectorised over an ensemble: x of shape (n, N), tuple output
    X = rng.normal(size=(2, 7))
    out = sys.rule(0.0, X, sys.p)
    assert isinstance(out, tuple)
    np.testing.assert_allclose(np.array(out), np.array(ref.rule(0.0, X, ref.p)), atol=1e-12)
    ens = nv.integrate_ensemble(sys, X * 0.3, (0, 2), 1e-3)
    for j in range(3):
        tr = nv.simulate(ref, X[:, j] * 0.3, 2.0)
        np.testing.assert_allclose(ens.final_state[:, j], tr.final_state, atol=1e-9)


def test_spring_mass_damper_with_dissipation_and_force():
    x = dynamicsymbols("x")
    T, V, D = m * x.diff(t)**2 / 2, k * x**2 / 2, c * x.diff(t)**2 / 2
    expected = m * x.diff(t, 2) + c * x.diff(t) + k * x - F * sp.sin(w * t)   # Eq. 1.1.14
    eom = lagrange_equations(T, V, [x], dissipation=D, forces=[F * sp.sin(w * t)])
    assert same(eom.residuals[0], expected)
    # the same force through LagrangesMethod's forcelist, on a point moving along N.x
    N = ReferenceFrame("N")
    P = Point("O").locatenew("P", x * N.x)
    P.set_vel(N, x.diff(t) * N.x)
    eom2 = lagrange_equations(T, V, [x], dissipation=D, forces=[(P, F * sp.sin(w * t) * N.x)])
    assert same(eom2.residuals[0], expected)
    lin = eom.linearize()
    M, C, K = lin
    assert (M[0], C[0], K[0]) == (m, c, k)
    assert same(lin.F[0], F * sp.sin(w * t))
    # runnable, with a forcing period from a sympy expression
    sys = eom.to_system(dict(m=1, c=0.2, k=4, F=1, omega=3), period=2 * sp.pi / w)
    ref = nv.LinearSDOF(m=1, c=0.2, k=4, F=1, omega=3)
    assert sys.period == pytest.approx(2 * math.pi / 3)
    # the period follows the forcing frequency (frequency sweeps change it via with_params)
    assert sys.with_params(omega=1.5).period == pytest.approx(2 * math.pi / 1.5)
    for tt, xx in [(0.3, [0.1, -0.2]), (1.7, [1.0, 2.0])]:
        np.testing.assert_allclose(sys.rhs(tt, xx), ref.rhs(tt, xx), atol=1e-12)


def test_lagrange_equals_direct_formula_eq_1_1_12(spring_pendulum):
    """Cross-check LagrangesMethod + generalized forces against Eq. 1.1.12 written out."""
    (r, th, l0), _ = spring_pendulum
    T = m * (r.diff(t)**2 + r**2 * th.diff(t)**2) / 2
    V = k * (r - l0)**2 / 2 - m * g * r * sp.cos(th)
    D = c * (r.diff(t)**2 + (l * th.diff(t))**2) / 2
    Q = [F * sp.cos(w * t), -c * th * r]
    eom = lagrange_equations(T, V, [r, th], dissipation=D, forces=Q)
    L = T - V
    for i, q in enumerate((r, th)):
        qd = q.diff(t)
        direct = sp.diff(L, qd).diff(t) - sp.diff(L, q) + sp.diff(D, qd) - Q[i]
        assert same(eom.residuals[i], direct)


def test_time_symbol_other_than_t():
    tau = sp.Symbol("tau")
    u = sp.Function("u")(tau)
    eom = lagrange_equations(u.diff(tau)**2 / 2, u**2 / 2 + u**4 / 4, [u],
                             forces=[sp.cos(2 * tau)])
    assert eom.time == tau
    assert same(eom.residuals[0], u.diff(tau, 2) + u + u**3 - sp.cos(2 * tau))
    sys = eom.to_system()
    np.testing.assert_allclose(sys.rhs(0.5, [0.5, 0.0]),
                               [0.0, -0.5 - 0.125 + math.cos(1.0)], atol=1e-14)


def test_bead_on_rotating_hoop_pitchfork():
    th = dynamicsymbols("theta")
    R, Om = sp.symbols("R Omega", positive=True)
    # bead on a hoop of radius R spinning at Omega about its vertical diameter
    T = m * R**2 * (th.diff(t)**2 + Om**2 * sp.sin(th)**2) / 2
    V = -m * g * R * sp.cos(th)
    eom = lagrange_equations(T, V, [th])
    # hand-derived: R theta'' + (g - R Omega^2 cos theta) sin theta = 0
    assert same(eom.accelerations()[0], -(g / R - Om**2 * sp.cos(th)) * sp.sin(th))
    roots = [sol[th] for sol in eom.equilibria()]
    assert any(r == 0 for r in roots) and any(r == sp.pi for r in roots)
    assert any(same(sp.cos(r), g / (R * Om**2)) for r in roots if r not in (0, sp.pi))
    # pitchfork at Omega^2 = g/R: the stiffness of theta = 0 changes sign there ...
    K0 = eom.linearize({th: 0}).K[0]
    assert same(K0, m * R * (g - R * Om**2))
    # ... and the bent branch, which exists for Omega^2 > g/R, is stable (K > 0)
    Ks = eom.linearize({th: sp.acos(g / (R * Om**2))}).K[0]
    assert same(Ks, m * R**2 * Om**2 - m * g**2 / Om**2)
    vals = {m: 1, g: 9.81, R: 0.5}
    assert float(Ks.subs(vals | {Om: 1.2 * math.sqrt(9.81 / 0.5)})) > 0
    assert float(K0.subs(vals | {Om: 1.2 * math.sqrt(9.81 / 0.5)})) < 0
    assert float(K0.subs(vals | {Om: 0.8 * math.sqrt(9.81 / 0.5)})) > 0
    with pytest.raises(ValueError, match="equilibrium"):
        eom.linearize({th: sp.pi / 3})


def test_transversely_moving_spring_mass_cubic_stiffness():
    """Mass on a frictionless guide held by a spring anchored at distance h from the guide."""
    x = dynamicsymbols("x")
    h, l0 = sp.symbols("h l0", positive=True)
    stretch = sp.sqrt(h**2 + x**2) - l0
    eom = lagrange_equations(m * x.diff(t)**2 / 2, k * stretch**2 / 2, [x])
    # Newton: m x'' + k (1 - l0/sqrt(h^2 + x^2)) x = 0 (force along the spring, projected)
    newton = equations_of_motion([m * x.diff(t, 2) + k * (1 - l0 / sp.sqrt(h**2 + x**2)) * x],
                                 [x])
    assert same(eom.accelerations()[0], newton.accelerations()[0])
    # expand 1/sqrt(h^2 + x^2) = (1 - x^2/(2 h^2))/h: cubic coefficient k l0 / (2 h^3)
    cubic = eom.taylor(3).residuals[0]
    assert same(cubic, m * x.diff(t, 2) + k * (1 - l0 / h) * x + k * l0 / (2 * h**3) * x**3)
    # without pre-stretch (h = l0) the restoring force is purely cubic: k x^3 / (2 l0^2)
    assert same(cubic.subs(h, l0), m * x.diff(t, 2) + k * x**3 / (2 * l0**2))


# -- MDOF ---------------------------------------------------------------------------------
def test_double_pendulum_hand_derived(double_pendulum):
    (th1, th2, m1, m2, l1, l2), eom = double_pendulum
    d = th1 - th2
    M_hand = sp.Matrix([[(m1 + m2) * l1**2, m2 * l1 * l2 * sp.cos(d)],
                        [m2 * l1 * l2 * sp.cos(d), m2 * l2**2]])
    f_hand = sp.Matrix([-m2 * l1 * l2 * th2.diff(t)**2 * sp.sin(d)
                        - (m1 + m2) * g * l1 * sp.sin(th1),
                        m2 * l1 * l2 * th1.diff(t)**2 * sp.sin(d) - m2 * g * l2 * sp.sin(th2)])
    for a, b in zip(eom.mass_matrix, M_hand):
        assert same(a, b)
    for a, b in zip(eom.forcing, f_hand):
        assert same(a, b)
    qdd = sp.Matrix([th1.diff(t, 2), th2.diff(t, 2)])
    for res, hand in zip(eom.residuals, M_hand * qdd - f_hand):
        assert same(res, hand)


def test_double_pendulum_system_matches_model(double_pendulum):
    _, eom = double_pendulum
    rng = np.random.default_rng(7)
    perm = [0, 2, 1, 3]        # (th1, th2, w1, w2) <-> DoublePendulum's (th1, w1, th2, w2)
    for pars in (dict(m1=1.0, m2=1.0, l1=1.0, l2=1.0, g=9.81),
                 dict(m1=0.7, m2=2.3, l1=1.4, l2=0.6, g=3.7)):
        sys = eom.to_system(pars)
        ref = nv.DoublePendulum(**pars)
        assert sys.states == ("theta1", "theta2", "theta1_dot", "theta2_dot")
        for x in rng.uniform(-3, 3, size=(6, 4)):
            np.testing.assert_allclose(sys.rhs(0.0, x), ref.rhs(0.0, x[perm])[perm],
                                       rtol=0, atol=1e-12)
            np.testing.assert_allclose(sys.jacobian(0.0, x),
                                       nv.numerical_jacobian(ref.rule, 0.0, x[perm],
                                                             ref.p)[np.ix_(perm, perm)],
                                       atol=1e-6)


def test_double_pendulum_linearisation(double_pendulum):
    (th1, th2, m1, m2, l1, l2), eom = double_pendulum
    lin = eom.linearize()
    M, C, K = lin
    assert C == sp.zeros(2, 2)
    pars = dict(m1=0.7, m2=2.3, l1=1.4, l2=0.6, g=9.81)
    Mr, Kr = nv.DoublePendulum(**pars).linearized_matrices()
    Mn, Cn, Kn = lin.numeric(pars)
    np.testing.assert_allclose(Mn, Mr, rtol=1e-14)
    np.testing.assert_allclose(Kn, Kr, rtol=1e-14)
    # Eq. 1.2.21: equal masses and lengths, omega = sqrt(2 -/+ sqrt 2) sqrt(g/l)
    om = lin.frequencies(dict(m1=1, m2=1, l1=2.0, l2=2.0, g=9.81))
    np.testing.assert_allclose(om, np.sqrt([2 - math.sqrt(2), 2 + math.sqrt(2)])
                               * math.sqrt(9.81 / 2.0), rtol=1e-12)


def test_spring_pendulum_hand_derived(spring_pendulum):
    (r, th, l0), eom = spring_pendulum
    hand = [m * r.diff(t, 2) - m * r * th.diff(t)**2 + k * (r - l0) - m * g * sp.cos(th),
            m * r**2 * th.diff(t, 2) + 2 * m * r * r.diff(t) * th.diff(t) + m * g * r * sp.sin(th)]
    for res, h in zip(eom.residuals, hand):
        assert same(res, h)
    r0 = l0 + m * g / k                       # static stretch
    (sol,) = [s for s in eom.equilibria() if s[th] == 0]
    assert same(sol[r], r0)
    lin = eom.linearize({r: r0, th: 0})
    assert same(lin.K[0, 0] / lin.M[0, 0], k / m) and same(lin.K[1, 1] / lin.M[1, 1], g / r0)
    assert lin.K[0, 1] == 0 and lin.M[0, 1] == 0
    # the 2:1 internal resonance omega_r = 2 omega_theta: k/m = 4 g/(l0 + m g/k)
    pars = {"m": 1.0, "g": 9.81, "l0": 1.0}
    kk = float(sp.solve(sp.Eq(k / m, 4 * g / r0).subs({m: 1, g: 9.81, l0: 1}), k)[0])
    om = lin.frequencies(pars | {"k": kk})
    assert om[1] / om[0] == pytest.approx(2.0, rel=1e-12)


def test_newton_chain_equals_lagrange_and_numeric_solve():
    """4-DOF chain with cubic springs: > SYMBOLIC_SOLVE_MAX_DOF, numeric solve path."""
    xs = dynamicsymbols("x1:5")
    k3 = sp.Symbol("k3")
    ext = [xs[0]] + [xs[i] - xs[i - 1] for i in range(1, 4)]
    V = sum(k * e**2 / 2 + k3 * e**4 / 4 for e in ext)
    T = sum((i + 1) * m * x.diff(t)**2 / 2 for i, x in enumerate(xs))
    eom = lagrange_equations(T, V, xs)
    spring = [k * e + k3 * e**3 for e in ext] + [0]
    newton = [(i + 1) * m * xs[i].diff(t, 2) + spring[i] - spring[i + 1] for i in range(4)]
    hand = equations_of_motion(newton, xs)
    for a, b in zip(eom.residuals, hand.residuals):
        assert same(a, b)
    sys = eom.to_system(dict(m=1.5, k=2.0, k3=0.3))
    assert not sys.has_jacobian
    rng = np.random.default_rng(3)
    X = rng.normal(size=(8, 5))
    out = np.array(sys.rule(0.0, X, sys.p))
    q, v = X[:4], X[4:]
    e = np.vstack([q[0], np.diff(q, axis=0)])
    s = 2.0 * e + 0.3 * e**3
    s = np.vstack([s, np.zeros((1, 5))])
    acc = (s[1:] - s[:-1]) / (1.5 * np.arange(1, 5))[:, None]
    np.testing.assert_allclose(out, np.vstack([v, acc]), atol=1e-12)
    np.testing.assert_allclose(sys.rhs(0.0, X[:, 0]), np.concatenate([v[:, 0], acc[:, 0]]),
                               atol=1e-12)


# -- exact vs truncated ---------------------------------------------------------------------
def test_exact_vs_truncated_pendulum_simulation(pendulum):
    _, eom = pendulum
    pars = dict(m=1.0, g=1.0, l=1.0)
    exact, cubic, linear = (e.to_system(pars) for e in (eom, eom.taylor(3), eom.taylor(1)))
    a, t_end = 0.1, 20.0
    # frequencies: exact pi/(2K(sin^2(a/2))) = 1 - a^2/16 + 11 a^4/3072 + ...,
    # Duffing x'' + x - x^3/6 (Lindstedt, O(eps^2)): 1 - a^2/16 - 21 a^4/(256*36)
    d_cubic = (11 / 3072 + 21 / (256 * 36)) * a**4
    cmp3 = compare_models(exact, cubic, [a, 0.0], t_end, n_points=2001, rtol=1e-11, atol=1e-13)
    cmp1 = compare_models(exact, linear, [a, 0.0], t_end, n_points=2001, rtol=1e-11, atol=1e-13)
    assert cmp3.success and "theta" in repr(cmp3)
    # phase drift a * d_omega * t bounds the error of the cubic model ...
    assert cmp3.max_error[0] < 1.5 * a * d_cubic * t_end
    assert cmp3.max_error[0] > 0.3 * a * d_cubic * t_end
    # ... while the linear model drifts by a * (a^2/16) * t: about 300 times more
    assert cmp1.max_error[0] > 0.5 * a * (a**2 / 16) * t_end
    assert len(cmp3.plot()) == 3
    # large amplitude: the period of the derived exact model is 4 K(sin^2(a/2)) sqrt(l/g)
    from scipy.special import ellipk
    a_big = 2.0
    T_exact = 4 * ellipk(math.sin(a_big / 2) ** 2)
    tr = nv.simulate(exact, [a_big, 0.0], 1.2 * T_exact, n_points=24001, rtol=1e-12,
                     atol=1e-14)
    v = tr["theta_dot"]
    i = np.flatnonzero((v[:-1] < 0) & (v[1:] >= 0))[0]         # theta_dot up-crossing: T/2
    t_half = tr.t[i] - v[i] * (tr.t[i + 1] - tr.t[i]) / (v[i + 1] - v[i])
    assert 2 * t_half == pytest.approx(T_exact, rel=1e-7)
    with pytest.raises(ValueError, match="same states"):
        compare_models(exact, nv.Duffing(), [a, 0.0], 1.0)


# -- continuous systems -------------------------------------------------------------------
x, EI, rA, EA, Tn, Mt = sp.symbols("x EI rhoA EA T M", positive=True)
wf = sp.Function("w")(x, t)
uf = sp.Function("u")(x, t)


def test_euler_bernoulli_beam_and_natural_conditions():
    beam = euler_lagrange_field(rA / 2 * wf.diff(t)**2 - EI / 2 * wf.diff(x, 2)**2, wf, x, t)
    L = beam.length
    # Eq. 1.2.33: EI w'''' + rho A w_tt = 0
    assert same(beam.field_equation.lhs, EI * wf.diff(x, 4) + rA * wf.diff(t, 2))
    assert beam.field_equation.rhs == 0
    # [EI w''' dw - EI w'' dw']_0^L
    assert same(beam.boundary_terms[L][(wf, 0)], EI * wf.diff(x, 3))
    assert same(beam.boundary_terms[L][(wf, 1)], -EI * wf.diff(x, 2))
    assert same(beam.boundary_terms[0][(wf, 0)], -EI * wf.diff(x, 3))
    assert same(beam.boundary_terms[0][(wf, 1)], EI * wf.diff(x, 2))
    free = beam.natural_boundary_conditions(L)              # moment and shear vanish
    expected = [sp.Subs(-EI * wf.diff(x, 2), x, L), sp.Subs(EI * wf.diff(x, 3), x, L)]
    assert len(free) == 2 and all(e.rhs == 0 for e in free)
    assert {str(e.lhs.doit()) for e in free} == {str(e.doit()) for e in expected}
    assert beam.natural_boundary_conditions(0, prescribed=(0, 1)) == ()      # clamped
    (pinned,) = beam.natural_boundary_conditions(0, prescribed=(0,))         # pinned: M = 0
    assert same(pinned.lhs.doit(), sp.Subs(EI * wf.diff(x, 2), x, 0).doit())
    assert beam.boundary_expression(L).has(sp.Function("delta_w")(x, t))
    assert "w" in repr(beam) and beam._repr_latex_().startswith("$$")
    # the same with a distributed load f and a tip mass M: EI w''' = M w_tt at x = L
    f = sp.Function("f")(x, t)
    tip = euler_lagrange_field(rA / 2 * wf.diff(t)**2 - EI / 2 * wf.diff(x, 2)**2, wf, x, t,
                               distributed_forces=f, end_lagrangians={L: Mt / 2 * wf.diff(t)**2})
    assert tip.field_equation.rhs == f
    assert same(tip.boundary_terms[L][(wf, 0)], EI * wf.diff(x, 3) - Mt * wf.diff(t, 2))


def test_string_and_rotary_inertia():
    string = euler_lagrange_field(rA / 2 * wf.diff(t)**2 - Tn / 2 * wf.diff(x)**2, wf, x, t)
    assert same(string.field_equation.lhs, rA * wf.diff(t, 2) - Tn * wf.diff(x, 2))
    L = string.length
    assert same(string.boundary_terms[L][(wf, 0)], -Tn * wf.diff(x))   # free ring: T w' = 0
    # Rayleigh beam: rotary inertia rho I w_xt^2 / 2 adds -rho I w_xxtt and a shear term
    rI = sp.Symbol("rhoI", positive=True)
    ray = euler_lagrange_field(rA / 2 * wf.diff(t)**2 + rI / 2 * wf.diff(x, t)**2
                               - EI / 2 * wf.diff(x, 2)**2, wf, x, t)
    assert same(ray.field_equation.lhs,
                EI * wf.diff(x, 4) + rA * wf.diff(t, 2) - rI * wf.diff(x, 2, t, 2))
    assert same(ray.boundary_terms[L][(wf, 0)], EI * wf.diff(x, 3) - rI * wf.diff(x, t, 2))


def test_rotating_beam_centrifugal_stiffening():
    Om, Lr = sp.symbols("Omega L", positive=True)
    N = rA * Om**2 * (Lr**2 - x**2) / 2       # centrifugal axial force
    rot = euler_lagrange_field(rA / 2 * wf.diff(t)**2 - EI / 2 * wf.diff(x, 2)**2
                               - N / 2 * wf.diff(x)**2, wf, x, t, length=Lr)
    assert same(rot.field_equation.lhs,
                rA * wf.diff(t, 2) + EI * wf.diff(x, 4) - sp.diff(N * wf.diff(x), x))
    # at the free tip N = 0, so the shear condition is the plain EI w''' = 0
    assert same(rot.boundary_terms[Lr][(wf, 0)].subs(x, Lr), EI * wf.diff(x, 3).subs(x, Lr))


def test_beam_with_mid_plane_stretching():
    dens = (rA / 2 * (uf.diff(t)**2 + wf.diff(t)**2)
            - EA / 2 * (uf.diff(x) + wf.diff(x)**2 / 2)**2 - EI / 2 * wf.diff(x, 2)**2)
    sb = euler_lagrange_field(dens, [wf, uf], x, t)
    Nax = EA * (uf.diff(x) + wf.diff(x)**2 / 2)       # axial force of the stretched mid-plane
    eq_w, eq_u = sb.field_equations
    assert same(eq_w.lhs, rA * wf.diff(t, 2) + EI * wf.diff(x, 4) - sp.diff(Nax * wf.diff(x), x))
    assert same(eq_u.lhs, rA * uf.diff(t, 2) - sp.diff(Nax, x))
    L = sb.length
    assert same(sb.boundary_terms[L][(uf, 0)], -Nax)
    assert same(sb.boundary_terms[L][(wf, 0)], EI * wf.diff(x, 3) - Nax * wf.diff(x))
    # without axial inertia the u-equation says N is uniform: the Kirchhoff condensation
    assert same(eq_u.lhs.subs(uf.diff(t, 2), 0), -sp.diff(Nax, x))
    with pytest.raises(ValueError, match="field_equations"):
        sb.field_equation
    with pytest.raises(ValueError, match="pairs"):
        sb.natural_boundary_conditions(L, prescribed=(0,))
    (cond,) = sb.natural_boundary_conditions(L, prescribed=((wf, 0), (wf, 1)))
    assert same(cond.lhs.doit(), sp.Subs(-Nax, x, L).doit())


# -- ordering and scaling ------------------------------------------------------------------
tau, eps = sp.symbols("tau epsilon")
xt = sp.Function("x")(t)
wn, zeta, alpha, f0, Om = sp.symbols("omega_n zeta alpha f Omega", positive=True)


def test_nondimensionalize_forced_duffing():
    k3, X = sp.symbols("k3 X", positive=True)
    u = sp.Function("u")(tau)
    eq = sp.Eq(m * xt.diff(t, 2) + c * xt.diff(t) + k * xt + k3 * xt**3, F * sp.cos(Om * t))
    # x = X u, t = tau / omega_n with omega_n = sqrt(k/m), c = 2 zeta sqrt(k m)
    nd = nondimensionalize(eq, {xt: X * u, c: 2 * zeta * sp.sqrt(k * m)}, sp.sqrt(m / k))
    assert same(nd.lhs, u.diff(tau, 2) + 2 * zeta * u.diff(tau) + u + k3 * X**2 / k * u**3)
    assert same(nd.rhs, F / (k * X) * sp.cos(Om * sp.sqrt(m / k) * tau))
    # on EquationsOfMotion: a new coordinate and time
    xe = dynamicsymbols("x")
    eom = lagrange_equations(m * xe.diff(t)**2 / 2, k * xe**2 / 2 + k3 * xe**4 / 4, [xe])
    nde = nondimensionalize(eom, {xe: X * u}, sp.sqrt(m / k))
    assert nde.coordinates == (u,) and nde.time == tau
    assert same(nde.residuals[0], u.diff(tau, 2) + u + k3 * X**2 / k * u**3)
    with pytest.raises(ValueError, match="every coordinate"):
        nondimensionalize(eom, {k: 1}, 1)


def test_weak_versus_hard_forcing_ordering():
    """Eq. 1.3.8 (soft) vs Eq. 1.3.9 (hard): which terms meet at each order."""
    duff = sp.Eq(xt.diff(t, 2) + wn**2 * xt + 2 * zeta * wn * xt.diff(t) + alpha * xt**3,
                 f0 * sp.cos(Om * t))
    soft = bookkeeping(duff, eps, {zeta: 1, alpha: 1, f0: 1})
    hard = bookkeeping(duff, eps, {zeta: 1, alpha: 1})
    assert same(soft.rhs, eps * f0 * sp.cos(Om * t)) and same(hard.rhs, f0 * sp.cos(Om * t))
    x0, x1 = sp.Function("x0")(t), sp.Function("x1")(t)
    exp = {xt: x0 + eps * x1}
    s, h = collect_orders(soft, eps, 2, exp), collect_orders(hard, eps, 1, exp)
    L0 = lambda y: y.diff(t, 2) + wn**2 * y   # noqa: E731
    # soft: free linear oscillator at O(1); damping, cubic term and forcing meet at O(eps)
    assert same(s[0], L0(x0))
    assert same(s[1], L0(x1) + 2 * zeta * wn * x0.diff(t) + alpha * x0**3 - f0 * sp.cos(Om * t))
    assert same(s[2], 2 * zeta * wn * x1.diff(t) + 3 * alpha * x0**2 * x1)
    # hard: the forcing is in the generating solution, O(eps) has no forcing
    assert same(h[0], L0(x0) - f0 * sp.cos(Om * t))
    assert same(h[1], L0(x1) + 2 * zeta * wn * x0.diff(t) + alpha * x0**3)
    assert f0 in s[1].free_symbols and f0 not in h[1].free_symbols


def test_bookkeeping_terms_amplitudes_and_nonpolynomial_orders():
    expr = xt.diff(t, 2) + wn**2 * xt + alpha * xt**3
    assert same(bookkeeping(expr, eps, {alpha * xt**3: 1}),
                xt.diff(t, 2) + wn**2 * xt + eps * alpha * xt**3)
    # scaling the amplitude x -> eps x (derivatives follow)
    assert same(bookkeeping(expr, eps, {xt: 1}),
                eps * xt.diff(t, 2) + eps * wn**2 * xt + eps**3 * alpha * xt**3)
    # the series branch: sin(eps x) expanded to eps^3
    out = collect_orders(sp.sin(eps * xt), eps, 3)
    assert out[1] == xt and same(out[3], -xt**3 / 6) and out[2] == 0
    with pytest.raises(ValueError, match="additive terms"):
        bookkeeping(expr, eps, {alpha * xt**2: 1})
    with pytest.raises(ValueError, match="orders"):
        bookkeeping(expr, eps, {alpha: 0.5})
    with pytest.raises(ValueError, match="max_order"):
        collect_orders(expr, eps, -1)
    with pytest.raises(ValueError, match="eps"):
        collect_orders(expr, "eps", 1)


# -- bad input ------------------------------------------------------------------------------
def test_bad_input_raises_value_error_naming_the_argument(pendulum):
    th, eom = pendulum
    q = dynamicsymbols("q")
    with pytest.raises(ValueError, match="`T`"):
        lagrange_equations("m*q'**2/2", q**2, [q])
    with pytest.raises(ValueError, match="`V`"):
        lagrange_equations(q.diff(t)**2, [q], [q])
    with pytest.raises(ValueError, match="`dissipation`"):
        lagrange_equations(q.diff(t)**2, q**2, [q], dissipation="c")
    with pytest.raises(ValueError, match="`coordinates`"):
        lagrange_equations(q.diff(t)**2, q**2, [sp.Symbol("q")])
    with pytest.raises(ValueError, match="`coordinates`"):
        lagrange_equations(q.diff(t)**2, q**2, [sp.Function("q")(t, x)])
    with pytest.raises(ValueError, match="`coordinates`"):
        lagrange_equations(q.diff(t)**2, q**2, [q, sp.Function("p")(tau)])
    with pytest.raises(ValueError, match="`forces`"):
        lagrange_equations(q.diff(t)**2, q**2, [q], forces=[1, 2])
    with pytest.raises(ValueError, match="`T`"):
        lagrange_equations(q**2, q**2, [q])                  # no kinetic energy
    with pytest.raises(ValueError, match="linear in the accelerations"):
        equations_of_motion([q.diff(t, 2)**2 + q], [q])
    with pytest.raises(ValueError, match="`order`"):
        eom.taylor(0)
    with pytest.raises(ValueError, match="`about`"):
        eom.linearize([0, 1])
    with pytest.raises(ValueError, match="missing"):
        eom.to_system({"m": 1.0, "g": 9.81})
    with pytest.raises(ValueError, match="Unknown parameter"):
        eom.to_system({"m": 1.0, "g": 9.81, "l": 1.0, "zeta": 0.1})
    with pytest.raises(ValueError, match="finite"):
        eom.to_system({"m": 1.0, "g": float("nan"), "l": 1.0})
    ys = sp.Function("y")(t)
    with pytest.raises(ValueError, match="not coordinates"):
        equations_of_motion([q.diff(t, 2) + q - ys], [q]).to_system()
    with pytest.raises(ValueError, match="`lagrangian_density`"):
        euler_lagrange_field("w_t**2", wf, x, t)
    with pytest.raises(ValueError, match="`w`"):
        euler_lagrange_field(wf.diff(t)**2, sp.Function("w")(x), x, t)
    with pytest.raises(ValueError, match="end_lagrangians"):
        euler_lagrange_field(wf.diff(t)**2, wf, x, t, end_lagrangians={2: wf**2})
    with pytest.raises(ValueError, match="`time_scale`"):
        nondimensionalize(xt, {xt: 2 * sp.Function("u")(tau)}, -1)
