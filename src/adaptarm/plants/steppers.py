"""The error-controlled integrators' steps: Dormand-Prince 5(4) and Rosenbrock-W ROS34PW2.

Each step function advances from ``x`` (2n,), whose derivative f(x) is in ``ode.k_q[0]``,
``ode.k_v[0]`` (:class:`~adaptarm.plants.integrators.OdeWorkspace`), by one step of size
``h`` into ``ode.y_new``, and returns its normalized error estimate (:func:`error_weight`:
<= 1 is within the tolerance) and its stiffness estimate ``h lambda``;
:mod:`adaptarm.plants.integrators` accepts or rejects it and chooses the next step.
The tableaux are the published ones (``tests/test_integrators.py`` checks their order
conditions, the stability functions and the convergence orders).
"""

from __future__ import annotations

import numpy as np

from adaptarm.jit import inline_kernel
from adaptarm.plants.dispatch import forward_dynamics, forward_dynamics_keep
from adaptarm.robots.small_linalg import lu_factor, lu_solve

# Dormand & Prince (1980), RK5(4)7FM: nodes, coefficients (row i: stage i's), and the
# error weights b - b_hat (the 5th-order weights are row 6: FSAL).
DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
    [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
DP_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])

# Rang & Angermann (2005), ROS34PW2: 4 stages, order 3 (embedded 2), L-stable, stiffly
# accurate, a W-method. Its (alpha, gamma, b, b_hat) tableau, and below it the same
# method in Hairer & Wanner's transformed variables u_i = sum_j gamma_ij k_j (no
# product with the Jacobian): (I / (h gamma) - J) u_i = f(x + sum_j a_ij u_j) +
# sum_j c_ij u_j / h, x_new = x + sum_i m_i u_i.
ROS_GAMMA = 0.435866521508459
_ALPHA = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [8.7173304301691801e-01, 0.0, 0.0, 0.0],
    [8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
])
_GAMMA = np.array([
    [ROS_GAMMA, 0.0, 0.0, 0.0],
    [-8.7173304301691801e-01, ROS_GAMMA, 0.0, 0.0],
    [-9.0338057013044082e-01, 5.4180672388095326e-02, ROS_GAMMA, 0.0],
    [2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, ROS_GAMMA],
])
_B = np.array([2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00,
               ROS_GAMMA])
_B_HAT = np.array([3.7810903145819369e-01, -9.6042292212423178e-02, 0.5,
                   2.1793326075422950e-01])
_GAMMA_INV = np.linalg.inv(_GAMMA)
ROS_A = _ALPHA @ _GAMMA_INV
ROS_C = np.diag(1.0 / np.diag(_GAMMA)) - _GAMMA_INV
ROS_M = _B @ _GAMMA_INV
ROS_E = (_B - _B_HAT) @ _GAMMA_INV
#: Forward-difference step of the Jacobian, relative (sqrt of the machine epsilon).
FD_STEP = 1.4901161193847656e-08


@inline_kernel
def error_weight(x, y, i, rtol, atol):
    """The tolerance of component ``i``: ``atol + rtol max(|x_i|, |y_i|)``."""
    return atol + rtol * max(abs(x[i]), abs(y[i]))


@inline_kernel
def worse(err, v):
    """The larger of two normalized errors, NaN the largest (``max`` would drop it)."""
    return err if v <= err else v


@inline_kernel
def finite_step(err, y, n):
    """``err``, or inf where the step's new point ``y`` (2n,) is not finite.

    A step that overflows has a non-finite error estimate (inf / inf is NaN), so it is
    rejected and retried smaller, never taken.
    """
    total = err
    for i in range(2 * n):
        total += y[i]
    return err if np.isfinite(total) else np.inf


@inline_kernel
def dopri5_step(plant, pi, x, tau, h, ws, keep, ode, n, rtol, atol):
    """One Dormand-Prince step of size ``h`` from ``x``: ``(error, stiffness)``.

    ``ode.k_q[0]``, ``ode.k_v[0]`` hold f(x); the new point goes into ``ode.y_new``,
    the stages into ``ode.k_q``, ``ode.k_v`` (the seventh, f at the new point, with
    its terms kept in ``keep``). The error is normalized (see :func:`error_weight`);
    the stiffness is Hairer's ``h |k7 - k6| / |y7 - y6|``.
    """
    ys = ode.y_stage
    for stage in range(1, 7):
        for i in range(n):
            sq = 0.0
            sv = 0.0
            for j in range(stage):
                sq += DP_A[stage, j] * ode.k_q[j, i]
                sv += DP_A[stage, j] * ode.k_v[j, i]
            ys[i] = x[i] + h * sq
            ys[n + i] = x[n + i] + h * sv
            ode.k_q[stage, i] = ys[n + i]
        if stage == 6:
            num = 0.0
            den = 0.0
            for i in range(n):  # stage 6's point is still in y_new
                dq = ys[i] - ode.y_new[i]
                dv = ys[n + i] - ode.y_new[n + i]
                den += dq * dq + dv * dv
            for i in range(2 * n):
                ode.y_new[i] = ys[i]
            forward_dynamics_keep(plant, pi, ys[:n], ys[n:2 * n], tau, ws, ode.k_v[6], keep)
            for i in range(n):
                dq = ode.k_q[6, i] - ode.k_q[5, i]
                dv = ode.k_v[6, i] - ode.k_v[5, i]
                num += dq * dq + dv * dv
        else:
            forward_dynamics(plant, pi, ys[:n], ys[n:2 * n], tau, ws, ode.k_v[stage])
            if stage == 5:
                for i in range(2 * n):
                    ode.y_new[i] = ys[i]  # stage 6's point, for the stiffness estimate
    err = 0.0
    for i in range(n):
        eq = 0.0
        ev = 0.0
        for j in range(7):
            eq += DP_E[j] * ode.k_q[j, i]
            ev += DP_E[j] * ode.k_v[j, i]
        err = worse(err, abs(h * eq) / error_weight(x, ode.y_new, i, rtol, atol))
        err = worse(err, abs(h * ev) / error_weight(x, ode.y_new, n + i, rtol, atol))
    stiff = h * np.sqrt(num / den) if den > 0.0 else 0.0
    return finite_step(err, ode.y_new, n), stiff


@inline_kernel
def jacobian(plant, pi, x, tau, ws, ode, n):
    """The acceleration's Jacobian at ``x`` by forward differences, into ``ode``.

    ``ode.a_q`` (n, n) = d qdd / d q, ``ode.a_v`` = d qdd / d qd (f(x) from
    ``ode.k_v[0]``); ``ode.rho[0]`` an upper bound of the spectral radius of the whole
    Jacobian ``[[0, I], [a_q, a_v]]`` from the infinity norms of its blocks.
    """
    ys = ode.y_stage
    col = ode.k_v[1]
    for j in range(2 * n):
        for i in range(2 * n):
            ys[i] = x[i]
        d = FD_STEP * max(abs(x[j]), 1.0)
        ys[j] = x[j] + d
        d = ys[j] - x[j]  # the step as represented
        forward_dynamics(plant, pi, ys[:n], ys[n:2 * n], tau, ws, col)
        for i in range(n):
            v = (col[i] - ode.k_v[0, i]) / d
            if j < n:
                ode.a_q[i, j] = v
            else:
                ode.a_v[i, j - n] = v
    nq = 0.0
    nv = 0.0
    for i in range(n):
        sq = 0.0
        sv = 0.0
        for j in range(n):
            sq += abs(ode.a_q[i, j])
            sv += abs(ode.a_v[i, j])
        nq = max(nq, sq)
        nv = max(nv, sv)
    # |lambda| of [[0, I], [a_q, a_v]]: lambda^2 u = a_q u + lambda a_v u, so
    # |lambda|^2 <= |a_q| + |lambda| |a_v| (any induced norm)
    ode.rho[0] = 0.5 * (nv + np.sqrt(nv * nv + 4.0 * nq))


@inline_kernel
def rosenbrock_step(plant, pi, x, tau, h, ws, ode, n, rtol, atol):
    """One ROS34PW2 step of size ``h`` from ``x``: ``(error, stiffness)``.

    ``ode.k_q[0]``, ``ode.k_v[0]`` hold f(x), ``ode.a_q``, ``ode.a_v`` the Jacobian
    (:func:`jacobian`); the stage increments go into ``ode.u`` (4, 2n), the new point
    into ``ode.y_new``. ``(I / (h gamma) - J) u = r`` is solved by its blocks: with
    ``s = 1 / (h gamma)``, ``(s I - a_v - a_q / s) u_v = r_v + a_q r_q / s`` (LU with
    partial pivoting, once a step) and ``u_q = (r_q + u_v) / s``. The stiffness is
    ``h rho`` (:func:`jacobian`'s bound).
    """
    hg = h * ROS_GAMMA  # 1 / s
    inv_h = 1.0 / h
    lu = ode.lu
    for i in range(n):
        for j in range(n):
            lu[i, j] = -ode.a_v[i, j] - ode.a_q[i, j] * hg
        lu[i, i] += 1.0 / hg
    lu_factor(lu, ode.pivot, n)
    ys = ode.y_stage
    r = ode.r
    for stage in range(4):
        if stage == 0:
            for i in range(n):
                r[i] = ode.k_q[0, i]
                r[n + i] = ode.k_v[0, i]
        else:
            for i in range(2 * n):
                v = x[i]
                for j in range(stage):
                    v += ROS_A[stage, j] * ode.u[j, i]
                ys[i] = v
            forward_dynamics(plant, pi, ys[:n], ys[n:2 * n], tau, ws, ode.k_v[1])
            for i in range(n):
                r[i] = ys[n + i]
                r[n + i] = ode.k_v[1, i]
        for i in range(2 * n):
            v = r[i]
            for j in range(stage):
                v += ROS_C[stage, j] * inv_h * ode.u[j, i]
            r[i] = v
        # u_v = LU \ (r_v + a_q r_q / s); u_q = (r_q + u_v) / s
        u = ode.u[stage]
        for i in range(n):
            v = r[n + i]
            for j in range(n):
                v += ode.a_q[i, j] * r[j] * hg
            u[n + i] = v
        lu_solve(lu, ode.pivot, u[n:2 * n], n)
        for i in range(n):
            u[i] = (r[i] + u[n + i]) * hg
    err = 0.0
    for i in range(2 * n):
        y = x[i]
        for j in range(4):
            y += ROS_M[j] * ode.u[j, i]
        ode.y_new[i] = y
    for i in range(2 * n):
        e = 0.0
        for j in range(4):
            e += ROS_E[j] * ode.u[j, i]
        err = worse(err, abs(e) / error_weight(x, ode.y_new, i, rtol, atol))
    return finite_step(err, ode.y_new, n), h * ode.rho[0]
