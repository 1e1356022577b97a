"""A tune's work before it starts: its runs, their samples, and their time here.

:func:`work` counts the runs a tune makes (every trial on every training draw; the
scored trials on every held-out draw), bounds their samples by the base config's
duration over its shortest period, and times one lean run of the base on this machine
(cut to at most :data:`TIMED_SAMPLES` samples, its time scaled up: a sample's cost
does not grow with the run). The command line says it before a long tune starts
(:data:`SAY_ABOVE_S`).
"""

from __future__ import annotations

import time

#: Most samples of the timed run.
TIMED_SAMPLES = 5_000
#: A tune estimated longer than this is said before it starts [s].
SAY_ABOVE_S = 30.0


def runs_of(spec) -> int:
    """The runs of a tune: trials x training draws + scored trials x held-out draws."""
    trials = spec.trials if spec.search else 1
    scored = trials if spec.holdout_trials == "all" else min(spec.holdout_trials, trials)
    return trials * spec.scenarios.train + scored * spec.scenarios.holdout


def work(spec, base) -> dict:
    """``runs``, ``samples`` (a run's, at most), ``seconds`` (all of them, on the cores).

    The searched fields may change a run's length; the bound is the base config's.
    """
    from adaptarm.batch import MOST_THREADS
    from adaptarm.simulate import simulate
    from adaptarm.sweep.calibrate import cut_short

    samples = base.simulation.duration / base.sampling.shortest()
    short, cut = cut_short(base, TIMED_SAMPLES)
    simulate(short, lean=True)  # loads the loop
    t0 = time.perf_counter()
    simulate(short, lean=True)
    per_run = (time.perf_counter() - t0) * cut
    runs = runs_of(spec)
    return {"runs": runs, "samples": samples,
            "seconds": runs * per_run / max(1, min(MOST_THREADS, runs))}


def said(w: dict) -> str:
    """The line the command line says (``tune: ...``)."""
    return (f"{w['runs']} runs of up to {w['samples']:.3g} samples each; estimated "
            f"{w['seconds']:.0f} s on this machine")
