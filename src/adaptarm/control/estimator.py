"""Normalized least-squares estimator with forgetting, eq. (13) (spec section 5).

``P_{k+1} = P_k + F_k W_k^T E_tau / (c_k + ||W_k F_k W_k^T||)``
``F_{k+1} = (F_k - F_k W_k^T W_k F_k / (c_k + ||W_k F_k W_k^T||)) / lambda_k``

with ``E_tau = tau_{k-1} - (W_k P_k + tau_known)``: the torque applied over the last
interval minus the torque the model predicts for the motion it produced.
"""

from __future__ import annotations

import math

import numpy as np

from adaptarm.enums import Acceleration, Norm
from adaptarm.jit import UNROLLED_N, UNROLLED_R, inline_kernel, kernel

#: The closed form's smallest accepted gap between the two largest eigenvalues, relative
#: to their spread ``p`` (:func:`largest_eig_3`): below it the trigonometric estimate
#: loses digits (``acos`` is steep near -1, where they meet) and the eigenvector with it.
EIG_GAP = 1e-3


@inline_kernel
def largest_eig_3(a):
    """Largest eigenvalue of a symmetric 3x3 ``a`` in closed form, or NaN to decline.

    The trigonometric solution of the characteristic cubic (Smith's) gives an estimate
    and the eigenvector (the largest cross product of two rows of ``a - l I``); their
    Rayleigh quotient is the result: accurate to rounding of ``a`` (as Jacobi), since
    the quotient's error is the square of the vector's. Declines (NaN) where the two
    largest eigenvalues are within :data:`EIG_GAP` of the spread (the vector is then
    ill-determined) and for a non-finite ``a``; :func:`max_eig_sym` then rotates.
    A diagonal ``a`` gives its largest entry, exactly. ``a`` is only read.
    """
    a00, a01, a02, a11, a12, a22 = a[0, 0], a[0, 1], a[0, 2], a[1, 1], a[1, 2], a[2, 2]
    p1 = a01 * a01 + a02 * a02 + a12 * a12
    if p1 == 0.0:
        return max(a00, max(a11, a22))
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    p = math.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * p1) / 6.0)
    det = (b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02)
           + a02 * (a01 * a12 - b11 * a02))
    r = min(max(det / (2.0 * p * p * p), -1.0), 1.0)
    c = math.cos(math.acos(r) / 3.0)  # the angle in [0, pi/3]
    sn = math.sqrt(max(1.0 - c * c, 0.0))
    l1 = q + 2.0 * p * c
    l2 = q + p * (1.7320508075688772 * sn - c)  # q + 2p cos(angle - 2 pi / 3)
    if not (l1 - l2 > EIG_GAP * p):  # NaN too
        return np.nan
    x0, x1, x2 = a00 - l1, a11 - l1, a22 - l1  # rows of a - l1 I, cross products
    u0, u1, u2 = a01 * a12 - a02 * x1, a02 * a01 - x0 * a12, x0 * x1 - a01 * a01
    v0, v1, v2 = a01 * x2 - a02 * a12, a02 * a02 - x0 * x2, x0 * a12 - a01 * a02
    w0, w1, w2 = x1 * x2 - a12 * a12, a12 * a02 - a01 * x2, a01 * a12 - x1 * a02
    nu = u0 * u0 + u1 * u1 + u2 * u2
    nv = v0 * v0 + v1 * v1 + v2 * v2
    nw = w0 * w0 + w1 * w1 + w2 * w2
    if nv > nu and nv >= nw:
        u0, u1, u2, nu = v0, v1, v2, nv
    elif nw > nu:
        u0, u1, u2, nu = w0, w1, w2, nw
    if not nu > 0.0:
        return np.nan
    y0 = a00 * u0 + a01 * u1 + a02 * u2
    y1 = a01 * u0 + a11 * u1 + a12 * u2
    y2 = a02 * u0 + a12 * u1 + a22 * u2
    return (u0 * y0 + u1 * y1 + u2 * y2) / nu


@inline_kernel
def max_eig_sym(a):
    """Largest eigenvalue of a small symmetric matrix.

    3x3 (the planar arms' W F W^T): :func:`largest_eig_3`, where it accepts; otherwise
    (and for other sizes) cyclic Jacobi rotations, which overwrite ``a`` (it ends
    nearly diagonal) and converge quadratically; at n <= 7 several times cheaper than a
    LAPACK call from compiled code, and the closed form about four times cheaper again
    (``docs/benchmarks.md``). ``tests/test_robots.py`` checks both against
    ``numpy.linalg.eigvalsh`` and an extended-precision reference.
    """
    n = a.shape[0]
    if n == 1:
        return a[0, 0]
    if n == 3:
        lam = largest_eig_3(a)
        if lam == lam:
            return lam
    return jacobi_max_eig(a)


@inline_kernel
def jacobi_max_eig(a):
    """Largest eigenvalue of a small symmetric ``a`` (n, n) by cyclic Jacobi rotations.

    ``a`` is overwritten (it ends nearly diagonal).
    """
    n = a.shape[0]
    b = a
    for _ in range(50):
        off = 0.0
        scale = 0.0
        for i in range(n):
            scale += b[i, i] * b[i, i]
            for j in range(i + 1, n):
                off += b[i, j] * b[i, j]
        if off <= 1e-36 * scale or off == 0.0:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                apq = b[p, q]
                if apq == 0.0:
                    continue
                theta = (b[q, q] - b[p, p]) / (2.0 * apq)
                t = (1.0 if theta >= 0.0 else -1.0) / (abs(theta) + np.sqrt(theta * theta + 1.0))
                c = 1.0 / np.sqrt(t * t + 1.0)
                s = t * c
                for k in range(n):
                    bkp = b[k, p]
                    bkq = b[k, q]
                    b[k, p] = c * bkp - s * bkq
                    b[k, q] = s * bkp + c * bkq
                for k in range(n):
                    bpk = b[p, k]
                    bqk = b[q, k]
                    b[p, k] = c * bpk - s * bqk
                    b[q, k] = s * bpk + c * bqk
    best = b[0, 0]
    for i in range(1, n):
        if b[i, i] > best:
            best = b[i, i]
    return best


@inline_kernel
def sym_norm(a, norm):
    """Spectral (largest eigenvalue) or Frobenius norm of a symmetric PSD matrix.

    ``a`` is scratch of the spectral norm (Jacobi's rotations overwrite it); ``norm`` is a
    :class:`~adaptarm.enums.Norm`.
    """
    if norm == Norm.FROBENIUS:
        acc = 0.0  # in order (NumPy's pairwise sum would round differently in Python)
        for i in range(a.shape[0]):
            for j in range(a.shape[1]):
                acc += a[i, j] * a[i, j]
        return math.sqrt(acc)
    return max_eig_sym(a)


@inline_kernel
def gain_norm_into(f, w, norm, fw, wfw):
    """``||W F W^T||`` for eq. (13); fills ``fw = F W^T`` (r, n) for :func:`apply_into`.

    ``wfw`` (n, n) is scratch (Jacobi's rotations, where they run, overwrite it).
    """
    r = f.shape[0]
    n = w.shape[0]
    if n == UNROLLED_N and r == UNROLLED_R:
        gain_into(f, w, fw, wfw, UNROLLED_N, UNROLLED_R)
    else:
        gain_into(f, w, fw, wfw, n, r)
    return sym_norm(wfw, norm)


@inline_kernel
def gain_into(f, w, fw, wfw, n, r):
    """``fw = F W^T`` and ``wfw = W F W^T`` for sizes ``n``, ``r`` (see ``UNROLLED_N``)."""
    for i in range(r):
        for j in range(n):
            v = 0.0
            for m in range(r):
                v += f[i, m] * w[j, m]
            fw[i, j] = v
    for i in range(n):
        for j in range(i, n):
            v = 0.0
            for m in range(r):
                v += w[i, m] * fw[m, j]
            wfw[i, j] = v
            wfw[j, i] = v


@inline_kernel
def apply_into(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out):
    """Second half of eq. (13), written into ``p_out`` (r,) and ``f_out`` (r, r).

    ``P_out = P + gamma F W^T E_tau / (c + nrm)``;
    ``F_out = (F - F W^T W F / (c + nrm)) / lam``, exactly symmetric. ``gamma`` in
    (0, 2) scales the parameter correction only (the projection algorithm's step,
    paper section 4.1); ``gamma = 1`` is eq. (13) as printed.
    """
    r = p_hat.shape[0]
    n = e_tau.shape[0]
    if n == UNROLLED_N and r == UNROLLED_R:
        apply_sized(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out, UNROLLED_N,
                    UNROLLED_R)
    else:
        apply_sized(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out, n, r)


@inline_kernel
def apply_sized(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out, n, r):
    """:func:`apply_into` for sizes ``n``, ``r``."""
    den = c + nrm
    for i in range(r):
        v = 0.0
        for j in range(n):
            v += fw[i, j] * e_tau[j]
        p_out[i] = p_hat[i] + gamma * v / den
    for i in range(r):
        for j in range(i, r):
            v = 0.0
            for m in range(n):
                v += fw[i, m] * fw[j, m]
            x = (f[i, j] - v / den) / lam
            f_out[i, j] = x
            f_out[j, i] = x


@kernel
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
        A :class:`~adaptarm.enums.Norm`.

    Returns
    -------
    p_next : ndarray, shape (r,)
    f_next : ndarray, shape (r, r)
        Exactly symmetric.
    wfw_norm : float
        ``||W_k F_k W_k^T||``.
    """
    r = p_hat.shape[0]
    n = e_tau.shape[0]
    p_next = np.empty(r)
    f_next = np.empty((r, r))
    fw = np.empty((r, n))
    nrm = gain_norm_into(f, w, norm, fw, np.empty((n, n)))
    apply_into(p_hat, f, fw, e_tau, c, lam, 1.0, nrm, p_next, f_next)
    return p_next, f_next, nrm


@inline_kernel
def measured_acceleration(mode, qdd_plant, qd, qd_prev, period_prev, tau_filter, acc):
    """Acceleration used in the update's regressor at ``t_k``, written into ``acc`` (n,).

    Parameters
    ----------
    mode : int
        An :class:`~adaptarm.enums.Acceleration`. ``IDEAL``: the plant's true
        acceleration just before ``t_k``; ``DIFFERENCE``: ``(qd_k - qd_{k-1}) / T_{k-1}``;
        ``FILTERED``: that difference through a first-order low-pass of time
        constant ``tau_filter`` [s]; ``acc`` holds the filter state (its last output).
    """
    for i in range(acc.shape[0]):
        if mode == Acceleration.IDEAL:
            acc[i] = qdd_plant[i]
        else:
            diff = (qd[i] - qd_prev[i]) / period_prev
            if mode == Acceleration.DIFFERENCE:
                acc[i] = diff
            else:
                acc[i] += (1.0 - math.exp(-period_prev / tau_filter)) * (diff - acc[i])
