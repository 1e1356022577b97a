"""Which joints of a URDF move: the arm chosen by its tip, the rest locked, as one URDF text.

A robot description is often more than the arm: a humanoid, a mobile base with a
head, a gripper with mimic fingers. :func:`prepare` makes a file (as it is) and a
:class:`Selection` into the URDF text that Pinocchio and MuJoCo both read, so the two
plants have the same arm:

- **The arm** is the serial chain of revolute, continuous and prismatic joints from the
  root link (or ``robot.base``) down to the tip link (``robot.tip``: a link, or a joint
  whose child link is meant), less the joints in ``robot.locked_joints``. Without a tip
  every joint not locked moves (and they must form one serial chain).
- **Every other movable joint is locked**: written as a fixed joint at its position in
  ``robot.locked_pose`` ([deg], [m] for a prismatic joint, within its limits) or at 0,
  its origin turned (or moved) by that position, so that MuJoCo's fixed joint, which
  sits at its zero, is the same rigid body as Pinocchio's. A floating or planar joint
  off the chain is welded where the URDF puts its child (a mobile base stands still);
  on the chain it is refused.
- **Mimic joints** (``<mimic joint multiplier offset>``) follow their master: a mimic
  of a locked joint is locked too, at ``multiplier q + offset`` (said in a warning when
  the mimic would otherwise move); a mimic of a joint that moves is refused, naming
  both (the chain's joints are independent: the kernels cannot couple two).
- **Bodies that cannot matter are not judged**: a link welded to the fixed base (every
  joint between it and the root fixed or locked) has its ``<inertial>`` dropped. A
  link that moves with the arm must have a mass >= 0 and a positive semi-definite
  inertia, except a negligible one (mass at most
  :data:`~adaptarm.robots.urdf_check.NEGLIGIBLE_MASS` = 1e-5 kg): its indefinite
  inertia is zeroed (a point mass) with a warning naming it.

Visual and collision geometry, sensors and everything else but links and joints is left
out (the dynamics need none of it; mesh paths such as ``package://`` need not resolve).
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from adaptarm.robots.filecache import by_file
from adaptarm.robots.urdf_check import (
    FLOATING,
    NEGLIGIBLE_MASS,
    UrdfLinks,
    indefinite,
    inertial_problem,
    massless_reason,
    read_inertial,
    triangle_note,
)
from adaptarm.robots.urdf_tree import MOVABLE, find_link, near, numbers, path_joints, read_tree

#: The parts of a joint Pinocchio and MuJoCo read (the rest, ``<mimic>`` included, is left).
_JOINT_PARTS = ("origin", "parent", "child", "axis", "limit", "dynamics")


@dataclass(frozen=True)
class Selection:
    """What of a URDF moves (see the module docstring).

    Attributes
    ----------
    tip, base : str or None
        ``robot.tip`` and ``robot.base`` (link or joint names).
    locked : tuple of str
        ``robot.locked_joints`` (and a shipped model's).
    pose : tuple of (str, float)
        ``robot.locked_pose``, sorted by name [deg, or m for a prismatic joint].
    """

    tip: str | None = None
    base: str | None = None
    locked: tuple[str, ...] = ()
    pose: tuple[tuple[str, float], ...] = ()

    @classmethod
    def of(cls, value) -> Selection:
        """``value`` if a Selection, else the selection locking the joints it names."""
        return value if isinstance(value, Selection) else cls(locked=tuple(value))


class Prepared(NamedTuple):
    """A URDF made ready for Pinocchio and MuJoCo.

    Attributes
    ----------
    text : str
        The URDF they read.
    chain : tuple of str
        The joints that move, base first.
    locked : tuple of (str, float)
        Every other revolute, continuous or prismatic joint and its position [rad or m].
    warnings : tuple of str
        What was changed and why, one line each.
    links : UrdfLinks
        For :func:`adaptarm.robots.urdf_check.mass_problem`.
    tip : str or None
        The tip link.
    """

    text: str
    chain: tuple
    locked: tuple
    warnings: tuple
    links: UrdfLinks
    tip: str | None


@by_file(maxsize=32)
def prepare(path: str, selection: Selection) -> Prepared:
    """The URDF at ``path`` with ``selection`` applied (see the module docstring).

    Raises
    ------
    ValueError
        One line naming the field (``robot.urdf: '<path>': <element>: ...``,
        ``robot.tip: ...``, ``robot.locked_pose: ...``) and what is allowed.
    """
    tree = read_tree(path)
    candidates, tip, base = _candidates(tree, selection)
    free = _free(tree, selection, candidates, tip)
    followers = _follow_masters(tree, free)
    if tip is not None and not free:
        raise ValueError(f"robot.tip: no joint moves between {base!r} and the tip {tip!r} "
                         "(fixed or locked joints only); allowed: a link below a revolute, "
                         "continuous or prismatic joint that is not locked")
    for j in free:
        if j.name in tree.broken:
            raise tree.refuse(f"{tree.broken[j.name]}, and it moves on the arm; allowed: a "
                              "<mimic> of a joint of the file, or no <mimic>")
    poses = _poses(tree, selection, {j.name for j in free})
    notes = [f"robot.locked_joints: joint {j!r} mimics {tree.joints[j].mimic.joint!r}, which "
             f"is locked: locked with it, at {_shown(tree.joints[j], poses[j])}"
             for j in followers]
    notes += [f"robot.urdf: {path!r}: {why}: locked at {_shown(tree.joints[j], poses[j])} as "
              "an ordinary joint" for j, why in tree.broken.items() if j in poses]
    moves = _moving_links(tree, {j.name for j in free})
    text, links = _text(tree, {j.name for j in free}, poses, moves, notes)
    return Prepared(text, tuple(j.name for j in free),
                    tuple((k, v) for k, v in poses.items() if tree.joints[k].kind in MOVABLE),
                    tuple(notes), links, tip)


def _candidates(tree, sel: Selection):
    """The movable joints that may move (the chain to the tip, or all), tip and base."""
    kinds = MOVABLE + FLOATING
    if sel.tip is None:
        if sel.base is not None:
            raise ValueError(f"robot.base: {sel.base!r} set without robot.tip; allowed: "
                             "with robot.tip (the arm is the chain from base to tip)")
        return [j for j in tree.joints.values() if j.kind in kinds], None, tree.root
    tip = find_link(tree, "robot.tip", sel.tip)
    base = find_link(tree, "robot.base", sel.base) if sel.base is not None else tree.root
    return [j for j in path_joints(tree, base, tip) if j.kind in kinds], tip, base


def _free(tree, sel: Selection, candidates, tip) -> list:
    movable = [j.name for j in tree.joints.values() if j.kind in MOVABLE + FLOATING]
    bad = [j for j in sel.locked if j not in movable]
    if bad:
        raise ValueError(f"robot.locked_joints: {bad} not movable joints of {tree.path!r}; "
                         f"allowed: {near(bad[0], movable, 'its movable joints')}")
    free = [j for j in candidates if j.name not in sel.locked]
    for j in free:
        if j.kind in FLOATING and tip is None:
            raise tree.refuse(
                f"joint {j.name!r} is {j.kind} (a floating base); allowed: a fixed-base arm "
                "of revolute, continuous, prismatic and fixed joints (choose the arm with "
                "robot.tip: a floating joint off its chain is welded; or lock it: "
                "robot.locked_joints)")
        if j.kind in FLOATING:
            raise tree.refuse(
                f"joint {j.name!r} is {j.kind} (a floating base) on the chain to the tip "
                f"{tip!r}; allowed: revolute, continuous, prismatic and fixed joints on the "
                f"chain (start it below: robot.base = {j.child!r})")
    return free


def _follow_masters(tree, free: list) -> list[str]:
    """Lock (remove from ``free``) each mimic of a locked joint; refuse a moving master.

    Returns the mimics so locked, which would have moved (in file order).
    """
    names = {j.name for j in free}
    mimics = {}
    for j in free:
        if j.mimic:
            mimics.setdefault(j.mimic.joint, []).append(j.name)
    todo = [j.name for j in free if j.mimic and j.mimic.joint not in names]
    followers = set()
    while todo:  # a mimic of a locked joint is locked, and so are its own mimics
        name = todo.pop()
        if name in names:
            names.discard(name)
            followers.add(name)
            todo += mimics.get(name, [])
    free[:] = [j for j in free if j.name in names]
    for j in tree.joints.values():
        if j.kind in MOVABLE and j.mimic and j.mimic.joint in names:
            m = j.mimic
            raise tree.refuse(
                f"joint {j.name!r} mimics joint {m.joint!r} (<mimic multiplier={m.multiplier:g}"
                f" offset={m.offset:g}>), which moves on the arm: adaptarm's chains have "
                f"independent joints; allowed: lock {m.joint!r} too (robot.locked_joints; "
                f"{j.name!r} then follows it), or a robot.tip whose chain leaves it out")
    return [name for name in tree.joints if name in followers]


def _unit(joint) -> str:
    return "m" if joint.kind == "prismatic" else "deg"


def _shown(joint, q: float) -> str:
    """A position [rad or m] in the config's unit, for a message."""
    return f"{q:g} m" if joint.kind == "prismatic" else f"{np.rad2deg(q):g} deg"


def _pose_problem(tree, name: str, value: float, free: set, lockable: list) -> str | None:
    joint = tree.joints.get(name)
    if joint is None:
        return (f"{name!r} is not a joint of {tree.path!r}; allowed: a locked joint "
                f"({near(name, lockable, 'the locked joints')})")
    if joint.kind not in MOVABLE:
        return (f"joint {name!r} is {joint.kind} (it has no position to give); allowed: a "
                "locked revolute, continuous or prismatic joint")
    if name in free:
        return (f"joint {name!r} moves on the arm's chain (it is not locked); allowed: a "
                f"locked joint ({near(name, lockable, 'the locked joints')})")
    if joint.mimic:
        return (f"joint {name!r} mimics {joint.mimic.joint!r}: its position follows it "
                f"(multiplier {joint.mimic.multiplier:g}, offset {joint.mimic.offset:g}); "
                f"allowed: a position for {joint.mimic.joint!r}")
    if not np.isfinite(value):
        return f"joint {name!r}: {value}; allowed: a finite number"
    if joint.limits is not None:
        q, (lo, hi) = _si(joint, value), joint.limits
        slack = 1e-9 * max(1.0, abs(lo), abs(hi))
        if not lo - slack <= q <= hi + slack:
            scale = 1.0 if joint.kind == "prismatic" else 180.0 / np.pi
            return (f"joint {name!r}: {value:g} {_unit(joint)}; allowed: within its limits "
                    f"[{lo * scale:g}, {hi * scale:g}] {_unit(joint)}")
    return None


def _si(joint, value: float) -> float:
    return float(value) if joint.kind == "prismatic" else float(np.deg2rad(value))


def _poses(tree, sel: Selection, free: set) -> dict:
    """Every locked joint's position [rad or m] (floating ones: 0, welded at their origin)."""
    locked = [j for j in tree.joints.values() if j.kind in MOVABLE + FLOATING
              and j.name not in free]
    given = dict(sel.pose)
    lockable = [j.name for j in locked if j.kind in MOVABLE and not j.mimic]
    for name, value in given.items():
        problem = _pose_problem(tree, name, value, free, lockable)
        if problem:
            raise ValueError(f"robot.locked_pose: {problem}")
    poses = {}
    for joint in locked:
        chain, seen = [], set()  # the joint, its master, ... up to a known position
        while joint.name not in poses and joint.mimic:
            if joint.name in seen:
                names = ", ".join(sorted(seen))
                raise tree.refuse(f"joint {chain[0].name!r}: its <mimic> masters loop "
                                  f"({names}); allowed: a master that mimics no joint")
            chain.append(joint)
            seen.add(joint.name)
            joint = tree.joints[joint.mimic.joint]
        if joint.name not in poses:
            poses[joint.name] = (_si(joint, given.get(joint.name, 0.0))
                                 if joint.kind in MOVABLE else 0.0)
        q = poses[joint.name]
        for follower in reversed(chain):
            q = follower.mimic.multiplier * q + follower.mimic.offset
            poses[follower.name] = q
    return poses


def _moving_links(tree, free: set) -> dict:
    """The moving joint each link moves with, by link (None: welded to the fixed base)."""
    below = {}
    for joint in tree.joints.values():
        below.setdefault(joint.parent, []).append(joint)
    moves, todo = {tree.root: None}, [tree.root]
    while todo:
        link = todo.pop()
        for joint in below.get(link, ()):
            moves[joint.child] = joint.name if joint.name in free else moves[link]
            todo.append(joint.child)
    return moves


def _origin(joint, q: float):
    """A locked joint's ``<origin>`` with its position ``q`` folded in."""
    import pinocchio as pin

    el = joint.element.find("origin")
    xyz = numbers(el.get("xyz", "0 0 0") if el is not None else "0 0 0", 3, "xyz")
    rot = pin.rpy.rpyToMatrix(*numbers(el.get("rpy", "0 0 0") if el is not None else
                                       "0 0 0", 3, "rpy"))
    if joint.kind == "prismatic":
        xyz = xyz + rot @ (q * joint.axis)
    else:
        rot = rot @ pin.exp3(q * joint.axis)
    text = {"xyz": xyz, "rpy": pin.rpy.matrixToRpy(rot)}
    return ET.Element("origin", {k: " ".join(repr(float(v)) for v in vals)
                                 for k, vals in text.items()})


def _inertial(body, zero: bool = False):
    """An ``<inertial>`` as URDF parsers require it: origin, mass, all six moments."""
    out = ET.Element("inertial")
    for origin in body.element.findall("origin")[:1]:
        out.append(copy.deepcopy(origin))
    ET.SubElement(out, "mass", {"value": body.text["mass"]})
    ET.SubElement(out, "inertia", {k: "0" if zero else v for k, v in body.text.items()
                                   if k != "mass"})
    return out


def _link(tree, name: str, element, moves: dict, notes: list, massless: dict):
    """The ``<link>`` written: its inertial only, where it can matter (module docstring)."""
    out = ET.Element("link", {"name": name})
    if moves[name] is None:
        return out  # welded to the fixed base: no effect on the arm
    try:
        body = read_inertial(element)
    except ValueError as exc:
        raise tree.refuse(str(exc)) from None
    problem = inertial_problem(name, body)
    if problem and 0.0 <= body.mass <= NEGLIGIBLE_MASS and indefinite(body.inertia):
        out.append(_inertial(body, zero=True))
        notes.append(f"robot.urdf: {tree.path!r}: link {name!r} (moves with joint "
                     f"{moves[name]!r}) has a negligible mass, {body.mass:g} kg <= "
                     f"{NEGLIGIBLE_MASS:g} kg, and an <inertia> not positive semi-definite: "
                     "taken as a point mass (its inertia zeroed)")
        return out
    if problem:
        raise tree.refuse(problem)
    note = triangle_note(name, body)
    if note:
        notes.append(f"robot.urdf: {tree.path!r}: {note}")
    if body.element is not None:
        out.append(_inertial(body))
    why = massless_reason(body)
    if why:
        massless[name] = why
    return out


def _check_moving(tree, joint) -> None:
    """A moving joint's ``<limit>`` and ``<dynamics>`` as URDF parsers require them."""
    limit = joint.element.find("limit")
    if limit is None and joint.kind != "continuous":
        raise tree.refuse(f"joint {joint.name!r} is {joint.kind} without a <limit>; allowed: "
                          "<limit lower upper effort velocity> (URDF requires it)")
    for el, keys in ((limit, ("effort", "velocity")), (joint.element.find("dynamics"), ())):
        if el is None:
            continue
        for key in keys:
            if el.get(key) is None:
                raise tree.refuse(f"joint {joint.name!r}: <{el.tag}> has no {key}; allowed: "
                                  f"<{el.tag} {key}='...'> (URDF requires it)")
        for key, value in el.attrib.items():
            if key in ("lower", "upper", "effort", "velocity", "damping", "friction"):
                try:
                    numbers(value, 1, f"joint {joint.name!r}: <{el.tag} {key}>")
                except ValueError as exc:
                    raise tree.refuse(str(exc)) from None


def _text(tree, free: set, poses: dict, moves: dict, notes: list):
    robot = ET.Element("robot", {"name": tree.name or "robot"})
    massless = {}
    for name, element in tree.links.items():
        robot.append(_link(tree, name, element, moves, notes, massless))
    for joint in tree.joints.values():
        moving = joint.name in free
        if moving:
            _check_moving(tree, joint)
        el = ET.SubElement(robot, "joint", {"name": joint.name,
                                            "type": joint.kind if moving else "fixed"})
        for part in _JOINT_PARTS if moving else _JOINT_PARTS[:3]:
            if part == "origin" and poses.get(joint.name, 0.0) != 0.0:
                el.append(_origin(joint, poses[joint.name]))
                continue
            for child in joint.element.findall(part)[:1]:
                el.append(copy.deepcopy(child))
    links = UrdfLinks({j.name: j.child for j in tree.joints.values()}, massless)
    return ET.tostring(robot, encoding="unicode"), links
