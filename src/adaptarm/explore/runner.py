"""Runs off the page's thread, the latest only, and the record thinned for drawing.

:class:`LatestRunner` keeps one worker thread a page. Each change of a control
submits a config; the worker runs the newest one submitted and drops those that a
newer one replaced before they started. A job already started is told that it is
stale (``work(job, stale)``, ``stale()`` true once a newer job came) and may stop by
raising :class:`Superseded` (the page's runs do, between the chunks of the compiled
loop, through :func:`adaptarm.simulate`'s ``progress``); a result that still comes
after a newer job was submitted is thrown away: only the latest result is drawn.

:func:`envelope` thins a curve to a bounded number of points keeping each bucket's
minimum and maximum, so that a spike of the record stays visible.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import numpy as np

__all__ = ["LatestRunner", "MAX_POINTS", "Superseded", "envelope", "envelope_index"]

class Superseded(Exception):  # noqa: N818 - a signal, not an error
    """Raised by a job that stops because a newer one was submitted."""


#: The most points a curve is drawn with.
MAX_POINTS = 1000


def _extremes(cols: np.ndarray, buckets: int) -> np.ndarray:
    """Indices of each column's minimum and maximum in each of ``buckets`` equal runs."""
    k = len(cols)
    size = -(-k // buckets)
    rows = -(-k // size)
    vals = np.nan_to_num(cols, nan=0.0, posinf=0.0, neginf=0.0)
    vals = np.pad(vals, ((0, rows * size - k), (0, 0)), mode="edge").reshape(rows, size, -1)
    base = (np.arange(rows) * size)[:, None]
    picks = np.concatenate([base + vals.argmin(axis=1), base + vals.argmax(axis=1)])
    return np.minimum(picks.ravel(), k - 1)


def envelope_index(y: np.ndarray, limit: int = MAX_POINTS) -> np.ndarray:
    """Indices of ``y`` (K,) or (K, m) to draw: every sample, or each bucket's extremes.

    With K <= ``limit`` all of them. Else each of the m columns is cut into
    ``limit // (2 m)`` buckets (at least one) and the index of each bucket's minimum
    and maximum is kept; the union, with the first and last sample, in time order.
    At most ``limit`` + 2 indices (m <= ``limit // 2``), increasing: the curves of one
    record share their instants.
    """
    y = np.asarray(y, float)
    k = len(y)
    if k <= limit:
        return np.arange(k)
    cols = y.reshape(k, -1)
    buckets = max(1, limit // (2 * cols.shape[1]))
    return np.unique(np.concatenate([[0, k - 1], _extremes(cols, buckets)]))


def envelope(t: np.ndarray, y: np.ndarray, limit: int = MAX_POINTS):
    """``(t, y)`` thinned by :func:`envelope_index` of ``y``."""
    idx = envelope_index(y, limit)
    return np.asarray(t)[idx], np.asarray(y)[idx]


class LatestRunner:
    """A worker thread that runs the latest submitted job and reports it if still latest.

    Parameters
    ----------
    work : callable
        ``work(job, stale) -> result``; run on the worker thread; ``stale()`` tells it
        whether a newer job was submitted since it started (it may then raise
        :class:`Superseded`). Another exception it raises is reported as the result
        (``done(token, exc, seconds)``).
    done : callable
        ``done(token, result, seconds)``, called on the worker thread for the latest
        job only (the page hands it to its own thread).
    """

    def __init__(self, work: Callable, done: Callable):
        self._work, self._done = work, done
        self._cond = threading.Condition()
        self._pending = None  # (token, job)
        self._latest = 0
        self._closed = False
        self._running = False
        self.started = 0      # jobs started
        self.dropped = 0      # jobs replaced before they started
        self.discarded = 0    # results thrown away: a newer job came while it ran
        self.cancelled = 0    # jobs that stopped part way: a newer job came
        self._thread = threading.Thread(target=self._loop, name="adaptarm-explore",
                                        daemon=True)
        self._thread.start()

    def submit(self, job) -> int:
        """Queue ``job`` in place of any not yet started; its token (increasing)."""
        with self._cond:
            self._latest += 1
            if self._pending is not None:
                self.dropped += 1
            self._pending = (self._latest, job)
            self._cond.notify()
            return self._latest

    def cancel(self) -> None:
        """Forget the job not yet started, and any result to come (a refused config)."""
        with self._cond:
            self._latest += 1
            if self._pending is not None:
                self.dropped += 1
            self._pending = None

    @property
    def superseded(self) -> int:
        """Jobs a newer one replaced: dropped, cancelled part way, or their result discarded."""
        return self.dropped + self.discarded + self.cancelled

    @property
    def latest(self) -> int:
        """The token of the newest job submitted (or cancelled)."""
        return self._latest

    def close(self) -> None:
        """Stop the worker after the job it runs (the page closed)."""
        with self._cond:
            self._closed = True
            self._pending = None
            self._cond.notify()

    def wait_idle(self, timeout: float = 10.0) -> bool:
        """Wait until no job is pending or running (tests); whether it became so."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._cond:
                if self._pending is None and not self._running:
                    return True
            time.sleep(0.005)
        return False

    def _loop(self) -> None:
        while True:
            with self._cond:
                while self._pending is None and not self._closed:
                    self._cond.wait()
                if self._closed:
                    return
                token, job = self._pending
                self._pending = None
                self._running = True
                self.started += 1
            start = time.perf_counter()
            try:
                result = self._work(job, lambda token=token: token != self._latest)
            except Exception as exc:  # noqa: BLE001 - shown on the page, not raised
                result = exc
            seconds = time.perf_counter() - start
            with self._cond:
                self._running = False
                current = token == self._latest
                if isinstance(result, Superseded):
                    self.cancelled += 1
                    current = False
                elif not current:
                    self.discarded += 1
            if current:
                self._done(token, result, seconds)
