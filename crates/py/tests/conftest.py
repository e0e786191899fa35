"""Shared fixtures: the repository's reference data, the `sinew` CLI built by
`cargo test --workspace` (for bit-identical cross-checks), and the tutorial
model built with SymPy (once per session: it takes a few seconds)."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = ROOT / "tests" / "data"
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def checks():
    """The tutorial's `sympy-ode-checks/1` reference (a copy of shared/reference)."""
    with open(DATA / "arm_lever_checks.json") as fh:
        return json.load(fh)


@pytest.fixture(scope="session")
def reference_model():
    import sinew
    return sinew.load(DATA / "arm_lever.json")


def cli_path():
    """The `sinew` binary: $SINEW_CLI, else the target dir's debug or release build."""
    if os.environ.get("SINEW_CLI"):
        return pathlib.Path(os.environ["SINEW_CLI"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("debug", "release"):
        p = target / profile / "sinew"
        if p.exists():
            return p
    return None


@pytest.fixture(scope="session")
def cli():
    """Runs `sinew ARGS...` and returns its stdout; builds the binary if needed."""
    path = cli_path()
    if path is None:
        subprocess.run(["cargo", "build", "-q", "-p", "sinew-cli"], cwd=ROOT, check=True)
        path = cli_path()
    assert path is not None, "the sinew CLI could not be built"

    def run(*args):
        out = subprocess.run([str(path), *map(str, args)], cwd=ROOT, capture_output=True,
                             text=True)
        assert out.returncode == 0, out.stderr
        return out.stdout
    return run


@pytest.fixture(scope="session")
def tutorial():
    """The tutorial's KanesMethod and musculotendons, built with SymPy."""
    import tutorial_model
    return tutorial_model.build()


@pytest.fixture(scope="session")
def tutorial_model(tutorial):
    """The tutorial through `sinew.from_sympy`."""
    import sinew
    m = tutorial
    b, tr = m["biceps"], m["triceps"]
    outputs = {"l_MT_biceps": b.pathway.length, "v_MT_biceps": b.pathway.extension_velocity,
               "F_T_biceps": -b.force, "F_T_triceps": -tr.force}
    return sinew.from_sympy(m["kane"], musculotendons=[b, tr],
                            parameter_values=dict(zip(m["p"], m["p_vals"])),
                            outputs=outputs, name="arm_lever")
