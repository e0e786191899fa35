"""The tutorial's 3 s ``biceps_pulse`` run with CasADi's CVODES integrator, for issue #9's
comparison (``benches/compare/run_all.py`` runs it beside SciPy, diffsol and Sinew)::

    pip install casadi sympy numpy
    python3 benches/compare/casadi_tutorial.py [--repeat N] [--json]

The explicit ODE ``ẋ = M⁻¹F`` comes from the same SymPy expressions Sinew imports
(``tests/data/arm_lever.json``, via ``arm_lever_model.explicit_rhs``: parameters folded, CSE, the
4 × 4 solve unrolled) and becomes a CasADi ``SX`` graph with the two excitations as integrator
parameters. Each constant-input segment ([0, 0.5], [0.5, 1.5], [1.5, 3] s) is one CVODES call
(BDF, Newton with CasADi's exact Jacobian) from the previous segment's end state, as the
reference trajectory was integrated. Reported: max abs error over the 301 samples and 10 states
against the reference (``tests/data/arm_lever_checks.json``, DOP853 at 1e-12) and the median
wall time of one simulation (the three integrator calls; building the graph and the integrators
is excluded). Tolerances: a scan of ``rtol`` (``atol = rtol / 100``) and the like-for-like
``rtol = 1e-6, atol = 1e-8``.
"""
import casadi as ca
import numpy as np
import sympy as sm

import arm_lever_model as alm

FUNCS = {sm.sin: ca.sin, sm.cos: ca.cos, sm.exp: ca.exp, sm.log: ca.log, sm.tanh: ca.tanh,
         sm.asin: ca.asin, sm.Abs: ca.fabs}


def to_casadi(e, env):
    """The ``SX`` of SymPy expression ``e``; ``env`` maps SymPy symbols to ``SX``."""
    if e in env:
        return env[e]
    if e.is_Number:
        return ca.SX(float(e))
    if e.is_Add:
        out = to_casadi(e.args[0], env)
        for t in e.args[1:]:
            out = out + to_casadi(t, env)
        return out
    if e.is_Mul:
        out = to_casadi(e.args[0], env)
        for t in e.args[1:]:
            out = out * to_casadi(t, env)
        return out
    if e.is_Pow:
        base, ex = to_casadi(e.base, env), e.exp
        if ex == -1:
            return 1 / base
        if ex == sm.Rational(1, 2):
            return ca.sqrt(base)
        if ex.is_Integer:
            return ca.constpow(base, int(ex))
        return base ** to_casadi(ex, env)
    if e.func in FUNCS:
        return FUNCS[e.func](*[to_casadi(a, env) for a in e.args])
    raise TypeError(f'no CasADi translation for {e.func}')


def build(model):
    """``(x, r, xdot)`` as ``SX``."""
    x = ca.SX.sym('x', 10)
    r = ca.SX.sym('r', 2)
    env = {s: x[i] for i, s in enumerate(model.x)}
    env.update({s: r[i] for i, s in enumerate(model.r)})
    assignments, xdot = alm.explicit_rhs(model)
    for s, e in assignments:
        env[s] = to_casadi(e, env)
    return x, r, ca.vertcat(*[to_casadi(e, env) for e in xdot])


def simulator(x, r, xdot, sc, rtol, atol):
    """A function running the scenario: one CVODES integrator per constant-input segment."""
    t_eval = np.array(sc['t_eval'])
    steps = []
    for t0, t1, rv in alm.segments(sc):
        grid = t_eval[(t_eval > t0) & (t_eval <= t1 + 1e-12)]
        f = ca.integrator('seg', 'cvodes', {'x': x, 'p': r, 'ode': xdot}, t0, list(grid),
                          {'reltol': rtol, 'abstol': atol, 'max_num_steps': 100000})
        steps.append((f, rv))

    def run():
        xs = [np.array(sc['initial_state'])]
        x0 = xs[0]
        for f, rv in steps:
            out = np.array(f(x0=x0, p=rv)['xf'])
            xs.extend(out.T)
            x0 = out[:, -1]
        return np.array(xs)
    return run


def main():
    args = alm.arguments(__doc__).parse_args()
    model = alm.Model()
    sc = alm.scenario('biceps_pulse')
    x, r, xdot = build(model)
    rows = alm.scan('casadi cvodes', lambda rtol, atol: simulator(x, r, xdot, sc, rtol, atol),
                    args.repeat, sc)
    alm.report(f'casadi {ca.__version__}, biceps_pulse 3 s, {args.repeat} timed runs (median)',
               {'casadi': ca.__version__}, rows, args.json)


if __name__ == '__main__':
    main()
