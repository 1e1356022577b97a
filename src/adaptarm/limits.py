"""An arm's joint limits, from its description and the config (``robot.limits``).

Position limits come from a URDF's ``<limit lower upper>``, rate limits from its
``velocity``; a URDF gives no acceleration limit. ``robot.limits`` gives any of the
three for every joint (a scalar) or per joint, and replaces the description's. The
reference is checked against them before any work (:func:`reference_problems`); the
excitation design keeps within them.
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


def reference_problems(ref, limits, *, names=None, fields: str = "trajectory") -> list[str]:
    """Lines for a reference that cannot run, sampled once at :func:`check_times`.

    A reference that is not finite (numbers too large for a spline's solve: a time of
    1e300 s) is one line, and nothing else is checked; a finite one beyond the run's
    divergence bounds runs, and stops saying so. Otherwise the first breach of each
    joint's position, rate and acceleration limit (``limits``:
    :class:`JointLimits` [rad, rad/s, rad/s^2]), and a rate that jumps to rest where a
    piecewise reference is held after its last time, under an acceleration limit.
    ``names``: the joints' (else 1-based numbers); ``fields``: what the non-finite
    line names as the reference's making (the fields of its kind).
    """
    times = check_times(ref)
    with np.errstate(all="ignore"):
        q, qd, qdd = sample_reference(ref, times)
    for what, values in (("angle", q), ("rate", qd)):
        bad = ~np.isfinite(values)
        if bad.any():
            k, i = np.argwhere(bad)[0]
            return [f"{fields}: joint {i + 1}'s reference {what} is {values[k, i]} at "
                    f"t = {times[k]:.6g} s; allowed: a finite reference (its numbers are "
                    "too large to make one)"]
    if not limits.any:
        return []

    def joint(i):
        return names[i] if names else str(i + 1)

    out = []
    if ref.breaks.size and np.isfinite(limits.acceleration).any():
        _, end_rate, _ = sample_reference(ref, [np.nextafter(ref.breaks[-1], -np.inf)])
        for i in np.flatnonzero(np.isfinite(limits.acceleration) & (np.abs(end_rate[0])
                                                                     > 1e-9)):
            out.append(f"trajectory: joint {joint(i)}'s reference rate jumps from "
                       f"{np.rad2deg(end_rate[0, i]):.6g} deg/s to 0 at t = "
                       f"{ref.breaks[-1]:.6g} s (held after its last time), past its "
                       f"acceleration limit ({limits.source('acceleration_deg_s2', i)}); "
                       "allowed: a reference at rest at its end")
    for what, values, lo, hi, field, unit in (
            ("angle", q, limits.lower, limits.upper, "position_deg", "deg"),
            ("rate", qd, -limits.velocity, limits.velocity, "velocity_deg_s", "deg/s"),
            ("acceleration", qdd, -limits.acceleration, limits.acceleration,
             "acceleration_deg_s2", "deg/s^2")):
        for i in range(values.shape[1]):
            bad = np.flatnonzero((values[:, i] < lo[i] - 1e-12) | (values[:, i] > hi[i] + 1e-12))
            if bad.size:
                k = bad[0]
                out.append(f"trajectory: joint {joint(i)}'s reference {what} "
                           f"{np.rad2deg(values[k, i]):.6g} {unit} at t = {times[k]:.6g} s "
                           f"leaves its limits [{np.rad2deg(lo[i]):.6g}, "
                           f"{np.rad2deg(hi[i]):.6g}] {unit} ({limits.source(field, i)}); "
                           "allowed: a reference within them")
    return out
