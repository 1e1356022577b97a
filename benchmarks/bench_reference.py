"""The loop's cost a sample with a reference given as data, against the point-to-point one.

Usage: ``python benchmarks/bench_reference.py [--rounds R]``

paper-5.2-unsupervised and ur5-payload (compiled, lean, 10 s, the fixed-step RK4
plant: the same plant work whatever the motion), their own quintic or cubic move against
the same run tracking waypoints (20 points), a 5-harmonic Fourier series and a
10,000-row recorded trajectory (a file), in a shuffled order each round, ``--rounds``
each; the figure is each kind's median microseconds a sample and its ratio to the
point-to-point run's. A whole run's cost moves with the motion itself (the controller's
and the plant's work differ along another path), so the second line isolates the
reference: each kind's nanoseconds a call of the loop's reference kernel (200,000
increasing instants over 10 s), and the sample's cost with that difference alone added,
as a ratio. Issue 36's target: within 5 % (ratio <= 1.05).
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np


def kinds(base, n, folder):
    """The point-to-point config and its three data-given twins."""
    t = np.linspace(0.0, 9.0, 20)
    rng = np.random.default_rng(0)
    points = rng.uniform(-20, 20, size=(20, n))
    tf = np.linspace(0.0, 10.0, 10_000)
    q = 0.3 * np.sin(np.outer(tf, np.arange(1, n + 1)) * 0.5)
    path = Path(folder) / "motion.npz"
    np.savez(path, t=tf, q=q)
    harm = rng.uniform(-5, 5, size=(n, 5)).tolist()
    common = {"trajectory.start_deg": None, "trajectory.goal_deg": None,
              "trajectory.t_f": 0.5, "trajectory.start_acceleration": "profile"}
    return {
        "point-to-point": base,
        "waypoints": base.with_changes({**common, "trajectory.kind": "waypoints",
                                        "trajectory.times": t.tolist(),
                                        "trajectory.points_deg": points.tolist()}),
        "fourier": base.with_changes({**common, "trajectory.kind": "fourier",
                                      "trajectory.base_frequency": 0.2,
                                      "trajectory.a": harm, "trajectory.b": harm}),
        "file": base.with_changes({**common, "trajectory.kind": "file",
                                   "trajectory.file": str(path)}),
    }


def evaluation_ns(cfg, n, calls=200_000):
    """Nanoseconds a call of the loop's reference kernel for ``cfg`` (median of 5)."""
    from adaptarm.references import as_model, reference
    from adaptarm.trajectories import sample_reference_into

    model = as_model(reference(cfg.resolved().trajectory, n))
    times = np.linspace(0.0, 10.0, calls)  # increasing, as the loop asks
    q, qd, qdd = (np.empty((calls, n)) for _ in range(3))
    sample_reference_into(model, times[:10], q, qd, qdd)
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        sample_reference_into(model, times, q, qd, qdd)
        runs.append((time.perf_counter() - t0) / calls * 1e9)
    return float(np.median(runs))


def main():
    import adaptarm
    from adaptarm.build import build_robot

    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=9)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        for name in ("paper-5.2-unsupervised", "ur5-payload"):
            base = adaptarm.load_scenario(name).with_changes(
                {"simulation.engine": "compiled", "simulation.duration": 10.0,
                 "simulation.integrator": "rk4"})
            n = build_robot(base.robot).n_joints
            cfgs = kinds(base, n, folder)
            for cfg in cfgs.values():
                adaptarm.simulate(cfg, lean=True)
            per = {k: [] for k in cfgs}
            order = list(cfgs)
            rng = np.random.default_rng(1)
            for _ in range(args.rounds):
                rng.shuffle(order)  # no kind always first after another's run
                for k in order:
                    cfg = cfgs[k]
                    t0 = time.perf_counter()
                    res = adaptarm.simulate(cfg, lean=True)
                    per[k].append((time.perf_counter() - t0) / res.metrics["n_samples"])
            med = {k: 1e6 * float(np.median(v)) for k, v in per.items()}
            ref = med["point-to-point"]
            print(f"{name}, whole runs: " + ", ".join(
                f"{k} {v:.2f} us/sample ({v / ref:.3f})" for k, v in med.items()), flush=True)
            evals = {k: evaluation_ns(cfg, n) for k, cfg in cfgs.items()}
            own = evals["point-to-point"]
            print(f"{name}, the reference alone: " + ", ".join(
                f"{k} {v:.0f} ns/evaluation ({(ref + (v - own) / 1e3) / ref:.3f})"
                for k, v in evals.items()), flush=True)


if __name__ == "__main__":
    main()
