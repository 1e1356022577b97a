"""An arm's joint limits, from its description and the config (``robot.limits``).

Position limits come from a URDF's ``<limit lower upper>``, rate limits from its
``velocity``; a URDF gives no acceleration limit. ``robot.limits`` gives any of the
three for every joint (a scalar) or per joint, and replaces the description's. The
reference is checked against them before any work (:func:`limit_problems`, and
:func:`finite_problems` before it); the excitation design keeps within them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adaptarm.enums import Profile
from adaptarm.references import sample_reference
from adaptarm.values import diagonal

#: Points a segment of a piecewise reference is checked at against the limits (and
#: points of a point-to-point move or of one Fourier period).
CHECK_PER_SEGMENT = 32
CHECK_POINTS = 4001


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits [rad, rad/s, rad/s^2; m for a prismatic joint]; inf where none.

    ``origin`` names, per field and joint, where each came from.
    """

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    origin: dict

    def source(self, field: str, i: int) -> str:
        """Where limit ``field`` of joint ``i`` (0-based) came from, in words."""
        return self.origin[field][i]

    @property
    def any(self) -> bool:
        """Whether any joint has a finite limit."""
        return bool(np.isfinite(np.concatenate([self.lower, self.upper, self.velocity,
                                                self.acceleration])).any())


def joint_limits(arm, section, n: int) -> JointLimits:
    """The limits of ``arm`` (its build's model) with ``section`` (``robot.limits``) applied."""
    desc = "the robot description" if getattr(arm, "path", None) else "the model"
    pos = np.array(arm.limits, float).reshape(n, 2) if arm.limits else \
        np.tile([-np.inf, np.inf], (n, 1))
    vel = np.array(arm.velocity_limits, float) if arm.velocity_limits else np.full(n, np.inf)
    acc = np.full(n, np.inf)
    origin = {f: [desc] * n for f in ("position_deg", "velocity_deg_s", "acceleration_deg_s2")}
    if section is not None:
        if section.position_deg is not None:
            pos = np.deg2rad(np.array(section.position_deg, float).reshape(n, 2))
            origin["position_deg"] = ["robot.limits.position_deg"] * n
        for field in ("velocity_deg_s", "acceleration_deg_s2"):
            value = getattr(section, field)
            if value is not None:
                arr = np.deg2rad(diagonal(value, n, f"robot.limits.{field}"))
                if field == "velocity_deg_s":
                    vel = arr
                else:
                    acc = arr
                origin[field] = [f"robot.limits.{field}"] * n
    return JointLimits(pos[:, 0].copy(), pos[:, 1].copy(), vel, acc, origin)


def check_times(ref) -> np.ndarray:
    """The instants [s] a reference is checked at against the limits (sorted)."""
    if ref.kind == Profile.FOURIER or ref.breaks.size == 0:
        return np.linspace(0.0, ref.t_f, CHECK_POINTS)
    frac = np.linspace(0.0, 1.0, CHECK_PER_SEGMENT + 1)[:-1]
    inner = ref.breaks[:-1, None] + np.diff(ref.breaks)[:, None] * frac
    return np.concatenate([[0.0], inner.ravel(), ref.breaks[-1:]])


def finite_problems(ref) -> list[str]:
    """A line for a reference that is not finite (sampled at :func:`check_times`).

    Numbers too large for a spline's solve (a time of 1e300 s) give one: refused before
    any work. A finite reference beyond the run's divergence bounds runs, and stops
    saying so.
    """
    with np.errstate(all="ignore"):
        q, qd, _ = sample_reference(ref, check_times(ref))
    for what, values in (("angle", q), ("rate", qd)):
        bad = ~np.isfinite(values)
        if bad.any():
            k, i = np.argwhere(bad)[0]
            return [f"trajectory: joint {i + 1}'s reference {what} is {values[k, i]} at "
                    f"t = {check_times(ref)[k]:.6g} s; allowed: a finite reference (its "
                    "numbers are too large to make one)"]
    return []


def limit_problems(ref, limits, *, names=None, unit="deg") -> list[str]:
    """Lines naming the first breach of each joint's position, rate and acceleration limit.

    ``limits``: :class:`adaptarm.limits.JointLimits` [rad, rad/s, rad/s^2]; the
    reference is sampled at :func:`check_times` (the compiled evaluator,
    :func:`sample_reference`).
    """
    times = check_times(ref)
    q, qd, qdd = sample_reference(ref, times)
    out = []
    if ref.breaks.size and np.isfinite(limits.acceleration).any():
        _, end_rate, _ = sample_reference(ref, [np.nextafter(ref.breaks[-1], -np.inf)])
        for i in np.flatnonzero(np.isfinite(limits.acceleration) & (np.abs(end_rate[0])
                                                                     > 1e-9)):
            out.append(f"trajectory: joint {names[i] if names else i + 1}'s reference rate "
                       f"jumps from {np.rad2deg(end_rate[0, i]):.6g} deg/s to 0 at t = "
                       f"{ref.breaks[-1]:.6g} s (held after its last time), past its "
                       f"acceleration limit ({limits.source('acceleration_deg_s2', i)}); "
                       "allowed: a reference at rest at its end")
    for what, values, lo, hi, field, scale, unit_name in (
            ("angle", q, limits.lower, limits.upper, "position_deg", 180 / np.pi, unit),
            ("rate", qd, -limits.velocity, limits.velocity, "velocity_deg_s", 180 / np.pi,
             f"{unit}/s"),
            ("acceleration", qdd, -limits.acceleration, limits.acceleration,
             "acceleration_deg_s2", 180 / np.pi, f"{unit}/s^2")):
        for i in range(values.shape[1]):
            bad = np.flatnonzero((values[:, i] < lo[i] - 1e-12) | (values[:, i] > hi[i] + 1e-12))
            if bad.size:
                k = bad[0]
                joint = names[i] if names else str(i + 1)
                out.append(f"trajectory: joint {joint}'s reference {what} "
                           f"{values[k, i] * scale:.6g} {unit_name} at t = {times[k]:.6g} s "
                           f"leaves its limits [{lo[i] * scale:.6g}, {hi[i] * scale:.6g}] "
                           f"{unit_name} ({limits.source(field, i)}); allowed: a reference "
                           "within them")
    return out
