"""One argument vocabulary across nvlib (CONTRIBUTING.md, "The argument vocabulary").

Reads the signature of every public function, class constructor and public method reachable
from ``import nvlib as nv`` (and its lazily loaded ``perturbation``, ``mechanics``,
``numerics`` and ``widgets`` modules) and checks the names and order that the table fixes.
"""
import importlib
import inspect

import pytest

import nvlib as nv

#: Names replaced by the vocabulary, with the name to use instead.
RETIRED = {
    "t_final": "t_span", "t_end": "t_span", "T_final": "t_span", "skip": "t_transient",
    "x_guess": "x0", "x0_guess": "x0", "u0": "x0", "initial_state": "x0",
    "parameter": "param", "parameter_name": "param",
    "points_per_period": "steps_per_period", "samples_per_period": "steps_per_period",
    "n_steps_per_period": "steps_per_period",
}

MODULES = ["nvlib", "nvlib.numerics", "nvlib.perturbation", "nvlib.mechanics", "nvlib.widgets",
           "nvlib.plotting"]


def _public_callables():
    seen, out = set(), []
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in dir(mod):
            if name.startswith("_"):
                continue
            obj = getattr(mod, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if not getattr(obj, "__module__", "").startswith("nvlib"):
                continue
            if id(obj) in seen:
                continue
            seen.add(id(obj))
            out.append((f"{modname}.{name}", obj))
            if inspect.isclass(obj):
                for mname, meth in vars(obj).items():
                    if mname.startswith("_") or not inspect.isfunction(meth):
                        continue
                    out.append((f"{modname}.{name}.{mname}", meth))
    return out


CALLABLES = _public_callables()


def _parameters(obj):
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [p for p in sig.parameters.values()
            if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def test_the_walk_finds_the_library():
    names = {n for n, _ in CALLABLES}
    for expected in ("nvlib.simulate", "nvlib.shoot", "nvlib.continuation",
                     "nvlib.lyapunov_spectrum", "nvlib.perturbation.normal_form_hopf"):
        assert expected in names
    assert len(CALLABLES) > 300


@pytest.mark.parametrize("name, obj", CALLABLES, ids=[n for n, _ in CALLABLES])
def test_no_retired_argument_names(name, obj):
    bad = [(p.name, RETIRED[p.name]) for p in _parameters(obj) if p.name in RETIRED]
    assert not bad, f"{name}: rename " + ", ".join(f"`{a}` -> `{b}`" for a, b in bad)


@pytest.mark.parametrize("name, obj", CALLABLES, ids=[n for n, _ in CALLABLES])
def test_state_before_time_span(name, obj):
    """``(system, x0, t_span)``: the initial state comes before the time span."""
    names = [p.name for p in _parameters(obj)]
    if "x0" in names and "t_span" in names:
        assert names.index("x0") < names.index("t_span"), f"{name}{tuple(names)}"
    if "system" in names and inspect.isfunction(obj) and ".widgets." not in name \
            and obj.__qualname__ == obj.__name__:         # functions, not methods or explorers
        first = [n for n in names if n not in ("self", "cls")][0]
        assert first == "system", f"{name}: `system` must be the first argument"


def test_simulate_signature_reads_system_x0_t_span():
    names = [p.name for p in _parameters(nv.simulate)][:3]
    assert names == ["system", "x0", "t_span"]
    for f in (nv.integrate_ensemble, nv.lyapunov_spectrum, nv.measure_oscillation,
              nv.numerics.fixed_step, nv.numerics.global_error):
        assert [p.name for p in _parameters(f)][:3] == ["system", "x0", "t_span"], f


def test_two_frequency_sweeps_have_distinct_names():
    """A simulated sweep is ``nv.frequency_sweep``; the slow flow's roots at fixed
    frequencies are ``SlowFlow.steady_states``."""
    from nvlib.perturbation import SlowFlow
    assert hasattr(SlowFlow, "steady_states") and not hasattr(SlowFlow, "frequency_sweep")
