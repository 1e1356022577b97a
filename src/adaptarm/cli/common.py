"""What several commands share: reading a config, ``--set``, the common options."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Annotated

import typer

from adaptarm.config import flat_changes
from adaptarm.fileio import parse_toml, read_text_file

#: The scenario ``adaptarm run`` uses when given no config.
DEFAULT_SCENARIO = "paper-5.1-unsupervised"

ConfigArg = Annotated[Path | None, typer.Argument(metavar="CONFIG",
                                                 help="TOML config file.")]
SetOption = Annotated[list[str] | None, typer.Option(
    "--set", help="Change a field: dotted.key=value (TOML value). Repeatable.")]
WithOption = Annotated[list[Path] | None, typer.Option(
    "--with", metavar="FRAGMENT", help="A TOML fragment (adaptarm excite's excitation.toml, "
    "say) merged into the config before --set: its [trajectory] replaces the config's, "
    "its other tables change the fields they name. Repeatable.")]
SchedulerOption = Annotated[str | None, typer.Option(
    "--scheduler", help="Address of a running Dask scheduler, tcp://HOST:PORT or "
    "tls://HOST:PORT (its workers run the pickled tasks sent them: a cluster you trust).")]
LocalOption = Annotated[int | None, typer.Option(
    "--dask-local", min=1, max=256, help="Start a local Dask cluster of N workers.")]
RequireTlsOption = Annotated[bool, typer.Option(
    "--require-tls", envvar="ADAPTARM_REQUIRE_TLS",
    help="Refuse a --scheduler that is not tls:// (Dask's TLS settings give the "
         "certificates) and have Dask encrypt every connection.")]


def cluster_address(scheduler: str | None, dask_local: int | None,
                    require_tls: bool) -> str | None:
    """The checked ``--scheduler`` address (None: none given); the remote-code warning once.

    Every problem (both options, a malformed address, plain TCP with ``--require-tls``,
    nothing listening within 3 s) is one error line, exit 2, before any work.
    """
    from adaptarm.cli.output import fail, warn
    from adaptarm.sweep.cluster import remote_code_notice
    from adaptarm.sweep.runner import check_cluster_options

    try:
        address = check_cluster_options(scheduler, dask_local, require_tls)
    except ValueError as exc:
        fail(exc)
    if address is not None:
        notice = remote_code_notice(address)
        if notice is not None:
            warn(notice)
    return address


def parse_assignment(text: str) -> tuple[str, object]:
    """Parse ``dotted.key=value`` from ``--set``.

    The value is read as TOML (``1e6``, ``[1, 2]``, ``true``), else taken as a string.

    Raises
    ------
    ValueError
        If there is no ``=`` or the key is empty.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ValueError(f"--set {text!r}: expected KEY=VALUE, e.g. estimator.c0=1e6")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key, value


def merge_fragment(data: dict, part: dict) -> dict:
    """``data`` with a fragment's tables merged in (see :func:`load_config`)."""
    out = dict(data)
    for key, value in part.items():
        old = out.get(key)
        if key != "trajectory" and isinstance(value, dict) and isinstance(old, dict):
            out[key] = merge_fragment(old, value)
        else:
            out[key] = value
    return out


def load_config(config_path: Path | None, scenario: str | None, sets: list[str],
                fragments: list[Path] | None = None):
    """Build the run's config from a file or a scenario, fragments, then ``--set`` changes.

    A fragment's ``[trajectory]`` replaces the config's whole (a reference is one
    thing: its kind's fields); every other table is merged into the config's, key by
    key (a fragment's ``[robot.limits]`` changes the limits and keeps the robot). A
    relative ``robot.urdf`` or ``trajectory.file`` in a file is read from that file's
    folder; one given by ``--set`` from the working directory.

    Raises
    ------
    ValueError
        With a list of readable lines in ``args[0]`` when anything is invalid.
    """
    from adaptarm.config import Config, anchored, readable_errors
    from adaptarm.experiments import scenario_text

    if config_path is not None and scenario is not None:
        raise ValueError(["give either CONFIG or --scenario, not both"])
    try:
        if config_path is not None:
            data = anchored(parse_toml(read_text_file(config_path, "CONFIG"),
                                       f"CONFIG {config_path}"), Path(config_path).parent)
        else:
            name = scenario or DEFAULT_SCENARIO
            data = parse_toml(scenario_text(name), f"--scenario {name}")
        for fragment in fragments or []:
            part = anchored(parse_toml(read_text_file(fragment, "--with"),
                                       f"--with {fragment}"), Path(fragment).parent)
            unknown = sorted(set(part) - set(Config.model_fields))
            if unknown:
                raise ValueError([f"--with {fragment}: {unknown[0]!r} is not a config "
                                  f"section; allowed: {', '.join(Config.model_fields)}"])
            data = merge_fragment(data, part)
        cfg = Config.model_validate(data)
        changes = {}
        for s in sets:
            key, value = parse_assignment(s)
            changes.update(flat_changes({key: value}))
        return cfg.with_changes(changes) if changes else cfg
    except ValueError as exc:  # pydantic's ValidationError is a ValueError too
        raise ValueError(readable_errors(exc)) from None

