"""Helpers of the scripts that print the first sections of docs/results.md.

``unsupervised_variants.py``, ``supervision_effect.py`` and ``sampling_effect.py`` print
Markdown: their tables and a list of findings in which every number and every verdict
word is computed from the runs they made. This module holds what they share: cached
runs, table and list printing, and the words chosen by a computed condition. A script
run as ``python examples/X.py`` has this folder first on ``sys.path``, so
``import results_common`` finds it.
"""

from __future__ import annotations

import re

import numpy as np

import adaptarm

_RUNS: dict = {}


def _hashable(value):
    """A change's value as a dictionary key (lists become tuples)."""
    if isinstance(value, list | tuple):
        return tuple(_hashable(v) for v in value)
    return value


def run(name: str, changes: dict | None = None):
    """``adaptarm.simulate`` of scenario ``name`` with ``changes``, each run made once."""
    changes = changes or {}
    key = (name, tuple(sorted((k, _hashable(v)) for k, v in changes.items())))
    if key not in _RUNS:
        _RUNS[key] = adaptarm.simulate(adaptarm.load_scenario(name).with_changes(changes))
    return _RUNS[key]


def short(name: str) -> str:
    """The paper's section of a scenario name: ``paper-5.1-unsupervised`` -> ``5.1``."""
    return name.split("-")[1]


def table(header: list[str], rows: list[list[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def bullets(items: list[str]) -> str:
    """A Markdown list, one finding an item."""
    return "\n".join(f"- {item}" for item in items)


def holds(condition: bool) -> str:
    """The verdict word of a claim."""
    return "holds" if condition else "does not hold"


def identical(a, b, keys=("q", "qd", "tau", "p_hat")) -> bool:
    """Whether two runs have bit-identical trajectories (the arrays named by ``keys``)."""
    return all(np.array_equal(a.arrays[k], b.arrays[k]) for k in keys)


def same(flag: bool) -> str:
    """``identical`` or ``differ``: the word for :func:`identical`'s answer."""
    return "identical" if flag else "differ"


def factor(ratio: float) -> str:
    """A ratio of errors in words: ``88x lower``, ``1.3x higher`` or ``equal``."""
    if ratio == 1:
        return "equal"
    if ratio < 1:
        return f"{1 / ratio:.3g}x lower"
    return f"{ratio:.3g}x higher"


def percent(ratio: float, lower: str = "lower", higher: str = "higher") -> str:
    """A ratio near 1 in words: ``6.0 % lower``, ``32 % higher`` or ``equal``."""
    if ratio == 1:
        return "equal"
    return f"{abs(ratio - 1):.1%} {lower if ratio < 1 else higher}".replace("%", " %", 1)


def better(ratio: float) -> str:
    """``better`` or ``worse``: an error ratio below or above 1 (``equal`` at 1)."""
    return "equal" if ratio == 1 else ("better" if ratio < 1 else "worse")


def span(values, fmt: str = ".3g", unit: str = "") -> str:
    """``a`` where every value prints the same, else ``a to b`` (min and max)."""
    lo, hi = format(min(values), fmt), format(max(values), fmt)
    return f"{lo}{unit}" if lo == hi else f"{lo}{unit} to {hi}{unit}"


def names(items: list[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``; ``none`` when empty."""
    if not items:
        return "none"
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def num(x: float, fmt: str = "g") -> str:
    """A number as the page writes it: ``5e6``, not ``5e+06``."""
    text = format(x, fmt)
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + m[1].replace("+", "") + m[2], text)


def deg(x: float) -> float:
    """Radians to degrees."""
    return float(np.rad2deg(x))
