"""All sampling laws side by side on one scenario (``adaptarm laws``)."""

from __future__ import annotations

import numpy as np

from adaptarm.config import Config


def fraction_at_bounds(period, t_min, t_max, rtol=1e-9):
    """Fractions of samples whose period is at ``t_min`` and at ``t_max``.

    "At" means within ``rtol`` (relative) of the bound: a law that only approaches a
    bound (Law 1 and Law 5 come within 1e-4 of T_max) is not counted.
    """
    period = np.asarray(period)
    return (float(np.mean(period <= t_min * (1 + rtol))),
            float(np.mean(period >= t_max * (1 - rtol))))


#: The laws compared, the fixed nominal period first as the baseline.
LAW_ORDER = ("constant", "eq14", "law1", "law2", "law3", "law4", "law5", "law6",
             "second-difference")


def compare_laws(config: Config, *, laws=LAW_ORDER, progress=None) -> list[dict]:
    """Run ``config`` once per sampling law, everything else unchanged.

    Parameters
    ----------
    config : Config
        The base run; its ``sampling`` band, C and driving error are kept.
    laws : sequence of str
        Law names (``sampling.law`` values).
    progress : callable, optional
        ``progress(done, total)`` in runs, after each run (:mod:`adaptarm.progress`).

    Returns
    -------
    list of dict
        Per law: ``law``, ``samples``, ``ise`` [rad^2 s], ``ise_jN`` [rad^2 s] and
        ``max_abs_error_jN`` [rad] of the driving joint N, ``frac_t_min``,
        ``frac_t_max`` (fraction of samples at each bound), ``mean_period`` [s],
        ``status``; :func:`adaptarm.units.metric_header` gives each entry's table header.
    """
    from adaptarm.simulate import simulate

    smp = config.sampling
    j = smp.joint
    rows = []
    for i, law in enumerate(laws):
        res = simulate(config.with_changes({"sampling.law": law}))
        m = res.metrics
        at_min, at_max = fraction_at_bounds(res.arrays["period"], smp.t_min, smp.t_max)
        period = res.arrays["period"]
        rows.append({
            "law": law, "samples": m["n_samples"], "ise": m["ise"],
            f"ise_j{j}": m.get(f"ise_j{j}", np.nan),
            f"max_abs_error_j{j}": m.get(f"max_abs_error_j{j}", np.nan),
            "frac_t_min": at_min, "frac_t_max": at_max,
            "mean_period": float(period.mean()), "status": m["status"]})
        if progress is not None:
            progress(i + 1, len(laws))
    return rows
