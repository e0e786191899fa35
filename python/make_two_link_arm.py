"""The two-link arm of issue 25's acceptance test, written with SymPy's ``System``.

A shoulder and an elbow pin joint (``PinJoint``) in the vertical plane, gravity, spring-damper
``TorqueActuator``s at both joints, and three ``MusculotendonDeGroote2016``s with
``FirstOrderActivationDeGroote2016``:

* ``delt``: rigid tendon on a ``LinearPathway`` from the ground to the upper arm;
* ``tri``: rigid tendon on a ``WrappingPathway`` over a ``WrappingCylinder`` at the elbow;
* ``bic``: elastic tendon (``FIBER_LENGTH_EXPLICIT``, state ``l_M_tilde_bic``) on a
  ``LinearPathway`` from the upper to the lower arm, ``maximal_fiber_velocity=12``.

Writes ``tests/data/models/two_link_arm.json`` (``sympy-ode/1``) and
``two_link_arm_checks.json`` (``sympy-ode-checks/1``): 20 random points with float64 values and a
reference from the exact trees at 30 digits (M, F, xdot, outputs), and a 0.3 s trajectory by
SciPy's DOP853 at rtol = atol = 1e-12 (cross-checked at 1e-13). The Rust test
``tests/two_link_arm.rs`` builds the same model with Sinew's ``System`` and compares::

    python3 python/make_two_link_arm.py

SymPy 1.14's ``WrappingPathway.to_loads`` has the wrong sign (Sinew's bug B3, see
``crates/bio/src/wrapping.rs``): its loads pull where they should push. ``FixedWrappingPathway``
negates them, so that this reference is the physically right model Sinew builds.
"""

import json
import os
import sys

import mpmath
import numpy as np
import scipy
import sympy as sm
import sympy.physics.biomechanics as bm
import sympy.physics.mechanics as me

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_test_models import Numeric, simulate, to_f64, rel  # noqa: E402
from sinew_export import export, load  # noqa: E402


class FixedWrappingPathway(me.WrappingPathway):
    """SymPy's ``WrappingPathway`` with the sign of its loads corrected (bug B3)."""

    def to_loads(self, force):
        return [me.Force(ld.point, -ld.force) for ld in super().to_loads(force)]


def two_link_arm():
    # model: begin
    q1, q2, u1, u2 = me.dynamicsymbols('q1 q2 u1 u2')
    l_u, l_l, m_u, m_l, g, r = sm.symbols('l_u l_l m_u m_l g r')
    k1, c1, q10, k2, c2, q20 = sm.symbols('k1 c1 q10 k2 c2 q20')
    ground = me.RigidBody('ground')
    N, O = ground.frame, ground.masscenter
    U, L = me.ReferenceFrame('U'), me.ReferenceFrame('L')
    Uo, Lo = me.Point('Uo'), me.Point('Lo')
    upper = me.RigidBody('upper', Uo, U, m_u, (me.inertia(U, 0, 0, m_u * l_u**2 / 12), Uo))
    lower = me.RigidBody('lower', Lo, L, m_l, (me.inertia(L, 0, 0, m_l * l_l**2 / 12), Lo))
    shoulder = me.PinJoint('shoulder', ground, upper, q1, u1,
                           child_point=-l_u / 2 * U.x, joint_axis=N.z)
    elbow = me.PinJoint('elbow', upper, lower, q2, u2, parent_point=l_u / 2 * U.x,
                        child_point=-l_l / 2 * L.x, joint_axis=U.z)
    E = elbow.parent_point
    system = me.System.from_newtonian(ground)
    system.add_joints(shoulder, elbow)
    system.apply_uniform_gravity(-g * N.y)
    G, D = O.locatenew('G', 0.12 * N.y), O.locatenew('D', 0.12 * U.x)
    G.set_vel(N, 0)
    D.v2pt_theory(O, N, U)
    A, B = E.locatenew('A', r * U.x), E.locatenew('B', r * L.x)
    A.v2pt_theory(E, N, U)
    B.v2pt_theory(E, N, L)
    Cb = O.locatenew('Cb', 0.08 * U.x + 0.02 * U.y)
    Db = E.locatenew('Db', 0.06 * L.x + 0.02 * L.y)
    Cb.v2pt_theory(O, N, U)
    Db.v2pt_theory(E, N, L)
    delt = bm.MusculotendonDeGroote2016.with_defaults(
        'delt', me.LinearPathway(G, D), bm.FirstOrderActivationDeGroote2016.with_defaults('delt'))
    tri = bm.MusculotendonDeGroote2016.with_defaults(
        'tri', FixedWrappingPathway(A, B, me.WrappingCylinder(r, E, N.z)),
        bm.FirstOrderActivationDeGroote2016.with_defaults('tri'))
    bic = bm.MusculotendonDeGroote2016.with_defaults(
        'bic', me.LinearPathway(Cb, Db), bm.FirstOrderActivationDeGroote2016.with_defaults('bic'),
        musculotendon_dynamics=bm.MusculotendonFormulation.FIBER_LENGTH_EXPLICIT,
        maximal_fiber_velocity=sm.Integer(12))
    system.add_actuators(
        me.TorqueActuator.at_pin_joint(-k1 * (q1 - q10) - c1 * u1, shoulder),
        me.TorqueActuator.at_pin_joint(-k2 * (q2 - q20) - c2 * u2, elbow),
        delt, tri, bic)
    system.form_eoms()
    # model: end
    return system, [delt, tri, bic], dict(l_u=l_u, l_l=l_l, m_u=m_u, m_l=m_l, g=g, r=r, k1=k1,
                                          c1=c1, q10=q10, k2=k2, c2=c2, q20=q20)


PARAMETER_VALUES = dict(
    l_u=0.3, l_l=0.25, m_u=2.0, m_l=1.2, g=9.81, r=0.06,
    k1=2.0, c1=0.3, q10=-0.2, k2=1.5, c2=0.2, q20=0.9,
    l_T_slack_delt=0.05, F_M_max_delt=200.0, l_M_opt_delt=0.12,
    l_T_slack_tri=0.01, F_M_max_tri=150.0, l_M_opt_tri=0.06,
    l_T_slack_bic=0.12, F_M_max_bic=300.0, l_M_opt_bic=0.12,
)
INITIAL_STATE = dict(q1=-0.1, q2=1.0, a_delt=0.3, a_tri=0.3, l_M_tilde_bic=1.0, a_bic=0.4)
REF_DIGITS = 30


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    outdir = argv[1] if len(argv) > 1 else os.path.join(here, '..', 'tests', 'data', 'models')
    system, muscles, syms = two_link_arm()
    kane = system.eom_method
    pv = {syms[k]: v for k, v in PARAMETER_VALUES.items() if k in syms}
    for mt in muscles:
        for s in mt.p:
            pv[s] = PARAMETER_VALUES[s.name]
    outputs = {}
    for mt in muscles:
        n = mt.name
        outputs[f'l_MT_{n}'] = mt.pathway.length
        outputs[f'v_MT_{n}'] = mt.pathway.extension_velocity
        outputs[f'F_T_{n}'] = -mt.force
    x0 = {s: INITIAL_STATE[s.name] for mt in muscles for s in mt.x}
    x0.update({s: INITIAL_STATE[s.name] for s in kane.q})
    data = export(None, name='two_link_arm', kane=kane, musculotendons=muscles,
                  parameter_values=pv, outputs=outputs, initial_state=x0)
    model_file = 'two_link_arm.json'
    with open(os.path.join(outdir, model_file), 'w') as fh:
        json.dump(data, fh, indent=1, allow_nan=False)
        fh.write('\n')
    num = Numeric(load(os.path.join(outdir, model_file)))
    sc = dict(name='hold', t_span=[0.0, 0.3], samples=31, breaks=[0.1],
              values=[[0.3, 0.3, 0.4], [0.8, 0.1, 0.6]])
    t_eval, X, nfev, _ = simulate(num, [], sc)
    _, Xd, _, _ = simulate(num, [], sc, rtol=1e-13, atol=1e-13)
    scenario = dict(
        name=sc['name'], t_span=sc['t_span'], t_eval=t_eval.tolist(),
        initial_state=data['initial_state'], parameter_values=data['parameter_values'],
        input_schedule=dict(type='piecewise_constant', breaks=sc['breaks'], values=sc['values']),
        integrator=dict(method='DOP853', rtol=1e-12, atol=1e-12, segments=2,
                        restarts_at_switches=0, nfev=nfev),
        t=t_eval.tolist(), x=X.tolist(),
        crosscheck={'DOP853_rtol1e-13_max_abs_diff': float(np.max(np.abs(Xd - X)))})
    rng = np.random.default_rng(0)
    ranges = dict(q1=(-0.5, 0.4), q2=(0.3, 2.0), u1=(-1, 1), u2=(-1, 1), a_delt=(0.2, 0.9),
                  a_tri=(0.2, 0.9), l_M_tilde_bic=(0.9, 1.2), a_bic=(0.2, 0.9))
    names = [str(s).replace('(t)', '') for s in num.x]
    points, worst = [], 0.0
    for _ in range(20):
        x = [float(rng.uniform(*ranges[n])) for n in names]
        r = [float(rng.uniform(0.0, 1.0)) for _ in num.r]
        f64 = num.float64(0.0, x, r)
        ref = to_f64(*num.exact(0.0, x, r, REF_DIGITS), num.names)
        worst = max(worst, rel(f64['forcing'], ref['forcing']), rel(f64['xdot'], ref['xdot']))
        points.append(dict(t=0.0, x=x, r=r, **f64, reference=ref))
    checks = {
        'format': 'sympy-ode-checks/1', 'model_file': model_file, 'name': 'two_link_arm',
        'versions': {'sympy': sm.__version__, 'numpy': np.__version__,
                     'scipy': scipy.__version__, 'mpmath': mpmath.__version__},
        'parameter_values': data['parameter_values'], 'initial_state': data['initial_state'],
        'point_sampling': f'numpy.random.default_rng(0); x[i] = uniform{ranges}, r[j] = '
                          'uniform(0, 1), t = 0',
        'points': points,
        'points_crosscheck': {
            'reference': f'evalf({REF_DIGITS}) of the exact trees, float64 arguments as exact '
                         'rationals; xdot by mpmath LU',
            'float64_vs_reference_max_rel_diff_forcing_xdot': worst},
        'scenarios': [scenario],
    }
    with open(os.path.join(outdir, 'two_link_arm_checks.json'), 'w') as fh:
        json.dump(checks, fh, indent=1, allow_nan=False)
        fh.write('\n')
    print(f'two_link_arm: nfev {nfev}, DOP853 1e-12 vs 1e-13: '
          f'{scenario["crosscheck"]["DOP853_rtol1e-13_max_abs_diff"]:.1e}, '
          f'float64 vs reference {worst:.1e}')


if __name__ == '__main__':
    main(sys.argv)
