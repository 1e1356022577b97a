"""The search: an Optuna study in the output folder, deterministic and resumable.

Determinism. Trial ``n``'s parameters depend only on the file, the seed and the trials
before its batch: each batch is asked from a scratch in-memory copy of the stored
study, with a fresh sampler seeded from ``(seed, n)`` (TPE, NSGA-II and CMA-ES keep
their state in the trials, so a fresh sampler loses nothing). A trial reaches the
stored study only once it is scored, as one complete record (``Study.add_trial``), in
trial order. A tune killed at any point therefore resumes with the same command and
asks, for the trials it lacks, exactly what an uninterrupted tune asks; a larger
``--trials`` extends the same study. Simulations are deterministic, so the scores are
the same too, wherever they run (local cores or Dask).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import numpy as np

from adaptarm.tune.evaluate import TRAIN, draw_ids, draw_values, param_changes, run_configs
from adaptarm.tune.evaluate import score as score_rows

#: Name of the study inside its storage.
STUDY_NAME = "adaptarm-tune"


def _constraints(trial):
    from optuna.samplers._base import _CONSTRAINTS_KEY

    return trial.system_attrs.get(_CONSTRAINTS_KEY, (0.0,))


def quiet_optuna():
    """Optuna's info logging and experimental-feature warnings off (we print our own)."""
    import warnings

    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)


def make_sampler(spec, number: int):
    """The sampler that asks trial ``number`` (seeded from the tune's seed and ``number``)."""
    import optuna

    quiet_optuna()
    seed = int(np.random.SeedSequence([spec.seed, number]).generate_state(1)[0])
    constrained = _constraints if (spec.require_ok or spec.constraint) else None
    name = spec.sampler_name
    if name == "tpe":
        return optuna.samplers.TPESampler(
            seed=seed, n_startup_trials=spec.startup_trials, multivariate=spec.multivariate,
            constant_liar=spec.batch > 1, constraints_func=constrained)
    if name == "cmaes":
        return optuna.samplers.CmaEsSampler(
            seed=seed, n_startup_trials=spec.startup_trials, popsize=spec.population,
            warn_independent_sampling=False)
    if name == "nsga2":
        return optuna.samplers.NSGAIISampler(
            seed=seed, population_size=spec.population or 50, constraints_func=constrained)
    return optuna.samplers.RandomSampler(seed=seed)


def directions(spec) -> list[str]:
    """Optuna directions, one per objective."""
    return [o.direction for o in spec.objective]


def study_hash(spec, base) -> str:
    """Identity of a study: the tune file's content (less the budget) and the base config."""
    data = spec.model_dump(mode="json", exclude={"trials", "holdout_trials"})
    text = json.dumps(data, sort_keys=True) + base.to_toml()
    return hashlib.sha256(text.encode()).hexdigest()


def check_out_dir(out: Path, digest: str, text: str) -> None:
    """Record the study in ``out`` (``tune.json``), or check it is this tune's.

    Call it holding the folder (:func:`adaptarm.ownership.owned`, which refuses a
    folder with other files, links, or another writer).

    Raises
    ------
    ValueError
        When ``out`` holds another tune's study, or a ``tune.json`` that is not one.
    """
    from adaptarm.fileio import write_text
    from adaptarm.tune.folder import read_record

    meta = out / "tune.json"
    if not os.path.lexists(meta):
        write_text(meta, json.dumps({"hash": digest, "tune": text}, indent=1))
        return
    old_hash = read_record(meta, "tune", out)["hash"]
    if old_hash != digest:
        raise ValueError([f"--out {out}: holds the study of a different tune file or "
                          f"base config (sha256 {old_hash[:12]} vs "
                          f"{digest[:12]}); use another folder, or delete this one"])


def open_study(spec, out: Path):
    """The stored study in ``out`` (created when new); call it holding the folder.

    Raises
    ------
    ValueError
        One line naming ``--out`` and the file, when it is not a study Optuna can read
        (garbage in ``study.journal`` or ``study.db``). An ``OSError`` passes.
    """
    import optuna

    quiet_optuna()
    path = out / ("study.db" if spec.storage == "sqlite" else "study.journal")
    try:
        if spec.storage == "sqlite":
            storage = f"sqlite:///{path.resolve()}"
        else:
            from optuna.storages import JournalStorage

            from adaptarm.tune.folder import journal_backend

            storage = JournalStorage(journal_backend(path))
        return optuna.create_study(storage=storage, study_name=STUDY_NAME,
                                   directions=directions(spec), load_if_exists=True)
    except OSError:
        raise
    except Exception as exc:  # noqa: BLE001 - whatever the storage makes of garbage
        first = (str(exc).strip().splitlines() or [""])[0][:120]
        raise ValueError([f"--out {out}: {path} is not a study Optuna can read "
                          f"({type(exc).__name__}: {first}); use another folder, or delete "
                          "that file to start the study over"]) from None


def ask_batch(spec, history: list, start: int, stop: int) -> list[dict]:
    """Ask trials ``start .. stop - 1`` given the first ``start`` scored trials.

    Returns
    -------
    list of dict
        Per trial: ``number``, ``params`` (name -> value), ``distributions``,
        ``system_attrs`` (the sampler's state, kept with the trial).
    """
    import optuna

    if not spec.search:
        return [{"number": n, "params": {}, "distributions": {}, "system_attrs": {}}
                for n in range(start, stop)]
    mem = optuna.create_study(directions=directions(spec), sampler=make_sampler(spec, start))
    mem.add_trials(history[:start])
    asked = []
    for n in range(start, stop):
        mem.sampler = make_sampler(spec, n)
        trial = mem.ask()
        params = {p.label: suggest(trial, p) for p in spec.search}
        frozen = mem.get_trials(deepcopy=False)[-1]
        asked.append({"number": n, "params": params,
                      "distributions": dict(frozen.distributions),
                      "system_attrs": dict(frozen.system_attrs)})
    return asked


def suggest(trial, p):
    """Ask ``trial`` for the value of the search dimension ``p``."""
    if p.kind == "choice":
        return trial.suggest_categorical(p.label, list(p.choices))
    if p.kind == "int":
        return trial.suggest_int(p.label, int(p.low), int(p.high), step=int(p.step or 1),
                                 log=p.log)
    return trial.suggest_float(p.label, p.low, p.high, step=p.step, log=p.log)


def scored_trial(spec, asked: dict, result: dict, draws: list[int]):
    """The complete Optuna trial of a scored design.

    Stored values are the objectives; an infeasible trial stores the worst values
    (+inf when minimizing) so every sampler ranks it last, and keeps its aggregates in
    ``user_attrs["train_values"]``; its violations go where TPE and NSGA-II read them.
    """
    import optuna
    from optuna.samplers._base import _CONSTRAINTS_KEY

    worst = [np.inf if o.direction == "minimize" else -np.inf for o in spec.objective]
    values = result["values"] if result["feasible"] else worst
    values = [w if np.isnan(v) else v for v, w in zip(values, worst, strict=True)]
    return optuna.trial.create_trial(
        state=optuna.trial.TrialState.COMPLETE, values=values, params=asked["params"],
        distributions=asked["distributions"],
        user_attrs={"train_values": [float(v) for v in result["values"]],
                    "violations": result["violations"], "feasible": result["feasible"],
                    "undefined": result["undefined"],
                    "failed": result["failed"], "statuses": result["statuses"],
                    "draw_set": TRAIN, "draws": draws},
        system_attrs={**asked["system_attrs"], _CONSTRAINTS_KEY: result["violations"]})


class Evaluator:
    """Runs designs on a draw set, locally or on Dask; logs every evaluation.

    Every call appends one JSON line per design to ``DIR/evaluations.jsonl``: the phase
    (``search``, ``holdout``), the trial, the draw set and the draw indices it ran.
    """

    def __init__(self, spec, base, out: Path, *, scheduler=None, dask_local=None,
                 require_tls: bool = False):
        self.spec, self.base, self.out = spec, base, out
        self.base_toml = base.to_toml()
        self.client = self.cluster = None
        self.scheduler = scheduler
        self.batch_s = 0.0
        if scheduler or dask_local:
            from adaptarm.sweep.cluster import connect

            try:  # scheduler: as check_address returned it (see tune_spec)
                self.client, self.cluster = connect(scheduler=scheduler,
                                                    dask_local=dask_local,
                                                    require_tls=require_tls)
            except ValueError as exc:
                raise ValueError([str(exc)]) from None

    def close(self) -> None:
        """Close the Dask client and cluster, if any."""
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def log(self, phase: str, trial: int, which: str, draws: list[int]) -> None:
        """Append the record of one evaluation to the log."""
        from adaptarm.fileio import naming

        path = self.out / "evaluations.jsonl"
        line = json.dumps({"phase": phase, "trial": trial, "set": which, "draws": draws})
        try:
            fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT
                         | getattr(os, "O_NOFOLLOW", 0), 0o666)
            with os.fdopen(fd, "a") as f:
                f.write(line + "\n")
        except OSError as exc:
            raise naming(exc, path) from exc

    def run(self, designs: list[tuple[int, dict]], which: str, phase: str,
            extra: list[dict] | None = None) -> list[list[dict]]:
        """Per design ``(trial, config changes)``, the per-draw rows on set ``which``.

        ``extra`` (one dict per design and draw, flattened design-major) adds
        changes to single runs (the equal-period twins of ``compare``).
        """
        ids = draw_ids(self.spec, which)
        drawn = [draw_values(self.spec, which, i) for i in ids]
        per = []
        for d, (trial, changes) in enumerate(designs):
            self.log(phase, trial, which, ids)
            runs = [{**changes, **dv} for dv in drawn]
            if extra is not None:
                runs = [{**r, **extra[d * len(ids) + i]} for i, r in enumerate(runs)]
            per.append(runs)
        t0 = time.perf_counter()
        if self.client is not None:
            rows = self._on_dask(per)
        else:  # one simulate_batch call for the whole batch (each trial's draws in it)
            flat = run_configs(self.base_toml, [r for runs in per for r in runs])
            rows = [flat[i * len(ids):(i + 1) * len(ids)] for i in range(len(per))]
        self.batch_s += time.perf_counter() - t0
        return rows


    def _on_dask(self, per: list[list[dict]]) -> list[list[dict]]:
        """Each design's runs as one task; a cluster that went away is one line."""
        from concurrent.futures import CancelledError

        try:
            futures = [self.client.submit(run_configs, self.base_toml, runs, threads=1,
                                          pure=False) for runs in per]
            return [f.result() for f in futures]
        except (OSError, TimeoutError, CancelledError) as exc:
            where = f"--scheduler {self.scheduler}" if self.scheduler else "--dask-local"
            raise ValueError([f"{where}: the Dask cluster went away ({type(exc).__name__}: "
                              f"{str(exc)[:160]}); the trials already stored are kept: "
                              "rerun the same command to resume"]) from None


def search(spec, base, out: Path, evaluator: Evaluator, *, progress=None,
           on_trial=None) -> dict:
    """Run (or resume) the search until the study holds ``spec.trials`` trials.

    Returns
    -------
    dict
        ``study``, ``trials`` (the first ``spec.trials`` stored trials), ``computed``
        (trials scored now), ``ask_s`` (time in the sampler), ``batch_s``.
    """
    study = open_study(spec, out)
    target = spec.trials if spec.search else 1
    history = _stored(study)
    computed, ask_s = 0, 0.0
    if progress is not None:
        progress(min(len(history), target), target)
    while len(history) < target:
        start = (len(history) // spec.batch) * spec.batch
        stop = min(start + spec.batch, target)
        t0 = time.perf_counter()
        asked = ask_batch(spec, history, start, stop)
        ask_s += time.perf_counter() - t0
        for a, t in zip(asked, history[start:], strict=False):  # part of a batch stored
            if a["params"] != t.params:
                raise RuntimeError(f"trial {a['number']}: the stored parameters differ "
                                   "from the ones asked again; the study is not this "
                                   "tune's")
        todo = asked[len(history) - start:]
        rows = evaluator.run([(a["number"], param_changes(spec, a["params"])) for a in todo],
                             TRAIN, "search")
        for a, r in zip(todo, rows, strict=True):
            result = score_rows(spec, r)
            study.add_trial(scored_trial(spec, a, result, draw_ids(spec, TRAIN)))
            computed += 1
            history = _stored(study)
            if progress is not None:
                progress(len(history), target)
            if on_trial is not None:
                on_trial(a["number"], result, best_value(spec, history))
    return {"study": study, "trials": history[:target], "computed": computed,
            "ask_s": ask_s}


def _stored(study) -> list:
    import optuna

    return study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))


def feasible(trials) -> list:
    """The feasible trials."""
    return [t for t in trials if t.user_attrs.get("feasible")]


def ranked(spec, trials) -> list:
    """Feasible trials, best first: by the first objective (several: the Pareto set first)."""
    good = feasible(trials)
    sign = 1.0 if spec.objective[0].direction == "minimize" else -1.0
    if len(spec.objective) == 1:
        return sorted(good, key=lambda t: (sign * t.values[0], t.number))
    front = set(pareto_numbers(spec, good))
    return sorted(good, key=lambda t: (t.number not in front, sign * t.values[0], t.number))


def pareto_numbers(spec, trials) -> list[int]:
    """Numbers of the non-dominated trials among ``trials`` (all objectives)."""
    signs = np.array([1.0 if o.direction == "minimize" else -1.0 for o in spec.objective])
    pts = np.array([np.array(t.values) * signs for t in trials]).reshape(len(trials), -1)
    keep = []
    for i, p in enumerate(pts):
        dominated = np.any(np.all(pts <= p, axis=1) & np.any(pts < p, axis=1))
        if not dominated:
            keep.append(trials[i].number)
    return keep


def best_value(spec, trials):
    """The best feasible first-objective value so far (None when none is feasible)."""
    good = ranked(spec, trials)
    return good[0].values[0] if good else None
