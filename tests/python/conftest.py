"""Shared fixtures of the Python checks: the built `sinew` binary.

The binary is `$SINEW_BIN` if set, else `$CARGO_TARGET_DIR/debug/sinew` (or `target/debug/sinew`
under the repository) if it exists, else it is built with `cargo build -p sinew-cli`.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _binary():
    if os.environ.get("SINEW_BIN"):
        return pathlib.Path(os.environ["SINEW_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "debug" / "sinew"
    if not exe.exists():
        subprocess.run(["cargo", "build", "-q", "-p", "sinew-cli"], cwd=ROOT, check=True)
    return exe


@pytest.fixture(scope="session")
def sinew():
    """Runs `sinew ARGS...` and returns the CompletedProcess (text mode)."""
    exe = _binary()

    def run(*args, cwd=None):
        return subprocess.run(
            [str(exe), *map(str, args)], cwd=cwd or ROOT, capture_output=True, text=True
        )

    return run
