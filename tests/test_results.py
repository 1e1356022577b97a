import json

import numpy as np
import pytest

import adaptarm
from adaptarm.metrics import compute_metrics
from adaptarm.results import SimulationResult


def test_metrics_hand_computed():
    t = np.array([0.0, 0.1, 0.3, 0.6])
    period = np.array([0.1, 0.2, 0.3, 0.3])
    q_ref = np.zeros((4, 2))
    q = np.array([[0.0, 0.0], [0.1, -0.2], [-0.3, 0.0], [0.2, 0.1]])
    tau = np.array([[1.0, -2.0], [-5.0, 0.5], [3.0, 4.0], [0.0, -1.0]])
    m = compute_metrics(t=t, q=q, q_ref=q_ref, tau=tau, period=period,
                        p_final=np.array([1.1, 1.8]), p_true=np.array([1.0, 2.0]),
                        param_names=("a", "b"), t_f=0.3)
    assert m["ise_j1"] == pytest.approx(0.01 * 0.2 + 0.09 * 0.3 + 0.04 * 0.3)
    assert m["ise_j2"] == pytest.approx(0.04 * 0.2 + 0.01 * 0.3)
    assert m["ise"] == pytest.approx(m["ise_j1"] + m["ise_j2"])
    assert m["iae_j1"] == pytest.approx(0.1 * 0.2 + 0.3 * 0.3 + 0.2 * 0.3)
    assert m["max_abs_error_j1"] == pytest.approx(0.3)
    assert m["max_abs_error"] == pytest.approx(0.3)
    assert m["rms_error_after_tf_j1"] == pytest.approx(np.sqrt((0.09 + 0.04) / 2))
    assert m["rms_error_after_tf"] == pytest.approx(np.sqrt((0.09 + 0.05) / 2))
    assert m["final_param_error"] == pytest.approx(np.sqrt(0.01 + 0.04) / np.sqrt(5))
    assert m["param_error_b"] == pytest.approx(0.1)
    assert m["n_samples"] == 4
    assert (m["peak_torque_j1"], m["peak_torque_j2"], m["peak_torque"]) == (5.0, 4.0, 5.0)


@pytest.fixture(scope="module")
def result():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 0.05, "simulation.record_covariance": True})
    return adaptarm.simulate(cfg)


def test_dataset_schema(result):
    ds = result.to_dataset()
    assert set(ds.dims) >= {"k", "joint", "param"}
    for name in ("q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau"):
        assert ds[name].dims == ("k", "joint")
    assert ds["p_hat"].dims == ("k", "param")
    for name in ("period", "c", "lam", "wfw_norm", "trace_f"):
        assert ds[name].dims == ("k",)
    assert list(ds["param"].values) == ["m1", "m23", "Izz", "v1"]
    assert ds["t"].dims == ("k",)
    for key in ("config", "adaptarm_version", "status", "p_true"):
        assert key in ds.attrs
    assert "[estimator]" in ds.attrs["config"]


def test_save_load_round_trip(result, tmp_path):
    result.save(tmp_path, plots=True)
    for f in ("run.nc", "metrics.json", "angles.png", "errors.png", "torques.png",
              "estimates.png"):
        assert (tmp_path / f).stat().st_size > 0
    back = SimulationResult.load(tmp_path / "run.nc")
    for key, arr in result.arrays.items():
        np.testing.assert_array_equal(back.arrays[key], arr)
    assert back.config == result.config
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["ise"] == result.metrics["ise"]
    assert back.metrics["ise"] == result.metrics["ise"]


def test_arrays_are_typed_attributes_and_to_pandas_has_one_row_a_sample():
    import dataclasses

    import adaptarm

    res = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.05}))
    fields = {f.name for f in dataclasses.fields(SimulationResult)}
    assert {"t", "q", "tau", "p_hat", "period", "c", "f"} <= fields  # declared, not dynamic
    assert not hasattr(SimulationResult, "__getattr__")
    assert res.q is res.arrays["q"] and res.period.shape == res.t.shape
    df = res.to_pandas()
    assert len(df) == len(res.t) and df.index.name == "t"
    np.testing.assert_array_equal(df.index.values, res.t)
    np.testing.assert_array_equal(df["q_2"].values, res.q[:, 1])
    np.testing.assert_array_equal(df["p_hat_m23"].values, res.p_hat[:, 1])
    np.testing.assert_array_equal(df["period"].values, res.period)
    lean = adaptarm.simulate(res.config, lean=True)
    assert lean.q is None and lean.arrays is None
    with pytest.raises(ValueError, match="lean"):
        lean.to_pandas()


def _reject(constant):
    raise ValueError(f"not strict JSON: {constant}")


def test_a_stopped_run_reports_its_metrics_undefined_lean_and_full(tmp_path):
    """A run that diverged after a few samples has no ISE, no final parameter error:
    NaN (null in metrics.json, strict JSON), the same in a lean run; it keeps how far
    it went and the plant integrator's work. A run that ends keeps its numbers."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({
        "controller.kp": [1e9] * 3, "controller.kv": [1e9] * 3, "simulation.substeps": 1,
        "simulation.duration": 0.05})
    full, lean = adaptarm.simulate(cfg), adaptarm.simulate(cfg, lean=True)
    assert full.status.startswith("diverged") and lean.status == full.status
    for m in (full.metrics, lean.metrics):
        for key in ("ise", "iae", "max_abs_error", "rms_error_after_tf", "peak_torque",
                    "ise_j3", "final_param_error", "p_hat_final_m1", "param_error_Izz"):
            assert np.isnan(m[key]), key
        assert m["n_samples"] == len(full.t) > 1
        assert np.isfinite(m["plant_steps_per_sample"])
    full.save(tmp_path, plots=False)
    saved = json.loads((tmp_path / "metrics.json").read_text(), parse_constant=_reject)
    assert saved["ise"] is None and saved["final_param_error"] is None
    assert saved["n_samples"] == len(full.t) and saved["status"] == full.status
    back = SimulationResult.load(tmp_path / "run.nc")
    assert np.isnan(back.metrics["ise"])  # a stopped record read back: still undefined
    ok = adaptarm.simulate(cfg.with_changes({"controller.kp": 100.0, "controller.kv": 100.0}),
                           lean=True)
    assert ok.status == "ok" and ok.metrics["ise"] > 0 and ok.metrics["final_param_error"] > 0


def test_an_estimator_with_nothing_to_learn_is_warned():
    """p0 at the truth, which no event changes: a warning; the paper's estimate, a
    payload picked up later, or no estimator (computed torque): none."""
    from adaptarm.accuracy import NOTHING_TO_LEARN

    base = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 0.01})
    truth = adaptarm.simulate(base.with_changes({"estimator.p0": [4.6, 3.3, 0.1, 0.5]}),
                              lean=True)
    assert truth.warnings == (NOTHING_TO_LEARN,) and truth.status == "ok"
    assert truth.metrics["warnings"] == [NOTHING_TO_LEARN]
    assert adaptarm.simulate(base, lean=True).warnings == ()
    payload = adaptarm.load_scenario("paper-5.2-payload").with_changes(
        {"simulation.duration": 0.01})
    assert payload.resolved().estimator.p0 == [0.0]  # the truth until the pick-up
    assert adaptarm.simulate(payload, lean=True).warnings == ()
    fixed = base.with_changes({"estimator.p0": [4.6, 3.3, 0.1, 0.5],
                               "controller.kind": "computed-torque"})
    assert adaptarm.simulate(fixed, lean=True).warnings == ()
