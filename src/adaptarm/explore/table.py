"""The metrics table of the page: this run, the previous one and the pinned one.

The values are :attr:`adaptarm.results.SimulationResult.metrics`, the same dict
``adaptarm run`` writes to ``metrics.json``, shown to :data:`DIGITS` significant
digits (:func:`shown`); each cell carries ``data-key`` and ``data-run`` so that a test
can read it.
"""

from __future__ import annotations

import html
import math

__all__ = ["DIGITS", "ROLES", "keys_of", "metrics_html", "shown"]

#: Significant digits shown.
DIGITS = 6

#: The runs of the table, as (role, column heading).
ROLES = (("now", "this run"), ("prev", "previous"), ("pin", "pinned"))

#: The whole-run metrics shown first, then each estimate's final value.
HEAD = ("status", "ise", "iae", "max_abs_error", "rms_error_after_tf", "peak_torque",
        "final_param_error", "n_samples")


def shown(value) -> str:
    """A metric as the page shows it (numbers to :data:`DIGITS` significant digits)."""
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.{DIGITS}g}"
    return str(value)


def keys_of(metrics: dict) -> list[str]:
    """The keys shown for a metrics dict: :data:`HEAD`, then ``p_hat_final_*``."""
    return [k for k in HEAD if k in metrics] + [k for k in metrics
                                                if k.startswith("p_hat_final_")]


def _label(key: str) -> str:
    from adaptarm.units import metric_header, param_unit

    if key.startswith("p_hat_final_"):
        name = key.removeprefix("p_hat_final_")
        return f"final estimate {name} [{param_unit(name)}]"
    return metric_header(key) if key not in ("status", "n_samples") else key


def metrics_html(runs: dict) -> str:
    """The table for ``{role: metrics dict or None}`` (roles of :data:`ROLES`)."""
    now = runs.get("now") or {}
    keys = keys_of(now) or list(HEAD)
    roles = [(r, h) for r, h in ROLES if runs.get(r) is not None or r == "now"]
    head = "".join(f"<th>{html.escape(h)}</th>" for _, h in roles)
    rows = []
    for key in keys:
        cells = "".join(
            f'<td data-key="{html.escape(key)}" data-run="{r}">'
            f"{html.escape(shown((runs.get(r) or {}).get(key, '')))}</td>"
            for r, _ in roles)
        rows.append(f"<tr><th>{html.escape(_label(key))}</th>{cells}</tr>")
    return (f'<table class="metrics"><thead><tr><th>metric</th>{head}</tr></thead>'
            f"<tbody>{''.join(rows)}</tbody></table>")
