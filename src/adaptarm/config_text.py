"""The configuration as text for people: one error line per problem, and the reference.

Re-exported by :mod:`adaptarm.config`.
"""

from __future__ import annotations

import re

import tomli_w
from pydantic import BaseModel, ValidationError


def readable_errors(exc: Exception) -> list[str]:
    """The lines to show a user for a refused input: one per problem.

    A pydantic ``ValidationError`` gives one line per field; a ``ValueError`` carries
    either such a list in ``args[0]`` or a single message.
    """
    if isinstance(exc, ValidationError):
        return format_validation_error(exc)
    arg = exc.args[0] if exc.args else str(exc)
    return arg if isinstance(arg, list) else [str(arg)]


_TYPE_TAG = re.compile(r"^(float|int|str|bool|none|[a-z-]+\[.*\])$")


def _field_loc(loc: tuple) -> tuple[tuple, bool]:
    """``loc`` up to its first union-member tag (``float``, ``list[float]``), and if cut."""
    for i, part in enumerate(loc):
        if isinstance(part, str) and _TYPE_TAG.match(part):
            return tuple(loc[:i]), True
    return tuple(loc), False


def _description(loc: tuple) -> str | None:
    """The field description of a location in :class:`Config`, if it names one."""
    from adaptarm.config import Config

    model, info = Config, None
    for part in loc:
        if isinstance(part, int):
            continue
        fields = getattr(model, "model_fields", {})
        if part not in fields:
            return None
        info = fields[part]
        inner = [a for a in (info.annotation, *getattr(info.annotation, "__args__", ()))
                 if isinstance(a, type) and issubclass(a, BaseModel)]
        model = inner[0] if inner else None
    return info.description if info is not None else None


def format_validation_error(err: ValidationError) -> list[str]:
    """One readable line per problem: field, value and what is allowed.

    A validator that finds several problems reports them one per line of its message.
    A value that fits none of a field's forms (a number, or a list of them) is one
    line with the field's description, not one per form.
    """
    lines, unions = [], {}
    for e in err.errors():
        loc, tagged = _field_loc(e["loc"])
        if tagged:
            unions.setdefault(loc, e)
            continue
        where = ".".join(str(p) for p in loc) or "config"
        for msg in e["msg"].removeprefix("Value error, ").splitlines() or [""]:
            if "input" in e and e["type"] != "value_error" and \
                    not isinstance(e["input"], dict):
                lines.append(f"{where}: {msg} (got {_shown(e['input'])})")
            else:
                lines.append(f"{where}: {msg}" if where != "config" else msg)
    for loc, e in unions.items():
        where = ".".join(str(p) for p in loc) or "config"
        value = e.get("input") if len(e["loc"]) == len(loc) + 1 else "the value"
        desc = _description(loc) if err.title == "Config" else None
        allowed = f"; allowed: {desc}" if desc else ""
        lines.append(f"{where}: {_shown(value)} fits none of the field's forms{allowed}")
    return lines


def _shown(value) -> str:
    """A refused input for a message: its repr, cut to 200 characters."""
    text = repr(value)
    return text if len(text) <= 200 else text[:197] + "..."


def toml_value(value) -> str:
    """A value as an inline TOML literal, as ``adaptarm config show`` writes it."""
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return tomli_w.dumps({"v": value}).removeprefix("v = ").strip()


def reference_markdown() -> str:
    """The configuration reference as Markdown tables, generated from the field docs.

    Defaults are shown as ``adaptarm config show`` prints them (TOML: ``false``, ``[]``,
    ``{}`` for a table); "unset" where a field has no value unless given.
    """
    from adaptarm.config import Config, LinkSettings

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
            else:
                value = f.default_factory() if f.default_factory is not None else f.default
                default = "unset" if value is None else toml_value(value)
            desc = (f.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | `{default}` | {desc} |")
        lines.append("")
    return "\n".join(lines)
