"""Cost of one ``Controller.step`` call from Python: paper arm and the 7-DoF Panda.

Usage: ``python benchmarks/bench_step.py [--steps N]``. Times the step API (Python call,
argument checks, the controller: reference, sampling law, loss and supervisor,
estimator, control law) on

- paper-5.2 (3 joints, 4 unknowns), compiled: the baseline of the ratios;
- the same config with ``simulation.engine = "python"`` (the same code, interpreted);
- paper-5.2 on ``paper-3r-urdf`` (4 unknowns: Izz1..3, v1; the compiled tree kernels);
- panda-payload (7 joints, the compiled tree kernels, lambda supervised).

Each is fed a fixed reading at a fixed period. A reading held fixed can make an
estimate diverge, after which a call only holds its torque (the Panda's does):
``bench_step_latency.py`` replays a simulated motion instead, and prints the status.
"""

import argparse
import time

import numpy as np

import adaptarm


def per_step(cfg, steps):
    ctl = adaptarm.Controller(cfg)
    n = ctl.n_joints
    q = np.deg2rad(cfg.trajectory.start_deg) + 1e-3
    qd = np.full(n, 0.01)
    qdd = np.zeros(n)
    ctl.step(0.0, q, qd, qdd)
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(steps):
        t += 1e-3
        ctl.step(t, q, qd, qdd)
    return (time.perf_counter() - t0) / steps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20_000)
    args = ap.parse_args()
    paper = adaptarm.load_scenario("paper-5.2")
    few = max(args.steps // 10, 200)
    cases = [
        ("paper arm, compiled (baseline)", paper, args.steps),
        ("paper arm, python engine", paper.with_changes({"simulation.engine": "python"}), few),
        ("paper arm as URDF, compiled tree", paper.with_changes(
            {"robot.model": "paper-3r-urdf", "robot.unknown": ["Izz1", "Izz2", "Izz3", "v1"],
             "estimator.p0": [1.0, 0.5, 0.2, 0.8]}), few),
        ("Panda 7-DoF, compiled tree", adaptarm.load_scenario("panda-payload"), few),
    ]
    base = None
    for label, cfg, steps in cases:
        cost = per_step(cfg, steps)
        base = base or cost
        print(f"Controller.step, {label:34s} {cost * 1e6:9.2f} us per call "
              f"({steps} calls)  x{cost / base:6.1f}")


if __name__ == "__main__":
    main()
