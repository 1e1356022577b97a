import numpy as np
import pytest
from pydantic import ValidationError

import adaptarm
from adaptarm.config import Config, format_validation_error


def test_scenarios_listed_and_load():
    names = adaptarm.scenarios()
    assert {"paper-5.1-unsupervised", "paper-5.2-unsupervised"} <= set(names)
    for name in names:
        cfg = adaptarm.load_scenario(name)
        assert cfg.name == name


def test_toml_round_trip():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    assert Config.from_toml(cfg.to_toml()) == cfg


def test_with_changes_returns_validated_copy():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    new = cfg.with_changes({"estimator.c0": 1e3, "simulation.duration": 0.2})
    assert new.estimator.c0 == 1e3 and new.simulation.duration == 0.2
    assert cfg.estimator.c0 == 5e6  # frozen original untouched
    with pytest.raises(ValueError, match="no such config field"):
        cfg.with_changes({"estimator.nope": 1})
    with pytest.raises(ValueError, match="no such config section"):
        cfg.with_changes({"nope.c0": 1})
    with pytest.raises(ValidationError):
        cfg.with_changes({"estimator.lam": 1.5})


def test_frozen():
    cfg = Config()
    with pytest.raises(ValidationError):
        cfg.estimator.c0 = 1.0


@pytest.mark.parametrize("changes,field", [
    ({"estimator": {"c0": 0}}, "estimator.c0"),
    ({"estimator": {"lam": 0}}, "estimator.lam"),
    ({"estimator": {"p0": [1, 2]}}, "estimator.p0"),
    ({"estimator": {"f0": [[1, 2], [3, 4]]}}, "estimator.f0"),
    ({"estimator": {"f0": -1.0}}, "estimator.f0"),
    ({"estimator": {"bogus": 1}}, "estimator.bogus"),
    ({"robot": {"unknown": ["m1", "x"]}}, "robot.unknown"),
    ({"robot": {"model": "scara"}}, "robot.model"),
    ({"controller": {"kp": [1, 2]}}, "controller.kp"),
    ({"controller": {"kv": [1, -2, 3]}}, "controller.kv"),
    ({"sampling": {"law": "sequence"}}, "sampling.periods"),
    ({"sampling": {"t0": 0}}, "sampling.t0"),
    ({"sampling": {"t_min": 1e-320}}, "sampling.t_min"),  # a denormal: duration/T = inf
    ({"sampling": {"law": "sequence", "periods": [5e-4, 1e-9]}}, "sampling.periods"),
    ({"simulation": {"substeps": 0}}, "simulation.substeps"),
    ({"trajectory": {"t_f": -1}}, "trajectory.t_f"),
    ({"robot": {"true_values": {"m1": -1.0}}}, "robot.true_values"),
    ({"robot": {"true_values": {"v2": -0.1}}}, "robot.true_values"),
    ({"robot": {"events": [{"time": 0.1, "true_values": {"m_payload": 1.0}},
                           {"time": 0.2, "true_values": {"m_payload": -0.5}}]}},
     "robot.events.1.true_values"),
])
def test_errors_name_the_field(changes, field):
    with pytest.raises(ValidationError) as exc:
        Config.model_validate(changes)
    text = "\n".join(format_validation_error(exc.value))
    assert field in text, text


def test_planar_robot_config_runs():
    cfg = Config.model_validate({
        "name": "two-link",
        "robot": {"model": "planar", "links": [
            {"length": 0.4, "mass": 2.0, "com": 0.2, "inertia": 0.03, "viscous": 0.2},
            {"length": 0.3, "mass": 1.0, "com": 0.15, "inertia": 0.01, "viscous": 0.2}],
            "unknown": ["m1", "m2", "I2"]},
        "trajectory": {"start_deg": [0, 0], "goal_deg": [30, -20]},
        "controller": {"kp": [100, 100], "kv": [20, 20]},
        "estimator": {"p0": [1.0, 2.0, 0.05], "c0": 1e2},
        # interpreted (bit for bit the compiled loop, tests/test_engine.py): a 2-link
        # loop compiled only for this test cost 3.5 min of the suite
        "simulation": {"duration": 0.3, "engine": "python"}})
    # so fast an estimator (c0 = 100) drives M_hat indefinite at once: the run says so
    res = adaptarm.simulate(cfg)
    assert res.status.startswith("diverged: M_hat(q)")
    # with the estimates projected onto positive masses and inertia it runs
    res = adaptarm.simulate(cfg.with_changes({"estimator.p_min": [0.1, 0.1, 1e-3]}))
    assert res.status == "ok"
    assert np.all(res.arrays["p_hat"] >= [0.1, 0.1, 1e-3])
    assert res.arrays["q"].shape[1] == 2 and res.arrays["p_hat"].shape[1] == 3
    assert np.all(np.isfinite(res.arrays["tau"]))
