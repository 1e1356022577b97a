"""The arm as a stick drawing: its joints' positions in the plane of the page.

A planar arm (the paper's, ``planar``) is drawn in its own plane
(:func:`adaptarm.animate.joint_positions`). A URDF arm is drawn from Pinocchio's
forward kinematics (each joint's origin, then the tool frame), projected on the
page by an oblique view (:attr:`ArmDrawing.view`, azimuth round the z axis and
elevation above the horizontal plane; :data:`VIEW` at first; z, up, stays up), which
the page's sliders turn.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

__all__ = ["ArmDrawing", "VIEW"]

#: Azimuth and elevation of the view of a URDF arm [deg].
VIEW = (45.0, 25.0)


def _projection(azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """The (2, 3) matrix of the oblique view: page axes (right, up) from x, y, z."""
    az, el = np.deg2rad(azimuth_deg), np.deg2rad(elevation_deg)
    right = np.array([-np.sin(az), np.cos(az), 0.0])
    up = np.array([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return np.stack([right, up])


class ArmDrawing:
    """Joint positions of one robot's arm on the page, for angles ``q``.

    Parameters
    ----------
    arm : ParameterTable
        The built robot's model (:attr:`adaptarm.build.RobotBuild.arm`).
    """

    def __init__(self, arm):
        from adaptarm.build import is_urdf_arm

        self.arm = arm
        self.urdf = is_urdf_arm(arm)
        self.view = VIEW  #: (azimuth, elevation) [deg] of a URDF arm's view

    @property
    def caption(self) -> str:
        """What the drawing shows, for the page."""
        if self.urdf:
            return (f"joint origins and tool frame from Pinocchio's forward kinematics, seen "
                    f"from azimuth {self.view[0]:g} deg, elevation {self.view[1]:g} deg [m]")
        return "the arm in its plane [m]"

    @cached_property
    def _pin(self):
        from adaptarm.robots.urdf import frame_id

        model = self.arm.pin_model()
        tool = frame_id(model, self.arm.tool_frame) if self.arm.tool_frame else None
        return model, model.createData(), tool

    def points(self, q) -> np.ndarray:
        """Page coordinates of the base, each joint and the tip: (n + 2, 2) or (n + 1, 2)."""
        q = np.asarray(q, float)
        if not self.urdf:
            from adaptarm.animate import joint_positions

            return joint_positions(self.arm.lengths, q[None, :])[0]
        import pinocchio as pin

        from adaptarm.robots.tree import pin_configuration

        model, data, tool = self._pin
        pin.forwardKinematics(model, data, pin_configuration(model, q))
        xyz = [np.zeros(3)] + [np.array(data.oMi[i].translation) for i in
                               range(1, model.njoints)]
        if tool is not None:
            pin.updateFramePlacements(model, data)
            xyz.append(np.array(data.oMf[tool].translation))
        return np.array(xyz) @ _projection(*self.view).T

    def extent(self, qs) -> tuple[tuple[float, float], tuple[float, float]]:
        """Square x and y ranges that hold the arm at every angle row of ``qs``."""
        if not self.urdf:
            reach = 1.05 * float(np.sum(self.arm.lengths))
            return (-reach, reach), (-reach, reach)
        pts = np.concatenate([self.points(q) for q in qs])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        mid, half = (lo + hi) / 2, 0.55 * float(np.max(hi - lo)) + 0.05
        return (mid[0] - half, mid[0] + half), (mid[1] - half, mid[1] + half)
