"""Verdict logic on synthetic facts: a claim that holds, one that does not, one that depends."""

import pytest

from adaptarm.experiments import verdicts as V
from adaptarm.experiments.grid import GRID, GRID_NOISE, grid_ids


def facts(ise=1.0, **kw):
    """One run's facts: every key the claims read, with neutral values."""
    f = {"status": "ok", "supervised": False, "adaptive": False, "in_domain": True,
         "ise": ise, "c0": 5e6, "t0": 6e-4, "t_min": 5e-4, "t_max": 7e-4,
         "mean_period": 6e-4, "frac_t_min": 0.0, "frac_t_max": 0.0, "k_bound": 10.0,
         "n_samples": 100, "c_over_k": 0, "first_c_over_k": -1, "c_at_first": float("nan"),
         "wfw_at_first": float("nan"), "trace_violations": 0, "lam_at_max": 0.0,
         "guard_acted": 0, "first_trace_violation_t": float("nan"), "final_param_error": 0.1,
         "lambda_bound": "open", "singular": 0, "singular_before_breach": 0}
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
    # a breach after lambda_k sat at the closed bound 1 - delta (no finite c_k) tests the
    # bound's reading, not the rule; one with the rule finite up to it refutes the claim
    r4["read-closed-lambda-bound"] = facts(trace_violations=9, first_trace_violation_t=1.5,
                                           lambda_bound="closed", singular=40,
                                           singular_before_breach=40)
    c = V.claim_remark4(r4)
    assert c["verdict"] == V.HOLDS and "closed bound (the reading, not the rule): " \
        "read-closed-lambda-bound" in c["numbers"]
    r4["5.2-lambda-rule-pinned-0.5"] = facts(trace_violations=7, first_trace_violation_t=0.0012)
    c = V.claim_remark4(r4)
    assert c["verdict"] == V.FAILS
    assert "rule finite up to them: 5.2-lambda-rule-pinned-0.5." in c["numbers"]


def _band(ises, t0=6e-4):
    """Fig. 10's constant run (ISE 1) and a band run per half-width, ISE from ``ises``."""
    from adaptarm.experiments.grid import BANDS, band_id

    s = {"5.2-fig10-constant": facts(1.0)}
    for b, rid in zip((1 / 6, *BANDS), ["5.2-fig10-adaptive", *map(band_id, BANDS)],
                      strict=True):
        s[rid] = facts(ises[b], t0=t0, t_min=t0 * (1 - b), t_max=t0 * (1 + b))
    return V.claim_band(s)


def test_band_claim_wants_no_harm_up_to_20_percent_and_harm_beyond():
    ok = {1 / 6: 0.95, 0.1: 1.0, 0.2: 1.05, 0.3: 1.5, 0.5: 3.0}
    c = _band(ok)
    assert c["verdict"] == V.HOLDS and "+-16.7 %" in c["parts"][0]["numbers"]
    assert "against +-20 %" in c["parts"][1]["what"]
    assert _band({**ok, 0.2: 1.3})["parts"][0]["verdict"] == V.DEPENDS  # +-20 % harms
    flat = _band({b: 1.0 for b in ok})  # wider bands do no harm either: half the claim
    assert [p["verdict"] for p in flat["parts"]] == [V.HOLDS, V.FAILS]
    assert flat["verdict"] == V.DEPENDS


def _long(short, longer, within, over):
    from adaptarm.experiments.grid import LONG_N1, LONG_N2

    n1 = {0: "5.2-fig11-n1-0", 1: "5.2-fig11-n1-1", 3: "5.2-fig10-adaptive",
          5: "5.2-fig12-n2-0", 6: "5.2-fig11-n1-6", **{n: f"5.2-n1-{n}" for n in LONG_N1}}
    s = {rid: facts(10.0 if n == 0 else (short if n < 6 else longer)) for n, rid in n1.items()}
    s[n1[4]]["ise_j3"] = short / 2  # the best short horizon
    s.update({f"5.2-n1-2-n2-{m}": facts(within if m <= 2 else over) for m in LONG_N2})
    return V.claim_long_horizons(s)


def test_long_horizons_claim_compares_with_the_best_short_one():
    c = _long(1.0, 2.0, 1.0, 2.0)
    assert c["verdict"] == V.HOLDS and "(N1 = 4)" in c["parts"][0]["what"]
    assert "N1 = 12 4 (worse)" in c["parts"][0]["numbers"]  # 2 against the best, 0.5
    assert _long(1.0, 0.5, 1.0, 1.0)["verdict"] == V.FAILS  # longer better; N2 no matter
    assert _long(1.0, 2.0, 1.0, 1.0)["verdict"] == V.DEPENDS


def test_a_reading_that_flips_one_that_moves_and_one_that_changes_nothing():
    from adaptarm.experiments import sensitivity as S

    s = {"5.2-fig10-constant": facts(1.0), "5.2-fixed-period": facts(1.0),
         "5.2-fig10-adaptive": facts(0.5, max_abs_error_j3=0.5), "5.2-adaptive": facts(0.5)}
    # the variants: start-zero makes adaptive sampling worse (flips), the Frobenius norm
    # only moves a ratio, the literal rule leaves every number as it was
    s["5.2-fig10-adaptive@start-zero"] = facts(2.0, max_abs_error_j3=2.0)
    s["5.2-adaptive@start-zero"] = facts(2.0)
    s["5.2-adaptive@frobenius-norm"] = facts(0.4)
    s["5.2-adaptive@literal-rule"] = facts(0.5)
    c = S.with_readings(V.claim_sampling, s, V.ISE_NOISE)
    assert c["verdict"] == V.HOLDS
    got = {r["name"]: (r["effect"], r["verdict"]) for r in c["readings"]}
    assert got == {"start-zero": ("flips", V.FAILS), "frobenius-norm": ("moves", V.HOLDS),
                   "literal-rule": ("none", V.HOLDS)}
    assert c["numbers"].startswith(c["readings_summary"])
    assert 'flipped by trajectory.start_acceleration = "zero" (does not hold)' in c["numbers"]
    assert 'moved, verdict kept, by estimator.norm = "frobenius",' in c["numbers"]
    # a reading that flips a part but not the claim (depends either way) says which part
    d = {**s, "5.2-adaptive": facts(2.0),
         "5.2-fig10-adaptive@frobenius-norm": facts(0.5, max_abs_error_j3=1.0)}
    c2 = S.with_readings(V.claim_sampling, d, V.ISE_NOISE)
    assert c2["verdict"] == V.DEPENDS
    assert ('frobenius" (Fig. 10 conditions, joint-3 peak error: holds -> does not hold; '
            "N1 = 5, N2 = 2, total ISE: does not hold -> holds)") in c2["readings_summary"]
    assert 'unchanged by supervisor.rule = "literal"' in c["numbers"]
    flip, move = c["reading_lines"]
    assert "flips the verdict" in flip and "adaptive / constant T_0: 2 (worse)" in flip
    assert "Law 2 / constant T_0: 0.4 (better)" in move and "Fig. 10" not in move
    # a variant that did not end ok is said; a run the claim does not read adds no reading
    s["5.2-adaptive@frobenius-norm"]["status"] = "diverged"
    s["5.1-unsupervised@m1-9.2"] = facts(3.0)
    c = S.with_readings(V.claim_sampling, s, V.ISE_NOISE)
    assert "m1-9.2" not in {r["name"] for r in c["readings"]}
    assert "1 of the 1 runs it re-ran end ok at the defaults but not under it: " \
        "5.2-adaptive." in c["reading_lines"][1]


def test_noise_band_is_measured_from_the_grid_runs():
    s = {"5.2-fig10-constant": facts(1.0)}
    assert V.noise_band(s) == V.ISE_NOISE  # the runs missing: the floor
    for t0, ise in zip(GRID_NOISE, (1.05, 1.234, 0.9), strict=True):
        s[f"5.2-grid-noise-{t0 * 1e3:g}ms"] = facts(ise)
    assert V.noise_band(s) == pytest.approx(0.24)
    assert V.compare(1.2, V.noise_band(s)) == "no measurable difference"
    assert V.combine([True, True]) == V.HOLDS and V.combine([False]) == V.FAILS
    assert V.combine([True, False]) == V.DEPENDS


def test_every_run_a_verdict_reads_gets_the_readings_variants():
    """sensitivity.verdict_runs holds each run a claim reads (claim 4 reads them all;
    the 81-set Craig runs are claim 5's reference text, not its verdict)."""
    from adaptarm.experiments.paper import RUNS
    from adaptarm.experiments.sensitivity import read_runs, verdict_runs

    s = {spec.id: facts(supervised=True) for spec in RUNS}
    for fn in V.CLAIMS:
        _, seen, everything = read_runs(fn, s, V.ISE_NOISE)
        assert everything == (fn is V.claim_domains), fn.__name__
        if everything:
            continue
        missing = seen - set(verdict_runs()) - {"5.1-craig", "5.2-craig"}
        assert not missing, (fn.__name__, missing)
