"""The loop's cost a sample with a reference given as data, against the point-to-point one.

Usage: ``python benchmarks/bench_reference.py [--rounds R]``

paper-5.2-unsupervised and ur5-payload (compiled, lean, 10 s, the fixed-step RK4
plant, a quintic move), against twins tracking the same motion given as data
(:func:`kinds`) and a 5-harmonic Fourier series, in a shuffled order each round,
``--rounds`` each: each kind's median microseconds a sample and its ratio to the
quintic's. The twins' ratio is the reference's own cost; the Fourier series moves
otherwise, so its ratio also holds the controller's and the plant's other work. The
last line: each kind's nanoseconds a call of the reference kernel alone (200,000
increasing instants over 10 s, through the kernel that samples a reference), and the
sample's cost with that difference added. Issue 36's target: within 5 % (<= 1.05).
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np


def kinds(base, n, folder):
    """The quintic move, its exact twins given as data, and a Fourier series.

    The twins track the same motion as the quintic (to rounding): waypoints at its start
    and goal (the least-jerk quintic between two points at rest is that polynomial), and
    a file of the quintic sampled every millisecond with its rates and accelerations
    (quintic Hermite segments reproduce it). The controller and the plant then do the
    same work, and the ratio is the reference's cost alone. The Fourier series moves
    otherwise (its ratio includes that).
    """
    from adaptarm.trajectories import PointToPoint

    cfg = base.resolved()
    tr = cfg.trajectory
    move = PointToPoint("quintic", tuple(np.deg2rad(tr.start_deg)),
                        tuple(np.deg2rad(tr.goal_deg)), tr.t_f)
    tf = np.arange(0.0, tr.t_f + 5e-4, 1e-3)
    q, qd, qdd = (np.array(v) for v in zip(*(move(t) for t in tf), strict=True))
    path = Path(folder) / "motion.npz"
    np.savez(path, t=tf, q=q, qd=qd, qdd=qdd)
    harm = np.random.default_rng(0).uniform(-5, 5, size=(n, 5)).tolist()
    common = {"trajectory.start_deg": None, "trajectory.goal_deg": None,
              "trajectory.t_f": 0.5, "trajectory.start_acceleration": "profile"}
    series = cfg.with_changes({**common, "trajectory.kind": "fourier",
                               "trajectory.base_frequency": 0.2, "trajectory.a": harm,
                               "trajectory.b": harm})
    from adaptarm.references import reference, sample_reference

    t10 = np.arange(0.0, 10.0 + 5e-4, 1e-3)
    np.savez(Path(folder) / "series.npz", t=t10,
             **dict(zip(("q", "qd", "qdd"), sample_reference(reference(
                 series.trajectory, n), t10), strict=True)))
    return {
        "point-to-point": cfg,
        "waypoints": cfg.with_changes({**common, "trajectory.kind": "waypoints",
                                       "trajectory.times": [0.0, tr.t_f],
                                       "trajectory.points_deg": [tr.start_deg, tr.goal_deg]}),
        "file": cfg.with_changes({**common, "trajectory.kind": "file",
                                  "trajectory.file": str(path)}),
        "fourier": series,
        "fourier's file": cfg.with_changes({**common, "trajectory.kind": "file",
                                            "trajectory.file": str(Path(folder) /
                                                                   "series.npz")}),
    }


def pytest_approx(value):
    """A value equal to ``value`` to 1e-9 relative (no pytest needed)."""
    class Near(float):
        def __eq__(self, other):
            return abs(other - value) <= 1e-9 * abs(value)
    return Near(value)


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
                 "simulation.integrator": "rk4", "trajectory.kind": "quintic"})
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
            twin = med["fourier's file"]
            print(f"{name}: the Fourier series against its file twin (the same motion): "
                  f"{med['fourier'] / twin:.3f}")
            same = [k for k in ("waypoints", "file") if
                    adaptarm.simulate(cfgs[k], lean=True).metrics["ise"] ==
                    pytest_approx(adaptarm.simulate(cfgs["point-to-point"], lean=True)
                                  .metrics["ise"])]
            print(f"{name}: the same motion as the quintic (ISE to 1e-9): {', '.join(same)}")
            evals = {k: evaluation_ns(cfg, n) for k, cfg in cfgs.items()}
            own = evals["point-to-point"]
            print(f"{name}, the reference alone: " + ", ".join(
                f"{k} {v:.0f} ns/evaluation ({(ref + (v - own) / 1e3) / ref:.3f})"
                for k, v in evals.items()), flush=True)


if __name__ == "__main__":
    main()
