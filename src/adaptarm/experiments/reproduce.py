"""``adaptarm reproduce``: every experiment of section 5, its figures and the report."""

from __future__ import annotations

import time
from pathlib import Path


def reproduce(out_dir="adaptarm-results", *, quick: bool = False, progress=None,
              animation: bool = True) -> dict:
    """Run every experiment and write the reproduction into ``out_dir``.

    Writes ``runs/<id>.nc`` (one per run), ``metrics.csv`` (a row per run),
    ``fig*.png`` and ``fig*.svg``, ``arm_5.1.gif`` and ``report.html``.

    Parameters
    ----------
    out_dir : path
        Output folder (created).
    quick : bool
        Shorten every run to 0.6 s, just past t_f (the same code path, for tests).
    progress : callable, optional
        ``progress(i, n, run_id)`` after each run.
    animation : bool
        Also draw the 5.1 animation (supervised vs unsupervised).

    Returns
    -------
    dict
        ``results`` (run id -> SimulationResult), ``claims``, ``figures`` (name -> PNG
        path), ``report`` (path), ``wall_s``.
    """
    import pandas as pd

    from adaptarm.animate import animate
    from adaptarm.experiments.figures import draw_all
    from adaptarm.experiments.paper import RUNS, run_all
    from adaptarm.report import claims, write_html

    t0 = time.perf_counter()
    out = Path(out_dir)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    results = run_all(quick=quick, progress=progress)
    specs = {s.id: s for s in RUNS}
    rows = []
    for rid, res in results.items():
        res.to_dataset().to_netcdf(out / "runs" / f"{rid}.nc", engine="netcdf4")
        rows.append({"run": rid, "experiment": specs[rid].group, "label": specs[rid].label,
                     "scenario": specs[rid].scenario, **res.metrics})
    pd.DataFrame(rows).to_csv(out / "metrics.csv", index=False)
    figures = draw_all(results, out)
    gif = None
    if animation:
        gif = animate([results["5.1-unsupervised"], results["5.1-supervised-text"]],
                      out / "arm_5.1.gif", frames=40,
                      titles=["5.1 unsupervised (c_k = 5e6)", "5.1 supervised (N1 = 3, N2 = 1)"])
    wall = time.perf_counter() - t0
    report = write_html(results, figures, out / "report.html", animation=gif, wall_s=wall)
    return {"results": results, "claims": claims(results), "figures": figures,
            "report": report, "wall_s": time.perf_counter() - t0}
