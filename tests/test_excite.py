"""``adaptarm excite``: a feasible excitation that conditions W better than random ones,
written as a fragment that ``adaptarm run --with`` takes."""

from __future__ import annotations

import json
import tomllib

import numpy as np
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app
from adaptarm.config import Config
from adaptarm.excite import design
from adaptarm.references import sample_reference


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    return r.exit_code, r.output


def test_the_design_is_feasible_and_better_conditioned_than_its_random_draws():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({
        "robot.limits.velocity_deg_s": 300.0, "robot.limits.acceleration_deg_s2": 2000.0,
        "robot.limits.position_deg": [[-90, 90], [-120, 120], [-120, 120]]})
    exc = design(cfg, harmonics=3, candidates=8, starts=1, max_iterations=15)
    assert exc.condition <= exc.random_conditions.min() * (1 + 1e-12)
    q, qd, qdd = sample_reference(exc.reference(), np.linspace(0, 5, 5001))
    assert np.all(np.abs(np.rad2deg(qd)) <= 300) and np.all(np.abs(np.rad2deg(qdd)) <= 2000)
    assert np.all(np.abs(np.rad2deg(q[:, 0])) <= 90)
    merged = Config.model_validate({**cfg.model_dump(), **tomllib.loads(exc.fragment())})
    merged.checked()  # the run's own limit check passes
    again = design(cfg, harmonics=3, candidates=8, starts=1, max_iterations=15)
    assert again.fragment() == exc.fragment()  # deterministic for a seed


def test_excite_writes_a_fragment_that_run_takes(tmp_path):
    code, out = invoke("excite", "--scenario", "paper-5.2", "--harmonics", "2",
                       "--points", "40", "--out", tmp_path / "exc")
    assert code == 0, out
    assert "designed excitation" in out and "no rate limit" in out
    summary = json.loads((tmp_path / "exc" / "excitation.json").read_text())
    assert summary["condition"] < summary["random_condition_median"]
    assert (tmp_path / "exc" / "excitation.png").stat().st_size > 10_000
    code, out = invoke("run", "--scenario", "paper-5.2", "--with",
                       tmp_path / "exc" / "excitation.toml", "--set",
                       "simulation.duration=0.3", "--no-plots", "--out", tmp_path / "run")
    assert code == 0, out
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["regressor_condition"] > 0
    code, out = invoke("run", "--with", tmp_path / "nope.toml", "--out", tmp_path / "r2")
    assert code != 0 and "nope.toml" in out and len(out.strip().splitlines()) == 1, out
    (tmp_path / "bad.toml").write_text("[trajectroy]\nkind = 'cubic'\n")
    code, out = invoke("run", "--with", tmp_path / "bad.toml", "--out", tmp_path / "r3")
    assert code != 0 and "'trajectroy' is not a config section" in out, out
    assert not (tmp_path / "r2").exists() and not (tmp_path / "r3").exists()
