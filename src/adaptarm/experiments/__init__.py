"""The paper's scenarios as data: TOML files shipped in ``scenarios/``.

Also the one loader of the base config that a sweep, tune or compare file names
(:func:`base_config`).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from adaptarm.config import Config


def _files():
    return {p.name.removesuffix(".toml"): p
            for p in resources.files("adaptarm.experiments").joinpath("scenarios").iterdir()
            if p.name.endswith(".toml")}


def scenarios() -> list[str]:
    """Names of the built-in scenarios, sorted."""
    return sorted(_files())


def scenario_text(name: str) -> str:
    """The TOML text of a built-in scenario.

    Raises
    ------
    ValueError
        If no scenario has that name.
    """
    files = _files()
    if name not in files:
        raise ValueError(f"scenario {name!r} does not exist; allowed: {sorted(files)}")
    return files[name].read_text()


def load_scenario(name: str) -> Config:
    """A built-in scenario as a validated :class:`~adaptarm.config.Config`."""
    return Config.from_toml(scenario_text(name))


def base_config(base: str | None, config: str | None, where) -> Config:
    """The config a sweep, tune or compare file starts from: one loader for the three.

    Parameters
    ----------
    base : str or None
        A built-in scenario's name (the file's ``base``) ...
    config : str or None
        ... or a config file's path (its ``config``), relative to the folder ``where``
        (the file's own); its relative paths are read from its own folder. One of the
        two is given.

    Raises
    ------
    ValueError
        One line per problem in ``args[0]``, naming ``base`` or ``config = <path>``:
        no such scenario, the file missing, a folder, unreadable, not UTF-8, not TOML,
        or a field it sets refused (``config = <path>: <field>: <reason>``).
    """
    from adaptarm.config import anchored, readable_errors
    from adaptarm.outpaths import parse_toml, read_text_file

    if base is not None:
        try:
            data = parse_toml(scenario_text(base), f"base {base!r}")
        except ValueError as exc:
            raise ValueError([f"base: {line}" for line in readable_errors(exc)]) from None
        origin = f"base {base!r}"
    else:
        path = Path(where) / config
        data = anchored(parse_toml(read_text_file(path, "config ="), f"config = {path}"),
                        path.parent)
        origin = f"config = {path}"
    try:
        return Config.model_validate(data)
    except ValueError as exc:
        raise ValueError([f"{origin}: {line}" for line in readable_errors(exc)]) from None
