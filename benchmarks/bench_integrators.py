"""The plant's integrators on real arms: the error-controlled default against fixed-step RK4.

Usage: ``python benchmarks/bench_integrators.py [--rounds R]``

Each arm of example-robot-data in :data:`ARMS` runs its minimal config (1 s, lean,
compiled, the loop loaded first) under ``simulation.integrator = "auto"`` (the default
since 2026-12-24) and under ``"rk4"`` with 4 steps a period (the plant before it), the
two alternating, ``--rounds`` times; the figures are the median microseconds a sample
of each and their ratio (auto / rk4), with the forward-dynamics evaluations a sample
and whether each run's plant was right: RK4's own status ("inaccurate" where its step
is unstable or beyond the tolerance) and the largest one-interval difference of each
from DOP853 on Pinocchio's ABA (:func:`adaptarm.accuracy.replay_intervals`, 30
intervals). Where RK4's step is unstable, a third run takes RK4 with enough steps a
period for its stiffness estimate to fall within its stability limit (from the
4-step run's, with a margin: ``ceil(4 h lambda / 2.5)``): the fixed-step cost of a
stable plant, and whether it then meets the tolerance.
"""

import argparse
import time

import numpy as np

ARMS = ("UR5", "Kinova", "Panda", "xArm 7", "Unitree Z1", "Talos left arm (its own file)",
        "Hextilt flying arm (5)")
RK4 = {"simulation.integrator": "rk4", "simulation.substeps": 4}


def main():
    import adaptarm
    from adaptarm.accuracy import replay_intervals
    from adaptarm.experiments.catalog import ARMS as CATALOG
    from adaptarm.experiments.catalog import minimal_config

    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    arms = {a.label: a for a in CATALOG}
    print("arm | auto us/sample | rk4 us/sample | auto / rk4 | evaluations auto, rk4 | "
          "rk4 status | replay qd auto, rk4 [rad/s]")
    for label in ARMS:
        auto = minimal_config(arms[label], engine="compiled")
        rk4 = auto.with_changes(RK4)
        times = {"auto": [], "rk4": []}
        for cfg in (auto, rk4):
            adaptarm.simulate(cfg, lean=True)  # load the compiled loop
        for _ in range(args.rounds):
            for key, cfg in (("auto", auto), ("rk4", rk4)):
                t0 = time.perf_counter()
                r = adaptarm.simulate(cfg, lean=True)
                times[key].append((time.perf_counter() - t0) / r.metrics["n_samples"])
        full = {key: adaptarm.simulate(cfg) for key, cfg in (("auto", auto), ("rk4", rk4))}
        replay = {key: replay_intervals(res, samples=list(range(0, 1660, 55)))["qd"]
                  for key, res in full.items()}
        med = {key: 1e6 * float(np.median(v)) for key, v in times.items()}
        stable = ""
        if full["rk4"].metrics["plant_stiffness_max"] > 2.78:
            steps = int(np.ceil(4 * full["rk4"].metrics["plant_stiffness_max"] / 2.5))
            cfg = rk4.with_changes({"simulation.substeps": steps})
            adaptarm.simulate(cfg, lean=True)
            t0 = time.perf_counter()
            r = adaptarm.simulate(cfg, lean=True)
            per = 1e6 * (time.perf_counter() - t0) / r.metrics["n_samples"]
            stable = (f" | rk4 at {steps} steps a period: {per:.1f} us/sample "
                      f"({per / med['auto']:.2f}x auto), {r.status}")
        print(f"{label} | {med['auto']:.1f} | {med['rk4']:.1f} | "
              f"{med['auto'] / med['rk4']:.2f} | "
              f"{full['auto'].metrics['plant_evals_per_sample']:.1f}, "
              f"{full['rk4'].metrics['plant_evals_per_sample']:.1f} | {full['rk4'].status} | "
              f"{replay['auto']:.1e}, {replay['rk4']:.1e}{stable}", flush=True)


if __name__ == "__main__":
    main()
