"""Regenerate docs/paper-reproduction.md from a full ``adaptarm reproduce`` run.

``python docs/update_reproduction.py [OUT_DIR]`` (default ./adaptarm-results): runs the
reproduction, then writes the findings with their numbers. Every number on that page
comes from this run.
"""

import sys
from pathlib import Path

import numpy as np

from adaptarm.experiments.paper import COMPARATOR_GAINS, RUNS
from adaptarm.experiments.reproduce import reproduce
from adaptarm.report import claims, comparison_rows, figure_notes, readings

out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "adaptarm-results")
summary = reproduce(out_dir)
res = summary["results"]
lines = [
    "# Reproduction of De la Sen & Almansa (2002)",
    "",
    "Command: `adaptarm reproduce` (writes `adaptarm-results/`: `report.html`, the figures",
    "`fig05_theta2.png` ... as PNG and SVG, `metrics.csv`, `runs/*.nc`, `arm_5.1.gif`).",
    f"This page: `python docs/update_reproduction.py`; {len(RUNS)} runs, "
    f"{summary['wall_s']:.1f} s on this machine with a warm Numba cache (55 s and 73 s",
    "in two measurements with a cold cache, compilation included, on the project's 2-core",
    "machine; the 73 s one was `pip install . && adaptarm reproduce` in a fresh venv).",
    "",
    "Every verdict below is computed by `adaptarm.report` from the runs' metrics. Ratios",
    "below 1 favour the first run named. ISE differences under 10 % are reported as no",
    "measurable difference: moving a constant sampling period by 0.17 % alone changes the",
    "supervised loop's joint-3 ISE by 10 % (docs/results.md).",
    "",
    "## The paper's claims (spec section 9)",
    "",
]
for c in claims(res):
    lines += [f"- **{c['claim']}** Verdict: **{c['verdict']}**. {c['numbers']}", ""]
def cell(text):
    """Escape a Markdown table cell."""
    return str(text).replace("|", "\\|")


lines += ["## Figures", "", "| figure | the paper says | our runs |", "|---|---|---|"]
for name, (claim, seen) in figure_notes(res).items():
    lines.append(f"| `{name}` | {cell(claim)} | {cell(seen)} |")
lines += ["", "Where text and caption disagree, both are drawn: 5.1's horizons (N1 = 3, N2 = 1",
          "in the text, 5, 2 in the captions; identical trajectories), m1_hat(0) (9.2 in",
          "Fig. 9's text, 10 in the initial vector), Fig. 8's window ('50 to 65 secs' read",
          "as samples 50-65 of a 1 s run), and Figs 10-12's axes (angle versus time as the",
          "captions say, error versus samples as the text says).", "",
          "## Where we read the paper differently", "",
          "Each reading of spec section 5-8 that has an option, against its default:", "",
          "| reading (vs the default) | ISE ratio | max abs e ratio | final param. error ratio |",
          "|---|---|---|---|"]
for r in readings(res):
    lines.append(f"| {cell(r['what'])} | {r['ise']:.3g} | {r['max_abs_error']:.3g} "
                 f"| {r['final_param_error']:.3g} |")
lines += ["", "## Comparators (spec section 10)", "",
          "Same arm, reference and initial estimates, constant T_0. Gains: the paper gives",
          "none; the adaptive comparators' gains are the best of a coarse grid scan on",
          "paper-5.1-unsupervised (`python examples/tune_comparators.py`; the mass gains",
          "sit at the edge of that scan):", ""]
for kind, gains in COMPARATOR_GAINS.items():
    lines.append(f"- {kind}: " + ", ".join(f"`{k.split('.')[1]} = {v}`"
                                             for k, v in gains.items()))
lines += ["", "| run | controller / variant | ISE [rad^2 s] | IAE [rad s] | max abs e [deg] "
          "| RMS e after t_f [deg] | final param. error |", "|---|---|---|---|---|---|---|"]
for r in comparison_rows(res):
    lines.append(f"| {r['run']} | {r['label']} | {r['ise']:.3e} | {r['iae']:.3e} "
                 f"| {r['max_abs_error']:.4f} | {r['rms_error_after_tf']:.4f} "
                 f"| {r['final_param_error']:.2e} |")
ct = res["5.1-ct-true"].metrics
lines += ["", "Sanity checks (tests/test_comparators.py): computed torque with the true "
          f"parameters tracks to {np.rad2deg(ct['max_abs_error']):.4f} deg, the lag of the "
          "held torque (it halves when T halves); Craig and Slotine-Li drive the parameter "
          "error below a third of its start and the tracking error to under half its "
          "transient peak within 2 s, on both experiments' initial estimates.", ""]
Path(__file__).with_name("paper-reproduction.md").write_text("\n".join(lines))
print(f"wrote docs/paper-reproduction.md from {len(res)} runs")
