"""The tune file: search space, scenario set, objectives, constraints (validated, frozen).

Every field is documented in its ``description``; unknown keys are rejected, and a
refused file gets one line per problem naming the tune-file field (``search[2].low``).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from adaptarm.sweep.spec import RandomAxis, interval_problem

#: The metric adaptarm tune derives from a run besides ``SimulationResult.metrics``:
#: ``mean_period`` = simulation.duration / n_samples [s] (the computation: samples per
#: simulated second is its inverse). ``peak_torque`` (max |tau| [N m]) is a run metric.
DERIVED = ("mean_period",)

Aggregate = Literal["mean", "median", "quantile", "max", "min", "worst"]
SamplerName = Literal["auto", "tpe", "cmaes", "nsga2", "random"]
StorageName = Literal["journal", "sqlite"]


class Strict(BaseModel):
    """Base of the tune file's sections: frozen, unknown keys and NaN/Inf refused."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class SearchParam(Strict):
    """One searched dimension: a float range (optionally log), an integer range, or choices."""

    field: str | list[str] = Field(description="Dotted config field; a list sets several "
                                   "fields to the same value (e.g. two gains tied).")
    name: str | None = Field(None, description="Name in the study and the tables; default: "
                             "the field (the fields joined by '+').")
    type: Literal["float", "int", "choice"] | None = Field(
        None, description="'float' (low..high), 'int' (low..high, both included) or "
        "'choice' (choices); default: 'choice' when choices are given, else 'float'.")
    low: float | None = Field(None, description="Lower bound (float, int).")
    high: float | None = Field(None, description="Upper bound (float, int), > low.")
    log: bool = Field(False, description="Sample on a log scale (float, int; needs low > 0).")
    step: float | None = Field(None, gt=0, description="Grid step (float, int), > 0; "
                               "not with log.")
    choices: list[str | int | float | bool] | None = Field(
        None, description="The values of a 'choice' dimension (at least one).")

    @property
    def kind(self) -> str:
        """The dimension's type with the default filled in."""
        return self.type or ("choice" if self.choices is not None else "float")

    @property
    def fields(self) -> list[str]:
        """The config fields it sets."""
        return [self.field] if isinstance(self.field, str) else list(self.field)

    @property
    def label(self) -> str:
        """Its name in the study."""
        return self.name or "+".join(self.fields)

    @model_validator(mode="after")
    def _check(self):
        if not self.fields:
            raise ValueError("field: give at least one config field")
        if self.kind == "choice":
            if not self.choices:
                raise ValueError("choices: a 'choice' dimension needs a non-empty list")
            if self.low is not None or self.high is not None:
                raise ValueError("low/high: not used by a 'choice' dimension")
            return self
        if self.choices is not None:
            raise ValueError(f"choices: not used by a {self.kind!r} dimension")
        why = interval_problem(self.low, self.high, what=f"low/high: a {self.kind!r} "
                               "dimension", log=self.log, integer=self.kind == "int")
        if why is not None:
            raise ValueError(f"{self.label}: {why}")
        if self.log and self.step is not None:
            raise ValueError(f"{self.label}: step: not allowed with log = true")
        return self

    def distribution(self):
        """The Optuna distribution."""
        from optuna.distributions import (
            CategoricalDistribution,
            FloatDistribution,
            IntDistribution,
        )

        if self.kind == "choice":
            return CategoricalDistribution(list(self.choices))
        if self.kind == "int":
            return IntDistribution(int(self.low), int(self.high), log=self.log,
                                   step=int(self.step or 1))
        return FloatDistribution(self.low, self.high, log=self.log, step=self.step)


#: A drawn field of the scenario set: the sweep's random axis, the same class.
DrawAxis = RandomAxis


class Scenarios(Strict):
    """The plants every trial is scored on: training draws, and held-out draws."""

    train: int = Field(8, ge=1, le=100_000, description="Training draws: every trial "
                       "of the search runs all of them (the same draws for every trial).")
    holdout: int = Field(0, ge=0, le=100_000, description="Held-out draws: never run "
                         "during the search; the chosen trials are scored on them after it.")
    seed: int | None = Field(None, ge=0, description="Seed of the draws; default: the "
                             "tune's seed. Draw i of a set comes from "
                             "numpy.random.default_rng([seed, set, i]) (set 0: training, "
                             "1: held-out), so neither set depends on the other's size.")
    random: list[DrawAxis] = Field(default_factory=list, description="The drawn fields "
                                   "(none: every draw is the base config).")


class Objective(Strict):
    """One objective: a metric aggregated over the training draws."""

    metric: str = Field(description="A metric of SimulationResult.metrics (ise, iae, "
                        "max_abs_error, final_param_error, n_samples, ise_j2, ...) or "
                        "mean_period, peak_torque, peak_torque_jN.")
    aggregate: Aggregate = Field(
        "mean", description="Over the draws: 'mean', 'median', 'quantile' (level q), "
        "'max', 'min', or 'worst' (max when minimizing, min when maximizing). A draw "
        "that failed (diverged or invalid) counts as the worst possible value.")
    q: float | None = Field(None, gt=0, lt=1, description="Level of 'quantile', in (0, 1).")
    direction: Literal["minimize", "maximize"] = Field("minimize", description="Direction.")

    @model_validator(mode="after")
    def _check(self):
        if (self.aggregate == "quantile") != (self.q is not None):
            raise ValueError("q: give q exactly when aggregate = 'quantile'")
        return self

    @property
    def label(self) -> str:
        """Column name, e.g. ``mean(ise)``, ``q0.9(ise)``."""
        agg = f"q{self.q:g}" if self.aggregate == "quantile" else self.aggregate
        return f"{agg}({self.metric})"


class Constraint(Strict):
    """A constraint: a metric aggregated over the draws that ran ok, against a limit."""

    metric: str = Field(description="A metric, as in an objective.")
    aggregate: Aggregate = Field("worst", description="As in an objective; 'worst' is "
                                 "max against a max limit, min against a min limit.")
    q: float | None = Field(None, gt=0, lt=1, description="Level of 'quantile', in (0, 1).")
    max: float | None = Field(None, description="Upper limit: feasible when the "
                              "aggregate <= max.")
    min: float | None = Field(None, description="Lower limit: feasible when the "
                              "aggregate >= min.")

    @model_validator(mode="after")
    def _check(self):
        if (self.max is None) == (self.min is None):
            raise ValueError("max/min: give exactly one limit")
        if (self.aggregate == "quantile") != (self.q is not None):
            raise ValueError("q: give q exactly when aggregate = 'quantile'")
        return self

    @property
    def label(self) -> str:
        """E.g. ``max(peak_torque) <= 200``."""
        agg = f"q{self.q:g}" if self.aggregate == "quantile" else self.aggregate
        if agg == "worst":
            agg = "max" if self.max is not None else "min"
        return f"{agg}({self.metric}) " + (f"<= {self.max:g}" if self.max is not None
                                            else f">= {self.min:g}")


class TuneSpec(Strict):
    """A tune: base config, fixed changes, search space, scenarios, objectives."""

    base: str | None = Field(None, description="Built-in scenario to start from.")
    config: str | None = Field(None, description="Or a config file (relative to the "
                               "tune file).")
    seed: int = Field(0, ge=0, lt=2**32, description="Seed of the sampler (and default of "
                      "the draws' seed): the same file and seed give the same study.")
    trials: int = Field(50, ge=1, le=1_000_000, description="Trials of the search "
                        "(--trials overrides; a larger budget extends the same study).")
    sampler: SamplerName = Field(
        "auto", description="Optuna sampler: 'tpe', 'cmaes' (one objective), 'nsga2', "
        "'random'; 'auto': TPE for one objective, NSGA-II for several.")
    startup_trials: int = Field(10, ge=1, description="Random trials before TPE or "
                                "CMA-ES model the results.")
    population: int | None = Field(None, ge=2, description="Population of NSGA-II and "
                                   "CMA-ES; default: Optuna's (50, and CMA-ES's rule).")
    multivariate: bool = Field(False, description="TPE: model the dimensions jointly.")
    batch: int = Field(1, ge=1, le=4096, description="Trials asked together and "
                       "evaluated in parallel (on Dask with --dask-local/--scheduler); "
                       "part of the study's definition, so the same file gives the same "
                       "study wherever it runs.")
    storage: StorageName = Field(
        "journal", description="Study storage in the output folder: Optuna's journal file "
        "(study.journal) or SQLite (study.db).")
    set: dict[str, object] = Field(default_factory=dict, description="Fixed changes "
                                   "applied to the base before everything else.")
    search: list[SearchParam] = Field(default_factory=list, description="Searched "
                                      "dimensions (none: one evaluation of the fixed "
                                      "config).")
    scenarios: Scenarios = Field(default_factory=Scenarios, description="The scenario set.")
    objective: list[Objective] = Field(min_length=1, description="One objective or several.")
    constraint: list[Constraint] = Field(default_factory=list, description="Constraints.")
    require_ok: bool = Field(True, description="Constraint: status ok on every draw "
                             "(a diverged or invalid draw makes the trial infeasible).")
    holdout_trials: int | Literal["all"] = Field(
        5, description="Trials scored on the held-out draws after the search: the best "
        "N feasible by the training objective (several objectives: the Pareto set, the "
        "first N by the first objective), or 'all'.")

    @model_validator(mode="after")
    def _check(self):
        if (self.base is None) == (self.config is None):
            raise ValueError("base/config: give exactly one of base (a scenario) or "
                             "config (a file)")
        if self.sampler == "cmaes" and len(self.objective) > 1:
            raise ValueError("sampler: 'cmaes' takes one objective; allowed for several: "
                             "'nsga2', 'tpe', 'random'")
        labels = [p.label for p in self.search]
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise ValueError(f"search: names {dup} appear twice; give each a distinct name")
        searched = {f for p in self.search for f in p.fields}
        both = sorted(searched & {a.field for a in self.scenarios.random})
        if both:
            raise ValueError(f"scenarios.random: {both} are searched too; a field is "
                             "either a design parameter or part of the scenario")
        if isinstance(self.holdout_trials, int) and self.holdout_trials < 1:
            raise ValueError("holdout_trials: allowed: an integer >= 1 or 'all'")
        return self

    @property
    def sampler_name(self) -> str:
        """The sampler with 'auto' resolved."""
        if self.sampler != "auto":
            return self.sampler
        return "tpe" if len(self.objective) == 1 else "nsga2"

    def metrics_used(self) -> set[str]:
        """Every metric named by an objective or a constraint."""
        return {o.metric for o in self.objective} | {c.metric for c in self.constraint}
