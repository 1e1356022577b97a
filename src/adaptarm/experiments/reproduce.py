"""``adaptarm reproduce``: every experiment of section 5, its figures and the report."""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Iterator
from pathlib import Path

#: Frames of the 5.1 animation, full and quick.
FRAMES, QUICK_FRAMES = 40, 6


@contextlib.contextmanager
def held_out_dir(out_dir) -> Iterator[Path]:
    """The output folder and its ``runs/``, created and held for the block.

    :func:`adaptarm.ownership.owned`'s checks (a file in the way, no rights, a path
    that is not text, another writer, other files, a link), before any run, so a bad
    path costs nothing; a ``ValueError`` naming ``--out``.
    """
    from adaptarm.outpaths import check_output_dir
    from adaptarm.ownership import owned

    with owned(out_dir, "reproduce", what="the reproduction") as out:
        check_output_dir(out / "runs", option="--out")
        yield out


def write_metrics(results, path) -> Path:
    """``metrics.csv``: a row per run, every header with its unit (``ise [rad^2 s]``).

    Columns: ``run``, ``experiment``, ``label``, ``scenario``, then the metrics of
    :func:`adaptarm.results.compute_metrics` under :func:`adaptarm.units.metric_header`
    names (SI units, relative errors ``[rel.]``).
    """
    import pandas as pd

    from adaptarm.experiments.paper import all_runs
    from adaptarm.fileio import write_text
    from adaptarm.units import metric_header

    specs = {s.id: s for s in all_runs()}
    rows = [{"run": rid, "experiment": specs[rid].group, "label": specs[rid].label,
             "scenario": specs[rid].scenario,
             **{metric_header(k): v for k, v in res.metrics.items()}}
            for rid, res in results.items()]
    return write_text(path, pd.DataFrame(rows).to_csv(index=False))


def save_runs(results, out: Path, *, skip=()) -> list:
    """Each run's full record as ``out/runs/<id>.nc`` (NetCDF), each written atomically.

    Runs whose id is in ``skip`` are left out; returns the ids written.
    """
    from adaptarm.netcdf_io import write_netcdf

    written = []
    for rid, res in results.items():
        if rid in skip:
            continue
        write_netcdf(res.to_dataset(), out / "runs" / f"{rid}.nc")
        written.append(rid)
    return written


#: The two runs the animation shows, side by side.
ANIMATED = ("5.1-unsupervised", "5.1-supervised-text")


class _OwnShare:
    """What this process writes itself: the records, then the animation once its runs exist.

    While the runs are interpreted (the compiled loop is still building, and a run
    takes seconds), :meth:`after_run` does the share of the runs so far, so that it
    overlaps the build; otherwise it waits for :meth:`rest`, after the figures are
    handed to the drawing processes.
    """

    def __init__(self, out: Path, gif, frames: int):
        self.out, self.gif, self.frames = out, gif, frames
        self.written: set = set()
        self.animated = gif is None

    def after_run(self, results) -> None:
        if next(reversed(results.values())).engine != "compiled":
            self.rest(results)

    def rest(self, results) -> None:
        from adaptarm.animate import animate
        from adaptarm.experiments.sensitivity import base

        self.written.update(save_runs(base(results), self.out, skip=self.written))
        if not self.animated and all(rid in results for rid in ANIMATED):
            animate([results[rid] for rid in ANIMATED], self.gif, frames=self.frames)
            self.animated = True


def reproduce(out_dir="adaptarm-results", *, quick: bool = False, progress=None,
              animation: bool = True, workers: int | None = None) -> dict:
    """Run every experiment and write the reproduction into ``out_dir``.

    Writes ``runs/<id>.nc`` (one per run at adaptarm's defaults; the readings' variant
    runs, ``<id>@<reading>``, only as rows of ``metrics.csv``), ``metrics.csv`` (a row
    per run, units in the headers), ``fig*.png`` and ``fig*.svg``, ``arm_5.1.gif`` and
    ``report.html``, each file atomically (a temporary file, then a rename).

    Parameters
    ----------
    out_dir : path
        Output folder (created), held for the whole reproduction. Checked before the
        first run: a ``ValueError`` naming ``--out`` if it is a file, cannot be
        written, another command writes into it, or it holds a link or files that are
        not a reproduction's.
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
        animation, then draws what they have not begun
        (:class:`~adaptarm.experiments.drawing.FigurePool`); 0 draws them all here.
        Default: one on a machine with more than one core, else 0. The processes
        are spawned: a script that calls this with ``workers >= 1`` needs the usual
        ``if __name__ == "__main__":`` guard (``multiprocessing``'s rule). While the compiled
        loop is still building (a cold cache), this process writes each record, and the
        animation once its two runs exist, between the runs.

    Returns
    -------
    dict
        ``results`` (run id -> SimulationResult), ``facts`` (run id -> the facts of
        :func:`~adaptarm.experiments.verdicts.summarize`), ``claims``, ``figures``
        (name -> PNG path), ``report`` (path), ``wall_s``.
    """
    if workers is None:
        workers = 1 if (os.cpu_count() or 1) > 1 else 0
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 0:
        raise ValueError(f"workers: {workers!r}; allowed: an integer >= 0")
    t0 = time.perf_counter()
    with held_out_dir(out_dir) as out:
        return _reproduce_into(out, quick, progress, animation, workers, t0)


def _reproduce_into(out: Path, quick: bool, progress, animation: bool, workers: int,
                    t0: float) -> dict:
    """:func:`reproduce`'s work in the folder it holds."""
    from adaptarm.experiments.drawing import FigurePool
    from adaptarm.experiments.paper import run_all
    from adaptarm.experiments.report import write_html
    from adaptarm.experiments.sensitivity import base
    from adaptarm.experiments.verdicts import claims, summarize

    gif = out / "arm_5.1.gif" if animation else None
    own = _OwnShare(out, gif, QUICK_FRAMES if quick else FRAMES)
    with FigurePool(workers) as pool:  # started now: its imports overlap the runs
        results = run_all(quick=quick, progress=progress, each=own.after_run)
        pool.submit(base(results), out, svg=not quick)
        own.rest(results)
        write_metrics(results, out / "metrics.csv")
        figures = pool.finish()
    facts = summarize(results)
    wall = time.perf_counter() - t0
    report = write_html(results, facts, figures, out / "report.html", animation=gif,
                        wall_s=wall, quick=quick)
    return {"results": results, "facts": facts, "claims": claims(facts), "figures": figures,
            "report": report, "wall_s": time.perf_counter() - t0}
