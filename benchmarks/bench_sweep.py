"""Sweep throughput: the 1,000-draw Monte Carlo locally and on a 2-worker Dask cluster.

Usage: ``python benchmarks/bench_sweep.py`` (examples/sweep_mc_masses.toml, each into
a fresh temporary folder). Prints runs/s for both and the Dask overhead
(1 - dask rate / local rate). The local run uses all cores (its chunks side by side);
the Dask cluster has 2 single-threaded workers; the cluster's start is not counted.
"""

import tempfile
import time
from pathlib import Path

from adaptarm.sweep import run_sweep

SPEC = Path(__file__).resolve().parents[1] / "examples" / "sweep_mc_masses.toml"


def timed(**kwargs) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = run_sweep(SPEC, Path(tmp) / "out", **kwargs)
        return summary["runs"] / (time.perf_counter() - t0)


def main():
    from dask.distributed import Client, LocalCluster

    timed()  # warm: load the compiled kernels
    local = timed()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.run(lambda: __import__("adaptarm.batch"))
        timed(scheduler=cluster.scheduler_address)  # warm the workers
        dask = timed(scheduler=cluster.scheduler_address)
    print("1,000-draw Monte Carlo over the true masses (paper-5.2, lean):")
    print(f"  local, batch engine on all cores: {local:8.1f} runs/s")
    print(f"  Dask LocalCluster, 2 workers    : {dask:8.1f} runs/s")
    print(f"  Dask overhead: {100 * (1 - dask / local):+.1f} %")


if __name__ == "__main__":
    main()
