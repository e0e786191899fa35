"""Sweeps on a Ray cluster: ``sinew.ray.sweep(model, parameters, metrics, ...)``.

The runs are split into ``num_tasks`` contiguous chunks; the model is put in
Ray's object store once (``ray.put``: pickled as its symbolic form, compiled
again once per worker process and cached there), each task runs
``model.sweep`` on its chunk with the worker's cores, and the chunks are
joined in run order: the table is the one ``model.sweep`` returns on one
machine, bit for bit.  A task whose worker dies is retried (``max_retries``,
Ray's default 3); a failed *integration* is a row (``status == -1``), never an
exception, so it is never retried.  Call ``ray.init(...)`` first (else Ray
starts a local cluster).
"""
import numpy as np

__all__ = ["sweep"]

_TASK = None
_MODELS = {}


def _task_fn():
    """The remote task, defined once Ray is imported."""
    global _TASK
    if _TASK is None:
        import ray

        @ray.remote
        def sweep_chunk(model_bytes, key, chunk, metrics, options, announce):
            import os
            import pickle
            if announce is not None:  # test hook: the worker's pid, before any work
                with open(os.path.join(announce, f"{chunk[0]}-{os.getpid()}"), "w"):
                    pass
            model = _MODELS.get(key)
            if model is None:  # compiled once per worker process
                model = _MODELS[key] = pickle.loads(model_bytes)
            return model.sweep(chunk[1], metrics, **options)
        _TASK = sweep_chunk
    return _TASK


def sweep(model, parameters, metrics, num_tasks=None, max_retries=3, _announce=None,
          **simulate_options):
    """``model.sweep(parameters, metrics, **simulate_options)`` on Ray.

    ``num_tasks``: number of chunks (default: twice the cluster's CPUs, at
    most one per run); ``max_retries``: retries of a task whose worker died.
    Returns the same table as :meth:`sinew.Model.sweep`, rows in run order."""
    import pickle

    import ray
    from ._sweep import _design
    cols, n = _design(model, parameters)
    names = model.parameter_names
    if num_tasks is None:
        cpus = int(ray.cluster_resources().get("CPU", 1)) if ray.is_initialized() else 2
        num_tasks = 2 * max(cpus, 1)
    if isinstance(num_tasks, bool) or not isinstance(num_tasks, int) or num_tasks < 1:
        raise ValueError(f"num_tasks must be a positive integer, got {num_tasks!r}")
    num_tasks = min(num_tasks, max(n, 1))
    # Ship the pickled model once: every task gets the same object-store reference.
    blob = pickle.dumps(model)
    ref = ray.put(blob)
    key = hash(blob)
    task = _task_fn().options(max_retries=max_retries)
    bounds = np.linspace(0, n, num_tasks + 1).astype(int)
    futures = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b <= a:
            continue
        chunk = {names[j]: col[a:b] for j, col in cols.items()}
        futures.append(task.remote(ref, key, (int(a), chunk), list(metrics),
                                   simulate_options, _announce))
    parts = ray.get(futures)
    table = {}
    for k in parts[0]:
        if k == "message":
            table[k] = [m for p in parts for m in p[k]]
        else:
            table[k] = np.concatenate([p[k] for p in parts])
    return table
