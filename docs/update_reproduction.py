"""Regenerate docs/paper-reproduction.md, and the measured block of docs/readings.md.

``python docs/update_reproduction.py [OUT_DIR] [--work DIR]`` (default
./adaptarm-results): runs the full reproduction, then writes its findings. Every number
and comparison on both pages comes from this run, through the functions the report uses.

The equal-effort side of each comparison (:mod:`adaptarm.experiments.equal_effort`)
comes from ``adaptarm compare examples/compare_paper.toml`` in ``DIR/compare`` (default
``tune-results/compare``, where ``python docs/update_tuning.py`` puts it), resumed
there: a few seconds when update_tuning.py has just run it, a few minutes from nothing.
A folder begun under other numerics (docs/fingerprint.py), or holding another
comparison, is refused with what to delete (docs/update_tuning.py's ``compare_study``).
"""

import argparse
import sys
from pathlib import Path

from adaptarm.experiments import equal_effort
from adaptarm.experiments.notes import figure_notes
from adaptarm.experiments.paper import COMPARATOR_GAINS, RUNS
from adaptarm.experiments.report import METRICS, comparison_rows, grid_noise, readings
from adaptarm.experiments.reproduce import reproduce
from adaptarm.experiments.verdicts import PEAK_NOISE, noise_band

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from fingerprint import tag  # noqa: E402  (docs/fingerprint.py)
from update_tuning import compare_study  # noqa: E402  (docs/update_tuning.py)


def cell(text):
    """Escape a Markdown table cell."""
    return str(text).replace("|", "\\|")


def readings_table(facts):
    """The readings table as Markdown lines."""
    lines = ["| reading (vs the default) | run / default | ISE ratio | max abs e ratio "
             "| final param. error ratio | detail |", "|---|---|---|---|---|---|"]
    for r in readings(facts):
        lines.append(f"| {cell(r['what'])} | {r['run']} / {r['against']} | {r['ise']:.3g} "
                     f"| {r['max_abs_error']:.3g} | {r['final_param_error']:.3g} "
                     f"| {cell(r['detail'])} |")
    return lines


#: A reading's effect on a verdict, in the readings table.
EFFECT = {"flips": "**flips the verdict**", "moves": "moves numbers, verdict kept",
          "none": "changes nothing", "undecided": "no verdict (runs stop)"}


def reading_table(c):
    """A claim's open readings as a table, then their numbers in a collapsed block."""
    rows = c.get("readings", [])
    if not rows:
        return []
    lines = ["| reading | verdict under it | effect | parts whose verdict changes | runs "
             "that end ok at the defaults, not under it |", "|---|---|---|---|---|"]
    for r in rows:
        flips = "; ".join(f"{w}: {a} -> {b}" for w, a, b in r["part_flips"]) or "none"
        lines.append(f"| {cell(r['words'])} | {r['verdict']} | {EFFECT[r['effect']]} | "
                     f"{cell(flips)} | {len(r['not_ok'])} of {r['runs']} |")
    if c.get("reading_lines"):
        lines += ["", '??? note "The numbers under each reading that changes them"', ""]
        lines += [f"    - {x}" for x in c["reading_lines"]]
    return lines + [""]


def claim_lines(found):
    """The claims with their parts, and under each the readings that move it, as Markdown."""
    lines = []
    for c in found:
        numbers = c["numbers"]
        summary = c.get("readings_summary", "")
        if summary and numbers.startswith(summary):  # the table below says it
            numbers = numbers[len(summary):].strip()
        lines += [f"- **{c['claim']}** Verdict: **{c['verdict']}**. {numbers}"]
        lines += [f"  - {p['what']}: **{p['verdict']}**. {p['numbers']}" for p in c["parts"]]
        lines.append("")
        rows = c.get("readings", [])
        if rows:
            flips = [r["words"] for r in rows if r["effect"] == "flips"]
            lines += [(f"Of the {len(rows)} open readings re-run on this claim's runs, "
                       + (f"{'; '.join(flips)} {'flips' if len(flips) == 1 else 'flip'} "
                          "its verdict:" if flips else "none flips its verdict:")), ""]
        lines += reading_table(c)
    return lines


def comparator_lines(res, facts):
    """The comparators' section: gains, every run's metrics, the sanity checks."""
    lines = ["## Every run", "",
             "Same arm, reference and initial estimates within each experiment. Gains of the",
             "comparators: the paper gives none. `craig` and `slotine-li` below are the best",
             "of the 81-set scan of `python examples/tune_comparators.py` on",
             "paper-5.1-unsupervised; the `craig-gamma-*` runs are the tuning grid of claim 5.",
             ""]
    for kind, gains in COMPARATOR_GAINS.items():
        lines.append(f"- {kind}: " + ", ".join(f"`{k.split('.')[1]} = {v}`"
                                                 for k, v in gains.items()))
    lines += ["", "| run | controller / variant | " + " | ".join(
        f"{h} [{u}]" for _, h, u in METRICS).replace("|e|", "abs e") + " | status |",
        "|---|---|" + "---|" * len(METRICS) + "---|"]
    for r in comparison_rows(res):
        lines.append(f"| {r['run']} | {cell(r['label'])} | " + " | ".join(
            f"{r[k]:.3e}" for k, *_ in METRICS) + f" | {cell(r['status'])} |")
    ct, half = facts["5.1-ct-true"], facts["5.1-ct-true-half-period"]
    lines += ["", f"Computed torque with the true parameters tracks to "
              f"{ct['max_abs_error']:.3g} rad at T_0 = {ct['t0']:g} s and to "
              f"{half['max_abs_error']:.3g} rad at {half['t0']:g} s (ratio "
              f"{half['max_abs_error'] / ct['max_abs_error']:.3g}): the residue is the lag "
              "of the held torque. Final relative parameter error, from "
              f"{facts['5.1-ct-initial']['final_param_error']:.3g} (5.1) and "
              f"{facts['5.2-ct-initial']['final_param_error']:.3g} (5.2) at the start: "
              + "; ".join(f"{rid} {facts[rid]['final_param_error']:.3g}" for rid in (
                  "5.1-craig", "5.1-slotine-li", "5.2-craig", "5.2-slotine-li")) + ".", ""]
    return lines


def side_by_side_lines(summary, cmp_dir: Path):
    """The section that sets the paper's framing beside equal effort.

    From the compare's tables in ``cmp_dir``.
    """
    import pandas as pd

    facts = summary["facts"]
    table = pd.read_parquet(cmp_dir / "compare.parquet")
    per = pd.read_parquet(cmp_dir / "holdout_per_draw.parquet")
    rows = equal_effort.side_by_side(facts, noise_band(facts), table, per)
    note = equal_effort.frozen_note(equal_effort.frozen_estimates(summary["results"], facts),
                                    facts)
    return equal_effort.markdown_lines(rows, note)


def page(summary, equal=None):
    """docs/paper-reproduction.md as lines; ``equal``: the side-by-side section's."""
    res, facts = summary["results"], summary["facts"]
    lines = [
        "# Reproduction of De la Sen & Almansa (2002)", "",
        "Command: `adaptarm reproduce` (writes `adaptarm-results/`: `report.html`, the",
        "figures `fig05_theta2.png` ... as PNG and SVG, `metrics.csv` (units in the",
        "headers), `runs/*.nc`, `arm_5.1.gif`). This page: `python",
        f"docs/update_reproduction.py`; {len(summary['results'])} runs ({len(RUNS)} at "
        "adaptarm's defaults, the rest the readings' variants that re-evaluate each verdict), "
        f"{summary['wall_s']:.1f} s wall time",
        "for this reproduction on the machine that wrote this page.", "",
        "How each formula is read, and the options: [readings.md](readings.md).", "",
        "Every verdict below is computed by `adaptarm.experiments.verdicts` from the runs.",
        f"Ratios below 1 favour the first run named. ISE ratios within {noise_band(facts):.0%}"
        f" of 1 are no measurable difference, peak and set-point errors within {PEAK_NOISE:.0%}.",
        grid_noise(facts), "", "## The paper's claims", ""]
    lines += claim_lines(summary["claims"])
    lines += list(equal or [])
    lines += ["## Figures", "", "| figure | the paper says | our runs |", "|---|---|---|"]
    for name, (claim, seen) in figure_notes(res, facts).items():
        lines.append(f"| `{name}` | {cell(claim)} | {cell(seen)} |")
    lines += ["", "## Where the paper can be read more than one way", "",
              "Each reading that is an option (docs/readings.md), against the run with "
              "the default:", ""]
    lines += readings_table(facts) + [""]
    lines += comparator_lines(res, facts)
    return lines


def measured_block(summary):
    """The generated section of docs/readings.md."""
    found = {c["claim"].split(":")[0]: c for c in summary["claims"]}
    lines = ["Generated by `python docs/update_reproduction.py` from a full `adaptarm "
             "reproduce`. Ratios: the run with the reading changed / the run with "
             "adaptarm's default.", ""]
    lines += readings_table(summary["facts"]) + [""]
    for key in ("Remark 2", "Remark 4"):
        c = found[key]
        lines += [f"**{c['claim']}** Verdict: **{c['verdict']}**. {c['numbers']}", ""]
    return lines


def main():
    """Run the reproduction and write both pages."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", type=Path, default=Path("adaptarm-results"))
    ap.add_argument("--work", type=Path, default=HERE.parent / "tune-results",
                    help="update_tuning.py's folder; the comparison is in its compare/")
    args = ap.parse_args()
    compare_study(args.work)
    summary = reproduce(args.out_dir)
    lines = page(summary, side_by_side_lines(summary, args.work / "compare"))
    # its title, then the comment that marks it generated
    lines[1:1] = ["", f"<!-- generated by python docs/update_reproduction.py "
                  f"{tag('docs/update_reproduction.py')} -->"]
    (HERE / "paper-reproduction.md").write_text("\n".join(lines))
    doc = HERE / "readings.md"
    text = doc.read_text()
    start, end = "<!-- measured: generated", "<!-- /measured -->"
    head = text[:text.index(start)]
    marker = (f"{start} by docs/update_reproduction.py; do not edit by hand "
              f"{tag('docs/update_reproduction.py')} -->")
    body = "\n".join(measured_block(summary))
    doc.write_text(head + marker + "\n" + body + "\n" + end + text.split(end, 1)[1])
    held = sum(c["verdict"] == "holds" for c in summary["claims"])
    print(f"wrote docs/paper-reproduction.md and docs/readings.md from "
          f"{len(summary['results'])} runs; {held} of {len(summary['claims'])} claims hold")


if __name__ == "__main__":
    main()
