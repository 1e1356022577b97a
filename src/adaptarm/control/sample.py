"""The controller's sample: one kernel a concern, composed by :func:`controller_sample`.

At sample k, with the reading ``s.q``, ``s.qd`` (and ``s.qdd``) in the scratch::

    reference      q_d, qd_d, qdd_d at t_k and the errors E_k, dE_k
    period         T_k by the sampling law (section 4.4)
    loss           E_k into the history; J_k over [k - N1, k + N2] (section 4.2)
    estimator      k >= 1: W_k on the measured motion; eq. (13) with the supervised
                   free parameter (Step 1), or Craig's update
    control law    tau_k = W(q_k, qd_k, a_k) P + tau_known (eqs. 2, 3), P = P_{k+1}
                   (estimator.torque_estimate, default) or P_k; or Slotine-Li
    saturation     |tau_i| <= tau_max_i; the next estimate projected onto its box

:func:`commit` then makes the next estimate current and moves the clock to
t_k + T_k. The simulator (:mod:`adaptarm.simulate`) and the step API
(:class:`adaptarm.Controller`) both call these two, so they cannot disagree.

A sample whose reading is rejected (dropped, NaN/Inf in it, or beyond the safety
bounds) holds the last torque and skips the estimator and the supervisor; the next
accepted one updates from the torque held since (and, for ``difference``
accelerations, the time since the last accepted reading). At k = 0 there is no
previous torque, so no update. A next estimate or a torque that is not finite leaves
the controller diverged, holding its last torque (the simulator stops there).
"""

from __future__ import annotations

import numpy as np

from adaptarm.arrays import copy_into, copy_matrix_into
from adaptarm.control.comparators import craig_update, slotine_li
from adaptarm.control.computed_torque import computed_torque, outer_loop, parameter_regressor
from adaptarm.control.estimator import apply_into, gain_norm_into, measured_acceleration
from adaptarm.control.safety import guard_divergence, project, saturate, screen_reading
from adaptarm.control.sampling import choose_period
from adaptarm.control.supervisor import loss, remember, supervise, trace_guard
from adaptarm.enums import ControllerKind, Fault, Supervised, TorqueEstimate, TraceGuard
from adaptarm.jit import inline_kernel
from adaptarm.plants import regressor
from adaptarm.trajectories import reference_into


@inline_kernel
def reference_and_errors(traj, t, s):
    """The reference at ``t`` into ``s.q_ref``, ``s.qd_ref``, ``s.qdd_ref``; E and dE."""
    reference_into(traj, t, s.q_ref, s.qd_ref, s.qdd_ref)
    for i in range(s.e.shape[0]):
        s.e[i] = s.q_ref[i] - s.q[i]
        s.ed[i] = s.qd_ref[i] - s.qd[i]


@inline_kernel
def remember_error(sup, ctl, clock, e, t, period, scratch, out):
    """Push E_k (at t_k) into the error history and evaluate J_k into ``out.loss``."""
    h_len = ctl.hist_e.shape[0]
    for row in range(h_len - 1):
        copy_into(ctl.hist_e[row + 1], ctl.hist_e[row])
        ctl.hist_t[row] = ctl.hist_t[row + 1]
    copy_into(e, ctl.hist_e[h_len - 1])
    ctl.hist_t[h_len - 1] = t
    clock.n_hist = min(clock.n_hist + 1, h_len)
    out.loss, out.loss_pred = loss(ctl.hist_e, ctl.hist_t, clock.n_hist, sup.n1, sup.n2,
                                   sup.sigma, sup.q_c, sup.q_p, sup.q_c_diagonal,
                                   sup.q_p_diagonal, sup.prediction, period, scratch)


@inline_kernel
def measured_regressor(model, ctl, clock, s, t):
    """W_k and tau_known on the measured motion, into ``s.w`` and ``s.known``.

    The acceleration comes from the estimator's source (``s.qdd`` for 'ideal', else
    the rates since the last accepted reading).
    """
    ctrl = model.controller
    est = model.estimator
    measured_acceleration(est.acceleration, s.qdd, s.qd, ctl.qd_prev, t - clock.t_reading,
                          est.filter_tau, ctl.acc)
    regressor(model.plant, s.q, s.qd, s.qd, ctl.acc, s.ws, s.y)
    parameter_regressor(s.y, ctrl, s.w, s.known)


@inline_kernel
def adaptive_update(model, ctl, s, out, rho, direction):
    """Estimator (13) on the interval that just ended, with the supervised free parameter.

    ``E_tau = tau_{k-1} - (W_k P_k + tau_known)``; ``||W F W^T||`` into
    ``out.wfw_norm``; the supervisor's Step 1 when active (:func:`supervise`); then
    ``s.p_next``, ``s.f_next`` unless max |E_tau| is inside the dead zone (``dead_zone``
    > 0 and max |E_tau| <= it), with the trace guard under lambda supervision. Returns
    rho_k and its direction.
    """
    sup = model.supervisor
    n, r = s.w.shape
    big = 0.0
    for i in range(n):
        v = s.known[i]
        for j in range(r):
            v += s.w[i, j] * ctl.p_hat[j]
        s.e_tau[i] = ctl.tau_prev[i] - v
        big = max(big, abs(s.e_tau[i]))
    wfw = gain_norm_into(ctl.f, s.w, model.estimator.norm, s.fw, s.wfw)
    out.wfw_norm = wfw
    if sup.active:
        rho, direction = supervise(sup, ctl.memory[0], wfw, out.loss, out)
    dead_zone = model.estimator.dead_zone
    # 0: no dead zone, every sample updates; an exactly zero E_tau too (a known arm rounds
    # to it), since F's update does not vanish with E_tau
    if dead_zone == 0.0 or big > dead_zone:
        apply_into(ctl.p_hat, ctl.f, s.fw, s.e_tau, out.c, out.lam, out.gamma, wfw, s.p_next,
                   s.f_next)
        if sup.active and sup.parameter == Supervised.LAMBDA and \
                sup.trace_guard == TraceGuard.SCALE:
            out.trace_guard = 1.0 if trace_guard(s.f_next, sup.trace_bound) else 0.0
    return rho, direction


@inline_kernel
def control_law(model, ctl, s, valid, period):
    """The torque of sample k into ``s.tau`` (the last one held without a reading).

    Law (2), (3) with P_k, or (``estimator.torque_estimate`` "updated", the paper's own
    estimator only) with P_{k+1}, which (13) has just computed from data measured up to
    t_k (projected onto its box first).
    """
    ctrl, est = model.controller, model.estimator
    if not valid:
        s.tau[:] = ctl.tau_prev  # no usable reading: hold the last torque
    elif ctrl.kind == ControllerKind.SLOTINE_LI:
        slotine_li(model, ctl, s, period)
    else:
        outer_loop(s.qdd_ref, s.e, s.ed, ctrl.kp, ctrl.kv, s.a_cmd)
        regressor(model.plant, s.q, s.qd, s.qd, s.a_cmd, s.ws, s.y)
        if est.torque_estimate == TorqueEstimate.UPDATED and \
                ctrl.kind == ControllerKind.ADAPTIVE_CT:
            project(s.p_next, est.p_min, est.p_max)
            computed_torque(s.y, ctrl, s.p_next, s.pm, s.tau)
        else:
            computed_torque(s.y, ctrl, ctl.p_hat, s.pm, s.tau)


@inline_kernel
def forms_regressor(valid, k, clock):
    """Whether sample k forms W_k (and updates): an accepted reading after an earlier one."""
    return valid and k >= 1 and clock.have_reading == 1


@inline_kernel
def controller_sample(model, ctl, s, t, fault, out):
    """The controller's part of sample k (see the module docstring).

    Parameters
    ----------
    model : Model
        The run's constant structure (:class:`adaptarm.structures.Model`).
    ctl : ControllerData
        The controller's data; its clock says k. The supervisor's memory is updated
        here, the estimate and gain by :func:`commit`.
    s : Scratch
        On entry ``s.q``, ``s.qd`` hold the reading and ``s.qdd`` the measured
        acceleration. On exit ``s.tau`` holds the torque, ``s.p_next``, ``s.f_next``
        the next estimate and gain, ``s.q_ref`` ... the reference.
    t : float
        t_k [s].
    fault : int
        The reading's :class:`~adaptarm.enums.Fault` (screened here against the safety
        bounds: :func:`~adaptarm.control.safety.screen_reading`).
    out : record
        A row of :data:`adaptarm.structures.SCALARS`; everything but ``trace_f`` and
        ``fault`` is written (T_k, the law's raw period, c_k, lambda_k, gamma_k,
        ||W F W^T||, J_k and its predicted part, rho_k, rho's move, the trace guard).

    Returns
    -------
    int
        The reading's fault once screened. A non-finite estimate or torque leaves the
        controller diverged (its clock's status), holding the last torque
        (:func:`~adaptarm.control.safety.guard_divergence`).
    """
    clock = ctl.clock[0]
    memory = ctl.memory[0]
    sup = model.supervisor
    k = clock.k
    fault = screen_reading(model.safety, s.q, s.qd, fault)
    valid = fault == Fault.OK
    reference_and_errors(model.trajectory, t, s)
    # T_k (section 4.4): before E_k enters the history, its last row is E_{k-1}
    choose_period(model.sampling, clock, ctl.hist_e, s.e, valid, t, out)
    out.loss = np.nan
    out.loss_pred = np.nan
    if valid:
        remember_error(sup, ctl, clock, s.e, t, out.period, s.loss, out)
    out.c = memory.c
    out.lam = memory.lam
    out.gamma = memory.gamma
    rho = memory.rho1 if k >= 1 else sup.rho0
    direction = memory.direction if k >= 1 else 1.0
    out.supervisor_action = 0.0
    out.trace_guard = 0.0
    out.wfw_norm = np.nan
    copy_into(ctl.p_hat, s.p_next)
    copy_matrix_into(ctl.f, s.f_next)
    if forms_regressor(valid, k, clock):
        measured_regressor(model, ctl, clock, s, t)
        if model.controller.kind == ControllerKind.ADAPTIVE_CT:
            rho, direction = adaptive_update(model, ctl, s, out, rho, direction)
        elif model.controller.kind == ControllerKind.CRAIG:
            craig_update(model, ctl, s, out.period)
    if valid and sup.active:
        remember(sup, memory, k, rho, direction, out)
    out.rho = rho
    control_law(model, ctl, s, valid, out.period)
    saturate(s.tau, model.safety.tau_max)  # the estimator is told the torque applied
    project(s.p_next, model.estimator.p_min, model.estimator.p_max)
    guard_divergence(model.safety, ctl, s)
    return fault


@inline_kernel
def commit(ctl, s, t, period, valid):
    """End sample k: the next estimate and gain become current, time moves to t + T_k."""
    clock = ctl.clock[0]
    copy_into(s.p_next, ctl.p_hat)
    copy_matrix_into(s.f_next, ctl.f)
    copy_into(s.tau, ctl.tau_prev)
    if valid:
        copy_into(s.qd, ctl.qd_prev)
        clock.t_reading = t
        clock.have_reading = 1
    clock.period = period
    clock.t = t + period
    clock.k = clock.k + 1
