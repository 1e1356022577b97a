"""Computed-torque law, eqs. (2), (3), (12), in regressor form.

``tau_k = W(q_k, qd_k, a_k) P_hat_k + tau_known(q_k, qd_k, a_k)`` with the outer loop
``a_k = qdd_d + Kv (qd_d - qd) + Kp (q_d - q)``; ``Kp``, ``Kv`` diagonal.
"""

from __future__ import annotations

import numpy as np

from adaptarm.jit import inline_kernel


@inline_kernel
def outer_loop(qdd_ref, e, ed, kp, kv, out):
    """Commanded acceleration ``a = qdd_ref + Kv ed + Kp e`` into ``out`` (n,).

    ``e = q_ref - q`` and ``ed = qd_ref - qd``; ``kp``, ``kv`` are the diagonals (n,).
    """
    for i in range(out.shape[0]):
        out[i] = qdd_ref[i] + kv[i] * ed[i] + kp[i] * e[i]


def split_pattern(a_unknown, pi_known) -> tuple:
    """Where the parameter split ``(A_U, pi_K)`` is not zero, for the kernels below.

    The index arrays are unsigned (``numpy.uintp``): Numba indexes with a signed
    integer through a run-time test for a negative index (Python's wraparound), at
    every access of these gathers; with an unsigned one it does not.

    Parameters
    ----------
    a_unknown : ndarray, shape (s, r)
        Columns of the unknown parameters.
    pi_known : ndarray, shape (s,)
        Standard vector of the known parameters.

    Returns
    -------
    rows : ndarray of uintp, shape (u,)
        The standard parameters (rows) with a non-zero entry in ``A_U`` or ``pi_K``,
        ascending: the only ones a torque or ``W`` depends on.
    a_ptr : ndarray of uintp, shape (r + 1,)
        ``A_U`` by columns (compressed sparse columns): column j's non-zero entries are
        rows ``a_row[a_ptr[j]:a_ptr[j + 1]]`` (ascending) with values ``a_val[...]``.
    a_row : ndarray of uintp, shape (nnz,)
    a_val : ndarray, shape (nnz,)
    k_row : ndarray of uintp, shape (nk,)
        The rows where ``pi_K`` is not zero (ascending) ...
    k_val : ndarray, shape (nk,)
        ... and its values there.
    """
    by_column = np.asarray(a_unknown, float).T  # (r, s): its non-zeros in CSC order
    pk = np.asarray(pi_known, float)
    nonzero = by_column != 0.0
    rows = np.flatnonzero(nonzero.any(axis=0) | (pk != 0.0))
    a_ptr = np.concatenate([[0], np.cumsum(nonzero.sum(axis=1))])
    k_row = np.flatnonzero(pk != 0.0)
    return (rows.astype(np.uintp), a_ptr.astype(np.uintp),
            np.nonzero(nonzero)[1].astype(np.uintp), by_column[nonzero],
            k_row.astype(np.uintp), pk[k_row])


@inline_kernel
def parameter_regressor(y, ctrl, w_out, known_out):
    """Split a standard regressor into ``W = Y A_U`` and the known torque ``Y pi_K``.

    ``ctrl`` is the :class:`~adaptarm.structures.ControllerModel` (its split and
    :func:`split_pattern`). Writes ``w_out`` (n, r) and ``known_out`` (n,). Explicit
    loops over the split's non-zero entries only (at these sizes BLAS call overhead
    dominates, and the split is mostly zeros: ``A_U`` has 8 of 72 entries for the paper
    arm, 4 of 72 for the UR5, and ``pi_K`` 5 of 18 for the paper arm): the same sums in
    the same order as the dense products, less terms that are exact zeros for a finite
    ``Y``.
    """
    n = y.shape[0]
    r = w_out.shape[1]
    a_ptr, a_row, a_val, k_row, k_val = ctrl.a_ptr, ctrl.a_row, ctrl.a_val, ctrl.k_row, \
        ctrl.k_val
    for i in range(n):
        kn = 0.0
        for k in range(k_row.shape[0]):
            kn += y[i, k_row[k]] * k_val[k]
        known_out[i] = kn
        for j in range(r):
            v = 0.0
            for k in range(a_ptr[j], a_ptr[j + 1]):
                v += y[i, a_row[k]] * a_val[k]
            w_out[i, j] = v


@inline_kernel
def standard_rows(ctrl, p_hat, out):
    """``A_U P_hat + pi_K`` into ``out`` (s,) at the split's ``rows`` (others untouched).

    By the split's columns (:func:`split_pattern`): each row's ``pi_K`` entry, then its
    non-zero terms of ``A_U P_hat`` in column order: the dense row's sum in the same
    order less terms that are exact zeros for a finite ``P_hat``, so the same numbers.
    """
    rows = ctrl.rows
    for k in range(rows.shape[0]):
        m = rows[k]
        out[m] = ctrl.pi_known[m]
    a_ptr, a_row, a_val = ctrl.a_ptr, ctrl.a_row, ctrl.a_val
    for j in range(p_hat.shape[0]):
        pj = p_hat[j]
        for k in range(a_ptr[j], a_ptr[j + 1]):
            out[a_row[k]] += a_val[k] * pj


@inline_kernel
def computed_torque(y_cmd, ctrl, p_hat, pm, out):
    """Torque ``Y(q, qd, a) (A_U P_hat + pi_K)`` into ``out`` (n,).

    Parameters
    ----------
    y_cmd : ndarray, shape (n, s)
        Standard regressor at the measured state and commanded acceleration.
    ctrl : ControllerModel
        Its split and :func:`split_pattern`: the standard parameters outside ``rows``
        are zero and are skipped.
    p_hat : ndarray, shape (r,)
        Current estimate.
    pm : ndarray, shape (s,)
        Scratch: the standard parameters (:func:`standard_rows`, only ``rows`` written
        and read); then each torque is summed in a register over them, in ``rows``
        order.
    """
    standard_rows(ctrl, p_hat, pm)
    rows = ctrl.rows
    for i in range(y_cmd.shape[0]):
        acc = 0.0
        for k in range(rows.shape[0]):
            m = rows[k]
            acc += y_cmd[i, m] * pm[m]
        out[i] = acc
