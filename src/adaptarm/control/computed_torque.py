"""Computed-torque law, eqs. (2), (3), (12), in regressor form.

``tau_k = W(q_k, qd_k, a_k) P_hat_k + tau_known(q_k, qd_k, a_k)`` with the outer loop
``a_k = qdd_d + Kv (qd_d - qd) + Kp (q_d - q)``; ``Kp``, ``Kv`` diagonal.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def outer_loop(qdd_ref, e, ed, kp, kv):
    """Commanded acceleration ``a = qdd_ref + Kv ed + Kp e``, shape (n,).

    ``e = q_ref - q`` and ``ed = qd_ref - qd``; ``kp``, ``kv`` are the diagonals (n,).
    """
    return qdd_ref + kv * ed + kp * e


@njit(cache=True)
def computed_torque(y_cmd, a_unknown, pi_known, p_hat):
    """Torque ``Y(q, qd, a) (A_U P_hat + pi_K)``, shape (n,).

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
    return y_cmd @ (a_unknown @ p_hat + pi_known)
