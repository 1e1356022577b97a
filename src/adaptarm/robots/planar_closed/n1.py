"""Closed-form dynamics of the 1-joint planar arm. GENERATED: do not edit.

Regenerate with ``python tools/generate_planar_closed.py`` (SymPy); the generic kernels of
:mod:`adaptarm.robots.planar` are the reference (``tests/test_planar_closed.py``).
"""

import math

from adaptarm.jit import inline_kernel
from adaptarm.robots.planar import coulomb, same_number


@inline_kernel
def mass_matrix_ws(lengths, pi, q, ws, out):
    """Fill ``out`` (1, 1) with M(q) of ``pi`` (``ws`` unused).

    Each link angle's cos and sin once (those M needs), M's upper triangle in closed
    form, mirrored. A last link without mass or first moment (a rotor: the paper's arm,
    and its estimate) takes a branch without the terms they multiply: the same sums less
    exact zeros, so the same numbers for finite inputs.
    """
    pi0 = pi[0]
    pi1 = pi[1]
    pi2 = pi[2]
    if pi0 != 0.0 or pi1 != 0.0 or pi2 != 0.0:
        pi3 = pi[3]
        out[0, 0] = pi3
    else:  # the last link a rotor: the terms of its mass and moment are zeros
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
def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """Fill ``out`` (1, 6) with ``Y(q, qd, qd_r, qdd)`` (``ws`` unused)."""
    regressor_rigid(lengths, gravity, q, qd, qd_r, qdd, out)
    for i in range(1):
        for j in range(4, 6):
            out[i, j] = 0.0
        out[i, 4 + i] = qd[i]
        out[i, 4 + 1 + i] = coulomb(qd[i], mode, eps)


@inline_kernel
def forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd):
    """M(q)'s upper triangle and ``h = V + G + F`` at (q, qd): ``m0_0, ..., h0``.

    Straight-line code on scalars, no workspace round-trips: each link angle's cos and
    sin once (the last link's only if it has a first moment), M(q) in closed form, the
    bias torques by Newton-Euler unrolled (``planar.inverse_dynamics_ws``'s roundings).
    A last link without mass or first moment (a rotor: the paper's arm) takes a branch
    without the terms they multiply: the same sums less exact zeros, so the same numbers
    for finite inputs, and that link's angle is not needed.
    """
    g = gravity
    pi0 = pi[0]
    pi1 = pi[1]
    pi2 = pi[2]
    qd0 = qd[0]
    fv0 = pi[4]*qd0
    fc0 = pi[5]*coulomb(qd0, mode, eps)
    if pi0 != 0.0 or pi1 != 0.0 or pi2 != 0.0:
        phi = 0.0
        phi += q[0]
        if pi1 != 0.0 or pi2 != 0.0:
            c0 = math.cos(phi)
            s0 = math.sin(phi)
        else:  # no first moment: its angle multiplies only zeros
            c0 = 0.0
            s0 = 0.0
        pi3 = pi[3]
        m0_0 = pi3
        rx0 = pi1*c0 - pi2*s0
        nn0 = rx0*g
        b0 = nn0
        h0 = b0 + fv0 + fc0
    else:  # the last link a rotor: the terms of its mass and moment are zeros
        pi3 = pi[3]
        m0_0 = pi3
        b0 = 0.0
        h0 = b0 + fv0 + fc0
    return (m0_0, h0)


@inline_kernel
def forward_dynamics_solve(terms, tau, out):
    """Fill ``out`` (1,) with ``M^-1 (tau - h)`` from ``forward_dynamics_terms``.

    By the adjugate over the determinant (one division; Sylvester's criterion). M not
    positive definite (NaN included) gives NaN, as the generic kernel's Cholesky does.
    """
    (m0_0, h0) = terms
    r0 = tau[0] - h0
    if not m0_0 > 0.0:
        out[:] = math.nan
        return
    out[0] = r0/m0_0


@inline_kernel
def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """Fill ``out`` (1,) with ``M^-1 (tau - V - G - F)`` (``ws`` unused)."""
    forward_dynamics_solve(forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd), tau,
                           out)


@inline_kernel
def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms and (q, qd) in ``keep`` (5, 1).

    Rows 0-1 the state, row 2 a flag (1.0: kept), rows 3 on the terms.
    """
    terms = forward_dynamics_terms(lengths, gravity, mode, eps, pi, q, qd)
    for i in range(1):
        keep[0, i] = q[i]
        keep[1, i] = qd[i]
    keep[2, 0] = 1.0
    keep[3, 0] = terms[0]
    keep[4, 0] = terms[1]
    forward_dynamics_solve(terms, tau, out)


@inline_kernel
def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """Fill ``out`` (1,) from the terms in ``keep`` if they are of (q, qd): True if so.

    Those of :func:`forward_dynamics_keep_ws`, bit for bit; else False, ``out``
    untouched (the caller computes them; ``lengths`` unused). The caller keeps them of
    the parameters it runs: it clears the flag when they change.
    """
    if keep[2, 0] != 1.0:
        return False
    for i in range(1):
        if not (same_number(keep[0, i], q[i]) and same_number(keep[1, i], qd[i])):
            return False
    forward_dynamics_solve((
                keep[3, 0], keep[4, 0]), tau, out)
    return True

