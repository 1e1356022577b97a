"""simulate_batch's lean throughput against the single run's (issue 21: >= 90 % a core).

Usage: ``python benchmarks/bench_batch_lean.py [--sets N] [--runs R] [BASE_CHECKOUT]``

The same configs (paper-5.2, lean, each with its own fault seed) timed three ways, in
small sets, alternately, ``--sets`` times (default 40):

- single runs: the compiled loop alone (``compiled_loop`` on prepared structures, its
  time only), ``R`` runs: 1/(the single run's per-sample cost);
- ``simulate_batch(..., lean=True, threads=1)`` on ``R`` other runs, and with
  ``threads=2`` on ``2R`` runs: everything a batch call does (its structures, the loop,
  the results), wall time;
- the machine's own ceiling: the compiled loop alone on two threads at once, ``2R``
  runs whose structures were prepared beforehand (no Python work but the loop's
  dispatch), wall time. Two loops at once share the machine (caches, memory, the
  host's other tenants), so this is the most two threads of anything can give.

Prints the best set of each (the host's noise only ever slows a set down) and the
batch's throughput as a share of the single run's, a core, and of the ceiling's. With
``BASE_CHECKOUT`` (another checkout's root) it first runs the same in a process on that
tree.
"""

import argparse
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np


def measure(sets: int, runs: int) -> None:
    import adaptarm
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    base = adaptarm.load_scenario("paper-5.2").with_changes({"faults.noise_q": 1e-9})
    cfgs = [base.with_changes({"faults.seed": i}) for i in range(2 * runs)]

    def single(cs):
        spent, samples = 0.0, 0
        for c in cs:
            model, data, record, _ = prepare(c, lean=True)
            t0 = time.perf_counter()
            samples += compiled_loop(model, data, record, 1.0)
            spent += time.perf_counter() - t0
        return samples / spent

    def loops_only(cs):
        runs = [prepare(c, lean=True)[:3] for c in cs]
        t0 = time.perf_counter()
        with ThreadPoolExecutor(max_workers=2) as pool:
            samples = sum(pool.map(lambda a: compiled_loop(*a, 1.0), runs))
        return samples / (time.perf_counter() - t0)

    def batch(cs, threads):
        t0 = time.perf_counter()
        res = adaptarm.simulate_batch(cs, lean=True, threads=threads)
        return sum(int(r.metrics["n_samples"]) for r in res) / (time.perf_counter() - t0)

    single(cfgs[:5])
    adaptarm.simulate_batch(cfgs[:20], lean=True, threads=2)  # warm: loop loaded, threads
    rates = {"single": [], "1": [], "2": [], "ceiling": []}
    for _ in range(sets):
        rates["single"].append(single(cfgs[:runs]))
        rates["1"].append(batch(cfgs[runs:], 1))
        rates["2"].append(batch(cfgs, 2))
        rates["ceiling"].append(loops_only(cfgs))
    s, b1, b2, top = (max(rates[k]) for k in ("single", "1", "2", "ceiling"))
    print(f"best of {sets} sets: single run {s:,.0f} samples/s; batch 1 thread {b1:,.0f} "
          f"({b1 / s:.1%}); 2 threads {b2:,.0f} ({b2 / 2 / s:.1%} a core); the loops alone "
          f"on 2 threads {top:,.0f} ({top / 2 / s:.1%} a core: the batch on 2 threads is "
          f"{b2 / top:.1%} of it)", flush=True)
    p = {k: np.percentile(v, 90) for k, v in rates.items()}
    print(f"90th percentiles: 1 thread {p['1'] / p['single']:.1%}, 2 threads "
          f"{p['2'] / 2 / p['single']:.1%} a core, the loops alone "
          f"{p['ceiling'] / 2 / p['single']:.1%} a core", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", nargs="?", help="another checkout's root, measured first")
    ap.add_argument("--sets", type=int, default=40)
    ap.add_argument("--runs", type=int, default=40)
    args = ap.parse_args()
    if args.base:
        root = Path(args.base).resolve()
        if not (root / "src" / "adaptarm").is_dir():
            raise SystemExit(f"BASE: {args.base!r} is not a checkout of adaptarm")
        print("base:", flush=True)
        subprocess.run([sys.executable, __file__, "--sets", str(args.sets), "--runs",
                        str(args.runs)], env=dict(os.environ, PYTHONPATH=str(root / "src")),
                       cwd=root, check=True)
        print("this:", flush=True)
    measure(args.sets, args.runs)


if __name__ == "__main__":
    main()
