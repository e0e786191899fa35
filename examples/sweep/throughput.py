#!/usr/bin/env python3
"""Sweep throughput, interleaved: each round runs every (binary, threads, spec) once, in turn, and
the runs/s each prints on its summary line are collected; prints best and median per cell.

    cargo build --release --example sweep
    python3 examples/sweep/throughput.py --rounds 5 NAME=BINARY [NAME=BINARY ...]

Specs: examples/sweep/biceps_2000.json (scalar) and biceps_2000_lanes2.json (`"lanes": 2`),
2,000 tutorial biceps runs at rtol 1e-6; 1 and 2 threads. Two binaries (say the sweep example
built before and after a change) are compared in the same rounds, so machine noise hits both.
"""
import argparse
import re
import statistics
import subprocess
from pathlib import Path

HERE = Path(__file__).resolve().parent
SPECS = {"scalar": HERE / "biceps_2000.json", "lanes 2": HERE / "biceps_2000_lanes2.json"}
RATE = re.compile(r"\(([0-9.]+) runs/s\)")


def run(binary, spec, threads):
    p = subprocess.run(
        [binary, str(spec), "--threads", str(threads), "--out", "/dev/null"],
        capture_output=True, text=True, check=True,
    )
    m = RATE.search(p.stderr)
    if not m:
        raise SystemExit(f"no rate in the output of {binary}:\n{p.stderr}")
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("binaries", nargs="+", help="NAME=PATH")
    args = ap.parse_args()
    bins = [b.split("=", 1) for b in args.binaries]
    cells = [(name, path, spec, t) for spec in SPECS for t in (1, 2) for name, path in bins]
    rates = {(n, s, t): [] for n, _, s, t in cells}
    for r in range(args.rounds):
        for name, path, spec, t in cells:
            rates[(name, spec, t)].append(run(path, SPECS[spec], t))
        print(f"round {r + 1} done", flush=True)
    print("| binary | spec | threads | best runs/s | median runs/s | all |")
    print("|---|---|---|---|---|---|")
    for (name, spec, t), v in rates.items():
        print(f"| {name} | {spec} | {t} | {max(v):,.0f} | {statistics.median(v):,.0f} | "
              + ", ".join(f"{x:,.0f}" for x in v) + " |")


if __name__ == "__main__":
    main()
