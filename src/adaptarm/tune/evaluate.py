"""Scoring a design on a set of draws: configs, one batch, aggregates, constraints.

Pure functions (a Dask task calls :func:`run_configs`): nothing here touches the study.
"""

from __future__ import annotations

import numpy as np

#: Draw sets: their names and their index in the draws' seed.
TRAIN, HOLDOUT = "train", "holdout"
_SET_INDEX = {TRAIN: 0, HOLDOUT: 1}


def draw_values(spec, which: str, index: int) -> dict:
    """The drawn field values of draw ``index`` of set ``which`` ("train" or "holdout").

    Seeded per draw: ``numpy.random.default_rng([seed, set, index])``.
    """
    sc = spec.scenarios
    seed = spec.seed if sc.seed is None else sc.seed
    rng = np.random.default_rng([seed, _SET_INDEX[which], index])
    return {a.field: a.draw(rng) for a in sc.random}


def draw_ids(spec, which: str) -> list[int]:
    """Indices of the draws of a set."""
    n = spec.scenarios.train if which == TRAIN else spec.scenarios.holdout
    return list(range(n))


def param_changes(spec, params: dict) -> dict:
    """Config changes of a trial's parameters (a tied dimension sets all its fields)."""
    changes = {}
    for p in spec.search:
        if p.label in params:
            for f in p.fields:
                changes[f] = params[p.label]
    return changes


def run_configs(base_toml: str, changes: list[dict], *, lean: bool = True,
                threads: int | None = None, progress=None) -> list[dict]:
    """Run ``base`` with each change set in ONE :func:`adaptarm.simulate_batch` call.

    Parameters
    ----------
    base_toml : str
        The base config (TOML text, so a Dask worker can rebuild it).
    changes : list of dict
        Dotted-field changes, one dict per run.
    lean : bool
        Run in lean mode (every metric, peak torque included, is accumulated in the
        loop); False runs with the full record, which gives the same metrics.
    threads : int, optional
        Threads of :func:`adaptarm.simulate_batch` (Dask workers pass 1).
    progress : callable, optional
        ``progress(done, total)`` in runs.

    Returns
    -------
    list of dict
        Per run: its metrics plus ``mean_period`` and ``status``; an invalid config
        gives ``status = "invalid: <reason>"`` and no metrics (never an exception).
    """
    import adaptarm
    from adaptarm.config import Config, readable_errors

    base = Config.from_toml(base_toml)
    cfgs, rows = [], []
    for ch in changes:
        try:
            cfgs.append(base.with_changes(ch))
            rows.append(None)
        except ValueError as exc:  # pydantic's ValidationError is a ValueError too
            cfgs.append(None)
            rows.append({"status": "invalid: " + readable_errors(exc)[0][:200]})
    valid = [c for c in cfgs if c is not None]
    results = adaptarm.simulate_batch(valid, lean=lean, threads=threads,
                                      progress=progress) if valid else []
    it = iter(results)
    out = []
    for cfg, row in zip(cfgs, rows, strict=True):
        if cfg is None:
            out.append(row)
            continue
        res = next(it)
        m = {k: v for k, v in res.metrics.items() if k not in ("name",)}
        m["mean_period"] = cfg.simulation.duration / max(m["n_samples"], 1)
        out.append(m)
    return out


def _aggregate(values: np.ndarray, aggregate: str, q: float | None, worst: str) -> float:
    if values.size == 0:
        return float("nan")
    if aggregate == "worst":
        aggregate = worst
    if aggregate == "mean":
        return float(np.mean(values))
    if aggregate == "median":
        return float(np.median(values))
    if aggregate == "quantile":
        return float(np.quantile(values, q))
    return float(np.max(values) if aggregate == "max" else np.min(values))


def score(spec, rows: list[dict]) -> dict:
    """Objectives and constraint violations of one design from its per-draw rows.

    A failed draw (status not ok) counts as +inf (-inf when maximizing) in each
    objective; constraints are aggregated over the draws that ran ok, and Optuna's
    convention holds: a violation <= 0 is feasible. ``require_ok`` adds the number of
    failed draws as the first violation. A constraint whose aggregate is undefined (its
    metric NaN on a draw that ran ok, or no draw ran ok) cannot hold: it counts as
    violated for the search (1e300) and is reported as undefined, not violated.

    Returns
    -------
    dict
        ``values`` (one per objective), ``violations`` (list), ``feasible`` (bool),
        ``failed`` (number of draws not ok), ``statuses`` (distinct failure reasons),
        ``undefined`` (per constraint: None, or why its aggregate is undefined).
    """
    ok = np.array([r.get("status") == "ok" for r in rows], bool)
    values = []
    for o in spec.objective:
        bad = np.inf if o.direction == "minimize" else -np.inf
        v = np.array([r.get(o.metric, np.nan) if good else bad
                      for r, good in zip(rows, ok, strict=True)], float)
        v = np.where(np.isnan(v), bad, v)
        values.append(_aggregate(v, o.aggregate, o.q,
                                 "max" if o.direction == "minimize" else "min"))
    violations = [float(np.sum(~ok))] if spec.require_ok else []
    undefined = []
    for c in spec.constraint:
        v = np.array([r.get(c.metric, np.nan) for r, good in zip(rows, ok, strict=True)
                      if good], float)
        agg = _aggregate(v, c.aggregate, c.q, "max" if c.max is not None else "min")
        viol = agg - c.max if c.max is not None else c.min - agg
        violations.append(float(viol) if np.isfinite(viol) else 1e300)
        undefined.append(None if not np.isnan(agg) else "no draw ran ok" if v.size == 0
                         else f"{c.metric} is NaN on {int(np.isnan(v).sum())} of {v.size} "
                              "draws that ran ok")
    return {"values": values, "violations": violations,
            "feasible": all(x <= 0 for x in violations),
            "failed": int(np.sum(~ok)),
            "statuses": sorted({r.get("status", "?") for r, good in zip(rows, ok, strict=True)
                                if not good}),
            "undefined": undefined}
