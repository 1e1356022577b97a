"""Rigid-body kernels of a serial chain: kinematics, RNEA, mass matrix, forward dynamics.

The chain is :mod:`adaptarm.robots.tree`'s. Spatial algebra in each body's own frame
(joint i's), Pinocchio's conventions: a motion is (linear, angular), a force (force,
moment), a body's inertia its 10 dynamic
parameters ``m, m c, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz`` (about the frame's origin),
read from the standard vector ``pi`` (:mod:`adaptarm.robots.urdf`'s layout). One
kinematics pass (:func:`kinematics`) gives every body's placement and its Jacobian's
columns ``jac[i, j]``, joint j's motion axis seen from body i (j <= i); then

- RNEA: ``tau_j = sum_{i >= j} jac[i, j] . f_i``, ``f_i = I_i a_i + v_i x* I_i v_i``;
- the mass matrix: ``M_jk = sum_{i >= j, k} jac[i, j] . (I_i jac[i, k])``, linear in
  ``pi`` (an estimate need not be a physical body);
- forward dynamics: that M, RNEA at zero acceleration as the bias, and a Cholesky
  solve, sharing the kinematics pass: the plant's. The articulated-body algorithm
  (:mod:`adaptarm.robots.tree_aba`, O(n)) is tested equal; one call of it measured
  6-12 % faster for 3 to 7 joints (``benchmarks/bench_aba.py``), but in the compiled
  loop the UR5's sample 4 % slower and the Panda's 1 % faster (docs/benchmarks.md),
  so the plant keeps this one.

``tree`` is any named tuple with :class:`~adaptarm.robots.tree.ChainArrays`' fields
(the plant :class:`adaptarm.plants.tree.TreePlant` is one). The kernels are Python
for Python callers and compiled, called, for compiled ones (:func:`~adaptarm.jit.call_kernel`);
sums are written out, so both round alike.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptarm.jit import call_kernel, inline_kernel
from adaptarm.robots.small_linalg import cholesky_solve_inplace


class TreeWorkspace(NamedTuple):
    """Scratch of the tree kernels (n joints); every field is overwritten by each call."""

    rot: np.ndarray    #: (n, 3, 3) body i's axes in body i-1's frame, at q
    pos: np.ndarray    #: (n, 3) body i's origin in body i-1's frame [m]
    jac: np.ndarray    #: (n, n, 6) joint j's motion axis in body i's frame (j <= i)
    vel: np.ndarray    #: (n, 6) body velocities J qd
    velr: np.ndarray   #: (n, 6) J qd_r (Slotine-Li's reference rates)
    acc: np.ndarray    #: (n, 6) accelerations (gravity as a base acceleration)
    phi: np.ndarray    #: (2, 6, 10) a body's regressor, and scratch
    force: np.ndarray  #: (2, 6) scratch forces
    mm: np.ndarray     #: (n, n) the mass matrix of forward dynamics (its Cholesky factor)
    rhs: np.ndarray    #: (n,) its right-hand side
    net: np.ndarray    #: (n,) the torque net of friction (the plant's)


@inline_kernel
def tree_workspace(n):
    """A zero-filled :class:`TreeWorkspace` for n joints."""
    return TreeWorkspace(np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, n, 6)),
                         np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6)),
                         np.zeros((2, 6, 10)), np.zeros((2, 6)), np.zeros((n, n)),
                         np.zeros(n), np.zeros(n))


@inline_kernel
def motion_to_child(rot, pos, x, out):
    """``out`` = the motion ``x`` (6,) of the parent's frame seen from the child's.

    ``rot``, ``pos``: the child's axes and origin in the parent's frame.
    """
    u0 = x[0] - (pos[1] * x[5] - pos[2] * x[4])
    u1 = x[1] - (pos[2] * x[3] - pos[0] * x[5])
    u2 = x[2] - (pos[0] * x[4] - pos[1] * x[3])
    w0, w1, w2 = x[3], x[4], x[5]
    for r in range(3):
        out[r] = rot[0, r] * u0 + rot[1, r] * u1 + rot[2, r] * u2
        out[3 + r] = rot[0, r] * w0 + rot[1, r] * w1 + rot[2, r] * w2


@inline_kernel
def joint_motion(tree, b, rate, out):
    """``out`` (6,) = joint b's motion subspace times ``rate``, in its frame."""
    a = tree.axis[b]
    lin = 0 if tree.prismatic[b] == 1 else 3
    for r in range(6):
        out[r] = 0.0
    for r in range(3):
        out[lin + r] = a[r] * rate


@inline_kernel
def placements(tree, q, ws):
    """Each body's placement in its parent's frame at ``q`` (n,) into ``ws.rot``, ``ws.pos``."""
    n = q.shape[0]
    for b in range(n):
        r0, t0, a = tree.rotation[b], tree.translation[b], tree.axis[b]
        rot, pos = ws.rot[b], ws.pos[b]
        if tree.prismatic[b] == 1:
            for r in range(3):
                rot[r, 0], rot[r, 1], rot[r, 2] = r0[r, 0], r0[r, 1], r0[r, 2]
                pos[r] = t0[r] + (r0[r, 0] * a[0] + r0[r, 1] * a[1] + r0[r, 2] * a[2]) * q[b]
            continue
        c, s = math.cos(q[b]), math.sin(q[b])
        v = 1.0 - c
        # Rodrigues: c I + (1 - c) a a^T + s [a]x
        j00, j01, j02 = c + v * a[0] * a[0], v * a[0] * a[1] - s * a[2], v * a[0] * a[2] + s * a[1]
        j10, j11, j12 = v * a[1] * a[0] + s * a[2], c + v * a[1] * a[1], v * a[1] * a[2] - s * a[0]
        j20, j21, j22 = v * a[2] * a[0] - s * a[1], v * a[2] * a[1] + s * a[0], c + v * a[2] * a[2]
        for r in range(3):
            rot[r, 0] = r0[r, 0] * j00 + r0[r, 1] * j10 + r0[r, 2] * j20
            rot[r, 1] = r0[r, 0] * j01 + r0[r, 1] * j11 + r0[r, 2] * j21
            rot[r, 2] = r0[r, 0] * j02 + r0[r, 1] * j12 + r0[r, 2] * j22
            pos[r] = t0[r]


@call_kernel
def kinematics(tree, q, ws):
    """Placements and Jacobian columns at ``q`` (n,) into ``ws`` (``rot``, ``pos``, ``jac``)."""
    n = q.shape[0]
    placements(tree, q, ws)
    for i in range(n):
        for j in range(i):
            motion_to_child(ws.rot[i], ws.pos[i], ws.jac[i - 1, j], ws.jac[i, j])
        joint_motion(tree, i, 1.0, ws.jac[i, i])
        for j in range(i + 1, n):
            for r in range(6):
                ws.jac[i, j, r] = 0.0


@inline_kernel
def body_velocities(ws, rates, out):
    """``out[i]`` = body i's velocity ``J_i rates`` (``ws.jac`` current)."""
    n = rates.shape[0]
    for i in range(n):
        for r in range(6):
            acc = 0.0
            for j in range(i + 1):
                acc += ws.jac[i, j, r] * rates[j]
            out[i, r] = acc


@inline_kernel
def motion_cross(x, y, out):
    """``out`` = ``x`` x ``y``, the motion cross product (6,)."""
    out[0] = x[4] * y[2] - x[5] * y[1] + x[1] * y[5] - x[2] * y[4]
    out[1] = x[5] * y[0] - x[3] * y[2] + x[2] * y[3] - x[0] * y[5]
    out[2] = x[3] * y[1] - x[4] * y[0] + x[0] * y[4] - x[1] * y[3]
    out[3] = x[4] * y[5] - x[5] * y[4]
    out[4] = x[5] * y[3] - x[3] * y[5]
    out[5] = x[3] * y[4] - x[4] * y[3]


@inline_kernel
def accelerations(tree, ws, qd, qdd, with_gravity):
    """``ws.acc[i]`` = ``Jdot_i(qd) qd_r + J_i qdd`` (+ gravity's), ``ws.velr`` = J qd_r.

    The rate of change of body i's Jacobian along ``qd`` applied to qd_r, by the
    recursion ``a_i = X_i a_{i-1} + S_i qdd_i + (J_i qd_r) x (S_i qd_i)``; the base's
    acceleration is ``-gravity`` (with ``with_gravity``), else 0.
    """
    n = qd.shape[0]
    base = ws.force[0]
    for r in range(3):
        base[r] = -tree.gravity[r] if with_gravity else 0.0
        base[3 + r] = 0.0
    step = ws.force[1]
    for i in range(n):
        parent = base if i == 0 else ws.acc[i - 1]
        motion_to_child(ws.rot[i], ws.pos[i], parent, ws.acc[i])
        joint_motion(tree, i, qd[i], step)
        a = ws.acc[i]
        w = ws.velr[i]
        # (w x step) with step = S qd_i, written into acc: a += w x step + S qdd_i
        c0 = w[4] * step[2] - w[5] * step[1] + w[1] * step[5] - w[2] * step[4]
        c1 = w[5] * step[0] - w[3] * step[2] + w[2] * step[3] - w[0] * step[5]
        c2 = w[3] * step[1] - w[4] * step[0] + w[0] * step[4] - w[1] * step[3]
        c3 = w[4] * step[5] - w[5] * step[4]
        c4 = w[5] * step[3] - w[3] * step[5]
        c5 = w[3] * step[4] - w[4] * step[3]
        joint_motion(tree, i, qdd[i], step)
        a[0] += c0 + step[0]
        a[1] += c1 + step[1]
        a[2] += c2 + step[2]
        a[3] += c3 + step[3]
        a[4] += c4 + step[4]
        a[5] += c5 + step[5]


@inline_kernel
def inertia_times(pi, b, x, out):
    """``out`` (6,) = body b's inertia (parameters ``pi[10 b:10 b + 10]``) times motion ``x``.

    ``f = m v + w x h``, ``n = I w + h x v`` with ``h = m c``, ``I`` about the origin.
    """
    p = pi[10 * b:10 * b + 10]
    m, hx, hy, hz = p[0], p[1], p[2], p[3]
    vx, vy, vz, wx, wy, wz = x[0], x[1], x[2], x[3], x[4], x[5]
    out[0] = m * vx + (wy * hz - wz * hy)
    out[1] = m * vy + (wz * hx - wx * hz)
    out[2] = m * vz + (wx * hy - wy * hx)
    out[3] = p[4] * wx + p[5] * wy + p[7] * wz + (hy * vz - hz * vy)
    out[4] = p[5] * wx + p[6] * wy + p[8] * wz + (hz * vx - hx * vz)
    out[5] = p[7] * wx + p[8] * wy + p[9] * wz + (hx * vy - hy * vx)


@inline_kernel
def force_cross(x, f, out):
    """``out`` = ``x`` x* ``f``, the cross product of a motion and a force (6,)."""
    out[0] = x[4] * f[2] - x[5] * f[1]
    out[1] = x[5] * f[0] - x[3] * f[2]
    out[2] = x[3] * f[1] - x[4] * f[0]
    out[3] = x[4] * f[5] - x[5] * f[4] + x[1] * f[2] - x[2] * f[1]
    out[4] = x[5] * f[3] - x[3] * f[5] + x[2] * f[0] - x[0] * f[2]
    out[5] = x[3] * f[4] - x[4] * f[3] + x[0] * f[1] - x[1] * f[0]


@inline_kernel
def rnea_after_kinematics(tree, pi, qd, qdd, ws, with_gravity, out):
    """Inverse dynamics ``M qdd + C qd + G`` into ``out`` (n,), :func:`kinematics` done."""
    n = qd.shape[0]
    body_velocities(ws, qd, ws.vel)
    for i in range(n):
        for r in range(6):
            ws.velr[i, r] = ws.vel[i, r]
    accelerations(tree, ws, qd, qdd, with_gravity)
    iv, f = ws.force[0], ws.force[1]
    for j in range(n):
        out[j] = 0.0
    for i in range(n):
        v = ws.vel[i]
        inertia_times(pi, i, v, iv)
        force_cross(v, iv, f)
        inertia_times(pi, i, ws.acc[i], iv)
        for r in range(6):
            f[r] += iv[r]
        for j in range(i + 1):
            col = ws.jac[i, j]
            out[j] += (col[0] * f[0] + col[1] * f[1] + col[2] * f[2] + col[3] * f[3]
                       + col[4] * f[4] + col[5] * f[5])


@call_kernel
def rnea(tree, pi, q, qd, qdd, ws, out):
    """Inverse dynamics of the rigid bodies (no friction) into ``out`` (n,): Pinocchio's rnea.

    Parameters
    ----------
    tree : ChainArrays-like
        The chain.
    pi : ndarray, shape (s,)
        Standard parameters (bodies first).
    q, qd, qdd : ndarray, shape (n,)
        The state and acceleration.
    ws : TreeWorkspace
        Scratch.
    out : ndarray, shape (n,)
        The torques [N m or N].
    """
    kinematics(tree, q, ws)
    rnea_after_kinematics(tree, pi, qd, qdd, ws, True, out)


@inline_kernel
def mass_matrix_after_kinematics(pi, ws, out):
    """M of ``pi`` into ``out`` (n, n), both triangles, :func:`kinematics` done."""
    n = out.shape[0]
    f = ws.force[0]
    for j in range(n):
        for k in range(n):
            out[j, k] = 0.0
    for i in range(n):
        for k in range(i + 1):
            inertia_times(pi, i, ws.jac[i, k], f)
            for j in range(k + 1):
                col = ws.jac[i, j]
                out[j, k] += (col[0] * f[0] + col[1] * f[1] + col[2] * f[2] + col[3] * f[3]
                              + col[4] * f[4] + col[5] * f[5])
    for j in range(n):
        for k in range(j):
            out[j, k] = out[k, j]


@call_kernel
def mass_matrix(tree, pi, q, ws, out):
    """The joint-space mass matrix M(q) of ``pi`` (any values) into ``out`` (n, n)."""
    kinematics(tree, q, ws)
    mass_matrix_after_kinematics(pi, ws, out)


@call_kernel
def forward_dynamics(tree, pi, q, qd, tau, ws, out):
    """Joint accelerations (n,) of the rigid bodies under ``tau`` (n,): Pinocchio's aba.

    ``M(q) qdd = tau - (C(q, qd) qd + G(q))``, solved by Cholesky (friction: the caller's).
    """
    n = q.shape[0]
    kinematics(tree, q, ws)
    for i in range(n):
        ws.rhs[i] = 0.0
    rnea_after_kinematics(tree, pi, qd, ws.rhs, ws, True, out)  # the bias, at qdd = 0
    mass_matrix_after_kinematics(pi, ws, ws.mm)
    for i in range(n):
        ws.rhs[i] = tau[i] - out[i]
    cholesky_solve_inplace(ws.mm, ws.rhs, out, n)  # the planar arms' solve (NaN if not PD)
