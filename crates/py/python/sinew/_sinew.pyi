"""Stubs of the extension module ``sinew._sinew`` (positional, pre-checked
arguments: use :class:`sinew.Model`, which checks them by name)."""
from typing import Any, Optional, Sequence

import numpy as np
import numpy.typing as npt

class SinewError(Exception):
    """Base class of Sinew's errors (compiling, initial states, integration)."""

_Vec = npt.NDArray[np.float64]

class CompiledModel:
    """A model compiled to native kernels (immutable, shared by every thread)."""
    @staticmethod
    def from_json(text: str) -> "CompiledModel":
        """Read a ``sympy-ode/1`` document and compile it (``ValueError`` naming the field)."""
    @staticmethod
    def arm_lever() -> "CompiledModel":
        """The tutorial's arm-and-lever model, derived natively, compiled."""
    @staticmethod
    def from_tape(nodes: list[tuple[Any, ...]], spec: dict[str, Any]) -> "CompiledModel":
        """Build a model from the expression tape of ``sinew.from_sympy`` and compile it."""
    @property
    def name(self) -> str:
        """Model name."""
    @property
    def state_names(self) -> list[str]:
        """State names."""
    @property
    def input_names(self) -> list[str]:
        """Input names."""
    @property
    def parameter_names(self) -> list[str]:
        """Parameter names."""
    @property
    def output_names(self) -> list[str]:
        """Output names."""
    @property
    def parameter_values(self) -> list[float]:
        """Default parameter values."""
    @property
    def initial_state(self) -> list[float]:
        """Default initial state."""
    @property
    def has_constraints(self) -> bool:
        """Whether the model has constraints that ``consistent_state`` solves."""
    def consistent_state(self, x: _Vec, p: _Vec) -> _Vec:
        """``x`` with its dependent coordinates and speeds solved from the constraints at ``p``."""
    def simulate(
        self, t0: float, t1: float, x0: _Vec, p: _Vec, t_eval: Optional[_Vec],
        breaks: Sequence[float], values: Sequence[Sequence[float]], method_name: str,
        rtol: float, atol: float, max_steps: int,
    ) -> tuple[_Vec, _Vec, list[tuple[str, _Vec]], tuple[int, int, int, int, int], Optional[str],
               float]:
        """``(t, y (n_states, n_t), outputs, (nfev, njev, nlu, naccept, nreject), failure,
        integrate_s)``."""
    def rhs_function(self, p: Sequence[float], breaks: Sequence[float],
                     values: Sequence[Sequence[float]]) -> "RhsFunction":
        """The right-hand side ``f(t, y)`` at parameters ``p`` and these inputs."""
    def jacobian_function(self, p: Sequence[float], breaks: Sequence[float],
                          values: Sequence[Sequence[float]]) -> "JacobianFunction":
        """The Jacobian ``jac(t, y)`` at parameters ``p`` and these inputs."""

class RhsFunction:
    """``f(t, y) -> dy/dt`` for ``scipy.integrate.solve_ivp``."""
    def __call__(self, t: float, y: _Vec) -> _Vec:
        """``dy/dt`` at ``(t, y)`` (``ValueError`` if ``y`` has the wrong length)."""

class JacobianFunction:
    """``jac(t, y) -> ∂f/∂y`` (n × n) for ``solve_ivp(..., jac=jac)``."""
    def __call__(self, t: float, y: _Vec) -> _Vec:
        """The exact Jacobian at ``(t, y)``."""
