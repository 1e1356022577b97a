"""Does adaptive sampling help? The paper's claims of section 5.2 measured (issue 4).

``python examples/sampling_effect.py`` prints Markdown for docs/results.md: Fig. 10's
conditions (c_k supervised, N1 = 3, N2 = 0), constant T_0 against each law, with the
driving error of joint 3 read in rad (as adaptarm computes) and in deg (as the paper's
trajectories (19) are written), and the findings, each computed from these runs. Each
law is also compared with two constant-period twins that take its number of samples:
the *same-start* twin (T_0 first, as the law starts, then a constant period) and the
*mean-period* twin (the law's mean period from t = 0). That separates "adaptive" from
"simply faster", and shows what the first interval alone does.
"""

import numpy as np
from results_common import bullets, deg, holds, identical, names, num, run, span, table

import adaptarm
from adaptarm.experiments.laws import LAW_ORDER, compare_laws, fraction_at_bounds
from adaptarm.experiments.paper import GRID_NOISE
from adaptarm.experiments.verdicts import PEAK_NOISE, combine, compare, noise_band, summarize

SCENARIO = "paper-5.2"
FIG10 = {"supervisor.n1": 3, "supervisor.n2": 0}
UNITS = ("rad", "deg")
#: The constants C of Law 2 tried for "alternative values of C are irrelevant".
C_VALUES = (1e-6, 1e-5, 1e-4, 1e-2, 1.0, 100.0)
#: "Bang-bang": at least this fraction of samples at a bound of the band.
BANG = 0.99
#: The period band the paper calls acceptable: +-20 % of T_0 (section 5.3, item 3).
ACCEPTABLE = 0.20


def twin_periods(t0: float, samples: int, total: float) -> list[float]:
    """Periods of the same-start twin of a law that took ``samples`` periods summing to
    ``total`` [s]: ``t0`` first (as the law starts), then the constant period that makes
    the same sum, so the twin takes the law's number of samples over the duration. The
    period is rounded to 12 significant digits, so that a law held at a bound after its
    first period (T_max, say) has a twin at exactly that bound, not an ulp beside it."""
    tc = float(f"{(total - t0) / (samples - 1):.12g}")
    return [t0] + [tc] * samples


def t0() -> float:
    """The nominal period T_0 of the scenario [s]."""
    return adaptarm.load_scenario(SCENARIO).sampling.t0


def cee(c: float) -> str:
    """A constant C as the page writes it: ``1e-6``, ``1e0``."""
    return num(c, ".0e")


def law_run(unit, law, more=None):
    return run(SCENARIO, {**FIG10, "sampling.error_unit": unit, "sampling.law": law,
                          **(more or {})})


def twins(row, t0):
    """The same-start and the mean-period twin of a row of :func:`compare_laws`."""
    total = row["samples"] * row["mean_period"]
    start = run(SCENARIO, {**FIG10, "sampling.law": "sequence",
                           "sampling.periods": twin_periods(t0, row["samples"], total)})
    mean = run(SCENARIO, {**FIG10, "sampling.law": "constant",
                          "sampling.t0": row["mean_period"]})
    return start, mean


def measure(unit):
    """Rows of :func:`compare_laws` for one unit, each with its twins' ratios added."""
    cfg = adaptarm.load_scenario(SCENARIO).with_changes({**FIG10, "sampling.error_unit": unit})
    rows = compare_laws(cfg)
    for r in rows:
        start, mean = twins(r, cfg.sampling.t0)
        r["twin_samples"] = start.metrics["n_samples"]
        for key, twin in (("start", start), ("mean", mean)):
            r[f"ise_{key}"] = r["ise_j3"] / twin.metrics["ise_j3"]
            r[f"peak_{key}"] = r["max_abs_error_j3"] / twin.metrics["max_abs_error_j3"]
        r["ise"] = r["ise_j3"] / rows[0]["ise_j3"]
        r["peak"] = r["max_abs_error_j3"] / rows[0]["max_abs_error_j3"]
    return {r["law"]: r for r in rows}


def law_table(unit, rows):
    head = ["law", "samples", "mean T [ms]", "ISE j3 / constant", "max abs e j3 / constant",
            "at T_min", "at T_max", "ISE j3 / same-start twin",
            "max abs e j3 / same-start twin", "ISE j3 / mean-period twin",
            "max abs e j3 / mean-period twin"]
    body = [[r["law"], str(r["samples"]), f"{r['mean_period'] * 1e3:.4f}", f"{r['ise']:.3f}",
             f"{r['peak']:.3f}", f"{r['frac_t_min']:.1%}", f"{r['frac_t_max']:.1%}",
             f"{r['ise_start']:.3f}", f"{r['peak_start']:.3f}", f"{r['ise_mean']:.3f}",
             f"{r['peak_mean']:.3f}"] for r in rows.values()]
    return f"Driving error of joint 3 in **{unit}**:\n\n" + table(head, body)


def grid():
    """Constant periods a hair from T_0: the runs, the table, and the ISE noise band."""
    t0 = adaptarm.load_scenario(SCENARIO).sampling.t0
    base = run(SCENARIO, {**FIG10, "sampling.law": "constant"}).metrics
    hair = {t: run(SCENARIO, {**FIG10, "sampling.law": "constant", "sampling.t0": t}).metrics
            for t in GRID_NOISE}
    facts = {"5.2-fig10-constant": base,
             **{f"5.2-grid-noise-{t * 1e3:g}ms": m for t, m in hair.items()}}
    band = noise_band(facts)
    body = [[f"{t * 1e3:.4f}", f"{m['ise_j3'] / base['ise_j3']:.3f}",
             f"{m['max_abs_error_j3'] / base['max_abs_error_j3']:.4f}"]
            for t, m in {t0: base, **hair}.items()]
    text = table(["constant T [ms]", "ISE j3 / at T_0", "max abs e j3 / at T_0"], body)
    ise = max(abs(m["ise_j3"] / base["ise_j3"] - 1) for m in hair.values())
    peak = max(abs(m["max_abs_error_j3"] / base["max_abs_error_j3"] - 1) for m in hair.values())
    move = max(abs(t / t0 - 1) for t in GRID_NOISE)
    finding = (f"**How much of a difference is real.** Moving a constant period by at most "
               f"{move:.2%} changes the joint-3 ISE by up to {ise:.1%} and the peak error by "
               f"up to {peak:.2%} only: the supervisor's discrete moves of rho land on other "
               f"samples. So ISE ratios within +-{band:.0%} are counted as noise of the "
               f"sample grid (the reproduction measures the same band), peak-error ratios "
               f"within +-{PEAK_NOISE:.0%}; the peak-error ratios carry the verdicts below.")
    return base, text, band, finding


def fig10(rows, band):
    """Law 2 at C = 1 against constant T_0 (Fig. 10)."""
    r, res = rows["rad"]["law2"], law_run("rad", "law2")
    raw = res.arrays["period_law_raw"][1:]
    peak = compare(r["peak"], PEAK_NOISE)
    same_deg = identical(res, law_run("deg", "law2"))
    return (f"*\"The transient is improved under adaptive sampling\"* (Fig. 10, Law 2, "
            f"C = {res.config.sampling.c:g}): **{holds(peak == 'better')}** in our runs. With "
            f"the error in rad, Law 2's raw period T_bar_k = C T_(k-1) / |d eps| is "
            f"{num(raw.min(), '.2g')} s to {num(raw.max(), '.2g')} s (median "
            f"{num(np.median(raw), '.2g')} s; recorded as `period_law_raw`), so T_k sits at "
            f"T_max = {res.config.sampling.t_max * 1e3:g} ms at {r['frac_t_max']:.1%} of "
            f"samples: the loop takes {1 - r['samples'] / rows['rad']['constant']['samples']:.0%} "
            f"fewer samples than at T_0 and the joint-3 peak error is {r['peak']:.3g}x that of "
            f"constant T_0 ({beyond(r['peak'], PEAK_NOISE)}; the ISE, {r['ise']:.3g}x: "
            f"{beyond(r['ise'], band)}). "
            f"Read in degrees, Law 2's run is {'unchanged' if same_deg else 'changed'}.")


def bang_bang(rows):
    at = {law: r["frac_t_min"] + r["frac_t_max"] for law, r in rows["rad"].items()}
    bang = [law for law in LAW_ORDER[1:] if at[law] >= BANG]
    both = [law for law in bang if min(rows["rad"][law]["frac_t_min"],
                                       rows["rad"][law]["frac_t_max"]) > 1 - BANG]
    side = (f"switching between the two bounds for {names(both)}" if both else
            "but each stays at one bound rather than switching between the two")
    sweep = {c: law_run("rad", "law2", {"sampling.c": c}) for c in C_VALUES}
    smp = sweep[1.0].config.sampling
    fr = {c: fraction_at_bounds(res.arrays["period"], smp.t_min, smp.t_max)
          for c, res in sweep.items()}
    alike = [c for c in C_VALUES if identical(sweep[c], sweep[1.0])]
    other = [c for c in C_VALUES if c not in alike]
    verdict = "holds" if not other else "depends on C" if len(alike) > 1 else "does not hold"
    first = (f"*\"The sampling rate results to be bang-bang\"* (the period on a bound of its "
             f"band): **{holds(at['law2'] >= BANG)}** for Law 2; {names(bang)} have at least "
             f"{BANG:.0%} of samples at a bound (in rad), {side}. For Law 2, at C = "
             f"{', '.join(cee(c) for c in C_VALUES)} the period is at a bound at "
             f"{', '.join(f'{sum(fr[c]):.1%}' for c in C_VALUES)} of samples (at T_min: "
             f"{', '.join(f'{fr[c][0]:.1%}' for c in C_VALUES)}).")
    differ = f"; C = {names([cee(c) for c in other])} give other runs" if other else ""
    second = (f"*\"Alternative values for this constant are in most practical examples "
              f"irrelevant\"*: **{verdict}** for Law 2: C = {names([cee(c) for c in alike])} "
              f"give the same run as C = 1 (bit-identical){differ}.")
    return [first, second]


def beyond(ratio: float, noise: float) -> str:
    """:func:`compare`'s word, with the band it was judged against."""
    word = compare(ratio, noise)
    return word if word == "no measurable difference" else f"{word} beyond +-{noise:.0%}"


def faster(rows):
    """Section 5.3, item 3: the laws that sample faster on average, against T_0 and twins.

    The claim holds for a law and unit where its peak error beats T_0's and its gain is
    the faster rate (no better than its same-start twin's)."""
    outcomes, parts = [], []
    for u in UNITS:
        for law in [law for law in LAW_ORDER[1:] if rows[u][law]["mean_period"] < t0()]:
            r = rows[u][law]
            gain, rate = compare(r["peak"], PEAK_NOISE), compare(r["peak_start"], PEAK_NOISE)
            outcomes.append(gain == "better" and rate != "better")
            why = ("its gain is the faster rate" if rate != "better" else
                   "it beats the faster constant rate too")
            parts.append(f"{law} in {u} (at T_min at {r['frac_t_min']:.1%} of samples): peak "
                         f"error {r['peak']:.3f}x T_0's ({beyond(r['peak'], PEAK_NOISE)}), "
                         f"{r['peak_start']:.3f}x the same-start twin's "
                         f"({beyond(r['peak_start'], PEAK_NOISE)}: {why}) and "
                         f"{r['peak_mean']:.3f}x the mean-period twin's")
    word = combine(outcomes) if outcomes else "does not apply: no law samples faster"
    if word == "depends":
        word = "depends on the law and on the unit of the error"
    text = (f"*\"Adaptive sampling improves the transient since the signals are sampled "
            f"faster...\"* (section 5.3, item 3): **{word}**. The laws that sample faster on "
            "average: " + "; ".join(parts) + ".")
    return text


def twin_offset(rows):
    """What the two twins show for the laws that sit at T_max after their first period."""
    top = [law for law in LAW_ORDER[1:] if rows["rad"][law]["frac_t_max"] >= BANG]
    same = [law for law in top if identical(law_run("rad", law), twins(
        rows["rad"][law], t0())[0])]
    start = [rows["rad"][law]["peak_start"] for law in top]
    mean = [rows["rad"][law]["peak_mean"] for law in top]
    f0 = adaptarm.load_scenario(SCENARIO).estimator.f0
    counts = all(r["twin_samples"] == r["samples"] for u in UNITS for r in rows[u].values())
    alike = ("is bit-identical to the law in each case" if same == top else
             f"is bit-identical to the law for {names(same)}" if same else "differs from each")
    only = " (which differs from them only in the first period)" if same == top else ""
    return (f"The twins: in rad, {names(top)} sit at T_max after their first period T_0. "
            f"Their same-start twin (T_0, then a constant period) {alike} (peak ratio "
            f"{span(start, '.4f')}); the mean-period twin{only} gives a peak ratio of "
            f"{span(mean, '.3f')}: under F_0 = "
            f"{num(f0)} I the first interval alone moves the peak by "
            f"{max(abs(m - 1) for m in mean):.1%}, so the same-start twin is the fair "
            f"constant baseline. Every same-start twin takes its law's number of samples: "
            f"{holds(counts)}.")


def both_ways(rows):
    """Laws that move the period both ways (in deg), against their same-start twin."""
    nominal = t0()
    moving = []
    for law in LAW_ORDER[1:]:
        period = law_run("deg", law).arrays["period"]
        if period.min() < nominal < period.max() and rows["deg"][law]["samples"] < rows["deg"][
                "constant"]["samples"]:
            moving.append(law)
    if not moving:
        return "With the error in degrees, no law moves the period both ways with fewer samples."
    peaks = {law: rows["deg"][law]["peak_start"] for law in moving}
    wins = [law for law in moving if compare(peaks[law], PEAK_NOISE) == "better"]
    ratios = ", ".join(f"{law} {peaks[law]:.3f}" for law in moving)
    genuine = ("a genuine adaptive effect, but with laws other than Fig. 10's Law 2"
               if wins else "no adaptive effect beyond the grid noise")
    return (f"With the error in degrees, {names(moving)} move the period in both "
            f"directions with fewer samples than T_0; against their same-start twin the "
            f"peak error ratio is {ratios} ({names(wins)} better beyond +-{PEAK_NOISE:.0%}): "
            f"{genuine}.")


def band(rows):
    smp = adaptarm.load_scenario(SCENARIO).sampling
    width = max(smp.t_max / smp.t0 - 1, 1 - smp.t_min / smp.t0)
    inside = all(summarize({"r": law_run(u, law)})["r"]["in_domain"]
                 for u in UNITS for law in LAW_ORDER)
    return (f"The band is +-{width:.1%} of T_0, {'inside' if width <= ACCEPTABLE else 'outside'}"
            f" the +-{ACCEPTABLE:.0%} the paper calls acceptable; every law kept T_k inside "
            f"[T_min, T_max] at every sample of these runs: {holds(inside)} (also the property "
            "tests of tests/test_sampling.py, random inputs including d eps = 0, +-inf and "
            "NaN, and closed-loop runs under every schedule).")


def conditions():
    cfg = adaptarm.load_scenario(SCENARIO).with_changes(FIG10)
    sup, smp = cfg.supervisor, cfg.sampling
    driver = (f"the tracking error of joint {smp.joint}" if smp.error == "joint" else
              "the norm of the tracking error")
    return (f"Conditions of Fig. 10: the arm and supervisor of {SCENARIO} with N1 = {sup.n1}, "
            f"N2 = {sup.n2}, T_0 = {smp.t0 * 1e3:g} ms, [T_min, T_max] = "
            f"[{smp.t_min * 1e3:g}, {smp.t_max * 1e3:g}] ms, C = {smp.c:g}, the law driven by "
            f"{driver}; "
            f"{cfg.simulation.duration:g} s runs.")


def main():
    print(conditions())
    print()
    rows = {u: measure(u) for u in UNITS}
    for u in UNITS:
        print(law_table(u, rows[u]))
        print()
    base, grid_table, noise, finding = grid()
    nominal = t0()
    print(f"Constant T_0 = {nominal * 1e3:g} ms, Fig. 10 conditions: ISE j3 = "
          f"{num(base['ise_j3'], '.4e')} rad^2 s, max abs e j3 = "
          f"{deg(base['max_abs_error_j3']):.4f} deg.")
    print()
    print("Sensitivity to the sample grid alone (constant periods a hair apart):")
    print()
    print(grid_table)
    print()
    print(finding)
    print()
    print("**The paper's claims, measured:**")
    print()
    print(bullets([fig10(rows, noise), *bang_bang(rows), faster(rows), twin_offset(rows),
                   both_ways(rows), band(rows)]))


if __name__ == "__main__":
    main()
