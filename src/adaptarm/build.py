"""One model build: a config's robot section made into the arm and its parameter split.

:func:`build_robot` is the single place where a robot section becomes a model: the
arm (a URDF read once), its true values, the unknown/known split, the base-parameter
reduction, the plant's events. Config validation (:mod:`adaptarm.config`) and the
loop's inputs (:func:`adaptarm.inputs.prepare`) both call it, and it is cached by the
section's content, so a sweep over other settings builds the arm once.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from adaptarm.enums import Coulomb
from adaptarm.robots.filecache import file_stamp


@dataclass(frozen=True, eq=False)
class RobotBuild:
    """A robot section, built. Arrays are shared by every caller: copy before mutating.

    Attributes
    ----------
    arm : ParameterTable
        The model with the section's true values applied.
    coulomb : int
        :class:`~adaptarm.enums.Coulomb`.
    eps : float
        Velocity scale of the tanh shape [rad/s].
    named_unknown : tuple of str
        The named parameters the controller does not know (``robot.unknown``).
    unknown : tuple of str
        What the estimator works on: ``named_unknown``, or their base combinations.
    reduction : BaseReduction or None
        The base-parameter reduction (``robot.base_parameters``).
    a_unknown : ndarray, shape (s, r)
        Columns of the estimated parameters: ``W = Y A_U``.
    pi_known : ndarray, shape (s,)
        Standard vector of the known part.
    p_true : ndarray, shape (r,)
        True values of the estimated parameters at t = 0.
    p_final : ndarray, shape (r,)
        The same after the plant's last event (what estimates are judged against).
    standard : ndarray, shape (s,)
        The plant's true standard vector at t = 0.
    event_times : ndarray, shape (E + 1,)
        Event instants [s], then inf.
    event_pis : ndarray, shape (E + 1, s)
        The plant's standard vector from each event on (cumulative), then ``standard``.
    start_deg, goal_deg : ndarray, shape (n,)
        The derived start and goal poses [deg] (:mod:`adaptarm.robots.defaults`).
    p0 : ndarray, shape (len(named_unknown),)
        The derived initial estimate of the named unknowns.
    section : RobotSettings
        The robot section built (the first of those with its content).
    """

    arm: object
    coulomb: int
    eps: float
    named_unknown: tuple
    unknown: tuple
    reduction: object
    a_unknown: np.ndarray
    pi_known: np.ndarray
    p_true: np.ndarray
    p_final: np.ndarray
    standard: np.ndarray
    event_times: np.ndarray
    event_pis: np.ndarray
    start_deg: np.ndarray
    goal_deg: np.ndarray
    p0: np.ndarray
    section: object

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return self.arm.n_joints

    @property
    def warnings(self) -> tuple[str, ...]:
        """What reading the robot changed, one line each.

        A URDF's: a mimic joint locked with its master, a negligible body's inertia
        zeroed (:mod:`adaptarm.robots.urdf_select`); results keep them, the CLI prints
        them.
        """
        return tuple(getattr(self.arm, "warnings", ()))

    @cached_property
    def named_truths(self) -> np.ndarray:
        """True values of the named unknowns from t = 0 and from each event, (E + 1, r).

        Read-only; what :func:`adaptarm.results.result_of_run` compares the initial
        estimate with (nothing to learn: equal to every row).
        """
        values, named = dict(self.section.true_values), self.named_unknown
        rows = [self.arm.split(named)[2]]
        for ev in self.section.events:
            values.update(ev.true_values)
            rows.append(self.arm.with_values(values).split(named)[2])
        out = np.array(rows, float)
        out.setflags(write=False)
        return out

    @cached_property
    def split(self) -> tuple:
        """:func:`~adaptarm.control.computed_torque.split_pattern` of the split (shared)."""
        from adaptarm.control.computed_torque import split_pattern

        return split_pattern(self.a_unknown, self.pi_known)

    def plant(self):
        """A new plant object for the loop (:class:`adaptarm.plants.Plant`)."""
        if is_urdf_arm(self.arm):
            from adaptarm.plants.tree import tree_plant

            return tree_plant(self.arm, mode=self.coulomb, eps=self.eps)
        from adaptarm.plants.planar import PlanarPlant

        return PlanarPlant(tuple(float(v) for v in self.arm.lengths), float(self.arm.gravity),
                           self.coulomb, self.eps)


def is_urdf_arm(arm) -> bool:
    """Whether an arm is of the URDF (Pinocchio) family."""
    return hasattr(arm, "path")


class Content:
    """A settings section, hashed and compared by its content (a cache key).

    The content is the section's JSON (bytes): exact for floats (shortest round-trip
    form, so ``-0.0`` is not ``0.0``), made by pydantic's compiled serializer, called
    directly (``model_dump_json`` is the same bytes decoded, at twice the cost: a batch
    makes eight of these a run).
    """

    __slots__ = ("section", "key")

    def __init__(self, section):
        self.section, self.key = section, content_key(section)

    def __hash__(self):
        return hash(self.key)

    def __eq__(self, other):
        return isinstance(other, Content) and self.key == other.key


def content_key(section) -> bytes:
    """:attr:`Content.key` of a settings section: its JSON, exact (see :class:`Content`)."""
    return section.__pydantic_serializer__.to_json(section)


def build_robot(robot) -> RobotBuild:
    """Build a config's ``robot`` section (cached by its content, and its URDF file's).

    The cache's key holds the section's JSON and, for a URDF model, the file's stamp
    (:func:`adaptarm.robots.filecache.file_stamp`): a file edited between two runs is
    read again.

    Raises
    ------
    ValueError
        With one line per problem in ``args[0]`` (a list), each naming the field.
    """
    return _build(Content(robot), file_stamp(urdf_file(robot)))


def urdf_file(robot) -> str | None:
    """The URDF file a ``robot`` section reads (a shipped model's too), or None."""
    from adaptarm.robots import is_urdf

    if not is_urdf(robot.model):
        return None
    if robot.model == "urdf":
        return robot.urdf
    from adaptarm.robots.shipped import shipped_path

    try:
        return shipped_path(robot.model)
    except ValueError:
        return None  # the build says why, in one line


def _lines(exc: ValueError) -> list[str]:
    arg = exc.args[0] if exc.args else str(exc)
    return list(arg) if isinstance(arg, list) else [str(arg)]


@lru_cache(maxsize=32)
def _build(content: Content, stamp: tuple) -> RobotBuild:
    from adaptarm.robots import defaults, robot_model

    robot = content.section
    try:
        base_arm = robot_model(robot)
    except ValueError as exc:
        raise ValueError(_lines(exc)) from None
    arm, values, pis, problems = _plants(robot, base_arm)
    named = tuple(robot.unknown) if robot.unknown is not None else arm.default_unknown
    try:
        a_unknown, pi_known, p_true = arm.split(named)
    except ValueError as exc:
        problems += _lines(exc)
    if problems:
        raise ValueError(problems)
    coulomb = Coulomb.of(robot.coulomb)
    eps = float(robot.coulomb_eps)
    unknown, reduction = named, None
    if robot.base_parameters:
        reduction = _reduce(arm, coulomb, eps, a_unknown, named)
        a_unknown = np.ascontiguousarray(a_unknown[:, reduction.independent])
        p_true = reduction.reduce(p_true)
        unknown = reduction.names
    standard = arm.standard()
    # the truth the estimates are judged against: the plant after its last event
    final_arm = arm.with_values(values) if robot.events else arm
    p_final = final_arm.split(named)[2]
    start = defaults.start_pose(base_arm)
    goal = defaults.goal_pose(base_arm, start)
    p0 = defaults.initial_estimate(base_arm, named)
    for a in (a_unknown, pi_known, p_true, standard, start, goal, p0):
        a.setflags(write=False)
    return RobotBuild(
        arm=arm, coulomb=coulomb, eps=eps, named_unknown=named, unknown=tuple(unknown),
        reduction=reduction, a_unknown=a_unknown, pi_known=pi_known, p_true=p_true,
        p_final=reduction.reduce(p_final) if reduction else p_final, standard=standard,
        event_times=np.array([ev.time for ev in robot.events] + [np.inf]),
        event_pis=np.array(pis + [standard]).reshape(len(pis) + 1, -1), start_deg=start,
        goal_deg=goal, p0=p0, section=robot)


def _plants(robot, base_arm):
    """The arm with the true values, each event's plant (cumulative), and the problems."""
    problems = []
    try:
        arm = base_arm.with_values(robot.true_values)
    except ValueError as exc:
        raise ValueError([f"robot.true_values: {exc}"]) from None
    problems += _physical("robot.true_values", arm)
    times = [ev.time for ev in robot.events]
    if times != sorted(times):
        problems.append(f"robot.events: times {times}; allowed: in increasing order")
    values = dict(robot.true_values)
    pis = []
    for i, ev in enumerate(robot.events):
        values.update(ev.true_values)
        try:
            plant = base_arm.with_values(values)
        except ValueError as exc:
            problems.append(f"robot.events.{i}.true_values: {exc}")
            continue
        problems += _physical(f"robot.events.{i}.true_values", plant)
        pis.append(plant.standard())
    return arm, values, pis, problems


def _physical(field: str, arm) -> list[str]:
    problems = arm.physical_problems()
    if not problems:
        return []
    return [f"{field}: the plant would not be a physical arm: {'; '.join(problems)}; "
            "allowed: masses, diagonal inertias and friction coefficients >= 0 (URDF arms: "
            "each link's inertia about its centre of mass positive semi-definite)"]


def _reduce(arm, coulomb, eps, a_unknown, named):
    from adaptarm.robots import planar
    from adaptarm.robots.identify import base_parameters

    if is_urdf_arm(arm):
        from adaptarm.plants.pinocchio import PinocchioPlant

        regressor = PinocchioPlant(arm, coulomb, eps).inverse_dynamics_regressor
    else:
        lengths = tuple(float(v) for v in arm.lengths)

        def regressor(q, qd, qdd):
            return planar.regressor(lengths, float(arm.gravity), coulomb, eps, q, qd, qdd)
    try:
        return base_parameters(regressor, a_unknown, named, n_joints=arm.n_joints)
    except ValueError as exc:
        raise ValueError([f"robot.base_parameters: {exc}"]) from None
