"""A URDF file as a tree of named links and joints, read and checked before Pinocchio.

:func:`read_tree` parses the XML (:func:`adaptarm.robots.urdf_check.parse_urdf`) and
refuses, in one line naming the element, what neither Pinocchio nor MuJoCo should be
left to report (their messages are not one line, or name no element): a link or joint
without a name, a name given to two links or to two joints, a joint whose type is not
URDF's, whose parent or child is not a link of the file, a link that is the child of two
joints, links not connected into one tree, an axis of zero length, an origin or a limit
that is not a number. A ``<mimic>`` that names no movable joint is noted (:attr:`Tree.broken`):
it matters only if its joint is to move. A joint and a link
may share a name (URDF keeps the two apart; so does adaptarm: a name is looked up as a
link first, see :func:`find_link`).
"""

from __future__ import annotations

import difflib
from typing import NamedTuple

import numpy as np

from adaptarm.robots.urdf_check import FLOATING, parse_urdf

#: URDF joint types that move with one coordinate (what an arm's chain is made of).
MOVABLE = ("revolute", "continuous", "prismatic")

#: Every joint type URDF defines.
TYPES = MOVABLE + ("fixed",) + FLOATING


class Mimic(NamedTuple):
    """A joint's ``<mimic joint multiplier offset>``: q = multiplier q_joint + offset."""

    joint: str
    multiplier: float
    offset: float


class Joint(NamedTuple):
    """One URDF joint, as read (the element is the file's, for the text written back).

    Attributes
    ----------
    name, kind, parent, child : str
        Name, type and the two links.
    element : xml.etree.ElementTree.Element
    mimic : Mimic or None
    limits : tuple of float or None
        ``(lower, upper)`` of a revolute or prismatic joint's ``<limit>`` [rad or m]
        when they bound an interval; None otherwise (continuous joints: always).
    axis : ndarray, shape (3,)
        The unit axis (URDF's default x).
    """

    name: str
    kind: str
    parent: str
    child: str
    element: object
    mimic: Mimic | None
    limits: tuple | None
    axis: np.ndarray


class Tree(NamedTuple):
    """A URDF's links and joints.

    Attributes
    ----------
    path : str
    name : str
        The ``<robot name>``.
    links : dict
        Link elements by name, in file order.
    joints : dict
        :class:`Joint` by name, in file order.
    above : dict
        The joint whose child each link is, by link name (the root has none).
    root : str
        The root link.
    broken : dict
        Joints whose ``<mimic>`` names no movable joint, and that problem in words (their
        ``mimic`` is None: refused on the arm's chain, locked as ordinary joints off it).
    """

    path: str
    name: str
    links: dict
    joints: dict
    above: dict
    root: str
    broken: dict

    def refuse(self, what: str) -> ValueError:
        """``robot.urdf: '<path>': <what>`` as a ValueError."""
        return ValueError(f"robot.urdf: {self.path!r}: {what}")


def near(name: str, names, what: str = "its links") -> str:
    """``near matches: 'a', 'b'`` of ``name`` among ``names``, else a few of ``names``."""
    names = list(names)
    close = difflib.get_close_matches(str(name), names, n=5, cutoff=0.6)
    if close:
        return "near matches: " + ", ".join(repr(c) for c in close)
    shown = ", ".join(repr(c) for c in names[:8])
    return f"{what}: {shown}" + (f", ... ({len(names)} in all)" if len(names) > 8 else "")


def numbers(text, count: int, what: str) -> np.ndarray:
    """``count`` finite numbers from an attribute's text (``"0 0 1"``)."""
    try:
        values = np.array([float(v) for v in str(text).split()], float)
    except ValueError:
        values = np.zeros(0)
    if values.shape != (count,) or not np.all(np.isfinite(values)):
        raise ValueError(f"{what} is {text!r}; allowed: {count} finite numbers")
    return values


def _mimic(element, name: str) -> Mimic | None:
    el = element.find("mimic")
    if el is None:
        return None
    what = f"joint {name!r}: <mimic"
    return Mimic(el.get("joint"),
                 float(numbers(el.get("multiplier", "1"), 1, f"{what} multiplier>")[0]),
                 float(numbers(el.get("offset", "0"), 1, f"{what} offset>")[0]))


def _limits(element, name: str, kind: str) -> tuple | None:
    el = element.find("limit")
    if kind not in ("revolute", "prismatic") or el is None:
        return None
    lo = float(numbers(el.get("lower", "0"), 1, f"joint {name!r}: <limit lower>")[0])
    hi = float(numbers(el.get("upper", "0"), 1, f"joint {name!r}: <limit upper>")[0])
    if lo > hi:
        raise ValueError(f"joint {name!r}: <limit lower={lo:g} upper={hi:g}>; allowed: "
                         "lower <= upper (lower = upper, 0 and 0 in many files, reads as no "
                         "limit, as Pinocchio reads it)")
    return (lo, hi) if lo < hi else None


def _joint(element, links: dict) -> Joint:
    name, kind = element.get("name"), element.get("type")
    if kind not in TYPES:
        raise ValueError(f"joint {name!r} has type {kind!r}; allowed: {', '.join(TYPES)}")
    ends = []
    for end in ("parent", "child"):
        el = element.find(end)
        link = el.get("link") if el is not None else None
        if link not in links:
            raise ValueError(f"joint {name!r}: <{end} link={link!r}> is not a link of the "
                             f"file; allowed: {near(link, links)}")
        ends.append(link)
    origin = element.find("origin")
    if origin is not None:
        numbers(origin.get("xyz", "0 0 0"), 3, f"joint {name!r}: <origin xyz>")
        numbers(origin.get("rpy", "0 0 0"), 3, f"joint {name!r}: <origin rpy>")
    axis_el = element.find("axis")
    axis = numbers(axis_el.get("xyz", "1 0 0") if axis_el is not None else "1 0 0", 3,
                   f"joint {name!r}: <axis xyz>")
    if kind in MOVABLE and not np.linalg.norm(axis) > 1e-12:
        raise ValueError(f"joint {name!r}: <axis xyz={axis_el.get('xyz')!r}>; allowed: a "
                         "vector of non-zero length")
    if kind in MOVABLE:
        axis = axis / np.linalg.norm(axis)
    return Joint(name, kind, ends[0], ends[1], element, _mimic(element, name),
                 _limits(element, name, kind), axis)


def _named(root, tag: str, tree_path: str) -> dict:
    out = {}
    for el in root.findall(tag):
        name = el.get("name")
        if not name:
            raise ValueError(f"robot.urdf: {tree_path!r}: a <{tag}> has no name; allowed: "
                             f"every <{tag}> named")
        if name in out:
            raise ValueError(f"robot.urdf: {tree_path!r}: {tag} {name!r} is defined twice; "
                             f"allowed: one <{tag}> a name")
        out[name] = el
    return out


def read_tree(path: str) -> Tree:
    """Read and check a URDF's tree (see the module docstring).

    Raises
    ------
    ValueError
        One line: ``robot.urdf: '<path>': <element>: what is wrong; allowed: ...``.
    """
    root_el = parse_urdf(path)
    links = _named(root_el, "link", path)
    elements = _named(root_el, "joint", path)
    tree = Tree(path, root_el.get("name", "robot"), links, {}, {}, "", {})
    if not links:
        raise tree.refuse("no <link>; allowed: a tree of links and joints")
    for name, el in elements.items():
        try:
            joint = _joint(el, links)
        except ValueError as exc:
            raise tree.refuse(str(exc)) from None
        if joint.child in tree.above:
            raise tree.refuse(f"link {joint.child!r} is the child of joints "
                              f"{tree.above[joint.child].name!r} and {name!r}; allowed: one "
                              "parent joint a link (a tree)")
        tree.joints[name] = joint
        tree.above[joint.child] = joint
    roots = [name for name in links if name not in tree.above]
    if len(roots) > 1:
        raise tree.refuse(f"links {roots[:4]} have no parent joint: the file is not one "
                          "tree; allowed: one root link")
    if not roots:
        raise tree.refuse("every link has a parent joint (a loop); allowed: one root link")
    tree = tree._replace(root=roots[0])
    below, reached, todo = {}, {tree.root}, [tree.root]
    for joint in tree.joints.values():
        below.setdefault(joint.parent, []).append(joint.child)
    while todo:  # every link reaches the root (the others hang in a loop)
        for child in below.get(todo.pop(), ()):
            reached.add(child)
            todo.append(child)
    if len(reached) != len(links):
        loop = [lk for lk in links if lk not in reached]
        raise tree.refuse(f"the joints above links {loop[:4]} loop; allowed: a tree")
    for joint in list(tree.joints.values()):
        master = joint.mimic.joint if joint.mimic else None
        if joint.mimic and (master not in tree.joints
                            or tree.joints[master].kind not in MOVABLE):
            movable = [j for j, v in tree.joints.items() if v.kind in MOVABLE
                       and j != joint.name]
            tree.broken[joint.name] = (f"joint {joint.name!r}: <mimic joint={master!r}> names "
                                       f"no movable joint ({near(master, movable, 'joints')})")
            tree.joints[joint.name] = tree.above[joint.child] = joint._replace(mimic=None)
    return tree


def path_joints(tree: Tree, base: str, tip: str) -> list[Joint]:
    """The joints from link ``base`` down to link ``tip``, base first.

    Raises
    ------
    ValueError
        If ``base`` is not above ``tip`` (naming robot.base).
    """
    out, link = [], tip
    while link != base:
        joint = tree.above.get(link)
        if joint is None:
            on_path = [j.child for j in out[::-1]]
            raise ValueError(f"robot.base: {base!r} is not above the tip {tip!r}; allowed: "
                             f"a link between the root {tree.root!r} and the tip: "
                             f"{[tree.root] + [lk for lk in on_path if lk != tip]}")
        out.append(joint)
        link = joint.parent
    return out[::-1]


def find_link(tree: Tree, field: str, name: str) -> str:
    """The link ``name`` names: a link, else a joint's child link (``robot.tip``, ...).

    Raises
    ------
    ValueError
        Naming ``field``, with near matches among the file's links and joints.
    """
    if name in tree.links:
        return name
    if name in tree.joints:
        return tree.joints[name].child
    return _no_such(tree, field, name)


def _no_such(tree: Tree, field: str, name: str):
    leaves = [lk for lk in tree.links if lk not in {j.parent for j in tree.joints.values()}]
    close = difflib.get_close_matches(str(name), list(tree.links) + list(tree.joints), n=5,
                                      cutoff=0.6)
    hint = ("near matches: " + ", ".join(repr(c) for c in close)) if close else \
        near(name, leaves, "its end links")
    raise ValueError(f"{field}: {name!r} is not a link or joint of {tree.path!r}; allowed: "
                     f"{hint}")
