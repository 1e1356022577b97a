"""The articulated-body algorithm (Featherstone's ABA) on :mod:`adaptarm.robots.tree`'s chains.

Forward dynamics in O(n), the alternative to :func:`~adaptarm.robots.tree_dynamics.forward_dynamics`
(mass matrix + RNEA bias + Cholesky, O(n^3), the plant's: see its module docstring for
the measurements); same signature, its own workspace (:class:`AbaWorkspace`, kept out
of the plant's :class:`~adaptarm.robots.tree_dynamics.TreeWorkspace`, which the loop
carries through every call), same conventions
(:mod:`adaptarm.robots.tree_dynamics`' module docstring: Pinocchio's, a motion (linear,
angular), a force (force, moment), each body's quantities in its own frame). Three
passes over the bodies, after the placements of the kinematics pass:

1. out: ``v_i = X_i v_{i-1} + S_i qd_i``, the velocity-product acceleration
   ``c_i = (X_i v_{i-1}) x S_i qd_i``, ``IA_i = I_i`` and ``pA_i = v_i x* I_i v_i``;
2. in: ``U_i = IA_i S_i``, ``D_i = S_i . U_i``, ``u_i = tau_i - S_i . pA_i``; the parent
   gets ``X_i^T (IA_i - U_i U_i^T / D_i) X_i`` and ``X_i^T (pA_i + Ia_i c_i + U_i u_i / D_i)``;
3. out: ``a'_i = X_i a_{i-1} + c_i`` (the base's acceleration ``-gravity``),
   ``qdd_i = (u_i - U_i . a'_i) / D_i``, ``a_i = a'_i + S_i qdd_i``.

``S_i`` is the unit axis (3,) in the angular (revolute, continuous) or linear
(prismatic) half of a motion. The articulated inertias are full symmetric (6, 6)
matrices ``[[A, B], [B^T, C]]`` (force = A v + B w, moment = B^T v + C w), kept
exactly symmetric (each upper entry computed once and mirrored). Sums are written out,
so the Python and compiled versions round alike.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptarm.jit import call_kernel, inline_kernel
from adaptarm.robots.tree_dynamics import (
    force_cross,
    inertia_times,
    joint_motion,
    motion_cross,
    motion_to_child,
    placements,
)


class AbaWorkspace(NamedTuple):
    """Scratch of :func:`articulated_forward_dynamics` (n joints), overwritten by each call."""

    rot: np.ndarray    #: (n, 3, 3) body i's axes in body i-1's frame, at q
    pos: np.ndarray    #: (n, 3) body i's origin in body i-1's frame [m]
    vel: np.ndarray    #: (n, 6) body velocities
    acc: np.ndarray    #: (n, 6) accelerations (gravity as a base acceleration)
    force: np.ndarray  #: (2, 6) scratch motions and forces
    ia: np.ndarray     #: (n, 6, 6) articulated inertias
    pa: np.ndarray     #: (n, 6) articulated bias forces
    ua: np.ndarray     #: (n, 6) ``U_i = IA_i S_i``
    cb: np.ndarray     #: (n, 6) velocity-product accelerations ``c_i``
    dinv: np.ndarray   #: (n,) ``1 / D_i``
    uu: np.ndarray     #: (n,) ``u_i``
    blk: np.ndarray    #: (2, 6, 6) scratch


@inline_kernel
def aba_workspace(n):
    """A zero-filled :class:`AbaWorkspace` for n joints."""
    return AbaWorkspace(np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 6)),
                        np.zeros((n, 6)), np.zeros((2, 6)), np.zeros((n, 6, 6)),
                        np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6)), np.zeros(n),
                        np.zeros(n), np.zeros((2, 6, 6)))


@inline_kernel
def body_inertia_matrix(pi, b, out):
    """``out`` (6, 6) = body b's spatial inertia (``pi[10 b:10 b + 10]``) as a matrix.

    ``A = m 1``, ``B = -[h]x`` (``h = m c``), ``C`` the rotational inertia about the
    frame's origin: :func:`~adaptarm.robots.tree_dynamics.inertia_times` as a matrix.
    """
    p = pi[10 * b:10 * b + 10]
    m, hx, hy, hz = p[0], p[1], p[2], p[3]
    for r in range(6):
        for s in range(6):
            out[r, s] = 0.0
    out[0, 0], out[1, 1], out[2, 2] = m, m, m
    out[0, 4], out[0, 5], out[1, 3] = hz, -hy, -hz
    out[1, 5], out[2, 3], out[2, 4] = hx, hy, -hx
    for r in range(3):
        for s in range(3):
            out[3 + s, r] = out[r, 3 + s]
    out[3, 3], out[4, 4], out[5, 5] = p[4], p[6], p[9]
    out[3, 4], out[3, 5], out[4, 5] = p[5], p[7], p[8]
    out[4, 3], out[5, 3], out[5, 4] = p[5], p[7], p[8]


@inline_kernel
def rotate_block(rot, m, r0, c0, symmetric, w, out):
    """``out[r0:r0+3, c0:c0+3]`` = ``R M R^T``, ``M = m[r0:r0+3, c0:c0+3]`` (3, 3 blocks).

    ``w`` (3+, 3+) is scratch. With ``symmetric`` (M symmetric) the upper triangle is
    computed and mirrored.
    """
    for r in range(3):
        for s in range(3):
            w[r, s] = (m[r0 + r, c0] * rot[s, 0] + m[r0 + r, c0 + 1] * rot[s, 1]
                       + m[r0 + r, c0 + 2] * rot[s, 2])
    for r in range(3):
        for s in range(r if symmetric else 0, 3):
            out[r0 + r, c0 + s] = rot[r, 0] * w[0, s] + rot[r, 1] * w[1, s] + rot[r, 2] * w[2, s]
            if symmetric:
                out[r0 + s, c0 + r] = out[r0 + r, c0 + s]


@inline_kernel
def inertia_to_parent(rot, pos, ia, tmp, out):
    """``out`` (6, 6) += ``X^T ia X``: a child's articulated inertia ``ia`` (6, 6), moved.

    ``X^T ia X`` is ``ia`` in the parent's frame (``rot``, ``pos``: the child's axes and
    origin there). Rotated (``R A R^T``, ...), ``[[A, B], [B^T, C]]`` moves to
    ``[[A, B - A P], [., C + P B - B^T P - P A P]]``, ``P = [pos]x``. ``tmp`` (2, 6, 6)
    is scratch. ``ia`` and ``out`` symmetric, so is the sum.
    """
    rt, w = tmp[0], tmp[1]
    rotate_block(rot, ia, 0, 0, True, w, rt)
    rotate_block(rot, ia, 0, 3, False, w, rt)
    rotate_block(rot, ia, 3, 3, True, w, rt)
    p0, p1, p2 = pos[0], pos[1], pos[2]
    for r in range(3):
        a0, a1, a2 = rt[r, 0], rt[r, 1], rt[r, 2]  # row r of A, crossed with p: (A P)[r]
        w[r, 0] = rt[r, 3] - (a1 * p2 - a2 * p1)    # B_new = B - A P
        w[r, 1] = rt[r, 4] - (a2 * p0 - a0 * p2)
        w[r, 2] = rt[r, 5] - (a0 * p1 - a1 * p0)
    for s in range(3):
        b0, b1, b2 = rt[0, 3 + s], rt[1, 3 + s], rt[2, 3 + s]  # K = P B, by columns
        w[3, s], w[4, s], w[5, s] = p1 * b2 - p2 * b1, p2 * b0 - p0 * b2, p0 * b1 - p1 * b0
        b0, b1, b2 = w[0, s], w[1, s], w[2, s]                  # L = P B_new
        w[3, 3 + s], w[4, 3 + s] = p1 * b2 - p2 * b1, p2 * b0 - p0 * b2
        w[5, 3 + s] = p0 * b1 - p1 * b0
    for r in range(3):
        for s in range(r, 3):
            out[r, s] += rt[r, s]
            out[s, r] = out[r, s]
            out[3 + r, 3 + s] += rt[3 + r, 3 + s] + w[3 + r, 3 + s] + w[3 + s, r]
            out[3 + s, 3 + r] = out[3 + r, 3 + s]
        for s in range(3):
            out[r, 3 + s] += w[r, s]
            out[3 + s, r] = out[r, 3 + s]


@inline_kernel
def force_to_parent(rot, pos, f, out):
    """``out`` (6,) += ``X^T f``: a child's force ``f`` (6,) in the parent's frame."""
    f0 = rot[0, 0] * f[0] + rot[0, 1] * f[1] + rot[0, 2] * f[2]
    f1 = rot[1, 0] * f[0] + rot[1, 1] * f[1] + rot[1, 2] * f[2]
    f2 = rot[2, 0] * f[0] + rot[2, 1] * f[1] + rot[2, 2] * f[2]
    out[0] += f0
    out[1] += f1
    out[2] += f2
    for r in range(3):
        out[3 + r] += rot[r, 0] * f[3] + rot[r, 1] * f[4] + rot[r, 2] * f[5]
    out[3] += pos[1] * f2 - pos[2] * f1
    out[4] += pos[2] * f0 - pos[0] * f2
    out[5] += pos[0] * f1 - pos[1] * f0


@inline_kernel
def articulated_pass_in(tree, tau, ws, out):
    """ABA's pass 2 (see the module docstring); False, and ``out`` NaN, if a ``D_i <= 0``."""
    n = tau.shape[0]
    f = ws.force[0]
    for i in range(n - 1, -1, -1):
        ia, pa, u_i, c = ws.ia[i], ws.pa[i], ws.ua[i], ws.cb[i]
        a = tree.axis[i]
        lin = 0 if tree.prismatic[i] == 1 else 3
        for r in range(6):
            u_i[r] = ia[r, lin] * a[0] + ia[r, lin + 1] * a[1] + ia[r, lin + 2] * a[2]
        d = u_i[lin] * a[0] + u_i[lin + 1] * a[1] + u_i[lin + 2] * a[2]
        if not d > 0.0:  # M(q) not positive definite: as the Cholesky solve
            for r in range(n):
                out[r] = math.nan
            return False
        dinv = 1.0 / d
        ws.dinv[i] = dinv
        ws.uu[i] = tau[i] - (pa[lin] * a[0] + pa[lin + 1] * a[1] + pa[lin + 2] * a[2])
        if i == 0:
            break
        for r in range(6):
            ur = u_i[r] * dinv
            for s in range(r, 6):
                ia[r, s] -= ur * u_i[s]
                ia[s, r] = ia[r, s]
        ud = ws.uu[i] * dinv
        for r in range(6):
            f[r] = (pa[r] + (ia[r, 0] * c[0] + ia[r, 1] * c[1] + ia[r, 2] * c[2]
                             + ia[r, 3] * c[3] + ia[r, 4] * c[4] + ia[r, 5] * c[5])
                    + u_i[r] * ud)
        force_to_parent(ws.rot[i], ws.pos[i], f, ws.pa[i - 1])
        inertia_to_parent(ws.rot[i], ws.pos[i], ia, ws.blk, ws.ia[i - 1])
    return True


@call_kernel
def articulated_forward_dynamics(tree, pi, q, qd, tau, ws, out):
    """Joint accelerations (n,) of the rigid bodies under ``tau`` (n,) by ABA: Pinocchio's aba.

    Parameters
    ----------
    tree : ChainArrays-like
        The chain.
    pi : ndarray, shape (s,)
        Standard parameters (bodies first; friction is the caller's).
    q, qd, tau : ndarray, shape (n,)
        The state and the joint torques [N m or N].
    ws : AbaWorkspace
        Scratch (:func:`aba_workspace`).
    out : ndarray, shape (n,)
        The accelerations; NaN if M(q) is not positive definite (a ``D_i <= 0``).
    """
    n = q.shape[0]
    placements(tree, q, ws)
    step = ws.force[1]
    for i in range(n):
        v = ws.vel[i]
        if i == 0:
            for r in range(6):
                v[r] = 0.0
        else:
            motion_to_child(ws.rot[i], ws.pos[i], ws.vel[i - 1], v)
        joint_motion(tree, i, qd[i], step)
        motion_cross(v, step, ws.cb[i])
        for r in range(6):
            v[r] += step[r]
        body_inertia_matrix(pi, i, ws.ia[i])
        inertia_times(pi, i, v, step)
        force_cross(v, step, ws.pa[i])
    if not articulated_pass_in(tree, tau, ws, out):
        return
    base = ws.force[0]
    for r in range(3):
        base[r] = -tree.gravity[r]
        base[3 + r] = 0.0
    for i in range(n):
        parent = base if i == 0 else ws.acc[i - 1]
        acc, c, u_i = ws.acc[i], ws.cb[i], ws.ua[i]
        motion_to_child(ws.rot[i], ws.pos[i], parent, acc)
        for r in range(6):
            acc[r] += c[r]
        qdd = (ws.uu[i] - (u_i[0] * acc[0] + u_i[1] * acc[1] + u_i[2] * acc[2]
                           + u_i[3] * acc[3] + u_i[4] * acc[4] + u_i[5] * acc[5])) * ws.dinv[i]
        out[i] = qdd
        lin = 0 if tree.prismatic[i] == 1 else 3
        a = tree.axis[i]
        for r in range(3):
            acc[lin + r] += a[r] * qdd
