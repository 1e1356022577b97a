"""Robot descriptions as users own them (adaptarm.robots.urdf_select): the arm chosen by
robot.tip, every other joint locked (at 0 or robot.locked_pose), a joint and a link of one
name, mimic joints, negligible bodies, and each refusal one line naming the element.

Generated URDFs for the hostile cases; example-robot-data's robots in test_urdf_robots.py.
"""

import numpy as np
import pinocchio as pin
import pytest

from adaptarm.config import Config
from adaptarm.robots.urdf import urdf_arm
from adaptarm.robots.urdf_check import NEGLIGIBLE_MASS

BOX = "ixx='0.02' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.01'"
INDEFINITE = "ixx='1e-8' ixy='0' ixz='0' iyy='-4e-8' iyz='0' izz='1e-8'"


def link(name, mass=1.0, inertia=BOX):
    return (f"<link name='{name}'><inertial><origin xyz='0.05 0 0.1'/><mass value='{mass}'/>"
            f"<inertia {inertia}/></inertial></link>")


def joint(name, kind, parent, child, extra="", xyz="0 0 0.2", axis="0 1 0",
          limit="<limit lower='-2' upper='2' effort='100' velocity='10'/>"):
    return (f"<joint name='{name}' type='{kind}'><parent link='{parent}'/>"
            f"<child link='{child}'/><origin xyz='{xyz}' rpy='0.1 -0.2 0.3'/>"
            f"<axis xyz='{axis}'/>{limit}{extra}</joint>")


def robot(*parts):
    return "<?xml version='1.0'?><robot name='r'><link name='base'/>" + "".join(parts) + \
        "</robot>"


#: A torso joint, a 3-joint arm ending in a hand with two mimic fingers, and a head: the
#: arm to 'hand' is t, a1, a2, a3; head and fingers are off it.
ARM = [link("torso"), joint("t", "revolute", "base", "torso", axis="0 0 1"),
       link("l1"), joint("a1", "revolute", "torso", "l1"),
       link("l2"), joint("a2", "revolute", "l1", "l2", axis="1 0 0"),
       link("l3", 0.5), joint("a3", "revolute", "l2", "l3"),
       link("hand", 0.3), joint("wrist_fixed", "fixed", "l3", "hand"),
       link("finger_a", 0.05), joint("f1", "prismatic", "hand", "finger_a", axis="0 1 0",
                                     limit="<limit lower='0' upper='0.04' effort='1' "
                                           "velocity='1'/>"),
       link("finger_b", 0.05), joint("f2", "prismatic", "hand", "finger_b", axis="0 -1 0",
                                     extra="<mimic joint='f1' multiplier='2' offset='0.01'/>",
                                     limit="<limit lower='0' upper='0.1' effort='1' "
                                           "velocity='1'/>"),
       link("head", 2.0), joint("h", "continuous", "torso", "head", axis="0 0 1",
                                limit="")]


def write(tmp_path, text, name="r.urdf"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def refused(path, match, **selection):
    with pytest.raises(ValueError) as exc:
        urdf_arm(path, **selection)
    message = str(exc.value)
    assert "\n" not in message, message
    assert match in message, message
    return message


def reduced(path, chain, positions):
    """Pinocchio's own reduced model of the file (mimic tags ignored): the reference."""
    model = pin.buildModelFromUrdf(path)
    q = pin.neutral(model)
    for name, value in positions.items():
        j = model.joints[model.getJointId(name)]
        if j.nq == 2:
            q[j.idx_q:j.idx_q + 2] = np.cos(value), np.sin(value)
        else:
            q[j.idx_q] = value
    lock = [i for i in range(1, model.njoints) if model.names[i] not in chain]
    return pin.buildReducedModel(model, lock, q)


def standard_of(model):
    return np.concatenate([model.inertias[i].toDynamicParameters()
                           for i in range(1, model.njoints)])


def test_the_tip_selects_the_chain_and_locks_the_rest_at_zero(tmp_path):
    path = write(tmp_path, robot(*ARM))
    arm = urdf_arm(path, tip="hand")
    assert arm.joint_names == ("t", "a1", "a2", "a3")
    assert arm.tool_frame == "hand" and arm.warnings == ()
    ref = reduced(path, arm.joint_names, {"f2": 0.01})  # f2 = 2 f1 + 0.01 m
    assert np.allclose(arm.standard()[:40], standard_of(ref), rtol=0, atol=1e-14)
    # a joint's name selects its child link; robot.base starts the chain lower
    assert urdf_arm(path, tip="a3").joint_names == ("t", "a1", "a2", "a3")
    assert urdf_arm(path, tip="hand", base="l1").joint_names == ("a2", "a3")
    # locked_joints combine with the tip
    assert urdf_arm(path, tip="hand", locked=("a2",)).joint_names == ("t", "a1", "a3")


def test_locked_pose_turns_the_locked_joints(tmp_path):
    """Head (continuous) at 40 deg and finger f1 at 0.03 m (f2 follows: 2 * 0.03 + 0.01 m)
    give Pinocchio's own reduced model at that configuration."""
    path = write(tmp_path, robot(*ARM))
    arm = urdf_arm(path, tip="hand", locked_pose={"h": 40.0, "f1": 0.03})
    ref = reduced(path, arm.joint_names, {"h": np.deg2rad(40.0), "f1": 0.03, "f2": 0.07})
    assert np.allclose(arm.standard()[:40], standard_of(ref), rtol=0, atol=1e-14)
    at_zero = urdf_arm(path, tip="hand").standard()
    assert np.abs(arm.standard() - at_zero).max() > 1e-4  # the fingers' masses moved
    assert arm.warnings == ()  # the mimic f2 is off the chain: locked anyway


@pytest.mark.parametrize("pose,match", [
    ({"f1": 0.05}, "robot.locked_pose: joint 'f1': 0.05 m; allowed: within its limits [0, 0.04] m"),
    ({"a1": 10.0}, "robot.locked_pose: joint 'a1' moves on the arm's chain (it is not locked)"),
    ({"f2": 0.01}, "robot.locked_pose: joint 'f2' mimics 'f1': its position follows it"),
    ({"hed": 1.0}, "robot.locked_pose: 'hed' is not a joint of"),
    ({"wrist_fixed": 1.0}, "robot.locked_pose: joint 'wrist_fixed' is fixed"),
])
def test_a_bad_locked_pose_is_one_line(tmp_path, pose, match):
    message = refused(write(tmp_path, robot(*ARM)), match, tip="hand", locked_pose=pose)
    if "hed" in pose:
        assert "the locked joints: 'f1', 'h'" in message


def test_a_missing_tip_lists_near_matches(tmp_path):
    path = write(tmp_path, robot(*ARM))
    message = refused(path, "robot.tip: 'hnad' is not a link or joint of", tip="hnad")
    assert "near matches: 'head', 'hand'" in message
    refused(path, "robot.tip: no joint moves between 'base' and the tip 'base'", tip="base")
    refused(path, "robot.base: 'head' is not above the tip 'hand'", tip="hand", base="head")
    refused(path, "robot.base: 'l1' set without robot.tip", base="l1")
    with pytest.raises(ValueError, match="robot.tip: 'nowhere' is not a link"):
        Config.model_validate({"robot": {"model": "urdf", "urdf": path, "tip": "nowhere"}})


def test_mimic_joints_follow_their_master_or_are_refused(tmp_path):
    path = write(tmp_path, robot(*ARM[:-2]))  # the hand's fingers end the tree: no head
    # lock the master: its mimic is locked with it, and a warning says so
    arm = urdf_arm(path, locked=("f1",), tip="finger_b")
    assert arm.joint_names == ("t", "a1", "a2", "a3")
    assert arm.warnings == ("robot.locked_joints: joint 'f2' mimics 'f1', which is locked: "
                            "locked with it, at 0.01 m",)
    ref = reduced(path, arm.joint_names, {"f2": 0.01})
    assert np.allclose(arm.standard()[:40], standard_of(ref), rtol=0, atol=1e-14)
    # the master moves: refused whether the mimic is locked, off the chain or on it
    expected = "joint 'f2' mimics joint 'f1' (<mimic multiplier=2 offset=0.01>), which moves"
    refused(path, expected, locked=("f2",))
    refused(path, expected, tip="finger_a")
    refused(path, expected)  # no tip: every joint moves


def test_a_mimic_of_a_mimic_follows_its_masters(tmp_path):
    """f3 mimics f2 mimics f1 (hand fingers, off the arm): f1 at 0.02 m puts f2 at
    2 * 0.02 + 0.01 and f3 at -0.5 f2 + 0.04, Pinocchio's reduced model there; and a
    500-deep chain of mimics loads (no recursion)."""
    f3 = [link("finger_c", 0.05), joint("f3", "prismatic", "hand", "finger_c", axis="1 0 0",
                                        extra="<mimic joint='f2' multiplier='-0.5' "
                                              "offset='0.04'/>")]
    path = write(tmp_path, robot(*ARM[:-2], *f3))
    arm = urdf_arm(path, tip="hand", locked_pose={"f1": 0.02})
    ref = reduced(path, arm.joint_names, {"f1": 0.02, "f2": 0.05, "f3": 0.015})
    assert np.allclose(arm.standard()[:40], standard_of(ref), rtol=0, atol=1e-14)
    deep, parent = [], "hand"
    for i in range(500):
        deep += [link(f"d{i}", 0.01), joint(f"d{i}", "revolute", parent, f"d{i}",
                                            extra=f"<mimic joint='{f'd{i - 1}' if i else 'a1'}'/>")]
        parent = f"d{i}"
    path = write(tmp_path, robot(*ARM[:8], link("hand", 0.3),
                                 joint("wrist_fixed", "fixed", "l3", "hand"), *deep), "deep.urdf")
    arm = urdf_arm(path, tip="hand", locked=("a1",))
    assert arm.joint_names == ("t", "a2", "a3") and arm.warnings == ()


def test_a_broken_mimic_is_one_line(tmp_path):
    loop = [link("x", 0.1), joint("m1", "revolute", "base", "x",
                                   extra="<mimic joint='m2'/>"),
            link("y", 0.1), joint("m2", "revolute", "base", "y",
                                  extra="<mimic joint='m1'/>")]
    path = write(tmp_path, robot(*ARM[:8], *loop))
    refused(path, "joint 'm1': its <mimic> masters loop", tip="l3")
    # a <mimic> of no joint: refused where its joint would move, locked with a word off it
    nowhere = [link("x", 0.1), joint("m1", "revolute", "base", "x",
                                     extra="<mimic joint='a9'/>")]
    path = write(tmp_path, robot(*ARM[:8], *nowhere), "n.urdf")
    refused(path, "joint 'm1': <mimic joint='a9'> names no movable joint (joints: 't', "
            "'a1', 'a2', 'a3'), and it moves on the arm", tip="x")
    arm = urdf_arm(path, tip="l3", locked_pose={"m1": 10.0})
    assert arm.warnings == (f"robot.urdf: {path!r}: joint 'm1': <mimic joint='a9'> names no "
                            "movable joint (joints: 't', 'a1', 'a2', 'a3'): locked at 10 deg "
                            "as an ordinary joint",)


def test_a_joint_and_a_link_of_one_name(tmp_path):
    """b1-z1's 'gripperStator': a fixed joint and a link share a name (Pinocchio has two
    frames of it); with a locked joint elsewhere (which went through Pinocchio's
    buildReducedModel and its name lookups), as tip and as tool frame."""
    parts = [link("l1"), joint("j1", "revolute", "base", "l1"),
             link("l2"), joint("j2", "revolute", "l1", "l2"),
             link("stator", 0.2), joint("stator", "fixed", "l2", "stator", xyz="0.1 0 0"),
             link("leg"), joint("leg_joint", "revolute", "base", "leg"),
             link("j2"), joint("marker", "fixed", "l1", "j2", xyz="0 0.3 0")]
    path = write(tmp_path, robot(*parts))
    by_lock = urdf_arm(path, locked=("leg_joint",), tool_frame="stator")
    by_tip = urdf_arm(path, tip="stator")
    assert by_lock.joint_names == by_tip.joint_names == ("j1", "j2")
    assert np.array_equal(by_lock.standard(), by_tip.standard())
    tool = [p for p in by_tip.parameters if p.name == "tool_mass"][0]
    assert "stator [0.1, 0.0, 0.0]" in tool.description  # the link's frame, not the joint's
    # a movable joint named like a link: the name as a frame is the link's
    refused(path, "robot.tool_frame: 'j2' is not fixed to the last link", tip="stator",
            tool_frame="j2")


@pytest.mark.parametrize("text,match", [
    (robot(link("a"), link("a")), "link 'a' is defined twice; allowed: one <link> a name"),
    (robot(link("a"), joint("j", "revolute", "base", "a"), link("b"),
           joint("j", "revolute", "a", "b")), "joint 'j' is defined twice"),
    (robot(link("a"), joint("j", "ball", "base", "a")), "joint 'j' has type 'ball'"),
    (robot(link("a"), joint("j", "revolute", "base", "nowhere")),
     "joint 'j': <child link='nowhere'> is not a link of the file"),
    (robot(link("a"), joint("j", "revolute", "base", "a", axis="0 0 0")),
     "joint 'j': <axis xyz='0 0 0'>; allowed: a vector of non-zero length"),
    (robot(link("a"), joint("j", "revolute", "base", "a", xyz="0 x 0")),
     "joint 'j': <origin xyz> is '0 x 0'; allowed: 3 finite numbers"),
    (robot(link("a"), link("b"), joint("j", "revolute", "base", "a")),
     "links ['base', 'b'] have no parent joint: the file is not one tree"),
    (robot(link("a"), joint("j", "revolute", "base", "a"), joint("k", "revolute", "a", "a")),
     "link 'a' is the child of joints 'j' and 'k'"),
])
def test_malformed_trees_are_one_line(tmp_path, text, match):
    message = refused(write(tmp_path, text), match)
    assert message.startswith("robot.urdf: '"), message


def test_a_floating_joint_on_the_chain_is_refused_and_welded_off_it(tmp_path):
    free_root = [link("body", 5.0), joint("free", "floating", "base", "body", limit=""),
                 link("l1"), joint("j1", "revolute", "body", "l1"),
                 link("l2"), joint("j2", "revolute", "l1", "l2")]
    path = write(tmp_path, robot(*free_root))
    refused(path, "joint 'free' is floating (a floating base) on the chain to the tip 'l2'; "
            "allowed: revolute, continuous, prismatic and fixed joints on the chain "
            "(start it below: robot.base = 'body')", tip="l2")
    refused(path, "joint 'free' is floating (a floating base); allowed: a fixed-base arm",)
    assert urdf_arm(path, tip="l2", base="body").joint_names == ("j1", "j2")
    # a floating body off the chain (an object, a mobile base's wheel carrier) is welded
    side = robot(link("l1"), joint("j1", "revolute", "base", "l1"),
                 link("l2"), joint("j2", "revolute", "l1", "l2"),
                 link("box", 3.0), joint("loose", "floating", "l1", "box", limit=""))
    arm = urdf_arm(write(tmp_path, side, "side.urdf"), tip="l2")
    assert arm.joint_names == ("j1", "j2")
    assert arm.values()["m1"] == pytest.approx(4.0)  # l1 and the box welded to it
    refused(write(tmp_path, side, "side.urdf"), "joint 'loose' is floating (it has no "
            "position to give)", tip="l2", locked_pose={"loose": 1.0})


def test_negligible_bodies_are_welded_or_point_masses_with_a_warning(tmp_path):
    """A 1e-6 kg body with an indefinite inertia: welded to the fixed base it cannot
    matter (silently left out); moving with the arm it is a point mass, with a warning
    naming it and the threshold; a heavy one moving with the arm is refused."""
    arm_parts = [link("l1"), joint("j1", "revolute", "base", "l1"),
                 link("l2"), joint("j2", "revolute", "l1", "l2")]
    antenna = [link("antenna", 1e-6, INDEFINITE),
               joint("antenna_joint", "fixed", "base", "antenna")]
    path = write(tmp_path, robot(*arm_parts, *antenna))
    assert urdf_arm(path).warnings == ()
    on_arm = [link("sensor", 1e-6, INDEFINITE), joint("sensor_joint", "fixed", "l2", "sensor")]
    arm = urdf_arm(write(tmp_path, robot(*arm_parts, *on_arm), "on.urdf"))
    assert len(arm.warnings) == 1
    assert "link 'sensor' (moves with joint 'j2') has a negligible mass, 1e-06 kg <= " \
        f"{NEGLIGIBLE_MASS:g} kg" in arm.warnings[0]
    point = [link("sensor", 1e-6, "ixx='0' ixy='0' ixz='0' iyy='0' iyz='0' izz='0'"),
             joint("sensor_joint", "fixed", "l2", "sensor")]
    same = urdf_arm(write(tmp_path, robot(*arm_parts, *point), "point.urdf"))
    assert np.array_equal(arm.standard(), same.standard())
    heavy = [link("sensor", 0.1, INDEFINITE), joint("sensor_joint", "fixed", "l2", "sensor")]
    refused(write(tmp_path, robot(*arm_parts, *heavy), "heavy.urdf"),
            "link 'sensor': <inertia> not positive semi-definite")
    # locked off the chain but hanging from it: it moves with the arm, so it counts
    locked_branch = [link("flap", 0.1, INDEFINITE), joint("flap_j", "revolute", "l1", "flap")]
    path = write(tmp_path, robot(*arm_parts, *locked_branch), "branch.urdf")
    refused(path, "link 'flap': <inertia> not positive semi-definite", tip="l2")
    welded = [link("flap", 0.1, INDEFINITE), joint("flap_j", "revolute", "base", "flap")]
    assert urdf_arm(write(tmp_path, robot(*arm_parts, *welded), "w.urdf"),
                    tip="l2").warnings == ()


def test_warnings_reach_the_build_and_the_result(tmp_path):
    from adaptarm.build import build_robot

    arm_parts = [link("l1"), joint("j1", "revolute", "base", "l1"),
                 link("l2"), joint("j2", "revolute", "l1", "l2"),
                 link("sensor", 1e-6, INDEFINITE), joint("s", "fixed", "l2", "sensor")]
    path = write(tmp_path, robot(*arm_parts))
    cfg = Config.model_validate({"robot": {"model": "urdf", "urdf": path}})
    assert len(build_robot(cfg.robot).warnings) == 1
    assert "link 'sensor'" in build_robot(cfg.robot).warnings[0]
