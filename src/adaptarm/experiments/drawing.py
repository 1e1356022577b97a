"""The reproduction's figures, drawn by spawned processes and by this one, as work allows.

:class:`FigurePool` starts its processes first, so their imports overlap the runs (on a
cold cache, the loop's build). Once the runs exist, :meth:`FigurePool.submit` hands
every figure to the pool; this process then does its own share (the records, the
animation) and :meth:`FigurePool.finish` draws here every figure no process has begun,
latest first, while the processes take them from the front. Each figure is drawn by
:func:`~adaptarm.experiments.figures.draw_one` wherever it is drawn: the files are the
same bytes.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import sys
from pathlib import Path

from adaptarm.experiments.figures import FIGURES, draw_one
from adaptarm.fileio import temp_file

#: The runs a drawing process holds: (pickle path, runs) once loaded; that process only.
_loaded: dict = {}


def _start(parent: int) -> None:
    """A drawing process's initializer: Ctrl-C ignored, and an end with its command.

    Its command stops it on Ctrl-C (with no traceback). On Linux the system kills it
    when its parent dies (``PR_SET_PDEATHSIG``), so a
    ``kill -9`` of the command leaves no process writing into the folder the next
    command takes; elsewhere it checks its parent before each figure (:func:`_orphan`).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        import ctypes

        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    _orphan(parent)


def _orphan(parent: int) -> None:
    """End this process if the command that started it is gone."""
    if os.getppid() != parent:
        os._exit(0)


def _warm() -> None:
    """A drawing process's first job: the imports its first figure would pay."""
    import matplotlib.pyplot  # noqa: F401


def _draw(runs_file: str, out_dir, name: str, svg: bool, parent: int) -> Path:
    _orphan(parent)
    if _loaded.get("path") != runs_file:
        with open(runs_file, "rb") as f:
            _loaded.update(path=runs_file, runs=pickle.load(f))
    return draw_one(_loaded["runs"], out_dir, name, svg=svg)


class FigurePool:
    """``workers`` drawing processes (0: every figure drawn here); a context manager.

    Parameters
    ----------
    workers : int
        Processes to start (spawned: no state of this one is shared).
    names : sequence of str, optional
        The figures of :data:`~adaptarm.experiments.figures.FIGURES` to draw (default:
        all of them, in its order).
    """

    def __init__(self, workers: int, *, names=None):
        if not isinstance(workers, int) or isinstance(workers, bool) or workers < 0:
            raise ValueError(f"workers: {workers!r}; allowed: an integer >= 0")
        self.names = list(FIGURES if names is None else names)
        unknown = [n for n in self.names if n not in FIGURES]
        if unknown:
            raise ValueError(f"names: {unknown}; allowed: names of FIGURES")
        self._pool = None
        self._jobs: dict = {}
        self._runs_file = None
        self._args = None
        if workers:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self._pool = ProcessPoolExecutor(
                max_workers=workers, initializer=_start, initargs=(os.getpid(),),
                mp_context=multiprocessing.get_context("spawn"))
            for _ in range(workers):  # start them now, not at the first figure
                self._pool.submit(_warm)

    def submit(self, res, out_dir, *, svg: bool = True) -> None:
        """Hand every figure of ``res`` (run id -> SimulationResult) to the pool."""
        self._args = (res, Path(out_dir), svg)
        if self._pool is None:
            return
        # a temporary file of the output folder: one a kill leaves, the next command
        # that takes the folder removes (adaptarm.ownership)
        fd, self._runs_file = temp_file(Path(out_dir) / "runs.pickle")
        with os.fdopen(fd, "wb") as f:
            pickle.dump(res, f, protocol=pickle.HIGHEST_PROTOCOL)
        self._jobs = {name: self._pool.submit(_draw, self._runs_file, out_dir, name, svg,
                                              os.getpid())
                      for name in self.names}

    def finish(self) -> dict:
        """Draw here what no process has begun (latest first); returns name -> PNG path."""
        if self._args is None:
            raise ValueError("FigurePool.finish: submit the runs first")
        res, out, svg = self._args
        paths = {}
        if self._pool is None:
            paths = {name: draw_one(res, out, name, svg=svg) for name in self.names}
        else:
            for name in reversed(self.names):
                if self._jobs[name].cancel():
                    paths[name] = draw_one(res, out, name, svg=svg)
            paths.update({name: job.result() for name, job in self._jobs.items()
                          if name not in paths})
        return {name: paths[name] for name in self.names}

    def close(self) -> None:
        """Stop the processes (pending figures are dropped) and remove the runs' file."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._runs_file is not None:
            with contextlib.suppress(OSError):
                os.unlink(self._runs_file)
            self._runs_file = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
