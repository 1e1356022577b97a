"""Robot models: geometry and physical parameters as data, dynamics as compiled kernels."""

from adaptarm.robots.model import ArmModel, Parameter, planar_arm
from adaptarm.robots.paper import PAPER_UNKNOWN, paper_arm

__all__ = ["ArmModel", "Parameter", "planar_arm", "paper_arm", "PAPER_UNKNOWN", "get_model"]


def get_model(name: str, links=None) -> ArmModel:
    """Model by config name: ``"paper-3r"`` or ``"planar"`` (then ``links`` is required).

    Raises
    ------
    ValueError
        For an unknown name, or ``"planar"`` without links.
    """
    if name == "paper-3r":
        return paper_arm()
    if name == "planar":
        if not links:
            raise ValueError("robot.links: a 'planar' model needs at least one link")
        return planar_arm(
            lengths=[lk.length for lk in links], masses=[lk.mass for lk in links],
            coms=[lk.com for lk in links], inertias=[lk.inertia for lk in links],
            viscous=[lk.viscous for lk in links], coulomb=[lk.coulomb for lk in links])
    raise ValueError(f"robot.model: {name!r} is not a model; allowed: 'paper-3r', 'planar'")
