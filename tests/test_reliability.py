"""Bad input, sensor faults, limits and divergence: the controller fails loudly and safely."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app, load_config
from adaptarm.config import Config

# ---------------------------------------------------------------- configuration fuzz


def _fields(model, prefix=""):
    from pydantic import BaseModel

    out = []
    for name, f in model.model_fields.items():
        ann = f.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            out += _fields(ann, f"{prefix}{name}.")
        else:
            out.append(f"{prefix}{name}")
    return out


FIELDS = _fields(Config)
PLAUSIBLE = st.one_of(
    st.floats(1e-4, 1e4).map(repr), st.integers(0, 10).map(str),
    st.lists(st.floats(0.01, 200.0), min_size=3, max_size=4).map(str),
    st.sampled_from(['"law2"', '"law4"', '"quadratic"', '"literal"', '"gamma"', '"norm"',
                     '"difference"', '"frobenius"', '"shrink"', '"slotine-li"', '"quintic"']))
TOML_VALUES = st.one_of(
    PLAUSIBLE, PLAUSIBLE, PLAUSIBLE,
    st.integers(-10**6, 10**6).map(str),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.sampled_from(["nan", "inf", "-inf", "0", "-0.0", "1e308", "-1", "1e-320", "true",
                     "false", '"x"', '"law9"', '"constant"', '"lambda"', '"c"', '"sign"',
                     '"craig"', "[]", "[1, 2]", "[1.0, 2.0, 3.0]", "[1, 2, 3, 4]",
                     '["m1", "m23"]', '["m1", "nope"]', "[[1, 0], [0, 1]]",
                     "[[1, 2, 3, 4]]", "{a = 1}", "[1, [2]]", "1979-05-27", '""']),
    st.text(max_size=8).map(lambda s: s if "\n" not in s else "x"),
)
KEYS = st.one_of(st.sampled_from(FIELDS), st.sampled_from(FIELDS), st.sampled_from(FIELDS),
                 st.sampled_from(["nope", "robot.nope", "a.b.c", "estimator", ".c0",
                                  "robot..x"]))


def _check_outcome(sets):
    """The CLI's validation path: a Config, or ValueError lines that name a field."""
    try:
        cfg = load_config(None, "paper-5.2", sets)
    except ValueError as exc:
        lines = exc.args[0]
        assert isinstance(lines, list) and lines
        for line in lines:
            assert isinstance(line, str) and line
            assert any(key.split("=")[0].strip() in line for key in sets) or \
                any(f in line for f in FIELDS) or "--set" in line or "KEY=VALUE" in line, line
        return None
    return cfg


@pytest.mark.slow
@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(keys=st.lists(KEYS, min_size=1, max_size=3), values=st.lists(TOML_VALUES, min_size=3,
                                                                    max_size=3))
def test_fuzz_validation_path(keys, values):
    """2,000 random --set combinations: each validates and runs, or is refused naming the
    field (by the validation, or by simulate() before any work: a full record over
    simulation.max_record_bytes); nothing else ever escapes."""
    sets = [f"{k}={v}" for k, v in zip(keys, values, strict=False)]
    cfg = _check_outcome(sets)
    if cfg is not None:
        short = cfg.with_changes({"simulation.duration": min(cfg.simulation.duration, 0.003)})
        try:
            res = adaptarm.simulate(short)
        except ValueError as exc:
            assert str(exc).startswith("simulation.duration: ") and \
                "simulation.max_record_bytes" in str(exc), exc
            return
        assert isinstance(res.status, str)


@pytest.mark.slow  # its cost is the examples drawn: 3 s to 107 s (a long simulation.duration)
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(keys=st.lists(KEYS, min_size=1, max_size=2), values=st.lists(TOML_VALUES, min_size=2,
                                                                    max_size=2))
def test_fuzz_through_the_cli(tmp_path, keys, values):
    args = ["run", "--scenario", "paper-5.2", "--no-plots", "--out", str(tmp_path / "o"),
            "--set", "simulation.duration=0.003"]
    for k, v in zip(keys, values, strict=False):
        args += ["--set", f"{k}={v}"]
    r = CliRunner().invoke(app, args)
    assert r.exit_code in (0, 2, 3), (args, r.output, r.exception)
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    if r.exit_code == 2:
        assert "error:" in r.output


# ---------------------------------------------------------------- sensor faults


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("accel", ["ideal", "difference"])
def test_nan_readings_and_drops_on_paper_52(seed, accel):
    """1 % NaN/Inf readings and 5 % dropped samples: the run completes, no NaN reaches
    the plant, and the peak error stays below 0.1 deg (0.054 deg without faults)."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"faults.nonfinite_rate": 0.01, "faults.drop_rate": 0.05, "faults.seed": seed,
         "estimator.acceleration": accel})
    res = adaptarm.simulate(cfg)
    a = res.arrays
    assert res.status == "ok"
    assert np.all(np.isfinite(a["tau"])) and np.all(np.isfinite(a["p_hat"]))
    assert np.all(np.isfinite(a["q"])) and np.all(np.isfinite(a["qd"]))
    fault = a["fault"]
    assert 0.03 < np.mean(fault == 1) < 0.07
    assert 0.004 < np.mean(fault == 2) < 0.016
    held = np.nonzero(fault > 0)[0]
    held = held[held > 0]
    np.testing.assert_array_equal(a["tau"][held], a["tau"][held - 1])  # torque held
    assert np.rad2deg(np.abs(a["q_ref"] - a["q"]).max()) < 0.1


def test_noise_and_quantization_are_applied_and_seeded():
    base = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"faults.noise_q": 1e-4, "faults.encoder_counts": 4096, "simulation.duration": 0.2})
    a = adaptarm.simulate(base)
    b = adaptarm.simulate(base)
    c = adaptarm.simulate(base.with_changes({"faults.seed": 1}))
    clean = adaptarm.simulate(base.with_changes({"faults.noise_q": 0.0,
                                                 "faults.encoder_counts": None}))
    for key in ("q", "tau", "p_hat"):
        assert np.array_equal(a.arrays[key], b.arrays[key])
    assert not np.array_equal(a.arrays["tau"], c.arrays["tau"])
    assert not np.array_equal(a.arrays["tau"], clean.arrays["tau"])


def test_faults_identical_in_both_engines():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"faults.nonfinite_rate": 0.05, "faults.drop_rate": 0.05, "faults.noise_qd": 1e-4,
         "simulation.duration": 0.05})
    a = adaptarm.simulate(cfg)
    b = adaptarm.simulate(cfg.with_changes({"simulation.engine": "python"}))
    np.testing.assert_array_equal(a.arrays["fault"], b.arrays["fault"])
    np.testing.assert_allclose(a.arrays["tau"], b.arrays["tau"], rtol=1e-12, atol=1e-12)


def test_projection_keeps_estimates_bounded_where_the_plain_estimator_drifts():
    """qd noise through a finite-difference acceleration: the plain estimator drifts until
    M_hat is indefinite; projected, the run completes inside its bounds."""
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.duration": 5.0, "estimator.acceleration": "difference",
         "faults.noise_qd": 1e-3, "faults.noise_q": 1e-5, "faults.seed": 1})
    plain = adaptarm.simulate(cfg)
    assert plain.status.startswith("diverged: M_hat(q)"), plain.status
    assert plain.arrays["p_hat"][:, 2].min() < 1e-3  # Izz_hat drifted to zero
    lo, hi = [3.0, 2.0, 0.05, 0.1], [6.0, 5.0, 0.2, 1.0]
    proj = adaptarm.simulate(cfg.with_changes({"estimator.p_min": lo, "estimator.p_max": hi}))
    assert proj.status == "ok"
    p = proj.arrays["p_hat"]
    assert np.all(p >= lo) and np.all(p <= hi)


# ---------------------------------------------------------------- limits and divergence


def test_torque_saturation_and_the_estimator_sees_the_applied_torque():
    """Saturated torque at every sample, and with it Theorem 1's V bound still holds,
    which it would not if the estimator were told the unsaturated torque."""
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"controller.tau_max": [30.0, 20.0, 2.0], "simulation.record_covariance": True,
         "simulation.duration": 0.5})
    res = adaptarm.simulate(cfg)
    a = res.arrays
    assert np.all(np.abs(a["tau"]) <= np.array([30.0, 20.0, 2.0]) + 1e-12)
    assert np.mean(np.abs(a["tau"][:, 0]) >= 30.0 - 1e-12) > 0.01  # the limit did act
    err = res.p_true - a["p_hat"]
    v = np.array([e @ np.linalg.solve(fk, e) for e, fk in zip(err, a["f"], strict=True)])
    assert np.all(v[2:] <= v[1:-1] * (1 + 1e-9))


def test_state_bound_stops_the_run_with_its_reason(tmp_path):
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.max_abs_qd": 0.5})
    res = adaptarm.simulate(cfg)
    assert res.status.startswith("diverged: |q| or |qd| beyond")
    assert "at t=" in res.status
    n = len(res.arrays["t"])
    assert 0 < n < 1667 and np.all(np.isfinite(res.arrays["q"]))
    res.save(tmp_path, plots=False)  # the partial record is readable
    back = adaptarm.SimulationResult.load(tmp_path / "run.nc")
    assert len(back.arrays["t"]) == n and back.status == res.status
    assert json.loads((tmp_path / "metrics.json").read_text())["status"] == res.status


def test_fault_config_errors():
    from pydantic import ValidationError

    for changes, field in (({"faults": {"drop_rate": 1.0}}, "faults.drop_rate"),
                           ({"faults": {"encoder_counts": 0}}, "faults.encoder_counts"),
                           ({"controller": {"tau_max": -1.0}}, "controller.tau_max"),
                           ({"estimator": {"p_min": [0.0]}}, "estimator.p_min"),
                           ({"estimator": {"dead_zone": -1}}, "estimator.dead_zone")):
        with pytest.raises(ValidationError, match=field.split(".")[1]):
            Config.model_validate(changes)
