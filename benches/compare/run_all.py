"""Issue #9's side-by-side comparison on the tutorial's 3 s ``biceps_pulse`` run, in one run:
SciPy (``tutorial_scipy.py``, the tutorial's own pipeline), CasADi CVODES
(``casadi_tutorial.py``), diffsol tsit45 and BDF (``diffsol_tutorial.py``) and Sinew (the
``sinew`` binary). Prints a table of time per simulation, max abs error against the reference
trajectory (``tests/data/arm_lever_checks.json``) and Sinew's speed-up ratios::

    cargo build --release -j2 -p sinew-cli
    pip install sympy scipy numpy casadi pydiffsol
    python3 benches/compare/run_all.py [--repeat N] [--rounds R] [--skip-scipy]

Every tool runs at each tolerance of one 1-2-5 grid, ``rtol`` 1e-3 … 1e-8 with ``atol = rtol / 100``
(``arm_lever_model.RTOLS``). Sinew: DOPRI5, Tsit5 and DOP853 on SymPy's export and on the natively
derived model (``@tutorial``); its time is ``sinew bench``'s median of 21 warm in-process runs of ``sinew::simulate``
(states only, dense output at the 301 samples; parsing and compiling excluded, as the other tools'
model building is), its error from one ``sinew simulate``. The ratios compare Sinew with each tool
at the fastest run whose error is ≤ 1e-5 (Sinew at its own fastest such run), at equal
``rtol = 1e-6``, and, for SciPy (whose script reports the same max error), with Sinew's fastest run
at least as accurate as SciPy's; finally, for every CasADi and diffsol run, with Sinew's fastest
run (either method) at least as accurate as that run.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np

import arm_lever_model as alm

HERE = pathlib.Path(__file__).resolve().parent
SINEW = alm.ROOT / 'target' / 'release' / 'sinew'
TARGET_ERROR = 1e-5


def python(script, *args):
    out = subprocess.run([sys.executable, str(HERE / script), *args], check=True,
                         capture_output=True, text=True).stdout
    return out


SINEW_RTOLS = alm.RTOLS
SINEW_MODELS = (('sinew dopri5', str(alm.MODEL), 'dopri5'), ('sinew native', '@tutorial', 'dopri5'),
                ('sinew tsit5', str(alm.MODEL), 'tsit5'),
                ('sinew native tsit5', '@tutorial', 'tsit5'),
                ('sinew dop853', str(alm.MODEL), 'dop853'),
                ('sinew native dop853', '@tutorial', 'dop853'))


def sinew_runs(sc):
    """Sinew DOPRI5, Tsit5 and DOP853 at each of ``SINEW_RTOLS`` (``atol = rtol / 100``), on SymPy's export
    and on the model derived natively (``@tutorial``). Time: ``sinew bench --json``'s in-process median of 21
    warm ``sinew::simulate`` runs, states only (the other tools are timed warm and in-process too,
    and compute no outputs); error and nfev from one ``sinew simulate``."""
    ref = np.array(sc['x'])
    keys = ('t_span', 't_eval', 'initial_state', 'parameter_values', 'input_schedule')
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / 'biceps_pulse.json'
        path.write_text(json.dumps({k: sc[k] for k in keys}))
        for tool, model, method in SINEW_MODELS:
            for rtol in SINEW_RTOLS:
                tol = ['--method', method, '--rtol', repr(rtol), '--atol', repr(rtol / 100)]
                doc = json.loads(subprocess.run(
                    [str(SINEW), 'simulate', model, '--scenario', str(path), *tol, '--out', '-'],
                    check=True, capture_output=True, text=True).stdout)
                bench = json.loads(subprocess.run(
                    [str(SINEW), 'bench', model, '--scenario', str(path), *tol, '--json'],
                    check=True, capture_output=True, text=True).stdout)
                rows.append({'tool': tool, 'method': method, 'rtol': rtol, 'atol': rtol / 100,
                             'time_s': bench['simulate_states_only_s'],
                             'error': float(np.max(np.abs(np.array(doc['x']) - ref))),
                             'nfev': doc['stats']['nfev'], 'bench': bench})
    return rows


def scipy_runs(repeat):
    """The tutorial's SciPy pipeline: RK45 over the whole run (one ``solve_ivp`` call) at the
    tutorial's tolerances and at ``rtol = 1e-6``; the script reports times and ``q1(3)``."""
    out = python('tutorial_scipy.py', '--repeat', str(repeat))
    rows = []
    pat = re.compile(r'solve_ivp RK45 biceps_pulse 3 s \((.*?)\): ([\d.]+) ms.*q1\(3\) = ([^,\s]+)'
                     r'(?:, max error (\S+))?')
    for m in pat.finditer(out):
        label = m.group(1)
        rtol = 1e-3 if 'tutorial' in label else 1e-6
        rows.append({'tool': 'scipy RK45', 'rtol': rtol, 'atol': 1e-6 if rtol == 1e-3 else 1e-8,
                     'time_s': float(m.group(2)) / 1e3, 'q1_end': float(m.group(3)),
                     'error': float(m.group(4)) if m.group(4) else None})
    return rows, out


def pick(rows, tool):
    """The fastest run of ``tool`` with error ≤ ``TARGET_ERROR``, and its run at rtol 1e-6."""
    mine = [r for r in rows if r['tool'] == tool]
    ok = [r for r in mine if r.get('error', np.inf) <= TARGET_ERROR]
    best = min(ok, key=lambda r: r['time_s']) if ok else None
    equal = next((r for r in mine if r['rtol'] == 1e-6), None)
    return best, equal


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeat', type=int, default=21, help='timed runs per configuration')
    ap.add_argument('--skip-scipy', action='store_true', help='skip the (slow) SciPy pipeline')
    ap.add_argument('--rounds', type=int, default=1,
                    help='measure Sinew, CasADi and diffsol this many times in turn and keep each '
                         "configuration's fastest round (on a shared machine the load changes "
                         'between one tool and the next, which skews a single round\'s ratios)')
    args = ap.parse_args()
    if not SINEW.exists():
        sys.exit(f'{SINEW} not found: run `cargo build --release -j2 -p sinew-cli` first')
    sc = alm.scenario('biceps_pulse')
    ref = np.array(sc['x'])
    rounds = []
    for _ in range(max(1, args.rounds)):
        rows = sinew_runs(sc)
        rows += json.loads(python('casadi_tutorial.py', '--json', '--repeat', str(args.repeat)))['runs']
        rows += json.loads(python('diffsol_tutorial.py', '--json', '--repeat', str(args.repeat)))['runs']
        rounds.append(rows)
    rows = fastest(rounds)
    bench = next(r for r in rows if r['tool'] == 'sinew dopri5' and r['rtol'] == 1e-6)['bench']
    scipy = []
    if not args.skip_scipy:
        scipy, _ = scipy_runs(max(3, args.repeat // 7))
        for r in scipy:
            r['q1_error'] = abs(r['q1_end'] - ref[-1][0])

    print(f'biceps_pulse 3 s; time = median of {args.repeat} runs (the fastest of {len(rounds)} '
          'rounds); error = max abs over 301 samples x 10 states vs the DOP853 1e-12 reference')
    print(f"{'tool':16} {'rtol':>7} {'atol':>7} {'time [ms]':>10} {'error':>9}")
    for r in rows:
        print(f"{r['tool']:16} {r['rtol']:7.0e} {r['atol']:7.0e} {r['time_s'] * 1e3:10.4f} "
              f"{r['error']:9.2e}")
    for r in scipy:
        err = format(r['error'], '9.2e') if r['error'] is not None else 'n/a'
        print(f"{r['tool']:16} {r['rtol']:7.0e} {r['atol']:7.0e} {r['time_s'] * 1e3:10.4f} "
              f"{err:>9}  (one solve_ivp across the switches; q1(3) off {r['q1_error']:.1e})")
    print(f"sinew bench (in-process sinew::simulate with the 8 outputs, DOPRI5 rtol 1e-6 "
          f"atol 1e-8, median of 21): "
          f"{bench['simulate_s'] * 1e3:.4f} ms; (M, F) eval {bench['eval_ns']['mass_forcing']:.0f}"
          f" ns, rhs {bench['eval_ns']['rhs']:.0f} ns")

    for sinew_tool, *_ in SINEW_MODELS:
        speedups(rows, scipy, sinew_tool)
    print('\nat equal or better accuracy, run by run (tool time / time of the fastest Sinew run, '
          'any method, whose error is at most the tool run\'s):')
    for model, tools in (('export', ('sinew dopri5', 'sinew tsit5', 'sinew dop853')),
                         ('native', ('sinew native', 'sinew native tsit5', 'sinew native dop853'))):
        equal_accuracy(rows, tools, model)


def fastest(rounds):
    """Per configuration (tool, rtol), the row of the round that timed it fastest; the first
    round's order. Errors and step counts do not change between rounds."""
    best = {}
    for rows in rounds:
        for r in rows:
            key = (r['tool'], r['rtol'])
            if key not in best or r['time_s'] < best[key]['time_s']:
                best[key] = r
    return [best[(r['tool'], r['rtol'])] for r in rounds[0]]


def equal_accuracy(rows, sinew_tools, label):
    """For every CasADi and diffsol run, the ratio of its time to that of the fastest run of
    ``sinew_tools`` whose max error is at most the run's (issue #9's "at equal or better
    accuracy", taken literally: no shared error threshold)."""
    mine = [r for r in rows if r['tool'] in sinew_tools]
    for tool in ('casadi cvodes', 'diffsol tsit45', 'diffsol bdf'):
        parts = []
        for r in (r for r in rows if r['tool'] == tool):
            ok = [m for m in mine if m['error'] <= r['error']]
            if not ok:
                parts.append(f"rtol {r['rtol']:.0e} (err {r['error']:.1e}): no Sinew run as accurate")
                continue
            m = min(ok, key=lambda m: m['time_s'])
            parts.append(f"rtol {r['rtol']:.0e} (err {r['error']:.1e}) {r['time_s'] / m['time_s']:.2f}x "
                         f"[{m['method']} {m['rtol']:.0e}, err {m['error']:.1e}]")
        print(f'  {label} vs {tool}: ' + '; '.join(parts))


def speedups(rows, scipy, sinew_tool):
    """Prints the ratios of every other tool's time to ``sinew_tool``'s."""
    s_best, s_equal = pick(rows, sinew_tool)
    print(f'\n{sinew_tool} speed-up (tool time / Sinew time):')
    for tool in ('casadi cvodes', 'diffsol tsit45', 'diffsol bdf'):
        best, equal = pick(rows, tool)
        parts = []
        if best and s_best:
            parts.append(f"error <= {TARGET_ERROR:.0e}: {best['time_s'] / s_best['time_s']:.1f}x "
                         f"(tool rtol {best['rtol']:.0e} err {best['error']:.1e}, sinew rtol "
                         f"{s_best['rtol']:.0e} err {s_best['error']:.1e})")
        if equal and s_equal:
            parts.append(f"rtol 1e-6: {equal['time_s'] / s_equal['time_s']:.1f}x "
                         f"(err {equal['error']:.1e} vs {s_equal['error']:.1e})")
        print(f'  {tool:16} ' + '; '.join(parts))
    mine = [r for r in rows if r['tool'] == sinew_tool]
    for r in scipy:
        if s_equal:
            print(f"  scipy RK45 rtol {r['rtol']:.0e}: {r['time_s'] / s_equal['time_s']:.0f}x "
                  'Sinew at rtol 1e-6')
        # at equal or better accuracy: Sinew's fastest run whose max error over every state and
        # sample is at most SciPy's (the same measure)
        if r['error'] is None:
            continue
        ok = [m for m in mine if m['error'] <= r['error']]
        if ok:
            m = min(ok, key=lambda m: m['time_s'])
            print(f"  scipy RK45 rtol {r['rtol']:.0e} (max error {r['error']:.1e}): "
                  f"{r['time_s'] / m['time_s']:.0f}x Sinew at rtol {m['rtol']:.0e} "
                  f"(max error {m['error']:.1e})")


if __name__ == '__main__':
    main()
