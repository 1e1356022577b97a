"""What the page's save buttons write: the config that reproduces the view, the figures.

``save_config`` writes the current config's TOML (:meth:`adaptarm.config.Config.to_toml`:
every field set, the derived ones left to derive), which ``adaptarm run`` reads back
to the same config and so the same metrics (tests/test_explore.py runs it).
``save_figures`` writes the library's own figures of the current run
(:meth:`adaptarm.results.SimulationResult.plot`) as PNG and SVG. Both write atomically
(:mod:`adaptarm.fileio`).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["CONFIG_NAME", "save_config", "save_figures"]

#: The file name of the saved config in the output folder.
CONFIG_NAME = "explore.toml"


def save_config(cfg, folder) -> Path:
    """Write ``cfg`` as ``<folder>/explore.toml`` (the folder made if needed)."""
    from adaptarm.fileio import write_text

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return write_text(folder / CONFIG_NAME, cfg.to_toml())


def save_figures(result, folder) -> list[Path]:
    """Write ``result.plot()``'s figures as ``<folder>/figures/<name>.png`` and ``.svg``."""
    from adaptarm.fileio import save_figures as write

    out = Path(folder) / "figures"
    out.mkdir(parents=True, exist_ok=True)
    return write(result.plot(), out, formats=("png", "svg"))
