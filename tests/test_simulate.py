"""The sampled-data loop against independent references and the estimator's invariants."""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import adaptarm
from adaptarm.enums import Coulomb
from adaptarm.robots import planar as pl

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def base():
    return adaptarm.load_scenario("paper-5.2-unsupervised")


def _plant(cfg):
    from adaptarm.robots import get_model

    arm = get_model(cfg.robot.model, cfg.robot.links).with_values(cfg.robot.true_values)
    mode = Coulomb.SIGN if cfg.robot.coulomb == "sign" else Coulomb.TANH
    return np.array(arm.lengths), arm.gravity, mode, cfg.robot.coulomb_eps, arm.standard()


def _solve_interval(plant, x0, tau, t0, t1):
    lengths, g, mode, eps, pi = plant
    n = len(tau)

    def rhs(_t, x):
        return np.concatenate([x[n:], pl.forward_dynamics(lengths, g, mode, eps, pi, x[:n],
                                                           x[n:], tau)])

    sol = solve_ivp(rhs, (t0, t1), x0, method="DOP853", rtol=1e-12, atol=1e-13)
    assert sol.success
    return sol.y[:, -1]


@pytest.mark.parametrize("periods", [
    None, {"sampling.law": "sequence", "sampling.periods": [5e-4, 7e-4, 6e-4, 5.5e-4, 6.8e-4]},
    {"sampling.law": "law2", "sampling.c": 1e-5},
    {"sampling.law": "law4", "sampling.c": 1e-2}], ids=["constant", "changing", "law2", "law4"])
def test_zoh_matches_solve_ivp_on_every_interval(base, periods):
    """Each held interval of a 1 s run against DOP853 at rtol 1e-12: within 1e-8 rad.

    Constant periods, a fixed changing pattern, and periods chosen on-line by a law.
    """
    cfg = base if periods is None else base.with_changes(periods)
    res = adaptarm.simulate(cfg)
    a = res.arrays
    plant = _plant(cfg)
    n = a["q"].shape[1]
    if periods is not None:
        assert len(np.unique(np.round(a["period"], 12))) >= 2
    worst_q = worst_qd = 0.0
    for k in range(len(a["t"]) - 1):
        x0 = np.concatenate([a["q"][k], a["qd"][k]])
        x1 = _solve_interval(plant, x0, a["tau"][k], a["t"][k], a["t"][k + 1])
        worst_q = max(worst_q, np.max(np.abs(x1[:n] - a["q"][k + 1])))
        worst_qd = max(worst_qd, np.max(np.abs(x1[n:] - a["qd"][k + 1])))
    assert worst_q < 1e-8
    assert worst_qd < 1e-6
    np.testing.assert_allclose(np.diff(a["t"]), a["period"][:-1], rtol=0, atol=1e-15)


def _replay_error(cfg):
    """Replay a run's held torques open loop from t = 0 through solve_ivp."""
    a = adaptarm.simulate(cfg).arrays
    plant = _plant(cfg)
    n = a["q"].shape[1]
    x = np.concatenate([a["q"][0], a["qd"][0]])
    for k in range(len(a["t"]) - 1):
        x = _solve_interval(plant, x, a["tau"][k], a["t"][k], a["t"][k + 1])
    return np.max(np.abs(x[:n] - a["q"][-1]))


def test_whole_run_replay_converges_at_fourth_order(base):
    """RK4: global error of the torque replay over 1 s, ~7e-8 rad at 4 substeps, /16 per
    halving."""
    rk4 = base.with_changes({"simulation.integrator": "rk4"})
    e4 = _replay_error(rk4)
    e8 = _replay_error(rk4.with_changes({"simulation.substeps": 8}))
    assert e4 < 2e-7
    assert 12 < e4 / e8 < 24, (e4, e8)


@pytest.mark.parametrize("tol", [1e-6, 1e-9])
def test_whole_run_replay_error_follows_the_tolerance(base, tol):
    """The error-controlled plant (the default): the torque replay over 1 s within 10
    times the tolerance, and a tighter tolerance a smaller error."""
    cfg = base.with_changes({"simulation.rtol": tol, "simulation.atol": tol / 100})
    assert cfg.simulation.integrator == "auto"
    e = _replay_error(cfg)
    assert e < 10 * tol, e
    if tol < 1e-6:
        assert e < _replay_error(base) / 10


@pytest.mark.parametrize("changes", [
    {},
    {"estimator.lam": 0.999},
    {"estimator.norm": "frobenius", "estimator.c0": 1e3},
    {"sampling.law": "sequence", "sampling.periods": [5e-4, 7e-4]},
    {"supervisor.parameter": "c", "supervisor.n1": 5, "supervisor.n2": 2},
    {"supervisor.parameter": "c", "supervisor.n1": 3, "supervisor.rule": "literal"},
], ids=["paper", "forgetting", "frobenius-small-c", "changing-periods", "supervised-c",
        "supervised-c-literal"])
def test_theorem1_invariants_every_sample(base, changes):
    """F_k symmetric positive definite and V_{k+1} <= lambda_k V_k at every sample.

    Theorem 1 (i) unsupervised, and (ii) with c_k supervised inside [c_min, c_max].
    """
    cfg = base.with_changes({"simulation.record_covariance": True, **changes})
    res = adaptarm.simulate(cfg)
    a = res.arrays
    f = a["f"]
    assert np.array_equal(f, np.transpose(f, (0, 2, 1)))
    assert np.linalg.eigvalsh(f).min(axis=1).min() > 0
    err = res.p_true - a["p_hat"]
    v = np.array([e @ np.linalg.solve(fk, e) for e, fk in zip(err, f, strict=True)])
    # V_1 = V_0 (no update at k = 0); then V_{k+1} <= lam_k V_k
    lam = a["lam"]
    ratio = v[2:] / (lam[1:-1] * v[1:-1])
    assert np.all(ratio <= 1 + 1e-9), ratio.max()
    assert v[-1] < v[1]


def test_estimates_move_towards_truth():
    for name in ("paper-5.1-unsupervised", "paper-5.2-unsupervised"):
        cfg = adaptarm.load_scenario(name)
        res = adaptarm.simulate(cfg)
        p0 = np.array(cfg.estimator.p0)
        start = np.linalg.norm(p0 - res.p_true) / np.linalg.norm(res.p_true)
        assert res.metrics["final_param_error"] < 0.25 * start
        assert res.status == "ok"


ENGINE_CASES = {
    "paper-5.2": {}, "faults": {"faults.noise_q": 1e-4, "faults.noise_qd": 1e-3,
                                "faults.drop_rate": 0.05, "faults.nonfinite_rate": 0.02,
                                "faults.encoder_counts": 100000, "faults.seed": 3},
    "craig": {"controller.kind": "craig", "supervisor.parameter": "none",
              "controller.adapt_gain": [100.0, 100.0, 1.0, 10.0]},
    "slotine-li": {"controller.kind": "slotine-li", "supervisor.parameter": "none",
                   "controller.adapt_gain": [100.0, 100.0, 1.0, 10.0]},
    "filtered-quintic-law3": {"estimator.acceleration": "filtered", "trajectory.kind": "quintic",
                              "sampling.law": "law3", "sampling.schedule": "converge"},
    "gamma-sign-frobenius": {"supervisor.parameter": "gamma", "robot.coulomb": "sign",
                             "estimator.norm": "frobenius", "supervisor.prediction": "quadratic"},
}


@pytest.mark.parametrize("case", list(ENGINE_CASES), ids=list(ENGINE_CASES))
def test_interpreted_engine_equals_compiled_bit_for_bit(case):
    """The loop's code run as Python (nothing compiled) gives the compiled loop's record,
    every number the same: both use libm's functions and the same order of operations."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.3, **ENGINE_CASES[case]})
    a = adaptarm.simulate(cfg.with_changes({"simulation.engine": "compiled"}))
    b = adaptarm.simulate(cfg.with_changes({"simulation.engine": "python"}))
    assert (a.engine, b.engine) == ("compiled", "python")
    for key, arr in a.arrays.items():
        if arr is not None:
            assert np.array_equal(arr, b.arrays[key], equal_nan=True), key


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-5.1", "paper-5.2-lambda", "paper-5.2-law4"])
def test_interpreted_engine_equals_compiled_over_whole_runs(name):
    cfg = adaptarm.load_scenario(name)
    a = adaptarm.simulate(cfg.with_changes({"simulation.engine": "compiled"}))
    b = adaptarm.simulate(cfg.with_changes({"simulation.engine": "python"}))
    for key, arr in a.arrays.items():
        if arr is not None:
            assert np.array_equal(arr, b.arrays[key], equal_nan=True), key


def test_deterministic_bit_for_bit(base):
    a = adaptarm.simulate(base)
    b = adaptarm.simulate(base)
    for key, arr in a.arrays.items():
        if arr is not None:
            assert np.array_equal(arr, b.arrays[key], equal_nan=True), key


@pytest.mark.parametrize("accel", ["difference", "filtered"])
def test_acceleration_sources_run_and_adapt(base, accel):
    res = adaptarm.simulate(base.with_changes({"estimator.acceleration": accel}))
    assert res.status == "ok"
    assert res.metrics["final_param_error"] < 0.5


def test_sign_coulomb_runs(base):
    res = adaptarm.simulate(base.with_changes({"robot.coulomb": "sign"}))
    assert res.status == "ok" and np.all(np.isfinite(res.arrays["q"]))


def test_divergence_stops_with_status(base):
    """A run whose state blows up keeps its record up to the failure."""
    cfg = base.with_changes({"controller.kp": [1e9] * 3, "controller.kv": [1e9] * 3,
                             "simulation.substeps": 1})
    res = adaptarm.simulate(cfg)
    assert res.status.startswith("diverged")
    assert 0 < len(res.arrays["t"]) < 1667
    assert np.all(np.isfinite(res.arrays["q"]))


def test_matches_stored_reference():
    """Closed-loop runs against tests/data/reference_runs.json.

    Regenerate (only after an intended change of behaviour) with
    ``python tests/regenerate_references.py``.
    """
    ref = json.loads((DATA / "reference_runs.json").read_text())
    for name, stored in ref.items():
        res = adaptarm.simulate(adaptarm.load_scenario(name))
        idx = stored["samples"]
        np.testing.assert_allclose(res.arrays["q"][idx], stored["q"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(res.arrays["p_hat"][idx], stored["p_hat"], rtol=1e-9)
        for key in ("ise", "max_abs_error", "final_param_error"):
            assert res.metrics[key] == pytest.approx(stored["metrics"][key], rel=1e-9)


def test_unowned_views_share_memory_and_are_identity_in_python():
    """The loop's borrowed views (no reference counting) read and write the caller's
    arrays, keep scalars and nesting, and are the objects themselves in Python."""
    from numba import njit

    from adaptarm.borrow import keep_alive, unowned

    @njit
    def write_through(a, t):
        a2, t2 = unowned((a, t))
        a2[0] = t2[1]
        row = t2[0][1]  # a view of a view
        row[:] = 7.0
        own = np.zeros(4)
        v = unowned(own)
        v[:] = 2.0
        total = v.sum()
        keep_alive(own)
        return total

    a, b = np.zeros(3), np.zeros((2, 2))
    assert write_through(a, (b, 5.0)) == 8.0
    assert a[0] == 5.0 and np.array_equal(b, [[0.0, 0.0], [7.0, 7.0]])
    x = (a, (b, 1))
    assert unowned(x) is x and keep_alive(x) is None


def test_without_a_dead_zone_every_sample_updates_even_at_a_zero_residual():
    """estimator.dead_zone = 0 is no dead zone: F shrinks at every sample (lambda = 1, the
    supervisor off), also where the known arm's torque residual rounds to exactly zero
    (the payload scenario before its pick-up: the payload's estimate is 0, and so is its
    true value). Skipping those samples made the run hang on the last bit of the
    arithmetic."""
    cfg = adaptarm.load_scenario("paper-5.2-payload").with_changes(
        {"simulation.duration": 0.24, "supervisor.parameter": "none", "estimator.lam": 1.0})
    a = adaptarm.simulate(cfg).arrays
    assert np.any(a["p_hat"][1:, 0] == a["p_hat"][:-1, 0])  # E_tau exactly 0 somewhere
    assert np.all(np.diff(a["trace_f"][1:]) < 0)  # k = 0: no update (no torque before)


def test_the_alias_extension_keeps_one_registered_before_it():
    """Numba keeps one alias-analysis extension a statement kind, process-wide: the
    package's runs another library's registered before it, also after a reload of the
    package's module (which must not chain the extension to itself)."""
    import subprocess
    import sys

    code = ("import numba.core.ir as ir, numba.core.ir_utils as u\n"
            "seen = []\n"
            "u.alias_analysis_extensions[ir.Assign] = lambda *a: seen.append(a[0])\n"
            "import importlib, adaptarm.borrow as b\n"
            "for _ in range(2):\n"
            "    u.alias_analysis_extensions[ir.Assign](None, (), None, None, {}, set())\n"
            "    importlib.reload(b)\n"
            "print(len(seen), u.alias_analysis_extensions[ir.Assign] is b._tuple_field_aliases)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300)
    assert r.stdout.split() == ["2", "True"], r.stderr
