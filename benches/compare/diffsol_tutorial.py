"""The tutorial's 3 s ``biceps_pulse`` run with diffsol through pydiffsol, for issue #9's
comparison (``benches/compare/run_all.py`` runs it beside SciPy, CasADi and Sinew)::

    pip install pydiffsol sympy numpy
    python3 benches/compare/diffsol_tutorial.py [--repeat N] [--json] [--print-diffsl]

The explicit ODE ``ẋ = M⁻¹F`` comes from the same SymPy expressions Sinew imports
(``tests/data/arm_lever.json``, via ``arm_lever_model.explicit_rhs``: parameters folded, CSE, the
4 × 4 solve unrolled) and is written as DiffSL text, one scalar tensor per intermediate. The two
excitations and the 10 initial values are DiffSL inputs, so each constant-input segment
([0, 0.5], [0.5, 1.5], [1.5, 3] s) is one ``solve_dense`` call restarted from the previous
segment's end state (the model is autonomous, so every segment runs on local time from 0).
Solvers: ``tsit45`` (explicit, as in issue #9) and ``bdf``. Reported: max abs error over the 301
samples and 10 states against the reference (``tests/data/arm_lever_checks.json``, DOP853 at
1e-12) and the median wall time of one simulation (the three calls; the JIT compile of the
DiffSL is excluded). Tolerances: a scan of ``rtol`` (``atol = rtol / 100``), which includes the
like-for-like ``rtol = 1e-6, atol = 1e-8``.
"""
import numpy as np
import pydiffsol as ds
import sympy as sm
from sympy.printing.c import C99CodePrinter

import arm_lever_model as alm


class DiffslPrinter(C99CodePrinter):
    """C99 expressions restricted to DiffSL's grammar: ``pow``, ``sqrt``, ``exp``, ``log``,
    ``sin``, ``cos``, ``tanh``, ``abs``; numbers without C suffixes."""

    def _print_Abs(self, e):
        return f'abs({self._print(e.args[0])})'

    def _print_Rational(self, e):
        return f'({float(e.p)!r}/{float(e.q)!r})'

    def _print_Float(self, e):
        return repr(float(e))


def diffsl(model):
    """The DiffSL text of the tutorial's explicit ODE; inputs ``eb, et`` (excitations) and
    ``z0 … z9`` (initial state)."""
    assignments, xdot = alm.explicit_rhs(model)
    names = {s: sm.Symbol(f'x{i}') for i, s in enumerate(model.x)}
    names.update({model.r[0]: sm.Symbol('eb'), model.r[1]: sm.Symbol('et')})
    pr = DiffslPrinter()

    def code(e):
        return pr.doprint(e.xreplace(names))
    inputs = ['eb = 0', 'et = 0'] + [f'z{i} = 0' for i in range(10)]
    lines = ['in_i { ' + ', '.join(inputs) + ' }',
             'u_i { ' + ', '.join(f'x{i} = z{i}' for i in range(10)) + ' }']
    lines += [f'{s} {{ {code(e)} }}' for s, e in assignments]
    lines.append('F_i { ' + ', '.join(code(e) for e in xdot) + ' }')
    return '\n'.join(lines) + '\n'


def simulator(ode, sc, solver, rtol, atol):
    """A function running the scenario with ``solver``, one call per constant-input segment."""
    t_eval = np.array(sc['t_eval'])
    segs = []
    for t0, t1, rv in alm.segments(sc):
        grid = t_eval[(t_eval >= t0 - 1e-12) & (t_eval <= t1 + 1e-12)]
        segs.append((grid - t0, rv))

    def run():
        ode.ode_solver, ode.rtol, ode.atol = solver, rtol, atol
        x0 = np.array(sc['initial_state'])
        xs = [x0]
        for local, rv in segs:
            ys = ode.solve_dense(np.concatenate([rv, x0]), local).ys
            xs.extend(ys[:, 1:].T)
            x0 = ys[:, -1]
        return np.array(xs)
    return run


def main():
    ap = alm.arguments(__doc__)
    ap.add_argument('--print-diffsl', action='store_true', help='print the DiffSL and stop')
    args = ap.parse_args()
    model = alm.Model()
    text = diffsl(model)
    if args.print_diffsl:
        print(text, end='')
        return
    sc = alm.scenario('biceps_pulse')
    ode = ds.Ode(text)
    rows = []
    for name, solver in (('tsit45', ds.tsit45), ('bdf', ds.bdf)):
        rows += alm.scan(f'diffsol {name}',
                         lambda rtol, atol, solver=solver: simulator(ode, sc, solver, rtol, atol),
                         args.repeat, sc)
    alm.report(f'pydiffsol {ds.version()} (diffsol {ds.diffsol_version()}), biceps_pulse 3 s, '
               f'{args.repeat} timed runs (median)', {'pydiffsol': ds.version()}, rows, args.json)


if __name__ == '__main__':
    main()
