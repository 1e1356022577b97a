"""Verdicts on the paper's claims, computed from the runs (pure functions of their facts).

:func:`summarize` turns ``{run id: SimulationResult}`` into ``{run id: facts}``: the
run's metrics (SI units, see :mod:`adaptarm.results`) and a few facts from its record
(periods at their bounds, domain checks, the trace bound, c_k against K). Every claim
function takes only that dict, so a test can hand it synthetic facts.

Rules. A ratio ``a / b`` below 1 favours ``a``. ISE ratios within :func:`noise_band` of 1
are "no measurable difference": the larger of :data:`ISE_NOISE` and what moving a
constant period by a hair alone does to the joint-3 ISE (measured by the
``5.2-grid-noise-*`` runs); peak and set-point errors use :data:`PEAK_NOISE`.
"Comparable" means within a factor :data:`COMPARABLE`. A claim made
of several parts holds when every part holds, does not hold when none does, and
depends otherwise.
"""

from __future__ import annotations

import numpy as np

from adaptarm.experiments.grid import GRID_NOISE, grid_ids
from adaptarm.experiments.outcomes import (
    COMPARABLE,
    DEPENDS,
    FAILS,
    HOLDS,
    ISE_NOISE,
    PEAK_NOISE,
    RULE_ALONE_RUNS,
    combine,
    compare,
)
from adaptarm.experiments.sensitivity import with_readings
from adaptarm.experiments.verdicts_53 import claim_band, claim_long_horizons


def _g(x) -> str:
    return f"{x:.3g}"


def summarize(results) -> dict:
    """Facts of each run: its metrics plus what the claims read from its record.

    Added keys: ``supervised``, ``adaptive``, ``parameter``, ``in_domain`` (c_k,
    lambda_k, T_k inside their configured bounds at every sample), ``t0``, ``t_min``,
    ``t_max``, ``mean_period`` [s], ``frac_t_min``, ``frac_t_max``, ``trace_bound``,
    ``trace_violations`` (samples with trace(F_k) > T_r), ``first_trace_violation_t`` [s],
    ``guard_acted``, ``lam_at_max`` (fraction of samples at lambda_max), ``k_bound``,
    ``c0``, ``c_over_k`` (samples k >= 1 with c_k > K), ``first_c_over_k`` (that k, or
    -1), ``c_at_first``, ``wfw_at_first``, ``lambda_bound``, ``singular`` (samples
    where Remark 4's rule has no finite c_k: lambda_k >= 1 - delta; 0 unless lambda is
    supervised) and ``singular_before_breach`` (those before the first trace breach).
    """
    from adaptarm.experiments.laws import fraction_at_bounds
    from adaptarm.values import initial_gain

    out = {}
    for rid, res in results.items():
        cfg, a = res.config, res.arrays
        sup, smp = cfg.supervisor, cfg.sampling
        lo, hi = sup.bounds()
        f = dict(res.metrics)
        f.update(supervised=bool(sup.active), adaptive=bool(smp.adaptive),
                 parameter=sup.parameter, t0=smp.t0, t_min=smp.t_min, t_max=smp.t_max,
                 k_bound=sup.k_bound, c0=cfg.estimator.c0)
        period = a["period"]
        f["mean_period"] = float(period.mean())
        f["frac_t_min"], f["frac_t_max"] = fraction_at_bounds(period, smp.t_min, smp.t_max)
        ok = res.status == "ok"
        if sup.active:
            ok &= bool(np.all((a["c"] >= sup.c_min) & (a["c"] <= sup.c_max)))
        if sup.active and sup.parameter == "lambda":
            # the default domain [delta, 1 - delta) excludes its top (lambda_bound "open")
            top = a["lam"] < hi if sup.lambda_bound == "open" else a["lam"] <= hi
            ok &= bool(np.all((a["lam"] >= lo) & top))
        if smp.adaptive:
            ok &= bool(np.all((period >= smp.t_min) & (period <= smp.t_max)))
        f["in_domain"] = ok
        t_r = sup.trace_bound if sup.trace_bound is not None else float(
            np.trace(initial_gain(cfg.estimator.f0, len(res.param_names))))
        over = a["trace_f"] > t_r * (1 + 1e-12)
        f.update(trace_bound=float(t_r), trace_violations=int(over.sum()),
                 first_trace_violation_t=float(a["t"][over][0]) if over.any() else np.nan,
                 guard_acted=int(a["trace_guard"].sum()),
                 lam_at_max=float(np.mean(a["lam"] >= hi * (1 - 1e-12))))
        # samples at lambda_k >= 1 - delta, where the trace rule has no finite c_k (in
        # floating point 1 - lambda_k - delta is a rounding residue there, and c_k is
        # c_max or ~1e17 ||W F W^T|| / T_r), and how many came before the first breach
        singular = (a["lam"] >= 1.0 - sup.delta) if sup.parameter == "lambda" else \
            np.zeros(len(a["t"]), bool)
        first = int(np.argmax(over)) if over.any() else len(a["t"])
        f.update(lambda_bound=sup.lambda_bound, singular=int(singular.sum()),
                 singular_before_breach=int(singular[:first].sum()))
        above = np.nonzero(a["c"][1:] > sup.k_bound)[0] + 1
        f.update(c_over_k=int(above.size), first_c_over_k=int(above[0]) if above.size else -1,
                 c_at_first=float(a["c"][above[0]]) if above.size else np.nan,
                 wfw_at_first=float(a["wfw_norm"][above[0]]) if above.size else np.nan)
        out[rid] = f
    return out


def noise_band(s) -> float:
    """The ISE band of "no measurable difference": max(:data:`ISE_NOISE`, grid noise).

    The grid noise is the largest ``|ISE_j3 / ISE_j3(T_0) - 1|`` over the runs at a
    constant period a hair from T_0 (rounded up to a percent); without those runs,
    :data:`ISE_NOISE`.
    """
    ids = [f"5.2-grid-noise-{t0 * 1e3:g}ms" for t0 in GRID_NOISE]
    base = "5.2-fig10-constant"
    if base not in s or not all(i in s for i in ids):
        return ISE_NOISE
    worst = max(abs(s[i]["ise_j3"] / s[base]["ise_j3"] - 1) for i in ids)
    return max(ISE_NOISE, float(np.ceil(worst * 100) / 100))


def _part(what, outcomes, numbers) -> dict:
    return {"what": what, "verdict": combine(outcomes), "numbers": numbers}


def _joints(f) -> list[int]:
    return sorted(int(k[5:]) for k in f if k.startswith("ise_j"))


def _ratio(s, a, b, key):
    return s[a][key] / s[b][key]


def best_of(s, ids, key="ise"):
    """The run of ``ids`` with the lowest ``key`` among those that ended ok."""
    ok = [i for i in ids if i in s and s[i]["status"] == "ok"]
    return min(ok, key=lambda i: s[i][key])


def claim_supervision(s, noise=ISE_NOISE) -> dict:
    """Claim 1: supervised c_k beats constant c_0, against the baseline and the best c_0."""
    pairs = (("5.1", "5.1-supervised-text", "5.1-unsupervised"),
             ("5.2", "5.2-fixed-period", "5.2-unsupervised"))
    parts = []
    for label, ref in (("the paper's baseline", None), ("the best constant", "best")):
        tot, joint, txt_t, txt_j = [], [], [], []
        for group, sup, base in pairs:
            other = best_of(s, grid_ids(group)[0]) if ref else base
            r = _ratio(s, sup, other, "ise")
            tot.append(compare(r, noise) == "better")
            txt_t.append(f"{group} {_g(r)} ({compare(r, noise)}; c_0 = {s[other]['c0']:g})")
            js = [(j, _ratio(s, sup, other, f"ise_j{j}")) for j in _joints(s[sup])]
            joint += [compare(x, noise) == "better" for _, x in js]
            txt_j.append(f"{group}: " + ", ".join(f"joint {j} {_g(x)}" for j, x in js))
        parts.append(_part(f"Against {label}, total ISE", tot,
                           "ISE supervised / constant c_0: " + "; ".join(txt_t) + "."))
        parts.append(_part(f"Against {label}, per joint", joint,
                           "ISE ratio per joint, " + "; ".join(txt_j) + "."))
    base_total, *_ = parts
    if base_total["verdict"] != HOLDS:
        verdict = FAILS if base_total["verdict"] == FAILS else DEPENDS
    else:
        verdict = combine(p["verdict"] == HOLDS for p in parts)
    return {"claim": "Supervised c_k gives a smaller transient tracking error than constant "
                     "c_0.", "verdict": verdict, "parts": parts,
            "numbers": "Supervised runs: 5.1-supervised-text (5.1), 5.2-fixed-period (5.2, "
                       "constant T_0). Best constant: the lowest total ISE on the tuning "
                       "grid c_0 = 5e6 / 10^j, j = 0..6."}


def claim_sampling(s, noise=ISE_NOISE) -> dict:
    """Claim 2: adaptive sampling improves the transient further (Fig. 10)."""
    ad, co = "5.2-fig10-adaptive", "5.2-fig10-constant"
    r_ise = _ratio(s, ad, co, "ise_j3")
    r_peak = _ratio(s, ad, co, "max_abs_error_j3")
    r_52 = _ratio(s, "5.2-adaptive", "5.2-fixed-period", "ise")
    parts = [_part("Fig. 10 conditions (N1 = 3, N2 = 0), joint-3 ISE",
                   [compare(r_ise, noise) == "better"],
                   f"adaptive / constant T_0: {_g(r_ise)} ({compare(r_ise, noise)})."),
             _part("Fig. 10 conditions, joint-3 peak error",
                   [compare(r_peak, PEAK_NOISE) == "better"],
                   f"adaptive / constant T_0: {_g(r_peak)} ({compare(r_peak, PEAK_NOISE)})."),
             _part("N1 = 5, N2 = 2, total ISE", [compare(r_52, noise) == "better"],
                   f"Law 2 / constant T_0: {_g(r_52)} ({compare(r_52, noise)}).")]
    f = s[ad]
    pace = "slower" if f["mean_period"] > f["t0"] else "faster"
    return {"claim": "Adaptive sampling improves the transient further.",
            "verdict": combine(p["verdict"] == HOLDS for p in parts), "parts": parts,
            "numbers": f"Law 2, C = 1, joint 3: the period sits at T_max at "
                       f"{f['frac_t_max']:.1%} and at T_min at {f['frac_t_min']:.1%} of "
                       f"samples; mean T_k {f['mean_period']:.4g} s against T_0 = "
                       f"{f['t0']:.4g} s, so the loop samples {pace} on average."}


def claim_horizons(s, noise=ISE_NOISE) -> dict:
    """Claim 3: moderate horizons help (Figs 11, 12; section 5.3) and N2 <= N1."""
    def j3(rid, key="ise_j3"):
        return s[rid][key]

    i0, i1, i6 = (j3(f"5.2-fig11-n1-{n}") for n in (0, 1, 6))
    n2 = {n: f"5.2-fig12-n2-{n}" for n in (0, 2, 3)}
    rows = [("supervision on: N1 = 1 vs N1 = 0 (Fig. 11 (a), (b))", i1 / i0, noise),
            ("a longer correction horizon: N1 = 6 vs N1 = 1 (Fig. 11 (b), (c))", i6 / i1,
             noise)]
    for n in (2, 3):
        rows.append((f"a prediction horizon: N2 = {n} vs N2 = 0, N1 = 5 (Fig. 12)",
                     j3(n2[n]) / j3(n2[0]), noise))
        rows.append((f"the set-point error after t_f: N2 = {n} vs N2 = 0 (Fig. 12)",
                     j3(n2[n], "rms_error_after_tf_j3") / j3(n2[0], "rms_error_after_tf_j3"),
                     PEAK_NOISE))
    rows.append(("N2 not above N1: (N1, N2) = (3, 1) vs (1, 3)",
                 j3("5.2-n1-3-n2-1") / j3("5.2-n1-1-n2-3"), noise))
    parts = [_part(what, [compare(r, band) == "better"],
                   f"joint-3 {'RMS error after t_f' if band == PEAK_NOISE else 'ISE'} "
                   f"ratio {_g(r)} ({compare(r, band)}).") for what, r, band in rows]
    return {"claim": "Moderate horizons (below six samples) help, and N2 should not exceed "
                     "N1.", "verdict": combine(p["verdict"] == HOLDS for p in parts),
            "parts": parts,
            "numbers": f"Joint-3 ISE under adaptive sampling: N1 = 0 / 1 / 6 (N2 = 0): "
                       f"{i0:.3e} / {i1:.3e} / {i6:.3e} rad^2 s; N1 = 5, N2 = 0 / 2 / 3: "
                       + " / ".join(f"{j3(n2[n]):.3e}" for n in (0, 2, 3)) + " rad^2 s."}


def claim_domains(s, noise=ISE_NOISE) -> dict:
    """Claim 4: c_k, lambda_k and T_k stay in their domains and the loop stays stable."""
    runs = [rid for rid, f in s.items() if f["supervised"] or f["adaptive"]]
    # a run whose plant missed its tolerance (fixed-step RK4) is not evidence either way
    left_out = [rid for rid in runs if str(s[rid]["status"]).startswith("inaccurate")]
    runs = [rid for rid in runs if rid not in left_out]
    bad = [rid for rid in runs if not s[rid]["in_domain"]]
    return {"claim": "The supervised loop keeps c_k, lambda_k and T_k inside their domains "
                     "and stays stable.", "verdict": HOLDS if not bad else FAILS, "parts": [],
            "numbers": f"{len(runs) - len(bad)} of {len(runs)} supervised or adaptively "
                       "sampled runs kept every free parameter and period inside its "
                       "configured bounds at every sample and ended with status ok"
                       + (f"; failing: {', '.join(bad)}" if bad else "")
                       + (f"; left out, their plant beyond its tolerance (status "
                          f"'inaccurate'): {', '.join(left_out)}" if left_out else "") + "."}


def claim_craig(s, noise=ISE_NOISE) -> dict:
    """Claim 5: unsupervised comparable to Craig, like with like (untuned, and best)."""
    parts = []
    for label in ("each at its untuned setting (c_0 = 5e6, Gamma = I)",
                  "each at its best on the same grid"):
        ok, txt = [], []
        for group in ("5.1", "5.2"):
            ours, craig = grid_ids(group)
            a, b = (ours[0], craig[0]) if "untuned" in label else (best_of(s, ours),
                                                                  best_of(s, craig))
            r = _ratio(s, a, b, "ise")
            ok.append(1 / COMPARABLE <= r <= COMPARABLE)
            side = "comparable" if ok[-1] else ("better" if r < 1 else "worse")
            txt.append(f"{group} {_g(r)} ({side}; c_0 = {s[a]['c0']:g} vs {b})")
        parts.append(_part(f"Unsupervised vs Craig-Hsu-Sastry, {label}", ok,
                           "ISE unsupervised / Craig: " + "; ".join(txt) + "."))
    info = "; ".join(f"{g} {_g(_ratio(s, f'{g}-unsupervised', f'{g}-craig', 'ise'))}"
                     for g in ("5.1", "5.2"))
    return {"claim": "Without supervision the results are comparable to conventional "
                     "adaptive computed-torque control (Craig 1988).",
            "verdict": combine(p["verdict"] == HOLDS for p in parts), "parts": parts,
            "numbers": f"'Comparable': ISE within a factor {COMPARABLE:g}. Grid: j = 0..6 "
                       "decades of each side's rate knob, c_0 = 5e6 / 10^j and Gamma = 10^j "
                       "I (psi = 10); best = lowest total ISE among runs that end ok. For "
                       "reference, against Craig with the per-parameter gains of a finer "
                       f"81-set scan (not like with like): {info}."}


def claim_remark2(s, noise=ISE_NOISE) -> dict:
    """Remark 2: the saturation g_k keeps c_k <= K."""
    runs = [r for r in ("5.1-supervised-text", "5.1-supervised-captions", "5.2-fixed-period",
                        "5.2-adaptive") if r in s]
    broken = [r for r in runs if s[r]["c_over_k"] > 0]
    txt = []
    for r in broken:
        f = s[r]
        txt.append(f"{r}: c_k > K = {f['k_bound']:g} at {f['c_over_k']} of "
                   f"{f['n_samples'] - 1} updates, first at k = {f['first_c_over_k']} "
                   f"(c_k = {f['c_at_first']:.3g}, ||W F W^T|| = {f['wfw_at_first']:.3g})")
    c0 = ", ".join(sorted({f"{s[r]['c0']:g}" for r in runs}))
    return {"claim": "Remark 2: the saturation g_k keeps c_k below K.",
            "verdict": FAILS if broken else HOLDS, "parts": [],
            "numbers": ("; ".join(txt) + ". " if txt else "c_k <= K at every update. ")
                       + f"The paper's own c_0 ({c0}) already exceeds K: g_k bounds rho's "
                       "step, so it limits how fast c_k = rho_k ||W F W^T|| + c_bar moves "
                       "for a given norm, not c_k itself."}


def claim_remark4(s, noise=ISE_NOISE) -> dict:
    """Remark 4: the trace rule keeps trace(F_k) <= T_r for all time.

    Evidence: the rule alone (:data:`RULE_ALONE_RUNS`). A breach counts against the
    claim when the rule gave a finite c_k at every sample before it; a breach that
    follows samples at lambda_k = 1 - delta (the closed bound, where the rule has no
    finite c_k and adaptarm applies c_max) tests the bound's reading, not the rule.
    """
    alone = [r for r in RULE_ALONE_RUNS if r in s]
    guarded = [r for r in ("5.2-lambda", "5.2-lambda-4s") if r in s]
    genuine = [r for r in alone if s[r]["trace_violations"] and not
               s[r]["singular_before_breach"]]
    at_bound = [r for r in alone if s[r]["trace_violations"] and
                s[r]["singular_before_breach"]]

    def say(r):
        f = s[r]
        first = (f", from t = {f['first_trace_violation_t']:.4g} s"
                 if f["trace_violations"] else "")
        bound = (f"; lambda_k at 1 - delta (no finite c_k) at {f['singular']} samples, "
                 f"{f['singular_before_breach']} before the first breach"
                 if f["singular"] else "; lambda_k below 1 - delta throughout")
        return (f"{r} ({f['n_samples']} samples, lambda_bound {f['lambda_bound']}): "
                f"trace(F_k) > T_r at {f['trace_violations']}{first}{bound}")

    tail = (f" Breaches with the rule finite up to them: {', '.join(genuine)}."
            if genuine else " No breach with the rule finite up to it.")
    if at_bound:
        tail += (" Breaches only after lambda_k sat at the closed bound (the reading, not "
                 f"the rule): {', '.join(at_bound)}.")
    return {"claim": "Remark 4: the trace rule c_k = lambda_k ||W F W^T|| / (T_r (1 - "
                     "lambda_k - delta)) keeps trace(F_k) <= T_r for all time.",
            "verdict": FAILS if genuine else HOLDS, "parts": [],
            "numbers": "The rule alone (c_k unclipped, no guard): "
                       + "; ".join(say(r) for r in alone) + "." + tail + " adaptarm's "
                       "default (c_k clipped to [c_min, c_max], trace guard): " + "; ".join(
                           f"{say(r)}, guard acted at {s[r]['guard_acted']} samples"
                           for r in guarded) + "."}


#: The claim functions, in the report's order; each ``fn(facts, noise=band) -> dict``
#: (the ISE band is unused by those that compare no ISE).
CLAIMS = (claim_supervision, claim_sampling, claim_horizons, claim_long_horizons,
          claim_band, claim_domains, claim_craig, claim_remark2, claim_remark4)


def claims(s) -> list[dict]:
    """Every claim: ``claim``, ``verdict``, ``numbers`` and ``parts`` (each with its own).

    ISE comparisons use :func:`noise_band` of ``s``. Each claim is evaluated on the runs
    at adaptarm's defaults, then re-evaluated under each open reading whose variant runs
    ``s`` holds: ``readings``, ``reading_lines``, ``readings_summary``
    (:func:`adaptarm.experiments.sensitivity.with_readings`).
    """
    noise = noise_band(s)
    return [with_readings(fn, s, noise) for fn in CLAIMS]
