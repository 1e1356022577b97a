"""Many runs in one call, in parallel over the cores (threads running the compiled loop).

Every run goes through the same compiled loop as :func:`adaptarm.simulate`, on its own
arrays, so a batch result is bit for bit the result of running that config alone
(tested). The compiled loop releases the GIL (``nogil``), so a pool of Python threads
runs several at once, each thread taking the next run when it finishes one and doing
all of it: its inputs, the loop, its result. A thread's Python work (a few percent
of a short run) then overlaps the other threads' loops instead of stopping them all
(measured in docs/benchmarks.md); the inputs' pieces that the runs share (made of the
same settings sections) are made once, and a lean run's data and record are the buffer
of a run of the same sections finished before, reset (:class:`adaptarm.inputs.Memo`).
No parallel kernel of its own to compile (a Numba ``prange`` kernel over the runs cost 80 s of
compilation on a cold cache, a second build of the whole loop; measured in
docs/benchmarks.md). Runs the compiled loop cannot take (``simulation.engine =
"python"``, the MuJoCo plant) run one after the other through :func:`adaptarm.simulate`.
"""

from __future__ import annotations

import contextlib
import os
import queue
import threading
import time
from numbers import Integral

from adaptarm.engine import runs_compiled
from adaptarm.inputs import Memo
from adaptarm.loop import compiled_loop
from adaptarm.run_result import result_of_run
from adaptarm.simulate import simulate


class BatchStopped(Exception):
    """:func:`simulate_batch` ended early: its ``stop`` event was set."""

    @classmethod
    def at(cls, done: int, total: int) -> BatchStopped:
        """The exception of a batch stopped with ``done`` of its ``total`` runs done."""
        return cls(f"simulate_batch: stopped with {done} of {total} runs done")


_STOPPED = object()  # posted by a thread that saw the stop event

#: Most threads a batch may use: the cores this process may run on.
MOST_THREADS = (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                else os.cpu_count()) or 1


def _run(config, lean: bool, memo):
    """One run through the compiled loop, inputs to result (in a pool's thread)."""
    from adaptarm.inputs import prepare

    t0 = time.perf_counter()
    model, data, record, meta = prepare(config, lean=lean, memo=memo)
    # a loop not yet compiled is compiled once (Numba's compiler lock), whichever
    # thread asks first
    compiled_loop(model, data, record, config.simulation.duration)
    wall = time.perf_counter() - t0
    result = result_of_run(config, data, record, meta, wall, lean=lean)
    if lean:  # the result keeps copies only: the next run may take the structures
        memo.release(data)
    return result


class _Pool:
    """What a batch's threads share: the runs left, the results, the runs done."""

    def __init__(self, configs, todo, results, *, lean, done, chunk, stop_event, slots):
        self.configs, self.results, self.lean, self.chunk = configs, results, lean, chunk
        self.stop_event, self.slots = stop_event, slots
        self.todo = iter(todo)
        self.done, self.total = done, len(configs)
        self.lock = threading.Lock()
        self.memo = Memo(lend=True)  # pieces of the same sections made once; buffers lent
        self.news = queue.SimpleQueue()  # runs done at each chunk's end; a failure
        self.stop = False

    def work(self) -> None:
        """A thread's part: the next run not begun, until none is left or one failed."""
        slot = self.slots or contextlib.nullcontext()  # shared with other batches
        while not self.stop:
            with slot:  # a run a slot
                if not self._next():
                    return

    def _next(self) -> bool:
        """Run the next run not begun; False when there is none or the batch stops."""
        if self.stop_event is not None and self.stop_event.is_set():
            self.news.put(_STOPPED)
            return False
        with self.lock:
            i = next(self.todo, None)
        if i is None or self.stop:
            return False
        try:
            self.results[i] = _run(self.configs[i], self.lean, self.memo)
        except BaseException as exc:  # noqa: BLE001 (handed to the caller's thread)
            self.stop = True
            exc.add_note(f"in simulate_batch's run configs[{i}] "
                         f"(name {self.configs[i].name!r})")
            self.news.put(exc)
            return False
        with self.lock:  # in order: progress never goes back
            self.done += 1
            if self.done % self.chunk == 0 or self.done == self.total:
                self.news.put(self.done)
        return True


def simulate_batch(configs, *, lean: bool = False, threads: int | None = None,
                   chunk: int = 256, progress=None, stop=None, slots=None) -> list:
    """Run many configurations; returns one result per config, in order.

    Parameters
    ----------
    configs : sequence of Config
        The runs.
    lean : bool
        Keep only each run's metrics (see :func:`adaptarm.simulate`).
    threads : int, optional
        Threads running runs at once, in [1, :data:`MOST_THREADS`] (the cores;
        default: all).
    chunk : int
        Runs between two calls of ``progress`` (>= 1).
    progress : callable, optional
        ``progress(done, total)`` in runs, every ``chunk`` runs finished and at the end,
        from the caller's thread.
    stop : threading.Event, optional
        Set from another thread, it stops the batch: a thread takes no run once it
        sees it, and the call raises :class:`BatchStopped` once the runs in flight end.
    slots : threading.Semaphore, optional
        Shared with other batches running at once: each run holds one slot while it
        runs, so that together they run as many runs at once as it has slots (a local
        sweep's chunks share the cores this way).

    Returns
    -------
    list of SimulationResult

    Raises
    ------
    ValueError
        If ``threads`` or ``chunk`` is out of range, or an argument is of the wrong kind
        (:func:`adaptarm.engine.check_arguments`).

    Notes
    -----
    A run's exception (with a note naming its config), or one of ``progress``
    (Ctrl-C's ``KeyboardInterrupt`` too), stops the batch and comes out: the runs not
    begun are not run, and the runs in flight finish first, as a compiled run cannot
    be stopped midway (a second Ctrl-C leaves them to their threads at once).
    """
    configs = _checked(configs, threads=threads, chunk=chunk, progress=progress, lean=lean)
    lean = bool(lean)
    results: list = [None] * len(configs)
    total, done = len(configs), 0
    compiled = []
    for i, cfg in enumerate(configs):
        if runs_compiled(cfg):
            compiled.append(i)
            continue
        if stop is not None and stop.is_set():
            raise BatchStopped.at(done, total)
        results[i] = simulate(cfg, lean=lean)  # one after the other (module docstring)
        done += 1
        if progress is not None and (done % chunk == 0 or done == total):
            progress(done, total)
    if compiled:
        pool = _Pool(configs, compiled, results, lean=lean, done=done, chunk=chunk,
                     stop_event=stop, slots=slots)
        _run_pool(pool, min(int(threads or MOST_THREADS), len(compiled)), progress)
    return results


def _run_pool(pool, threads: int, progress) -> None:
    """Run ``pool``'s runs on ``threads`` threads; progress and failures as documented."""
    workers = []
    try:
        for k in range(threads):
            workers.append(threading.Thread(target=pool.work, name=f"adaptarm-batch-{k}",
                                            daemon=True))
            workers[-1].start()
        while (news := _next_news(pool, workers)) != pool.total:
            if progress is not None:
                progress(news, pool.total)
        if progress is not None:
            progress(pool.total, pool.total)
    except BaseException as exc:
        pool.stop = True  # the runs not begun are not; those running finish
        join_started(workers)
        _note_other_failures(exc, pool)
        raise
    for worker in workers:  # all done: a Ctrl-C here still comes out
        worker.join()


def _checked(configs, *, threads, chunk, progress, lean) -> list:
    """The configs as a list, once :func:`simulate_batch`'s arguments are checked.

    A ValueError names the first wrong one.
    """
    from adaptarm.config import Config
    from adaptarm.engine import check_arguments

    def integer(x):
        return isinstance(x, Integral) and not isinstance(x, bool)

    most = MOST_THREADS
    if threads is not None and not (integer(threads) and 1 <= threads <= most):
        raise ValueError(f"threads: {threads!r}; allowed: an integer in [1, {most}]")
    if not (integer(chunk) and chunk >= 1):
        raise ValueError(f"chunk: {chunk!r}; allowed: an integer >= 1")
    try:
        if isinstance(configs, (Config, dict, str, bytes)):
            raise TypeError
        configs = list(configs)
    except TypeError:
        raise ValueError(f"configs: a {type(configs).__name__}; allowed: a sequence of "
                         "adaptarm.Config (a list of one for one run)") from None
    check_arguments(configs=configs, progress=progress, lean=lean)
    return configs


def next_posted(news: queue.SimpleQueue, threads, gone):
    """The next item the (daemon) ``threads`` post to ``news``, in the caller's thread.

    Waits a second at a time, so that a Ctrl-C comes through; when every thread has
    ended with nothing posted, raises ``RuntimeError(gone())``, never hangs.
    """
    while True:
        try:
            return news.get(timeout=1.0)
        except queue.Empty:
            if any(thread.is_alive() for thread in threads):
                continue
            try:  # they may have posted just before ending
                return news.get_nowait()
            except queue.Empty:
                raise RuntimeError(gone()) from None


def join_started(threads) -> None:
    """Wait for the ``threads`` started, after an exception.

    A (second) Ctrl-C stops the waiting: they are daemon threads.
    """
    try:
        for thread in threads:
            if thread.ident is not None:
                thread.join()
    except KeyboardInterrupt:
        pass


def _next_news(pool, workers):
    """The next runs-done count the pool posts; a run's exception is raised."""
    news = next_posted(pool.news, workers, lambda: "simulate_batch: its threads ended "
                       f"with runs not done ({pool.done} of {pool.total})")
    if news is _STOPPED:
        raise BatchStopped.at(pool.done, pool.total)
    if isinstance(news, BaseException):
        raise news  # a run's exception comes out
    return news


def _note_other_failures(exc: BaseException, pool) -> None:
    """Add to ``exc`` a note for each other run that failed (their threads have ended)."""
    while True:
        try:
            news = pool.news.get_nowait()
        except queue.Empty:
            return
        if isinstance(news, BaseException) and news is not exc:
            exc.add_note(f"another run failed too: {type(news).__name__}: {news}")
