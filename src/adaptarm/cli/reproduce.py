"""``adaptarm reproduce``: the paper, end to end."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.output import fail, os_line, progress_bar, say, show, table

KEY_RUNS = ("5.1-unsupervised", "5.1-supervised-text", "5.1-craig", "5.1-slotine-li",
            "5.2-unsupervised", "5.2-fixed-period", "5.2-adaptive", "5.2-lambda")


def reproduce(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path(
        "adaptarm-results"),
    quick: Annotated[bool, typer.Option(
        help="A check, not the reproduction: every run cut to 0.6 s (just past t_f), no SVG "
             "copies of the figures, a 6-frame animation; the report says so.")] = False,
) -> None:
    """Run every experiment of the paper; write figures, metrics.csv, runs/ and report.html."""
    from adaptarm.experiments.paper import all_runs
    from adaptarm.experiments.reproduce import reproduce as run_reproduce
    from adaptarm.fileio import check_output_dir

    try:
        check_output_dir(out, option="--out")
    except ValueError as exc:
        fail(exc)
    runs = all_runs()
    with progress_bar("reproducing", len(runs), counts=True) as update:
        def progress(done, total):
            update(done, total)
            if done < len(runs):
                update.label(f"reproducing: {runs[done].id}")

        try:
            summary = run_reproduce(out, quick=quick, progress=progress)
        except ValueError as exc:  # the folder: another writer, other files, a link
            fail(exc)
        except OSError as exc:
            fail([os_line(exc, f"--out {out}", "the files written before it are kept, "
                          "whole (every file is written atomically)")])
    show(table("The paper's claims (details in report.html)", ("claim", "verdict"),
               ((c["claim"], c["verdict"]) for c in summary["claims"])))
    res = summary["results"]
    rows = []
    for rid in KEY_RUNS:
        if rid in res:
            m = res[rid].metrics
            rows.append((rid, f"{m['ise']:.3e}", f"{m['max_abs_error']:.4g}",
                         f"{m['final_param_error']:.2e}", m["status"]))
    cols = ("run", "ISE [rad^2 s]", "max |e| [rad]", "final param. error [rel.]", "status")
    show(table("Key runs", cols, rows, right=cols[1:-1]))
    say(f"wrote {summary['report']} and {len(summary['figures'])} figures, "
        f"{len(res)} runs in {summary['wall_s']:.1f} s")


def register(app: typer.Typer) -> None:
    """Add ``reproduce`` to ``app``."""
    app.command()(reproduce)
