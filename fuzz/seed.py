"""Writes the seed corpora of the fuzz targets from the real files in `tests/data/` plus a few
hand-written cases. Run once from the repository root: `python3 fuzz/seed.py`; then minimise each
corpus with `cargo +nightly fuzz cmin <target>` (see fuzz/README.md). Seeds larger than
MAX_SEED bytes are skipped so that libFuzzer's mutations stay fast."""

import hashlib
import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
CORPUS = ROOT / "fuzz" / "corpus"
MAX_SEED = 16_384


def put(target, text):
    data = text.encode()
    if len(data) > MAX_SEED:
        return
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / ("seed-" + hashlib.sha1(data).hexdigest()[:16])).write_bytes(data)


def model_files():
    return [DATA / "arm_lever.json", *sorted((DATA / "models").glob("*.json"))]


def expressions(model):
    for key in ("time", "states", "inputs", "parameters", "forcing", "holonomic",
                "velocity_constraints"):
        v = model.get(key, [])
        yield from ([v] if isinstance(v, str) else v)
    for row in model.get("mass_matrix", []):
        yield from row
    yield from model.get("outputs", {}).values()


HAND_SREPR = [
    "Symbol('x')",
    "Add(Symbol('x', real=True), Integer(-3))",
    "Mul(Rational(1, 3), Pow(Function('q')(Symbol('t')), Integer(2)))",
    "Float('1.2345678901234567890123', precision=80)",
    "Piecewise(ExprCondPair(Integer(1), StrictLessThan(Symbol('x'), Integer(0))), "
    "ExprCondPair(Integer(0), true))",
    "Derivative(Function('q')(Symbol('t')), Tuple(Symbol('t'), Integer(2)))",
    "atan2(sin(Symbol('a')), cos(Symbol('a')))",
    "Min(Symbol('a'), Max(Symbol('b'), Symbol('c')), Heaviside(Symbol('d')))",
    "log(Symbol('x'), Integer(10))",
    "-Symbol('x')",
    "Integer(123456789012345678901234567890)",
]

TINY = {
    "format": "sympy-ode/1", "name": "tiny", "time": "Symbol('t')",
    "states": ["Function('x')(Symbol('t'))"], "inputs": [], "parameters": ["Symbol('k')"],
    "mass_matrix": [["Integer(1)"]], "forcing": ["Mul(Integer(-1), Symbol('k'), "
                                                 "Function('x')(Symbol('t')))"],
    "parameter_values": [1.0], "initial_state": [1.0],
    "outputs": {"y": "sqrt(Function('x')(Symbol('t')))"},
}

SCENARIOS = [
    {},
    {"t_span": [0, 1]},
    {"t_span": [0, 2], "t_eval": [0, 0.5, 1, 2], "initial_state": [0.1, 0.2],
     "parameter_values": [3.0]},
    {"t_span": [0, 1], "input_schedule": {"type": "piecewise_constant", "breaks": [0.25, 0.5],
                                          "values": [[0.0], [1.0], [0.0]]}},
    {"name": "x", "t": [0, 1], "x": [[0, 0], [1, 1]], "outputs": {"spring": [0, 2]}},
]

SWEEPS = [
    {"parameters": [{"name": "k", "low": 1, "high": 2}], "design": {"kind": "grid", "points": 3},
     "t_span": [0, 1], "metrics": ["final:q"]},
    {"parameters": [{"name": "k", "low": 1, "high": 2, "points": 2},
                    {"name": "level:e:1", "low": 0, "high": 1}],
     "design": {"kind": "latin_hypercube", "n": 7, "seed": 3}, "t_span": [0, 1],
     "n_samples": 11, "method": "radau5", "rtol": 1e-8, "metrics": ["max:spring", "integral:u"]},
    {"parameters": [{"name": "break:0", "low": 0.1, "high": 0.2}],
     "design": {"kind": "uniform", "n": 5, "seed": 1}, "t_span": [0, 1],
     "input_schedule": {"type": "piecewise_constant", "breaks": [0.5], "values": [[0], [1]]},
     "metrics": ["min:q"], "max_steps": 100},
]


def main():
    for f in model_files():
        text = f.read_text()
        put("model", text)
        for e in expressions(json.loads(text)):
            put("srepr", e)
    put("model", json.dumps(TINY, indent=1))
    for e in HAND_SREPR:
        put("srepr", e)
    for f in sorted(DATA.rglob("*_checks.json")):
        checks = json.loads(f.read_text())
        for sc in checks.get("scenarios", []):
            put("scenario", json.dumps(sc))
        if f.name == "contact_checks.json":
            small = dict(checks, points=checks["points"][:2], scenarios=[
                dict(s, t=s["t"][:3], x=s["x"][:3],
                     outputs={k: v[:3] for k, v in s.get("outputs", {}).items()})
                for s in checks["scenarios"]])
            put("checks", json.dumps(small))
    for sc in SCENARIOS:
        put("scenario", json.dumps(sc))
    for sw in SWEEPS:
        put("sweep_spec", json.dumps(sw))


main()
