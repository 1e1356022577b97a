"""Per-sample cost of the sampled-data loop: compiled vs the same code interpreted.

Usage: ``python benchmarks/bench_loop.py [--repeats N]``

1. The compiled loop (warm: compiled or loaded from cache first) on 1 s runs of
   paper-5.2-unsupervised, paper-5.2-fixed-period (supervisor on, N1 = 5, N2 = 2) and
   paper-5.2 (supervisor and adaptive sampling on), timed alternately so that all see
   the same machine state; medians.
2. The *same* code with ``NUMBA_DISABLE_JIT=1`` in a subprocess, on a shorter run of
   paper-5.2.

Prints microseconds per control sample and the ratios (compiled vs interpreted, and
the supervisor's share). Ratios are the figures to compare across machines.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

SCENARIOS = ("paper-5.2-unsupervised", "paper-5.2-fixed-period", "paper-5.2")


def _one(cfg, duration):
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    model, data, record, _ = prepare(cfg)
    t0 = time.perf_counter()
    n = compiled_loop(model, data, record, duration)
    return (time.perf_counter() - t0) / n, n


def time_loops(names, duration, repeats):
    import adaptarm

    cfgs = [adaptarm.load_scenario(nm).with_changes(
        {"simulation.duration": duration, "simulation.integrator": "rk4",
         "simulation.substeps": 4}) for nm in names]  # the loop as these figures had it
    t0 = time.perf_counter()
    _one(cfgs[0], duration)  # compile or load from cache
    first = time.perf_counter() - t0
    for cfg in cfgs[1:]:
        _one(cfg, duration)
    times = {nm: [] for nm in names}
    counts = {}
    for _ in range(repeats):
        for nm, cfg in zip(names, cfgs, strict=True):
            dt, counts[nm] = _one(cfg, duration)
            times[nm].append(dt)
    return {nm: {"samples": int(counts[nm]), "us_per_sample": float(np.median(times[nm]) * 1e6),
                 "us_per_sample_min": float(np.min(times[nm]) * 1e6),
                 "run_ms": float(np.median(times[nm]) * counts[nm] * 1e3)} for nm in names}, first


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        res, _ = time_loops(SCENARIOS[2:], 0.05, 3)
        print(json.dumps(res[SCENARIOS[2]]))
        return
    res, first = time_loops(SCENARIOS, 1.0, args.repeats)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, __file__, "--child"], env=env, check=True,
                         capture_output=True, text=True).stdout
    interp = json.loads(out.strip().splitlines()[-1])
    base, sup = res[SCENARIOS[0]], res[SCENARIOS[1]]
    print(f"1 s runs, {base['samples']} samples, 4 RK4 substeps each; median of {args.repeats}")
    for nm in SCENARIOS:
        r = res[nm]
        print(f"compiled {nm:24s}: {r['us_per_sample']:6.2f} us/sample "
              f"(min {r['us_per_sample_min']:.2f}); 1 s run {r['run_ms']:.2f} ms")
    print(f"first call in this process (cache load or compile): {first:.2f} s")
    full = res[SCENARIOS[2]]
    print(f"interpreted {SCENARIOS[2]} (NUMBA_DISABLE_JIT=1, {interp['samples']} samples): "
          f"{interp['us_per_sample']:.1f} us/sample")
    print(f"compiled vs interpreted, {SCENARIOS[2]} (supervisor and adaptive sampling on): "
          f"{interp['us_per_sample'] / full['us_per_sample']:.0f}x")
    print(f"supervisor's share: {100 * (sup['us_per_sample'] / base['us_per_sample'] - 1):+.1f} %")


if __name__ == "__main__":
    main()
