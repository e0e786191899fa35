"""Round-trip tests of ``sinew_export``: ``pytest python/test_sinew_export.py``
or ``python3 python/test_sinew_export.py``."""
import json
import math
import os
import sys
import tempfile

import numpy as np
import sympy as sm
import sympy.physics.biomechanics as bm
import sympy.physics.mechanics as me

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sinew_export import FORMAT, export, load  # noqa: E402

t = me.dynamicsymbols._t


def arm():
    """One-link arm with a rigid-tendon musculotendon and activation."""
    q, u = me.dynamicsymbols('q u', real=True)
    m, l, g, d = sm.symbols('m l g d', positive=True)
    N, A = me.ReferenceFrame('N'), me.ReferenceFrame('A')
    A.orient_axis(N, q, N.z)
    A.set_ang_vel(N, u * N.z)
    O = me.Point('O')
    O.set_vel(N, 0)
    P = O.locatenew('P', l * A.x)
    P.v2pt_theory(O, N, A)
    origin = O.locatenew('origin', d * N.y)
    origin.set_vel(N, 0)
    ins = O.locatenew('ins', l / 2 * A.x)
    ins.v2pt_theory(O, N, A)
    path = me.LinearPathway(origin, ins)
    act = bm.FirstOrderActivationDeGroote2016.with_defaults('mus')
    mt = bm.MusculotendonDeGroote2016.with_defaults('mus', path, act)
    kane = me.KanesMethod(N, [q], [u], kd_eqs=[q.diff() - u])
    kane.kanes_equations([me.Particle('bob', P, m)], mt.to_loads() + [me.Force(P, -m * g * N.y)])
    l_T_slack, F_M_max, l_M_opt = mt.p
    values = {m: 1.0, l: 0.4, g: 9.81, d: 0.3, l_T_slack: 0.25, F_M_max: 200.0, l_M_opt: 0.12}
    return kane, mt, path, values


def plain(e, funcs):
    """``e`` with assumption-free states and inputs, as ``srepr`` writes them."""
    return e.xreplace({f: sm.Function(f.func.__name__)(*f.args) for f in funcs})


def test_kane_with_musculotendon_in_three_lines():
    kane, mt, path, values = arm()
    with tempfile.TemporaryDirectory() as tmp:
        path_json = os.path.join(tmp, 'arm.json')
        export(path_json, name='arm', kane=kane, musculotendons=[mt], parameter_values=values,
               initial_state={kane.q[0]: -1.0}, outputs={'F_T': -mt.force, 'v_MT': path.extension_velocity})
        with open(path_json) as fh:
            data = json.load(fh)
        doc = load(path_json)
    assert data['format'] == FORMAT and data['name'] == 'arm'
    assert list(data)[:9] == ['format', 'name', 'sympy_version', 'time', 'states', 'inputs',
                              'parameters', 'mass_matrix', 'forcing']
    x = list(kane.q) + list(kane.u) + list(mt.x)
    funcs = set(x) | set(mt.r)
    assert doc['states'] == [plain(s, funcs) for s in x]
    assert doc['inputs'] == [plain(s, funcs) for s in mt.r]
    assert doc['parameters'] == list(values)
    assert data['parameter_values'] == [float(v) for v in values.values()]
    assert data['initial_state'] == [-1.0, 0.0, 0.0]
    # M = blockdiag(mass_matrix_full, mt.M), F = [forcing_full; mt.F], dq/dt replaced by u.
    qdot = kane.kindiffdict()
    M = sm.diag(kane.mass_matrix_full, mt.M)
    F = sm.Matrix([kane.forcing_full, mt.F])
    assert doc['mass_matrix'] == plain(M, funcs)
    assert not any(e.has(sm.Derivative) for e in doc['forcing'] + list(doc['outputs'].values()))
    # Numerically identical to the in-memory model (curves unexpanded, derivatives substituted)
    # at random points, to 25 digits.
    rng = np.random.default_rng(1)
    subs_mem = {qd: u for qd, u in qdot.items()}
    for _ in range(5):
        vals = [rng.uniform(-1.5, -0.5), rng.uniform(-1, 1), rng.uniform(0.05, 1)]
        e = rng.uniform(0, 1)
        mem = dict(zip(x, map(sm.Float, vals))) | {mt.r[0]: sm.Float(e)} | values
        rd = {plain(k, funcs): v for k, v in mem.items() if k in funcs} | values
        pairs = list(zip(doc['forcing'], F)) + [(doc['outputs']['v_MT'], path.extension_velocity),
                                                (doc['outputs']['F_T'], -mt.force)]
        for a, b in pairs:
            va = float(a.xreplace(rd).evalf(30))
            vb = float(b.xreplace(subs_mem).xreplace(mem).doit().evalf(30))
            assert math.isclose(va, vb, rel_tol=1e-14, abs_tol=1e-300), (va, vb)


def test_constraints_and_partitions():
    """A particle on a circle in coordinates (x, y): one holonomic constraint."""
    q1, q2, u1, u2 = me.dynamicsymbols('q1 q2 u1 u2')
    m, g, L = sm.symbols('m g L')
    N = me.ReferenceFrame('N')
    O = me.Point('O')
    O.set_vel(N, 0)
    P = O.locatenew('P', q1 * N.x + q2 * N.y)
    P.set_vel(N, u1 * N.x + u2 * N.y)
    kane = me.KanesMethod(N, [q1], [u1], kd_eqs=[q1.diff() - u1, q2.diff() - u2],
                          q_dependent=[q2], configuration_constraints=[q1 ** 2 + q2 ** 2 - L ** 2],
                          u_dependent=[u2], velocity_constraints=[q1 * u1 + q2 * u2])
    kane.kanes_equations([me.Particle('p', P, m)], [me.Force(P, -m * g * N.y)])
    data = export(None, name='circle', kane=kane, parameter_values={m: 1.0, g: 9.81, L: 1.0},
                  initial_state=[0.6, -0.8, 0.0, 0.0])
    assert data['coordinates'] == {'independent': [0], 'dependent': [1]}
    assert data['speeds'] == {'independent': [2], 'dependent': [3]}
    doc = load(data)
    Q1, Q2, U1, U2 = doc['states']
    assert sm.simplify(doc['holonomic'][0] - (Q1 ** 2 + Q2 ** 2 - sm.Symbol('L') ** 2)) == 0
    assert sm.simplify(doc['velocity_constraints'][0] - (Q1 * U1 + Q2 * U2)) == 0
    assert len(doc['forcing']) == 4 and doc['mass_matrix'].shape == (4, 4)


def test_plain_ode_with_piecewise_heaviside_round_trips():
    x, v, r = me.dynamicsymbols('x v r')
    k, c = sm.symbols('k c')
    rhs = [v, sm.Piecewise((-k * x, x > 0), (-2 * k * x, True)) - c * sm.Abs(v) * v
           + sm.Heaviside(t - 1) * sm.Min(r, 1) + sm.Float('0.1', 30) * sm.atan2(v, 1 + x ** 2)]
    data = export(None, name='pw', states=[x, v], rhs=rhs, parameter_values=[2.0, 0.1],
                  parameters=[k, c], outputs={'sign_v': sm.sign(v)})
    assert data['inputs'] == [sm.srepr(r)]
    assert "precision=103" in data['forcing'][1]
    doc = load(data)
    assert doc['forcing'] == rhs
    assert doc['mass_matrix'] == sm.eye(2)
    assert doc['outputs']['sign_v'] == sm.sign(v)


def test_invalid_models_raise():
    x, v = me.dynamicsymbols('x v')
    k, z = sm.symbols('k z')
    cases = [
        dict(states=[x, v], rhs=[v, -k * x], parameter_values={}),            # no value for k
        dict(states=[x, v], rhs=[v, -k * x], parameter_values={k: math.nan}),  # non-finite
        dict(states=[x, v], rhs=[v, -k * x], parameters=[k], parameter_values=[1.0],
             outputs={'bad': z}),                                               # undeclared z
        dict(states=[x, v], rhs=[v, -k * x.diff()], parameter_values={k: 1.0}),  # derivative
        dict(states=[x, v], rhs=[v, sm.zoo], parameter_values={}),              # complex infinity
        dict(states=[x, v], rhs=[v], parameter_values={k: 1.0}),                # shape
        dict(states=[x, x], rhs=[v, v], parameter_values={}),                   # duplicate state
    ]
    for case in cases:
        try:
            export(None, **case)
        except ValueError:
            continue
        raise AssertionError(f'accepted {case}')


if __name__ == '__main__':
    for name, fn in list(globals().items()):
        if name.startswith('test_'):
            fn()
            print('ok', name)
