"""The explorer's controls, read from the config's own schema, and their changes.

Each control is one dotted field of :class:`~adaptarm.config.Config` (what
:meth:`~adaptarm.config.Config.with_changes` takes): its label, unit, allowed range and
help text come from the pydantic ``Field`` (its description and bounds) or, for a
plant parameter (friction, a payload's mass), from the robot model's
:class:`~adaptarm.robots.model.Parameter`. Nothing here knows about Panel: the page
(:mod:`adaptarm.explore.page`) makes one widget a :class:`Control`.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from dataclasses import dataclass, field

from adaptarm.config import Config, readable_errors

__all__ = ["Control", "FIELDS", "Refused", "apply_changes", "bounds_text", "control_specs",
           "field_info", "limits_of", "parse_value", "text_of", "unit_of"]

#: The fields the explorer offers, by section, in the order shown. A field that is a
#: list per joint is offered per joint where its entries differ, else as one scalar.
FIELDS = {
    "estimator": ("c0", "lam", "gamma"),
    "supervisor": ("parameter", "n1", "n2", "rule", "c_min", "c_max", "delta"),
    "sampling": ("law", "t0", "t_min", "t_max", "c"),
    "controller": ("kp", "kv"),
    "trajectory": ("kind", "goal_deg", "t_f"),  # point-to-point; the others: see below
    "simulation": ("duration",),
}

#: Section titles of the page.
TITLES = {"estimator": "Estimator (13)", "supervisor": "Supervisor (4.1-4.3)",
          "sampling": "Sampling law (4.4)", "controller": "Controller gains",
          "trajectory": "Trajectory", "robot": "Plant: unknowns, payload, friction",
          "simulation": "Simulation"}

_UNIT = re.compile(r"\[([^\]\[]+)\]")


@dataclass(frozen=True)
class Control:
    """One control of the page.

    Attributes
    ----------
    key : str
        The dotted config field it changes (``"estimator.c0"``,
        ``"trajectory.goal_deg.1"``, ``"robot.events.0.time"``).
    section : str
        The config section it belongs to (a key of :data:`TITLES`).
    label : str
        Its name on the page, the unit in brackets.
    kind : str
        ``"number"``, ``"integer"``, ``"choice"`` (one of ``options``) or ``"multi"``
        (several of ``options``: the unknowns).
    value : object
        The config's value now.
    options : tuple of str
        The allowed values of a choice.
    unit : str
        The unit, from the field's description ("" when it has none).
    bounds : str
        The allowed range, from the field's bounds (``"in (0, 1]"``, ``"> 0"``).
    help : str
        The field's description.
    limits : tuple
        The bounds as numbers, ``(lo, hi)``, None where the field has none (the slider's
        range is made from them: :func:`adaptarm.explore.sliders.slide_of`).
    """

    key: str
    section: str
    label: str
    kind: str
    value: object
    options: tuple = ()
    unit: str = ""
    bounds: str = ""
    help: str = ""
    limits: tuple = (None, None)

    @property
    def css(self) -> str:
        """A CSS class naming the control on the page (``ctl-estimator-c0``)."""
        return "ctl-" + self.key.replace(".", "-").replace("_", "-")


@dataclass(frozen=True)
class Refused:
    """A set of changes the config refused: its one-line messages."""

    lines: tuple[str, ...]
    changes: dict = field(default_factory=dict)


def field_info(section: str, name: str):
    """The pydantic ``FieldInfo`` of ``section.name`` in :class:`Config`."""
    model = Config.model_fields[section].annotation
    return model.model_fields[name]


def unit_of(description: str) -> str:
    """The first bracketed unit of a description that is not an interval (``[s]``)."""
    for m in _UNIT.finditer(description or ""):
        text = m.group(1)
        if "," not in text and "(" not in text:
            return text
    return ""


def _bounds(info):
    """A field's bounds ``(lo, hi)``, each ``(mark, value)`` or None.

    The mark is "(" or "[" below, ")" or "]" above.
    """
    lo = hi = None
    for m in info.metadata:
        for attr, side, mark in (("gt", "lo", "("), ("ge", "lo", "["), ("lt", "hi", ")"),
                                 ("le", "hi", "]")):
            v = getattr(m, attr, None)
            if v is not None:
                if side == "lo":
                    lo = (mark, v)
                else:
                    hi = (mark, v)
    return lo, hi


def limits_of(info) -> tuple:
    """A field's bounds as numbers, ``(lo, hi)``, None where it has none."""
    lo, hi = _bounds(info)
    return (float(lo[1]) if lo else None, float(hi[1]) if hi else None)


def bounds_text(info) -> str:
    """The allowed range of a field from its bounds: ``"in (0, 1]"``, ``"> 0"``, ``""``."""
    lo, hi = _bounds(info)
    if lo and hi:
        return f"in {lo[0]}{lo[1]:g}, {hi[1]:g}{hi[0]}"
    if lo:
        return f"{'>' if lo[0] == '(' else '>='} {lo[1]:g}"
    if hi:
        return f"{'<' if hi[0] == ')' else '<='} {hi[1]:g}"
    return ""


def _literal_options(annotation) -> tuple:
    if typing.get_origin(annotation) is typing.Literal:
        return tuple(typing.get_args(annotation))
    return ()


def _schema_control(cfg, section: str, name: str, n_joints: int) -> list[Control]:
    info = field_info(section, name)
    desc = info.description or ""
    value = getattr(getattr(cfg, section), name)
    options = _literal_options(info.annotation)
    unit, bounds = ("" if options else unit_of(desc)), bounds_text(info)
    label = f"{name} [{unit}]" if unit else name
    common = dict(section=section, unit=unit, bounds=bounds, help=desc,
                  limits=limits_of(info))
    if options:
        return [Control(f"{section}.{name}", label=label, kind="choice", value=value,
                        options=options, **common)]
    if isinstance(value, list) or (value is None and name.endswith("_deg")):
        values = value if isinstance(value, list) else _resolved(cfg, section, name)
        if isinstance(values, list) and len(set(values)) > 1 or name.endswith("_deg"):
            values = values if isinstance(values, list) else [values] * n_joints
            return [Control(f"{section}.{name}.{j}", label=f"{name} joint {j + 1}"
                            + (f" [{unit}]" if unit else ""), kind="number",
                            value=float(v), **common) for j, v in enumerate(values)]
        value = values[0] if isinstance(values, list) else values
    kind = "integer" if info.annotation is int else "number"
    return [Control(f"{section}.{name}", label=label, kind=kind, value=value, **common)]


def _trajectory_controls(cfg, n_joints: int) -> list[Control]:
    """The reference's controls, by its kind.

    Point-to-point: the kind (among the point-to-point ones), each joint's goal and
    ``t_f``. Waypoints: each time and each point's angle of each joint
    (``trajectory.times.<i>``, ``trajectory.points_deg.<i>.<j>``). Fourier: the base
    frequency and each joint's offset (the coefficients are a design of ``adaptarm
    excite``, not offered one by one). A file: none (the file is the motion).
    """
    from adaptarm.config.trajectory import POINT_TO_POINT

    tr = cfg.trajectory
    if tr.point_to_point:
        out = []
        for name in FIELDS["trajectory"]:
            out.extend(_schema_control(cfg, "trajectory", name, n_joints))
        return [dataclasses.replace(c, options=POINT_TO_POINT) if c.key == "trajectory.kind"
                else c for c in out]
    if tr.kind == "waypoints":
        times, points = field_info("trajectory", "times"), field_info("trajectory",
                                                                      "points_deg")
        out = [Control(f"trajectory.times.{i}", section="trajectory",
                       label=f"time {i + 1} [s]", kind="number", value=float(t), unit="s",
                       help=times.description or "") for i, t in enumerate(tr.times)]
        for i, point in enumerate(tr.points_deg):
            out += [Control(f"trajectory.points_deg.{i}.{j}", section="trajectory",
                            label=f"point {i + 1} joint {j + 1} [deg]", kind="number",
                            value=float(v), unit="deg", help=points.description or "")
                    for j, v in enumerate(point)]
        return out
    if tr.kind == "fourier":
        return (_schema_control(cfg, "trajectory", "base_frequency", n_joints)
                + _schema_control(cfg, "trajectory", "offset_deg", n_joints))
    return []


def _resolved(cfg, section, name):
    return getattr(getattr(cfg.resolved(), section), name)


def _parameter_control(key: str, label: str, param, value: float) -> Control:
    return Control(key, section="robot", label=f"{label} [{param.unit}]", kind="number",
                   value=float(value), unit=param.unit, bounds=">= 0", limits=(0.0, None),
                   help=f"{param.description} (a true value of the plant: "
                        "robot.true_values; the controller is not told)")


def control_specs(cfg: Config) -> list[Control]:
    """The page's controls for ``cfg``, by section (:data:`FIELDS`, then the plant's).

    The plant's: the unknowns (``robot.unknown``, a choice of the model's parameter
    names), each payload event's time and new values (``robot.events.<i>``), and the
    friction of each joint (``robot.true_values``: viscous ``v<j>``, Coulomb ``k<j>``,
    where the model has them). The trajectory's by its kind
    (:func:`_trajectory_controls`).
    """
    from adaptarm.build import build_robot

    rob = build_robot(cfg.robot)
    n = rob.n_joints
    out: list[Control] = []
    for section, names in FIELDS.items():
        if section == "trajectory":
            out.extend(_trajectory_controls(cfg, n))
            continue
        for name in names:
            out.extend(_schema_control(cfg, section, name, n))
    params = {p.name: p for p in rob.arm.parameters}
    info = field_info("robot", "unknown")
    out.append(Control("robot.unknown", section="robot", label="unknown (learned)",
                       kind="multi", value=list(rob.named_unknown),
                       options=tuple(params), help=info.description or ""))
    for i, ev in enumerate(cfg.robot.events):
        info = field_info("robot", "events")
        out.append(Control(f"robot.events.{i}.time", section="robot",
                           label=f"event {i + 1} time [s]", kind="number",
                           value=float(ev.time), unit="s", bounds=">= 0",
                           limits=(0.0, None),
                           help="When the plant changes [s] (robot.events), >= 0: "
                                + (info.description or "")))
        for pname, v in ev.true_values.items():
            if pname in params:
                out.append(_parameter_control(f"robot.events.{i}.true_values.{pname}",
                                              f"event {i + 1} {pname}", params[pname], v))
    for j in range(1, n + 1):
        for pname in (f"v{j}", f"k{j}"):
            if pname in params:
                value = cfg.robot.true_values.get(pname, params[pname].value)
                out.append(_parameter_control(f"robot.true_values.{pname}", pname,
                                              params[pname], value))
    return out


def parse_value(control: Control, value):
    """A widget's value as the config field wants it.

    Text of a number is read as ``int`` (an integer field) or ``float``; text that is
    no number is passed on as it is, so that the config refuses it with its own
    message. Choices pass unchanged.
    """
    if control.kind not in ("number", "integer") or not isinstance(value, str):
        return value
    text = value.strip()
    try:
        return int(text) if control.kind == "integer" else float(text)
    except ValueError:
        try:  # "1e2" for an integer field: the config says whether 100.0 will do
            return float(text)
        except ValueError:
            return text


def unknown_changes(cfg: Config, names: list[str]) -> dict:
    """The changes that make ``names`` the unknowns: ``robot.unknown`` and ``estimator.p0``.

    A parameter that stays unknown keeps its initial estimate; a new one starts at its
    derived value (:mod:`adaptarm.robots.defaults`).
    """
    from adaptarm.build import build_robot

    old = dict(zip(build_robot(cfg.robot).named_unknown, cfg.resolved().estimator.p0,
                   strict=True))
    trial = cfg.with_changes({"robot.unknown": list(names), "estimator.p0": None})
    derived = dict(zip(names, trial.resolved().estimator.p0, strict=True))
    return {"robot.unknown": list(names),
            "estimator.p0": [float(old.get(n, derived[n])) for n in names]}


def apply_changes(base: Config, values: dict) -> Config | Refused:
    """``base`` with the controls' values (dotted key -> parsed value), or why not.

    ``robot.unknown`` brings its initial estimates (:func:`unknown_changes`). A refusal
    is the config's one-line messages (:func:`adaptarm.config.readable_errors`).
    """
    changes = {}
    try:
        for key, value in values.items():
            if key == "robot.unknown":
                changes.update(unknown_changes(base, value))
            else:
                changes[key] = value
        return base.with_changes(changes) if changes else base
    except ValueError as exc:
        return Refused(tuple(readable_errors(exc)), changes)


def placed(lines, keys, changed: str) -> dict[str, list[str]]:
    """Each refusal line by the control it names (the longest key it starts with).

    A line naming no control's key goes beside the control just changed.
    """
    out: dict[str, list[str]] = {}
    for line in lines:
        head = line.split(":", 1)[0].strip()
        named = [k for k in keys if head == k or head.startswith(k + ".")
                 or k.startswith(head + ".")]
        where = changed if changed in named or not named else max(named, key=len)
        out.setdefault(where, []).append(line)
    return out


def text_of(value) -> str:
    """A number as its control shows it: as short as it reads back exactly."""
    if isinstance(value, float):
        text = f"{value:.12g}"
        return text if float(text) == value else repr(value)
    return str(value)
