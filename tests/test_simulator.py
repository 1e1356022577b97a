"""adaptarm.Simulator, the config's plant for a loop of one's own: with Controller, the
simulator's record bit for bit (events and MuJoCo included); its inputs checked."""

import numpy as np
import pytest

import adaptarm


def _pair(cfg):
    ctl, sim = adaptarm.Controller(cfg), adaptarm.Simulator(cfg)
    qs, taus, periods = [], [], []
    while sim.t < cfg.simulation.duration:
        qs.append(sim.q)
        tau, period = ctl.step(sim.t, sim.q, sim.qd, sim.qdd)
        taus.append(tau)
        periods.append(period)
        sim.step(tau, period)
    return np.array(qs), np.array(taus), np.array(periods)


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
    qs, taus, periods = _pair(cfg)
    np.testing.assert_array_equal(qs, res.arrays["q"])
    np.testing.assert_array_equal(taus, res.arrays["tau"])
    np.testing.assert_array_equal(periods, res.arrays["period"])


def test_the_events_change_the_true_parameters_and_reset_restarts():
    cfg = adaptarm.load_scenario("paper-5.2-payload")
    sim = adaptarm.Simulator(cfg)
    before, (event,) = sim.pi, cfg.robot.events
    tau = np.zeros(sim.n_joints)
    while sim.t <= event.time:
        assert np.array_equal(sim.pi, before)
        sim.step(tau, 1e-2)
    sim.step(tau, 1e-2)  # the event applies as the period from t >= its time begins
    assert not np.array_equal(sim.pi, before)
    q = sim.q
    q[:] = 99.0  # a copy: the plant is not changed through it
    assert not np.array_equal(sim.q, q)
    sim.reset()
    assert sim.t == 0.0 and np.array_equal(sim.pi, before)
    assert np.array_equal(sim.q, np.deg2rad(cfg.resolved().trajectory.start_deg))
    assert np.array_equal(sim.qdd, np.zeros(sim.n_joints))


@pytest.mark.parametrize("tau,period,said", [
    ([1.0, 2.0], 1e-3, "tau: 3 finite torques"),
    ([1.0, np.nan, 0.0], 1e-3, "tau: 3 finite torques"),
    ([0.0, 0.0, 0.0], 0.0, "period: 0.0; allowed: a finite number of seconds > 0"),
    ([0.0, 0.0, 0.0], float("inf"), "period: inf"),
    ([0.0, 0.0, 0.0], "1e-3", "period: '1e-3'"),
    ([0.0, 0.0, 0.0], True, "period: True"),
])
def test_bad_steps_are_refused_and_change_nothing(tau, period, said):
    sim = adaptarm.Simulator(adaptarm.load_scenario("paper-5.2"))
    with pytest.raises(ValueError, match=said.replace("(", r"\(").replace("[", r"\[")):
        sim.step(tau, period)
    assert sim.t == 0.0
