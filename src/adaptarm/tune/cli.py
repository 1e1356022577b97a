"""The ``tune`` and ``compare`` commands; :func:`register` adds them to the ``adaptarm`` app.

Exit status as the rest of the CLI: 0 success, 2 invalid input (one line per problem
naming the field, no traceback). User text is printed literally (no Rich markup, control
characters escaped).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

console = Console(width=None if sys.stdout.isatty() else 120)
err_console = Console(stderr=True, width=None if sys.stderr.isatty() else 120)


def _literal(text: str) -> Text:
    """``text`` as plain Rich text, with control characters escaped."""
    clean = "".join(c if c.isprintable() or c == "\t" else repr(c)[1:-1] for c in str(text))
    return Text(clean)


def _fail(lines: list[str]) -> None:
    for line in lines:
        err_console.print(Text("error: ", style="bold red") + _literal(line))
    raise typer.Exit(code=2)


def _table(title: str, headers: list[str], rows: list[list]) -> Table:
    table = Table(title=_literal(title))
    for i, h in enumerate(headers):
        table.add_column(_literal(h), justify="left" if i == 0 else "right")
    for r in rows:
        table.add_row(*[_literal(str(c)) for c in r])
    return table


def _progress(label: str):
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(TextColumn(f"[bold]{label}"), BarColumn(), MofNCompleteColumn(),
                    TextColumn("{task.fields[best]}"), TimeElapsedColumn(),
                    TimeRemainingColumn(), console=err_console)


def tune(
    tune_file: Annotated[Path, typer.Argument(help="Tune file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("tune-out"),
    trials: Annotated[int | None, typer.Option(
        min=1, help="Trial budget (replaces the file's; a larger one extends the study).")
    ] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="Address of a running Dask scheduler, tcp://HOST:PORT.")] = None,
    dask_local: Annotated[int | None, typer.Option(
        min=1, max=256, help="Start a local Dask cluster of N workers.")] = None,
) -> None:
    """Tune design parameters on Optuna over uncertain plants; rerun to resume."""
    from adaptarm.tune.load import load_tune
    from adaptarm.tune.run import tune_spec

    if scheduler and dask_local:
        _fail(["give either --scheduler or --dask-local, not both"])
    try:
        spec, text, base = load_tune(tune_file, trials=trials)
    except ValueError as exc:
        _fail(exc.args[0])
    if (scheduler or dask_local) and spec.batch == 1:
        err_console.print(_literal("note: batch = 1 in the tune file: trials run one at a "
                                   "time; set batch = N to run N trials at once on Dask"))
    with _progress("tune") as bar:
        task = bar.add_task("tune", total=spec.trials if spec.search else 1, best="")

        def on_trial(number, result, best):
            bar.update(task, best="" if best is None else
                       f"best {spec.objective[0].label} = {best:.4g}")

        try:
            res = tune_spec(spec, text, base, out, scheduler=scheduler, dask_local=dask_local,
                            progress=lambda d, n: bar.update(task, completed=d, total=n),
                            on_trial=on_trial)
        except ValueError as exc:
            bar.stop()
            _fail(exc.args[0])
    best = res["best"]
    title = (f"best trial {best.number} of {res['n_trials']} ({res['n_feasible']} feasible)"
             if best is not None else f"no feasible trial among {res['n_trials']}")
    console.print(_table(title, ["parameter", "base value", "tuned value", "importance"],
                         res["params"]))
    console.print(_table("objectives of the best trial", ["objective", "training",
                                                           "held-out"], res["objectives"]))
    console.print(_literal(f"{res['computed']} trials computed now; wrote "
                           + ", ".join(p.name for p in res["files"]) + f" in {out}"))


def compare(
    compare_file: Annotated[Path, typer.Argument(help="Compare file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path(
        "compare-out"),
    trials: Annotated[int | None, typer.Option(
        min=1, help="Trial budget of every family (replaces the file's).")] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="Address of a running Dask scheduler, tcp://HOST:PORT.")] = None,
    dask_local: Annotated[int | None, typer.Option(
        min=1, max=256, help="Start a local Dask cluster of N workers.")] = None,
) -> None:
    """Tune every controller family at equal effort; score all on the same held-out plants."""
    from adaptarm.tune.compare import load_compare, run_compare

    if scheduler and dask_local:
        _fail(["give either --scheduler or --dask-local, not both"])
    try:
        spec, fams = load_compare(compare_file, trials=trials)
    except ValueError as exc:
        _fail(exc.args[0])
    total = sum(t.trials if t.search else 1 for _, t, _, _ in fams)
    with _progress("compare") as bar:
        task = bar.add_task("compare", total=total, best="")
        try:
            res = run_compare(compare_file, out, trials=trials, scheduler=scheduler,
                              dask_local=dask_local,
                              progress=lambda d, n, name: bar.update(task, completed=d,
                                                                     best=name))
        except ValueError as exc:
            bar.stop()
            _fail(exc.args[0])
    o = spec.objective[0]
    titles = [f"families tuned with {spec.trials} trials x {spec.scenarios.train} training "
              f"draws; {o.label} on {spec.scenarios.holdout} held-out draws",
              "sampling laws against a constant period equal to their mean (per draw)"]
    for title, block in zip(titles, res["markdown"].strip().split("\n\n"), strict=False):
        lines = [ln.strip("|").split("|") for ln in block.splitlines()]
        headers, rows = [h.strip() for h in lines[0]], [[c.strip() for c in r]
                                                        for r in lines[2:]]
        console.print(_table(title, headers, rows))
    console.print(_literal("wrote " + ", ".join(p.name for p in res["files"]) + f" in {out}"))


def register(app: typer.Typer) -> None:
    """Add ``tune`` and ``compare`` to the ``adaptarm`` command line."""
    app.command("tune")(tune)
    app.command("compare")(compare)
