"""Sensor faults between plant and controller, and the controller's defence against them.

At sample k the controller sees ``q_k + noise``, quantized to the encoder's step, or
nothing (a dropped sample), or a reading with NaN/Inf in it. Rejected readings
(dropped or non-finite) make the controller hold its last torque and skip the
estimator and supervisor updates; the record's ``fault`` says which samples:
0 ok, 1 dropped, 2 non-finite reading rejected.

Random numbers are a hash of (seed, sample, channel) -- SplitMix64's finalizer -- not
a stream: no state to carry, so a run gives the same faults whether it runs compiled
or interpreted, in one call or in chunks, alone or in a parallel batch. (NumPy's
counter-based generators cannot be called from compiled code; this is the 15 lines
of one.)
"""

from __future__ import annotations

import math

import numpy as np

from adaptarm.enums import Fault
from adaptarm.jit import inline_kernel


@inline_kernel
def _mix(x):
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@inline_kernel
def uniform(seed, k, channel):
    """A uniform number in (0, 1) determined by (seed, k, channel) alone."""
    h = _mix(np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15)
             + _mix(np.uint64(k) * np.uint64(0xD1B54A32D192ED03) + np.uint64(channel)))
    return (float(h >> np.uint64(11)) + 0.5) * 2.0**-53


@inline_kernel
def normal(seed, k, channel):
    """A standard normal number (Box-Muller on two of :func:`uniform`'s channels)."""
    u1 = uniform(seed, k, 2 * channel)
    u2 = uniform(seed, k, 2 * channel + 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@inline_kernel
def measure(x, k, faults, q_out, qd_out):
    """The controller's reading of the plant state ``x`` = (q, qd) at sample k.

    Parameters
    ----------
    x : ndarray, shape (2n,)
        True plant state.
    k : int
        Sample index.
    faults : FaultModel
        Seed, noise on q [rad] and qd [rad/s], encoder quantum [rad] (0: off), drop and
        non-finite rates.
    q_out, qd_out : ndarray, shape (n,)
        The reading (may hold NaN/Inf when the code says so).

    Returns
    -------
    int
        A :class:`~adaptarm.enums.Fault` value (kernels return codes as plain ints).
    """
    seed, noise_q, noise_qd, quantum = faults.seed, faults.noise_q, faults.noise_qd, faults.quantum
    drop_rate, nonfinite_rate = faults.drop_rate, faults.nonfinite_rate
    n = q_out.shape[0]
    for i in range(n):
        q_out[i] = x[i]
        qd_out[i] = x[n + i]
    if drop_rate > 0.0 and uniform(seed, k, 1) < drop_rate:
        return Fault.DROPPED.value
    for i in range(n):
        if noise_q > 0.0:
            q_out[i] += noise_q * normal(seed, k, 100 + i)
        if noise_qd > 0.0:
            qd_out[i] += noise_qd * normal(seed, k, 200 + i)
        if quantum > 0.0:
            q_out[i] = quantum * np.round(q_out[i] / quantum)
    if nonfinite_rate > 0.0 and uniform(seed, k, 2) < nonfinite_rate:
        which = int(uniform(seed, k, 3) * 2 * n) % (2 * n)
        bad = np.nan if uniform(seed, k, 4) < 0.5 else np.inf
        if which < n:
            q_out[which] = bad
        else:
            qd_out[which - n] = bad
    for i in range(n):
        if not (np.isfinite(q_out[i]) and np.isfinite(qd_out[i])):
            return Fault.NONFINITE.value
    return Fault.OK.value
