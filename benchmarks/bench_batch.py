"""Batch throughput, time to first result, memory per run (issue 6).

Usage: ``python benchmarks/bench_batch.py [--runs N]`` (default 10,000 runs of
paper-5.2 in lean mode, each with its own fault seed so that no two are alike).

Prints control samples per second on 1 and 2 threads and their ratio, the time a
fresh process needs to its first result (warm Numba cache), and the memory a run
allocates in lean and in full mode for 1 s and 10 s of simulated time.
"""

import argparse
import subprocess
import sys
import time
import tracemalloc


def throughput(runs: int, threads: int) -> tuple[float, float]:
    import adaptarm

    base = adaptarm.load_scenario("paper-5.2").with_changes({"faults.noise_q": 1e-9})
    cfgs = [base.with_changes({"faults.seed": i}) for i in range(runs)]
    t0 = time.perf_counter()
    res = adaptarm.simulate_batch(cfgs, lean=True, threads=threads)
    wall = time.perf_counter() - t0
    samples = sum(r.metrics["n_samples"] for r in res)
    return samples / wall, runs / wall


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
    args = ap.parse_args()
    throughput(8, 2)  # compile or load the parallel kernel
    s1, r1 = throughput(args.runs, 1)
    s2, r2 = throughput(args.runs, 2)
    print(f"batch of {args.runs} paper-5.2 runs, lean mode:")
    print(f"  1 thread : {s1:12.0f} control samples/s ({r1:.1f} runs/s)")
    print(f"  2 threads: {s2:12.0f} control samples/s ({r2:.1f} runs/s)")
    print(f"  speed-up on 2 cores: {s2 / s1:.2f}x")
    print(f"fresh process to first result (warm cache, import included): "
          f"{first_result_seconds():.2f} s")
    for lean in (True, False):
        m1, m10 = memory_bytes(1.0, lean), memory_bytes(10.0, lean)
        print(f"memory per run, {'lean' if lean else 'full'}: {m1 / 1024:.0f} KiB at 1 s, "
              f"{m10 / 1024:.0f} KiB at 10 s simulated")


if __name__ == "__main__":
    main()
