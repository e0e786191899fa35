"""`model.sweep` against single `simulate` runs (bit for bit: each row is one
Simulator run), and `sinew.ray.sweep` against `model.sweep` on a local 2-CPU
Ray cluster, including a worker killed mid-sweep."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import sinew


def pulse():
    return sinew.PiecewiseConstant(breaks=[0.5, 1.5], values=[[0, 0], [0.8, 0], [0, 0]])


METRICS = ["final:q1", "max:F_T_biceps", "min:u1", "integral:a_biceps"]


def test_sweep_rows_equal_simulate(reference_model):
    m = reference_model
    ks = np.array([2.0, 5.0, 8.0, 11.0])
    cs = np.array([0.3, 0.5, 0.7, 0.9])
    table = m.sweep(parameters={"k": ks, "c": cs}, metrics=METRICS, t_span=(0, 1),
                    inputs=pulse(), t_eval=np.linspace(0, 1, 51), threads=2)
    assert table["status"].tolist() == [0, 0, 0, 0]
    for i, (k, c) in enumerate(zip(ks, cs)):
        x0 = m.consistent_state(parameters={"k": k, "c": c})
        sol = m.simulate((0, 1), x0=x0, parameters={"k": k, "c": c}, inputs=pulse(),
                         t_eval=np.linspace(0, 1, 51))
        assert table["final:q1"][i] == sol.y[0, -1]
        assert table["max:F_T_biceps"][i] == sol.outputs["F_T_biceps"].max()
        assert table["min:u1"][i] == sol.y[4].min()
        assert table["nfev"][i] == sol.nfev
    # stiffer lever, smaller swing: the metric moves with the parameter
    assert np.all(np.diff(table["final:q1"]) != 0)


def test_sweep_failed_run_is_a_row(reference_model):
    table = reference_model.sweep(parameters={"k": [5.0, 5.0]}, metrics=["final:q1"],
                                  t_span=(0, 3), inputs=pulse(), max_steps=10)
    assert table["status"].tolist() == [-1, -1]
    assert np.isnan(table["final:q1"]).all()
    assert "last accepted t" in table["message"][0]


def test_sweep_bad_names(reference_model):
    with pytest.raises(KeyError, match="did you mean 'F_T_biceps'"):
        reference_model.sweep(parameters={"k": [1.0]}, metrics=["max:F_T_bicep"], t_span=(0, 1))
    with pytest.raises(KeyError, match="did you mean 'max'"):
        reference_model.sweep(parameters={"k": [1.0]}, metrics=["maxx:q1"], t_span=(0, 1))
    with pytest.raises(ValueError, match="equal lengths"):
        reference_model.sweep(parameters={"k": [1.0, 2.0], "c": [1.0]}, metrics=["final:q1"],
                              t_span=(0, 1))


@pytest.fixture(scope="module")
def ray_cluster():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             ignore_reinit_error=True)
    yield ray
    ray.shutdown()


def test_ray_sweep_equals_model_sweep(ray_cluster, reference_model):
    import sinew.ray
    ks = np.linspace(1, 20, 12)
    want = reference_model.sweep(parameters={"k": ks}, metrics=METRICS, t_span=(0, 1),
                                 inputs=pulse())
    got = sinew.ray.sweep(reference_model, parameters={"k": ks}, metrics=METRICS,
                          num_tasks=4, t_span=(0, 1), inputs=pulse())
    for k in METRICS + ["status", "nfev"]:
        assert np.array_equal(got[k], want[k]), k


def test_ray_sweep_survives_killed_worker(ray_cluster, reference_model, tmp_path):
    import sinew.ray
    ks = np.linspace(1, 20, 40)
    want = reference_model.sweep(parameters={"k": ks}, metrics=["final:q1"], t_span=(0, 3),
                                 inputs=pulse())
    killed = []

    def killer():
        # kill the first worker that announces a chunk, once, while it works
        deadline = time.time() + 120
        while time.time() < deadline and not killed:
            files = sorted(os.listdir(tmp_path))
            if files:
                # at once: the worker is still unpickling (compiling) the model
                pid = int(files[0].split("-")[1])
                try:
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                except ProcessLookupError:
                    pass
                return
            time.sleep(0.01)

    th = threading.Thread(target=killer)
    th.start()
    got = sinew.ray.sweep(reference_model, parameters={"k": ks}, metrics=["final:q1"],
                          num_tasks=8, max_retries=3, _announce=str(tmp_path),
                          t_span=(0, 3), inputs=pulse())
    th.join()
    assert killed, "no worker was killed"
    # every run once, in order, equal to the one-machine sweep
    assert got["final:q1"].shape == (40,)
    assert np.array_equal(got["final:q1"], want["final:q1"])
    assert np.array_equal(got["nfev"], want["nfev"])
    # the killed chunk ran again: more announcements than chunks
    assert len(os.listdir(tmp_path)) > 8
