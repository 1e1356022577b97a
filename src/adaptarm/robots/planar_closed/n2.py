"""Closed-form dynamics of the 2-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (2, 2) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    if pi4 != 0.0 or pi5 != 0.0 or pi6 != 0.0:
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
        pi3 = pi[3]
        pi7 = pi[7]
        x0 = c0_1*l0*pi5
        x1 = l0*pi6*s0_1
        out[0, 0] = (l0*l0)*pi4 + pi3 + pi7 + 2.0*x0 - 2.0*x1
        out[0, 1] = pi7 + x0 - x1
        out[1, 1] = pi7
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        l0 = lengths[0]
        pi3 = pi[3]
        pi7 = pi[7]
        out[0, 0] = pi3 + pi7
        out[0, 1] = pi7
        out[1, 1] = pi7
    out[1, 0] = out[0, 1]


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (2,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    l0 = lengths[0]
    g = gravity
    pi1 = pi[1]
    pi2 = pi[2]
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    qd0 = qd[0]
    qd1 = qd[1]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    x0 = g*pi6*s1
    x1 = l0*(qd1*qd1)
    x2 = c0_1*pi6
    x3 = pi5*s0_1
    x4 = 2.0*l0*qd0*qd1
    x5 = l0*(qd0*qd0)
    out[0] = c0*g*l0*pi4 + c0*g*pi1 + c1*g*pi5 - g*pi2*s0 - x0 - x1*x2 - x1*x3 - x2*x4 - x3*x4
    out[1] = c1*g*pi5 - x0 + x2*x5 + x3*x5


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 7 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (2, 12)."""
    l0 = lengths[0]
    g = gravity
    qd0 = qd[0]
    qd1 = qd[1]
    qdr0 = qd_r[0]
    qdr1 = qd_r[1]
    qdd0 = qdd[0]
    qdd1 = qdd[1]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    phi += q[1]
    c1 = math.cos(phi)
    s1 = math.sin(phi)
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    x0 = c0*g
    x1 = l0*qdd0
    x2 = c1*g
    x3 = l0*qdd1
    x4 = c0_1*x1
    x5 = l0*s0_1
    x6 = qdr1*x5
    x7 = qd1*qdr0
    x8 = g*s1
    x9 = s0_1*x1
    x10 = c0_1*l0
    x11 = qdr1*x10
    x12 = qdd0 + qdd1
    out[0, 0] = 0.0
    out[0, 1] = x0
    out[0, 2] = -g*s0
    out[0, 3] = qdd0
    out[0, 4] = l0*(x0 + x1)
    out[0, 5] = c0_1*x3 - qd0*x6 - qd1*x6 + x2 + 2.0*x4 - x5*x7
    out[0, 6] = -qd0*x11 - qd1*x11 - s0_1*x3 - x10*x7 - x8 - 2.0*x9
    out[0, 7] = x12
    out[1, 0] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = 0.0
    out[1, 4] = 0.0
    out[1, 5] = qd0*qdr0*x5 + x2 + x4
    out[1, 6] = c0_1*l0*qd0*qdr0 - x8 - x9
    out[1, 7] = x12


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (2, 12) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(2):
        for j in range(8, 12):
            out[i, j] = 0.0
        out[i, 8 + i] = qd[i]
        out[i, 8 + 2 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h1``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    qd0 = qd[0]
    qd1 = qd[1]
    fv0 = pi[8]*qd0
    fc0 = pi[10]*coulomb(qd0, mode, eps)
    fv1 = pi[9]*qd1
    fc1 = pi[11]*coulomb(qd1, mode, eps)
    if pi4 != 0.0 or pi5 != 0.0 or pi6 != 0.0:
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        phi += q[1]
        if pi5 != 0.0 or pi6 != 0.0:
            c1 = math.cos(phi)
            s1 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c1 = 0.0
            s1 = 0.0
        c0_1 = c0*c1 + s0*s1
        s0_1 = s1*c0 - c1*s0
        l0 = lengths[0]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi7 = pi[7]
        x0 = c0_1*l0*pi5
        x1 = l0*pi6*s0_1
        m0_0 = (l0*l0)*pi4 + pi3 + pi7 + 2.0*x0 - 2.0*x1
        m0_1 = pi7 + x0 - x1
        m1_1 = pi7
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
        b1 = nn1
        gx1 = fx1
        gy1 = fy1
        b0 = nn0 + b1 + l0*(c0*gy1 - s0*gx1)
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        phi = 0.0
        phi += q[0]
        c0 = math.cos(phi)
        s0 = math.sin(phi)
        l0 = lengths[0]
        pi1 = pi[1]
        pi2 = pi[2]
        pi3 = pi[3]
        pi7 = pi[7]
        m0_0 = pi3 + pi7
        m0_1 = pi7
        m1_1 = pi7
        w0 = qd0
        v0 = w0*w0
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        b1 = 0.0
        b0 = nn0
        h0 = b0 + fv0 + fc0
        h1 = b1 + fv1 + fc1
    return (m0_0, m0_1, m1_1, h0, h1)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (2,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By the adjugate over the determinant (one division; Sylvester's criterion); an M
    whose last column is one number I (a rotor last link: the paper's arm) by the
    reduced system of the other joints, (A - I 1 1^T) x = r - r_last, and x_last =
    r_last / I - sum(x), its Schur complement. M not positive definite (NaN included)
    gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, m0_1, m1_1, h0, h1) = terms
    r0 = tau[0] - h0
    r1 = tau[1] - h1
    # the last link a rotor: reduce to the first joint
    if m0_1 == m1_1:
        if not m1_1 > 0.0:
            out[:] = math.nan
            return
        b0_0 = m0_0 - m1_1
        s0 = r0 - r1
        if not b0_0 > 0.0:
            out[:] = math.nan
            return
        x0 = s0/b0_0
        out[0] = x0
        out[1] = r1/m1_1 - x0
        return
    det = m0_0*m1_1 - m0_1*m0_1
    if not (m0_0 > 0.0 and det > 0.0):
        out[:] = math.nan
        return
    inv = 1.0/det
    out[0] = (m1_1*r0 - m0_1*r1)*inv
    out[1] = (m0_0*r1 - m0_1*r0)*inv


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (2,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (6, 2).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(2):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[3, 1] = terms[1]
    keep[4, 0] = terms[2]
    keep[4, 1] = terms[3]
    keep[5, 0] = terms[4]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (2,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(2):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[3, 1], keep[4, 0], keep[4, 1], keep[5, 0]), tau, out)
    return True

