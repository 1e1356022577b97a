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

import math

import numpy as np

from adaptarm.enums import Law, Schedule
from adaptarm.jit import inline_kernel


@inline_kernel
def law_raw(law, c, beta, t_prev, d, dd, t_0, t_max):
    """T_bar_k of an adaptive law, before saturation (see the module table).

    Parameters
    ----------
    law : int
        An adaptive :class:`~adaptarm.enums.Law` (not CONSTANT or SEQUENCE).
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
    if law == Law.LAW1:
        return t_max * t_prev * t_prev / (c * d * d + t_prev * t_prev)
    if law == Law.LAW4:
        return t_max - c * a / t_prev
    if law == Law.LAW5:
        return t_max * t_prev / (c * a + t_prev)
    if law == Law.SECOND_DIFFERENCE:
        den = a + beta * abs(dd)
        return t_max if den == 0.0 else c * t_prev / den
    if a == 0.0:
        return t_max
    if law == Law.EQ14:
        return c * t_prev / (a / t_prev)
    if law == Law.LAW2:
        return c * t_prev / a
    if law == Law.LAW3:
        return c * math.pow(t_prev, 2.0 / 3.0) / math.pow(a, 2.0 / 3.0)
    return np.sqrt(c * t_prev / a)  # Law.LAW6


@inline_kernel
def next_period(raw, t, t_0, t_min, t_max, schedule, tau, t_stop):
    """Saturate ``raw`` (T_bar_k) to the band at time ``t`` under a schedule.

    ``schedule`` is a :class:`~adaptarm.enums.Schedule`.

    Returns
    -------
    float
        T_k, always inside ``[t_min, t_max]`` (``t_0`` for a NaN ``raw``).
    """
    if np.isnan(raw):
        return t_0
    lo = t_min
    hi = t_max
    if schedule == Schedule.SHRINK:
        w = math.exp(-t / tau)
        lo = t_0 - (t_0 - t_min) * w
        hi = t_0 + (t_max - t_0) * w
    period = lo if raw <= lo else (hi if raw >= hi else raw)
    if schedule == Schedule.CONVERGE:
        period = t_0 + (period - t_0) * math.exp(-t / tau)
    elif schedule == Schedule.STOP and t >= t_stop:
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


@inline_kernel
def choose_period(smp, clock, hist_e, e, valid, t, out):
    """T_k of sample k into ``out.period`` (and the law's raw value, ``out.period_law_raw``).

    Parameters
    ----------
    smp : SamplingModel
        The law and its band.
    clock : record
        The controller's clock (:data:`adaptarm.structures.CLOCK`): k, T_{k-1} and the
        number of errors in the history.
    hist_e : ndarray, shape (H, n)
        Past accepted errors, oldest first; before E_k is pushed its last row is E_{k-1}.
    e : ndarray, shape (n,)
        E_k.
    valid : bool
        Whether sample k brought a usable reading (else the last period is kept).
    t : float
        t_k [s], for the schedules.
    out : record
        A row of :data:`adaptarm.structures.SCALARS`.
    """
    k = clock.k
    last = hist_e.shape[0] - 1
    if smp.law == Law.CONSTANT or smp.law == Law.SEQUENCE:
        period = smp.periods[k % smp.periods.shape[0]]
        raw = period
    elif k == 0:
        period = smp.t0
        raw = smp.t0
    elif not valid:
        period = clock.period  # no reading: keep the last period
        raw = np.nan
    else:
        eps = driving_error(e, smp.joint, smp.unit_scale)
        eps1 = driving_error(hist_e[last], smp.joint, smp.unit_scale)
        dd = 0.0
        if clock.n_hist >= 2:
            dd = eps - 2.0 * eps1 + driving_error(hist_e[last - 1], smp.joint, smp.unit_scale)
        raw = law_raw(smp.law, smp.c, smp.beta, clock.period, eps - eps1, dd, smp.t0, smp.t_max)
        period = next_period(raw, t, smp.t0, smp.t_min, smp.t_max, smp.schedule,
                             smp.schedule_tau, smp.stop_time)
    out.period = period
    out.period_law_raw = raw
