"""Sweeps: grids and Monte Carlo over any config field, on local cores or a Dask cluster.

A sweep file (TOML)::

    base = "paper-5.2"            # a built-in scenario (or: config = "my.toml")
    seed = 1                      # makes every random draw reproducible
    draws = 10                    # Monte Carlo draws per grid point (default 1)
    chunk = 64                    # runs per task
    [set]                         # fixed changes (a nested table changes only the
    "simulation.duration" = 1.0   # fields it names)
    [[grid]]
    field = "supervisor.n1"
    values = [0, 1, 2, 3]         # or: range = [start, stop, step] (stop included)
    [[random]]
    field = "robot.true_values.m1"
    dist = "uniform"              # "uniform" | "normal" | "loguniform" | "integers" | "choice"
    low = 4.0
    high = 5.2                    # normal: mean, std, optional low/high clip; choice: values

A field is a dotted config name; a list entry is addressed by its index
(``"robot.events.0.true_values.tool_mass"``, see ``examples/sweep_ur5_payload.toml``).
A field appears in one place only (one axis, or ``[set]``). The whole file is
validated when it is read, ``--dry-run`` included (:mod:`adaptarm.sweep.load`): every
problem is one line naming the file's field (``grid.1.values[3]``) and the reason.
Runs of the compiled loop (every internal-plant run, URDF arms included) share the
local cores: the chunks run side by side, up to one a core, each a
:func:`adaptarm.simulate_batch` whose runs share the cores with the others' (a run a
core at any time), so no core idles at a chunk's end whatever the chunk size (Ctrl-C
stops them: the chunks written are kept); MuJoCo runs take the Python
engine, which holds Python's lock, so they gain little from it, unless a Dask cluster
spreads the chunks over processes.

Run ``i`` is the ``i``-th point of the grid product (last axis fastest) repeated
``draws`` times; its random values come from ``numpy.random.default_rng([seed, i])``,
so a run's config never depends on how the sweep is cut into chunks or where they run.
Points are computed from the index (:mod:`adaptarm.sweep.spec`), never materialized.
A run whose combination of values is invalid records ``status = "invalid: <field>:
<reason>"``. Finished chunks land as ``DIR/parts/chunk-NNNNN.parquet`` (written
atomically, :mod:`adaptarm.sweep.store`), so an interrupted or killed sweep resumes
where it stopped; ``DIR/metrics.parquet`` is their union, rewritten as chunks finish
and at the end. A chunk that fails (on Dask: its task killed every worker that ran
it) gets rows with ``status = "failed: <reason>"`` and is retried by the next run.
"""

from adaptarm.sweep.calibrate import estimate, estimate_seconds
from adaptarm.sweep.chunk import run_chunk, spec_hash
from adaptarm.sweep.figures import plot
from adaptarm.sweep.load import load_spec
from adaptarm.sweep.runner import run_sweep
from adaptarm.sweep.spec import GridAxis, RandomAxis, SweepSpec, chunks, run_values
from adaptarm.sweep.store import combine

__all__ = ["GridAxis", "RandomAxis", "SweepSpec", "chunks", "combine", "estimate",
           "estimate_seconds", "load_spec", "plot", "run_chunk", "run_sweep", "run_values",
           "spec_hash"]
