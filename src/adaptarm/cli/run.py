"""``adaptarm run``, ``laws`` and ``animate``: single runs and what is drawn from them."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.common import DEFAULT_SCENARIO, ConfigArg, SetOption, WithOption, load_config
from adaptarm.cli.output import (
    fail,
    os_line,
    progress_bar,
    refusals,
    say,
    show,
    table,
    warn,
)
from adaptarm.units import metric_header, metric_unit

METRICS_SHOWN = ("n_samples", "ise", "iae", "max_abs_error", "rms_error_after_tf",
                 "final_param_error", "regressor_condition", "plant_steps_per_sample",
                 "plant_error_max",
                 "wall_time_s", "compile_time_s", "engine")

def announce_engine(cfg):
    """Say, before a run, if the compiled loop is not built yet and what happens instead.

    Returns the plan (:func:`adaptarm.engine.plan_for`).
    """
    from adaptarm.engine import plan_for
    from adaptarm.precompile import typical_seconds

    how = plan_for(cfg)
    seconds = typical_seconds(cfg)
    if how.building:
        say(f"the compiled loop is being built in the background (once for this robot, "
            f"about {seconds} s); this run uses the interpreted engine until it is: the "
            "same numbers, about 2 ms a sample", stderr=True)
    elif how.compiles_here:
        say(f"compiling the loop once for this robot (about {seconds} s on 2 cores; "
            "cached for later runs)", stderr=True)
    return how


def announce_build_left(cfg, how) -> None:
    """Say, after a run, if the background build it found or started is still going."""
    from adaptarm.engine import plan_for

    if how is not None and how.building and plan_for(cfg).building:
        say("the compiled loop's build goes on in the background after this command: a "
            "detached process that exits once it has written Numba's cache, which the "
            "next run loads (ADAPTARM_BACKGROUND_COMPILE=0 builds it in the foreground "
            "instead)", stderr=True)


def run(
    config: ConfigArg = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help=f"Built-in scenario (default {DEFAULT_SCENARIO}).")] = None,
    set_: SetOption = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("out"),
    plots: Annotated[bool, typer.Option(help="Write PNG plots.")] = True,
    with_: WithOption = None,
) -> None:
    """Run one simulation; write DIR/run.nc, DIR/metrics.json and PNG plots.

    DIR is held for the run (a second writer is refused); it must be new, empty, or a
    run's folder (its files are replaced).
    """
    from adaptarm.fileio import record_bytes
    from adaptarm.outpaths import check_record
    from adaptarm.ownership import owned

    with contextlib.ExitStack() as hold:
        try:
            cfg = load_config(config, scenario, set_ or [], with_)
            check_record(cfg)  # before the folder: a record that cannot fit in memory
            hold.enter_context(owned(out, "run", need_bytes=record_bytes(cfg),
                                     what="the run's full record (simulation.duration over "
                                          "the shortest sampling period)"))
        except ValueError as exc:
            fail(exc)
        _run_into(cfg, out, plots)


def _run_into(cfg, out: Path, plots: bool) -> None:
    """The run of ``cfg``, its files written into ``out`` (held), its table printed."""
    import adaptarm
    from adaptarm.fileio import save_figures

    how = None
    with refusals("config"):
        how = announce_engine(cfg)
    with progress_bar(cfg.name, cfg.simulation.duration) as update, refusals("config"):
        result = adaptarm.simulate(cfg, progress=update)
    try:
        result.save(out, plots=False)
    except OSError as exc:
        fail([os_line(exc, f"--out {out}", _kept_of_record(exc, out))])
    plotted, refused = "", None
    if plots:
        try:
            save_figures(result.plot(), out, dpi=110)
            plotted = " and plots"
        except OSError as exc:  # the record is safe already: said after the table
            refused = os_line(exc, f"--out {out}", f"{out / 'run.nc'} and "
                              f"{out / 'metrics.json'} are written; the plots are not all")
        except (ValueError, RuntimeError) as exc:
            warn(f"plots not drawn: {type(exc).__name__}: {exc}")
    m = result.metrics
    rows = [(key, f"{m[key]:.6g}" if isinstance(m[key], float) else m[key],
             metric_unit(key)) for key in METRICS_SHOWN]
    show(table(f"{cfg.name}: {m['status']}", ("metric", "value", "unit"), rows,
               right=("value",)))
    for line in result.warnings:
        warn(line)
    if refused is not None:
        fail([refused], code=3 if result.status != "ok" else 2)
    say(f"wrote {out / 'run.nc'}, {out / 'metrics.json'}{plotted}")
    with refusals("config"):
        announce_build_left(cfg, how)
    if result.status != "ok":
        raise typer.Exit(code=3)


def _kept_of_record(exc: OSError, out: Path) -> str:
    """What a refused write of the record leaves in ``out`` (the files there were whole)."""
    if exc.filename is not None and Path(exc.filename).name == "metrics.json":
        return (f"{out / 'run.nc'} is this run's record; {out / 'metrics.json'} is not "
                "written (one there is an earlier run's, untouched)")
    return ("nothing of this run is written; the files there before, if any, are "
            "untouched")


def laws(
    config: ConfigArg = None,
    scenario: Annotated[str | None, typer.Option(
        "--scenario", "-s", help="Built-in scenario (default paper-5.2).")] = None,
    set_: SetOption = None,
    csv: Annotated[Path | None, typer.Option(help="Also write the table as CSV.")] = None,
) -> None:
    """Run a scenario under every sampling law and print a table of the outcomes."""
    from adaptarm.fileio import check_output_file

    try:
        cfg = load_config(config, scenario or ("paper-5.2" if config is None else None),
                          set_ or [])
        if csv is not None:
            check_output_file(csv, option="--csv")
    except ValueError as exc:
        fail(exc)
    from adaptarm.experiments.laws import LAW_ORDER, compare_laws

    with progress_bar(f"{cfg.name}: laws", len(LAW_ORDER), counts=True) as update, \
            refusals("config"):
        rows = compare_laws(cfg, progress=update)
    smp = cfg.sampling
    j = smp.joint
    title = (f"{cfg.name}: sampling laws, T in [{smp.t_min:g}, {smp.t_max:g}] s, "
             f"C = {smp.c:g}, driving error: " + (f"joint {j}" if smp.error == "joint"
                                                    else "norm"))
    cols = ("law", "samples", "mean T [s]", "ISE [rad^2 s]", f"ISE joint {j} [rad^2 s]",
            f"max |e| joint {j} [rad]", "at T_min", "at T_max", "status")
    cells = [(r["law"], r["samples"], f"{r['mean_period']:.6g}", f"{r['ise']:.3e}",
              f"{r[f'ise_j{j}']:.3e}", f"{r[f'max_abs_error_j{j}']:.4g}",
              f"{r['frac_t_min']:.1%}", f"{r['frac_t_max']:.1%}", r["status"]) for r in rows]
    show(table(title, cols, cells, right=cols[1:-1]))
    if csv is not None:
        import pandas as pd

        from adaptarm.fileio import atomic_file

        try:
            with atomic_file(csv, "w") as f:  # headers with units, as metrics.csv's
                pd.DataFrame(rows).rename(columns=metric_header).to_csv(f, index=False)
        except OSError as exc:
            fail([os_line(exc, f"--csv {csv}", "the file there before, if any, is "
                          "untouched")])
        say(f"wrote {csv}")


def animate(
    runs: Annotated[list[Path], typer.Argument(metavar="RUNS",
                                               help="One or two run.nc files.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="GIF to write (a PNG with --still).")
                   ] = Path("arm.gif"),
    frames: Annotated[int, typer.Option(min=2, max=2000, help="Frames.")] = 60,
    still: Annotated[bool, typer.Option(help="Write one PNG, the last frame.")] = False,
) -> None:
    """Draw the arm moving against its reference (two runs side by side, on one clock)."""
    from adaptarm.animate import animate as draw
    from adaptarm.fileio import check_output_file
    from adaptarm.results import SimulationResult

    problems = []
    if not 1 <= len(runs) <= 2:
        problems.append(f"RUNS: give one or two run.nc files, got {len(runs)}")
    problems += [f"RUNS {p}: is {'a folder' if p.is_dir() else 'not a file'}; allowed: a "
                 "run.nc file" for p in runs if not p.is_file()]
    try:
        check_output_file(out, option="--out", suffixes=(".png",) if still else (".gif",))
    except ValueError as exc:
        problems.append(str(exc))
    if problems:
        fail(problems)
    loaded = []
    for p in runs:
        try:
            loaded.append(SimulationResult.load(p))
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
            fail([f"RUNS {p}: not a readable run record ({type(exc).__name__}: {exc})"])
    try:
        with refusals("RUNS"):
            draw(loaded, out, frames=frames, still=still)  # written atomically
    except OSError as exc:
        fail([os_line(exc, f"--out {out}", "the file there before, if any, is untouched")])
    say(f"wrote {out}")


def register(app: typer.Typer) -> None:
    """Add ``run``, ``laws`` and ``animate`` to ``app``."""
    app.command()(run)
    app.command()(laws)
    app.command()(animate)
