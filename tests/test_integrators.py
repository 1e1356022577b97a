"""The plant's integrators: their tableaux, stability, orders, and what a run says of them."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import adaptarm
from adaptarm import plants
from adaptarm.inputs import prepare
from adaptarm.plants import integrators, steppers
from adaptarm.plants.rk4 import RK4_STABILITY

#: The paper's arm made stiff: tanh(qd / 1e-6) Coulomb friction (k / eps = 5e5 N m s),
#: held at rest (its start), so that h lambda of a 0.15 ms step is far beyond any explicit
#: method's limit.
STIFF = {"robot.coulomb_eps": 1e-6, "trajectory.goal_deg": [0.0, 30.0, 20.0],
         "simulation.duration": 0.06}


@pytest.fixture(scope="module")
def stiff():
    return adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(STIFF)


def test_dormand_prince_is_scipys():
    from scipy.integrate._ivp.rk import RK45

    np.testing.assert_array_equal(steppers.DP_C[:6], RK45.C)
    np.testing.assert_allclose(steppers.DP_A[:6, :5], RK45.A, rtol=1e-15, atol=0)
    np.testing.assert_allclose(steppers.DP_A[6, :6], RK45.B, rtol=1e-15, atol=0)
    np.testing.assert_allclose(steppers.DP_E, -RK45.E, rtol=1e-15, atol=0)


def _ros():
    return (steppers._ALPHA, steppers._GAMMA, steppers._B, steppers._B_HAT,
            steppers.ROS_GAMMA)


def test_ros34pw2_order_conditions_and_embedded_order():
    """Hairer & Wanner's conditions for a Rosenbrock method of order 3 (exact Jacobian),
    and order 2 for the embedded solution."""
    alpha, gamma, b, b_hat, g = _ros()
    beta = alpha + gamma - np.diag(np.diag(gamma))  # beta_ij = alpha_ij + gamma_ij, j < i
    a_i, b_i = alpha.sum(1), beta.sum(1)
    for w in (b, b_hat):
        assert w.sum() == pytest.approx(1.0, abs=1e-14)
        assert w @ b_i == pytest.approx(0.5 - g, abs=1e-14)
    assert b @ a_i**2 == pytest.approx(1 / 3, abs=1e-14)
    assert b @ beta @ b_i == pytest.approx(1 / 6 - g + g * g, abs=1e-14)
    assert b_hat @ a_i**2 != pytest.approx(1 / 3, abs=1e-3)  # order 2 only: an estimate


def _stability(z):
    alpha, gamma, b, _, _ = _ros()
    k = np.linalg.solve(np.eye(4) - z * (alpha + gamma), z * np.ones(4))
    return 1.0 + b @ k


def test_ros34pw2_is_l_stable():
    assert abs(_stability(-1e9)) < 1e-6
    for y in np.geomspace(1e-3, 1e4, 200):
        for x in (0.0, -1e-3, -1.0, -10.0):
            assert abs(_stability(complex(x, y))) <= 1.0 + 1e-12


def test_rk4_stability_limit():
    z = -RK4_STABILITY
    assert abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24) == pytest.approx(1.0, abs=1e-12)


def _fixed_steps(kind, plant, pi, x0, tau, period, steps, jacobian="start"):
    """``steps`` equal steps of a stepper over ``period`` (no error control).

    ``jacobian``: "start" (one, at x0, for every step), "wrong" (zero: W = I / (h gamma),
    as far from the truth as a W-method may be) or "each" (a new one every step).
    """
    n = tau.shape[0]
    ode, x = integrators.ode_workspace(n), x0.copy()
    ws = plant.workspace()
    keep = np.zeros((plants.stage_rows(n), n))[plants.STAGE_ROWS:]
    for i in range(steps):
        ode.k_q[0] = x[n:]
        plant.forward_dynamics(pi, x[:n], x[n:], tau, ws, ode.k_v[0])
        if kind == "dopri5":
            steppers.dopri5_step(plant, pi, x, tau, period / steps, ws, keep, ode, n, 1e-6, 1e-8)
        else:
            if jacobian == "each" or i == 0:
                steppers.jacobian(plant, pi, x, tau, ws, ode, n)
            if jacobian == "wrong":
                ode.a_q[:] = ode.a_v[:] = 0.0
            steppers.rosenbrock_step(plant, pi, x, tau, period / steps, ws, ode, n, 1e-6, 1e-8)
        x = ode.y_new.copy()
    return x


@pytest.mark.parametrize("kind,order,jacobian", [
    ("dopri5", 5, None), ("rosenbrock", 3, "each"), ("rosenbrock", 3, "start"),
    ("rosenbrock", 3, "wrong")])
def test_steppers_converge_at_their_order(kind, order, jacobian):
    """Global error over 20 ms of the paper's arm, 8 and 16 equal steps: ratio 2^order.
    The Rosenbrock-W method keeps its order with one Jacobian for every step, and with
    none at all (W = I / (h gamma)): a W-method's order does not rest on its Jacobian."""
    model, data, _, _ = prepare(adaptarm.load_scenario("paper-5.2-unsupervised"))
    plant, pi = model.plant, data.plant.pi
    x0 = np.array([0.1, 0.5, 0.3, 2.0, -1.0, 0.5])
    tau = np.array([30.0, 5.0, 0.5])
    t = 0.02

    def rhs(_t, x):
        return np.concatenate([x[3:], plants.acceleration(plant, pi, x[:3], x[3:], tau)])

    ref = solve_ivp(rhs, (0, t), x0, method="DOP853", rtol=1e-13, atol=1e-14).y[:, -1]
    e1 = np.abs(_fixed_steps(kind, plant, pi, x0, tau, t, 8, jacobian) - ref).max()
    e2 = np.abs(_fixed_steps(kind, plant, pi, x0, tau, t, 16, jacobian) - ref).max()
    assert 2**order / 1.6 < e1 / e2 < 2**order * 1.6, (e1, e2)


def _interval_errors(res, cfg):
    """Largest difference over the record's intervals from DOP853 at rtol 1e-10."""
    model, data, _, _ = prepare(cfg)
    plant, pi = model.plant, data.plant.pi
    n = res.q.shape[1]
    wq = wv = 0.0
    for k in range(len(res.t) - 1):
        def rhs(_t, x, tau=res.tau[k]):
            return np.concatenate([x[n:], plants.acceleration(plant, pi, x[:n], x[n:], tau)])
        x0 = np.concatenate([res.q[k], res.qd[k]])
        ref = solve_ivp(rhs, (0, res.period[k]), x0, method="DOP853", rtol=1e-10,
                        atol=1e-12).y[:, -1]
        wq = max(wq, np.abs(ref[:n] - res.q[k + 1]).max())
        wv = max(wv, np.abs(ref[n:] - res.qd[k + 1]).max())
    return wq, wv


def test_auto_is_right_on_a_stiff_plant_where_rk4_says_it_is_not(stiff):
    """The stiff arm: 'auto' goes implicit, stays within the tolerance and agrees with an
    independent replay on every interval; RK4 at its default step is told unstable."""
    res = adaptarm.simulate(stiff)
    m = res.metrics
    assert res.status == "ok" and res.warnings == ()
    assert m["plant_implicit_fraction"] > 0.1
    assert m["plant_error_max"] <= 1.0
    assert m["plant_stiffness_max"] > 10 * integrators.DOPRI5_STABILITY
    wq, wv = _interval_errors(res, stiff)
    assert wq < 1e-6 and wv < 1e-5, (wq, wv)
    rk4 = adaptarm.simulate(stiff.with_changes({"simulation.integrator": "rk4"}))
    assert rk4.status == "inaccurate: the plant's RK4 step is unstable"
    assert any("RK4 step is unstable" in w for w in rk4.warnings)
    assert rk4.metrics["plant_stiffness_max"] > RK4_STABILITY


def test_dopri5_alone_is_right_on_the_stiff_plant_at_more_work(stiff):
    auto = adaptarm.simulate(stiff).metrics
    alone = adaptarm.simulate(stiff.with_changes({"simulation.integrator": "dopri5"}))
    assert alone.status == "ok"
    assert alone.metrics["plant_implicit_fraction"] == 0.0
    assert alone.metrics["plant_evals_per_sample"] > 2 * auto["plant_evals_per_sample"]
    wq, wv = _interval_errors(alone, stiff)
    assert wq < 1e-6 and wv < 1e-5, (wq, wv)


def test_rosenbrock_alone_is_right_and_cheap_on_the_stiff_plant(stiff):
    """The implicit method alone: a Jacobian kept from the stuck start must not hold its
    steps small once the arm moves (it is formed again after 2n steps of an interval)."""
    res = adaptarm.simulate(stiff.with_changes({"simulation.integrator": "rosenbrock"}))
    assert res.status == "ok"
    assert res.metrics["plant_implicit_fraction"] == 1.0
    assert res.metrics["plant_evals_per_sample"] < 20
    assert res.plant_steps.max() < 60
    wq, wv = _interval_errors(res, stiff)
    assert wq < 1e-6 and wv < 1e-5, (wq, wv)


def test_auto_goes_implicit_where_its_steps_sit_at_the_stability_limit(stiff):
    """A short period (40 us): each interval's explicit steps hover at the stability
    limit, few above 3.25 an interval; the counts carried across intervals find it, and
    'auto' costs less than Dormand-Prince alone."""
    cfg = stiff.with_changes({"sampling.t0": 4e-5, "simulation.duration": 0.01})
    auto = adaptarm.simulate(cfg).metrics
    alone = adaptarm.simulate(cfg.with_changes({"simulation.integrator": "dopri5"})).metrics
    assert auto["plant_implicit_fraction"] > 0.0
    assert auto["plant_evals_per_sample"] < alone["plant_evals_per_sample"]


def test_a_step_that_overflows_is_rejected_not_taken():
    """Rates so large that the Coriolis terms overflow: the step's estimate is inf (so it
    is retried smaller), never a NaN dropped by max()."""
    model, data, _, _ = prepare(adaptarm.load_scenario("paper-5.2-unsupervised"))
    plant, pi, n = model.plant, data.plant.pi, 3
    x = np.array([0.1, 0.2, 0.3, 1e160, -1e160, 1e160])
    tau = np.zeros(3)
    ode, ws = integrators.ode_workspace(n), plant.workspace()
    keep = np.zeros((plants.stage_rows(n), n))[plants.STAGE_ROWS:]
    with np.errstate(all="ignore"):  # the interpreted kernels, as the loop runs them
        ode.k_q[0] = x[n:]
        plant.forward_dynamics(pi, x[:n], x[n:], tau, ws, ode.k_v[0])
        err, _ = steppers.dopri5_step(plant, pi, x, tau, 1e-3, ws, keep, ode, n, 1e-6, 1e-8)
        assert err == np.inf
        steppers.jacobian(plant, pi, x, tau, ws, ode, n)
        err, _ = steppers.rosenbrock_step(plant, pi, x, tau, 1e-3, ws, ode, n, 1e-6, 1e-8)
        assert err == np.inf
    assert steppers.worse(0.5, np.nan) != steppers.worse(0.5, np.nan)  # NaN kept
    assert steppers.worse(0.5, 0.2) == 0.5 and steppers.worse(0.2, 0.5) == 0.5


def test_a_tolerance_the_steps_cannot_meet_stops_the_run(stiff):
    res = adaptarm.simulate(stiff.with_changes({"simulation.integrator": "dopri5",
                                                "simulation.max_steps": 3}))
    assert res.status.startswith("stopped: the plant's integrator could not meet")
    assert len(res.t) < 10
    assert res.plant_error[-1] == np.inf


@pytest.mark.parametrize("integrator", ["auto", "dopri5", "rosenbrock", "rk4"])
def test_compiled_and_interpreted_integrators_agree_bit_for_bit(stiff, integrator):
    cfg = stiff.with_changes({"simulation.integrator": integrator,
                              "simulation.duration": 0.012})
    compiled = adaptarm.simulate(cfg.with_changes({"simulation.engine": "compiled"}))
    python = adaptarm.simulate(cfg.with_changes({"simulation.engine": "python"}))
    for name in ("q", "qd", "tau", "plant_steps", "plant_evals", "plant_error"):
        np.testing.assert_array_equal(getattr(compiled, name), getattr(python, name))


def test_a_run_is_the_same_however_it_is_cut_into_loop_calls(stiff):
    """The integrator's state (step, mode, Jacobian) lives in the run's data: a run in
    one call of the loop equals simulate()'s twenty."""
    from adaptarm.loop import compiled_loop

    cfg = stiff.with_changes({"simulation.duration": 0.03})
    ref = adaptarm.simulate(cfg)
    model, data, record, _ = prepare(cfg)
    compiled_loop(model, data, record, 1.0)
    k = data.controller.clock.k[0]
    np.testing.assert_array_equal(record.q[:k], ref.q)
    np.testing.assert_array_equal(record.scalars["plant_steps"][:k], ref.plant_steps)


def test_lean_and_full_plant_metrics_agree(stiff):
    full = adaptarm.simulate(stiff).metrics
    lean = adaptarm.simulate(stiff, lean=True).metrics
    for key in ("plant_steps_per_sample", "plant_evals_per_sample", "plant_implicit_fraction",
                "plant_error_max", "plant_stiffness_max"):
        assert lean[key] == full[key], key


def test_integrate_reproduces_the_simulators_plant(stiff):
    """plants.integrate with the run's settings and one state carried along: the
    simulator's plant, stiff intervals (implicit steps) and a change of the plant's
    parameters (an event: both form a new Jacobian) included."""
    cfg = stiff.with_changes({"robot.events": [{"time": 0.03, "true_values": {"k3": 0.8}}],
                              "simulation.integrator": "rosenbrock"})
    res = adaptarm.simulate(cfg)
    assert res.plant_implicit[res.t >= 0.03].sum() > 0
    model, data, _, _ = prepare(cfg)
    state = plants.integrator_state(3)
    sim = cfg.simulation
    x = np.concatenate([res.q[0], res.qd[0]])
    for k in range(len(res.t) - 1):
        pi = model.simulation.event_pis[0] if res.t[k] >= 0.03 else data.plant.pi
        x = plants.integrate(model.plant, pi, x, res.tau[k], res.period[k],
                             sim.substeps, integrator=sim.integrator, rtol=sim.rtol,
                             atol=sim.atol, max_steps=sim.max_steps, state=state)
        np.testing.assert_array_equal(x, np.concatenate([res.q[k + 1], res.qd[k + 1]]))
    with pytest.raises(RuntimeError, match="could not meet"):
        plants.integrate(model.plant, data.plant.pi, x, res.tau[-1], 6e-4, 4,
                         integrator="dopri5", max_steps=1)
