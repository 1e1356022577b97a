"""Run configuration: frozen, validated settings that map one to one onto TOML.

A :class:`Config` is a run: one section a concern (:mod:`adaptarm.config.settings`),
field-level rules checked by pydantic, and every rule between fields checked at once
(:mod:`adaptarm.config.checks`): a refused config is told every problem, one line
each. Unknown keys are rejected. ``Config.with_changes({"estimator.c0": 1e6})``
returns a new validated copy.
"""

from __future__ import annotations

import tomllib
from typing import Any

import tomli_w
from pydantic import Field, ValidationError, model_validator

from adaptarm.config.settings import (
    ControllerSettings,
    EstimatorSettings,
    FaultSettings,
    Frozen,
    LinkSettings,
    PlantEvent,
    RobotSettings,
    SamplingSettings,
    SimulationSettings,
    SupervisorSettings,
    TrajectorySettings,
)

__all__ = ["Config", "ControllerSettings", "EstimatorSettings", "FaultSettings",
           "LinkSettings", "PlantEvent", "RobotSettings", "SamplingSettings",
           "SimulationSettings", "SupervisorSettings", "TrajectorySettings",
           "format_validation_error", "readable_errors", "reference_markdown", "FREE_DICTS"]


class Config(Frozen):
    """A complete run: robot, reference, controller, estimator, sampling, simulation."""

    name: str = Field("custom", description="Run name.")
    description: str = Field("", description="Free text.")
    robot: RobotSettings = RobotSettings()
    trajectory: TrajectorySettings = TrajectorySettings()
    controller: ControllerSettings = ControllerSettings()
    estimator: EstimatorSettings = EstimatorSettings()
    supervisor: SupervisorSettings = SupervisorSettings()
    sampling: SamplingSettings = SamplingSettings()
    faults: FaultSettings = FaultSettings()
    simulation: SimulationSettings = SimulationSettings()

    @model_validator(mode="after")
    def _cross_checks(self):
        from adaptarm.config.checks import problems

        found = problems(self)
        if found:
            raise ValueError("\n".join(found))
        return self

    def with_changes(self, changes: dict[str, Any]) -> Config:
        """A validated copy with fields replaced by dotted name, e.g. ``{"estimator.c0": 1e6}``.

        A list entry is addressed by its index: ``"robot.events.0.true_values.tool_mass"``.

        Raises
        ------
        ValueError
            If a name is not a field, or the result does not validate.
        """
        data = self.model_dump()
        for dotted, value in changes.items():
            node = data
            parts = dotted.split(".")
            for part in parts[:-1]:
                node = _child(node, part, dotted)
            last = parts[-1]
            if isinstance(node, list):
                _child(node, last, dotted)  # the index must exist
                node[int(last)] = value
                continue
            if last not in node and not _free(parts[:-1]):
                raise ValueError(f"{dotted}: no such config field")
            node[last] = value
        return Config.model_validate(data)

    def to_toml(self) -> str:
        """The full configuration as TOML text (every field, defaults included)."""
        return tomli_w.dumps(self.model_dump(exclude_none=True))

    @classmethod
    def from_toml(cls, text: str) -> Config:
        """Parse and validate TOML text."""
        return cls.model_validate(tomllib.loads(text))


#: Dict fields whose keys are free (``with_changes`` may add one); ``*`` stands for a
#: list index.
FREE_DICTS = {"robot.true_values", "robot.events.*.true_values"}


def _free(parts: list[str]) -> bool:
    return ".".join("*" if p.isdigit() else p for p in parts) in FREE_DICTS


def _child(node, part: str, dotted: str):
    """The section or list entry ``part`` of ``node``, for :meth:`Config.with_changes`."""
    if isinstance(node, list):
        if part.isdigit() and int(part) < len(node):
            return node[int(part)]
        raise ValueError(f"{dotted}: {part!r} is not an entry of that list; allowed: "
                         f"0..{len(node) - 1}" if node else f"{dotted}: that list is empty")
    if isinstance(node, dict) and isinstance(node.get(part), dict | list):
        return node[part]
    raise ValueError(f"{dotted}: no such config section {part!r}")


def readable_errors(exc: Exception) -> list[str]:
    """The lines to show a user for a refused input: one per problem.

    A pydantic ``ValidationError`` gives one line per field; a ``ValueError`` carries
    either such a list in ``args[0]`` or a single message.
    """
    if isinstance(exc, ValidationError):
        return format_validation_error(exc)
    arg = exc.args[0] if exc.args else str(exc)
    return arg if isinstance(arg, list) else [str(arg)]


def format_validation_error(err: ValidationError) -> list[str]:
    """One readable line per problem: field, value and what is allowed."""
    lines = []
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"]) or "config"
        msg = e["msg"].removeprefix("Value error, ")
        if "input" in e and e["type"] != "value_error" and not isinstance(e["input"], dict):
            lines.append(f"{loc}: {msg} (got {e['input']!r})")
        elif loc == "config":  # the cross-field checks: one problem a line
            lines.extend(msg.splitlines())
        else:
            lines.append(f"{loc}: {msg}")
    return lines




from adaptarm.config.reference import reference_markdown  # noqa: E402
