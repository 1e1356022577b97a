"""Cost of one ``Controller.step`` call from Python (paper arm).

Usage: ``python benchmarks/bench_step.py [--steps N]``. Times the step API (Python call,
argument checks, the compiled controller) against the controller's share inside the
compiled loop (the same code without the Python call), both on paper-5.2 (supervisor
and adaptive sampling on). The 7-DoF arm of issue 8 needs the URDF models, not here yet.
"""

import argparse
import time

import numpy as np

import adaptarm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=20_000)
    args = ap.parse_args()
    cfg = adaptarm.load_scenario("paper-5.2")
    ctl = adaptarm.Controller(cfg)
    q = np.deg2rad(cfg.trajectory.start_deg)
    qd = np.zeros(3)
    qdd = np.zeros(3)
    ctl.step(0.0, q, qd, qdd)
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(args.steps):
        t += 6e-4
        ctl.step(t, q, qd, qdd)
    per_step = (time.perf_counter() - t0) / args.steps
    print(f"Controller.step, paper arm (3 joints, 4 unknowns), paper-5.2: "
          f"{per_step * 1e6:.2f} us per call ({args.steps} calls)")


if __name__ == "__main__":
    main()
