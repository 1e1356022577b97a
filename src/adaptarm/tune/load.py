"""Reading a tune file: validation, and probes that every named field and metric exists."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptarm.tune.spec import TuneSpec


def parse_tune(data: dict, where: Path):
    """Validate a tune file's TOML table; ``(spec, base config)``; errors name the field.

    Raises
    ------
    ValueError
        With one readable line per problem in ``args[0]``.
    """
    from adaptarm.config import readable_errors
    from adaptarm.experiments import base_config

    try:
        spec = TuneSpec.model_validate(data)
    except ValueError as exc:
        raise ValueError([field_line(line) for line in readable_errors(exc)]) from None
    base = base_config(spec.base, spec.config, Path(where))
    problems = []
    try:
        base = base.with_changes(dict(spec.set)) if spec.set else base
    except ValueError as exc:
        raise ValueError([f"set: {line}" for line in readable_errors(exc)]) from None
    problems += _probe_fields(spec, base)
    problems += _probe_metrics(spec, base)
    if problems:
        raise ValueError(problems)
    return spec, base


def field_line(line: str) -> str:
    """An error line with pydantic's location written as the tune file's field.

    ``search.2.low: ...`` reads ``search[2].low: ...``.
    """
    head, sep, rest = line.partition(": ")
    parts = head.split(".")
    out = parts[0]
    for p in parts[1:]:
        out += f"[{p}]" if p.isdigit() else f".{p}"
    return f"{out}{sep}{rest}" if sep else line


def _probe_fields(spec: TuneSpec, base) -> list[str]:
    """Every searched and drawn field exists and takes such values."""
    from adaptarm.config import readable_errors

    problems = []
    for i, p in enumerate(spec.search):
        value = p.choices[0] if p.kind == "choice" else (
            int(p.low) if p.kind == "int" else p.low)
        try:
            base.with_changes({f: value for f in p.fields})
        except ValueError as exc:
            if _naming_error(exc):
                problems.append(f"search[{i}].field: {readable_errors(exc)[0]}")
                continue
        problems += _outside_the_field(i, p, base)
    rng = np.random.default_rng(0)
    for i, a in enumerate(spec.scenarios.random):
        try:
            base.with_changes({a.field: a.draw(rng)})
        except ValueError as exc:
            if _naming_error(exc):
                problems.append(f"scenarios.random[{i}].field: {readable_errors(exc)[0]}")
    return problems


def _outside_the_field(i: int, p, base) -> list[str]:
    """Search values the field itself refuses (its own range or type), one line each.

    A value refused only with the other fields (``sampling.t0`` outside the base's
    ``[t_min, t_max]``, say) is not: the other fields may be searched too, and such a
    trial is infeasible, as documented.
    """
    from pydantic import ValidationError

    if p.kind == "choice":
        ends = [(f"choices[{k}]", v) for k, v in enumerate(p.choices)]
    else:
        cast = int if p.kind == "int" else float
        ends = [("low", cast(p.low)), ("high", cast(p.high))]
    out = []
    for where, value in ends:
        try:
            base.with_changes({f: value for f in p.fields})
        except ValidationError as exc:
            for err in exc.errors():
                loc = ".".join(str(x) for x in err["loc"])
                if loc in p.fields and err["type"] != "value_error":
                    out.append(f"search[{i}].{where}: {value!r}: {loc}: {err['msg']}")
        except ValueError:
            pass  # the config's own cross-field checks: such a trial is infeasible
    return out


def _naming_error(exc: Exception) -> bool:
    """Whether a refused change names something that does not exist (not a bad value)."""
    text = str(exc)
    return any(s in text for s in ("no such config", "not an entry", "list is empty",
                                   "unknown parameter", "Extra inputs are not permitted"))


def _probe_metrics(spec: TuneSpec, base) -> list[str]:
    """Every named metric is one a run of this base produces."""
    from adaptarm.simulate import simulate

    probe = base.with_changes({"simulation.duration": 2 * base.sampling.shortest()})
    metrics = simulate(probe, lean=True).metrics
    known = {k for k, v in metrics.items() if isinstance(v, int | float)}
    known.add("mean_period")
    problems = []
    for kind, items in (("objective", spec.objective), ("constraint", spec.constraint)):
        for i, item in enumerate(items):
            if item.metric not in known:
                problems.append(f"{kind}[{i}].metric: {item.metric!r} is not a metric of "
                                f"this config; allowed: e.g. ise, iae, max_abs_error, "
                                "final_param_error, n_samples, mean_period, peak_torque, "
                                "ise_j1")
    return problems


def load_tune(path, *, trials: int | None = None):
    """Read a tune file: ``(spec, text, base config)``; errors name the field.

    ``trials`` (the CLI's ``--trials``) replaces the file's budget.

    Raises
    ------
    ValueError
        With one readable line per problem in ``args[0]``.
    """
    from adaptarm.fileio import parse_toml, read_text_file

    path = Path(path)
    text = read_text_file(path, "TUNE")
    data = parse_toml(text, f"TUNE {path}")
    if trials is not None:
        if trials < 1:
            raise ValueError([f"--trials {trials}: allowed: >= 1"])
        data["trials"] = trials
    spec, base = parse_tune(data, path.parent)
    return spec, text, base
