"""``--dry-run``: the sweep's wall time from a short calibration on this machine.

The calibration runs a few of the sweep's own runs (spread over its run ids, so over
its axes) through the chunk function the sweep uses, in this process:

1. one run, twice: the first pays the loading (or compiling) of the compiled loop,
   the second is warm;
2. up to :data:`MAX_BATCHES` batches of up to one chunk of sampled runs each, as the
   sweep would run them one run at a time (a Dask worker's chunk; locally the runs of
   the chunks side by side share the cores, a run a core), as many as fit the time
   budget;
3. the writing and reading of one chunk's table (the part file, and its share of
   metrics.parquet);
4. for Dask, one chunk in a fresh Python process: a worker's import and loading of the
   compiled loop, which every worker pays (at once, on the cores they share).

Runs of more than :data:`CALIBRATION_SAMPLES` samples are timed cut to that many (the
base's duration shortened, where no axis sweeps it) and their times scaled up.

The estimate is then: loading + chunks x (time of a chunk + its files), the chunks
divided over this machine's cores (local) or the Dask workers (at most the cores they
share here), plus a cluster's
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
#: Most calibration batches (of up to a chunk each).
MAX_BATCHES = 8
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
    k = int(min(size, max(1, budget_s / max(t_warm, 1e-6))))
    guess = t_warm * k
    batches = int(min(MAX_BATCHES, spec.n_chunks, max(1, budget_s / max(guess, 1e-6))))
    ids = _spread(spec.n_runs, k * batches)
    times, frames = [], []
    for b in range(batches):
        df, t = _timed(task, text, base_toml, ids[b::batches], True, threads)
        times.append(t / len(ids[b::batches]))
        frames.append(df)
    per_run = float(np.mean(times)) * cut  # (the loading, t_first - t_warm, is not cut)
    io = min(_io_seconds(frames[0], size) for _ in range(2))
    chunk_s = per_run * size + (TASK_OVERHEAD_S if workers else 0.0)
    # locally every run takes a free core, whichever chunk it is of; on Dask a chunk a
    # worker (each worker's chunks one after the other)
    parallel = min(workers, cores, spec.n_chunks) if workers else min(cores, spec.n_runs)
    load = max(0.0, t_first - t_warm)
    if workers:  # each worker is a fresh process: it pays the loading whatever we did here
        cold = _cold_start(text, base_toml, first) - t_warm
        load = max(load, cold) * workers / parallel
    n_chunks = spec.n_chunks
    seconds = load + n_chunks * chunk_s / parallel + n_chunks * io
    if workers and local_cluster:
        seconds += CLUSTER_START_S + WORKER_START_S * workers
    statuses = [str(s) for f in frames if "status" in f for s in f["status"]]
    invalid = sum(s.startswith("invalid") for s in statuses)
    return {"seconds": seconds, "load_s": load, "run_s": per_run, "chunk_s": chunk_s,
            "io_s": io, "parallel": parallel, "calibrated": len(ids) + 2, "invalid": invalid,
            "sampled": len(ids)}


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


def _io_seconds(df, size: int) -> float:
    """Writing one chunk's part, and reading it back (for metrics.parquet) [s]."""
    import pandas as pd

    from adaptarm.sweep.store import write_part

    reps = max(1, -(-size // max(len(df), 1)))
    frame = pd.concat([df] * reps, ignore_index=True).iloc[:size]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chunk-00000.parquet"
        t0 = time.perf_counter()
        write_part(frame, path, "0" * 64)
        pd.read_parquet(path)
        return time.perf_counter() - t0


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
