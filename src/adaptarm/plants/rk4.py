"""Fixed-step classic RK4 over a hold interval, its error and stability watched, not controlled.

``substeps`` equal steps. Each step's local error is estimated by the embedded
third-order solution that RK4's stages and the next step's first stage give for free
(weights 1/6, 1/3, 1/3, 0, 1/6 on k1..k4 and k5 = f(x_{n+1})): ``err = h/6 (k4 - k5)``;
its stiffness by ``h lambda ~ h |k3 - k2| / |Y3 - Y2|`` (two stages at the same time,
h/2: Hairer & Wanner's estimate). RK4 is unstable where ``h lambda`` exceeds
:data:`RK4_STABILITY` (on the negative real axis); the run then says so
(:func:`adaptarm.results.plant_warnings`).
"""

from __future__ import annotations

import numpy as np

from adaptarm.jit import inline_kernel
from adaptarm.plants.dispatch import (
    STAGE_ROWS,
    forward_dynamics,
    forward_dynamics_keep,
    forward_dynamics_reuse,
    joints,
)
from adaptarm.plants.steppers import error_weight, worse

#: Classic RK4's stability limit on the negative real axis (|R(z)| = 1 at z = -2.785).
RK4_STABILITY = 2.785293563405282


@inline_kernel
def rk4_hold(plant, pi, x, qdd, tau, period, substeps, ws, stages, ode, rtol, atol, out):
    """Classic fourth-order Runge-Kutta, ``substeps`` equal steps (see the module docstring).

    The first stage is at ``x`` itself: :func:`~adaptarm.plants.forward_dynamics_reuse`
    solves it with the terms kept there by the last interval's end. The joint count
    comes from :func:`~adaptarm.plants.joints` (for the planar arms a constant of the
    compiled loop: the loops over the joints unroll). The error estimate of a step
    needs the next step's first stage (and, for the last, the end acceleration).
    """
    n = joints(plant, tau.shape[0])
    kq = stages[0:4]
    kv = stages[4:8]
    prev = ode.y  # the last step's start, for its error estimate
    h = period / substeps
    err = 0.0
    stiff = 0.0
    for sub in range(substeps):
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
            if not (sub == 0 and stage == 0 and forward_dynamics_reuse(
                    plant, pi, qs, kq[0], tau, ws, kv[0], stages[STAGE_ROWS:])):
                forward_dynamics(plant, pi, qs, kq[stage], tau, ws, kv[stage])
            if stage == 0 and sub > 0:  # the last step's error: k5 is this stage
                err = worse(err, _rk4_error(x, prev, kq, kv, ode.k_q[0], ode.k_v[0], n, h,
                                            rtol, atol))
        stiff = max(stiff, _rk4_stiffness(kq, kv, n, h))
        for i in range(n):
            prev[i] = x[i]
            prev[n + i] = x[n + i]
            ode.k_q[0, i] = kq[3, i]  # k4, for the error estimate
            ode.k_v[0, i] = kv[3, i]
            x[i] += h / 6.0 * (kq[0, i] + 2.0 * kq[1, i] + 2.0 * kq[2, i] + kq[3, i])
            x[n + i] += h / 6.0 * (kv[0, i] + 2.0 * kv[1, i] + 2.0 * kv[2, i] + kv[3, i])
    # the acceleration at the end (the 'ideal' reading), its terms kept for the next
    # interval's first stage; it is also the last step's k5
    forward_dynamics_keep(plant, pi, x[:n], x[n:], tau, ws, qdd, stages[STAGE_ROWS:])
    for i in range(n):
        kq[0, i] = x[n + i]
        kv[0, i] = qdd[i]
    err = worse(err, _rk4_error(x, prev, kq, kv, ode.k_q[0], ode.k_v[0], n, h, rtol, atol))
    out.plant_steps = substeps
    out.plant_evals = 4 * substeps + 1
    out.plant_implicit = 0.0
    out.plant_error = err
    out.plant_stiffness = stiff


@inline_kernel
def _rk4_error(x, prev, kq, kv, k4q, k4v, n, h, rtol, atol):
    """Normalized error ``max |h/6 (k4 - k5)| / weight`` of the step from ``prev`` to ``x``.

    ``kq[0]``, ``kv[0]``: k5 = f(x); ``k4q``, ``k4v``: that step's k4.
    """
    err = 0.0
    for i in range(n):
        eq = abs(h / 6.0 * (k4q[i] - kq[0, i])) / error_weight(x, prev, i, rtol, atol)
        ev = abs(h / 6.0 * (k4v[i] - kv[0, i])) / error_weight(x, prev, n + i, rtol, atol)
        err = worse(worse(err, eq), ev)
    return err


@inline_kernel
def _rk4_stiffness(kq, kv, n, h):
    """``h |f(Y3) - f(Y2)| / |Y3 - Y2|`` of one RK4 step: stages 2 and 3, both at h/2.

    ``Y3 - Y2 = h/2 (k2 - k1)``; 0 where the two stages coincide.
    """
    num = 0.0
    den = 0.0
    for i in range(n):
        dq = kq[2, i] - kq[1, i]
        dv = kv[2, i] - kv[1, i]
        num += dq * dq + dv * dv
        yq = 0.5 * h * (kq[1, i] - kq[0, i])
        yv = 0.5 * h * (kv[1, i] - kv[0, i])
        den += yq * yq + yv * yv
    return h * np.sqrt(num / den) if den > 0.0 else 0.0


