"""Sinew: SymPy models compiled to native code, simulated fast, results in NumPy.

>>> import sinew, numpy as np
>>> model = sinew.models.arm_lever()               # or sinew.load("arm.json"), sinew.from_sympy(kane, ...)
>>> x0 = model.consistent_state()
>>> sol = model.simulate((0.0, 1.0), x0=x0, t_eval=np.linspace(0, 1, 11),
...                      inputs=sinew.PiecewiseConstant([0.5], [[0, 0], [0.8, 0]]))
>>> sol.y.shape
(10, 11)

Names: :func:`load`, :func:`from_sympy`, :mod:`sinew.models`, :class:`Model`,
:class:`Solution`, :class:`PiecewiseConstant`, :class:`SinewError`,
:class:`IntegrationError`, :mod:`sinew.ray` (sweeps on a Ray cluster).
"""
from ._model import (METHODS, IntegrationError, Model, PiecewiseConstant, SinewError,
                     Solution, load)
from ._sympy import from_sympy
from . import models

__all__ = ["load", "from_sympy", "models", "Model", "Solution", "PiecewiseConstant",
           "SinewError", "IntegrationError", "METHODS"]
__version__ = "0.1.0"
