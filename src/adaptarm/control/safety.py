"""The controller's guards: actuator limits, estimate projection, divergence checks."""

from __future__ import annotations

import numpy as np

from adaptarm.control.comparators import standard_estimate
from adaptarm.enums import Status
from adaptarm.jit import inline_kernel
from adaptarm.plants import mass_matrix
from adaptarm.robots.planar import cholesky_solve_inplace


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
    for j in range(p.shape[0]):
        if not (abs(p[j]) <= max_p):
            return Status.ESTIMATE.value
    return Status.OK.value


@inline_kernel
def status_after_sample(model, s, x):
    """The run's :class:`~adaptarm.enums.Status` once sample k's interval is integrated.

    :func:`check` of the plant state ``x`` (2n,) and of the next estimate ``s.p_next``,
    then (``safety.check_mass``) whether M_hat(q) of that estimate is positive definite:
    its Cholesky factorization is the test.
    """
    safety, ctrl = model.safety, model.controller
    status = check(x, s.p_next, safety.max_abs_q, safety.max_abs_qd, safety.max_abs_p)
    if status == Status.OK and safety.check_mass:
        n = s.e1.shape[0]
        standard_estimate(ctrl.a_unknown, ctrl.pi_known, s.p_next, s.pi)
        mass_matrix(model.plant, s.pi, x[:n], s.ws, s.m)
        for i in range(n):
            s.e1[i] = 1.0  # any finite right-hand side: the factorization is the test
        cholesky_solve_inplace(s.m, s.e1, s.e1, n)
        if not np.isfinite(s.e1[0]):
            status = Status.MASS.value
    return status
