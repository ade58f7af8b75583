"""System and Model: validation, immutability, variants, Jacobians."""
import math

import numpy as np
import pytest

import nvlib as nv


def oscillator_rule(t, x, p):
    q, v = x
    return np.array([v, -p.k * q])


def test_generic_system_evaluates_and_varies():
    sys = nv.System(oscillator_rule, ("q", "v"), {"k": 4.0}, name="osc")
    np.testing.assert_allclose(sys.rhs(0.0, [1.0, 0.0]), [0.0, -4.0])
    stiffer = sys.with_params(k=9.0)
    assert stiffer.params == {"k": 9.0} and sys.params == {"k": 4.0}
    assert stiffer.name == "osc" and stiffer.states == ("q", "v")
    assert repr(sys) == "osc(k=4)"


def test_system_is_immutable():
    sys = nv.LinearSDOF(m=1.0, k=4.0)
    with pytest.raises(AttributeError, match="immutable"):
        sys.states = ("a", "b")
    params = sys.params
    params["m"] = -1.0
    assert sys.params["m"] == 1.0


def test_numerical_jacobian_matches_analytic():
    duff = nv.Duffing(delta=0.3, alpha=-1.0, beta=2.0)
    x = np.array([0.7, -0.2])
    analytic = duff.jacobian(0.0, x)
    numeric = nv.numerical_jacobian(duff.rule, 0.0, x, duff.p)
    np.testing.assert_allclose(analytic, [[0, 1], [1 - 6 * 0.49, -0.3]], rtol=1e-14)
    np.testing.assert_allclose(numeric, analytic, rtol=1e-8, atol=1e-9)


def test_generic_system_uses_numerical_jacobian():
    sys = nv.System(oscillator_rule, ("q", "v"), {"k": 4.0})
    assert not sys.has_jacobian
    np.testing.assert_allclose(sys.jacobian(0.0, [0.3, 0.1]), [[0, 1], [-4, 0]], atol=1e-9)


@pytest.mark.parametrize("kwargs, name", [
    ({"m": -1.0}, "m"), ({"m": 0.0}, "m"), ({"k": 0.0}, "k"), ({"c": -0.1}, "c"),
    ({"m": float("nan")}, "m"), ({"F": float("inf")}, "F"), ({"omega": -1.0}, "omega"),
    ({"m": "heavy"}, "m"),
])
def test_model_rejects_nonphysical_parameters(kwargs, name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        nv.LinearSDOF(**kwargs)


def test_error_message_names_allowed_range():
    with pytest.raises(ValueError, match=r"\(0, inf\)"):
        nv.LinearSDOF(m=-2.0)


def test_unknown_parameter_raises():
    with pytest.raises(ValueError, match="Unknown parameter"):
        nv.LinearSDOF(mass=1.0)
    with pytest.raises(ValueError, match="Unknown parameter"):
        nv.LinearSDOF().with_params(zeta=0.1)


def test_with_params_validates():
    with pytest.raises(ValueError, match="`m`"):
        nv.LinearSDOF().with_params(m=-1.0)


def test_state_vector_of_wrong_length_is_rejected():
    with pytest.raises(ValueError, match="2 components"):
        nv.LinearSDOF().check_state([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="finite"):
        nv.LinearSDOF().check_state([1.0, np.nan])


def test_bad_system_definitions():
    with pytest.raises(ValueError, match="rule"):
        nv.System(42, ("x",))
    with pytest.raises(ValueError, match="states"):
        nv.System(oscillator_rule, ())
    with pytest.raises(ValueError, match="unique"):
        nv.System(oscillator_rule, ("x", "x"))
    with pytest.raises(ValueError, match="`k`"):
        nv.System(oscillator_rule, ("q", "v"), {"k": math.nan})


def test_state_index():
    sys = nv.TunedAbsorber()
    assert sys.state_index("x2") == 2 and sys.state_index(-1) == 3
    with pytest.raises(ValueError, match="Unknown state"):
        sys.state_index("y")


def test_describe_lists_parameters_with_units():
    text = nv.LinearSDOF.describe()
    assert "kg" in text and "N/m" in text and "omega" in text


def test_models_pickle_for_process_pools():
    import pickle
    duff = nv.Duffing(delta=0.2, gamma=0.3)
    clone = pickle.loads(pickle.dumps(duff))
    assert clone.params == duff.params and clone.p.delta == 0.2
    np.testing.assert_allclose(clone.rhs(0.5, [0.1, 0.2]), duff.rhs(0.5, [0.1, 0.2]))
    variant = duff.with_params(gamma=0.1)
    assert variant.p.gamma == 0.1 and duff.p.gamma == 0.3


def test_basin_on_a_process_pool():
    from concurrent.futures import ProcessPoolExecutor
    duff = nv.Duffing(delta=0.25, alpha=-1.0, beta=1.0)
    with ProcessPoolExecutor(2) as pool:
        basin = nv.basin_of_attraction(duff, (-2, 2), (-2, 2), [[-1, 0], [1, 0]], n=10,
                                       t_span=30.0, executor=pool, n_chunks=2)
    assert basin.unresolved_fraction == 0.0


def test_period_may_follow_the_parameters():
    def rule(t, x, p):
        q, v = x
        return (v, -p.k * q + np.cos(p.omega * t))

    sys = nv.System(rule, ("q", "v"), {"k": 4.0, "omega": 2.0},
                    period=lambda p: 2 * np.pi / p.omega)
    assert sys.period == pytest.approx(np.pi)
    assert sys.with_params(omega=0.5).period == pytest.approx(4 * np.pi)
    with pytest.raises(ValueError, match="forcing period"):
        sys.with_params(omega=0.0)
    with pytest.raises(ValueError, match="forcing period"):
        nv.System(rule, ("q", "v"), {"k": 4.0, "omega": -1.0}, period=lambda p: 2 * np.pi / p.omega)
