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

What of a file moves (the chain to ``robot.tip``, the joints locked and their pose,
mimic joints, negligible bodies) is :mod:`adaptarm.robots.urdf_select`'s: Pinocchio
reads the URDF text it writes. Shipped models (:data:`SHIPPED`, :mod:`adaptarm.robots.shipped`):
``ur5`` and ``panda`` from the ``example-robot-data`` package, and ``paper-3r-urdf``,
the paper's arm written as a URDF.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from adaptarm.robots.filecache import by_file
from adaptarm.robots.model import Parameter, ParameterTable
from adaptarm.robots.shipped import SHIPPED, ShippedUrdf, shipped_path
from adaptarm.robots.urdf_select import Selection

__all__ = ["SHIPPED", "ShippedUrdf", "shipped_arm", "shipped_path", "Selection", "UrdfArm",
           "urdf_arm", "load_model", "tool_point", "frame_id", "position_limits",
           "velocity_limit", "body_parameters", "body_from_parameters", "point_mass"]

#: Pinocchio's dynamic parameters of one body, in order, and their units.
BODY = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
UNITS = ("kg", "kg m", "kg m", "kg m") + ("kg m^2",) * 6


@by_file(maxsize=16)
def load_model(path: str, selection):
    """Pinocchio's model of a URDF arm (the file with ``selection`` applied), checked.

    ``selection``: a :class:`~adaptarm.robots.urdf_select.Selection`, or the names of
    joints to lock. Cached: copy the model before changing it (:meth:`UrdfArm.pin_model`).

    Raises
    ------
    ValueError
        One line naming the field and the element (:mod:`adaptarm.robots.urdf_select`,
        :func:`adaptarm.robots.tree.joint_problem`,
        :func:`adaptarm.robots.urdf_check.mass_problem`).
    """
    import pinocchio as pin

    from adaptarm.robots.tree import joint_problem
    from adaptarm.robots.urdf_check import mass_problem
    from adaptarm.robots.urdf_select import Selection, prepare

    if not Path(path).is_file():
        raise ValueError(f"robot.urdf: no file at {str(Path(path).resolve())!r} (a relative "
                         "path in a config file is read from that file's folder)")
    prepared = prepare(path, Selection.of(selection))
    try:
        model = pin.buildModelFromXML(prepared.text)
    except (RuntimeError, ValueError) as exc:
        raise ValueError(f"robot.urdf: Pinocchio cannot read {path!r}: "
                         f"{' '.join(str(exc).split())}") from None
    for i in range(1, model.njoints):
        problem = joint_problem(model, i)
        if problem:
            raise ValueError(f"robot.urdf: {path!r}: {problem}")
    if model.nv == 0:
        raise ValueError(f"robot.urdf: {path!r} has no moving joint; allowed: a revolute, "
                         "continuous or prismatic joint that is not locked")
    problem = mass_problem(model, prepared.links, path)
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
    selection : Selection
        What of the file moves: tip, base, locked joints and their pose
        (:mod:`adaptarm.robots.urdf_select`).
    tool_frame : str or None
        Frame of the tool point (``tool_mass``); None: the last link's origin.
    joint_names, link_names : tuple of str
        The n joints and their child links, base first.
    warnings : tuple of str
        What reading the file changed, one line each (a mimic locked with its master,
        a negligible body's inertia zeroed).
    """

    path: str
    selection: Selection = Selection()
    tool_frame: str | None = None
    joint_names: tuple[str, ...] = ()
    link_names: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()

    @property
    def locked(self) -> tuple[str, ...]:
        """The joints locked by name (``robot.locked_joints`` and a shipped model's)."""
        return self.selection.locked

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

        return pin.Model(load_model(self.path, self.selection))


#: Frame types a name is looked up as, in order: a link first (a joint and a link may
#: share a name, and then Pinocchio has two frames of that name).
FRAME_ORDER = ("BODY", "FIXED_JOINT", "JOINT", "OP_FRAME", "SENSOR")


def frame_id(model, name: str) -> int | None:
    """The id of the frame ``name`` (a link's, else a joint's, ...), or None."""
    import pinocchio as pin

    for kind in FRAME_ORDER:
        ftype = getattr(pin.FrameType, kind)
        if model.existFrame(name, ftype):
            return int(model.getFrameId(name, ftype))
    return None


def tool_point(model, frame: str | None) -> np.ndarray:
    """Position [m] of ``frame`` in the last joint's frame (its origin when None).

    Raises
    ------
    ValueError
        If the frame does not exist or is not fixed to the last link.
    """
    from adaptarm.robots.urdf_tree import near

    if frame is None:
        return np.zeros(3)
    fid = frame_id(model, frame)
    if fid is None:
        names = list(dict.fromkeys(f.name for f in model.frames))
        raise ValueError(f"robot.tool_frame: {frame!r} is not a frame of the model; allowed: "
                         f"{near(frame, names, 'its frames')}")
    f = model.frames[fid]
    if f.parentJoint != model.njoints - 1:
        raise ValueError(f"robot.tool_frame: {frame!r} is not fixed to the last link "
                         f"{model.names[model.njoints - 1]!r}")
    return np.array(f.placement.translation, float)


def urdf_arm(path: str, *, locked=(), tool_frame: str | None = None, name: str | None = None,
             source: str = "", tip: str | None = None, base: str | None = None,
             locked_pose=None, selection: Selection | None = None) -> UrdfArm:
    """Read a URDF arm.

    Parameters
    ----------
    path : str
        URDF file.
    locked : sequence of str
        Joints to lock (grippers, say), at 0 or ``locked_pose``.
    tool_frame : str, optional
        Frame of the tool point, fixed to the last link (``tool_mass`` sits there);
        default: the tip, else the last link's origin.
    name : str, optional
        Model name (default: the file's stem).
    source : str
        Where the model comes from.
    tip, base : str, optional
        The arm's last link and the link its chain starts from (default: the root);
        every joint off that chain is locked (:mod:`adaptarm.robots.urdf_select`).
    locked_pose : dict, optional
        Positions of locked joints by name [deg, or m for a prismatic joint].
    selection : Selection, optional
        Instead of ``locked``, ``tip``, ``base`` and ``locked_pose``.

    Returns
    -------
    UrdfArm
        True values from the file's inertias and ``<dynamics damping friction>``; the
        default unknown split is ``tool_mass``.
    """
    import pinocchio as pin

    from adaptarm.robots.urdf_select import prepare

    if selection is None:
        selection = Selection(tip, base, tuple(locked),
                              tuple(sorted((locked_pose or {}).items())))
    model = load_model(str(path), selection)
    tool_frame = tool_frame if tool_frame is not None else selection.tip
    n = model.nv
    frames = {f.parentJoint: f.name for f in reversed(model.frames)
              if f.type == pin.FrameType.BODY}
    links = tuple(frames.get(i, model.names[i]) for i in range(1, n + 1))
    params = _parameters(model, links, tool_frame)
    return UrdfArm(name=name or Path(path).stem, parameters=tuple(params),
                   gravity=float(-model.gravity.linear[2]), source=source or str(path),
                   default_unknown=("tool_mass",), path=str(path), selection=selection,
                   tool_frame=tool_frame, joint_names=tuple(model.names[1:n + 1]),
                   link_names=links, warnings=prepare(str(path), selection).warnings,
                   limits=tuple(position_limits(model, i) for i in range(1, n + 1)),
                   velocity_limits=tuple(velocity_limit(model, i) for i in range(1, n + 1)))


def _parameters(model, links, tool_frame) -> list[Parameter]:
    """The named parameters of a Pinocchio model (see the module docstring)."""
    n = model.nv
    params = []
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
    return params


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


def velocity_limit(model, i: int) -> float:
    """The rate limit of joint ``i`` (1-based) [rad/s, m/s]: the URDF's ``velocity``.

    A limit that is not positive and finite (none given) is inf.
    """
    joint = model.joints[i]
    v = float(model.velocityLimit[joint.idx_v]) if joint.nv == 1 else np.inf
    return v if 0 < v < np.inf else np.inf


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


def shipped_arm(name: str, *, tool_frame: str | None = None, tip: str | None = None,
                base: str | None = None, locked=(), locked_pose=None) -> UrdfArm:
    """A shipped model by name (see :data:`SHIPPED`).

    ``tool_frame`` overrides its tool (default: the tip when one is given, else the
    model's); ``tip``, ``base``, ``locked`` (joints locked besides the model's own) and
    ``locked_pose`` are :func:`urdf_arm`'s.
    """
    path = shipped_path(name)
    item = SHIPPED[name]
    tool = tool_frame or (tip if tip is not None else item.tool_frame)
    arm = urdf_arm(path, locked=tuple(dict.fromkeys(item.locked + tuple(locked))),
                   tool_frame=tool, name=name, source=item.source, tip=tip, base=base,
                   locked_pose=locked_pose)
    return replace(arm, start_deg=item.start_deg, goal_deg=item.goal_deg)
