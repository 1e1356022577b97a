"""Whether a run's numbers are what they claim: the plant integration's own account.

The error-controlled integrators (:mod:`adaptarm.plants.integrators`) stop a run that
cannot meet its tolerance (status ``"stopped: the plant's integrator ..."``); a
fixed-step one (``simulation.integrator = "rk4"``) goes on, and :func:`plant_warnings`
reads, from the running metrics it kept, whether its step was stable and its error
estimate within the tolerance.
"""

from __future__ import annotations

import numpy as np


def plant_warnings(sim, total: dict) -> list[tuple[str, str]]:
    """What a run's plant integration may have got wrong: ``(short, whole)`` lines, or none.

    ``sim`` is the run's ``simulation`` section, ``total`` its running metrics
    (:data:`~adaptarm.structures.METRICS_TOTAL`, as a dict). Only a fixed-step
    integrator (``rk4``) can go on past such a problem: the error-controlled ones stop
    the run instead (status ``"stopped: the plant's integrator ..."``). The short form
    goes into the status (``"inaccurate: <short>"``), the whole one into the warnings.
    """
    from adaptarm.plants.integrators import RK4_STABILITY

    out = []
    if sim.integrator != "rk4":
        return out
    fix = (f"use simulation.integrator = 'auto' (error-controlled), or more "
           f"simulation.substeps than {sim.substeps}")
    if total["t_stiff"] < np.inf:
        out.append(("the plant's RK4 step is unstable",
                    f"the plant's RK4 step is unstable from t={total['t_stiff']:.6g} s: h "
                    f"lambda up to {total['plant_stiffness']:.3g}, where RK4 is stable up to "
                    f"{RK4_STABILITY:.3g}, so its motion is not the arm's; {fix}"))
    if total["t_error"] < np.inf:
        out.append(("the plant's RK4 error is beyond the tolerance",
                    f"the plant's RK4 local error estimate reaches "
                    f"{total['plant_error']:.3g} times the tolerance (simulation.rtol = "
                    f"{sim.rtol:g}, atol = {sim.atol:g}) from t={total['t_error']:.6g} s; "
                    f"{fix}"))
    return out
