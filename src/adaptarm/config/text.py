"""The configuration as text for people: one error line per problem, a value as TOML.

Re-exported by :mod:`adaptarm.config`, which registers its :class:`~adaptarm.config.Config`
in :data:`ROOTS` (the model whose field descriptions an error line quotes); this module
imports nothing of the config.
"""

from __future__ import annotations

import re

import tomli_w
from pydantic import BaseModel, ValidationError

#: The models whose field descriptions a validation error's lines quote, by the error's
#: title (the model validated): :mod:`adaptarm.config` registers ``Config``.
ROOTS: dict[str, type[BaseModel]] = {}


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


def _description(root: type[BaseModel], loc: tuple) -> str | None:
    """The field description of a location in the model ``root``, if it names one."""
    model, info = root, None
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
        desc = _description(ROOTS[err.title], loc) if err.title in ROOTS else None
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
