"""Lecture 6.12: cantilever with a concentrated mass, its two-mode model, and the 1:3
internal-resonance slow flow -- against closed forms and independent computations."""
import math

import numpy as np
import pytest

import nvlib as nv
from nvlib.perturbation import internal_resonance

MU, A_IN = 8.0, 0.19379647578036616


# -- beam with a concentrated mass ----------------------------------------------------------
def test_mass_at_the_tip_is_the_classical_tip_mass_equation():
    for mu in (0.2, 1.0, 5.0):
        lam = nv.attached_mass_roots(3, mass_ratio=mu, position=1.0)
        c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
        assert np.allclose((1 + c * ch + mu * lam * (c * sh - s * ch)) / ch, 0, atol=1e-10)


def test_rotary_inertia_at_the_tip_is_the_classical_equation():
    mu, j = 0.5, 0.05
    lam = nv.attached_mass_roots(3, mass_ratio=mu, position=1.0, rotary_inertia=j)
    c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
    f = (1 + c * ch + mu * lam * (c * sh - s * ch) - j * lam**3 * (ch * s + sh * c)
         + mu * j * lam**4 * (1 - c * ch))
    assert np.allclose(f / ch, 0, atol=1e-9)


@pytest.mark.parametrize("a", [0.0, 0.3, 0.77, 1.0])
def test_vanishing_mass_gives_the_uniform_cantilever(a):
    lam = nv.attached_mass_roots(2, mass_ratio=1e-12, position=a)
    assert np.allclose(lam, [1.8751040687, 4.6940911330], atol=1e-8)


def test_mass_at_a_node_of_mode_2_leaves_it_unchanged():
    # the node of the uniform cantilever's second mode: phi_2(0.7834) = 0
    xi = np.linspace(0.6, 0.95, 3501)
    phi2 = nv.beam_modes("cantilever", 2).shapes(xi)[1]
    node = xi[np.argmin(np.abs(phi2))]
    lam = nv.attached_mass_roots(2, mass_ratio=2.0, position=node)
    assert abs(lam[1] - 4.6940911330) < 2e-3 and lam[0] < 1.8


def test_modes_are_mass_orthonormal_and_satisfy_the_interface():
    m = nv.attached_mass_modes(2, mass_ratio=MU, position=A_IN)
    assert np.all(m.residuals < 1e-12)
    g = nv.attached_mass_galerkin_modes(2, mass_ratio=MU, mass_position=A_IN)
    assert np.allclose(g.mass_gram, np.eye(2), atol=1e-12)
    assert np.allclose(g.stiffness_gram, np.diag(g.lam**4), rtol=1e-10, atol=1e-8)
    # shear jump at the mass: phi'''(a+) - phi'''(a-) = mu lam^4 phi(a)
    a = np.array([A_IN])
    jump = m.shapes(a, 3, side="right") - m.shapes(a, 3, side="left")
    assert np.allclose(jump[:, 0], MU * m.lam**4 * m.shapes(a)[:, 0], rtol=1e-9)


def test_point_mass_reaches_three_to_one_only_when_heavy():
    assert nv.tuned_mass_positions(1.0).size == 0
    pos = nv.tuned_mass_positions(MU)
    assert pos.size == 2 and abs(pos[0] - A_IN) < 1e-9
    for a in pos:
        assert abs(nv.attached_mass_modes(2, mass_ratio=MU, position=a).ratio - 3) < 1e-9


def test_mass_position_off_the_beam_is_refused():
    for bad in (-0.1, 1.2):
        with pytest.raises(ValueError, match="position"):
            nv.attached_mass_roots(2, mass_ratio=1.0, position=bad)
        with pytest.raises(ValueError, match="mass_position"):
            nv.reduce_inextensible_cantilever(2, mass_ratio=1.0, mass_position=bad)
    with pytest.raises(ValueError, match="mass_ratio"):
        nv.attached_mass_modes(2, mass_ratio=-1.0, position=0.5)
    with pytest.raises(ValueError, match="positions"):
        nv.frequency_ratio_map([1.0], [0.5, 1.5])


def test_interior_mass_model_at_the_tip_equals_the_tip_mass_model():
    """Two independent constructions (4x4 tip-mass modes vs 8x8 two-segment modes)."""
    tip = nv.reduce_inextensible_cantilever(2, mass_ratio=0.5)
    gen = nv.reduce_inextensible_cantilever(2, mass_ratio=0.5, mass_position=1.0)
    assert np.allclose(tip.cubic, gen.cubic, rtol=1e-9, atol=1e-8)
    assert np.allclose(tip.inertia, gen.inertia, rtol=1e-9, atol=1e-9)
    free = nv.reduce_inextensible_cantilever(2)
    anywhere = nv.reduce_inextensible_cantilever(2, mass_ratio=0.0, mass_position=0.4)
    assert np.allclose(free.cubic, anywhere.cubic, rtol=1e-9, atol=1e-8)


# -- slow flow ------------------------------------------------------------------------------
def _duffing_model(alpha, w2=3.05):
    G = np.zeros((2, 2, 2, 2))
    G[0, 0, 0, 0] = alpha
    return G, (1.0, w2)


def test_single_mode_limit_is_the_duffing_primary_resonance():
    alpha, mu, f = 0.5, 0.02, 0.05
    G, w = _duffing_model(alpha)
    ir = internal_resonance(w, G, damping=mu, forcing=(f, 0.0))
    assert not ir.resonant
    r = ir.frequency_response((-0.3, 0.5))
    for Om in (1.05, 1.1, 1.2):
        s = Om - 1.0
        for a in r.mode1.amplitudes_at(Om):
            assert abs((mu**2 + (s - 3 * alpha * a**2 / 8) ** 2) * a**2 - (f / 2) ** 2) < 2e-5
        assert np.allclose(r.mode2.amplitudes_at(Om), 0.0)
    # the folds of the closed form: d sigma / d a = 0 on the relation
    folds = sorted(sp.value for sp in r.mode1.special("fold"))
    assert len(folds) == 2
    # closed form: sigma(a) = k a^2 +- sqrt((f/2a)^2 - mu^2), k = 3 alpha / 8; the folds are
    # the interior extrema of sigma(a) on the two branches (they meet at a = f/(2 mu))
    k = 3 * alpha / 8
    a = np.linspace(0.2, f / (2 * mu), 400001)
    root = np.sqrt(np.maximum((f / (2 * a)) ** 2 - mu**2, 0))
    extrema = []
    for s_a in (k * a**2 + root, k * a**2 - root):
        d = np.diff(s_a)
        extrema += [s_a[i + 1] for i in np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))]
    assert len(extrema) == 2
    assert np.allclose(sorted(extrema), np.array(folds) - 1.0, atol=1e-6)


def test_inertia_nonlinearity_enters_as_the_backbone_coefficient():
    model = nv.reduce_inextensible_cantilever(2)      # frequencies 3.516, 22.03: not 1:3
    w = model.frequencies
    G = np.zeros((2, 2, 2, 2))
    L = np.zeros((2, 2, 2, 2))
    G[0, 0, 0, 0], L[0, 0, 0, 0] = model.cubic[0, 0, 0, 0], model.inertia[0, 0, 0, 0]
    ir = internal_resonance((w[0], 3 * w[0]), G, L)
    kappa = model.effective_nonlinearity()[0]          # omega ~ omega1 + kappa a^2
    assert math.isclose(3 * ir.duffing_limit()[0] / (8 * w[0]), kappa, rel_tol=1e-10)


def test_hand_derived_resonant_terms():
    """u1'' + u1 + g1 u1^2 u2 = 0, u2'' + 9 u2 + g2 u1^3 = 0: D A1 = i g1 A1b^2 A2 / 2,
    D A2 = i g2 A1^3 / 6 (Nayfeh & Mook 1979, sec. 6.5)."""
    G = np.zeros((2, 2, 2, 2))
    G[0, 0, 0, 1] = 0.7
    G[1, 0, 0, 0] = 0.4
    ir = internal_resonance((1.0, 3.0), G)
    assert math.isclose(ir.coefficients["c13"], 0.7) and math.isclose(ir.coefficients["c23"], 0.4)
    s = ir.system(0.0)
    x = np.array([0.3, 0.1, -0.2, 0.05])
    A1, A2 = (x[0] + 1j * x[1]) / 2, (x[2] + 1j * x[3]) / 2
    d1 = 1j * 0.7 / 2 * np.conj(A1) ** 2 * A2
    d2 = 1j * 0.4 / 6 * A1**3
    assert np.allclose(s.rule(0.0, x, s.p), [2 * d1.real, 2 * d1.imag, 2 * d2.real, 2 * d2.imag])


def test_lagrangian_structure_of_the_cantilever_slow_flow():
    """A Lagrangian model gives a Hamiltonian slow flow: c12 = c21 and c13 = 3 c23, and the
    free undamped flow conserves the linear energy a1^2 + 9 a2^2 ~ omega1^2 a1^2 + omega2^2 a2^2."""
    m = nv.reduce_inextensible_cantilever(2, mass_ratio=MU, mass_position=A_IN)
    ir = m.internal_resonance()
    c = ir.coefficients
    assert math.isclose(c["c12"], c["c21"], rel_tol=1e-8)
    assert math.isclose(c["c13"], 3 * c["c23"], rel_tol=1e-8)
    ex = ir.energy_exchange(0.1, 600.0)
    inv = ex.amplitudes[0] ** 2 + 9 * ex.amplitudes[1] ** 2
    assert np.ptp(inv) < 1e-8 and ex.max_transfer > 0.3
    # exchange period scales as 1/a0^2 (every term of the tuned flow is cubic)
    p1 = ir.energy_exchange(0.1, 1200.0, n_points=6001).period
    p2 = ir.energy_exchange(0.2, 300.0, n_points=6001).period
    assert math.isclose(p1 / p2, 4.0, rel_tol=2e-3)


def test_slow_flow_amplitudes_agree_with_simulation():
    m = nv.reduce_inextensible_cantilever(2, mass_ratio=MU, mass_position=A_IN)
    zeta, f = 0.002, -0.001 * m.participation
    ir = m.internal_resonance(zeta, f)
    r = ir.frequency_response((-0.05, 0.05))
    Om = r.mode1.peak[0]
    check = ir.confirm(m.to_system(damping=zeta, forcing=f), Om - ir.omega1,
                       r.mode1.state_at(Om)[0])
    assert check.relative_error[0] < 5e-3 and check.relative_error[1] < 5e-2


def test_bad_input():
    G = np.zeros((2, 2, 2, 2))
    with pytest.raises(ValueError, match="frequencies"):
        internal_resonance((1.0, 2.0), G)
    with pytest.raises(ValueError, match="cubic"):
        internal_resonance((1.0, 3.0), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="damping"):
        internal_resonance((1.0, 3.0), G, damping=-0.1)
    ir = internal_resonance((1.0, 3.0), G)
    with pytest.raises(ValueError, match="sigma_range"):
        ir.frequency_response((0.1, -0.1))
    with pytest.raises(ValueError, match="a0"):
        ir.energy_exchange(0.0, 10.0)
    with pytest.raises(ValueError, match="mode"):
        ir.energy_exchange(0.1, 10.0, mode=3)
    with pytest.raises(ValueError, match="two-mode"):
        nv.reduce_inextensible_cantilever(1).internal_resonance()
    with pytest.raises(ValueError, match="Unknown slow-flow"):
        ir.system(0.0, zeta=0.1)


def test_mode_two_alone_is_an_invariant_motion():
    """The coupling of mode 1 is c13 A1bar^2 A2: with A1 = 0 it vanishes, so a free motion
    started in mode 2 alone stays there (the exchange needs a seed in mode 1)."""
    m = nv.reduce_inextensible_cantilever(2, mass_ratio=MU, mass_position=A_IN)
    ir = m.internal_resonance()
    alone = ir.energy_exchange(0.03, 500.0, mode=2)
    assert np.max(alone.energy_fraction[0]) < 1e-20
    seeded = ir.energy_exchange(0.03, 500.0, mode=2, seed_amplitude=1e-3)
    assert np.max(seeded.energy_fraction[0]) > 1e-4


def test_ratio_map_and_plots():
    r = nv.frequency_ratio_map([0.0, 8.0], [0.0, A_IN, 1.0])
    assert np.allclose(r[0], (4.6940911330 / 1.8751040687) ** 2, rtol=1e-9)
    assert abs(r[1, 1] - 3.0) < 1e-9 and r[1, 2] > 6.27
    import matplotlib
    matplotlib.use("Agg")
    G = np.zeros((2, 2, 2, 2))
    G[0, 0, 0, 0] = 0.5
    ir = internal_resonance((1.0, 3.0), G, damping=0.02, forcing=(0.05, 0.0))
    assert ir.plot() and ir.energy_exchange(0.3, 50.0).plot()
    assert "InternalResonance(" in repr(ir)
