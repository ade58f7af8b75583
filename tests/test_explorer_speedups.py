"""The fast computations behind the explorers' redraws agree with the slow ones they replace
(issue 14: every redraw under 200 ms over the slider extremes).

Each fast path is compared, at a few slider settings including the extremes, with an
independent accurate computation (a tight adaptive integration, a fine continuation) or
with the previous computation itself, within a stated tolerance relative to the size of the
response drawn.  Timing is measured by tests/benchmarks/bench_widgets.py, not here.
"""
import numpy as np
import pytest

import nvlib as nv

pytestmark = pytest.mark.timeout(300)


# ---------------------------------------------------------------------------------------
# Lecture 03 · 1.3: the equation selector (compiled fixed-step RK4 instead of solve_ivp)
# ---------------------------------------------------------------------------------------
def _equation_cases():
    from nvlib.figures import equation_figure
    fig = equation_figure()
    for key, (model, x0, t_span) in fig.equations.items():
        controls = fig.parameter_controls(key)
        for label in ("default", "min", "max"):
            values = ({} if label == "default" else
                      {k: getattr(c, label) for k, c in controls.items()})
            yield pytest.param(model.with_params(**values), x0, t_span, label,
                               id=f"{key.split()[0]}-{label}")


def _relative_gap(t, x, ref_t, ref_x):
    """Largest |x - x_ref| on the common samples, per state relative to max |x_ref|."""
    n = min(t.size, ref_t.size)
    if t[n - 1] != ref_t[n - 1]:                   # an escape: drop the located end point
        n -= 1
    assert n > 10 and np.allclose(t[:n], ref_t[:n], rtol=0, atol=1e-9)
    scale = np.maximum(np.max(np.abs(ref_x[:, :n]), axis=1, keepdims=True), 1e-12)
    return float(np.max(np.abs(x[:, :n] - ref_x[:, :n]) / scale))


@pytest.mark.parametrize("model, x0, t_span, label", list(_equation_cases()))
def test_equation_response_matches_adaptive_integration(model, x0, t_span, label):
    """All nine Eqs. 1.3.7-1.3.15 (van der Pol and Rayleigh at eps = 2 included) at their
    defaults and with every slider at its minimum or at its maximum.  Default and minima:
    against solve_ivp (DOP853) at rtol 1e-8, within 1e-5 of the response (measured
    <= 4e-8).  Maxima, the fastest dynamics on the sliders' box: against the previous
    computation (solve_ivp at rtol 1e-5, whose own error there reaches 5e-3), within 1e-2
    (the fast path's error against rtol 1e-8 there is <= 2e-6).  Same status, and an
    escape (|x| > 1e6) at the same time."""
    from nvlib.figures.m1_introduction import equation_response
    t, x, status = equation_response(model, x0, t_span, 1200)
    tight = label != "max"
    ref = nv.simulate(model, x0, t_span, n_points=1200, rtol=1e-8 if tight else 1e-5,
                      atol=1e-10 if tight else 1e-8)
    assert status == ref.status
    assert t[-1] == pytest.approx(ref.t[-1], rel=1e-4)
    assert _relative_gap(t, x, ref.t, ref.x) < (1e-5 if tight else 1e-2)


# ---------------------------------------------------------------------------------------
# Lectures 36-37: the hard-resonance response curve solved on the whole grid at once
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind, n", [("superharmonic", 2), ("subharmonic", 2),
                                     ("superharmonic", 3), ("subharmonic", 3)])
def test_hard_resonance_curve_on_the_grid_equals_each_frequency(kind, n):
    """HardResonance.response_curve (vectorised over the 121 frequencies of a redraw) gives
    the states of steady_states at each frequency: the same number, amplitudes to 1e-12,
    phases to 1e-12 rad, the same stability and x0, eigenvalues to 1e-6 (both from central
    differences with h = 1e-7), at the corners of the lecture 36/37 sliders (mu, alpha2,
    alpha3 of both signs, F up to 12)."""
    from itertools import product
    from nvlib.hard_excitation import hard_resonance
    n_states = 0
    for mu, a2, a3, F in product((0.002, 0.05), (0.01, 0.1), (-0.1, 0.005, 0.1), (0.1, 6.0, 12.0)):
        res = hard_resonance(kind, n, mu=mu, alpha2=a2 if n == 2 else 0.0, alpha3=a3, F=F)
        W = np.linspace(0.9, 1.1, 121) * res.resonant_frequency
        for w, fast in zip(W, res.response_curve(W).states):
            slow = res.steady_states(w)
            assert len(fast) == len(slow)
            for x, y in zip(fast, slow):
                n_states += 1
                assert x.amplitude == pytest.approx(y.amplitude, rel=1e-12, abs=1e-15)
                assert abs(np.angle(np.exp(1j * (x.phase - y.phase)))) < 1e-12
                assert x.stable == y.stable and x.kind == y.kind and x.n == y.n
                assert np.allclose(x.x0, y.x0, rtol=1e-10, atol=1e-13)
                assert np.allclose(x.eigenvalues, y.eigenvalues, rtol=1e-6,
                                   atol=1e-6 * np.abs(y.eigenvalues).max())
    assert n_states > 4000                        # nontrivial states on every curve


# ---------------------------------------------------------------------------------------
# Lecture 20 · 3.10: the chain's response curves, continued at a coarser step
# ---------------------------------------------------------------------------------------
def _polyline_distance(P, Q):
    """Largest distance from the points P (n, 2) to the polyline through Q (m, 2)."""
    a, b = Q[:-1], Q[1:]
    d = b - a
    length2 = np.maximum((d ** 2).sum(axis=1), 1e-300)
    t = np.clip(((P[:, None, :] - a[None]) * d[None]).sum(axis=2) / length2[None], 0, 1)
    nearest = a[None] + t[..., None] * d[None]
    return float(np.sqrt(((P[:, None, :] - nearest) ** 2).sum(axis=2)).min(axis=1).max())


@pytest.mark.parametrize("F, kc", [(0.05, 0.5), (0.1, 1.0), (0.15, 0.5), (0.15, 1.5)])
def test_chain_curve_at_the_coarse_step_has_the_fine_ones_folds_and_shape(F, kc):
    from nvlib.figures.m3_perturbation_methods import CHAIN_CURVE_DS_MAX
    window = (0.4, 2.2)
    chain = nv.ForcedMDOF.chain((1.0, 1.0), [1.0, kc], [0.02, 0.02], cubic=[0.5, 0.0],
                                forcing=[F, 0.0], Omega=window[0])
    coarse = nv.harmonic_balance_response(chain, window, n_harmonics=3,
                                          ds_max=CHAIN_CURVE_DS_MAX)
    fine = nv.harmonic_balance_response(chain, window, n_harmonics=3, ds_max=0.05)
    assert coarse.success and fine.success
    folds_c = sorted(sp.value for sp in coarse.special("fold"))
    folds_f = sorted(sp.value for sp in fine.special("fold"))
    assert len(folds_c) == len(folds_f) >= 2
    assert np.allclose(folds_c, folds_f, atol=1e-6)
    # the drawn curve (Omega, amplitude), scaled to the plot: within 2 % of the fine one
    scale = np.array([window[1] - window[0], 1.15 * fine.amplitude.max()])
    P = np.c_[fine.Omega, fine.amplitude] / scale
    Q = np.c_[coarse.Omega, coarse.amplitude] / scale
    assert _polyline_distance(P, Q) < 0.02
    # the same stability wherever both curves are away from a fold
    for W in np.linspace(0.45, 2.15, 35):
        if min(abs(W - f) for f in folds_f) > 0.01:
            assert list(coarse.stable_at(W)) == list(fine.stable_at(W))
