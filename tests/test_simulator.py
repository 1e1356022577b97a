"""adaptarm.Simulator, the config's plant for a loop of one's own: with Controller, the
simulator's record bit for bit (events, and MuJoCo on the paper arm, included; a URDF
arm on MuJoCo to rounding); its inputs checked."""

import re

import numpy as np
import pytest
from step_loop import drive

import adaptarm
from adaptarm.enums import STATUS_MESSAGES, Status


@pytest.mark.parametrize("scenario,changes", [
    ("paper-5.2", {"simulation.duration": 0.4}),
    ("paper-5.2-payload", {"simulation.duration": 0.4}),      # an event at 0.25 s
    ("ur5-payload", {"simulation.duration": 0.6}),            # a URDF arm, event at 0.4 s
    ("paper-5.2", {"simulation.duration": 0.2, "simulation.plant": "mujoco"}),
    ("paper-5.2-unsupervised", {"simulation.duration": 0.2, "simulation.integrator": "rk4",
                                "simulation.initial_qd": [0.1, -0.2, 0.3]}),
])
def test_controller_and_simulator_are_the_simulator(scenario, changes):
    cfg = adaptarm.load_scenario(scenario).with_changes(changes)
    res = adaptarm.simulate(cfg)
    mine = drive(cfg)
    for name in ("q", "tau", "period", "p_hat"):
        np.testing.assert_array_equal(mine[name], res.arrays[name])


def test_the_events_change_the_true_parameters_and_reset_restarts():
    cfg = adaptarm.load_scenario("paper-5.2-payload")
    sim = adaptarm.Simulator(cfg)
    before, (event,) = sim.pi, cfg.robot.events
    tau = np.zeros(sim.n_joints)
    while sim.t < event.time:
        assert np.array_equal(sim.pi, before)
        sim.step(tau, 1e-2)
    assert not np.array_equal(sim.pi, before)  # from the event's time on
    q = sim.q
    q[:] = 99.0  # a copy: the plant is not changed through it
    assert not np.array_equal(sim.q, q)
    sim.reset()
    assert sim.t == 0.0 and np.array_equal(sim.pi, before)
    assert np.array_equal(sim.q, np.deg2rad(cfg.resolved().trajectory.start_deg))
    assert np.array_equal(sim.qdd, np.zeros(sim.n_joints))


@pytest.mark.parametrize("tau,period,said", [
    ([1.0, 2.0], 1e-3, "tau: shape (2,); allowed: (3,)"),
    (None, 1e-3, "tau: object values"),
    ([1.0, np.nan, 0.0], 1e-3, "tau: [1.0, nan, 0.0]; allowed: 3 finite torques"),
    (["1", "2", "3"], 1e-3, "tau: <U1 values; allowed: 3 finite real torques"),
    ([1 + 2j, 0, 0], 1e-3, "tau: complex128 values"),
    (np.ma.masked_array([1.0, 2.0, 3.0], [0, 1, 0]), 1e-3, "tau: masked values"),
    ([1.0, None, 2.0], 1e-3, "tau: object values"),
    ([0.0, 0.0, 0.0], 0.0, "period: 0.0; allowed: a finite number of seconds > 0"),
    ([0.0, 0.0, 0.0], float("inf"), "period: inf"),
    ([0.0, 0.0, 0.0], "1e-3", "period: '1e-3'"),
    ([0.0, 0.0, 0.0], True, "period: True"),
])
def test_bad_steps_are_refused_and_change_nothing(tau, period, said):
    sim = adaptarm.Simulator(adaptarm.load_scenario("paper-5.2"))
    with pytest.raises(ValueError, match=re.escape(said)):
        sim.step(tau, period)
    assert sim.t == 0.0


def test_a_step_to_a_state_not_finite_is_refused_and_the_plant_kept():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.integrator": "rk4"})
    sim = adaptarm.Simulator(cfg)
    q = sim.q
    with pytest.raises(RuntimeError, match="not finite after holding tau over 10 s"):
        sim.step([50.0, 0.0, 0.0], 10.0)
    assert sim.t == 0.0 and np.array_equal(sim.q, q)
    sim.step([0.0, 0.0, 0.0], 1e-3)  # and it goes on
    assert sim.status == "ok"


def test_the_status_says_where_simulate_would_stop_on_the_state():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.max_abs_qd": 0.5})
    sim = adaptarm.Simulator(cfg)
    while sim.status == "ok" and sim.t < 0.5:
        sim.step([20.0, 0.0, 0.0], 1e-3)
    assert sim.status == f"{STATUS_MESSAGES[Status.STATE_BOUND]} at t={sim.t:.6g} s"


@pytest.mark.parametrize("scenario,plant", [("paper-5.2-payload", "internal"),
                                            ("ur5-payload", "mujoco")])
def test_a_copy_or_a_pickle_goes_on_as_the_original(scenario, plant):
    import copy
    import pickle

    cfg = adaptarm.load_scenario(scenario).with_changes({"simulation.plant": plant})
    sim = adaptarm.Simulator(cfg)
    tau = np.linspace(1.0, 0.1, sim.n_joints)
    for _ in range(410):  # past the event (0.25 s, 0.4 s)
        sim.step(tau, 1e-3)
    twins = [copy.deepcopy(sim), pickle.loads(pickle.dumps(sim))]
    for s in (sim, *twins):
        for _ in range(20):
            s.step(tau, 1e-3)
    for twin in twins:
        assert twin.t == sim.t and np.array_equal(twin.q, sim.q)
        assert np.array_equal(twin.qd, sim.qd) and np.array_equal(twin.pi, sim.pi)


def test_a_urdf_arm_on_mujoco_agrees_to_rounding():
    """simulate()'s controller reads Pinocchio's regressor there (its run is
    interpreted), Controller the compiled tree kernels: the same numbers to rounding."""
    cfg = adaptarm.load_scenario("ur5-payload").with_changes(
        {"simulation.plant": "mujoco", "simulation.duration": 0.5})
    res = adaptarm.simulate(cfg)
    mine = drive(cfg)
    np.testing.assert_array_equal(mine["period"], res.arrays["period"])
    taus = mine["tau"]
    assert np.abs(taus - res.arrays["tau"]).max() <= 1e-11 * np.abs(taus).max()
    assert np.abs(mine["q"] - res.arrays["q"]).max() < 1e-12
