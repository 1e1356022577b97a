"""kill -9 of ``adaptarm reproduce --quick`` at random instants, then the same command.

A seeded schedule draws each kill's instant over a straight reproduction's time: the
runs, the records written, the figures drawn by the spawned drawing processes and by
this one, the animation, the report. The kill is of the command's process alone (what
``kill -9 PID`` does), so its drawing processes outlive it. After each kill nothing
more is written into the folder (a drawing process whose command died stops at once),
no runs' file is left in the temporary folder, and the next attempt takes the folder
over. The last attempt, to the end, equals the straight one: metrics.csv (timings
aside), every record, every figure byte for byte; nothing is left over.
"""

import os
import random
import signal
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from kill_helpers import ForkServer, temps

from adaptarm.ownership import LOCK

KILLS = 6


def _snapshot(folder: Path) -> dict:
    if not folder.is_dir():
        return {}
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*") if p.is_file()}


def _timings_dropped(path: Path) -> pd.DataFrame:
    df = pd.read_csv(path)
    return df.drop(columns=[c for c in df.columns if "time" in c])


@pytest.mark.slow
def test_kills_of_reproduce_write_nothing_after_and_the_rerun_is_a_straight_one(tmp_path,
                                                                                monkeypatch):
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))  # the runs' file of the drawing processes
    server = ForkServer()
    rng = random.Random(7)
    cmd = ["reproduce", "--quick"]
    try:
        code, full = server.run([*cmd, "--out", "straight"], tmp_path, tmp_path / "s.log")
        assert code == 0, (tmp_path / "s.log").read_text()
        killed, window = 0, full
        for k in range(3 * KILLS):
            log = tmp_path / f"k{k}.log"
            code, took = server.run([*cmd, "--out", "killed"], tmp_path, log,
                                    kill_after=rng.uniform(0, window), timeout=120)
            if code == 0:  # ended before its kill (a resumed folder runs shorter): the
                window = took  # next kill is aimed within this run's time
            assert code in (0, -signal.SIGKILL), log.read_text()
            assert "Traceback" not in log.read_text(), log.read_text()
            if code == -signal.SIGKILL:
                killed += 1
                time.sleep(0.3)  # a drawing process dying as its figure's file is moved
                before = _snapshot(tmp_path / "killed")
                time.sleep(1.2)  # a figure takes 0.2-1 s: a live drawer would write one
                assert _snapshot(tmp_path / "killed") == before, "written after the kill"
                assert list(scratch.glob("adaptarm-runs-*")) == [], os.listdir(scratch)
            if killed == KILLS:
                break
        assert killed == KILLS
        code, _ = server.run([*cmd, "--out", "killed"], tmp_path, tmp_path / "last.log")
        assert code == 0, (tmp_path / "last.log").read_text()
    finally:
        server.close()
    a, b = tmp_path / "killed", tmp_path / "straight"
    pd.testing.assert_frame_equal(_timings_dropped(a / "metrics.csv"),
                                  _timings_dropped(b / "metrics.csv"))
    names = sorted(p.name for p in b.iterdir() if p.is_file())
    assert sorted(p.name for p in a.iterdir() if p.is_file()) == names
    for name in names:
        if name.endswith(".png"):
            assert (a / name).read_bytes() == (b / name).read_bytes(), name
    runs = sorted(p.name for p in (b / "runs").iterdir())
    assert sorted(p.name for p in (a / "runs").iterdir()) == runs
    for name in runs:
        with xr.open_dataset(a / "runs" / name) as x, xr.open_dataset(b / "runs" / name) as y:
            for var in y.data_vars:
                assert np.array_equal(x[var].values, y[var].values, equal_nan=True), var
    assert temps(a) == [] and not (a / LOCK).exists()
    assert list(scratch.glob("adaptarm-runs-*")) == []
