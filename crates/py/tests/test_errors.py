"""Bad input from Python: typed exceptions that name the item, never a crash.
The hypothesis test throws random shapes, names and values at every entry
point and accepts only the documented exception types."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sinew


@pytest.fixture(scope="module")
def model(reference_model):
    return reference_model


def test_x0_shape_names_states(model):
    with pytest.raises(ValueError, match=r"x0 has 7 entries, the model has 10 states "
                                         r"\(q1, q2, q3, \.\.\., a_biceps, a_triceps\)"):
        model.simulate((0, 1), x0=np.zeros(7))
    with pytest.raises(ValueError, match=r"x0 has shape \(2, 5\)"):
        model.simulate((0, 1), x0=np.zeros((2, 5)))


def test_non_finite_values_named(model):
    x = model.consistent_state()
    x[8] = math.nan
    with pytest.raises(ValueError, match=r"x0\[8\] \(a_biceps\) = nan is not finite"):
        model.simulate((0, 1), x0=x)
    with pytest.raises(ValueError, match=r"parameters\['k'\] = inf is not finite"):
        model.simulate((0, 1), parameters={"k": math.inf})
    with pytest.raises(ValueError, match=r"values\[1\]\[0\] = nan is not finite"):
        sinew.PiecewiseConstant([0.5], [[0, 0], [math.nan, 0]])
    with pytest.raises(ValueError, match="t_span"):
        model.simulate((0, math.inf))


def test_unknown_names_suggest_nearest(model):
    with pytest.raises(KeyError, match=r"unknown parameter 'lAA'; did you mean 'lA'\?"):
        model.simulate((0, 1), parameters={"lAA": 0.2})
    with pytest.raises(KeyError, match=r"unknown input 'e_bicep'; did you mean 'e_biceps'\?"):
        model.simulate((0, 1), inputs={"e_bicep": 0.2})
    x0 = model.consistent_state()
    sol = model.simulate((0, 0.1), x0=x0)
    with pytest.raises(KeyError, match=r"did you mean 'F_T_biceps'"):
        sol["F_T_bicep"]


def test_methods_and_tolerances(model):
    with pytest.raises(ValueError, match="LSODA.*BDF"):
        model.simulate((0, 1), method="LSODA")
    with pytest.raises(ValueError, match="unknown method 'rk23'"):
        model.simulate((0, 1), method="rk23")
    with pytest.raises(ValueError, match="tolerances must be positive"):
        model.simulate((0, 1), rtol=-1)
    with pytest.warns(UserWarning, match="raised to"):
        model.simulate((0, 0.01), x0=model.consistent_state(), rtol=1e-300)


def test_t_eval_checks(model):
    with pytest.raises(ValueError, match=r"t_eval\[1\] = 5.0 is outside t_span"):
        model.simulate((0, 1), t_eval=[0.5, 5.0])
    with pytest.raises(ValueError, match="sorted"):
        model.simulate((0, 1), t_eval=[0.5, 0.2])
    with pytest.raises(ValueError, match="1-D"):
        model.simulate((0, 1), t_eval=[[0.5]])


def test_inputs_shape(model):
    with pytest.raises(ValueError, match=r"inputs.values\[0\] has 3 entries, the model has 2 "
                                         r"inputs \(e_biceps, e_triceps\)"):
        model.simulate((0, 1), inputs=[0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="2 breaks need 3 rows"):
        sinew.PiecewiseConstant([0.5, 1.0], [[0, 0]])
    with pytest.raises(ValueError, match="strictly increasing"):
        sinew.PiecewiseConstant([1.0, 0.5], [[0, 0]] * 3)


def test_rhs_function_shape(model):
    f = model.rhs_function()
    with pytest.raises(ValueError, match="y has 3 entries, expected 10"):
        f(0.0, np.zeros(3))
    with pytest.raises(ValueError, match="y has 3 entries, expected 10"):
        model.jacobian_function()(0.0, np.zeros(3))


def test_load_errors(tmp_path):
    with pytest.raises(OSError):
        sinew.load(tmp_path / "missing.json")
    p = tmp_path / "bad.json"
    p.write_text('{"format": "sympy-ode/1", "name": "x"')
    with pytest.raises(ValueError, match="line 1"):
        sinew.load(p)


def test_unpickle_bad_recipe():
    from sinew._model import _rebuild
    with pytest.raises(ValueError, match="unknown model recipe"):
        _rebuild("nonsense")
    with pytest.raises(ValueError, match="format"):
        _rebuild("json", "{}")


NAMES = st.sampled_from(["k", "c", "lA", "q1", "nope", "", "e_biceps", "F_T_biceps", "é"])
FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5),
                   st.just("x"), st.none())
ARRAYS = st.one_of(
    st.none(),
    st.lists(FLOATS, max_size=12),
    st.integers(0, 12).map(np.zeros),
    st.tuples(st.integers(0, 3), st.integers(0, 11)).map(lambda s: np.zeros(s)),
)
ALLOWED = (ValueError, KeyError, TypeError, sinew.SinewError)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(t_span=st.one_of(st.tuples(FLOATS, FLOATS), st.lists(st.floats(), max_size=3)),
       x0=ARRAYS, t_eval=ARRAYS,
       parameters=st.one_of(st.none(), st.dictionaries(NAMES, FLOATS, max_size=3)),
       inputs=st.one_of(st.none(), ARRAYS, st.dictionaries(NAMES, FLOATS, max_size=2)),
       method=st.sampled_from(["dopri5", "RK45", "Radau", "bdf", "LSODA", "euler", 3]),
       rtol=FLOATS)
def test_hypothesis_simulate(model, t_span, x0, t_eval, parameters, inputs, method, rtol):
    try:
        model.simulate(t_span, x0=x0, t_eval=t_eval, parameters=parameters, inputs=inputs,
                       method=method, rtol=rtol if rtol is not None else 1e-6, max_steps=200)
    except ALLOWED:
        pass


@settings(max_examples=150, deadline=None)
@given(x=ARRAYS, parameters=st.one_of(st.none(), st.dictionaries(NAMES, FLOATS, max_size=3)),
       inputs=st.one_of(st.none(), ARRAYS), t=FLOATS, y=ARRAYS)
def test_hypothesis_functions(model, x, parameters, inputs, t, y):
    for call in (lambda: model.consistent_state(x, parameters),
                 lambda: model.rhs_function(parameters, inputs)(t, y),
                 lambda: model.jacobian_function(parameters, inputs)(t, y)):
        try:
            out = call()
        except ALLOWED:
            continue
        assert isinstance(out, np.ndarray)


@settings(max_examples=60, deadline=None)
@given(breaks=st.lists(FLOATS, max_size=4), values=st.one_of(ARRAYS, st.lists(ARRAYS, max_size=4)))
def test_hypothesis_schedule(breaks, values):
    try:
        sinew.PiecewiseConstant(breaks, values)
    except ALLOWED:
        pass
