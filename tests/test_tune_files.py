"""Tune and compare files validated as sweep files are, every message naming its field;
an --out holding things of the wrong shape refused in one line (caches recomputed); a
constraint on a NaN metric undefined, not violated; compare's twins keyed to the best."""

import json
import sys
import tomllib
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from adaptarm.cli import app
from adaptarm.metrics import TIMING

TUNE = """base = "paper-5.2-unsupervised"
seed = 3
trials = 2
[set]
"simulation.duration" = 0.02
[[search]]
field = "estimator.c0"
low = 1.0
high = 1e8
log = true
[scenarios]
train = 2
holdout = 1
[[objective]]
metric = "ise"
"""


def invoke(*args):
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    assert "Traceback" not in r.output
    return r


def errors(r) -> list[str]:
    return [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]


def tune_file(tmp_path, text=TUNE, name="t.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


# ------------------------------------------------------------------ validated as sweeps are

SEARCH = 'field = "estimator.c0"\nlow = 1.0\nhigh = 1e8\nlog = true\n'
RANDOM = '[[scenarios.random]]\nfield = "robot.true_values.m1"\n'


@pytest.mark.parametrize("old,new,line", [
    (SEARCH, 'field = "estimator.c0"\nlow = -1e308\nhigh = 1e308\n',
     "search[0]: estimator.c0: low/high: a 'float' dimension: high - low = 1e+308 - -1e+308 "
     "overflows; allowed: a finite interval (high - low below 1.8e308)"),
    (SEARCH, 'field = "supervisor.n1"\ntype = "int"\nlow = 0\nhigh = 1e300\n',
     "search[0]: supervisor.n1: low/high: a 'int' dimension: bounds beyond +-2^53; allowed: "
     "integers within +-9007199254740992"),
    ("[[objective]]\n", f'{RANDOM}dist = "uniform"\nlow = -1e308\nhigh = 1e308\n[[objective]]\n',
     "scenarios.random[0]: robot.true_values.m1: uniform: high - low = 1e+308 - -1e+308 "
     "overflows; allowed: a finite interval (high - low below 1.8e308)"),
    ("[[objective]]\n", f'{RANDOM}dist = "normal"\nmean = 4\nstd = 1\nlow = 5\nhigh = 3\n'
                        '[[objective]]\n',
     "scenarios.random[0]: robot.true_values.m1: normal clip low > high (got low = 5.0, "
     "high = 3.0); allowed: low <= high"),
    ("[[objective]]\n", '[[scenarios.random]]\nfield = "faults.seed"\ndist = "integers"\n'
                        'low = 0\nhigh = 1e19\n[[objective]]\n',
     "scenarios.random[0]: faults.seed: integers: bounds beyond +-2^53; allowed: integers "
     "within +-9007199254740992"),
])
def test_ranges_and_draws_are_refused_as_a_sweep_refuses_them(tmp_path, old, new, line):
    r = invoke("tune", tune_file(tmp_path, TUNE.replace(old, new)), "--out", tmp_path / "o")
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: {line}"]
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("new,line", [
    ('field = "estimator.lam"\nlow = 0.5\nhigh = 3.0\n',
     "search[0].high: 3.0: estimator.lam: Input should be less than or equal to 1"),
    ('field = "sampling.error_unit"\ntype = "choice"\nchoices = ["rad", "furlong"]\n',
     "search[0].choices[1]: 'furlong': sampling.error_unit: Input should be 'rad' or 'deg'"),
    ('field = "supervisor.n1"\ntype = "int"\nlow = -3\nhigh = 4\n',
     "search[0].low: -3: supervisor.n1: Input should be greater than or equal to 0"),
])
def test_search_values_the_field_itself_refuses_are_refused_before_any_trial(tmp_path, new,
                                                                             line):
    """(Were trials run and all found infeasible, exit 0, no best.toml.) A value refused
    only beside the other fields (a cross-field check) still makes an infeasible trial."""
    r = invoke("tune", tune_file(tmp_path, TUNE.replace(SEARCH, new)), "--out", tmp_path / "o")
    assert r.exit_code == 2, r.output
    assert errors(r) == [f"error: {line}"]
    assert not (tmp_path / "o").exists()


def test_a_sweep_and_a_tune_share_the_rules(tmp_path):
    from adaptarm.sweep.spec import RandomAxis
    from adaptarm.tune.spec import DrawAxis

    for bad in ({"dist": "uniform", "low": -1e308, "high": 1e308},
                {"dist": "normal", "mean": 0.0, "std": 1.0, "low": 1.0, "high": 0.0},
                {"dist": "loguniform", "low": 0.0, "high": 1.0}):
        messages = []
        for model in (RandomAxis, DrawAxis):
            with pytest.raises(ValueError) as exc:
                model(field="robot.true_values.m1", **bad)
            messages.append(str(exc.value).split("robot.true_values.m1: ", 1)[1])
        assert messages[0].split("\n")[0] == messages[1].split("\n")[0]


def test_one_random_axis_for_sweeps_and_tunes():
    """The sweep's random axis is the tune's drawn field: the same class, every dist."""
    import numpy as np

    from adaptarm.sweep.spec import RandomAxis, SweepSpec, run_values
    from adaptarm.tune.spec import DrawAxis

    assert DrawAxis is RandomAxis
    ints = RandomAxis(field="supervisor.n1", dist="integers", low=0, high=5)
    assert ints.check_points() == [("low", 0), ("high", 5), ("a draw", 4)]
    rng = np.random.default_rng(3)
    assert {ints.draw(rng) for _ in range(200)} == set(range(6))
    pick = RandomAxis(field="supervisor.rule", dist="choice",
                      values=["literal", "direction-memory"])
    assert [v for _, v in pick.check_points()] == ["literal", "direction-memory"]
    with pytest.raises(ValueError, match="values: only with dist 'choice'"):
        RandomAxis(field="estimator.c0", dist="uniform", low=1.0, high=2.0, values=[1])
    spec = SweepSpec(base="paper-5.2", random=[ints, pick], draws=4)
    runs = [run_values(spec, i) for i in range(4)]
    assert all(v["supervisor.rule"] in ("literal", "direction-memory")
               and 0 <= v["supervisor.n1"] <= 5 for v in runs)
    assert runs == [run_values(spec, i) for i in range(4)]  # deterministic


@pytest.mark.parametrize("config,why", [
    ("nope.toml", "is not a file (no such path)"),
    ("dir", "is a folder; allowed: a TOML file"),
    ("latin.toml", "not UTF-8 text (byte 0xe9 at offset 11); allowed: a UTF-8 TOML file"),
    ("bad.toml", "not valid TOML: "),
    ("refused.toml", "estimator.lam: "),
])
def test_a_base_config_file_that_cannot_be_read_is_named(tmp_path, config, why):
    """Was ``config: 2``, ``config: 21``, ``config: utf-8``: nothing named. The sweep's,
    the tune's and the compare's base configs are read by one loader: the same line,
    behind the file's own prefix."""
    (tmp_path / "dir").mkdir()
    (tmp_path / "latin.toml").write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    (tmp_path / "bad.toml").write_text("this = is = not toml\n")
    (tmp_path / "refused.toml").write_text('name = "x"\n[estimator]\nlam = 7.0\n')
    text = TUNE.replace('base = "paper-5.2-unsupervised"', f'config = "{config}"')
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'config = "{config}"\n[[grid]]\nfield = "supervisor.n1"\n'
                     'values = [1, 2]\n')
    bodies = set()
    for cmd, path, prefix in (
            ("tune", tune_file(tmp_path, text), ""),
            ("compare", tune_file(tmp_path, text.replace(
                "[[search]]", '[[family]]\nname = "f"\n[[family.search]]'), "c.toml"),
             "family[0] (f): "),
            ("sweep", sweep, f"SWEEP {sweep}: ")):
        r = invoke(cmd, path, "--out", tmp_path / "o", *(["--dry-run"] if cmd == "sweep" else []))
        assert r.exit_code == 2, r.output
        (line,) = errors(r)
        shown = f"config = {tmp_path / config}: {why}"
        assert line.startswith(f"error: {prefix}"), line
        assert line.removeprefix(f"error: {prefix}").startswith(shown), line
        bodies.add(line.removeprefix(f"error: {prefix}"))
    assert len(bodies) == 1, bodies


def test_a_tune_file_that_is_not_utf8_is_named(tmp_path):
    path = tmp_path / "t.toml"
    path.write_bytes(b"seed = 1\n\xff")
    r = invoke("tune", path)
    assert errors(r) == [f"error: TUNE {path}: not UTF-8 text (byte 0xff at offset 9); "
                         "allowed: a UTF-8 TOML file"]
    r = invoke("compare", path)
    assert errors(r) == [f"error: COMPARE {path}: not UTF-8 text (byte 0xff at offset 9); "
                         "allowed: a UTF-8 TOML file"]


# ------------------------------------------------------------------ --out of the wrong shape

@pytest.mark.parametrize("content,why", [
    (b"[1, 2]", "holds a JSON list, not an object"),
    (b'{"hash": 3}', "holds no hash"),
    (b"{not json", "is not JSON ("),
    (b"\xff\xfe", "is not JSON ("),
])
@pytest.mark.parametrize("cmd", ["tune", "compare"])
def test_an_out_record_of_the_wrong_shape_is_one_line(tmp_path, content, why, cmd):
    out = tmp_path / "o"
    out.mkdir()
    record = out / ("tune.json" if cmd == "tune" else "compare.json")
    record.write_bytes(content)
    text = TUNE if cmd == "tune" else TUNE.replace("[[search]]", '[[family]]\nname = "f"\n'
                                                   "[[family.search]]")
    r = invoke(cmd, tune_file(tmp_path, text), "--out", out)
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    kind = "tune" if cmd == "tune" else "comparison"
    assert line.startswith(f"error: --out {out}: {record} {why}")
    assert line.endswith(f"it is not a {kind}'s record of this program (written atomically, "
                         "it is never half written): use another folder, or delete this one")
    assert record.read_bytes() == content


def test_a_study_file_optuna_cannot_read_is_one_line_and_a_bad_cache_is_recomputed(tmp_path):
    spec, out = tune_file(tmp_path), tmp_path / "o"
    assert invoke("tune", spec, "--out", out).exit_code == 0
    held = pd.read_parquet(out / "holdout.parquet").drop(columns=list(TIMING))
    for garbage in (b"PAR1", pd.DataFrame({"x": [1]})):
        if isinstance(garbage, bytes):
            (out / "holdout.parquet").write_bytes(garbage)
        else:
            garbage.to_parquet(out / "holdout.parquet")
        r = invoke("tune", spec, "--out", out)
        assert r.exit_code == 0, r.output  # a cache: computed again
        pd.testing.assert_frame_equal(pd.read_parquet(out / "holdout.parquet").drop(
            columns=list(TIMING)), held)
    journal = (out / "study.journal").read_bytes()
    (out / "study.journal").write_bytes(b"garbage\n" + journal)
    r = invoke("tune", spec, "--out", out)
    assert r.exit_code == 2, r.output
    (line,) = errors(r)
    assert line.startswith(f"error: --out {out}: {out / 'study.journal'} is not a study "
                           "Optuna can read (JSONDecodeError: ")
    assert line.endswith("use another folder, or delete that file to start the study over")


# ------------------------------------------------------------------ NaN constraints

def test_a_constraint_on_a_nan_metric_is_undefined_not_violated(tmp_path):
    """rms_error_after_tf is NaN on a run shorter than t_f: the constraint cannot hold."""
    text = TUNE + '[[constraint]]\nmetric = "rms_error_after_tf"\nmax = 1.0\n'
    out = tmp_path / "o"
    r = invoke("tune", tune_file(tmp_path, text), "--out", out)
    assert r.exit_code == 0, r.output
    df = pd.read_parquet(out / "trials.parquet")
    assert not df["feasible"].any()
    assert set(df["status"]) == {"infeasible: max(rms_error_after_tf) <= 1 undefined "
                                 "(rms_error_after_tf is NaN on 2 of 2 draws that ran ok)"}
    assert "no feasible trial among 2" in r.stdout


def test_score_tells_undefined_from_violated():
    from adaptarm.tune.evaluate import score
    from adaptarm.tune.spec import TuneSpec

    spec = TuneSpec.model_validate({"base": "paper-5.2", "objective": [{"metric": "ise"}],
                                    "constraint": [{"metric": "iae", "max": 1.0},
                                                   {"metric": "ise", "max": 1.0}]})
    rows = [{"status": "ok", "ise": 2.0, "iae": float("nan")}, {"status": "ok", "ise": 0.5,
                                                                 "iae": 0.5}]
    res = score(spec, rows)
    assert res["undefined"] == ["iae is NaN on 1 of 2 draws that ran ok", None]
    assert res["violations"][1:] == [1e300, 1.0] and not res["feasible"]
    res = score(spec, [{"status": "diverged"}])
    assert res["undefined"] == ["no draw ran ok", "no draw ran ok"]


# ------------------------------------------------------------------ compare's twins

COMPARE = """base = "paper-5.2"
seed = 4
trials = 2
startup_trials = 2
[set]
"simulation.duration" = 0.05
"sampling.law" = "law4"
[scenarios]
train = 1
holdout = 2
[[scenarios.random]]
field = "robot.true_values.m1"
dist = "uniform"
low = 4.0
high = 5.0
[[objective]]
metric = "ise"
[[family]]
name = "law4"
[[family.search]]
field = "sampling.c"
low = 1e-6
high = 1.0
log = true
"""


def test_compare_twins_follow_the_best_trial_when_the_budget_grows(tmp_path):
    spec, out = tune_file(tmp_path, COMPARE, "c.toml"), tmp_path / "o"
    twins = out / "families" / "law4" / "twins.parquet"
    assert invoke("compare", spec, "--out", out, "--trials", "2").exit_code == 0
    first = json.loads(pd.read_parquet(out / "compare.parquet")["best_trial"].to_json())["0"]
    assert set(pd.read_parquet(twins)["trial"]) == {first}
    assert invoke("compare", spec, "--out", out, "--trials", "6").exit_code == 0
    table = pd.read_parquet(out / "compare.parquet")
    best = int(table.loc[0, "best_trial"])
    assert best != first  # the seed is chosen so that the best moves
    assert set(pd.read_parquet(twins)["trial"]) == {best}
    assert invoke("compare", spec, "--out", tmp_path / "straight", "--trials", "6"
                  ).exit_code == 0
    straight = pd.read_parquet(tmp_path / "straight" / "compare.parquet")
    assert table.loc[0, "law/twin:median"] == straight.loc[0, "law/twin:median"]


def test_a_long_tune_says_its_work_before_it_starts(monkeypatch):
    """(A tune of 10,000 s evaluations said nothing for minutes.) The runs are counted
    from the file, the samples bounded by the base, the time from one timed run here."""
    import adaptarm
    from adaptarm.tune import work as w
    from adaptarm.tune.load import parse_tune

    spec, base = parse_tune(tomllib.loads(TUNE.replace('"simulation.duration" = 0.02',
                                                       '"simulation.duration" = 1000.0')),
                            Path("."))
    # 2 trials x 2 training draws + 2 scored trials (holdout_trials 5, of 2) x 1 held out
    assert w.runs_of(spec) == 2 * 2 + 2 * 1
    timed = []
    real, loop = adaptarm.simulate, sys.modules["adaptarm.simulate"]
    monkeypatch.setattr(loop, "simulate",
                        lambda cfg, **k: timed.append(cfg.simulation.duration) or real(cfg, **k))
    found = w.work(spec, base)
    period = base.sampling.shortest()
    assert found["samples"] == pytest.approx(1000.0 / period)
    assert all(d <= w.TIMED_SAMPLES * period * 1.0001 for d in timed), timed
    assert found["seconds"] > 0
    assert w.said(found).startswith(f"6 runs of up to {1000.0 / period:.3g} samples each; "
                                    "estimated ")
