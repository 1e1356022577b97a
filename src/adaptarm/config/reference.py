"""The configuration reference (README), generated from the fields' descriptions."""

from __future__ import annotations

from pydantic import BaseModel

from adaptarm.config import Config, LinkSettings


def reference_markdown() -> str:
    """The configuration reference as Markdown tables, generated from the field docs."""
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
            default = "required" if f.is_required() else (
                "{}" if f.default_factory is not None else repr(f.default))
            default = default.replace("'", '"').replace("None", "unset")
            desc = (f.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | `{default}` | {desc} |")
        lines.append("")
    return "\n".join(lines)
