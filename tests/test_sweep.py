"""Sweeps: reproducible runs, resume after kill -9, Dask clusters and dead workers."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import adaptarm
from adaptarm.metrics import TIMING
from adaptarm.sweep import SweepSpec, load_spec, run_sweep, run_values

SPEC = textwrap.dedent("""
    base = "paper-5.2"
    seed = 7
    draws = 3
    chunk = CHUNK
    [set]
    "simulation.duration" = DURATION
    [[grid]]
    field = "supervisor.n1"
    values = [0, 2, 5]
    [[grid]]
    field = "sampling.law"
    values = ["constant", "law2"]
    [[random]]
    field = "robot.true_values.m1"
    dist = "uniform"
    low = 4.0
    high = 5.2
    [[random]]
    field = "faults.noise_q"
    dist = "loguniform"
    low = 1e-7
    high = 1e-5
""")


def write_spec(tmp_path, chunk=4, duration=0.05, name="sweep.toml"):
    p = tmp_path / name
    p.write_text(SPEC.replace("CHUNK", str(chunk)).replace("DURATION", str(duration)))
    return p


def table(out: Path) -> pd.DataFrame:
    df = pd.read_parquet(out / "metrics.parquet")
    return df.drop(columns=list(TIMING)).sort_values("run_id").reset_index(drop=True)


def test_run_values_are_reproducible_and_independent_of_chunking(tmp_path):
    spec, _, _ = load_spec(write_spec(tmp_path))
    assert spec.n_runs == 3 * 2 * 3
    v = [run_values(spec, i) for i in range(spec.n_runs)]
    assert v == [run_values(spec, i) for i in range(spec.n_runs)]
    assert [x["supervisor.n1"] for x in v[:6]] == [0] * 6 and v[6]["supervisor.n1"] == 2
    assert [x["sampling.law"] for x in v[:6]] == ["constant"] * 3 + ["law2"] * 3
    m1 = [x["robot.true_values.m1"] for x in v]
    assert len(set(m1)) == len(m1) and all(4.0 <= m <= 5.2 for m in m1)
    a = run_sweep(write_spec(tmp_path, chunk=4), tmp_path / "a")["table"]
    b = run_sweep(write_spec(tmp_path, chunk=5, name="s5.toml"), tmp_path / "b")["table"]
    pd.testing.assert_frame_equal(a.drop(columns=list(TIMING)),
                                  b.drop(columns=list(TIMING)))


def test_local_sweep_table(tmp_path):
    out = tmp_path / "o"
    summary = run_sweep(write_spec(tmp_path), out, keep="best:2")
    df = table(out)
    assert list(df["run_id"]) == list(range(18))
    for col in ("param:supervisor.n1", "param:sampling.law", "param:robot.true_values.m1",
                "ise", "max_abs_error", "status", "seed"):
        assert col in df
    assert (df["status"] == "ok").all() and np.isfinite(df["ise"]).all()
    assert len(summary["kept"]) == 2
    for rid in summary["kept"]:
        assert (out / "runs" / f"run-{rid}.nc").stat().st_size > 0


def test_resume_computes_only_what_is_missing(tmp_path):
    out = tmp_path / "o"
    first = run_sweep(write_spec(tmp_path), out)
    full = table(out)
    for part in sorted((out / "parts").glob("chunk-*.parquet"))[1::2]:
        part.unlink()
    again = run_sweep(write_spec(tmp_path), out)
    assert 0 < again["computed"] < first["computed"]
    pd.testing.assert_frame_equal(table(out), full)


def test_changed_sweep_file_is_refused(tmp_path):
    out = tmp_path / "o"
    run_sweep(write_spec(tmp_path), out)
    changed = write_spec(tmp_path, duration=0.06)
    with pytest.raises(ValueError) as exc:
        run_sweep(changed, out)
    assert "different sweep" in exc.value.args[0][0]
    r = subprocess.run([sys.executable, "-m", "adaptarm", "sweep", str(changed), "--out",
                        str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "different sweep" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.slow
def test_bad_sweep_files_name_the_problem(tmp_path):
    bad = tmp_path / "bad.toml"
    for text, needle in (('base = "paper-5.2"\n[[grid]]\nfield = "estimator.c0"\n', "values"),
                         ('base = "paper-5.2"\n[[grid]]\nfield = "nope.x"\nvalues = [1]\n',
                          "nope"),
                         ('base = "paper-9"\n', "paper-9"),
                         ('base = "paper-5.2"\n[[random]]\nfield = "estimator.c0"\n'
                          'dist = "uniform"\nlow = 2\nhigh = 1\n', "low < high")):
        bad.write_text(text)
        r = subprocess.run([sys.executable, "-m", "adaptarm", "sweep", str(bad), "--dry-run"],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 2 and needle in r.stderr, (text, r.stderr)
        assert "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.serial
def test_kill_minus_9_then_resume(tmp_path):
    """kill -9 the driver once chunks have landed; the rerun completes every run once."""
    spec = write_spec(tmp_path, chunk=1, duration=1.0)  # 18 chunks of ~10 ms each
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "adaptarm", "sweep", str(spec), "--out",
                             str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline and len(list((out / "parts").glob("chunk-*"))) < 2:
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    landed = len(list((out / "parts").glob("chunk-*")))
    assert 2 <= landed < 18, landed  # interrupted mid-sweep
    r = subprocess.run([sys.executable, "-m", "adaptarm", "sweep", str(spec), "--out",
                        str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    run_sweep(spec, tmp_path / "clean")
    killed, clean = table(out), table(tmp_path / "clean")
    assert list(killed["run_id"]) == list(range(18))
    pd.testing.assert_frame_equal(killed, clean)


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster

    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                     dashboard_address=None)
    yield c
    c.close()


@pytest.mark.slow
def test_dask_gives_the_same_table_as_local_processes(tmp_path, cluster):
    spec = write_spec(tmp_path)
    run_sweep(spec, tmp_path / "local")
    run_sweep(spec, tmp_path / "dask", scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(table(tmp_path / "dask"), table(tmp_path / "local"))


@pytest.mark.slow
def test_a_worker_killed_mid_sweep(tmp_path, cluster):
    from dask.distributed import Client

    spec = write_spec(tmp_path, chunk=1, duration=1.0)
    out = tmp_path / "o"
    with Client(cluster.scheduler_address) as client:
        pids = list(client.run(os.getpid).values())
    errors = []
    worker = threading.Thread(target=lambda: _guard(errors, run_sweep, spec, out,
                                                    scheduler=cluster.scheduler_address))
    worker.start()
    deadline = time.time() + 240
    while time.time() < deadline and len(list((out / "parts").glob("chunk-*"))) < 1:
        time.sleep(0.005)
    os.kill(pids[0], signal.SIGKILL)
    worker.join(timeout=600)
    assert not errors, errors
    df = table(out)
    assert list(df["run_id"]) == list(range(18)) and (df["status"] == "ok").all()


def _guard(errors, fn, *args, **kwargs):
    try:
        fn(*args, **kwargs)
    except Exception as exc:  # noqa: BLE001 - reported by the test
        errors.append(repr(exc))


def test_sweep_plot(tmp_path):
    out = tmp_path / "o"
    run_sweep(write_spec(tmp_path), out)
    r = subprocess.run([sys.executable, "-m", "adaptarm", "sweep-plot", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert (out / "heatmap_ise.png").stat().st_size > 5000
    assert (out / "box_ise.png").stat().st_size > 5000


def test_spec_runs_property():
    spec = SweepSpec.model_validate({"base": "paper-5.2", "draws": 4, "grid": [
        {"field": "supervisor.n1", "range": [0, 6, 2]}]})
    assert spec.grid[0].points() == [0, 2, 4, 6] and spec.n_runs == 16


def test_sweep_over_an_event_on_a_urdf_arm(tmp_path):
    """A list entry by index (the payload event's mass) in a sweep of UR5 runs, which the
    local path runs one after the other through the Python engine."""
    text = (Path(__file__).parent.parent / "examples" / "sweep_ur5_payload.toml").read_text()
    text = text.replace("draws = 40", "draws = 3").replace("chunk = 5", "chunk = 2")
    spec = tmp_path / "ur5.toml"
    spec.write_text(text + '\n[set]\n"simulation.duration" = 0.5\n')
    run_sweep(spec, tmp_path / "o")
    df = table(tmp_path / "o")
    masses = df["param:robot.events.0.true_values.tool_mass"]
    assert (df["status"] == "ok").all() and len(set(masses)) == 3
    assert masses.between(0.5, 3.0).all()
    cfg = adaptarm.load_scenario("ur5-payload").with_changes(
        {"robot.events.0.true_values.tool_mass": float(masses[0])})
    assert cfg.robot.events[0].true_values["tool_mass"] == float(masses[0])
    with pytest.raises(ValueError, match="allowed: 0..0"):
        adaptarm.load_scenario("ur5-payload").with_changes(
            {"robot.events.3.true_values.tool_mass": 1.0})


@pytest.mark.skipif(adaptarm.batch.MOST_THREADS < 2, reason="one core: nothing side by side")
def test_a_local_sweep_runs_its_chunks_side_by_side(tmp_path):
    """chunk = 1 keeps every core busy: a chunk a core at once, their batches sharing the
    cores' slots; one chunk alone takes all the cores; the table is the same either way."""
    from adaptarm.batch import MOST_THREADS
    from adaptarm.sweep.chunk import run_chunk

    lock, now, most, calls = threading.Lock(), [0], [0], []

    def counted(text, base_toml, ids, lean, n_threads, stop, slots):
        with lock:
            now[0] += 1
            most[0] = max(most[0], now[0])
            calls.append((n_threads, slots))
        time.sleep(0.05)  # long enough for the other chunks to begin
        try:
            return run_chunk(text, base_toml, ids, lean, n_threads, stop=stop, slots=slots)
        finally:
            with lock:
                now[0] -= 1

    one = run_sweep(write_spec(tmp_path, chunk=1), tmp_path / "ones", task=counted)["table"]
    assert most[0] == min(MOST_THREADS, 18) and {n for n, _ in calls} == {MOST_THREADS}
    assert len({id(slots) for _, slots in calls}) == 1  # one set of slots for all
    most[0], calls[:] = 0, []
    whole = run_sweep(write_spec(tmp_path, chunk=18, name="w.toml"), tmp_path / "whole",
                      task=counted)["table"]
    assert most[0] == 1 and [n for n, _ in calls] == [MOST_THREADS]
    pd.testing.assert_frame_equal(one.drop(columns=list(TIMING)),
                                  whole.drop(columns=list(TIMING)))


def test_batches_sharing_slots_run_no_more_runs_at_once_than_slots(monkeypatch):
    """simulate_batch(slots=...): two batches of two threads each, one slot between them:
    one run at a time in all, and the results are the single runs'."""
    import adaptarm.batch as batch

    lock, now, most = threading.Lock(), [0], [0]
    real = batch._run

    def counted(config, lean, memo):
        with lock:
            now[0] += 1
            most[0] = max(most[0], now[0])
        try:
            time.sleep(0.01)
            return real(config, lean, memo)
        finally:
            with lock:
                now[0] -= 1

    monkeypatch.setattr(batch, "_run", counted)
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    cfgs = [cfg.with_changes({"faults.seed": s}) for s in range(6)]
    slots, out = threading.BoundedSemaphore(1), {}

    def one(name):
        out[name] = adaptarm.simulate_batch(cfgs, lean=True, threads=2, slots=slots)

    pair = [threading.Thread(target=one, args=(k,)) for k in "ab"]
    for t in pair:
        t.start()
    for t in pair:
        t.join()
    assert most[0] == 1
    for res in (out["a"], out["b"]):
        assert [r.metrics["ise"] for r in res] == \
            [adaptarm.simulate(c, lean=True).metrics["ise"] for c in cfgs]


@pytest.mark.skipif(adaptarm.batch.MOST_THREADS < 2, reason="one core: no chunk in flight")
def test_ctrl_c_in_a_local_sweep_stops_its_chunks_and_keeps_the_landed(tmp_path):
    """Ctrl-C in the caller's thread (here: from the progress callback, at the first chunk
    landed): the chunks in flight see their stop event and end without a part file
    (not even a failed one); the chunk landed is kept; a rerun completes the table."""
    from adaptarm.batch import BatchStopped
    from adaptarm.sweep.chunk import run_chunk

    saw, ended = [], []

    def held(text, base_toml, ids, lean, n_threads, stop, slots):
        if ids[0] != 0:  # every chunk but the first waits for the stop
            saw.append(stop.wait(20))
        try:
            return run_chunk(text, base_toml, ids, lean, n_threads, stop=stop, slots=slots)
        except BatchStopped:
            ended.append(ids[0])
            raise

    def progress(done, total):
        if done:
            raise KeyboardInterrupt

    out = tmp_path / "o"
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        run_sweep(write_spec(tmp_path, chunk=2), out, task=held, progress=progress)
    assert time.perf_counter() - t0 < 15
    assert saw and all(saw) and sorted(ended) == sorted(set(ended)) and ended
    assert [p.name for p in (out / "parts").glob("*.parquet")] == ["chunk-00000.parquet"]
    again = run_sweep(write_spec(tmp_path, chunk=2), out)
    assert again["computed"] == 8
    assert len(again["table"]) == 18 and (again["table"]["status"] == "ok").all()


class _SetAfter:
    """A stop event that reads as set from its n-th look on (thread-safe)."""

    def __init__(self, n: int):
        self.looks, self.n, self.lock = 0, n, threading.Lock()

    def is_set(self) -> bool:
        with self.lock:
            self.looks += 1
            return self.looks >= self.n


def test_a_batch_stops_when_its_stop_event_is_set():
    """simulate_batch(stop=event): no run begins after it is set, BatchStopped comes out."""
    from adaptarm.batch import BatchStopped

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": 0.05})
    stop = threading.Event()
    stop.set()
    with pytest.raises(BatchStopped, match="stopped with 0 of 3 runs done"):
        adaptarm.simulate_batch([cfg] * 3, lean=True, stop=stop)
    # set while the batch runs: after its 4th look (deterministic, unlike a progress
    # callback racing the threads through 40 runs of a millisecond each)
    with pytest.raises(BatchStopped, match="stopped with [1-3] of 40"):
        adaptarm.simulate_batch([cfg] * 40, lean=True, chunk=1, stop=_SetAfter(4))
    stop.clear()
    assert len(adaptarm.simulate_batch([cfg] * 3, lean=True, stop=stop)) == 3
    stop.set()  # the runs the compiled loop cannot take check it too
    python = cfg.with_changes({"simulation.engine": "python", "simulation.duration": 0.01})
    with pytest.raises(BatchStopped, match="stopped with 0 of 2 runs done"):
        adaptarm.simulate_batch([python, cfg], lean=True, stop=stop)
