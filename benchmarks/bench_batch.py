"""Batch throughput, time to first result, memory per run (issue 6).

Usage: ``python benchmarks/bench_batch.py [--runs N] [--rounds R]`` (default 10,000
runs of paper-5.2 in lean mode, each with its own fault seed so that no two are
alike; 5 rounds, about 7 minutes on the project's 2-core machine).

Prints control samples per second on 1 and 2 threads and their ratio, the time a
fresh process needs to its first result (warm Numba cache), and the memory a run
allocates in lean and in full mode for 1 s and 10 s of simulated time.

The baseline for the 2-core ratio is measured in the same run: the speed-up on 2
threads of a kernel with nothing serial in it (independent floating-point chains,
one per ``prange`` iteration, about 1 s on one thread), i.e. what this machine's two
cores give at best. The batch and the baseline are timed alternately, ``--rounds``
times (default 5); each round's ratios are printed (with the CPU time the host took
from the VM meanwhile, its steal time), then the best of each.
"""

import argparse
import os
import subprocess
import sys
import time
import tracemalloc

import numpy as np
from numba import njit, prange, set_num_threads


def steal_seconds() -> float:
    """CPU time the hypervisor took from this VM so far (Linux ``/proc/stat``; 0 elsewhere).

    A virtual machine's vCPU can be descheduled by its host; the guest sees that as
    steal time. A 2-core measurement during which the host took one vCPU away for a
    while cannot show 2x, whatever the code does.
    """
    try:
        with open("/proc/stat") as f:
            fields = f.readline().split()
        return int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError, AttributeError):
        return 0.0


def throughput(runs: int, threads: int) -> tuple[float, float]:
    import adaptarm

    base = adaptarm.load_scenario("paper-5.2").with_changes({"faults.noise_q": 1e-9})
    cfgs = [base.with_changes({"faults.seed": i}) for i in range(runs)]
    t0 = time.perf_counter()
    res = adaptarm.simulate_batch(cfgs, lean=True, threads=threads)
    wall = time.perf_counter() - t0
    samples = sum(r.metrics["n_samples"] for r in res)
    return samples / wall, runs / wall


@njit(parallel=True)
def _ceiling_kernel(n, reps):
    out = np.zeros(n)
    for i in prange(n):
        a, b, c, d = 1.0 + i, 2.0 + i, 3.0 + i, 4.0 + i
        for _ in range(reps):
            a = a * 0.9999999 + 1e-7
            b = b * 0.9999999 + 1e-7
            c = c * 0.9999999 + 1e-7
            d = d * 0.9999999 + 1e-7
        out[i] = a + b + c + d
    return out


def ceiling_seconds(threads: int) -> float:
    """Wall time of the perfectly parallel baseline kernel on ``threads`` threads."""
    set_num_threads(threads)
    t0 = time.perf_counter()
    _ceiling_kernel(16, 30_000_000)  # about 1 s on one thread
    return time.perf_counter() - t0


def first_result_seconds() -> float:
    code = ("import time; t = time.perf_counter(); import adaptarm; "
            "r = adaptarm.simulate(adaptarm.load_scenario('paper-5.2')); "
            "print(time.perf_counter() - t)")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)  # warm
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    return float(out.strip().splitlines()[-1])


def memory_bytes(duration: float, lean: bool) -> int:
    import adaptarm

    cfg = adaptarm.load_scenario("paper-5.2").with_changes({"simulation.duration": duration})
    adaptarm.simulate(cfg, lean=lean)
    tracemalloc.start()
    res = adaptarm.simulate(cfg, lean=lean)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    del res
    return peak


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    throughput(8, 2)  # compile or load the parallel kernel
    _ceiling_kernel(2, 10)
    best = {}
    for k in range(args.rounds):
        now = {}
        for threads in (1, 2):
            t0, st0 = time.perf_counter(), steal_seconds()
            s, r = throughput(args.runs, threads)
            stolen = (steal_seconds() - st0) / (time.perf_counter() - t0)
            c = ceiling_seconds(threads)
            now[threads] = (s, c, stolen)
            old = best.get(threads, (0.0, 0.0, np.inf))
            best[threads] = (max(old[0], s), max(old[1], r), min(old[2], c))
        up, ceiling = now[2][0] / now[1][0], now[1][1] / now[2][1]
        print(f"round {k + 1}: speed-up {up:.2f}x, ceiling {ceiling:.2f}x "
              f"({up / ceiling:.0%} of it); CPU taken by the host during the batch: "
              f"{now[1][2]:.0%} of a core (1 thread), {now[2][2]:.0%} (2 threads)",
              flush=True)
    (s1, r1, c1), (s2, r2, c2) = best[1], best[2]
    print(f"batch of {args.runs} paper-5.2 runs, lean mode (best of {args.rounds} rounds):")
    print(f"  1 thread : {s1:12.0f} control samples/s ({r1:.1f} runs/s)")
    print(f"  2 threads: {s2:12.0f} control samples/s ({r2:.1f} runs/s)")
    print(f"  speed-up on 2 cores: {s2 / s1:.2f}x  (this machine's ceiling, a perfectly "
          f"parallel kernel: {c1 / c2:.2f}x)")
    print(f"fresh process to first result (warm cache, import included): "
          f"{first_result_seconds():.2f} s")
    for lean in (True, False):
        m1, m10 = memory_bytes(1.0, lean), memory_bytes(10.0, lean)
        print(f"memory per run, {'lean' if lean else 'full'}: {m1 / 1024:.0f} KiB at 1 s, "
              f"{m10 / 1024:.0f} KiB at 10 s simulated")


if __name__ == "__main__":
    main()
