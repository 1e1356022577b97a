"""``adaptarm sweep`` and ``sweep-plot``."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.common import LocalOption, RequireTlsOption, SchedulerOption, cluster_address
from adaptarm.cli.output import fail, os_line, progress_bar, say, show, table, warn

#: Exit status of a sweep that finished with failed chunks.
EXIT_FAILED_CHUNKS = 4


def _dry_run(sweep_file: Path, out: Path, address, dask_local, require_tls) -> None:
    from adaptarm.sweep.calibrate import estimate
    from adaptarm.sweep.chunk import spec_hash
    from adaptarm.sweep.load import load_spec
    from adaptarm.sweep.store import read_meta

    t0 = time.perf_counter()
    try:
        spec, text, base = load_spec(sweep_file)
        if out.exists() and not out.is_dir():
            raise ValueError([f"--out {out}: is a file; allowed: a folder (created if "
                              "missing)"])
        meta = read_meta(out) if out.is_dir() else None
    except ValueError as exc:
        fail(exc)
    t_load = time.perf_counter() - t0
    resume = ""
    if meta is not None:
        if meta["hash"] != spec_hash(text):
            fail([f"--out {out}: holds the results of a different sweep file; use another "
                  "folder"])
        if (out / "parts").is_dir():
            resume = f"; {len(_done(out, spec))} of {spec.n_chunks} chunks already in {out}"
    workers = dask_local
    if address:
        from adaptarm.sweep.cluster import connect

        try:
            client, _ = connect(scheduler=address, dask_local=None, require_tls=require_tls)
        except ValueError as exc:
            fail(exc)
        workers = sum(client.nthreads().values())
        client.close()
    est = estimate(spec, text, base, workers=workers, local_cluster=dask_local is not None)
    where = f"{workers} Dask worker{'s' * (workers != 1)}" if workers else "this machine"
    say(f"{spec.n_runs} runs in {spec.n_chunks} chunks of {spec.chunk}{resume}; estimated "
        f"{_seconds(est['seconds'] + t_load)} s on {where} (calibrated on {est['calibrated']} "
        f"runs here: {est['run_s'] * 1e3:.3g} ms a run, loading {est['load_s']:.1f} s)")
    if est["load_s"] > 5:
        say(f"(loading took {est['load_s']:.0f} s: the compiled loop was built here, once, "
            "and is cached now; the sweep itself should take about "
            f"{est['seconds'] - est['load_s'] + t_load:.1f} s)")
    if est["invalid"]:
        warn(f"{est['invalid']} of {est['sampled']} sampled runs have an invalid config "
             "(a combination of axis values): their rows will say why")


def _seconds(s: float) -> str:
    """Seconds to 0.01 s below 10 s (a 0.35 s sweep is not "0.3 s"), whole above."""
    return f"{s:.2f}" if s < 10 else f"{s:.0f}"


def _done(out: Path, spec) -> set[int]:
    import re

    pat = re.compile(r"^chunk-(\d+)\.parquet$")
    return {int(m.group(1)) for p in (out / "parts").iterdir()
            if (m := pat.match(p.name)) and int(m.group(1)) < spec.n_chunks}


def sweep(
    sweep_file: Annotated[Path, typer.Argument(metavar="SWEEP", help="Sweep file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("sweep-out"),
    scheduler: SchedulerOption = None,
    dask_local: LocalOption = None,
    require_tls: RequireTlsOption = False,
    keep: Annotated[str | None, typer.Option(
        help="Save the full record of some runs: best:K (lowest ISE).")] = None,
    dry_run: Annotated[bool, typer.Option(
        help="Check everything, print the run count and a time estimate (from a short "
             "calibration run here); write nothing.")] = False,
) -> None:
    """Run a sweep (grids, Monte Carlo) into DIR/metrics.parquet; rerun to resume.

    Exit status 4: the sweep finished, but some chunks failed (their rows say why);
    rerun the same command to retry them.
    """
    from adaptarm.sweep.runner import run_sweep

    address = cluster_address(scheduler, dask_local, require_tls)
    if dry_run:
        _dry_run(sweep_file, out, address, dask_local, require_tls)
        return
    try:
        with progress_bar("sweep", 1, counts=True) as update:
            try:
                summary = run_sweep(sweep_file, out, scheduler=address,
                                    dask_local=dask_local, keep=keep, progress=update,
                                    require_tls=require_tls)
            except ValueError as exc:
                fail(exc)
            except OSError as exc:  # the disk filled up, a folder vanished: what landed stays
                fail([os_line(exc, f"--out {out}", "the chunks already written are kept: "
                              "rerun the same command to resume")])
    except KeyboardInterrupt:
        warn(f"interrupted: the chunks already written to {out} are kept; rerun the same "
             "command to resume")
        raise
    for note in summary["notes"]:
        warn(note)
    _report(summary, out)
    failed = summary["table"] is not None and "status" in summary["table"] and \
        summary["table"]["status"].astype(str).str.startswith("failed").any()
    if failed:
        raise typer.Exit(code=EXIT_FAILED_CHUNKS)


def _report(summary: dict, out: Path) -> None:
    df = summary["table"]
    say(f"{summary['runs']} runs ({summary['computed']} chunks computed now) -> "
        f"{out / 'metrics.parquet'}")
    if df is not None and "status" in df:
        counts = df["status"].astype(str).value_counts()
        show(table("Runs by status", ("status", "runs"), counts.items(), right=("runs",)))
        ok = df[df["status"] == "ok"]
        rows = []
        for metric, unit in (("ise", "rad^2 s"), ("max_abs_error", "rad"),
                             ("final_param_error", "rel.")):
            if metric in ok and len(ok) and ok[metric].notna().any():
                row = ok.loc[ok[metric].idxmin()]
                rows.append((f"{metric} [{unit}]", int(row["run_id"]), f"{row[metric]:.4g}"))
        show(table("Best runs", ("metric", "run_id", "value"), rows,
                   right=("run_id", "value")))
    if summary["kept"]:
        say(f"kept the full record of runs {summary['kept']} in {out / 'runs'}")


def sweep_plot(
    out: Annotated[Path, typer.Argument(metavar="DIR", help="A sweep's output folder.")],
    metric: Annotated[str, typer.Option(help="Metric column to plot.")] = "ise",
    axes: Annotated[str | None, typer.Option(
        help="Two grid fields for the heat map, FIELD1,FIELD2 (with more than two axes; "
             "the others are averaged).")] = None,
) -> None:
    """Heat maps (grid axes), line plots (one axis) and box plots (draws) of a sweep, as PNG."""
    from adaptarm.sweep.figures import plot

    pair = None
    if axes is not None:
        pair = tuple(a.strip() for a in axes.split(","))
        if len(pair) != 2:
            fail([f"--axes {axes!r}: expected two grid fields, FIELD1,FIELD2"])
    if not (out / "metrics.parquet").is_file() or not (out / "sweep.json").is_file():
        fail([f"DIR {out}: holds no finished sweep (metrics.parquet, sweep.json)"])
    try:
        paths = plot(out, metric, axes=pair)
    except ValueError as exc:
        fail(exc)
    except OSError as exc:
        fail([os_line(exc, f"DIR {out}", "the sweep's tables and the figures written "
                      "before are untouched")])
    for p in paths:
        say(f"wrote {p}")


def register(app: typer.Typer) -> None:
    """Add ``sweep`` and ``sweep-plot`` to ``app``."""
    app.command()(sweep)
    app.command("sweep-plot")(sweep_plot)
