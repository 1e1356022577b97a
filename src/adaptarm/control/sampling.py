"""Adaptive sampling: the period supervisor of section 4.4 (eq. 14, Laws 1-6).

``T_k = clip(T_bar_k, T_min, T_max)`` with ``eps`` the driving tracking error (paper:
joint 3) and ``d = eps_k - eps_{k-1}``, ``dd = eps_k - 2 eps_{k-1} + eps_{k-2}``:

=====================  ===============================================
law                    T_bar_k
=====================  ===============================================
``eq14``               C T_{k-1} / |eps_dot|, eps_dot = d / T_{k-1}
``law1``               T_max T_{k-1}^2 / (C d^2 + T_{k-1}^2)
``law2``               C T_{k-1} / |d|
``law3``               C T_{k-1}^(2/3) / |d|^(2/3)
``law4``               T_max - C |d| / T_{k-1}
``law5``               T_max T_{k-1} / (C |d| + T_{k-1})
``law6``               sqrt(C T_{k-1} / |d|)
``second-difference``  C T_{k-1} / (|d| + beta |dd|)   (Rule 3's higher order)
=====================  ===============================================

Division by zero (``d = 0``) gives ``T_max``; an infinite difference (overflow) gives
``T_min`` through the formulas themselves; a NaN error gives ``T_0``.

Schedules narrow the band as time goes on (the cases Theorem 1 (ii) and Remark 5
prove stable): ``shrink`` -- bounds ``T_0 -/+ (T_0 - T_min, T_max - T_0) exp(-t/tau)``;
``converge`` -- ``T_k = T_0 + (clip(T_bar_k) - T_0) exp(-t/tau)``; ``stop`` -- ``T_0``
from ``t_s`` on.
"""

from __future__ import annotations

import numpy as np

from adaptarm._jit import inline_kernel

#: Period laws (config ``sampling.law``); 0 and 1 are the fixed ones.
LAWS = {"constant": 0, "sequence": 1, "eq14": 2, "law1": 3, "law2": 4, "law3": 5,
        "law4": 6, "law5": 7, "law6": 8, "second-difference": 9}
#: Schedules of the band (config ``sampling.schedule``).
SCHEDULES = {"none": 0, "shrink": 1, "converge": 2, "stop": 3}


@inline_kernel
def law_raw(law, c, beta, t_prev, d, dd, t_0, t_max):
    """T_bar_k of an adaptive law, before saturation (see the module table).

    Parameters
    ----------
    law : int
        A value of :data:`LAWS` >= 2.
    c, beta : float
        The law's constant C > 0 and the second-difference weight beta >= 0.
    t_prev : float
        T_{k-1} [s].
    d, dd : float
        First and second differences of the driving error.
    t_0, t_max : float
        Nominal and upper period [s].
    """
    if np.isnan(d) or np.isnan(dd):
        return t_0
    a = abs(d)
    if law == 3:
        return t_max * t_prev * t_prev / (c * d * d + t_prev * t_prev)
    if law == 6:
        return t_max - c * a / t_prev
    if law == 7:
        return t_max * t_prev / (c * a + t_prev)
    if law == 9:
        den = a + beta * abs(dd)
        return t_max if den == 0.0 else c * t_prev / den
    if a == 0.0:
        return t_max
    if law == 2:
        return c * t_prev / (a / t_prev)
    if law == 4:
        return c * t_prev / a
    if law == 5:
        return c * t_prev ** (2.0 / 3.0) / a ** (2.0 / 3.0)
    return np.sqrt(c * t_prev / a)  # law6


@inline_kernel
def next_period(raw, t, t_0, t_min, t_max, schedule, tau, t_stop):
    """Saturate ``raw`` (T_bar_k) to the band at time ``t`` under a schedule.

    Returns
    -------
    float
        T_k, always inside ``[t_min, t_max]`` (``t_0`` for a NaN ``raw``).
    """
    if np.isnan(raw):
        return t_0
    lo = t_min
    hi = t_max
    if schedule == 1:
        w = np.exp(-t / tau)
        lo = t_0 - (t_0 - t_min) * w
        hi = t_0 + (t_max - t_0) * w
    period = lo if raw <= lo else (hi if raw >= hi else raw)
    if schedule == 2:
        period = t_0 + (period - t_0) * np.exp(-t / tau)
    elif schedule == 3 and t >= t_stop:
        period = t_0
    # the schedules' arithmetic can round an ulp past a bound: the band is a hard limit
    return t_min if period < t_min else (t_max if period > t_max else period)


@inline_kernel
def driving_error(e, joint, unit_scale):
    """The error that drives the law, in the law's unit.

    Joint ``joint`` (0-based), or the Euclidean norm of the error vector when
    ``joint < 0``; times ``unit_scale`` (1 for rad, 180/pi for deg).
    """
    if joint >= 0:
        return e[joint] * unit_scale
    acc = 0.0
    for i in range(e.shape[0]):
        acc += e[i] * e[i]
    return np.sqrt(acc) * unit_scale
