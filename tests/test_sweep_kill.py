"""kill -9 of a sweep at random moments, serial and on a local Dask cluster, on one folder.

Twenty kills, each attempt resuming the last; then one run to the end. A serial attempt
is a fork of a warm process (tests/kill_helpers.py), killed with SIGKILL; a Dask one a
new interpreter whose whole process group (driver and Dask workers) is killed. A kill
lands at a random moment: a random delay from the start (start-up, the claim, the first
chunks), or a few milliseconds after a random number (0-3) of new chunks landed (mid-
write), or a long random delay that may reach the end (the last chunks, metrics.parquet,
the ``--keep`` records) or a resume of a finished sweep. Nothing is lost or duplicated,
the table equals a clean run's, no temporary file is left, and after every kill the
folder is one a rerun can resume (no empty or corrupt sweep.json).
"""

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from kill_helpers import ForkServer, temps

from adaptarm.metrics import TIMING
from adaptarm.sweep import run_sweep

SPEC = """
base = "paper-5.2"
chunk = 1
seed = 3
draws = 4
[set]
"simulation.duration" = 0.05
"simulation.engine" = "python"
[[grid]]
field = "supervisor.n1"
values = [0, 1, 2, 3, 4, 5]
[[grid]]
field = "sampling.law"
values = ["law1", "law2", "law4", "constant"]
[[random]]
field = "faults.noise_q"
dist = "loguniform"
low = 1e-7
high = 1e-5
"""
KILLS = 20
RUNS = 96
#: Start-up of an attempt until its first chunk, about [s]: serial (a fork of a warm
#: process, tests/kill_helpers.py), Dask (a new interpreter and its workers).
START = {"serial": 0.3, "dask": 3.6}


def _parts(out: Path) -> int:
    try:
        return sum(n.startswith("chunk-") for n in os.listdir(out / "parts"))
    except OSError:
        return 0


def _moment(rng: random.Random, mode: str, out: Path):
    """When to kill: ``(delay from the start, None)`` or ``(None, kill_when)``."""
    kind = rng.choices(["early", "chunks", "late"], weights=[3, 6, 1])[0]
    if kind == "chunks":  # mid-write: just after the n-th new chunk landed
        before, n, extra = _parts(out), rng.randint(0, 3), rng.uniform(0, 0.03)
        landed = []

        def when() -> bool:
            if not landed and _parts(out) > before + n - 1:
                landed.append(time.perf_counter())
            return bool(landed) and time.perf_counter() - landed[0] >= extra

        return None, when
    lo, hi = (0.0, START[mode]) if kind == "early" else (START[mode], 2 * START[mode])
    return rng.uniform(lo, hi), None


def _attempt(spec: Path, out: Path, mode: str, rng: random.Random | None, server=None):
    if mode == "serial" and server is not None:  # a fork of the warm process
        log = out.parent / "attempt.log"
        after, when = (None, None) if rng is None else _moment(rng, mode, out)
        if when is not None:
            after = 60.0  # a chunk that never lands: killed all the same
        code, _ = server.run(["sweep", spec, "--out", out, "--keep", "best:2"], out.parent,
                             log, kill_after=after, kill_when=when, timeout=300)
        return code, log.read_text()
    args = [sys.executable, "-m", "adaptarm", "sweep", str(spec), "--out", str(out),
            "--keep", "best:2"] + (["--dask-local", "2"] if mode == "dask" else [])
    before = _parts(out)
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    if rng is None:
        _, err = proc.communicate(timeout=300)
        return proc.returncode, err.decode()
    kind = rng.choices(["early", "chunks", "late"], weights=[3, 6, 1])[0]
    t0 = time.perf_counter()
    if kind == "chunks":  # mid-write: just after the n-th new chunk landed
        n, extra = rng.randint(0, 3), rng.uniform(0, 0.03)
        while proc.poll() is None and _parts(out) <= before + n - 1 and \
                time.perf_counter() - t0 < 60:
            time.sleep(0.002)
        deadline = time.perf_counter() + extra
    else:
        lo, hi = (0.0, START[mode]) if kind == "early" else (START[mode], 2 * START[mode])
        deadline = t0 + rng.uniform(lo, hi)
    try:
        proc.wait(timeout=max(0.0, deadline - time.perf_counter()))
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # the driver and its Dask workers
    proc.wait()
    err = proc.stderr.read().decode()
    proc.stderr.close()
    return proc.returncode, err


@pytest.mark.slow
@pytest.mark.serial
def test_twenty_kills_at_random_moments_lose_and_duplicate_nothing(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    out = tmp_path / "killed"
    rng = random.Random(17)
    killed = attempts = 0
    counts = {"serial": 0, "dask": 0}
    server = ForkServer()
    try:
        while killed < KILLS and attempts < 2 * KILLS:
            mode = "dask" if attempts % 4 == 1 else "serial"
            attempts += 1
            code, err = _attempt(spec, out, mode, rng, server)
            assert code in (0, -signal.SIGKILL), err  # never refused: always resumable
            assert "Traceback" not in err, err
            if code == -signal.SIGKILL:
                killed += 1
                counts[mode] += 1
            if (out / "sweep.json").exists():  # claimed whole or not at all
                assert json.loads((out / "sweep.json").read_text())["sweep"] == SPEC
            if (out / "metrics.parquet").exists():
                ids = pd.read_parquet(out / "metrics.parquet")["run_id"]
                assert ids.is_unique and ids.is_monotonic_increasing
    finally:
        server.close()
    assert killed == KILLS and min(counts.values()) >= 5, (killed, counts)
    t0 = time.perf_counter()
    code, err = _attempt(spec, out, "serial", None)  # the resume, to the end (a new process)
    assert code == 0, err
    assert "Traceback" not in err and time.perf_counter() - t0 < 120
    clean = run_sweep(spec, tmp_path / "clean", keep="best:2")
    got = pd.read_parquet(out / "metrics.parquet")
    assert list(got["run_id"]) == list(range(RUNS))
    pd.testing.assert_frame_equal(got.drop(columns=list(TIMING)),
                                  clean["table"].drop(columns=list(TIMING)))
    assert sorted(p.name for p in (out / "parts").iterdir()) == [
        f"chunk-{i:05d}.parquet" for i in range(RUNS)]
    assert sorted(p.name for p in (out / "runs").iterdir()) == sorted(
        f"run-{i}.nc" for i in clean["kept"])
    assert temps(out) == []
