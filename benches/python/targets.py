"""The Python package's targets (issue 27), measured in-process:
``python3 benches/python/targets.py [--bicycle]`` after ``pip install ./crates/py``.

Prints wall and CPU seconds of: ``sinew.from_sympy`` on the tutorial's
KanesMethod (first call, to a compiled model), on the Whipple bicycle of
SymPy's test_kane3.py (``--bicycle``), ``python/sinew_export.py`` on the
bicycle; ``model.simulate`` of the biceps run against the Rust ``Simulator``
time of the same run (its ``integrate_s``, measured inside Rust); and one
call of ``model.rhs_function()`` against the tutorial's lambdified
right-hand side (``lambdify(cse=True)`` + ``numpy.linalg.solve``), also
inside ``solve_ivp``.  Each figure is the best of ``--repeat`` rounds.
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path[:0] = [str(HERE), str(ROOT / "crates" / "py" / "tests"), str(ROOT / "python")]

import sinew  # noqa: E402


def clock(fn, repeat=1):
    """Best (wall, cpu) seconds of ``fn()`` over ``repeat`` rounds, and its result."""
    best, out = None, None
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        d = (time.perf_counter() - w, time.process_time() - c)
        best = d if best is None or d[0] < best[0] else best
    return best, out


def report(name, wc, extra=""):
    print(f"{name:<52} wall {wc[0]*1e3:10.3f} ms   cpu {wc[1]*1e3:10.3f} ms {extra}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bicycle", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")

    import tutorial_model
    m = tutorial_model.build()
    b, tr = m["biceps"], m["triceps"]
    wc, model = clock(lambda: sinew.from_sympy(
        m["kane"], musculotendons=[b, tr], parameter_values=dict(zip(m["p"], m["p_vals"])),
        outputs={"F_T_biceps": -b.force}, name="arm"))
    report("from_sympy(tutorial KanesMethod), first call", wc)

    pulse = sinew.PiecewiseConstant(breaks=[0.5, 1.5], values=[[0, 0], [0.8, 0], [0, 0]])
    x0 = model.consistent_state(np.deg2rad([5, -10, 0, 75] + [0] * 6))
    te = np.linspace(0, 3, 301)
    run = lambda: model.simulate((0, 3), x0=x0, t_eval=te, inputs=pulse)  # noqa: E731
    wc, sol = clock(run, args.repeat * 4)
    rust = min(model.simulate((0, 3), x0=x0, t_eval=te, inputs=pulse).integrate_s
               for _ in range(args.repeat * 4))
    report("model.simulate(biceps pulse, dopri5 1e-6)", wc,
           f"  Rust Simulator {rust*1e3:.3f} ms, ratio {wc[0]/rust:.3f}, "
           f"overhead {(wc[0]-rust)*1e6:.1f} us, nfev {sol.nfev}")

    f = model.rhs_function(inputs=[0.8, 0.0])
    lam = tutorial_model.lambdified_rhs(m)
    r = np.array([0.8, 0.0])
    n = 2000
    wc_f, _ = clock(lambda: [f(0.1, x0) for _ in range(n)], args.repeat)
    wc_l, _ = clock(lambda: [lam(0.1, x0, r) for _ in range(n)], args.repeat)
    report("rhs_function call", (wc_f[0] / n, wc_f[1] / n),
           f"  lambdified {wc_l[0]/n*1e6:.2f} us: {wc_l[0]/wc_f[0]:.1f}x fewer seconds")
    from scipy.integrate import solve_ivp
    wc_s, s1 = clock(lambda: solve_ivp(f, (0, 3), x0, t_eval=te), 1)
    wc_t, s2 = clock(lambda: solve_ivp(lambda t, x: lam(t, x, r), (0, 3), x0, t_eval=te), 1)
    report("solve_ivp(RK45) with rhs_function", wc_s,
           f"  with lambdified {wc_t[0]*1e3:.1f} ms: {wc_t[0]/wc_s[0]:.1f}x, "
           f"nfev {s1.nfev}/{s2.nfev}")

    if args.bicycle:
        import whipple
        import sinew_export
        km, p = whipple.build()
        wc, bike = clock(lambda: sinew.from_sympy(km, parameter_values=p, name="whipple"))
        report("from_sympy(Whipple bicycle), first call", wc)
        wc, _ = clock(lambda: sinew_export.export(None, km, parameter_values=p, name="whipple"),
                      args.repeat)
        report("sinew_export.export(Whipple bicycle)", wc)


if __name__ == "__main__":
    main()
