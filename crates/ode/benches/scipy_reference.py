#!/usr/bin/env python3
"""SciPy reference timings for the work-precision table of sinew-ode.

Times scipy.integrate.solve_ivp with Radau and BDF on the same Test Set
problems, tolerances, exact Jacobians and scoring (mixed-error significant
correct digits, scd = -log10(max_i |y_i - ref_i| / (atol/rtol + |ref_i|)))
as benches/work_precision.rs.

Run: python3 crates/ode/benches/scipy_reference.py   (needs numpy, scipy)

With --write-scd it also writes the scores of SciPy's Radau to
crates/ode/tests/data/scipy_radau_scd.csv, the reference that
tests/stiff_accuracy.rs holds RADAU5, Rodas5P and BDF to (no Python at test time).
"""

import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp


def hires(t, y):
    f = np.empty(8)
    f[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007
    f[1] = 1.71 * y[0] - 8.75 * y[1]
    f[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4]
    f[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3]
    f[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6]
    f[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6]
    f[6] = 280.0 * y[5] * y[7] - 1.81 * y[6]
    f[7] = -f[6]
    return f


def hires_jac(t, y):
    j = np.zeros((8, 8))
    j[0, 0:3] = [-1.71, 0.43, 8.32]
    j[1, 0:2] = [1.71, -8.75]
    j[2, 2:5] = [-10.03, 0.43, 0.035]
    j[3, 1:4] = [8.32, 1.71, -1.12]
    j[4, 4:7] = [-1.745, 0.43, 0.43]
    j[5, 3:8] = [0.69, 1.71, -0.43 - 280.0 * y[7], 0.69, -280.0 * y[5]]
    j[6, 5:8] = [280.0 * y[7], -1.81, 280.0 * y[5]]
    j[7, 5:8] = [-280.0 * y[7], 1.81, -280.0 * y[5]]
    return j


def rober(t, y):
    a = -0.04 * y[0] + 1e4 * y[1] * y[2]
    c = 3e7 * y[1] * y[1]
    return np.array([a, -a - c, c])


def rober_jac(t, y):
    return np.array(
        [
            [-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0],
        ]
    )


EPS = 1e-6


def vdpol(t, y):
    return np.array([y[1], ((1.0 - y[0] ** 2) * y[1] - y[0]) / EPS])


def vdpol_jac(t, y):
    return np.array([[0.0, 1.0], [(-2.0 * y[0] * y[1] - 1.0) / EPS, (1.0 - y[0] ** 2) / EPS]])


OREGO_S, OREGO_Q, OREGO_W = 77.27, 8.375e-6, 0.161


def orego(t, y):
    return np.array(
        [
            OREGO_S * (y[1] - y[0] * y[1] + y[0] - OREGO_Q * y[0] ** 2),
            (-y[1] - y[0] * y[1] + y[2]) / OREGO_S,
            OREGO_W * (y[0] - y[2]),
        ]
    )


def orego_jac(t, y):
    return np.array(
        [
            [OREGO_S * (1.0 - y[1] - 2.0 * OREGO_Q * y[0]), OREGO_S * (1.0 - y[0]), 0.0],
            [-y[1] / OREGO_S, (-1.0 - y[0]) / OREGO_S, 1.0 / OREGO_S],
            [OREGO_W, 0.0, -OREGO_W],
        ]
    )


# POLLU (pollu.f): (k, reactants, consumed, produced), 0-based species.
POLLU_REACTIONS = [
    (0.35, (0,), (0,), (1, 2)),
    (0.266e2, (1, 3), (1, 3), (0,)),
    (0.123e5, (4, 1), (4, 1), (0, 5)),
    (0.86e-3, (6,), (6,), (4, 4, 7)),
    (0.82e-3, (6,), (6,), (7,)),
    (0.15e5, (6, 5), (6, 5), (4, 7)),
    (0.13e-3, (8,), (8,), (4, 7, 9)),
    (0.24e5, (8, 5), (8, 5), (10,)),
    (0.165e5, (10, 1), (10, 1), (0, 9, 11)),
    (0.9e4, (10, 0), (10, 0), (12,)),
    (0.22e-1, (12,), (12,), (0, 10)),
    (0.12e5, (9, 1), (9, 1), (0, 13)),
    (0.188e1, (13,), (13,), (4, 6)),
    (0.163e5, (0, 5), (0, 5), (14,)),
    (0.48e7, (2,), (2,), (3,)),
    (0.35e-3, (3,), (3,), (15,)),
    (0.175e-1, (3,), (3,), (2,)),
    (0.1e9, (15,), (15,), (5, 5)),
    (0.444e12, (15,), (15,), (2,)),
    (0.124e4, (16, 5), (16, 5), (4, 17)),
    (0.21e1, (18,), (18,), (1,)),
    (0.578e1, (18,), (18,), (0, 2)),
    (0.474e-1, (0, 3), (0, 3), (18,)),
    (0.178e4, (18, 0), (18, 0), (19,)),
    (0.312e1, (19,), (19,), (0, 18)),
]


def pollu(t, y):
    f = np.zeros(20)
    for k, re, cons, prod in POLLU_REACTIONS:
        r = k * np.prod([y[i] for i in re])
        for i in cons:
            f[i] -= r
        for i in prod:
            f[i] += r
    return f


def pollu_jac(t, y):
    j = np.zeros((20, 20))
    for k, re, cons, prod in POLLU_REACTIONS:
        d = [(re[0], k)] if len(re) == 1 else [(re[0], k * y[re[1]]), (re[1], k * y[re[0]])]
        for c, v in d:
            for i in cons:
                j[i, c] -= v
            for i in prod:
                j[i, c] += v
    return j


PROBLEMS = [
    # name, f, jac, t1, y0, reference (Test Set solut), atol/rtol ratio
    (
        "hires",
        hires,
        hires_jac,
        321.8122,
        [1.0, 0, 0, 0, 0, 0, 0, 0.0057],
        [
            0.7371312573325668e-3,
            0.1442485726316185e-3,
            0.5888729740967575e-4,
            0.1175651343283149e-2,
            0.2386356198831331e-2,
            0.6238968252742796e-2,
            0.2849998395185769e-2,
            0.2850001604814231e-2,
        ],
        1e-4,
    ),
    (
        "rober",
        rober,
        rober_jac,
        1e11,
        [1.0, 0.0, 0.0],
        [0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050],
        1e-10,
    ),
    ("vdpol", vdpol, vdpol_jac, 2.0, [2.0, 0.0], [0.1706167732170483e1, -0.8928097010247975], 1.0),
    (
        "orego",
        orego,
        orego_jac,
        360.0,
        [1.0, 2.0, 3.0],
        [0.1000814870318523e1, 0.1228178521549917e4, 0.1320554942846706e3],
        1.0,
    ),
    (
        "pollu",
        pollu,
        pollu_jac,
        60.0,
        [0, 0.2, 0, 0.04, 0, 0, 0.1, 0.3, 0.01, 0, 0, 0, 0, 0, 0, 0, 0.007, 0, 0, 0],
        [
            0.5646255480022769e-1, 0.1342484130422339, 0.4139734331099427e-8,
            0.5523140207484359e-2, 0.2018977262302196e-6, 0.1464541863493966e-6,
            0.7784249118997964e-1, 0.3245075353396018, 0.7494013383880406e-2,
            0.1622293157301561e-7, 0.1135863833257075e-7, 0.2230505975721359e-2,
            0.2087162882798630e-3, 0.1396921016840158e-4, 0.8964884856898295e-2,
            0.4352846369330103e-17, 0.6899219696263405e-2, 0.1007803037365946e-3,
            0.1772146513969984e-5, 0.5682943292316392e-4,
        ],
        1.0,
    ),
]


def scd(y, ref, ratio):
    y, ref = np.asarray(y), np.asarray(ref)
    return -np.log10(np.max(np.abs(y - ref) / (ratio + np.abs(ref))))


def main():
    radau_scd = []
    print("| problem | method | rtol | scd | nfev | njev | nlu | time |")
    print("|---|---|---|---|---|---|---|---|")
    for name, f, jac, t1, y0, ref, ratio in PROBLEMS:
        for method in ["Radau", "BDF"]:
            for rtol in [1e-6, 1e-8]:
                kw = dict(method=method, rtol=rtol, atol=rtol * ratio, jac=jac, t_eval=[t1])
                sol = solve_ivp(f, (0.0, t1), y0, **kw)
                reps = 3
                best = float("inf")
                for _ in range(reps):
                    t0 = time.perf_counter()
                    solve_ivp(f, (0.0, t1), y0, **kw)
                    best = min(best, time.perf_counter() - t0)
                d = scd(sol.y[:, -1], ref, ratio) if sol.success else float("nan")
                if method == "Radau":
                    radau_scd.append((name, rtol, d))
                print(
                    f"| {name} | scipy {method} | {rtol:.0e} | {d:.2f} | "
                    f"{sol.nfev} | {sol.njev} | {sol.nlu} | {best * 1e3:.1f} ms |"
                )
    if "--write-scd" in sys.argv:
        import scipy

        path = os.path.join(os.path.dirname(__file__), "..", "tests", "data", "scipy_radau_scd.csv")
        with open(path, "w") as out:
            out.write(f"# scd of scipy {scipy.__version__} solve_ivp(method='Radau'), exact Jacobian,\n")
            out.write("# atol = ratio * rtol; written by benches/scipy_reference.py --write-scd\n")
            out.write("problem,rtol,scd\n")
            for name, rtol, d in radau_scd:
                out.write(f"{name},{rtol:.0e},{d:.4f}\n")


if __name__ == "__main__":
    main()
