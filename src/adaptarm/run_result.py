"""A run's result from its structures once the loop has finished (lean or recorded).

The one place a :class:`~adaptarm.results.SimulationResult` is made from a run's
:class:`~adaptarm.structures.Data` and :class:`~adaptarm.structures.Recording`:
:func:`adaptarm.simulate` and :func:`adaptarm.simulate_batch` both call it.
"""

from __future__ import annotations

import numpy as np

from adaptarm.accuracy import (
    learning_warnings,
    motion_warnings,
    plant_warnings,
    undefined_when_stopped,
)
from adaptarm.enums import STATUS_MESSAGES, Status
from adaptarm.metrics import information_of, metrics_from_accumulators
from adaptarm.results import SimulationResult
from adaptarm.structures import SCALAR_VARS


def result_of_run(config, data, record, meta, wall: float, *, lean: bool,
                  engine: str = "compiled", compile_time: float = 0.0):
    """The :class:`SimulationResult` of a run's structures once the loop has finished.

    ``data`` and ``record`` as :func:`adaptarm.inputs.prepare` made them (and the loop
    advanced them), ``meta`` its dict, ``wall`` the seconds the run took (without
    ``compile_time``, the seconds spent building or loading the compiled loop), and
    ``engine`` the engine that ran it.
    """
    ctl = data.controller
    # Python numbers in one call (a record's field access costs a microsecond)
    clock = dict(zip(ctl.clock.dtype.names, ctl.clock.view(np.ndarray).tolist()[0], strict=True))
    count = clock["k"]
    status = STATUS_MESSAGES[Status(clock["status"])]
    if status != "ok":
        status += f" at t={clock['t']:.6g} s"
    total = dict(zip(data.metrics.total.dtype.names,
                     data.metrics.total.view(np.ndarray).tolist()[0], strict=True))
    found = plant_warnings(meta["config"].simulation, total)  # the run's own, not a replay
    # the robot's (a URDF read with changes: urdf_select), the plant's integration's,
    # and the estimator's (nothing to learn)
    warnings = (list(getattr(meta["arm"], "warnings", ())) + [whole for _, whole in found]
                + learning_warnings(meta) + motion_warnings(meta["config"]))
    if found and status == "ok":
        status = "inaccurate: " + found[0][0]
    information = information_of(data.metrics)
    common = dict(config=meta["config"], param_names=meta["unknown"], p_true=meta["p_true"],
                  status=status, wall_time=wall, final_p_hat=ctl.p_hat.copy(),
                  engine=engine, compile_time=compile_time, warnings=tuple(warnings),
                  information=information)
    if lean:
        metrics = metrics_from_accumulators(
            data.metrics, samples=count, p_final=ctl.p_hat, p_true=meta["p_true"],
            param_names=meta["unknown"], information=information)
        undefined_when_stopped(metrics, status)
        metrics.update(wall_time_s=float(wall), compile_time_s=float(compile_time),
                       engine=engine, status=status, warnings=list(warnings),
                       name=config.name)
        return SimulationResult(_metrics=metrics, **common)
    arrays = {name: getattr(record, name)[:count]
              for name in ("t", "q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "p_hat")}
    for name in SCALAR_VARS:
        arrays[name] = np.array(record.scalars[name][:count])
    arrays["f"] = record.f[:count] if record.f.shape[0] else None
    return SimulationResult.from_arrays(arrays, **common)

