"""The joint-torque regressor of a serial chain, in Pinocchio's 10-parameters-a-body basis.

``Y(q, qd, qd_r, qdd) pi_bodies = M(q) qdd + C(q, qd) qd_r + G(q)`` with C the matrix of
the Christoffel symbols (Pinocchio's ``computeCoriolisMatrix``; ``dM/dt - 2 C`` is
skew-symmetric), so that ``qd_r = qd`` gives ``computeJointTorqueRegressor`` and another
``qd_r`` Slotine and Li's regressor. Body i's wrench, linear in its 10 parameters::

    f_i = I_i (a_i + 1/2 v_i x w_i) + 1/2 (v_i x* I_i w_i + w_i x* I_i v_i)

with ``v_i = J_i qd``, ``w_i = J_i qd_r``, ``a_i = Jdot_i(qd) qd_r + J_i qdd`` (plus
gravity's base acceleration): symmetric in (qd, qd_r) since
``Jdot(qd) qd_r - Jdot(qd_r) qd = -(v x w)``, so it is the Christoffel symbols' bilinear
form (unique: its diagonal is ``C(q, qd) qd``); with ``w = v`` it is Newton-Euler's
``I a + v x* I v``. Row j of
body i's block is ``jac[i, j] . Phi_i`` (:mod:`adaptarm.robots.tree_dynamics`).
"""

from __future__ import annotations

from adaptarm.jit import call_kernel, inline_kernel
from adaptarm.robots.tree_dynamics import accelerations, body_velocities, kinematics


@inline_kernel
def set_inertia_regressor(x, out):
    """``out`` (6, 10) = Phi(x): ``I x = Phi(x) p`` for a body's 10 parameters p."""
    vx, vy, vz, wx, wy, wz = x[0], x[1], x[2], x[3], x[4], x[5]
    for r in range(6):
        for c in range(10):
            out[r, c] = 0.0
    out[0, 0], out[1, 0], out[2, 0] = vx, vy, vz
    out[1, 1], out[2, 1], out[4, 1], out[5, 1] = wz, -wy, -vz, vy
    out[0, 2], out[2, 2], out[3, 2], out[5, 2] = -wz, wx, vz, -vx
    out[0, 3], out[1, 3], out[3, 3], out[4, 3] = wy, -wx, -vy, vx
    out[3, 4] = wx
    out[3, 5], out[4, 5] = wy, wx
    out[4, 6] = wy
    out[3, 7], out[5, 7] = wz, wx
    out[4, 8], out[5, 8] = wz, wy
    out[5, 9] = wz


@inline_kernel
def add_cross_regressor(v, x, scale, tmp, out):
    """``out`` (6, 10) += ``scale * (v x* Phi(x))``, column by column; ``tmp`` (6, 10) scratch."""
    set_inertia_regressor(x, tmp)
    for c in range(10):
        f0, f1, f2, n0, n1, n2 = tmp[0, c], tmp[1, c], tmp[2, c], tmp[3, c], tmp[4, c], tmp[5, c]
        out[0, c] += scale * (v[4] * f2 - v[5] * f1)
        out[1, c] += scale * (v[5] * f0 - v[3] * f2)
        out[2, c] += scale * (v[3] * f1 - v[4] * f0)
        out[3, c] += scale * (v[4] * n2 - v[5] * n1 + v[1] * f2 - v[2] * f1)
        out[4, c] += scale * (v[5] * n0 - v[3] * n2 + v[2] * f0 - v[0] * f2)
        out[5, c] += scale * (v[3] * n1 - v[4] * n0 + v[0] * f1 - v[1] * f0)


@call_kernel
def body_regressor(tree, q, qd, qd_r, qdd, ws, out):
    """The bodies' regressor (module docstring) into ``out[:, :10 n]`` (rest untouched).

    Parameters
    ----------
    tree : ChainArrays-like
        The chain.
    q, qd, qd_r, qdd : ndarray, shape (n,)
        State, reference rate (``qd`` itself for inverse dynamics) and acceleration.
    ws : TreeWorkspace
        Scratch.
    out : ndarray, shape (n, s), s >= 10 n
        The regressor.
    """
    n = q.shape[0]
    kinematics(tree, q, ws)
    same = True
    for i in range(n):
        if qd_r[i] != qd[i]:
            same = False
    body_velocities(ws, qd, ws.vel)
    body_velocities(ws, qd_r, ws.velr)
    accelerations(tree, ws, qd, qdd, True)
    phi, tmp, b = ws.phi[0], ws.phi[1], ws.force[0]
    for i in range(n):
        v, w, a = ws.vel[i], ws.velr[i], ws.acc[i]
        if same:  # inverse dynamics: Phi(a) + v x* Phi(v)
            set_inertia_regressor(a, phi)
            add_cross_regressor(v, v, 1.0, tmp, phi)
        else:
            b[0] = a[0] + 0.5 * (v[4] * w[2] - v[5] * w[1] + v[1] * w[5] - v[2] * w[4])
            b[1] = a[1] + 0.5 * (v[5] * w[0] - v[3] * w[2] + v[2] * w[3] - v[0] * w[5])
            b[2] = a[2] + 0.5 * (v[3] * w[1] - v[4] * w[0] + v[0] * w[4] - v[1] * w[3])
            b[3] = a[3] + 0.5 * (v[4] * w[5] - v[5] * w[4])
            b[4] = a[4] + 0.5 * (v[5] * w[3] - v[3] * w[5])
            b[5] = a[5] + 0.5 * (v[3] * w[4] - v[4] * w[3])
            set_inertia_regressor(b, phi)
            add_cross_regressor(v, w, 0.5, tmp, phi)
            add_cross_regressor(w, v, 0.5, tmp, phi)
        for j in range(n):
            if j > i:
                for c in range(10):
                    out[j, 10 * i + c] = 0.0
                continue
            col = ws.jac[i, j]
            for c in range(10):
                out[j, 10 * i + c] = (col[0] * phi[0, c] + col[1] * phi[1, c]
                                      + col[2] * phi[2, c] + col[3] * phi[3, c]
                                      + col[4] * phi[4, c] + col[5] * phi[5, c])
