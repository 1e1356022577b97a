"""``adaptarm tune``: search, held-out scores, outputs (resumable end to end)."""

from __future__ import annotations

import time
from pathlib import Path

from adaptarm.tune.evaluate import HOLDOUT, draw_ids, param_changes
from adaptarm.tune.evaluate import score as score_rows
from adaptarm.tune.folder import drop_partial_line
from adaptarm.tune.outputs import (
    figures,
    importances,
    markdown,
    read_cache,
    summary_rows,
    trials_table,
    write_best,
    write_table,
)
from adaptarm.tune.study import (
    Evaluator,
    check_out_dir,
    ranked,
    search,
    study_hash,
)


def run_tune(path, out_dir, *, trials: int | None = None, scheduler: str | None = None,
             dask_local: int | None = None, progress=None, on_trial=None,
             require_tls: bool = False) -> dict:
    """Run (or resume) the tune file at ``path`` into ``out_dir``.

    Parameters
    ----------
    path : path
        The tune file (format in :mod:`adaptarm.tune`).
    out_dir : path
        Output folder: new, empty, or this tune's (rerunning resumes).
    trials : int, optional
        Budget replacing the file's ``trials``.
    scheduler : str, optional
        Address of a running Dask scheduler (trials of a batch run as tasks there; its
        workers run the pickled tasks: see :mod:`adaptarm.sweep.cluster`).
    dask_local : int, optional
        Start a local Dask cluster of this many single-threaded workers.
    progress : callable, optional
        ``progress(done, total)`` in trials.
    on_trial : callable, optional
        ``on_trial(number, score, best_value)`` after each scored trial.
    require_tls : bool
        Refuse a scheduler address that is not ``tls://``.

    Returns
    -------
    dict
        See :func:`tune_spec`.

    Raises
    ------
    ValueError
        A bad tune file or output folder (readable lines in ``args[0]``).
    """
    from adaptarm.tune.load import load_tune

    spec, text, base = load_tune(path, trials=trials)
    return tune_spec(spec, text, base, Path(out_dir), scheduler=scheduler,
                     dask_local=dask_local, progress=progress, on_trial=on_trial,
                     require_tls=require_tls)


def tune_spec(spec, text: str, base, out: Path, *, scheduler=None, dask_local=None,
              progress=None, on_trial=None, require_tls: bool = False) -> dict:
    """Run a validated tune (``spec``, its file ``text``, its ``base`` config) into ``out``.

    The folder is held for the whole tune (:func:`adaptarm.ownership.owned`): a second
    writer is refused, naming this one; a folder with other files or links is refused;
    what a killed tune left (its lock, temporary files, a cut last line) is cleared.

    Returns
    -------
    dict
        ``best`` (the best feasible trial, or None), ``best_holdout`` (its held-out
        score), ``holdout`` (trial -> held-out score), ``holdout_rows`` (trial -> per-draw
        rows), ``table`` (trials DataFrame), ``importances``, ``params`` and
        ``objectives`` (the summary's rows), ``files``, ``computed`` (trials scored now),
        ``timing``: ``total_s``, ``batch_s`` (in simulate_batch), ``ask_s`` (in the
        sampler), ``search_s`` (the search loop, from the start) and ``search_batch_s``
        (its part in simulate_batch).
    """
    from adaptarm.ownership import owned

    address = checked_cluster(scheduler, dask_local, require_tls)
    with owned(out, "tune", what="the study") as held:
        return tune_held(spec, text, base, held, scheduler=address, dask_local=dask_local,
                         require_tls=require_tls, progress=progress, on_trial=on_trial)


def checked_cluster(scheduler, dask_local, require_tls: bool) -> str | None:
    """The checked scheduler address (None: local processes), its scheduler answering.

    Called before the output folder is taken: nothing is written for a bad address.

    Raises
    ------
    ValueError
        One line (in ``args[0]``, as the tune's other refusals) naming the option or
        the address that does not answer.
    """
    from adaptarm.sweep.cluster import probe
    from adaptarm.sweep.runner import check_cluster_options

    try:
        address = check_cluster_options(scheduler, dask_local, require_tls)
        if address is not None:
            probe(address, require_tls=require_tls)
    except ValueError as exc:
        raise ValueError([str(exc)]) from None
    return address


def tune_held(spec, text: str, base, out: Path, *, scheduler=None, dask_local=None,
              require_tls: bool = False, progress=None, on_trial=None) -> dict:
    """:func:`tune_spec` in a folder this process holds (:func:`adaptarm.ownership.owned`).

    The cluster options are checked already (:func:`tune_spec`, :func:`run_compare`).
    """
    t_start = time.perf_counter()
    check_out_dir(out, study_hash(spec, base), text)
    drop_partial_line(out / "evaluations.jsonl")
    evaluator = Evaluator(spec, base, out, scheduler=scheduler, dask_local=dask_local,
                          require_tls=require_tls)
    try:
        found = search(spec, base, out, evaluator, progress=progress, on_trial=on_trial)
        search_s, search_batch_s = time.perf_counter() - t_start, evaluator.batch_s
        trials = found["trials"]
        order = ranked(spec, trials)
        chosen = order if spec.holdout_trials == "all" else order[:spec.holdout_trials]
        holdout, rows = holdout_scores(spec, evaluator, chosen, out)
    finally:
        evaluator.close()
    best = order[0] if order else None
    table = trials_table(spec, trials, holdout)
    write_table(table, out / "trials.parquet")
    files = [out / "trials.parquet"]
    if best is not None:
        write_best(spec, base, best, holdout.get(best.number), out / "best.toml")
        files.append(out / "best.toml")
    imp = importances(spec, trials)
    files += figures(spec, trials, imp, out)
    params, objs = summary_rows(spec, base, best, holdout.get(best.number) if best else None,
                                imp)
    write_summary(spec, best, len(trials), params, objs, out / "summary.md")
    files.append(out / "summary.md")
    return {"best": best, "best_holdout": holdout.get(best.number) if best else None,
            "holdout": holdout, "holdout_rows": rows, "table": table, "importances": imp,
            "params": params, "objectives": objs, "files": files,
            "computed": found["computed"], "n_trials": len(trials),
            "n_feasible": sum(1 for t in trials if t.user_attrs["feasible"]),
            "timing": {"total_s": time.perf_counter() - t_start,
                       "batch_s": evaluator.batch_s, "ask_s": found["ask_s"],
                       "search_s": search_s, "search_batch_s": search_batch_s}}


def holdout_scores(spec, evaluator, chosen, out: Path) -> tuple[dict, dict]:
    """Score ``chosen`` trials on the held-out draws (cached in ``holdout.parquet``).

    Runs only after the search; what it computes never reaches the study.
    """
    import pandas as pd

    if spec.scenarios.holdout == 0 or not chosen:
        return {}, {}
    path = out / "holdout.parquet"
    cached = read_cache(path, ("trial", "draw"))
    have = set(cached["trial"].astype(int)) if cached is not None else set()
    todo = [t for t in chosen if t.number not in have]
    frames = [cached] if cached is not None else []
    if todo:
        rows = evaluator.run([(t.number, param_changes(spec, t.params)) for t in todo],
                             HOLDOUT, "holdout")
        ids = draw_ids(spec, HOLDOUT)
        for t, r in zip(todo, rows, strict=True):
            frames.append(pd.DataFrame([{"trial": t.number, "draw": i, **x}
                                        for i, x in zip(ids, r, strict=True)]))
        df = pd.concat(frames, ignore_index=True).sort_values(["trial", "draw"])
        write_table(df.reset_index(drop=True), path)
    else:
        df = cached
    per, scores = {}, {}
    for t in chosen:
        sub = df[df["trial"] == t.number].sort_values("draw")
        recs = [{k: v for k, v in r.items() if not _missing(v)} for r in
                sub.drop(columns=["trial", "draw"]).to_dict("records")]
        per[t.number] = recs
        scores[t.number] = score_rows(spec, recs)
    return scores, per


def _missing(v) -> bool:
    return isinstance(v, float) and v != v  # NaN from the union of columns


def write_summary(spec, best, n_trials: int, params, objs, path: Path) -> None:
    """``summary.md``: the best trial's parameters and its training/held-out scores."""
    from adaptarm.fileio import write_text

    head = (f"Best trial: {best.number} of {n_trials} (feasible, by the training "
            "objective)" if best is not None else f"No feasible trial among {n_trials}")
    text = (f"# Tune summary\n\n{head}; {spec.scenarios.train} training draws, "
            f"{spec.scenarios.holdout} held-out draws, sampler {spec.sampler_name}, "
            f"seed {spec.seed}.\n\n"
            + markdown(["parameter", "base value", "tuned value", "importance"], params)
            + "\n\n" + markdown(["objective", "training", "held-out"], objs) + "\n")
    write_text(path, text)
