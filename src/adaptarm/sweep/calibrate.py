"""``--dry-run``: the sweep's wall time from a short calibration on this machine.

The calibration runs a few of the sweep's own runs (spread over its run ids, so over
its axes) through the chunk function the sweep uses, in this process:

1. one run, twice: the first pays the loading (or compiling) of the compiled loop,
   the second is warm;
2. locally: up to :data:`MAX_GROUPS` groups of up to one chunk of sampled runs each,
   as many as fit the time budget, run *as the sweep runs its chunks*: side by side,
   through the sweep's own local path (:func:`adaptarm.sweep.runner.run_local`), each
   group's table written to a part file in this thread as it lands. Their wall time is
   the sweep's per run, with what the cores, the interpreter's lock and the writing
   cost one another (short runs are mostly Python, and do not run two at once);
   on Dask: up to :data:`MAX_BATCHES` batches one after the other, as one worker
   would run its chunks;
3. the writing and reading of one chunk's table (the part file, and its share of
   metrics.parquet);
4. for Dask, one chunk in a fresh Python process: a worker's import and loading of the
   compiled loop, which every worker pays (at once, on the cores they share).

Runs of more than :data:`CALIBRATION_SAMPLES` samples are timed cut to that many (the
base's duration shortened, where no axis sweeps it) and their times scaled up.

The estimate is then, locally: loading + runs x (the groups' wall time a run) + the
chunks' part files where they differ from the groups' + their reading into
metrics.parquet, as the sweep combines it along the way and at the end
(:func:`combine_seconds`); on Dask: loading + chunks x (time of a chunk + its part
file), the chunks divided over the workers (at most the cores they share here), + the
combining, plus a cluster's
start-up (:data:`CLUSTER_START_S` + :data:`WORKER_START_S` per worker, measured on
the project's 2-core machine) for ``--dask-local``.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

#: Start-up of a local Dask cluster, and per worker [s] (its process and imports).
CLUSTER_START_S, WORKER_START_S = 1.2, 0.4
#: Most calibration batches (of up to a chunk each) on Dask, one after the other ...
MAX_BATCHES = 8
#: ... and most groups (of up to a chunk each) locally, side by side: as many as the
#: budget holds, so that a moment's hiccup of a shared machine is a small part of it.
MAX_GROUPS = 64
#: Per-task overhead of Dask (scheduling, pickling a chunk's table) [s].
TASK_OVERHEAD_S = 0.01
#: Most samples a calibration run takes: longer runs are timed cut to this many
#: samples and their times scaled up (a sample's cost does not grow with the run).
CALIBRATION_SAMPLES = 200_000


def cut_short(cfg, most: float):
    """``(config, factor)``: ``cfg`` cut to at most ``most`` samples, and how much shorter.

    ``factor`` is 1 for a run kept as it is. A timed run of the cut config, times
    ``factor``, is the whole run's time (a sample's cost does not grow with the run).
    """
    factor = max(1.0, cfg.simulation.duration / cfg.sampling.shortest() / most)
    if factor == 1.0:
        return cfg, factor
    return cfg.with_changes({"simulation.duration": cfg.simulation.duration / factor}), factor


def _calibration_base(spec, base):
    """The base the calibration runs (:func:`cut_short`), and its factor.

    Only the base's duration is cut, so only where no axis sweeps it.
    """
    fields = {a.field for a in spec.grid} | {a.field for a in spec.random}
    if "simulation.duration" in fields:
        return base, 1.0
    return cut_short(base, CALIBRATION_SAMPLES)


def _spread(n_runs: int, k: int) -> list[int]:
    return sorted(set(np.linspace(0, n_runs - 1, max(1, min(k, n_runs))).astype(np.int64)
                      .tolist()))


def _timed(fn, *args):
    t0 = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - t0


def estimate(spec, text: str, base, *, workers: int | None = None, local_cluster: bool = False,
             budget_s: float = 2.0, task=None) -> dict:
    """Estimate a sweep's wall time from a calibration run (see the module).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    text : str
        The sweep file's text (the chunk function's input).
    base : Config
        The base config with ``[set]``.
    workers : int, optional
        Dask workers (one thread each); None: the local path (a run a core).
    local_cluster : bool
        The workers are a local cluster started for the sweep (``--dask-local``).
    budget_s : float
        Time the calibration batch may take, > 0.
    task : callable, optional
        The chunk function (default :func:`~adaptarm.sweep.chunk.run_chunk`).

    Returns
    -------
    dict
        ``seconds`` (the estimate), ``load_s``, ``run_s`` (a warm run, mean of the
        batch), ``chunk_s``, ``io_s`` (per chunk), ``parallel`` (chunks at once),
        ``calibrated`` (runs timed), ``invalid`` (sampled runs whose config is invalid).

    Raises
    ------
    ValueError
        If ``workers`` or ``budget_s`` is out of range.
    """
    from adaptarm.sweep.chunk import run_chunk

    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers: {workers!r}; allowed: an integer >= 1")
    if not (isinstance(budget_s, int | float) and budget_s > 0):
        raise ValueError(f"budget_s: {budget_s!r}; allowed: > 0")
    from adaptarm.batch import MOST_THREADS

    task = task or run_chunk
    threads = 1  # a chunk's batch, locally as on a Dask worker
    short, cut = _calibration_base(spec, base)  # a dry run costs seconds, not long runs
    base_toml = short.to_toml()
    first = _spread(spec.n_runs, 1)
    _, t_first = _timed(task, text, base_toml, first, True, threads)
    _, t_warm = _timed(task, text, base_toml, first, True, threads)
    cores = MOST_THREADS
    size = min(spec.chunk, spec.n_runs)
    load = max(0.0, t_first - t_warm)
    n_chunks = spec.n_chunks
    if workers is None:
        seconds, per_run, frames, n_cal, parallel, write, read = _local_seconds(
            spec, task, text, base_toml, t_warm, cores, budget_s, cut)
        seconds += load + combine_seconds(seconds, n_chunks, read)
        chunk_s, io = per_run * size, write + read
    else:
        seconds, per_run, frames, n_cal, parallel, chunk_s, io, load = _dask_seconds(
            spec, task, text, base_toml, t_warm, load, budget_s, cut, workers)
        if local_cluster:
            seconds += CLUSTER_START_S + WORKER_START_S * workers
    statuses = [str(s) for f in frames if "status" in f for s in f["status"]]
    invalid = sum(s.startswith("invalid") for s in statuses)
    return {"seconds": seconds, "load_s": load, "run_s": per_run, "chunk_s": chunk_s,
            "io_s": io, "parallel": parallel, "calibrated": n_cal + 2, "invalid": invalid,
            "sampled": n_cal}


def _dask_seconds(spec, task, text, base_toml, t_warm, load, budget_s, cut, workers):
    """The Dask path's estimate (step 2's batches one after the other, and step 4).

    Returns ``(seconds, per_run, frames, runs, parallel, chunk_s, io, load)``.
    """
    from adaptarm.batch import MOST_THREADS

    size, n_chunks = min(spec.chunk, spec.n_runs), spec.n_chunks
    k = int(min(size, max(1, budget_s / max(t_warm, 1e-6))))
    batches = int(min(MAX_BATCHES, n_chunks, max(1, budget_s / max(t_warm * k, 1e-6))))
    ids = _spread(spec.n_runs, k * batches)
    times, frames = [], []
    for b in range(batches):
        df, t = _timed(task, text, base_toml, ids[b::batches], True, 1)
        times.append(t / len(ids[b::batches]))
        frames.append(df)
    per_run = float(np.mean(times)) * cut  # (the loading, t_first - t_warm, is not cut)
    write, read = _io_seconds(frames[0], size)
    io = write + read
    chunk_s = per_run * size + TASK_OVERHEAD_S
    parallel = min(workers, MOST_THREADS, n_chunks)  # a chunk a worker, one after another
    cold = _cold_start(text, base_toml, _spread(spec.n_runs, 1)) - t_warm  # fresh processes
    load = max(load, cold) * workers / parallel
    work = n_chunks * chunk_s / parallel + n_chunks * write
    seconds = load + work + combine_seconds(work, n_chunks, read)
    return seconds, per_run, frames, len(ids), parallel, chunk_s, io, load


def _local_seconds(spec, task, text, base_toml, t_warm, cores, budget_s, cut):
    """The local path's runs and part files, timed as the sweep runs them (step 2).

    Returns ``(seconds, per_run, frames, runs, parallel, write, read)``: the sweep's
    runs and the writing of its part files [s], a run's time on its core [s], the
    groups' tables, how many runs were timed and how many ran at once, and the writing
    and reading of one chunk's part [s] (:func:`_io_seconds`).
    """
    size = min(spec.chunk, spec.n_runs)
    reach = max(1, int(budget_s * cores / max(t_warm, 1e-6)))  # runs the budget holds
    groups = int(min(MAX_GROUPS, spec.n_chunks, max(min(cores, spec.n_chunks),
                                                    -(-reach // size))))
    k = int(min(size, max(1, reach // groups)))
    ids = _spread(spec.n_runs, k * groups)
    parts = [ids[g::groups] for g in range(groups)]
    wall, frames = _side_by_side(spec, task, text, base_toml, [p for p in parts if p])
    parallel = min(cores, len(ids))
    per_run = wall / len(ids)  # the sweep's wall time a run, its part file's share in
    seconds = per_run * cut * spec.n_runs
    write, read = _io_seconds(frames[0], size)
    if k < size:  # the groups wrote a part a k runs; the sweep writes one a chunk
        write_k, _ = _io_seconds(frames[0], k)
        seconds += spec.n_chunks * write - spec.n_runs / k * write_k
    return (max(seconds, 0.0), per_run * cut * parallel, frames, len(ids), parallel, write,
            read)


def combine_seconds(work_s: float, n_chunks: int, read_s: float) -> float:
    """The combining of metrics.parquet during and after a sweep [s].

    :func:`adaptarm.sweep.runner._compute` combines the parts landed so far every
    :data:`~adaptarm.sweep.runner.COMBINE_EVERY_S` s, at least
    :data:`~adaptarm.sweep.runner.COMBINE_SPACING` times the last combine's cost apart,
    and once at the end; a combine reads every part landed (``read_s`` each). The parts
    land evenly over the sweep's ``work_s`` seconds of runs and writing.
    """
    from adaptarm.sweep.runner import COMBINE_EVERY_S, COMBINE_SPACING

    t, spent, every = 0.0, 0.0, COMBINE_EVERY_S
    while work_s > 0 and t + every < work_s:
        t += every
        cost = n_chunks * t / work_s * read_s
        spent += cost
        every = max(COMBINE_EVERY_S, COMBINE_SPACING * cost)
    return spent + n_chunks * read_s


def _side_by_side(spec, task, text, base_toml, groups) -> tuple[float, list]:
    """Wall time [s] of running ``groups`` as the local sweep runs its chunks.

    ``groups`` are lists of run ids; each one's table is written to a part file in this
    thread as it lands, as the sweep writes its chunks'.
    """
    import contextlib

    from adaptarm.sweep.chunk import failed_chunk
    from adaptarm.sweep.runner import run_local
    from adaptarm.sweep.store import write_part

    frames = []
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        todo = list(enumerate(groups))
        with contextlib.closing(run_local(task, text, base_toml, todo, len(todo))) as items:
            for ci, _ids, df, reason in items:
                if reason is not None:  # as the sweep does: its rows say why
                    df = failed_chunk(spec, _ids, reason)
                write_part(df, Path(tmp) / f"chunk-{ci:05d}.parquet", "0" * 64)
                frames.append(df)
        return time.perf_counter() - t0, frames


def _cold_start(text: str, base_toml: str, ids: list[int]) -> float:
    """Seconds a fresh Python process takes to import adaptarm and run one chunk."""
    import pickle
    import subprocess
    import sys

    code = ("import pickle, sys, time\nt = time.perf_counter()\n"
            "from adaptarm.sweep.chunk import run_chunk\n"
            "run_chunk(*pickle.load(sys.stdin.buffer))\nprint(time.perf_counter() - t)")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    r = subprocess.run([sys.executable, "-c", code], input=pickle.dumps(
        (text, base_toml, ids, True, 1)), capture_output=True, env=env, timeout=900)
    try:
        return float(r.stdout.decode().strip().splitlines()[-1])
    except (ValueError, IndexError):  # it failed: the sweep's own runs will say why
        return 0.0


def _io_seconds(df, size: int) -> tuple[float, float]:
    """Writing one chunk's part, and reading it back (for metrics.parquet) [s].

    The least of two tries each.
    """
    import pandas as pd

    from adaptarm.sweep.store import write_part

    reps = max(1, -(-size // max(len(df), 1)))
    frame = pd.concat([df] * reps, ignore_index=True).iloc[:size]
    write, read = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(2):
            path = Path(tmp) / f"chunk-{i:05d}.parquet"
            t0 = time.perf_counter()
            write_part(frame, path, "0" * 64)
            t1 = time.perf_counter()
            pd.read_parquet(path)
            write.append(t1 - t0)
            read.append(time.perf_counter() - t1)
    return min(write), min(read)


def estimate_seconds(spec, base, cores: int | None = None, *, text: str | None = None) -> float:
    """The estimated wall time [s] of the local path (see :func:`estimate`).

    ``cores`` is accepted for compatibility; the local path uses every core this
    process may run on. ``text`` is the sweep file's text (default: the spec's JSON form).
    """
    del cores
    if text is None:
        import tomli_w

        text = tomli_w.dumps(spec.model_dump(exclude_none=True))
    return estimate(spec, text, base)["seconds"]
