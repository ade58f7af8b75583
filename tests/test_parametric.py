"""Parametric excitation (lecture 39): Mathieu characteristic values, Hill's determinant,
Floquet charts, damping threshold, the cubic Mathieu amplitude -- against scipy.special's
Mathieu functions and closed forms."""
import math

import numpy as np
import pytest
from scipy.special import mathieu_a, mathieu_b

import nvlib as nv

Q1 = {("a", 0): -0.455139, ("b", 1): -0.110249, ("a", 1): 1.859108, ("b", 2): 3.917025,
      ("a", 2): 4.371301}


@pytest.mark.parametrize("kind,r", list(Q1))
def test_characteristic_values_at_q1_published(kind, r):
    assert nv.mathieu_characteristic(kind, r, 1.0) == pytest.approx(Q1[(kind, r)], abs=5e-7)


@pytest.mark.parametrize("q", [0.0, 0.3, 2.0, 10.0, 30.0, -4.0])
@pytest.mark.parametrize("kind,r", [("a", 0), ("a", 1), ("a", 4), ("b", 1), ("b", 2), ("b", 5)])
def test_characteristic_values_against_scipy(kind, r, q):
    ref = (mathieu_a if kind == "a" else mathieu_b)(r, q)
    assert nv.mathieu_characteristic(kind, r, q) == pytest.approx(ref, abs=1e-9 * (1 + abs(ref)))


def test_characteristic_small_q_series():
    q = 0.01                                           # a1 = 1 + q - q^2/8, b1 = 1 - q - q^2/8
    assert nv.mathieu_characteristic("a", 1, q) == pytest.approx(1 + q - q * q / 8, abs=1e-7)
    assert nv.mathieu_characteristic("b", 1, q) == pytest.approx(1 - q - q * q / 8, abs=1e-7)
    assert nv.mathieu_characteristic("a", 0, q) == pytest.approx(-q * q / 2, abs=1e-8)


def test_hill_trace_closed_form_and_floquet():
    a = np.array([0.3, 1.0, 2.25, 4.0, 7.0, -1.0])
    assert np.allclose(nv.hill_trace(a, 0.0), 2 * np.cos(np.pi * np.sqrt(a + 0j)).real, atol=1e-10)
    for a_, q_ in [(0.5, 0.3), (-0.5, 1.0), (4.0, 1.0), (20.3, 12.0)]:
        M = nv.monodromy(nv.Mathieu.standard(a_, q_), [1.0, 0.0], rtol=1e-12, atol=1e-14).monodromy
        assert nv.hill_trace(a_, q_) == pytest.approx(np.trace(M), abs=1e-7 * (1 + abs(np.trace(M))))


def test_hill_trace_is_pm2_on_characteristic_curves():
    for kind, r, sign in [("a", 0, 2), ("b", 1, -2), ("a", 1, -2), ("b", 2, 2), ("a", 3, -2)]:
        for q in (0.5, 3.0):
            a = nv.mathieu_characteristic(kind, r, q)
            assert nv.hill_trace(a, q) == pytest.approx(sign, abs=1e-8)


def test_hill_convergence_reaches_reference():
    conv = nv.hill_convergence("a", 2, 10.0)
    assert conv.converged_at is not None and conv.converged_at <= conv.chosen
    assert conv.errors[0] > 1e-6                      # a too small truncation is visibly off
    tc = nv.hill_trace_convergence(3.0, 2.0)
    assert tc.converged_at is not None and tc.converged_at <= tc.chosen
    assert "chosen" in repr(tc)


def test_charts_by_both_methods_agree():
    a = np.linspace(-3, 14, 70)
    q = np.linspace(0, 8, 40)
    h = nv.ince_strutt_chart(a, q, method="hill")
    f = nv.ince_strutt_chart(a, q, method="floquet")
    assert h.agreement(f) > 0.995
    assert h.disagreements_near_boundaries(f)
    finite = np.abs(h.trace) < 50
    assert np.max(np.abs(h.trace - f.trace)[finite]) < 1e-2
    # stable exactly between the characteristic curves (q > 0, away from them)
    A, Q = np.meshgrid(a, q)
    a0 = nv.mathieu_characteristic("a", 0, q)[:, None]
    b1 = nv.mathieu_characteristic("b", 1, q)[:, None]
    inside = (A > a0 + 0.2) & (A < b1 - 0.2)
    assert np.all(h.stable[inside])


def test_damped_chart_and_threshold():
    mu = 0.1
    a = np.linspace(0.5, 1.5, 41)
    q = np.linspace(0.0, 0.5, 26)
    h = nv.ince_strutt_chart(a, q, mu=mu, method="hill")
    f = nv.ince_strutt_chart(a, q, mu=mu, method="floquet")
    assert h.agreement(f) > 0.99
    assert np.all(h.stable[q < 2 * mu * 0.95])           # nothing unstable below q = 2 mu
    q_min, a_at = nv.damped_threshold(mu)
    assert q_min == pytest.approx(2 * mu, rel=0.01)      # first order: q_min = 2 mu
    assert a_at == pytest.approx(1.0, abs=0.02)
    # Floquet at the threshold: radius 1
    fl = nv.ince_strutt_chart([a_at], [q_min * 1.02], mu=mu, method="floquet")
    assert fl.spectral_radius[0, 0] > 1
    fl = nv.ince_strutt_chart([a_at], [q_min * 0.98], mu=mu, method="floquet")
    assert fl.spectral_radius[0, 0] < 1


def test_ensemble_monodromy_liouville_and_constant():
    mu = 0.2
    M = nv.ensemble_monodromy(nv.StandardMathieu(mu=mu), {"a": [1.0, 2.0, -1.0], "q": [0.5, 0, 3.0]})
    det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
    assert np.allclose(det, np.exp(-2 * mu * np.pi), rtol=1e-7)
    # q = 0: M = expm(A pi)
    from scipy.linalg import expm
    A = np.array([[0, 1], [-2.0, -2 * mu]])
    assert np.allclose(M[:, :, 1], expm(A * np.pi), atol=1e-7)


def test_mathieu_standard_form():
    m = nv.Mathieu.standard(a=-0.5, q=1.0)
    assert isinstance(m, nv.StandardMathieu) and m.period == pytest.approx(math.pi)
    a, q = nv.Mathieu(omega_n=1.0, eps=0.1, f=0.5, Omega=2.0).standard_form()
    assert (a, q) == pytest.approx((1.0, -0.05))
    # the old form and the standard one have the same multipliers
    old = nv.monodromy(nv.Mathieu(omega_n=1.2, eps=0.1, f=2.0, Omega=2.0), [1.0, 0.0])
    a, q = nv.Mathieu(omega_n=1.2, eps=0.1, f=2.0, Omega=2.0).standard_form()
    assert np.trace(old.monodromy) == pytest.approx(nv.hill_trace(a, q), abs=1e-7)


def test_parametric_amplitude_closed_form_and_simulation():
    # a = 1, mu = 0: 3/4 gamma A^2 = q
    assert nv.mathieu_parametric_amplitude(1.0, 0.1, 0.0, 1.0) == pytest.approx(
        math.sqrt(4 * 0.1 / 3), rel=1e-12)
    sys = nv.Mathieu.standard(a=1.0, q=0.1, mu=0.01, gamma=1.0)
    sw = nv.frequency_sweep(sys, [0.97, 1.0, 1.03], param="a", x0=[0.05, 0.0], method="rk4",
                            n_transient=250, n_record=5, direction="down")
    ms = nv.mathieu_parametric_amplitude(sw.values, 0.1, 0.01, 1.0)
    assert np.allclose(sw.amplitude, ms, rtol=0.04)


@pytest.mark.parametrize("call,name", [
    (lambda: nv.mathieu_characteristic("a", 6, 1.0, n_harmonics=3), "n_harmonics"),
    (lambda: nv.mathieu_characteristic("c", 1, 1.0), "kind"),
    (lambda: nv.mathieu_characteristic("b", 0, 1.0), "r"),
    (lambda: nv.mathieu_characteristic("a", 1, np.nan), "q"),
    (lambda: nv.hill_trace(40.0, 1.0, n_harmonics=3), "n_harmonics"),
    (lambda: nv.ince_strutt_chart([], [0.1]), "a"),
    (lambda: nv.ince_strutt_chart([1.0, np.nan], [0.1]), "a"),
    (lambda: nv.ince_strutt_chart([1.0], [[0.1]]), "q"),
    (lambda: nv.ince_strutt_chart([1.0], [0.1], mu=-0.1), "mu"),
    (lambda: nv.ince_strutt_chart([1.0], [0.1], method="bolotin"), "method"),
    (lambda: nv.damped_threshold(0.0), "mu"),
    (lambda: nv.mathieu_parametric_amplitude(-1.0, 0.1), "a"),
    (lambda: nv.mathieu_parametric_amplitude(1.0, 0.1, gamma=0.0), "gamma"),
    (lambda: nv.ensemble_monodromy(nv.StandardMathieu(gamma=1.0), {"a": [1.0]}), "system"),
    (lambda: nv.StandardMathieu(mu=-1.0), "mu"),
])
def test_bad_input_names_the_argument(call, name):
    with pytest.raises(ValueError, match=f"`?{name}`?"):
        call()


def test_ensemble_monodromy_executor_and_chunks_match_serial():
    from concurrent.futures import ThreadPoolExecutor
    params = {"a": np.linspace(-1, 6, 7), "q": np.linspace(0, 3, 7)}
    serial = nv.ensemble_monodromy(nv.StandardMathieu(), params)
    with ThreadPoolExecutor(2) as ex:
        pooled = nv.ensemble_monodromy(nv.StandardMathieu(), params, chunk_size=3, executor=ex)
    assert np.allclose(serial, pooled, rtol=1e-12, atol=1e-12)
    chart = nv.ince_strutt_chart([1.0, 2.5], [0.2, 0.4], executor=ThreadPoolExecutor(1))
    assert chart.stable.shape == (2, 2)
