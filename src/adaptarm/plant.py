"""The plant side of the loop: a planar model's functions, and the ZOH integrator.

A model is a tuple ``(lengths, g, coulomb mode, eps, pi_true)`` for these functions
(``lengths`` a tuple of floats, so that the joint count is a compile-time constant);
:func:`adaptarm.simulate.python_loop` rebinds the names ``workspace``, ``regressor``,
``mass_matrix`` and ``forward_dynamics`` (and rebuilds :func:`hold_torque` with them)
for models whose dynamics cannot be compiled.
"""

from __future__ import annotations

import numpy as np

from adaptarm._jit import inline_kernel, kernel
from adaptarm.robots import planar


@inline_kernel
def workspace(model, n):
    """Scratch memory of a planar model ``(lengths, g, mode, eps, pi_true)``."""
    return planar.workspace(n)


@inline_kernel
def regressor(model, q, qd, qd_r, qdd, ws, out):
    """Standard regressor of a planar model into ``out`` (n, 6n).

    ``qd_r = qd`` for inverse dynamics, a reference velocity for Slotine-Li.
    """
    planar.regressor_ws(model[0], model[1], model[2], model[3], q, qd, qd_r, qdd, ws, out)


@inline_kernel
def mass_matrix(model, pi, q, ws, out):
    """Mass matrix of a planar model for standard parameters ``pi`` into ``out`` (n, n)."""
    planar.frames(model[0], q, ws)
    planar.first_moments(model[0], pi, ws)
    planar.mass_matrix_ws(model[0], pi, ws, out)


@inline_kernel
def forward_dynamics(model, q, qd, tau, ws, out):
    """Plant acceleration of a planar model into ``out`` (n,)."""
    planar.forward_dynamics_ws(model[0], model[1], model[2], model[3], model[4], q, qd, tau,
                               ws, out)


@inline_kernel
def hold_torque(model, x, tau, period, substeps, ws, stages):
    """Integrate the plant state ``x`` = (q, qd) (2n,) in place over one period.

    Classic fourth-order Runge-Kutta with ``substeps`` equal steps, the torque
    ``tau`` (n,) held constant (zero-order hold). ``stages`` is (9, n) scratch.
    """
    n = tau.shape[0]
    kq = stages[0:4]
    kv = stages[4:8]
    h = period / substeps
    for _ in range(substeps):
        for stage in range(4):
            a = 0.0 if stage == 0 else (h if stage == 3 else 0.5 * h)
            qs = stages[8]
            for i in range(n):
                if stage == 0:
                    qs[i] = x[i]
                    kq[0, i] = x[n + i]
                else:
                    qs[i] = x[i] + a * kq[stage - 1, i]
                    kq[stage, i] = x[n + i] + a * kv[stage - 1, i]
            forward_dynamics(model, qs, kq[stage], tau, ws, kv[stage])
        for i in range(n):
            x[i] += h / 6.0 * (kq[0, i] + 2.0 * kq[1, i] + 2.0 * kq[2, i] + kq[3, i])
            x[n + i] += h / 6.0 * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])


@kernel
def integrate(model, x, tau, period, substeps):
    """:func:`hold_torque` on a copy of ``x``; returns the state after one period."""
    n = tau.shape[0]
    out = x.copy()
    hold_torque(model, out, tau, period, substeps, workspace(model, n), np.empty((9, n)))
    return out
