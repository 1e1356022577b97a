"""Every enumeration of the package, defined once.

Each is an :class:`enum.IntEnum`: the compiled kernels compare the loop's integer
fields against members by name (``law == Law.LAW2``, a constant once compiled), the
loop's structures hold plain ``int(member)`` values, and the configuration's
``Literal`` choices are generated from the members' labels (:meth:`Choice.labels`),
so a config string, a kernel branch and a record code can never disagree.

A member's label is its name in lower case with ``_`` written ``-``
(``Law.SECOND_DIFFERENCE`` is ``"second-difference"`` in a config file).
"""

from __future__ import annotations

import enum
import functools
from typing import Literal


class Choice(enum.IntEnum):
    """An enumeration whose members are also config strings (see the module docstring)."""

    @property
    def label(self) -> str:
        """The member as written in a config file."""
        return self.name.lower().replace("_", "-")

    @classmethod
    def labels(cls) -> tuple[str, ...]:
        """Every label, in value order."""
        return tuple(m.label for m in cls)

    @classmethod
    def literal(cls):
        """``typing.Literal`` of the labels, for a pydantic field."""
        return Literal[cls.labels()]

    @classmethod
    def of(cls, label: str) -> int:
        """The integer of a label (what the loop's structures hold).

        Raises
        ------
        ValueError
            If ``label`` is not one of :meth:`labels`.
        """
        value = _values_of(cls).get(label) if isinstance(label, str) else None
        if value is None:
            raise ValueError(f"{label!r} is not a {cls.__name__}; allowed: {list(cls.labels())}")
        return value


@functools.cache
def _values_of(cls) -> dict:
    """Label -> integer of a :class:`Choice` (every run's inputs look labels up)."""
    return {m.label: int(m) for m in cls}


class Law(Choice):
    """Sampling period laws (``sampling.law``); CONSTANT and SEQUENCE are the fixed ones."""

    CONSTANT = 0
    SEQUENCE = 1
    EQ14 = 2
    LAW1 = 3
    LAW2 = 4
    LAW3 = 5
    LAW4 = 6
    LAW5 = 7
    LAW6 = 8
    SECOND_DIFFERENCE = 9


class Schedule(Choice):
    """How the period band evolves in time (``sampling.schedule``)."""

    NONE = 0
    SHRINK = 1
    CONVERGE = 2
    STOP = 3


class DrivingError(Choice):
    """The error that drives an adaptive law (``sampling.error``)."""

    JOINT = 0
    NORM = 1


class ControllerKind(Choice):
    """The control law (``controller.kind``)."""

    ADAPTIVE_CT = 0
    COMPUTED_TORQUE = 1
    CRAIG = 2
    SLOTINE_LI = 3


class FixedParameters(Choice):
    """The parameters of the ``computed-torque`` comparator (``controller.fixed``)."""

    INITIAL = 0
    TRUE = 1


class Norm(Choice):
    """Matrix norm in ``||W F W^T||`` of eq. (13) (``estimator.norm``)."""

    SPECTRAL = 0
    FROBENIUS = 1


class Acceleration(Choice):
    """Acceleration source of the estimator's regressor (``estimator.acceleration``)."""

    IDEAL = 0
    DIFFERENCE = 1
    FILTERED = 2


class Supervised(Choice):
    """The free parameter of eq. (13) the supervisor drives (``supervisor.parameter``)."""

    NONE = 0
    C = 1
    LAMBDA = 2
    GAMMA = 3


class Rule(Choice):
    """Reading of the rho rule of Step 1 (``supervisor.rule``)."""

    LITERAL = 0
    DIRECTION_MEMORY = 1


class Prediction(Choice):
    """Error prediction over the prediction horizon (``supervisor.prediction``)."""

    PAPER = 0
    QUADRATIC = 1


class TraceGuard(Choice):
    """What keeps trace(F) <= T_r under lambda supervision (``supervisor.trace_guard``)."""

    NONE = 0
    SCALE = 1


class Coulomb(Choice):
    """Coulomb friction shape (``robot.coulomb``)."""

    SIGN = 0
    TANH = 1


class Profile(Choice):
    """The reference's kind (``trajectory.kind``).

    Two point-to-point polynomials, then the kinds given as data
    (:mod:`adaptarm.references`).
    """

    CUBIC = 0
    QUINTIC = 1
    WAYPOINTS = 2
    FILE = 3
    FOURIER = 4


class StartAcceleration(Choice):
    """The reference acceleration at t = 0 (``trajectory.start_acceleration``)."""

    PROFILE = 0
    ZERO = 1


class TorqueEstimate(Choice):
    """Which estimate the torque (2) at t_k uses (``estimator.torque_estimate``)."""

    UPDATED = 0
    PREVIOUS = 1


class LambdaG(Choice):
    """The constant x of g_k = (K - x) / (||W F W^T|| delta_rho) with lambda supervision.

    Labels are the supervisor fields' names (``supervisor.lambda_g``).
    """

    LAM_BAR = 0
    C_BAR = 1

    @property
    def label(self) -> str:
        """The member as written in a config file (the field it names)."""
        return self.name.lower()


class LambdaBound(Choice):
    """How lambda_k is clipped at the top of [delta, 1 - delta) (``supervisor.lambda_bound``).

    ``OPEN``: the bound is excluded, as Remark 4's domain says: a lambda_bar_k at or
    above lambda_max leaves lambda_k at lambda_{k-1}. ``CLOSED``: lambda_k = lambda_max,
    as the printed clip's third case says.
    """

    OPEN = 0
    CLOSED = 1


class PlantKind(Choice):
    """Which integrator is the plant (``simulation.plant``)."""

    INTERNAL = 0
    MUJOCO = 1


class Integrator(Choice):
    """The internal plant's integrator over a hold interval (``simulation.integrator``).

    :mod:`adaptarm.plants.integrators` describes each.
    """

    RK4 = 0
    DOPRI5 = 1
    ROSENBROCK = 2
    AUTO = 3


class Engine(Choice):
    """How the loop runs (``simulation.engine``)."""

    AUTO = 0
    COMPILED = 1
    PYTHON = 2


class Fault(Choice):
    """What the controller got at a sample (the record's ``fault``).

    Every fault but OK holds the last torque and skips the estimator and supervisor.
    OUT_OF_RANGE is a finite reading beyond the safety bounds (``simulation.max_abs_q``,
    ``max_abs_qd``): physically absurd, refused as a non-finite one is.
    """

    OK = 0
    DROPPED = 1
    NONFINITE = 2
    OUT_OF_RANGE = 3


class Status(Choice):
    """How a run stands (the loop's status; :data:`STATUS_MESSAGES` says each in words)."""

    OK = 0
    NONFINITE = 1
    STATE_BOUND = 2
    ESTIMATE = 3
    MASS = 4
    TORQUE = 5
    PLANT = 6


#: What each :class:`Status` means, as a run's ``status`` string.
STATUS_MESSAGES = {
    Status.OK: "ok",
    Status.NONFINITE: "diverged: non-finite plant state",
    Status.STATE_BOUND: "diverged: |q| or |qd| beyond simulation.max_abs_q / max_abs_qd",
    Status.ESTIMATE: "diverged: estimate non-finite or beyond simulation.max_abs_p",
    Status.MASS: "diverged: M_hat(q) of the estimate not positive definite",
    Status.TORQUE: "diverged: the control law gave a non-finite torque",
    Status.PLANT: "stopped: the plant's integrator could not meet simulation.rtol and "
                  "simulation.atol within simulation.max_steps steps of one interval",
}
