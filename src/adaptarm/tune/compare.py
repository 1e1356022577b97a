r"""``adaptarm compare``: controller families tuned at equal effort, scored on held-out plants.

A compare file holds what a tune file holds (seed, budget, sampler, ``[set]``,
``[scenarios]``, one ``[[objective]]``, constraints), shared by every family, and a
list of families::

    [[family]]
    name = "constant c_0"
    set = { "supervisor.parameter" = "none" }
    [[family.search]]
    field = "estimator.c0"
    low = 1.0
    high = 1e8
    log = true

Every family is tuned with the same trial budget on the same training draws (its own
study in ``DIR/families/<name>/``, resumable), then its best trial is scored on the same
held-out draws. A family without ``search`` is scored as it is (computed torque with
the true parameters: the floor).

**Sampling laws against their twins at equal computation.** For a family whose best
config samples adaptively, every held-out draw is run again at fixed periods, everything
else identical (the same tuned supervisor and estimator), twice:

- the twin (:data:`TWIN`): the law's own first period T_0 (an adaptive law takes T_0 at
  k = 0), then the constant period that gives the law's number of samples over the run
  (``sampling.law = "sequence"``); both start alike and do the same computation;
- the variant (:data:`TWIN_MEAN`): a constant period equal to the law's mean period
  (simulation.duration / n_samples) from t = 0; the same number of samples, but its
  first period is not the law's.

The ratio of the ISEs, draw by draw, says whether varying the period beats sampling as
often at a fixed rate. (A family can also be held to the computation of T_0 while it is
tuned, with a constraint ``metric = "mean_period", min = T_0``.)
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
from pydantic import Field, model_validator

from adaptarm.tune.spec import (
    Constraint,
    Objective,
    SamplerName,
    Scenarios,
    SearchParam,
    StorageName,
    Strict,
)

#: TuneSpec fields a compare file shares with every family.
SHARED = ("seed", "trials", "sampler", "startup_trials", "population", "multivariate",
          "batch", "storage", "scenarios", "require_ok")


class Family(Strict):
    """One controller family: its changes and its search space."""

    name: str = Field(min_length=1, max_length=80, description="Name in the tables.")
    base: str | None = Field(None, description="Built-in scenario of this family; default: "
                             "the compare's base.")
    config: str | None = Field(None, description="Or a config file (relative to the file).")
    set: dict[str, object] = Field(default_factory=dict, description="Changes after the "
                                   "compare's [set].")
    search: list[SearchParam] = Field(default_factory=list, description="Searched "
                                      "dimensions (none: scored as it is).")
    constraint: list[Constraint] = Field(default_factory=list, description="Constraints "
                                         "of this family, besides the shared ones.")
    equal_period: bool | None = Field(None, description="Score the fixed-period twins "
                                      "of equal computation (T_0 first, then constant; "
                                      "and the law's mean period from t = 0); default: "
                                      "when the family samples adaptively.")

    @model_validator(mode="after")
    def _one(self):
        if self.base is not None and self.config is not None:
            raise ValueError("base/config: give at most one")
        return self


class CompareSpec(Strict):
    """A comparison: shared tune settings and the families."""

    base: str | None = Field(None, description="Built-in scenario every family starts from.")
    config: str | None = Field(None, description="Or a config file (relative to the file).")
    seed: int = Field(0, ge=0, lt=2**32, description="Seed of the samplers and the draws.")
    trials: int = Field(40, ge=1, le=1_000_000, description="Trial budget of every family.")
    sampler: SamplerName = Field(
        "auto", description="Sampler of every family (as in a tune file).")
    startup_trials: int = Field(10, ge=1, description="As in a tune file.")
    population: int | None = Field(None, ge=2, description="As in a tune file.")
    multivariate: bool = Field(False, description="As in a tune file.")
    batch: int = Field(1, ge=1, le=4096, description="As in a tune file.")
    storage: StorageName = Field(
        "journal", description="As in a tune file.")
    set: dict[str, object] = Field(default_factory=dict, description="Changes for every "
                                   "family.")
    scenarios: Scenarios = Field(default_factory=Scenarios, description="The draws every "
                                 "family is tuned and scored on.")
    objective: list[Objective] = Field(min_length=1, max_length=1, description="The one "
                                       "objective every family is tuned for.")
    constraint: list[Constraint] = Field(default_factory=list, description="Constraints of "
                                         "every family.")
    require_ok: bool = Field(True, description="As in a tune file.")
    family: list[Family] = Field(min_length=1, description="The families compared.")

    @model_validator(mode="after")
    def _check(self):
        folder_names([f.name for f in self.family])
        if self.scenarios.holdout < 1:
            raise ValueError("scenarios.holdout: a comparison needs held-out draws (>= 1)")
        return self


def slug(name: str) -> str:
    """A family's folder name: lower case, a-z, 0-9 and '-' only.

    Every run of other characters is one '-', none at the ends: "Slotine-Li" ->
    ``slotine-li``, "constant c_0" -> ``constant-c-0``, '.' and '..' -> ''.
    """
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def folder_names(names: list[str]) -> list[str]:
    """The families' folder names (:func:`slug`), each its own and inside ``families/``.

    Raises
    ------
    ValueError
        One line: a name with a control character (ESC, NUL, a newline...), one with no
        letter or digit (``''``, ``'.'``, ``'..'``), or two names whose folders would be
        one (``"A B"`` and ``"a-b"``), naming both.
    """
    seen: dict[str, int] = {}
    for i, name in enumerate(names):
        if not name.isprintable():  # a label of tables and figures, printed as it is
            raise ValueError(f"family[{i}].name {name!r}: holds a control character; "
                             "allowed: printable text")
        folder = slug(name)
        if not folder:
            raise ValueError(f"family[{i}].name {name!r}: names no folder (its folder name "
                             "keeps a-z, 0-9 and '-'); allowed: a name with a letter or digit")
        if folder in seen:
            j = seen[folder]
            raise ValueError(f"family[{i}].name {name!r}: its folder families/{folder} is "
                             f"also family[{j}]'s ({names[j]!r}); allowed: names that differ "
                             "in their letters or digits")
        seen[folder] = i
    return list(seen)


def family_specs(spec: CompareSpec, where: Path) -> list[tuple]:
    """Per family ``(family, tune spec, its JSON text, base config)``; errors name it.

    Raises
    ------
    ValueError
        With one readable line per problem in ``args[0]``.
    """
    from adaptarm.tune.load import parse_tune

    out, problems = [], []
    for i, fam in enumerate(spec.family):
        data = {k: getattr(spec, k) for k in SHARED}
        data["scenarios"] = spec.scenarios.model_dump()
        if fam.base or fam.config:
            data["base" if fam.base else "config"] = fam.base or fam.config
        else:
            data["base" if spec.base else "config"] = spec.base or spec.config
        data["set"] = {**spec.set, **fam.set}
        data["search"] = [p.model_dump(exclude_none=True) for p in fam.search]
        data["objective"] = [o.model_dump(exclude_none=True) for o in spec.objective]
        data["constraint"] = [c.model_dump(exclude_none=True)
                              for c in [*spec.constraint, *fam.constraint]]
        data["holdout_trials"] = 1
        try:
            tspec, base = parse_tune(data, where)
        except ValueError as exc:
            problems += [f"family[{i}] ({fam.name}): {line}" for line in exc.args[0]]
            continue
        out.append((fam, tspec, json.dumps(data, sort_keys=True, default=str), base))
    if problems:
        raise ValueError(problems)
    return out


def load_compare(path, *, trials: int | None = None):
    """Read a compare file: ``(spec, families)``; errors name the field.

    ``trials`` (the CLI's ``--trials``) replaces the file's budget.

    Raises
    ------
    ValueError
        With one readable line per problem in ``args[0]``.
    """
    from adaptarm.config import readable_errors
    from adaptarm.fileio import parse_toml, read_text_file
    from adaptarm.tune.load import field_line

    path = Path(path)
    data = parse_toml(read_text_file(path, "COMPARE"), f"COMPARE {path}")
    if trials is not None:
        if trials < 1:
            raise ValueError([f"--trials {trials}: allowed: >= 1"])
        data["trials"] = trials
    try:
        spec = CompareSpec.model_validate(data)
    except ValueError as exc:
        raise ValueError([field_line(x) for x in readable_errors(exc)]) from None
    if spec.base is not None and spec.config is not None:
        raise ValueError(["base/config: give at most one of base (a scenario) or config"])
    if spec.base is None and spec.config is None and not all(
            f.base or f.config for f in spec.family):
        raise ValueError(["base/config: give one of base (a scenario) or config, or one "
                          "per family"])
    return spec, family_specs(spec, path.parent)


def run_compare(path, out_dir, *, trials: int | None = None, scheduler=None, dask_local=None,
                progress=None, require_tls: bool = False) -> dict:
    """Tune every family of the compare file at ``path`` and score it on held-out draws.

    Parameters
    ----------
    path : path
        The compare file.
    out_dir : path
        Output folder (new, empty, or this comparison's: rerunning resumes).
    trials : int, optional
        Budget of every family, replacing the file's.
    scheduler, dask_local, require_tls : optional
        As for :func:`adaptarm.tune.run_tune`.
    progress : callable, optional
        ``progress(done, total, family)``: trials done over all families.

    Returns
    -------
    dict
        ``table`` (a row per family), ``per_draw`` (held-out rows), ``files``,
        ``spec``.
    """
    from adaptarm.ownership import owned
    from adaptarm.tune.compare_out import check_compare_dir, summarize
    from adaptarm.tune.run import checked_cluster

    spec, fams = load_compare(path, trials=trials)
    scheduler = checked_cluster(scheduler, dask_local, require_tls)
    where = {"scheduler": scheduler, "dask_local": dask_local, "require_tls": require_tls}
    with owned(out_dir, "compare", what="the comparison") as out:
        check_compare_dir(out, fams)
        totals = [t.trials if t.search else 1 for _, t, _, _ in fams]
        results = []
        for k, fam_spec in enumerate(fams):
            before = sum(totals[:k])

            def prog(done, total, before=before, name=fam_spec[0].name):
                if progress is not None:
                    progress(before + done, sum(totals), name)

            results.append(_family(fam_spec, out, prog, where))
        return summarize(spec, results, out)


def _family(fam_spec, out: Path, progress, where: dict) -> tuple:
    """Tune one family in ``out/families/<slug>``, holding that folder; its twins too.

    ``where``: the checked cluster options (``scheduler``, ``dask_local``,
    ``require_tls``).
    """
    from adaptarm.ownership import owned
    from adaptarm.tune.run import tune_held

    fam, tspec, text, base = fam_spec
    with owned(out / "families" / slug(fam.name), "tune", option="family folder",
               what="the family's study") as fdir:
        res = tune_held(tspec, text, base, fdir, progress=progress, **where)
        twins = None
        if res["best"] is not None and _wants_twin(fam, tspec, base, res["best"]):
            twins = equal_period_twins(tspec, base, res, fdir, **where)
    return fam, tspec, base, res, twins


def _wants_twin(fam, tspec, base, best) -> bool:
    from adaptarm.tune.outputs import best_config

    if fam.equal_period is not None:
        return fam.equal_period
    return best_config(tspec, base, best).sampling.adaptive


#: The twin that starts as the law does: T_0 first, then the constant period of the
#: law's sample count (the cache key of its rows in ``twins.parquet``).
TWIN = "T_0 first, then constant"
#: The variant: the law's mean period from t = 0.
TWIN_MEAN = "constant from t = 0"


def twin_changes(kind: str, t0: float, duration: float, n_samples) -> dict:
    """Config changes of a twin of a law run that took ``n_samples`` samples.

    :data:`TWIN`: periods ``[T_0, T_c, ..., T_c]`` (n_samples of them) with ``T_c`` a
    hair above ``(duration - T_0) / (n_samples - 1)``, so that the run takes exactly
    ``n_samples`` samples, the first T_0 long as the law's. :data:`TWIN_MEAN`: a constant
    period a hair above ``duration / n_samples``. Without a sample count (a run that
    failed before it reported one), both sample at T_0.
    """
    fixed = {"sampling.schedule": "none"}
    n = int(n_samples) if n_samples else 0
    if kind == TWIN_MEAN:
        period = float(np.clip(duration / n * (1 + 1e-9), 1e-6, 1.0)) if n else t0
        return {**fixed, "sampling.law": "constant", "sampling.t0": period}
    if kind != TWIN:
        raise ValueError(f"twin {kind!r}; allowed: {TWIN!r} or {TWIN_MEAN!r}")
    if n < 2:
        return {**fixed, "sampling.law": "constant", "sampling.t0": t0}
    held = float(np.clip((duration - t0) / (n - 1) * (1 + 1e-9), 1e-6, 1.0))
    return {**fixed, "sampling.law": "sequence", "sampling.t0": t0,
            "sampling.periods": [t0] + [held] * (n - 1)}


def equal_period_twins(tspec, base, res, fdir: Path, *, scheduler=None, dask_local=None,
                       require_tls: bool = False) -> dict:
    """Held-out rows of the best config's twins (:data:`TWIN`, :data:`TWIN_MEAN`), per draw.

    Returns ``{twin kind: rows}``; each row adds ``twin_first_period`` and
    ``twin_period`` (the held period) [s] to the run's metrics.

    Cached in ``fdir/twins.parquet``, keyed to the best trial (its ``trial`` column) and
    to the twin definitions (its ``twin`` column): when the best changes (a larger
    ``--trials``), or the file comes from another definition of the twins, they are run
    again.
    """
    import pandas as pd

    from adaptarm.tune.evaluate import HOLDOUT, draw_ids, param_changes
    from adaptarm.tune.outputs import read_cache, write_table
    from adaptarm.tune.study import Evaluator

    path = fdir / "twins.parquet"
    best, kinds, ids = res["best"], (TWIN, TWIN_MEAN), draw_ids(tspec, HOLDOUT)
    df = read_cache(path, ("draw", "trial", "twin"))
    if df is not None and set(df["trial"]) == {best.number} and \
            list(df["twin"]) == [k for k in kinds for _ in ids] and \
            list(df["draw"]) == ids * len(kinds):
        return {k: [{c: v for c, v in r.items() if not (isinstance(v, float) and v != v)}
                    for r in df[df["twin"] == k].drop(columns=["draw", "trial", "twin"])
                    .to_dict("records")] for k in kinds}
    law_rows = res["holdout_rows"][best.number]
    cfg = base.with_changes(param_changes(tspec, best.params))
    duration, t0 = cfg.simulation.duration, cfg.sampling.t0
    extra = {k: [twin_changes(k, t0, duration, r.get("n_samples")) for r in law_rows]
             for k in kinds}
    ev = Evaluator(tspec, base, fdir, scheduler=scheduler, dask_local=dask_local,
                   require_tls=require_tls)
    try:  # one batch: the design once per twin, its extra changes design-major
        rows = ev.run([(best.number, param_changes(tspec, best.params))] * len(kinds),
                      HOLDOUT, "holdout-twins", extra=[x for k in kinds for x in extra[k]])
        out = dict(zip(kinds, rows, strict=True))
    finally:
        ev.close()
    for k in kinds:
        for r, ch in zip(out[k], extra[k], strict=True):
            periods = ch.get("sampling.periods") or [ch["sampling.t0"]]
            r.update(twin_first_period=periods[0], twin_period=periods[-1])
    df = pd.DataFrame([{"draw": i, "trial": best.number, "twin": k, **r}
                       for k in kinds for i, r in zip(ids, out[k], strict=True)])
    write_table(df, path)
    return out
