"""A URDF file checked as a robot adaptarm can run: each problem one line naming its element.

:func:`read_urdf` reads the file with an XML parser before Pinocchio does (a file that
is not XML gets one line, not Pinocchio's parser output) and refuses, naming the
element: a floating or planar joint (a floating base: adaptarm runs fixed-base arms;
unless the joint is locked), a link whose ``<mass>`` is negative or not a number, and a
link whose ``<inertia>`` is not a symmetric positive semi-definite matrix (a point
mass, zero inertia with a positive mass, is a valid body: the paper's links are).

A link with no ``<inertial>`` (a mesh-only link: Pinocchio reads it as massless), or
with zero mass and inertia, is allowed where something beyond it carries the motion of
its joint (an intermediate frame); :func:`mass_problem` refuses, after Pinocchio's
build, a joint that moves no mass at all (its column of the mass matrix zero: the arm
could not be simulated), naming the joint and its link. Joint types the kernels
cannot compile and branched trees are :func:`adaptarm.robots.tree.joint_problem`'s.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: URDF joint types of a floating base, refused unless locked.
FLOATING = ("floating", "planar")

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


class UrdfLinks(NamedTuple):
    """What :func:`read_urdf` found that Pinocchio's model does not say.

    Attributes
    ----------
    child : dict
        Each joint's child link, by joint name.
    massless : dict
        By link name, why a link has no mass: "has no <inertial> (a mesh-only link)"
        or "has zero mass and inertia"; links with mass are not in it.
    """

    child: dict
    massless: dict


def _number(text, what: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{what} is {text!r}; allowed: a finite number") from None
    if not np.isfinite(value):
        raise ValueError(f"{what} is {text!r}; allowed: a finite number")
    return value


def _inertial(link) -> str | None:
    """Why ``link`` has no mass (see :class:`UrdfLinks`); None if it has some."""
    name = link.get("name")
    inertial = link.find("inertial")
    if inertial is None:
        return "has no <inertial> (a mesh-only link: Pinocchio reads it as massless)"
    mass_el = inertial.find("mass")
    mass = 0.0 if mass_el is None else _number(mass_el.get("value"),
                                                f"link {name!r}: <mass value>")
    if mass < 0:
        raise ValueError(f"link {name!r}: <mass value={mass:g}>; allowed: >= 0")
    el = inertial.find("inertia")
    values = {k: _number(el.get(k, "0"), f"link {name!r}: <inertia {k}>")
              for k in _INERTIA} if el is not None else dict.fromkeys(_INERTIA, 0.0)
    mat = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                    [values["ixy"], values["iyy"], values["iyz"]],
                    [values["ixz"], values["iyz"], values["izz"]]])
    eig = np.linalg.eigvalsh(mat)
    if eig[0] < -1e-9 * max(abs(eig[-1]), abs(eig[0])):
        raise ValueError(f"link {name!r}: <inertia> not positive semi-definite: eigenvalues "
                         f"{', '.join(f'{e:.3g}' for e in eig)} kg m^2; allowed: a symmetric "
                         "positive semi-definite matrix (about the centre of mass)")
    return "has zero mass and inertia" if mass == 0 and not np.any(mat) else None


def parse_urdf(path: str):
    """The ``<robot>`` element of a URDF file (:mod:`xml.etree.ElementTree`).

    Raises
    ------
    ValueError
        Naming ``robot.urdf``, if the file is not XML or its root is not ``<robot>``.
    """
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"robot.urdf: {path!r} is not XML: {exc}") from None
    if root.tag != "robot":
        raise ValueError(f"robot.urdf: {path!r}: the root element is <{root.tag}>; "
                         "allowed: <robot>")
    return root


def read_urdf(path: str, locked=()) -> UrdfLinks:
    """Check a URDF file's XML, joints and inertials (see the module docstring).

    Raises
    ------
    ValueError
        One line: ``robot.urdf: '<path>': <element>: what is wrong; allowed: ...``.
    """
    root = parse_urdf(path)
    child, massless = {}, {}
    for joint in root.findall("joint"):
        name, kind = joint.get("name"), joint.get("type")
        if kind in FLOATING and name not in locked:
            raise ValueError(f"robot.urdf: {path!r}: joint {name!r} is {kind} (a floating "
                             "base); allowed: a fixed-base arm of revolute, continuous, "
                             "prismatic and fixed joints (or lock it: robot.locked_joints)")
        el = joint.find("child")
        child[name] = el.get("link") if el is not None else None
    for link in root.findall("link"):
        try:
            why = _inertial(link)
        except ValueError as exc:
            raise ValueError(f"robot.urdf: {path!r}: {exc}") from None
        if why:
            massless[link.get("name")] = why
    return UrdfLinks(child, massless)


def mass_problem(model, links: UrdfLinks, path: str) -> str | None:
    """The first joint of a Pinocchio ``model`` that moves no mass, as one line; or None.

    A joint moves no mass when its diagonal entry of the mass matrix is zero (to 1e-10
    of the largest) at the neutral position and at two other positions within the
    limits (a zero that lasts: no configuration singularity).
    """
    import pinocchio as pin

    from adaptarm.robots.tree import pin_configuration

    data = model.createData()
    rng = np.random.default_rng(0)
    lo, hi = np.full(model.nv, -1.0), np.full(model.nv, 1.0)
    for i in range(1, model.njoints):  # positions within the limits, at most 1 from 0
        joint = model.joints[i]
        if joint.nq == 1:
            lo[joint.idx_v] = max(-1.0, float(model.lowerPositionLimit[joint.idx_q]))
            hi[joint.idx_v] = min(1.0, float(model.upperPositionLimit[joint.idx_q]))
    zero = np.ones(model.nv, bool)
    for k in range(3):
        q = pin.neutral(model) if k == 0 else pin_configuration(
            model, rng.uniform(lo, np.maximum(lo, hi)))
        diag = np.diag(pin.crba(model, data, q))
        zero &= diag <= 1e-10 * max(diag.max(), 0.0)
    if not zero.any():
        return None
    i = int(np.argmax(zero)) + 1
    joint = model.names[i]
    link = links.child.get(joint)
    why = links.massless.get(link, "has no mass about the joint")
    return (f"robot.urdf: {path!r}: joint {joint!r} moves no mass: its link {link!r} {why}, "
            "and nothing beyond it has mass or inertia about the joint; allowed: a mass "
            "matrix positive definite (give the link an <inertial>, or lock the joint)")
