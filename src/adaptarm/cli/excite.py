"""``adaptarm excite``: a Fourier excitation that makes the config's unknowns identifiable."""

from __future__ import annotations

import contextlib
import tomllib
from pathlib import Path
from typing import Annotated, Literal

import typer

from adaptarm.cli.common import ConfigArg, SetOption, load_config, merge_fragment
from adaptarm.cli.output import fail, os_line, say, show, table


def excite(
    config: ConfigArg = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help="Built-in scenario (instead of CONFIG).")] = None,
    set_: SetOption = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path(
        "excitation"),
    harmonics: Annotated[int, typer.Option(min=1, max=20, help="Harmonics per joint.")] = 5,
    base_frequency: Annotated[float, typer.Option(
        min=1e-3, max=100.0, help="Base frequency [Hz]; the period is its inverse.")] = 0.2,
    criterion: Annotated[Literal["condition", "d-optimal"], typer.Option(
        help="Minimize cond(W) (Swevers') or -log det(W^T W) (D-optimal).")] = "condition",
    points: Annotated[int, typer.Option(
        min=10, max=5000, help="Instants a period at which W is stacked.")] = 100,
    seed: Annotated[int, typer.Option(min=0, help="Seed of the random draws.")] = 0,
) -> None:
    """Design a Fourier excitation for the config's arm and unknowns, within its limits.

    Writes DIR/excitation.toml (a [trajectory] that `adaptarm run CONFIG --with
    DIR/excitation.toml` takes), DIR/excitation.json (the condition numbers) and
    DIR/excitation.png.
    """
    from adaptarm.config import Config
    from adaptarm.excite import design
    from adaptarm.fileio import save_figures, write_json, write_text
    from adaptarm.ownership import owned

    with contextlib.ExitStack() as hold:
        try:
            cfg = load_config(config, scenario, set_ or [])  # validated, limits and all
            hold.enter_context(owned(out, "excite"))
        except ValueError as exc:
            fail(exc)
        say(f"designing: {harmonics} harmonics at {base_frequency:g} Hz, {criterion}",
            stderr=True)
        try:
            exc_ = design(cfg, harmonics=harmonics, base_frequency=base_frequency,
                          points=points, criterion=criterion, seed=seed)
            fragment = exc_.fragment()
            # what `run --with` will make of it, validated (the run's own limit check)
            # before the files are written
            Config.model_validate(merge_fragment(cfg.model_dump(), tomllib.loads(fragment)))
        except ValueError as exc:
            fail(exc)
        try:
            write_text(out / "excitation.toml", fragment)
            write_json(out / "excitation.json", summary(exc_))
            from adaptarm.plots import excitation_figure

            save_figures({"excitation": excitation_figure(exc_)}, out)
        except OSError as exc:
            fail([os_line(exc, f"--out {out}", "the files written before it are kept")])
    rows = [("designed excitation", f"{exc_.condition:.4g}"),
            (f"random feasible series (median of {exc_.candidates})",
             f"{exc_.random_condition:.4g}"),
            ("  each joint to its full range (median)", f"{exc_.full_range_condition:.4g}"),
            ("the config's own motion", f"{exc_.own_condition:.4g}")]
    from adaptarm.build import build_robot

    say(f"{cfg.robot.model}, {len(exc_.a)} joints; W of the unknowns "
        f"{', '.join(build_robot(cfg.robot).unknown)}")
    show(table("cond(W) over one period", ("motion", "cond(W)"), rows, right=("cond(W)",)))
    for note in exc_.notes:
        say(("note: ", "yellow"), note)
    say(f"wrote {out / 'excitation.toml'} in {exc_.seconds:.1f} s; run it with: adaptarm "
        f"run CONFIG --with {out / 'excitation.toml'}")


def summary(e) -> dict:
    """``excitation.json``: the design's numbers."""
    return {"condition": e.condition, "random_condition_median": e.random_condition,
            "full_range_condition_median": e.full_range_condition,
            "own_condition": e.own_condition, "criterion": e.criterion,
            "base_frequency_hz": e.base_frequency, "harmonics": int(e.a.shape[1]),
            "points": e.points, "candidates": e.candidates, "seconds": e.seconds,
            "notes": list(e.notes),
            "random_conditions": e.random_conditions.tolist()}


def register(app: typer.Typer) -> None:
    """Add ``excite`` to ``app``."""
    app.command()(excite)
