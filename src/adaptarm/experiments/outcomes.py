"""The verdicts' rules: how a ratio and a claim's parts make an outcome.

A ratio ``a / b`` below 1 favours ``a``; within a noise band of 1 it is "no measurable
difference" (:func:`compare`). A claim of several parts holds when every part holds,
does not hold when none does, and depends otherwise (:func:`combine`). Used by
:mod:`adaptarm.experiments.verdicts` and :mod:`adaptarm.experiments.verdicts_53`; the
runs of Remark 4's rule alone are named here for the variants' list too
(:mod:`adaptarm.experiments.sensitivity`).
"""

from __future__ import annotations

__all__ = ["COMPARABLE", "DEPENDS", "FAILS", "HOLDS", "ISE_NOISE", "PEAK_NOISE",
           "RULE_ALONE_RUNS", "combine", "compare"]

#: ISE ratios within this band of 1 are "no measurable difference".
ISE_NOISE = 0.10
#: The same band for peak and set-point (after t_f) errors.
PEAK_NOISE = 0.01
#: "Comparable" results: ISE within this factor of each other.
COMPARABLE = 2.0
HOLDS, FAILS, DEPENDS = "holds", "does not hold", "depends"


def compare(ratio: float, noise: float = ISE_NOISE) -> str:
    """``"better"`` (ratio below 1 - noise), ``"worse"`` or ``"no measurable difference"``."""
    if abs(ratio - 1) <= noise:
        return "no measurable difference"
    return "better" if ratio < 1 else "worse"


def combine(outcomes) -> str:
    """:data:`HOLDS` if every outcome is True, :data:`FAILS` if none is, else :data:`DEPENDS`."""
    outcomes = [bool(o) for o in outcomes]
    if all(outcomes):
        return HOLDS
    return FAILS if not any(outcomes) else DEPENDS


#: Remark 4's rule alone (c_k unclipped, no trace guard): the paper's values, then
#: lambda_k held off 1 - delta (pinned at 0.5; lambda_bar = 0.9), then the printed
#: clip's closed bound (a reading: the rule has no finite c_k there).
RULE_ALONE_RUNS = ("read-rule-alone", "read-rule-alone-4s", "5.2-lambda-rule-pinned-0.5",
                   "5.2-lambda-rule-lam-bar-0.9", "read-closed-lambda-bound")
