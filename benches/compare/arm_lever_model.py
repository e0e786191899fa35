"""The tutorial's arm-and-lever model read back into SymPy from ``tests/data/arm_lever.json``
(``sympy-ode/1``: every expression a ``sympy.srepr`` string), with the states, inputs, parameters
and time replaced by plain symbols, and the reference trajectories of
``tests/data/arm_lever_checks.json``. Shared by the comparison scripts in this directory, so that
SymPy's C, CasADi and diffsol all start from exactly the expressions Sinew imports.
"""
import json
import pathlib

import numpy as np
import sympy as sm

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODEL = ROOT / 'tests' / 'data' / 'arm_lever.json'
CHECKS = ROOT / 'tests' / 'data' / 'arm_lever_checks.json'


class Model:
    """``M(t, x, r, p) ẋ = F(t, x, r, p)`` of the tutorial with plain symbols.

    Attributes: ``t`` (time symbol), ``x`` (10 state symbols), ``r`` (2 input symbols), ``p``
    (19 parameter symbols), ``mass_matrix`` (10 × 10 ``sympy.Matrix``), ``forcing`` (10 × 1),
    ``parameter_values``, ``initial_state`` and ``names`` (the state, input and parameter names
    of the file, in order).
    """

    def __init__(self, path=MODEL):
        doc = json.loads(pathlib.Path(path).read_text())
        self.doc = doc
        self.t = sm.Symbol('t')
        states = [sm.sympify(s) for s in doc['states']]
        inputs = [sm.sympify(s) for s in doc['inputs']]
        params = [sm.sympify(s) for s in doc['parameters']]
        self.names = {
            'states': [s.func.__name__ for s in states],
            'inputs': [s.func.__name__ for s in inputs],
            'parameters': [s.name for s in params],
        }
        # Plain symbols (no assumptions, like the states after `sympify`): with `real=True`,
        # rebuilding the trees would fold `sqrt(y**2)` to `Abs(y)`, which the file does not say.
        self.x = sm.symbols(f'x0:{len(states)}')
        self.r = sm.symbols(f'r0:{len(inputs)}')
        self.p = sm.symbols(f'p0:{len(params)}')
        sub = dict(zip(states, self.x))
        sub.update(zip(inputs, self.r))
        sub.update(zip(params, self.p))
        sub[sm.sympify(doc['time'])] = self.t

        def conv(s):
            return sm.sympify(s).xreplace(sub)
        self.mass_matrix = sm.Matrix([[conv(e) for e in row] for row in doc['mass_matrix']])
        self.forcing = sm.Matrix([conv(e) for e in doc['forcing']])
        self.parameter_values = np.array(doc['parameter_values'], dtype=float)
        self.initial_state = np.array(doc['initial_state'], dtype=float)


def scenario(name='biceps_pulse', path=CHECKS):
    """The named reference trajectory of the checks file (DOP853 at rtol = atol = 1e-12, each
    constant-input segment integrated separately; see ``tests/data`` README section 3)."""
    doc = json.loads(pathlib.Path(path).read_text())
    for s in doc['scenarios']:
        if s['name'] == name:
            return s
    raise KeyError(f'no scenario {name!r} in {path}')


def segments(sc):
    """``[(t0, t1, r), ...]``: the constant-input segments of a scenario's piecewise-constant
    schedule over its ``t_span``."""
    t0, t1 = sc['t_span']
    breaks = [b for b in sc['input_schedule']['breaks'] if t0 < b < t1]
    values = sc['input_schedule']['values']
    edges = [t0] + breaks + [t1]
    return [(edges[i], edges[i + 1], np.array(values[i], dtype=float))
            for i in range(len(edges) - 1)]


def timed(f, repeat):
    """Median wall time of ``repeat`` calls of ``f`` (after one warm-up call) and the last
    result."""
    import time
    f()
    times, out = [], None
    for _ in range(repeat):
        s = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - s)
    return float(np.median(times)), out


# Row order of the elimination in `explicit_rhs`: the partial-pivoting order of LU on M_d at the
# 20 check points and along the reference trajectories (Kane's row 4 has a tiny u1 coefficient,
# 0.0033, so it is eliminated last).
PIVOT_ROWS = (1, 3, 2, 0)


def explicit_rhs(model, parameter_values=None):
    """The explicit ODE ``ẋ = M⁻¹F`` of the tutorial as straight-line code.

    ``M = blockdiag(I_4, M_d, I_2)``, so ``ẋ = [u; M_d⁻¹ g_d; g_a]``. The parameters are replaced
    by their values (``parameter_values``, default the model's) so that every parameter-only
    subexpression (both ``asin`` calls included) folds to a constant, as Sinew's hoisted prelude
    does; the excitations ``r`` stay symbols. ``M_d``, ``g_d`` and ``g_a`` go through
    ``sympy.cse``; the 4 × 4 solve is Gaussian elimination in the fixed row order
    ``PIVOT_ROWS``, each step a new intermediate.

    Returns ``(assignments, xdot)``: a list of ``(symbol, expression)`` in evaluation order and
    the 10 right-hand-side expressions, both in terms of ``model.x``, ``model.r`` and earlier
    assignment symbols.
    """
    pv = model.parameter_values if parameter_values is None else parameter_values
    num = {s: sm.Float(float(v)) for s, v in zip(model.p, pv)}
    mass = model.mass_matrix.xreplace(num)
    forcing = model.forcing.xreplace(num)
    ident = [i for i in range(10) if i not in range(4, 8)]
    assert all(mass[i, j] == (1 if i == j else 0) for i in ident for j in range(10)), \
        'rows 0-3 and 8-9 of M are not identity rows'
    assert all(mass[i, j] == 0 for i in range(4, 8) for j in ident), 'M is not block diagonal'
    assert model.t not in set().union(*(e.free_symbols for e in list(mass) + list(forcing))), \
        'the model is not autonomous'
    md = [mass[i, j] for i in range(4, 8) for j in range(4, 8)]
    rest = [forcing[i] for i in range(10)]
    repl, reduced = sm.cse(md + rest, symbols=sm.numbered_symbols('w'))
    assignments = list(repl)
    a = [list(reduced[4 * i:4 * i + 4]) for i in range(4)]
    b = list(reduced[16 + 4:16 + 8])
    counter = iter(sm.numbered_symbols('s'))

    def bind(e):
        if e.is_Atom:
            return e
        s = next(counter)
        assignments.append((s, e))
        return s
    rows = list(PIVOT_ROWS)
    # Forward elimination: column k is eliminated with row rows[k].
    for k in range(4):
        pk = rows[k]
        inv = bind(1 / a[pk][k])
        for i in rows[k + 1:]:
            f = bind(a[i][k] * inv)
            for j in range(k + 1, 4):
                a[i][j] = bind(a[i][j] - f * a[pk][j])
            b[i] = bind(b[i] - f * b[pk])
        a[pk][k] = inv
    # Back substitution.
    sol = [None] * 4
    for k in reversed(range(4)):
        pk = rows[k]
        acc = b[pk] - sum(a[pk][j] * sol[j] for j in range(k + 1, 4))
        sol[k] = bind(acc * a[pk][k])
    xdot = list(reduced[16:20]) + sol + list(reduced[16 + 8:16 + 10])
    return assignments, xdot


# rtol values of the tolerance scans (atol = rtol / 100), one 1-2-5 grid for every tool, so that
# comparisons at equal accuracy pick from equally fine work-precision curves; 1e-6 with 1e-8 is
# Sinew's default.
RTOLS = (1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8,
         2e-8, 1e-8)


def arguments(doc):
    """The command-line parser shared by the comparison scripts (``doc``: the script's
    docstring)."""
    import argparse
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument('--repeat', type=int, default=21, help='timed runs (median reported)')
    ap.add_argument('--json', action='store_true', help='print one JSON object')
    return ap


def scan(tool, simulator, repeat, sc):
    """Runs ``simulator(rtol, atol)()`` (which returns the 301 × 10 samples) at each tolerance of
    ``RTOLS``: rows with the median time of ``repeat`` runs and the max abs error against the
    scenario's reference."""
    ref = np.array(sc['x'])
    rows = []
    for rtol in RTOLS:
        t, xs = timed(simulator(rtol, rtol / 100), repeat)
        rows.append({'tool': tool, 'rtol': rtol, 'atol': rtol / 100, 'time_s': t,
                     'error': float(np.max(np.abs(xs - ref)))})
    return rows


def report(header, versions, rows, as_json):
    """Prints the rows as one JSON object (``{**versions, 'runs': rows}``) or as text."""
    if as_json:
        print(json.dumps({**versions, 'runs': rows}))
        return
    print(header)
    for row in rows:
        print(f"{row['tool']} rtol {row['rtol']:.0e} atol {row['atol']:.0e}: "
              f"{row['time_s'] * 1e3:8.3f} ms, max abs error {row['error']:.2e}")
