"""The estimator's regressor stacked over a motion (the excitation design, its condition).

:func:`stacked_regressor_into` evaluates ``W(q_k, qd_k, qdd_k) = Y(q_k, qd_k, qdd_k) A_U``,
the regressor of the parameters the estimator learns (the same kernels as the loop's
``measured_regressor``), at every sample of a motion, rows stacked: what the estimator
(13) sees along that motion when it tracks it exactly.
"""

from __future__ import annotations

from adaptarm.borrow import keep_alive, unowned
from adaptarm.control.computed_torque import parameter_regressor
from adaptarm.jit import kernel
from adaptarm.plants import joints, regressor
from adaptarm.scratch import make_scratch


@kernel
def stacked_regressor_into(model, q, qd, qdd, out):
    """W at each row of q, qd, qdd (K, n) into ``out`` (K n, r), sample k's rows k n .. k n + n."""
    model = unowned(model)  # no reference counting of its arrays (the loop's way)
    ctrl = model.controller
    n = joints(model.plant, model.trajectory.start.shape[0])
    scratch = make_scratch(model.plant, n, ctrl.a_unknown.shape[0], ctrl.a_unknown.shape[1])
    s = unowned(scratch)
    q, qd, qdd, out = unowned(q), unowned(qd), unowned(qdd), unowned(out)
    for k in range(q.shape[0]):
        regressor(model.plant, q[k], qd[k], qd[k], qdd[k], s.ws, s.y)
        parameter_regressor(s.y, ctrl, s.w, s.known)
        for i in range(n):
            for j in range(s.w.shape[1]):
                out[k * n + i, j] = s.w[i, j]
    keep_alive(scratch)
