"""Any URDF arm through Pinocchio: parameters as data, a regressor with friction, ABA.

Standard parameter vector of an n-joint arm (s = 12 n)::

    pi = [body 1's 10 dynamic parameters, ..., body n's, v_1..v_n, k_1..k_n]

with Pinocchio's order per body, ``m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz,
I_zz`` (the inertia about the body frame's origin, in that frame), viscous ``v_i``
[N m s/rad] and Coulomb ``k_i`` [N m] friction (Pinocchio has none in its regressor).
The regressor is::

    Y(q, qd, qdd) = [computeJointTorqueRegressor(q, qd, qdd) | diag(qd) | diag(f(qd))]

so that ``Y pi = rnea(q, qd, qdd) + v * qd + k * f(qd)``, ``f`` the Coulomb shape of
:func:`adaptarm.robots.planar.coulomb`. Parameter names are ``m3``, ``mx3``, ...,
``Izz3`` (body of joint 3), ``v3``, ``k3``; and two ways to describe a payload, both
0 by default and both adding onto the last body's block: ``payload_m``, ...,
``payload_Izz``, a rigid body fixed to the last link (10 parameters, everything about it
unknown), and ``tool_mass``, a point mass at the model's tool point (one parameter,
its position known: the paper arm's ``m_payload``). Naming only ``payload_m`` and the
first moments unknown leaves the payload's parallel-axis inertia out of the model: the
estimate is then not a rigid body and M_hat can lose conditioning (docs/results.md).

Shipped models (:data:`SHIPPED`): ``ur5`` and ``panda`` from the ``example-robot-data``
package (its URDFs ship inside the wheel), and ``paper-3r-urdf``, the paper's arm
written as a URDF (equal to :func:`adaptarm.robots.paper.paper_arm`, tested).
"""

from __future__ import annotations

import functools
import importlib.metadata
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from adaptarm.robots.model import Parameter, ParameterTable
from adaptarm.robots.paper import PAPER_GOAL_DEG, PAPER_START_DEG

#: Pinocchio's dynamic parameters of one body, in order, and their units.
BODY = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
UNITS = ("kg", "kg m", "kg m", "kg m") + ("kg m^2",) * 6


@dataclass(frozen=True)
class ShippedUrdf:
    """A URDF model that comes inside an installed package."""

    package: str
    file: str
    locked: tuple[str, ...]
    tool_frame: str
    source: str
    start_deg: tuple[float, ...] = ()
    goal_deg: tuple[float, ...] = ()


SHIPPED = {
    "ur5": ShippedUrdf(
        "example-robot-data", "robots/ur_description/urdf/ur5_robot.urdf", (), "tool0",
        "Universal Robots UR5, ur5_robot.urdf of example-robot-data"),
    "panda": ShippedUrdf(
        "example-robot-data", "robots/panda_description/urdf/panda.urdf",
        ("panda_finger_joint1", "panda_finger_joint2"), "panda_hand_tcp",
        "Franka Emika Panda, panda.urdf of example-robot-data; the two finger joints "
        "locked at 0 (the hand's mass joins link 7): 7 joints"),
    "paper-3r-urdf": ShippedUrdf(
        "adaptarm", "robots/urdfs/paper_3r.urdf", (), "tool",
        "De la Sen & Almansa (2002), values (18), written as a URDF",
        start_deg=PAPER_START_DEG, goal_deg=PAPER_GOAL_DEG),
}


@functools.lru_cache(maxsize=8)
def shipped_path(name: str) -> str:
    """Path of a shipped model's URDF file.

    Raises
    ------
    ValueError
        For a name not in :data:`SHIPPED`, or a package that is not installed.
    """
    if name not in SHIPPED:
        raise ValueError(f"robot.model: {name!r} is not a shipped URDF; allowed: "
                         f"{sorted(SHIPPED)}")
    item = SHIPPED[name]
    if item.package == "adaptarm":
        return str(Path(__file__).resolve().parent.parent / item.file)
    try:
        files = importlib.metadata.files(item.package) or []
    except importlib.metadata.PackageNotFoundError:
        raise ValueError(f"robot.model: {name!r} needs the package {item.package!r} "
                         "(pip install example-robot-data)") from None
    for f in files:
        if str(f).endswith(item.file):
            return str(f.locate())
    raise ValueError(f"robot.model: {item.file} not found in {item.package!r}")


@functools.lru_cache(maxsize=16)
def _load(path: str, locked: tuple[str, ...]):
    import pinocchio as pin

    if not Path(path).is_file():
        raise ValueError(f"robot.urdf: no file at {str(Path(path).resolve())!r} (a relative "
                         "path in a config file is read from that file's folder)")
    from adaptarm.robots.urdf_check import mass_problem, read_urdf

    links = read_urdf(path, locked)
    try:
        model = pin.buildModelFromUrdf(path)
    except (RuntimeError, ValueError) as exc:
        raise ValueError(f"robot.urdf: Pinocchio cannot read {path!r}: {exc}") from None
    if locked:
        missing = [j for j in locked if not model.existJointName(j)]
        if missing:
            raise ValueError(f"robot.locked_joints: {missing} not joints of {path!r}; "
                             f"allowed: {list(model.names)[1:]}")
        ids = [model.getJointId(j) for j in locked]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    from adaptarm.robots.tree import joint_problem

    for i in range(1, model.njoints):
        problem = joint_problem(model, i)
        if problem:
            raise ValueError(f"robot.urdf: {path!r}: {problem}")
    if model.nv == 0:
        raise ValueError(f"robot.urdf: {path!r} has no moving joint")
    problem = mass_problem(model, links, path)
    if problem:
        raise ValueError(problem)
    return model


def _body_columns(n: int, body: int) -> list[tuple[float, ...]]:
    cols = []
    for j in range(10):
        col = np.zeros(12 * n)
        col[10 * body + j] = 1.0
        cols.append(tuple(col))
    return cols


@dataclass(frozen=True, kw_only=True)
class UrdfArm(ParameterTable):
    """A serial arm read from a URDF file by Pinocchio (gravity along the world's ``-z``).

    Attributes
    ----------
    path : str
        The URDF file.
    locked : tuple of str
        Joints locked at their neutral position (removed from the model).
    tool_frame : str or None
        Frame of the tool point (``tool_mass``); None: the last link's origin.
    joint_names, link_names : tuple of str
        The n joints and their child links, base first.
    """

    path: str
    locked: tuple[str, ...] = ()
    tool_frame: str | None = None
    joint_names: tuple[str, ...] = ()
    link_names: tuple[str, ...] = ()

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return len(self.joint_names)

    @property
    def friction_offsets(self) -> tuple[int, int]:
        """Indices of v_1 and k_1 in the standard vector (each followed by the others)."""
        return 10 * self.n_joints, 11 * self.n_joints

    def _nonnegative(self) -> list[tuple[str, int]]:
        n = self.n_joints
        out = []
        for b, link in enumerate(self.link_names):
            out += [(f"mass of {link} (payload included)", 10 * b)] + [
                (f"{f} of {link} (payload included)", 10 * b + j)
                for j, f in ((4, "Ixx"), (6, "Iyy"), (9, "Izz"))]
        return out + [(f"viscous friction of joint {j}", 10 * n + i)
                      for i, j in enumerate(self.joint_names)] + [
            (f"Coulomb friction of joint {j}", 11 * n + i) for i, j in enumerate(self.joint_names)]

    def physical_problems(self) -> list[str]:
        """:meth:`ParameterTable.physical_problems`, and indefinite link inertias.

        Each link's inertia about its centre of mass (payload included) must be positive
        semi-definite, as Pinocchio requires of a rigid body.
        """
        out = super().physical_problems()
        pi = self.standard()
        for b, link in enumerate(self.link_names):
            m, _, i_com = body_from_parameters(pi[10 * b:10 * b + 10])
            eig = np.linalg.eigvalsh(i_com)
            if eig[0] < -1e-9 * max(1.0, abs(eig[-1])):
                out.append(f"inertia of link {link!r} about its centre of mass (payload "
                           f"included, mass {m:.6g} kg) not positive semi-definite: "
                           f"eigenvalues {', '.join(f'{e:.3g}' for e in eig)} kg m^2")
        return out

    def pin_model(self):
        """A fresh copy of the Pinocchio model (inertias as in the file)."""
        import pinocchio as pin

        return pin.Model(_load(self.path, self.locked))


def tool_point(model, frame: str | None) -> np.ndarray:
    """Position [m] of ``frame`` in the last joint's frame (its origin when None).

    Raises
    ------
    ValueError
        If the frame does not exist or is not fixed to the last link.
    """
    if frame is None:
        return np.zeros(3)
    if not model.existFrame(frame):
        raise ValueError(f"robot.tool_frame: {frame!r} is not a frame of the model; allowed: "
                         f"{[f.name for f in model.frames]}")
    f = model.frames[model.getFrameId(frame)]
    if f.parentJoint != model.njoints - 1:
        raise ValueError(f"robot.tool_frame: {frame!r} is not fixed to the last link "
                         f"{model.names[model.njoints - 1]!r}")
    return np.array(f.placement.translation, float)


def urdf_arm(path: str, *, locked=(), tool_frame: str | None = None, name: str | None = None,
             source: str = "") -> UrdfArm:
    """Read a URDF arm.

    Parameters
    ----------
    path : str
        URDF file.
    locked : sequence of str
        Joints to lock at their neutral position (grippers, say).
    tool_frame : str, optional
        Frame of the tool point, fixed to the last link (``tool_mass`` sits there);
        default: the last link's origin.
    name : str, optional
        Model name (default: the file's stem).
    source : str
        Where the model comes from.

    Returns
    -------
    UrdfArm
        True values from the file's inertias and ``<dynamics damping friction>``; the
        default unknown split is ``tool_mass``.
    """
    import pinocchio as pin

    model = _load(str(path), tuple(locked))
    n = model.nv
    params = []
    frames = {f.parentJoint: f.name for f in reversed(model.frames)
              if f.type == pin.FrameType.BODY}
    links = tuple(frames.get(i, model.names[i]) for i in range(1, n + 1))
    limits = tuple(position_limits(model, i) for i in range(1, n + 1))
    for b in range(n):
        values = model.inertias[b + 1].toDynamicParameters()
        for j, (field, unit, col) in enumerate(zip(BODY, UNITS, _body_columns(n, b),
                                                   strict=True)):
            params.append(Parameter(f"{field}{b + 1}", float(values[j]), unit,
                                    f"{field} of {links[b]} (joint {model.names[b + 1]}), "
                                    "about its frame's origin", col))
    for b in range(n):
        for off, (sym, unit, what, vals) in enumerate((
                ("v", "N m s/rad", "viscous", model.damping),
                ("k", "N m", "Coulomb", model.friction))):
            col = np.zeros(12 * n)
            col[10 * n + off * n + b] = 1.0
            params.append(Parameter(f"{sym}{b + 1}", float(vals[b]), unit,
                                    f"{what} friction of joint {model.names[b + 1]}",
                                    tuple(col)))
    for field, unit, col in zip(BODY, UNITS, _body_columns(n, n - 1), strict=True):
        params.append(Parameter(f"payload_{field}", 0.0, unit,
                                f"payload fixed to {links[-1]}: its {field} in that "
                                "frame (0: none)", col))
    point = tool_point(model, tool_frame)
    col = np.zeros(12 * n)
    col[10 * (n - 1):10 * n] = list(point_mass(1.0, point).values())
    params.append(Parameter("tool_mass", 0.0, "kg", f"point mass at the tool point {tool_frame} "
                            f"{point.tolist()} of {links[-1]} (0: none)", tuple(col)))
    return UrdfArm(name=name or Path(path).stem, parameters=tuple(params),
                   gravity=float(-model.gravity.linear[2]), source=source or str(path),
                   default_unknown=("tool_mass",), path=str(path), locked=tuple(locked),
                   tool_frame=tool_frame, joint_names=tuple(model.names[1:n + 1]),
                   link_names=links, limits=limits)


def position_limits(model, i: int) -> tuple[float, float]:
    """``(lower, upper)`` position limits of joint ``i`` (1-based) of a Pinocchio model.

    Continuous joints, and limits that do not bound an interval (a URDF that gives
    none), are ``(-inf, inf)``.
    """
    joint = model.joints[i]
    if joint.nq != 1:
        return -np.inf, np.inf
    lo = float(model.lowerPositionLimit[joint.idx_q])
    hi = float(model.upperPositionLimit[joint.idx_q])
    return (lo, hi) if lo < hi else (-np.inf, np.inf)


def shipped_arm(name: str, *, tool_frame: str | None = None) -> UrdfArm:
    """A shipped model by name (see :data:`SHIPPED`); ``tool_frame`` overrides its tool."""
    path = shipped_path(name)
    item = SHIPPED[name]
    arm = urdf_arm(path, locked=item.locked, tool_frame=tool_frame or item.tool_frame,
                   name=name, source=item.source)
    return replace(arm, start_deg=item.start_deg, goal_deg=item.goal_deg)


def body_parameters(mass: float, com, inertia_com) -> np.ndarray:
    """The 10 dynamic parameters (inertia about the frame's origin) of a rigid body.

    Parameters
    ----------
    mass : float
        [kg].
    com : array_like, shape (3,)
        Centre of mass in the frame [m].
    inertia_com : array_like, shape (3, 3)
        Inertia about the centre of mass, in the frame's axes [kg m^2].
    """
    c = np.asarray(com, float)
    i_o = np.asarray(inertia_com, float) + mass * (c @ c * np.eye(3) - np.outer(c, c))
    return np.array([mass, *(mass * c), i_o[0, 0], i_o[0, 1], i_o[1, 1], i_o[0, 2],
                     i_o[1, 2], i_o[2, 2]])


def body_from_parameters(values) -> tuple[float, np.ndarray, np.ndarray]:
    """Inverse of :func:`body_parameters`: ``(mass, com (3,), inertia about com (3, 3))``.

    A zero mass gives the centre of mass at the origin.
    """
    m = float(values[0])
    c = np.asarray(values[1:4], float) / m if m != 0.0 else np.zeros(3)
    ixx, ixy, iyy, ixz, iyz, izz = values[4:10]
    i_origin = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], float)
    return m, c, i_origin - m * (c @ c * np.eye(3) - np.outer(c, c))


def point_mass(mass: float, com) -> dict[str, float]:
    """The 10 ``payload_*`` values of a point mass ``mass`` [kg] at ``com`` [m] (last frame).

    Returns
    -------
    dict
        ``{"payload_m": m, "payload_mx": m c_x, ..., "payload_Izz": m (c_x^2 + c_y^2)}``,
        ready for ``robot.true_values`` or an event.
    """
    c = np.asarray(com, float)
    if c.shape != (3,):
        raise ValueError(f"com: shape {c.shape}; allowed: (3,)")
    vals = body_parameters(mass, c, np.zeros((3, 3)))
    return {f"payload_{f}": float(v) for f, v in zip(BODY, vals, strict=True)}
