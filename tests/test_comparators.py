"""The comparators of spec section 10 pass their own sanity checks."""

import numpy as np
import pytest

import adaptarm
from adaptarm.experiments.paper import COMPARATOR_GAINS


@pytest.fixture(scope="module")
def base():
    return adaptarm.load_scenario("paper-5.1-unsupervised")


def test_computed_torque_with_true_parameters_tracks_to_sampling_error(base):
    """With the true parameters the only error left is the ZOH's, first order in T."""
    cfg = base.with_changes({"controller.kind": "computed-torque", "controller.fixed": "true"})
    e6 = adaptarm.simulate(cfg).metrics["max_abs_error"]
    e3 = adaptarm.simulate(cfg.with_changes({"sampling.t0": 3e-4})).metrics["max_abs_error"]
    unsup = adaptarm.simulate(base).metrics["max_abs_error"]
    assert e6 < 1e-3 * 2 and e6 < unsup / 50  # 1.9e-4 rad against 1.4e-2 unsupervised
    assert 1.8 < e6 / e3 < 2.2  # halving T halves it: the held torque's lag, not a bias


def test_fixed_initial_estimates_do_not_adapt(base):
    res = adaptarm.simulate(base.with_changes({"controller.kind": "computed-torque"}))
    assert np.all(res.arrays["p_hat"] == np.array(base.estimator.p0))


@pytest.mark.parametrize("kind", ["craig", "slotine-li"])
@pytest.mark.parametrize("scenario", ["paper-5.1-unsupervised", "paper-5.2-unsupervised"])
def test_adaptive_comparators_converge(kind, scenario):
    cfg = adaptarm.load_scenario(scenario).with_changes(
        {"controller.kind": kind, **COMPARATOR_GAINS[kind], "simulation.duration": 2.0})
    res = adaptarm.simulate(cfg)
    assert res.status == "ok"
    p0 = np.array(cfg.estimator.p0)
    start = np.linalg.norm(p0 - res.p_true) / np.linalg.norm(res.p_true)
    assert res.metrics["final_param_error"] < 0.35 * start
    e = np.abs(res.arrays["q_ref"] - res.arrays["q"]).max(axis=1)
    t = res.arrays["t"]
    assert e[t > 1.8].max() < 0.5 * e[t < 0.5].max()  # the tracking error dies out


def test_craig_keeps_mass_matrix_positive_definite():
    """Huge gains would drive Izz_hat negative; the update is refused instead."""
    from adaptarm.robots import paper_arm
    from adaptarm.robots import planar as pl

    cfg = adaptarm.load_scenario("paper-5.1-unsupervised").with_changes(
        {"controller.kind": "craig", "controller.adapt_gain": [1.0, 1.0, 1e4, 1.0],
         "simulation.duration": 0.3})
    res = adaptarm.simulate(cfg)
    arm = paper_arm()
    a_u, pi_k, _ = arm.split(["m1", "m23", "Izz", "v1"])
    for q, p in zip(res.arrays["q"], res.arrays["p_hat"], strict=True):
        m = pl.mass_matrix(np.array(arm.lengths), a_u @ p + pi_k, q)
        assert np.linalg.eigvalsh(m).min() > 0
    refused = np.all(np.diff(res.arrays["p_hat"], axis=0) == 0, axis=1)[1:]
    assert refused.sum() > 100  # the guard did act (412 of 428 updates refused)


def test_comparator_config_errors():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match="controller.psi"):
        adaptarm.Config.model_validate({"controller": {"kind": "craig", "psi": 200.0}})
    with pytest.raises(ValidationError, match="supervisor.parameter"):
        adaptarm.Config.model_validate({"controller": {"kind": "slotine-li"},
                                        "supervisor": {"parameter": "c", "n1": 2}})
    with pytest.raises(ValidationError, match="controller.adapt_gain"):
        adaptarm.Config.model_validate({"controller": {"adapt_gain": [1.0, 2.0]}})
