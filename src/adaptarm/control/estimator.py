"""Normalized least-squares estimator with forgetting, eq. (13) (spec section 5).

``P_{k+1} = P_k + F_k W_k^T E_tau / (c_k + ||W_k F_k W_k^T||)``
``F_{k+1} = (F_k - F_k W_k^T W_k F_k / (c_k + ||W_k F_k W_k^T||)) / lambda_k``

with ``E_tau = tau_{k-1} - (W_k P_k + tau_known)``: the torque applied over the last
interval minus the torque the model predicts for the motion it produced.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Matrix norms (config field ``estimator.norm``).
NORMS = {"spectral": 0, "frobenius": 1}
#: Acceleration sources for the regressor of the update (``estimator.acceleration``).
ACCELERATIONS = {"ideal": 0, "difference": 1, "filtered": 2}


@njit(cache=True)
def sym_norm(a, norm):
    """Spectral (largest eigenvalue) or Frobenius norm of a symmetric PSD matrix."""
    if norm == 1:
        return np.sqrt(np.sum(a * a))
    return np.max(np.abs(np.linalg.eigvalsh(a)))


@njit(cache=True)
def update(p_hat, f, w, e_tau, c, lam, norm):
    """One step of eq. (13).

    Parameters
    ----------
    p_hat : ndarray, shape (r,)
        Estimate ``P_k``.
    f : ndarray, shape (r, r)
        Gain ``F_k``, symmetric positive definite.
    w : ndarray, shape (n, r)
        Regressor of the unknown parameters on the measured motion, ``W_k``.
    e_tau : ndarray, shape (n,)
        Torque prediction error ``E_tau``.
    c : float
        Free parameter ``c_k > 0``.
    lam : float
        Forgetting factor ``lambda_k`` in (0, 1].
    norm : int
        0 spectral, 1 Frobenius.

    Returns
    -------
    p_next : ndarray, shape (r,)
    f_next : ndarray, shape (r, r)
    wfw_norm : float
        ``||W_k F_k W_k^T||``.
    """
    fw = f @ w.T
    wfw = w @ fw
    nrm = sym_norm(0.5 * (wfw + wfw.T), norm)
    den = c + nrm
    p_next = p_hat + fw @ e_tau / den
    f_next = (f - fw @ fw.T / den) / lam
    return p_next, 0.5 * (f_next + f_next.T), nrm


@njit(cache=True)
def measured_acceleration(mode, qdd_plant, qd, qd_prev, period_prev, acc_prev, tau_filter):
    """Acceleration used in the update's regressor at ``t_k``, shape (n,).

    Parameters
    ----------
    mode : int
        0 ``ideal``: the plant's true acceleration just before ``t_k``;
        1 ``difference``: ``(qd_k - qd_{k-1}) / T_{k-1}``;
        2 ``filtered``: that difference through a first-order low-pass of time
        constant ``tau_filter`` [s], state ``acc_prev``.
    """
    if mode == 0:
        return qdd_plant.copy()
    diff = (qd - qd_prev) / period_prev
    if mode == 1:
        return diff
    alpha = 1.0 - np.exp(-period_prev / tau_filter)
    return acc_prev + alpha * (diff - acc_prev)
