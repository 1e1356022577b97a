"""MuJoCo as an independent plant agrees with adaptarm's, on the paper's arm and on the
URDF arms (UR5, Panda; MuJoCo reads their URDFs itself).

Tolerances and why: the shipped MJCF needs strictly positive link inertias, so links 1
and 2 carry 1e-9 kg m^2 that the point masses of the paper do not: M(q) differs by
about 5e-10 relative. That is the only difference: MuJoCo's RK4 sees adaptarm's Coulomb
torque at each of its stages (a passive-force callback), so with friction too the
closed-loop trajectories stay within 1e-8 rad over 1 s (measured a few 1e-10, with
friction and without: docs/tutorials/mujoco.md's comparison prints it).
"""

import numpy as np
import pytest

import adaptarm

pytest.importorskip("mujoco")

NO_COULOMB = {"robot.true_values": {"k1": 0.0, "k2": 0.0, "k3": 0.0}}


def _pair(cfg):
    ours = adaptarm.simulate(cfg)
    mj = adaptarm.simulate(cfg.with_changes({"simulation.plant": "mujoco"}))
    assert ours.status == mj.status == "ok"
    assert len(ours.arrays["t"]) == len(mj.arrays["t"])
    return ours.arrays, mj.arrays


def test_model_matches_the_analytic_arm():
    import mujoco

    from adaptarm.plants import mujoco as mujoco_plant
    from adaptarm.robots import paper_arm
    from adaptarm.robots import planar as pl

    mj, data = mujoco_plant.load("paper-3r")
    arm = paper_arm()
    lengths, pi = np.array(arm.lengths), arm.standard()
    pi_no_coulomb = pi.copy()
    pi_no_coulomb[15:] = 0.0
    rng = np.random.default_rng(0)
    for _ in range(50):
        q, qd = rng.uniform(-2, 2, (2, 3))
        data.qpos[:], data.qvel[:] = q, qd
        mujoco.mj_forward(mj, data)
        m = np.zeros((3, 3))
        mujoco.mj_fullM(mj, data, m)
        m_ours = pl.mass_matrix(lengths, pi, q)
        assert np.abs(m - m_ours).max() < 2e-9 * np.abs(m_ours).max()
        bias = pl.inverse_dynamics(lengths, 9.81, 1, 0.01, pi_no_coulomb, q, qd, np.zeros(3))
        np.testing.assert_allclose(data.qfrc_bias - data.qfrc_passive, bias, atol=1e-12)


@pytest.mark.parametrize("sampling", [
    pytest.param({}, id="law2"),
    pytest.param({"sampling.law": "sequence", "sampling.periods": [5e-4, 7e-4, 6.3e-4]},
                 id="changing-periods", marks=pytest.mark.slow)])
def test_closed_loop_agrees_without_coulomb(sampling):
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({**NO_COULOMB, **sampling})
    ours, mj = _pair(cfg)
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-8
    np.testing.assert_array_equal(ours["period"], mj["period"])


@pytest.mark.slow
def test_closed_loop_agrees_with_coulomb_friction():
    ours, mj = _pair(adaptarm.load_scenario("paper-5.2"))
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-8


def test_same_held_torques_same_motion():
    """Replaying adaptarm's held torques through MuJoCo from each recorded state."""
    from adaptarm.enums import Integrator
    from adaptarm.inputs import prepare
    from adaptarm.plants.mujoco import MujocoPlant
    from adaptarm.structures import SCALARS, records

    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {**NO_COULOMB, "simulation.duration": 0.3, "simulation.integrator": "rk4"})
    a = adaptarm.simulate(cfg).arrays
    model, data, _, meta = prepare(cfg)
    plant = MujocoPlant(model.plant, "paper-3r", arm=meta["arm"])
    worst = 0.0
    sim = model.simulation._replace(integrator=Integrator.RK4, substeps=4)
    for k in range(len(a["t"]) - 1):
        x = np.concatenate([a["q"][k], a["qd"][k]])
        plant.hold_torque(data.plant.pi, x, np.zeros(3), a["tau"][k], a["period"][k], sim,
                          None, None, data.plant.ode, data.plant.integrator[0],
                          records(SCALARS)[0])
        worst = max(worst, np.abs(x[:3] - a["q"][k + 1]).max())
    assert worst < 1e-11


def _match_pinocchio(cfg, name):
    """MuJoCo's M and bias forces of ``cfg``'s URDF arm against Pinocchio's, to 1e-12 (and
    2e-15 measured), also after a payload is added by sync()."""
    import mujoco
    import pinocchio as pin

    from adaptarm.inputs import prepare
    from adaptarm.plants.mujoco import MujocoPlant
    from adaptarm.plants.pinocchio import PinocchioPlant
    from adaptarm.robots.urdf import point_mass

    for values in ({}, point_mass(1.2, [0.02, -0.03, 0.05])):
        cfg_v = cfg.with_changes({"robot.true_values": values})
        model, run_data, _, meta = prepare(cfg_v)
        mujoco_plant = MujocoPlant(model.plant, name, arm=meta["arm"])
        mujoco_plant.sync(run_data.plant.pi)
        mj, data = mujoco_plant.mj, mujoco_plant.data
        ref = PinocchioPlant(meta["arm"], model.plant.coulomb, model.plant.eps)
        plant = ref.plant
        ref.sync(run_data.plant.pi)  # Pinocchio's plant, the same true parameters
        pdata = plant.createData()
        n = meta["arm"].n_joints
        assert mj.nv == n
        rng = np.random.default_rng(1)
        for _ in range(30):
            q, qd = rng.uniform(-2, 2, n), rng.standard_normal(n)
            data.qpos[:], data.qvel[:] = q, qd
            mujoco.mj_forward(mj, data)
            m = np.zeros((n, n))
            mujoco.mj_fullM(mj, data, m)
            m_pin = pin.crba(plant, pdata, q)
            m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
            assert np.abs(m - m_pin).max() < 1e-12 * np.abs(m_pin).max()
            bias = pin.nonLinearEffects(plant, pdata, q, qd)
            assert np.abs(data.qfrc_bias - bias).max() < 1e-12 * np.abs(bias).max()


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_urdf_arms_in_mujoco_match_pinocchio(name):
    """MuJoCo reads the URDF itself (geometry dropped, Panda's fingers fixed)."""
    _match_pinocchio(adaptarm.load_scenario(f"{name}-payload"), name)


@pytest.mark.parametrize("file,tip,pose", [
    ("tiago_description/robots/tiago.urdf", "arm_tool_link",
     {"head_1_joint": -30.0, "hand_thumb_joint": 40.0, "wheel_left_joint": 100.0}),
    ("b1_description/urdf/b1-z1.urdf", "gripperStator",
     {"jointGripper": -45.0, "FL_calf_joint": -60.0}),
    ("baxter_description/urdf/baxter.urdf", "left_gripper",
     {"l_gripper_l_finger_joint": 0.015, "right_s0": 30.0, "head_pan": 20.0}),
], ids=["tiago", "b1-z1", "baxter"])
def test_arms_chosen_by_tip_in_mujoco_match_pinocchio(file, tip, pose):
    """The arm to robot.tip, every other joint fixed at its robot.locked_pose (in MuJoCo a
    fixed joint sits at its zero: its origin is turned by the pose), mimic fingers with
    their master (Baxter's), the same bodies in both plants."""
    from pathlib import Path

    from adaptarm.robots.urdf import shipped_path

    urdf = Path(shipped_path("panda")).parents[2] / file
    cfg = adaptarm.Config.model_validate({"robot": {
        "model": "urdf", "urdf": str(urdf), "tip": tip, "locked_pose": pose}})
    at_zero = adaptarm.Config.model_validate({"robot": {
        "model": "urdf", "urdf": str(urdf), "tip": tip}})
    from adaptarm.build import build_robot

    assert not np.array_equal(build_robot(cfg.robot).standard,
                              build_robot(at_zero.robot).standard)  # the pose matters
    _match_pinocchio(cfg, "urdf")


def test_a_urdf_mujoco_refuses_is_one_line_naming_the_plant(tmp_path):
    """Principal moments 0.001, 0.001, 0.01 kg m^2: positive definite for Pinocchio, not a
    rigid body for MuJoCo (A + B < C); the config says so in one line, before any run."""
    from pydantic import ValidationError

    path = tmp_path / "tri.urdf"
    path.write_text(
        "<robot name='r'><link name='base'/><link name='a'><inertial><mass value='1'/>"
        "<inertia ixx='0.001' ixy='0' ixz='0' iyy='0.001' iyz='0' izz='0.01'/></inertial>"
        "</link><joint name='j' type='revolute'><parent link='base'/><child link='a'/>"
        "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
        "</robot>")
    robot = {"model": "urdf", "urdf": str(path)}
    adaptarm.Config.model_validate({"robot": robot})
    with pytest.raises(ValidationError) as exc:
        adaptarm.Config.model_validate({"robot": robot, "simulation": {"plant": "mujoco"}})
    (line,) = [e["msg"] for e in exc.value.errors()]
    assert "\n" not in line
    assert f"simulation.plant: MuJoCo refuses robot.urdf {str(path)!r}: Error: inertia must " \
        "satisfy A + B >= C" in line


@pytest.mark.slow
def test_ur5_payload_on_mujoco_equals_the_pinocchio_plant():
    """The closed loop with the pick-up event at 0.4 s, MuJoCo vs Pinocchio + adaptarm's
    RK4: the same method on two engines, so they agree to rounding (1e-9 allowed,
    measured 2e-16); with Coulomb friction, first order in the step (1e-4 allowed)."""
    cfg = adaptarm.load_scenario("ur5-payload").with_changes({"simulation.duration": 1.0})
    ours, mj = _pair(cfg)
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-9
    assert np.abs(ours["p_hat"] - mj["p_hat"]).max() < 1e-6
    # Coulomb's tanh(qd / 0.01) is stiff on the light wrist links: 32 MuJoCo steps a
    # sample keep the per-step evaluation close (measured 6.3e-6 rad; 2.5e-5 at 8)
    coulomb = {f"k{i}": 0.5 for i in range(1, 7)}
    ours, mj = _pair(cfg.with_changes({"robot.true_values": coulomb,
                                       "simulation.duration": 0.5, "simulation.substeps": 32}))
    assert 0.0 < np.abs(ours["q"] - mj["q"]).max() < 1e-4


def test_a_payload_taken_off_again_leaves_mujoco_s_body_as_the_file_made_it():
    """An event that puts a parameter back to its file value gives MuJoCo the file's
    body again (it kept the payload's: 7.6e-3 rad off the internal plant), and a
    Simulator reset after an event starts from the file's bodies (it was 1.2 rad off)."""
    base = adaptarm.load_scenario("ur5-payload").with_changes({"simulation.duration": 0.5})
    events = [{"time": 0.1, "true_values": {"tool_mass": 1.5}},
              {"time": 0.2, "true_values": {"tool_mass": 0.0}}]
    ours, mj = _pair(base.with_changes({"robot.events": events}))
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-9
    cfg = base.with_changes({"simulation.plant": "mujoco"})
    record = adaptarm.simulate(cfg).arrays
    sim = adaptarm.Simulator(cfg)
    for _ in range(2):  # the second time after a reset from past the event
        sim.reset()
        q = []
        for tau, period in zip(record["tau"], record["period"], strict=True):
            q.append(sim.q)
            sim.step(tau, float(period))
        np.testing.assert_array_equal(np.array(q), record["q"])


def test_mujoco_plant_config_errors():
    from pydantic import ValidationError

    paper = adaptarm.load_scenario("paper-5.2")
    with pytest.raises(ValueError, match="robot.true_values"):
        paper.with_changes({"simulation.plant": "mujoco", "robot.true_values": {"m1": 5.0}})
    with pytest.raises(ValueError, match="robot.events"):
        adaptarm.load_scenario("paper-5.2-payload").with_changes(
            {"simulation.plant": "mujoco"})
    paper.with_changes({"simulation.plant": "mujoco", "robot.true_values": {"v1": 0.7}})
    with pytest.raises(ValidationError, match="simulation.plant"):
        adaptarm.Config.model_validate({
            "robot": {"model": "planar", "links": [{"length": 1.0, "mass": 1.0}]},
            "trajectory": {"start_deg": [0.0], "goal_deg": [10.0]},
            "controller": {"kp": [1.0], "kv": [1.0]}, "estimator": {"p0": [1.0, 0.1]},
            "simulation": {"plant": "mujoco"}})


_LOCK_URDF = """<?xml version="1.0"?>
<robot name="locks"><link name="base"/>
  <link name="a"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://nowhere/a.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://nowhere/a.stl"/></geometry></collision>
  </link>
  <joint type="revolute" name="j1"><parent link="base"/><child link="a"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="b"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint   type = 'revolute'
      name = 'j2' ><parent link="a"/><child link="b"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="c"><inertial><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name='j3'	type="revolute" ><parent link="b"/><child link="c"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <transmission name="t"><joint name="j2"><hardwareInterface>x</hardwareInterface>
  </joint></transmission>
</robot>
"""


@pytest.mark.parametrize("locked", [(), ("j1",), ("j2",), ("j3",), ("j1", "j3")])
def test_locked_joints_are_fixed_in_mujoco_whatever_the_attribute_order(tmp_path, locked):
    """A URDF's joints written type-first or name-first, in single or double quotes, with
    extra whitespace (and a transmission naming a joint): each locked one is fixed in
    the MuJoCo model (its njnt and joint names are the Pinocchio arm's), and the visual
    and collision meshes, whose package:// paths do not resolve, are dropped."""
    from adaptarm.plants.mujoco import load, mjcf_from_urdf
    from adaptarm.robots.urdf import urdf_arm

    path = tmp_path / "locks.urdf"
    path.write_text(_LOCK_URDF)
    arm = urdf_arm(str(path), locked=locked)
    mj, _ = load("urdf", arm=arm)
    free = [j for j in ("j1", "j2", "j3") if j not in locked]
    assert mj.njnt == len(free) == arm.n_joints
    assert [mj.joint(i).name for i in range(mj.njnt)] == free == list(arm.joint_names)
    assert mj.ngeom == 0
    text = mjcf_from_urdf(str(path), locked)
    assert "<visual" not in text and "<collision" not in text
    with pytest.raises(ValueError, match="robot.locked_joints"):
        mjcf_from_urdf(str(path), ("j9",))
