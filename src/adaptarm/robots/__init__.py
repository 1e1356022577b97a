"""Robot models: geometry and physical parameters as data, dynamics as kernels.

Two families: planar arms (:mod:`adaptarm.robots.planar`, compiled by Numba; the
paper's arm is one) and URDF arms read by Pinocchio (:mod:`adaptarm.robots.urdf`), whose
serial chains compile too (:mod:`adaptarm.robots.tree` and its kernels).
"""

from adaptarm.robots.model import ArmModel, Parameter, ParameterTable, planar_arm
from adaptarm.robots.paper import PAPER_UNKNOWN, paper_arm

__all__ = ["ArmModel", "Parameter", "ParameterTable", "planar_arm", "paper_arm",
           "PAPER_UNKNOWN", "get_model", "robot_model", "MODELS", "is_urdf"]

#: Names ``robot.model`` takes.
MODELS = ("paper-3r", "planar", "ur5", "panda", "paper-3r-urdf", "urdf")


def is_urdf(name: str) -> bool:
    """Whether a model name is of the URDF (Pinocchio) family."""
    return name in MODELS[2:]


def get_model(name: str, links=None, *, urdf: str | None = None, locked=(),
              tool_frame: str | None = None, tip: str | None = None, base: str | None = None,
              locked_pose=None):
    """Model by config name.

    Parameters
    ----------
    name : str
        One of :data:`MODELS`: ``"paper-3r"``, ``"planar"`` (then ``links``), a shipped
        URDF (``"ur5"``, ``"panda"``, ``"paper-3r-urdf"``), or ``"urdf"`` (then ``urdf``).
    links : sequence of LinkSettings, optional
        A planar model's links (an unset ``com`` or ``inertia``: a uniform rod's,
        :mod:`adaptarm.robots.defaults`).
    urdf : str, optional
        URDF file of model ``"urdf"``.
    locked : sequence of str
        Joints of a URDF model to lock (at 0 or ``locked_pose``).
    tool_frame : str, optional
        A URDF model's tool point frame (where ``tool_mass`` sits).
    tip, base : str, optional
        A URDF model's arm: the chain from ``base`` (default: the root) to ``tip``; the
        other joints locked (:mod:`adaptarm.robots.urdf_select`).
    locked_pose : dict, optional
        Positions of locked joints [deg, or m for a prismatic joint].

    Raises
    ------
    ValueError
        For an unknown name, or a missing ``links`` / ``urdf``.
    """
    if name == "paper-3r":
        return paper_arm()
    if name == "planar":
        if not links:
            raise ValueError("robot.links: a 'planar' model needs at least one link")
        from adaptarm.robots.defaults import link_com, link_inertia

        _finite_links(links)
        return planar_arm(
            lengths=[lk.length for lk in links], masses=[lk.mass for lk in links],
            coms=[link_com(lk) for lk in links], inertias=[link_inertia(lk) for lk in links],
            viscous=[lk.viscous for lk in links], coulomb=[lk.coulomb for lk in links])
    chosen = dict(locked=tuple(locked), tool_frame=tool_frame, tip=tip, base=base,
                  locked_pose=dict(locked_pose or {}))
    if name == "urdf":
        if not urdf:
            raise ValueError("robot.urdf: model 'urdf' needs the path of a URDF file")
        from adaptarm.robots.urdf import urdf_arm

        return urdf_arm(urdf, **chosen)
    if is_urdf(name):
        from adaptarm.robots.urdf import shipped_arm

        return shipped_arm(name, **chosen)
    raise ValueError(f"robot.model: {name!r} is not a model; allowed: {list(MODELS)}")


def _finite_links(links) -> None:
    """Refuse links whose inertias about the base would overflow (not finite numbers).

    Raises
    ------
    ValueError
        With one line per such link in ``args[0]``.
    """
    import math

    from adaptarm.robots.defaults import link_com, link_inertia

    bad, reach = [], 0.0
    for k, lk in enumerate(links):
        far = reach + lk.length + abs(link_com(lk))  # the farthest its mass gets from the base
        reach += lk.length
        if not math.isfinite(lk.mass * far * far + link_inertia(lk) + reach * reach):
            bad.append(f"robot.links.{k}: length {lk.length:g}, mass {lk.mass:g}, com "
                       f"{link_com(lk):g}, inertia {link_inertia(lk):g}: the arm's inertia "
                       "about the base is not a finite number; allowed: values whose "
                       "products mass * distance^2 stay finite (below 1.8e308)")
    if bad:
        raise ValueError(bad)


def robot_model(robot):
    """The model of a config's ``robot`` section (true values not yet applied)."""
    return get_model(robot.model, robot.links, urdf=robot.urdf, locked=robot.locked_joints,
                     tool_frame=robot.tool_frame, tip=robot.tip, base=robot.base,
                     locked_pose=robot.locked_pose)
