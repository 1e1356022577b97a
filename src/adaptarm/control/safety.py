"""The controller's guards: actuator limits, estimate projection, divergence checks."""

from __future__ import annotations

import numpy as np

from adaptarm.control.comparators import standard_estimate
from adaptarm.enums import Fault, Status
from adaptarm.jit import UNROLLED_N, inline_kernel
from adaptarm.plants import mass_matrix
from adaptarm.robots.small_linalg import positive_definite_inplace


@inline_kernel
def saturate(tau, tau_max):
    """Clip ``tau`` (n,) in place to ``[-tau_max, tau_max]`` per joint (inf: no limit)."""
    for i in range(tau.shape[0]):
        if tau[i] > tau_max[i]:
            tau[i] = tau_max[i]
        elif tau[i] < -tau_max[i]:
            tau[i] = -tau_max[i]


@inline_kernel
def project(p, lo, hi):
    """Clip the estimate ``p`` (r,) in place to the box ``[lo, hi]`` (+-inf: open)."""
    for i in range(p.shape[0]):
        if p[i] < lo[i]:
            p[i] = lo[i]
        elif p[i] > hi[i]:
            p[i] = hi[i]


@inline_kernel
def check(x, p, max_q, max_qd, max_p):
    """The :class:`~adaptarm.enums.Status` value after a sample (plant state, estimate).

    Non-finite or out-of-bound plant state ``x`` (2n,), or estimate ``p`` (r,).
    """
    n = x.shape[0] // 2
    for i in range(2 * n):
        if not np.isfinite(x[i]):
            return Status.NONFINITE.value
    for i in range(n):
        if abs(x[i]) > max_q or abs(x[n + i]) > max_qd:
            return Status.STATE_BOUND.value
    return estimate_status(p, max_p)


@inline_kernel
def estimate_status(p, max_p):
    """``Status.ESTIMATE`` if the estimate ``p`` (r,) is non-finite or beyond ``max_p``."""
    for j in range(p.shape[0]):
        if not (abs(p[j]) <= max_p):
            return Status.ESTIMATE.value
    return Status.OK.value


@inline_kernel
def screen_reading(safety, q, qd, fault):
    """The reading's :class:`~adaptarm.enums.Fault` once screened against the bounds.

    A reading already refused keeps its fault; a finite one beyond ``max_abs_q`` or
    ``max_abs_qd`` (physically absurd: a broken sensor, an overflow) is
    ``OUT_OF_RANGE``, refused in the same way (the last torque is held).
    """
    if fault != Fault.OK:
        return fault
    for i in range(q.shape[0]):
        if not (abs(q[i]) <= safety.max_abs_q and abs(qd[i]) <= safety.max_abs_qd):
            return Fault.OUT_OF_RANGE.value
    return fault


@inline_kernel
def guard_divergence(safety, ctl, s):
    """Make the controller diverged, holding its last torque, if it cannot go on.

    After the controller's sample: a non-finite or unbounded next estimate, or a
    non-finite torque, sets the clock's status (which of the two) and puts the last
    torque, a finite one, in place of this sample's.
    """
    clock = ctl.clock[0]
    status = estimate_status(s.p_next, safety.max_abs_p)
    if status == Status.OK:
        for i in range(s.tau.shape[0]):
            if not np.isfinite(s.tau[i]):
                status = Status.TORQUE.value
    if status != Status.OK:
        s.tau[:] = ctl.tau_prev
        clock.status = status


@inline_kernel
def status_after_sample(model, s, x):
    """The run's :class:`~adaptarm.enums.Status` once sample k's interval is integrated.

    :func:`check` of the plant state ``x`` (2n,) and of the next estimate ``s.p_next``,
    then (``safety.check_mass``) whether M_hat(q) of that estimate is positive definite:
    its LDL^T pivots are the test (:func:`~adaptarm.robots.small_linalg.positive_definite_inplace`).
    """
    safety, ctrl = model.safety, model.controller
    status = check(x, s.p_next, safety.max_abs_q, safety.max_abs_qd, safety.max_abs_p)
    if status == Status.OK and safety.check_mass:
        n = s.e1.shape[0]
        standard_estimate(ctrl, s.p_next, s.pi)
        mass_matrix(model.plant, s.pi, x[:n], s.ws, s.m)
        # at the paper arm's size the test is unrolled (the same operations)
        ok = positive_definite_inplace(s.m, UNROLLED_N) if n == UNROLLED_N else \
            positive_definite_inplace(s.m, n)
        if not ok:
            status = Status.MASS.value
    return status
