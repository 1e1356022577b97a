"""Whether a run's numbers are what they claim: the plant integration's own account.

The error-controlled integrators (:mod:`adaptarm.plants.integrators`) stop a run that
cannot meet its tolerance (status ``"stopped: the plant's integrator ..."``); a
fixed-step one (``simulation.integrator = "rk4"``) goes on, and :func:`plant_warnings`
reads, from the running metrics it kept, whether its step was stable and its error
estimate within the tolerance. A run that stopped early has its tracking and
estimation metrics undefined (:func:`undefined_when_stopped`), and one whose estimator
started at the truth and kept it says so (:func:`learning_warnings`).
"""

from __future__ import annotations

import numpy as np

from adaptarm.metrics import PLANT_METRICS

#: The metrics a run that stopped early keeps: how far it went and the plant
#: integrator's work over that part. Its tracking and estimation metrics (ise, iae,
#: max_abs_error, rms_error_after_tf, peak_torque, per joint too, final_param_error,
#: p_hat_final_*, param_error_*) are undefined: NaN (null in metrics.json), not the
#: sums over the samples it ran, which read as a run better than any that went on.
KEPT_WHEN_STOPPED = ("n_samples",) + PLANT_METRICS
#: The warning of a run whose estimator had nothing to learn.
NOTHING_TO_LEARN = ("estimator.p0 equals the true values of the unknowns, from t = 0 and "
                    "after every event: nothing to learn (the run is the controller with "
                    "its parameters known)")


def stopped_early(status: str) -> bool:
    """Whether a run's ``status`` says it stopped before its end (diverged, stopped)."""
    return status.startswith(("diverged", "stopped"))


def undefined_when_stopped(metrics: dict, status: str) -> dict:
    """``metrics`` (changed in place) with those of a stopped run made NaN.

    Every number but :data:`KEPT_WHEN_STOPPED`, when :func:`stopped_early`; a run
    that went to its end (``ok``, ``inaccurate: ...``) keeps them all.
    """
    if stopped_early(status):
        for key, value in metrics.items():
            if key not in KEPT_WHEN_STOPPED and isinstance(value, float):
                metrics[key] = float("nan")
    return metrics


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


def replay_intervals(result, *, samples=None, rtol: float = 1e-10, atol: float = 1e-12,
                     method: str = "DOP853") -> dict:
    """A run's plant checked interval by interval against an independent integration.

    From each recorded state (q_k, qd_k), the held torque tau_k over T_k is integrated
    again by SciPy's ``solve_ivp`` (``method``, ``rtol``, ``atol``) on dynamics that
    share no code with the run's plant: Pinocchio's ABA for URDF arms
    (:class:`adaptarm.plants.pinocchio.PinocchioPlant`), the general recursive planar
    kernels (:func:`adaptarm.robots.planar.forward_dynamics`) for planar ones; the true
    parameters are those in force at t_k (``robot.events`` applied).

    Parameters
    ----------
    result : SimulationResult
        A run with its record (not lean).
    samples : sequence of int, optional
        The intervals k to check (each needs sample k + 1); default: the first 20 and
        60 spread over the run.

    Returns
    -------
    dict
        ``q`` [rad] and ``qd`` [rad/s]: the largest differences found; ``samples``:
        those checked; ``q_k``, ``qd_k``: the difference at each.

    Raises
    ------
    ValueError
        For a lean result, or a run of fewer than two samples.
    """
    from scipy.integrate import solve_ivp

    if result.t is None:
        raise ValueError("replay_intervals: a lean result has no record to replay; run "
                         "without lean=True")
    last = len(result.t) - 1
    if last < 1:
        raise ValueError("replay_intervals: the run has fewer than two samples")
    if samples is None:
        samples = sorted(set(range(min(20, last))) | set(
            np.linspace(0, last - 1, min(60, last)).astype(int).tolist()))
    accel, pi_at = _independent_dynamics(result.config)
    n = result.q.shape[1]
    q_k, qd_k = [], []
    for k in samples:
        pi, tau = pi_at(result.t[k]), result.tau[k]

        def rhs(_t, x, pi=pi, tau=tau):
            return np.concatenate([x[n:], accel(pi, x[:n], x[n:], tau)])

        x0 = np.concatenate([result.q[k], result.qd[k]])
        ref = solve_ivp(rhs, (0.0, result.period[k]), x0, method=method, rtol=rtol,
                        atol=atol).y[:, -1]
        q_k.append(float(np.abs(ref[:n] - result.q[k + 1]).max()))
        qd_k.append(float(np.abs(ref[n:] - result.qd[k + 1]).max()))
    return {"q": max(q_k), "qd": max(qd_k), "samples": list(samples), "q_k": q_k,
            "qd_k": qd_k}


def _independent_dynamics(config):
    """``(accel(pi, q, qd, tau), pi_at(t))`` of a run's plant, by code the plant does not use."""
    from adaptarm.build import build_robot, is_urdf_arm

    rob = build_robot(config.robot)
    if is_urdf_arm(rob.arm):
        from adaptarm.plants.pinocchio import PinocchioPlant

        ref = PinocchioPlant(rob.arm, rob.coulomb, rob.eps)

        def accel(pi, q, qd, tau):
            out = np.empty(len(q))
            ref.forward_dynamics(pi, q, qd, tau, None, out)
            return out
    else:
        from adaptarm.robots import planar

        lengths, g = np.array(rob.arm.lengths, float), float(rob.arm.gravity)

        def accel(pi, q, qd, tau):
            return planar.forward_dynamics(lengths, g, rob.coulomb, rob.eps, pi, q, qd, tau)

    def pi_at(t):
        i = int(np.searchsorted(rob.event_times, t, side="right"))
        return rob.standard if i == 0 else rob.event_pis[i - 1]

    return accel, pi_at


def motion_warnings(config) -> list[str]:
    """A line for a run that ends before its reference moves (a file's first time later).

    ``config`` resolved. The run then tracks the held first point only: said, since the
    metrics would read as a motion tracked.
    """
    tr = config.trajectory
    if tr.point_to_point:
        return []
    from adaptarm.references import reference

    ref = reference(tr, len(tr.start_deg))
    start = float(ref.breaks[0]) if ref.breaks.size else 0.0
    if config.simulation.duration <= start:
        return [f"simulation.duration {config.simulation.duration:g} s ends before the "
                f"reference starts moving (its first time, {start:g} s): the run tracked "
                "its first point, held"]
    return []


def learning_warnings(meta) -> list[str]:
    """:data:`NOTHING_TO_LEARN` for an adaptive run whose ``p0`` is every truth it meets.

    ``meta`` is :func:`adaptarm.inputs.prepare`'s: the resolved ``config`` and the
    ``truths`` of the named unknowns from t = 0 and from each event.
    """
    config, truths = meta["config"], meta["truths"]
    if config.controller.kind == "computed-torque":  # no estimator: nothing to learn anyway
        return []
    p0 = config.estimator.p0
    if len(p0) == truths.shape[1] and all(row.tolist() == p0 for row in truths):
        return [NOTHING_TO_LEARN]
    return []
