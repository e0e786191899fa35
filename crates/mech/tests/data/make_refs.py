#!/usr/bin/env python3
"""Reference values for the sinew-mech tests, computed with SymPy's own sympy.physics.mechanics.

Run from anywhere (needs `pip install sympy numpy`; SymPy 1.14.0 and NumPy 2.x were used):

    python3 crates/mech/tests/data/make_refs.py

Writes, next to this script:

- kane_refs.json: for each model, the names of its states (q then u, in KanesMethod order), its
  specified inputs and parameters, and at a few random points the values of
  KanesMethod.mass_matrix_full, forcing_full and xdot = solve(mass_matrix_full, forcing_full),
  plus mass_matrix and forcing (SymPy's reduced forms).
- orientation_refs.json: direction cosine matrices and angular velocities of every orient_* method
  (12 body-fixed and 12 space-fixed orders, quaternion, axis, dcm) at random angles and rates.

Precision: every expression is evaluated with lambdify(modules='mpmath') at 40 significant digits, the
float64 inputs taken as exact binary numbers, and xdot solved by mpmath LU at 40 digits, then all
rounded to float64. The references are therefore correctly rounded to within an ulp or so and the
Rust tests' tolerance measures only Sinew's float64 evaluation error.

The models:
- simple_pendulum: a particle on a massless rod.
- double_pendulum: two uniform rods (rigid bodies), relative joint angles, gravity.
- rolling_disc / rolling_disc_implicit: the nonholonomic rolling disc of SymPy's
  tests/test_kane5.py (body-fixed 'zxy' orientation, general kinematic differential equations with a
  non-identity K_qdot, two dependent speeds), with explicit_kinematics True and False.
- n_link_pendulum_on_cart_{1,3,5}: exactly pydy.models.n_link_pendulum_on_cart(n, cart_force=True).
- joints: a cart on a PrismaticJoint carrying a rod on a PinJoint with offset attachment points and
  the rod's default (fully symbolic, with products) inertia.
- lagrange_cartesian_pendulum (under 'lagrange'): LagrangesMethod for a particle in Cartesian
  coordinates with one holonomic constraint and damping; the solution is [qdot; qddot; lambda].
- arm_lever: the SymPy "Biomechanical Model Example" arm and lever without the two muscles: three
  holonomic constraints, lever spring and damper torque, gravity on the arm segments.
"""

import json
import os

import mpmath
import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

HERE = os.path.dirname(os.path.abspath(__file__))
mpmath.mp.dps = 40
RNG = np.random.default_rng(20240601)
t = me.dynamicsymbols._t


def fl(x):
    """mpf or number -> float64."""
    return float(x)


def name_of(s):
    """Name of a Symbol or of an undefined function of time."""
    if isinstance(s, sm.Symbol):
        return s.name
    return s.func.__name__


# ----------------------------------------------------------------------------------------------------
# Models
# ----------------------------------------------------------------------------------------------------


def simple_pendulum():
    q, u = me.dynamicsymbols('q u')
    m, l, g = sm.symbols('m l g')
    N, B = sm.symbols('N B', cls=me.ReferenceFrame)
    B.orient_axis(N, N.z, q)
    B.set_ang_vel(N, u * N.z)
    O = me.Point('O')
    O.set_vel(N, 0)
    P = me.Point('P')
    P.set_pos(O, -l * B.y)
    P.v2pt_theory(O, N, B)
    bob = me.Particle('bob', P, m)
    kane = me.KanesMethod(N, [q], [u], kd_eqs=[u - q.diff(t)])
    kane.kanes_equations([bob], [(P, -m * g * N.y)])
    return kane, [m, l, g], []


def double_pendulum():
    q1, q2, u1, u2 = me.dynamicsymbols('q1 q2 u1 u2')
    m1, m2, l1, l2, g = sm.symbols('m1 m2 l1 l2 g')
    N, A, B = sm.symbols('N A B', cls=me.ReferenceFrame)
    A.orient_axis(N, q1, N.z)
    B.orient_axis(A, q2, A.z)
    A.set_ang_vel(N, u1 * N.z)
    B.set_ang_vel(A, u2 * A.z)
    O, Ao, P1, Bo = sm.symbols('O Ao P1 Bo', cls=me.Point)
    O.set_vel(N, 0)
    Ao.set_pos(O, -l1 / 2 * A.y)
    P1.set_pos(O, -l1 * A.y)
    Bo.set_pos(P1, -l2 / 2 * B.y)
    Ao.v2pt_theory(O, N, A)
    P1.v2pt_theory(O, N, A)
    Bo.v2pt_theory(P1, N, B)
    IA = me.inertia(A, m1 * l1**2 / 12, 0, m1 * l1**2 / 12)
    IB = me.inertia(B, m2 * l2**2 / 12, 0, m2 * l2**2 / 12)
    rodA = me.RigidBody('rodA', Ao, A, m1, (IA, Ao))
    rodB = me.RigidBody('rodB', Bo, B, m2, (IB, Bo))
    loads = [me.Force(rodA, -m1 * g * N.y), me.Force(rodB, -m2 * g * N.y)]
    kane = me.KanesMethod(N, [q1, q2], [u1, u2], kd_eqs=[u1 - q1.diff(t), u2 - q2.diff(t)])
    kane.kanes_equations([rodA, rodB], loads)
    return kane, [m1, m2, l1, l2, g], []


def rolling_disc(explicit):
    # sympy/physics/mechanics/tests/test_kane5.py::_create_rolling_disc, verbatim.
    q1, q2, q3, q4, q5, u1, u2, u3, u4, u5 = me.dynamicsymbols('q1:6 u1:6')
    g, r, m = sm.symbols('g r m')
    ground = me.RigidBody('ground')
    disc = me.RigidBody('disk', mass=m)
    disc.inertia = (m * r**2 / 4 * me.inertia(disc.frame, 1, 2, 1), disc.masscenter)
    ground.masscenter.set_vel(ground.frame, 0)
    disc.masscenter.set_vel(disc.frame, 0)
    int_frame = me.ReferenceFrame('int_frame')
    int_frame.orient_body_fixed(ground.frame, (q1, q2, 0), 'zxy')
    disc.frame.orient_axis(int_frame, int_frame.y, q3)
    g_w_d = disc.frame.ang_vel_in(ground.frame)
    disc.frame.set_ang_vel(ground.frame, u1 * disc.x + u2 * disc.y + u3 * disc.z)
    cp = ground.masscenter.locatenew('contact_point', q4 * ground.x + q5 * ground.y)
    cp.set_vel(ground.frame, u4 * ground.x + u5 * ground.y)
    disc.masscenter.set_pos(cp, r * int_frame.z)
    disc.masscenter.set_vel(ground.frame, me.cross(
        disc.frame.ang_vel_in(ground.frame), disc.masscenter.pos_from(cp)))
    kdes = [g_w_d.dot(disc.x) - u1, g_w_d.dot(disc.y) - u2,
            g_w_d.dot(disc.z) - u3, q4.diff(t) - u4, q5.diff(t) - u5]
    v0 = cp.vel(ground.frame) + me.cross(
        disc.frame.ang_vel_in(int_frame), cp.pos_from(disc.masscenter))
    fnh = [v0.dot(ground.x), v0.dot(ground.y)]
    loads = [(disc.masscenter, -disc.mass * g * ground.z)]
    kane = me.KanesMethod(ground.frame, [q1, q2, q3, q4, q5], [u1, u2, u3], kdes,
                          u_dependent=[u4, u5], velocity_constraints=fnh,
                          explicit_kinematics=explicit, constraint_solver='LU')
    kane.kanes_equations([disc], loads)
    return kane, [g, r, m], []


def n_link_pendulum_on_cart(n):
    # pydy.models.n_link_pendulum_on_cart(n, cart_force=True, joint_torques=False), verbatim.
    q = me.dynamicsymbols('q:{}'.format(n + 1))
    u = me.dynamicsymbols('u:{}'.format(n + 1))
    m = sm.symbols('m:{}'.format(n + 1))
    l = sm.symbols('l:{}'.format(n))
    g, _ = sm.symbols('g t')
    I = me.ReferenceFrame('I')
    O = me.Point('O')
    O.set_vel(I, 0)
    P0 = me.Point('P0')
    P0.set_pos(O, q[0] * I.x)
    P0.set_vel(I, u[0] * I.x)
    Pa0 = me.Particle('Pa0', P0, m[0])
    frames = [I]
    points = [P0]
    particles = [Pa0]
    forces = [(P0, -m[0] * g * I.y)]
    kindiffs = [q[0].diff(t) - u[0]]
    for i in range(n):
        Bi = I.orientnew('B{}'.format(i), 'Axis', [q[i + 1], I.z])
        Bi.set_ang_vel(I, u[i + 1] * I.z)
        frames.append(Bi)
        Pi = points[-1].locatenew('P{}'.format(i + 1), l[i] * Bi.y)
        Pi.v2pt_theory(points[-1], I, Bi)
        points.append(Pi)
        Pai = me.Particle('Pa' + str(i + 1), Pi, m[i + 1])
        particles.append(Pai)
        forces.append((Pi, -m[i + 1] * g * I.y))
        kindiffs.append(q[i + 1].diff(t) - u[i + 1])
    F = me.dynamicsymbols('F')
    forces.append((P0, F * I.x))
    kane = me.KanesMethod(I, q_ind=q, u_ind=u, kd_eqs=kindiffs)
    kane.kanes_equations(particles, forces)
    return kane, list(m) + list(l) + [g], [F]


def joints():
    # A cart on a prismatic joint along the ground's x axis carrying a rod on a pin joint about the
    # cart's z axis, attached at an offset on both bodies; the rod has the full symbolic inertia of
    # RigidBody's defaults (products included) and a damping torque.
    q1, q2, u1, u2 = me.dynamicsymbols('q1 q2 u1 u2')
    mc, mr, l, d, g, c = sm.symbols('mc mr l d g c')
    ground = me.RigidBody('ground')
    N = ground.frame
    ground.masscenter.set_vel(N, 0)
    cart = me.RigidBody('cart', mass=mc)
    rod = me.RigidBody('rod', mass=mr)
    slider = me.PrismaticJoint('slider', ground, cart, coordinates=q1, speeds=u1,
                               joint_axis=ground.x)
    pin = me.PinJoint('pin', cart, rod, coordinates=q2, speeds=u2, parent_point=d * cart.y,
                      child_point=-l * rod.y, joint_axis=cart.z)
    loads = [me.Force(cart, -mc * g * N.y), me.Force(rod, -mr * g * N.y),
             me.Torque(rod, -c * u2 * cart.z), me.Torque(cart, c * u2 * cart.z)]
    kane = me.KanesMethod(N, [q1, q2], [u1, u2], kd_eqs=slider.kdes[:] + pin.kdes[:])
    kane.kanes_equations([cart, rod], loads)
    params = [mc, mr, l, d, g, c] + list(sm.symbols('rod_ixx rod_iyy rod_izz rod_ixy rod_iyz rod_izx'))
    return kane, params, []


def arm_lever():
    # The tutorial's kinematics, inertia and non-muscle loads, verbatim.
    q1, q2, q3, q4 = me.dynamicsymbols('q1, q2, q3, q4', real=True)
    u1, u2, u3, u4 = me.dynamicsymbols('u1, u2, u3, u4', real=True)
    dx, dy, dz = sm.symbols('dx, dy, dz', real=True, nonnegative=True)
    lA, lC, lD = sm.symbols('lA, lC, lD', real=True, positive=True)
    mA, mC, mD = sm.symbols('mA, mC, mD', real=True, positive=True)
    g, k, c, r = sm.symbols('g, k, c, r', real=True, positive=True)
    N, A, B, C, D = sm.symbols('N, A, B, C, D', cls=me.ReferenceFrame)
    O, P1, P2, P3, P4 = sm.symbols('O, P1, P2, P3, P4 ', cls=me.Point)
    Ao, Co, Cm, Dm, Do = sm.symbols('Ao, Co, Cm, Dm, Do', cls=me.Point)
    A.orient_axis(N, q1, N.z)
    B.orient_axis(N, q2, N.y)
    C.orient_axis(B, q3, B.z)
    D.orient_axis(C, q4, C.y)
    A.set_ang_vel(N, u1 * N.z)
    B.set_ang_vel(N, u2 * N.y)
    C.set_ang_vel(B, u3 * B.z)
    D.set_ang_vel(C, u4 * C.y)
    Ao.set_pos(O, dx * N.x)
    P1.set_pos(Ao, lA * A.y)
    P2.set_pos(O, dy * N.y + dz * N.z)
    Co.set_pos(P2, lC / 2 * C.z)
    Cm.set_pos(P2, 1 * lC / 3 * C.z)
    P3.set_pos(P2, lC * C.z)
    Dm.set_pos(P3, 1 * lD / 3 * D.z)
    Do.set_pos(P3, lD / 2 * D.z)
    P4.set_pos(P3, lD * D.z)
    O.set_vel(N, 0)
    Ao.set_vel(N, 0)
    P1.v2pt_theory(Ao, N, A)
    P2.set_vel(N, 0)
    Co.v2pt_theory(P2, N, C)
    Cm.v2pt_theory(P2, N, C)
    P3.v2pt_theory(P2, N, C)
    Dm.v2pt_theory(P3, N, D)
    Do.v2pt_theory(P3, N, D)
    P4.v2pt_theory(P3, N, D)
    holonomic = (P4.pos_from(O) - P1.pos_from(O)).to_matrix(N)
    IA = me.Inertia(me.inertia(A, mA / 12 * lA**2, mA / 2 * lA**2, mA / 12 * lA**2), Ao)
    IC = me.Inertia(me.inertia(C, mC / 12 * lC**2, mC / 12 * lC**2, mC / 2 * lC**2), Co)
    ID = me.Inertia(me.inertia(D, mD / 12 * lD**2, mD / 12 * lD**2, mD / 2 * lD**2), Do)
    lever = me.RigidBody('lever', masscenter=Ao, frame=A, mass=mA, inertia=IA)
    u_arm = me.RigidBody('upper arm', masscenter=Co, frame=C, mass=mC, inertia=IC)
    l_arm = me.RigidBody('lower arm', masscenter=Do, frame=D, mass=mD, inertia=ID)
    gravC = me.Force(u_arm, mC * g * N.z)
    gravD = me.Force(l_arm, mD * g * N.z)
    lever_resistance = me.Torque(A, (-k * q1 - c * u1) * N.z)
    loads = [lever_resistance, gravC, gravD]
    kane = me.KanesMethod(
        N, (q1,), (u1,),
        kd_eqs=(u1 - q1.diff(), u2 - q2.diff(), u3 - q3.diff(), u4 - q4.diff()),
        q_dependent=(q2, q3, q4),
        configuration_constraints=holonomic,
        velocity_constraints=holonomic.diff(t),
        u_dependent=(u2, u3, u4),
    )
    kane.kanes_equations((lever, u_arm, l_arm), loads)
    params = [dx, dy, dz, lA, lC, lD, mA, mC, mD, g, k, c, r]
    return kane, params, [], holonomic


# ----------------------------------------------------------------------------------------------------
# Evaluation
# ----------------------------------------------------------------------------------------------------


def evaluate(kane, params, specified, points):
    q, u = list(kane.q), list(kane.u)
    args = q + u + list(specified) + list(params)
    mats = [kane.mass_matrix_full, kane.forcing_full, kane.mass_matrix, kane.forcing]
    f = sm.lambdify(args, mats, modules='mpmath', cse=True)
    out = []
    for x, s, p in points:
        vals = [mpmath.mpf(v) for v in list(x) + list(s) + list(p)]
        mmf, ff, mm, fo = f(*vals)
        M = mpmath.matrix(mmf.tolist())
        F = mpmath.matrix(ff.tolist())
        xdot = mpmath.lu_solve(M, F)
        out.append({
            'state': [fl(v) for v in x],
            'specified': [fl(v) for v in s],
            'parameters': [fl(v) for v in p],
            'mass_matrix_full': [[fl(v) for v in row] for row in mmf.tolist()],
            'forcing_full': [fl(v[0]) for v in ff.tolist()],
            'mass_matrix': [[fl(v) for v in row] for row in mm.tolist()],
            'forcing': [fl(v[0]) for v in fo.tolist()],
            'xdot': [fl(xdot[i]) for i in range(len(x))],
        })
    return out


def model_entry(name, kane, params, specified, points, extra=None):
    entry = {
        'name': name,
        'q': [name_of(v) for v in kane.q],
        'u': [name_of(v) for v in kane.u],
        'specified': [name_of(v) for v in specified],
        'parameters': [name_of(v) for v in params],
        'points': evaluate(kane, params, specified, points),
    }
    if extra:
        entry.update(extra)
    return entry


def draw(nx, ns, np_, x_lo=-1.0, x_hi=1.0, p_lo=0.5, p_hi=1.5, count=5, x_center=None):
    pts = []
    for _ in range(count):
        if x_center is None:
            x = RNG.uniform(x_lo, x_hi, nx)
        else:
            x = np.asarray(x_center) + RNG.uniform(x_lo, x_hi, nx)
        s = RNG.uniform(-1.0, 1.0, ns)
        p = RNG.uniform(p_lo, p_hi, np_)
        pts.append((x.tolist(), s.tolist(), p.tolist()))
    return pts


def kane_refs():
    models = []
    kane, p, s = simple_pendulum()
    models.append(model_entry('simple_pendulum', kane, p, s, draw(2, 0, 3)))
    kane, p, s = double_pendulum()
    models.append(model_entry('double_pendulum', kane, p, s, draw(4, 0, 5)))
    for explicit, name in [(True, 'rolling_disc'), (False, 'rolling_disc_implicit')]:
        kane, p, s = rolling_disc(explicit)
        models.append(model_entry(name, kane, p, s, draw(10, 0, 3)))
    for n in (1, 3, 5):
        kane, p, s = n_link_pendulum_on_cart(n)
        nx = 2 * (n + 1)
        models.append(model_entry(f'n_link_pendulum_on_cart_{n}', kane, p, s,
                                  draw(nx, len(s), len(p))))
    kane, p, s = joints()
    models.append(model_entry('joints', kane, p, s, draw(4, 0, len(p))))
    kane, p, s, holonomic = arm_lever()
    # States near the tutorial's initial configuration, parameters around the tutorial's values.
    x0 = [0.08726646259971647, -0.010644176003745788, 0.16491940548323492, 1.54789984841225,
          0, 0, 0, 0]
    p_tut = [0.31, 0.15, -0.31, 0.2, 0.3, 0.3, 1.0, 2.3, 1.7, 9.81, 5.0, 0.5, 0.03]
    pts = []
    for _ in range(5):
        x = (np.asarray(x0) + np.concatenate([RNG.uniform(-0.3, 0.3, 4),
                                              RNG.uniform(-1, 1, 4)])).tolist()
        pv = (np.asarray(p_tut) * RNG.uniform(0.8, 1.2, len(p_tut))).tolist()
        pts.append((x, [], pv))
    # The tutorial point itself (parameter values as printed in the tutorial).
    pts.append((x0, [], p_tut))
    models.append(model_entry('arm_lever', kane, p, s, pts, extra={
        'tutorial_crosscheck': tutorial_crosscheck(),
    }))
    return models


def tutorial_crosscheck():
    """The 4x4 KanesMethod.mass_matrix block (rows/cols 4..7) of the reference arm_lever model with
    muscles (/work/shared/reference/arm_lever_checks.json, from SymPy 1.14 with mpmath at 50 digits):
    the mass matrix does not depend on the muscles, so it checks the mechanics independently of
    this script."""
    path = os.path.join(HERE, '..', '..', '..', '..', '..', 'shared', 'reference',
                        'arm_lever_checks.json')
    path = os.path.normpath(path)
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        doc = json.load(fh)
    pts = []
    for pt in doc['points']:
        ref = pt['reference']
        mm = [row[4:8] for row in ref['mass_matrix'][4:8]]
        pts.append({'state': pt['x'][0:8], 'mass_matrix': mm})
    return {'source': 'shared/reference/arm_lever_checks.json (points[*].reference)',
            'parameters': doc['parameter_values'][0:13], 'points': pts}


# ----------------------------------------------------------------------------------------------------
# Orientations
# ----------------------------------------------------------------------------------------------------


ORDERS = ['123', '231', '312', '132', '213', '321', '121', '131', '212', '232', '313', '323']


def orientation_refs():
    q = me.dynamicsymbols('q1:5')
    qd = [v.diff(t) for v in q]
    a, b, c = sm.symbols('a b c')
    cases = []

    def record(kind, order, frame, parent, syms):
        vals_q = RNG.uniform(-1.5, 1.5, 4).tolist()
        vals_qd = RNG.uniform(-1.0, 1.0, 4).tolist()
        vals_p = RNG.uniform(0.5, 1.5, 3).tolist()
        sub = dict(zip(q, vals_q))
        sub.update(dict(zip(qd, vals_qd)))
        sub.update(dict(zip([a, b, c], vals_p)))
        dcm = frame.dcm(parent)
        w = frame.ang_vel_in(parent).to_matrix(frame)
        f = sm.lambdify(list(qd) + list(q) + [a, b, c], [dcm, w], modules='mpmath')
        D, W = f(*[mpmath.mpf(sub[v]) for v in list(qd) + list(q) + [a, b, c]])
        cases.append({
            'kind': kind, 'order': order, 'q': vals_q, 'qdot': vals_qd, 'abc': vals_p,
            'dcm': [[fl(v) for v in row] for row in D.tolist()],
            'omega_in_child': [fl(v[0]) for v in W.tolist()],
        })

    for kind in ('body', 'space'):
        for order in ORDERS:
            N = me.ReferenceFrame('N')
            B = me.ReferenceFrame('B')
            if kind == 'body':
                B.orient_body_fixed(N, (q[0], q[1], q[2]), order)
            else:
                B.orient_space_fixed(N, (q[0], q[1], q[2]), order)
            record(kind, order, B, N, q)
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_quaternion(N, (q[0], q[1], q[2], q[3]))
    record('quaternion', '', B, N, q)
    N = me.ReferenceFrame('N')
    B = me.ReferenceFrame('B')
    B.orient_axis(N, a * N.x + b * N.y + c * N.z, q[0])
    record('axis', '', B, N, q)
    # orient_dcm with the DCM of a body-fixed 313 rotation: the angular velocity then comes from
    # differentiating the DCM.
    N = me.ReferenceFrame('N')
    A = me.ReferenceFrame('A')
    A.orient_body_fixed(N, (q[0], q[1], q[2]), '313')
    B = me.ReferenceFrame('B')
    B.orient_dcm(N, A.dcm(N))
    record('dcm', '313', B, N, q)
    return cases


def lagrange_cartesian_pendulum():
    """A particle on a rod of length l in Cartesian coordinates: one holonomic constraint, a
    Lagrange multiplier, and viscous damping through the forcelist (LagrangesMethod term4)."""
    x, y = me.dynamicsymbols('x y')
    m, g, l, c = sm.symbols('m g l c')
    N = me.ReferenceFrame('N')
    O = me.Point('O')
    O.set_vel(N, 0)
    P = O.locatenew('P', x * N.x + y * N.y)
    P.set_vel(N, x.diff(t) * N.x + y.diff(t) * N.y)
    bob = me.Particle('bob', P, m)
    bob.potential_energy = m * g * y
    L = me.Lagrangian(N, bob)
    loads = [(P, -c * P.vel(N))]
    lm = me.LagrangesMethod(L, [x, y], forcelist=loads, frame=N, hol_coneqs=[x**2 + y**2 - l**2])
    lm.form_lagranges_equations()
    q = list(lm.q)
    qd = [v.diff(t) for v in q]
    params = [m, g, l, c]
    f = sm.lambdify(q + qd + params, [lm.mass_matrix_full, lm.forcing_full], modules='mpmath',
                    cse=True)
    points = []
    for _ in range(5):
        st = RNG.uniform(-1.0, 1.0, 4).tolist()
        pv = RNG.uniform(0.5, 1.5, 4).tolist()
        M, F = f(*[mpmath.mpf(v) for v in st + pv])
        sol = mpmath.lu_solve(mpmath.matrix(M.tolist()), mpmath.matrix(F.tolist()))
        points.append({
            'state': st, 'parameters': pv,
            'mass_matrix_full': [[fl(v) for v in row] for row in M.tolist()],
            'forcing_full': [fl(v[0]) for v in F.tolist()],
            'solution': [fl(sol[i]) for i in range(len(sol))],
        })
    return {'name': 'lagrange_cartesian_pendulum', 'q': ['x', 'y'],
            'parameters': ['m', 'g', 'l', 'c'], 'points': points}


def main():
    kr = {'sympy_version': sm.__version__, 'numpy_version': np.__version__,
          'mpmath_dps': mpmath.mp.dps, 'models': kane_refs(),
          'lagrange': [lagrange_cartesian_pendulum()]}
    with open(os.path.join(HERE, 'kane_refs.json'), 'w') as fh:
        json.dump(kr, fh, indent=1)
    orr = {'sympy_version': sm.__version__, 'cases': orientation_refs()}
    with open(os.path.join(HERE, 'orientation_refs.json'), 'w') as fh:
        json.dump(orr, fh, indent=1)


if __name__ == '__main__':
    main()
