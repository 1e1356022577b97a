"""The scripts that print the first sections of docs/results.md: their findings' logic.

examples/unsupervised_variants.py, supervision_effect.py and sampling_effect.py share
examples/results_common.py. The fast tests check the words chosen by conditions, the
same-start twin of a sampling law (on a short run), and a finding on made-up runs; the
slow ones run each script whole and check that it prints its tables and findings.
"""

import re
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import adaptarm

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
sys.path.insert(0, str(EXAMPLES))

import results_common as rc  # noqa: E402
import sampling_effect as se  # noqa: E402
import supervision_effect as sv  # noqa: E402


def test_words_follow_the_numbers():
    assert rc.holds(True) == "holds" and rc.holds(False) == "does not hold"
    assert rc.factor(0.02) == "50x lower" and rc.factor(1.5) == "1.5x higher"
    assert rc.factor(1.0) == "equal"
    assert rc.percent(1.115, "better", "worse") == "11.5 % worse"
    assert rc.percent(0.94) == "6.0 % lower"
    assert rc.better(0.9) == "better" and rc.better(1.1) == "worse"
    assert rc.span([0.5, 0.5]) == "0.5" and rc.span([3.3, 5.1], ".2g", "x") == "3.3x to 5.1x"
    assert rc.names([]) == "none" and rc.names(["a"]) == "a"
    assert rc.names(["a", "b", "c"]) == "a, b and c"
    assert rc.num(5e6) == "5e6" and rc.num(1.5e-7, ".2g") == "1.5e-7" and rc.num(100.0) == "100"
    assert rc.same(True) == "identical" and rc.same(False) == "differ"


def test_table():
    assert rc.table(["a", "b"], [["1", "2"]]) == "| a | b |\n|---|---|\n| 1 | 2 |"


def test_twin_periods_start_at_t0_and_keep_the_sum():
    periods = se.twin_periods(6e-4, 1429, 6e-4 + 1428 * 7e-4)
    assert periods[0] == 6e-4 and periods[1] == 7e-4  # exactly the bound, not an ulp off
    assert len(periods) == 1430 and len(set(periods[1:])) == 1
    periods = se.twin_periods(6e-4, 11, 6e-4 + 10 * 5.5e-4)
    assert sum(periods[:11]) == pytest.approx(6e-4 + 10 * 5.5e-4, rel=1e-12)


def test_the_same_start_twin_of_a_law_at_its_bound_is_the_law():
    """Law 2 sits at T_max after its first period T_0: its twin is the same run, sample for
    sample, and takes the law's number of samples (a short run of Fig. 10's conditions)."""
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {**se.FIG10, "simulation.duration": 0.05})
    law = adaptarm.simulate(cfg)
    period = law.arrays["period"]
    assert period[0] == cfg.sampling.t0 and np.all(period[1:] == cfg.sampling.t_max)
    twin = adaptarm.simulate(cfg.with_changes({
        "sampling.law": "sequence",
        "sampling.periods": se.twin_periods(cfg.sampling.t0, len(period), period.sum())}))
    assert twin.metrics["n_samples"] == law.metrics["n_samples"]
    assert rc.identical(law, twin)
    mean = adaptarm.simulate(cfg.with_changes(
        {"sampling.law": "constant", "sampling.t0": float(period.mean())}))
    assert not rc.identical(law, mean)  # the first interval differs


def _run(ise, ise_j2, peak):
    return SimpleNamespace(metrics={"ise": ise, "ise_j2": ise_j2, "max_abs_error": peak,
                                    "final_param_error": 0.0})


def test_the_fig5_verdict_turns_with_the_best_constant():
    consts = {5.0: _run(4.9e-6, 4.7e-7, 3e-3), 5e6: _run(2.6e-4, 1.9e-4, 1.5e-2)}
    worse = sv.against_constants(_run(5.3e-6, 2.4e-6, 2.3e-3), consts)
    assert "11.5 % worse" not in worse[0] and "8.2 % worse" in worse[0]
    assert "holds against c_0 = 5e6 and does not hold against the best" in worse[1]
    wins = sv.against_constants(_run(4.0e-6, 1e-7, 2.3e-3), consts)
    assert "better in total ISE" in wins[0] and "beats every constant" in wins[0]
    assert "holds against c_0 = 5e6 and holds against the best" in wins[1]


def _row(peak, peak_start, mean_period):
    return {"peak": peak, "peak_start": peak_start, "peak_mean": 1.0, "frac_t_min": 0.5,
            "mean_period": mean_period}


@pytest.mark.parametrize("rad, deg, word", [
    ((0.9, 1.0), (0.9, 1.0), "**holds**"),
    ((1.1, 1.0), (1.1, 1.0), "**does not hold**"),
    ((0.9, 0.95), (0.9, 1.0), "**depends on the law and on the unit of the error**"),
])
def test_the_faster_sampling_verdict(rad, deg, word):
    """Section 5.3's "improves the transient since sampled faster": a law faster on average
    that beats T_0 and no better than its same-start twin (the gain is the rate)."""
    slow = _row(1.0, 1.0, 7e-4)
    rows = {u: {"constant": _row(1.0, 1.0, 6e-4), **{law: slow for law in se.LAW_ORDER[1:]},
                "law4": _row(*vals, 5.4e-4)} for u, vals in (("rad", rad), ("deg", deg))}
    assert word in se.faster(rows)


@pytest.mark.slow
@pytest.mark.parametrize("script, needs", [
    ("unsupervised_variants.py", ["| scenario | variant |", "**What this shows.**"]),
    ("supervision_effect.py", ["| supervised vs unsupervised |", "**The paper's claim "]),
    ("sampling_effect.py", ["Driving error of joint 3 in **rad**", "claims, measured:**"]),
])
def test_the_script_prints_its_tables_and_findings(script, needs):
    out = subprocess.run([sys.executable, str(EXAMPLES / script)], capture_output=True,
                         text=True, check=True, timeout=600).stdout
    assert all(n in out for n in needs), out[:2000]
    assert not re.search(r"\bnan\b", out), "a finding printed a NaN"
    assert out.count("\n- ") >= 5


@pytest.mark.slow
@pytest.mark.parametrize("script, needs", [
    ("results_faults.py", ["| seed | status |", "**Actuator limits**", "V_(k+1) <= V_k holds"]),
    ("results_mujoco.py", ["| arm | MuJoCo against |", "| run | integrator |"]),
    ("results_payload.py", ["| estimator | m_payload_hat at", "When the arm's own"]),
    ("results_urdf.py", ["| robot | joints | W pi", "| robot | joints | parameters |"]),
    ("results_urdf_payload.py", ["| arm | estimator | tool_mass_hat", "| payload [kg] |"]),
    ("results_accuracy.py", ["| scenario | plant | status |", "- **ur5-payload**"]),
])
def test_the_later_sections_scripts_print_their_tables_and_findings(script, needs):
    """The scripts of the sections from "Faults, noise and limits" to "The simulator's
    accuracy": each runs whole and prints its tables and findings, none a NaN."""
    out = subprocess.run([sys.executable, str(EXAMPLES / script)], capture_output=True,
                         text=True, check=True, timeout=600).stdout
    assert all(n in out for n in needs), out[:2000]
    assert not re.search(r"\bnan\b", out), "a finding printed a NaN"  # Python's nan
