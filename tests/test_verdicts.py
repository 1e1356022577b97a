"""Verdict logic on synthetic facts: a claim that holds, one that does not, one that depends."""

import pytest

from adaptarm.experiments import verdicts as V
from adaptarm.experiments.paper import GRID, GRID_NOISE, grid_ids


def facts(ise=1.0, **kw):
    """One run's facts: every key the claims read, with neutral values."""
    f = {"status": "ok", "supervised": False, "adaptive": False, "in_domain": True,
         "ise": ise, "c0": 5e6, "t0": 6e-4, "t_min": 5e-4, "t_max": 7e-4,
         "mean_period": 6e-4, "frac_t_min": 0.0, "frac_t_max": 0.0, "k_bound": 10.0,
         "n_samples": 100, "c_over_k": 0, "first_c_over_k": -1, "c_at_first": float("nan"),
         "wfw_at_first": float("nan"), "trace_violations": 0, "lam_at_max": 0.0,
         "guard_acted": 0, "first_trace_violation_t": float("nan"), "final_param_error": 0.1}
    for key in ("ise", "max_abs_error", "rms_error_after_tf"):
        for j in (1, 2, 3):
            f[f"{key}_j{j}"] = ise
    f["max_abs_error"] = f["rms_error_after_tf"] = ise
    f.update(kw)
    return f


def sampling(ad_ise, ad_peak, law2):
    s = {"5.2-fig10-constant": facts(1.0), "5.2-fixed-period": facts(1.0),
         "5.2-fig10-adaptive": facts(ad_ise, max_abs_error_j3=ad_peak, mean_period=7e-4,
                                     frac_t_max=0.99), "5.2-adaptive": facts(law2)}
    return V.claim_sampling(s)


@pytest.mark.parametrize("numbers,verdict", [((0.5, 0.5, 0.5), V.HOLDS),
                                             ((1.5, 1.2, 1.4), V.FAILS),
                                             ((0.5, 1.2, 1.0), V.DEPENDS)])
def test_sampling_claim_follows_its_parts(numbers, verdict):
    c = sampling(*numbers)
    assert c["verdict"] == verdict
    assert [p["verdict"] for p in c["parts"]] == [
        V.HOLDS if x < 1 - (V.PEAK_NOISE if i == 1 else V.ISE_NOISE) else V.FAILS
        for i, x in enumerate(numbers)]
    assert "samples slower on average" in c["numbers"]


def test_no_measurable_difference_is_not_an_improvement():
    c = sampling(0.95, 0.995, 1.05)
    assert c["verdict"] == V.FAILS
    assert all("no measurable difference" in p["numbers"] for p in c["parts"])


def _supervision(sup51, sup52, best=1.0, base=10.0, joint2=None):
    s = {}
    for g, sup in (("5.1", sup51), ("5.2", sup52)):
        ours, _ = grid_ids(g)
        for j, rid in zip(GRID, ours, strict=True):
            s[rid] = facts(base if j == 0 else (best if j == 3 else 2 * best), c0=5e6 / 10**j)
        s["5.1-supervised-text" if g == "5.1" else "5.2-fixed-period"] = facts(sup)
    if joint2 is not None:
        s["5.1-supervised-text"]["ise_j2"] = joint2
    return s


def test_supervision_holds_against_baseline_and_best_constant():
    c = V.claim_supervision(_supervision(0.5, 0.5))
    assert c["verdict"] == V.HOLDS and all(p["verdict"] == V.HOLDS for p in c["parts"])
    assert "c_0 = 5000" in c["parts"][2]["numbers"]  # the grid's best, j = 3


def test_supervision_depends_when_only_the_baseline_is_beaten():
    c = V.claim_supervision(_supervision(2.0, 0.5))
    verdicts = [p["verdict"] for p in c["parts"]]
    assert verdicts[:2] == [V.HOLDS, V.HOLDS] and verdicts[2] == V.DEPENDS
    assert c["verdict"] == V.DEPENDS


def test_supervision_per_joint_can_differ_from_the_total():
    c = V.claim_supervision(_supervision(0.5, 0.5, joint2=3.0))
    assert c["parts"][2]["verdict"] == V.HOLDS  # total
    assert c["parts"][3]["verdict"] == V.DEPENDS  # joint 2 of 5.1 worse
    assert c["verdict"] == V.DEPENDS


def test_supervision_fails_against_its_own_baseline():
    c = V.claim_supervision(_supervision(20.0, 20.0))
    assert c["verdict"] == V.FAILS


def test_craig_like_with_like():
    s = {}
    for g in ("5.1", "5.2"):
        ours, craig = grid_ids(g)
        for j, (o, c) in enumerate(zip(ours, craig, strict=True)):
            s[o] = facts(4.0 if j == 0 else 1.0 + j, c0=5e6 / 10**j)
            s[c] = facts(2.0 if j == 0 else 1.5, status="ok" if j < 5 else "diverged")
        s[f"{g}-unsupervised"]["ise"] = 4.0
        s[f"{g}-craig"] = facts(0.1)
    c = V.claim_craig(s)
    assert [p["verdict"] for p in c["parts"]] == [V.HOLDS, V.HOLDS]  # 2 and 2/1.5
    assert c["verdict"] == V.HOLDS
    for g in ("5.1", "5.2"):  # the best Craig gets 10x better: no longer comparable
        s[grid_ids(g)[1][2]]["ise"] = 0.2
    c = V.claim_craig(s)
    assert [p["verdict"] for p in c["parts"]] == [V.HOLDS, V.FAILS]
    assert c["verdict"] == V.DEPENDS
    s[grid_ids("5.1")[1][6]]["ise"] = 1e-9  # a diverged run is never the best
    assert V.claim_craig(s)["verdict"] == V.DEPENDS


def _horizons(i0, i1, i6, n2, hi_lo):
    s = {f"5.2-fig11-n1-{n}": facts(v) for n, v in ((0, i0), (1, i1), (6, i6))}
    s.update({f"5.2-fig12-n2-{n}": facts(v) for n, v in zip((0, 2, 3), n2, strict=True)})
    s["5.2-n1-3-n2-1"], s["5.2-n1-1-n2-3"] = facts(1.0), facts(hi_lo)
    return V.claim_horizons(s)


def test_horizons_claim_fig11_wants_the_longer_horizon_better():
    """Fig. 11: the error improves as N1 grows (N1 = 6 better than N1 = 1), not the reverse."""
    good = _horizons(10.0, 1.0, 0.5, (1.0, 0.5, 0.5), 2.0)
    assert good["verdict"] == V.HOLDS
    reverse = _horizons(10.0, 0.5, 1.0, (1.0, 0.5, 0.5), 2.0)
    assert reverse["parts"][1]["verdict"] == V.FAILS and reverse["verdict"] == V.DEPENDS
    assert _horizons(1.0, 1.0, 1.0, (1.0, 1.0, 1.0), 1.0)["verdict"] == V.FAILS


def test_domains_and_remarks():
    s = {"a": facts(supervised=True), "b": facts(adaptive=True, in_domain=False),
         "c": facts()}
    c = V.claim_domains(s)
    assert c["verdict"] == V.FAILS and "1 of 2" in c["numbers"] and "failing: b" in c["numbers"]
    s["b"]["in_domain"] = True
    assert V.claim_domains(s)["verdict"] == V.HOLDS
    r2 = {"5.1-supervised-text": facts(c_over_k=3, first_c_over_k=1, c_at_first=5e7,
                                       wfw_at_first=6e9)}
    c = V.claim_remark2(r2)
    assert c["verdict"] == V.FAILS and "first at k = 1" in c["numbers"]
    r2["5.1-supervised-text"]["c_over_k"] = 0
    assert V.claim_remark2(r2)["verdict"] == V.HOLDS
    r4 = {"read-rule-alone": facts(), "read-rule-alone-4s": facts(
        trace_violations=5, first_trace_violation_t=2.5), "5.2-lambda": facts()}
    c = V.claim_remark4(r4)
    assert c["verdict"] == V.FAILS and "from t = 2.5 s" in c["numbers"]
    r4["read-rule-alone-4s"]["trace_violations"] = 0
    assert V.claim_remark4(r4)["verdict"] == V.HOLDS


def test_noise_band_is_measured_from_the_grid_runs():
    s = {"5.2-fig10-constant": facts(1.0)}
    assert V.noise_band(s) == V.ISE_NOISE  # the runs missing: the floor
    for t0, ise in zip(GRID_NOISE, (1.05, 1.234, 0.9), strict=True):
        s[f"5.2-grid-noise-{t0 * 1e3:g}ms"] = facts(ise)
    assert V.noise_band(s) == pytest.approx(0.24)
    assert V.compare(1.2, V.noise_band(s)) == "no measurable difference"
    assert V.combine([True, True]) == V.HOLDS and V.combine([False]) == V.FAILS
    assert V.combine([True, False]) == V.DEPENDS
