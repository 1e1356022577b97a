"""A payload picked up mid-motion: the plant changes, the controller is not told."""

import json
import subprocess
import sys

import numpy as np
import pytest

import adaptarm


def test_event_changes_the_plant_only_from_its_time():
    cfg = adaptarm.load_scenario("paper-5.2-payload")
    with_event = adaptarm.simulate(cfg).arrays
    without = adaptarm.simulate(cfg.with_changes({"robot.events": []})).arrays
    before = with_event["t"] < 0.25
    for key in ("q", "tau", "p_hat"):
        np.testing.assert_array_equal(with_event[key][before], without[key][before])
    assert not np.array_equal(with_event["q"][~before][:50], without["q"][~before][:50])


def test_payload_scenario_from_the_cli_identifies_the_payload(tmp_path):
    # 2 s, not the scenario's 1.5 s: under the adopted readings (cubic's own acceleration
    # at t = 0, torque with P_hat_{k+1}) lambda_k sits at 1 - delta from 0.5 s and the
    # estimate stays at 0.4959 kg until about 1.5 s (0.4992 kg at 1.5 s, 0.5000 by 2 s)
    r = subprocess.run([sys.executable, "-m", "adaptarm", "run", "--scenario",
                        "paper-5.2-payload", "--set", "simulation.duration=2.0",
                        "--out", str(tmp_path), "--no-plots"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["p_hat_final_m_payload"] == pytest.approx(0.5, rel=1e-3)
    assert m["status"] == "ok"


def test_without_forgetting_the_payload_is_learned_slowly():
    """lambda = 1 (c_k supervised): F has shrunk by the pick-up, re-adaptation is slow."""
    cfg = adaptarm.load_scenario("paper-5.2-payload").with_changes(
        {"simulation.duration": 2.0})  # see the test above for why 2 s
    lam = adaptarm.simulate(cfg)
    c_sup = adaptarm.simulate(cfg.with_changes({"supervisor.parameter": "c",
                                                "estimator.lam": 1.0}))
    assert lam.metrics["final_param_error"] < 1e-3
    assert c_sup.metrics["final_param_error"] > 10 * lam.metrics["final_param_error"]


def test_event_config_errors():
    from pydantic import ValidationError

    base = adaptarm.load_scenario("paper-5.2-payload")
    with pytest.raises(ValueError, match="robot.events"):
        base.with_changes({"robot.events": [{"time": 0.5, "true_values": {"m_payload": 1}},
                                            {"time": 0.2, "true_values": {"m_payload": 2}}]})
    with pytest.raises(ValidationError, match=r"robot\.events\.0\.true_values"):
        base.with_changes({"robot.events": [{"time": 0.5, "true_values": {"nope": 1.0}}]})
    with pytest.raises(ValidationError, match="robot.events"):
        base.with_changes({"simulation.plant": "mujoco"})
