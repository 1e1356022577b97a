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

The kernels take the joint count from ``len(lengths)``. Given the lengths as a tuple
(as the simulator does), that count is part of the compiled type: Numba compiles one
version a joint count, with every loop over the joints of known length, which LLVM
unrolls (forward dynamics of the paper's arm: about 145 ns with a lengths array,
115 ns with a tuple, bit for bit the same results). An array works too, compiled once
for every count.
"""

from __future__ import annotations

import math

import numpy as np

from adaptarm.enums import Coulomb
from adaptarm.jit import inline_kernel, kernel
from adaptarm.robots.small_linalg import cholesky_solve_inplace


def n_standard(n_joints: int) -> int:
    """Length of the standard parameter vector of an ``n_joints`` planar arm."""
    return 6 * n_joints


@inline_kernel
def coulomb(qd, mode, eps):
    """Coulomb friction shape: ``sign(qd)`` (``sign(0) = 0``) or ``tanh(qd / eps)``.

    ``mode`` is a :class:`~adaptarm.enums.Coulomb`.

    tanh is evaluated as ``expm1(2x) / (expm1(2x) + 2)``: accurate to rounding for
    every x, and about three times cheaper than libm's tanh in the hot loop
    (``tests/test_robots.py`` compares it with ``numpy.tanh``).
    """
    if mode == Coulomb.SIGN:
        if qd > 0.0:
            return 1.0
        if qd < 0.0:
            return -1.0
        return 0.0
    x = qd / eps
    if x > 20.0:
        return 1.0
    if x < -20.0:
        return -1.0
    em = math.expm1(2.0 * x)
    return em / (em + 2.0)


@inline_kernel
def workspace(n):
    """Scratch memory for the ``*_ws`` kernels of an ``n``-joint arm, shape (12 + n, n).

    Rows 0-3 :func:`frames`, 4-5 :func:`first_moments`, 6-8 Newton-Euler's link
    wrenches, 9 to 8 + n the mass matrix of :func:`forward_dynamics_ws`; then the
    memo of :func:`regressor_ws` (NaN: nothing yet): row 9 + n the angles ``q`` that
    rows 0-3 hold the frames of, 10 + n the velocities whose Coulomb shapes row
    11 + n holds. The memo is keyed by ``q`` and ``qd`` only: a workspace serves one
    arm (its lengths, friction shape and ``eps``).
    """
    ws = np.empty((12 + n, n))
    ws[9 + n:] = np.nan
    return ws


@inline_kernel
def same_number(a, b):
    """``a`` and ``b`` are the same number: equal, and zeros of the same sign (not NaN)."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))


@inline_kernel
def frames(lengths, q, ws):
    """Forward kinematics into ``ws``: rows 0-3 = cos(phi), sin(phi), joint x, joint y.

    Row ``9 + n`` keeps ``q`` (:func:`frames_memo`).
    """
    n = len(lengths)
    phi = 0.0
    x = 0.0
    y = 0.0
    for k in range(n):
        phi += q[k]
        c = math.cos(phi)
        s = math.sin(phi)
        ws[0, k] = c
        ws[1, k] = s
        ws[2, k] = x
        ws[3, k] = y
        ws[9 + n, k] = q[k]
        x += lengths[k] * c
        y += lengths[k] * s


@inline_kernel
def frames_memo(lengths, q, ws):
    """:func:`frames` unless ``ws`` holds those of this very ``q`` already.

    The controller's two regressors of a sample (the update's, the torque's) are at
    the same reading: the second reuses the first's angles.
    """
    n = len(lengths)
    for k in range(n):
        if not same_number(ws[9 + n, k], q[k]):
            frames(lengths, q, ws)
            return


@inline_kernel
def first_moments(lengths, pi, ws):
    """World-frame first moments ``r_k`` of standard parameters ``pi`` into ``ws`` rows 4-5.

    Reads the link angles of :func:`frames` (rows 0-1); the mass matrix and Newton-Euler
    share them, so a forward-dynamics call computes them once.
    """
    for k in range(len(lengths)):
        c = ws[0, k]
        s = ws[1, k]
        ws[4, k] = pi[4 * k + 1] * c - pi[4 * k + 2] * s
        ws[5, k] = pi[4 * k + 1] * s + pi[4 * k + 2] * c


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (n, 6n) with ``Y`` such that ``tau = Y(q, qd, qd_r, qdd) @ pi``.

    With ``qd_r = qd`` this is the inverse dynamics regressor: ``Y pi = M qdd + V + G
    + F``. With a reference velocity ``qd_r`` it is Slotine and Li's regressor,
    ``Y pi = M qdd + C(q, qd) qd_r + G + F(qd)``: every velocity product omega^2 of
    the planar chain becomes omega omega_r, which gives a C with M_dot - 2C skew
    symmetric (checked in ``tests/test_robots.py``).

    Each column is the torque produced by one unit standard parameter: the wrench
    that parameter puts on its link, carried back to every joint at or before it.
    ``ws`` is scratch from :func:`workspace`; its memo (:func:`frames_memo`, and the
    Coulomb shapes of the last ``qd``) spares a second call at the same reading the
    angles and the friction shapes: the same numbers, computed once.
    """
    n = len(lengths)
    frames_memo(lengths, q, ws)
    out[:, :] = 0.0
    om = 0.0
    omr = 0.0
    al = 0.0
    ax = 0.0
    ay = gravity  # gravity as an upward acceleration of the base
    for k in range(n):
        om += qd[k]
        omr += qd_r[k]
        al += qdd[k]
        c = ws[0, k]
        s = ws[1, k]
        x = ws[2, k]
        y = ws[3, k]
        om2 = om * omr
        # unit first moment along the link, e = (c, s): force and moment about p_k
        fxx = -al * s - om2 * c
        fxy = al * c - om2 * s
        nx = c * ay - s * ax
        # unit first moment across the link, e_perp = (-s, c)
        fyx = -al * c + om2 * s
        fyy = -al * s - om2 * c
        ny = -s * ay - c * ax
        for i in range(k + 1):
            dx = x - ws[2, i]
            dy = y - ws[3, i]
            out[i, 4 * k] = dx * ay - dy * ax
            out[i, 4 * k + 1] = nx + dx * fxy - dy * fxx
            out[i, 4 * k + 2] = ny + dx * fyy - dy * fyx
            out[i, 4 * k + 3] = al
        lk = lengths[k]
        ax += lk * fxx
        ay += lk * fxy
    for i in range(n):
        v = qd[i]
        out[i, 4 * n + i] = v
        if same_number(ws[10 + n, i], v):
            f = ws[11 + n, i]
        else:
            f = coulomb(v, mode, eps)
            ws[10 + n, i] = v
            ws[11 + n, i] = f
        out[i, 5 * n + i] = f


@inline_kernel
def mass_matrix_ws(lengths, pi, ws, out):
    """Fill ``out`` (n, n) with ``M(q)`` from ``ws`` (closed form).

    ``M_ij = sum_{k >= max(i, j)} J_k + r_k.(2 p_k - p_i - p_j)
    + m_k (p_k - p_i).(p_k - p_j)``, with ``r_k`` the first moment in the world frame.
    ``ws`` holds :func:`frames` and :func:`first_moments` of ``pi``.
    """
    n = len(lengths)
    for i in range(n):
        for j in range(i, n):
            acc = 0.0
            for k in range(j, n):
                dix = ws[2, k] - ws[2, i]
                diy = ws[3, k] - ws[3, i]
                djx = ws[2, k] - ws[2, j]
                djy = ws[3, k] - ws[3, j]
                acc += (pi[4 * k + 3] + ws[4, k] * (dix + djx) + ws[5, k] * (diy + djy)
                        + pi[4 * k] * (dix * djx + diy * djy))
            out[i, j] = acc
            out[j, i] = acc


@inline_kernel
def inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, qdd, ws, out):
    """Fill ``out`` (n,) with ``M qdd + V + G + F`` by recursive Newton-Euler.

    ``qdd = None`` gives the bias torques ``V + G + F`` (zero acceleration, resolved
    when the kernel is compiled: no multiplications by zero). Uses :func:`frames` and
    :func:`first_moments` of ``pi`` already in ``ws``; scratch rows 6-8.
    """
    n = len(lengths)
    om = 0.0
    al = 0.0
    ax = 0.0
    ay = gravity
    for k in range(n):
        om += qd[k]
        if qdd is not None:
            al += qdd[k]
        c = ws[0, k]
        s = ws[1, k]
        m = pi[4 * k]
        rx = ws[4, k]
        ry = ws[5, k]
        om2 = om * om
        ws[6, k] = m * ax - al * ry - om2 * rx
        ws[7, k] = m * ay + al * rx - om2 * ry
        ws[8, k] = pi[4 * k + 3] * al + rx * ay - ry * ax
        lk = lengths[k]
        ax += lk * (-al * s - om2 * c)
        ay += lk * (al * c - om2 * s)
    gx = 0.0
    gy = 0.0
    nz = 0.0
    for k in range(n - 1, -1, -1):
        lk = lengths[k]
        nz = ws[8, k] + nz + lk * (ws[0, k] * gy - ws[1, k] * gx)
        gx += ws[6, k]
        gy += ws[7, k]
        out[k] = nz + pi[4 * n + k] * qd[k] + pi[5 * n + k] * coulomb(qd[k], mode, eps)


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (n,) with ``M^-1 (tau - V - G - F)``; ``ws`` from :func:`workspace`."""
    n = len(lengths)
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    m = ws[9:9 + n]
    mass_matrix_ws(lengths, pi, ws, m)
    inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, None, ws, out)
    for i in range(n):
        out[i] = tau[i] - out[i]
    cholesky_solve_inplace(m, out, out, n)


# Allocating forms, for users and tests.

@kernel
def regressor(lengths, gravity, mode, eps, q, qd, qdd):
    """Standard regressor ``Y(q, qd, qdd)``, shape (n, 6n)."""
    n = q.shape[0]
    out = np.empty((n, 6 * n))
    regressor_ws(lengths, gravity, mode, eps, q, qd, qd, qdd, workspace(n), out)
    return out


@kernel
def regressor_sl(lengths, gravity, mode, eps, q, qd, qd_r, qdd_r):
    """Slotine-Li regressor ``Y(q, qd, qd_r, qdd_r)``, shape (n, 6n)."""
    n = q.shape[0]
    out = np.empty((n, 6 * n))
    regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd_r, workspace(n), out)
    return out


@kernel
def mass_matrix(lengths, pi, q):
    """Mass matrix ``M(q)``, shape (n, n)."""
    n = q.shape[0]
    ws = workspace(n)
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    out = np.empty((n, n))
    mass_matrix_ws(lengths, pi, ws, out)
    return out


@kernel
def inverse_dynamics(lengths, gravity, mode, eps, pi, q, qd, qdd):
    """Joint torques ``M qdd + V + G + F`` by recursive Newton-Euler, shape (n,)."""
    n = q.shape[0]
    ws = workspace(n)
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    out = np.empty(n)
    inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, qdd, ws, out)
    return out


@kernel
def forward_dynamics(lengths, gravity, mode, eps, pi, q, qd, tau):
    """Joint accelerations ``M^-1 (tau - V - G - F)``, shape (n,)."""
    n = q.shape[0]
    out = np.empty(n)
    forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, workspace(n), out)
    return out


def energy(lengths, gravity, pi, q, qd):
    """Kinetic plus potential energy [J] of the rigid arm (friction excluded)."""
    n = len(q)
    m = mass_matrix(np.asarray(lengths, float), np.asarray(pi, float), np.asarray(q, float))
    kinetic = 0.5 * qd @ m @ qd
    phi = np.cumsum(q)
    y = np.concatenate([[0.0], np.cumsum(np.asarray(lengths) * np.sin(phi))])[:n]
    ry = pi[1:4 * n:4] * np.sin(phi) + pi[2:4 * n:4] * np.cos(phi)
    potential = gravity * np.sum(pi[0:4 * n:4] * y + ry)
    return kinetic + potential
