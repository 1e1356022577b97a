"""Classic adaptive controllers to compare against (spec section 10), as pure functions.

- ``computed-torque``: the law (2)-(3) with fixed parameters (true or initial).
- ``craig``: Craig, Hsu & Sastry's adaptive computed torque: the same law, and
  ``dP/dt = Gamma W^T M_hat^-1 E1``, ``E1 = de + Psi e`` (0 < psi_i < kv_i), with the
  measured acceleration in W; an update that would make M_hat(q_k) indefinite is not
  taken. Discretized at the sampling instants: ``P_{k+1} = P_k + T_k dP/dt``.
- ``slotine-li``: ``s = de + Lambda e``, ``qd_r = qd_d + Lambda e``,
  ``tau = Y(q, qd, qd_r, qdd_r) P + K_D s``, ``dP/dt = Gamma Y^T s``; no acceleration.
"""

from __future__ import annotations

import numpy as np

from adaptarm.control.computed_torque import computed_torque, parameter_regressor, standard_rows
from adaptarm.jit import call_kernel, inline_kernel
from adaptarm.plants import mass_matrix, regressor
from adaptarm.robots.small_linalg import cholesky_solve_inplace


@inline_kernel
def standard_estimate(ctrl, p_hat, out):
    """``A_U P_hat + pi_K`` into ``out`` (s,): the standard vector the controller believes.

    ``ctrl`` is the :class:`~adaptarm.structures.ControllerModel`; the parameters
    outside its ``rows`` are zero.
    """
    out[:] = 0.0
    standard_rows(ctrl, p_hat, out)


@inline_kernel
def gradient_step(p_hat, w, v, gamma, period, out):
    """``out = P + T Gamma W^T v`` for W (n, r), v (n,), Gamma diagonal (r,)."""
    for j in range(p_hat.shape[0]):
        acc = 0.0
        for i in range(v.shape[0]):
            acc += w[i, j] * v[i]
        out[j] = p_hat[j] + period * gamma[j] * acc


@call_kernel
def craig_update(model, ctl, s, period):
    """Craig, Hsu & Sastry's update into ``s.p_next``: ``P + T Gamma W^T M_hat^-1 E1``.

    ``E1 = de + Psi e`` with M_hat(q_k) of the current estimate; ``s.w`` holds W on the
    measured motion. The update is not taken (``P_{k+1} = P_k``) where M_hat(q_k) of the
    new estimate is not positive definite, or the estimate is not finite.
    """
    ctrl = model.controller
    n = s.e.shape[0]
    standard_estimate(ctrl, ctl.p_hat, s.pi)
    mass_matrix(model.plant, s.pi, s.q, s.ws, s.m)
    for i in range(n):
        s.e1[i] = s.ed[i] + ctrl.psi[i] * s.e[i]
    cholesky_solve_inplace(s.m, s.e1, s.e1, n)
    gradient_step(ctl.p_hat, s.w, s.e1, ctrl.adapt_gain, period, s.p_next)
    # keep the estimate where M_hat(q_k) stays positive definite
    standard_estimate(ctrl, s.p_next, s.pi)
    mass_matrix(model.plant, s.pi, s.q, s.ws, s.m)
    cholesky_solve_inplace(s.m, s.ed, s.e1, n)
    if not (np.all(np.isfinite(s.p_next)) and np.isfinite(s.e1[0])):
        s.p_next[:] = ctl.p_hat


@call_kernel
def slotine_li(model, ctl, s, period):
    """Slotine and Li's torque into ``s.tau`` and update into ``s.p_next``.

    ``tau = Y(q, qd, qd_r, qdd_r) P + K_D s``, ``dP/dt = Gamma Y^T s`` with
    ``s = de + Lambda e``, ``qd_r = qd_d + Lambda e``, ``qdd_r = qdd_d + Lambda de``.
    """
    ctrl = model.controller
    for i in range(s.e.shape[0]):
        s.qd_r[i] = s.qd_ref[i] + ctrl.sl_lambda[i] * s.e[i]
        s.a_cmd[i] = s.qdd_ref[i] + ctrl.sl_lambda[i] * s.ed[i]
        s.sl_s[i] = s.ed[i] + ctrl.sl_lambda[i] * s.e[i]
    regressor(model.plant, s.q, s.qd, s.qd_r, s.a_cmd, s.ws, s.y)
    computed_torque(s.y, ctrl, ctl.p_hat, s.pm, s.tau)
    for i in range(s.e.shape[0]):
        s.tau[i] += ctrl.sl_kd[i] * s.sl_s[i]
    parameter_regressor(s.y, ctrl, s.w, s.known)
    gradient_step(ctl.p_hat, s.w, s.sl_s, ctrl.adapt_gain, period, s.p_next)
