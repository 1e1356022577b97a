"""The sampled-data loop: controller at t_k, ZOH torque, RK4 plant in between.

The loop :func:`_loop` is written once. For the built-in planar arms it is compiled
by Numba (with ``cache=True``: a second process loads it from disk); for models whose
dynamics cannot be compiled, the same code object runs as Python with the model's
``regressor`` and ``forward_dynamics`` bound in its globals (:func:`python_loop`).

At sample k (``t_{k+1} = t_k + T_k``)::

    measure q_k, qd_k, acceleration a_meas   (estimator.acceleration)
    k >= 1: W_k = W(q_k, qd_k, a_meas);  P_{k+1}, F_{k+1} = eq. (13) with tau_{k-1}
    tau_k = W(q_k, qd_k, a_k) P + tau_known,   a_k = qdd_d + Kv de + Kp e,
            P = P_k, or P_{k+1} with estimator.torque_estimate = "updated"
    hold tau_k on [t_k, t_k + T_k): RK4 with `substeps` steps

Loop state (arrays mutated in place, so a run can be advanced chunk by chunk):
``x`` (2n) plant state, ``p_hat`` (r), ``f`` (r, r), ``tau_prev`` (n), ``qd_prev``
(n), ``acc`` (n) filter state, ``qdd_plant`` (n) plant acceleration just before t_k,
``scal`` = [t_k, T_{k-1}, time of the last accepted reading], ``ints`` = [k, status,
errors in history, 1 once a reading was accepted], ``sup_state`` = [rho_{k-1},
rho_{k-2}, J_{k-1}, last direction of rho, lambda_{k-1} or gamma_{k-1}, c, lambda,
gamma in force], ``hist_e`` (H, n) and ``hist_t`` (H,) the last accepted errors and
their instants.

A sample whose reading is rejected (dropped, or NaN/Inf in it) holds the last torque
and skips the estimator and the supervisor; the next accepted one updates from the
torque held since (and, for ``difference`` accelerations, the time since the last
accepted reading).
"""

from __future__ import annotations

import types

import numpy as np

from adaptarm._jit import inline_kernel, keep_alive, kernel, unowned
from adaptarm.control import supervisor as sv
from adaptarm.control.comparators import KINDS, gradient_step, standard_estimate
from adaptarm.control.computed_torque import computed_torque, outer_loop, parameter_regressor
from adaptarm.control.estimator import apply_into, gain_norm_into, measured_acceleration
from adaptarm.control.faults import FAULT_OK, measure
from adaptarm.control.safety import STATUS_MASS, STATUS_OK, check, project, saturate
from adaptarm.control.sampling import driving_error, law_raw, next_period
from adaptarm.control.supervisor import free_parameters, loss, rho_step, trace_guard
from adaptarm.plant import (
    forward_dynamics,
    hold_torque,
    mass_matrix,
    regressor,
    workspace,
)
from adaptarm.results import SCALAR_VARS, STATUS_MESSAGES, accumulate_metrics
from adaptarm.robots.planar import cholesky_solve_inplace
from adaptarm.trajectories import point_to_point_into

ADAPTIVE_CT, CRAIG, SLOTINE_LI = KINDS["adaptive-ct"], KINDS["craig"], KINDS["slotine-li"]

#: Columns of the record's per-sample scalars (``rec`` entry ``scalars``), in order.
SCALARS = SCALAR_VARS
(COL_PERIOD, COL_RAW, COL_C, COL_LAM, COL_GAMMA, COL_WFW, COL_TRACE, COL_LOSS, COL_LOSS_PRED,
 COL_RHO, COL_ACTION, COL_GUARD, COL_FAULT) = (SCALARS.index(name) for name in (
    "period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "trace_f", "loss",
    "loss_pred", "rho", "supervisor_action", "trace_guard", "fault"))


BUFFERS = ("ws", "y", "w", "known", "e_tau", "p_next", "f_next", "fw", "wfw_buf", "stages",
           "loss_buf", "pi_buf", "m_buf", "e1", "qd_ref_sl", "s_sl", "q", "qd", "qr", "qdr",
           "qddr", "e", "ed", "a_cmd", "tau")


@inline_kernel
def make_buffers(model, n, s, r):
    """Scratch for :func:`_controller` and the loop, laid out as :data:`BUFFERS`.

    Zero-filled: no sample may ever read uninitialized memory.
    """
    return (workspace(model, n), np.zeros((n, s)), np.zeros((n, r)), np.zeros(n), np.zeros(n),
            np.zeros(r), np.zeros((r, r)), np.zeros((r, n)), np.zeros((n, n)), np.zeros((9, n)),
            np.zeros((4, n)), np.zeros(s), np.zeros((n, n)), np.zeros(n), np.zeros(n),
            np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
            np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n))


#: What :func:`_controller` returns, in order (record names, see ``adaptarm.results``).
CONTROLLER_OUTPUTS = ("period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "loss",
                      "loss_pred", "rho", "supervisor_action", "trace_guard")


@inline_kernel
def _controller(model, ctrl, est, sup, traj, timing, safety, state, buf, k, t, fault):
    """The controller's part of sample k, shared by the loop and :class:`adaptarm.Controller`.

    On entry ``buf``'s ``q``, ``qd`` hold the reading (``fault`` says whether it is one:
    0 ok, 1 dropped, 2 non-finite) and ``state``'s ``qdd_plant`` the measured
    acceleration. Writes the torque ``tau`` and the next estimate ``p_next``, ``f_next``
    (and the reference ``qr``, ``qdr``, ``qddr``) into ``buf``; updates the supervisor's
    state. See :func:`_loop` for the arguments.

    Returns
    -------
    tuple
        The values named by :data:`CONTROLLER_OUTPUTS`: T_k, the law's raw period, c_k,
        lambda_k, gamma_k, ||W F W^T||, J_k, its predicted part, rho_k, rho's move, and
        whether the trace guard acted.
    """
    a_unknown, pi_known, kp, kv, ctl_kind, adapt_gain, psi, sl_lambda, sl_kd = ctrl
    norm, acc_mode, acc_tau, dead_zone, torque_updated = est
    mode, active, n1, n2 = sup[sv.S_MODE], sup[sv.S_ACTIVE], sup[sv.S_N1], sup[sv.S_N2]
    sigma, qc, qp, pred = sup[sv.S_SIGMA], sup[sv.S_QC], sup[sv.S_QP], sup[sv.S_PRED]
    rule, rise_tol, rho0, drho = sup[sv.S_RULE], sup[sv.S_TOL], sup[sv.S_RHO0], sup[sv.S_DRHO]
    k_bound, t_r, guard = sup[sv.S_K], sup[sv.S_TRACE], sup[sv.S_GUARD]
    kind, q0, qf, t_f, start_acc = traj
    periods, substeps, duration, law, t_0, t_min, t_max, c_law, beta = timing[:9]
    err_joint, unit_scale, schedule, sched_tau, t_stop_law = timing[9:14]
    tau_max, p_min, p_max, max_q, max_qd, max_p, check_mass = safety
    (x, p_hat, f, tau_prev, qd_prev, acc, qdd_plant, scal, ints, sup_state, hist_e, hist_t,
     acc_m) = state
    (ws, y, w, known, e_tau, p_next, f_next, fw, wfw_buf, stages, loss_buf, pi_buf, m_buf, e1,
     qd_ref_sl, s_sl, q, qd, qr, qdr, qddr, e, ed, a_cmd, tau) = buf
    n = q0.shape[0]
    r = a_unknown.shape[1]
    h_len = hist_e.shape[0]
    point_to_point_into(kind, q0, qf, t_f, t, qr, qdr, qddr, start_acc)
    valid = fault == FAULT_OK
    for i in range(n):
        e[i] = qr[i] - q[i]
        ed[i] = qdr[i] - qd[i]
    # period T_k (section 4.4): before E_k enters the history, its last row is E_{k-1}
    if law <= 1:
        period = periods[k % periods.shape[0]]
        raw = period
    elif k == 0:
        period = t_0
        raw = t_0
    elif not valid:
        period = scal[1]  # no reading: keep the last period
        raw = np.nan
    else:
        eps = driving_error(e, err_joint, unit_scale)
        eps1 = driving_error(hist_e[h_len - 1], err_joint, unit_scale)
        dd = 0.0
        if ints[2] >= 2:
            dd = eps - 2.0 * eps1 + driving_error(hist_e[h_len - 2], err_joint, unit_scale)
        raw = law_raw(law, c_law, beta, scal[1], eps - eps1, dd, t_0, t_max)
        period = next_period(raw, t, t_0, t_min, t_max, schedule, sched_tau, t_stop_law)
    j_k = np.nan
    j_pred = np.nan
    if valid:  # loss J_k over [k - N1, k + N2] (section 4.2)
        for row in range(h_len - 1):
            hist_e[row] = hist_e[row + 1]
            hist_t[row] = hist_t[row + 1]
        hist_e[h_len - 1] = e
        hist_t[h_len - 1] = t
        ints[2] = min(ints[2] + 1, h_len)
        j_k, j_pred = loss(hist_e, hist_t, ints[2], n1, n2, sigma, qc, qp, pred, period,
                           loss_buf)
    c_k, lam_k, gamma_k = sup_state[5], sup_state[6], sup_state[7]
    rho_k = sup_state[0] if k >= 1 else rho0
    direction = sup_state[3] if k >= 1 else 1.0
    action = 0.0
    guarded = 0.0
    wfw = np.nan
    p_next[:] = p_hat
    f_next[:, :] = f
    dt_meas = t - scal[2]  # since the last accepted reading
    if valid and k >= 1 and ints[3] == 1:
        measured_acceleration(acc_mode, qdd_plant, qd, qd_prev, dt_meas, acc_tau, acc)
        regressor(model, q, qd, qd, acc, ws, y)
        parameter_regressor(y, a_unknown, pi_known, w, known)
    if valid and k >= 1 and ints[3] == 1 and ctl_kind == ADAPTIVE_CT:
        # estimator (13) on the interval that just ended, with the supervised parameter
        big = 0.0
        for i in range(n):
            v = known[i]
            for j in range(r):
                v += w[i, j] * p_hat[j]
            e_tau[i] = tau_prev[i] - v
            big = max(big, abs(e_tau[i]))
        wfw = gain_norm_into(f, w, norm, fw, wfw_buf)
        if active:
            g = (k_bound - sup[sv.S_G_OFFSET]) / (max(wfw, 1e-300) * drho)
            rho_k, direction = rho_step(rule, sup_state[0], sup_state[1], sup_state[3],
                                        j_k, sup_state[2], g, drho, rise_tol)
            c_k, lam_k, gamma_k = free_parameters(mode, rho_k, wfw, sup_state[4], sup)
            action = 1.0 if rho_k > sup_state[0] else (-1.0 if rho_k < sup_state[0] else 0.0)
        if big > dead_zone:
            apply_into(p_hat, f, fw, e_tau, c_k, lam_k, gamma_k, wfw, p_next, f_next)
            if active and mode == 2 and guard == 1:
                guarded = 1.0 if trace_guard(f_next, t_r) else 0.0
    elif valid and k >= 1 and ints[3] == 1 and ctl_kind == CRAIG:
        # Craig, Hsu & Sastry: dP/dt = Gamma W^T M_hat^-1 (de + Psi e), measured qdd
        standard_estimate(a_unknown, pi_known, p_hat, pi_buf)
        mass_matrix(model, pi_buf, q, ws, m_buf)
        for i in range(n):
            e1[i] = ed[i] + psi[i] * e[i]
        cholesky_solve_inplace(m_buf, e1, e1, n)
        gradient_step(p_hat, w, e1, adapt_gain, period, p_next)
        # keep the estimate where M_hat(q_k) stays positive definite
        standard_estimate(a_unknown, pi_known, p_next, pi_buf)
        mass_matrix(model, pi_buf, q, ws, m_buf)
        cholesky_solve_inplace(m_buf, ed, e1, n)
        if not (np.all(np.isfinite(p_next)) and np.isfinite(e1[0])):
            p_next[:] = p_hat
    if valid and active:
        # rho history: at k = 0, rho_{-1} = rho_0 - delta_rho so the literal rule can start
        sup_state[1] = rho0 - drho if k == 0 else sup_state[0]
        sup_state[0] = rho_k
        sup_state[2] = j_k
        sup_state[3] = direction
        sup_state[4] = lam_k if mode == 2 else gamma_k
        sup_state[5], sup_state[6], sup_state[7] = c_k, lam_k, gamma_k
    if not valid:
        tau[:] = tau_prev  # no usable reading: hold the last torque
    elif ctl_kind == SLOTINE_LI:
        # tau = Y(q, qd, qd_r, qdd_r) P + K_D s;  dP/dt = Gamma Y^T s
        for i in range(n):
            qd_ref_sl[i] = qdr[i] + sl_lambda[i] * e[i]
            a_cmd[i] = qddr[i] + sl_lambda[i] * ed[i]
            s_sl[i] = ed[i] + sl_lambda[i] * e[i]
        regressor(model, q, qd, qd_ref_sl, a_cmd, ws, y)
        computed_torque(y, a_unknown, pi_known, p_hat, tau)
        for i in range(n):
            tau[i] += sl_kd[i] * s_sl[i]
        parameter_regressor(y, a_unknown, pi_known, w, known)
        gradient_step(p_hat, w, s_sl, adapt_gain, period, p_next)
    else:
        # control law (2), (3) with the estimate P_k, or P_{k+1} (estimator.torque_estimate)
        outer_loop(qddr, e, ed, kp, kv, a_cmd)
        regressor(model, q, qd, qd, a_cmd, ws, y)
        p_use = p_hat
        if torque_updated and ctl_kind == ADAPTIVE_CT:
            project(p_next, p_min, p_max)
            p_use = p_next
        computed_torque(y, a_unknown, pi_known, p_use, tau)
    saturate(tau, tau_max)  # the estimator is told the torque actually applied
    project(p_next, p_min, p_max)
    return period, raw, c_k, lam_k, gamma_k, wfw, j_k, j_pred, rho_k, action, guarded


@inline_kernel
def commit(state, buf, k, t, period, valid):
    """End sample k: the next estimate becomes current, time moves to t + T_k."""
    p_hat, f, tau_prev, qd_prev, scal, ints = (state[1], state[2], state[3], state[4],
                                               state[7], state[8])
    p_hat[:] = buf[5]
    f[:, :] = buf[6]
    tau_prev[:] = buf[24]
    if valid:
        qd_prev[:] = buf[17]
        scal[2] = t
        ints[3] = 1
    scal[1] = period
    scal[0] = t + period
    ints[0] = k + 1


def _loop(model, ctrl, est, sup, traj, timing, faults, safety, state, rec, t_stop):
    """Advance the run from the state's sample to ``t_stop`` (or the record's end).

    Parameters
    ----------
    model : tuple
        Model data for ``regressor`` / ``forward_dynamics``.
    ctrl : tuple
        ``(a_unknown (s, r), pi_known (s,), kp (n,), kv (n,), controller kind,
        adapt_gain (r,), psi (n,), sl_lambda (n,), sl_kd (n,))``.
    est : tuple
        ``(norm, acceleration mode, filter tau, dead zone, torque with P_{k+1})``.
    sup : tuple
        Supervisor settings, laid out as :data:`adaptarm.control.supervisor.SETTINGS`.
    traj : tuple
        ``(kind, q0 (n,), qf (n,), t_f, start)``: see
        :func:`adaptarm.trajectories.point_to_point`.
    timing : tuple
        ``(periods (m,), substeps, duration, law, T_0, T_min, T_max, C, beta, joint,
        unit scale, schedule, schedule tau, stop time)``. Fixed laws: the period of
        sample k is ``periods[k % m]`` (``constant`` is a sequence of one); adaptive
        laws: :mod:`adaptarm.control.sampling`.
    faults : tuple
        Sensor faults, see :func:`adaptarm.control.faults.measure`.
    safety : tuple
        ``(tau_max (n,), p_min (r,), p_max (r,), max_abs_q, max_abs_qd, max_abs_p,
        check_mass_matrix)``.
    state : tuple
        See the module docstring.
    rec : tuple
        Record arrays, capacity K: ``t (K,)``, ``q, qd, q_ref, qd_ref, qdd_ref, tau``
        (K, n), ``p_hat`` (K, r), ``scalars`` (K, len(SCALARS)), ``f`` (K, r, r) or
        (0, r, r).

    Returns
    -------
    int
        Number of samples recorded so far.
    """
    model, ctrl, est, sup, traj, timing = unowned((model, ctrl, est, sup, traj, timing))
    faults, safety, state, rec = unowned((faults, safety, state, rec))
    a_unknown, pi_known = ctrl[0], ctrl[1]
    q0, t_f = traj[1], traj[3]
    substeps, duration, lean, event_times, event_pis = (timing[1], timing[2], timing[14],
                                                        timing[15], timing[16])
    max_q, max_qd, max_p, check_mass = safety[3], safety[4], safety[5], safety[6]
    x, p_hat, f, qdd_plant, scal, ints, acc_m = (state[0], state[1], state[2], state[6],
                                                 state[7], state[8], state[12])
    r_t, r_q, r_qd, r_qr, r_qdr, r_qddr, r_tau, r_p, r_s, r_f = rec
    n = q0.shape[0]
    r = a_unknown.shape[1]
    buf_owner = make_buffers(model, n, a_unknown.shape[0], r)
    buf = unowned(buf_owner)
    ws, p_next, stages, pi_buf, m_buf, e1 = buf[0], buf[5], buf[9], buf[11], buf[12], buf[13]
    q, qd, qr, qdr, qddr, tau = buf[16], buf[17], buf[18], buf[19], buf[20], buf[24]
    capacity = r_t.shape[0]
    keep_f = r_f.shape[0] > 0
    while ints[1] == STATUS_OK and (lean or ints[0] < capacity) and scal[0] < t_stop \
            and scal[0] < duration:
        k = ints[0]
        ri = k % capacity if lean else k  # lean: the record is a ring, metrics accumulate
        t = scal[0]
        while t >= event_times[ints[4]]:  # plant events (a payload...): the plant only
            model[4][:] = event_pis[ints[4]]
            ints[4] += 1
        fault = measure(x, k, faults, q, qd)  # the controller's reading of the plant
        (period, raw, c_k, lam_k, gamma_k, wfw, j_k, j_pred, rho_k, action,
         guarded) = _controller(model, ctrl, est, sup, traj, timing, safety, state, buf, k, t,
                                fault)
        # record sample k: the true plant state, the torque applied
        r_t[ri] = t
        r_q[ri] = x[:n]
        r_qd[ri] = x[n:]
        r_qr[ri] = qr
        r_qdr[ri] = qdr
        r_qddr[ri] = qddr
        r_tau[ri] = tau
        r_p[ri] = p_hat
        tr = 0.0
        for i in range(r):
            tr += f[i, i]
        sc = r_s[ri]
        sc[COL_PERIOD] = period
        sc[COL_RAW] = raw
        sc[COL_C] = c_k
        sc[COL_LAM] = lam_k
        sc[COL_GAMMA] = gamma_k
        sc[COL_WFW] = wfw
        sc[COL_TRACE] = tr
        sc[COL_LOSS] = j_k
        sc[COL_LOSS_PRED] = j_pred
        sc[COL_RHO] = rho_k
        sc[COL_ACTION] = action
        sc[COL_GUARD] = guarded
        sc[COL_FAULT] = fault
        if keep_f:
            r_f[ri] = f
        accumulate_metrics(acc_m, qr, x, period, t >= t_f)
        # plant: ZOH torque over [t_k, t_k + T_k)
        hold_torque(model, x, tau, period, substeps, ws, stages)
        forward_dynamics(model, x[:n], x[n:], tau, ws, qdd_plant)
        status = check(x, p_next, max_q, max_qd, max_p)
        if status == STATUS_OK and check_mass:
            standard_estimate(a_unknown, pi_known, p_next, pi_buf)
            mass_matrix(model, pi_buf, x[:n], ws, m_buf)
            for i in range(n):
                e1[i] = 1.0  # any finite right-hand side: the factorization is the test
            cholesky_solve_inplace(m_buf, e1, e1, n)
            if not np.isfinite(e1[0]):
                status = STATUS_MASS
        ints[1] = status
        commit(state, buf, k, t, period, fault == FAULT_OK)
    keep_alive(buf_owner)
    return ints[0]


compiled_loop = kernel(_loop)


def python_env(regressor_fn, forward_dynamics_fn, workspace_fn, mass_matrix_fn,
               hold_torque_fn=None) -> dict:
    """Globals in which the loop's code runs as Python with the given model functions.

    Parameters
    ----------
    regressor_fn : callable
        ``regressor_fn(model, q, qd, qd_r, qdd, ws, out)`` fills the standard
        regressor (n, s).
    forward_dynamics_fn : callable
        ``forward_dynamics_fn(model, q, qd, tau, ws, out)`` fills qdd (n,).
    workspace_fn : callable
        ``workspace_fn(model, n)`` returns the scratch object ``ws`` (may be None).
    mass_matrix_fn : callable
        ``mass_matrix_fn(model, pi, q, ws, out)`` fills M (n, n) for standard
        parameters ``pi``.
    hold_torque_fn : callable, optional
        ``hold_torque_fn(model, x, tau, period, substeps, ws, stages)``: the plant over
        one period (default: adaptarm's RK4 on ``forward_dynamics_fn``).

    Returns
    -------
    dict
        This module's globals with the model functions replaced, and the functions
        that call them (the integrator, :func:`_controller`, :func:`make_buffers`)
        rebuilt from their own code in these globals.
    """
    env = dict(_loop.__globals__)
    env.update(regressor=regressor_fn, forward_dynamics=forward_dynamics_fn,
               workspace=workspace_fn, mass_matrix=mass_matrix_fn)
    for name in ("hold_torque", "_controller", "make_buffers"):
        fn = env[name]
        env[name] = types.FunctionType(getattr(fn, "py_func", fn).__code__, env,
                                       f"{name}_python")
    if hold_torque_fn is not None:
        env["hold_torque"] = hold_torque_fn
    return env


def python_loop(*model_fns, hold_torque_fn=None):
    """The same loop as plain Python, with the given model functions.

    ``model_fns`` are ``(regressor, forward_dynamics, workspace, mass_matrix)``, see
    :func:`python_env`; returns a function with :func:`_loop`'s signature.
    """
    env = python_env(*model_fns, hold_torque_fn=hold_torque_fn)
    return types.FunctionType(_loop.__code__, env, "_loop_python")


def compiles(config) -> bool:
    """Whether a config's controller and model run compiled (a planar model, not "python")."""
    from adaptarm.robots import is_urdf

    return config.simulation.engine != "python" and not is_urdf(config.robot.model)


def runs_compiled(config) -> bool:
    """Whether a config runs :data:`compiled_loop`: :func:`compiles`, adaptarm's plant."""
    return compiles(config) and config.simulation.plant == "internal"


def python_functions(config) -> list:
    """The model functions of :func:`python_loop` for a config's robot family."""
    from adaptarm.robots import is_urdf

    if is_urdf(config.robot.model):
        from adaptarm import urdf_plant

        return list(urdf_plant.FUNCTIONS)
    return [getattr(f, "py_func", f) for f in (regressor, forward_dynamics, workspace,
                                               mass_matrix)]


def simulate(config, *, progress=None, chunks: int = 20, lean: bool = False):
    """Run one configuration.

    Parameters
    ----------
    config : Config
        The run.
    progress : callable, optional
        ``progress(fraction_done)`` called after each chunk of simulated time.
    chunks : int
        Number of chunks the simulated time is cut into (progress granularity).
    lean : bool
        Keep only the metrics (no per-sample record): memory constant in the run's
        length; the metrics equal the full record's (tests/test_batch.py).

    Returns
    -------
    SimulationResult
        With ``arrays`` None in lean mode.
    """
    import time

    from adaptarm.inputs import prepare

    t_start = time.perf_counter()
    args, meta = prepare(config, lean=lean)
    state = args[-2]
    python_fns = python_functions(config)
    if config.simulation.plant == "mujoco":
        from adaptarm import mujoco_plant

        args = (mujoco_plant.attach(args[0], config.robot.model, arm=meta["arm"]),) + args[1:]
        python_fns[1] = mujoco_plant.forward_dynamics
        loop = python_loop(*python_fns, hold_torque_fn=mujoco_plant.hold_torque)
    elif runs_compiled(config):
        loop = compiled_loop
    else:
        loop = python_loop(*python_fns)
    duration = config.simulation.duration
    for i in range(1, chunks + 1):
        loop(*args, duration * i / chunks)
        if progress is not None:
            progress(min(1.0, state[7][0] / duration))
        if state[8][1] != STATUS_OK:
            break
    return build_result(config, args, meta, time.perf_counter() - t_start, lean=lean)


def build_result(config, args, meta, wall: float, *, lean: bool):
    """The :class:`~adaptarm.results.SimulationResult` of a finished loop's arguments."""
    from adaptarm.results import SimulationResult, metrics_from_accumulators

    state, rec = args[-2], args[-1]
    count = int(state[8][0])
    status = STATUS_MESSAGES[int(state[8][1])]
    if status != "ok":
        status += f" at t={state[7][0]:.6g} s"
    common = dict(config=config, param_names=meta["unknown"], p_true=meta["p_true"],
                  status=status, wall_time=wall, final_p_hat=state[1].copy())
    if lean:
        metrics = metrics_from_accumulators(
            state[12], n=meta["arm"].n_joints, samples=count, p_final=state[1],
            p_true=meta["p_true"], param_names=meta["unknown"])
        metrics.update(wall_time_s=float(wall), status=status, name=config.name)
        return SimulationResult(arrays=None, _metrics=metrics, **common)
    names = ("t", "q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "p_hat")
    arrays = {nm: a[:count] for nm, a in zip(names, rec[:8], strict=True)}
    for col, nm in enumerate(SCALARS):
        arrays[nm] = rec[8][:count, col].copy()
    arrays["f"] = rec[9][:count] if rec[9].shape[0] else None
    return SimulationResult(arrays=arrays, **common)
