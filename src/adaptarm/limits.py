"""An arm's joint limits, from its description and the config (``robot.limits``).

Position limits come from a URDF's ``<limit lower upper>``, rate limits from its
``velocity``; a URDF gives no acceleration limit. ``robot.limits`` gives any of the
three for every joint (a scalar) or per joint, and replaces the description's. The
reference is checked against them before any work
(:func:`adaptarm.references.limit_problems`); the excitation design keeps within them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adaptarm.values import diagonal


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
