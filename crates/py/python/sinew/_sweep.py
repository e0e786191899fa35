"""``Model.sweep``: many runs of one model, one per index of the parameter
arrays, as a table of metrics.

Each run is one ``Simulator`` run of the compiled model (the GIL is released
while it integrates), so its results are bit-identical to ``model.simulate``
on the same run; runs go to a pool of ``threads`` threads.  Metrics are
``final:<state>``, ``min:<state|output>``, ``max:<state|output>`` and
``integral:<state|output>`` (trapezoidal over the samples).  A failed run is a
row with ``status == -1``, NaN metrics and its message; it never raises.
"""
import concurrent.futures
import math
import os

import numpy as np

from ._model import _method, _unknown

__all__ = ["sweep", "METRIC_KINDS"]

METRIC_KINDS = ("final", "min", "max", "integral")


def _metrics(model, metrics):
    if isinstance(metrics, str) or not hasattr(metrics, "__iter__"):
        raise TypeError("metrics must be a list of 'kind:name' strings")
    out = []
    states, outputs = model.state_names, model.output_names
    for m in metrics:
        if not isinstance(m, str) or ":" not in m:
            raise ValueError(f"metric {m!r} must be 'kind:name' with kind one of "
                             f"{', '.join(METRIC_KINDS)}")
        kind, name = m.split(":", 1)
        if kind not in METRIC_KINDS:
            raise _unknown("metric kind", kind, list(METRIC_KINDS))
        allowed = states if kind == "final" else states + outputs
        if name not in allowed:
            raise _unknown("state" if kind == "final" else "state or output", name, allowed)
        out.append((m, kind, name in states, (states if name in states else outputs).index(name)))
    return out


def _design(model, parameters):
    if not hasattr(parameters, "items") or not parameters:
        raise TypeError("parameters must be a non-empty dict {name: array of values}")
    names = model.parameter_names
    cols, n = {}, None
    for k, v in parameters.items():
        key = str(k)
        if key not in names:
            raise _unknown("parameter", key, names)
        a = np.asarray(v, dtype=float)
        if a.ndim != 1:
            raise ValueError(f"parameters[{key!r}] must be 1-D, got shape {a.shape}")
        if n is None:
            n = a.shape[0]
        elif a.shape[0] != n:
            raise ValueError(f"parameters[{key!r}] has {a.shape[0]} values, the first has {n}: "
                             "one run per index needs equal lengths")
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise ValueError(f"parameters[{key!r}][{int(bad[0])}] = {a[bad[0]]} is not finite")
        cols[names.index(key)] = a
    return cols, n


def sweep(model, parameters, metrics, t_span, x0=None, inputs=None, method="dopri5",
          rtol=1e-6, atol=1e-8, threads=None, t_eval=None, max_steps=1_000_000):
    """Run ``model`` once per index of the ``parameters`` arrays; returns
    ``{metric: (n,), "status": (n,) int, "nfev": (n,) int, "message": list}``.

    ``x0``: the initial state of every run (default: the model's, made
    consistent with the constraints at each run's parameters when the model
    has constraints); other arguments as :meth:`Model.simulate`."""
    cols, n = _design(model, parameters)
    ms = _metrics(model, metrics)
    t0, t1 = model._t_span(t_span)
    te = model._t_eval(t_eval, t0, t1)
    breaks, values = model._inputs(inputs)
    meth = _method(method)
    rtol, atol = model._tolerances(rtol, atol)
    fixed_x0 = None if x0 is None else model._state(x0)
    if threads is None:
        threads = os.cpu_count() or 1
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads must be a positive integer, got {threads!r}")
    c = model._c
    p0 = model._p0
    consistent = fixed_x0 is None and c.has_constraints

    def run(i):
        p = p0.copy()
        for j, a in cols.items():
            p[j] = a[i]
        try:
            x = fixed_x0 if fixed_x0 is not None else (
                c.consistent_state(model._x0, p) if consistent else model._x0)
            t, y, outs, stats, failure, _ = c.simulate(t0, t1, x, p, te, breaks, values, meth,
                                                    rtol, atol, int(max_steps))
        except Exception as err:  # a run that cannot start is a failed row, not a raise
            return [math.nan] * len(ms), -1, 0, str(err)
        if failure is not None:
            return [math.nan] * len(ms), -1, stats[0], failure
        out = dict(outs)
        row = []
        for _, kind, is_state, k in ms:
            col = y[k] if is_state else out[model._output_names[k]]
            if kind == "final":
                row.append(float(col[-1]) if col.size else math.nan)
            elif kind == "min":
                row.append(float(np.min(col)) if col.size else math.nan)
            elif kind == "max":
                row.append(float(np.max(col)) if col.size else math.nan)
            else:
                row.append(float(np.trapz(col, t)) if hasattr(np, "trapz")
                           else float(np.trapezoid(col, t)))
        return row, 0, stats[0], ""

    with concurrent.futures.ThreadPoolExecutor(max_workers=threads) as pool:
        rows = list(pool.map(run, range(n)))
    table = {name: np.array([r[0][j] for r in rows], dtype=float)
             for j, (name, *_rest) in enumerate(ms)}
    table["status"] = np.array([r[1] for r in rows], dtype=np.int64)
    table["nfev"] = np.array([r[2] for r in rows], dtype=np.int64)
    table["message"] = [r[3] for r in rows]
    return table
