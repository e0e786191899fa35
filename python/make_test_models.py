"""Generate Sinew's SymPy test models with reference values.

Writes, for each model, ``NAME.json`` (``sympy-ode/1``, by ``sinew_export``)
and ``NAME_checks.json`` (``sympy-ode-checks/1``) into ``tests/data/models/``
(or the directory given as the first argument)::

    python3 python/make_test_models.py [OUTDIR]

Models
------
``stiff_arm``
    A one-link arm (``KanesMethod``) hanging under gravity with joint
    damping, actuated by ``MusculotendonDeGroote2016`` with an elastic tendon
    (``FIBER_LENGTH_EXPLICIT``, state ``l_M_tilde``) and
    ``FirstOrderActivationDeGroote2016``: states ``q, u, l_M_tilde, a``.  The
    tendon makes it stiff (Jacobian eigenvalues about -3e3 next to -1.5 ± 4i,
    stored in the checks file).
``contact``
    A mass dropped on a Hunt-Crossley ground contact: ``Piecewise`` on the
    penetration, ``Max`` to keep the contact force compressive,
    ``Heaviside(t - t_on, 1)`` switching on a thrust saturated with
    ``Min``/``Max``, quadratic drag with ``Abs``, ``sign`` in an output.
``all_functions``
    Four states using every function the Sinew core supports (sin cos tan
    asin acos atan sinh cosh tanh asinh acosh atanh exp log Abs sign Min Max
    atan2 sqrt Heaviside Piecewise) and the constants pi, E, a Rational and
    a 103-bit Float.

Reference values
----------------
Points: float64 values from ``lambdify`` (NumPy, ``cse=True``) and a
``reference`` from the exact expression trees with the float64 arguments
substituted as exact rationals, evaluated by ``evalf(50)`` and rounded to
float64; ``xdot`` by mpmath LU at 50 digits.  Each point also has
``condition`` (not part of the checks format): for every entry of
``mass_matrix``, ``forcing`` and ``outputs`` its condition number kappa with
respect to relative perturbations of all the arguments; float64 evaluation
cannot be trusted beyond about kappa * 2**-53 (``stiff_arm``'s fiber-length
rate, an inverse force-velocity curve fed by the steep tendon curve, reaches
kappa ~ 1e5).  ``points_crosscheck`` records the 50- vs 70-digit agreement
and the float64 vs reference differences, also relative to kappa * 2**-53.

Trajectories: ``solve_ivp`` DOP853, rtol = atol = 1e-12, of
``numpy.linalg.solve(M, F)``, each constant-input segment integrated
separately and, inside a segment, restarted at every zero crossing of the
model's switching functions (the arguments of its ``Piecewise``, ``Max``,
``Min``, ``Abs``, ``Heaviside`` where they vary along the path), located by
SciPy's event root finding, so that every integration step sees a smooth
right-hand side.  ``crosscheck`` gives the max abs difference to Radau
(rtol 1e-10, atol 1e-12) and to DOP853 at rtol = atol = 1e-13.
"""
import json
import os
import sys
import time as _time

import mpmath
import numpy as np
import scipy
import sympy as sm
import sympy.physics.biomechanics as bm
import sympy.physics.mechanics as me
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sinew_export import export, load  # noqa: E402

t = me.dynamicsymbols._t
REF_DIGITS = 50
CHECK_DIGITS = 70


# ---------------------------------------------------------------- models

def stiff_arm():
    """One-link arm with an elastic-tendon musculotendon (Kane)."""
    q, u = me.dynamicsymbols('q u', real=True)
    m, l, g, d, c = sm.symbols('m l g d c', positive=True)
    N, A = me.ReferenceFrame('N'), me.ReferenceFrame('A')
    A.orient_axis(N, q, N.z)
    A.set_ang_vel(N, u * N.z)
    O = me.Point('O')
    O.set_vel(N, 0)
    P = O.locatenew('P', l * A.x)
    P.v2pt_theory(O, N, A)
    origin = O.locatenew('origin', d * N.y)
    origin.set_vel(N, 0)
    insertion = O.locatenew('insertion', l / 2 * A.x)
    insertion.v2pt_theory(O, N, A)
    pathway = me.LinearPathway(origin, insertion)
    act = bm.FirstOrderActivationDeGroote2016.with_defaults('flexor')
    mt = bm.MusculotendonDeGroote2016.with_defaults(
        'flexor', pathway, act,
        musculotendon_dynamics=bm.MusculotendonFormulation.FIBER_LENGTH_EXPLICIT)
    loads = mt.to_loads() + [me.Force(P, -m * g * N.y), me.Torque(A, -c * u * N.z)]
    kane = me.KanesMethod(N, [q], [u], kd_eqs=[q.diff() - u])
    kane.kanes_equations([me.Particle('bob', P, m)], loads)
    l_T_slack, F_M_max, l_M_opt = mt.p
    pv = {m: 1.0, l: 0.4, g: 9.81, d: 0.3, c: 0.5,
          l_T_slack: 0.33, F_M_max: 100.0, l_M_opt: 0.15}
    outputs = {'F_T': -mt.force, 'l_MT': pathway.length,
               'v_MT': pathway.extension_velocity}
    q0, a0 = -1.2, 0.05
    data = export(None, name='stiff_arm', kane=kane, musculotendons=[mt],
                  parameter_values=pv, outputs=outputs,
                  initial_state={q: q0, mt.x[0]: 1.1, mt.x[1]: a0})
    # Start with the fiber in equilibrium with the tendon (d l_M_tilde/dt = 0).
    rhs = Numeric(load(data))

    def fiber_rate(lm):
        return rhs.xdot(0.0, [q0, 0.0, lm, a0], [a0])[2]

    data['initial_state'][2] = brentq(fiber_rate, 1.0, 1.2, xtol=1e-15, rtol=1e-15)
    return dict(
        data=data,
        # Off equilibrium the fiber velocity (an inverse force-velocity curve, sinh of a
        # large argument) is so ill-conditioned that float64 itself loses digits: sample
        # the points near the 'pulse' trajectory instead, as a simulation sees the model.
        point_ranges=dict(near=('pulse', [0.1, 0.2, 0.003, 0.02]), r=[(0, 1)], t=(0, 0)),
        switches=[],
        scenarios=[
            dict(name='rest', t_span=[0.0, 1.0], samples=101, breaks=[], values=[[a0]]),
            dict(name='pulse', t_span=[0.0, 1.5], samples=151, breaks=[0.2, 0.6],
                 values=[[a0], [0.4], [a0]]),
        ],
    )


def contact():
    """Mass on a Hunt-Crossley ground contact with a switched thrust."""
    y, v, thrust = me.dynamicsymbols('y v thrust')
    m, g, k, cd, c_air, F_max, t_on = sm.symbols('m g k c_d c_air F_max t_on')
    F_contact = sm.Piecewise(
        (sm.Max(0, k * (-y) ** sm.Rational(3, 2) * (1 - cd * v)), y < 0), (0, True))
    F_thrust = F_max * sm.Min(1, sm.Max(0, thrust)) * sm.Heaviside(t - t_on, 1)
    F_drag = -c_air * v * sm.Abs(v)
    data = export(
        None, name='contact', states=[y, v],
        rhs=[v, (F_contact + F_thrust + F_drag) / m - g],
        inputs=[thrust],
        parameter_values={m: 1.0, g: 9.81, k: 2.0e4, cd: 0.8, c_air: 0.05,
                          F_max: 25.0, t_on: 0.35},
        initial_state={y: 0.3},
        outputs={'contact_force': F_contact, 'thrust_force': F_thrust,
                 'energy': m * g * y + m * v ** 2 / 2, 'direction': sm.sign(v)})
    return dict(
        data=data,
        point_ranges=dict(x=[(-0.02, 0.3), (-3, 3)], r=[(-0.5, 1.5)], t=(0, 1)),
        # Zero crossings that make the right-hand side non-smooth along a path.
        switches=[y, 1 - cd * v, v, t - t_on],
        scenarios=[
            dict(name='drop', t_span=[0.0, 1.0], samples=101, breaks=[], values=[[0.0]]),
            dict(name='hop', t_span=[0.0, 1.5], samples=151, breaks=[0.6, 0.8],
                 values=[[0.0], [1.3], [0.2]]),
        ],
    )


def all_functions():
    """Every function of the core, in a bounded four-state system."""
    x1, x2, x3, x4, r = me.dynamicsymbols('x1 x2 x3 x4 r')
    w, b, a = sm.symbols('w b a')
    third = sm.Rational(1, 3)
    fine = sm.Float('0.1', 30)  # written with precision=103
    rhs = [
        x2,
        -w ** 2 * sm.sin(x1) - b * x2 + a * sm.atan(x3) + fine * r * sm.cos(sm.pi * t / 2)
        + sm.Rational(1, 20) * sm.Piecewise((x1, x1 < sm.Rational(1, 2)),
                                            (sm.Rational(1, 2) + third * (x1 - sm.Rational(1, 2)), True)),
        -x3 + sm.asin(sm.tanh(x1) / 2) / 2 + sm.acos(sm.tanh(x2) / 3) / 4
        + sm.sinh(x4 / 4) / 10 - sm.asinh(x4) / 10 + sm.Min(x3, sm.Rational(1, 5)) / 10
        + sm.atanh(sm.tanh(x3) / 2) / 20 + sm.Heaviside(x1 - sm.Rational(1, 5)) / 20,
        -2 * x4 + sm.log(3 + sm.cos(x1)) / 5 + sm.sqrt(1 + x2 ** 2) / 5
        + sm.acosh(2 + x1 ** 2) / 20 + sm.tan(sm.tanh(x4) / 2) / 10
        + sm.exp(-x1 ** 2) / 10 + sm.cosh(x3 / 3) / 20 + sm.atan2(x2, 2 + sm.cos(x1)) / 10
        + sm.Max(x4, -sm.Rational(1, 10)) / 10 + sm.Abs(x2) * x2 / 50
        + sm.sign(3 + sm.sin(x3)) * sm.E / 100,
    ]
    outputs = {
        'sign_x2': sm.sign(x2),
        'heaviside_x1': sm.Heaviside(x1),
        'heaviside_x1_h0_1': sm.Heaviside(x1, 1),
        'min3': sm.Min(x1, x2, x3),
        'max3': sm.Max(x1, x2, x3),
        'abs_x4': sm.Abs(x4),
        'piecewise3': sm.Piecewise((x1, x2 > 1), (x3, x2 >= 0), (x4, x2 <= -1), (-x1, True)),
        'energy': x2 ** 2 / 2 + w ** 2 * (1 - sm.cos(x1)),
    }
    data = export(None, name='all_functions', states=[x1, x2, x3, x4], rhs=rhs,
                  inputs=[r], parameter_values={w: 2.0, b: 0.3, a: 0.5},
                  initial_state={x1: 1.0, x2: 0.0, x3: 0.1, x4: -0.05},
                  outputs=outputs)
    return dict(
        data=data,
        point_ranges=dict(x=[(-2, 2), (-2, 2), (-1, 1), (-1, 1)], r=[(-1, 1)], t=(0, 4)),
        switches=[x1 - sm.Rational(1, 2), x3 - sm.Rational(1, 5), x1 - sm.Rational(1, 5),
                  x4 + sm.Rational(1, 10), x2],
        scenarios=[
            dict(name='swing', t_span=[0.0, 4.0], samples=201, breaks=[], values=[[0.0]]),
            dict(name='driven', t_span=[0.0, 4.0], samples=201, breaks=[1.0, 2.5],
                 values=[[0.0], [1.0], [-0.5]]),
        ],
    )


MODELS = [stiff_arm, contact, all_functions]


# ------------------------------------------------------------ evaluation

class Numeric:
    """float64 and high-precision evaluation of a model read back with
    ``load`` (so the checks test exactly what the file says)."""

    def __init__(self, doc):
        self.doc = doc
        self.t = doc['time']
        self.x, self.r, self.p = doc['states'], doc['inputs'], doc['parameters']
        self.M = doc['mass_matrix']
        self.F = sm.Matrix(doc['forcing'])
        self.names = list(doc.get('outputs', {}))
        self.O = sm.Matrix([doc['outputs'][k] for k in self.names]) if self.names else None
        self.pv = np.array(doc['parameter_values'], dtype=float)
        args = (self.t, self.x, self.r, self.p)
        self._M = sm.lambdify(args, self.M, modules='numpy', cse=True)
        self._F = sm.lambdify(args, self.F, modules='numpy', cse=True)
        self._O = sm.lambdify(args, self.O, modules='numpy', cse=True) if self.names else None
        self.nfev = 0

    def xdot(self, tt, x, r, p=None):
        p = self.pv if p is None else p
        self.nfev += 1
        with np.errstate(all='ignore'):
            M = np.asarray(self._M(tt, x, r, p), dtype=float)
            F = np.asarray(self._F(tt, x, r, p), dtype=float).ravel()
        return np.linalg.solve(M, F)

    def float64(self, tt, x, r):
        with np.errstate(all='ignore'):
            M = np.asarray(self._M(tt, x, r, self.pv), dtype=float)
            F = np.asarray(self._F(tt, x, r, self.pv), dtype=float).ravel()
            O = (np.asarray(self._O(tt, x, r, self.pv), dtype=float).ravel()
                 if self.names else [])
        return dict(mass_matrix=M.tolist(), forcing=F.tolist(),
                    xdot=np.linalg.solve(M, F).tolist(),
                    outputs={k: float(v) for k, v in zip(self.names, O)})

    def outputs(self, tt, x, r):
        if not self.names:
            return []
        with np.errstate(all='ignore'):
            return np.asarray(self._O(tt, x, r, self.pv), dtype=float).ravel()

    def exact(self, tt, x, r, digits, p=None, exact_args=False):
        """Values at ``digits`` significant digits (mpmath numbers), from the
        exact trees with the float64 arguments as exact rationals (or, with
        ``exact_args``, the arguments as given: mpmath numbers)."""
        p = self.pv if p is None else p
        num = (lambda v: sm.Float(v, digits + 10)) if exact_args else (lambda v: sm.Rational(float(v)))
        subs = {self.t: num(tt)}
        for syms, vals in ((self.x, x), (self.r, r), (self.p, p)):
            subs.update({s: num(v) for s, v in zip(syms, vals)})

        def ev(e):
            val = substitute(sm.sympify(e), subs).evalf(digits)
            if not val.is_Number:
                raise ValueError(f'not numeric after substitution: {val}')
            return mpmath.mpf(val)

        with mpmath.workdps(digits):
            n = len(self.x)
            M = mpmath.matrix([[ev(self.M[i, j]) for j in range(n)] for i in range(n)])
            F = mpmath.matrix([ev(f) for f in self.F])
            xdot = mpmath.lu_solve(M, F)
            O = [ev(o) for o in self.O] if self.names else []
        return M, F, xdot, O


def substitute(e, subs):
    """``e.xreplace(subs)``, except that a ``Piecewise`` is resolved before its
    branches are built: an untaken branch may be undefined at the point
    (``(-y)**(3/2)`` for ``y > 0``) and must not be evaluated."""
    if e in subs:
        return subs[e]
    if isinstance(e, sm.Piecewise):
        for expr, cond in e.args:
            c = substitute(cond, subs)
            if c == sm.true:
                return substitute(expr, subs)
            if c != sm.false:
                raise ValueError(f'undecided condition {c}')
        return sm.nan
    if not e.args:
        return e
    return e.func(*[substitute(a, subs) for a in e.args])


def condition(num, tt, x, r, digits=REF_DIGITS):
    """Condition number of every entry of M, F and the outputs with respect to
    relative perturbations of all arguments (t, x, r, p):
    kappa = sum_v |v * d(entry)/dv| / |entry|, by central differences with
    step 1e-20 * v at ``digits`` digits.  A float64 evaluation of an entry
    cannot be expected to be more accurate than about kappa * 2**-53."""
    args = [tt] + list(x) + list(r) + list(num.pv)
    n, nx, nr = len(x), len(x), len(r)

    def values(a):
        M, F, _, O = num.exact(a[0], a[1:1 + nx], a[1 + nx:1 + nx + nr], digits,
                               p=a[1 + nx + nr:], exact_args=True)
        return [M[i, j] for i in range(n) for j in range(n)] + list(F) + list(O)

    with mpmath.workdps(digits):
        exact_args = [mpmath.mpf(v) for v in args]
        base = values(exact_args)
        acc = [mpmath.mpf(0)] * len(base)
        for k, v in enumerate(exact_args):
            if v == 0:
                continue
            h = v * mpmath.mpf('1e-20')
            up, down = list(exact_args), list(exact_args)
            up[k], down[k] = v + h, v - h
            fu, fd = values(up), values(down)
            acc = [a + abs(v * (u - d) / (2 * h)) for a, u, d in zip(acc, fu, fd)]
        kappa = [float(a / abs(b)) if b != 0 else (0.0 if a == 0 else float('inf'))
                 for a, b in zip(acc, base)]
    M = [kappa[i * n:(i + 1) * n] for i in range(n)]
    F = kappa[n * n:n * n + n]
    O = dict(zip(num.names, kappa[n * n + n:]))
    return dict(mass_matrix=M, forcing=F, outputs=O)


def to_f64(M, F, xdot, O, names):
    n = len(F)
    return dict(mass_matrix=[[float(M[i, j]) for j in range(n)] for i in range(n)],
                forcing=[float(f) for f in F], xdot=[float(v) for v in xdot],
                outputs={k: float(v) for k, v in zip(names, O)})


def rel(a, b):
    """max |a - b| / |b| over entries with b != 0 (0 if both are zero)."""
    a, b = np.ravel(np.asarray(a, dtype=float)), np.ravel(np.asarray(b, dtype=float))
    nz = b != 0
    if np.any(a[~nz] != 0):
        return float('inf')
    return float(np.max(np.abs(a[nz] - b[nz]) / np.abs(b[nz]), initial=0.0))


def mp_rel(a, b):
    worst = mpmath.mpf(0)
    for x, y in zip(a, b):
        if y != 0:
            worst = max(worst, abs((x - y) / y))
    return float(worst)


def make_points(num, spec, scenarios, count=20, seed=0):
    rng = np.random.default_rng(seed)
    points, worst = [], {k: 0.0 for k in ('mass_matrix', 'forcing', 'xdot', 'outputs')}
    self_check = err_over_kappa = 0.0
    for i in range(count):
        if 'near' in spec:
            name, dx = spec['near']
            X = next(s for s in scenarios if s['name'] == name)['x']
            base = X[int(rng.integers(len(X)))]
            x = [float(b + rng.uniform(-d, d)) for b, d in zip(base, dx)]
        else:
            x = [float(rng.uniform(lo, hi)) for lo, hi in spec['x']]
        r = [float(rng.uniform(lo, hi)) for lo, hi in spec['r']]
        tt = float(rng.uniform(*spec['t']))
        f64 = num.float64(tt, x, r)
        exact = num.exact(tt, x, r, REF_DIGITS)
        ref = to_f64(*exact, num.names)
        if i < 3:  # the reference itself, against more digits
            hi = num.exact(tt, x, r, CHECK_DIGITS)
            with mpmath.workdps(CHECK_DIGITS):
                for a, b in zip(exact, hi):
                    self_check = max(self_check, mp_rel(list(a), list(b)))
        for k in worst:
            if k == 'outputs':
                a = [f64['outputs'][n] for n in num.names]
                b = [ref['outputs'][n] for n in num.names]
            else:
                a, b = f64[k], ref[k]
            worst[k] = max(worst[k], rel(a, b))
        kappa = condition(num, tt, x, r)
        for k in ('mass_matrix', 'forcing', 'outputs'):
            a, b, c = f64[k], ref[k], kappa[k]
            if k == 'outputs':
                a, b, c = ([d[nm] for nm in num.names] for d in (a, b, c))
            for ai, bi, ci in zip(np.ravel(a), np.ravel(b), np.ravel(c)):
                if bi != 0 and ci > 0:
                    err_over_kappa = max(err_over_kappa, abs(ai - bi) / abs(bi) / (ci * 2.0 ** -53))
        points.append(dict(t=tt, x=x, r=r, **f64, reference=ref, condition=kappa))
    crosscheck = {
        'reference': f'evalf({REF_DIGITS}) of the exact trees, float64 arguments as exact '
                     f'rationals; xdot by mpmath LU at {REF_DIGITS} digits',
        'reference_self_check_max_rel_diff': self_check,
        'reference_self_check': f'{REF_DIGITS} vs {CHECK_DIGITS} digits at the first 3 points, '
                                'all nonzero entries',
        'float64_vs_reference_max_rel_diff_elementwise': worst,
        'condition': 'each point\'s "condition" holds, for every entry of mass_matrix, forcing '
                     'and outputs, kappa = sum over all arguments v (t, x, r, p) of '
                     '|v * d(entry)/dv| / |entry| (central differences at 50 digits)',
        'float64_vs_reference_max_rel_diff_over_kappa_eps': err_over_kappa,
    }
    if 'near' in spec:
        xs = (f'x = X[integers(len(X))] + uniform(-d, d) with X the states of scenario '
              f'{spec["near"][0]!r} and d = {spec["near"][1]}')
    else:
        xs = f'x[i] = uniform{tuple(spec["x"])}[i]'
    sampling = (f'numpy.random.default_rng({seed}); per point, in this order: {xs}, '
                f'r[j] = uniform{tuple(spec["r"])}[j], t = uniform{tuple(spec["t"])}')
    return points, crosscheck, sampling


# ----------------------------------------------------------- integration

def integrate(num, switch_fns, t0, t1, x0, r, method, rtol, atol, t_eval):
    """One constant-input segment, restarted at switching-function zeros.
    Returns (states at t_eval, nfev, number of restarts)."""
    def f(tt, x):
        return num.xdot(tt, x, r)

    def side(i, tt, x):
        """Sign of switching function i at (tt, x); where it is zero, its sign
        just ahead along the flow."""
        s = np.sign(switch_fns[i](tt, x, r, num.pv))
        if s == 0:
            h = 1e-9 * (t1 - t0)
            s = np.sign(switch_fns[i](tt + h, x + h * f(tt, x), r, num.pv))
        return s

    out = np.empty((len(t_eval), len(x0)))
    done = np.zeros(len(t_eval), dtype=bool)
    tt, x, nfev, restarts = t0, np.array(x0, dtype=float), 0, 0
    sides = [side(i, tt, x) for i in range(len(switch_fns))]
    while True:
        events = []
        for i, g in enumerate(switch_fns):
            def ev(s, y, g=g):
                return float(g(s, y, r, num.pv))
            ev.terminal = True
            ev.direction = -sides[i] if sides[i] != 0 else 0
            events.append(ev)
        before = num.nfev
        sol = solve_ivp(f, (tt, t1), x, method=method, rtol=rtol, atol=atol,
                        events=events or None, dense_output=True)
        nfev += num.nfev - before
        if sol.status < 0:
            raise RuntimeError(sol.message)
        end = sol.t[-1]
        sel = (~done) & (t_eval >= tt) & (t_eval <= end)
        if np.any(sel):
            out[sel] = sol.sol(t_eval[sel]).T
            done |= sel
        if sol.status == 0:
            break
        hit = [i for i, te in enumerate(sol.t_events) if len(te)]
        tt, x = end, sol.y[:, -1]
        for i in range(len(switch_fns)):
            sides[i] = -sides[i] if i in hit and sides[i] != 0 else side(i, tt, x)
        restarts += 1
    assert done.all()
    return out, nfev, restarts


def simulate(num, switches, sc, method='DOP853', rtol=1e-12, atol=1e-12):
    args = (num.t, num.x, num.r, num.p)
    switch_fns = [sm.lambdify(args, s, modules='numpy') for s in switches]
    t0, t1 = sc['t_span']
    t_eval = np.linspace(t0, t1, sc['samples'])
    edges = [t0] + list(sc['breaks']) + [t1]
    x = np.array(num.doc['initial_state'], dtype=float)
    X = np.empty((len(t_eval), len(x)))
    nfev = restarts = 0
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        sel = (t_eval >= a) & (t_eval <= b)
        te = np.concatenate([t_eval[sel], [b]])
        Y, n, rs = integrate(num, switch_fns, a, b, x, sc['values'][k], method, rtol, atol, te)
        X[sel] = Y[:-1]
        x = Y[-1]
        nfev += n
        restarts += rs
    return t_eval, X, nfev, restarts


def make_scenarios(num, switches, specs):
    out = []
    for sc in specs:
        t_eval, X, nfev, restarts = simulate(num, switches, sc)
        _, Xr, _, _ = simulate(num, switches, sc, method='Radau', rtol=1e-10, atol=1e-12)
        _, Xd, _, _ = simulate(num, switches, sc, rtol=1e-13, atol=1e-13)
        sched = lambda tt: sc['values'][int(np.searchsorted(sc['breaks'], tt, side='right'))]
        outs = np.array([num.outputs(tt, xx, sched(tt)) for tt, xx in zip(t_eval, X)])
        out.append(dict(
            name=sc['name'], t_span=sc['t_span'], t_eval=t_eval.tolist(),
            initial_state=num.doc['initial_state'],
            parameter_values=num.doc['parameter_values'],
            input_schedule=dict(type='piecewise_constant', breaks=sc['breaks'],
                                values=sc['values']),
            integrator=dict(method='DOP853', rtol=1e-12, atol=1e-12,
                            segments=len(sc['breaks']) + 1,
                            restarts_at_switches=restarts, nfev=nfev),
            t=t_eval.tolist(), x=X.tolist(),
            outputs={k: outs[:, i].tolist() for i, k in enumerate(num.names)},
            crosscheck={
                'Radau_rtol1e-10_atol1e-12_max_abs_diff': float(np.max(np.abs(Xr - X))),
                'DOP853_rtol1e-13_max_abs_diff': float(np.max(np.abs(Xd - X))),
            }))
    return out


def jacobian_eigenvalues(num, x, r, h=1e-6):
    x = np.array(x, dtype=float)
    J = np.empty((len(x), len(x)))
    for i in range(len(x)):
        e = np.zeros(len(x))
        e[i] = h * max(1.0, abs(x[i]))
        J[:, i] = (num.xdot(0.0, x + e, r) - num.xdot(0.0, x - e, r)) / (2 * e[i])
    ev = np.linalg.eigvals(J)
    return [[float(z.real), float(z.imag)] for z in sorted(ev, key=lambda z: z.real)]


def build(model, outdir):
    spec = model()
    data = spec['data']
    name = data['name']
    model_file = f'{name}.json'
    with open(os.path.join(outdir, model_file), 'w') as fh:
        json.dump(data, fh, indent=1, allow_nan=False)
        fh.write('\n')
    num = Numeric(load(os.path.join(outdir, model_file)))
    start = _time.time()
    scenarios = make_scenarios(num, spec['switches'], spec['scenarios'])
    points, crosscheck, sampling = make_points(num, spec['point_ranges'], scenarios)
    checks = {
        'format': 'sympy-ode-checks/1',
        'model_file': model_file,
        'name': name,
        'versions': {'sympy': sm.__version__, 'numpy': np.__version__,
                     'scipy': scipy.__version__, 'mpmath': mpmath.__version__},
        'parameter_values': data['parameter_values'],
        'initial_state': data['initial_state'],
        'point_sampling': sampling,
        'points': points,
        'points_crosscheck': crosscheck,
        'scenarios': scenarios,
        'switching_functions': [sm.srepr(s) for s in spec['switches']],
        'jacobian_eigenvalues_at_initial_state':
            jacobian_eigenvalues(num, data['initial_state'], spec['scenarios'][0]['values'][0]),
    }
    path = os.path.join(outdir, f'{name}_checks.json')
    with open(path, 'w') as fh:
        json.dump(checks, fh, indent=1, allow_nan=False)
        fh.write('\n')
    sizes = [os.path.getsize(os.path.join(outdir, f)) for f in (model_file, f'{name}_checks.json')]
    print(f'{name}: {sizes[0]} + {sizes[1]} bytes, {_time.time() - start:.1f} s; '
          f'f64 vs ref {crosscheck["float64_vs_reference_max_rel_diff_elementwise"]}; '
          f'ref self-check {crosscheck["reference_self_check_max_rel_diff"]:.1e}; '
          + '; '.join(f'{s["name"]}: nfev {s["integrator"]["nfev"]}, restarts '
                      f'{s["integrator"]["restarts_at_switches"]}, {s["crosscheck"]}'
                      for s in scenarios), flush=True)


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    outdir = argv[1] if len(argv) > 1 else os.path.join(here, '..', 'tests', 'data', 'models')
    os.makedirs(outdir, exist_ok=True)
    for model in MODELS:
        build(model, outdir)


if __name__ == '__main__':
    main(sys.argv)
