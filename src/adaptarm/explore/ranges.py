"""The explorer's axes: round ranges that hold while a run's curves fill them.

:func:`sticky_range` keeps a figure's range while the data fill at least half of it
(the curves move against fixed axes, and the browser does not lay the figure out
again), else gives a round range around them; :func:`span` is the data's extent,
:func:`set_range` sets a Bokeh range (and its reset) only where it moved.
"""

from __future__ import annotations

import numpy as np

__all__ = ["set_range", "span", "sticky_range"]


def span(y: np.ndarray, log: bool) -> tuple[float, float] | None:
    """The finite values' extent of ``y`` (positive ones on a log axis); None if none."""
    y = y[np.isfinite(y)]
    if log:
        y = y[y > 0]
    if not len(y):
        return None
    return float(y.min()), float(y.max())


def _nice(lo: float, hi: float, log: bool) -> tuple[float, float]:
    """[lo, hi] widened by a tenth and rounded out to a round step.

    The step is 1, 2 or 5 times a power of ten giving at most ten steps (on a log
    axis, in decades: a half or a whole).
    """
    span = hi - lo if hi > lo else max(abs(hi), 1e-9)
    lo, hi = lo - 0.1 * span, hi + 0.1 * span
    if log:
        step = 1.0 if hi - lo > 2 else 0.5
    else:
        step = 10.0 ** (np.floor(np.log10(hi - lo)) - 1)
        for k in (1, 2, 5, 10):
            if (hi - lo) / (k * step) <= 10:
                step *= k
                break
    return float(np.floor(lo / step) * step), float(np.ceil(hi / step) * step)


def sticky_range(current: tuple[float, float], extent, log: bool) -> tuple[float, float]:
    """A figure's range for data spanning ``extent``.

    ``current`` while it holds the data and the data fill at least half of it, else a
    new round range around them.

    A small change of a control then keeps the axes (and their tick labels) as they
    are: the curves move against fixed axes, and the browser does not lay the figure
    out again. On a log axis the same in decades.
    """
    if extent is None:
        return current
    lo, hi = extent
    tr = np.log10 if log else (lambda v: v)
    lo, hi = tr(lo), tr(hi)
    c0, c1 = (tr(v) for v in current) if (not log or min(current) > 0) else (np.nan,) * 2
    if c0 <= lo and hi <= c1 and (hi - lo) >= 0.5 * (c1 - c0):
        return current
    n0, n1 = _nice(lo, hi, log)
    return (float(10 ** n0), float(10 ** n1)) if log else (n0, n1)


def set_range(rng, start: float, end: float) -> None:
    """``rng`` to [start, end], where reset also returns (only values that moved)."""
    if (rng.start, rng.end) != (start, end):
        rng.update(start=start, end=end, reset_start=start, reset_end=end)
