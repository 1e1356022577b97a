"""example-robot-data's robots as their vendors wrote them: an arm chosen by robot.tip
(humanoids, mobile manipulators, a quadruped with an arm), Panda's mimic finger, TIAGo's
negligible antennas; their configs validate and build, and two run from the CLI."""

from pathlib import Path

import numpy as np
import pytest

import adaptarm
from adaptarm.accuracy import NOTHING_TO_LEARN
from adaptarm.build import build_robot
from adaptarm.config import Config
from adaptarm.robots.urdf import shipped_path, urdf_arm

ROBOTS = Path(shipped_path("panda")).parents[2]  # example-robot-data's robots/

#: (file, tip, the arm's joints): the tips chosen for each robot.
ARMS = [
    ("baxter_description/urdf/baxter.urdf", "left_gripper",
     ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]),
    ("tiago_pro_description/robots/tiago_pro.urdf", "gripper_left_base_link",
     ["torso_lift_joint"] + [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("talos_data/robots/talos_full_v2.urdf", "gripper_left_base_link",
     ["torso_1_joint", "torso_2_joint"] + [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("talos_data/robots/talos_reduced.urdf", "arm_left_7_link",
     ["torso_1_joint", "torso_2_joint"] + [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("b1_description/urdf/b1-z1.urdf", "gripperStator", [f"joint{i}" for i in range(1, 7)]),
    ("panda_description/urdf/panda.urdf", "panda_hand", [f"panda_joint{i}" for i in range(1, 8)]),
    ("panda_description/urdf/panda.urdf", "panda_link8", [f"panda_joint{i}" for i in range(1, 8)]),
    ("tiago_description/robots/tiago.urdf", "arm_tool_link",
     ["torso_lift_joint"] + [f"arm_{i}_joint" for i in range(1, 8)]),
]


def _config(file, **robot):
    return Config.model_validate({"robot": {"model": "urdf", "urdf": str(ROBOTS / file),
                                            **robot}}).resolved()


@pytest.mark.parametrize("file,tip,joints", ARMS, ids=[f"{Path(a[0]).stem}-{a[1]}" for a in ARMS])
def test_an_arm_chosen_by_its_tip_validates_and_builds(file, tip, joints):
    cfg = _config(file, tip=tip)
    rob = build_robot(cfg.robot)
    assert list(rob.arm.joint_names) == joints
    assert len(cfg.trajectory.start_deg) == len(joints) == rob.n_joints
    assert rob.arm.tool_frame == tip
    assert rob.warnings == ()
    masses = [rob.arm.values()[f"m{i + 1}"] for i in range(rob.n_joints)]
    assert min(masses) > 0.1  # every body of the chain carries its link


def test_b1_z1_with_its_legs_locked_is_its_arm_by_tip():
    """b1-z1's fixed joint and link 'gripperStator' share a name: Pinocchio's
    buildReducedModel raised 'Several frames match the filter'."""
    legs = [f"{leg}_{part}_joint" for leg in ("FL", "FR", "RL", "RR")
            for part in ("hip", "thigh", "calf")]
    by_legs = build_robot(_config("b1_description/urdf/b1-z1.urdf", locked_joints=legs).robot)
    by_tip = build_robot(_config("b1_description/urdf/b1-z1.urdf", tip="gripperMover").robot)
    assert by_legs.arm.joint_names == by_tip.arm.joint_names == tuple(
        f"joint{i}" for i in range(1, 7)) + ("jointGripper",)
    assert np.array_equal(by_legs.standard, by_tip.standard)


def test_panda_with_one_finger_locked_locks_its_mimic_too():
    """finger_joint2 mimics finger_joint1: locking finger_joint1 alone gave an 8-joint
    chain whose mimic finger moved on its own."""
    cfg = Config.model_validate({"robot": {"model": "urdf", "urdf": shipped_path("panda"),
                                           "locked_joints": ["panda_finger_joint1"]}})
    rob = build_robot(cfg.robot)
    assert rob.n_joints == 7
    assert rob.warnings == ("robot.locked_joints: joint 'panda_finger_joint2' mimics "
                            "'panda_finger_joint1', which is locked: locked with it, at 0 m",)
    shipped = build_robot(Config.model_validate({"robot": {"model": "panda"}}).robot)
    assert np.allclose(rob.standard, shipped.standard, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="joint 'panda_finger_joint2' mimics joint "
                       "'panda_finger_joint1'.*which moves on the arm"):
        Config.model_validate({"robot": {"model": "urdf", "urdf": shipped_path("panda"),
                                         "locked_joints": ["panda_finger_joint2"]}})


def test_shipped_models_take_a_tip_and_a_locked_pose():
    panda = build_robot(Config.model_validate({"robot": {
        "model": "panda", "tip": "panda_link5",
        "locked_pose": {"panda_joint6": 90.0, "panda_finger_joint1": 0.04}}}).robot)
    assert panda.arm.joint_names == tuple(f"panda_joint{i}" for i in range(1, 6))
    assert panda.arm.tool_frame == "panda_link5"
    with pytest.raises(ValueError, match="robot.locked_pose: joint 'panda_finger_joint1': "
                       r"0.05 m; allowed: within its limits \[0, 0.04\] m"):
        Config.model_validate({"robot": {"model": "panda",
                                         "locked_pose": {"panda_finger_joint1": 0.05}}})
    with pytest.raises(ValueError, match="robot.tip: set for robot.model 'paper-3r'"):
        Config.model_validate({"robot": {"tip": "link3"}})


def test_tiago_loads_though_its_antennas_have_indefinite_inertias():
    """base_antenna_*_link: 1e-6 kg, an indefinite inertia, welded to the mobile base: no
    effect on the arm, so neither refused nor warned about (the file is unchanged)."""
    path = str(ROBOTS / "tiago_description/robots/tiago.urdf")
    arm = urdf_arm(path, tip="hand_tool_link", locked_pose={"hand_thumb_joint": 30.0})
    assert arm.n_joints == 8 and arm.warnings == ()
    assert "base_antenna_left_link" in Path(path).read_text()


def test_the_tutorials_tips_are_the_tested_ones():
    """docs/tutorials/urdf-arm.md's table names these tips, and its TOML example (TIAGo's
    arm with a locked pose) validates with the file's real path."""
    import re
    import tomllib

    text = (Path(__file__).resolve().parents[1] / "docs" / "tutorials" / "urdf-arm.md"
            ).read_text()
    table = text.split("## An arm inside a bigger robot")[1].split("## When")[0]
    for file, tip, _ in ARMS:
        row = [line for line in table.splitlines() if f"`{Path(file).name}`" in line]
        assert row and f"`{tip}`" in row[0], (file, tip)
    (block,) = re.findall(r"^```toml\n(.*?)^```", table, flags=re.S | re.M)
    robot = tomllib.loads(block)["robot"]
    robot["urdf"] = str(ROBOTS / "tiago_description/robots" / robot["urdf"])
    rob = build_robot(Config.model_validate({"robot": robot}).robot)
    assert rob.arm.joint_names == tuple(ARMS[-1][2])


@pytest.mark.parametrize("file,tip,n", [
    ("baxter_description/urdf/baxter.urdf", "left_gripper", 7),
    ("tiago_pro_description/robots/tiago_pro.urdf", "gripper_left_base_link", 8)],
    ids=["baxter", "tiago-pro"])
def test_an_arm_by_tip_runs_from_the_cli(tmp_path, file, tip, n):
    from typer.testing import CliRunner

    from adaptarm.cli import app

    (tmp_path / "arm.toml").write_text(
        f'[robot]\nmodel = "urdf"\nurdf = "{ROBOTS / file}"\ntip = "{tip}"\n'
        '[simulation]\nduration = 0.2\n')
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["run", str(tmp_path / "arm.toml"), "--out", str(out),
                                      "--no-plots"])
    assert result.exit_code == 0, result.output
    res = adaptarm.SimulationResult.load(out / "run.nc")
    assert res.status == "ok" and res.config.robot.tip == tip
    assert res.arrays["q"].shape[1] == n
    assert res.metrics["max_abs_error"] < 0.05
    # the default unknown, tool_mass, starts at its truth (no payload): only that is said
    assert res.warnings == (NOTHING_TO_LEARN,)
    assert result.output.count("warning:") == 1


def test_a_runs_warnings_name_the_negligible_body(tmp_path):
    """A 1e-6 kg sensor with an indefinite inertia on the arm: the run goes on, and its
    result and `adaptarm run` carry the warning."""
    from typer.testing import CliRunner

    from adaptarm.cli import app

    inertial = ("<inertial><origin xyz='0.05 0 0.1'/><mass value='{}'/><inertia ixx='{}' "
                "ixy='0' ixz='0' iyy='{}' iyz='0' izz='0.01'/></inertial>")
    joint = ("<joint name='{}' type='{}'><parent link='{}'/><child link='{}'/><origin "
             "xyz='0 0 0.2'/><axis xyz='0 1 0'/><limit lower='-2' upper='2' effort='9' "
             "velocity='9'/></joint>")
    (tmp_path / "arm.urdf").write_text(
        "<robot name='r'><link name='base'/>"
        f"<link name='a'>{inertial.format(1.0, 0.02, 0.03)}</link>"
        f"{joint.format('j1', 'revolute', 'base', 'a')}"
        f"<link name='b'>{inertial.format(0.5, 0.02, 0.03)}</link>"
        f"{joint.format('j2', 'revolute', 'a', 'b')}"
        f"<link name='sensor'>{inertial.format(1e-6, 1e-8, -4e-8)}</link>"
        f"{joint.format('s', 'fixed', 'b', 'sensor')}</robot>")
    (tmp_path / "arm.toml").write_text('[robot]\nmodel = "urdf"\nurdf = "arm.urdf"\n'
                                       "[simulation]\nduration = 0.05\n")
    result = CliRunner().invoke(app, ["run", str(tmp_path / "arm.toml"), "--out",
                                      str(tmp_path / "out"), "--no-plots"])
    assert result.exit_code == 0, result.output
    said = [line for line in result.output.splitlines() if line.startswith("warning:")]
    assert len(said) == 2 and "link 'sensor' (moves with joint 'j2') has a negligible " \
        "mass, 1e-06 kg <= 1e-05 kg" in said[0], result.output
    res = adaptarm.SimulationResult.load(tmp_path / "out" / "run.nc")
    assert len(res.warnings) == 2 and "taken as a point mass" in res.warnings[0]
    assert res.warnings[1] == NOTHING_TO_LEARN  # tool_mass starts at its truth, 0
