"""Running (or resuming) a sweep into its folder: checks first, then chunks as they land."""

from __future__ import annotations

import contextlib
import time
from numbers import Integral
from pathlib import Path

from adaptarm.sweep.chunk import failed_chunk, run_chunk, spec_hash
from adaptarm.sweep.spec import chunks

#: Upper bound of a table row's size on disk (in the part and in metrics.parquet).
ROW_BYTES = 2048


def parse_keep(keep) -> int | None:
    """The K of ``--keep best:K`` (None when not given).

    Raises
    ------
    ValueError
        Naming ``--keep``, if it is not ``best:K`` with an integer K >= 1.
    """
    if keep is None:
        return None
    kind, _, count = str(keep).partition(":")
    if kind != "best" or not count.isdigit() or not 1 <= int(count) <= 10**6:
        raise ValueError(f"--keep {keep!r}: expected best:K with K in 1..1000000, e.g. "
                         "best:10")
    return int(count)


def check_cluster_options(scheduler, dask_local, require_tls: bool = False) -> str | None:
    """Check ``scheduler`` and ``dask_local``; returns the scheduler's full address.

    Raises
    ------
    ValueError
        Both given, ``dask_local`` not an integer in [1, 256], or a scheduler address
        that is malformed, plain TCP with ``require_tls``, or does not answer
        (:func:`~adaptarm.sweep.cluster.check_address`).
    """
    from adaptarm.sweep.cluster import check_address

    if scheduler is not None and dask_local is not None:
        raise ValueError("--scheduler and --dask-local: give one of them, not both")
    if dask_local is not None and not (isinstance(dask_local, Integral)
                                       and not isinstance(dask_local, bool)
                                       and 1 <= dask_local <= 256):
        raise ValueError(f"dask_local: {dask_local!r}; allowed: an integer in [1, 256]")
    return None if scheduler is None else check_address(scheduler, require_tls=require_tls)


#: metrics.parquet is combined from the parts as they land, at most this often [s] ...
COMBINE_EVERY_S = 2.0
#: ... and at least this many times its last cost apart (so it costs at most 1/(1+this)).
COMBINE_SPACING = 4.0


def _landed(out: Path, ci: int, df, digest: str) -> None:
    from adaptarm.sweep.store import part_path, write_part

    write_part(df, part_path(out, ci), digest)
    part_path(out, ci, failed=True).unlink(missing_ok=True)


def _compute(spec, text, base_toml, todo, out, digest, *, client, task, progress,
             finished, n_todo) -> dict:
    """Run the ``n_todo`` chunks of ``todo``, writing each as it lands.

    Returns the counts of chunks computed and failed.
    """
    from adaptarm.sweep.store import combine, part_path, write_part

    counts = {"computed": 0, "failed": 0}
    last, every = time.perf_counter(), COMBINE_EVERY_S

    def landed(ci, ids, df, reason):
        nonlocal last, every, finished
        if reason is None:
            _landed(out, ci, df, digest)
        else:
            write_part(failed_chunk(spec, ids, reason), part_path(out, ci, failed=True),
                       digest)
            counts["failed"] += 1
        counts["computed"] += 1
        finished += len(ids)
        if progress is not None:
            progress(finished, spec.n_runs)
        if time.perf_counter() - last > every:  # keep metrics.parquet current as we go
            t0 = time.perf_counter()
            combine(out)
            last = time.perf_counter()
            every = max(COMBINE_EVERY_S, COMBINE_SPACING * (last - t0))  # at most a fifth

    if client is not None:
        from adaptarm.sweep.cluster import stream

        for item in stream(client, task, lambda ci, ids: (text, base_toml, list(ids), True, 1),
                           todo):
            landed(*item)
    else:  # closed at once on an exception here too (Ctrl-C): its chunks stop
        with contextlib.closing(run_local(task, text, base_toml, todo, n_todo)) as items:
            for item in items:
                landed(*item)
    return counts


_DONE = object()  # posted by a chunk thread that found no chunk left


def run_local(task, text, base_toml, todo, n_todo: int):
    """Run the ``n_todo`` chunks of ``todo`` here, side by side; yield each as it ends.

    Up to one chunk a core (of the cores this process may run on) at once, each a
    batch of up to all the cores' threads, all of them sharing a slot a core, a run a slot
    (:func:`adaptarm.simulate_batch`'s ``slots``): the cores stay busy across the
    chunks' ends and in the last chunks, whatever the chunk size. ``task`` is called as
    ``task(text, base_toml, ids, True, cores, stop, slots)``. Yields ``(ci,
    ids, DataFrame or None, reason or None)`` in the caller's thread. On an exception
    there (Ctrl-C), the chunks in flight are stopped (``stop``) and their runs in
    flight end before it comes out; a second Ctrl-C leaves them to their (daemon)
    threads.
    """
    import queue
    import threading

    from adaptarm.batch import MOST_THREADS, join_started, next_posted

    cores = MOST_THREADS
    side = max(1, min(cores, n_todo))
    stop, slots = threading.Event(), threading.BoundedSemaphore(cores)
    pending, lock, news = iter(todo), threading.Lock(), queue.SimpleQueue()

    def work() -> None:
        while not stop.is_set():
            with lock:
                item = next(pending, None)
            if item is None:
                break
            ci, ids = item
            try:
                df, reason = task(text, base_toml, list(ids), True, cores, stop, slots), None
            except Exception as exc:  # noqa: BLE001 - recorded as the chunk's failure
                df, reason = None, f"{type(exc).__name__}: {exc}"[:500]
            except BaseException as exc:  # noqa: BLE001 - comes out in the caller's thread
                news.put(exc)
                return
            news.put((ci, ids, df, reason))
        news.put(_DONE)

    threads = [threading.Thread(target=work, name=f"adaptarm-sweep-{k}", daemon=True)
               for k in range(side)]
    try:
        for thread in threads:
            thread.start()
        ended = 0
        while ended < len(threads):
            item = next_posted(news, threads, lambda: "sweep: its chunk threads ended early")
            if item is _DONE:
                ended += 1
            elif isinstance(item, BaseException):
                raise item
            else:
                yield item
    finally:
        stop.set()
        join_started(threads)


def run_sweep(path, out_dir, *, scheduler: str | None = None, dask_local: int | None = None,
              keep: str | None = None, progress=None, task=None,
              require_tls: bool = False) -> dict:
    """Run (or resume) a sweep; returns a summary.

    Everything is checked before any run: the sweep file in full, ``keep``, the
    cluster options and the scheduler's address, the output folder (writable, free
    space, not another sweep's, no other writer: :func:`adaptarm.ownership.owned`, held
    to the end).

    Parameters
    ----------
    path : path
        The sweep file.
    out_dir : path
        Output folder; rerunning into the same folder computes only missing (and
        failed) chunks.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port`` or ``tls://host:port``):
        its workers run the pickled chunks this process sends (see
        :mod:`adaptarm.sweep.cluster`).
    dask_local : int, optional
        Start a local Dask cluster of this many single-threaded worker processes.
    keep : str, optional
        ``"best:K"``: rerun the K runs of lowest ISE in full and save ``runs/run-ID.nc``.
    progress : callable, optional
        ``progress(done, total)`` in runs.
    task : callable, optional
        The chunk function (default :func:`~adaptarm.sweep.chunk.run_chunk`; tests
        and instrumentation wrap it): called as ``task(text, base_toml, ids, lean,
        threads)`` on Dask, with ``stop`` and ``slots`` after them locally.
    require_tls : bool
        Refuse a scheduler address that is not ``tls://`` (and have Dask require
        encryption on every connection).

    Returns
    -------
    dict
        ``runs``, ``computed`` (chunks computed now), ``failed`` (of those, chunks that
        failed), ``table`` (DataFrame), ``kept`` (run ids), ``notes`` (part files
        computed again), ``out``.

    Raises
    ------
    ValueError
        With readable lines in ``args[0]``: a bad sweep file, option or folder.
    """
    from adaptarm.ownership import owned
    from adaptarm.sweep.load import load_spec
    from adaptarm.sweep.store import claim_folder, combine, finished_parts

    try:
        k = parse_keep(keep)
        address = check_cluster_options(scheduler, dask_local, require_tls)
        if address is not None:  # it answers, before the folder is taken
            from adaptarm.sweep.cluster import probe

            probe(address, require_tls=require_tls)
    except ValueError as exc:
        raise ValueError([str(exc)]) from None
    spec, text, base = load_spec(path)
    digest = spec_hash(text)
    meta = {"hash": digest, "runs": spec.n_runs, "chunk": spec.chunk, "sweep": text}
    with owned(out_dir, "sweep", need_bytes=2 * ROW_BYTES * spec.n_runs + _keep_bytes(base, k),
               what="the sweep's tables (and kept records)") as out:
        claim_folder(out, digest, meta)
        done, notes = finished_parts(out, spec, digest)
        todo = ((ci, ids) for ci, ids in chunks(spec) if ci not in done)
        n_todo = spec.n_chunks - len(done)
        finished = sum(len(spec.chunk_ids(ci)) for ci in done)
        if progress is not None:
            progress(finished, spec.n_runs)
        with _cluster(address, dask_local, require_tls) as client:
            counts = _compute(spec, text, base.to_toml(), todo, out, digest, client=client,
                              task=task or run_chunk, progress=progress, finished=finished,
                              n_todo=n_todo)
        table = combine(out)
        kept = _keep(spec, base, table, out, k) if k else []
    return {"runs": spec.n_runs, **counts, "table": table, "kept": kept, "notes": notes,
            "out": out}


@contextlib.contextmanager
def _cluster(address, dask_local, require_tls: bool = False):
    """A Dask client for the sweep (None for the local path), closed afterwards."""
    if not (address or dask_local):
        yield None
        return
    from adaptarm.sweep.cluster import connect

    try:
        client, cluster = connect(scheduler=address, dask_local=dask_local,
                                  require_tls=require_tls)
    except ValueError as exc:
        raise ValueError([str(exc)]) from None
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _keep_bytes(base, k) -> float:
    from adaptarm.fileio import record_bytes

    return k * record_bytes(base) if k else 0.0


def _keep(spec, base, table, out: Path, k: int) -> list[int]:
    from adaptarm.netcdf_io import write_netcdf
    from adaptarm.simulate import simulate
    from adaptarm.sweep.spec import run_values

    if table is None or "ise" not in table:
        return []
    ok = table[table["status"] == "ok"] if "status" in table else table
    ids = ok.nsmallest(k, "ise")["run_id"].astype(int).tolist()
    (out / "runs").mkdir(exist_ok=True)
    for rid in ids:
        write_netcdf(simulate(base.with_changes(run_values(spec, rid))).to_dataset(),
                     out / "runs" / f"run-{rid}.nc")
    return ids


def sweep_meta(out: Path) -> dict:
    """A finished sweep folder's ``sweep.json`` (a clear error when absent or corrupt)."""
    from adaptarm.sweep.store import SweepFolderError, read_meta

    meta = read_meta(Path(out))
    if meta is None or "sweep" not in meta:
        raise SweepFolderError([f"DIR {out}: holds no sweep (no usable sweep.json)"])
    return meta

