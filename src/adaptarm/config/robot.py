"""The robot section of a run's settings: the arm, its links or file, and its unknowns.

A part of :mod:`adaptarm.config.settings` (same rules: frozen, TOML one to one, every
field's description its unit and range).
"""

from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator

from adaptarm.config.settings import Frozen
from adaptarm.enums import Coulomb
from adaptarm.robots import MODELS


class LinkSettings(Frozen):
    """One link of a ``planar`` robot; com and inertia, when unset, are a uniform rod's."""

    length: float = Field(gt=0, description="Link length [m], > 0.")
    mass: float = Field(ge=0, description="Link mass [kg], >= 0.")
    com: float | None = Field(None, description="Centre of mass along the link from its "
                              "joint [m], any real; derived when unset: length / 2 (a "
                              "uniform rod).")
    inertia: float | None = Field(None, ge=0, description="Inertia about the centre of mass "
                                  "[kg m^2], >= 0; derived when unset: mass * length^2 / 12 "
                                  "(a uniform rod).")
    viscous: float = Field(0.0, ge=0,
                           description="Viscous friction of the joint [N m s/rad], >= 0.")
    coulomb: float = Field(0.0, ge=0, description="Coulomb friction of the joint [N m], >= 0.")


class PlantEvent(Frozen):
    """A change of the plant at a time (a payload picked up, say); the controller is not told."""

    time: float = Field(ge=0, description="When [s], >= 0.")
    true_values: dict[str, float] = Field(description="New true values by parameter name.")


class LimitSettings(Frozen):
    """Joint limits the reference must keep within; each replaces the description's."""

    position_deg: list[list[float]] | None = Field(
        None, description="[lower, upper] per joint [deg; m x 180/pi for a prismatic "
        "joint], lower < upper; unset: the URDF's (none for the other models).")
    velocity_deg_s: float | list[float] | None = Field(
        None, description="|qd_i| limit [deg/s], a scalar or one per joint, > 0; unset: "
        "the URDF's velocity (none for the other models).")
    acceleration_deg_s2: float | list[float] | None = Field(
        None, description="|qdd_i| limit [deg/s^2], a scalar or one per joint, > 0; "
        "unset: none.")


class RobotSettings(Frozen):
    """The arm: the plant, and which of its parameters the controller must learn."""

    model: Literal[MODELS] = Field(
        "paper-3r", description="'paper-3r' (spec section 2), 'planar' (give links), a "
        "URDF arm through Pinocchio: 'ur5', 'panda' (7 joints, fingers locked), "
        "'paper-3r-urdf' (the paper's arm as a URDF), or 'urdf' (give robot.urdf).")
    links: list[LinkSettings] | None = Field(
        None, description="Links of a 'planar' model, base first. An arm with a motion "
        "that moves no mass and no inertia (M(q) singular at some pose: a link's mass at "
        "its joint with no inertia and nothing beyond it, say) is refused, naming the "
        "link; the rule: adaptarm.robots.degenerate.")
    urdf: str | None = Field(None, description="URDF file of model 'urdf': a relative "
                             "path is read from the config file's folder (a config "
                             "built in Python: from the working directory), and kept "
                             "absolute.")
    tip: str | None = Field(
        None, description="URDF models: the arm's last link (or a joint: its child link). "
        "The serial chain from the root (or robot.base) to it is the arm; every other "
        "moving joint is locked, at 0 or robot.locked_pose (a floating joint off the chain "
        "welded where the URDF puts it). Unset: every joint not locked moves, and they "
        "must form one serial chain.")
    base: str | None = Field(
        None, description="With robot.tip: the link the arm's chain starts from (the "
        "joints above it locked: the base fixed where they put it); unset: the URDF's "
        "root link.")
    locked_joints: list[str] = Field(
        default_factory=list, description="URDF models: joints locked (a gripper's, say), "
        "besides those robot.tip leaves off the chain and a shipped model's own, at 0 or "
        "robot.locked_pose. A mimic joint is locked with its master.")
    locked_pose: dict[str, float] = Field(
        default_factory=dict, description="URDF models: positions of locked joints by "
        "name [deg; m for a prismatic joint], each within the joint's limits (not a "
        "mimic's: it follows its master); the other locked joints sit at 0.")
    tool_frame: str | None = Field(
        None, description="URDF models: the frame, fixed to the last link, where the "
        "parameter tool_mass sits; default: robot.tip when set, else the model's (ur5: "
        "tool0, panda: panda_hand_tcp, paper-3r-urdf: tool; 'urdf': the last link's "
        "origin).")
    unknown: list[str] | None = Field(
        None, description="Parameters the estimator learns, in order; default: the "
        "model's (paper: m1, m23, Izz, v1; URDF arms: tool_mass). The rest is known "
        "exactly.")
    base_parameters: bool = Field(
        False, description="Estimate the identifiable combinations of the unknowns "
        "instead (QR of stacked regressors, see adaptarm.robots.identify); estimator.p0 "
        "stays in the named parameters and is mapped; f0 and adapt_gain must be scalars "
        "and p_min/p_max unset.")
    true_values: dict[str, float] = Field(
        default_factory=dict, description="Override true parameter values of the plant "
        "by name (the controller's known part uses them too).")
    events: list[PlantEvent] = Field(
        default_factory=list, description="Changes of the plant's true values at given "
        "times, in order (e.g. a payload: m_payload on the paper arm).")
    coulomb: Coulomb.literal() = Field(
        "tanh", description="Coulomb friction shape: smooth tanh(qd/coulomb_eps) or the "
        "exact sign function (sign(0) = 0).")
    coulomb_eps: float = Field(0.01, gt=0, description="Velocity scale of tanh [rad/s], > 0.")
    limits: LimitSettings = Field(
        default_factory=LimitSettings, description="Joint limits of the reference (see "
        "robot.limits.*): a reference that leaves them is refused before any work.")

    @field_validator("urdf")
    @classmethod
    def _absolute(cls, path: str | None) -> str | None:
        """A relative path made absolute against the working directory, once.

        So that the run (its cached model, a worker elsewhere) does not depend on where
        it is asked for.
        """
        return str(Path(path).resolve()) if path and not Path(path).is_absolute() else path
