"""The supervisor of the estimator's free parameter (paper sections 4.1-4.3, Remark 4).

At sample k the supervisor evaluates the loss

    J_k = sum_{i=k-N1}^{k-1} sigma^(k-i) E_i^T Q_c E_i            (measured)
        + E_k^T Q_p E_k + sum_{j=1}^{N2} sigma^j Ê_{k+j}^T Q_p Ê_{k+j}   (predicted)

moves rho_k by the rule of Step 1 (two readings, spec section 6) and sets one free
parameter of eq. (13):

- ``c``:      c_k = clip(rho_k ||W F W^T|| + c_bar, c_min, c_max)            (Step 1)
- ``lambda``: lambda_k = clip(rho_k lambda_{k-1} + lambda_bar, lambda_min, lambda_max),
              c_k = lambda_k ||W F W^T|| / (T_r (1 - lambda_k - delta))     (Remark 4)
- ``gamma``:  gamma_k = clip(rho_k gamma_{k-1} + gamma_bar, gamma_min, gamma_max),
              the step of the parameter correction, inside (0, 2)          (section 4.1)

Every function here is pure: inputs in, outputs out (or into caller-owned arrays).
"""

from __future__ import annotations

import numpy as np

from adaptarm._jit import inline_kernel

#: Supervised free parameter (config ``supervisor.parameter``).
PARAMETERS = {"none": 0, "c": 1, "lambda": 2, "gamma": 3}
#: Reading of the rho rule (config ``supervisor.rule``).
RULES = {"literal": 0, "direction-memory": 1}
#: Error prediction over the prediction horizon (config ``supervisor.prediction``).
PREDICTIONS = {"paper": 0, "quadratic": 1}


#: Layout of the supervisor settings tuple the loop receives (built by
#: :func:`adaptarm.simulate.prepare`); ``S_<NAME>`` is the index of each entry.
SETTINGS = ("mode", "active", "n1", "n2", "sigma", "q_c", "q_p", "prediction", "rule",
            "rise_tol", "rho0", "delta_rho", "k_bound", "c_bar", "c_min", "c_max", "c0",
            "lam0", "gamma0", "lam_bar", "lam_min", "lam_max", "delta", "trace_bound",
            "guard", "gamma_bar", "gamma_min", "gamma_max", "g_offset")
(S_MODE, S_ACTIVE, S_N1, S_N2, S_SIGMA, S_QC, S_QP, S_PRED, S_RULE, S_TOL, S_RHO0, S_DRHO,
 S_K, S_C_BAR, S_C_MIN, S_C_MAX, S_C0, S_LAM0, S_GAMMA0, S_LAM_BAR, S_LAM_MIN, S_LAM_MAX,
 S_DELTA, S_TRACE, S_GUARD, S_GAMMA_BAR, S_GAMMA_MIN, S_GAMMA_MAX,
 S_G_OFFSET) = range(len(SETTINGS))
#: What ``g_offset`` is, by mode: the constant x of g_k = (K - x) / (||W F W^T|| delta_rho);
#: c_bar (Step 1), or lambda_bar in the lambda mode when ``supervisor.lambda_g`` says so
#: (Remark 4's change c_bar -> lambda_bar, applied to g_k too).


@inline_kernel
def extrapolate(mode, t0, t1, t2, f0, f1, f2, count, t3, out):
    """Predict ``f(t3)`` from samples at ``t0 < t1 < t2`` (the last ``count`` are valid).

    Parameters
    ----------
    mode : int
        0 ``paper``: Taylor form ``f2 + h f' + h^2 f''/2`` with ``h = t3 - t2``, ``f'`` the
        backward difference and ``f''`` twice the second divided difference; on uniform
        times ``f2 + (f2 - f1) + (f2 - 2 f1 + f0)/2``. Exact for degree <= 1; on a
        quadratic ``a + b t + c t^2`` its error is ``-c h (t2 - t1)``.
        1 ``quadratic``: the parabola through the three samples (Lagrange), exact for
        degree <= 2; on uniform times ``3 f2 - 3 f1 + f0``.
    count : int
        1: constant; 2: linear through (t1, f1), (t2, f2); 3: as ``mode`` says.
    out : ndarray, shape (n,)
        The prediction.
    """
    n = out.shape[0]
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
        if mode == 0:
            out[i] = f2[i] + h * d21 + h * h * dd
        else:
            out[i] = f2[i] + (t3 - t2) * d21 + (t3 - t2) * (t3 - t1) * dd


@inline_kernel
def quad_form(e, q):
    """``e^T Q e`` for e (n,), Q (n, n)."""
    n = e.shape[0]
    acc = 0.0
    for i in range(n):
        for j in range(n):
            acc += e[i] * q[i, j] * e[j]
    return acc


@inline_kernel
def loss(hist_e, hist_t, count, n1, n2, sigma, qc, qp, pred, period, scratch):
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
    """
    h = hist_e.shape[0]
    last = h - 1
    j = quad_form(hist_e[last], qp)
    w = 1.0
    for i in range(1, n1 + 1):
        w *= sigma
        if i >= count:
            break
        j += w * quad_form(hist_e[last - i], qc)
    jp = 0.0
    if n2 > 0:
        # points (t0, f0), (t1, f1), (t2, f2) slide forward over the predictions
        p0 = scratch[0]
        p1 = scratch[1]
        p2 = scratch[2]
        t2 = hist_t[last]
        t1 = hist_t[last - 1] if count >= 2 else t2
        t0 = hist_t[last - 2] if count >= 3 else t1
        p2[:] = hist_e[last]
        p1[:] = hist_e[last - 1] if count >= 2 else hist_e[last]
        p0[:] = hist_e[last - 2] if count >= 3 else p1
        valid = min(count, 3)
        w = 1.0
        for _ in range(n2):
            t3 = t2 + period
            nxt = scratch[3]
            extrapolate(pred, t0, t1, t2, p0, p1, p2, valid, t3, nxt)
            w *= sigma
            jp += w * quad_form(nxt, qp)
            p0[:] = p1
            p1[:] = p2
            p2[:] = nxt  # copies: nxt's row is reused at the next step
            t0, t1, t2 = t1, t2, t3
            valid = min(valid + 1, 3)
    return j + jp, jp


@inline_kernel
def rho_step(rule, rho1, rho2, direction, j, j_prev, g, delta_rho, rise_tol):
    """Move rho by Step 1 of section 4.2.

    Parameters
    ----------
    rule : int
        0 ``literal``: ``rho_k = rho_{k-1} + min(g_k, floor(r)) sign(rho_{k-2} -
        rho_{k-1}) drho`` with ``r = (J_k - J_{k-1}) / J_{k-1}`` and ``sign(0) = 0``:
        once rho stops it never moves again (the freeze). 1 ``direction-memory``:
        keep the direction of the last non-zero move; reverse it when ``r > rise_tol``,
        keep it when J fell; step ``min(max(1, floor(r)), g_k) drho``; hold otherwise.
    rho1, rho2 : float
        rho_{k-1} and rho_{k-2}.
    direction : float
        Last non-zero move (+1 or -1), used by ``direction-memory``.
    j, j_prev : float
        J_k and J_{k-1}. ``J_{k-1} = 0`` reads as ``r = +inf`` if ``J_k > 0``, else 0.
    g : float
        The bound g_k = (K - c_bar) / (||W F W^T|| drho), > 0.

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
    if rule == 0:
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
def free_parameters(mode, rho, nrm, prev, s):
    """The free parameters (c_k, lambda_k, gamma_k) for a given rho_k.

    Parameters
    ----------
    mode : int
        1 c, 2 lambda, 3 gamma (see the module docstring).
    rho : float
        rho_k.
    nrm : float
        ``||W_k F_k W_k^T||``.
    prev : float
        lambda_{k-1} or gamma_{k-1} (unused for c).
    s : tuple
        The supervisor settings tuple, laid out as :data:`SETTINGS`.

    Returns
    -------
    c, lam, gamma : float
    """
    c_bar, c_min, c_max = s[S_C_BAR], s[S_C_MIN], s[S_C_MAX]
    c0, lam0, gamma0 = s[S_C0], s[S_LAM0], s[S_GAMMA0]
    lam_bar, lam_min, lam_max, delta, t_r = (s[S_LAM_BAR], s[S_LAM_MIN], s[S_LAM_MAX],
                                             s[S_DELTA], s[S_TRACE])
    gamma_bar, gamma_min, gamma_max = s[S_GAMMA_BAR], s[S_GAMMA_MIN], s[S_GAMMA_MAX]
    if mode == 1:
        return clip(rho * nrm + c_bar, c_min, c_max), lam0, gamma0
    if mode == 2:
        lam = clip(rho * prev + lam_bar, lam_min, lam_max)
        gap = 1.0 - lam - delta
        c = c_max if gap <= 0.0 else clip(lam * nrm / (t_r * gap), c_min, c_max)
        return c, lam, gamma0
    if mode == 3:
        return c0, lam0, clip(rho * prev + gamma_bar, gamma_min, gamma_max)
    return c0, lam0, gamma0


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
