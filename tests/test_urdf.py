"""URDF arms through Pinocchio: regressor, friction, paper arm as URDF, base parameters,
the Python engine and the step API on them, and the UR5 payload scenario."""

import numpy as np
import pinocchio as pin
import pytest

import adaptarm
from adaptarm.config import Config
from adaptarm.enums import Coulomb
from adaptarm.plants.pinocchio import PinocchioPlant, inertia_from_parameters
from adaptarm.robots import paper_arm, planar
from adaptarm.robots.identify import base_parameters
from adaptarm.robots.urdf import SHIPPED, point_mass, shipped_arm, urdf_arm

SHIPPED_NAMES = sorted(SHIPPED)


def _with_friction(arm):
    n = arm.n_joints
    return arm.with_values({**{f"v{i + 1}": 0.1 + 0.05 * i for i in range(n)},
                            **{f"k{i + 1}": 0.4 - 0.03 * i for i in range(n)}})


def _random_state(rng, n):
    return (rng.uniform(-np.pi, np.pi, n), rng.standard_normal(n), rng.standard_normal(n),
            rng.standard_normal(n))


def _setup(name, seed, mode=Coulomb.TANH):
    """A shipped arm with friction, its dynamics, a Pinocchio reference and a generator."""
    arm = _with_friction(shipped_arm(name))
    model = arm.pin_model()
    return (arm, arm.n_joints, PinocchioPlant(arm, mode, 0.02), arm.standard(), model,
            model.createData(), np.random.default_rng(seed))


def _full_m(model, data, q):
    m = pin.crba(model, data, q)
    return np.triu(m) + np.triu(m, 1).T


@pytest.mark.parametrize("name", SHIPPED_NAMES)
@pytest.mark.parametrize("mode", [Coulomb.TANH, Coulomb.SIGN])
def test_regressor_with_friction_equals_rnea_plus_friction(name, mode):
    arm, n, dyn, pi, model, data, rng = _setup(name, 7, mode)
    y = np.zeros((n, 12 * n))
    worst = 0.0
    for _ in range(300):
        q, qd, qdd, _ = _random_state(rng, n)
        dyn.regressor(q, qd, qd, qdd, None, y)
        coul = np.where(qd > 0, 1.0, -1.0) if mode == Coulomb.SIGN else np.tanh(qd / 0.02)
        ref = pin.rnea(model, data, q, qd, qdd) + pi[10 * n:11 * n] * qd + pi[11 * n:] * coul
        worst = max(worst, np.max(np.abs(y @ pi - ref)) / np.max(np.abs(ref)))
    assert worst < 1e-10


@pytest.mark.parametrize("name", SHIPPED_NAMES)
def test_slotine_li_regressor_uses_a_skew_symmetric_coriolis_matrix(name):
    """Y(q, qd, qd_r, qdd_r) pi = M qdd_r + C(q, qd) qd_r + G + F(qd), with Pinocchio's C
    (for which dM/dt - 2C is skew-symmetric; checked too, dM/dt by central differences)."""
    arm, n, dyn, pi, model, data, rng = _setup(name, 3)
    y = np.zeros((n, 12 * n))
    for _ in range(40):
        q, qd, qdd_r, qd_r = _random_state(rng, n)
        dyn.regressor(q, qd, qd_r, qdd_r, None, y)
        c = pin.computeCoriolisMatrix(model, data, q, qd)
        g = pin.computeGeneralizedGravity(model, data, q)
        fr = np.zeros(n)
        dyn.friction(pi, qd, fr)
        ref = _full_m(model, data, q) @ qdd_r + c @ qd_r + g + fr
        assert np.max(np.abs(y @ pi - ref)) <= 1e-10 * np.max(np.abs(ref))
        h = 1e-6
        mdot = (_full_m(model, data, q + h * qd) - _full_m(model, data, q - h * qd)) / (2 * h)
        skew = mdot - 2 * c
        assert np.max(np.abs(skew + skew.T)) < 1e-6 * max(1.0, np.max(np.abs(mdot)))


def test_paper_arm_as_urdf_has_the_analytic_m_v_g():
    """The shipped paper_3r.urdf against adaptarm.robots.paper (eqs. 17) to 1e-12."""
    arm = shipped_arm("paper-3r-urdf")
    model = arm.pin_model()
    data = model.createData()
    ref = paper_arm()
    lengths, pi_ref = np.array(ref.lengths), ref.standard()
    rng = np.random.default_rng(11)
    zero = np.zeros(3)
    for _ in range(500):
        q, qd, _, _ = _random_state(rng, 3)
        m_ref = planar.mass_matrix(lengths, pi_ref, q)
        g_ref = planar.inverse_dynamics(lengths, 9.81, Coulomb.TANH, 0.01, pi_ref, q,
                                        zero, zero)
        fr = pi_ref[12:15] * qd + pi_ref[15:18] * np.tanh(qd / 0.01)
        v_ref = planar.inverse_dynamics(lengths, 9.81, Coulomb.TANH, 0.01, pi_ref, q,
                                        qd, zero) - g_ref - fr
        g = pin.computeGeneralizedGravity(model, data, q)
        v = pin.nonLinearEffects(model, data, q, qd) - g
        scale = max(1.0, np.max(np.abs(m_ref)), np.max(np.abs(g_ref)), np.max(np.abs(v_ref)))
        assert np.max(np.abs(_full_m(model, data, q) - m_ref)) < 1e-12 * scale
        assert np.max(np.abs(g - g_ref)) < 1e-12 * scale
        assert np.max(np.abs(v - v_ref)) < 1e-12 * scale
    # friction from the URDF's <dynamics>, the tool point at l3, as in the paper's model
    values = arm.values()
    assert [values[f"v{i}"] for i in (1, 2, 3)] == [0.5] * 3
    assert [values[f"k{i}"] for i in (1, 2, 3)] == [0.5] * 3
    tool = np.array([p.column for p in arm.parameters if p.name == "tool_mass"][0])
    assert np.allclose(tool[20:30], list(point_mass(1.0, [0.3, 0.0, 0.0]).values()))


def test_paper_arm_urdf_closed_loop_equals_the_compiled_analytic_run():
    """Supervisor, Law 2 and estimator through Pinocchio and the Python engine against the
    compiled planar loop: the same run to rounding (unknowns with the same meaning)."""
    base = adaptarm.load_scenario("paper-5.2").with_changes(
        {"robot.unknown": ["v1", "v2"], "estimator.p0": [0.2, 0.8],
         "simulation.duration": 0.25})
    ref = adaptarm.simulate(base)
    res = adaptarm.simulate(base.with_changes({"robot.model": "paper-3r-urdf"}))
    assert res.status == ref.status == "ok"
    assert len(res.arrays["t"]) == len(ref.arrays["t"])
    assert np.array_equal(res.arrays["period"], ref.arrays["period"])
    for name in ("q", "qd", "tau", "p_hat"):
        scale = max(1.0, np.max(np.abs(ref.arrays[name])))
        assert np.max(np.abs(res.arrays[name] - ref.arrays[name])) < 1e-10 * scale, name


@pytest.mark.parametrize("name", SHIPPED_NAMES)
def test_mass_matrix_and_forward_dynamics_of_parameter_vectors(name):
    arm, n, dyn, pi, model, data, rng = _setup(name, 5)
    out_m, qdd = np.zeros((n, n)), np.zeros(n)
    for _ in range(50):
        q, qd, a, _ = _random_state(rng, n)
        dyn.mass_matrix(pi, q, None, out_m)
        assert np.max(np.abs(out_m - _full_m(model, data, q))) < 1e-12 * np.max(np.abs(out_m))
        fr = np.zeros(n)
        dyn.friction(pi, qd, fr)
        tau = pin.rnea(model, data, q, qd, a) + fr
        dyn.forward_dynamics(pi, q, qd, tau, None, qdd)
        assert np.max(np.abs(qdd - a)) < 1e-8 * max(1.0, np.max(np.abs(a)))
    # the plant follows a changed parameter vector (a payload event)
    heavier = arm.with_values(point_mass(2.0, [0.01, 0.05, 0.1])).standard()
    q, qd, a, _ = _random_state(rng, n)
    fr = np.zeros(n)
    dyn.friction(heavier, qd, fr)
    y = np.zeros((n, 12 * n))
    dyn.regressor(q, qd, qd, a, None, y)
    dyn.forward_dynamics(heavier, q, qd, y @ heavier, None, qdd)
    assert np.max(np.abs(qdd - a)) < 1e-8 * max(1.0, np.max(np.abs(a)))


def test_inertia_conversion_round_trips_and_point_mass_matches_pinocchio():
    rng = np.random.default_rng(2)
    for _ in range(20):
        body = pin.Inertia.Random()
        back = inertia_from_parameters(pin, body.toDynamicParameters())
        assert np.allclose(back.toDynamicParameters(), body.toDynamicParameters(), atol=1e-12)
        c = rng.standard_normal(3)
        ref = pin.Inertia(1.7, c, np.zeros((3, 3))).toDynamicParameters()
        assert np.allclose(list(point_mass(1.7, c).values()), ref, atol=1e-12)
    zero_mass = inertia_from_parameters(pin, np.zeros(10))
    assert zero_mass.mass == 0.0


def _unknown_all(arm):
    return [p.name for p in arm.parameters if not p.name.startswith(("payload", "tool"))]


@pytest.mark.parametrize("name, expected", [("paper-3r-urdf", 15), ("ur5", 48),
                                            ("panda", 57)])
def test_base_parameters_reproduce_the_torques(name, expected):
    """QR reduction: the rank agrees with an SVD of independent states, and the reduced
    model gives the full model's torques at fresh states."""
    arm = shipped_arm(name)
    n = arm.n_joints
    reg = PinocchioPlant(arm, Coulomb.TANH, 0.02).inverse_dynamics_regressor
    names = _unknown_all(arm)
    a_u, _, p_true = arm.split(names)
    red = base_parameters(reg, a_u, names, n_joints=n)
    assert len(red.independent) == expected
    assert red.residual < 1e-9
    rng = np.random.default_rng(99)
    w = np.vstack([reg(*_random_state(rng, n)[:3]) @ a_u for _ in range(80)])
    norms = np.linalg.norm(w, axis=0)
    live = norms > 1e-12 * norms.max()
    sv = np.linalg.svd(w[:, live] / norms[live], compute_uv=False)
    assert int(np.sum(sv > 1e-9 * sv[0])) == expected
    for _ in range(20):
        q, qd, qdd, _ = _random_state(rng, n)
        wq = reg(q, qd, qdd) @ a_u
        full = wq @ p_true
        assert np.max(np.abs(wq[:, red.independent] @ red.reduce(p_true) - full)) \
            < 1e-9 * np.max(np.abs(full))
    assert any("not identifiable" in line for line in red.describe())


def test_base_parameters_run_maps_p0_and_truth():
    """robot.base_parameters in a run: the estimator works on the base combinations,
    p0 given in named parameters; the paper arm's 9 parameters of body 3 reduce."""
    body3 = [f"{f}3" for f in ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")]
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"robot.model": "paper-3r-urdf", "robot.unknown": body3,
         "robot.base_parameters": True, "estimator.p0": [0.5] + [0.0] * 8 + [0.05],
         "simulation.duration": 0.05})
    res = adaptarm.simulate(cfg)
    assert res.status == "ok"
    # planar motion about z: m3 (with mx3, my3, Izz3) matters, the rest is invisible
    assert len(res.param_names) < len(body3)
    assert "Izz3" in "".join(res.param_names)
    assert res.arrays["p_hat"].shape[1] == len(res.param_names)


def test_refused_inputs_name_the_field():
    def refused(changes, field):
        with pytest.raises(ValueError) as exc:
            Config().with_changes(changes)
        assert field in str(exc.value), str(exc.value)

    refused({"robot.model": "urdf"}, "robot.urdf")
    refused({"robot.model": "urdf", "robot.urdf": "/nonexistent.urdf"}, "robot.urdf")
    refused({"robot.urdf": "/x.urdf"}, "robot.urdf")
    refused({"robot.tool_frame": "tool0"}, "robot.tool_frame")
    ur5 = {"robot.model": "ur5", "robot.unknown": ["tool_mass"], "estimator.p0": [0.0],
           "trajectory.start_deg": [0.0] * 6, "trajectory.goal_deg": [10.0] * 6,
           "controller.kp": [100.0] * 6, "controller.kv": [100.0] * 6}
    Config().with_changes(ur5)
    Config().with_changes({**ur5, "simulation.engine": "compiled"})  # URDF arms compile too
    refused({**ur5, "robot.tool_frame": "nowhere"}, "robot.tool_frame")
    refused({**ur5, "robot.tool_frame": "forearm_link"}, "robot.tool_frame")
    refused({**ur5, "robot.unknown": ["m9"]}, "robot.unknown")
    refused({**ur5, "robot.base_parameters": True, "estimator.f0": [1.0]},
            "estimator.f0")


def test_a_urdf_arm_without_a_payload_says_it_has_nothing_to_learn():
    """A URDF arm's default unknown, tool_mass, starts at 0, its truth without a payload:
    the run warns; with the payload scenario's pick-up it has something to learn."""
    from adaptarm.accuracy import NOTHING_TO_LEARN

    short = {"simulation.duration": 0.01}
    alone = Config.model_validate({"robot": {"model": "ur5"}}).with_changes(short)
    assert alone.resolved().estimator.p0 == [0.0]
    assert adaptarm.simulate(alone, lean=True).warnings == (NOTHING_TO_LEARN,)
    payload = adaptarm.load_scenario("ur5-payload").with_changes(short)
    assert adaptarm.simulate(payload, lean=True).warnings == ()


def test_urdf_from_a_path_with_locked_joints(tmp_path):
    from adaptarm.robots.urdf import shipped_path

    arm = urdf_arm(shipped_path("panda"), locked=SHIPPED["panda"].locked)
    assert arm.n_joints == 7
    with pytest.raises(ValueError, match="robot.locked_joints"):
        urdf_arm(shipped_path("panda"), locked=("no_such_joint",))
    with pytest.raises(ValueError, match="not 1-DoF|robot.urdf"):
        bad = tmp_path / "bad.urdf"
        bad.write_text("<robot name='x'><link name='a'/></robot>")
        urdf_arm(str(bad))


def test_step_api_on_a_urdf_arm_equals_the_simulator():
    """Controller.step (compiled: URDF arms have a compiled family) drives the tree plant by
    hand and gets the simulator's record bit for bit (UR5, lambda supervised, payload
    event)."""
    from adaptarm.inputs import prepare
    from adaptarm.plants import acceleration, integrate, integrator_state

    cfg = adaptarm.load_scenario("ur5-payload").with_changes({"simulation.duration": 0.45})
    ref = adaptarm.simulate(cfg)
    ctl = adaptarm.Controller(cfg)
    assert ctl.compiled
    model, data, _, _ = prepare(cfg)
    plant, pi, events = model.plant, data.plant.pi, model.simulation
    x = data.plant.x.copy()
    n = 6
    qdd = np.zeros(n)
    state = integrator_state(n)
    t = 0.0
    taus, periods = [], []
    for k in range(len(ref.arrays["t"])):
        assert t == ref.arrays["t"][k]
        if t >= events.event_times[0]:  # the pick-up
            pi = events.event_pis[0]
        tau, period = ctl.step(t, x[:n], x[n:], qdd)
        taus.append(tau)
        periods.append(period)
        x = integrate(plant, pi, x, tau, period, cfg.simulation.substeps, state=state,
                      integrator=cfg.simulation.integrator, rtol=cfg.simulation.rtol,
                      atol=cfg.simulation.atol, max_steps=cfg.simulation.max_steps)
        qdd = acceleration(plant, pi, x[:n], x[n:], tau)
        t = t + period
    assert np.array_equal(np.array(taus), ref.arrays["tau"])
    assert np.array_equal(np.array(periods), ref.arrays["period"])
    assert np.array_equal(ctl.p_hat, ref.final_p_hat)


@pytest.mark.slow
def test_ur5_payload_runs_from_the_cli_and_identifies_the_payload(tmp_path):
    """Scenario ur5-payload (lambda supervised): the estimate converges to the 1.5 kg
    payload picked up at t = 0.4 s; the unsupervised estimator is still short of it."""
    from typer.testing import CliRunner

    from adaptarm.cli import app
    from adaptarm.results import SimulationResult

    out = tmp_path / "ur5"
    result = CliRunner().invoke(app, ["run", "--scenario", "ur5-payload", "--out", str(out)])
    assert result.exit_code == 0, result.output
    res = SimulationResult.load(out / "run.nc")
    a = res.arrays
    # nothing to learn before the pick-up (the estimate moves by rounding only)
    assert np.max(np.abs(a["p_hat"][a["t"] < 0.4])) < 1e-12
    assert abs(res.final_p_hat[0] - 1.5) < 1e-3 * 1.5
    unsup = adaptarm.simulate(adaptarm.load_scenario("ur5-payload-unsupervised"))
    assert unsup.status == "ok"
    assert abs(unsup.final_p_hat[0] - 1.5) > 0.1  # documented: 1.03 kg after 2.5 s


def test_base_parameters_of_the_paper_arm_are_the_textbook_regrouping():
    """Planar 3R with m2, m3 and every body parameter unknown: m2 and m3 fold into the
    first moments and inertias of the links before them with l1 = l2 = 0.5 m
    (mx1 + l1 (m2 + m3), Izz1 + l1^2 (m2 + m3), mx2 + l2 m3, Izz2 + l2^2 m3)."""
    arm = shipped_arm("paper-3r-urdf")
    reg = PinocchioPlant(arm, Coulomb.TANH, 0.01).inverse_dynamics_regressor
    names = ["m1", "mx1", "my1", "Izz1", "m2", "mx2", "my2", "Izz2", "m3", "mx3", "Izz3",
             "Ixx1"]
    red = base_parameters(reg, arm.split(names)[0], names, n_joints=3)
    lines = red.describe()
    assert "mx1+ = mx1 +0.5 m2 +0.5 m3" in lines
    assert "Izz1+ = Izz1 +0.25 m2 +0.25 m3" in lines
    assert "mx2+ = mx2 +0.5 m3" in lines
    assert "Izz2+ = Izz2 +0.25 m3" in lines
    assert lines[-1] == "not identifiable (no effect on the torques): m1, Ixx1"
    assert len(red.independent) == 8


def test_cli_config_params_lists_parameters_and_base_combinations():
    from typer.testing import CliRunner

    from adaptarm.cli import app

    res = CliRunner().invoke(app, ["config", "params", "--scenario", "ur5-payload"])
    assert res.exit_code == 0, res.output
    assert "tool_mass" in res.output and "unknown" in res.output and "Izz6" in res.output
    res = CliRunner().invoke(app, [
        "config", "params", "--scenario", "paper-5.2", "--set", 'robot.model="paper-3r-urdf"',
        "--set", "robot.base_parameters=true", "--set",
        'robot.unknown=["mx1", "Izz1", "m2", "mx2", "Izz2", "m3"]',
        "--set", "estimator.p0=[2.0, 1.0, 2.0, 1.0, 0.5, 1.0]"])
    assert res.exit_code == 0, res.output
    assert "Izz1+ = Izz1 +0.25 m2 +0.25 m3" in res.output
    res = CliRunner().invoke(app, ["config", "params", "--scenario", "nope"])
    assert res.exit_code == 2
