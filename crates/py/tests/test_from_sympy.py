"""`sinew.from_sympy`: the tutorial's KanesMethod against the SymPy reference,
System and LagrangesMethod models against the same mechanics written with
KanesMethod and against SciPy on SymPy's own lambdified right-hand side, and
the errors for what it cannot take."""
import pathlib
import json
import pickle

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me

import sinew
# The repository's reference data (tests/data), as conftest.py finds it.
DATA = pathlib.Path(__file__).resolve().parents[3] / "tests" / "data"


def pulse():
    return sinew.PiecewiseConstant(breaks=[0.5, 1.5], values=[[0, 0], [0.8, 0], [0, 0]])


def test_tutorial_names(tutorial_model, reference_model):
    m = tutorial_model
    assert m.state_names == reference_model.state_names
    assert m.input_names == reference_model.input_names
    assert m.parameter_names == reference_model.parameter_names
    assert m.output_names == ["l_MT_biceps", "v_MT_biceps", "F_T_biceps", "F_T_triceps"]
    assert m.parameter_values == reference_model.parameter_values


def test_tutorial_rhs_matches_reference_points(tutorial_model, checks):
    for pt in checks["points"]:
        got = tutorial_model.rhs_function(inputs=pt["r"])(pt["t"], np.array(pt["x"]))
        # the reference xdot is exact (mpmath); double precision through M^-1 (cond ~ 1e3)
        assert np.allclose(got, pt["xdot"], rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("name", ["rest", "biceps_pulse"])
def test_tutorial_trajectories_match_reference(tutorial_model, checks, name):
    sc = next(s for s in checks["scenarios"] if s["name"] == name)
    sched = sc["input_schedule"]
    sol = tutorial_model.simulate(
        sc["t_span"], x0=sc["initial_state"], t_eval=sc["t_eval"],
        inputs=sinew.PiecewiseConstant(sched["breaks"], sched["values"]),
        method="dop853", rtol=1e-10, atol=1e-12)
    # at rtol 1e-10 the integration error is ~1e-9; the reference agrees with SciPy at 2e-11
    assert np.max(np.abs(sol.y.T - np.array(sc["x"]))) < 1e-7
    for out in ("l_MT_biceps", "v_MT_biceps", "F_T_biceps", "F_T_triceps"):
        ref = np.array(sc["outputs"][out])
        assert np.max(np.abs(sol.outputs[out] - ref)) < 1e-7 * max(1.0, np.max(np.abs(ref)))


def test_tutorial_consistent_state(tutorial_model, checks):
    sc = checks["scenarios"][0]
    guess = np.zeros(10)
    guess[:4] = np.deg2rad([5.0, -10.0, 0.0, 75.0])
    x = tutorial_model.consistent_state(guess)
    # the tutorial's fsolve (xtol 1e-14) and Newton to 1e-13 reach the same root
    assert np.max(np.abs(x - np.array(sc["initial_state"]))) < 1e-10


def test_tutorial_pickle(tutorial_model):
    m2 = pickle.loads(pickle.dumps(tutorial_model))
    x0 = tutorial_model.consistent_state(np.deg2rad([5, -10, 0, 75] + [0] * 6))
    a = tutorial_model.simulate((0, 1), x0=x0, inputs=pulse())
    b = m2.simulate((0, 1), x0=x0, inputs=pulse())
    assert np.array_equal(a.y, b.y)
    assert m2.output_names == tutorial_model.output_names


def test_keys_by_name_or_symbol(tutorial):
    m = tutorial
    vals = {str(s): v for s, v in zip(m["p"], m["p_vals"])}
    a = sinew.from_sympy(m["kane"], musculotendons=[m["biceps"], m["triceps"]],
                         parameter_values=vals)
    assert a.parameter_names == [str(s) for s in m["p"]]
    with pytest.raises(KeyError, match=r"unknown parameter 'lAA'; did you mean 'lA'"):
        sinew.from_sympy(m["kane"], musculotendons=[m["biceps"], m["triceps"]],
                         parameter_values={**vals, "lAA": 1.0})
    del vals["g"]
    with pytest.raises(ValueError, match=r"symbols \['g'\] appear in the equations"):
        sinew.from_sympy(m["kane"], musculotendons=[m["biceps"], m["triceps"]],
                         parameter_values=vals)


def pendulum_kane():
    q, u = me.dynamicsymbols("q u")
    m, l, g = sm.symbols("m l g", positive=True)
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q, N.z))
    A.set_ang_vel(N, u * N.z)
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", l * A.x)
    P.v2pt_theory(O, N, A)
    bob = me.Particle("bob", P, m)
    kane = me.KanesMethod(N, [q], [u], kd_eqs=[q.diff() - u])
    kane.kanes_equations([bob], [(P, m * g * N.x)])
    return kane, (q, u), (m, l, g)


def test_system_model_matches_kane_and_scipy():
    from scipy.integrate import solve_ivp
    # a double pendulum built as a System (joints), after form_eoms
    q1, q2, u1, u2 = me.dynamicsymbols("q1 q2 u1 u2")
    l, mass, g = sm.symbols("l m g", positive=True)
    ground = me.RigidBody("ground")
    b1 = me.Particle("b1", me.Point("P1"), mass)
    b2 = me.Particle("b2", me.Point("P2"), mass)
    f1, f2 = me.ReferenceFrame("F1"), me.ReferenceFrame("F2")
    b1.frame, b2.frame = f1, f2
    sys_ = me.System.from_newtonian(ground)
    j1 = me.PinJoint("j1", ground, me.RigidBody("link1", frame=f1, mass=mass,
                                                 masscenter=b1.masscenter,
                                                 inertia=(me.inertia(f1, 0, 0, 0), b1.masscenter)),
                     coordinates=q1, speeds=u1, child_point=-l * f1.x, joint_axis=ground.z)
    link2 = me.RigidBody("link2", frame=f2, mass=mass, masscenter=b2.masscenter,
                         inertia=(me.inertia(f2, 0, 0, 0), b2.masscenter))
    j2 = me.PinJoint("j2", j1.child, link2, coordinates=q2, speeds=u2,
                     child_point=-l * f2.x, joint_axis=f1.z)
    sys_.add_joints(j1, j2)
    sys_.apply_uniform_gravity(-g * ground.y)
    sys_.form_eoms()
    vals = {l: 1.0, mass: 1.0, g: 9.81}
    model = sinew.from_sympy(sys_, parameter_values=vals, name="double_pendulum")
    assert model.state_names == ["q1", "q2", "u1", "u2"]
    x0 = [0.5, -0.3, 0.0, 0.2]
    sol = model.simulate((0, 2), x0=x0, t_eval=[2.0], method="dop853", rtol=1e-12, atol=1e-12)
    # SciPy on SymPy's own explicit rhs (lambdify of M^-1 F)
    M, F = sys_.mass_matrix_full, sys_.forcing_full
    p = list(vals)
    fM = sm.lambdify((sys_.q, sys_.u, p), M)
    fF = sm.lambdify((sys_.q, sys_.u, p), F)
    pv = list(vals.values())

    def rhs(t, x):
        return np.linalg.solve(fM(x[:2], x[2:], pv), fF(x[:2], x[2:], pv)).ravel()
    ref = solve_ivp(rhs, (0, 2), x0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=[2.0])
    # two DOP853 runs at 1e-12 on a chaotic-ish 2 s run: agree to ~1e-9
    assert np.max(np.abs(sol.y[:, -1] - ref.y[:, -1])) < 1e-8


def test_lagranges_method_matches_kane():
    kane, (q, u), (m, l, g) = pendulum_kane()
    # the same pendulum by Lagrange's method
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q, N.z))
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", l * A.x)
    P.v2pt_theory(O, N, A)
    bob = me.Particle("bob", P, m)
    bob.potential_energy = -m * g * l * sm.cos(q)
    L = me.Lagrangian(N, bob)
    lm = me.LagrangesMethod(L, [q])
    lm.form_lagranges_equations()
    vals = {m: 1.0, l: 0.7, g: 9.81}
    mk = sinew.from_sympy(kane, parameter_values=vals)
    ml = sinew.from_sympy(lm, parameter_values=vals)
    assert ml.state_names == ["q", "q_dot"]
    a = mk.simulate((0, 3), x0=[1.0, 0.0], t_eval=np.linspace(0, 3, 7), method="dop853",
                    rtol=1e-12, atol=1e-12)
    b = ml.simulate((0, 3), x0=[1.0, 0.0], t_eval=np.linspace(0, 3, 7), method="dop853",
                    rtol=1e-12, atol=1e-12)
    # same ODE written two ways: equal to the integrators' error
    assert np.max(np.abs(a.y - b.y)) < 1e-9
    # energy is conserved (an invariant of the model, to the integrator's error)
    e = 0.5 * 0.7 ** 2 * b.y[1] ** 2 - 9.81 * 0.7 * np.cos(b.y[0])
    assert np.ptp(e) < 1e-9


def test_explicit_states_rhs_analytic():
    # x' = -k x: x(t) = x0 exp(-k t)
    x = me.dynamicsymbols("x")
    k = sm.Symbol("k")
    m = sinew.from_sympy(states=[x], rhs=[-k * x], parameter_values={k: 2.0},
                         initial_state={x: 3.0}, outputs={"twice": 2 * x})
    sol = m.simulate((0, 1), t_eval=[1.0], rtol=1e-12, atol=1e-14, method="dop853")
    assert abs(sol.y[0, -1] - 3.0 * np.exp(-2.0)) < 1e-11
    assert sol.outputs["twice"][-1] == 2 * sol.y[0, -1]
    # mass matrix and forcing: 2 x' = -4 x is the same ODE
    m2 = sinew.from_sympy(states=[x], mass_matrix=[[2]], forcing=[-2 * k * x],
                          parameter_values={k: 2.0}, initial_state=[3.0])
    s2 = m2.simulate((0, 1), t_eval=[1.0], rtol=1e-12, atol=1e-14, method="dop853")
    assert abs(s2.y[0, -1] - 3.0 * np.exp(-2.0)) < 1e-11


def test_functions_and_piecewise():
    x = me.dynamicsymbols("x")
    a = sm.Symbol("a")
    expr = sm.Piecewise((sm.sin(x) + sm.atan2(x, 2), x < 0.5), (sm.Min(x, a) * sm.Abs(x), True))
    expr = expr + sm.Heaviside(x - 1) + sm.log(x + 2, 3) + sm.sqrt(x + 1) + sm.pi
    m = sinew.from_sympy(states=[x], rhs=[expr], parameter_values={a: 0.7})
    f = sm.lambdify((x, a), expr, modules="math")
    rhs = m.rhs_function()
    for v in (0.2, 0.8, 1.5):
        assert rhs(0.0, np.array([v]))[0] == pytest.approx(f(v, 0.7), rel=1e-14)


def test_unsupported_nodes_named():
    x = me.dynamicsymbols("x")
    with pytest.raises(NotImplementedError, match=r"forcing\[0\]: SymPy node gamma"):
        sinew.from_sympy(states=[x], rhs=[sm.gamma(x)])
    with pytest.raises(NotImplementedError, match="ImaginaryUnit"):
        sinew.from_sympy(states=[x], rhs=[sm.I * x])
    y = me.dynamicsymbols("y")
    with pytest.raises(ValueError, match=r"functions of time \['y'\].*neither states nor inputs"):
        sinew.from_sympy(states=[x], rhs=[x * y], inputs=[])
    with pytest.raises(ValueError, match="derivative"):
        sinew.from_sympy(states=[x], rhs=[x.diff()])


def test_wrong_objects():
    with pytest.raises(TypeError, match="got a builtins.int; accepted: a KanesMethod"):
        sinew.from_sympy(3)
    q, u = me.dynamicsymbols("q u")
    N = me.ReferenceFrame("N")
    kane = me.KanesMethod(N, [q], [u], kd_eqs=[q.diff() - u])
    with pytest.raises(ValueError, match="call kane.kanes_equations"):
        sinew.from_sympy(kane)
    with pytest.raises(ValueError, match="no states"):
        sinew.from_sympy()


def test_load_matches_from_sympy_at_points(tutorial_model, reference_model, checks):
    # the file (exported through srepr) and the in-memory walk give the same numbers
    doc = json.loads((DATA / "arm_lever.json").read_text())
    assert doc["format"] == "sympy-ode/1"
    for pt in checks["points"][:5]:
        a = tutorial_model.rhs_function(inputs=pt["r"])(pt["t"], np.array(pt["x"]))
        b = reference_model.rhs_function(inputs=pt["r"])(pt["t"], np.array(pt["x"]))
        assert np.allclose(a, b, rtol=1e-12, atol=1e-12)
