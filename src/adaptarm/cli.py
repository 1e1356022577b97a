"""The ``adaptarm`` command line.

Commands: reproduce, run, laws, sweep, sweep-plot, animate, scenarios, config show,
config params.

Exit status: 0 success; 2 invalid input (one line per problem, no traceback);
3 the run stopped early (diverged), its record still written.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Adaptive computed-torque control with on-line supervision "
                       "(De la Sen & Almansa, 2002).")
config_app = typer.Typer(no_args_is_help=True, help="Inspect configurations.")
app.add_typer(config_app, name="config")

# Off a terminal Rich would wrap at 80 columns and cut numbers in tables: use 120.
console = Console(width=None if sys.stdout.isatty() else 120)
err_console = Console(stderr=True, width=None if sys.stderr.isatty() else 120)

#: The scenario ``adaptarm run`` uses when given no config.
DEFAULT_SCENARIO = "paper-5.1-unsupervised"


def _fail(lines: list[str]) -> None:
    for line in lines:
        err_console.print(f"[bold red]error:[/] {line}", highlight=False, markup=True)
    raise typer.Exit(code=2)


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


def load_config(config_path: Path | None, scenario: str | None, sets: list[str]):
    """Build the run's config from a file or a scenario, then ``--set`` changes.

    Raises
    ------
    ValueError
        With a list of readable lines in ``args[0]`` when anything is invalid.
    """
    from adaptarm.config import Config, readable_errors
    from adaptarm.experiments import scenario_text

    if config_path is not None and scenario is not None:
        raise ValueError(["give either CONFIG or --scenario, not both"])
    try:
        if config_path is not None:
            if not config_path.is_file():
                raise ValueError([f"CONFIG: {config_path} is not a file"])
            text = config_path.read_text()
        else:
            text = scenario_text(scenario or DEFAULT_SCENARIO)
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError([f"CONFIG: not valid TOML: {exc}"]) from None
        cfg = Config.model_validate(data)
        changes = dict(parse_assignment(s) for s in sets)
        return cfg.with_changes(changes) if changes else cfg
    except ValueError as exc:  # pydantic's ValidationError is a ValueError too
        raise ValueError(readable_errors(exc)) from None


@app.command()
def run(
    config: Annotated[Path | None, typer.Argument(help="TOML config file.")] = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help=f"Built-in scenario (default {DEFAULT_SCENARIO}).")] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", help="Change a field: dotted.key=value (TOML value). Repeatable.")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("out"),
    plots: Annotated[bool, typer.Option(help="Write PNG plots.")] = True,
) -> None:
    """Run one simulation; write DIR/run.nc, DIR/metrics.json and PNG plots."""
    try:
        cfg = load_config(config, scenario, set_ or [])
    except ValueError as exc:
        _fail(exc.args[0])
    import adaptarm

    with Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                  TextColumn("{task.percentage:>5.1f}%"), TimeElapsedColumn(),
                  console=err_console, transient=False) as progress:
        task = progress.add_task(f"{cfg.name}", total=1.0)
        try:
            result = adaptarm.simulate(cfg,
                                       progress=lambda done, total: progress.update(
                                           task, completed=done / total))
        except ValueError as exc:  # a run the config allows but this machine cannot hold
            progress.stop()
            _fail([str(exc)])
    result.save(out, plots=plots)
    m = result.metrics
    table = Table(title=f"{cfg.name}: {m['status']}", show_header=True)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for key in ("n_samples", "ise", "iae", "max_abs_error", "rms_error_after_tf",
                "final_param_error", "wall_time_s"):
        v = m[key]
        table.add_row(key, f"{v:.6g}" if isinstance(v, float) else str(v))
    console.print(table)
    plotted = " and plots" if plots else ""
    console.print(f"wrote {out / 'run.nc'}, {out / 'metrics.json'}{plotted}")
    if result.status != "ok":
        raise typer.Exit(code=3)


@app.command()
def laws(
    config: Annotated[Path | None, typer.Argument(help="TOML config file.")] = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help="Built-in scenario (default paper-5.2).")] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", help="Change a field: dotted.key=value (TOML value). Repeatable.")] = None,
    csv: Annotated[Path | None, typer.Option(help="Also write the table as CSV.")] = None,
) -> None:
    """Run a scenario under every sampling law and print a table of the outcomes."""
    try:
        cfg = load_config(config, scenario or ("paper-5.2" if config is None else None),
                          set_ or [])
    except ValueError as exc:
        _fail(exc.args[0])
    from adaptarm.experiments.laws import compare_laws

    with Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                  console=err_console) as progress:
        task = progress.add_task(f"{cfg.name}: laws", total=9)
        rows = compare_laws(cfg, progress=lambda i, n: progress.update(task, completed=i))
    j = cfg.sampling.joint
    smp = cfg.sampling
    table = Table(title=f"{cfg.name}: sampling laws, T in [{smp.t_min * 1e3:g}, "
                        f"{smp.t_max * 1e3:g}] ms, C = {smp.c:g}, driving error: "
                        + (f"joint {j}" if smp.error == "joint" else "norm"))
    for col in ("law", "samples", "mean T [ms]", "ISE", f"ISE joint {j}",
                f"max |e| joint {j} [deg]", "at T_min", "at T_max", "status"):
        table.add_column(col, justify="left" if col in ("law", "status") else "right")
    for r in rows:
        table.add_row(r["law"], str(r["samples"]), f"{r['mean_period'] * 1e3:.4f}",
                      f"{r['ise']:.3e}", f"{r[f'ise_j{j}']:.3e}",
                      f"{np.rad2deg(r[f'max_abs_error_j{j}']):.4f}", f"{r['frac_t_min']:.1%}",
                      f"{r['frac_t_max']:.1%}", r["status"])
    console.print(table)
    if csv is not None:
        import pandas as pd

        pd.DataFrame(rows).to_csv(csv, index=False)
        console.print(f"wrote {csv}")


@app.command()
def reproduce(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path(
        "adaptarm-results"),
    quick: Annotated[bool, typer.Option(help="0.6 s runs (same code path; for tests).")] = False,
) -> None:
    """Run every experiment of the paper; write figures, metrics.csv, runs/ and report.html."""
    from adaptarm.experiments.paper import RUNS
    from adaptarm.experiments.reproduce import reproduce as run_reproduce

    with Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                  console=err_console) as progress:
        task = progress.add_task("reproducing", total=len(RUNS))
        summary = run_reproduce(out, quick=quick, progress=lambda i, n, rid: progress.update(
            task, completed=i, description=f"reproducing: {rid}"))
    table = Table(title="The paper's claims (details in report.html)")
    table.add_column("claim", justify="left")
    table.add_column("verdict", justify="left")
    for c in summary["claims"]:
        table.add_row(c["claim"], c["verdict"])
    console.print(table)
    res = summary["results"]
    runs = Table(title="Key runs")
    for col in ("run", "ISE", "max |e| [deg]", "final param. error", "status"):
        runs.add_column(col, justify="left" if col in ("run", "status") else "right")
    for rid in ("5.1-unsupervised", "5.1-supervised-text", "5.1-craig", "5.1-slotine-li",
                "5.2-unsupervised", "5.2-fixed-period", "5.2-adaptive", "5.2-lambda"):
        m = res[rid].metrics
        runs.add_row(rid, f"{m['ise']:.3e}", f"{np.rad2deg(m['max_abs_error']):.4f}",
                     f"{m['final_param_error']:.2e}", m["status"])
    console.print(runs)
    console.print(f"wrote {summary['report']} and {len(summary['figures'])} figures, "
                  f"{len(res)} runs in {summary['wall_s']:.1f} s")


@app.command()
def animate(
    runs: Annotated[list[Path], typer.Argument(help="One or two run.nc files.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="GIF to write.")] = Path("arm.gif"),
    frames: Annotated[int, typer.Option(min=2, max=2000, help="Frames.")] = 60,
) -> None:
    """Draw the arm moving against its reference (two runs side by side)."""
    from adaptarm.animate import animate as draw
    from adaptarm.results import SimulationResult

    if not 1 <= len(runs) <= 2:
        _fail([f"RUNS: give one or two run.nc files, got {len(runs)}"])
    for p in runs:
        if not p.is_file():
            _fail([f"RUNS: {p} is not a file"])
    try:
        loaded = [SimulationResult.load(p) for p in runs]
    except (OSError, ValueError, KeyError) as exc:
        _fail([f"RUNS: cannot read a run record: {exc}"])
    try:
        draw(loaded, out, frames=frames)
    except ValueError as exc:
        _fail([f"RUNS: {exc}"])
    console.print(f"wrote {out}")


@app.command()
def sweep(
    sweep_file: Annotated[Path, typer.Argument(help="Sweep file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("sweep-out"),
    scheduler: Annotated[str | None, typer.Option(
        help="Address of a running Dask scheduler, tcp://HOST:PORT.")] = None,
    dask_local: Annotated[int | None, typer.Option(
        min=1, max=256, help="Start a local Dask cluster of N workers.")] = None,
    keep: Annotated[str | None, typer.Option(
        help="Save the full record of some runs: best:K (lowest ISE).")] = None,
    dry_run: Annotated[bool, typer.Option(help="Print the run count and a time estimate.")] = False,
) -> None:
    """Run a sweep (grids, Monte Carlo) into DIR/metrics.parquet; rerun to resume."""
    import os

    from adaptarm.sweep import estimate_seconds, load_spec, run_sweep

    try:
        spec, _, base = load_spec(sweep_file)
    except ValueError as exc:
        _fail(exc.args[0])
    if dry_run:
        from adaptarm.simulate import runs_compiled

        # local runs of the Python engine (URDF models) go one after the other
        cores = dask_local or ((os.cpu_count() or 1) if runs_compiled(base) else 1)
        est = estimate_seconds(spec, base, cores)
        plural = "s" if cores != 1 else ""
        console.print(f"{spec.n_runs} runs in {len(range(0, spec.n_runs, spec.chunk))} chunks "
                      f"of {spec.chunk}; estimated {est:.1f} s on {cores} core{plural}")
        return
    from rich.progress import MofNCompleteColumn, TimeRemainingColumn

    with Progress(TextColumn("[bold]sweep"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("{task.fields[rate]}"), TimeRemainingColumn(),
                  console=err_console) as bar:
        task = bar.add_task("sweep", total=spec.n_runs, rate="")
        state = {"t0": None, "n0": 0}

        def progress(done, total):
            import time

            if state["t0"] is None:
                state["t0"], state["n0"] = time.perf_counter(), done
            dt = time.perf_counter() - state["t0"]
            rate = f"{(done - state['n0']) / dt:.1f} runs/s" if dt > 0 else ""
            bar.update(task, completed=done, rate=rate)

        try:
            summary = run_sweep(sweep_file, out, scheduler=scheduler, dask_local=dask_local,
                                keep=keep, progress=progress)
        except ValueError as exc:
            _fail(exc.args[0])
    df = summary["table"]
    console.print(f"{summary['runs']} runs ({summary['computed']} chunks computed now) -> "
                  f"{out / 'metrics.parquet'}")
    if df is not None and "status" in df:
        counts = df["status"].value_counts()
        fails = Table(title="Runs by status")
        fails.add_column("status", justify="left")
        fails.add_column("runs", justify="right")
        for status, count in counts.items():
            fails.add_row(str(status), str(count))
        console.print(fails)
        ok = df[df["status"] == "ok"]
        best = Table(title="Best runs")
        for col in ("metric", "run_id", "value"):
            best.add_column(col, justify="left" if col == "metric" else "right")
        for metric in ("ise", "max_abs_error", "final_param_error"):
            if metric in ok and len(ok):
                row = ok.loc[ok[metric].idxmin()]
                best.add_row(metric, str(int(row["run_id"])), f"{row[metric]:.4g}")
        console.print(best)
    if summary["kept"]:
        console.print(f"kept the full record of runs {summary['kept']} in {out / 'runs'}")


@app.command("sweep-plot")
def sweep_plot(
    out: Annotated[Path, typer.Argument(help="A sweep's output folder.")],
    metric: Annotated[str, typer.Option(help="Metric column to plot.")] = "ise",
) -> None:
    """Heat maps (two-axis grids) and box plots (Monte Carlo) of a sweep, as PNG."""
    from adaptarm.sweep import plot

    if not (out / "metrics.parquet").is_file() or not (out / "sweep.json").is_file():
        _fail([f"DIR: {out} holds no finished sweep (metrics.parquet, sweep.json)"])
    try:
        paths = plot(out, metric)
    except ValueError as exc:
        _fail(exc.args[0])
    for p in paths:
        console.print(f"wrote {p}")
    if not paths:
        console.print("nothing to plot: the sweep has neither two grid axes nor random draws")


@app.command()
def scenarios() -> None:
    """List the built-in scenarios."""
    import adaptarm

    table = Table(show_header=True)
    table.add_column("name")
    table.add_column("description")
    for name in adaptarm.scenarios():
        table.add_row(name, adaptarm.load_scenario(name).description)
    console.print(table)


@config_app.command("show")
def config_show(name: Annotated[str, typer.Argument(help="Scenario name.")]) -> None:
    """Print a scenario's full TOML (every field), to start a new config from."""
    import adaptarm

    try:
        cfg = adaptarm.load_scenario(name)
    except ValueError as exc:
        _fail([str(exc)])
    print(f"# adaptarm {adaptarm.__version__}: full configuration of scenario {name!r}")
    print(cfg.to_toml(), end="")


@config_app.command("params")
def config_params(
    config: Annotated[Path | None, typer.Argument(help="TOML config file.")] = None,
    scenario: Annotated[str | None, typer.Option("--scenario", "-s")] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", help="dotted.key=value")] = None,
) -> None:
    """List the robot's named parameters, and with robot.base_parameters its base ones.

    Shows each parameter's true value, unit and role (unknown or known), then the
    identifiable combinations the estimator works on.
    """
    try:
        cfg = load_config(config, scenario, set_ or [])
    except ValueError as exc:
        _fail(exc.args[0])
    from adaptarm.inputs import prepare

    *_, meta = prepare(cfg, lean=True)
    arm, base = meta["arm"], meta["base"]
    unknown = set(base.full_names if base else meta["unknown"])
    table = Table(title=f"{arm.name}: {arm.n_joints} joints ({arm.source})")
    for col in ("parameter", "true value", "unit", "role", "description"):
        table.add_column(col)
    for p in arm.parameters:
        table.add_row(p.name, f"{p.value:.6g}", p.unit,
                      "unknown" if p.name in unknown else "known", p.description)
    console.print(table)
    if base is not None:
        console.print(f"base parameters ({len(base.independent)} of {len(unknown)}; "
                      f"torque check {base.residual:.1e}):", highlight=False)
        for line in base.describe():
            console.print("  " + line, highlight=False)


__import__("adaptarm.tune.cli", fromlist=["register"]).register(app)  # tune, compare


def main() -> None:  # pragma: no cover - console entry point
    """Entry point."""
    app()
