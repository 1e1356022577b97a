"""The units of the metrics and of the arm's parameters: one table for every output.

``adaptarm run``'s table, the reproduction's report and its CSVs, the laws table, the
tuning outputs, the explorer's metrics and the figures all take their units from here
(SI: angles in rad, ISE in rad^2 s, IAE in rad s, periods in s, torques in N m;
relative errors "rel."). A per-joint metric ``<name>_j<k>`` has the unit of
``<name>``.
"""

from __future__ import annotations

import re

__all__ = ["METRIC_UNITS", "metric_header", "metric_unit", "param_unit"]

#: The unit of each metric (:func:`adaptarm.metrics` keys, the laws table's entries);
#: "" for a count, a fraction or a word.
METRIC_UNITS = {
    "ise": "rad^2 s", "iae": "rad s", "max_abs_error": "rad", "rms_error_after_tf": "rad",
    "final_param_error": "rel.", "param_error": "rel.", "peak_torque": "N m",
    "mean_period": "s", "n_samples": "samples", "wall_time_s": "s", "compile_time_s": "s",
    "plant_error_max": "of tol.", "frac_t_min": "", "frac_t_max": "", "samples": "",
    "law": "", "status": "", "engine": "",
}

_JOINT = re.compile(r"^(.*)_j\d+$")
_FIRST_MOMENT = re.compile(r"^(payload_|tool_)?m[xyz]\d*$")


def param_unit(name: str) -> str:
    """The SI unit of a parameter by its name.

    Masses (``m*``) kg, first moments (``mx``, ``payload_my``, ...) kg m, inertias
    (``I*``) kg m^2, viscous friction (``v*``) N m s/rad, Coulomb friction (``k*``)
    N m; "SI" for another name.
    """
    if _FIRST_MOMENT.match(name):
        return "kg m"
    if name.startswith(("m", "tool_mass", "payload_m")):
        return "kg"
    if name.startswith(("I", "payload_I", "tool_I")):
        return "kg m^2"
    if name.startswith("v"):
        return "N m s/rad"
    if name.startswith("k"):
        return "N m"
    return "SI"


def metric_unit(key: str) -> str:
    """The unit of a metric key ("" when it has none or is not known).

    ``<name>_j<k>`` takes ``<name>``'s; ``param_error_<p>`` is relative;
    ``p_hat_final_<p>`` is the unit of parameter ``<p>`` (:func:`param_unit`).
    """
    m = _JOINT.match(key)
    base = m.group(1) if m else key
    if base in METRIC_UNITS:
        return METRIC_UNITS[base]
    if key.startswith("param_error_"):
        return "rel."
    if key.startswith("p_hat_final_"):
        return param_unit(key.removeprefix("p_hat_final_"))
    return ""


def metric_header(key: str, label: str | None = None) -> str:
    """``label [unit]`` for a metric.

    ``label`` defaults to the key; no brackets when the metric has no unit.
    """
    unit = metric_unit(key)
    text = key if label is None else label
    return f"{text} [{unit}]" if unit else text
