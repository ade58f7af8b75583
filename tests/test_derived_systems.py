"""Derived systems are systems: the public variational integrator, the stroboscopic map,
the slow flow as a System, and no private name read across nvlib modules.

Every check is against a closed form or a published value.
"""
import math
import pathlib
import re

import numpy as np
import pytest

import nvlib as nv


# ---------------------------------------------------------------------------------------
# simulate_variational
# ---------------------------------------------------------------------------------------
def test_fundamental_matrix_of_the_damped_oscillator_is_expm():
    from scipy.linalg import expm
    m, c, k = 2.0, 0.6, 8.0
    lin = nv.LinearSDOF(m=m, c=c, k=k)
    A = np.array([[0.0, 1.0], [-k / m, -c / m]])
    for t_span in (1.7, (0.3, 4.1)):
        sol = nv.simulate_variational(lin, [0.4, -1.0], t_span, rtol=1e-12, atol=1e-14)
        t0, tf = (0.0, t_span) if np.ndim(t_span) == 0 else t_span
        assert sol.success and sol.status == "completed"
        np.testing.assert_allclose(sol.fundamental_matrix, expm(A * (tf - t0)), rtol=0, atol=1e-9)
        np.testing.assert_allclose(sol.final_state, expm(A * (tf - t0)) @ [0.4, -1.0], atol=1e-9)
        assert sol.sensitivity is None


# Characteristic values of y'' + (a - 2 q cos 2t) y = 0 at q = 1 (Abramowitz & Stegun 1964,
# Table 20.1): on a_0 and b_2 the solution is pi-periodic (trace of the monodromy over pi
# is +2), on a_1 it is pi-antiperiodic (trace -2).
A0_Q1, A1_Q1, B2_Q1 = -0.4551386041, 1.8591080725, 3.9170247730


@pytest.mark.parametrize("a, trace", [(A0_Q1, 2.0), (A1_Q1, -2.0), (B2_Q1, 2.0)])
def test_mathieu_monodromy_trace_on_its_characteristic_curves(a, trace):
    # nv.Hill: x'' + (delta + eps1 cos(Omega t)) x = 0, i.e. delta = a, eps1 = -2q, Omega = 2
    hill = nv.Hill(delta=a, eps1=-2.0, eps2=0.0, Omega=2.0)
    sol = nv.simulate_variational(hill, [1.0, 0.0], math.pi, rtol=1e-12, atol=1e-14)
    assert abs(np.trace(sol.fundamental_matrix) - trace) < 1e-7
    assert abs(np.linalg.det(sol.fundamental_matrix) - 1.0) < 1e-9      # Liouville, tr J = 0
    if a > 0:   # nv.Mathieu: x'' + (omega_n^2 + 2 eps f cos(Omega t)) x = 0, eps f = -q
        mat = nv.Mathieu(omega_n=math.sqrt(a), eps=1.0, f=-1.0, Omega=2.0)
        fl = nv.monodromy(mat, [1.0, 0.0])
        assert abs(np.trace(fl.monodromy) - trace) < 1e-7
    # the brief's six-digit value -0.455139 is on the curve to its rounding
    if a < 0:
        hill6 = hill.with_params(delta=-0.455139)
        tr6 = np.trace(nv.simulate_variational(hill6, [1.0, 0.0], math.pi).fundamental_matrix)
        assert abs(tr6 - 2.0) < 1e-5


def test_parameter_sensitivity_of_the_harmonic_oscillator():
    # x'' + k x = 0, x(0) = 1: x = cos(w t), dx/dk = -t sin(w t) / (2 w), w = sqrt(k)
    k, t = 2.5, 3.2
    lin = nv.LinearSDOF(k=k)
    sol = nv.simulate_variational(lin, [1.0, 0.0], t, dfdp=lambda t, x: np.array([0.0, -x[0]]),
                                  rtol=1e-12, atol=1e-14)
    w = math.sqrt(k)
    dx = -t * math.sin(w * t) / (2 * w)
    dv = -math.sin(w * t) / (2 * w) - t * math.cos(w * t) / 2
    np.testing.assert_allclose(sol.sensitivity, [dx, dv], atol=1e-9)


def test_variational_escape_is_reported_not_raised():
    blow = nv.System(lambda t, x, p: (x[0] * x[0],), ("x",))       # x = 1/(1 - t)
    sol = nv.simulate_variational(blow, [1.0], 2.0, max_amplitude=1e3)
    assert not sol.success and sol.status == "escaped" and "escaped" in sol.message
    assert np.all(np.isnan(sol.final_state)) and sol.fundamental_matrix is None
    with pytest.raises(ValueError, match="x0"):
        nv.simulate_variational(blow, [1.0, 2.0], 1.0)
    with pytest.raises(ValueError, match="t_span"):
        nv.simulate_variational(blow, [1.0], -1.0)
    with pytest.raises(ValueError, match="rtol"):
        nv.simulate_variational(blow, [0.1], 1.0, rtol=2.0)
    with pytest.raises(ValueError, match="dfdp"):
        nv.simulate_variational(blow, [0.1], 1.0, dfdp=3.0)


# ---------------------------------------------------------------------------------------
# the stroboscopic map is a map
# ---------------------------------------------------------------------------------------
def test_stroboscopic_map_is_a_callable_map_with_one_step_rule():
    # x'' + x = cos(W t) (undamped, W = 2): x = A cos t + B sin t + cos(W t)/(1 - W^2)
    W = 2.0
    sdof = nv.LinearSDOF(F=1.0, omega=W)        # forcing F sin(W t)
    P = nv.StroboscopicMap(sdof, steps_per_period=400)
    T = 2 * math.pi / W
    x0 = np.array([0.3, -0.2])
    # exact flow over one forcing period from t = 0: particular xp = sin(W t)/(1 - W^2)
    c = 1.0 / (1.0 - W * W)
    xp0, vp0 = 0.0, c * W
    xpT, vpT = c * math.sin(W * T), c * W * math.cos(W * T)
    A, B = x0[0] - xp0, x0[1] - vp0
    exact = [A * math.cos(T) + B * math.sin(T) + xpT, -A * math.sin(T) + B * math.cos(T) + vpT]
    np.testing.assert_allclose(P(x0), exact, atol=1e-9)
    np.testing.assert_allclose(P(np.column_stack([x0, x0]))[:, 1], exact, atol=1e-9)
    assert P.map_period == pytest.approx(T) and P.is_map
    assert nv.StroboscopicMap(sdof, period=3 * T).map_period == pytest.approx(3 * T)
    for bad in (2, 3.5, -1):
        with pytest.raises(ValueError, match="steps_per_period"):
            nv.StroboscopicMap(sdof, steps_per_period=bad)
    with pytest.raises(ValueError, match="period"):
        nv.StroboscopicMap(sdof, period=1.5 * T)
    assert not hasattr(nv, "stroboscopic_map")


# ---------------------------------------------------------------------------------------
# no private name read across modules
# ---------------------------------------------------------------------------------------
NVLIB = pathlib.Path(nv.__file__).parent
#: Package-internal modules named with an underscore: their names are meant to be shared
#: inside nvlib (input checks, compiled kernels, the perturbation package's symbols and
#: modal engine).
INTERNAL_MODULES = {"_validation", "_fast", "_symbols", "_modal", "_algebra"}
#: Attributes with a leading underscore that belong to other libraries' public API.
FOREIGN = {"_asdict", "_fields", "_replace", "_make", "_get_lines", "_t", "_repr_latex_"}
#: Reads not yet removed, in files owned by other branches at the time of writing (to be
#: replaced by the public accessor named beside each).
PENDING = set()                                 # every private read has a public accessor now


def _private_reads():
    found = []
    for path in sorted(NVLIB.rglob("*.py")):
        rel = path.relative_to(NVLIB).as_posix()
        pkg = path.parent != NVLIB
        text = path.read_text()
        # aliases of the internal modules, e.g. ``from . import _symbols as S``
        internal = set(INTERNAL_MODULES)
        internal |= {a for mod, a in re.findall(r"import\s+(_\w+)\s+as\s+(\w+)", text)
                     if mod in INTERNAL_MODULES}
        for lineno, line in enumerate(text.splitlines(), 1):
            code = line.split("#")[0]
            m = re.match(r"\s*from\s+(\.+)([\w.]*)\s+import\s+(.+)", code)
            if m:
                module = m.group(2).split(".")[-1]
                if module in INTERNAL_MODULES:
                    continue
                if pkg and m.group(1) == ".":
                    continue        # inside a sub-package (perturbation/): its own business
                names = [n.strip().split(" as ")[0].strip("() ") for n in m.group(3).split(",")]
                found += [(rel, lineno, n) for n in names
                          if n.startswith("_") and n not in INTERNAL_MODULES]
                continue
            for obj, attr in re.findall(r"\b([A-Za-z]\w*)\.(_[A-Za-z]\w*)", code):
                if obj in ("self", "cls", "np", "sp", "type") or attr in FOREIGN:
                    continue
                if obj in internal or attr[1:] in INTERNAL_MODULES or attr in INTERNAL_MODULES:
                    continue
                if attr.startswith("__"):
                    continue
                found += [(rel, lineno, f"{obj}.{attr}")]
    return found


def test_no_private_name_is_read_across_modules():
    bad = [(f, n, name) for f, n, name in _private_reads()
           if (pathlib.PurePath(f).name, name.split(".")[-1]) not in PENDING]
    assert not bad, bad


def test_public_accessors_replace_the_private_reads():
    duff = nv.Duffing()
    assert duff.jacobian_function() is type(duff).jacobian_rule
    assert nv.System(lambda t, x, p: x, ("x",)).jacobian_function() is None
    assert duff.param_spec("delta").low == 0.0
    with pytest.raises(ValueError, match="param"):
        duff.check_param("nope")


# ---------------------------------------------------------------------------------------
# the slow flow is a System: continue its equilibria in the detuning
# ---------------------------------------------------------------------------------------
def _duffing_primary_slow_flow():
    sp = pytest.importorskip("sympy")
    P = nv.perturbation
    osc = P.Oscillator.duffing(mu=sp.Symbol("mu", positive=True), f=sp.Symbol("f", positive=True))
    return P.multiple_scales(osc, resonance="primary").slow_flow


def test_slow_flow_system_keeps_validated_parameters():
    sf = _duffing_primary_slow_flow()
    s = sf.to_system(mu=0.05, f=0.2, alpha=1.0, omega0=1.0, eps=0.1, sigma=-0.5)
    assert s.period is None and s.states == ("a", "gamma")
    assert s.params == {"sigma": -0.5, "alpha": 1.0, "eps": 0.1, "f": 0.2, "mu": 0.05,
                        "omega0": 1.0}
    assert s.with_params(sigma=0.7).params["sigma"] == 0.7
    for bad in (dict(mu=-0.1), dict(eps=0.0), dict(omega0=-1.0), dict(sigma=float("nan"))):
        with pytest.raises(ValueError, match=next(iter(bad))):
            s.with_params(**bad)
    with pytest.raises(ValueError, match="nope"):
        s.with_params(nope=1.0)
    # the analytic Jacobian: a' = eps(-mu a + f sin(g)/(2 w0)), g' = eps(sigma - 3 alpha a^2/(8 w0)
    # + f cos(g)/(2 a w0)) at w0 = alpha = 1
    a, g, eps, mu, f = 0.3, 1.0, 0.1, 0.05, 0.2
    J = [[-eps * mu, eps * f * math.cos(g) / 2],
         [eps * (-0.75 * a - f * math.cos(g) / (2 * a * a)), -eps * f * math.sin(g) / (2 * a)]]
    np.testing.assert_allclose(s.jacobian(0.0, [a, g]), J, atol=1e-14)


def test_continuing_the_slow_flow_in_the_detuning_finds_both_folds():
    # fixed points: a^2 [(sigma - k a^2)^2 + mu^2] = F^2, k = 3 alpha/(8 w0), F = f/(2 w0).
    # d sigma/d a = 0 with u = sigma - k a^2: u^2 - 2 k a^2 u + mu^2 = 0 and a^2 (u^2 + mu^2)
    # = F^2, so u = F^2/(2 k a^4) and A = a^2 solves mu^2 A^4 - F^2 A^3 + F^4/(4 k^2) = 0.
    mu, f, alpha, w0 = 0.05, 0.2, 1.0, 1.0
    k, F = 3 * alpha / (8 * w0), f / (2 * w0)
    A = np.roots([mu**2, -F**2, 0.0, 0.0, F**4 / (4 * k * k)])
    A = np.sort(A[(np.abs(A.imag) < 1e-12) & (A.real > 0)].real)
    a_fold = np.sqrt(A)
    sigma_fold = k * A + F**2 / (2 * k * A**2)
    assert a_fold.size == 2

    sf = _duffing_primary_slow_flow()
    s = sf.to_system(mu=mu, f=f, alpha=alpha, omega0=w0, eps=0.1, sigma=-0.5)
    start = nv.find_fixed_point(s, [0.2, 0.0])
    br = nv.continue_equilibria(s, "sigma", start.x, (-0.5, 2.5), max_steps=2000)
    folds = sorted((p for p in br.special_points if p.kind == "fold"), key=lambda p: p.u[0])
    assert len(folds) == 2, br.special_points
    for p, a_exact, s_exact in zip(folds, a_fold, sigma_fold):
        assert abs(p.lam - s_exact) < 1e-8, (p.lam, s_exact)
        assert abs(p.u[0] - a_exact) < 1e-6, (p.u[0], a_exact)   # a is flat in sigma there
    # every point of the branch satisfies the frequency-response relation
    a_br, sig_br = br.u[0], br.lam
    resid = a_br**2 * ((sig_br - k * a_br**2) ** 2 + mu**2) - F**2
    assert np.max(np.abs(resid)) < 1e-9
