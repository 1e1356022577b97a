"""One chunk of a sweep: a pure task (Dask or local), and the rows of a failed chunk."""

from __future__ import annotations

import hashlib


def spec_hash(text: str) -> str:
    """Identity of a sweep file's content."""
    return hashlib.sha256(text.encode()).hexdigest()


def _frame(rows: list[dict]):
    import pandas as pd

    df = pd.DataFrame(rows)
    for col in df.columns:  # mixed types (a grid of strings and numbers) as text
        if df[col].dtype == object and col != "status":
            df[col] = df[col].astype(str)
    return df


def _param_row(rid: int, values: dict) -> dict:
    return {"run_id": rid, **{f"param:{k}": v for k, v in values.items()}}


def run_chunk(spec_text: str, base_toml: str, run_ids, lean: bool = True,
              threads: int | None = None, stop=None, slots=None):
    """Run some of a sweep's runs; returns a DataFrame (a row per run). Pure: a Dask task.

    A run whose config is invalid (a combination of valid axis values that is not)
    gets status ``"invalid: <field>: <reason>"`` and no metrics. ``threads`` caps the
    threads of :func:`adaptarm.simulate_batch` (Dask workers use 1: Dask gives the
    parallelism); ``stop`` and ``slots`` are the batch's (the local runner's chunks,
    side by side, share one set of slots, and stop together).
    """
    import tomllib

    from adaptarm.batch import simulate_batch
    from adaptarm.config import Config, readable_errors
    from adaptarm.sweep.spec import SweepSpec, run_values

    spec = SweepSpec.model_validate(tomllib.loads(spec_text))
    base = Config.from_toml(base_toml)
    rows, cfgs = [], []
    for rid in run_ids:
        values = run_values(spec, rid)
        row = _param_row(rid, values)
        try:
            cfgs.append(base.with_changes(values))
        except ValueError as exc:  # an invalid combination: recorded, never fatal
            row["status"] = "invalid: " + "; ".join(readable_errors(exc))
            cfgs.append(None)
        rows.append(row)
    results = simulate_batch([c for c in cfgs if c is not None], lean=lean, threads=threads,
                             stop=stop, slots=slots)
    it = iter(results)
    for row, cfg in zip(rows, cfgs, strict=True):
        if cfg is not None:
            m = dict(next(it).metrics)
            m.pop("name", None)
            row.update(m)
        row["seed"] = spec.seed
    return _frame(rows)


def failed_chunk(spec, run_ids, reason: str):
    """The rows of a chunk that could not be computed: its runs, ``status = "failed: ..."``."""
    from adaptarm.sweep.spec import run_values

    rows = [{**_param_row(rid, run_values(spec, rid)), "status": f"failed: {reason}",
             "seed": spec.seed} for rid in run_ids]
    return _frame(rows)
