"""``Model``, ``Solution``, ``PiecewiseConstant`` and the errors: the
user-facing layer over the compiled extension ``sinew._sinew``.

Every argument is checked here by name before the extension sees it: a wrong
shape is a ``ValueError`` naming the vector and the model's names, an unknown
name a ``KeyError`` with the nearest valid one, a non-finite value a
``ValueError`` naming the entry.
"""
import difflib
import math
import numbers
import warnings

import numpy as np

from . import _sinew

__all__ = ["Model", "Solution", "PiecewiseConstant", "SinewError",
           "IntegrationError", "load", "METHODS"]

SinewError = _sinew.SinewError


class IntegrationError(SinewError):
    """The integration stopped before the end time.

    ``sol`` is the partial :class:`Solution` (``status == -1``,
    ``success == False``): every accepted sample up to the failure, with its
    outputs and work counters; ``str(err)`` is the failure message (cause, last
    accepted time and state)."""

    def __init__(self, message, sol):
        super().__init__(message)
        self.sol = sol


# SciPy's names (case-insensitive) to Sinew's; LSODA has no counterpart.
_ALIASES = {"rk45": "dopri5", "radau": "radau5"}
METHODS = ("dopri5", "tsit5", "dop853", "radau5", "rodas5p", "bdf")
_RTOL_FLOOR = 100 * np.finfo(float).eps


def _method(name):
    if not isinstance(name, str):
        raise TypeError(f"method must be a str, got {type(name).__name__}")
    key = name.lower()
    key = _ALIASES.get(key, key)
    if key == "lsoda":
        raise ValueError("method 'LSODA' is not available: use 'BDF' (or 'Radau') for stiff "
                         "problems and 'RK45' (dopri5) or 'DOP853' otherwise")
    if key not in METHODS:
        raise ValueError(f"unknown method {name!r}: expected one of {', '.join(METHODS)} "
                         "or SciPy's RK45, DOP853, Radau, BDF")
    return key


def nearest(name, names):
    """The valid name closest to ``name`` (for error messages)."""
    close = difflib.get_close_matches(str(name), list(names), n=1, cutoff=0.0)
    return close[0] if close else None


def _unknown(kind, name, names):
    near = nearest(name, names)
    hint = f"; did you mean {near!r}?" if near is not None else ""
    return KeyError(f"unknown {kind} {name!r}{hint} (the model's {kind}s: {', '.join(names)})")


def _finite_scalar(v, what):
    if isinstance(v, bool) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise TypeError(f"{what} must be a real number, got {type(v).__name__}") from None
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{what} = {v} is not finite")
    return v


def _short(names, limit=6):
    names = list(names)
    if len(names) <= limit:
        return ", ".join(names)
    return ", ".join(names[:3]) + ", ..., " + ", ".join(names[-2:])


def _vector(v, n, what, names, kind):
    """``v`` as a float64 vector of ``n`` finite entries."""
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{what} must be an array of {n} numbers") from None
    if a.ndim != 1 or a.shape[0] != n:
        shape = f"{a.shape[0]} entries" if a.ndim == 1 else f"shape {a.shape}"
        raise ValueError(f"{what} has {shape}, the model has {n} {kind} ({_short(names)})")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{what}[{i}] ({names[i]}) = {a[i]} is not finite")
    return np.ascontiguousarray(a)


class PiecewiseConstant:
    """Inputs held constant between break times.

    ``values[0]`` holds for ``t < breaks[0]``, ``values[i]`` for
    ``breaks[i-1] <= t < breaks[i]``, the last for ``t >= breaks[-1]``: with K
    breaks (strictly increasing) there are K + 1 rows of one value per input.
    The integrator stops at every break, so no step straddles a jump."""

    def __init__(self, breaks=(), values=()):
        self.breaks = [float(b) for b in np.asarray(breaks, dtype=float).reshape(-1)]
        vals = np.asarray(values, dtype=float)
        if vals.ndim == 1:
            vals = vals.reshape(1, -1) if not self.breaks else vals.reshape(-1, 1)
        if vals.ndim != 2:
            raise ValueError(f"values must be a 2-D array (one row per segment), got shape {vals.shape}")
        self.values = vals.tolist()
        if len(self.values) != len(self.breaks) + 1:
            raise ValueError(f"{len(self.breaks)} breaks need {len(self.breaks) + 1} rows of "
                             f"values, got {len(self.values)}")
        for i, b in enumerate(self.breaks):
            if not math.isfinite(b):
                raise ValueError(f"breaks[{i}] = {b} is not finite")
            if i and b <= self.breaks[i - 1]:
                raise ValueError(f"breaks must be strictly increasing: breaks[{i}] = {b} "
                                 f"after {self.breaks[i - 1]}")
        bad = np.argwhere(~np.isfinite(vals))
        if bad.size:
            i, j = map(int, bad[0])
            raise ValueError(f"values[{i}][{j}] = {vals[i, j]} is not finite")

    @classmethod
    def constant(cls, values):
        """Inputs constant in time."""
        return cls([], [list(np.asarray(values, dtype=float).reshape(-1))])

    def __repr__(self):
        return f"PiecewiseConstant(breaks={self.breaks}, values={self.values})"

    def __eq__(self, other):
        return (isinstance(other, PiecewiseConstant) and self.breaks == other.breaks
                and self.values == other.values)

    def __reduce__(self):
        return (PiecewiseConstant, (self.breaks, self.values))


class Solution:
    """A simulation's result, in the layout of SciPy's ``solve_ivp``.

    Attributes: ``t`` (n_t,), ``y`` (n_states, n_t), ``outputs`` (dict name ->
    (n_t,)), ``state_names``, ``status`` (0 reached the end, -1 failed),
    ``success`` (``status >= 0``), ``message``, ``nfev``, ``njev``, ``nlu``,
    ``naccept``, ``nreject``, ``integrate_s`` (seconds the Rust ``Simulator``
    call took: set-up, integration and outputs).  ``sol["q1"]`` is a state's or an output's row."""

    def __init__(self, t, y, outputs, state_names, stats, failure, integrate_s=0.0):
        self.t, self.y, self.outputs = t, y, dict(outputs)
        self.state_names = list(state_names)
        self.nfev, self.njev, self.nlu, self.naccept, self.nreject = stats
        self.integrate_s = integrate_s
        self.status = 0 if failure is None else -1
        self.success = failure is None
        self.message = ("The solver successfully reached the end of the integration interval."
                        if failure is None else failure)

    def __getitem__(self, name):
        if name in self.outputs:
            return self.outputs[name]
        if name in self.state_names:
            return self.y[self.state_names.index(name)]
        raise _unknown("state or output", name, self.state_names + list(self.outputs))

    def __repr__(self):
        return (f"Solution(success={self.success}, n_t={self.t.shape[0]}, "
                f"n_states={self.y.shape[0]}, nfev={self.nfev}, message={self.message!r})")


class Model:
    """A model compiled to native code.

    Made by :func:`sinew.load`, :func:`sinew.from_sympy` or
    :func:`sinew.models.arm_lever`; immutable and safe to share between
    threads.  Pickling keeps the model's symbolic form (its ``sympy-ode/1``
    text or its expression tape) and compiles it again on loading."""

    def __init__(self, compiled, recipe):
        self._c = compiled
        self._recipe = recipe
        self._state_names = list(compiled.state_names)
        self._input_names = list(compiled.input_names)
        self._parameter_names = list(compiled.parameter_names)
        self._output_names = list(compiled.output_names)
        self._p0 = np.asarray(compiled.parameter_values, dtype=float)
        self._x0 = np.asarray(compiled.initial_state, dtype=float)
        self._pindex = {n: i for i, n in enumerate(self._parameter_names)}

    # -- names -------------------------------------------------------------
    @property
    def name(self):
        """The model's name."""
        return self._c.name

    @property
    def state_names(self):
        """State names, in order (a new list)."""
        return list(self._state_names)

    @property
    def input_names(self):
        """Input names, in order."""
        return list(self._input_names)

    @property
    def parameter_names(self):
        """Parameter names, in order."""
        return list(self._parameter_names)

    @property
    def output_names(self):
        """Output names, in order."""
        return list(self._output_names)

    @property
    def parameter_values(self):
        """Default parameter values, ``{name: value}`` (a copy)."""
        return dict(zip(self._parameter_names, self._p0.tolist()))

    @property
    def initial_state(self):
        """The default initial state (a copy)."""
        return self._x0.copy()

    def __repr__(self):
        return (f"<sinew.Model {self.name!r}: {len(self._state_names)} states, "
                f"{len(self._input_names)} inputs, {len(self._parameter_names)} parameters, "
                f"{len(self._output_names)} outputs>")

    # -- argument resolution -------------------------------------------------
    def _parameters(self, parameters):
        if parameters is None:
            return self._p0
        if not hasattr(parameters, "items"):
            raise TypeError("parameters must be a dict {name: value} (others keep their defaults)")
        p = self._p0.copy()
        for k, v in parameters.items():
            key = str(k)
            i = self._pindex.get(key)
            if i is None:
                raise _unknown("parameter", key, self._parameter_names)
            p[i] = _finite_scalar(v, f"parameters[{key!r}]")
        return p

    def _state(self, x, what="x0"):
        if x is None:
            return self._x0
        return _vector(x, len(self._state_names), what, self._state_names, "states")

    def _inputs(self, inputs):
        m = len(self._input_names)
        if inputs is None:
            return [], []
        if hasattr(inputs, "items"):
            r = [0.0] * m
            for k, v in inputs.items():
                key = str(k)
                if key not in self._input_names:
                    raise _unknown("input", key, self._input_names)
                r[self._input_names.index(key)] = _finite_scalar(v, f"inputs[{key!r}]")
            return [], [r]
        if not isinstance(inputs, PiecewiseConstant):
            inputs = PiecewiseConstant.constant(inputs)
        for i, row in enumerate(inputs.values):
            if len(row) != m:
                raise ValueError(f"inputs.values[{i}] has {len(row)} entries, the model has {m} "
                                 f"inputs ({_short(self._input_names)})")
        return list(inputs.breaks), [list(r) for r in inputs.values]

    @staticmethod
    def _tolerances(rtol, atol):
        rtol = _finite_scalar(rtol, "rtol")
        atol = _finite_scalar(atol, "atol")
        if rtol <= 0 or atol <= 0:
            raise ValueError(f"tolerances must be positive (rtol = {rtol}, atol = {atol})")
        if rtol < _RTOL_FLOOR:
            warnings.warn(f"rtol = {rtol} is too small; raised to {_RTOL_FLOOR:g} (100 eps)",
                          stacklevel=3)
            rtol = _RTOL_FLOOR
        return rtol, atol

    @staticmethod
    def _t_span(t_span):
        try:
            t0, t1 = (float(v) for v in t_span)
        except (TypeError, ValueError):
            raise ValueError(f"t_span must be two numbers (t0, t1), got {t_span!r}") from None
        if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
            raise ValueError(f"t_span = ({t0}, {t1}) must be finite with t0 < t1")
        return t0, t1

    @staticmethod
    def _t_eval(t_eval, t0, t1):
        if t_eval is None:
            return None
        te = np.ascontiguousarray(np.asarray(t_eval, dtype=float))
        if te.ndim != 1:
            raise ValueError(f"t_eval must be 1-D, got shape {te.shape}")
        if not np.all(np.isfinite(te)):
            raise ValueError(f"t_eval[{int(np.flatnonzero(~np.isfinite(te))[0])}] is not finite")
        if te.size and (te[0] < t0 or te[-1] > t1 or np.any(te < t0) or np.any(te > t1)):
            i = int(np.flatnonzero((te < t0) | (te > t1))[0])
            raise ValueError(f"t_eval[{i}] = {te[i]} is outside t_span ({t0}, {t1})")
        if np.any(np.diff(te) < 0):
            i = int(np.flatnonzero(np.diff(te) < 0)[0]) + 1
            raise ValueError(f"t_eval must be sorted: t_eval[{i}] = {te[i]} < t_eval[{i - 1}]")
        return te

    # -- computations --------------------------------------------------------
    def consistent_state(self, x_guess=None, parameters=None):
        """``x_guess`` (default: the model's initial state) with its dependent
        coordinates and speeds solved from the constraints (damped Newton at
        ``t = 0``) at ``parameters`` (dict by name; others keep defaults).
        A model without constraints returns the guess.  Raises ``SinewError``
        when Newton does not converge."""
        x = self._state(x_guess, "x_guess")
        p = self._parameters(parameters)
        return self._c.consistent_state(x, p)

    def simulate(self, t_span, x0=None, t_eval=None, parameters=None, inputs=None,
                 method="dopri5", rtol=1e-6, atol=1e-8, max_steps=1_000_000):
        """Integrate from ``t_span[0]`` to ``t_span[1]``; returns a :class:`Solution`.

        ``x0``: initial state (default: the model's); ``t_eval``: sample times
        (default: every accepted step); ``parameters``: dict by name, others
        keep their defaults; ``inputs``: a :class:`PiecewiseConstant`, a
        constant vector or a dict ``{input name: value}`` (default zero);
        ``method``: ``dopri5``, ``tsit5``, ``dop853``, ``radau5``, ``rodas5p``,
        ``bdf`` or SciPy's ``RK45``, ``DOP853``, ``Radau``, ``BDF`` (any case).
        The GIL is released while integrating.  Raises
        :class:`IntegrationError` (with the partial solution as ``.sol``) when
        the integration stops early, ``ValueError``/``KeyError``/``TypeError``
        for bad arguments."""
        t0, t1 = self._t_span(t_span)
        x = self._state(x0)
        te = self._t_eval(t_eval, t0, t1)
        p = self._parameters(parameters)
        breaks, values = self._inputs(inputs)
        m = _method(method)
        rtol, atol = self._tolerances(rtol, atol)
        if isinstance(max_steps, bool) or not isinstance(max_steps, numbers.Integral) or max_steps < 1:
            raise ValueError(f"max_steps must be a positive integer, got {max_steps!r}")
        t, y, outs, stats, failure, secs = self._c.simulate(
            t0, t1, x, p, te, breaks, values, m, rtol, atol, int(max_steps))
        sol = Solution(t, y, outs, self._state_names, stats, failure, secs)
        if failure is not None:
            raise IntegrationError(failure, sol)
        return sol

    def rhs_function(self, parameters=None, inputs=None):
        """``f(t, y) -> dy/dt`` (the explicit right-hand side ``M⁻¹F``) at
        ``parameters`` and ``inputs``, for ``scipy.integrate.solve_ivp``.  Each
        call evaluates the compiled kernel; ``y`` must have n_states
        entries (``ValueError`` otherwise)."""
        return self._c.rhs_function(list(self._parameters(parameters)), *self._inputs(inputs))

    def jacobian_function(self, parameters=None, inputs=None):
        """``jac(t, y) -> ∂f/∂y`` (n_states × n_states), for
        ``solve_ivp(..., jac=jac)``: the exact Jacobian the implicit
        integrators use."""
        return self._c.jacobian_function(list(self._parameters(parameters)), *self._inputs(inputs))

    def sweep(self, parameters, metrics, t_span, x0=None, inputs=None, method="dopri5",
              rtol=1e-6, atol=1e-8, threads=None, t_eval=None, max_steps=1_000_000):
        """Many runs: ``parameters`` maps names to equal-length arrays (run i
        takes entry i of each); returns ``{metric: array, "status": ...,
        "nfev": ...}`` with one entry per run.  See :mod:`sinew._sweep`."""
        from ._sweep import sweep
        return sweep(self, parameters, metrics, t_span, x0=x0, inputs=inputs, method=method,
                     rtol=rtol, atol=atol, threads=threads, t_eval=t_eval, max_steps=max_steps)

    # -- pickling ------------------------------------------------------------
    def __reduce__(self):
        return (_rebuild, self._recipe)


def _rebuild(kind, *payload):
    """A model from its recipe (what pickling keeps)."""
    if kind == "json":
        return Model(_sinew.CompiledModel.from_json(payload[0]), ("json",) + payload)
    if kind == "arm_lever":
        return Model(_sinew.CompiledModel.arm_lever(), ("arm_lever",))
    if kind == "tape":
        nodes, spec = payload
        return Model(_sinew.CompiledModel.from_tape(nodes, spec), ("tape", nodes, spec))
    raise ValueError(f"unknown model recipe {kind!r}")


def load(path):
    """Read and compile a ``sympy-ode/1`` model file (``ValueError`` naming
    the field for a malformed file, ``OSError`` if it cannot be read)."""
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    return _rebuild("json", text)
