"""Every benchmark in one command: ``python benchmarks/run_all.py [--quick]``.

Runs bench_loop (compiled vs interpreted, the supervisor's share), bench_c (the plain C
measuring stick), bench_fd (one forward-dynamics call: specialized C, generic C,
Numba), bench_batch (1 vs 2 cores, first result, memory per run), bench_batch_lean
(a batch's throughput against the single run's), bench_batch_parts (where a batch
run's time goes), bench_sweep (local
vs Dask), bench_step (the step API, paper arm and 7-DoF Panda), bench_simulate (a
single run's fixed cost: a 1 s run against a 10 s one) and bench_integrators
(the error-controlled plant against fixed-step RK4 on real arms), each in its own
process, and prints their ratios.
``--quick`` runs the batch benchmark on 1,000 runs instead of 10,000.
"""

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent


def main():
    quick = "--quick" in sys.argv
    for script, args in (("bench_loop.py", []), ("bench_c.py", []), ("bench_fd.py", []),
                         ("bench_batch.py", ["--runs", "1000"] if quick else []),
                         ("bench_batch_lean.py", ["--sets", "10"] if quick else []),
                         ("bench_batch_parts.py", ["--batches", "5"] if quick else []),
                         ("bench_sweep.py", []), ("bench_step.py", []),
                         ("bench_simulate.py", ["--rounds", "5"] if quick else []),
                         ("bench_reference.py", ["--rounds", "3"] if quick else []),
                         ("bench_integrators.py", ["--rounds", "3"] if quick else [])):
        print(f"== {script} {' '.join(args)}", flush=True)
        subprocess.run([sys.executable, str(HERE / script), *args], check=True)


if __name__ == "__main__":
    main()
