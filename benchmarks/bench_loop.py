"""Per-sample cost of the sampled-data loop: compiled vs the same code interpreted.

Usage: ``python benchmarks/bench_loop.py [--scenario NAME] [--repeats N]``

Times the compiled loop (warm: compiled or loaded from cache first) on a 1 s run of the
scenario, then the *same* code with ``NUMBA_DISABLE_JIT=1`` in a subprocess on a
shorter run, and prints microseconds per control sample and their ratio. The ratio is
the figure to compare across machines; absolute times depend on the machine.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def time_loop(scenario: str, duration: float, repeats: int) -> dict:
    import adaptarm
    from adaptarm.simulate import compiled_loop, prepare

    cfg = adaptarm.load_scenario(scenario).with_changes({"simulation.duration": duration})
    t0 = time.perf_counter()
    compiled_loop(*prepare(cfg)[0], duration)  # compile or load from cache
    first = time.perf_counter() - t0
    per_sample = []
    for _ in range(repeats):
        args = prepare(cfg)[0]
        t0 = time.perf_counter()
        n = compiled_loop(*args, duration)
        per_sample.append((time.perf_counter() - t0) / n)
    return {"samples": int(n), "us_per_sample": float(np.median(per_sample) * 1e6),
            "us_per_sample_min": float(np.min(per_sample) * 1e6),
            "run_ms": float(np.median(per_sample) * n * 1e3), "first_call_s": first}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", default="paper-5.2-unsupervised")
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--duration", type=float, default=1.0)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(time_loop(args.scenario, args.duration, args.repeats)))
        return
    compiled = time_loop(args.scenario, 1.0, args.repeats)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, __file__, "--child", "--scenario", args.scenario,
                          "--duration", "0.05", "--repeats", "3"], env=env, check=True,
                         capture_output=True, text=True).stdout
    interp = json.loads(out.strip().splitlines()[-1])
    print(f"scenario {args.scenario}: 1 s run, {compiled['samples']} samples, "
          f"4 RK4 substeps each")
    print(f"compiled    : {compiled['us_per_sample']:8.2f} us/sample "
          f"(min {compiled['us_per_sample_min']:.2f}); 1 s run {compiled['run_ms']:.2f} ms; "
          f"first call in this process {compiled['first_call_s']:.2f} s")
    print(f"interpreted : {interp['us_per_sample']:8.2f} us/sample (NUMBA_DISABLE_JIT=1, "
          f"{interp['samples']} samples)")
    print(f"speed-up    : {interp['us_per_sample'] / compiled['us_per_sample']:8.1f}x")


if __name__ == "__main__":
    main()
