"""A URDF serial chain as arrays: what the compiled rigid-body kernels need.

Pinocchio reads the URDF (fixed joints merged into their parent body, locked joints
fixed: :mod:`adaptarm.robots.urdf_select`); :func:`chain_arrays` takes from its model, for
each of the n joints (base first):

- the joint placement: rotation (3, 3) and translation (3,) of joint i's frame at
  ``q_i = 0`` in joint i-1's frame (the world's for joint 1);
- the joint's axis (3,), a unit vector in its own frame, and whether it is prismatic
  (a translation along the axis) or revolute (a rotation about it; continuous joints
  are revolute joints with no limit: Pinocchio stores them as (cos, sin), nq = 2, the
  loop's state is the angle, :func:`pin_configuration` converts);
- the gravity vector (3,) [m/s^2] of the model.

The inertias are not taken: the kernels get them from a standard parameter vector
(``pi``, :mod:`adaptarm.robots.urdf`'s layout), which events change.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Pinocchio joint models the kernels compile, by kind.
REVOLUTE = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned")
CONTINUOUS = ("JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
              "JointModelRevoluteUnboundedUnaligned")
PRISMATIC = ("JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned")


class ChainArrays(NamedTuple):
    """A serial chain's kinematics (shapes: n joints).

    Attributes
    ----------
    rotation : ndarray, shape (n, 3, 3)
        Joint placements' rotations (joint i's axes in joint i-1's frame, at q_i = 0).
    translation : ndarray, shape (n, 3)
        Joint placements' translations [m] (joint i's origin in joint i-1's frame).
    axis : ndarray, shape (n, 3)
        Unit joint axes, each in its joint's frame.
    prismatic : ndarray of int64, shape (n,)
        1 for a prismatic joint, 0 for a revolute one.
    gravity : ndarray, shape (3,)
        Gravity in the world frame [m/s^2].
    """

    rotation: np.ndarray
    translation: np.ndarray
    axis: np.ndarray
    prismatic: np.ndarray
    gravity: np.ndarray


def joint_problem(model, i: int) -> str | None:
    """Why joint ``i`` (1-based) of a Pinocchio model cannot be compiled, or None."""
    kind = model.joints[i].shortname()
    if kind not in REVOLUTE + CONTINUOUS + PRISMATIC:
        return (f"joint {model.names[i]!r} is a {kind} (allowed: revolute, continuous, "
                "prismatic; lock it with robot.locked_joints)")
    if model.parents[i] != i - 1:
        return (f"joint {model.names[i]!r} hangs from {model.names[model.parents[i]]!r}, "
                f"not from the previous joint {model.names[i - 1]!r}: the model is a "
                "branched tree, not a serial chain (choose the arm with robot.tip, or lock "
                "the branch's joints)")
    return None


def chain_arrays(model) -> ChainArrays:
    """The chain of a Pinocchio model (see the module docstring).

    Raises
    ------
    ValueError
        Naming the first joint that is not revolute, continuous or prismatic, or that
        does not hang from the previous joint.
    """
    import pinocchio as pin

    n = model.njoints - 1
    for i in range(1, n + 1):
        problem = joint_problem(model, i)
        if problem:
            raise ValueError(f"robot.urdf: {problem}")
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    rot, trans = np.zeros((n, 3, 3)), np.zeros((n, 3))
    axis, prismatic = np.zeros((n, 3)), np.zeros(n, np.int64)
    for b in range(n):
        placement = model.jointPlacements[b + 1]
        rot[b], trans[b] = placement.rotation, placement.translation
        s = np.array(data.joints[b + 1].S, float).reshape(6)  # (linear, angular)
        prismatic[b] = model.joints[b + 1].shortname() in PRISMATIC
        a = s[:3] if prismatic[b] else s[3:]
        axis[b] = a / np.linalg.norm(a)
    return ChainArrays(rot, trans, axis, prismatic, np.array(model.gravity.linear, float))


def pin_configuration(model, q) -> np.ndarray:
    """Pinocchio's configuration (nq,) of joint positions ``q`` (n,).

    Angles of continuous joints become (cos, sin).
    """
    if model.nq == model.nv:
        return np.asarray(q, float)
    out = np.zeros(model.nq)
    for i in range(1, model.njoints):
        j, k = model.joints[i].idx_q, model.joints[i].idx_v
        if model.joints[i].nq == 2:
            out[j], out[j + 1] = np.cos(q[k]), np.sin(q[k])
        else:
            out[j] = q[k]
    return out
