"""Latency of ``Controller.step`` call by call: median, p99, p99.9, and what it allocates.

Usage: ``python benchmarks/bench_step_latency.py [--calls N]`` (default 100,000 a case).

For the paper arm (paper-5.2), the UR5 (ur5-payload) and the Panda (panda-payload):
``Controller.warm_up()``, then N calls with ``out=`` at a fixed period, each timed alone
by ``time.perf_counter_ns``, on the readings of a simulation of the same config, at its
sample instants (``estimator.acceleration = "difference"``, so that the record's angles
and rates are the whole reading): every call does the controller's whole work on a
motion it drives itself, as in a real loop. A reading held fixed for minutes makes some
estimates diverge, and a diverged controller only holds its torque: the script prints
the status at the end. The baseline, in the
same run, is the bare compiled kernel the call enters
(the machine-code entry of ``adaptarm.controller._compiled_held_step``, on the
structures held on the compiled side, ``Controller._entry``) called directly with the
same arguments: the difference is the Python wrapper's
cost, and the ratio of percentiles says how much jitter it adds. Also
counted over the N timed calls: the garbage collector's runs (``gc.callbacks``); and
over N more, traced by ``tracemalloc`` (which slows every allocation, so apart from the
timing), the Python heap's growth.
"""

import argparse
import gc
import time
import tracemalloc

import numpy as np

import adaptarm

CASES = ("paper-5.2", "ur5-payload", "panda-payload")


def _percentiles(ns: np.ndarray) -> dict:
    us = ns / 1e3
    return {"median": float(np.median(us)), "p99": float(np.percentile(us, 99)),
            "p99.9": float(np.percentile(us, 99.9)), "max": float(us.max())}


def _timed(call, calls: int) -> np.ndarray:
    ns = np.empty(calls, dtype=np.int64)
    clock = time.perf_counter_ns
    for i in range(calls):
        t0 = clock()
        call(i)
        ns[i] = clock() - t0
    return ns


def case(name: str, calls: int) -> dict:
    """The figures of one scenario (see the module docstring)."""
    total = 3 * calls + min(calls, 1000) + 2  # every pass below, on one time line
    base = adaptarm.load_scenario(name).with_changes({"estimator.acceleration": "difference"})
    cfg = base.with_changes({"simulation.duration": 1.0})
    while True:  # a simulation long enough for every call
        rec = adaptarm.simulate(cfg, lean=False).arrays
        if len(rec["t"]) >= total or cfg.simulation.duration > 1e4:
            break
        cfg = base.with_changes({"simulation.duration": cfg.simulation.duration * total
                                 / len(rec["t"]) * 1.05})
    ts, qs, qds = rec["t"], rec["q"], rec["qd"]
    ctl = adaptarm.Controller(cfg)
    warm = ctl.warm_up()
    n = ctl.n_joints
    out = np.empty(n)
    clock = {"k": 0}

    def step(i):
        k = clock["k"]
        clock["k"] = k + 1
        ctl.step(ts[k], qs[k], qds[k], out=out)

    _timed(step, min(calls, 1000))  # caches and free lists settle
    collections = []
    gc.callbacks.append(lambda phase, info: collections.append(phase == "start"))
    wrapped = _timed(step, calls)
    gc.callbacks.pop()
    # the heap, in a second pass of its own (tracing slows every allocation)
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    for i in range(calls):
        step(i)
    grown = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    # the bare kernel, on the controller's own structures (t goes on increasing)
    entry, address, ty = ctl._entry, ctl._address, ctl._ty

    def bare(i):
        k = clock["k"]
        clock["k"] = k + 1
        entry(address, ty, float(ts[k]), qs[k], qds[k], qs[k], 1, out)

    bare_ns = _timed(bare, calls)
    # the simulator's cost a sample (controller and plant), lean, the best of 3 runs of 10 s
    ten = base.with_changes({"simulation.duration": 10.0})
    adaptarm.simulate(ten, lean=True)
    sim = []
    for _ in range(3):
        t0 = time.perf_counter()
        n_samples = adaptarm.simulate(ten, lean=True).metrics["n_samples"]
        sim.append((time.perf_counter() - t0) / n_samples * 1e6)
    return {"name": name, "joints": n, "status": ctl.status, "warm_up_s": warm,
            "wrapped": _percentiles(wrapped), "bare": _percentiles(bare_ns),
            "gc_runs": sum(collections), "heap_growth_bytes": grown,
            "simulator_us_per_sample": min(sim)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=100_000)
    args = ap.parse_args()
    print(f"Controller.step, {args.calls} calls a case after warm_up(); us a call "
          "(median / p99 / p99.9 / max); bare = the compiled kernel called directly; "
          "the simulator's sample = a lean 10 s simulate() a sample (controller and plant)")
    for name in CASES:
        r = case(name, args.calls)
        w, b = r["wrapped"], r["bare"]
        print(f"{name:14s} {r['joints']} joints  step {w['median']:7.2f} / {w['p99']:7.2f} / "
              f"{w['p99.9']:7.2f} / {w['max']:8.1f}   bare {b['median']:7.2f} / "
              f"{b['p99']:7.2f} / {b['p99.9']:7.2f}   "
              f"step/bare median x{w['median'] / b['median']:.2f}"
              f"  p99.9/median x{w['p99.9'] / w['median']:.2f}  step/simulator's sample "
              f"x{w['median'] / r['simulator_us_per_sample']:.2f} "
              f"({r['simulator_us_per_sample']:.2f} us)  gc runs {r['gc_runs']}  heap "
              f"growth {r['heap_growth_bytes']} B  (warm-up {r['warm_up_s']:.2f} s; status at the "
              f"end: {r['status']})")


if __name__ == "__main__":
    main()
