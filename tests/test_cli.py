import json
import subprocess
import sys

import pytest
import xarray as xr


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "adaptarm", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


@pytest.mark.slow
def test_run_scenario_writes_outputs(tmp_path):
    out = tmp_path / "o"
    r = cli("run", "--scenario", "paper-5.2-unsupervised", "--set", "simulation.duration=0.2",
            "--out", str(out))
    assert r.returncode == 0, r.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["n_samples"] == 334
    with xr.open_dataset(out / "run.nc") as ds:
        assert ds.sizes["k"] == 334
        assert "simulation.duration" not in ds.attrs["config"]
        assert "duration = 0.2" in ds.attrs["config"]
    for f in ("angles.png", "errors.png", "torques.png", "estimates.png"):
        assert (out / f).stat().st_size > 1000


@pytest.mark.slow
def test_run_from_config_file(tmp_path):
    r = cli("config", "show", "paper-5.1-unsupervised")
    assert r.returncode == 0
    cfg = tmp_path / "c.toml"
    cfg.write_text(r.stdout.replace("duration = 1.0", "duration = 0.05"))
    r = cli("run", str(cfg), "--out", str(tmp_path / "o"), "--no-plots")
    assert r.returncode == 0, r.stderr
    assert json.loads((tmp_path / "o" / "metrics.json").read_text())["n_samples"] == 84


def test_scenarios_command():
    r = cli("scenarios")
    assert r.returncode == 0
    assert "paper-5.1-unsupervised" in r.stdout and "paper-5.2-unsupervised" in r.stdout


@pytest.mark.parametrize("args,needle", [
    (["--set", "estimator.c0=-1"], "estimator.c0"),
    (["--set", "estimator.lam=2"], "estimator.lam"),
    (["--set", "nope.x=1"], "nope"),
    (["--set", "novalue"], "KEY=VALUE"),
    (["--scenario", "paper-9.9"], "paper-9.9"),
    (["/no/such/file.toml"], "not a file"),
    (["--set", 'robot.unknown=["m1"]'], "estimator.p0"),
])
def test_bad_input_exit_2_without_traceback(tmp_path, args, needle):
    r = cli("run", *args, "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert needle in r.stderr
    assert "Traceback" not in r.stderr + r.stdout


MINIMAL_2_LINK = """[robot]
model = "planar"
[[robot.links]]
length = 0.4
mass = 2.0
[[robot.links]]
length = 0.3
mass = 1.0
"""


def test_a_minimal_two_link_arm_runs_and_learns(tmp_path):
    """Each link given by its length and mass only (the fields the reference marks
    required): uniform rods, an estimate 10 % low, a run to the end that tracks to
    centiradians and learns (the issue's arm stopped at its first sample)."""
    cfg = tmp_path / "two.toml"
    cfg.write_text(MINIMAL_2_LINK + '[simulation]\nengine = "python"\nduration = 0.7\n')
    r = cli("run", str(cfg), "--out", str(tmp_path / "o"), "--no-plots")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "warning" not in r.stderr
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert m["status"] == "ok" and m["warnings"] == []
    assert 1e-5 < m["max_abs_error"] < 0.05 and m["rms_error_after_tf"] < 0.05
    assert m["final_param_error"] < 0.1  # from 0.1 at the start


def test_the_issues_arm_is_refused_in_one_line_exit_2(tmp_path):
    cfg = tmp_path / "two.toml"
    cfg.write_text(MINIMAL_2_LINK.replace("mass = 1.0", "mass = 1.0\ncom = 0.0\ninertia = 0.0"))
    r = cli("run", str(cfg), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and not (tmp_path / "o").exists()
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "error: robot.links.1.inertia: 0 with its mass at its joint (com 0)"), r.stderr


def test_bad_toml_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[estimator\nc0 = 1")
    r = cli("run", str(p), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "TOML" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
def test_diverged_run_exit_3(tmp_path):
    r = cli("run", "--set", "controller.kp=[1e9, 1e9, 1e9]", "--set",
            "controller.kv=[1e9, 1e9, 1e9]", "--set", "simulation.substeps=1", "--out",
            str(tmp_path / "o"), "--no-plots")
    assert r.returncode == 3, r.stderr
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert m["status"].startswith("diverged")


@pytest.mark.slow
def test_laws_command(tmp_path):
    csv = tmp_path / "laws.csv"
    r = cli("laws", "--set", "simulation.duration=0.05", "--csv", str(csv))
    assert r.returncode == 0, r.stderr
    for law in ("constant", "eq14", "law1", "law2", "law3", "law4", "law5", "law6"):
        assert law in r.stdout
    assert "T_min" in r.stdout and "T_max" in r.stdout  # the headers "at T_min" may wrap
    import pandas as pd

    df = pd.read_csv(csv)
    assert len(df) == 9 and df["frac_t_max"].between(0, 1).all()
    r = cli("laws", "--set", "sampling.joint=7")
    assert r.returncode == 2 and "sampling.joint" in r.stderr


def test_run_too_large_for_the_machine_is_an_error_not_a_traceback(tmp_path):
    r = cli("run", "--scenario", "paper-5.2", "--no-plots", "--out", str(tmp_path / "o"),
            "--set", "simulation.duration=10000", "--set", "sampling.t0=1e-6",
            "--set", "sampling.t_min=1e-6")
    assert r.returncode == 2, r.stderr
    assert "error:" in r.stderr and "simulation.duration" in r.stderr
    assert "Traceback" not in r.stderr


def test_run_says_when_a_background_build_outlives_it(tmp_path, monkeypatch, capsys):
    """A run that found the compiled loop building says, at its end, that the detached
    build goes on after it (and how to build in the foreground); one that found it built
    says nothing of it."""
    import adaptarm
    from adaptarm import engine
    from adaptarm.cli import run as run_cli

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.02})
    building = engine.Plan(engine.run_loop, "python", True, False)
    monkeypatch.setattr(engine, "plan_for", lambda config: building)
    run_cli._run_into(cfg, tmp_path / "a", plots=False)
    err = capsys.readouterr().err
    assert "goes on in the background after this command" in err
    assert "ADAPTARM_BACKGROUND_COMPILE=0" in err
    built = engine.Plan(engine.compiled_loop, "compiled", False, False)
    monkeypatch.setattr(engine, "plan_for", lambda config: built)
    run_cli._run_into(cfg, tmp_path / "b", plots=False)
    assert "in the background" not in capsys.readouterr().err
