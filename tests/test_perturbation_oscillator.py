"""The Oscillator description of nvlib.perturbation: construction, validation, caching,
numerical twin, and the ValueErrors every method raises on bad input."""
import subprocess
import sys
import time

import numpy as np
import pytest
import sympy as sp

import nvlib as nv
from nvlib.perturbation import (Oscillator, averaging, eps, lindstedt_poincare,
                                modified_lindstedt_poincare, multiple_scales, normal_form,
                                straightforward_expansion, t, u, v)

W0, AL, MU, F = sp.symbols("omega0 alpha mu f", positive=True)


def test_importing_nvlib_does_not_import_sympy():
    code = "import sys, nvlib; assert 'sympy' not in sys.modules, 'sympy imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_from_expression_reads_the_linear_stiffness():
    osc = Oscillator.from_expression(-4 * u - eps * u**3 + eps * (1 - u**2) * v)
    assert osc.omega0 == 2
    assert sp.expand(osc.rhs - (-eps * u**3 + eps * (1 - u**2) * v)) == 0
    k = sp.Symbol("k", positive=True)
    assert Oscillator.from_expression(-k**2 * u - eps * u**3).omega0 == k
    # user symbols are mapped onto the canonical ones
    x, xd, e = sp.symbols("x xd e")
    osc2 = Oscillator.from_expression(-x - e * x**3 - 2 * e * xd, u=x, v=xd, eps=e)
    assert sp.expand(osc2.rhs - (-eps * u**3 - 2 * eps * v)) == 0


def test_helpers_write_the_course_equations():
    duff = Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F)
    assert sp.expand(duff.rhs - (-2 * eps * MU * v - eps * AL * u**3
                                 + eps * F * sp.cos(sp.Symbol("Omega", positive=True) * t))) == 0
    assert [fo.kind for fo in duff.forcing] == ["external"] and duff.forcing[0].order == 1
    hard = Oscillator.duffing(f=F, forcing_order=0)
    assert hard.forcing[0].order == 0
    math = Oscillator.mathieu(f=F)
    assert math.forcing[0].kind == "parametric"
    assert Oscillator.van_der_pol(omega0=1).rhs == sp.expand(eps * (1 - u**2) * v)
    assert Oscillator.rayleigh(omega0=1).rhs == sp.expand(eps * (v - v**3))
    pend = Oscillator.pendulum(order=2)
    assert sp.expand(pend.rhs - (eps * u**3 / 6 - eps**2 * u**5 / 120)) == 0
    qc = Oscillator.quadratic_cubic(scaling="amplitude")
    assert qc.max_eps_order == 2
    assert Oscillator.damped("coulomb").is_polynomial is False
    assert Oscillator.duffing(alpha=AL).is_conservative
    assert not Oscillator.van_der_pol().is_conservative


def test_small_amplitude_bookkeeping():
    osc = Oscillator.small_amplitude(-u - u**2 - u**3, 3)          # even term: step 1
    assert sp.expand(osc.rhs + eps * u**2 + eps**2 * u**3) == 0
    osc = Oscillator.small_amplitude(-sp.sin(u), 5)                # odd only: step 2
    assert sp.expand(osc.rhs - (eps * u**3 / 6 - eps**2 * u**5 / 120)) == 0


@pytest.mark.parametrize("build, word", [
    (lambda: Oscillator.from_expression(u - eps * u**3), "omega0"),
    (lambda: Oscillator.from_expression(-u - u**3), "eps"),
    (lambda: Oscillator(omega0=-1, rhs=0), "omega0"),
    (lambda: Oscillator(omega0=0, rhs=0), "omega0"),
    (lambda: Oscillator.from_expression(-u + eps * sp.exp(t)), "t"),
    (lambda: Oscillator.from_expression(-u + eps * sp.cos(t) + eps * sp.cos(sp.sqrt(2) * t)),
     "frequency"),
    (lambda: Oscillator.from_expression(-u + eps / (1 + eps) * u**3), "eps"),
    (lambda: Oscillator.quadratic_cubic(scaling="strong"), "scaling"),
    (lambda: Oscillator.damped("dry"), "law"),
    (lambda: Oscillator.pendulum(order=0), "order"),
    (lambda: Oscillator.small_amplitude(-sp.sin(u) - v, 3), "linear"),
])
def test_invalid_oscillators_raise_value_errors(build, word):
    with pytest.raises(ValueError, match=word):
        build()


def test_to_system_is_the_same_equation_as_the_nvlib_model():
    """The numerical twin integrates exactly nv.VanDerPol (Eq. 1.3.12)."""
    sys_p = Oscillator.van_der_pol(omega0=1.3).to_system(eps=0.4)
    ref = nv.VanDerPol(omega0=1.3, eps=0.4)
    t_eval = np.linspace(0, 20, 201)
    a = nv.simulate(sys_p, [0.5, 0.1], (0, 20), t_eval=t_eval)
    b = nv.simulate(ref, [0.5, 0.1], (0, 20), t_eval=t_eval)
    np.testing.assert_allclose(a.x, b.x, atol=1e-8)
    with pytest.raises(ValueError, match="eps"):
        Oscillator.van_der_pol(omega0=1).to_system()
    forced = Oscillator.duffing(omega0=1, alpha=1, f=1).to_system(eps=0.1, Omega=2.0)
    assert forced.period == pytest.approx(np.pi)
    # the period follows the forcing frequency, so a frequency sweep integrates whole periods
    assert forced.with_params(Omega=0.5).period == pytest.approx(4 * np.pi)


def test_frequency_sweep_of_the_twin_gives_the_linear_closed_form():
    """alpha = 0: u'' + 2 eps mu u' + u = eps f cos(Omega t), amplitude
    eps f / sqrt((1 - Omega^2)^2 + (2 eps mu Omega)^2) at every swept frequency."""
    twin = Oscillator.duffing(omega0=1, alpha=0, mu=1, f=1).to_system(eps=0.1, Omega=0.8)
    W = np.linspace(0.8, 1.2, 5)
    sweep = nv.frequency_sweep(twin, W, param="Omega", n_transient=120, n_record=4,
                               method="rk4", steps_per_period=200)
    exact = 0.1 / np.sqrt((1 - W**2) ** 2 + (0.2 * W) ** 2)
    np.testing.assert_allclose(sweep.amplitude, exact, rtol=2e-3)


# -- bad input to the methods ------------------------------------------------------------
DUFF = Oscillator.duffing(omega0=1, alpha=AL)
FORCED = Oscillator.duffing(omega0=1, alpha=AL, mu=MU, f=F)
SIN = Oscillator.from_expression(-u - eps * sp.sin(u))


@pytest.mark.parametrize("call", [
    lambda: straightforward_expansion(DUFF, 0),
    lambda: lindstedt_poincare(DUFF, 0),
    lambda: lindstedt_poincare(DUFF, 1.5),
    lambda: modified_lindstedt_poincare(DUFF, 0),
    lambda: multiple_scales(DUFF, 0),
    lambda: multiple_scales(DUFF, 3),
    lambda: averaging(DUFF, 0),
    lambda: normal_form(DUFF, 0),
    lambda: lindstedt_poincare(DUFF, True),
])
def test_order_below_one_or_unsupported_is_rejected(call):
    with pytest.raises(ValueError, match="`order`"):
        call()


@pytest.mark.parametrize("call", [
    lambda: lindstedt_poincare(SIN, 1),
    lambda: multiple_scales(SIN, 1),
    lambda: straightforward_expansion(SIN, 1),
    lambda: modified_lindstedt_poincare(SIN, 1),
    lambda: normal_form(SIN, 1),
])
def test_non_polynomial_nonlinearity_is_rejected(call):
    with pytest.raises(ValueError, match="polynomial"):
        call()


@pytest.mark.parametrize("call, word", [
    (lambda: multiple_scales(DUFF, 1, "primary"), "autonomous"),
    (lambda: multiple_scales(FORCED, 1, "parametric"), "parametric"),
    (lambda: multiple_scales(Oscillator.mathieu(f=F), 1, "primary"), "external"),
    (lambda: multiple_scales(FORCED, 1, "superharmonic"), "cannot be produced"),
    (lambda: multiple_scales(FORCED, 1, "subharmonic"), "cannot be produced"),
    (lambda: multiple_scales(Oscillator.duffing(f=F, forcing_order=0), 1, "primary"), "soft"),
    (lambda: multiple_scales(FORCED, 1, "internal"), "`resonance`"),
    (lambda: multiple_scales(FORCED, 1, "superharmonic", ratio=1), "`ratio`"),
    (lambda: multiple_scales(FORCED, 1, "primary", ratio=3), "`ratio`"),
    (lambda: multiple_scales(FORCED, 1, "primary", detuning_order=2), "detuning_order"),
    (lambda: averaging(FORCED, 1, "superharmonic"), "cannot be produced"),
    (lambda: averaging(Oscillator.duffing(f=F, forcing_order=0), 1, "subharmonic"), "hard"),
    (lambda: averaging(FORCED, 2, "primary"), "autonomous"),
    (lambda: averaging(Oscillator.damped("coulomb"), 2), "polynomial"),
    (lambda: lindstedt_poincare(Oscillator.van_der_pol(), 1), "conservative"),
    (lambda: lindstedt_poincare(FORCED, 1), "autonomous"),
    (lambda: modified_lindstedt_poincare(Oscillator.pendulum(2), 1), "one power"),
    (lambda: normal_form(FORCED, 1), "autonomous"),
    (lambda: multiple_scales("duffing", 1), "`oscillator`"),
])
def test_impossible_requests_raise_value_errors_naming_the_argument(call, word):
    with pytest.raises(ValueError, match=word):
        call()


def test_a_declared_resonance_is_needed_for_a_commensurate_forcing():
    hard = Oscillator.duffing(omega0=1, alpha=AL, f=F, Omega=3, forcing_order=0)
    with pytest.raises(ValueError, match="small divisor"):
        multiple_scales(hard, 1, None)


def test_repeated_derivations_are_cached():
    osc = Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F, name="cache test")
    t0 = time.perf_counter()
    first = multiple_scales(osc, 2, "primary")
    t1 = time.perf_counter()
    second = multiple_scales(Oscillator.duffing(omega0=W0, alpha=AL, mu=MU, f=F,
                                                name="cache test"), 2, "primary")
    t2 = time.perf_counter()
    assert second is first                      # equal descriptions hit the cache
    assert t2 - t1 < 0.05 * max(t1 - t0, 1e-3) + 0.01
