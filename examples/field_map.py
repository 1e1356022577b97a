"""Where each config field lands in the loop's structures: docs/design.md's field table.

Usage: ``python examples/field_map.py``. Prints Markdown. Found, not written: each scalar,
list or choice field of the sections the loop's structures are made of is changed, one
at a time, to a value the config accepts (in the scenarios of :data:`PROBES`), and
the leaves of the model and the data (``adaptarm.inputs.prepare``) that differ from
the unchanged config's are listed. A field that lands nowhere is read elsewhere (the
engine's choice, the record's size, the plant's family): the table says so. Runs in
a few seconds; ``tests/test_docs_outputs.py`` reruns it and compares with the page.
"""

from __future__ import annotations

import typing

import numpy as np

import adaptarm
from adaptarm.config import Config
from adaptarm.inputs import SECTIONS, prepare

#: The configs each field is changed in (a scenario and changes to it): the c_k
#: supervisor under a sampling law, the lambda_k supervisor, a sequence of periods,
#: Slotine and Li's controller, computed torque (fields some settings leave unread are
#: read in another).
PROBES = (("paper-5.2", {}), ("paper-5.2-lambda", {}),
          ("paper-5.2-unsupervised", {"sampling.law": "sequence",
                                      "sampling.periods": [6e-4, 5e-4]}),
          ("paper-5.1-unsupervised", {"controller.kind": "slotine-li"}),
          ("paper-5.1-unsupervised", {"controller.kind": "computed-torque"}))


def leaves(value, name: str):
    """``(dotted name, value)`` of every array, record field and scalar under ``value``."""
    if hasattr(value, "_fields"):
        for field in value._fields:
            yield from leaves(getattr(value, field), f"{name}.{field}")
    elif isinstance(value, np.ndarray) and value.dtype.names:
        for field in value.dtype.names:
            yield f"{name}.{field}", np.asarray(value[field])
    else:
        yield name, value


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))
    return a == b or (a != a and b != b)


def structures(cfg) -> dict:
    """Every leaf of the model and the data of ``cfg``, by dotted name."""
    model, data, _record, _meta = prepare(cfg)
    return dict(leaves(model, "model")) | dict(leaves(data, "data"))


def _scaled(v):
    if isinstance(v, list):
        return [_scaled(x) for x in v]
    return v * 1.1 if v else 0.1


def candidates(cfg, section: str, name: str) -> list:
    """Values to try for ``section.name`` in ``cfg``: near its value, or its other choices."""
    info = Config.model_fields[section].annotation.model_fields[name]
    value = getattr(getattr(cfg, section), name)
    options = [a for a in typing.get_args(info.annotation) if isinstance(a, str)] + [
        b for a in typing.get_args(info.annotation) for b in typing.get_args(a)
        if isinstance(b, str)]
    if typing.get_origin(info.annotation) is typing.Literal or options:
        return [o for o in options if o != value]
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, int):
        return [value + 1, value - 1]
    if isinstance(value, float):
        return [value * 1.1, value * 0.9, value + 0.1, value - 0.1, 0.5, 2.0, 1e-3]
    if isinstance(value, list):
        return [_scaled(value), value[:1] * len(value) if value else value]
    if value is None:  # an unset field: what it would be set to, sized to the run
        resolved = getattr(getattr(cfg.resolved(), section), name)
        if isinstance(resolved, list):
            return [_scaled(resolved)]
        sized = len(cfg.resolved().estimator.p0)
        return [0.9, 0.95, 0.5, 2.0, 1e3, 1e9, [-1e6] * sized, [1e6] * sized]
    return []


def landing(base, section: str, name: str, before: dict) -> list[str] | None:
    """The leaves a change of ``section.name`` moves in ``base``; None: no value taken."""
    now = getattr(getattr(base, section), name)
    for value in candidates(base, section, name):
        if value == now:
            continue
        try:
            changed = base.with_changes({f"{section}.{name}": value})
            after = structures(changed)
        except ValueError:
            continue
        return sorted(k for k in before if k not in after or not _same(before[k], after[k]))
    return None


def field_map() -> dict[str, list[str] | None]:
    """Config field -> the structure leaves it moves (in any of :data:`PROBES`), or None
    where no other value was accepted in any of them."""
    out: dict[str, set | None] = {}
    for scenario, changes in PROBES:
        base = adaptarm.load_scenario(scenario).with_changes(changes)
        before = structures(base)
        for section in SECTIONS:
            if section == "trajectory":  # a tagged union: its fields are by kind
                continue
            for name in Config.model_fields[section].annotation.model_fields:
                moved = landing(base, section, name, before)
                key = f"{section}.{name}"
                if moved is not None:
                    out[key] = (out.get(key) or set()) | set(moved)
                else:
                    out.setdefault(key, None)
    return {k: (sorted(v) if v is not None else None) for k, v in out.items()}


def main() -> None:
    found = field_map()
    print("| config field | lands in (the model: constant; the data: the run's state) |")
    print("|---|---|")
    for key, moved in found.items():
        where = (", ".join(f"`{m}`" for m in moved) if moved else
                 "nothing in the model or the data: read as the run is assembled (the "
                 "engine, the plant's family, the record's size)" if moved == []
                 else "not found: no other value was accepted in the probes")
        print(f"| `{key}` | {where} |")
    print()
    probed = ", ".join(dict.fromkeys(p[0] for p in PROBES))
    print(f"Found by `python examples/field_map.py` in {probed} (and changes to them: "
          "`PROBES`): each field changed alone, the leaves of `inputs.prepare`'s model and "
          "data that moved.")


if __name__ == "__main__":
    main()
