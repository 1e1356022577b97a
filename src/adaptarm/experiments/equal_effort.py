"""Every comparison of the reproduction in the paper's framing and at equal effort.

The paper's framing is the reproduction's own runs (:mod:`adaptarm.experiments.paper`):
its c_0, the comparators at the gains the reproduction gives them, one plant. Equal
effort is ``adaptarm compare examples/compare_paper.toml``
(:mod:`adaptarm.tune.compare`): every family tuned with the same trials on the same
training plants, then scored on the same held-out plants. Each side gets its numbers
and a verdict computed by the same rules (:mod:`adaptarm.experiments.verdicts`):
"comparable" within a factor :data:`~adaptarm.experiments.outcomes.COMPARABLE`, "better"
outside the ISE band. At equal effort the ratio is of the held-out mean ISE (the
objective every family was tuned for) over the plants both ran ok.

Pure functions of the reproduction's facts and the compare's two tables, except
:func:`frozen_estimates` (which reads the runs' records).
"""

from __future__ import annotations

import json

import numpy as np

from adaptarm.experiments.outcomes import COMPARABLE, FAILS, HOLDS, combine, compare

#: The compare file whose outputs give the equal-effort side (relative to the repository).
COMPARE_FILE = "examples/compare_paper.toml"
#: Its families that the comparisons read.
CONSTANT, SUPERVISED = "constant c_0", "supervised c_k"
CRAIG, SLOTINE = "Craig-Hsu-Sastry", "Slotine-Li"
TWIN, VARIANT = "twin: T_0 first, then constant", "twin: constant from t = 0"


def _g(x) -> str:
    return f"{x:.3g}"


def _side(r) -> str:
    """Words of a ratio for a "comparable" claim."""
    if 1 / COMPARABLE <= r <= COMPARABLE:
        return "comparable"
    return "better" if r < 1 else "worse"


def _family(table, name):
    rows = table[table["family"] == name]
    if rows.empty:
        raise ValueError(f"{COMPARE_FILE}: no family {name!r}; the comparisons need "
                         f"{CONSTANT!r}, {SUPERVISED!r}, {CRAIG!r} and {SLOTINE!r}")
    return rows.iloc[0]


def _trials(table, *names) -> str:
    return " / ".join(sorted({str(int(_family(table, n)["trials"])) for n in names}))


def _tuned(table, name) -> str:
    params = json.loads(_family(table, name)["tuned"] or "{}")
    return ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
                     for k, v in params.items()) or "nothing tuned"


def _equal_comparable(table, per, name) -> dict:
    from adaptarm.tune.compare_out import paired

    p = paired(per, CONSTANT, name)
    side = _side(p["ratio"])
    return {"what": f"the paper's estimator at a constant c_0 against {name}, each tuned "
                    f"with {_trials(table, CONSTANT, name)} trials",
            "verdict": HOLDS if side == "comparable" else FAILS,
            "numbers": f"Held-out mean ISE constant c_0 / {name}: {_g(p['ratio'])} ({side}) "
                       f"over the {p['n']} plants both ran ok; median per plant "
                       f"{_g(p['median'])}; constant c_0 lower on {p['wins']:.0%}; failed "
                       f"plants {p['failed_a']} / {p['failed_b']}. Tuned: {CONSTANT} "
                       f"{_tuned(table, CONSTANT)}; {name} {_tuned(table, name)}."}


def _paper_comparable(s, name, run) -> dict:
    from adaptarm.experiments.paper import COMPARATOR_GAINS

    ok, txt = [], []
    for g in ("5.1", "5.2"):
        a, b = f"{g}-unsupervised", f"{g}-{run}"
        if a not in s or b not in s:
            return {"what": f"no runs {a}, {b}", "verdict": "not run", "numbers": ""}
        r = s[a]["ise"] / s[b]["ise"]
        ok.append(_side(r) == "comparable")
        txt.append(f"{g} {_g(r)} ({_side(r)})")
    gains = ", ".join(f"{k.split('.')[1]} = {v}" for k, v in COMPARATOR_GAINS[run].items())
    return {"what": f"unsupervised at the paper's c_0 = {s['5.1-unsupervised']['c0']:g} "
                    f"against {name} at the best gains of the reproduction's scan ({gains})",
            "verdict": combine(ok), "numbers": "ISE unsupervised / " + name + ": "
                                                + "; ".join(txt) + "."}


def _from_claim(c, what) -> dict:
    return {"what": what, "verdict": c["verdict"],
            "numbers": " ".join(f"{p['what']}: {p['verdict']} ({p['numbers'].rstrip('.')})."
                                for p in c["parts"])}


def _laws(table, prefix, noise) -> tuple[list, list]:
    rows = table[table["law/twin:median"].notna()].to_dict("records")
    ok = [compare(r[f"law/{prefix}:mean"], noise) == "better" for r in rows]
    txt = [f"{r['family'].removeprefix('sampling ')} {_g(r[f'law/{prefix}:mean'])} "
           f"({compare(r[f'law/{prefix}:mean'], noise)})" for r in rows]
    return ok, txt


def _equal_sampling(table, noise) -> dict:
    ok, txt = _laws(table, "twin", noise)
    vok, vtxt = _laws(table, "mean-twin", noise)
    return {"what": "each sampling law, tuned (C, band, unit) at no more computation than "
                    "T_0, against its twin: T_0 first, then the constant period of the "
                    "law's sample count (same start, same computation)",
            "verdict": combine(ok),
            "numbers": "Held-out mean ISE law / twin: " + "; ".join(txt) + f" ({sum(ok)} of "
                       f"{len(ok)} better). The variant, a constant period at the law's mean "
                       "from t = 0 (another start): " + "; ".join(vtxt) + f" ({sum(vok)} of "
                       f"{len(vok)} better; verdict with the variant: {combine(vok)}).",
            "variant_verdict": combine(vok)}


def _equal_supervisor(table, per, noise) -> dict:
    from adaptarm.tune.compare_out import paired

    p = paired(per, SUPERVISED, CONSTANT)
    word = compare(p["ratio"], noise)
    return {"what": "the c_k supervisor at constant T_0 against constant c_0, each tuned "
                    f"with {_trials(table, SUPERVISED, CONSTANT)} trials",
            "verdict": HOLDS if word == "better" else FAILS,
            "numbers": f"Held-out mean ISE supervised / constant: {_g(p['ratio'])} ({word}) "
                       f"over the {p['n']} plants both ran ok; median per plant "
                       f"{_g(p['median'])}; supervised lower on {p['wins']:.0%}; failed "
                       f"plants {p['failed_a']} / {p['failed_b']}. Tuned: {CONSTANT} "
                       f"{_tuned(table, CONSTANT)}."}


def side_by_side(s, noise, table, per) -> list[dict]:
    """Each comparison, in both framings.

    Per comparison: ``title``, ``claim``, ``paper`` and ``equal`` (each ``what``,
    ``numbers``, ``verdict``).

    ``s``: the reproduction's facts (:func:`~adaptarm.experiments.verdicts.summarize`);
    ``noise``: its ISE band; ``table``, ``per``: the compare's ``compare.parquet`` and
    ``holdout_per_draw.parquet``.
    """
    from adaptarm.experiments import verdicts as v

    craig, sup, smp = (fn(s, noise=noise) for fn in (v.claim_craig, v.claim_supervision,
                                                      v.claim_sampling))
    return [
        {"title": CRAIG, "claim": craig["claim"],
         "paper": _from_claim(craig, "unsupervised (c_0 = 5e6 and a 7-point grid) against "
                                     "Craig-Hsu-Sastry (Gamma = I and Gamma = 10^j I, psi "
                                     "fixed), sections 5.1 and 5.2"),
         "equal": _equal_comparable(table, per, CRAIG)},
        {"title": SLOTINE, "claim": "The comparability claim (made against Craig 1988) "
                                    "read against Slotine and Li (1989), whom the paper's "
                                    "introduction cites among the conventional adaptive "
                                    "laws; the paper itself claims nothing about it.",
         "paper": _paper_comparable(s, SLOTINE, "slotine-li"),
         "equal": _equal_comparable(table, per, SLOTINE)},
        {"title": "supervisor vs constant c_0", "claim": sup["claim"],
         "paper": _from_claim(sup, "the paper's supervisor values against c_0 = 5e6 and "
                                   "the best of a 7-point c_0 grid, sections 5.1 and 5.2"),
         "equal": _equal_supervisor(table, per, noise)},
        {"title": "sampling laws vs a constant period", "claim": smp["claim"],
         "paper": _from_claim(smp, "Law 2 against constant T_0, the paper's supervisor "
                                   "values, section 5.2"),
         "equal": _equal_sampling(table, noise)},
    ]


def frozen_estimates(results, s) -> list[dict]:
    """Craig grid runs whose estimate never moved.

    Per run: ``run``, ``updates``, ``taken``, ``like`` (the run without adaptation of
    its group) and ``diff`` (largest relative difference of its total ISE and peak error
    from that run's).
    """
    from adaptarm.experiments.grid import grid_ids

    out = []
    for group in ("5.1", "5.2"):
        for rid in grid_ids(group)[1]:
            res, like = results.get(rid), f"{group}-ct-initial"
            if res is None or res.status != "ok" or like not in s:
                continue
            p = res.arrays["p_hat"]
            taken = int(np.any(np.diff(p, axis=0) != 0, axis=1).sum())
            if taken:
                continue
            diff = max(abs(s[rid][k] / s[like][k] - 1) for k in ("ise", "max_abs_error"))
            out.append({"run": rid, "updates": len(p) - 1, "taken": taken, "like": like,
                        "diff": float(diff)})
    return out


def frozen_note(frozen, s) -> str:
    """Why some Craig grid rows equal the run without adaptation, from their facts."""
    if not frozen:
        return ""
    from adaptarm.experiments.grid import grid_ids

    diverged = [r for g in ("5.1", "5.2") for r in grid_ids(g)[1]
                if r in s and str(s[r]["status"]).startswith("diverged")]
    same = max(f["diff"] for f in frozen)
    return (
        "Why some Craig grid rows equal the run without adaptation: "
        + ", ".join(f"{f['run']} ({f['taken']} of {f['updates']} updates taken)"
                    for f in frozen)
        + " end ok with P_hat at P_hat_0 throughout, so they run computed torque on the "
        "initial estimates, as " + " and ".join(sorted({f["like"] for f in frozen}))
        + " do (total ISE and peak error "
        + ("identical" if same == 0 else f"within a relative {same:.1g}") + "). The "
        "Craig update (adaptarm.control.comparators.craig_update) is not taken where the "
        "new estimate is not finite or leaves M_hat(q_k) not positive definite: at these "
        "gains it refused every step (a zero step would need E1 = de + Psi e = 0 at every "
        "sample, and the peak tracking error is "
        + " / ".join(sorted({f"{s[f['run']]['max_abs_error']:.3g}" for f in frozen}))
        + " rad)."
        + (" The gains between, whose steps are taken, diverge: " + ", ".join(diverged)
           + "." if diverged else ""))


def markdown_lines(rows, note: str = "") -> list[str]:
    """The side-by-side section of docs/paper-reproduction.md."""
    lines = ["## Each comparison in the paper's framing and at equal effort", "",
             "The paper's framing: the reproduction's runs above (one plant, the paper's "
             "c_0, the comparators at the gains given here). Equal effort: `adaptarm "
             f"compare {COMPARE_FILE}` (the block of docs/results.md written by `python "
             "docs/update_tuning.py`): every family tuned with the same trials on the "
             "same training plants, then scored on the same held-out plants; ratio of "
             "the held-out mean ISE. Same rules on both sides: 'comparable' within a "
             f"factor {COMPARABLE:g}, 'better' outside the ISE band; verdicts computed by "
             "`adaptarm.experiments.equal_effort`.", "",
             "| comparison | the paper's framing | at equal effort |", "|---|---|---|"]
    lines += [f"| {r['title']} | {r['paper']['verdict']} | {r['equal']['verdict']} |"
              for r in rows]
    lines.append("")
    for r in rows:
        lines += [f"### {r['title']}", "", f"Claim: {r['claim']}", "",
                  f"- **The paper's framing**, {r['paper']['what']}: "
                  f"**{r['paper']['verdict']}**. {r['paper']['numbers']}",
                  f"- **At equal effort**, {r['equal']['what']}: "
                  f"**{r['equal']['verdict']}**. {r['equal']['numbers']}", ""]
        if r["title"] == CRAIG and note:
            lines += [note, ""]
    return lines
