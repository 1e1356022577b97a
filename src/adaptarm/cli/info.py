"""``adaptarm scenarios``, ``config show`` and ``config params``: what there is to run."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.common import ConfigArg, SetOption, load_config
from adaptarm.cli.output import fail, refusals, say, show, table, warn


def scenarios() -> None:
    """List the built-in scenarios."""
    import adaptarm

    show(table(None, ("name", "description"),
               ((name, adaptarm.load_scenario(name).description)
                for name in adaptarm.scenarios())))


def config_show(
        name: Annotated[str | None, typer.Argument(
            metavar="[NAME]", help="Scenario name (or give --config).")] = None,
        config: Annotated[Path | None, typer.Option(
            "--config", "-c", help="A TOML config file instead of a scenario.")] = None,
        set_: SetOption = None,
) -> None:
    """Print a config's full TOML: every field, derived ones filled for its robot.

    What runs: ``trajectory.start_deg``, ``goal_deg`` and ``estimator.p0`` left unset
    are printed as derived for the robot (docs: the configuration reference), and a
    relative ``robot.urdf`` as resolved against the config file's folder.
    """
    import adaptarm

    if (name is None) == (config is None):
        fail(["give a scenario NAME or --config FILE (one of them)"])
    if name is not None:
        try:
            adaptarm.load_scenario(name)
        except ValueError as exc:
            fail([f"NAME: {exc}"])
    try:
        cfg = load_config(config, name, set_ or [])
    except ValueError as exc:
        fail(exc)
    what = f"scenario {name!r}" if name is not None else f"config {str(config)!r}"
    say(f"# adaptarm {adaptarm.__version__}: full configuration of {what}")
    for line in cfg.resolved().to_toml().rstrip("\n").split("\n"):  # (TOML escapes its own)
        say(line)


def config_params(
    config: ConfigArg = None,
    scenario: Annotated[str | None, typer.Option("--scenario", "-s")] = None,
    set_: SetOption = None,
) -> None:
    """List the robot's named parameters, and with robot.base_parameters its base ones.

    Shows each parameter's true value, unit and role (unknown or known), then the
    identifiable combinations the estimator works on.
    """
    try:
        cfg = load_config(config, scenario, set_ or [])
    except ValueError as exc:
        fail(exc)
    from adaptarm.inputs import prepare

    with refusals("config"):
        *_, meta = prepare(cfg, lean=True)
    arm, base = meta["arm"], meta["base"]
    unknown = set(base.full_names if base else meta["unknown"])
    show(table(f"{arm.name}: {arm.n_joints} joints ({arm.source})",
               ("parameter", "true value", "unit", "role", "description"),
               ((p.name, f"{p.value:.6g}", p.unit, "unknown" if p.name in unknown else "known",
                 p.description) for p in arm.parameters), right=("true value",)))
    for line in getattr(arm, "warnings", ()):
        warn(line)
    if base is not None:
        say(f"base parameters ({len(base.independent)} of {len(unknown)}; "
            f"torque check {base.residual:.1e}):")
        for line in base.describe():
            say("  " + line)


def register(app: typer.Typer) -> None:
    """Add ``scenarios`` and the ``config`` group to ``app``."""
    app.command()(scenarios)
    config_app = typer.Typer(no_args_is_help=True, rich_markup_mode=None,
                             help="Inspect configurations.")
    config_app.command("show")(config_show)
    config_app.command("params")(config_params)
    app.add_typer(config_app, name="config")
