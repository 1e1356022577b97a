"""Closed-form dynamics of the 1-joint planar arm. GENERATED: do not edit.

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
    """Fill ``out`` (1, 1) with M(q) of ``pi``; ``ws`` holds ``planar.frames`` of q."""
    pi3 = pi[3]
    out[0, 0] = pi3


@inline_kernel
def bias(lengths, gravity, pi, q, qd, out):
    """Fill ``out`` (1,) with ``C(q, qd) qd + G(q)`` of ``pi`` (no friction)."""
    g = gravity
    pi1 = pi[1]
    pi2 = pi[2]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    out[0] = g*(c0*pi1 - pi2*s0)


@inline_kernel
def regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out):
    """Columns 0 .. 3 of the regressor ``Y(q, qd, qd_r, qdd)``, into ``out`` (1, 6)."""
    g = gravity
    qdd0 = qdd[0]
    phi = 0.0
    phi += q[0]
    c0 = math.cos(phi)
    s0 = math.sin(phi)
    out[0, 0] = 0.0
    out[0, 1] = c0*g
    out[0, 2] = -g*s0
    out[0, 3] = qdd0


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (1, 1) with M(q) of ``pi``; ``ws`` from ``planar.workspace``."""
    frames(lengths, q, ws)
    mass_matrix_frames(lengths, pi, ws, out)


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (1,) with ``M^-1 (tau - V - G - F)``; ``ws`` from ``planar.workspace``.

    M(q) in closed form, the bias torques by Newton-Euler (cheaper than their closed
    form, :func:`bias`: ``benchmarks/bench_kernels.py``).
    """
    frames(lengths, q, ws)
    first_moments(lengths, pi, ws)
    m = ws[9:9 + 1]
    mass_matrix_frames(lengths, pi, ws, m)
    inverse_dynamics_ws(lengths, gravity, mode, eps, pi, qd, None, ws, out)
    for i in range(1):
        out[i] = tau[i] - out[i]
    cholesky_solve_inplace(m, out, out, 1)


@inline_kernel
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (1, 6) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(1):
        for j in range(4, 6):
            out[i, j] = 0.0
        out[i, 4 + i] = qd[i]
        out[i, 4 + 1 + i] = coulomb(qd[i], mode, eps)
