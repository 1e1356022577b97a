"""Many runs in one call, in parallel over the cores (Numba ``prange``).

Every run goes through the same compiled loop as :func:`adaptarm.simulate`, on its own
arrays, so a batch result is bit for bit the result of running that config alone
(tested). Runs of different compiled types (a planar and a URDF arm) go to separate
parallel calls. Runs the compiled loop cannot take (``simulation.engine = "python"``,
the MuJoCo plant) run one after the other through :func:`adaptarm.simulate`.
"""

from __future__ import annotations

import time
from numbers import Integral

import numpy as np
from numba import njit, prange, typeof

from adaptarm.engine import runs_compiled
from adaptarm.results import result_of_run
from adaptarm.simulate import compiled_loop, simulate
from adaptarm.structures import Run


@njit(parallel=True, cache=True, error_model="numpy")
def _run_parallel(runs, t_stops):
    for i in prange(len(runs)):
        run = runs[np.int64(i)]  # prange's index is unsigned; the list wants a signed one
        compiled_loop(run.model, run.data, run.record, t_stops[i])


def _same_types(prepared) -> list[list[int]]:
    """Indices of the prepared runs grouped by their compiled type (one parallel call each)."""
    groups: dict = {}
    for j, (model, data, record, _) in enumerate(prepared):
        groups.setdefault(typeof(Run(model, data, record)), []).append(j)
    return list(groups.values())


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
        Numba threads for this call, in [1, ``numba.config.NUMBA_NUM_THREADS``]
        (default: Numba's, i.e. all cores).
    chunk : int
        Runs handed to the parallel kernel at once (>= 1; progress granularity).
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
    from numba import config as numba_config
    from numba import get_num_threads, set_num_threads
    from numba.typed import List

    from adaptarm.engine import check_arguments
    from adaptarm.inputs import prepare

    most = numba_config.NUMBA_NUM_THREADS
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
    before = get_num_threads()
    if threads is not None:
        set_num_threads(int(threads))
    try:
        done = len(configs) - len(compiled)
        for start in range(0, len(compiled), chunk):
            idx = compiled[start:start + chunk]
            t0 = time.perf_counter()
            prepared = [prepare(configs[i], lean=lean) for i in idx]
            stops = np.array([configs[i].simulation.duration for i in idx])
            for members in _same_types(prepared):  # a planar and a URDF arm, say
                runs = List()
                for j in members:
                    runs.append(Run(*prepared[j][:3]))
                _run_parallel(runs, stops[members])
            wall = (time.perf_counter() - t0) / max(len(idx), 1)
            for i, (_, data, record, meta) in zip(idx, prepared, strict=True):
                results[i] = result_of_run(configs[i], data, record, meta, wall, lean=lean)
            done += len(idx)
            if progress is not None:
                progress(done, len(configs))
    finally:
        set_num_threads(before)
    return results
