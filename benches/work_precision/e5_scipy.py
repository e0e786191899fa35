"""E5 (Test Set for IVP Solvers, e5.f) with SciPy's Radau, BDF and LSODA.

End error at t = 1e13 in units of the Test Set's atol 1.7e-24, against the
reference of e5.f's `solut`, for the right-hand side as e5.f writes it
(f3 = f2 - f4) and expanded (f3 = prod1 - prod2 - prod3 + prod4), with the
exact Jacobian. The same measure for Sinew's methods is printed by
`MEASURE=1 cargo test -p sinew-ode --test e5 -- --nocapture`.

Run: python3 benches/work_precision/e5_scipy.py
"""
import numpy as np
from scipy.integrate import solve_ivp

K1, K2, K3, K4 = 7.89e-10, 1.13e9, 1.1e7, 1.13e3
ATOL = 1.7e-24
REF = np.array([0.1152903278711829e-290, 0.8867655517642120e-22,
                0.8854814626268838e-22, 0.0])


def products(y):
    return K1 * y[0], K2 * y[1] * y[2], K3 * y[0] * y[2], K4 * y[3]


def f_testset(t, y):
    p1, p2, p3, p4 = products(y)
    f2, f4 = p1 - p2, p3 - p4
    return [-p1 - p3, f2, f2 - f4, f4]


def f_expanded(t, y):
    p1, p2, p3, p4 = products(y)
    return [-p1 - p3, p1 - p2, p1 - p2 - p3 + p4, p3 - p4]


def jac(t, y):
    a, b, c, d = -K1 - K3 * y[2], -K2 * y[2], -K3 * y[0], -K2 * y[1]
    return [[a, 0, c, 0], [K1, b, d, 0], [K1 - K3 * y[2], b, d + c, K4],
            [K3 * y[2], 0, -c, -K4]]


print("| form | method | rtol | status | error / atol | nfev |")
print("|---|---|---|---|---|---|")
for name, f in [("e5.f", f_testset), ("expanded", f_expanded)]:
    for method in ["Radau", "BDF", "LSODA"]:
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10]:
            s = solve_ivp(f, (0, 1e13), [1.76e-3, 0, 0, 0], method=method,
                          rtol=rtol, atol=ATOL, jac=jac)
            err = np.max(np.abs(s.y[:, -1] - REF)) / ATOL
            print(f"| {name} | SciPy {method} | {rtol:.0e} | {s.status} | {err:.3g} | {s.nfev} |",
                  flush=True)
