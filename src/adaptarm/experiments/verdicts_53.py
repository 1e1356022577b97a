"""Verdicts on two conclusions of section 5.3 that no figure shows (pure functions of facts).

Item 3: a sampling band of up to +-20 % of T_0 does no harm, wider ones do
(:func:`claim_band`, runs ``5.2-band-*``). Item 1: horizons of six samples and more
deteriorate, and N2 should not exceed N1 (:func:`claim_long_horizons`, runs
``5.2-n1-*``). The rules are :mod:`adaptarm.experiments.verdicts`'.
"""

from __future__ import annotations

from adaptarm.experiments.grid import BANDS, LONG_N1, LONG_N2, band_id
from adaptarm.experiments.outcomes import HOLDS, ISE_NOISE, combine, compare


def _g(x) -> str:
    return f"{x:.3g}"


def _ratio(s, a, b, key):
    return s[a][key] / s[b][key]


def _part(what, outcomes, numbers) -> dict:
    """A part of a claim, its verdict by :func:`~adaptarm.experiments.outcomes.combine`."""
    return {"what": what, "verdict": combine(outcomes), "numbers": numbers}


def _pct(x) -> str:
    return f"{100 * x:.3g} %"


def claim_band(s, noise=ISE_NOISE) -> dict:
    """Section 5.3, item 3: a sampling band of up to +-20 % of T_0 does no harm; wider ones do."""
    co = "5.2-fig10-constant"

    def half(r):
        return (s[r]["t_max"] - s[r]["t0"]) / s[r]["t0"]

    runs = sorted(["5.2-fig10-adaptive", *[band_id(b) for b in BANDS]], key=half)
    inside = [r for r in runs if half(r) <= 0.2 + 1e-9]
    edge = max(inside, key=half)
    beyond = [r for r in runs if half(r) > 0.2 + 1e-9]
    r_in = [(r, _ratio(s, r, co, "ise_j3")) for r in inside]
    r_out = [(r, _ratio(s, r, edge, "ise_j3")) for r in beyond]
    parts = [_part("Bands up to +-20 % against constant T_0 (no harm: not worse)",
                   [compare(x, noise) != "worse" for _, x in r_in],
                   "joint-3 ISE band / constant T_0: " + "; ".join(
                       f"+-{_pct(half(r))} {_g(x)} ({compare(x, noise)})" for r, x in r_in)
                   + "."),
             _part(f"Wider bands against +-{_pct(half(edge))} (harm: worse)",
                   [compare(x, noise) == "worse" for _, x in r_out],
                   f"joint-3 ISE band / +-{_pct(half(edge))}: " + "; ".join(
                       f"+-{_pct(half(r))} {_g(x)} ({compare(x, noise)})" for r, x in r_out)
                   + ".")]
    return {"claim": "The sampling period may vary within about +-20 % of T_0 without harm, "
                     "and wider bands harm.",
            "verdict": combine(p["verdict"] == HOLDS for p in parts), "parts": parts,
            "numbers": "Law 2, C = 1, N1 = 3, N2 = 0 (Fig. 10's conditions), [T_min, T_max] "
                       "= T_0 (1 -+ b); the paper's own band is [0.5, 0.7] ms. Periods at "
                       "T_max: " + ", ".join(f"+-{_pct(half(r))} {s[r]['frac_t_max']:.1%}"
                                             for r in runs) + " of samples."}


def claim_long_horizons(s, noise=ISE_NOISE) -> dict:
    """Section 5.3, item 1: horizons of six samples and more deteriorate; N2 <= N1."""
    n1 = {0: "5.2-fig11-n1-0", 1: "5.2-fig11-n1-1", 3: "5.2-fig10-adaptive",
          5: "5.2-fig12-n2-0", 6: "5.2-fig11-n1-6", **{n: f"5.2-n1-{n}" for n in LONG_N1}}
    short = [n for n in sorted(n1) if 1 <= n < 6]
    best = min(short, key=lambda n: s[n1[n]]["ise_j3"])
    longer = [(n, _ratio(s, n1[n], n1[best], "ise_j3")) for n in sorted(n1) if n >= 6]
    n2 = {0: "5.2-n1-2", **{m: f"5.2-n1-2-n2-{m}" for m in LONG_N2}}
    within = [m for m in sorted(n2) if m <= 2]
    best2 = min(within, key=lambda m: s[n2[m]]["ise_j3"])
    over = [(m, _ratio(s, n2[m], n2[best2], "ise_j3")) for m in sorted(n2) if m > 2]
    parts = [_part(f"N1 of six and more against the best N1 < 6 (N1 = {best}), N2 = 0",
                   [compare(x, noise) == "worse" for _, x in longer],
                   "joint-3 ISE ratio: " + "; ".join(f"N1 = {n} {_g(x)} ({compare(x, noise)})"
                                                     for n, x in longer) + "."),
             _part(f"N2 above N1 = 2 against the best N2 <= N1 (N2 = {best2})",
                   [compare(x, noise) == "worse" for _, x in over],
                   "joint-3 ISE ratio: " + "; ".join(f"N2 = {m} {_g(x)} ({compare(x, noise)})"
                                                     for m, x in over) + ".")]
    return {"claim": "Horizons of six samples and more deteriorate, and the prediction "
                     "horizon should not exceed the correction horizon.",
            "verdict": combine(p["verdict"] == HOLDS for p in parts), "parts": parts,
            "numbers": "Adaptive sampling (Law 2), joint-3 ISE: " + ", ".join(
                f"N1 = {n} {s[n1[n]]['ise_j3']:.3e}" for n in sorted(n1)) + " (N2 = 0); N1 = 2: "
                + ", ".join(f"N2 = {m} {s[n2[m]]['ise_j3']:.3e}" for m in sorted(n2))
                + " rad^2 s."}
