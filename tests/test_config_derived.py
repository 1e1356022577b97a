"""Defaults sized to the robot: a robot alone is a valid config; scalars broadcast.

The rule (adaptarm.robots.defaults): start at the model's documented pose or 0 (the
middle of the limits where 0 is outside them), goal + 20 deg (- 20 past the upper
limit, clipped), p0 the model's documented estimates or the nominal values (times
INITIAL_FACTOR on a planar arm); a planar link's unset com and inertia a uniform rod's.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import adaptarm
from adaptarm.build import build_robot
from adaptarm.config import DERIVED, Config, readable_errors, reference_markdown
from adaptarm.inputs import prepare
from adaptarm.robots.defaults import GOAL_OFFSET_DEG, INITIAL_FACTOR

ROOT = Path(__file__).resolve().parents[1]
TWO_LINK = (ROOT / "docs" / "tutorials" / "urdf-arm.md").read_text().split(
    '```xml title="arm.urdf"\n')[1].split("```")[0]


def _planar(n):
    return {"model": "planar", "links": [{"length": 0.3, "mass": 1.0 + k, "com": 0.1,
                                          "inertia": 0.01} for k in range(n)]}


def _robots(tmp_path):
    (tmp_path / "arm.urdf").write_text(TWO_LINK)
    return {"ur5": {"model": "ur5"}, "panda": {"model": "panda"},
            "paper-3r-urdf": {"model": "paper-3r-urdf"},
            "urdf": {"model": "urdf", "urdf": str(tmp_path / "arm.urdf")},
            "planar-1": _planar(1), "planar-2": _planar(2), "planar-5": _planar(5)}


def test_the_paper_arm_keeps_its_pose_gains_and_estimates():
    cfg = Config().resolved()
    assert cfg.trajectory.start_deg == [0.0, 30.0, 20.0]
    assert cfg.trajectory.goal_deg == [10.0, -50.0, -20.0]
    assert cfg.estimator.p0 == [10.0, 5.0, 1.0, 1.0]
    model, data, _, _ = prepare(Config())
    assert np.array_equal(model.controller.kp, [100.0] * 3)
    assert np.array_equal(model.controller.kv, [100.0] * 3)
    assert np.array_equal(data.controller.p_hat, [10.0, 5.0, 1.0, 1.0])
    assert Config.model_validate({"robot": {"model": "paper-3r-urdf"}}).resolved() \
        .trajectory.goal_deg == [10.0, -50.0, -20.0]


@pytest.mark.parametrize("which", ["ur5", "panda", "paper-3r-urdf", "urdf", "planar-1",
                                   "planar-2", "planar-5"])
def test_a_robot_alone_is_a_valid_config_sized_to_it(tmp_path, which):
    robot = _robots(tmp_path)[which]
    cfg = Config.model_validate({"robot": robot})
    rob = build_robot(cfg.robot)
    arm, n = rob.arm, rob.n_joints
    full = cfg.resolved()
    start, goal = np.array(full.trajectory.start_deg), np.array(full.trajectory.goal_deg)
    assert start.shape == goal.shape == (n,)
    assert len(full.estimator.p0) == len(rob.named_unknown)
    lo, hi = (np.rad2deg(np.array(arm.limits)).T if arm.limits
              else (np.full(n, -np.inf), np.full(n, np.inf)))
    for pose in (start, goal):
        assert np.all(lo <= pose) and np.all(pose <= hi), (pose, lo, hi)
    if not arm.start_deg:
        assert np.all(np.abs(goal - start) <= GOAL_OFFSET_DEG)
        assert np.all((start == 0.0) | ~((lo <= 0.0) & (0.0 <= hi)))
    if which.startswith("planar"):  # 0.9 times the links' masses and inertias: not the truth
        assert full.estimator.p0 == [INITIAL_FACTOR * v for k in range(n)
                                     for v in (1.0 + k, 0.01)]
        assert not np.allclose(full.estimator.p0, rob.p_true)
    elif which != "paper-3r-urdf":
        assert full.estimator.p0 == [0.0]  # tool_mass: no payload
    assert Config.from_toml(full.to_toml()) == full  # what config show prints runs


def test_panda_joint_4_starts_inside_its_limits():
    """The Panda's elbow cannot be at 0 (its limits are [-176, -4] deg): it starts at
    their middle and the goal moves 20 deg up from there."""
    full = Config.model_validate({"robot": {"model": "panda"}}).resolved()
    lo, hi = np.rad2deg(build_robot(full.robot).arm.limits[3])
    assert full.trajectory.start_deg[3] == pytest.approx(0.5 * (lo + hi))
    assert full.trajectory.goal_deg[3] == pytest.approx(0.5 * (lo + hi) + 20.0)


def test_a_short_run_of_robots_alone(tmp_path):
    """Interpreted (bit for bit the compiled loop, tests/test_engine.py): no loop is
    compiled for these joint counts here."""
    robots = _robots(tmp_path)
    for which in ("ur5", "urdf", "planar-2"):
        cfg = Config.model_validate({"robot": robots[which], "simulation": {
            "duration": 0.02, "engine": "python"}})
        res = adaptarm.simulate(cfg)
        assert res.status == "ok", (which, res.status)
        assert res.config == cfg.resolved()


def test_scalars_broadcast_to_every_joint():
    per = {"controller.kp": 400.0, "controller.kv": 40.0, "trajectory.start_deg": 10.0,
           "trajectory.goal_deg": -15.0, "simulation.initial_q_deg": 12.0,
           "simulation.initial_qd": 0.1, "controller.tau_max": 50.0,
           "controller.psi": 5.0}
    base = Config.model_validate({"robot": {"model": "ur5"}, "simulation": {
        "duration": 0.01, "engine": "python"}})
    scalar = base.with_changes(per)
    listed = base.with_changes({k: [v] * 6 for k, v in per.items()})
    (m1, d1, _, _), (m2, d2, _, _) = prepare(scalar), prepare(listed)
    for a, b in ((m1.controller.kp, m2.controller.kp), (m1.controller.kv, m2.controller.kv),
                 (m1.trajectory.start, m2.trajectory.start),
                 (m1.trajectory.goal, m2.trajectory.goal),
                 (m1.safety.tau_max, m2.safety.tau_max), (d1.plant.x, d2.plant.x)):
        assert np.array_equal(a, b) and a.shape[0] in (6, 12)
    assert np.array_equal(m1.controller.kp, [400.0] * 6)
    r1, r2 = adaptarm.simulate(scalar), adaptarm.simulate(listed)
    for name in ("q", "tau", "p_hat"):
        assert np.array_equal(r1.arrays[name], r2.arrays[name]), name


@pytest.mark.parametrize("field,value,expected", [
    ("controller.kp", [1.0, 2.0], "controller.kp: 2 values given; allowed: 6 (one per "
     "joint: robot 'ur5' has 6 joints) or a scalar"),
    ("controller.kv", [1.0] * 7, "controller.kv: 7 values given; allowed: 6"),
    ("trajectory.start_deg", [0.0] * 3, "trajectory.start_deg: 3 values given; allowed: 6"),
    ("trajectory.goal_deg", [0.0] * 3, "trajectory.goal_deg: 3 values given; allowed: 6"),
    ("simulation.initial_q_deg", [0.0], "simulation.initial_q_deg: 1 values given; "
     "allowed: 6"),
    ("estimator.p0", [10.0, 5.0, 1.0, 1.0], "estimator.p0: 4 values given; allowed: 1 "
     "(one per unknown parameter ['tool_mass']), or unset (derived)"),
])
def test_a_list_of_the_wrong_length_is_one_line(field, value, expected):
    with pytest.raises(ValueError) as exc:
        Config.model_validate({"robot": {"model": "ur5"}}).with_changes({field: value})
    lines = readable_errors(exc.value)
    assert len(lines) == 1 and lines[0].startswith(expected), lines


def test_entries_of_derived_and_scalar_fields_are_addressed_in_the_list_that_runs():
    cfg = Config.model_validate({"robot": {"model": "ur5"}})
    new = cfg.with_changes({"controller.kp.2": 5.0, "trajectory.goal_deg.0": 33.0,
                            "estimator.p0.0": 0.5})
    assert new.controller.kp == [100.0, 100.0, 5.0, 100.0, 100.0, 100.0]
    assert new.trajectory.goal_deg == [33.0] + [20.0] * 5
    assert new.estimator.p0 == [0.5] and new.trajectory.start_deg is None
    # an unset field derives for the robot a later change gives
    assert len(Config().with_changes({"robot.model": "panda"}).resolved()
               .trajectory.start_deg) == 7


def test_config_show_prints_the_derived_values(tmp_path):
    path = tmp_path / "u.toml"
    path.write_text('[robot]\nmodel = "ur5"\n[controller]\nkp = 400\n')
    r = subprocess.run([sys.executable, "-m", "adaptarm", "config", "show", "--config",
                        str(path), "--set", "controller.kv=40"], capture_output=True,
                       text=True, env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    assert r.returncode == 0, r.stderr
    shown = Config.from_toml(r.stdout.split("\n", 1)[1])
    assert shown.trajectory.start_deg == [0.0] * 6 and shown.estimator.p0 == [0.0]
    assert shown.controller.kp == 400.0 and shown.controller.kv == 40.0
    assert shown == Config.model_validate({"robot": {"model": "ur5"}, "controller": {
        "kp": 400, "kv": 40}}).resolved()


def test_the_reference_shows_derived_fields_as_derived():
    rows = {line.split("|")[1].strip(" `"): line.split("|")[2].strip(" `")
            for line in reference_markdown().splitlines() if line.startswith("| `")}
    for field in DERIVED:
        assert rows[field.rsplit(".", 1)[1]] == "derived", field
    assert rows["kp"] == rows["kv"] == "100.0"


def test_a_link_given_by_length_and_mass_is_a_uniform_rod():
    """com and inertia unset: length / 2 and mass * length^2 / 12, filled by resolved()
    (what config show prints and the loop runs); given, kept, 0 included; a change of
    the length or mass moves the rod's values with it."""
    cfg = Config.model_validate({"robot": {"model": "planar", "links": [
        {"length": 0.4, "mass": 2.0}, {"length": 0.3, "mass": 1.0, "com": 0.0,
                                       "inertia": 0.01}]}})
    assert cfg.robot.links[0].com is None and cfg.robot.links[0].inertia is None
    links = cfg.resolved().robot.links
    assert (links[0].com, links[0].inertia) == (0.2, 2.0 * 0.4**2 / 12)
    assert (links[1].com, links[1].inertia) == (0.0, 0.01)
    values = build_robot(cfg.robot).arm.values()
    assert (values["m1"], values["I1"], values["I2"]) == (2.0, 2.0 * 0.4**2 / 12, 0.01)
    assert Config.from_toml(cfg.to_toml()) == cfg  # unset stays unset
    assert "{ length = 0.4, mass = 2.0, viscous" in cfg.to_toml()
    assert Config.from_toml(cfg.resolved().to_toml()) == cfg.resolved()
    longer = cfg.with_changes({"robot.links.0.length": 0.8}).resolved().robot.links[0]
    assert (longer.com, longer.inertia) == (0.4, 2.0 * 0.8**2 / 12)
    assert cfg.resolved().estimator.p0 == [INITIAL_FACTOR * v for v in (
        2.0, 2.0 * 0.4**2 / 12, 1.0, 0.01)]
