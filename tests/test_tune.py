"""adaptarm tune and compare: end to end, resume after kill -9, held-out isolation,
bad files, a planted optimum."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import adaptarm
from adaptarm.cli import app
from adaptarm.tune import run_tune
from adaptarm.tune.evaluate import draw_values
from adaptarm.tune.load import load_tune

TINY = textwrap.dedent("""
    base = "paper-5.2-unsupervised"
    seed = 3
    trials = TRIALS
    [set]
    "simulation.duration" = DURATION
    [[search]]
    field = "estimator.c0"
    low = 1.0
    high = 1e8
    log = true
    [[search]]
    field = "sampling.t0"
    type = "choice"
    choices = [0.0005, 0.0006]
    [scenarios]
    train = TRAIN
    holdout = HOLDOUT
    [[scenarios.random]]
    field = "robot.true_values.m1"
    dist = "uniform"
    low = 3.5
    high = 5.5
    [[scenarios.random]]
    field = "faults.seed"
    dist = "integers"
    low = 0
    high = 1000
    [[objective]]
    metric = "ise"
    aggregate = "mean"
""")


def tiny(tmp_path, trials=4, duration=0.05, train=3, holdout=2, name="t.toml", top=""):
    p = tmp_path / name
    p.write_text(top + TINY.replace("TRIALS", str(trials)).replace("DURATION", str(duration))
                 .replace("TRAIN", str(train)).replace("HOLDOUT", str(holdout)))
    return p


def study_records(out):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    st = optuna.load_study(study_name="adaptarm-tune", storage=JournalStorage(
        JournalFileBackend(str(out / "study.journal"))))
    return [(t.number, t.state.name, t.params, t.values, t.user_attrs) for t in st.trials]


def test_tiny_tune_end_to_end(tmp_path):
    out = tmp_path / "o"
    r = CliRunner().invoke(app, ["tune", str(tiny(tmp_path)), "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "best trial" in r.output and "held-out" in r.output
    for f in ("best.toml", "trials.parquet", "holdout.parquet", "history.png",
              "importances.png", "summary.md", "study.journal", "evaluations.jsonl"):
        assert (out / f).is_file(), f
    df = pd.read_parquet(out / "trials.parquet")
    assert list(df["trial"]) == [0, 1, 2, 3]
    for col in ("param:estimator.c0", "param:sampling.t0", "train:mean(ise)",
                "holdout:mean(ise)", "status"):
        assert col in df
    assert (df["status"] == "ok").all() and np.isfinite(df["train:mean(ise)"]).all()
    best = df.loc[df["train:mean(ise)"].idxmin()]
    assert np.isfinite(best["holdout:mean(ise)"])  # the best trial was scored held-out
    # best.toml is a full config adaptarm runs, with the best trial's values
    cfg = adaptarm.Config.from_toml((out / "best.toml").read_text())
    assert cfg.estimator.c0 == pytest.approx(best["param:estimator.c0"], rel=1e-12)
    assert cfg.simulation.duration == 0.05 and cfg.robot.true_values == {}
    # its training score is the mean ISE of the training draws, recomputed here
    spec, _, base = load_tune(tiny(tmp_path))
    runs = [adaptarm.simulate(cfg.with_changes(draw_values(spec, "train", i)), lean=True)
            for i in range(3)]
    assert np.mean([x.metrics["ise"] for x in runs]) == pytest.approx(
        best["train:mean(ise)"], rel=1e-12)
    # rerunning the finished tune computes nothing and gives the same table
    r2 = CliRunner().invoke(app, ["tune", str(tiny(tmp_path)), "--out", str(out)])
    assert r2.exit_code == 0 and "0 trials computed now" in r2.output
    pd.testing.assert_frame_equal(df, pd.read_parquet(out / "trials.parquet"))


@pytest.mark.slow
def test_resume_after_kill_9_gives_the_same_study(tmp_path):
    spec_file = tiny(tmp_path, trials=14, duration=0.5, train=8, holdout=1)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "adaptarm", "tune", str(spec_file), "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    log = out / "evaluations.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline:
        if log.is_file() and len(log.read_text().splitlines()) >= 4:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    stored = len(study_records(out))
    assert 0 < stored < 14, stored  # killed mid-search
    with open(out / "study.journal", "ab") as f:  # and as if cut in the middle of a write
        f.write(b'{"op_code": 4, "worker_id": "x", "study_id": 0, "datetime_st')
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"{14 - stored} trials computed now" in r.stdout
    ref = tmp_path / "straight"
    run_tune(spec_file, ref)
    a, b = study_records(out), study_records(ref)
    assert len(a) == 14 and a == b  # same numbers, parameters, values and records
    pd.testing.assert_frame_equal(pd.read_parquet(out / "trials.parquet"),
                                  pd.read_parquet(ref / "trials.parquet"))
    # a larger budget extends the same study: its first 14 trials are these
    run_tune(spec_file, ref, trials=17)
    assert study_records(ref)[:14] == a


def test_holdout_draws_never_run_during_the_search(tmp_path, monkeypatch):
    spec_file = tiny(tmp_path, trials=5, train=3, holdout=4, top='holdout_trials = "all"\n')
    spec, _, _ = load_tune(spec_file)
    train = {draw_values(spec, "train", i)["robot.true_values.m1"] for i in range(3)}
    held = {draw_values(spec, "holdout", i)["robot.true_values.m1"] for i in range(4)}
    assert not train & held
    calls = []
    real = adaptarm.simulate_batch

    def spy(configs, **kw):
        calls.append([c.robot.true_values["m1"] for c in configs])
        return real(configs, **kw)

    monkeypatch.setattr(adaptarm, "simulate_batch", spy)
    out = tmp_path / "o"
    run_tune(spec_file, out)
    # the search made one batch call a trial, on the training plants only ...
    assert len(calls) == 5 + 1
    for c in calls[:5]:
        assert set(c) == train
    # ... and the held-out plants ran once, after it, for every trial
    assert set(calls[5]) == held and len(calls[5]) == 5 * 4
    entries = [json.loads(x) for x in (out / "evaluations.jsonl").read_text().splitlines()]
    phases = [e["phase"] for e in entries]
    assert phases == ["search"] * 5 + ["holdout"] * 5
    assert all(e["set"] == "train" and e["draws"] == [0, 1, 2] for e in entries[:5])
    assert all(e["set"] == "holdout" and e["draws"] == [0, 1, 2, 3] for e in entries[5:])
    assert all(r[4]["draw_set"] == "train" for r in study_records(out))
    # the held-out set cannot steer the search: more held-out draws, same study
    run_tune(tiny(tmp_path, trials=5, train=3, holdout=7, name="t7.toml",
                  top='holdout_trials = "all"\n'), tmp_path / "o7")
    strip = [(n, s, p, v) for n, s, p, v, _ in study_records(out)]
    assert strip == [(n, s, p, v) for n, s, p, v, _ in study_records(tmp_path / "o7")]


def test_planted_optimum_is_found(tmp_path):
    # Computed torque with fixed parameters does not adapt, so its final parameter
    # error is ||p0 - P|| / ||P||: a cone over two config values whose minimum is
    # planted at the plant's true m1 = 7.3 and m23 = 2.1.
    p = tmp_path / "planted.toml"
    p.write_text(textwrap.dedent("""
        base = "paper-5.2-unsupervised"
        seed = 0
        trials = 40
        [set]
        "controller.kind" = "computed-torque"
        "simulation.duration" = 0.01
        "robot.true_values.m1" = 7.3
        "robot.true_values.m23" = 2.1
        "estimator.p0" = [5.0, 5.0, 0.1, 0.5]
        [[search]]
        field = "estimator.p0.0"
        low = 0.0
        high = 10.0
        [[search]]
        field = "estimator.p0.1"
        low = 0.0
        high = 8.0
        [scenarios]
        train = 1
        [[objective]]
        metric = "final_param_error"
    """))
    res = run_tune(p, tmp_path / "o")
    best = res["best"]
    assert best.params["estimator.p0.0"] == pytest.approx(7.3, abs=0.3)
    assert best.params["estimator.p0.1"] == pytest.approx(2.1, abs=0.3)
    truth = np.array([7.3, 2.1, 0.1, 0.5])
    guess = np.array([best.params["estimator.p0.0"], best.params["estimator.p0.1"], 0.1, 0.5])
    assert best.values[0] == pytest.approx(np.linalg.norm(guess - truth)
                                           / np.linalg.norm(truth), rel=1e-9)


BAD = [  # (before the tables, appended, what the error must name)
    ("trails = 3\n", "", "trails"),
    ("", '[[search]]\nfield = "estimator.c00"\nlow = 1.0\nhigh = 2.0\n', "search[2].field"),
    ("", '[[search]]\nfield = "estimator.lam"\nlow = 1.0\nhigh = 0.5\n', "search[2]"),
    ("", '[[objective]]\nmetric = "isee"\n', "objective[1].metric"),
    ("", '[[objective]]\nmetric = "iae"\naggregate = "quantile"\n', "objective[1]"),
    ('sampler = "cmaes"\n', '[[objective]]\nmetric = "iae"\n', "sampler"),
    ("", '[[scenarios.random]]\nfield = "robot.true_values.m9"\ndist = "uniform"\n'
     'low = 1.0\nhigh = 2.0\n', "scenarios.random[2].field"),
    ("", "this is = not toml =\n", "not valid TOML"),
    ('holdout_trials = 0\n', "", "holdout_trials"),
]


@pytest.mark.parametrize("top,tail,needle", BAD)
def test_bad_tune_files_exit_2_naming_the_field(tmp_path, top, tail, needle):
    text = top + TINY.replace("TRIALS", "2").replace("DURATION", "0.05").replace(
        "TRAIN", "2").replace("HOLDOUT", "1") + tail
    p = tmp_path / "bad.toml"
    p.write_text(text)
    r = CliRunner().invoke(app, ["tune", str(p), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2, r.output
    assert needle in r.output and "Traceback" not in r.output
    assert not (tmp_path / "o").exists()  # nothing created for a refused file


@pytest.mark.slow
def test_cli_refuses_a_foreign_output_folder_and_prints_literally(tmp_path):
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "keep.txt").write_text("mine")
    p = tiny(tmp_path)
    r = subprocess.run([sys.executable, "-m", "adaptarm", "tune", str(p), "--out",
                        str(tmp_path / "o")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "holds files that are not a tune's (keep.txt)" in r.stderr
    assert "Traceback" not in r.stderr and (tmp_path / "o" / "keep.txt").read_text() == "mine"
    bad = tmp_path / "markup.toml"
    bad.write_text(TINY.replace("TRIALS", "2").replace("DURATION", "0.05").replace(
        "TRAIN", "2").replace("HOLDOUT", "1").replace(
        'metric = "ise"', 'metric = "[bold]x\\u001b[31m"'))
    r = subprocess.run([sys.executable, "-m", "adaptarm", "tune", str(bad), "--out",
                        str(tmp_path / "n")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "[bold]x" in r.stderr and "\x1b[31m" not in r.stderr


COMPARE = textwrap.dedent("""
    base = "paper-5.2-unsupervised"
    seed = 1
    trials = 3
    [set]
    "simulation.duration" = 0.1
    [scenarios]
    train = 2
    holdout = 3
    [[scenarios.random]]
    field = "robot.true_values.m1"
    dist = "uniform"
    low = 4.0
    high = 5.0
    [[objective]]
    metric = "ise"
    [[family]]
    name = "floor"
    set = { "controller.kind" = "computed-torque", "controller.fixed" = "true" }
    [[family]]
    name = "constant c_0"
    [[family.search]]
    field = "estimator.c0"
    low = 1.0
    high = 1e7
    log = true
    [[family]]
    name = "law4"
    base = "paper-5.2"
    set = { "sampling.law" = "law4" }
    [[family.search]]
    field = "sampling.c"
    low = 1e-6
    high = 1.0
    log = true
""")


def test_compare_end_to_end(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(COMPARE)
    out = tmp_path / "o"
    r = CliRunner().invoke(app, ["compare", str(p), "--out", str(out)])
    assert r.exit_code == 0, r.output
    table = pd.read_parquet(out / "compare.parquet")
    assert list(table["family"]) == ["floor", "constant c_0", "law4"]
    assert list(table["trials"]) == [1, 3, 3]
    for f in ("compare.md", "holdout_ise.png", "equal_period.png",
              "families/law4/best.toml", "families/constant-c-0/trials.parquet"):
        assert (out / f).is_file(), f
    per = pd.read_parquet(out / "holdout_per_draw.parquet")
    law = per[(per["family"] == "law4") & (per["kind"] == "tuned")].set_index("draw")
    for kind in ("twin: T_0 first, then constant", "twin: constant from t = 0"):
        twin = per[(per["family"] == "law4") & (per["kind"] == kind)].set_index("draw")
        assert len(law) == len(twin) == 3
        # both twins take the law's number of samples: the same computation
        assert (law["n_samples"] == twin["n_samples"]).all()
        np.testing.assert_allclose(law["mean_period"], twin["mean_period"], rtol=1e-12)
    assert table.loc[2, "twin:mean(first_period)"] == 6e-4  # the law's T_0
    assert table.loc[2, "law/mean-twin:median"] > 0
    assert table.loc[2, "law/twin:median"] > 0 and np.isnan(table.loc[0, "law/twin:median"])
    # the floor (true parameters) tracks better than the untuned adaptive families
    assert table.loc[0, "holdout:mean(ise)"] < table.loc[1, "holdout:mean(ise)"]
    bad = tmp_path / "bad.toml"
    bad.write_text(COMPARE.replace('field = "sampling.c"', 'field = "sampling.cc"'))
    r = CliRunner().invoke(app, ["compare", str(bad), "--out", str(tmp_path / "b")])
    assert r.exit_code == 2 and "family[2] (law4): search[0].field" in r.output


@pytest.mark.slow
def test_trials_in_parallel_on_dask_give_the_same_study(tmp_path):
    p = tiny(tmp_path, trials=5, duration=0.05, train=2, holdout=1, top="batch = 3\n")
    r = subprocess.run([sys.executable, "-m", "adaptarm", "tune", str(p), "--out",
                        str(tmp_path / "dask"), "--dask-local", "2"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    run_tune(p, tmp_path / "local")
    a, b = study_records(tmp_path / "dask"), study_records(tmp_path / "local")
    assert len(a) == 5 and a == b


def _records(storage_url_or_obj):
    import optuna

    st = optuna.load_study(study_name="adaptarm-tune", storage=storage_url_or_obj)
    return [(t.number, t.params, t.values) for t in st.trials]


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # cmaes on a one-dimensional space
@pytest.mark.parametrize("sampler", ["cmaes", "nsga2"])
def test_samplers_resume_to_the_same_study_and_sqlite_matches_journal(tmp_path, sampler):
    top = f'sampler = "{sampler}"\nstartup_trials = 2\npopulation = 3\n'
    p = tiny(tmp_path, trials=8, train=2, holdout=1, top=top)
    run_tune(p, tmp_path / "steps", trials=5)
    run_tune(p, tmp_path / "steps", trials=8)  # a resumed, extended study ...
    run_tune(p, tmp_path / "straight")          # ... equals one run straight through
    a, b = study_records(tmp_path / "steps"), study_records(tmp_path / "straight")
    assert len(a) == 8 and a == b
    q = tiny(tmp_path, trials=8, train=2, holdout=1, name="sq.toml",
             top=top + 'storage = "sqlite"\n')
    run_tune(q, tmp_path / "sqlite")
    assert _records(f"sqlite:///{tmp_path / 'sqlite' / 'study.db'}") == [
        (n, par, v) for n, _, par, v, _ in a]
