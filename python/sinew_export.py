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
its independent/dependent coordinates and speeds are exported too.
``kane=`` also takes a ``sympy.physics.mechanics.System`` after
``form_eoms()`` and a ``LagrangesMethod`` after
``form_lagranges_equations()`` (without constraints; its speeds
``<q>_dot(t) = dq/dt`` become states).  Models without either pass
``states`` with ``rhs`` (``dx/dt = rhs``) or with ``mass_matrix`` and
``forcing``; these blocks may also be appended to a mechanics model's.

Before writing, every expression has its biomechanics characteristic curves
expanded into elementary functions (SymPy's evaluated form,
``doit(deep=False)``) and every ``dq/dt`` replaced by the kinematic
equations; it must then contain only the time, the parameters, the states
and the inputs, no derivative, no non-finite or complex constant and only
the node types Sinew reads (``NotImplementedError`` names any other).
Expressions are printed by a memoizing ``srepr`` (shared subexpressions
printed once; the text is ``srepr``'s with the arguments of ``Add``/``Mul``
in SymPy's storage order), so ``sympify`` of each string rebuilds the
expression.  Violations raise ``ValueError``.

When the model has constraints and no ``initial_state`` is given, the
dependent coordinates and speeds of the default (zero) state are solved from
the constraints (Newton from the zero guess, then the linear velocity
constraints); if that fails, the state is left at zero and the file says so
in ``initial_state_note``.

Functions: ``export`` (write), ``load`` (read back into SymPy),
``expand_curves``.  The model assembly (``gather``) is shared with the
``sinew`` package: ``crates/py/python/sinew/_assemble.py``.
"""
import importlib.util
import json
import math
import os
import sys

import sympy as sm
from sympy.core.function import AppliedUndef

FORMAT = "sympy-ode/1"

__all__ = ["FORMAT", "export", "load", "expand_curves"]


def _load_assemble():
    """``sinew._assemble`` from this repository (no compiled extension
    needed), else from the installed ``sinew`` package."""
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "crates", "py", "python", "sinew", "_assemble.py")
    if os.path.exists(path):
        spec = importlib.util.spec_from_file_location("_sinew_assemble", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    from sinew import _assemble
    return _assemble


_assemble = _load_assemble()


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


class _Printer:
    """A memoizing ``srepr`` of the node types Sinew reads: each distinct
    subexpression is printed once; curves are expanded and ``subs``
    (``dq/dt`` by the kinematic equations) applied while printing."""

    _FUNCS = {"sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh",
              "acosh", "atanh", "exp", "log", "Abs", "sign", "atan2", "Min", "Max",
              "Heaviside", "Piecewise", "ExprCondPair", "StrictLessThan", "LessThan",
              "StrictGreaterThan", "GreaterThan"}

    def __init__(self, subs, allowed_funcs, allowed_syms):
        try:
            from sympy.physics.biomechanics.curve import CharacteristicCurveFunction
        except ImportError:
            CharacteristicCurveFunction = ()
        self.curve = CharacteristicCurveFunction
        self.subs, self.funcs, self.syms = subs, allowed_funcs, allowed_syms
        self.memo = {}
        self.where = ""

    def __call__(self, e, where):
        self.where = where
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 20000))
        try:
            return self.text(sm.sympify(e))
        finally:
            sys.setrecursionlimit(limit)

    def text(self, e):
        s = self.memo.get(e)
        if s is None:
            s = self.memo[e] = self._text(e)
        return s

    def _text(self, e):
        if e.is_Add or e.is_Mul or e.is_Pow:
            return f"{type(e).__name__}({', '.join(self.text(a) for a in e.args)})"
        if e.is_Number:
            if e.is_finite is False or e is sm.nan or not e.is_real:
                raise ValueError(f"{self.where}: contains a non-finite or complex constant {e}")
            return sm.srepr(e)
        if e.is_Symbol:
            if e not in self.syms:
                raise ValueError(f"{self.where}: undeclared symbol {e}")
            return sm.srepr(e)
        if e.is_NumberSymbol or e is sm.true or e is sm.false:
            return sm.srepr(e)
        if isinstance(e, AppliedUndef):
            if e not in self.funcs:
                raise ValueError(f"{self.where}: undeclared function of time {e}")
            return f"Function({e.func.__name__!r})({', '.join(self.text(a) for a in e.args)})"
        if e.is_Derivative:
            if e in self.subs:
                return self.text(self.subs[e])
            raise ValueError(f"{self.where}: contains the derivative {e}")
        if self.curve and isinstance(e, self.curve):
            return self.text(e.doit(deep=False))
        name = type(e).__name__
        if name in self._FUNCS:
            return f"{name}({', '.join(self.text(a) for a in e.args)})"
        if e.has(sm.I) or e.has(sm.zoo):
            raise ValueError(f"{self.where}: contains a non-finite or complex constant")
        raise NotImplementedError(f"{self.where}: SymPy node {name} ({e}) is not supported; "
                                  f"Sinew reads Add, Mul, Pow, numbers, symbols, functions of "
                                  f"time and {', '.join(sorted(self._FUNCS))}")


def _free(exprs, subs, t):
    """Symbols and functions of time in ``exprs`` (after ``subs`` and curve
    expansion), found on the expression DAG."""
    syms, funcs, seen = set(), set(), set()
    try:
        from sympy.physics.biomechanics.curve import CharacteristicCurveFunction as curve
    except ImportError:
        curve = ()
    stack = list(exprs)
    while stack:
        e = stack.pop()
        if e in seen:
            continue
        seen.add(e)
        if e.is_Symbol:
            if e != t:
                syms.add(e)
        elif isinstance(e, AppliedUndef):
            funcs.add(e)
        elif e.is_Derivative and e in subs:
            stack.append(subs[e])
        elif curve and isinstance(e, curve):
            stack.append(e.doit(deep=False))
        else:
            stack.extend(e.args)
    return syms, funcs


def _consistent_default(x, hol, vel, coords, spds, x0, p, pvals, subs):
    """The zero state with its dependent coordinates and speeds solved from
    the constraints (Newton on ``hol``, then the velocity constraints, linear
    in the speeds), or ``(x0, note)`` saying why not."""
    import numpy as np
    rep = {s: v for s, v in zip(p, pvals)}
    x0 = list(x0)
    try:
        if hol and coords is not None:
            dep = _assemble.indices(coords[1], x)
            if len(dep) != len(hol):
                return x0, f"{len(hol)} holonomic constraints but {len(dep)} dependent coordinates"
            g = sm.Matrix([sm.sympify(h).xreplace(subs) for h in hol]).xreplace(rep)
            qd = [x[i] for i in dep]
            f = sm.lambdify([x], list(g), "math")
            jf = sm.lambdify([x], g.jacobian(qd).tolist(), "math")
            for _ in range(50):
                r = np.array(f(x0), dtype=float).ravel()
                if np.max(np.abs(r)) < 1e-13:
                    break
                step = np.linalg.solve(np.array(jf(x0), dtype=float), r)
                for k, i in enumerate(dep):
                    x0[i] -= step[k]
            else:
                return [0.0] * len(x), "Newton on the holonomic constraints did not converge from the zero guess"
        if vel and spds is not None:
            dep = _assemble.indices(spds[1], x)
            h = sm.Matrix([sm.sympify(v).xreplace(subs) for v in vel]).xreplace(rep)
            ud = [x[i] for i in dep]
            A = h.jacobian(ud)
            b = h.xreplace({u: 0 for u in ud})
            fa = sm.lambdify([x], A.tolist(), "math")
            fb = sm.lambdify([x], list(b), "math")
            sol = np.linalg.solve(np.array(fa(x0), dtype=float), -np.array(fb(x0), dtype=float).ravel())
            for k, i in enumerate(dep):
                x0[i] = float(sol[k])
    except (np.linalg.LinAlgError, ZeroDivisionError, ValueError, TypeError) as err:
        return [0.0] * len(x), f"the constraints could not be solved from the zero guess ({err})"
    if not all(math.isfinite(v) for v in x0):
        return [0.0] * len(x), "the constraints have no finite solution from the zero guess"
    return [float(v) for v in x0], None


def export(path, obj=None, *, name="model", kane=None, musculotendons=(),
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
    obj, kane : KanesMethod, System or LagrangesMethod, optional
        The mechanics (either argument): a ``KanesMethod`` after
        ``kanes_equations`` contributes states ``q, u``, its full mass matrix
        and forcing, its constraints and partitions, and its kinematic
        equations (substituted for every ``dq/dt``); a ``System`` after
        ``form_eoms`` the same through its ``eom_method``; a
        ``LagrangesMethod`` after ``form_lagranges_equations`` states ``q``
        and ``<q>_dot``.  Anything else is a ``TypeError`` saying what is
        accepted.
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
        Initial state; states missing from a dict start at 0.  Omitted: zero,
        made consistent with the constraints when they can be solved from
        there (else ``initial_state_note`` in the file says why not).
    outputs : dict[str, Expr], optional
        Named quantities of ``(t, x, r, p)``.
    holonomic, velocity_constraints : sequence, optional
        Override the mechanics' constraints.
    coordinates, speeds : (independent, dependent), optional
        Override the partitions (states or state indices).
    time : Symbol, optional
        The time (default ``dynamicsymbols._t``).
    """
    from sympy.physics.mechanics import dynamicsymbols
    if obj is not None and kane is not None:
        raise ValueError("give the mechanics once: as the second argument or as kane=")
    t = sm.sympify(time) if time is not None else dynamicsymbols._t
    b = _assemble.gather(obj if obj is not None else kane, musculotendons=musculotendons,
                         states=states, rhs=rhs, mass_matrix=mass_matrix, forcing=forcing,
                         holonomic=holonomic, velocity_constraints=velocity_constraints,
                         coordinates=coordinates, speeds=speeds)
    x, M, F = b.x, b.M, b.F
    hol, vel, coords, spds, subs = b.holonomic, b.velocity, b.coordinates, b.speeds, b.subs
    outputs = {str(k): sm.sympify(v) for k, v in dict(outputs or {}).items()}
    every = list(M) + F + hol + vel + list(outputs.values())
    free, funcs = _free(every, subs, t)
    if inputs is None:
        r = list(dict.fromkeys(b.r_default))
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
        p = sorted(free, key=str)
    if len(set(p)) != len(p) or not all(isinstance(s, sm.Symbol) for s in p):
        raise ValueError("parameters must be distinct Symbols")
    pvals = _values(parameter_values, p, "parameter_values")
    note = None
    if initial_state is None and (hol or vel):
        x0, note = _consistent_default(x, hol, vel, coords, spds, [0.0] * len(x), p, pvals, subs)
    else:
        x0 = _values(initial_state, x, "initial_state", default=0.0)

    enc = _Printer(subs, set(x) | set(r), set(p) | {t})
    n = len(x)
    data = {
        "format": FORMAT,
        "name": str(name),
        "sympy_version": sm.__version__,
        "time": sm.srepr(t),
        "states": [enc(s, f"states[{i}]") for i, s in enumerate(x)],
        "inputs": [enc(s, f"inputs[{i}]") for i, s in enumerate(r)],
        "parameters": [sm.srepr(s) for s in p],
        "mass_matrix": [[enc(M[i, j], f"mass_matrix[{i}][{j}]")
                         for j in range(n)] for i in range(n)],
        "forcing": [enc(f, f"forcing[{i}]") for i, f in enumerate(F)],
    }
    if hol:
        data["holonomic"] = [enc(h, f"holonomic[{i}]") for i, h in enumerate(hol)]
    if coords is not None:
        data["coordinates"] = {"independent": _assemble.indices(coords[0], x),
                               "dependent": _assemble.indices(coords[1], x)}
    if spds is not None:
        data["speeds"] = {"independent": _assemble.indices(spds[0], x),
                          "dependent": _assemble.indices(spds[1], x)}
    if vel:
        data["velocity_constraints"] = [enc(v, f"velocity_constraints[{i}]")
                                        for i, v in enumerate(vel)]
    data["parameter_values"] = pvals
    data["initial_state"] = x0
    if note is not None:
        data["initial_state_note"] = f"not consistent with the constraints: {note}"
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
