"""What a tune leaves in its folder: trials.parquet, best.toml, figures, summary.md."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from adaptarm.fileio import atomic_path, write_text
from adaptarm.units import metric_header


def header(label: str, metric: str) -> str:
    """``mean(ise) [rad^2 s]`` (the unit from :mod:`adaptarm.units`)."""
    return metric_header(metric, label)


def trials_table(spec, trials, holdout: dict):
    """A row per trial: parameters, training and held-out objectives, status.

    ``holdout`` maps a trial number to its held-out score (see ``evaluate.score``).
    """
    import pandas as pd

    from adaptarm.tune.study import pareto_numbers

    front = set(pareto_numbers(spec, [t for t in trials if t.user_attrs["feasible"]])
                ) if len(spec.objective) > 1 else set()
    rows = []
    for t in trials:
        ua = t.user_attrs
        row = {"trial": t.number, "status": _status(spec, ua), "feasible": ua["feasible"],
               "failed_draws": ua["failed"], "train_draws": len(ua["draws"])}
        row.update({f"param:{p.label}": t.params.get(p.label) for p in spec.search})
        for o, v in zip(spec.objective, ua["train_values"], strict=True):
            row[f"train:{o.label}"] = v
        h = holdout.get(t.number)
        for i, o in enumerate(spec.objective):
            row[f"holdout:{o.label}"] = h["values"][i] if h else np.nan
        row["holdout_failed_draws"] = h["failed"] if h else np.nan
        if len(spec.objective) > 1:
            row["pareto"] = t.number in front
        rows.append(row)
    df = pd.DataFrame(rows)
    for col in df.columns:  # mixed choices (strings and numbers) as text
        if df[col].dtype == object and col != "status":
            df[col] = df[col].astype(str)
    return df


def _status(spec, ua) -> str:
    if ua["feasible"]:
        return "ok"
    parts = []
    if ua["failed"]:
        parts.append(f"{ua['failed']}/{len(ua['draws'])} draws failed ("
                     + "; ".join(ua["statuses"])[:200] + ")")
    offset = 1 if spec.require_ok else 0
    undefined = ua.get("undefined") or [None] * len(spec.constraint)
    for c, v, why in zip(spec.constraint, ua["violations"][offset:], undefined, strict=True):
        if why is not None:
            parts.append(f"{c.label} undefined ({why})")
        elif v > 0:
            parts.append(f"{c.label} violated")
    return "infeasible: " + ", ".join(parts)


def read_cache(path: Path, columns: tuple[str, ...]):
    """A cached table (``holdout.parquet``, ``twins.parquet``), or None to compute it again.

    None when the file is absent, unreadable, not Parquet, or lacks ``columns`` (a
    table of another version): a cache in the wrong shape is recomputed, never trusted.
    """
    import pandas as pd

    if not path.is_file():
        return None
    try:
        df = pd.read_parquet(path)
    except (OSError, ValueError):  # pyarrow's ArrowInvalid is a ValueError
        return None
    return df if all(c in df.columns for c in columns) else None


def write_table(df, path: Path) -> None:
    """``df`` as Parquet, atomically."""
    with atomic_path(path) as tmp:
        df.to_parquet(tmp, index=False)


def best_config(spec, base, trial):
    """The full config of a trial: base, [set] and its parameters (no scenario draw)."""
    from adaptarm.tune.evaluate import param_changes

    cfg = base.with_changes(param_changes(spec, trial.params))
    return cfg.with_changes({"name": f"{base.name}-tuned",
                             "description": f"{base.name} tuned by adaptarm tune "
                                            f"(trial {trial.number})"})


def write_best(spec, base, trial, holdout, path: Path) -> None:
    """``best.toml``: a config ``adaptarm run`` takes, with a comment on its scores."""
    cfg = best_config(spec, base, trial)
    lines = [f"# adaptarm tune: trial {trial.number}, the best feasible by the training "
             "objective"]
    for i, o in enumerate(spec.objective):
        held = f"{holdout['values'][i]:.6g}" if holdout else "not evaluated"
        lines.append(f"# {o.label}: training {trial.user_attrs['train_values'][i]:.6g}, "
                     f"held-out {held}")
    write_text(path, "\n".join(lines) + "\n" + cfg.to_toml())


def importances(spec, trials) -> dict:
    """PED-ANOVA importances of the parameters for the first objective (feasible trials).

    PED-ANOVA (Optuna's ``PedAnovaImportanceEvaluator``, no extra dependency) measures
    how much each parameter's distribution in the best 10 % of trials differs from its
    distribution over all of them.

    The target is log10 of the objective when all its values are positive (ISE-like
    objectives span decades); empty when fewer than two feasible trials or no spread.
    """
    import optuna

    good = [t for t in trials if t.user_attrs["feasible"]]
    if len(spec.search) == 0 or len(good) < 2:
        return {}
    vals = np.array([t.values[0] for t in good])
    if not np.all(np.isfinite(vals)) or np.ptp(vals) == 0:
        return {}
    use_log = bool(np.all(vals > 0))
    mem = optuna.create_study(directions=[o.direction for o in spec.objective])
    mem.add_trials(good)
    sign = 1.0 if spec.objective[0].direction == "minimize" else -1.0  # low is good

    def target(t):
        return sign * float(np.log10(t.values[0]) if use_log else t.values[0])

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the evaluator's note that low targets are good
        try:
            imp = optuna.importance.get_param_importances(
                mem, evaluator=optuna.importance.PedAnovaImportanceEvaluator(),
                target=target)
        except (ValueError, RuntimeError):
            return {}
    return {k: float(v) for k, v in imp.items()}


def figures(spec, trials, imp: dict, out: Path) -> list[Path]:
    """history.png, importances.png and (several objectives) pareto.png."""
    from matplotlib.figure import Figure  # the object API: no backend chosen, none switched

    from adaptarm.tune.study import pareto_numbers

    written = []
    o = spec.objective[0]
    fig = Figure(figsize=(6.5, 4))
    ax = fig.subplots()
    ok = [t for t in trials if t.user_attrs["feasible"]]
    xs = [t.number for t in ok]
    ys = [t.values[0] for t in ok]
    ax.plot(xs, ys, "o", ms=3, alpha=0.6, label="feasible trial")
    bad = [t.number for t in trials if not t.user_attrs["feasible"]]
    if bad:
        ax.plot(bad, [max(ys) if ys else 1.0] * len(bad), "x", color="tab:red", ms=4,
                label="infeasible")
    if ys:
        sign = 1 if o.direction == "minimize" else -1
        best, line = np.inf, []
        for t in trials:
            if t.user_attrs["feasible"]:
                best = min(best, sign * t.values[0])
            line.append(sign * best)
        ax.step([t.number for t in trials], line, where="post", color="k",
                label="best so far")
        if min(ys) > 0 and max(ys) / min(ys) > 30:
            ax.set_yscale("log")
    ax.set(xlabel="trial", ylabel=header(o.label, o.metric), title="Optimization history")
    ax.legend(fontsize=8)
    written.append(_save(fig, out / "history.png"))
    if imp:
        fig = Figure(figsize=(6.5, 0.4 * len(imp) + 1.2))
        ax = fig.subplots()
        names = list(imp)[::-1]
        ax.barh(names, [imp[n] for n in names])
        ax.set(xlabel=f"PED-ANOVA importance for {o.label}", title="Parameter importances")
        written.append(_save(fig, out / "importances.png"))
    if len(spec.objective) > 1 and ok:
        a, b = spec.objective[0], spec.objective[1]
        front = set(pareto_numbers(spec, ok))
        fig = Figure(figsize=(6, 4.5))
        ax = fig.subplots()
        ax.plot([t.values[0] for t in ok], [t.values[1] for t in ok], "o", ms=3, alpha=0.4,
                label="feasible trial")
        pf = sorted((t.values[0], t.values[1]) for t in ok if t.number in front)
        ax.plot(*zip(*pf, strict=True), "o-", color="tab:red", ms=4, label="Pareto front")
        for axis, vals in ((ax.xaxis, [t.values[0] for t in ok]),
                           (ax.yaxis, [t.values[1] for t in ok])):
            if min(vals) > 0 and max(vals) / min(vals) > 30:
                (ax.set_xscale if axis is ax.xaxis else ax.set_yscale)("log")
        ax.set(xlabel=header(a.label, a.metric), ylabel=header(b.label, b.metric),
               title="Pareto front (training draws)")
        ax.legend(fontsize=8)
        written.append(_save(fig, out / "pareto.png"))
    return written


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    return path


def summary_rows(spec, base, best, holdout, imp: dict) -> tuple[list, list]:
    """The summary's two tables as rows: parameters, and objectives."""
    params = []
    base_dump = base.model_dump()
    for p in spec.search:
        was = _lookup(base_dump, p.fields[0])
        tuned = best.params.get(p.label) if best is not None else None
        params.append([p.label, _fmt(was), _fmt(tuned),
                       f"{imp[p.label]:.3f}" if p.label in imp else "-"])
    objs = []
    for i, o in enumerate(spec.objective):
        tr = best.user_attrs["train_values"][i] if best is not None else np.nan
        ho = holdout["values"][i] if holdout else np.nan
        objs.append([header(o.label, o.metric), _fmt(tr), _fmt(ho)])
    return params, objs


def _lookup(data, dotted: str):
    node = data
    for part in dotted.split("."):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            return None
    return node


def _fmt(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}" if np.isfinite(v) else str(v)
    return str(v)


def markdown(headers: list[str], rows: list[list[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)
