"""A run's metrics: from the full record, or accumulated sample by sample (lean runs).

Errors ``e = q_ref - q`` [rad]; per joint ``j`` (suffix ``_jN``) and in total:
``ise = sum e_k^2 T_k`` [rad^2 s], ``iae = sum |e_k| T_k`` [rad s], ``max_abs_error``
[rad], ``rms_error_after_tf`` [rad], ``peak_torque`` = max |tau| [N m];
``final_param_error`` (relative) and the per-parameter estimates and errors;
``n_samples``. The lean accumulators give the same numbers as the record
(tests/test_batch.py).
"""

from __future__ import annotations

import math

import numpy as np

from adaptarm.enums import Integrator
from adaptarm.jit import inline_kernel
from adaptarm.plants.integrators import RK4_STABILITY
from adaptarm.structures import METRICS_JOINT, METRICS_TOTAL, Metrics, records

#: Metrics that time a run (they vary from run to run; every other metric is
#: deterministic for a config).
TIMING = ("wall_time_s", "compile_time_s")


#: The first window of the regressor's condition [s] (``regressor_condition_1s``).
FIRST_WINDOW = 1.0


def metric_accumulators(n: int, r: int) -> Metrics:
    """Zeroed running metrics of an n-joint run with r estimated parameters."""
    return Metrics(records(METRICS_JOINT, n), records(METRICS_TOTAL, t_error=np.inf,
                                                      t_stiff=np.inf), np.zeros((2, r, r)))


@inline_kernel
def accumulate_information(metrics, w, t):
    """Add the rows of the estimator's regressor W_k (n, r) at ``t`` to the information.

    ``information[0] += W^T W`` (upper triangle); at the first ``t`` >= FIRST_WINDOW
    the sum so far is kept as ``information[1]``, the first window's.
    """
    total = metrics.total[0]
    info = metrics.information
    if total.window_closed == 0.0 and t >= FIRST_WINDOW:
        for a in range(info.shape[1]):
            for b in range(a, info.shape[2]):
                info[1, a, b] = info[0, a, b]
        total.window_closed = 1.0
    n, r = w.shape
    for i in range(n):
        for a in range(r):
            wa = w[i, a]
            if wa != 0.0:
                for b in range(a, r):
                    info[0, a, b] += wa * w[i, b]


def information_of(metrics) -> np.ndarray:
    """The run's information (2, r, r), full matrices.

    The first window's is the run's where the run ended before it (nothing came after).
    """
    info = metrics.information.copy()
    if metrics.total[0].window_closed == 0.0:
        info[1] = info[0]
    return np.triu(info) + np.transpose(np.triu(info, 1), (0, 2, 1))


def regressor_conditions(information) -> dict:
    """``regressor_condition`` and ``regressor_condition_1s`` from the information (2, r, r).

    The condition number of the stacked regressor, ``sqrt(lambda_max / lambda_min)`` of
    its information matrix: inf where the smallest eigenvalue is below
    ``r eps lambda_max`` (a direction the motion never excited, to the precision the
    sum keeps: a condition beyond about 1e7 reads as inf), NaN where no regressor was
    formed (:func:`information_of` gives it).
    """
    return {"regressor_condition": _condition(information[0]),
            "regressor_condition_1s": _condition(information[1])}


def _condition(gram) -> float:
    r = gram.shape[0]
    if r == 0 or not np.any(gram):
        return float("nan")
    lam = np.linalg.eigvalsh(gram)
    top = lam[-1]
    if not np.isfinite(top) or lam[0] <= r * np.finfo(float).eps * top:
        return float("inf")
    return float(np.sqrt(top / lam[0]))


@inline_kernel
def accumulate_metrics(metrics, q_ref, x, tau, period, after_tf):
    """Add sample k to the running metrics (the lean record's only memory).

    Per joint (``metrics.joints``): sum e^2 T, sum |e| T, max |e|, sum e^2 after t_f,
    max |tau|; over the joints (``metrics.total``): max |e|, sum ||e||^2 after t_f,
    samples after t_f, max |tau|. ``x`` is the true plant state (2n,), ``tau`` the
    torque held over the sample (n,).
    """
    total = metrics.total[0]
    sq_norm = 0.0
    for j in range(q_ref.shape[0]):
        joint = metrics.joints[j]
        e = q_ref[j] - x[j]
        a = abs(e)
        joint.ise += e * e * period
        joint.iae += a * period
        if a > joint.peak:
            joint.peak = a
        if a > total.peak:
            total.peak = a
        if after_tf:
            joint.sq_after += e * e
        sq_norm += e * e
        u = abs(tau[j])
        if u > joint.tau_peak:
            joint.tau_peak = u
        if u > total.tau_peak:
            total.tau_peak = u
    if after_tf:
        total.sq_after += sq_norm
        total.n_after += 1.0


@inline_kernel
def accumulate_plant(metrics, out, t, integrator):
    """Add the plant integrator's work and estimates over [t_k, t_k + T_k) (``out``).

    Sums the steps, evaluations and implicit steps; keeps the largest normalized error
    estimate and stiffness estimate, and the first ``t`` where the error estimate
    exceeded 1 (the tolerance) or, for fixed-step RK4, ``h lambda`` exceeded its
    stability limit (:data:`adaptarm.plants.integrators.RK4_STABILITY`).
    """
    total = metrics.total[0]
    total.plant_steps += out.plant_steps
    total.plant_evals += out.plant_evals
    total.plant_implicit += out.plant_implicit
    if out.plant_error > total.plant_error:
        total.plant_error = out.plant_error
    if out.plant_stiffness > total.plant_stiffness:
        total.plant_stiffness = out.plant_stiffness
    if out.plant_error > 1.0 and t < total.t_error:
        total.t_error = t
    if integrator == Integrator.RK4 and out.plant_stiffness > RK4_STABILITY and \
            t < total.t_stiff:
        total.t_stiff = t


def metrics_from_accumulators(metrics, *, samples, p_final, p_true, param_names,
                              information) -> dict:
    """The :func:`compute_metrics` dict from running metrics (lean mode).

    ``information``: :func:`information_of` the same metrics (made once, for the result
    too).
    """
    out: dict = {}
    # Python numbers in one call each (a record's field access costs a microsecond)
    joints = metrics.joints.view(np.ndarray).tolist()  # per joint, METRICS_JOINT's order
    (peak, sq_after, after, tau_peak, steps, evals, implicit, error, stiffness, _,
     _, _) = metrics.total.view(np.ndarray).tolist()[0]
    nan = float("nan")
    out["ise"] = float(sum(j[0] for j in joints))
    out["iae"] = float(sum(j[1] for j in joints))
    out["max_abs_error"] = peak if samples else nan
    out["rms_error_after_tf"] = math.sqrt(sq_after / after) if after else nan
    out["peak_torque"] = tau_peak if samples else nan
    for i, (ise, iae, j_peak, j_sq_after, j_tau_peak) in enumerate(joints):
        s = f"_j{i + 1}"
        out["ise" + s] = ise
        out["iae" + s] = iae
        out["max_abs_error" + s] = j_peak if samples else nan
        out["rms_error_after_tf" + s] = math.sqrt(j_sq_after / after) if after else nan
        out["peak_torque" + s] = j_tau_peak if samples else nan
    out.update(_parameter_metrics(p_final, p_true, param_names))
    out.update(plant_metrics(steps, evals, implicit, error, stiffness, samples))
    out.update(regressor_conditions(information))
    out["n_samples"] = int(samples)
    return out


#: The plant integrator's metrics (:func:`plant_metrics`), in order.
PLANT_METRICS = ("plant_steps_per_sample", "plant_evals_per_sample",
                 "plant_implicit_fraction", "plant_error_max", "plant_stiffness_max")


def plant_metrics(steps, evals, implicit, error, stiffness, samples) -> dict:
    """The plant integrator's work and accuracy over a run of ``samples`` intervals.

    ``plant_steps_per_sample`` and ``plant_evals_per_sample`` (forward-dynamics
    evaluations) on average, ``plant_implicit_fraction`` of the steps taken by the
    implicit method, ``plant_error_max`` the largest local error estimate of a step
    over its tolerance (<= 1: within ``simulation.rtol``/``atol``; for ``rk4``, which
    does not control it, it may be larger) and ``plant_stiffness_max`` the largest
    stiffness estimate ``h lambda`` of a step (RK4 is unstable above 2.79). NaN
    without samples.
    """
    if not samples:
        return dict.fromkeys(PLANT_METRICS, float("nan"))
    return {"plant_steps_per_sample": float(steps) / samples,
            "plant_evals_per_sample": float(evals) / samples,
            "plant_implicit_fraction": float(implicit) / float(steps) if steps else 0.0,
            "plant_error_max": float(error), "plant_stiffness_max": float(stiffness)}


def _parameter_metrics(p_final, p_true, param_names) -> dict:
    out = {}
    p_true = np.asarray(p_true, float)
    scale = np.linalg.norm(p_true)  # relative; absolute when the truth is 0 (no payload)
    out["final_param_error"] = float(np.linalg.norm(p_final - p_true) / (scale if scale > 0
                                                                        else 1.0))
    for name, ph, pt in zip(param_names, p_final, p_true, strict=True):
        out[f"p_hat_final_{name}"] = float(ph)
        out[f"param_error_{name}"] = float(abs(ph - pt) / abs(pt)) if pt != 0 else float(abs(ph))
    return out


def compute_metrics(*, t, q, q_ref, tau, period, p_final, p_true, param_names,
                    t_f, plant=None, information=None) -> dict:
    """Tracking and estimation metrics of a run (flat dict, JSON-ready).

    Errors ``e = q_ref - q`` [rad]. Per joint ``j`` (1-based suffix ``_jN``) and in
    total (sum over joints for integrals, max over joints for the peak):
    ``ise = sum e_k^2 T_k`` [rad^2 s], ``iae = sum |e_k| T_k`` [rad s],
    ``max_abs_error`` [rad], ``rms_error_after_tf`` [rad] over samples with t_k >= t_f
    (total: RMS of the error vector's norm), ``peak_torque`` = max |tau_k| [N m] of the
    torques ``tau`` (samples, n) held. ``final_param_error`` is
    ``||P_hat_final - P|| / ||P||`` after the last update (``||P_hat_final||`` when
    P = 0), with per-parameter relative errors (absolute where the truth is 0).
    ``plant``: the record's ``plant_steps``, ``plant_evals``, ``plant_implicit``,
    ``plant_error`` and ``plant_stiffness`` arrays, for :func:`plant_metrics` (NaN
    without them). ``information``: the run's (2, r, r) information
    (:func:`information_of`), for :func:`regressor_conditions` (NaN without it).
    """
    e = q_ref - q
    n = e.shape[1]
    out: dict = {}
    after = t >= t_f
    sq = e**2 * period[:, None]
    ab = np.abs(e) * period[:, None]
    out["ise"] = float(sq.sum())
    out["iae"] = float(ab.sum())
    out["max_abs_error"] = float(np.abs(e).max()) if e.size else float("nan")
    out["rms_error_after_tf"] = (float(np.sqrt(np.mean(np.sum(e[after] ** 2, axis=1))))
                                 if after.any() else float("nan"))
    out["peak_torque"] = float(np.abs(tau).max()) if tau.size else float("nan")
    for j in range(n):
        s = f"_j{j + 1}"
        out["ise" + s] = float(sq[:, j].sum())
        out["iae" + s] = float(ab[:, j].sum())
        out["max_abs_error" + s] = float(np.abs(e[:, j]).max()) if e.size else float("nan")
        out["rms_error_after_tf" + s] = (float(np.sqrt(np.mean(e[after, j] ** 2)))
                                         if after.any() else float("nan"))
        out["peak_torque" + s] = (float(np.abs(tau[:, j]).max()) if tau.size
                                  else float("nan"))
    out.update(_parameter_metrics(p_final, p_true, param_names))
    if plant is None:
        out.update(dict.fromkeys(PLANT_METRICS, float("nan")))
    else:
        out.update(plant_metrics(
            plant["plant_steps"].sum(), plant["plant_evals"].sum(),
            plant["plant_implicit"].sum(),
            plant["plant_error"].max(initial=0.0), plant["plant_stiffness"].max(initial=0.0),
            len(t)))
    out.update(regressor_conditions(np.zeros((2, 0, 0)) if information is None
                                    else information))
    out["n_samples"] = int(len(t))
    return out
