r"""Tuning on Optuna: design parameters scored robustly over uncertain plants.

A tune file (TOML; every field documented in :mod:`adaptarm.tune.spec`)::

    base = "paper-5.2"               # a built-in scenario (or: config = "my.toml")
    seed = 0                         # the same file and seed give the same study
    trials = 200                     # --trials overrides (a larger budget extends it)
    sampler = "auto"                 # tpe | cmaes | nsga2 | random (auto: TPE, NSGA-II)
    [set]                            # fixed changes
    "simulation.duration" = 1.0
    [[search]]                       # any config field, as sweeps name them
    field = "supervisor.c_bar"
    low = 0.1
    high = 9.9
    log = true                       # type "float" (default), "int", or "choice"
    [[search]]
    field = "supervisor.n1"
    type = "int"
    low = 0
    high = 8
    [scenarios]                      # the plants each trial is scored on
    train = 32                       # every trial runs these draws
    holdout = 64                     # never run during the search
    [[scenarios.random]]
    field = "robot.true_values.m1"
    dist = "uniform"                 # uniform | loguniform | normal | integers | choice
    low = 3.7
    high = 5.5
    [[objective]]                    # one or several
    metric = "ise"                   # any metric of SimulationResult.metrics
    aggregate = "mean"               # (peak_torque among them) or mean_period; mean | median |
                                     # quantile (q) | max | min | worst
    [[constraint]]                   # besides "status ok on every draw" (require_ok)
    metric = "peak_torque"
    max = 200.0

A trial's training draws run as one :func:`adaptarm.simulate_batch` call; with
``batch = N`` N trials are asked together and run in parallel (on Dask when asked).
The study lives in the output folder (Optuna journal file or SQLite), so an
interrupted tune resumes with the same command and ends with the same study as an
uninterrupted one (:mod:`adaptarm.tune.study` says why). After the search the best
trials are scored on the held-out draws; ``DIR/evaluations.jsonl`` records which draws
every evaluation ran. Outputs: ``best.toml`` (a config ``adaptarm run`` takes),
``trials.parquet``, ``holdout.parquet``, ``history.png``, ``importances.png``,
``pareto.png`` (several objectives), ``summary.md``. :mod:`adaptarm.tune.compare`
tunes several controller families at equal effort.
"""

from adaptarm.tune.load import load_tune
from adaptarm.tune.run import run_tune, tune_spec
from adaptarm.tune.spec import TuneSpec

__all__ = ["TuneSpec", "load_tune", "run_tune", "tune_spec"]
