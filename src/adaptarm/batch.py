"""Many runs in one call, in parallel over the cores (threads running the compiled loop).

Every run goes through the same compiled loop as :func:`adaptarm.simulate`, on its own
arrays, so a batch result is bit for bit the result of running that config alone
(tested). The compiled loop releases the GIL (``nogil``), so a pool of Python threads
runs several at once, each thread taking the next run when it finishes one and doing
all of it: its inputs, the loop, its result. A thread's Python work (about a tenth of
a short run) then overlaps the other threads' loops instead of stopping them all
(measured in docs/benchmarks.md); the inputs' pieces that the runs share (made of the
same settings sections) are made once (:class:`adaptarm.inputs.Memo`). No parallel
kernel of its own to compile (a Numba ``prange`` kernel over the runs cost 80 s of
compilation on a cold cache, a second build of the whole loop; measured in
docs/benchmarks.md). Runs the compiled loop cannot take (``simulation.engine =
"python"``, the MuJoCo plant) run one after the other through :func:`adaptarm.simulate`.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from numbers import Integral

from adaptarm.engine import runs_compiled
from adaptarm.inputs import Memo
from adaptarm.results import result_of_run
from adaptarm.simulate import compiled_loop, simulate

#: Most threads a batch may use: this machine's cores.
MOST_THREADS = os.cpu_count() or 1


def _run(config, lean: bool, memo):
    """One run through the compiled loop, inputs to result (in a pool's thread)."""
    from adaptarm.inputs import prepare

    t0 = time.perf_counter()
    model, data, record, meta = prepare(config, lean=lean, memo=memo)
    # a loop not yet compiled is compiled once (Numba's compiler lock), whichever
    # thread asks first
    compiled_loop(model, data, record, config.simulation.duration)
    wall = time.perf_counter() - t0
    return result_of_run(config, data, record, meta, wall, lean=lean)


def simulate_batch(configs, *, lean: bool = False, threads: int | None = None,
                   chunk: int = 256, progress=None) -> list:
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
        ``progress(done, total)`` in runs, every ``chunk`` runs finished and at the end.

    Returns
    -------
    list of SimulationResult

    Raises
    ------
    ValueError
        If ``threads`` or ``chunk`` is out of range, or an argument is of the wrong kind
        (:func:`adaptarm.engine.check_arguments`).
    """
    from adaptarm.engine import check_arguments

    most = MOST_THREADS
    if threads is not None and not (isinstance(threads, Integral) and 1 <= threads <= most):
        raise ValueError(f"threads: {threads!r}; allowed: an integer in [1, {most}]")
    if not (isinstance(chunk, Integral) and chunk >= 1):
        raise ValueError(f"chunk: {chunk!r}; allowed: an integer >= 1")
    try:
        configs = list(configs)
    except TypeError:
        raise ValueError(f"configs: a {type(configs).__name__}; allowed: a sequence of "
                         "adaptarm.Config") from None
    check_arguments(configs=configs, progress=progress, lean=lean)
    results: list = [None] * len(configs)
    compiled = [i for i, c in enumerate(configs) if runs_compiled(c)]
    for i, cfg in enumerate(configs):
        if not runs_compiled(cfg):
            results[i] = simulate(cfg, lean=lean)
    done = len(configs) - len(compiled)
    memo = Memo()  # the runs' structures made of the same sections, made once
    with ThreadPoolExecutor(max_workers=int(threads or most)) as pool:
        futures = {pool.submit(_run, configs[i], lean, memo): i for i in compiled}
        try:
            for future in as_completed(futures):
                results[futures[future]] = future.result()  # a run's exception comes out
                done += 1
                if progress is not None and (done % chunk == 0 or done == len(configs)):
                    progress(done, len(configs))
        except BaseException:
            for future in futures:  # the runs not begun; those running finish
                future.cancel()
            raise
    return results
