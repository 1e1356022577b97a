"""Closed-form dynamics of the 3-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (3, 3) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi8 = pi[8]
    pi9 = pi[9]
    pi10 = pi[10]
    if pi8 != 0.0 or pi9 != 0.0 or pi10 != 0.0:
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        c2 = math.cos(phi)
        s2 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        l0 = lengths[0]
        l1 = lengths[1]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi11 = pi[11]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi6*s0_1
        x3 = c0_1*l0
        x4 = pi5*x3
        x5 = c0_2*l0*pi9
        x6 = l1*pi8*x3
        x7 = c1_2*l1*pi9
        x8 = l1*pi10*s1_2
        x9 = (l1*l1)*pi8 + pi11 + pi7 + 2.0*x7 - 2.0*x8
        x10 = -x1 + x5
        x11 = pi11 + x7 - x8
        out[0, 0] = pi3 + pi4*x0 + pi8*x0 - 2.0*x1 - 2.0*x2 + 2.0*x4 + 2.0*x5 + 2.0*x6 + x9
        out[0, 1] = x10 - x2 + x4 + x6 + x9
        out[0, 2] = x10 + x11
        out[1, 1] = x9
        out[1, 2] = x11
        out[2, 2] = pi11
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        l0 = lengths[0]
        l1 = lengths[1]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi11 = pi[11]
        x0 = (l0*l0)
        x2 = l0*pi6*s0_1
        x3 = c0_1*l0
        x4 = pi5*x3
        x9 = pi11 + pi7
        x11 = pi11
        out[0, 0] = pi3 + pi4*x0 - 2.0*x2 + 2.0*x4 + x9
        out[0, 1] = -x2 + x4 + x9
        out[0, 2] = x11
        out[1, 1] = x9
        out[1, 2] = x11
        out[2, 2] = pi11
    out[1, 0] = out[0, 1]
    out[2, 0] = out[0, 2]
    out[2, 1] = out[1, 2]


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (3,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    l0 = lengths[0]
    l1 = lengths[1]
    g = gravity
    pi1 = pi[1]
    pi2 = pi[2]
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    pi8 = pi[8]
    pi9 = pi[9]
    pi10 = pi[10]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    phi += q[2]
    c2 = math.cos(phi)
    s2 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    x0 = g*pi10*s2
    x1 = g*pi6*s1
    x2 = (qd1*qd1)
    x3 = l0*x2
    x4 = c0_1*pi6
    x5 = c0_2*pi10
    x6 = (qd2*qd2)
    x7 = l0*x6
    x8 = l1*x6
    x9 = c1_2*pi10
    x10 = x8*x9
    x11 = pi5*s0_1
    x12 = pi9*s0_2
    x13 = pi9*s1_2
    x14 = x13*x8
    x15 = 2.0*qd0
    x16 = l0*x15
    x17 = qd1*x16
    x18 = qd2*x5
    x19 = 2.0*qd1
    x20 = l0*x19
    x21 = l1*x9
    x22 = qd2*x21
    x23 = x15*x22
    x24 = x19*x22
    x25 = qd2*x12
    x26 = l1*x13
    x27 = qd2*x26
    x28 = x15*x27
    x29 = x19*x27
    x30 = l1*pi8
    x31 = s0_1*x30
    x32 = c1*g
    x33 = (qd0*qd0)
    x34 = l0*x33
    x35 = c2*g*pi9 - x0 + x12*x34 + x34*x5
    x36 = qd1*x15
    out[0] = (c0*g*l0*pi4 + c0*g*l0*pi8 + c0*g*pi1 + c1*g*l1*pi8 + c1*g*pi5 + c2*g*pi9 - g*pi2*s0 -
        x0 - x1 - x10 - x11*x17 - x11*x3 - x12*x17 - x12*x3 - x12*x7 - x14 - x16*x18 - x16*x25 -
        x17*x31 - x17*x4 - x17*x5 - x18*x20 - x20*x25 - x23 - x24 - x28 - x29 - x3*x31 - x3*x4 -
        x3*x5 - x5*x7)
    out[1] = (pi5*x32 - x1 - x10 + x11*x34 - x14 - x23 - x24 - x28 - x29 + x30*x32 + x31*x34 +
        x34*x4 + x35)
    out[2] = x2*x21 + x2*x26 + x21*x33 + x21*x36 + x26*x33 + x26*x36 + x35


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 11 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (3, 18)."""
    l0 = lengths[0]
    l1 = lengths[1]
    g = gravity
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    qdr0 = qd_r[0]
    qdr1 = qd_r[1]
    qdr2 = qd_r[2]
    qdd0 = qdd[0]
    qdd1 = qdd[1]
    qdd2 = qdd[2]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    phi += q[2]
    c2 = math.cos(phi)
    s2 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    c0_2 = c0*c2 + s0*s2
    s0_2 = s2*c0 - c2*s0
    c1_2 = c1*c2 + s1*s2
    s1_2 = s2*c1 - c2*s1
    x0 = c0*g
    x1 = l0*qdd0
    x2 = c1*g
    x3 = l0*qdd1
    x4 = c0_1*x1
    x5 = 2.0*x4
    x6 = l0*s0_1
    x7 = qd0*qdr1
    x8 = x6*x7
    x9 = qd1*x6
    x10 = qdr0*x9
    x11 = qdr1*x9
    x12 = g*s1
    x13 = s0_1*x1
    x14 = c0_1*l0
    x15 = qd1*x14
    x16 = qdd0 + qdd1
    x17 = (l1*l1)
    x18 = l1*qdd1
    x19 = l0*s0_2
    x20 = qdr2*x19
    x21 = qd1*x19
    x22 = qd2*x19
    x23 = l1*s1_2
    x24 = qd0*qdr2
    x25 = x23*x24
    x26 = qdr2*x23
    x27 = qd1*x26
    x28 = qd2*x23
    x29 = qdr0*x28
    x30 = qdr1*x28
    x31 = qd2*x26
    x32 = s0_2*x1
    x33 = c0_2*l0
    x34 = qd1*x33
    x35 = qd2*x33
    x36 = g*s2
    x37 = l1*qdd2
    x38 = l1*qdd0
    x39 = s1_2*x38
    x40 = s1_2*x18
    x41 = c1_2*l1
    x42 = qdr2*x41
    x43 = qd2*x41
    x44 = qd1*x42 + qd2*x42 + qdr0*x43 + qdr1*x43 + s1_2*x37 + x24*x41 + x36 + 2.0*x39 + 2.0*x40
    x45 = qdd2 + x16
    x46 = qd0*qdr0
    x47 = x2 + x4 + x46*x6
    x48 = c1_2*x38
    x49 = c1_2*x18
    x50 = c0_2*x1 + c2*g + x19*x46
    x51 = qd1*x23
    x52 = qd1*x41
    out[0, 0] = 0.0
    out[0, 1] = x0
    out[0, 2] = -g*s0
    out[0, 3] = qdd0
    out[0, 4] = l0*(x0 + x1)
    out[0, 5] = c0_1*x3 - x10 - x11 + x2 + x5 - x8
    out[0, 6] = -qdr0*x15 - qdr1*x15 - s0_1*x3 - x12 - 2.0*x13 - x14*x7
    out[0, 7] = x16
    out[0, 8] = ((l0*l0)*qdd0 + l0*x0 - l1*x10 - l1*x11 + l1*x2 + l1*x5 - l1*x8 + qdd0*x17 +
        qdd1*x17 + x14*x18)
    out[0, 9] = (2.0*c0_2*l0*qdd0 + c0_2*l0*qdd1 + c0_2*l0*qdd2 + 2.0*c1_2*l1*qdd0 +
        2.0*c1_2*l1*qdd1 + c1_2*l1*qdd2 + c2*g - qd0*x20 - qd1*x20 - qd2*x20 - qdr0*x21 - qdr0*x22
        - qdr1*x21 - qdr1*x22 - x19*x7 - x25 - x27 - x29 - x30 - x31)
    out[0, 10] = (-l0*qdd2*s0_2 - qdr0*x34 - qdr0*x35 - qdr1*x34 - qdr1*x35 - qdr2*x34 - qdr2*x35 -
        s0_2*x3 - x24*x33 - 2.0*x32 - x33*x7 - x44)
    out[0, 11] = x45
    out[1, 0] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = 0.0
    out[1, 4] = 0.0
    out[1, 5] = x47
    out[1, 6] = c0_1*l0*qd0*qdr0 - x12 - x13
    out[1, 7] = x16
    out[1, 8] = l1*(x18 + x38 + x47)
    out[1, 9] = c1_2*x37 - x25 - x27 - x29 - x30 - x31 + 2.0*x48 + 2.0*x49 + x50
    out[1, 10] = c0_2*l0*qd0*qdr0 - x32 - x44
    out[1, 11] = x45
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 0.0
    out[2, 3] = 0.0
    out[2, 4] = 0.0
    out[2, 5] = 0.0
    out[2, 6] = 0.0
    out[2, 7] = 0.0
    out[2, 8] = 0.0
    out[2, 9] = qdr0*x51 + qdr1*x51 + x23*x46 + x23*x7 + x48 + x49 + x50
    out[2, 10] = qdr0*x52 + qdr1*x52 - x32 + x33*x46 - x36 - x39 - x40 + x41*x46 + x41*x7
    out[2, 11] = x45


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (3, 18) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(3):
        for j in range(12, 18):
            out[i, j] = 0.0
        out[i, 12 + i] = qd[i]
        out[i, 12 + 3 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h2``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi8 = pi[8]
    pi9 = pi[9]
    pi10 = pi[10]
    qd0 = qd[0]
    qd1 = qd[1]
    qd2 = qd[2]
    fv0 = pi[12]*qd0
    fc0 = pi[15]*coulomb(qd0, mode, eps)
    fv1 = pi[13]*qd1
    fc1 = pi[16]*coulomb(qd1, mode, eps)
    fv2 = pi[14]*qd2
    fc2 = pi[17]*coulomb(qd2, mode, eps)
    if pi8 != 0.0 or pi9 != 0.0 or pi10 != 0.0:
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        phi += q[2]
        if pi9 != 0.0 or pi10 != 0.0:
            c2 = math.cos(phi)
            s2 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c2 = 0.0
            s2 = 0.0
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        c0_2 = c0*c2 + s0*s2
        s0_2 = s2*c0 - c2*s0
        c1_2 = c1*c2 + s1*s2
        s1_2 = s2*c1 - c2*s1
        l0 = lengths[0]
        l1 = lengths[1]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi11 = pi[11]
        x0 = (l0*l0)
        x1 = l0*pi10*s0_2
        x2 = l0*pi6*s0_1
        x3 = c0_1*l0
        x4 = pi5*x3
        x5 = c0_2*l0*pi9
        x6 = l1*pi8*x3
        x7 = c1_2*l1*pi9
        x8 = l1*pi10*s1_2
        x9 = (l1*l1)*pi8 + pi11 + pi7 + 2.0*x7 - 2.0*x8
        x10 = -x1 + x5
        x11 = pi11 + x7 - x8
        m0_0 = pi3 + pi4*x0 + pi8*x0 - 2.0*x1 - 2.0*x2 + 2.0*x4 + 2.0*x5 + 2.0*x6 + x9
        m0_1 = x10 - x2 + x4 + x6 + x9
        m0_2 = x10 + x11
        m1_1 = x9
        m1_2 = x11
        m2_2 = pi11
        w0 = qd0
        v0 = w0*w0
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        ax1 = -(l0*(v0*c0))
        ay1 = g - l0*(v0*s0)
        w1 = w0 + qd1
        v1 = w1*w1
        rx1 = pi5*c1 - pi6*s1
        ry1 = pi5*s1 + pi6*c1
        fx1 = pi4*ax1 - v1*rx1
        fy1 = pi4*ay1 - v1*ry1
        nn1 = rx1*ay1 - ry1*ax1
        ax2 = ax1 - l1*(v1*c1)
        ay2 = ay1 - l1*(v1*s1)
        w2 = w1 + qd2
        v2 = w2*w2
        rx2 = pi9*c2 - pi10*s2
        ry2 = pi9*s2 + pi10*c2
        fx2 = pi8*ax2 - v2*rx2
        fy2 = pi8*ay2 - v2*ry2
        nn2 = rx2*ay2 - ry2*ax2
        b2 = nn2
        gx2 = fx2
        gy2 = fy2
        b1 = nn1 + b2 + l1*(c1*gy2 - s1*gx2)
        gx1 = gx2 + fx1
        gy1 = gy2 + fy1
        b0 = nn0 + b1 + l0*(c0*gy1 - s0*gx1)
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
        h2 = b2 + fv2 + fc2
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        l0 = lengths[0]
        l1 = lengths[1]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi4 = pi[4]
        pi5 = pi[5]
        pi6 = pi[6]
        pi7 = pi[7]
        pi11 = pi[11]
        x0 = (l0*l0)
        x2 = l0*pi6*s0_1
        x3 = c0_1*l0
        x4 = pi5*x3
        x9 = pi11 + pi7
        x11 = pi11
        m0_0 = pi3 + pi4*x0 - 2.0*x2 + 2.0*x4 + x9
        m0_1 = -x2 + x4 + x9
        m0_2 = x11
        m1_1 = x9
        m1_2 = x11
        m2_2 = pi11
        w0 = qd0
        v0 = w0*w0
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        ax1 = -(l0*(v0*c0))
        ay1 = g - l0*(v0*s0)
        w1 = w0 + qd1
        v1 = w1*w1
        rx1 = pi5*c1 - pi6*s1
        ry1 = pi5*s1 + pi6*c1
        fx1 = pi4*ax1 - v1*rx1
        fy1 = pi4*ay1 - v1*ry1
        nn1 = rx1*ay1 - ry1*ax1
        b2 = 0.0
        b1 = nn1
        gx1 = fx1
        gy1 = fy1
        b0 = nn0 + b1 + l0*(c0*gy1 - s0*gx1)
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
        h2 = b2 + fv2 + fc2
    return (m0_0, m0_1, m0_2, m1_1, m1_2, m2_2, h0, h1, h2)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (3,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By the adjugate over the determinant (one division; Sylvester's criterion); an M
    whose last column is one number I (a rotor last link: the paper's arm) by the
    reduced system of the other joints, (A - I 1 1^T) x = r - r_last, and x_last =
    r_last / I - sum(x), its Schur complement. M not positive definite (NaN included)
    gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, m0_1, m0_2, m1_1, m1_2, m2_2, h0, h1, h2) = terms
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    r2 = tau[2] - h2
    # the last link a rotor: reduce to the first 2 joints
    if m0_2 == m2_2 and m1_2 == m2_2:
        if not m2_2 > 0.0:
            out[:] = math.nan
            return
        b0_0 = m0_0 - m2_2
        b0_1 = m0_1 - m2_2
        b1_1 = m1_1 - m2_2
        s0 = r0 - r2
        s1 = r1 - r2
        det = b0_0*b1_1 - b0_1*b0_1
        if not (b0_0 > 0.0 and det > 0.0):
            out[:] = math.nan
            return
        inv = 1.0/det
        x0 = (b1_1*s0 - b0_1*s1)*inv
        x1 = (b0_0*s1 - b0_1*s0)*inv
        out[0] = x0
        out[1] = x1
        out[2] = r2/m2_2 - x0 - x1
        return
    a0_0 = m1_1*m2_2 - m1_2*m1_2
    a0_1 = m0_2*m1_2 - m0_1*m2_2
    a0_2 = m0_1*m1_2 - m0_2*m1_1
    a1_1 = m0_0*m2_2 - m0_2*m0_2
    a1_2 = m0_1*m0_2 - m0_0*m1_2
    a2_2 = m0_0*m1_1 - m0_1*m0_1
    det = m0_0*a0_0 + m0_1*a0_1 + m0_2*a0_2
    if not (m0_0 > 0.0 and a2_2 > 0.0 and det > 0.0):
        out[:] = math.nan
        return
    inv = 1.0/det
    out[0] = (a0_0*r0 + a0_1*r1 + a0_2*r2)*inv
    out[1] = (a0_1*r0 + a1_1*r1 + a1_2*r2)*inv
    out[2] = (a0_2*r0 + a1_2*r1 + a2_2*r2)*inv


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (3,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (6, 3).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(3):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[3, 1] = terms[1]
    keep[3, 2] = terms[2]
    keep[4, 0] = terms[3]
    keep[4, 1] = terms[4]
    keep[4, 2] = terms[5]
    keep[5, 0] = terms[6]
    keep[5, 1] = terms[7]
    keep[5, 2] = terms[8]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (3,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(3):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[3, 1], keep[3, 2], keep[4, 0], keep[4, 1], keep[4, 2],
                keep[5, 0], keep[5, 1], keep[5, 2]), tau, out)
    return True

