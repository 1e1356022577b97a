"""Regenerate the tuning section of docs/results.md (issue 19).

``python docs/update_tuning.py [--work DIR]`` runs

- ``adaptarm compare examples/compare_paper.toml --out DIR/compare`` (16 families, 14
  tuned with 50 trials x 8 training draws, 32 held-out draws), and
- ``adaptarm tune examples/tune_paper52_supervisor.toml --out DIR/supervisor`` (200
  trials x 32 training draws, 64 held-out draws),

then rewrites the text between the ``tune-results`` markers of docs/results.md with
their tables and the answers computed from them. ``DIR`` (default ``tune-results``)
keeps both studies: a rerun into the same folder resumes. Each folder's numerics
fingerprint (docs/fingerprint.py) is kept beside it (``compare.numerics``,
``supervisor.numerics``): a folder begun under other numerics (a default, reading or
kernel changed since) is refused, with what to delete.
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

from adaptarm.tune.compare_out import paired as compare_paired

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- tune-results:start", "<!-- tune-results:end -->"
sys.path.insert(0, str(ROOT / "docs"))
from fingerprint import tag  # noqa: E402  (docs/fingerprint.py)


def run(args: list[str]) -> float:
    """Run one adaptarm command from the repository root; its wall time [s]."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "adaptarm", *args], check=True, cwd=ROOT)
    return time.perf_counter() - t0


def fresh_study(folder: Path) -> None:
    """Refuse a study folder begun under other numerics; record them for a new one.

    The numerics fingerprint (docs/fingerprint.py) is kept beside the folder, in
    ``<folder>.numerics``: a resumed study reuses its stored trials, so a folder begun
    before the code moved a number would give that code's numbers.
    """
    from fingerprint import numerics

    now, rec = numerics(), folder.parent / f"{folder.name}.numerics"
    if folder.exists():
        was = rec.read_text().strip() if rec.is_file() else "unrecorded"
        if was != now:
            sys.exit(f"{folder}: begun under numerics {was}, {now} now (docs/fingerprint.py):"
                     f" its stored trials are another code's; delete {folder} and "
                     f"{rec.name} beside it, and run again")
        return
    folder.parent.mkdir(parents=True, exist_ok=True)
    rec.write_text(now + "\n")


def compare_study(work: Path) -> float:
    """``adaptarm compare examples/compare_paper.toml --out WORK/compare``: its wall time [s].

    Run or resumed under this code's numerics (:func:`fresh_study`).
    """
    fresh_study(work / "compare")
    args = ["compare", "examples/compare_paper.toml", "--out", str(work / "compare")]
    took = run(args)
    print(f"adaptarm {' '.join(args[:2])}: {took:.0f} s")
    return took


def paired(per: pd.DataFrame, a: str, b: str, metric: str = "ise") -> tuple:
    """Held-out draws of a against b (:func:`adaptarm.tune.compare_out.paired`).

    Mean ratio a / b over the draws both ran ok, a's win share, those draws, and the
    draws each failed.
    """
    p = compare_paired(per, a, b, metric)
    return p["ratio"], p["wins"], p["n"], p["failed_a"], p["failed_b"]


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
            f"median ISE law / twin (T_0 = {r['twin:mean(first_period)'] * 1e3:.4g} ms "
            f"first, then {r['twin:mean(held_period)'] * 1e3:.4f} ms) = "
            f"{r['law/twin:median']:.3g}, the law wins on {r['law_wins']:.0%} of "
            f"{int(r['paired_draws'])} draws; against the variant (its mean period from "
            f"t = 0): {r['law/mean-twin:median']:.3g}, {r['law_wins:mean-twin']:.0%}.")
    return lines


def _search_range(family: str, field: str) -> tuple[float, float] | None:
    """The search range of ``field`` in ``family`` of examples/compare_paper.toml."""
    import tomllib

    spec = tomllib.loads((ROOT / "examples" / "compare_paper.toml").read_text())
    for fam in spec.get("family", []):
        if fam["name"] == family:
            for x in fam.get("search", []):
                if x["field"] == field:
                    return float(x["low"]), float(x["high"])
    return None


def _compared(ratio: float, better: str, worse: str, same: str) -> str:
    """Words for a ratio a / b of ISEs: below 0.9 ``better``, above 1.1 ``worse``."""
    return better if ratio < 0.9 else worse if ratio > 1.1 else same


def verdicts(table: pd.DataFrame, per: pd.DataFrame, sup_dir: Path) -> list[str]:
    """What the runs say, each sentence computed from them (no number typed by hand)."""
    fam = table.set_index("family")
    med = fam["holdout_ok:median(ise)"]
    lines = []
    ratio, wins, n, _, _ = paired(per, "supervised c_k", "constant c_0")
    c0 = json.loads(fam.loc["constant c_0", "tuned"])["estimator.c0"]
    bounds = _search_range("constant c_0", "estimator.c0")
    at_bound = ""
    if bounds is not None and (c0 <= bounds[0] * 1.05 or c0 >= bounds[1] / 1.05):
        end = "lower" if c0 <= bounds[0] * 1.05 else "upper"
        at_bound = (f" The tuned constant, c_0 = {c0:.3g}, sits at the {end} end of its "
                    f"search range [{bounds[0]:.3g}, {bounds[1]:.3g}]"
                    + (": the best constant gain is the slowest adaptation the search "
                       "allowed." if end == "lower" else "."))
    paper = med["supervised c_k, paper values"]
    lines.append(
        f"- **A tuned c_k supervisor "
        f"{_compared(ratio, 'beats', 'is worse than', 'ties with')} the best constant c_0 "
        f"on held-out plants** (mean ISE ratio {ratio:.3g}; better on {wins:.0%} of "
        f"{n} plants). Both are about {paper / med['supervised c_k']:.2g}x (supervisor) "
        f"and {paper / med['constant c_0']:.2g}x (constant) better than the paper's "
        f"supervisor values in held-out median ISE." + at_bound)
    failed = {f: int(fam.loc[f, "holdout_failed_draws"]) for f in fam.index}
    worst = {f: k for f, k in failed.items() if k}
    held = pd.read_parquet(sup_dir / "holdout.parquet")
    scored = held["trial"].nunique()
    bad = held[held["status"] != "ok"]["trial"].nunique()
    lines.append(
        "- **Held-out failures**: "
        + ("; ".join(f"{f} fails on {k} of the held-out plants" for f, k in worst.items())
           if worst else "no tuned family fails on any held-out plant")
        + f"; in the 200-trial supervisor tune, {bad} of its {scored} best designs fail on "
        "some held-out plant.")
    laws = table[table["law/twin:median"].notna()].set_index("family")
    if len(laws):
        lines.append(_law_sentence(laws, med))
    for comp in ("Craig-Hsu-Sastry", "Slotine-Li"):
        if comp in med:
            r = med[comp] / med["constant c_0"]
            lines.append(
                f"- **{comp}, tuned**: held-out median ISE {r:.2g}x the tuned constant "
                f"c_0's ({_compared(r, 'better', 'worse', 'about the same')}), its worst "
                f"held-out plant {fam.loc[comp, 'holdout_ok:max(ise)']:.3g} against "
                f"{fam.loc['constant c_0', 'holdout_ok:max(ise)']:.3g}.")
    lines.append(
        "- Caveats: Slotine-Li's K_D and Lambda are feedback gains, so tuning them "
        "stiffens the loop, which the computed-torque families (Kp and Kv fixed) were not "
        "allowed; a verdict on the adaptation alone needs Kp and Kv searched in every "
        "family (not done here). One seed, and the budget of the file.")
    return lines


def _law_sentence(laws: pd.DataFrame, med: pd.Series) -> str:
    """The laws against their twins (T_0 first, then constant) and the variant."""
    def beaten(col, wins):
        beat, rest = laws[laws[col] < 0.9], laws[laws[col] >= 0.9]
        if not len(beat):
            return f"none of the {len(laws)} laws beats it"
        lo, hi = beat[wins].min(), beat[wins].max()
        return (f"{len(beat)} of {len(laws)} laws beat it, by a median ISE factor of "
                f"{1 / beat[col].max():.2g}-{1 / beat[col].min():.2g}, winning on "
                + (f"{lo:.0%}" if lo == hi else f"{lo:.0%}-{hi:.0%}") + " of the plants"
                + ("; " + ", ".join(f"{f} does not ({r:.3g})" for f, r in rest[col].items())
                   if len(rest) else ""))

    same = float(np.median(laws["law/twin:median"] / laws["law/mean-twin:median"]))
    return (
        "- **Tuned sampling laws against a fixed period at equal computation**: against "
        "the twin that starts as the law does (T_0 first, then the constant period of "
        "the law's sample count), " + beaten("law/twin:median", "law_wins") + ". Against "
        "the variant at the law's mean period from t = 0, " + beaten(
            "law/mean-twin:median", "law_wins:mean-twin") + f"; the median law / twin "
        f"ratio is {same:.3g}x the law / variant one (median over the laws): "
        + _compared(1 / same, "the variant's different start makes the law look better",
                    "the variant's different start makes the law look worse",
                    "how the twin starts changes little")
        + ". Against the tuned constant c_0 at T_0 (held-out median "
        f"{med['constant c_0']:.3g}), the best tuned law's median is "
        f"{laws.index.map(med).min():.3g}: "
        + ("the laws do not beat tuning c_0 alone (the law families keep the paper's "
           "supervisor; a law and a supervisor tuned together were not tried)."
           if laws.index.map(med).min() > med["constant c_0"] else
           "a tuned law beats tuning c_0 alone."))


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
        f"held-out, {fails['trial'].nunique()} fail on some of the 64 held-out plants"
        + (f" (draws {sorted(set(fails['draw'].astype(int)))}; "
           f"{'; '.join(sorted(set(fails['status'])))})" if len(fails) else "")
        + f"; {int((trials['failed_draws'] > 0).sum())} of {len(trials)} trials failed on a "
        "training plant."]
    return lines


def section(work: Path, timing: str) -> str:
    """The generated part of the results section, between its markers."""
    cmp_dir, sup_dir = work / "compare", work / "supervisor"
    table = pd.read_parquet(cmp_dir / "compare.parquet")
    per = pd.read_parquet(cmp_dir / "holdout_per_draw.parquet")
    cmp_md = (cmp_dir / "compare.md").read_text().strip()
    sup_md = (sup_dir / "summary.md").read_text().strip().split("\n", 2)[2]
    return "\n".join([
        f"{START} by docs/update_tuning.py {tag('docs/update_tuning.py')} -->",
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
        "",
        "**What this says** (each sentence computed from the runs above):",
        "",
        *verdicts(table, per, sup_dir),
        "",
        f"Both studies took {timing}.",
        END,
    ])


def main() -> None:
    """Run both studies and rewrite the section."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", type=Path, default=ROOT / "tune-results")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    took, resumed = [], [d for d in ("compare", "supervisor") if (args.work / d).exists()]
    took.append(compare_study(args.work))
    args_ = ["tune", "examples/tune_paper52_supervisor.toml", "--out",
             str(args.work / "supervisor")]
    fresh_study(args.work / "supervisor")
    took.append(run(args_))
    print(f"adaptarm {' '.join(args_[:2])}: {took[-1]:.0f} s")
    timing = (f"{sum(took):.0f} s here ({took[0]:.0f} s the comparison, {took[1]:.0f} s "
              "the supervisor tune" + (f"; resumed: {', '.join(resumed)})" if resumed else ")"))
    doc = ROOT / "docs" / "results.md"
    text = doc.read_text()
    new = section(args.work, timing)
    if START in text:
        head, _, rest = text.partition(START)  # the old tag goes with the old block
        _, _, tail = rest.partition(END)
        text = head + new + tail
    else:
        text = text.rstrip("\n") + "\n\n" + new + "\n"
    doc.write_text(text)
    print(f"updated {doc.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
