"""Closed-form dynamics of the 2-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import (
    cholesky_solve_inplace,
    coulomb,
    first_moments,
    frames,
    inverse_dynamics_ws,
)


@inline_kernel
def mass_matrix_frames(lengths, pi, ws, out):
    """Fill ``out`` (2, 2) with M(q) of ``pi``; ``ws`` holds ``planar.frames`` of q."""
    l0 = lengths[0]
    pi3 = pi[3]
    pi4 = pi[4]
    pi5 = pi[5]
    pi6 = pi[6]
    pi7 = pi[7]
    c0 = ws[0, 0]
    s0 = ws[1, 0]
    c1 = ws[0, 1]
    s1 = ws[1, 1]
    c0_1 = c0*c1 + s0*s1
    s0_1 = s1*c0 - c1*s0
    x0 = c0_1*l0*pi5
    x1 = l0*pi6*s0_1
    out[0, 0] = (l0*l0)*pi4 + pi3 + pi7 + 2.0*x0 - 2.0*x1
    out[0, 1] = pi7 + x0 - x1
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
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (2, 2) with M(q) of ``pi``; ``ws`` from ``planar.workspace``."""
    frames(lengths, q, ws)
    mass_matrix_frames(lengths, pi, ws, out)


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (2,) with ``M^-1 (tau - V - G - F)``; ``ws`` from ``planar.workspace``.

    M(q) in closed form, the bias torques by Newton-Euler (cheaper than their closed
    form, :func:`bias`: ``benchmarks/bench_kernels.py``).
    """
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    m = ws[9:9 + 2]
    mass_matrix_frames(lengths, pi, ws, m)
    inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, None, ws, out)
    for i in range(2):
        out[i] = tau[i] - out[i]
    cholesky_solve_inplace(m, out, out, 2)


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (2, 12) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(2):
        for j in range(8, 12):
            out[i, j] = 0.0
        out[i, 8 + i] = qd[i]
        out[i, 8 + 2 + i] = coulomb(qd[i], mode, eps)
