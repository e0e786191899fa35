"""The SymPy biomechanics tutorial ("Biomechanical Model Example") as SymPy + SciPy run it, timed
stage by stage, for comparison with ``cargo bench --bench pipeline``::

    pip install sympy scipy numpy
    python3 benches/compare/tutorial_scipy.py [--repeat N]

Stages: derive (frames, points, bodies, the two DeGroote 2016 musculotendons on a linear and a
wrapping pathway, Kane's equations with three holonomic constraints), ``lambdify`` with
``cse=True`` of ``(M_d, g_d, da/dt)``, the constraint solve by ``fsolve``, one right-hand side
(``numpy.linalg.solve(M_d, g_d)``), and the tutorial's 3 s ``biceps_pulse`` simulation
(``solve_ivp`` with its default RK45, ``rtol=1e-3, atol=1e-6``, 301 samples) plus the same at
Sinew's default tolerances (``rtol=1e-6, atol=1e-8``) for a like-for-like figure. Prints one line
per stage; the final state is printed so the run can be checked against Sinew's.
"""
import argparse
import json
import pathlib
import sys
import time
import timeit

import numpy as np
import sympy as sm
import sympy.physics.biomechanics as bm
import sympy.physics.mechanics as me
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


class WrappingPathway(me.PathwayBase):
    """A path from ``origin`` over a circular arc of radius ``radius`` around the pin joint at
    ``pivot`` (axis ``axis``) to ``insertion``; ``coordinate`` is the joint angle (>= 0)."""

    def __init__(self, origin, insertion, pivot, axis, parent_dir, child_dir, radius, coordinate):
        super().__init__(origin, insertion)
        self.origin, self.insertion, self.pivot = origin, insertion, pivot
        self.axis = axis.normalize()
        self.parent_dir = parent_dir.normalize()
        self.child_dir = child_dir.normalize()
        self.radius, self.coordinate = radius, coordinate
        self.d_origin = pivot.pos_from(origin).magnitude()
        self.d_insertion = pivot.pos_from(insertion).magnitude()
        self.th_origin = sm.asin(radius / self.d_origin)
        self.th_insertion = sm.asin(radius / self.d_insertion)

    @property
    def length(self):
        arc = self.radius * (self.th_origin + self.coordinate + self.th_insertion)
        straight = (self.d_origin * sm.cos(self.th_origin)
                    + self.d_insertion * sm.cos(self.th_insertion))
        return straight + arc

    @property
    def extension_velocity(self):
        return self.radius * self.coordinate.diff(me.dynamicsymbols._t)

    def to_loads(self, force):
        r = self.radius
        on_parent = me.Point('Aw')
        on_child = me.Point('Bw')
        on_parent.set_pos(self.pivot, -r * sm.cos(self.th_origin) * self.parent_dir.cross(self.axis)
                          + r * sm.sin(self.th_origin) * self.parent_dir)
        on_child.set_pos(self.pivot, r * sm.cos(self.th_insertion) * self.child_dir.cross(self.axis)
                         + r * sm.sin(self.th_insertion) * self.child_dir)
        f_parent = force * self.origin.pos_from(on_parent).normalize()
        f_child = force * self.insertion.pos_from(on_child).normalize()
        return [me.Force(self.origin, f_parent),
                me.Force(self.pivot, -(f_parent + f_child)),
                me.Force(self.insertion, f_child)]


def derive():
    """Kane's equations of the arm and lever with both muscles."""
    q1, q2, q3, q4 = me.dynamicsymbols('q1, q2, q3, q4', real=True)
    u1, u2, u3, u4 = me.dynamicsymbols('u1, u2, u3, u4', real=True)
    dx, dy, dz = sm.symbols('dx, dy, dz', real=True, nonnegative=True)
    lA, lC, lD = sm.symbols('lA, lC, lD', real=True, positive=True)
    mA, mC, mD = sm.symbols('mA, mC, mD', real=True, positive=True)
    g, k, c, r = sm.symbols('g, k, c, r', real=True, positive=True)

    N, A, B, C, D = sm.symbols('N, A, B, C, D', cls=me.ReferenceFrame)
    O, P1, P2, P3, P4 = sm.symbols('O, P1, P2, P3, P4', cls=me.Point)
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
    Cm.set_pos(P2, lC / 3 * C.z)
    P3.set_pos(P2, lC * C.z)
    Dm.set_pos(P3, lD / 3 * D.z)
    Do.set_pos(P3, lD / 2 * D.z)
    P4.set_pos(P3, lD * D.z)
    for fixed in (O, Ao, P2):
        fixed.set_vel(N, 0)
    P1.v2pt_theory(Ao, N, A)
    for pt in (Co, Cm, P3):
        pt.v2pt_theory(P2, N, C)
    for pt in (Dm, Do, P4):
        pt.v2pt_theory(P3, N, D)
    holonomic = (P4.pos_from(O) - P1.pos_from(O)).to_matrix(N)

    bodies = (
        me.RigidBody('lever', masscenter=Ao, frame=A, mass=mA, inertia=me.Inertia(
            me.inertia(A, mA / 12 * lA**2, mA / 2 * lA**2, mA / 12 * lA**2), Ao)),
        me.RigidBody('upper arm', masscenter=Co, frame=C, mass=mC, inertia=me.Inertia(
            me.inertia(C, mC / 12 * lC**2, mC / 12 * lC**2, mC / 2 * lC**2), Co)),
        me.RigidBody('lower arm', masscenter=Do, frame=D, mass=mD, inertia=me.Inertia(
            me.inertia(D, mD / 12 * lD**2, mD / 12 * lD**2, mD / 2 * lD**2), Do)),
    )
    act_b = bm.FirstOrderActivationDeGroote2016.with_defaults('biceps')
    biceps = bm.MusculotendonDeGroote2016.with_defaults(
        'biceps', me.LinearPathway(Cm, Dm), act_b)
    act_t = bm.FirstOrderActivationDeGroote2016.with_defaults('triceps')
    triceps = bm.MusculotendonDeGroote2016.with_defaults(
        'triceps', WrappingPathway(Cm, Dm, P3, B.y, -C.z, D.z, r, q4), act_t)
    loads = (biceps.to_loads() + triceps.to_loads()
             + [me.Torque(A, (-k * q1 - c * u1) * N.z),
                me.Force(bodies[1], mC * g * N.z), me.Force(bodies[2], mD * g * N.z)])

    kane = me.KanesMethod(
        N, (q1,), (u1,),
        kd_eqs=(u1 - q1.diff(), u2 - q2.diff(), u3 - q3.diff(), u4 - q4.diff()),
        q_dependent=(q2, q3, q4), configuration_constraints=holonomic,
        velocity_constraints=holonomic.diff(me.dynamicsymbols._t),
        u_dependent=(u2, u3, u4))
    kane.kanes_equations(bodies, loads)
    dadt = biceps.rhs().col_join(triceps.rhs())
    p = sm.Matrix([dx, dy, dz, lA, lC, lD, mA, mC, mD, g, k, c, r,
                   biceps.F_M_max, biceps.l_M_opt, biceps.l_T_slack,
                   triceps.F_M_max, triceps.l_M_opt, triceps.l_T_slack])
    a = biceps.x.col_join(triceps.x)
    e = biceps.r.col_join(triceps.r)
    return kane, dadt, holonomic, a, e, p


P_VALS = np.array([0.31, 0.15, -0.31, 0.2, 0.3, 0.3, 1.0, 2.3, 1.7, 9.81, 5.0, 0.5, 0.03,
                   500.0, 0.6 * 0.3, 0.55 * 0.3, 500.0, 0.6 * 0.3, 0.65 * 0.3])


def excitation(t):
    """The tutorial's biceps pulse: 0.8 on [0.5, 1.5]."""
    return np.array([0.8, 0.0]) if 0.5 <= t <= 1.5 else np.array([0.0, 0.0])


def best(f, repeat):
    """Best wall time of ``repeat`` calls of ``f`` and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeat', type=int, default=3, help='repetitions per stage (best is kept)')
    args = ap.parse_args()
    print(f'python {sys.version.split()[0]}, sympy {sm.__version__}, numpy {np.__version__}')

    t_derive, (kane, dadt, holonomic, a, e, p) = best(derive, 1)
    print(f'derive (Kane, 2 muscles, 3 constraints): {t_derive:.3f} s')
    q, u = kane.q, kane.u

    def lam():
        return (sm.lambdify((q, u, a, e, p), (kane.mass_matrix, kane.forcing, dadt), cse=True),
                sm.lambdify((q, p), holonomic, cse=True))
    t_lam, (eval_diffeq, eval_holonomic) = best(lam, 1)
    print(f'lambdify (M_d, g_d, da/dt) and constraints, cse=True: {t_lam:.3f} s')

    q0 = np.deg2rad([5.0, -10.0, 0.0, 75.0])

    def init():
        qv = q0.copy()
        qv[1:] = fsolve(lambda z: eval_holonomic((qv[0], *z), P_VALS).squeeze(), qv[1:])
        return qv
    t_init, qv = best(init, args.repeat)
    print(f'fsolve initial configuration: {t_init * 1e3:.3f} ms, q [deg] = {np.rad2deg(qv)}')
    x0 = np.hstack((qv, np.zeros(6)))

    def rhs(t, x):
        m, f, ad = eval_diffeq(x[0:4], x[4:8], x[8:10], excitation(t), P_VALS)
        return np.hstack((x[4:8], np.linalg.solve(m, f).squeeze(), ad.squeeze()))

    n = 2000
    per = min(timeit.repeat(lambda: rhs(1.0, x0), number=n, repeat=args.repeat)) / n
    per_mf = min(timeit.repeat(lambda: eval_diffeq(x0[0:4], x0[4:8], x0[8:10], np.array([0.8, 0.0]),
                                                   P_VALS), number=n, repeat=args.repeat)) / n
    print(f'(M_d, g_d, da/dt) lambdified evaluation: {per_mf * 1e6:.2f} us')
    print(f'rhs (eval + numpy.linalg.solve): {per * 1e6:.2f} us')

    ts = np.linspace(0.0, 3.0, 301)
    # the tight reference trajectory of the same run (DOP853 at 1e-12, tests/data), when present
    ref_path = pathlib.Path(__file__).resolve().parents[2] / 'tests' / 'data' / 'arm_lever_checks.json'
    ref = None
    if ref_path.exists():
        sc = next(s for s in json.loads(ref_path.read_text())['scenarios']
                  if s['name'] == 'biceps_pulse')
        if np.allclose(sc['t_eval'], ts):
            ref = np.array(sc['x'])
    sims = []
    for label, kw in (('tutorial tolerances rtol=1e-3 atol=1e-6', {}),
                      ('rtol=1e-6 atol=1e-8', {'rtol': 1e-6, 'atol': 1e-8})):
        t_sim, sol = best(lambda: solve_ivp(rhs, (0.0, 3.0), x0, t_eval=ts, **kw), args.repeat)
        sims.append(t_sim)
        err = '' if ref is None else f', max error {np.max(np.abs(sol.y.T - ref)):.3e}'
        print(f'solve_ivp RK45 biceps_pulse 3 s ({label}): {t_sim * 1e3:.1f} ms, nfev {sol.nfev}, '
              f'status {sol.status}, q1(3) = {sol.y[0, -1]:.8f}{err}')
    print(f'total as the tutorial runs it (derive + lambdify + fsolve + simulation): '
          f'{t_derive + t_lam + t_init + sims[0]:.3f} s')


if __name__ == '__main__':
    main()
