"""kill -9 of ``adaptarm tune`` at thirty random instants, then the documented resume.

A seeded schedule draws each kill's instant uniformly over an uninterrupted tune's
time, so the kills land everywhere: taking the folder, the study's journal between and
inside trials, the held-out runs, the outputs written through temporary files
(trials.parquet, best.toml, the figures), and resumes of a finished study. The kills
come in ten chains of three on a new folder each, every chain ended by the resume.
Each attempt is the README's command with a relative ``--out`` (the case where
Optuna's lock made the resume spin for ever), started as a fork of a warm process
(tests/kill_helpers.py) so that thirty kills fit in well under a minute. After every
kill the same command goes on (never refused, never hanging); after each chain the
study, trials.parquet, best.toml and summary.md equal an uninterrupted tune's, and
nothing is left: no temporary file, no lock. The same for twelve kills of ``adaptarm
compare`` (a root folder and family folders held inside it). Then two tunes on one
folder: the second is refused naming the first's pid, and the first's study is a lone
tune's.
"""

import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from kill_helpers import ForkServer, temps
from test_tune import study_records

from adaptarm.fileio import is_temp
from adaptarm.ownership import LOCK

TUNE = """
base = "paper-5.2-unsupervised"
seed = 5
trials = 16
[set]
"simulation.duration" = 2.0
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
train = 6
holdout = 2
[[scenarios.random]]
field = "robot.true_values.m1"
dist = "uniform"
low = 3.5
high = 5.5
[[objective]]
metric = "ise"
"""
#: Kill instants drawn, in chains of kills on one folder each ended by a resume.
KILLS, CHAINS = 30, 10
COMPARE = """
base = "paper-5.2-unsupervised"
seed = 2
trials = 6
[set]
"simulation.duration" = 1.0
[scenarios]
train = 3
holdout = 2
[[scenarios.random]]
field = "robot.true_values.m1"
dist = "uniform"
low = 4.0
high = 5.0
[[objective]]
metric = "ise"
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
"""
OUTPUTS = ("trials.parquet", "best.toml", "summary.md")


def _stored(out: Path) -> int:
    if not (out / "study.journal").is_file():  # (Optuna's reader would create it)
        return 0
    try:
        return len(study_records(out))
    except Exception:  # noqa: BLE001 - no study yet (killed before it was made)
        return 0


def _temp_names(out: Path) -> set[Path]:
    return set(temps(out)) if out.is_dir() else set()


def _writing(out: Path):
    """True once a new temporary file is in ``out``: a file being written (kill mid-write)."""
    before = _temp_names(out)  # a killed attempt's, which the next one removes
    return lambda: bool(_temp_names(out) - before)


def _leftovers(out: Path) -> list[str]:
    return sorted(str(p.relative_to(out)) for p in out.rglob("*") if is_temp(p.name)
                  or p.name == LOCK or p.name.startswith("study.journal.lock"))


def _kill_chain(server, tmp_path: Path, cmd: list[str], out: str, full: float, rng,
                kills: int, states: list) -> None:
    """``kills`` kills of ``adaptarm cmd --out out`` on one folder, then the resume.

    Each at a random instant of ``full`` seconds (of the last attempt's time, once an
    attempt ended before its kill), or (a quarter) the moment a new temporary file
    appears; every attempt must exit 0 or die by the kill (never be
    refused, never hang). ``states`` gets, after each kill, the trials stored and
    whether temporary files were left.
    """
    landed, window = 0, full
    for k in range(3 * kills):  # until this chain's kills landed
        log = tmp_path / f"{out}-{k}.log"
        mid_write = rng.random() < 0.25
        code, took = server.run([*cmd, "--out", out], tmp_path, log,
                                kill_after=None if mid_write else rng.uniform(0, window),
                                kill_when=_writing(tmp_path / out) if mid_write else None,
                                timeout=60)
        if code == 0:  # it ended before its kill: a resumed folder runs shorter than
            window = took  # a fresh one, so the next kill is aimed within this run's time
        assert code in (0, -signal.SIGKILL), log.read_text()
        assert "Traceback" not in log.read_text()
        if code == -signal.SIGKILL and (tmp_path / out).is_dir():
            states.append((_stored(tmp_path / out), bool(temps(tmp_path / out))))
            landed += 1
        if landed == kills:
            break
    log = tmp_path / f"{out}-resume.log"
    code, _ = server.run([*cmd, "--out", out], tmp_path, log, timeout=60)
    assert code == 0 and "It is taking longer" not in log.read_text(), log.read_text()


def _same_as(out: Path, straight: Path, trials: int = 16) -> None:
    a, b = study_records(out), study_records(straight)
    assert len(a) == trials and a == b  # numbers, parameters, values, records
    pd.testing.assert_frame_equal(pd.read_parquet(out / "trials.parquet"),
                                  pd.read_parquet(straight / "trials.parquet"))
    for name in OUTPUTS[1:]:
        assert (out / name).read_text() == (straight / name).read_text(), name
    assert _leftovers(out) == []


@pytest.mark.slow
def test_kills_at_thirty_random_instants_then_the_resume_equals_a_straight_tune(tmp_path):
    (tmp_path / "t.toml").write_text(TUNE)
    server = ForkServer()
    rng, states = random.Random(11), []
    try:
        code, full = server.run(["tune", "t.toml", "--out", "straight"], tmp_path,
                                tmp_path / "straight.log")
        assert code == 0, (tmp_path / "straight.log").read_text()
        for chain in range(CHAINS):  # a new folder, kills on kills, then the resume
            _kill_chain(server, tmp_path, ["tune", "t.toml"], f"killed-{chain}", full, rng,
                        KILLS // CHAINS, states)
            _same_as(tmp_path / f"killed-{chain}", tmp_path / "straight")
    finally:
        server.close()
    assert len(states) == KILLS, states
    # the kills landed mid-search, after it, and while files were being written
    assert any(0 < n < 16 for n, _ in states) and any(n == 16 for n, _ in states), states
    assert any(left for _, left in states), states
    assert _leftovers(tmp_path / "straight") == []


@pytest.mark.slow
def test_kills_of_compare_then_the_resume_equals_a_straight_comparison(tmp_path):
    """Twelve kills of ``adaptarm compare`` (its root and family folders nested, the
    equal-period twins), in four chains; each resumed comparison is a straight one's."""
    (tmp_path / "c.toml").write_text(COMPARE)
    server = ForkServer()
    rng, states = random.Random(5), []
    try:
        code, full = server.run(["compare", "c.toml", "--out", "straight"], tmp_path,
                                tmp_path / "straight.log")
        assert code == 0, (tmp_path / "straight.log").read_text()
        for chain in range(4):
            _kill_chain(server, tmp_path, ["compare", "c.toml"], f"killed-{chain}", full, rng,
                        3, states)
            out, straight = tmp_path / f"killed-{chain}", tmp_path / "straight"
            for name in ("compare.parquet", "holdout_per_draw.parquet"):
                pd.testing.assert_frame_equal(pd.read_parquet(out / name),
                                              pd.read_parquet(straight / name))
            assert (out / "compare.md").read_text() == (straight / "compare.md").read_text()
            for fam in ("constant-c-0", "law4"):
                _same_as(out / "families" / fam, straight / "families" / fam, trials=6)
            assert _leftovers(out) == []
    finally:
        server.close()
    assert len(states) == 12, states


@pytest.mark.slow
def test_two_tunes_on_one_folder_the_second_refused_naming_the_first(tmp_path):
    (tmp_path / "t.toml").write_text(TUNE)
    server = ForkServer()  # the second starts at once, while the first surely runs
    try:
        first = subprocess.Popen([sys.executable, "-m", "adaptarm", "tune", "t.toml", "--out",
                                  "shared"], cwd=tmp_path, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
        log = tmp_path / "shared" / "evaluations.jsonl"
        deadline = time.monotonic() + 120
        while not log.is_file() and time.monotonic() < deadline:  # it holds the folder
            time.sleep(0.01)
        code, _ = server.run(["tune", "t.toml", "--out", "shared"], tmp_path,
                             tmp_path / "second.log")
        _, err = first.communicate(timeout=300)
        lone, _ = server.run(["tune", "t.toml", "--out", "lone"], tmp_path, tmp_path / "lone.log")
    finally:
        server.close()
    assert first.returncode == 0 and lone == 0, err
    assert code == 2, (tmp_path / "second.log").read_text()
    (line,) = [ln for ln in (tmp_path / "second.log").read_text().splitlines()
               if ln.startswith("error:")]
    assert line.startswith("error: --out shared: another adaptarm command is writing into "
                           f"this folder (adaptarm tune, pid {first.pid} on host ")
    a, b = study_records(tmp_path / "shared"), study_records(tmp_path / "lone")
    assert len(a) == 16 and a == b
    assert _leftovers(tmp_path / "shared") == []
