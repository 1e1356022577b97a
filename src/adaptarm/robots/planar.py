"""Serial planar arms with revolute joints: dynamics, regressor and parameter table.

Geometry. Link ``i`` (0-based) has length ``l_i``; joint angles ``q_i`` are relative,
the absolute angle of link ``i`` is ``phi_i = q_0 + ... + q_i`` measured from the
horizontal ``x`` axis, gravity ``g`` acts along ``-y``. Joint ``i`` sits at ``p_i``
(``p_0`` at the origin), ``p_{i+1} = p_i + l_i e(phi_i)`` with ``e(phi) = (cos, sin)``.

Standard (lumped) parameters, linear in the dynamics, six per joint, laid out as
``pi = [m_0, hx_0, hy_0, J_0, ..., m_{n-1}, .., J_{n-1}, v_0..v_{n-1}, k_0..k_{n-1}]``:

- ``m_i``: link mass [kg];
- ``hx_i, hy_i``: first moment of mass about joint ``i`` in the link frame [kg m]
  (``m_i`` times the centre of mass, ``x`` along the link);
- ``J_i``: rotational inertia about the joint axis [kg m^2];
- ``v_i``: viscous friction [N m s/rad]; ``k_i``: Coulomb friction [N m].

Physical parameters (a point mass at a known distance, a link inertia, a friction
coefficient) are columns in that basis: ``pi = sum_j theta_j a_j``, so for any split
of the physical parameters into unknown ``U`` and known ``K``,
``tau = Y(q, qd, qdd) pi = W P + tau_known`` with ``W = Y A_U`` and
``tau_known = Y A_K theta_K`` -- exactly, for every split.

Three independent computations are kept on purpose, so that tests can check one
against another: the regressor ``Y`` (unit wrenches), the mass matrix (closed form)
and recursive Newton-Euler inverse dynamics.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Coulomb friction modes (config field ``robot.coulomb``).
COULOMB_SIGN = 0
COULOMB_TANH = 1


def n_standard(n_joints: int) -> int:
    """Length of the standard parameter vector of an ``n_joints`` planar arm."""
    return 6 * n_joints


@njit(cache=True)
def coulomb(qd, mode, eps):
    """Coulomb friction shape: ``sign(qd)`` (``sign(0) = 0``) or ``tanh(qd / eps)``."""
    if mode == COULOMB_SIGN:
        if qd > 0.0:
            return 1.0
        if qd < 0.0:
            return -1.0
        return 0.0
    return np.tanh(qd / eps)


@njit(cache=True)
def regressor(lengths, gravity, mode, eps, q, qd, qdd, out):
    """Fill ``out`` (n, 6n) with ``Y`` such that ``tau = Y(q, qd, qdd) @ pi``.

    Each column is the torque produced by one unit standard parameter: the wrench
    that parameter puts on its link, carried back to every joint at or before it.
    """
    n = q.shape[0]
    out[:, :] = 0.0
    px = np.empty(n)
    py = np.empty(n)
    phi = 0.0
    om = 0.0
    al = 0.0
    x = 0.0
    y = 0.0
    ax = 0.0
    ay = gravity  # gravity as an upward acceleration of the base
    for k in range(n):
        phi += q[k]
        om += qd[k]
        al += qdd[k]
        c = np.cos(phi)
        s = np.sin(phi)
        px[k] = x
        py[k] = y
        om2 = om * om
        # unit first moment along the link, e = (c, s): force and moment about p_k
        fxx = -al * s - om2 * c
        fxy = al * c - om2 * s
        nx = c * ay - s * ax
        # unit first moment across the link, e_perp = (-s, c)
        fyx = -al * c + om2 * s
        fyy = -al * s - om2 * c
        ny = -s * ay - c * ax
        for i in range(k + 1):
            dx = x - px[i]
            dy = y - py[i]
            out[i, 4 * k] = dx * ay - dy * ax
            out[i, 4 * k + 1] = nx + dx * fxy - dy * fxx
            out[i, 4 * k + 2] = ny + dx * fyy - dy * fyx
            out[i, 4 * k + 3] = al
        lk = lengths[k]
        x += lk * c
        y += lk * s
        ax += lk * (-al * s - om2 * c)
        ay += lk * (al * c - om2 * s)
    for i in range(n):
        out[i, 4 * n + i] = qd[i]
        out[i, 5 * n + i] = coulomb(qd[i], mode, eps)


@njit(cache=True)
def mass_matrix(lengths, pi, q, out):
    """Fill ``out`` (n, n) with ``M(q)`` for standard parameters ``pi`` (closed form).

    ``M_ij = sum_{k >= max(i, j)} J_k + r_k.(2 p_k - p_i - p_j)
    + m_k (p_k - p_i).(p_k - p_j)``, with ``r_k`` the first moment in the world frame.
    """
    n = q.shape[0]
    px = np.empty(n)
    py = np.empty(n)
    rx = np.empty(n)
    ry = np.empty(n)
    phi = 0.0
    x = 0.0
    y = 0.0
    for k in range(n):
        phi += q[k]
        c = np.cos(phi)
        s = np.sin(phi)
        px[k] = x
        py[k] = y
        rx[k] = pi[4 * k + 1] * c - pi[4 * k + 2] * s
        ry[k] = pi[4 * k + 1] * s + pi[4 * k + 2] * c
        x += lengths[k] * c
        y += lengths[k] * s
    for i in range(n):
        for j in range(i, n):
            acc = 0.0
            for k in range(j, n):
                m = pi[4 * k]
                dix = px[k] - px[i]
                diy = py[k] - py[i]
                djx = px[k] - px[j]
                djy = py[k] - py[j]
                acc += (pi[4 * k + 3] + rx[k] * (dix + djx) + ry[k] * (diy + djy)
                        + m * (dix * djx + diy * djy))
            out[i, j] = acc
            out[j, i] = acc


@njit(cache=True)
def inverse_dynamics(lengths, gravity, mode, eps, pi, q, qd, qdd):
    """Joint torques ``M qdd + V + G + F`` by recursive Newton-Euler, shape (n,)."""
    n = q.shape[0]
    fx = np.empty(n)
    fy = np.empty(n)
    mom = np.empty(n)
    ex = np.empty(n)
    ey = np.empty(n)
    phi = 0.0
    om = 0.0
    al = 0.0
    ax = 0.0
    ay = gravity
    for k in range(n):
        phi += q[k]
        om += qd[k]
        al += qdd[k]
        c = np.cos(phi)
        s = np.sin(phi)
        ex[k] = c
        ey[k] = s
        m = pi[4 * k]
        rx = pi[4 * k + 1] * c - pi[4 * k + 2] * s
        ry = pi[4 * k + 1] * s + pi[4 * k + 2] * c
        om2 = om * om
        fx[k] = m * ax - al * ry - om2 * rx
        fy[k] = m * ay + al * rx - om2 * ry
        mom[k] = pi[4 * k + 3] * al + rx * ay - ry * ax
        lk = lengths[k]
        ax += lk * (-al * s - om2 * c)
        ay += lk * (al * c - om2 * s)
    tau = np.empty(n)
    gx = 0.0
    gy = 0.0
    nz = 0.0
    for k in range(n - 1, -1, -1):
        lk = lengths[k]
        nz = mom[k] + nz + lk * (ex[k] * gy - ey[k] * gx)
        gx += fx[k]
        gy += fy[k]
        tau[k] = nz + pi[4 * n + k] * qd[k] + pi[5 * n + k] * coulomb(qd[k], mode, eps)
    return tau


@njit(cache=True)
def cholesky_solve(a, b):
    """Solve ``a x = b`` for a small symmetric positive definite ``a`` (n, n).

    Hand-written because LAPACK's call overhead dominates at n <= 7 in the hot
    path; ``tests/test_robots.py`` checks it against ``numpy.linalg.solve``.
    """
    n = b.shape[0]
    low = np.zeros((n, n))
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= low[j, k] * low[j, k]
        if d <= 0.0:
            return np.full(n, np.nan)
        ljj = np.sqrt(d)
        low[j, j] = ljj
        for i in range(j + 1, n):
            v = a[i, j]
            for k in range(j):
                v -= low[i, k] * low[j, k]
            low[i, j] = v / ljj
    z = np.empty(n)
    for i in range(n):
        v = b[i]
        for k in range(i):
            v -= low[i, k] * z[k]
        z[i] = v / low[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        v = z[i]
        for k in range(i + 1, n):
            v -= low[k, i] * x[k]
        x[i] = v / low[i, i]
    return x


@njit(cache=True)
def forward_dynamics(lengths, gravity, mode, eps, pi, q, qd, tau):
    """Joint accelerations ``M^-1 (tau - V - G - F)``, shape (n,)."""
    n = q.shape[0]
    bias = inverse_dynamics(lengths, gravity, mode, eps, pi, q, qd, np.zeros(n))
    m = np.empty((n, n))
    mass_matrix(lengths, pi, q, m)
    return cholesky_solve(m, tau - bias)


def energy(lengths, gravity, pi, q, qd):
    """Kinetic plus potential energy [J] of the rigid arm (friction excluded)."""
    n = len(q)
    m = np.empty((n, n))
    mass_matrix(np.asarray(lengths, float), np.asarray(pi, float), np.asarray(q, float), m)
    kinetic = 0.5 * qd @ m @ qd
    phi = np.cumsum(q)
    y = np.concatenate([[0.0], np.cumsum(np.asarray(lengths) * np.sin(phi))])[:n]
    ry = pi[1:4 * n:4] * np.sin(phi) + pi[2:4 * n:4] * np.cos(phi)
    potential = gravity * np.sum(pi[0:4 * n:4] * y + ry)
    return kinetic + potential
