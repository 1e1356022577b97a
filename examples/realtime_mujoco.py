"""adaptarm.Controller in a fixed-rate, wall-clock loop driving MuJoCo (the paper's arm).

``python examples/realtime_mujoco.py [--seconds 10] [--rate 1000]``: every 1/rate s of
wall time the loop reads MuJoCo's state, calls ``Controller.step`` (the adaptive
controller of section 5.2 at a constant period of 1/rate), applies the torque through
``qfrc_applied`` and advances MuJoCo by one period; then it waits for the next
deadline. A deadline is missed when the work of a tick ends after it. It prints the
ticks, the misses, the latency percentiles of the controller's call and of the whole
tick's work, and the tracking error. Run it on a quiet core (``taskset -c 3 python
...``): other load on the core shows up as misses, and the script says so.
"""

import argparse
import time

import mujoco
import numpy as np

import adaptarm
from adaptarm.plants.mujoco import load
from adaptarm.trajectories import paper_reference


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="wall time to run [s]")
    ap.add_argument("--rate", type=float, default=1000.0, help="control rate [Hz]")
    args = ap.parse_args()
    period = 1.0 / args.rate
    cfg = adaptarm.load_scenario("paper-5.2").with_changes(
        {"sampling.law": "constant", "sampling.t0": period, "sampling.t_min": period,
         "sampling.t_max": period})
    controller = adaptarm.Controller(cfg)
    controller.warm_up()  # every build before the first deadline
    model, data = load("paper-3r")  # robots/mjcf/paper_3r.xml
    data.qpos[:] = np.deg2rad(cfg.trajectory.start_deg)
    mujoco.mj_forward(model, data)
    substeps = 4
    model.opt.timestep = period / substeps
    reference = paper_reference()
    ticks = int(round(args.seconds * args.rate))
    step_ns = np.empty(ticks, dtype=np.int64)
    work_ns = np.empty(ticks, dtype=np.int64)
    late_ns = np.zeros(ticks, dtype=np.int64)
    tau = np.empty(model.nv)
    worst, misses = 0.0, 0
    clock = time.perf_counter_ns
    tick_ns = int(round(period * 1e9))
    deadline = clock() + tick_ns
    for k in range(ticks):
        start = clock()
        controller.step(k * period, data.qpos, data.qvel, data.qacc, out=tau)
        step_ns[k] = clock() - start
        for _ in range(substeps):  # the torque held over the period (ZOH)
            data.qfrc_applied[:] = tau - 0.5 * np.tanh(data.qvel / 0.01)  # Coulomb, k = 0.5
            mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)  # qacc at the end of the period, for the estimator
        worst = max(worst, float(np.abs(reference(data.time)[0] - data.qpos).max()))
        end = clock()
        work_ns[k] = end - start
        if end > deadline:
            misses += 1
            late_ns[k] = end - deadline
            deadline = end + tick_ns  # start the next period now: no burst to catch up
            continue
        if deadline - end > 300_000:  # sleep most of the wait, spin the last 0.3 ms
            time.sleep((deadline - end - 300_000) / 1e9)
        while clock() < deadline:
            pass
        deadline += tick_ns

    def pct(ns):
        us = ns / 1e3
        return (f"median {np.median(us):.1f} us, p99 {np.percentile(us, 99):.1f} us, "
                f"p99.9 {np.percentile(us, 99.9):.1f} us, max {us.max():.1f} us")

    print(f"{ticks} ticks at {args.rate:g} Hz ({args.seconds:g} s of wall time): "
          f"{misses} missed deadlines" + (f", latest by {late_ns.max() / 1e3:.1f} us"
                                          if misses else ""))
    print("Controller.step: " + pct(step_ns))
    print("a tick's work (step + MuJoCo): " + pct(work_ns))
    print(f"max tracking error {np.rad2deg(worst):.4f} deg; estimates " + ", ".join(
        f"{n} = {v:.4f}" for n, v in zip(controller.param_names, controller.p_hat,
                                         strict=True)))
    if misses:
        print("deadlines were missed: run it on a quiet core (taskset -c N), with nothing "
              "else on it")


if __name__ == "__main__":
    main()
