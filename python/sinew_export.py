"""Export SymPy models to ``sympy-ode/1``, the JSON model format Sinew reads.

A model is ``M(t, x, r, p) * dx/dt = F(t, x, r, p)`` with states ``x``,
inputs ``r`` and constant parameters ``p``; every expression is stored as
its ``sympy.srepr`` string (the format is specified in the Sinew reference
README, section 1).  A ``KanesMethod`` with musculotendons goes to a file in
three lines::

    from sinew_export import export
    kane.kanes_equations(bodies, loads)
    export("arm.json", kane=kane, musculotendons=[biceps, triceps],
           parameter_values={lA: 0.2, mA: 1.0, g: 9.81, ...})

which writes, in this order, the states ``q, u`` of ``kane`` then each
musculotendon's states (``mt.x``), the block-diagonal mass matrix
``blockdiag(kane.mass_matrix_full, mt.M, ...)`` and forcing
``[kane.forcing_full; mt.F; ...]``; the inputs are the musculotendons'
excitations (``mt.r``) followed by any other function of time the
expressions contain; ``kane``'s configuration and velocity constraints and
its independent/dependent coordinates and speeds are exported too.  Models
without ``KanesMethod`` pass ``states`` with ``rhs`` (``dx/dt = rhs``) or with
``mass_matrix`` and ``forcing``; these blocks may also be appended to a Kane
model's.

Before writing, every expression has its biomechanics characteristic curves
expanded into elementary functions (SymPy's evaluated form,
``doit(deep=False)``) and every ``dq/dt`` replaced by ``kane``'s kinematic
equations; it must then contain only the time, the parameters, the states
and the inputs, no derivative and no non-finite constant, and its ``srepr``
must rebuild it exactly with ``sympify``.  Violations raise ``ValueError``.

Functions: ``export`` (write), ``load`` (read back into SymPy),
``expand_curves``.
"""
import json
import math
import numbers

import sympy as sm
from sympy.core.function import AppliedUndef

FORMAT = "sympy-ode/1"

__all__ = ["FORMAT", "export", "load", "expand_curves"]


def expand_curves(expr):
    """Replace ``sympy.physics.biomechanics`` characteristic curves by their
    defining elementary expressions, innermost first."""
    expr = sm.sympify(expr)
    try:
        from sympy.physics.biomechanics.curve import CharacteristicCurveFunction
    except ImportError:  # SymPy without the biomechanics package
        return expr
    return expr.replace(lambda e: isinstance(e, CharacteristicCurveFunction),
                        lambda e: e.doit(deep=False))


def _vector(seq):
    if seq is None:
        return []
    if isinstance(seq, sm.MatrixBase):
        return list(seq)
    return [sm.sympify(s) for s in seq]


def _values(values, symbols, what, default=None):
    """A list of floats for ``symbols`` from a list or a ``{symbol: value}``
    dict (``default`` fills symbols missing from a dict; ``None``: error)."""
    if values is None:
        values = {}
    if isinstance(values, dict):
        by_key = {sm.sympify(k): v for k, v in values.items()}
        missing = [s for s in symbols if s not in by_key and default is None]
        if missing:
            raise ValueError(f"{what}: no value for {missing}")
        unknown = set(by_key) - set(symbols)
        if unknown:
            raise ValueError(f"{what}: {sorted(map(str, unknown))} are not in the model")
        out = [float(by_key.get(s, default)) for s in symbols]
    else:
        out = [float(v) for v in values]
        if len(out) != len(symbols):
            raise ValueError(f"{what}: expected {len(symbols)} values, got {len(out)}")
    bad = [str(s) for s, v in zip(symbols, out) if not math.isfinite(v)]
    if bad:
        raise ValueError(f"{what}: non-finite value for {bad}")
    return out


def _indices(items, states):
    return [states.index(sm.sympify(s)) if not isinstance(s, numbers.Integral)
            else int(s) for s in items]


def _kane_blocks(kane):
    """States, M, F, constraints and partitions of a KanesMethod."""
    q, u = list(kane.q), list(kane.u)
    blocks = dict(states=q + u, M=kane.mass_matrix_full,
                  F=list(kane.forcing_full), holonomic=list(kane._f_h),
                  velocity=[], coordinates=None, speeds=None)
    if len(kane._k_nh):
        blocks["velocity"] = list(kane._k_nh * kane.u + kane._f_nh)
    nqd, nud = len(kane._qdep), len(kane._udep)
    if nqd:
        blocks["coordinates"] = (q[:len(q) - nqd], q[len(q) - nqd:])
    if nud:
        blocks["speeds"] = (u[:len(u) - nud], u[len(u) - nud:])
    return blocks


def export(path, *, name="model", kane=None, musculotendons=(),
           states=None, rhs=None, mass_matrix=None, forcing=None,
           inputs=None, parameters=None, parameter_values=None,
           initial_state=None, outputs=None, holonomic=None,
           velocity_constraints=None, coordinates=None, speeds=None,
           time=None):
    """Write a model to ``path`` as ``sympy-ode/1``; return the JSON dict.

    Parameters
    ----------
    path : str or None
        Output file (``None``: only build and return the dict).
    name : str
        Model name.
    kane : KanesMethod, optional
        After ``kanes_equations``: contributes states ``q, u``, its full
        mass matrix and forcing, its constraints and partitions, and its
        kinematic equations (substituted for every ``dq/dt``).
    musculotendons : sequence of MusculotendonBase
        Each contributes states ``mt.x``, block ``mt.M``, ``mt.F`` and inputs
        ``mt.r``.
    states : sequence of functions of time, optional
        Further states, with either ``rhs`` (``dx/dt = rhs``) or
        ``mass_matrix`` and ``forcing``.
    inputs : sequence, optional
        The inputs in order.  Default: the musculotendon excitations, then
        every other function of time in the expressions, by name.
    parameters : sequence of Symbol, optional
        Default: the keys of a ``parameter_values`` dict, else every free
        symbol but the time, by name.
    parameter_values : dict or sequence of float
        Value of every parameter (required, finite).
    initial_state : dict or sequence of float, optional
        Initial state; states missing from a dict (and all, if omitted)
        start at 0.
    outputs : dict[str, Expr], optional
        Named quantities of ``(t, x, r, p)``.
    holonomic, velocity_constraints : sequence, optional
        Override ``kane``'s constraints.
    coordinates, speeds : (independent, dependent), optional
        Override ``kane``'s partitions (states or state indices).
    time : Symbol, optional
        The time (default ``dynamicsymbols._t``).
    """
    from sympy.physics.mechanics import dynamicsymbols
    t = sm.sympify(time) if time is not None else dynamicsymbols._t
    x, M_blocks, F = [], [], []
    hol, vel, coords, spds, qdot = [], [], None, None, {}
    if kane is not None:
        kb = _kane_blocks(kane)
        x += kb["states"]
        M_blocks.append(sm.Matrix(kb["M"]))
        F += kb["F"]
        hol, vel = kb["holonomic"], kb["velocity"]
        coords, spds = kb["coordinates"], kb["speeds"]
        qdot = kane.kindiffdict()
    r_default = []
    for mt in musculotendons:
        x += list(mt.x)
        M_blocks.append(sm.Matrix(mt.M))
        F += list(mt.F)
        r_default += list(mt.r)
    extra = _vector(states)
    if extra:
        if rhs is not None:
            if mass_matrix is not None or forcing is not None:
                raise ValueError("give rhs or mass_matrix and forcing, not both")
            Mx, Fx = sm.eye(len(extra)), _vector(rhs)
        else:
            Mx, Fx = sm.Matrix(mass_matrix), _vector(forcing)
        if Mx.shape != (len(extra), len(extra)) or len(Fx) != len(extra):
            raise ValueError(f"mass_matrix must be {len(extra)}x{len(extra)} "
                             f"and forcing/rhs have {len(extra)} entries")
        x += extra
        M_blocks.append(Mx)
        F += Fx
    elif rhs is not None or mass_matrix is not None or forcing is not None:
        raise ValueError("rhs, mass_matrix and forcing need states")
    if not x:
        raise ValueError("the model has no states")
    if len(set(x)) != len(x):
        raise ValueError(f"states must be distinct: {x}")
    M = sm.diag(*M_blocks)
    if holonomic is not None:
        hol = _vector(holonomic)
    if velocity_constraints is not None:
        vel = _vector(velocity_constraints)
    coords = coordinates if coordinates is not None else coords
    spds = speeds if speeds is not None else spds
    outputs = dict(outputs or {})

    def prepare(e):
        e = expand_curves(e)
        return e.xreplace(qdot) if qdot else e

    M = M.applyfunc(prepare)
    F = [prepare(f) for f in F]
    hol = [prepare(h) for h in hol]
    vel = [prepare(v) for v in vel]
    outputs = {str(k): prepare(v) for k, v in outputs.items()}
    every = list(M) + F + hol + vel + list(outputs.values())

    funcs = set().union(*(e.atoms(AppliedUndef) for e in every))
    if inputs is None:
        r = list(dict.fromkeys(r_default))
        r += sorted((f for f in funcs if f not in x and f not in r), key=str)
    else:
        r = _vector(inputs)
    if set(r) & set(x) or len(set(r)) != len(r):
        raise ValueError("inputs must be distinct and not states")
    if parameters is not None:
        p = _vector(parameters)
    elif isinstance(parameter_values, dict):
        p = [sm.sympify(k) for k in parameter_values]
    else:
        free = set().union(*(e.free_symbols for e in every)) - {t}
        p = sorted(free, key=str)
    if len(set(p)) != len(p) or not all(isinstance(s, sm.Symbol) for s in p):
        raise ValueError("parameters must be distinct Symbols")
    pvals = _values(parameter_values, p, "parameter_values")
    x0 = _values(initial_state, x, "initial_state", default=0.0)

    allowed_funcs, allowed_syms = set(x) | set(r), set(p) | {t}
    plain = {f: sm.Function(f.func.__name__)(*f.args) for f in allowed_funcs}

    def enc(e, what):
        if e.has(sm.Derivative):
            raise ValueError(f"{what}: contains {e.atoms(sm.Derivative)}")
        if e.has(sm.zoo, sm.nan, sm.oo, -sm.oo, sm.I):
            raise ValueError(f"{what}: contains a non-finite or complex constant")
        bad = {f for f in e.atoms(AppliedUndef) if f not in allowed_funcs}
        bad |= e.free_symbols - allowed_syms
        if bad:
            raise ValueError(f"{what}: undeclared {sorted(map(str, bad))}")
        text = sm.srepr(e)
        # srepr drops the assumptions of undefined functions: compare with
        # assumption-free states and inputs.
        if sm.sympify(text) != e.xreplace(plain):
            raise ValueError(f"{what}: srepr does not round-trip")
        return text

    n = len(x)
    data = {
        "format": FORMAT,
        "name": str(name),
        "sympy_version": sm.__version__,
        "time": sm.srepr(t),
        "states": [sm.srepr(s) for s in x],
        "inputs": [sm.srepr(s) for s in r],
        "parameters": [sm.srepr(s) for s in p],
        "mass_matrix": [[enc(M[i, j], f"mass_matrix[{i}][{j}]")
                         for j in range(n)] for i in range(n)],
        "forcing": [enc(f, f"forcing[{i}]") for i, f in enumerate(F)],
    }
    if hol:
        data["holonomic"] = [enc(h, f"holonomic[{i}]") for i, h in enumerate(hol)]
    if coords is not None:
        data["coordinates"] = {"independent": _indices(coords[0], x),
                               "dependent": _indices(coords[1], x)}
    if spds is not None:
        data["speeds"] = {"independent": _indices(spds[0], x),
                          "dependent": _indices(spds[1], x)}
    if vel:
        data["velocity_constraints"] = [enc(v, f"velocity_constraints[{i}]")
                                        for i, v in enumerate(vel)]
    data["parameter_values"] = pvals
    data["initial_state"] = x0
    if outputs:
        data["outputs"] = {k: enc(v, f"outputs.{k}") for k, v in outputs.items()}
    if path is not None:
        with open(path, "w") as fh:
            json.dump(data, fh, indent=1, allow_nan=False)
            fh.write("\n")
    return data


def load(path_or_dict):
    """Read a ``sympy-ode/1`` file (or its dict) back into SymPy objects:
    the same keys, expressions rebuilt with ``sympify`` (``mass_matrix`` a
    Matrix)."""
    if isinstance(path_or_dict, dict):
        data = path_or_dict
    else:
        with open(path_or_dict) as fh:
            data = json.load(fh)
    if data.get("format") != FORMAT:
        raise ValueError(f"not a {FORMAT} document")
    S = sm.sympify
    out = dict(data)
    out["time"] = S(data["time"])
    for key in ("states", "inputs", "parameters", "forcing", "holonomic",
                "velocity_constraints"):
        if key in data:
            out[key] = [S(s) for s in data[key]]
    out["mass_matrix"] = sm.Matrix([[S(s) for s in row] for row in data["mass_matrix"]])
    if "outputs" in data:
        out["outputs"] = {k: S(v) for k, v in data["outputs"].items()}
    return out
