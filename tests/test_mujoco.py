"""MuJoCo as an independent plant agrees with adaptarm's on the paper's arm.

Tolerances and why: the shipped MJCF needs strictly positive link inertias, so links 1
and 2 carry 1e-9 kg m^2 that the point masses of the paper do not: M(q) differs by
about 5e-10 relative. Without Coulomb friction that is the only difference, and the
closed-loop trajectories stay within 1e-8 rad over 1 s (measured 1.3e-10). With it,
MuJoCo's steps see adaptarm's Coulomb torque once per step instead of once per RK4
stage: first order in the step, 1e-4 rad allowed (measured 6.2e-6).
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

    from adaptarm import mujoco_plant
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


@pytest.mark.parametrize("sampling", [{}, {"sampling.law": "sequence",
                                            "sampling.periods": [5e-4, 7e-4, 6.3e-4]}],
                         ids=["law2", "changing-periods"])
def test_closed_loop_agrees_without_coulomb(sampling):
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({**NO_COULOMB, **sampling})
    ours, mj = _pair(cfg)
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-8
    np.testing.assert_array_equal(ours["period"], mj["period"])


def test_closed_loop_agrees_with_coulomb_to_first_order():
    ours, mj = _pair(adaptarm.load_scenario("paper-5.2"))
    assert np.abs(ours["q"] - mj["q"]).max() < 1e-4


def test_same_held_torques_same_motion():
    """Replaying adaptarm's held torques through MuJoCo from each recorded state."""
    from adaptarm import mujoco_plant
    from adaptarm.inputs import prepare

    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {**NO_COULOMB, "simulation.duration": 0.3})
    a = adaptarm.simulate(cfg).arrays
    model = prepare(cfg)[0][0] + mujoco_plant.load("paper-3r")
    worst = 0.0
    for k in range(len(a["t"]) - 1):
        x = np.concatenate([a["q"][k], a["qd"][k]])
        mujoco_plant.hold_torque(model, x, a["tau"][k], a["period"][k], 4, None, None)
        worst = max(worst, np.abs(x[:3] - a["q"][k + 1]).max())
    assert worst < 1e-11


def test_mujoco_plant_config_errors():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="simulation.plant"):
        adaptarm.Config.model_validate({
            "robot": {"model": "planar", "links": [{"length": 1.0, "mass": 1.0}]},
            "trajectory": {"start_deg": [0.0], "goal_deg": [10.0]},
            "controller": {"kp": [1.0], "kv": [1.0]}, "estimator": {"p0": [1.0, 0.1]},
            "simulation": {"plant": "mujoco"}})
