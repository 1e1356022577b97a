"""The paper's scenarios as data: TOML files shipped in ``scenarios/``."""

from __future__ import annotations

from importlib import resources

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
