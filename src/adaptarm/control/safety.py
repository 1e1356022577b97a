"""The controller's guards: actuator limits, estimate projection, divergence checks."""

from __future__ import annotations

import numpy as np

from adaptarm._jit import inline_kernel

#: Status codes of a run (the loop's ``ints[1]``), see ``adaptarm.results``.
STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_STATE_BOUND = 2
STATUS_ESTIMATE = 3
STATUS_MASS = 4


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
    """Status after a sample: non-finite or out-of-bound plant state or estimate."""
    n = x.shape[0] // 2
    for i in range(2 * n):
        if not np.isfinite(x[i]):
            return STATUS_NONFINITE
    for i in range(n):
        if abs(x[i]) > max_q or abs(x[n + i]) > max_qd:
            return STATUS_STATE_BOUND
    for j in range(p.shape[0]):
        if not (abs(p[j]) <= max_p):
            return STATUS_ESTIMATE
    return STATUS_OK
