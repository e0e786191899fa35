"""The Whipple bicycle of SymPy's own test suite (sympy/physics/mechanics/tests/
test_kane3.py, Meijaard et al. 2007), built by running that test's model part
from the installed SymPy: ``build()`` returns the ``KanesMethod`` after
``kanes_equations`` and the benchmark's parameter values."""
import inspect
import textwrap


def build():
    """``(KM, parameter_values)``: the test's KanesMethod (q1, q2, q5
    independent, q4 dependent; u2, u3, u5 independent, u1, u4, u6 dependent)
    and its 24 parameter values (the test's ``val_dict`` without the states)."""
    from sympy.physics.mechanics.tests import test_kane3
    src = inspect.getsource(test_kane3.test_bicycle)
    body = src.split("\n", 2)[2]  # drop the decorator and the def line
    body = body.split("    # Linearizes the forcing vector")[0]
    ns = dict(vars(test_kane3))
    exec(compile(textwrap.dedent(body), test_kane3.__file__, "exec"), ns)
    km, vals = ns["KM"], ns["val_dict"]
    states = set(km.q) | set(km.u)
    params = {k: float(v) for k, v in vals.items() if k not in states}
    return km, params
