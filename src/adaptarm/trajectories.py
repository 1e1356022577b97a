"""Reference trajectories, evaluated in the compiled loop from arrays.

:func:`reference_into` is what the loop calls: the point-to-point polynomials
(:func:`point_to_point_into`, the paper's), a piecewise polynomial
(:func:`piecewise_into`: waypoints, a file) or a Fourier series (:func:`fourier_into`),
by the :class:`~adaptarm.structures.TrajectoryModel`'s kind. How the arrays are made:
:mod:`adaptarm.references`. :class:`PointToPoint` is a closure ``t -> (q, qd, qdd)``
over the same kernel, and :func:`sample_reference_into` samples any reference at many
instants (the limit checks, the excitation design), so none can disagree with the loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adaptarm.borrow import unowned
from adaptarm.enums import Profile, StartAcceleration
from adaptarm.jit import inline_kernel, kernel


@inline_kernel
def point_to_point_into(kind, q0, qf, tf, t, q, qd, qdd, start=StartAcceleration.PROFILE):
    """:func:`point_to_point` written into ``q``, ``qd``, ``qdd`` (n,)."""
    n = q0.shape[0]
    if t < 0.0 or t >= tf or (t == 0.0 and start == StartAcceleration.ZERO):
        for i in range(n):
            q[i] = q0[i] if t <= 0.0 else qf[i]
            qd[i] = 0.0
            qdd[i] = 0.0
        return
    s = t / tf
    if kind == Profile.CUBIC:
        h = 3.0 * s * s - 2.0 * (s * s * s)
        hd = (6.0 * s - 6.0 * s * s) / tf
        hdd = (6.0 - 12.0 * s) / (tf * tf)
    else:
        h = (s * s * s) * (10.0 - 15.0 * s + 6.0 * s * s)
        hd = s * s * (30.0 - 60.0 * s + 30.0 * s * s) / tf
        hdd = s * (60.0 - 180.0 * s + 120.0 * s * s) / (tf * tf)
    for i in range(n):
        dq = qf[i] - q0[i]
        q[i] = q0[i] + dq * h
        qd[i] = dq * hd
        qdd[i] = dq * hdd


@inline_kernel
def piecewise_into(breaks, coeffs, start, goal, t, q, qd, qdd):
    """A piecewise polynomial (coefficients ascending in ``t - breaks[j]``) into q, qd, qdd.

    ``start`` is held before ``breaks[0]`` and ``goal`` from ``breaks[-1]`` on, at rest;
    on segment j (``breaks[j] <= t < breaks[j + 1]``) Horner's rule in the local time.
    """
    n = q.shape[0]
    m = coeffs.shape[0]
    if t < breaks[0] or t >= breaks[m]:
        for i in range(n):
            q[i] = start[i] if t < breaks[0] else goal[i]
            qd[i] = 0.0
            qdd[i] = 0.0
        return
    lo, hi = 0, m  # the last break <= t: breaks[lo] <= t < breaks[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if breaks[mid] <= t:
            lo = mid
        else:
            hi = mid
    tau = t - breaks[lo]
    for i in range(n):
        c0, c1, c2 = coeffs[lo, i, 0], coeffs[lo, i, 1], coeffs[lo, i, 2]
        c3, c4, c5 = coeffs[lo, i, 3], coeffs[lo, i, 4], coeffs[lo, i, 5]
        q[i] = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        qd[i] = c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
        qdd[i] = 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))


@inline_kernel
def fourier_into(omega, a, b, offset, t, q, qd, qdd):
    """Swevers' series into q, qd, qdd.

    ``q_i = offset_i + sum_l (a_il sin(w l t) - b_il cos(w l t)) / (w l)``, l = 1..H.
    """
    n, h_n = a.shape
    for i in range(n):
        q[i] = offset[i]
        qd[i] = 0.0
        qdd[i] = 0.0
    s1 = np.sin(omega * t)
    c1 = np.cos(omega * t)
    sn, cs = s1, c1
    for h in range(h_n):
        wl = omega * (h + 1)
        if h > 0:  # sin and cos of (h + 1) w t by the angle sum: two calls of sin, cos
            sn, cs = sn * c1 + cs * s1, cs * c1 - sn * s1
        for i in range(n):
            q[i] += (a[i, h] * sn - b[i, h] * cs) / wl
            qd[i] += a[i, h] * cs + b[i, h] * sn
            qdd[i] += wl * (b[i, h] * cs - a[i, h] * sn)


@inline_kernel
def reference_into(traj, t, q, qd, qdd):
    """The reference of ``traj`` (a :class:`~adaptarm.structures.TrajectoryModel`) at ``t``."""
    if traj.kind == Profile.CUBIC or traj.kind == Profile.QUINTIC:
        point_to_point_into(traj.kind, traj.start, traj.goal, traj.t_f, t, q, qd, qdd,
                            traj.start_acceleration)
    elif traj.kind == Profile.FOURIER:
        fourier_into(traj.omega, traj.a, traj.b, traj.offset, t, q, qd, qdd)
    else:
        piecewise_into(traj.breaks, traj.coeffs, traj.start, traj.goal, t, q, qd, qdd)


@kernel
def sample_reference_into(traj, times, q, qd, qdd):
    """:func:`reference_into` at each of ``times`` (K,) into rows of q, qd, qdd (K, n)."""
    traj = unowned(traj)  # no reference counting of its arrays and rows (the loop's way)
    q, qd, qdd = unowned(q), unowned(qd), unowned(qdd)
    for k in range(times.shape[0]):
        reference_into(traj, times[k], q[k], qd[k], qdd[k])


@kernel
def point_to_point(kind, q0, qf, tf, t, start=StartAcceleration.PROFILE):
    """Evaluate a point-to-point profile at time ``t`` [s].

    Parameters
    ----------
    kind : int
        A :class:`~adaptarm.enums.Profile`: cubic ``3s^2 - 2s^3`` (zero end velocity),
        quintic ``10s^3 - 15s^4 + 6s^5``
        (zero end velocity and acceleration); ``s = t / tf``.
    q0, qf : ndarray, shape (n,)
        Start and goal [rad].
    tf : float
        Duration of the move [s]; the reference holds ``q0`` for ``t < 0`` and ``qf``
        for ``t >= tf``: right-continuous at both ends, so at ``t = 0`` it is the
        polynomial's own value (a cubic from rest starts with acceleration
        ``6 (qf - q0) / tf^2``).
    start : int
        A :class:`~adaptarm.enums.StartAcceleration`: ``PROFILE``, that value;
        ``ZERO``, the acceleration at ``t = 0`` replaced by 0 (angle and rate are the
        same either way).

    Returns
    -------
    q, qd, qdd : ndarray, shape (n,)
    """
    n = q0.shape[0]
    q = np.empty(n)
    qd = np.empty(n)
    qdd = np.empty(n)
    point_to_point_into(kind, q0, qf, tf, t, q, qd, qdd, start)
    return q, qd, qdd


@dataclass(frozen=True)
class PointToPoint:
    """A point-to-point reference as a closure ``t -> (q, qd, qdd)``.

    Attributes
    ----------
    kind : str
        ``"cubic"`` or ``"quintic"``.
    start, goal : tuple of float
        Joint angles [rad].
    t_f : float
        Duration of the move [s].
    start_acceleration : str
        ``"profile"`` (the polynomial's acceleration at t = 0) or ``"zero"``.
    """

    kind: str
    start: tuple[float, ...]
    goal: tuple[float, ...]
    t_f: float
    start_acceleration: str = "profile"

    def __post_init__(self):
        if self.kind not in Profile.labels():
            raise ValueError(f"trajectory.kind: {self.kind!r}; allowed: {list(Profile.labels())}")
        if len(self.start) != len(self.goal):
            raise ValueError("trajectory: start and goal need the same number of joints")
        if not self.t_f > 0:
            raise ValueError(f"trajectory.t_f: {self.t_f} s; allowed: > 0")
        if self.start_acceleration not in StartAcceleration.labels():
            raise ValueError(f"trajectory.start_acceleration: {self.start_acceleration!r}; "
                             f"allowed: {list(StartAcceleration.labels())}")

    def __call__(self, t: float):
        """Reference ``(q, qd, qdd)`` at time ``t`` [s], each shape (n,)."""
        return point_to_point(Profile.of(self.kind), np.asarray(self.start, float),
                              np.asarray(self.goal, float), float(self.t_f), float(t),
                              StartAcceleration.of(self.start_acceleration))


def paper_reference(t_f: float = 0.5, kind: str = "cubic") -> PointToPoint:
    """The reference of section 5: (0, 30, 20) deg to (10, -50, -20) deg in ``t_f`` s."""
    return PointToPoint(kind, tuple(np.deg2rad([0.0, 30.0, 20.0])),
                        tuple(np.deg2rad([10.0, -50.0, -20.0])), t_f)
