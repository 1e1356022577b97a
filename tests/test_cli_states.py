"""State-machine CLI fuzzing: commands, kills, resumes, concurrent writers, full disks.

Hypothesis draws a sequence of steps on two folders, ``A`` and ``B`` (relative
``--out``, as in the README), each step one of:

- a command (``run``, ``sweep`` or ``tune``, small ones) started as a real process (a
  fork of a warm one: tests/kill_helpers.py), left to finish or killed with SIGKILL at
  a drawn instant of its uninterrupted time;
- the same command while another writer holds the folder (its lock taken by this test
  process): refused, naming this process's pid;
- the same command in this process with the disk full from a drawn write on
  (``os.fsync`` and the NetCDF library refused: tests/faults.py);
- the resume: the folder's own command, to the end.

A model tracks what each folder is (nothing yet, or a command's, finished or not). After
every step: the exit status is the one the model expects (0, 2, or the kill's), a
refusal is one line naming the folder, no output holds a traceback, every file in the
folders that is not a killed writer's temporary one is whole (JSON, Parquet, NetCDF),
and a folder whose last command finished equals that command's uninterrupted result
(tables, records and outputs; timings aside), with nothing left over: no temporary
file, no lock.

The everyday set draws a few short programs; the slow set many longer ones.
"""

import collections
import errno
import json
import signal
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from faults import Switch, _whole, full_disk
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, rule
from kill_helpers import ForkServer
from typer.testing import CliRunner

from adaptarm.cli import app
from adaptarm.fileio import is_temp
from adaptarm.metrics import TIMING
from adaptarm.ownership import KINDS, LOCK, lock_folder

SWEEP = """
base = "paper-5.2"
chunk = 1
seed = 3
[set]
"simulation.duration" = 0.05
[[grid]]
field = "supervisor.n1"
values = [0, 1, 2, 3]
[[grid]]
field = "sampling.law"
values = ["law1", "law2"]
"""
TUNE = """
base = "paper-5.2-unsupervised"
seed = 5
trials = 4
[set]
"simulation.duration" = 0.3
[[search]]
field = "estimator.c0"
low = 1.0
high = 1e8
log = true
[scenarios]
train = 2
holdout = 1
[[scenarios.random]]
field = "robot.true_values.m1"
dist = "uniform"
low = 3.5
high = 5.5
[[objective]]
metric = "ise"
"""
ARGS = {"run": ["run", "--scenario", "paper-5.2", "--set", "simulation.duration=0.2",
                "--no-plots"],
        "sweep": ["sweep", "s.toml"],
        "tune": ["tune", "t.toml"]}
FOLDERS = ("A", "B")
#: What the steps did, over all programs of a test (printed, and checked by the slow one).
SEEN = collections.Counter()


def event(what: str) -> None:
    SEEN[what] += 1
KILLED = -signal.SIGKILL


class Lab:
    """The warm process, the spec files, and each command's uninterrupted result."""

    def __init__(self, root: Path):
        self.root = root
        (root / "s.toml").write_text(SWEEP)
        (root / "t.toml").write_text(TUNE)
        self.server = ForkServer()
        self.full, self.logs = {}, 0
        for cmd in ARGS:  # the references, and how long each takes
            code, secs = self.run(cmd, f"ref-{cmd}")
            assert code == 0, self.last_log()
            self.full[cmd] = secs

    def run(self, cmd: str, out: str, kill_after: float | None = None) -> tuple[int, float]:
        self.logs += 1
        self.log = self.root / f"step-{self.logs}.log"
        return self.server.run([*ARGS[cmd], "--out", out], self.root, self.log,
                               kill_after=kill_after, timeout=120)

    def last_log(self) -> str:
        return self.log.read_text()


def _marked(folder: Path) -> str | None:
    """The command whose mark the folder holds, or None (see adaptarm.ownership)."""
    for cmd, kind in KINDS.items():
        if any((folder / m).exists() for m in kind.marks):
            return cmd
    return None


def _frame(path: Path) -> pd.DataFrame:
    df = pd.read_parquet(path)
    return df.drop(columns=[c for c in df.columns if c in TIMING or c.endswith("_s")])


def _same_as_reference(cmd: str, out: Path, ref: Path) -> None:
    if cmd == "run":
        a, b = (json.loads((p / "metrics.json").read_text()) for p in (out, ref))
        assert {k: v for k, v in a.items() if k not in TIMING} == \
            {k: v for k, v in b.items() if k not in TIMING}
        with xr.open_dataset(out / "run.nc") as x, xr.open_dataset(ref / "run.nc") as y:
            for name in y.data_vars:
                assert np.array_equal(x[name].values, y[name].values, equal_nan=True), name
    elif cmd == "sweep":
        pd.testing.assert_frame_equal(_frame(out / "metrics.parquet"),
                                      _frame(ref / "metrics.parquet"))
    else:
        from test_tune import study_records

        assert study_records(out) == study_records(ref)
        pd.testing.assert_frame_equal(pd.read_parquet(out / "trials.parquet"),
                                      pd.read_parquet(ref / "trials.parquet"))
        for name in ("best.toml", "summary.md"):
            assert (out / name).read_text() == (ref / name).read_text(), name
    left = [p.name for p in out.rglob("*") if is_temp(p) or p.name == LOCK
            or p.name.startswith("study.journal.lock")]
    assert left == [], left


class Folders(RuleBasedStateMachine):
    """Two folders and the steps above; ``lab`` is set by the test."""

    lab: Lab = None

    def __init__(self):
        super().__init__()
        self.n = getattr(Folders, "_n", 0) + 1
        Folders._n = self.n
        self.state = {}  # folder -> (command, finished) or absent: nothing there yet
        self.said = ""

    def _dir(self, folder: str) -> str:
        return f"p{self.n}-{folder}"

    def _expect_taken(self, cmd: str, folder: str) -> bool:
        """Whether ``cmd`` may take the folder (else it is refused)."""
        was = self.state.get(folder)
        return was is None or was[0] == cmd

    def _after_kill(self, cmd: str, folder: str) -> None:
        mark = _marked(self.lab.root / self._dir(folder))
        assert mark in (None, cmd), mark
        if mark is None and self.state.get(folder) is None:
            return  # killed before it marked the folder: still nobody's
        self.state[folder] = (cmd, False)

    def _refusal(self, folder: str) -> None:
        lines = [ln for ln in self.said.splitlines() if ln.startswith("error:")]
        assert len(lines) == 1 and f"--out {self._dir(folder)}" in lines[0], self.said

    @rule(cmd=st.sampled_from(list(ARGS)), folder=st.sampled_from(FOLDERS),
          kill=st.none() | st.floats(0.0, 1.5))
    def command(self, cmd, folder, kill):
        lab = self.lab
        after = None if kill is None else kill * lab.full[cmd]
        code, _ = lab.run(cmd, self._dir(folder), kill_after=after)
        self.said = lab.last_log()
        event(f"{cmd}: exit {code}")
        if not self._expect_taken(cmd, folder):
            assert code == 2 or (code == KILLED and kill is not None), self.said
            if code == 2:
                self._refusal(folder)
            return
        assert code in ((0, KILLED) if kill is not None else (0,)), self.said
        if code == 0:
            self.state[folder] = (cmd, True)
        else:
            self._after_kill(cmd, folder)

    @rule(cmd=st.sampled_from(list(ARGS)), folder=st.sampled_from(FOLDERS))
    def second_writer(self, cmd, folder):
        path = self.lab.root / self._dir(folder)
        path.mkdir(exist_ok=True)
        held = lock_folder(path, cmd)  # another writer, alive: this process
        try:
            code, _ = self.lab.run(cmd, self._dir(folder))
        finally:
            held.release()
        self.said = self.lab.last_log()
        event(f"{cmd} beside another writer: exit {code}")
        assert code == 2, self.said
        self._refusal(folder)
        import os

        assert f"pid {os.getpid()} on host" in self.said, self.said

    @rule(cmd=st.sampled_from(list(ARGS)), folder=st.sampled_from(FOLDERS),
          after=st.integers(0, 6), code=st.sampled_from([errno.ENOSPC, errno.EIO]))
    def full_disk(self, cmd, folder, after, code):
        switch = Switch(after=after)
        with pytest.MonkeyPatch.context() as mp:
            mp.chdir(self.lab.root)
            full_disk(mp, switch, code=code)
            r = CliRunner().invoke(app, [*ARGS[cmd], "--out", self._dir(folder)])
        self.said = r.output
        event(f"{cmd} on a full disk: exit {r.exit_code}")
        assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
        if not self._expect_taken(cmd, folder):
            assert r.exit_code == 2, self.said
            return
        assert r.exit_code in (0, 2), self.said
        if r.exit_code == 0:
            self.state[folder] = (cmd, True)
            return
        assert switch.hits > 0, self.said  # refused only by the full disk
        lines = [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]
        assert len(lines) == 1 and self._dir(folder) in lines[0], self.said
        was = self.state.get(folder)
        mark = _marked(self.lab.root / self._dir(folder))
        if mark is not None or was is not None:
            # a finished result rewritten on a full disk keeps its files, whole
            self.state[folder] = (cmd, bool(was and was[1]))

    @rule(folder=st.sampled_from(FOLDERS))
    def resume(self, folder):
        was = self.state.get(folder)
        if was is None:
            return
        code, _ = self.lab.run(was[0], self._dir(folder))
        self.said = self.lab.last_log()
        event(f"resume of {was[0]}{'' if was[1] else ' (unfinished)'}: exit {code}")
        assert code == 0, self.said
        self.state[folder] = (was[0], True)

    @invariant()
    def nothing_broken(self):
        assert "Traceback" not in self.said, self.said
        assert "It is taking longer" not in self.said, self.said
        for folder in FOLDERS:
            path = self.lab.root / self._dir(folder)
            if not path.is_dir():
                continue
            _whole(path, temps=True)  # a killed writer's temporary files aside
            was = self.state.get(folder)
            if was is not None and was[1]:
                _same_as_reference(was[0], path, self.lab.root / f"ref-{was[0]}")


def _drive(tmp_path, examples: int, steps: int) -> None:
    lab = Lab(tmp_path)
    Folders.lab, Folders._n = lab, 0
    SEEN.clear()
    try:
        case = Folders.TestCase
        case.settings = settings(max_examples=examples, stateful_step_count=steps,
                                 deadline=None, derandomize=True, database=None,
                                 suppress_health_check=list(HealthCheck))
        case("runTest").runTest()
    finally:
        lab.server.close()
        Folders.lab = None
        print("\n".join(f"{n:4d}  {what}" for what, n in sorted(SEEN.items())))


def test_programs_of_commands_kills_second_writers_and_full_disks(tmp_path):
    """A few short programs (the everyday set's share: about 20 s)."""
    _drive(tmp_path, examples=3, steps=5)


@pytest.mark.slow
def test_many_programs_of_commands_kills_second_writers_and_full_disks(tmp_path):
    _drive(tmp_path, examples=15, steps=12)
    for what in ("on a full disk: exit 2", "beside another writer: exit 2", ": exit 0",
                 f": exit {KILLED}", "(unfinished): exit 0"):  # every kind of step landed
        assert sum(n for w, n in SEEN.items() if w.endswith(what)) > 0, (what, SEEN)
    for cmd in ARGS:
        assert sum(n for w, n in SEEN.items() if w.startswith(cmd)) > 0, (cmd, SEEN)
