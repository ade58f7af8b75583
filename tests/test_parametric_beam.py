"""Sandwich beam under a periodic axial load (lecture 40): closed-form buckling and
frequencies, Floquet and Hill instability charts against each other and against
Bolotin's first approximation, bad input."""
import math

import numpy as np
import pytest

import nvlib as nv


def test_buckling_load_closed_form_and_matrix():
    b = nv.SandwichBeam()
    PE = math.pi**2 * b.bending_stiffness / b.length**2
    S = b.core_shear_modulus * b.width * (b.core_thickness + b.face_thickness) ** 2 / b.core_thickness
    assert b.buckling_load() == pytest.approx(1 / (1 / PE + 1 / S), rel=1e-12)
    assert b.buckling_load(method="matrix") == pytest.approx(b.buckling_load(), rel=1e-10)
    stiff = nv.SandwichBeam(core_shear_modulus=1e12)                    # rigid core: Euler
    assert stiff.buckling_load() == pytest.approx(stiff.euler_load(), rel=1e-4)
    assert b.natural_frequencies(0.999999 * b.buckling_load())[0] < 1e-2 * b.natural_frequencies()[0]


def test_frequencies_without_point_mass_closed_form():
    b = nv.SandwichBeam(point_mass=0.0)
    for n, w in zip((1, 2), b.natural_frequencies()):
        k = n * math.pi / b.length
        assert w == pytest.approx(math.sqrt(k**2 * b.buckling_load(n) / b.mass_per_length), rel=1e-12)
    w0 = b.natural_frequencies()[0]
    assert b.natural_frequencies(0.5 * b.buckling_load())[0] == pytest.approx(w0 * math.sqrt(0.5), rel=1e-12)


def test_charts_agree_and_match_bolotin():
    b = nv.SandwichBeam()
    w1 = b.natural_frequencies()[0]
    Pcr = b.buckling_load()
    Om = np.linspace(1.6, 2.4, 33) * w1
    P1 = np.linspace(0.0, 0.6, 13) * Pcr
    fl = nv.parametric_instability_chart(b, Om, P1, method="floquet")
    hl = nv.parametric_instability_chart(b, Om, P1, method="hill")
    assert fl.agreement(hl) > 0.98
    lo, hi = nv.bolotin_boundaries(b, P1)[0]
    W = np.broadcast_to(Om, fl.stable.shape)
    inside = (W > lo[:, None] + 0.02 * w1) & (W < hi[:, None] - 0.02 * w1)
    outside = (W < lo[:, None] - 0.05 * w1) | (W > hi[:, None] + 0.05 * w1)
    assert np.all(~fl.stable[inside]) and np.all(fl.stable[outside & (P1[:, None] < 0.3 * Pcr)])


def test_combination_region_exists():
    b = nv.SandwichBeam(point_mass=0.3)
    w1 = b.natural_frequencies()[0]
    Pcr = b.buckling_load()
    lo, hi = nv.combination_boundaries(b, [0.1 * Pcr])[:, 0]
    mid = (lo + hi) / 2
    fl = nv.parametric_instability_chart(b, [mid, hi + 3 * (hi - lo)], [0.1 * Pcr])
    assert not fl.stable[0, 0] and fl.stable[0, 1]
    assert 0 < hi - lo < 0.5 * w1


def test_damping_raises_threshold():
    b = nv.SandwichBeam(damping_ratio=0.02)
    w1 = b.natural_frequencies()[0]
    Pcr = b.buckling_load()
    fl = nv.parametric_instability_chart(b, [2 * w1], [0.02 * Pcr, 0.2 * Pcr])
    assert fl.stable[0, 0] and not fl.stable[1, 0]


@pytest.mark.parametrize("kwargs,name", [
    ({"length": -1.0}, "length"), ({"core_shear_modulus": 0.0}, "core_shear_modulus"),
    ({"face_thickness": float("nan")}, "face_thickness"), ({"mass_position": 1.0}, "mass_position"),
    ({"point_mass": -0.1}, "point_mass"), ({"damping_ratio": 1.5}, "damping_ratio"),
])
def test_bad_beam_parameters(kwargs, name):
    with pytest.raises(ValueError, match=name):
        nv.SandwichBeam(**kwargs)


def test_bad_chart_input():
    b = nv.SandwichBeam()
    with pytest.raises(ValueError, match="P0"):
        nv.parametric_instability_chart(b, [1000.0], [0.0], P0=2 * b.buckling_load())
    with pytest.raises(ValueError, match="Omega"):
        nv.parametric_instability_chart(b, [], [0.0])
    with pytest.raises(ValueError, match="P1"):
        nv.parametric_instability_chart(b, [1000.0], [-1.0])
    with pytest.raises(ValueError, match="beam"):
        nv.parametric_instability_chart("beam", [1000.0], [0.0])
    with pytest.raises(ValueError, match="method"):
        b.buckling_load(method="energy")
