"""Reading a sweep file and validating all of it before any run: every problem a line.

The swept values are validated axis by axis, never point by point: each value of a
``values`` list, a range's ends and up to 2,000 points spread over it, and each
random axis at its bounds and inside them, each against the base config with the
``[set]`` changes. A value the base refuses is still accepted when some value of one
other axis makes it valid (coupled axes, such as ``estimator.c0`` against
``supervisor.c_min``); the runs whose combination is invalid then record why in their
status.
"""

from __future__ import annotations

from pathlib import Path

#: Refused values reported per axis before the rest are only counted.
SHOWN_PER_AXIS = 3
#: Points of a long range that are checked.
RANGE_POINTS = 2_000
#: Values of each other axis tried with a refused value (coupled axes).
PARTNERS = 20


def _why(exc: Exception) -> str:
    from adaptarm.config import readable_errors

    return "; ".join(readable_errors(exc))


def _partners(spec, skip: str) -> list[tuple[str, object]]:
    out = []
    for axis in spec.grid:
        if axis.field != skip:
            idx = axis.check_indices(limit=PARTNERS)
            step = max(1, len(idx) // PARTNERS)
            out += [(axis.field, axis.value(i)) for i in idx[::step][:PARTNERS]]
    for axis in spec.random:
        if axis.field != skip:
            out += [(axis.field, v) for _, v in axis.check_points()]
    return out


def _refusal(base, spec, field: str, value) -> str | None:
    """Why ``field = value`` is refused with every partner value; None if accepted."""
    try:
        base.with_changes({field: value})
        return None
    except ValueError as exc:
        why = _why(exc)
    if f"{field}: no such config" in why or "entry of that list" in why:
        return why
    for other, v in _partners(spec, field):
        try:
            base.with_changes({field: value, other: v})
            return None
        except ValueError:
            continue
    return why


def _check_field(base, field: str, value) -> str | None:
    """A problem with the field itself (it does not exist), else None."""
    try:
        base.with_changes({field: value})
    except ValueError as exc:
        why = _why(exc)
        if why.startswith(f"{field}: no such config") or "entry of that list" in why \
                or "that list is empty" in why:
            return why
    return None


def check_axes(spec, base) -> list[str]:
    """Problems of the swept values against ``base``, one line each (empty: none).

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    base : Config
        The base config with the ``[set]`` changes.

    Returns
    -------
    list of str
        Lines naming the sweep file's place (``grid.1.values[3]``), the field and why.
    """
    problems = []
    for i, axis in enumerate(spec.grid):
        where = f"grid.{i} ({axis.field})"
        bad = _check_field(base, axis.field, axis.value(0))
        if bad:
            problems.append(f"grid.{i}.field: {bad}")
            continue
        seen, refused = set(), 0
        for j in axis.check_indices(limit=RANGE_POINTS):
            v = axis.value(j)
            key = repr(v)
            if key in seen:
                continue
            seen.add(key)
            why = _refusal(base, spec, axis.field, v)
            if why is not None:
                refused += 1
                at = f"values[{j}]" if axis.values is not None else f"range index {j}"
                problems.append(f"{where}: value {v!r} at {at}: {why}")
                if refused == SHOWN_PER_AXIS:
                    break  # enough to act on; the rest of the axis is not checked
    for i, axis in enumerate(spec.random):
        points = axis.check_points()
        bad = _check_field(base, axis.field, points[0][1])
        if bad:
            problems.append(f"random.{i}.field: {bad}")
            continue
        for name, v in points:
            why = _refusal(base, spec, axis.field, v)
            if why is not None:
                problems.append(f"random.{i} ({axis.field}): {name} = {v!r}: {why}")
                break
    return problems


def load_spec(path) -> tuple:
    """Read and validate a sweep file in full: ``(spec, text, base config)``.

    Raises
    ------
    ValueError
        With readable lines in ``args[0]``, each naming the sweep file's field (or the
        file) and the reason.
    """
    from adaptarm.config import readable_errors
    from adaptarm.experiments import base_config
    from adaptarm.fileio import parse_toml, read_text_file
    from adaptarm.sweep.spec import SweepSpec

    path = Path(path)
    text = read_text_file(path, "SWEEP")
    data = parse_toml(text, f"SWEEP {path}")
    try:
        spec = SweepSpec.model_validate(data)
    except ValueError as exc:
        raise ValueError([f"SWEEP {path}: {line}" for line in readable_errors(exc)]) from None
    try:
        base = base_config(spec.base, spec.config, path.parent)
    except ValueError as exc:
        raise ValueError([f"SWEEP {path}: {line}" for line in exc.args[0]]) from None
    if spec.changes:
        try:
            base = base.with_changes(spec.changes)
        except ValueError as exc:
            raise ValueError([f"SWEEP {path}: set: {line}"
                              for line in readable_errors(exc)]) from None
    problems = check_axes(spec, base)
    if problems:
        raise ValueError([f"SWEEP {path}: {line}" for line in problems])
    return spec, text, base
