"""The result protocol (nvlib.results): every public result class of nvlib is an
nv.Result (success/status/message, short repr, plot returning artists, pickling); the
response-curve family: one protocol for the six members, the at-a-value queries checked
across methods on the Duffing primary resonance, the one-term folds against the
discriminant of the frequency-response relation, and ResultList."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402

import nvlib as nv  # noqa: E402
from nvlib.continuation import SpecialPoint  # noqa: E402
from nvlib.results import ResponseCurve, ResultList  # noqa: E402

# x'' + 2 eps mu x' + x + eps alpha x^3 = eps f cos(Omega t): Nayfeh's primary resonance
EPS, MU, ALPHA, F = 0.02, 0.2, 1.0, 1.2                  # peak a = f / (2 mu) = 3
DUFF = nv.Duffing(delta=2 * EPS * MU, alpha=1.0, beta=EPS * ALPHA, gamma=EPS * F, omega=0.96)
P_MMS = dict(eps=EPS, mu=MU, alpha=ALPHA, f=F, omega0=1.0)
KINDS = {"fold", "cyclic fold", "branch point", "hopf", "period doubling", "neimark-sacker",
         "jump"}


@pytest.fixture(scope="module")
def one_term():
    return nv.duffing_frequency_response(DUFF, Omega_range=(0.9, 1.2))


@pytest.fixture(scope="module")
def multi():
    return nv.harmonic_balance_response(DUFF, (0.96, 1.12), n_harmonics=5, ds=0.02, ds_max=0.05)


@pytest.fixture(scope="module")
def slow_flow():
    mu, f = sp.symbols("mu f", positive=True)
    osc = nv.perturbation.Oscillator.duffing(mu=mu, f=f)
    return nv.perturbation.multiple_scales(osc, order=1, resonance="primary").slow_flow


@pytest.fixture(scope="module")
def mms(slow_flow):
    return slow_flow.response_curve(n_points=1500, **P_MMS)


@pytest.fixture(scope="module")
def members(one_term, multi, slow_flow, mms):
    lin = nv.LinearSDOF(m=1.0, c=0.2, k=1.0, F=1.0, omega=0.5)
    branch = nv.continue_periodic_orbits(lin, "omega", [0.0, 0.0], (0.5, 1.5), ds=0.1)
    duff = nv.Duffing(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2)
    sweep = nv.frequency_sweep(duff, [1.2, 1.24, 1.28, 1.5], n_transient=40, n_record=3,
                               x0=[0.3, 1.8])
    steady = slow_flow.steady_states(np.linspace(0.98, 1.1, 61), **P_MMS)
    return {"FrequencyResponse": one_term, "HarmonicBalanceResponse": multi,
            "SlowFlowResponse": mms, "SteadyStateSweep": steady, "Sweep": sweep,
            "Branch": branch}


# ---------------------------------------------------------------------------------------
# one protocol
# ---------------------------------------------------------------------------------------
def test_every_member_answers_the_same_protocol(members):
    assert set(type(r).__name__ for r in members.values()) == set(members)
    for name, r in members.items():
        assert isinstance(r, ResponseCurve), name
        assert isinstance(r.param, str) and r.param
        n = r.n_points
        assert n >= 4 and np.shape(r.values) == np.shape(r.amplitude) == np.shape(r.stable) == (n,)
        assert np.asarray(r.stable).dtype == bool
        assert r.success is True and isinstance(r.status, str) and isinstance(r.message, str)
        assert len(repr(r)) < 400 and repr(r).startswith(name)
        assert isinstance(r.special_points, tuple)
        for spt in r.special_points:
            assert isinstance(spt, SpecialPoint) and spt.kind in KINDS
            assert math.isfinite(spt.value) and math.isfinite(spt.amplitude)
            assert spt.value == spt.lam
        value, amp = r.peak
        assert amp == pytest.approx(float(np.max(r.amplitude)))
        v = float(np.median(r.values))
        a, st, states = r.amplitudes_at(v), r.stable_at(v), r.state_at(v)
        assert a.ndim == 1 and a.size >= 1 and np.all(np.diff(a) >= 0)
        assert st.dtype == bool and st.shape == a.shape and len(states) == a.size
        assert r.amplitudes_at(max(np.max(r.values), 0) + 10.0).size == 0 or name == "SteadyStateSweep"
        with pytest.raises(ValueError, match="value"):
            r.amplitudes_at(float("nan"))
        fig, ax = plt.subplots()
        artists = r.plot(ax=ax)
        assert len(artists) >= 1
        plt.close(fig)


def test_the_states_are_the_full_solutions(members):
    fr, hb, rc = members["FrequencyResponse"], members["HarmonicBalanceResponse"], members["SlowFlowResponse"]
    W = 1.05
    for sol, a in zip(fr.state_at(W), fr.amplitudes_at(W)):
        assert isinstance(sol, nv.HarmonicBalanceSolution) and sol.n_harmonics == 1
        assert sol.amplitude(1) == pytest.approx(a, rel=1e-3)          # exact root vs polyline
    for sol in hb.state_at(W):
        assert isinstance(sol, nv.HarmonicBalanceSolution) and sol.success and sol.Omega == W
    for s in rc.state_at(W):
        assert isinstance(s, nv.perturbation.SteadyState)
    br = members["Branch"]
    (u,) = br.state_at(1.0)
    assert u.shape == (2,)
    sw = members["Sweep"]
    for x in sw.state_at(1.24):
        assert x.shape == (2,)


# ---------------------------------------------------------------------------------------
# the same answers from three methods on the Duffing primary resonance
# ---------------------------------------------------------------------------------------
def test_amplitudes_state_and_stability_agree_across_methods(one_term, multi, mms):
    """Inside the hysteresis band all three methods find three states, low and high stable,
    the middle one not.  One-term HB and first-order MMS differ by O(eps) relative (MMS
    writes Omega^2 - 1 = 2 eps sigma, off by eps sigma / 2); the multi-harmonic balance adds
    the third harmonic, eps alpha a^3 / 32 (Nayfeh & Mook 4.1), to the first-harmonic
    amplitude only at second order, so its first harmonic agrees with one-term HB to
    O(eps^2 a^4) relative."""
    lo, hi = one_term.fold_window()
    for W in (lo + 0.25 * (hi - lo), lo + 0.5 * (hi - lo), lo + 0.75 * (hi - lo)):
        sigma = (W - 1) / EPS
        a1, a2, a3 = one_term.amplitudes_at(W), mms.amplitudes_at(W), multi.amplitudes_at(W, y=1)
        assert a1.size == a2.size == a3.size == 3
        for st in (one_term.stable_at(W), mms.stable_at(W), multi.stable_at(W)):
            assert list(st) == [True, False, True]
        np.testing.assert_allclose(a2, a1, rtol=2 * EPS * (1 + abs(sigma)))
        np.testing.assert_allclose(a3, a1, rtol=EPS**2 * 3.0**4)
        for hb1, s_mms, hbH in zip(one_term.state_at(W), mms.state_at(W), multi.state_at(W)):
            u, v = hb1.coefficients[1:3]
            # x = a cos(Omega t - gamma) = a cos(gamma) cos + a sin(gamma) sin
            assert math.atan2(v, u) == pytest.approx(s_mms.phase, abs=2 * EPS * (1 + abs(sigma)))
            np.testing.assert_allclose(hbH.coefficients[1:3], [u, v], atol=EPS**2 * 3.0**5)


def test_fold_windows_agree_across_methods(one_term, multi, mms):
    """First-order MMS places a fold with a relative error in sigma of the order of the
    neglected nonlinear correction, eps alpha a^2 at the fold (second-order terms of the
    backbone, lecture 22); the third harmonic moves the balance folds by O(eps^2)."""
    w1, wH, wM = one_term.fold_window(), multi.fold_window(), mms.fold_window()
    np.testing.assert_allclose(wH, w1, atol=EPS**2)
    for spt, W_M in zip(one_term.special_points, wM):
        s1, sM = (spt.value - 1) / EPS, (W_M - 1) / EPS
        assert abs(sM / s1 - 1) < 2 * EPS * ALPHA * spt.amplitude**2
    assert one_term.near_folds([w1[0], 0.5 * (w1[0] + w1[1]), w1[1]], 1e-3).tolist() == \
        [True, False, True]


# ---------------------------------------------------------------------------------------
# one-term folds = zeros of the discriminant of the frequency-response relation
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("params", [dict(delta=0.1, alpha=1.0, beta=0.3, gamma=0.2),
                                    dict(delta=0.2, alpha=1.0, beta=1.0, gamma=1.0),
                                    dict(delta=0.05, alpha=1.0, beta=-0.05, gamma=0.08)])
def test_one_term_folds_are_the_roots_of_the_discriminant(params):
    """A [(Omega^2 - alpha - 3 beta A / 4)^2 + delta^2 Omega^2] = gamma^2 is quartic in Omega
    and cubic in A = a^2; two amplitudes merge (a fold) where its discriminant in A
    vanishes, a polynomial in X = Omega^2 whose positive roots with a positive double
    root A are the folds.  (A softening curve also has a detached high-amplitude part,
    above the one traced to the peak; its folds, with A above the peak, are not kept.)"""
    fr = nv.duffing_frequency_response(nv.Duffing(**params), n_points=2000)
    A, X = sp.symbols("A X")
    d, al, be, g = (sp.nsimplify(params[k]) for k in ("delta", "alpha", "beta", "gamma"))
    G = sp.expand(A * ((X - al - sp.Rational(3, 4) * be * A) ** 2 + d**2 * X) - g**2)
    disc = sp.Poly(sp.discriminant(G, A), X)
    folds = []
    for r in disc.nroots(n=30):
        r = complex(r)
        if abs(r.imag) < 1e-20 and r.real > 0:
            x = r.real
            GA = sp.lambdify(A, sp.diff(G, A).subs(X, x))
            roots = [complex(z) for z in sp.Poly(G.subs(X, sp.Float(x, 30)), A).nroots(n=30)]
            double = min(roots, key=lambda z: abs(GA(z)))          # the merging pair
            if abs(double.imag) < 1e-5 and 0 < double.real < fr.peak[1] ** 2:   # x to 1e-16: a pair split by 1e-8
                folds.append(math.sqrt(x))
    folds = sorted(folds)
    got = [spt.value for spt in fr.special_points]
    assert [spt.kind for spt in fr.special_points] == ["fold"] * len(folds) and len(folds) == 2
    np.testing.assert_allclose(got, folds, rtol=0, atol=1e-8)
    # the amplitude there is the double root: dG/dA = 0
    for spt in fr.special_points:
        val = sp.diff(G, A).subs({A: spt.amplitude**2, X: spt.value**2})
        assert abs(float(val)) < 1e-7
    # and the stability changes exactly there
    lo, hi = fr.fold_window()
    assert list(fr.stable_at(0.5 * (lo + hi))) == [True, False, True]


def test_linear_limit_has_no_folds():
    fr = nv.duffing_frequency_response(nv.Duffing(delta=0.2, alpha=1.0, beta=0.0, gamma=1.0))
    assert fr.special_points == () and fr.fold_window() is None
    (a,) = fr.amplitudes_at(0.8)
    assert a == pytest.approx(1 / math.hypot(1 - 0.64, 0.2 * 0.8), rel=1e-4)
    (sol,) = fr.state_at(0.8)
    assert sol.amplitude(1) == pytest.approx(1 / math.hypot(1 - 0.64, 0.2 * 0.8), rel=1e-12)


# ---------------------------------------------------------------------------------------
# Branch: layout, amplitudes of the orbits
# ---------------------------------------------------------------------------------------
def test_branch_layout_and_orbit_amplitudes_of_a_linear_oscillator(members):
    """m x'' + c x' + k x = F sin(omega t): X = F / sqrt((k - m omega^2)^2 + (c omega)^2);
    with_orbit_amplitudes samples 257 points per period (error <= 1 - cos(pi/256))."""
    br = members["Branch"]
    n = br.n_points
    assert br.u.shape == (2, n) and br.tangents.shape == (3, n) and br.eigenvalues.shape == (2, n)
    assert br.values is br.lam and br.param == "omega"
    amp = nv.LinearSDOF(m=1.0, c=0.2, k=1.0, F=1.0, omega=0.5)
    with_amp = br.with_orbit_amplitudes(amp)
    exact = 1 / np.sqrt((1 - br.lam**2) ** 2 + (0.2 * br.lam) ** 2)
    np.testing.assert_allclose(with_amp.amplitude, exact, rtol=1e-4)
    (a,) = with_amp.amplitudes_at(1.0)
    assert a == pytest.approx(5.0, rel=2e-3)
    assert with_amp.peak[1] == pytest.approx(exact.max(), rel=1e-4)


def test_sweep_jumps_and_steady_state_sweep_folds(members, mms):
    sw = members["Sweep"]
    (jump,) = sw.special_points
    assert jump.kind == "jump" and jump.value == pytest.approx(1.26) and not jump.refined
    assert sw.amplitude[jump.index] > 2 * sw.amplitude[jump.index + 1]
    assert sw.states.shape == (2, sw.values.size) and sw.stable.all()
    steady = members["SteadyStateSweep"]
    folds = steady.special("fold")
    assert len(folds) == 2
    dW = steady.Omega[1] - steady.Omega[0]
    np.testing.assert_allclose([f.value for f in folds], mms.fold_window(), atol=dW)


# ---------------------------------------------------------------------------------------
# a list of results draws itself
# ---------------------------------------------------------------------------------------
def test_result_list_plots_every_member_with_one_legend(one_term, multi, mms):
    curves = ResultList([one_term, multi, mms])
    assert len(curves) == 3 and "FrequencyResponse" in repr(curves)
    fig, ax = plt.subplots()
    artists = curves.plot(ax=ax)
    legend = ax.get_legend()
    assert legend is not None and artists[-1] is legend
    labels = [t.get_text() for t in legend.get_texts()]
    assert "harmonic balance" in labels and "harmonic balance, H = 5" in labels
    assert mms.label in labels and "backbone" in labels
    styles = {ln.get_linestyle() for ln in ax.get_lines()}
    assert {"-", "--"} <= styles                          # stable solid, unstable dashed
    plt.close(fig)
    assert nv.ResultList is ResultList and nv.ResponseCurve is ResponseCurve


# ---------------------------------------------------------------------------------------
# every result is a Result (issue 9, item 2)
# ---------------------------------------------------------------------------------------
# Public dataclasses of nvlib that are not results, each with the reason.
NOT_RESULTS = {
    "nvlib.systems.Param": "a parameter declaration of a System",
    "nvlib.mechanics.EquationsOfMotion": "equations that build a System (to_system)",
    "nvlib.mechanics.FieldEquations": "symbolic field equations, the input of a Galerkin model",
    "nvlib.mechanics.Linearization": "symbolic linear equations M, C, K (unpacks as a tuple)",
    "nvlib.galerkin.ReducedModel": "modal equations that build a System (to_system)",
    "nvlib.perturbation.slow_flow.SlowFlow": "modulation equations that build a System "
                                             "(to_system); the results hold one",
    "nvlib.perturbation.oscillator.Oscillator": "the problem statement of a perturbation method",
    "nvlib.perturbation.oscillator.Forcing": "a term of an Oscillator",
    "nvlib.continuation.SpecialPoint": "a small record held by the response curves",
    "nvlib.bifurcation.EigenvalueCrossing": "a small record held by EigenvaluePath",
    "nvlib.bifurcation.CuspPoint": "a small record held by FoldCurve",
    "nvlib.bifurcation.ClosedFormBranch": "a branch of a normal form's closed-form diagram, "
                                          "held by BifurcationDiagram",
    "nvlib.attractors.Attractor": "a small record held by AttractorClassification/ForcedBasin",
    "nvlib.cellmap.PeriodicGroup": "a small record held by CellMapping",
    "nvlib.spectra.HarmonicComponent": "a small record held by HarmonicContent",
    "nvlib.conservative.Equilibrium": "a small record (position, potential, kind)",
    "nvlib.linear.SteadyState": "a small closed-form record (amplitude, phase)",
    "nvlib.perturbation.slow_flow.SteadyState": "a small record of a slow-flow equilibrium",
    "nvlib.stability.Definiteness": "a small record (kind and the minors of a quadratic form)",
    "nvlib.parametric.SandwichBeam": "a structure (parameters and Galerkin matrices) that builds a System",
}


def _nvlib_classes():
    import importlib
    import inspect
    import pkgutil
    seen = {}
    for info in pkgutil.walk_packages(nv.__path__, "nvlib."):
        mod = importlib.import_module(info.name)
        for name, obj in vars(mod).items():
            if inspect.isclass(obj) and obj.__module__ == mod.__name__ and not name.startswith("_"):
                seen[f"{obj.__module__}.{name}"] = obj
    return seen


def test_every_public_result_class_is_a_result():
    import dataclasses
    classes = _nvlib_classes()
    assert set(NOT_RESULTS) <= set(classes), set(NOT_RESULTS) - set(classes)   # no stale entry
    results = {}
    for qual, cls in classes.items():
        if not dataclasses.is_dataclass(cls) or qual in NOT_RESULTS:
            continue
        assert issubclass(cls, nv.Result), f"{qual} is a public dataclass but not an nv.Result"
        results[qual] = cls
    for qual in NOT_RESULTS:
        assert not issubclass(classes[qual], nv.Result), qual
    # the ones the issue names are among them (the enumeration did not silently miss a module)
    names = {q.rsplit(".", 1)[1] for q in results}
    assert {"Trajectory", "Oscillation", "EnsembleResult", "MapOrbit", "VariationalSolution",
            "FloquetResult", "PeriodicOrbit", "LyapunovSpectrum", "LargestLyapunov",
            "OrbitDiagram", "Spectrum", "HarmonicContent", "Basin", "ForcedBasin",
            "AttractorClassification", "CellMapping", "FixedPoint", "SuperpositionTest",
            "ModalAnalysis", "ModalResponse", "BeamModes", "GalerkinModes", "RootResult",
            "OrderStudy", "RouthHurwitz", "LyapunovTest", "TraceDeterminantPath",
            "BifurcationDiagram", "EigenvaluePath", "FoldCurve", "LindstedtPoincare",
            "ModifiedLindstedtPoincare", "MultipleScales", "Averaging", "NormalForm",
            "HopfNormalForm", "StraightforwardExpansion", "IntrinsicHarmonicBalance",
            "HarmonicBalanceSolution", "ModelComparison"} <= names
    for qual, cls in results.items():                  # a figure, or a reason for none
        assert cls.plot is not nv.Result.plot or cls._no_plot_hint, qual
    # the mixin adds no fields and keeps the dataclass's own repr/outcome where it has them
    for qual, cls in results.items():
        assert "success" not in vars(nv.Result) and "status" not in vars(nv.Result)
        assert cls.__repr__ is not object.__repr__, qual


@pytest.fixture(scope="module")
def sample_results():
    duff = nv.Duffing(delta=0.2, alpha=-1.0, beta=1.0)
    forced = nv.Duffing(delta=0.3, alpha=1.0, beta=1.0, gamma=0.5, omega=1.2)
    return {
        "Trajectory": nv.simulate(duff, [1.0, 0.0], 10.0),
        "PeriodicOrbit": nv.shoot(forced, [1.0, 0.0]),
        "LyapunovSpectrum": nv.lyapunov_spectrum(nv.Lorenz(), [1.0, 1.0, 1.0], 20.0, dt=0.01),
        "Basin": nv.basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1, 0], [1, 0]], n=8,
                                        t_span=60.0),
        "EnsembleResult": nv.integrate_ensemble(duff, np.array([[0.5, 1.0], [0.0, 0.0]]),
                                                (0.0, 2.0), 0.05),
        "MapOrbit": nv.HenonMap().iterate([0.1, 0.1], 20),
        "FixedPoint": nv.find_fixed_point(duff, [0.9, 0.1]),
    }


def test_results_answer_one_protocol(sample_results):
    from matplotlib.artist import Artist
    for name, r in sample_results.items():
        assert type(r).__name__ == name and isinstance(r, nv.Result)
        assert r.success is True, (name, r.message)
        assert isinstance(r.status, str) and r.status and isinstance(r.message, str), name
        text = repr(r)
        assert text.startswith(name) and len(text) < 200 and "\n" not in text, text
        fig, ax = plt.subplots()
        artists = r.plot(ax=ax)
        assert isinstance(artists, (list, tuple)) and artists, name
        assert all(isinstance(a, Artist) for a in artists), (name, artists)
        assert all(a.axes is ax for a in artists if hasattr(a, "axes")), name
        plt.close(fig)


def test_results_pickle_and_replace(sample_results):
    """Results travel through concurrent.futures executors: pickling keeps fields and the
    outcome; dataclasses.replace keeps the type."""
    import dataclasses
    import pickle
    for name, r in sample_results.items():
        back = pickle.loads(pickle.dumps(r))
        assert type(back) is type(r) and repr(back) == repr(r), name
        assert (back.success, back.status, back.message) == (r.success, r.status, r.message)
        for f in dataclasses.fields(r):
            a, b = getattr(r, f.name), getattr(back, f.name)
            if isinstance(a, np.ndarray):
                np.testing.assert_array_equal(a, b, err_msg=f"{name}.{f.name}")
        first = dataclasses.fields(r)[0].name
        copy = dataclasses.replace(r, **{first: getattr(r, first)})
        assert type(copy) is type(r) and repr(copy) == repr(r), name


def test_outcome_defaults_and_failures():
    import dataclasses
    # a result that cannot fail gets the defaults; its own fields always win
    modal = nv.modal_analysis(np.eye(2), [[2, -1], [-1, 2]])
    assert (modal.success, modal.status, modal.message) == (True, "completed", "")
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        modal.nonsense
    assert not hasattr(modal, "param")                 # "param" defaults only on curves
    # an escaping ensemble says so in all three
    blow = nv.System(lambda t, x, p: x ** 2, ("x",))
    ens = nv.integrate_ensemble(blow, np.array([[0.1, 5.0]]), (0.0, 2.0), 0.01,
                                max_amplitude=1e3)
    assert (ens.success, ens.status) == (False, "escaped") and "1 of 2" in ens.message
    # a field named like a default is a field
    traj = nv.simulate(nv.Duffing(), [1.0, 0.0], 1.0)
    assert dataclasses.replace(traj, status="escaped", success=False).status == "escaped"


def test_a_result_without_a_figure_says_what_to_draw():
    sol = nv.simulate_variational(nv.LinearSDOF(), [1.0, 0.0], 1.0)
    assert sol.success and sol.status == "completed"
    with pytest.raises(NotImplementedError, match="VariationalSolution has no natural figure"):
        sol.plot()
