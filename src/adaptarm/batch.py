"""Many runs in one call, in parallel over the cores (threads running the compiled loop).

Every run goes through the same compiled loop as :func:`adaptarm.simulate`, on its own
arrays, so a batch result is bit for bit the result of running that config alone
(tested). The compiled loop releases the GIL (``nogil``), so a pool of Python threads
runs several at once, each thread taking the next run when it finishes one: no
parallel kernel of its own to compile (a Numba ``prange`` kernel over the runs cost
80 s of compilation on a cold cache, a second build of the whole loop; measured in
docs/benchmarks.md). Runs the compiled loop cannot take (``simulation.engine =
"python"``, the MuJoCo plant) run one after the other through :func:`adaptarm.simulate`.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor
from numbers import Integral

from adaptarm.engine import runs_compiled
from adaptarm.results import result_of_run
from adaptarm.simulate import compiled_loop, simulate

#: Most threads a batch may use: this machine's cores.
MOST_THREADS = os.cpu_count() or 1


def _advance(prepared, t_stop):
    """Run one prepared run to ``t_stop`` through the compiled loop (in a pool's thread)."""
    model, data, record, _ = prepared
    return compiled_loop(model, data, record, t_stop)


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
        Runs prepared and handed to the threads at once (>= 1; progress granularity).
    progress : callable, optional
        ``progress(done, total)`` in runs, after each chunk.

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
    from adaptarm.inputs import prepare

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
    with ThreadPoolExecutor(max_workers=int(threads or most)) as pool:
        for start in range(0, len(compiled), chunk):
            idx = compiled[start:start + chunk]
            t0 = time.perf_counter()
            prepared = [prepare(configs[i], lean=lean) for i in idx]
            # a loop not yet compiled is compiled once (Numba's compiler lock), whichever
            # thread asks first; a thread's exception comes out of the list
            stops = [configs[i].simulation.duration for i in idx]
            list(pool.map(_advance, prepared, stops))
            wall = (time.perf_counter() - t0) / max(len(idx), 1)
            for i, (_, data, record, meta) in zip(idx, prepared, strict=True):
                results[i] = result_of_run(configs[i], data, record, meta, wall, lean=lean)
            done += len(idx)
            if progress is not None:
                progress(done, len(configs))
    return results
