"""One run of a config: :func:`simulate`, the loop entered chunk by chunk.

The loop itself is :mod:`adaptarm.loop` (its sample's steps are listed there); which
engine runs it, compiled or interpreted while the compiled one builds, is
:func:`adaptarm.engine.plan`'s choice; the run's structures come from
:func:`adaptarm.inputs.prepare`, its result from
:func:`adaptarm.run_result.result_of_run`.
"""

from __future__ import annotations

import contextlib
import time

import numpy as np

from adaptarm.engine import check_arguments, handover, interim_model, plan
from adaptarm.enums import Status
from adaptarm.inputs import Memo, prepare
from adaptarm.run_result import result_of_run
from adaptarm.simulator import plant_of

#: Chunks a run's simulated time is cut into (the progress callback's granularity).
CHUNKS = 20
#: Without a progress callback, a compiled run takes a call of the loop per this many
#: samples (at most :data:`CHUNKS`): each call costs some 20 µs of Numba's dispatch, a
#: 1 s paper run 20 of them; between two, Ctrl-C stops the run.
CHUNK_SAMPLES = 100_000


#: The memo of single lean runs (:class:`adaptarm.inputs.Memo`: threads may share it).
_MEMO = Memo()


def chunks(config, how, progress) -> int:
    """How many calls of the loop a run is cut into (see :data:`CHUNK_SAMPLES`)."""
    if progress is not None or how.engine != "compiled":
        return CHUNKS  # the progress's granularity; an interpreted run's handover
    samples = config.simulation.duration / config.sampling.shortest()
    return int(min(CHUNKS, max(1, np.ceil(samples / CHUNK_SAMPLES))))


def simulate(config, *, progress=None, lean: bool = False):
    """Run one configuration.

    Parameters
    ----------
    config : Config
        The run.
    progress : callable, optional
        ``progress(done, total)``: simulated seconds so far and the run's duration,
        called as the run advances (see :mod:`adaptarm.progress`).
    lean : bool
        Keep only the metrics (no per-sample record): memory constant in the run's
        length; the metrics equal the full record's (tests/test_batch.py).

    Returns
    -------
    SimulationResult
        With no arrays in lean mode; ``engine`` says which engine ran (see
        :func:`adaptarm.engine.plan`), ``compile_time`` the seconds spent building or loading the
        compiled loop, ``wall_time`` the rest.
    """
    check_arguments(config, progress=progress, lean=lean)
    lean = bool(lean)
    t_start = time.perf_counter()
    # a lean run shares the model's pieces of the run before (and copies its data) where
    # their sections are the same: 0.1 ms of a 1 s paper run's 2 ms; a full record is
    # made anew (a copy of a long one would cost more than making it)
    model, data, record, meta = prepare(config, lean=lean, memo=_MEMO if lean else None)
    model = model._replace(plant=plant_of(config, model, meta["arm"]))
    args = (model, data, record, 0.0)
    t_compile = time.perf_counter()
    how = plan(config, model, args)  # compiled (loaded from the cache), or interpreted
    if how.building:  # interpreted while the compiled loop builds elsewhere
        model = interim_model(model, meta["arm"])
    if how.compiles_here:  # (a loop plan() found built or cached is loaded already)
        how.loop(model, data, record, 0.0)  # builds the compiled loop here; no sample
    compile_time = time.perf_counter() - t_compile
    duration = config.simulation.duration
    clock = data.controller.clock
    # the interpreted engine follows the compiled one's IEEE arithmetic (no warnings)
    parts = chunks(config, how, progress)
    with np.errstate(all="ignore") if how.engine == "python" else contextlib.nullcontext():
        for i in range(1, parts + 1):
            if model is args[0] and (rest := handover(how, args)):  # the build landed
                t_load = time.perf_counter()
                how = rest
                how.loop(model, data, record, 0.0)  # loads it from the cache
                compile_time += time.perf_counter() - t_load
            how.loop(model, data, record, duration * i / parts)
            if progress is not None:
                progress(min(duration, float(clock.t[0])), duration)
            if clock.status[0] != Status.OK:
                break
    wall = time.perf_counter() - t_start - compile_time
    return result_of_run(config, data, record, meta, wall, lean=lean, engine=how.engine,
                         compile_time=compile_time)
