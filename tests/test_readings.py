"""The readings of the paper that are options (docs/readings.md): each does what it says."""

import numpy as np
import pytest

import adaptarm
from adaptarm.control.computed_torque import computed_torque, outer_loop
from adaptarm.inputs import prepare
from adaptarm.plants import regressor


def _torques_from_record(cfg, res, shift):
    """tau_k rebuilt from the record with the estimate p_hat[k + shift]."""
    model, *_ = prepare(cfg)
    plant, ctrl = model.plant, model.controller
    a_unknown, kp, kv = ctrl.a_unknown, ctrl.kp, ctrl.kv
    a = res.arrays
    n = a["q"].shape[1]
    ws, y = plant.workspace(), np.zeros((n, a_unknown.shape[0]))
    out = []
    for k in range(len(a["t"]) - 1):
        acc, tau = np.zeros(n), np.zeros(n)
        outer_loop(a["qdd_ref"][k], a["q_ref"][k] - a["q"][k], a["qd_ref"][k] - a["qd"][k],
                   kp, kv, acc)
        regressor(plant, a["q"][k], a["qd"][k], a["qd"][k], acc, ws, y)
        computed_torque(y, ctrl, a["p_hat"][k + shift], np.zeros(a_unknown.shape[0]), tau)
        out.append(tau)
    return np.array(out)


@pytest.mark.parametrize("order,shift", [("updated", 1), ("previous", 0)])
def test_torque_uses_the_estimate_the_option_names(order, shift):
    cfg = adaptarm.load_scenario("paper-5.1").with_changes(
        {"simulation.duration": 0.02, "estimator.torque_estimate": order})
    res = adaptarm.simulate(cfg)
    tau = res.arrays["tau"][:-1]
    np.testing.assert_allclose(_torques_from_record(cfg, res, shift), tau, rtol=1e-10,
                               atol=1e-9)
    other = _torques_from_record(cfg, res, 1 - shift)
    assert np.abs(other - tau).max() > 1e-3  # the two readings are distinguishable here


def test_comparators_ignore_the_torque_estimate_option():
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 0.05, "controller.kind": "craig",
         "controller.adapt_gain": [100.0, 100.0, 1.0, 10.0]})
    a = adaptarm.simulate(cfg.with_changes({"estimator.torque_estimate": "updated"}))
    b = adaptarm.simulate(cfg.with_changes({"estimator.torque_estimate": "previous"}))
    np.testing.assert_array_equal(a.arrays["tau"], b.arrays["tau"])


@pytest.mark.parametrize("option", ["lam_bar", "c_bar"])
def test_lambda_mode_bounds_rhos_step_by_the_named_constant(option):
    """|rho_k - rho_{k-1}| <= g_k delta_rho = (K - x) / ||W F W^T||, attained, x per option."""
    cfg = adaptarm.load_scenario("paper-5.2-lambda").with_changes(
        {"simulation.duration": 0.05, "supervisor.lambda_g": option})
    a = adaptarm.simulate(cfg).arrays
    sup = cfg.supervisor
    x = sup.lam_bar if option == "lam_bar" else sup.c_bar
    steps = np.abs(np.diff(a["rho"]))
    bound = (sup.k_bound - x) / a["wfw_norm"][1:]
    assert np.all(steps <= bound * (1 + 1e-9))
    assert np.max(steps / bound) == pytest.approx(1.0, rel=1e-9)


def test_lambda_g_changes_nothing_in_c_mode():
    cfg = adaptarm.load_scenario("paper-5.1").with_changes({"simulation.duration": 0.05})
    a = adaptarm.simulate(cfg.with_changes({"supervisor.lambda_g": "lam_bar"})).arrays
    b = adaptarm.simulate(cfg.with_changes({"supervisor.lambda_g": "c_bar"})).arrays
    np.testing.assert_array_equal(a["rho"], b["rho"])


def test_lambda_g_needs_k_above_lam_bar():
    cfg = adaptarm.load_scenario("paper-5.2-lambda")
    with pytest.raises(ValueError, match="supervisor.k_bound"):
        cfg.with_changes({"supervisor.lambda_g": "lam_bar", "supervisor.c_bar": 0.5,
                          "supervisor.k_bound": 0.9})


def test_lambda_bound_open_keeps_lambda_below_one_minus_delta_closed_reaches_it():
    """Remark 4's domain [delta, 1 - delta): 'open' keeps lambda_{k-1} where lambda_bar_k
    reaches the top (the trace rule's c_k stays finite); 'closed' clips to 1 - delta."""
    cfg = adaptarm.load_scenario("paper-5.2-lambda").with_changes(
        {"simulation.duration": 0.3, "supervisor.trace_guard": "none"})
    hi = 1 - cfg.supervisor.delta
    assert cfg.supervisor.lambda_bound == "open"  # the default
    lam = adaptarm.simulate(cfg).arrays["lam"]
    closed = adaptarm.simulate(cfg.with_changes({"supervisor.lambda_bound": "closed"}))
    assert lam.max() < hi and np.mean(closed.arrays["lam"] == hi) > 0.1
    held = np.nonzero(closed.arrays["lam"] == hi)[0]
    k = held[0]  # where the closed clip first sits at the top, the open one kept lambda_{k-1}
    assert np.all(lam[:k] == closed.arrays["lam"][:k]) and lam[k] == lam[k - 1]
    # the verdicts count the samples where the rule has no finite c_k (claim_remark4)
    from adaptarm.experiments.verdicts import summarize

    f = summarize({"open": adaptarm.simulate(cfg), "closed": closed})
    assert f["open"]["singular"] == 0 and f["open"]["in_domain"]
    assert f["closed"]["singular"] == held.size and f["closed"]["in_domain"]


def test_readings_variants_only_where_a_reading_changes_a_run():
    from adaptarm.experiments.paper import RUNS, all_runs, configs
    from adaptarm.experiments.sensitivity import SEP, VERDICT_READINGS, verdict_runs

    ids = {s.id for s in all_runs()}
    variants = [s for s in all_runs() if SEP in s.id]
    assert len(ids) == len(all_runs()) and len(variants) == len(all_runs()) - len(RUNS)
    assert {v.id.split(SEP)[0] for v in variants} <= set(verdict_runs())
    assert {v.id.split(SEP)[1] for v in variants} == set(VERDICT_READINGS)
    assert "5.1-supervised-text@captions-horizons" in ids
    assert "5.1-supervised-captions@captions-horizons" not in ids  # its own horizons
    assert "5.1-craig-gamma-1@updated-estimate" not in ids  # the comparators' estimate
    assert "5.1-craig-gamma-1@start-zero" in ids and "5.2-lambda@closed-lambda" in ids
    assert not any(i.startswith("5.2-") and i.endswith(("@m1-9.2", "@period-5.1-0.5ms"))
                   for i in ids)
    cfgs = configs()
    for v in variants[::37]:
        rid, name = v.id.split(SEP)
        assert cfgs[v.id] == cfgs[rid].with_changes({**VERDICT_READINGS[name][0],
                                                     "name": v.id})
