"""Models derived natively by Sinew (no SymPy needed)."""
from ._model import _rebuild

__all__ = ["arm_lever"]


def arm_lever():
    """The arm-and-lever model of SymPy's biomechanics tutorial, derived by
    Sinew's own mechanics and musculotendon crates: states ``q1..q4, u1..u4,
    a_biceps, a_triceps``, inputs ``e_biceps, e_triceps``, the tutorial's 19
    parameters.  Its ``initial_state`` is the tutorial's guess; make it
    consistent with ``model.consistent_state()``."""
    return _rebuild("arm_lever")
