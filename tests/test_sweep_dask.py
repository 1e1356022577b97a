"""Sweeps on Dask under failures: a chunk that kills its workers, a worker that dies once,
schedulers that are not there."""

import os
import socket
import threading
import time

import dask
import distributed  # noqa: F401 - its config defaults loaded before dask.config.set
import pandas as pd
import pytest
from typer.testing import CliRunner

from adaptarm.cli import app
from adaptarm.sweep import run_sweep
from adaptarm.sweep.chunk import run_chunk

SPEC = ('base = "paper-5.2"\nchunk = 1\n[set]\n"simulation.duration" = 0.02\n'
        '[[grid]]\nfield = "supervisor.n1"\nvalues = [0, 1, 2, 3, 4, 5]\n')


def write(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(SPEC)
    return p


@pytest.mark.slow
def test_a_chunk_that_keeps_killing_workers_is_recorded_and_the_sweep_goes_on(tmp_path):
    def killer(text, base, ids, *a):
        if 2 in ids:
            os._exit(1)  # a crash in a run, every time it is tried
        return run_chunk(text, base, ids, *a)

    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        summary = run_sweep(write(tmp_path), tmp_path / "o", dask_local=2, task=killer)
    df = pd.read_parquet(tmp_path / "o" / "metrics.parquet")
    assert list(df["run_id"]) == list(range(6)) and summary["failed"] == 1
    assert df.loc[2, "status"].startswith("failed: KilledWorker: every Dask worker that ran")
    assert (df.drop(index=2)["status"] == "ok").all()
    assert (tmp_path / "o" / "parts" / "failed-00002.parquet").is_file()


@pytest.mark.slow
def test_finished_chunks_are_not_recomputed_when_a_worker_dies(tmp_path):
    log, marker = tmp_path / "log.txt", tmp_path / "died-once"

    def dies_once(text, base, ids, *a):
        ci = ids[0]
        with open(log, "a") as f:
            f.write(f"{ci}\n")
        if ci == 4 and not os.path.exists(marker):
            open(marker, "w").close()
            time.sleep(0.5)  # the driver collects what this worker finished before
            os._exit(1)
        return run_chunk(text, base, ids, *a)

    run_sweep(write(tmp_path), tmp_path / "o", dask_local=2, task=dies_once)
    runs = [int(x) for x in log.read_text().split()]
    assert sorted(runs) == [0, 1, 2, 3, 4, 4, 5], runs
    df = pd.read_parquet(tmp_path / "o" / "metrics.parquet")
    assert list(df["run_id"]) == list(range(6)) and (df["status"] == "ok").all()


def _errors(r):
    return [ln for ln in r.stderr.splitlines() if ln.startswith("error:")]


def test_an_unreachable_scheduler_is_one_line_within_seconds(tmp_path):
    t0 = time.perf_counter()
    r = CliRunner().invoke(app, ["sweep", str(write(tmp_path)), "--out", str(tmp_path / "o"),
                                 "--scheduler", "tcp://127.0.0.1:9"])
    assert time.perf_counter() - t0 < 5
    assert r.exit_code == 2 and len(_errors(r)) == 1
    assert "--scheduler tcp://127.0.0.1:9: no Dask scheduler reachable there" in r.stderr
    assert not (tmp_path / "o").exists()


def test_a_listener_that_is_no_scheduler_times_out_as_one_line(tmp_path, monkeypatch):
    from adaptarm.sweep import cluster

    monkeypatch.setattr(cluster, "HANDSHAKE_TIMEOUT", 1.0)
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    port = server.getsockname()[1]
    accepted = []
    threading.Thread(target=lambda: accepted.append(server.accept()), daemon=True).start()
    try:
        t0 = time.perf_counter()
        r = CliRunner().invoke(app, ["sweep", str(write(tmp_path)), "--out",
                                     str(tmp_path / "o"), "--scheduler",
                                     f"127.0.0.1:{port}"])
        assert time.perf_counter() - t0 < 15
    finally:
        server.close()
    assert r.exit_code == 2, r.output
    (line,) = _errors(r)
    assert "no Dask scheduler answered within 1 s" in line


def test_scheduler_and_local_cluster_together_are_refused(tmp_path):
    r = CliRunner().invoke(app, ["sweep", str(write(tmp_path)), "--scheduler",
                                 "tcp://127.0.0.1:8786", "--dask-local", "2"])
    assert r.exit_code == 2
    assert _errors(r) == ["error: --scheduler and --dask-local: give one of them, not both"]
