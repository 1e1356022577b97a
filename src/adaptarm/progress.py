"""The one progress-callback protocol of the package.

Everything that takes a while takes ``progress=``, a callable ``progress(done, total)``
of two numbers in the operation's own units, called as the work advances (``done``
reaches ``total`` at the end):

=====================================  ==========================================
:func:`adaptarm.simulate`              simulated seconds of the run, its duration
:func:`adaptarm.simulate_batch`        runs finished, runs in the batch
sweeps (:mod:`adaptarm.sweep`)         runs finished, runs in the sweep
``reproduce`` and the laws table       runs finished, runs to do
=====================================  ==========================================

So one function serves every bar, e.g. ``lambda done, total: print(f"{done / total:.0%}")``.
"""

from __future__ import annotations

from typing import Protocol


class Progress(Protocol):
    """``progress(done, total)``: see the module docstring."""

    def __call__(self, done: float, total: float, /) -> None:
        """Report ``done`` of ``total`` (in the operation's units)."""
