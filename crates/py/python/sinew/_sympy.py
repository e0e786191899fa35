"""``from_sympy``: SymPy objects to a compiled model, in memory.

The expressions are walked once, in post order, each distinct subexpression
once (SymPy shares subtrees; equal ones are found by hash), into a tape of
nodes (see ``crates/py/src/tape.rs``) that the extension builds into its
hash-consed arena and compiles.  No ``srepr`` text and no ``sympify`` round
trip.  While walking, biomechanics characteristic curves are expanded
(``doit(deep=False)``) and every ``dq/dt`` is replaced by the kinematic
equations, as ``python/sinew_export.py`` does.
"""
import math
import sys

from ._model import _finite_scalar, _unknown, _rebuild
from ._assemble import gather, indices

__all__ = ["from_sympy"]

_I64 = 2 ** 63


class _Walker:
    """Post-order walk of SymPy expressions into tape nodes."""

    def __init__(self, t, subs):
        import sympy as sm
        from sympy.core.function import AppliedUndef
        self.sm, self.t, self.subs = sm, t, subs
        self.AppliedUndef = AppliedUndef
        try:
            from sympy.physics.biomechanics.curve import CharacteristicCurveFunction
        except ImportError:  # SymPy without biomechanics
            CharacteristicCurveFunction = ()
        self.Curve = CharacteristicCurveFunction
        self.nodes, self.memo = [], {}
        self.symbols, self.functions = {}, {}
        self.where = ""
        f = sm.functions
        self.unary = {f.sin: "sin", f.cos: "cos", f.tan: "tan", f.asin: "asin",
                      f.acos: "acos", f.atan: "atan", f.sinh: "sinh", f.cosh: "cosh",
                      f.tanh: "tanh", f.asinh: "asinh", f.acosh: "acosh", f.atanh: "atanh",
                      f.exp: "exp", f.Abs: "abs", f.sign: "sign"}
        self.cmp = {sm.StrictLessThan: "<", sm.LessThan: "<=", sm.StrictGreaterThan: ">",
                    sm.GreaterThan: ">="}
        self.nan = None

    def push(self, node):
        self.nodes.append(node)
        return len(self.nodes) - 1

    def const(self, x):
        return self.push(("f", float(x)))

    def unsupported(self, e, why=None):
        name = type(e).__name__
        why = why or ("supported: Add, Mul, Pow, numbers, symbols, functions of time, "
                      "sin ... atanh, exp, log, Abs, sign, atan2, Min, Max, Heaviside, "
                      "Piecewise with <, <=, >, >= conditions")
        return NotImplementedError(f"{self.where}: SymPy node {name} ({e}) is not supported; {why}")

    def walk(self, e):
        memo = self.memo
        k = memo.get(e)
        if k is not None:
            return k
        k = self._node(e)
        memo[e] = k
        return k

    def _node(self, e):
        sm = self.sm
        if e.is_Add:
            return self.push(("+", [self.walk(a) for a in e.args]))
        if e.is_Mul:
            return self.push(("*", [self.walk(a) for a in e.args]))
        if e.is_Pow:
            return self.push(("^", self.walk(e.base), self.walk(e.exp)))
        if e.is_Number:
            if e.is_Integer:
                p = int(e)
                return self.push(("i", p)) if -_I64 <= p < _I64 else self.const(p)
            if e.is_Rational:
                p, q = int(e.p), int(e.q)
                if -_I64 <= p < _I64 and q < _I64:
                    return self.push(("q", p, q))
                return self.const(p / q)
            if e.is_Float:
                return self.const(float(e))
            if e is sm.oo or e is -sm.oo:
                return self.const(float(e))
            raise self.unsupported(e, "the value is not a real number")
        if e.is_Symbol:
            if e == self.t:
                return self.push(("t",))
            self.symbols.setdefault(e.name, e)
            return self.push(("s", e.name))
        if e.is_NumberSymbol:  # pi, E, GoldenRatio, ...
            return self.const(float(e))
        if isinstance(e, self.AppliedUndef):
            if e.args != (self.t,):
                raise self.unsupported(e, f"functions must be of the time {self.t} alone")
            name = e.func.__name__
            self.functions.setdefault(name, e)
            return self.push(("d", name))
        if e.is_Derivative:
            if e in self.subs:
                return self.walk(self.subs[e])
            raise ValueError(f"{self.where}: contains the derivative {e}, which no kinematic "
                             "equation defines")
        if self.Curve and isinstance(e, self.Curve):
            return self.walk(e.doit(deep=False))
        cls = e.func
        name = self.unary.get(cls)
        if name is not None:
            return self.push(("u", name, self.walk(e.args[0])))
        if cls is sm.log:
            x = self.walk(e.args[0])
            if len(e.args) == 1:
                return self.push(("u", "log", x))
            lb = self.push(("u", "log", self.walk(e.args[1])))
            inv = self.push(("^", lb, self.push(("i", -1))))
            return self.push(("*", [self.push(("u", "log", x)), inv]))
        if cls is sm.atan2:
            return self.push(("atan2", self.walk(e.args[0]), self.walk(e.args[1])))
        if cls is sm.Min or cls is sm.Max:
            return self.push(("min" if cls is sm.Min else "max", [self.walk(a) for a in e.args]))
        if cls is sm.Heaviside:
            h0 = self.walk(e.args[1]) if len(e.args) > 1 else self.push(("q", 1, 2))
            return self.push(("H", self.walk(e.args[0]), h0))
        if cls is sm.Piecewise:
            return self._piecewise(e)
        raise self.unsupported(e)

    def _piecewise(self, e):
        sm = self.sm
        # Nested selects, first true condition wins; NaN where none holds.
        branches = []
        for expr, cond in e.args:
            if cond is sm.true:
                branches.append((expr, None))
                break
            if cond is sm.false:
                continue
            op = self.cmp.get(type(cond))
            if op is None:
                raise self.unsupported(cond, "Piecewise conditions must be <, <=, > or >= "
                                       "(or True/False)")
            branches.append((expr, (op, cond.lhs, cond.rhs)))
        if branches and branches[-1][1] is None:
            out = self.walk(branches.pop()[0])
        else:
            out = self.const(math.nan)
        for expr, (op, lhs, rhs) in reversed(branches):
            out = self.push(("?", op, self.walk(lhs), self.walk(rhs), self.walk(expr), out))
        return out

    def roots(self, exprs, what):
        out = []
        for i, ex in enumerate(exprs):
            self.where = f"{what}[{i}]" if not isinstance(i, str) else what
            out.append(self.walk(self.sm.sympify(ex)))
        return out


def _name(k):
    return k.name if hasattr(k, "name") else (k.func.__name__ if hasattr(k, "func") else str(k))


def from_sympy(obj=None, *, musculotendons=(), states=None, rhs=None, mass_matrix=None,
               forcing=None, inputs=None, parameters=None, parameter_values=None,
               initial_state=None, outputs=None, holonomic=None, velocity_constraints=None,
               coordinates=None, speeds=None, time=None, name="model"):
    """Compile a SymPy model in memory; returns a :class:`sinew.Model`.

    ``obj``: a ``KanesMethod`` after ``kanes_equations``, a
    ``sympy.physics.mechanics.System`` after ``form_eoms``, a
    ``LagrangesMethod`` after ``form_lagranges_equations`` (its speeds
    ``<q>_dot(t) = dq/dt`` become states), or ``None``.  ``musculotendons``:
    ``sympy.physics.biomechanics`` musculotendons (their activation states and
    excitation inputs).  Explicit ``states`` with ``rhs`` (``dx/dt = rhs``) or
    ``mass_matrix`` and ``forcing`` add further states.

    ``parameter_values``: ``{symbol or name: value}`` for every constant
    symbol of the equations (their order is the model's parameter order unless
    ``parameters`` is given).  ``inputs``: default the musculotendon
    excitations, then every other function of time, by name.
    ``initial_state``: ``{state or name: value}`` or a vector (default 0).
    ``outputs``: ``{name: expression}``.  ``holonomic``,
    ``velocity_constraints``, ``coordinates``, ``speeds`` override those of
    ``obj``.

    Raises ``TypeError`` for an object of another kind, ``NotImplementedError``
    naming an unsupported SymPy node and the field it is in, ``KeyError`` for
    a parameter value whose key is not a symbol of the model, ``ValueError``
    for missing values, shapes and undeclared functions."""
    import sympy as sm
    from sympy.physics.mechanics import dynamicsymbols
    t = sm.sympify(time) if time is not None else dynamicsymbols._t
    b = gather(obj, musculotendons=musculotendons, states=states, rhs=rhs,
               mass_matrix=mass_matrix, forcing=forcing, holonomic=holonomic,
               velocity_constraints=velocity_constraints, coordinates=coordinates,
               speeds=speeds)
    w = _Walker(t, b.subs)
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 20000))
    try:
        M = b.M
        n = len(b.x)
        m_ids = []
        for i in range(n):
            for j in range(n):
                w.where = f"mass_matrix[{i}][{j}]"
                m_ids.append(w.walk(M[i, j]))
        f_ids = w.roots(b.F, "forcing")
        h_ids = w.roots(b.holonomic, "holonomic")
        v_ids = w.roots(b.velocity, "velocity_constraints")
        out_ids = []
        for k, ex in dict(outputs or {}).items():
            w.where = f"outputs.{k}"
            out_ids.append((str(k), w.walk(sm.sympify(ex))))
    finally:
        sys.setrecursionlimit(limit)

    state_names = []
    for s in b.x:
        if not isinstance(s, w.AppliedUndef) or s.args != (t,):
            raise ValueError(f"state {s} must be a function of the time {t} alone")
        state_names.append(s.func.__name__)
    if inputs is None:
        r = [_name(e) for e in dict.fromkeys(b.r_default)]
        r += sorted(f for f in w.functions if f not in state_names and f not in r)
    else:
        r = [_name(e) for e in inputs]
    undeclared = sorted(set(w.functions) - set(state_names) - set(r))
    if undeclared:
        raise ValueError(f"functions of time {undeclared} appear in the equations but are "
                         "neither states nor inputs")
    if len(set(r)) != len(r) or set(r) & set(state_names):
        raise ValueError(f"inputs {r} must be distinct and not states")

    values = {}
    if parameter_values is not None and not hasattr(parameter_values, "items"):
        raise TypeError("parameter_values must be a dict {symbol or name: value}")
    for k, v in (parameter_values or {}).items():
        values[_name(k)] = _finite_scalar(v, f"parameter_values[{_name(k)!r}]")
    if parameters is not None:
        p = [_name(s) for s in parameters]
    elif parameter_values is not None:
        p = list(values)
    else:
        p = sorted(w.symbols)
    # a value for a symbol the equations do not contain is a mistake (unless declared)
    declared = set(w.symbols) | (set(p) if parameters is not None else set())
    unknown = [k for k in values if k not in declared]
    if unknown:
        raise _unknown("parameter", unknown[0], sorted(w.symbols))
    missing = sorted(set(w.symbols) - set(p))
    if missing:
        raise ValueError(f"symbols {missing} appear in the equations but have no value in "
                         "parameter_values")
    no_value = [s for s in p if s not in values]
    if no_value:
        raise ValueError(f"parameter_values has no value for {no_value}")

    if initial_state is None:
        x0 = [0.0] * n
    elif hasattr(initial_state, "items"):
        x0 = [0.0] * n
        for k, v in initial_state.items():
            key = _name(k)
            if key not in state_names:
                raise _unknown("state", key, state_names)
            x0[state_names.index(key)] = _finite_scalar(v, f"initial_state[{key!r}]")
    else:
        x0 = [_finite_scalar(v, f"initial_state[{i}]") for i, v in enumerate(initial_state)]
        if len(x0) != n:
            raise ValueError(f"initial_state has {len(x0)} entries, the model has {n} states")

    nodes = w.nodes
    atom = {}

    def ref(tag, nm):
        key = (tag, nm)
        if key not in atom:
            nodes.append((tag, nm))
            atom[key] = len(nodes) - 1
        return atom[key]

    def part(pair):
        if pair is None:
            return None
        return (indices(pair[0], b.x), indices(pair[1], b.x))

    spec = {
        "name": str(name),
        "n_states": n,
        "states": [ref("d", s) for s in state_names],
        "inputs": [ref("d", s) for s in r],
        "parameters": [ref("s", s) for s in p],
        "parameter_values": [values[s] for s in p],
        "initial_state": x0,
        "mass_matrix": m_ids,
        "forcing": f_ids,
        "holonomic": h_ids,
        "velocity_constraints": v_ids,
        "coordinates": part(b.coordinates),
        "speeds": part(b.speeds),
        "outputs": out_ids,
    }
    return _rebuild("tape", nodes, spec)

