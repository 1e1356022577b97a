"""The robot descriptions of ``example-robot-data``, as a user runs them: a minimal config each.

:data:`ARMS` lists every serial arm the package ships, fixed-base ones as they are and
those inside a humanoid, a mobile manipulator or a flying base by the ``robot``
fields that select them; :func:`minimal_config` makes the config a user would write
for one, and :func:`check_arm` runs it and replays its plant independently
(:func:`adaptarm.accuracy.replay_intervals`). ``python docs/update_robots.py`` writes
docs/robots.md from them (every URDF of the package: the arms' figures, the rest's
refusals); ``tests/test_real_robots.py`` holds each arm to the tolerances below.
"""

from __future__ import annotations

import functools
import importlib.metadata
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: What a checked arm must meet: one interval of its plant against the independent
#: replay [rad, rad/s], and the tracking error after t_f [rad].
REPLAY_Q, REPLAY_QD, TRACKING = 1e-6, 1e-5, 0.05


@dataclass(frozen=True)
class Arm:
    """A serial arm of example-robot-data: its file and the ``robot`` fields that pick it."""

    label: str
    file: str               #: under example-robot-data's ``robots/`` folder
    robot: dict = field(default_factory=dict)  #: more ``robot`` fields (tip, locked joints)
    #: why the default controller is not expected to track it (its plant still must be
    #: right); empty: it must track to :data:`TRACKING`
    stalls: str = ""


#: TIAGo without its hand: the computed-torque law cannot start its last joint.
_NO_HAND = ("its last link has next to no inertia about its joint, so the computed-torque "
            "feedback M(q) (Kp e + Kv de) there is far below the Coulomb friction its URDF "
            "declares, and the friction compensation k tanh(qd / eps) is nil at rest: the "
            "joint stays stuck (the plant is right; the control law stalls)")


#: Every serial arm of example-robot-data: the fixed-base ones as their files give them,
#: then arms inside a humanoid, a legged or a mobile base, selected by their tips.
ARMS = (
    Arm("UR3", "ur_description/urdf/ur3_robot.urdf"),
    Arm("UR3 with gripper", "ur_description/urdf/ur3_gripper.urdf"),
    Arm("UR5", "ur_description/urdf/ur5_robot.urdf"),
    Arm("UR5 with gripper", "ur_description/urdf/ur5_gripper.urdf"),
    Arm("UR10", "ur_description/urdf/ur10_robot.urdf"),
    Arm("Kinova", "kinova_description/robots/kinova.urdf"),
    Arm("xArm 7", "xarm_description/urdf/xarm7.urdf"),
    Arm("Unitree Z1", "z1_description/urdf/z1.urdf"),
    Arm("SO-100", "so_arm_description/urdf/so100.urdf"),
    Arm("SO-101", "so_arm_description/urdf/so101.urdf"),
    Arm("Talos left arm (its own file)", "talos_data/robots/talos_left_arm.urdf"),
    Arm("Hextilt flying arm (5)", "hextilt_description/urdf/hextilt_flying_arm_5.urdf"),
    Arm("Borinot flying arm (2)", "borinot_description/urdf/borinot_flying_arm_2.urdf"),
    Arm("Finger (EDU)", "finger_edu_description/robots/finger_edu.urdf"),
    Arm("Two-DoF arm (ASR)", "asr_twodof_description/urdf/TwoDofs.urdf"),
    Arm("Double pendulum", "double_pendulum_description/urdf/double_pendulum.urdf"),
    Arm("Double pendulum (continuous)",
        "double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
    Arm("Double pendulum (simple)",
        "double_pendulum_description/urdf/double_pendulum_simple.urdf"),
    # arms inside a larger robot: the chain to robot.tip, every other joint locked at 0
    Arm("Panda", "panda_description/urdf/panda.urdf", {"tip": "panda_hand"}),
    Arm("Baxter left arm", "baxter_description/urdf/baxter.urdf", {"tip": "left_gripper"}),
    Arm("Baxter right arm", "baxter_description/urdf/baxter.urdf", {"tip": "right_gripper"}),
    Arm("TIAGo arm", "tiago_description/robots/tiago.urdf", {"tip": "arm_tool_link"}),
    Arm("TIAGo arm, no hand", "tiago_description/robots/tiago_no_hand.urdf",
        {"tip": "arm_tool_link"}, stalls=_NO_HAND),
    Arm("TIAGo dual left arm", "tiago_description/robots/tiago_dual.urdf",
        {"tip": "arm_left_tool_link"}),
    Arm("TIAGo Pro left arm", "tiago_pro_description/robots/tiago_pro.urdf",
        {"tip": "gripper_left_base_link"}),
    Arm("Talos left arm", "talos_data/robots/talos_full_v2.urdf",
        {"tip": "gripper_left_base_link"}),
    Arm("Talos left arm (reduced)", "talos_data/robots/talos_reduced.urdf",
        {"tip": "arm_left_7_link"}),
    Arm("B1 + Z1 arm", "b1_description/urdf/b1-z1.urdf", {"tip": "gripperStator"}),
    Arm("ANYmal + Kinova arm", "anymal_b_simple_description/robots/anymal-kinova.urdf",
        {"tip": "j2s6s200_end_effector"}),
    Arm("PR2 left arm", "pr2_description/urdf/pr2.urdf", {"tip": "l_gripper_palm_link"}),
    Arm("Centauro arm", "centauro_description/urdf/centauro.urdf", {"tip": "arm1_8"}),
    Arm("G1 left arm", "g1_description/urdf/g1_29dof_rev_1_0.urdf",
        {"tip": "left_rubber_hand"}),
    Arm("Romeo left arm", "romeo_description/urdf/romeo.urdf", {"tip": "l_gripper"}),
    Arm("iCub left arm", "icub_description/robots/icub.urdf", {"tip": "l_hand_dh_frame"}),
    Arm("Alex left arm", "alex_description/urdf/alex_nub_hands.urdf",
        {"tip": "LeftWristYawIMULink"}),
    Arm("Human model, left arm", "human_description/robots/human.urdf", {"tip": "left_hand"}),
    Arm("Simple humanoid, left arm", "simple_humanoid_description/urdf/simple_humanoid.urdf",
        {"tip": "l_wrist"}),
)


@functools.cache
def robots_folder() -> Path:
    """example-robot-data's ``robots/`` folder.

    Raises
    ------
    ValueError
        If the package is not installed.
    """
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        raise ValueError("example-robot-data is not installed (pip install "
                         "example-robot-data)") from None
    for f in files:
        text = str(f)
        if text.endswith(".urdf") and "/robots/" in text:
            path = Path(f.locate())
            while path.name != "robots":
                path = path.parent
            return path
    raise ValueError("example-robot-data has no robots/ folder")


def minimal_config(arm: Arm, **simulation):
    """The config a user writes for ``arm``: the file, its selection; defaults otherwise."""
    from adaptarm.config import Config

    return Config.model_validate({
        "name": arm.label, "robot": {"model": "urdf", "urdf": str(robots_folder() / arm.file),
                                     **arm.robot},
        "simulation": simulation})


def check_arm(arm: Arm, *, samples=None, timing: bool = True) -> dict:
    """Run ``arm``'s minimal config (compiled) and replay its plant: a row of docs/robots.md.

    Returns
    -------
    dict
        ``joints``, ``status``, ``rms_after_tf`` [rad], ``replay_q`` [rad] and
        ``replay_qd`` [rad/s] (:func:`adaptarm.accuracy.replay_intervals`),
        ``evals_per_sample``, ``implicit_fraction``, ``us_per_sample`` (a lean run's
        wall time a sample, the cached loop loaded before; NaN without ``timing``),
        ``warnings``.
    """
    from adaptarm.accuracy import replay_intervals
    from adaptarm.simulate import simulate

    cfg = minimal_config(arm, engine="compiled")
    if timing:
        simulate(cfg, lean=True)  # loads (or builds) the compiled loop
        lean = simulate(cfg, lean=True)
    res = simulate(cfg)
    m = res.metrics
    replay = replay_intervals(res, samples=samples)
    return {"joints": res.q.shape[1], "status": res.status,
            "rms_after_tf": m["rms_error_after_tf"], "replay_q": replay["q"],
            "replay_qd": replay["qd"], "evals_per_sample": m["plant_evals_per_sample"],
            "implicit_fraction": m["plant_implicit_fraction"],
            "us_per_sample": 1e6 * lean.wall_time / m["n_samples"] if timing else np.nan,
            "warnings": list(res.warnings)}
