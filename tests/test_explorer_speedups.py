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
