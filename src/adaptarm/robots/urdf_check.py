"""A URDF file checked as a robot adaptarm can run: each problem one line naming its element.

:func:`parse_urdf` reads the file with an XML parser before Pinocchio does (a file that
is not XML gets one line, not Pinocchio's parser output); :func:`read_inertial` reads a
link's ``<inertial>`` (numbers or one line) and :func:`inertial_problem` says what is
wrong with it: a negative ``<mass>``, or an ``<inertia>`` that is not a symmetric
positive semi-definite matrix (a point mass, zero inertia with a positive mass, is a
valid body: the paper's links are). Which links must pass is
:mod:`adaptarm.robots.urdf_select`'s decision: those that move with the arm (a link
welded to the fixed base cannot change the arm's dynamics), and a *negligible* body
(mass at most :data:`NEGLIGIBLE_MASS`) with an indefinite inertia is taken as a point
mass instead, with a warning.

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

#: URDF joint types of a floating base: refused on the arm's chain, welded off it.
FLOATING = ("floating", "planar")

#: Mass [kg] at or below which a link is negligible: an indefinite inertia is then
#: zeroed (the link kept as a point mass, with a warning) instead of refused.
NEGLIGIBLE_MASS = 1e-5

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


class UrdfLinks(NamedTuple):
    """What the URDF says that Pinocchio's model does not.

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


class Inertial(NamedTuple):
    """A link's ``<inertial>``: mass [kg] and inertia about the centre of mass [kg m^2].

    ``element`` is None for a link without one (then both are zero); ``text`` holds
    the numbers as the file writes them (``mass`` and the six ``<inertia>`` attributes,
    ``"0"`` where it gives none), so that the URDF written back reads the same doubles.
    """

    element: object
    mass: float
    inertia: np.ndarray
    text: dict


def _number(text, what: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{what} is {text!r}; allowed: a finite number") from None
    if not np.isfinite(value):
        raise ValueError(f"{what} is {text!r}; allowed: a finite number")
    return value


def read_inertial(link) -> Inertial:
    """``link``'s inertial, its numbers checked (one line naming the link otherwise)."""
    name = link.get("name")
    inertial = link.find("inertial")
    if inertial is None:
        return Inertial(None, 0.0, np.zeros((3, 3)), {})
    origin = inertial.find("origin")
    for key in ("xyz", "rpy") if origin is not None else ():
        values = str(origin.get(key, "0 0 0")).split()
        if len(values) != 3:
            raise ValueError(f"link {name!r}: <inertial><origin {key}> is "
                             f"{origin.get(key)!r}; allowed: 3 finite numbers")
        for v in values:
            _number(v, f"link {name!r}: <inertial><origin {key}>")
    mass_el = inertial.find("mass")
    text = {"mass": "0" if mass_el is None else mass_el.get("value")}
    mass = _number(text["mass"], f"link {name!r}: <mass value>")
    el = inertial.find("inertia")
    text.update({k: el.get(k, "0") if el is not None else "0" for k in _INERTIA})
    values = {k: _number(text[k], f"link {name!r}: <inertia {k}>") for k in _INERTIA}
    mat = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                    [values["ixy"], values["iyy"], values["iyz"]],
                    [values["ixz"], values["iyz"], values["izz"]]])
    return Inertial(inertial, mass, mat, text)


#: Inertias [kg m^2] below this are zero as far as the check goes: a file's rounding
#: noise (iCub's head: eigenvalues -2.4e-35, 0, 2.4e-35) is not an indefinite body. A 1 g
#: point mass 3 cm from its axis has 1e-6.
INERTIA_FLOOR = 1e-12


def indefinite(inertia) -> bool:
    """Whether a symmetric 3x3 inertia is not positive semi-definite (to rounding).

    A negative eigenvalue counts beyond 1e-9 of the largest in magnitude, and beyond
    :data:`INERTIA_FLOOR`.
    """
    eig = np.linalg.eigvalsh(inertia)
    return bool(eig[0] < -max(1e-9 * max(abs(eig[-1]), abs(eig[0])), INERTIA_FLOOR))


#: The largest link mass read [kg]: above it the parallel-axis terms of the inertia (m
#: times the centre's distance squared) swamp the inertia's own in double precision,
#: and the rigid body is lost to rounding (a 1e300 kg link looked indefinite).
MAX_MASS = 1e6


def triangle_note(name: str, body: Inertial) -> str | None:
    """A line where a link's inertia is no rigid body's (A + B < C), or None.

    Vendors' files have such links (PR2, Allegro, Romeo, HyQ in example-robot-data): the
    dynamics are still well defined (M stays positive definite), so the arm runs as its
    file gives it and the run says so; MuJoCo refuses such a body itself.
    """
    if indefinite(body.inertia) or not violates_triangle(body.inertia):
        return None
    eig = np.linalg.eigvalsh(body.inertia)
    return (f"link {name!r}: <inertia> principal moments "
            f"{', '.join(f'{e:.3g}' for e in eig)} kg m^2 break A + B >= C (no rigid body "
            "has them): simulated as the file gives them")


def violates_triangle(inertia) -> bool:
    """Whether an inertia's principal moments break A + B >= C (no rigid body has them).

    To rounding (1e-9 of the largest, and :data:`INERTIA_FLOOR`); a point mass's zeros
    and a rod's (0, I, I) pass.
    """
    a, b, c = np.linalg.eigvalsh(inertia)
    return bool(a + b < c - max(1e-9 * abs(c), INERTIA_FLOOR))


def inertial_problem(name: str, body: Inertial) -> str | None:
    """What is wrong with a link's inertial (see the module docstring), or None."""
    if body.mass < 0:
        return f"link {name!r}: <mass value={body.mass:g}>; allowed: >= 0"
    if body.mass > MAX_MASS:
        return (f"link {name!r}: <mass value={body.mass:g}>; allowed: at most "
                f"{MAX_MASS:g} kg (beyond it the inertia is lost to rounding)")
    if indefinite(body.inertia):
        eig = np.linalg.eigvalsh(body.inertia)
        return (f"link {name!r}: <inertia> not positive semi-definite: eigenvalues "
                f"{', '.join(f'{e:.3g}' for e in eig)} kg m^2; allowed: a symmetric "
                "positive semi-definite matrix (about the centre of mass), or a negligible "
                f"mass (<= {NEGLIGIBLE_MASS:g} kg: taken as a point mass)")
    return None


def massless_reason(body: Inertial) -> str | None:
    """Why a link has no mass (see :class:`UrdfLinks`); None if it has some."""
    if body.element is None:
        return "has no <inertial> (a mesh-only link: Pinocchio reads it as massless)"
    return "has zero mass and inertia" if body.mass == 0 and not np.any(body.inertia) else None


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
    except OSError as exc:
        raise ValueError(f"robot.urdf: cannot read {path!r}: {exc.strerror or exc}") from None
    if root.tag != "robot":
        raise ValueError(f"robot.urdf: {path!r}: the root element is <{root.tag}>; "
                         "allowed: <robot>")
    return root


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
