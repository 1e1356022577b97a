"""Does the supervisor help? The paper's claim measured (docs/results.md, issue 3).

``python examples/supervision_effect.py`` prints Markdown: supervised vs unsupervised
ratios (below 1 the first run named wins), with the reading options (literal vs
direction-memory, paper vs quadratic prediction) and the lambda- and gamma-supervised
variants; unsupervised runs at other constant c_0, to see where the gain comes from; and
the findings, each computed from these runs.
"""

import numpy as np
from results_common import (
    bullets,
    deg,
    factor,
    holds,
    identical,
    names,
    num,
    percent,
    run,
    same,
    span,
    table,
)

from adaptarm.experiments.paper import RULE_ALONE
from adaptarm.experiments.verdicts import summarize

CONSTANTS = (5.0, 1e2, 1e4, 1e5, 1e6, 5e6)
#: The long run of the trace rule alone [s].
LONG = 4.0
KEYS = ("ise", "ise_j2", "max_abs_error", "max_abs_error_j2")


def horizons(name):
    sup = run(name).config.supervisor
    return f"{name} (N1 = {sup.n1}, N2 = {sup.n2})"


def pairs():
    """``(key, label, supervised run, unsupervised run)`` of the first table."""
    u51, u52 = run("paper-5.1-unsupervised"), run("paper-5.2-unsupervised")
    diff = {"estimator.acceleration": "difference"}
    return [
        ("5.1", horizons("paper-5.1") + " / paper-5.1-unsupervised", run("paper-5.1"), u51),
        ("captions", horizons("paper-5.1-captions") + " / paper-5.1-unsupervised",
         run("paper-5.1-captions"), u51),
        ("literal", "paper-5.1, literal rule / paper-5.1-unsupervised",
         run("paper-5.1", {"supervisor.rule": "literal"}), u51),
        ("quadratic", "paper-5.1, quadratic prediction / paper-5.1-unsupervised",
         run("paper-5.1", {"supervisor.prediction": "quadratic"}), u51),
        ("difference", "paper-5.1, finite-difference acceleration / same unsupervised",
         run("paper-5.1", diff), run("paper-5.1-unsupervised", diff)),
        ("5.2", "paper-5.2-fixed-period / paper-5.2-unsupervised",
         run("paper-5.2-fixed-period"), u52),
        ("lambda", "paper-5.2-lambda / paper-5.2-unsupervised", run("paper-5.2-lambda"), u52),
        ("gamma", "paper-5.2, gamma supervised (c = c_0) / paper-5.2-unsupervised",
         run("paper-5.2-fixed-period", {"supervisor.parameter": "gamma"}), u52),
    ]


def ratios(a, b):
    return {k: a.metrics[k] / b.metrics[k] for k in KEYS}


def constants_table(s51, consts):
    def row(label, m):
        return [label, f"{m['ise']:.3e}", f"{m['ise_j2']:.3e}",
                f"{deg(m['max_abs_error']):.4f}", f"{m['final_param_error']:.2e}"]
    c0 = s51.config.estimator.c0
    rows = [row(f"paper-5.1 (supervised, c_0 = {num(c0)} at k = 0)", s51.metrics)]
    rows += [row(f"paper-5.1-unsupervised, constant c_0 = {num(c)}", r.metrics)
             for c, r in consts.items()]
    return table(["run", "ISE", "ISE joint 2", "max abs e [deg]", "final param. error"], rows)


def headline(r, runs):
    c_runs = ("5.1", "captions", "5.2")
    ok = all(r[k][m] < 1 for k in c_runs for m in KEYS)
    peaks = [1 / r[k]["max_abs_error"] for k in c_runs]
    s51, u51 = runs["5.1"][2], runs["5.1"][3]
    return (f"**The paper's claim {holds(ok)} against its own baseline**: c_k supervision "
            f"makes total ISE {factor(r['5.1']['ise'])} (5.1) and {factor(r['5.2']['ise'])} "
            f"(5.2), joint-2 ISE (the joint of Fig. 5) {factor(r['5.1']['ise_j2'])} (5.1), "
            f"and the peak error {span(peaks, '.2g')}x lower. The final relative parameter "
            f"error goes from {num(u51.metrics['final_param_error'], '.2g')} to "
            f"{num(s51.metrics['final_param_error'], '.2g')} (5.1).")


def c_path(s51):
    a, sup = s51.arrays, s51.config.supervisor
    c1 = a["c"][1]
    clip = f"clipped to c_max = {num(sup.c_max)}" if c1 >= sup.c_max else "inside its bounds"
    trend = "falls" if a["c"][-1] < a["c"][1] else "rises"
    return (f"In paper-5.1 the supervisor's first step sets c_1 = {num(c1, '.3g')} "
            f"({clip}; ||W F W^T|| peaks at {num(np.nanmax(a['wfw_norm']), '.2g')}), and as F "
            f"shrinks (lambda = {s51.config.estimator.lam:g}) c_k {trend} to "
            f"{a['c'][50]:.3g} by sample 50 and {a['c'][-1]:.3g} at the end: the supervised "
            "run adapts like one with a small constant c. Unsupervised runs at other "
            "constant c_0:")


def against_constants(s51, consts):
    m = s51.metrics
    best_c = min(consts, key=lambda c: consts[c].metrics["ise"])
    b = consts[best_c].metrics
    ise, peak = m["ise"] / b["ise"], m["max_abs_error"] / b["max_abs_error"]
    adds = ("the loss-driven tuning adds nothing to the total over a well-chosen constant "
            "on this arm" if ise >= 1 else "the supervised run beats every constant listed")
    out = [f"Against the *best* constant c_0 of this list ({num(best_c)}) the supervised run "
           f"is {percent(ise, 'better', 'worse')} in total ISE ({num(m['ise'], '.3g')} vs "
           f"{num(b['ise'], '.3g')}), its peak error {percent(peak)} "
           f"({deg(m['max_abs_error']):.3f} vs {deg(b['max_abs_error']):.3f} deg): {adds} "
           "(the reproduction's claim 1 compares the two on its grid of c_0, for 5.1 and "
           "5.2: docs/paper-reproduction.md)."]
    beat = [c for c in consts if consts[c].metrics["ise_j2"] < m["ise_j2"]]
    u = consts[max(consts)].metrics
    vs_start = holds(m["ise_j2"] < u["ise_j2"])
    vs_best = holds(all(m["ise_j2"] <= consts[c].metrics["ise_j2"] for c in consts))
    text = ""
    if beat:
        j2 = [m["ise_j2"] / consts[c].metrics["ise_j2"] for c in beat]
        text = (f"the constants c_0 = {names([num(c) for c in beat])} track joint 2 "
                f"{span(j2, '.2g')}x better than the supervised run (ISE "
                f"{num(min(consts[c].metrics['ise_j2'] for c in beat), '.2g')} to "
                f"{num(max(consts[c].metrics['ise_j2'] for c in beat), '.2g')} vs "
                f"{num(m['ise_j2'], '.2g')}). ")
    out.append(f"On joint 2, {text or 'no constant of the list tracks better. '}**So "
               f"\"the supervised design yields a much better transient\" (Fig. 5) {vs_start} "
               f"against c_0 = {num(max(consts))} and {vs_best} against the best constant "
               "c_0 of the list.**")
    return out


def readings(runs):
    s51 = runs["5.1"][2]
    out = []
    why = (", because rho's moves depend only on the sign of J_k - J_(k-1) and on the cap "
           "g_k, and these coincide at every sample", ", for the same reason")
    for i, (key, what) in enumerate((("captions", "The horizons"),
                                     ("quadratic", "The prediction form (paper vs quadratic)"))):
        alike = identical(s51, runs[key][2])
        out.append(f"{what}: the trajectories of {horizons('paper-5.1')} and "
                   f"{runs[key][1].split(' / ')[0]} {'are ' * alike}{same(alike)}"
                   f"{why[i] if alike else ''}.")
    lit, dm = runs["literal"][2], s51
    rho_l, rho_d = lit.arrays["rho"], dm.arrays["rho"]
    moves_l, moves_d = np.nonzero(np.diff(rho_l))[0], np.nonzero(np.diff(rho_d))[0]
    rel = abs(lit.metrics["ise"] / dm.metrics["ise"] - 1)
    track = ("bit-identical" if identical(lit, dm) else
             f"equal to {int(np.floor(-np.log10(rel)))} digits in ISE" if rel > 0 else
             "equal in ISE")
    sup = dm.config.supervisor
    out.append(f"**literal vs direction-memory.** The literal rule's rho last moves at sample "
               f"{moves_l[-1] + 1 if moves_l.size else 0} (then stays at {rho_l[-1]:.3g}: the "
               "sign(0) = 0 defect of docs/readings.md section 6); direction-memory moves rho "
               f"at {moves_d.size} samples (rho up to {rho_d.max():.3g}). The tracking is "
               f"{track}: c_k = rho ||W F W^T|| + c_bar ends at {lit.arrays['c'][-1]:.3g} "
               f"(literal) and {dm.arrays['c'][-1]:.3g} (direction-memory), c_bar = "
               f"{sup.c_bar:g}, whatever rho does once F is small. Default: `{sup.rule}`.")
    return out


def remark4(r, runs):
    lam = runs["lambda"][2]
    facts = summarize({"default": lam,
                       "alone": run("paper-5.2-lambda", RULE_ALONE),
                       "alone-4s": run("paper-5.2-lambda",
                                       {**RULE_ALONE, "simulation.duration": LONG}),
                       "clipped": run("paper-5.2-lambda", {"supervisor.trace_guard": "none"})})
    a = lam.arrays

    def over(f):
        first = (f" from t = {f['first_trace_violation_t']:.3g} s"
                 if f["trace_violations"] else "")
        return f"at {f['trace_violations']} of {f['n_samples']} samples{first}"

    al4 = facts["alone-4s"]
    top = (f", with lambda_k at its upper bound lambda_max at {al4['lam_at_max']:.0%} of "
           "samples" if al4["lam_at_max"] > 0 else "")
    return (f"**Remark 4 (lambda supervised)**, with our values (the paper gives none; see "
            f"the scenario file): ISE {factor(r['lambda']['ise'])} than unsupervised 5.2, "
            f"joint 2 {factor(r['lambda']['ise_j2'])}; lambda_k moves in "
            f"[{a['lam'].min():.2f}, {a['lam'].max():.2f}]. The trace rule c_k = lambda "
            "||W F W^T|| / (T_r (1 - lambda - delta)) alone (c_k unclipped, no guard) has "
            f"trace(F_k) > T_r {over(facts['alone'])} over {lam.config.simulation.duration:g} s "
            f"and {over(al4)} over {LONG:g} s{top}; clipping its c_k into [c_min, c_max] "
            "without the guard: "
            f"{over(facts['clipped'])}. adaptarm's `trace_guard = \"scale\"` (default) "
            f"rescales F_(k+1) to trace T_r and acts at {facts['default']['guard_acted']} of "
            f"{facts['default']['n_samples']} samples in paper-5.2-lambda; tests/"
            "test_supervisor.py constructs a case no c_k can hold (lambda pinned).")


def gamma(r, runs):
    g, sup = runs["gamma"][2].arrays["gamma"], runs["gamma"][2].config.supervisor
    top = np.nonzero(g >= sup.gamma_max)[0]
    stays = top.size and np.all(g[top[0]:] >= sup.gamma_max)
    where = (f"gamma goes to its upper bound {sup.gamma_max:g} at sample {top[0]} and "
             f"{'stays there' if stays else 'leaves it again'}" if top.size else
             f"gamma stays in [{g.min():.3g}, {g.max():.3g}]")
    return (f"gamma supervised (c_k = c_0 kept): ISE {factor(r['gamma']['ise'])} than "
            f"unsupervised 5.2; {where} (gamma_k = rho_k gamma_(k-1) + gamma_bar with "
            f"rho_0 = {sup.rho0:g}).")


def invariants(runs):
    facts = summarize({k: v[2] for k, v in runs.items()})
    ok = all(f["in_domain"] for f in facts.values())
    return (f"Invariants: in every supervised run above, c_k and lambda_k stay inside "
            f"their bounds at every sample: {holds(ok)}. The property tests "
            "of tests/test_supervisor.py (random admissible configurations, and runs where "
            "the loss oscillates) check these, gamma_k in (0, 2), trace(F_k) <= T_r with the "
            "guard and F_k positive definite at every sample; tests/test_simulate.py checks "
            "V_(k+1) <= lambda_k V_k at every sample with c_k supervised (Theorem 1 (ii)).")


def main():
    runs = {key: (key, label, a, b) for key, label, a, b in pairs()}
    r = {key: ratios(a, b) for key, (_, _, a, b) in runs.items()}
    print(table(["supervised vs unsupervised", "ISE ratio", "ISE ratio joint 2",
                 "max abs e ratio", "max abs e ratio joint 2"],
                [[label] + [f"{r[key][k]:.3g}" for k in KEYS]
                 for key, (_, label, _, _) in runs.items()]))
    print()
    print(headline(r, runs))
    s51 = runs["5.1"][2]
    consts = {c: run("paper-5.1-unsupervised", {"estimator.c0": c}) for c in CONSTANTS}
    print()
    print(f"**But most of that gain is not the loss-driven tuning; it is leaving c_0 = "
          f"{num(s51.config.estimator.c0)}.** " + c_path(s51))
    print()
    print(constants_table(s51, consts))
    print()
    print(bullets(against_constants(s51, consts) + readings(runs)
                  + [remark4(r, runs), gamma(r, runs), invariants(runs)]))


if __name__ == "__main__":
    main()
