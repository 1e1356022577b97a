"""Computed-torque law, eqs. (2), (3), (12), in regressor form.

``tau_k = W(q_k, qd_k, a_k) P_hat_k + tau_known(q_k, qd_k, a_k)`` with the outer loop
``a_k = qdd_d + Kv (qd_d - qd) + Kp (q_d - q)``; ``Kp``, ``Kv`` diagonal.
"""

from __future__ import annotations

from adaptarm.jit import inline_kernel


@inline_kernel
def outer_loop(qdd_ref, e, ed, kp, kv, out):
    """Commanded acceleration ``a = qdd_ref + Kv ed + Kp e`` into ``out`` (n,).

    ``e = q_ref - q`` and ``ed = qd_ref - qd``; ``kp``, ``kv`` are the diagonals (n,).
    """
    for i in range(out.shape[0]):
        out[i] = qdd_ref[i] + kv[i] * ed[i] + kp[i] * e[i]


@inline_kernel
def parameter_regressor(y, a_unknown, pi_known, w_out, known_out):
    """Split a standard regressor into ``W = Y A_U`` and the known torque ``Y pi_K``.

    Writes ``w_out`` (n, r) and ``known_out`` (n,). Explicit loops: at these sizes
    BLAS call overhead dominates.
    """
    n, s = y.shape
    r = a_unknown.shape[1]
    for i in range(n):
        kn = 0.0
        for m in range(s):
            kn += y[i, m] * pi_known[m]
        known_out[i] = kn
        for j in range(r):
            v = 0.0
            for m in range(s):
                v += y[i, m] * a_unknown[m, j]
            w_out[i, j] = v


@inline_kernel
def computed_torque(y_cmd, a_unknown, pi_known, p_hat, out):
    """Torque ``Y(q, qd, a) (A_U P_hat + pi_K)`` into ``out`` (n,).

    Parameters
    ----------
    y_cmd : ndarray, shape (n, s)
        Standard regressor at the measured state and commanded acceleration.
    a_unknown : ndarray, shape (s, r)
        Columns of the unknown parameters.
    pi_known : ndarray, shape (s,)
        Standard vector of the known parameters.
    p_hat : ndarray, shape (r,)
        Current estimate.
    """
    n, s = y_cmd.shape
    for i in range(n):
        out[i] = 0.0
    for m in range(s):
        pm = pi_known[m]
        for j in range(p_hat.shape[0]):
            pm += a_unknown[m, j] * p_hat[j]
        for i in range(n):
            out[i] += y_cmd[i, m] * pm
