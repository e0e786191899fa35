"""The blocks of a first-order model ``M dx/dt = F`` from SymPy objects.

Shared by ``sinew.from_sympy`` and the file exporter ``python/sinew_export.py``
(which loads this file by path, so it needs only SymPy, not the compiled
extension).  ``gather`` accepts a ``KanesMethod`` after ``kanes_equations``, a
``sympy.physics.mechanics.System`` after ``form_eoms``, a ``LagrangesMethod``
after ``form_lagranges_equations`` (without constraints), musculotendons, and
explicit ``states`` with ``rhs`` or ``mass_matrix`` and ``forcing``.
"""
import numbers

import sympy as sm

__all__ = ["gather", "ModelBlocks"]


class ModelBlocks:
    """States ``x``, mass matrix ``M`` (a Matrix), forcing ``F`` (a list),
    holonomic and velocity constraints, the coordinate and speed partitions
    ``(independent, dependent)`` (or ``None``), ``subs`` (a dict applied to
    every expression: ``dq/dt`` by the kinematic equations) and the default
    inputs ``r_default``."""

    def __init__(self):
        self.x, self.M_blocks, self.F = [], [], []
        self.holonomic, self.velocity = [], []
        self.coordinates = self.speeds = None
        self.subs, self.r_default = {}, []

    @property
    def M(self):
        return sm.diag(*self.M_blocks) if self.M_blocks else sm.zeros(0, 0)


def _vector(seq):
    if seq is None:
        return []
    if isinstance(seq, sm.MatrixBase):
        return list(seq)
    return [sm.sympify(s) for s in seq]


def _describe(obj):
    return f"{type(obj).__module__}.{type(obj).__name__}"


_ACCEPTS = ("a KanesMethod after kanes_equations(), a sympy.physics.mechanics.System "
            "after form_eoms(), a LagrangesMethod after form_lagranges_equations(), "
            "or None with states= and rhs= (or mass_matrix= and forcing=)")


def _kane(b, kane):
    if getattr(kane, "_fr", None) is None or getattr(kane, "_frstar", None) is None:
        raise ValueError("the KanesMethod has no equations of motion yet: "
                         "call kane.kanes_equations(bodies, loads) first")
    q, u = list(kane.q), list(kane.u)
    b.x += q + u
    b.M_blocks.append(sm.Matrix(kane.mass_matrix_full))
    b.F += list(kane.forcing_full)
    f_h = getattr(kane, "_f_h", sm.Matrix())
    b.holonomic += list(f_h)
    k_nh, f_nh = getattr(kane, "_k_nh", sm.Matrix()), getattr(kane, "_f_nh", sm.Matrix())
    if len(k_nh):
        b.velocity += list(k_nh * kane.u + f_nh)
    nqd, nud = len(getattr(kane, "_qdep", [])), len(getattr(kane, "_udep", []))
    if nqd:
        b.coordinates = (q[:len(q) - nqd], q[len(q) - nqd:])
    if nud:
        b.speeds = (u[:len(u) - nud], u[len(u) - nud:])
    b.subs.update(kane.kindiffdict())


def _lagrange(b, lm):
    from sympy.physics.mechanics import dynamicsymbols
    if getattr(lm, "eom", None) is None:
        raise ValueError("the LagrangesMethod has no equations of motion yet: "
                         "call lm.form_lagranges_equations() first")
    if len(getattr(lm, "lam_vec", [])):
        raise NotImplementedError(
            "a LagrangesMethod with constraints (Lagrange multipliers "
            f"{list(lm.lam_vec)}) is not supported: its multipliers are not states; "
            "model it with KanesMethod or System (which eliminate them)")
    q = list(lm.q)
    t = dynamicsymbols._t
    # The speeds the Lagrangian defines, u_i = dq_i/dt, as states of their own.
    u = [dynamicsymbols(f"{qi.func.__name__}_dot") for qi in q]
    qd = {qi.diff(t): ui for qi, ui in zip(q, u)}
    qdd = {qi.diff(t, 2): ui.diff(t) for qi, ui in zip(q, u)}
    b.x += q + u
    M = sm.Matrix(lm.mass_matrix_full).xreplace(qdd).xreplace(qd)
    b.M_blocks.append(M)
    b.F += [f.xreplace(qdd).xreplace(qd) for f in lm.forcing_full]


def gather(obj=None, *, musculotendons=(), states=None, rhs=None,
           mass_matrix=None, forcing=None, holonomic=None,
           velocity_constraints=None, coordinates=None, speeds=None):
    """The blocks of the model made of ``obj``, ``musculotendons`` and the
    explicit ``states`` (see the module doc); raises ``TypeError`` for an
    object of another kind, ``ValueError`` for one without equations."""
    from sympy.physics.mechanics import KanesMethod, LagrangesMethod
    b = ModelBlocks()
    if obj is None:
        pass
    elif isinstance(obj, KanesMethod):
        _kane(b, obj)
    elif isinstance(obj, LagrangesMethod):
        _lagrange(b, obj)
    elif type(obj).__name__ == "System" and hasattr(obj, "eom_method"):
        method = obj.eom_method
        if method is None:
            raise ValueError("the System has no equations of motion yet: call system.form_eoms() first")
        if isinstance(method, KanesMethod):
            _kane(b, method)
        elif isinstance(method, LagrangesMethod):
            _lagrange(b, method)
        else:
            raise TypeError(f"System.eom_method is a {_describe(method)}; accepted: {_ACCEPTS}")
    else:
        raise TypeError(f"got a {_describe(obj)}; accepted: {_ACCEPTS}")
    for i, mt in enumerate(musculotendons):
        if not all(hasattr(mt, a) for a in ("x", "M", "F", "r")):
            raise TypeError(f"musculotendons[{i}] is a {_describe(mt)}: expected a "
                            "sympy.physics.biomechanics musculotendon (with x, M, F, r)")
        b.x += list(mt.x)
        b.M_blocks.append(sm.Matrix(mt.M))
        b.F += list(mt.F)
        b.r_default += list(mt.r)
    extra = _vector(states)
    if extra:
        if rhs is not None:
            if mass_matrix is not None or forcing is not None:
                raise ValueError("give rhs or mass_matrix and forcing, not both")
            Mx, Fx = sm.eye(len(extra)), _vector(rhs)
        else:
            if mass_matrix is None or forcing is None:
                raise ValueError("states need rhs=, or mass_matrix= and forcing=")
            Mx, Fx = sm.Matrix(mass_matrix), _vector(forcing)
        if Mx.shape != (len(extra), len(extra)) or len(Fx) != len(extra):
            raise ValueError(f"{len(extra)} states: mass_matrix must be {len(extra)}x{len(extra)} "
                             f"(got {Mx.shape[0]}x{Mx.shape[1]}) and forcing/rhs have "
                             f"{len(extra)} entries (got {len(Fx)})")
        b.x += extra
        b.M_blocks.append(Mx)
        b.F += Fx
    elif rhs is not None or mass_matrix is not None or forcing is not None:
        raise ValueError("rhs, mass_matrix and forcing need states=")
    if not b.x:
        raise ValueError(f"the model has no states; give {_ACCEPTS}")
    if len(set(b.x)) != len(b.x):
        raise ValueError(f"states must be distinct: {b.x}")
    if holonomic is not None:
        b.holonomic = _vector(holonomic)
    if velocity_constraints is not None:
        b.velocity = _vector(velocity_constraints)
    if coordinates is not None:
        b.coordinates = coordinates
    if speeds is not None:
        b.speeds = speeds
    return b


def indices(items, states):
    """Positions of ``items`` (states or integers) in ``states``."""
    out = []
    for s in items:
        if isinstance(s, numbers.Integral):
            out.append(int(s))
        else:
            s = sm.sympify(s)
            if s not in states:
                raise ValueError(f"{s} is not a state")
            out.append(states.index(s))
    return out
