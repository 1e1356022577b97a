"""``adaptarm tune`` and ``adaptarm compare`` (:mod:`adaptarm.tune`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from adaptarm.cli.common import LocalOption, RequireTlsOption, SchedulerOption, cluster_address
from adaptarm.cli.output import fail, os_line, progress_bar, say, show, table, warn

#: What a refused write in a study's folder leaves there.
KEPT = "the trials already stored there are kept: rerun the same command to resume"


def tune(
    tune_file: Annotated[Path, typer.Argument(help="Tune file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("tune-out"),
    trials: Annotated[int | None, typer.Option(
        min=1, help="Trial budget (replaces the file's; a larger one extends the study).")
    ] = None,
    scheduler: SchedulerOption = None,
    dask_local: LocalOption = None,
    require_tls: RequireTlsOption = False,
) -> None:
    """Tune design parameters on Optuna over uncertain plants; rerun to resume."""
    from adaptarm.tune.load import load_tune
    from adaptarm.tune.run import tune_spec

    try:
        spec, text, base = load_tune(tune_file, trials=trials)
    except ValueError as exc:
        fail(exc)
    address = cluster_address(scheduler, dask_local, require_tls)
    if (scheduler or dask_local) and spec.batch == 1:
        warn("batch = 1 in the tune file: trials run one at a time; set batch = N to run N "
             "trials at once on Dask")
    _say_work([(spec, base)], "tune")
    with progress_bar("tune", spec.trials if spec.search else 1, counts=True) as update:
        def on_trial(number, result, best):
            if best is not None:
                update.label(f"tune: best {spec.objective[0].label} = {best:.4g}")

        try:
            res = tune_spec(spec, text, base, out, scheduler=address, dask_local=dask_local,
                            progress=update, on_trial=on_trial, require_tls=require_tls)
        except ValueError as exc:
            fail(exc)
        except OSError as exc:  # a full disk, a folder made read-only: the study stays
            fail([os_line(exc, f"--out {out}", KEPT)])
    best = res["best"]
    title = (f"best trial {best.number} of {res['n_trials']} ({res['n_feasible']} feasible)"
             if best is not None else f"no feasible trial among {res['n_trials']}")
    show(table(title, ["parameter", "base value", "tuned value", "importance"], res["params"],
               right=["base value", "tuned value", "importance"]))
    show(table("objectives of the best trial", ["objective", "training", "held-out"],
               res["objectives"], right=["training", "held-out"]))
    say(f"{res['computed']} trials computed now; wrote "
        + ", ".join(p.name for p in res["files"]) + f" in {out}")


def _say_work(specs, command: str) -> None:
    """Say the work of a long tune or comparison before it starts; not a short one's.

    Its runs, their samples and the time here (:mod:`adaptarm.tune.work`).
    """
    from adaptarm.tune.work import SAY_ABOVE_S, said, work

    found = [work(s, b) for s, b in specs]
    total = {"runs": sum(w["runs"] for w in found),
             "samples": max(w["samples"] for w in found),
             "seconds": sum(w["seconds"] for w in found)}
    if total["seconds"] > SAY_ABOVE_S:
        say(f"{command}: {said(total)}", stderr=True)


def compare(
    compare_file: Annotated[Path, typer.Argument(help="Compare file (TOML).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path(
        "compare-out"),
    trials: Annotated[int | None, typer.Option(
        min=1, help="Trial budget of every family (replaces the file's).")] = None,
    scheduler: SchedulerOption = None,
    dask_local: LocalOption = None,
    require_tls: RequireTlsOption = False,
) -> None:
    """Tune every controller family at equal effort; score all on the same held-out plants."""
    from adaptarm.tune.compare import load_compare, run_compare

    try:
        spec, fams = load_compare(compare_file, trials=trials)
    except ValueError as exc:
        fail(exc)
    address = cluster_address(scheduler, dask_local, require_tls)
    _say_work([(t, b) for _, t, _, b in fams], "compare")
    total = sum(t.trials if t.search else 1 for _, t, _, _ in fams)
    with progress_bar("compare", total, counts=True) as update:
        def progress(done, of, name):
            update(done, of)
            update.label(f"compare: {name}")

        try:
            res = run_compare(compare_file, out, trials=trials, scheduler=address,
                              dask_local=dask_local, progress=progress,
                              require_tls=require_tls)
        except ValueError as exc:
            fail(exc)
        except OSError as exc:  # a full disk, a folder made read-only: the studies stay
            fail([os_line(exc, f"--out {out}", "the families' trials already stored are "
                          "kept: rerun the same command to resume")])
    o = spec.objective[0]
    titles = [f"families tuned with {spec.trials} trials x {spec.scenarios.train} training "
              f"draws; {o.label} on {spec.scenarios.holdout} held-out draws",
              "sampling laws against their twins: T_0 first, then constant, as many "
              "samples (per draw)",
              "the variant: a constant period at the law's mean from t = 0 (per draw)"]
    blocks = [b for b in res["markdown"].strip().split("\n\n") if b.startswith("|")]
    for title, block in zip(titles, blocks, strict=False):
        lines = [ln.strip("|").split("|") for ln in block.splitlines()]
        headers = [h.strip() for h in lines[0]]
        rows = [[c.strip() for c in r] for r in lines[2:]]
        show(table(title, headers, rows, right=headers[1:]))
    say("wrote " + ", ".join(p.name for p in res["files"]) + f" in {out}")


def register(app: typer.Typer) -> None:
    """Add ``tune`` and ``compare`` to the ``adaptarm`` command line."""
    app.command("tune")(tune)
    app.command("compare")(compare)
