"""Latency of ``Controller.step`` call by call: median, p99, p99.9, and what it allocates.

Usage: ``python benchmarks/bench_step_latency.py [--calls N]`` (default 100,000 a case).

For the paper arm (paper-5.2), the UR5 (ur5-payload) and the Panda (panda-payload):
``Controller.warm_up()``, then N calls with ``out=`` on a fixed reading at a fixed
period (every call does the whole controller's work), each timed alone by
``time.perf_counter_ns``. The baseline, in the same run, is the bare compiled kernel
the call enters (``adaptarm.controller._compiled_step``) called directly with the same
arguments: the difference is the Python wrapper's cost, and the ratio of percentiles
says how much jitter the wrapper adds. Also counted over the N timed calls: the
garbage collector's runs (``gc.callbacks``); and over N more, traced by ``tracemalloc``
(which slows every allocation, so apart from the timing), the Python heap's growth.
"""

import argparse
import gc
import time
import tracemalloc

import numpy as np

import adaptarm
from adaptarm.controller import _compiled_step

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
    cfg = adaptarm.load_scenario(name)
    ctl = adaptarm.Controller(cfg)
    warm = ctl.warm_up()
    n = ctl.n_joints
    q = np.deg2rad(cfg.trajectory.start_deg) + 1e-3
    qd, qdd, out = np.full(n, 0.01), np.zeros(n), np.empty(n)
    period = 1e-3

    clock = {"t": 0.0}

    def step(i):
        clock["t"] += period
        ctl.step(clock["t"], q, qd, qdd, out=out)

    ctl.step(0.0, q, qd, qdd, out=out)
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
    model, data, scratch, rows = ctl._model, ctl._data, ctl._scratch, ctl._out
    t_end = clock["t"]

    def bare(i):
        _compiled_step(model, data, scratch, t_end + (i + 1) * period, q, qd, qdd, 2,
                       rows, out)

    bare_ns = _timed(bare, calls)
    return {"name": name, "joints": n, "warm_up_s": warm, "wrapped": _percentiles(wrapped),
            "bare": _percentiles(bare_ns), "gc_runs": sum(collections),
            "heap_growth_bytes": grown}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=100_000)
    args = ap.parse_args()
    print(f"Controller.step, {args.calls} calls a case after warm_up(); us a call "
          "(median / p99 / p99.9 / max); bare = the compiled kernel called directly")
    for name in CASES:
        r = case(name, args.calls)
        w, b = r["wrapped"], r["bare"]
        print(f"{name:14s} {r['joints']} joints  step {w['median']:7.2f} / {w['p99']:7.2f} / "
              f"{w['p99.9']:7.2f} / {w['max']:8.1f}   bare {b['median']:7.2f} / "
              f"{b['p99']:7.2f} / {b['p99.9']:7.2f}   "
              f"step/bare median x{w['median'] / b['median']:.2f}"
              f"  p99.9/median x{w['p99.9'] / w['median']:.2f}  gc runs {r['gc_runs']}  heap "
              f"growth {r['heap_growth_bytes']} B  (warm-up {r['warm_up_s']:.2f} s)")


if __name__ == "__main__":
    main()
