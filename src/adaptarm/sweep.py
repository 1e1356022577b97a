"""Sweeps: grids and Monte Carlo over any config field, on local cores or a Dask cluster.

A sweep file (TOML)::

    base = "paper-5.2"            # a built-in scenario (or: config = "my.toml")
    seed = 1                      # makes every random draw reproducible
    draws = 10                    # Monte Carlo draws per grid point (default 1)
    chunk = 64                    # runs per task
    [set]                         # fixed changes
    "simulation.duration" = 1.0
    [[grid]]
    field = "supervisor.n1"
    values = [0, 1, 2, 3]         # or: range = [start, stop, step] (stop included)
    [[random]]
    field = "robot.true_values.m1"
    dist = "uniform"              # "uniform" | "normal" | "loguniform"
    low = 4.0
    high = 5.2                    # normal: mean, std, and optional low/high clip

A field is a dotted config name; a list entry is addressed by its index
(``"robot.events.0.true_values.tool_mass"``, see ``examples/sweep_ur5_payload.toml``).
Runs of the compiled loop share the local cores (:func:`adaptarm.simulate_batch`);
URDF runs take the Python engine one after the other, unless a Dask cluster spreads
the chunks over processes.

Run ``i`` is the ``i``-th point of the grid product (last axis fastest) repeated
``draws`` times; its random values come from ``numpy.random.default_rng([seed, i])``,
so a run's config never depends on how the sweep is cut into chunks or where they run.
Finished chunks land as ``DIR/parts/chunk-NNNNN.parquet`` (written atomically), so an
interrupted sweep resumes where it stopped; ``DIR/metrics.parquet`` is their union,
rewritten as chunks finish (at most every 2 s) and at the end.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import tomllib
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class GridAxis(_Strict):
    """One grid axis: explicit values or an inclusive range."""

    field: str = Field(description="Dotted config field.")
    values: list | None = Field(None, description="The values.")
    range: list[float] | None = Field(None, description="[start, stop, step], stop included.")

    @model_validator(mode="after")
    def _one(self):
        if (self.values is None) == (self.range is None):
            raise ValueError(f"grid {self.field}: give exactly one of values or range")
        if self.range is not None and (len(self.range) != 3 or self.range[2] <= 0):
            raise ValueError(f"grid {self.field}: range must be [start, stop, step > 0]")
        return self

    def points(self) -> list:
        """The axis' values."""
        if self.values is not None:
            return list(self.values)
        start, stop, step = self.range
        n = int(np.floor((stop - start) / step + 1e-9)) + 1
        vals = [start + i * step for i in range(n)]
        return [int(v) if float(v).is_integer() and all(float(x).is_integer() for x in
                                                        self.range) else v for v in vals]


class RandomAxis(_Strict):
    """One random field, drawn independently for every run."""

    field: str = Field(description="Dotted config field.")
    dist: Literal["uniform", "normal", "loguniform"] = Field(description="Distribution.")
    low: float | None = Field(None, description="Lower bound (uniform, loguniform; clip).")
    high: float | None = Field(None, description="Upper bound (uniform, loguniform; clip).")
    mean: float | None = Field(None, description="Mean (normal).")
    std: float | None = Field(None, gt=0, description="Standard deviation (normal).")

    @model_validator(mode="after")
    def _params(self):
        if self.dist in ("uniform", "loguniform"):
            if self.low is None or self.high is None or not self.low < self.high:
                raise ValueError(f"random {self.field}: {self.dist} needs low < high")
            if self.dist == "loguniform" and self.low <= 0:
                raise ValueError(f"random {self.field}: loguniform needs low > 0")
        elif self.mean is None or self.std is None:
            raise ValueError(f"random {self.field}: normal needs mean and std")
        return self

    def draw(self, rng) -> float:
        """One value."""
        if self.dist == "uniform":
            return float(rng.uniform(self.low, self.high))
        if self.dist == "loguniform":
            return float(np.exp(rng.uniform(np.log(self.low), np.log(self.high))))
        v = float(rng.normal(self.mean, self.std))
        return float(np.clip(v, -np.inf if self.low is None else self.low,
                             np.inf if self.high is None else self.high))


class SweepSpec(_Strict):
    """A sweep: base config, fixed changes, grid axes, random axes."""

    base: str | None = Field(None, description="Built-in scenario to start from.")
    config: str | None = Field(None, description="Or a config file (relative to the sweep).")
    seed: int = Field(0, ge=0, description="Seed of the random draws.")
    draws: int = Field(1, ge=1, le=10_000_000, description="Draws per grid point.")
    chunk: int = Field(64, ge=1, le=100_000, description="Runs per task.")
    set: dict[str, object] = Field(default_factory=dict, description="Fixed changes.")
    grid: list[GridAxis] = Field(default_factory=list, description="Grid axes.")
    random: list[RandomAxis] = Field(default_factory=list, description="Random axes.")

    @model_validator(mode="after")
    def _base(self):
        if (self.base is None) == (self.config is None):
            raise ValueError("sweep: give exactly one of base (a scenario) or config (a file)")
        return self

    @property
    def n_runs(self) -> int:
        """Number of runs."""
        return int(np.prod([len(a.points()) for a in self.grid] or [1])) * self.draws


def load_spec(path) -> tuple[SweepSpec, str, object]:
    """Read a sweep file: ``(spec, text, base config)``; errors name the field.

    Raises
    ------
    ValueError
        With readable lines in ``args[0]``.
    """
    from adaptarm.config import Config, readable_errors
    from adaptarm.experiments import load_scenario

    path = Path(path)
    if not path.is_file():
        raise ValueError([f"SWEEP: {path} is not a file"])
    text = path.read_text()
    try:
        spec = SweepSpec.model_validate(tomllib.loads(text))
        base = (load_scenario(spec.base) if spec.base else
                Config.from_toml((path.parent / spec.config).read_text()))
        base = base.with_changes(dict(spec.set)) if spec.set else base
        probe = {a.field: a.points()[0] for a in spec.grid}
        probe.update({a.field: a.draw(np.random.default_rng(0)) for a in spec.random})
        base.with_changes(probe)  # every swept field exists and takes such values
    except tomllib.TOMLDecodeError as exc:
        raise ValueError([f"SWEEP: not valid TOML: {exc}"]) from None
    except (ValueError, OSError) as exc:  # pydantic's ValidationError is a ValueError too
        raise ValueError(readable_errors(exc)) from None
    return spec, text, base


def run_values(spec: SweepSpec, run_id: int) -> dict:
    """The swept field values of run ``run_id``."""
    points = [a.points() for a in spec.grid]
    grid_index, _draw = divmod(run_id, spec.draws)
    values = {}
    for axis, pts, idx in zip(spec.grid, points,
                              np.unravel_index(grid_index, [len(p) for p in points]) if points
                              else [], strict=False):
        values[axis.field] = pts[int(idx)]
    rng = np.random.default_rng([spec.seed, run_id])
    for axis in spec.random:
        values[axis.field] = axis.draw(rng)
    return values


def run_chunk(spec_text: str, base_toml: str, run_ids: list[int], lean: bool = True,
              threads: int | None = None):
    """Run some of a sweep's runs; returns a DataFrame (a row per run). Pure: a Dask task.

    ``threads`` caps the Numba threads (Dask workers use 1: Dask gives the parallelism).
    """
    import pandas as pd

    from adaptarm.batch import simulate_batch
    from adaptarm.config import Config

    spec = SweepSpec.model_validate(tomllib.loads(spec_text))
    base = Config.from_toml(base_toml)
    rows, cfgs = [], []
    for rid in run_ids:
        values = run_values(spec, rid)
        try:
            cfgs.append(base.with_changes(values))
            rows.append({"run_id": rid, **{f"param:{k}": v for k, v in values.items()}})
        except ValueError as exc:  # an invalid draw: recorded, never fatal
            rows.append({"run_id": rid, **{f"param:{k}": v for k, v in values.items()},
                         "status": f"invalid: {str(exc).splitlines()[0]}"})
            cfgs.append(None)
    results = simulate_batch([c for c in cfgs if c is not None], lean=lean, threads=threads)
    it = iter(results)
    for row, cfg in zip(rows, cfgs, strict=True):
        if cfg is not None:
            m = dict(next(it).metrics)
            m.pop("name", None)
            row.update(m)
        row["seed"] = spec.seed
    df = pd.DataFrame(rows)
    for col in df.columns:  # mixed types (a grid of strings and numbers) as text
        if df[col].dtype == object and col != "status":
            df[col] = df[col].astype(str)
    return df


def spec_hash(text: str) -> str:
    """Identity of a sweep file's content."""
    return hashlib.sha256(text.encode()).hexdigest()


def chunks(spec: SweepSpec) -> list[tuple[int, list[int]]]:
    """``(chunk index, run ids)`` for the whole sweep."""
    ids = list(range(spec.n_runs))
    return [(i // spec.chunk, ids[i:i + spec.chunk]) for i in range(0, len(ids), spec.chunk)]


def _write_atomic(df, path: Path) -> None:
    tmp = path.with_name(f".tmp-{os.getpid()}-{path.name}")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)  # a reader sees the whole file or none


def combine(out: Path):
    """Union of the finished parts, sorted by run id, as ``DIR/metrics.parquet``."""
    import pandas as pd

    parts = sorted((out / "parts").glob("chunk-*.parquet"))
    if not parts:
        return None
    df = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True)
    df = df.sort_values("run_id").reset_index(drop=True)
    _write_atomic(df, out / "metrics.parquet")
    return df


def run_sweep(path, out_dir, *, scheduler: str | None = None, dask_local: int | None = None,
              keep: str | None = None, progress=None) -> dict:
    """Run (or resume) a sweep; returns a summary.

    Parameters
    ----------
    path : path
        The sweep file.
    out_dir : path
        Output folder; rerunning into the same folder computes only missing chunks.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``).
    dask_local : int, optional
        Start a local Dask cluster of this many single-threaded worker processes.
    keep : str, optional
        ``"best:K"``: rerun the K runs of lowest ISE in full and save ``runs/run-ID.nc``.
    progress : callable, optional
        ``progress(done, total)`` in runs.

    Raises
    ------
    ValueError
        A bad sweep file, or a folder that holds another sweep (lines in ``args[0]``).
    """
    spec, text, base = load_spec(path)
    out = Path(out_dir)
    (out / "parts").mkdir(parents=True, exist_ok=True)
    meta_path = out / "sweep.json"
    digest = spec_hash(text)
    if meta_path.exists():
        old = json.loads(meta_path.read_text())
        if old.get("hash") != digest:
            raise ValueError([f"--out {out}: holds the results of a different sweep file "
                              f"(sha256 {old.get('hash', '?')[:12]} vs {digest[:12]}); use "
                              "another folder, or delete this one to start over"])
    else:
        meta_path.write_text(json.dumps({"hash": digest, "runs": spec.n_runs,
                                         "chunk": spec.chunk, "sweep": text}, indent=1))
    done = {int(p.stem.split("-")[1]) for p in (out / "parts").glob("chunk-*.parquet")}
    todo = [(ci, ids) for ci, ids in chunks(spec) if ci not in done]
    finished = spec.n_runs - sum(len(ids) for _, ids in todo)
    if progress is not None:
        progress(finished, spec.n_runs)
    base_toml = base.to_toml()
    client = cluster = None
    last = [time.perf_counter()]

    def landed(df, ci):
        _write_atomic(df, out / "parts" / f"chunk-{ci:05d}.parquet")
        if time.perf_counter() - last[0] > 2.0:  # keep metrics.parquet current as we go
            combine(out)
            last[0] = time.perf_counter()

    try:
        if scheduler or dask_local:
            from dask.distributed import Client, LocalCluster, as_completed

            if scheduler:
                client = Client(scheduler)
            else:
                cluster = LocalCluster(n_workers=dask_local, threads_per_worker=1,
                                       processes=True, dashboard_address=None)
                client = Client(cluster)
            futures = {client.submit(run_chunk, text, base_toml, ids, True, 1, pure=False,
                                     key=f"adaptarm-{digest[:10]}-{ci}"): ci for ci, ids in todo}
            for fut in as_completed(futures):
                df = fut.result()
                landed(df, futures[fut])
                finished += len(df)
                if progress is not None:
                    progress(finished, spec.n_runs)
        else:
            for ci, ids in todo:
                landed(run_chunk(text, base_toml, ids), ci)
                finished += len(ids)
                if progress is not None:
                    progress(finished, spec.n_runs)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    table = combine(out)
    kept = _keep(spec, base, table, out, keep) if keep else []
    return {"runs": spec.n_runs, "computed": len(todo), "table": table, "kept": kept,
            "out": out}


def _keep(spec, base, table, out: Path, keep: str) -> list[int]:
    from adaptarm.simulate import simulate

    kind, _, count = keep.partition(":")
    if kind != "best" or not count.isdigit():
        raise ValueError([f"--keep {keep!r}: expected best:K, e.g. best:10"])
    ok = table[table["status"] == "ok"] if "status" in table else table
    ids = ok.nsmallest(int(count), "ise")["run_id"].astype(int).tolist()
    (out / "runs").mkdir(exist_ok=True)
    for rid in ids:
        simulate(base.with_changes(run_values(spec, rid))).to_dataset().to_netcdf(
            out / "runs" / f"run-{rid}.nc", engine="netcdf4")
    return ids


def estimate_seconds(spec: SweepSpec, base, cores: int) -> float:
    """Wall time estimate: one lean run of the sweep timed here, times the run count."""
    from adaptarm.simulate import simulate

    cfg = base.with_changes(run_values(spec, 0))
    simulate(cfg, lean=True)
    t0 = time.perf_counter()
    simulate(cfg, lean=True)
    return (time.perf_counter() - t0) * spec.n_runs / max(cores, 1)


def plot(out_dir, metric: str = "ise") -> list[Path]:
    """Heat maps (two grid axes) and box plots (Monte Carlo) of a finished sweep."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    out = Path(out_dir)
    meta = json.loads((out / "sweep.json").read_text())
    spec = SweepSpec.model_validate(tomllib.loads(meta["sweep"]))
    df = pd.read_parquet(out / "metrics.parquet")
    if metric not in df:
        raise ValueError([f"--metric {metric!r}: not a column; e.g. ise, max_abs_error"])
    written = []
    if len(spec.grid) == 2:
        a, b = (f"param:{g.field}" for g in spec.grid)
        pivot = df.pivot_table(index=a, columns=b, values=metric, aggfunc="mean")
        fig, ax = plt.subplots(figsize=(6, 4.5))
        im = ax.imshow(pivot.values, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(pivot.columns)), [str(c) for c in pivot.columns])
        ax.set_yticks(range(len(pivot.index)), [str(i) for i in pivot.index])
        ax.set(xlabel=b.removeprefix("param:"), ylabel=a.removeprefix("param:"),
               title=f"{metric} (mean over {spec.draws} draw(s))")
        fig.colorbar(im, ax=ax)
        path = out / f"heatmap_{metric}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    if spec.random or spec.draws > 1:
        fig, ax = plt.subplots(figsize=(6, 4))
        if spec.grid:
            key = f"param:{spec.grid[0].field}"
            groups = [(str(k), g[metric].dropna().values) for k, g in df.groupby(key)]
        else:
            groups = [("all runs", df[metric].dropna().values)]
        ax.boxplot([g for _, g in groups], tick_labels=[k for k, _ in groups])
        ax.set(ylabel=metric, title=f"{metric}: {len(df)} runs",
               xlabel=spec.grid[0].field if spec.grid else "")
        path = out / f"box_{metric}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
