"""Where a batch run's time goes, in place: its structures, the loop, its result, the rest.

Usage: ``python benchmarks/bench_batch_parts.py [--batches N] [--runs R]``

``simulate_batch(..., lean=True)`` on ``R`` paper-5.2 runs (each its own fault seed),
on 1 and on 2 threads, ``--batches`` times each (default 15); each run's three parts
timed with ``time.perf_counter`` inside the batch's own run function
(``adaptarm.batch._run``, replaced by a timed copy of it): ``prepare``, the compiled
loop, ``result_of_run``. Prints, for the fastest batch, the mean of each part in µs a
run and "other": the batch's wall time a run, times the threads, less the three parts
(the pool's own work and the waits for the GIL). On a tree without ``Memo.release``
the timed copy skips the release, as that tree's own ``_run`` does.
"""

import argparse
import time

import numpy as np


def measure(batches: int, runs: int) -> None:
    import adaptarm
    import adaptarm.batch as batch
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop
    from adaptarm.results import result_of_run

    parts = []

    def timed_run(config, lean, memo):
        t0 = time.perf_counter()
        model, data, record, meta = prepare(config, lean=lean, memo=memo)
        t1 = time.perf_counter()
        compiled_loop(model, data, record, config.simulation.duration)
        t2 = time.perf_counter()
        result = result_of_run(config, data, record, meta, t2 - t0, lean=lean)
        parts.append((t1 - t0, t2 - t1, time.perf_counter() - t2))
        if lean and hasattr(memo, "release"):
            memo.release(data)
        return result

    batch._run = timed_run
    base = adaptarm.load_scenario("paper-5.2").with_changes({"faults.noise_q": 1e-9})
    cfgs = [base.with_changes({"faults.seed": i}) for i in range(runs)]
    adaptarm.simulate_batch(cfgs[:20], lean=True, threads=1)  # warm: the loop loaded
    for threads in (1, 2):
        best = None
        for _ in range(batches):
            parts.clear()
            t0 = time.perf_counter()
            adaptarm.simulate_batch(cfgs, lean=True, threads=threads)
            wall = time.perf_counter() - t0
            if best is None or wall < best[0]:
                best = (wall, np.mean(parts, axis=0) * 1e6)
        wall, (p, loop, r) = best
        per_run = wall / runs * threads * 1e6
        print(f"{threads} thread(s): prepare {p:.0f} us, loop {loop:.0f}, result {r:.0f}, "
              f"other {per_run - p - loop - r:.0f} (wall a run x threads {per_run:.0f})",
              flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batches", type=int, default=15)
    ap.add_argument("--runs", type=int, default=80)
    args = ap.parse_args()
    measure(args.batches, args.runs)


if __name__ == "__main__":
    main()
