"""A parameter sweep of the tutorial's arm on a Ray cluster.

On a cluster: start Ray on each machine (``ray start --head`` on one,
``ray start --address=HEAD:6379`` on the others, each with
``pip install ./crates/py`` done), then run this script on the head with
``RAY_ADDRESS=auto python3 examples/python/ray_sweep.py``.  Without
``RAY_ADDRESS`` it starts a local cluster on this machine's cores.

The model is pickled (its symbolic form) into Ray's object store once; each
worker compiles it once; each task runs a chunk of the runs on the Rust
engine with its worker's cores; a task whose worker dies is retried
(``max_retries``) and the table comes back in run order, bit-identical to
``model.sweep`` on one machine.  When to use which: ``model.sweep`` on one
machine; ``sinew.ray.sweep`` when the runs outgrow one machine and a Ray
cluster is at hand (it recovers lost workers by itself); the SLURM recipe
(``sinew sweep --shard K/N`` then ``merge``) on a batch cluster without Ray.
"""
import os
import time

import numpy as np
import ray

import sinew
import sinew.ray


def main(n_runs=2000):
    ray.init(address=os.environ.get("RAY_ADDRESS"))
    model = sinew.models.arm_lever()
    rng = np.random.default_rng(0)
    ks = rng.uniform(1.0, 20.0, n_runs)       # lever stiffness, N m / rad
    cs = rng.uniform(0.1, 2.0, n_runs)        # lever damping, N m s / rad
    pulse = sinew.PiecewiseConstant(breaks=[0.5, 1.5], values=[[0, 0], [0.8, 0], [0, 0]])
    start = time.perf_counter()
    table = sinew.ray.sweep(model, parameters={"k": ks, "c": cs},
                            metrics=["final:q1", "max:F_T_biceps"],
                            t_span=(0.0, 3.0), inputs=pulse, method="dopri5", rtol=1e-6)
    seconds = time.perf_counter() - start
    ok = table["status"] == 0
    print(f"{n_runs} runs in {seconds:.2f} s ({n_runs / seconds:.0f} runs/s), "
          f"{int(ok.sum())} succeeded")
    i = int(np.argmax(np.where(ok, table["max:F_T_biceps"], -np.inf)))
    print(f"largest biceps tendon force {table['max:F_T_biceps'][i]:.1f} N "
          f"at k = {ks[i]:.2f}, c = {cs[i]:.2f}; final lever angle "
          f"{np.degrees(table['final:q1'][i]):.2f} deg")


if __name__ == "__main__":
    main()
