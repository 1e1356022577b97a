"""What ``adaptarm compare`` leaves in its folder: compare.parquet, compare.md, figures."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from adaptarm.fileio import atomic_path, write_text
from adaptarm.tune.outputs import header, markdown, write_table


def check_compare_dir(out: Path, fams) -> None:
    """Record this comparison in ``out`` (``compare.json``), or check it is this one.

    Call it holding the folder (:func:`adaptarm.ownership.owned`, which refuses a
    folder with other files, links, or another writer).

    Raises
    ------
    ValueError
        ``out`` holds a different comparison, or a ``compare.json`` that is not one.
    """
    from adaptarm.tune.folder import read_record

    digest = compare_digest(fams)
    meta = out / "compare.json"
    if os.path.lexists(meta):
        if read_record(meta, "comparison", out).get("hash") != digest:
            raise ValueError([f"--out {out}: holds a different comparison; use another "
                              "folder, or delete this one"])
        return
    write_text(meta, json.dumps({"hash": digest,
                                 "families": [f.name for f, *_ in fams]}, indent=1))


def compare_digest(fams) -> str:
    """Identity of a comparison: its families' study hashes (``compare.json``'s hash)."""
    from adaptarm.tune.study import study_hash

    return hashlib.sha256("".join(study_hash(t, b) for _, t, _, b in fams).encode()
                          ).hexdigest()


#: ``holdout_per_draw.parquet``'s kind of each twin (see :mod:`adaptarm.tune.compare`).
TWIN_KINDS = {"T_0 first, then constant": "twin: T_0 first, then constant",
              "constant from t = 0": "twin: constant from t = 0"}
#: Column prefixes of the twin and of the variant in ``compare.parquet``.
TWIN_COLUMNS = {"T_0 first, then constant": "twin", "constant from t = 0": "mean-twin"}


def paired(per, a: str, b: str, metric: str = "ise", kind_a: str = "tuned",
           kind_b: str = "tuned") -> dict:
    """Held-out draws of family ``a`` against ``b`` where both ran ok.

    Returns ``ratio`` (mean of a / mean of b), ``median`` (median per-draw a / b),
    ``wins`` (share of draws where a is lower), ``n`` (draws both ran ok), ``failed_a``,
    ``failed_b`` (draws each did not); ``kind_*`` picks the rows (``"tuned"``, or a
    twin's :data:`TWIN_KINDS` value).
    """
    x = per[(per["family"] == a) & (per["kind"] == kind_a)].set_index("draw")
    y = per[(per["family"] == b) & (per["kind"] == kind_b)].set_index("draw")
    ok = (x["status"] == "ok") & (y["status"] == "ok")
    r = (x[metric][ok] / y[metric][ok]).values
    return {"ratio": float(np.mean(x[metric][ok]) / np.mean(y[metric][ok])) if ok.any()
            else np.nan, "median": float(np.median(r)) if r.size else np.nan,
            "wins": float(np.mean(r < 1)) if r.size else np.nan, "n": int(ok.sum()),
            "failed_a": int((x["status"] != "ok").sum()),
            "failed_b": int((y["status"] != "ok").sum())}


def _ok_values(rows, metric):
    return np.array([r.get(metric, np.nan) if r.get("status") == "ok" else np.nan
                     for r in rows], float)


def family_row(spec, fam, tspec, res, twins) -> dict:
    """The comparison's row of one family."""
    o = spec.objective[0]
    best = res["best"]
    row = {"family": fam.name, "trials": res["n_trials"], "feasible_trials": res["n_feasible"],
           "best_trial": best.number if best else None,
           "tuned": json.dumps(best.params, default=str) if best else "",
           f"train:{o.label}": best.user_attrs["train_values"][0] if best else np.nan}
    rows = res["holdout_rows"].get(best.number, []) if best else []
    v = _ok_values(rows, o.metric)
    held = res["best_holdout"]
    row[f"holdout:{o.label}"] = held["values"][0] if held else np.nan
    row["holdout_failed_draws"] = held["failed"] if held else np.nan
    for name, fn in (("median", np.nanmedian), ("q0.9", lambda a: np.nanquantile(a, 0.9)),
                     ("max", np.nanmax)):
        row[f"holdout_ok:{name}({o.metric})"] = float(fn(v)) if np.isfinite(v).any() else np.nan
    cond = _ok_values(rows, "regressor_condition")  # could the motion teach the estimator
    row["holdout_ok:median(regressor_condition)"] = float(np.nanmedian(cond)) \
        if np.isfinite(cond).any() or np.isinf(cond).any() else np.nan
    per = _ok_values(rows, "mean_period")
    row["holdout:mean(mean_period)"] = float(np.nanmean(per)) if np.isfinite(per).any() \
        else np.nan
    for kind, rows_t in (twins or {}).items():
        p = TWIN_COLUMNS[kind]
        t = _ok_values(rows_t, o.metric)
        both = np.isfinite(v) & np.isfinite(t) & (t > 0)
        ratio = v[both] / t[both]
        if p == "twin":
            row["twin:mean(first_period)"] = float(np.nanmean(_ok_values(
                rows_t, "twin_first_period")))
            row["twin:mean(held_period)"] = float(np.nanmean(_ok_values(rows_t,
                                                                        "twin_period")))
            row[f"law:mean({o.metric})"] = float(np.mean(v[both])) if both.any() else np.nan
        row[f"{p}:mean(mean_period)"] = float(np.nanmean(_ok_values(rows_t, "mean_period")))
        row[f"{p}:mean({o.metric})"] = float(np.mean(t[both])) if both.any() else np.nan
        row[f"law/{p}:mean"] = float(np.mean(v[both]) / np.mean(t[both])) if both.any() \
            else np.nan
        row[f"law/{p}:median"] = float(np.median(ratio)) if ratio.size else np.nan
        row[f"law_wins:{p}" if p != "twin" else "law_wins"] = float(np.mean(ratio < 1)) \
            if ratio.size else np.nan
        row[f"paired_draws:{p}" if p != "twin" else "paired_draws"] = int(both.sum())
    return row


def summarize(spec, results, out: Path) -> dict:
    """Write compare.parquet, holdout_per_draw.parquet, compare.md and the figures."""
    import pandas as pd

    o = spec.objective[0]
    rows = [family_row(spec, fam, tspec, res, twins)
            for fam, tspec, base, res, twins in results]
    table = pd.DataFrame(rows)
    write_table(table, out / "compare.parquet")
    per = []
    for fam, _, _, res, twins in results:
        best = res["best"]
        for i, r in enumerate(res["holdout_rows"].get(best.number, []) if best else []):
            per.append({"family": fam.name, "draw": i, "kind": "tuned",
                        **{k: r.get(k) for k in ("status", o.metric, "n_samples",
                                                  "mean_period")}})
        for kind, rows_t in (twins or {}).items():
            for i, r in enumerate(rows_t):
                per.append({"family": fam.name, "draw": i, "kind": TWIN_KINDS[kind],
                            **{k: r.get(k) for k in ("status", o.metric, "n_samples",
                                                      "mean_period")}})
    per_df = pd.DataFrame(per)
    write_table(per_df, out / "holdout_per_draw.parquet")
    files = [out / "compare.parquet", out / "holdout_per_draw.parquet"]
    files += compare_figures(spec, table, per_df, out)
    text = compare_markdown(spec, table)
    write_text(out / "compare.md", text)
    files.append(out / "compare.md")
    return {"table": table, "per_draw": per_df, "files": files, "spec": spec,
            "markdown": text}


def compare_markdown(spec, table) -> str:
    """The comparison as Markdown: the families, then the equal-period comparison."""
    o = spec.objective[0]
    unit = header("", o.metric).strip()
    lines = [markdown(
        ["family", "trials (feasible)", f"training {o.label} {unit}",
         f"held-out {o.label} {unit}", f"held-out median {o.metric} {unit}",
         f"held-out max {o.metric} {unit}", "held-out failed draws", "mean period [s]",
         "held-out median regressor condition"],
        [[r["family"], f"{r['trials']} ({r['feasible_trials']})",
          _objective(r[f"train:{o.label}"], None, spec.scenarios.train),
          _objective(r[f"holdout:{o.label}"], r["holdout_failed_draws"],
                     spec.scenarios.holdout),
          _g(r[f"holdout_ok:median({o.metric})"]), _g(r[f"holdout_ok:max({o.metric})"]),
          _g(r["holdout_failed_draws"]), _g(r["holdout:mean(mean_period)"]),
          _g(r.get("holdout_ok:median(regressor_condition)", np.nan))]
         for r in table.to_dict("records")])]
    if "law/twin:median" in table:
        sub = table[table["law/twin:median"].notna()].to_dict("records")
        lines += ["", "Each sampling law against its twin: the same config at the law's own "
                  "first period T_0, then at the constant period that gives the law's number "
                  "of samples (the same start and the same computation), per held-out plant:",
                  "", markdown(
                      ["family", "law mean period [s]", "twin first period [s]",
                       "twin held period [s]", f"law mean {o.metric} {unit} (paired draws)",
                       f"twin mean {o.metric} {unit}", f"mean {o.metric} law / twin",
                       f"median {o.metric} law / twin", "draws the law wins",
                       "paired draws"],
                      [[r["family"], _g(r["holdout:mean(mean_period)"]),
                        _g(r["twin:mean(first_period)"]), _g(r["twin:mean(held_period)"]),
                        _g(r[f"law:mean({o.metric})"]), _g(r[f"twin:mean({o.metric})"]),
                        _g(r["law/twin:mean"]), _g(r["law/twin:median"]),
                        _pct(r["law_wins"]), str(int(r["paired_draws"]))] for r in sub])]
        if "law/mean-twin:median" in table:
            lines += ["", "The variant: a constant period equal to the law's mean period "
                      "from t = 0 (the same number of samples; its first period is not the "
                      "law's T_0):", "", markdown(
                          ["family", "variant period [s]", f"variant mean {o.metric} {unit}",
                           f"mean {o.metric} law / variant",
                           f"median {o.metric} law / variant", "draws the law wins",
                           "paired draws"],
                          [[r["family"], _g(r["mean-twin:mean(mean_period)"]),
                            _g(r[f"mean-twin:mean({o.metric})"]),
                            _g(r["law/mean-twin:mean"]), _g(r["law/mean-twin:median"]),
                            _pct(r["law_wins:mean-twin"]),
                            str(int(r["paired_draws:mean-twin"]))] for r in sub])]
    return "\n".join(lines) + "\n"


def _pct(v) -> str:
    return f"{v:.0%}" if isinstance(v, float) and np.isfinite(v) else "-"


def _objective(v, failed, draws: int) -> str:
    """An objective's cell: an infinite one says why (a failed draw counts as inf).

    ``failed`` is the number of the ``draws`` that did not run ok, or None (not kept).
    """
    if not (isinstance(v, float) and np.isinf(v)):
        return _g(v)
    if failed is not None and failed == failed and failed > 0:
        return f"{_g(v)} ({int(failed)} of {draws} draws failed)"
    return f"{_g(v)} (a draw failed or its metric is NaN)"


def _g(v) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-" if v is None or v != v else str(v)
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def compare_figures(spec, table, per_df, out: Path) -> list[Path]:
    """Distribution of the held-out metric per family; law / equal-period ratios."""
    from matplotlib.figure import Figure

    o = spec.objective[0]
    written = []
    if per_df.empty:
        return written
    tuned = per_df[(per_df["kind"] == "tuned") & (per_df["status"] == "ok")]
    names = list(table["family"])
    data = [tuned[tuned["family"] == n][o.metric].dropna().values for n in names]
    fig = Figure(figsize=(8, 0.35 * len(names) + 1.6))
    ax = fig.subplots()
    ax.boxplot([d if d.size else [np.nan] for d in data], orientation="horizontal",
               tick_labels=names)
    if all(d.size and (d > 0).all() for d in data):
        ax.set_xscale("log")
    ax.set(xlabel=f"held-out {header(o.metric, o.metric)} (draws that ran ok)",
           title=f"{o.metric} on {spec.scenarios.holdout} held-out plants, each family tuned "
                 f"with {spec.trials} trials")
    written.append(_save(fig, out / f"holdout_{o.metric}.png"))
    twins = per_df[per_df["kind"] == TWIN_KINDS["T_0 first, then constant"]]
    if not twins.empty:
        laws = [n for n in names if (twins["family"] == n).any()]
        ratios = []
        for n in laws:
            a = per_df[(per_df["family"] == n) & (per_df["kind"] == "tuned")].set_index("draw")
            b = twins[twins["family"] == n].set_index("draw")
            ok = (a["status"] == "ok") & (b["status"] == "ok")
            ratios.append((a[o.metric][ok] / b[o.metric][ok]).values)
        fig = Figure(figsize=(8.5, 0.35 * len(laws) + 1.6))
        ax = fig.subplots()
        ax.boxplot([r if r.size else [np.nan] for r in ratios], orientation="horizontal",
                   tick_labels=laws)
        ax.axvline(1.0, color="k", lw=0.8)
        ax.set(xlabel=f"{o.metric} of the law / {o.metric} of its twin (T_0 first, then "
                      "constant, as many samples; per held-out plant)",
               title="Sampling laws against their twins at equal computation "
                     "(< 1: the law wins)")
        written.append(_save(fig, out / "equal_period.png"))
    return written


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    return path
