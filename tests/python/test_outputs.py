"""Every output format of `sinew simulate`, read back by what its users read it with: NumPy
(`np.load(..., allow_pickle=False)`) for .npy/.npz, pandas for .parquet (pyarrow) and .csv, and
`json` for the JSON document, all compared with the JSON (whose floats Python reads exactly) value
for value. Skipped, with the reason printed, only if numpy or pandas/pyarrow are not installed.
"""

import json

import pytest

np = pytest.importorskip("numpy", reason="numpy is not installed: pip install numpy")
pd = pytest.importorskip("pandas", reason="pandas is not installed: pip install pandas pyarrow")
pytest.importorskip("pyarrow", reason="pyarrow is not installed: pip install pyarrow")

RUN = ["simulate", "@tutorial", "--t-end", "0.5"]


@pytest.fixture(scope="module")
def reference(sinew, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "run.json"
    p = sinew(*RUN, "--out", out)
    assert p.returncode == 0, p.stderr
    doc = json.loads(out.read_text())
    assert doc["status"] == "ok"
    return doc


def simulate_to(sinew, path):
    p = sinew(*RUN, "--out", path)
    assert p.returncode == 0, p.stderr
    return path


def test_npy_is_scipy_y_layout(sinew, reference, tmp_path):
    y = np.load(simulate_to(sinew, tmp_path / "run.npy"), allow_pickle=False)
    x = np.array(reference["x"])
    assert y.dtype == np.float64
    assert y.shape == (len(reference["state_names"]), len(reference["t"]))
    assert np.array_equal(y, x.T)


def test_npz_has_t_y_outputs_and_names(sinew, reference, tmp_path):
    with np.load(simulate_to(sinew, tmp_path / "run.npz"), allow_pickle=False) as z:
        assert np.array_equal(z["t"], np.array(reference["t"]))
        assert np.array_equal(z["y"], np.array(reference["x"]).T)
        assert list(z["state_names"]) == reference["state_names"]
        assert str(z["status"]) == "ok"
        assert reference["outputs"], "the tutorial has outputs"
        for name, values in reference["outputs"].items():
            assert np.array_equal(z[name], np.array(values)), name
        assert set(z.files) == {"t", "y", "state_names", "status", *reference["outputs"]}


def test_parquet_has_t_first_then_states_and_outputs(sinew, reference, tmp_path):
    df = pd.read_parquet(simulate_to(sinew, tmp_path / "run.parquet"))
    # t first, then the states in order, then the outputs (the JSON object's keys come sorted).
    states = ["t", *reference["state_names"]]
    assert list(df.columns[: len(states)]) == states
    assert sorted(df.columns[len(states):]) == sorted(reference["outputs"])
    assert all(df[c].dtype == np.float64 for c in df.columns)
    assert np.array_equal(df["t"].to_numpy(), np.array(reference["t"]))
    x = np.array(reference["x"])
    for i, s in enumerate(reference["state_names"]):
        assert np.array_equal(df[s].to_numpy(), x[:, i]), s
    for name, values in reference["outputs"].items():
        assert np.array_equal(df[name].to_numpy(), np.array(values)), name


def test_csv_reads_back_exactly(sinew, reference, tmp_path):
    df = pd.read_csv(simulate_to(sinew, tmp_path / "run.csv"))
    states = ["t", *reference["state_names"]]
    assert list(df.columns[: len(states)]) == states
    assert sorted(df.columns[len(states):]) == sorted(reference["outputs"])
    assert np.array_equal(df["t"].to_numpy(), np.array(reference["t"]))
    assert np.array_equal(df[reference["state_names"]].to_numpy(), np.array(reference["x"]))


def test_failed_run_keeps_its_partial_trajectory_in_npz(sinew, tmp_path):
    # x' = x^2 from 1 blows up at t = 1.
    model = tmp_path / "blowup.json"
    model.write_text(json.dumps({
        "format": "sympy-ode/1", "name": "blowup", "time": "Symbol('t')",
        "states": ["Function('x')(Symbol('t'))"], "inputs": [], "parameters": [],
        "mass_matrix": [["Integer(1)"]],
        "forcing": ["Pow(Function('x')(Symbol('t')), Integer(2))"],
        "parameter_values": [], "initial_state": [1.0],
    }))
    out = tmp_path / "blowup.npz"
    p = sinew("simulate", model, "--t-end", 2, "--out", out)
    assert p.returncode == 1, p.stderr
    with np.load(out, allow_pickle=False) as z:
        assert str(z["status"]).startswith("step size")
        t, y = z["t"], z["y"]
        assert 0.99 < t[-1] < 1 + 1e-5
        # x(t) = 1 / (1 - t): the partial trajectory is the solution, to the tolerance.
        assert np.allclose(y[0, t < 0.9], 1 / (1 - t[t < 0.9]), rtol=1e-4)


def test_unknown_extension_is_refused_before_the_run(sinew, tmp_path):
    p = sinew(*RUN, "--out", tmp_path / "run.xlsx")
    assert p.returncode == 2
    assert ".csv, .json, .npy, .npz, .parquet" in p.stderr
    assert not (tmp_path / "run.xlsx").exists()
