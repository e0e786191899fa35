"""`sinew.load`, `sinew.models.arm_lever`, names, `consistent_state`,
`simulate`, `rhs_function`, `jacobian_function` and pickling, checked against
the Rust CLI (bit for bit: the same kernels and integrator run) and against
the SymPy reference values of tests/data/arm_lever_checks.json."""
import pathlib
import json
import pickle
import threading

import numpy as np
import pytest

import sinew
# The repository's reference data (tests/data), as conftest.py finds it.
DATA = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data"


def scenario(checks, name):
    return next(s for s in checks["scenarios"] if s["name"] == name)


def pulse():
    return sinew.PiecewiseConstant(breaks=[0.5, 1.5], values=[[0, 0], [0.8, 0], [0, 0]])


def test_names_and_defaults(reference_model):
    doc = json.loads((DATA / "arm_lever.json").read_text())
    m = reference_model
    assert m.state_names == ["q1", "q2", "q3", "q4", "u1", "u2", "u3", "u4", "a_biceps",
                             "a_triceps"]
    assert m.input_names == ["e_biceps", "e_triceps"]
    assert len(m.parameter_names) == 19 and m.parameter_names[3] == "lA"
    assert m.output_names == list(doc["outputs"])
    assert list(m.parameter_values.values()) == doc["parameter_values"]
    # a copy: changing it changes nothing
    pv = m.parameter_values
    pv["lA"] = 99.0
    assert m.parameter_values["lA"] == doc["parameter_values"][3]
    native = sinew.models.arm_lever()
    assert native.state_names == m.state_names
    assert native.parameter_names == m.parameter_names
    assert native.parameter_values == m.parameter_values


def test_consistent_state_matches_cli(reference_model, cli):
    x = reference_model.consistent_state()
    rust = json.loads(cli("init", DATA / "arm_lever.json"))
    # `sinew init` runs the same damped Newton on the symbolic interpreter, the package on the
    # compiled constraint kernels: both stop below a 1e-13 residual, so the roots agree to ~1e-13
    assert np.max(np.abs(x - np.array(rust["initial_state"]))) < 1e-12
    # the holonomic constraints hold (the tutorial's fsolve reaches 1e-12): the state the
    # SymPy reference starts from, within its fsolve tolerance
    assert np.max(np.abs(x[:4] - np.array(scenario(json.loads(
        (DATA / "arm_lever_checks.json").read_text()), "rest")["initial_state"][:4]))) < 1e-10


def run_cli(cli, tmp_path, model, sc, method="dopri5", rtol=1e-6, atol=1e-8):
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(sc))
    out = tmp_path / "out.json"
    cli("simulate", model, "--scenario", path, "--method", method, "--rtol", rtol,
        "--atol", atol, "--out", out)
    return json.loads(out.read_text())


@pytest.mark.parametrize("method", ["dopri5", "radau5", "bdf"])
def test_simulate_bit_identical_to_cli(reference_model, checks, cli, tmp_path, method):
    sc = scenario(checks, "biceps_pulse")
    run = {k: sc[k] for k in ("t_span", "t_eval", "initial_state", "parameter_values",
                              "input_schedule")}
    rust = run_cli(cli, tmp_path, DATA / "arm_lever.json", run, method=method)
    m = reference_model
    k = dict(zip(m.parameter_names, sc["parameter_values"]))
    sol = m.simulate(t_span=sc["t_span"], x0=sc["initial_state"], t_eval=sc["t_eval"],
                     parameters=k, inputs=pulse(), method=method)
    assert sol.success and sol.status == 0
    assert sol.t.tolist() == rust["t"]
    assert sol.y.shape == (10, 301)
    assert sol.y.T.tolist() == rust["x"]
    for name, col in rust["outputs"].items():
        assert sol.outputs[name].tolist() == col
    assert (sol.nfev, sol.njev, sol.nlu) == (rust["stats"]["nfev"], rust["stats"]["njev"],
                                             rust["stats"]["nlu"])


@pytest.mark.parametrize("name", ["rest", "biceps_pulse"])
def test_reference_trajectories(reference_model, checks, name):
    # At rtol 1e-10 the integration error is far below 1e-7; the reference itself (DOP853 at
    # 1e-12) agrees with SciPy's Radau and DOP853 at 1e-13 to 2e-11.
    sc = scenario(checks, name)
    sched = sc["input_schedule"]
    sol = reference_model.simulate(
        t_span=sc["t_span"], x0=sc["initial_state"], t_eval=sc["t_eval"],
        inputs=sinew.PiecewiseConstant(sched["breaks"], sched["values"]),
        method="DOP853", rtol=1e-10, atol=1e-12)
    err = np.max(np.abs(sol.y.T - np.array(sc["x"])))
    assert err < 1e-7, err


def test_parameters_by_name_and_inputs_forms(reference_model):
    m = reference_model
    x0 = m.consistent_state()
    a = m.simulate((0, 1), x0=x0, t_eval=[0.0, 1.0], parameters={"k": 5.0, "c": 0.5})
    b = m.simulate((0, 1), x0=x0, t_eval=[0.0, 1.0])
    assert a.y.tolist() == b.y.tolist()  # the defaults are 5.0 and 0.5
    c = m.simulate((0, 1), x0=x0, t_eval=[0.0, 1.0], parameters={"k": 50.0})
    assert c.y[0, -1] != b.y[0, -1]
    # a constant vector, a dict by name and a one-segment schedule are the same inputs
    r1 = m.simulate((0, 1), x0=x0, inputs=[0.3, 0.1])
    r2 = m.simulate((0, 1), x0=x0, inputs={"e_biceps": 0.3, "e_triceps": 0.1})
    r3 = m.simulate((0, 1), x0=x0, inputs=sinew.PiecewiseConstant([], [[0.3, 0.1]]))
    assert r1.y.tolist() == r2.y.tolist() == r3.y.tolist()
    assert r1["a_biceps"][-1] > 0.1
    # SciPy's names select the same integrators
    assert m.simulate((0, 1), x0=x0, method="RK45").y.tolist() == b_every(m, x0, "dopri5")


def b_every(m, x0, method):
    return m.simulate((0, 1), x0=x0, method=method).y.tolist()


def test_integration_error_carries_partial_solution(reference_model):
    m = reference_model
    with pytest.raises(sinew.IntegrationError) as info:
        m.simulate((0, 3), x0=m.consistent_state(), inputs=pulse(), max_steps=20)
    sol = info.value.sol
    assert isinstance(info.value, sinew.SinewError)
    assert not sol.success and sol.status == -1
    assert sol.message == str(info.value) and "last accepted t" in sol.message
    assert 1 < sol.t.size <= 21 and sol.t[-1] < 3.0
    assert sol.y.shape == (10, sol.t.size)
    assert sol.outputs["F_T_biceps"].shape == sol.t.shape
    # what was computed is the start of the full run (same steps)
    full = m.simulate((0, 3), x0=m.consistent_state(), inputs=pulse())
    assert sol.t.tolist() == full.t[:sol.t.size].tolist()


def test_rhs_function_matches_reference_points(reference_model, checks):
    m = reference_model
    for pt in checks["points"]:
        f = m.rhs_function(inputs=pt["r"])
        got = f(pt["t"], np.array(pt["x"]))
        want = np.array(pt["xdot"])
        # xdot is M^-1 F: the reference is exact to 1e-15 relative (mpmath); the kernel's solve
        # in double precision loses up to cond(M) ~ 1e3 ulps
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10), (got, want)


def test_rhs_in_solve_ivp_matches_sinew(reference_model):
    from scipy.integrate import solve_ivp
    m = reference_model
    x0 = m.consistent_state()
    f = m.rhs_function(inputs=[0.4, 0.0])
    ref = m.simulate((0, 1), x0=x0, t_eval=[1.0], inputs=[0.4, 0.0], method="dop853",
                     rtol=1e-12, atol=1e-12)
    sol = solve_ivp(f, (0, 1), x0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=[1.0])
    # two integrators at 1e-12 on the same rhs: agree to ~1e-10
    assert np.max(np.abs(sol.y[:, -1] - ref.y[:, -1])) < 1e-9


def test_jacobian_function_matches_differences(reference_model):
    m = reference_model
    x = m.consistent_state()
    x[4] = 0.3
    x[8] = 0.5
    f = m.rhs_function(inputs=[0.5, 0.2])
    jac = m.jacobian_function(inputs=[0.5, 0.2])
    J = jac(0.7, x)
    assert J.shape == (10, 10)
    h = 1e-6
    for j in range(10):
        e = np.zeros(10)
        e[j] = h
        col = (f(0.7, x + e) - f(0.7, x - e)) / (2 * h)
        # central differences: truncation O(h^2 f''') ~ 1e-10, rounding O(eps |f| / h) ~ 1e-9
        assert np.allclose(J[:, j], col, rtol=1e-5, atol=1e-6), j
    # Jacobian in solve_ivp's implicit method
    from scipy.integrate import solve_ivp
    sol = solve_ivp(f, (0, 0.2), x, method="Radau", jac=jac, rtol=1e-8, atol=1e-10)
    assert sol.success and sol.njev >= 1


@pytest.mark.parametrize("make", ["load", "arm_lever"])
def test_pickle_rebuilds(reference_model, make):
    m = reference_model if make == "load" else sinew.models.arm_lever()
    m2 = pickle.loads(pickle.dumps(m))
    assert m2.state_names == m.state_names and m2.parameter_values == m.parameter_values
    x0 = m.consistent_state()
    a = m.simulate((0, 1), x0=x0, inputs=pulse())
    b = m2.simulate((0, 1), x0=x0, inputs=pulse())
    assert a.y.tolist() == b.y.tolist()


def test_threads_share_a_model(reference_model):
    # the GIL is released in simulate: threads run at once and each gets its own, identical result
    m = reference_model
    x0 = m.consistent_state()
    want = m.simulate((0, 3), x0=x0, inputs=pulse()).y
    out = [None] * 4

    def work(i):
        out[i] = m.simulate((0, 3), x0=x0, inputs=pulse()).y

    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for y in out:
        assert np.array_equal(y, want)


def test_native_model_matches_reference(checks):
    # the natively derived model against the SymPy reference trajectory (as the Rust test
    # tutorial_native does): DOP853 at rtol 1e-10
    m = sinew.models.arm_lever()
    sc = scenario(checks, "biceps_pulse")
    sol = m.simulate(sc["t_span"], x0=sc["initial_state"], t_eval=sc["t_eval"], inputs=pulse(),
                     method="dop853", rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(sol.y.T - np.array(sc["x"]))) < 1e-7
