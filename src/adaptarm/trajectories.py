"""Reference trajectories: point-to-point polynomials with zero end velocity, then hold.

A trajectory is a closure ``t -> (q, qd, qdd)``; the compiled loop evaluates the same
function, :func:`point_to_point`, so the two can never disagree.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
