"""``adaptarm reproduce``: every experiment of section 5, its figures and the report."""

from __future__ import annotations

import os
import time
from pathlib import Path

#: Frames of the 5.1 animation, full and quick.
FRAMES, QUICK_FRAMES = 40, 6


def check_out_dir(out_dir) -> Path:
    """The output folder, created; a ``ValueError`` naming ``--out`` if it cannot be used.

    Checked before any run, so a bad path costs nothing.
    """
    import tempfile

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out: {out} exists and is not a folder; allowed: a folder "
                         "(created if missing)")
    try:
        (out / "runs").mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise ValueError(f"--out: cannot write into {out}: {exc.strerror or exc}") from None
    return out


def write_metrics(results, path) -> Path:
    """``metrics.csv``: a row per run, every header with its unit (``ise [rad^2 s]``).

    Columns: ``run``, ``experiment``, ``label``, ``scenario``, then the metrics of
    :func:`adaptarm.results.compute_metrics` under :func:`~adaptarm.experiments.report.
    metric_header` names (SI units, relative errors ``[rel.]``).
    """
    import pandas as pd

    from adaptarm.experiments.paper import RUNS
    from adaptarm.experiments.report import metric_header
    from adaptarm.fileio import write_text

    specs = {s.id: s for s in RUNS}
    rows = [{"run": rid, "experiment": specs[rid].group, "label": specs[rid].label,
             "scenario": specs[rid].scenario,
             **{metric_header(k): v for k, v in res.metrics.items()}}
            for rid, res in results.items()]
    return write_text(path, pd.DataFrame(rows).to_csv(index=False))


def save_runs(results, out: Path) -> None:
    """Every run's full record as ``out/runs/<id>.nc`` (NetCDF), each written atomically."""
    from adaptarm.fileio import atomic_path

    for rid, res in results.items():
        with atomic_path(out / "runs" / f"{rid}.nc") as tmp:
            res.to_dataset().to_netcdf(tmp, engine="netcdf4")


def reproduce(out_dir="adaptarm-results", *, quick: bool = False, progress=None,
              animation: bool = True, workers: int | None = None) -> dict:
    """Run every experiment and write the reproduction into ``out_dir``.

    Writes ``runs/<id>.nc`` (one per run), ``metrics.csv`` (a row per run, units in
    the headers), ``fig*.png`` and ``fig*.svg``, ``arm_5.1.gif`` and ``report.html``,
    each file atomically (a temporary file, then a rename).

    Parameters
    ----------
    out_dir : path
        Output folder (created). Checked before the first run: a ``ValueError``
        naming ``--out`` if it is a file or cannot be written.
    quick : bool
        The same runs and code path, shorter and lighter: every run lasts 0.6 s (just
        past t_f, so every metric is defined; the 4 s and 5 s runs too), no SVG copies
        of the figures, and an animation of 6 frames instead of 40. The report says it
        is a quick one. Less than half the time of a full run once Numba's cache is warm; the
        first run in a fresh environment is dominated by compilation either way.
    progress : callable, optional
        ``progress(done, total)`` in runs, after each run (:mod:`adaptarm.progress`).
    animation : bool
        Also draw the 5.1 animation (supervised vs unsupervised).
    workers : int, optional
        Processes that draw the figures while this one writes the runs and the
        animation (:func:`~adaptarm.experiments.figures.draw_all`); 0 draws them here.
        Default: one on a machine with more than one core, else 0.

    Returns
    -------
    dict
        ``results`` (run id -> SimulationResult), ``facts`` (run id -> the facts of
        :func:`~adaptarm.experiments.verdicts.summarize`), ``claims``, ``figures``
        (name -> PNG path), ``report`` (path), ``wall_s``.
    """
    from adaptarm.animate import animate
    from adaptarm.experiments.figures import draw_all
    from adaptarm.experiments.paper import run_all
    from adaptarm.experiments.report import write_html
    from adaptarm.experiments.verdicts import claims, summarize

    if workers is None:
        workers = 1 if (os.cpu_count() or 1) > 1 else 0
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 0:
        raise ValueError(f"workers: {workers!r}; allowed: an integer >= 0")
    t0 = time.perf_counter()
    out = check_out_dir(out_dir)
    results = run_all(quick=quick, progress=progress)
    gif = out / "arm_5.1.gif" if animation else None

    def meanwhile():  # this process's share while the figures are drawn
        save_runs(results, out)
        write_metrics(results, out / "metrics.csv")
        if animation:
            animate([results["5.1-unsupervised"], results["5.1-supervised-text"]], gif,
                    frames=QUICK_FRAMES if quick else FRAMES)

    figures = draw_all(results, out, svg=not quick, workers=workers, meanwhile=meanwhile)
    facts = summarize(results)
    wall = time.perf_counter() - t0
    report = write_html(results, facts, figures, out / "report.html", animation=gif,
                        wall_s=wall, quick=quick)
    return {"results": results, "facts": facts, "claims": claims(facts), "figures": figures,
            "report": report, "wall_s": time.perf_counter() - t0}
