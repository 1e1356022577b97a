"""The URDF models that ship inside installed packages (``robot.model = "ur5"``, ...).

``ur5`` and ``panda`` come from the ``example-robot-data`` package (its URDFs ship inside
the wheel), ``paper-3r-urdf`` is the paper's arm written as a URDF (equal to
:func:`adaptarm.robots.paper.paper_arm`, tested). Each is read by
:func:`adaptarm.robots.urdf.shipped_arm` (with :func:`~adaptarm.robots.urdf.urdf_arm`)
with its own locked joints and tool frame.
"""

from __future__ import annotations

import functools
import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

from adaptarm.robots.paper import PAPER_GOAL_DEG, PAPER_START_DEG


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
