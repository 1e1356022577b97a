"""The comparisons at equal effort: the sampling laws' twins start as the law does and do
its computation; the side-by-side verdicts of docs/paper-reproduction.md follow from
their numbers."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import adaptarm
from adaptarm.experiments import equal_effort as ee
from adaptarm.experiments.outcomes import FAILS, HOLDS
from adaptarm.tune.compare import TWIN, TWIN_MEAN, run_compare, twin_changes

ROOT = Path(__file__).resolve().parents[1]


def test_the_twin_starts_at_t0_and_takes_the_laws_number_of_samples():
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.duration": 0.05, "sampling.law": "law4", "sampling.c": 1e-4})
    law = adaptarm.simulate(cfg)
    n, t0 = law.metrics["n_samples"], cfg.sampling.t0
    assert law.arrays["period"][0] == t0 and np.ptp(law.arrays["period"]) > 0
    twin = adaptarm.simulate(cfg.with_changes(twin_changes(TWIN, t0, 0.05, n)))
    p = twin.arrays["period"]
    assert twin.metrics["n_samples"] == n and len(p) == n
    assert p[0] == t0  # the law's own first period
    held = p[1:]
    assert np.all(held == held[0]) and held[0] != t0
    assert twin.arrays["t"][-1] < 0.05 <= twin.arrays["t"][-1] + held[-1]
    # the variant does the same computation from another start
    var = adaptarm.simulate(cfg.with_changes(twin_changes(TWIN_MEAN, t0, 0.05, n)))
    assert var.metrics["n_samples"] == n and var.arrays["period"][0] != t0
    # no sample count (a run that failed early): T_0 throughout
    assert twin_changes(TWIN, t0, 0.05, None)["sampling.t0"] == t0


COMPARE = """base = "paper-5.2"
seed = 4
trials = 2
startup_trials = 2
[set]
"simulation.duration" = 0.05
"sampling.law" = "law4"
[scenarios]
train = 1
holdout = 2
[[scenarios.random]]
field = "robot.true_values.m1"
dist = "uniform"
low = 4.0
high = 5.0
[[objective]]
metric = "ise"
[[family]]
name = "law4"
[[family.search]]
field = "sampling.c"
low = 1e-6
high = 1.0
log = true
"""


def test_a_twins_cache_of_the_old_definition_is_run_again(tmp_path):
    spec, out = tmp_path / "c.toml", tmp_path / "o"
    spec.write_text(COMPARE)
    first = run_compare(spec, out)["table"]
    cache = out / "families" / "law4" / "twins.parquet"
    df = pd.read_parquet(cache)
    assert list(df["twin"]) == [TWIN] * 2 + [TWIN_MEAN] * 2
    # the file an older adaptarm wrote: the mean-period twin alone, no 'twin' column
    old = df[df["twin"] == TWIN_MEAN].drop(columns=["twin"]).assign(ise=lambda d: d.ise * 9)
    old.to_parquet(cache, index=False)
    again = run_compare(spec, out)["table"]
    assert list(pd.read_parquet(cache)["twin"]) == list(df["twin"])
    for col in ("law/twin:median", "law/mean-twin:median", "twin:mean(first_period)"):
        assert again.loc[0, col] == first.loc[0, col], col
    assert first.loc[0, "twin:mean(first_period)"] == 6e-4


def _per(ise: dict) -> pd.DataFrame:
    return pd.DataFrame([{"family": f, "draw": i, "kind": "tuned", "status": "ok", "ise": v}
                         for f, vals in ise.items() for i, v in enumerate(vals)])


def _table(names, laws=()):
    rows = [{"family": n, "tuned": json.dumps({"x": 1.0}), "law/twin:median": np.nan,
             "trials": 50}
            for n in names]
    rows += [{"family": f, "tuned": "{}", "law/twin:median": r, "law/twin:mean": r,
              "law/mean-twin:mean": rv, "law/mean-twin:median": rv} for f, r, rv in laws]
    return pd.DataFrame(rows)


@pytest.mark.parametrize("ratio,verdict,word", [(0.55, HOLDS, "comparable"),
                                                (1.9, HOLDS, "comparable"),
                                                (0.3, FAILS, "better"), (2.5, FAILS, "worse")])
def test_comparable_at_equal_effort_follows_the_ratio(ratio, verdict, word):
    craig = np.array([1.0, 2.0, 3.0])
    per = _per({ee.CONSTANT: craig * ratio, ee.CRAIG: craig})
    got = ee._equal_comparable(_table([ee.CONSTANT, ee.CRAIG]), per, ee.CRAIG)
    assert got["verdict"] == verdict
    assert f": {ratio:.3g} ({word})" in got["numbers"]


def test_supervisor_and_laws_at_equal_effort_follow_the_ratios():
    base = np.array([1.0, 2.0])
    table = _table([ee.CONSTANT, ee.SUPERVISED])
    for r, verdict in ((0.5, HOLDS), (0.95, FAILS), (1.5, FAILS)):
        per = _per({ee.SUPERVISED: base * r, ee.CONSTANT: base})
        assert ee._equal_supervisor(table, per, 0.1)["verdict"] == verdict
    laws = _table([], [("sampling law1", 0.5, 0.4), ("sampling law6", 0.97, 0.5)])
    got = ee._equal_sampling(laws, 0.1)
    assert got["verdict"] == "depends" and got["variant_verdict"] == HOLDS
    assert "law1 0.5 (better); law6 0.97 (no measurable difference) (1 of 2" in got["numbers"]


def test_the_side_by_side_block_lists_every_comparison_with_both_verdicts():
    rows = [{"title": t, "claim": "c.", "paper": {"what": "p", "numbers": "n.", "verdict": a},
             "equal": {"what": "e", "numbers": "m.", "verdict": b}}
            for t, a, b in (("A", HOLDS, FAILS), ("B", "depends", HOLDS))]
    lines = ee.markdown_lines(rows, note="why.")
    assert "| A | holds | does not hold |" in lines and "| B | depends | holds |" in lines
    assert "- **The paper's framing**, p: **holds**. n." in lines
    assert "- **At equal effort**, e: **does not hold**. m." in lines


def test_the_pages_side_by_side_verdicts_follow_its_numbers():
    """docs/paper-reproduction.md as generated: every comparison in the summary table
    with the verdicts of its section, and each 'comparable' verdict read off its ratio."""
    text = (ROOT / "docs" / "paper-reproduction.md").read_text()
    head = "## Each comparison in the paper's framing and at equal effort"
    assert head in text
    block = text.split(head, 1)[1].split("\n## ", 1)[0]
    summary = re.findall(r"^\| ([^|]+) \| ([a-z ]+) \| ([a-z ]+) \|$", block, re.M)
    assert [t for t, *_ in summary] == [ee.CRAIG, ee.SLOTINE, "supervisor vs constant c_0",
                                        "sampling laws vs a constant period"]
    for title, paper, equal in summary:
        sec = block.split(f"### {title}\n", 1)[1].split("\n### ", 1)[0]
        assert "- **The paper's framing**" in sec and f": **{paper}**." in sec
        eq = sec.split("- **At equal effort**", 1)[1]
        assert eq.split("**")[1] == equal
        m = re.search(r"/ [\w -]+: ([0-9.e+-]+) \((comparable|better|worse)\)", eq)
        if title in (ee.CRAIG, ee.SLOTINE):
            r = float(m.group(1))
            assert (m.group(2) == "comparable") == (0.5 <= r <= 2.0)
            assert (equal == HOLDS) == (m.group(2) == "comparable")
