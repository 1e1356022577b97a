"""Run configuration: frozen, validated settings that map one to one onto TOML.

A :class:`Config` is a run: one section a concern (:mod:`adaptarm.config.settings`),
field-level rules checked by pydantic, and every rule between fields checked at once
(:mod:`adaptarm.config.checks`): a refused config is told every problem, one line
each. Unknown keys are rejected. ``Config.with_changes({"estimator.c0": 1e6})``
returns a new validated copy.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import BaseModel, Field, PrivateAttr, model_validator

from adaptarm.config.robot import LinkSettings, PlantEvent, RobotSettings
from adaptarm.config.settings import (
    DERIVED,
    ControllerSettings,
    EstimatorSettings,
    FaultSettings,
    Frozen,
    SamplingSettings,
    SimulationSettings,
    SupervisorSettings,
)
from adaptarm.config.text import ROOTS, format_validation_error, readable_errors, toml_value
from adaptarm.config.trajectory import TrajectorySettings

__all__ = ["Config", "anchored", "ControllerSettings", "EstimatorSettings", "FaultSettings",
           "LinkSettings", "PlantEvent", "RobotSettings", "SamplingSettings",
           "SimulationSettings", "SupervisorSettings", "TrajectorySettings",
           "flat_changes", "format_validation_error", "readable_errors", "reference_markdown",
           "toml_value", "FREE_DICTS", "DERIVED"]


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
    #: The content that was validated (its JSON): :meth:`checked` compares it with now.
    _validated: bytes = PrivateAttr(default=b"")

    @model_validator(mode="after")
    def _cross_checks(self):
        from adaptarm.config.checks import problems

        found = problems(self)
        if found:
            raise ValueError("\n".join(found))
        self._validated = self.__pydantic_serializer__.to_json(self)
        return self

    def __eq__(self, other):
        """Equal settings are equal configs, whatever each was validated from."""
        if not isinstance(other, Config):
            return NotImplemented
        return self.__dict__ == other.__dict__

    __hash__ = None  # as before: a config holds lists

    def checked(self) -> Config:
        """The config, validated as it is now.

        The sections are frozen, but a list or dict inside one is an ordinary Python
        object (``cfg.controller.kp.append(...)``, ``cfg.robot.true_values["m1"] = ...``
        change it in place): where the content differs from what was validated, it is
        validated again (a new config, or the one-line problems as a ``ValueError``).
        Every run goes through this (:func:`adaptarm.inputs.prepare`).
        """
        if self.__pydantic_serializer__.to_json(self) == self._validated:
            return self
        try:
            return Config.model_validate(self.model_dump())
        except ValueError as exc:
            raise ValueError("; ".join(readable_errors(exc)) + " (a list or dict of the "
                             "config was changed in place after it was validated)") from None

    def with_changes(self, changes: dict[str, Any]) -> Config:
        """A validated copy with fields replaced by dotted name, e.g. ``{"estimator.c0": 1e6}``.

        A list entry is addressed by its index: ``"robot.events.0.true_values.tool_mass"``.

        Raises
        ------
        ValueError
            If a name is not a field, or the result does not validate.
        """
        from adaptarm.config.derive import SIZED, sized_list

        data = self.model_dump()
        for dotted, value in changes.items():
            node = data
            parts = dotted.split(".")
            for i, part in enumerate(parts[:-1]):
                field = ".".join(parts[:i + 1])
                if field in SIZED and not isinstance(node.get(part), list):
                    # an entry of a scalar or derived field: of the list that runs
                    node[part] = sized_list(self, field)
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

    def resolved(self) -> Config:
        """The config with its derived fields filled for its robot: what runs.

        ``trajectory.start_deg``, ``trajectory.goal_deg`` and ``estimator.p0``, when
        unset, are derived by the rule of :mod:`adaptarm.robots.defaults`; every other
        field is as given. ``adaptarm config show`` prints this; the loop runs it.
        """
        from adaptarm.config.derive import resolve

        return resolve(self)

    def to_toml(self) -> str:
        """The configuration as TOML text (every field that is set, defaults included).

        Derived fields left unset stay unset (so that the text read back derives them
        again, for whatever robot a later change gives it): ``resolved().to_toml()``
        writes what runs.
        """
        return tomli_w.dumps(self.model_dump(exclude_none=True))

    @classmethod
    def from_toml(cls, text: str) -> Config:
        """Parse and validate TOML text (a relative ``robot.urdf``: from the cwd)."""
        return cls.model_validate(tomllib.loads(text))

    @classmethod
    def from_file(cls, path) -> Config:
        """Read and validate a TOML file; a relative ``robot.urdf`` is its folder's."""
        path = Path(path)
        return cls.model_validate(anchored(tomllib.loads(path.read_text()), path.parent))


def anchored(data: dict, folder) -> dict:
    """A config table read from a file in ``folder``, its relative paths made absolute.

    ``robot.urdf`` and ``trajectory.file``, when relative paths, are resolved against
    ``folder`` (the config file's, not the working directory); an absolute one is
    unchanged. A config built in Python, with no file, reads a relative path from the
    working directory.

    Returns
    -------
    dict
        ``data`` itself when nothing is relative, else a copy.
    """
    for section, key in (("robot", "urdf"), ("trajectory", "file")):
        table = data.get(section) if isinstance(data, dict) else None
        path = table.get(key) if isinstance(table, dict) else None
        if isinstance(path, str) and path and not Path(path).is_absolute():
            data = {**data, section: {**table, key: str((Path(folder) / path).resolve())}}
    return data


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


def flat_changes(changes: dict, prefix: str = "") -> dict:
    """Nested tables of changes as dotted names: ``{"a": {"b": 1}}`` -> ``{"a.b": 1}``.

    So that ``[set.simulation]`` or ``--set 'simulation={duration = 1}'`` changes the
    fields it names and keeps the section's others (an empty table stays a value).
    """
    flat = {}
    for key, value in changes.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            flat.update(flat_changes(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def reference_markdown() -> str:
    """The configuration reference as Markdown tables, generated from the field docs.

    Defaults are shown as ``adaptarm config show`` prints them (TOML: ``false``, ``[]``,
    ``{}`` for a table); "unset" where a field has no value unless given; "derived"
    for the fields sized by the robot (:data:`~adaptarm.config.settings.DERIVED`), which
    ``config show`` prints filled for its robot by the rule of
    :mod:`adaptarm.robots.defaults`.
    """
    sections = [("(top level)", Config)] + [
        (name, f.annotation) for name, f in Config.model_fields.items()
        if isinstance(f.annotation, type) and issubclass(f.annotation, BaseModel)]
    sections.append(("robot.links[]", LinkSettings))
    lines = []
    for title, model in sections:
        lines += [f"**`[{title}]`**" if title != "(top level)" else "**top level**", "",
                  "| field | default | meaning |", "|---|---|---|"]
        for name, f in model.model_fields.items():
            if isinstance(f.annotation, type) and issubclass(f.annotation, BaseModel):
                continue
            if f.is_required():
                default = "required"
            elif f"{title}.{name}" in DERIVED:
                default = "derived"
            else:
                value = f.default_factory() if f.default_factory is not None else f.default
                default = "unset" if value is None else toml_value(value)
            desc = (f.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | `{default}` | {desc} |")
        lines.append("")
    return "\n".join(lines)


ROOTS["Config"] = Config  # an error line quotes a field's description
