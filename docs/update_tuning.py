"""Regenerate the tuning section of docs/results.md (issue 19).

``python docs/update_tuning.py [--work DIR]`` runs

- ``adaptarm compare examples/compare_paper.toml --out DIR/compare`` (16 families, 14
  tuned with 50 trials x 8 training draws, 32 held-out draws), and
- ``adaptarm tune examples/tune_paper52_supervisor.toml --out DIR/supervisor`` (200
  trials x 32 training draws, 64 held-out draws),

then rewrites the text between the ``tune-results`` markers of docs/results.md with
their tables and the answers computed from them. ``DIR`` (default ``tune-results``)
keeps both studies: a rerun into the same folder resumes; delete it after changing
the loop's defaults, or the studies are refused as another config's.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- tune-results:start -->", "<!-- tune-results:end -->"


def run(args: list[str]) -> float:
    """Run one adaptarm command from the repository root; its wall time [s]."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "adaptarm", *args], check=True, cwd=ROOT)
    return time.perf_counter() - t0


def paired(per: pd.DataFrame, a: str, b: str, metric: str = "ise") -> tuple:
    """Mean ratio a / b over held-out draws where both ran ok, and a's win share."""
    x = per[(per["family"] == a) & (per["kind"] == "tuned")].set_index("draw")
    y = per[(per["family"] == b) & (per["kind"] == "tuned")].set_index("draw")
    ok = (x["status"] == "ok") & (y["status"] == "ok")
    r = (x[metric][ok] / y[metric][ok]).values
    return float(np.mean(x[metric][ok]) / np.mean(y[metric][ok])), float(np.mean(r < 1)), \
        int(ok.sum()), int((x["status"] != "ok").sum()), int((y["status"] != "ok").sum())


def answers(table: pd.DataFrame, per: pd.DataFrame) -> list[str]:
    """The computed answers, one bullet each."""
    fam = table.set_index("family")
    lines = []
    ratio, wins, n, fa, fb = paired(per, "supervised c_k", "constant c_0")
    lines.append(
        f"- **Tuned supervisor vs the best constant c_0, held-out plants**: mean ISE ratio "
        f"supervised / constant = {ratio:.3g} over the {n} draws both ran; the supervisor "
        f"wins on {wins:.0%} of them; failed draws: supervised {fa}, constant {fb}. "
        f"(The tuned constant is c_0 = "
        f"{json.loads(fam.loc['constant c_0', 'tuned'])['estimator.c0']:.3g}.)")
    ratio, wins, n, fa, fb = paired(per, "supervised c_k", "supervised c_k, paper values")
    lines.append(f"- Tuned vs the paper's supervisor values (both at constant T_0): mean ISE "
                 f"ratio {ratio:.3g}, tuned wins on {wins:.0%} of {n} draws.")
    ranking = table.sort_values("holdout_ok:median(ise)")
    lines.append("- Ranking by held-out median ISE (draws that ran ok): " + "; ".join(
        f"{r['family']} {r['holdout_ok:median(ise)']:.3g}" for r in ranking.to_dict("records")
    ) + ".")
    laws = table[table["law/twin:median"].notna()]
    for r in laws.to_dict("records"):
        lines.append(
            f"- {r['family']}: mean period {r['holdout:mean(mean_period)'] * 1e3:.4f} ms; "
            f"median ISE law / equal-period constant = {r['law/twin:median']:.3g}, the law "
            f"wins on {r['law_wins']:.0%} of {int(r['paired_draws'])} draws.")
    return lines


def supervisor_answers(sup_dir: Path) -> list[str]:
    """Importances and held-out failures of the supervisor tune."""
    trials = pd.read_parquet(sup_dir / "trials.parquet")
    held = pd.read_parquet(sup_dir / "holdout.parquet")
    summary = (sup_dir / "summary.md").read_text()
    imp = {}
    for line in summary.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 4 and cells[0].startswith(("supervisor.", "estimator.")):
            imp[cells[0]] = float(cells[3]) if cells[3] != "-" else float("nan")
    top = sorted(imp, key=lambda k: -imp[k])
    fails = held[held["status"] != "ok"]
    scored = sorted(set(held["trial"]))
    lines = [
        "- Importances (supervisor tune): " + ", ".join(f"{k} {imp[k]:.2f}" for k in top[:3])
        + "; the horizons: supervisor.n1 " + f"{imp.get('supervisor.n1', float('nan')):.2f}"
        + ", supervisor.n2 " + f"{imp.get('supervisor.n2', float('nan')):.2f}.",
        f"- Held-out robustness (supervisor tune): of the {len(scored)} best trials scored "
        f"held-out, {fails['trial'].nunique()} fail on some of the 64 held-out plants "
        f"(draws {sorted(set(fails['draw'].astype(int)))}; "
        f"{'; '.join(sorted(set(fails['status'])))}); "
        f"{int((trials['failed_draws'] > 0).sum())} of {len(trials)} trials failed on a "
        "training plant."]
    return lines


def section(work: Path) -> str:
    """The generated part of the results section, between its markers."""
    cmp_dir, sup_dir = work / "compare", work / "supervisor"
    table = pd.read_parquet(cmp_dir / "compare.parquet")
    per = pd.read_parquet(cmp_dir / "holdout_per_draw.parquet")
    cmp_md = (cmp_dir / "compare.md").read_text().strip()
    sup_md = (sup_dir / "summary.md").read_text().strip().split("\n", 2)[2]
    return "\n".join([
        START,
        "Generated by `python docs/update_tuning.py`.",
        "",
        "**Every family tuned at equal effort** (`adaptarm compare "
        "examples/compare_paper.toml`; held-out columns over 32 plants the search never "
        "saw; ISE in rad^2 s, periods in s):",
        "",
        cmp_md,
        "",
        "**Answers, computed from these runs:**",
        "",
        *answers(table, per),
        "",
        "**The supervisor tuned alone, with more effort** (`adaptarm tune "
        "examples/tune_paper52_supervisor.toml`: 200 trials x 32 training plants, 64 "
        "held-out; importance: PED-ANOVA of log10 mean ISE, best 10 % of trials against "
        "all):",
        "",
        sup_md,
        "",
        *supervisor_answers(sup_dir),
        END,
    ])


def main() -> None:
    """Run both studies and rewrite the section."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", type=Path, default=ROOT / "tune-results")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    for args_ in (["compare", "examples/compare_paper.toml", "--out", str(args.work / "compare")],
                  ["tune", "examples/tune_paper52_supervisor.toml", "--out",
                   str(args.work / "supervisor")]):
        print(f"adaptarm {' '.join(args_[:2])}: {run(args_):.0f} s")
    doc = ROOT / "docs" / "results.md"
    text = doc.read_text()
    new = section(args.work)
    if START in text:
        head, _, rest = text.partition(START)
        _, _, tail = rest.partition(END)
        text = head + new + tail
    else:
        text = text.rstrip("\n") + "\n\n" + new + "\n"
    doc.write_text(text)
    print(f"updated {doc.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
