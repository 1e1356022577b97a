"""Print how far each run's estimate is from the truth over time: ``python
examples/parameter_error.py RUN_DIR [RUN_DIR ...]`` (folders that ``adaptarm run`` wrote).

The relative parameter error ||P_hat(t) - P|| / ||P|| at a few instants, a column a run;
then each run's status and ``regressor_condition`` (null where the run stopped early:
its metrics are undefined there).
"""

import json
import sys
from pathlib import Path

import numpy as np

from adaptarm import SimulationResult


def main(folders: list[str]) -> None:
    runs = [SimulationResult.load(Path(f) / "run.nc") for f in folders]
    end = max(r.t[-1] for r in runs)
    instants = [t for t in (0.1, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 10.0) if t < end] + [end]
    print("t [s]".ljust(8) + "".join(f.ljust(14) for f in folders))
    for t in instants:
        cells = []
        for r in runs:
            k = min(np.searchsorted(r.t, t), len(r.t) - 1)
            err = np.linalg.norm(r.p_hat[k] - r.p_true) / np.linalg.norm(r.p_true)
            cells.append(f"{err:.3g}" if r.t[-1] >= t - 1e-9 else "stopped")  # before t
        print(f"{t:<8g}" + "".join(c.ljust(14) for c in cells))
    for f, r in zip(folders, runs, strict=True):
        cond = json.loads((Path(f) / "metrics.json").read_text())["regressor_condition"]
        shown = "undefined (the run stopped)" if cond is None else f"{cond:.4g}"
        print(f"{f}: {r.status}; regressor_condition {shown}")


if __name__ == "__main__":
    main(sys.argv[1:])
