"""The supervisor of the estimator's free parameter (paper sections 4.1-4.3, Remark 4).

At sample k the supervisor evaluates the loss

    J_k = sum_{i=k-N1}^{k-1} sigma^(k-i) E_i^T Q_c E_i            (measured)
        + E_k^T Q_p E_k + sum_{j=1}^{N2} sigma^j Ê_{k+j}^T Q_p Ê_{k+j}   (predicted)

moves rho_k by the rule of Step 1 (two readings, spec section 6) and sets one free
parameter of eq. (13):

- ``c``:      c_k = clip(rho_k ||W F W^T|| + c_bar, c_min, c_max)            (Step 1)
- ``lambda``: lambda_k = clip(rho_k lambda_{k-1} + lambda_bar, lambda_min, lambda_max)
              (the top excluded by default: lambda_{k-1} kept there, Remark 4's
              [delta, 1 - delta); ``supervisor.lambda_bound``),
              c_k = lambda_k ||W F W^T|| / (T_r (1 - lambda_k - delta))     (Remark 4)
- ``gamma``:  gamma_k = clip(rho_k gamma_{k-1} + gamma_bar, gamma_min, gamma_max),
              the step of the parameter correction, inside (0, 2)          (section 4.1)

Every function here is pure: inputs in, outputs out (or into caller-owned arrays).
"""

from __future__ import annotations

import numpy as np

from adaptarm.arrays import copy_sized
from adaptarm.enums import LambdaBound, Prediction, Rule, Supervised
from adaptarm.jit import UNROLLED_N, inline_kernel


@inline_kernel
def extrapolate(mode, t0, t1, t2, f0, f1, f2, count, t3, out, n):
    """Predict ``f(t3)`` from samples at ``t0 < t1 < t2`` (the last ``count`` are valid).

    Parameters
    ----------
    mode : int
        A :class:`~adaptarm.enums.Prediction`. ``PAPER``: Taylor form
        ``f2 + h f' + h^2 f''/2`` with ``h = t3 - t2``, ``f'`` the backward difference
        and ``f''`` twice the second divided difference; on uniform times
        ``f2 + (f2 - f1) + (f2 - 2 f1 + f0)/2``. Exact for degree <= 1; on a
        quadratic ``a + b t + c t^2`` its error is ``-c h (t2 - t1)``.
        ``QUADRATIC``: the parabola through the three samples (Lagrange), exact for
        degree <= 2; on uniform times ``3 f2 - 3 f1 + f0``.
    count : int
        1: constant; 2: linear through (t1, f1), (t2, f2); 3: as ``mode`` says.
    out : ndarray, shape (n,)
        The prediction.
    n : int
        ``out.shape[0]`` (a constant where the caller knows it: :func:`loss`).
    """
    h = t3 - t2
    for i in range(n):
        if count <= 1:
            out[i] = f2[i]
            continue
        d21 = (f2[i] - f1[i]) / (t2 - t1)
        if count == 2:
            out[i] = f2[i] + h * d21
            continue
        d10 = (f1[i] - f0[i]) / (t1 - t0)
        dd = (d21 - d10) / (t2 - t0)
        if mode == Prediction.PAPER:
            out[i] = f2[i] + h * d21 + h * h * dd
        else:
            out[i] = f2[i] + (t3 - t2) * d21 + (t3 - t2) * (t3 - t1) * dd


@inline_kernel
def is_diagonal(q):
    """Whether the off-diagonal entries of the square ``q`` are all zeros."""
    n = q.shape[0]
    for i in range(n):
        for j in range(n):
            if i != j and q[i, j] != 0.0:
                return False
    return True


@inline_kernel
def quad_form(e, q, diagonal, n):
    """``e^T Q e`` for e (n,), Q (n, n), summed over (i, j) in order.

    ``diagonal`` (:func:`is_diagonal`): the off-diagonal terms are skipped, exact zeros
    for a finite ``e`` (so the same sum, in a third of the time at n = 3: one short
    chain of additions instead of n^2). ``n``: ``e.shape[0]``.
    """
    acc = 0.0
    if diagonal:
        for i in range(n):
            acc += e[i] * q[i, i] * e[i]
        return acc
    for i in range(n):
        for j in range(n):
            acc += e[i] * q[i, j] * e[j]
    return acc


@inline_kernel
def loss(hist_e, hist_t, count, n1, n2, sigma, qc, qp, qc_diagonal, qp_diagonal, pred, period,
         scratch):
    """The loss J_k and its predicted part.

    Parameters
    ----------
    hist_e : ndarray, shape (H, n)
        Past errors, oldest first; the last row is E_k. Only the last ``count`` rows
        are valid (fewer than N1 + 1 at the start of a run: the horizon is cut).
    hist_t : ndarray, shape (H,)
        Their sample instants.
    n1, n2 : int
        Correction and prediction horizons.
    sigma : float
        Forgetting factor of the loss, in (0, 1].
    qc, qp : ndarray, shape (n, n)
        Weights of the correction and prediction horizons (E_k has weight ``qp``).
    qc_diagonal, qp_diagonal : bool
        :func:`is_diagonal` of each (the supervisor's model holds them:
        ``SupervisorModel.q_c_diagonal``, ``q_p_diagonal``).
    pred : int
        Prediction mode of :func:`extrapolate`.
    period : float
        T_k: predicted instants are ``t_k + j T_k``.
    scratch : ndarray, shape (4, n)

    Returns
    -------
    j_total : float
    j_predicted : float
        The sum over the predicted errors E_{k+1..k+N2} alone.

    At n = :data:`~adaptarm.jit.UNROLLED_N` the loops run with their length known when
    compiled (the same operations in the same order: ``tests/test_sized.py``).
    """
    n = hist_e.shape[1]
    if n == UNROLLED_N:
        return loss_sized(hist_e, hist_t, count, n1, n2, sigma, qc, qp, qc_diagonal,
                          qp_diagonal, pred, period, scratch, UNROLLED_N)
    return loss_sized(hist_e, hist_t, count, n1, n2, sigma, qc, qp, qc_diagonal, qp_diagonal,
                      pred, period, scratch, n)


@inline_kernel
def loss_sized(hist_e, hist_t, count, n1, n2, sigma, qc, qp, dc, dp, pred, period, scratch, n):
    """:func:`loss` for ``n`` joints (``hist_e.shape[1]``)."""
    h = hist_e.shape[0]
    last = h - 1
    j = quad_form(hist_e[last], qp, dp, n)
    w = 1.0
    for i in range(1, n1 + 1):
        w *= sigma
        if i >= count:
            break
        j += w * quad_form(hist_e[last - i], qc, dc, n)
    jp = 0.0
    if n2 > 0:
        # points (t0, f0), (t1, f1), (t2, f2) slide forward over the predictions
        p0 = scratch[0]
        p1 = scratch[1]
        p2 = scratch[2]
        t2 = hist_t[last]
        t1 = hist_t[last - 1] if count >= 2 else t2
        t0 = hist_t[last - 2] if count >= 3 else t1
        copy_sized(hist_e[last], p2, n)
        copy_sized(hist_e[last - 1] if count >= 2 else hist_e[last], p1, n)
        copy_sized(hist_e[last - 2] if count >= 3 else p1, p0, n)
        valid = min(count, 3)
        w = 1.0
        for _ in range(n2):
            t3 = t2 + period
            nxt = scratch[3]
            extrapolate(pred, t0, t1, t2, p0, p1, p2, valid, t3, nxt, n)
            w *= sigma
            jp += w * quad_form(nxt, qp, dp, n)
            copy_sized(p1, p0, n)
            copy_sized(p2, p1, n)
            copy_sized(nxt, p2, n)  # copies: nxt's row is reused at the next step
            t0, t1, t2 = t1, t2, t3
            valid = min(valid + 1, 3)
    return j + jp, jp


@inline_kernel
def rho_step(rule, rho1, rho2, direction, j, j_prev, g, delta_rho, rise_tol):
    """Move rho by Step 1 of section 4.2.

    Parameters
    ----------
    rule : int
        A :class:`~adaptarm.enums.Rule`. ``LITERAL``: ``rho_k = rho_{k-1} +
        min(g_k, floor(r)) sign(rho_{k-2} - rho_{k-1}) drho`` with
        ``r = (J_k - J_{k-1}) / J_{k-1}`` and ``sign(0) = 0``: once rho stops it never
        moves again (the freeze). ``DIRECTION_MEMORY``: keep the direction of the last
        non-zero move; reverse it when ``r > rise_tol``, keep it when J fell; step
        ``min(max(1, floor(r)), g_k) drho``; hold otherwise.
    rho1, rho2 : float
        rho_{k-1} and rho_{k-2}.
    direction : float
        Last non-zero move (+1 or -1), used by ``direction-memory``.
    j, j_prev : float
        J_k and J_{k-1}. ``J_{k-1} = 0`` reads as ``r = +inf`` if ``J_k > 0``, else 0.
    g : float
        The bound g_k = (K - x) / (||W F W^T|| drho) > 0, x = c_bar (or lambda_bar with
        lambda supervision, ``supervisor.lambda_g``).

    Returns
    -------
    rho : float
    direction : float
    """
    if j_prev > 0.0:
        ratio = (j - j_prev) / j_prev
    elif j > 0.0:
        ratio = np.inf
    else:
        ratio = 0.0
    if rule == Rule.LITERAL:
        s = rho2 - rho1
        sgn = 1.0 if s > 0.0 else (-1.0 if s < 0.0 else 0.0)
        m = min(g, np.floor(ratio))
        if sgn == 0.0 or not np.isfinite(m):
            return rho1, direction
        rho = rho1 + m * sgn * delta_rho
        if rho != rho1:
            direction = 1.0 if rho > rho1 else -1.0
        return rho, direction
    if ratio > rise_tol:
        direction = -direction
        step = min(max(1.0, np.floor(ratio)), g)
    elif ratio < 0.0:
        step = min(1.0, g)
    else:
        step = 0.0
    return rho1 + direction * step * delta_rho, direction


@inline_kernel
def clip(x, lo, hi):
    """``x`` saturated to ``[lo, hi]``."""
    return lo if x <= lo else (hi if x >= hi else x)


@inline_kernel
def free_parameters(mode, rho, nrm, prev, sup):
    """The free parameters (c_k, lambda_k, gamma_k) for a given rho_k.

    Parameters
    ----------
    mode : int
        The :class:`~adaptarm.enums.Supervised` parameter (see the module docstring).
    rho : float
        rho_k.
    nrm : float
        ``||W_k F_k W_k^T||``.
    prev : float
        lambda_{k-1} or gamma_{k-1} (unused for c).
    sup : SupervisorModel
        The supervisor's settings (:class:`adaptarm.structures.SupervisorModel`).

    Returns
    -------
    c, lam, gamma : float
    """
    if mode == Supervised.C:
        return clip(rho * nrm + sup.c_bar, sup.c_min, sup.c_max), sup.lam0, sup.gamma0
    if mode == Supervised.LAMBDA:
        lam_k = rho * prev + sup.lam_bar
        if sup.lam_bound == LambdaBound.OPEN and lam_k >= sup.lam_max:
            # [delta, 1 - delta) excludes its top: the move that reaches it is not taken
            lam = clip(prev, sup.lam_min, np.nextafter(sup.lam_max, 0.0))
        else:
            lam = clip(lam_k, sup.lam_min, sup.lam_max)
        gap = 1.0 - lam - sup.delta
        c = sup.c_max if gap <= 0.0 else clip(lam * nrm / (sup.trace_bound * gap), sup.c_min,
                                                  sup.c_max)
        return c, lam, sup.gamma0
    if mode == Supervised.GAMMA:
        return sup.c0, sup.lam0, clip(rho * prev + sup.gamma_bar, sup.gamma_min, sup.gamma_max)
    return sup.c0, sup.lam0, sup.gamma0


@inline_kernel
def supervise(sup, memory, nrm, j_k, out):
    """Step 1 at sample k: move rho and set the free parameters into ``out``.

    Parameters
    ----------
    sup : SupervisorModel
    memory : record
        The supervisor's memory (:data:`adaptarm.structures.MEMORY`): rho_{k-1},
        rho_{k-2}, J_{k-1}, the last direction, lambda_{k-1} or gamma_{k-1}.
    nrm : float
        ``||W_k F_k W_k^T||``.
    j_k : float
        The loss J_k.
    out : record
        A row of :data:`adaptarm.structures.SCALARS`: ``c``, ``lam``, ``gamma`` and
        ``supervisor_action`` (rho's move: -1, 0, +1) are written.

    Returns
    -------
    rho, direction : float
    """
    g = (sup.k_bound - sup.g_offset) / (max(nrm, 1e-300) * sup.delta_rho)
    rho, direction = rho_step(sup.rule, memory.rho1, memory.rho2, memory.direction, j_k,
                              memory.j_prev, g, sup.delta_rho, sup.rise_tol)
    c, lam, gamma = free_parameters(sup.parameter, rho, nrm, memory.prev, sup)
    out.c = c
    out.lam = lam
    out.gamma = gamma
    out.supervisor_action = 1.0 if rho > memory.rho1 else (-1.0 if rho < memory.rho1 else 0.0)
    return rho, direction


@inline_kernel
def remember(sup, memory, k, rho, direction, out):
    """End of sample k for the supervisor: rho_k, J_k and the free parameters remembered.

    At k = 0, rho_{-1} = rho_0 - delta_rho, so that the literal rule can start.
    """
    memory.rho2 = sup.rho0 - sup.delta_rho if k == 0 else memory.rho1
    memory.rho1 = rho
    memory.j_prev = out.loss
    memory.direction = direction
    memory.prev = out.lam if sup.parameter == Supervised.LAMBDA else out.gamma
    memory.c = out.c
    memory.lam = out.lam
    memory.gamma = out.gamma


@inline_kernel
def trace_guard(f, t_r):
    """Rescale ``f`` (r, r) in place to trace ``t_r`` when its trace exceeds it.

    Returns True when it acted. Keeps F symmetric positive definite.
    """
    tr = 0.0
    for i in range(f.shape[0]):
        tr += f[i, i]
    if tr <= t_r:
        return False
    scale = t_r / tr
    for i in range(f.shape[0]):
        for j in range(f.shape[1]):
            f[i, j] *= scale
    return True
