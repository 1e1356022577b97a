"""URDF arms on the compiled loop (issue 16): per-sample cost, Pinocchio floor, batch, compile.

Usage: ``python benchmarks/bench_urdf.py [--part loop|batch|cold|setup|all] [--repeats N]
[--runs N] [--rounds R] [--duration S]``

- ``loop``: the compiled loop on ``ur5-payload`` and ``panda-payload`` (2.5 s runs, 2,501
  samples; warm: compiled or loaded first), median and minimum microseconds a sample
  over ``--repeats`` runs; beside it, in the same process, the *Pinocchio floor*: the
  sample's physics as direct Pinocchio calls in a tight Python loop at the run's recorded
  states (``4 substeps`` aba calls of RK4 plus the loop's aba after the period, two
  ``computeJointTorqueRegressor`` calls, one ``crba`` for the M_hat check), and that
  floor less Pinocchio's Python call overhead (a call of ``aba`` on a one-joint model,
  timed the same way, times the number of calls): the C++ cost. The ratios compare
  best with best (the loop's fastest run, the floor's fastest of 3 passes).
- ``batch``: ``--runs`` UR5 lean runs (``ur5-payload`` of ``--duration`` s, each with its
  own fault seed) through ``simulate_batch`` on 1 and 2 threads, alternately, best of
  ``--rounds`` (bench_batch.py's method and its ceiling, a perfectly parallel kernel;
  the parallel kernel compiled first). Each run also costs about 3 ms of serial Python
  (its arrays, its result), so short runs cannot scale: 2.5 s runs by default.
- ``cold``: the first URDF run in a fresh process with an empty ``NUMBA_CACHE_DIR``
  (the compiled loop built there), then a second arm (``panda-payload``) on that cache:
  one compiled loop serves every chain, so a new arm loads it.
- ``setup``: a 1 s run of a minimal config (``robot.model = "ur5"`` or ``"panda"``) in a
  fresh process on a warm cache: the import, the config's validation (the robot
  build), the first ``simulate()`` (the cached loop loaded, then the run) and a second
  one, median of ``--repeats`` processes.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

#: The plant of this benchmark's figures: fixed-step RK4, 2 steps a period (the URDF
#: scenarios' until 2026-12-24), the floor's count of ABA calls follows it.
RK4 = {"simulation.integrator": "rk4", "simulation.substeps": 2}

def compiled_per_sample(name, repeats):
    import adaptarm
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    cfg = adaptarm.load_scenario(name).with_changes(RK4)
    times = []
    for _ in range(repeats + 1):  # the first compiles or loads
        model, data, record, _ = prepare(cfg)
        t0 = time.perf_counter()
        n = compiled_loop(model, data, record, np.inf)
        times.append((time.perf_counter() - t0) / n)
    times = np.array(times[1:]) * 1e6
    return float(np.median(times)), float(times.min()), int(n), record


def _per_call(fn, args, reps):
    t0 = time.perf_counter()
    for _ in range(reps):
        fn(*args)
    return (time.perf_counter() - t0) / reps


def pinocchio_floor(name, record, substeps, repeats):
    """Seconds a sample of direct Pinocchio calls; the Python overhead of one call."""
    import pinocchio as pin

    import adaptarm
    from adaptarm.build import build_robot
    from adaptarm.plants.pinocchio import PinocchioPlant

    cfg = adaptarm.load_scenario(name)
    rob = build_robot(cfg.robot)
    plant = PinocchioPlant(rob.arm, rob.coulomb, rob.eps)
    plant.sync(rob.standard)
    m, d, mk, dk = plant.plant, plant.plant_data, plant.kin, plant.kin_data
    qs, qds, taus = record.q, record.qd, record.tau
    k_n = qs.shape[0]
    calls = 4 * substeps + 1 + 2 + 1
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for k in range(k_n):
            q, qd, tau = qs[k], qds[k], taus[k]
            for _ in range(4 * substeps + 1):
                pin.aba(m, d, q, qd, tau)
            pin.computeJointTorqueRegressor(mk, dk, q, qd, tau)
            pin.computeJointTorqueRegressor(mk, dk, q, qd, tau)
            pin.crba(mk, dk, q)
        best = min(best, (time.perf_counter() - t0) / k_n)
    one = pin.Model()
    j = one.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    one.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Identity())
    od = one.createData()
    z = np.zeros(1)
    overhead = min(_per_call(pin.aba, (one, od, z, z, z), 20000) for _ in range(5))
    per_call = {
        "aba": min(_per_call(pin.aba, (m, d, qs[5], qds[5], taus[5]), 20000) for _ in range(3)),
        "regressor": min(_per_call(pin.computeJointTorqueRegressor,
                                   (mk, dk, qs[5], qds[5], taus[5]), 20000) for _ in range(3)),
        "crba": min(_per_call(pin.crba, (mk, dk, qs[5]), 20000) for _ in range(3))}
    return best, overhead, calls, per_call


def part_loop(repeats):

    for name in ("ur5-payload", "panda-payload"):
        med, low, n, record = compiled_per_sample(name, repeats)
        substeps = RK4["simulation.substeps"]
        floor, overhead, calls, per_call = pinocchio_floor(name, record, substeps, 3)
        cpp = floor - calls * overhead
        print(f"{name}: compiled loop {med:.2f} us/sample median ({low:.2f} min) over {n} "
              f"samples; Pinocchio floor {floor * 1e6:.2f} us/sample from Python "
              f"({calls} calls), C++ alone about {cpp * 1e6:.2f} us (call overhead "
              f"{overhead * 1e6:.2f} us each); best loop / best floor {low / (floor * 1e6):.2f}x, "
              f"best loop / C++ {low / (cpp * 1e6):.2f}x", flush=True)
        print("   Pinocchio per call from Python (us): " + ", ".join(
            f"{k} {v * 1e6:.2f}" for k, v in per_call.items()), flush=True)


def _batch(runs, threads, duration):
    import adaptarm

    base = adaptarm.load_scenario("ur5-payload").with_changes(
        {"faults.noise_q": 1e-9, "simulation.duration": duration})
    cfgs = [base.with_changes({"faults.seed": i}) for i in range(runs)]
    t0 = time.perf_counter()
    res = adaptarm.simulate_batch(cfgs, lean=True, threads=threads)
    wall = time.perf_counter() - t0
    assert all(r.engine == "compiled" for r in res)
    return sum(r.metrics["n_samples"] for r in res) / wall


def part_batch(runs, rounds, duration):
    from bench_batch import _ceiling_kernel, ceiling_seconds

    _batch(4, 2, 0.01)  # compile or load the loop
    _ceiling_kernel(2, 10)
    best, ceiling = {1: 0.0, 2: 0.0}, {1: np.inf, 2: np.inf}
    for k in range(rounds):
        now = {t: _batch(runs, t, duration) for t in (1, 2)}
        ceil = {t: ceiling_seconds(t) for t in (1, 2)}
        best = {t: max(best[t], now[t]) for t in now}
        ceiling = {t: min(ceiling[t], ceil[t]) for t in ceil}
        print(f"round {k + 1}: 1 thread {now[1]:.0f}, 2 threads {now[2]:.0f} samples/s, "
              f"speed-up {now[2] / now[1]:.2f}x (ceiling {ceil[1] / ceil[2]:.2f}x)", flush=True)
    print(f"batch of {runs} ur5-payload runs ({duration} s each), lean, best of {rounds}: "
          f"{best[1]:.0f} and {best[2]:.0f} samples/s on 1 and 2 threads, "
          f"speed-up {best[2] / best[1]:.2f}x (this machine's ceiling, a perfectly parallel "
          f"kernel: {ceiling[1] / ceiling[2]:.2f}x)", flush=True)


def part_cold():
    code = ("import json, time; t = time.perf_counter(); import adaptarm; "
            "r = adaptarm.simulate(adaptarm.load_scenario({name!r}).with_changes("
            "{{'simulation.duration': 0.01, 'simulation.engine': 'compiled'}})); "
            "print(json.dumps([r.engine, r.compile_time, time.perf_counter() - t]))")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for name in ("ur5-payload", "panda-payload", "ur5-payload"):
            out = subprocess.run([sys.executable, "-c", code.format(name=name)], env=env,
                                 check=True, capture_output=True, text=True).stdout
            engine, compile_s, total = json.loads(out.strip().splitlines()[-1])
            print(f"{name} in a fresh process: engine {engine}, building or loading the "
                  f"compiled loop {compile_s:.1f} s, {total:.1f} s in all (import included)",
                  flush=True)


SETUP_CHILD = """
import time, sys, json
t0 = time.perf_counter()
import adaptarm
t1 = time.perf_counter()
cfg = adaptarm.Config.model_validate({"robot": {"model": sys.argv[1]},
                                      "simulation": {"engine": "compiled"}})
t2 = time.perf_counter()
first = adaptarm.simulate(cfg)
t3 = time.perf_counter()
second = adaptarm.simulate(cfg)
t4 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "config": t2 - t1, "first": t3 - t2,
                  "first_load": first.compile_time, "first_wall": first.wall_time,
                  "second": t4 - t3, "second_wall": second.wall_time,
                  "samples": first.metrics["n_samples"]}))
"""


def part_setup(repeats):
    """A 1 s run of a minimal URDF config in a fresh process (the cache warm): where its
    time goes, the first run's and a second's in the same process."""
    for name in ("ur5", "panda"):
        rows = []
        for _ in range(repeats):
            out = subprocess.run([sys.executable, "-c", SETUP_CHILD, name], check=True,
                                 capture_output=True, text=True).stdout
            rows.append(json.loads(out.strip().splitlines()[-1]))
        med = {k: float(np.median([r[k] for r in rows])) for k in rows[0]}
        print(f"{name} (1 s, {int(med['samples'])} samples), median of {repeats} fresh "
              f"processes: import {med['import']:.3f} s, config and robot build "
              f"{med['config']:.3f} s, first simulate() {med['first']:.3f} s (loading the "
              f"cached loop {med['first_load']:.3f} s, the run itself {med['first_wall']:.4f} "
              f"s), a second simulate() {med['second']:.4f} s (the run "
              f"{med['second_wall']:.4f} s)", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--part", choices=("loop", "batch", "cold", "setup", "all"),
                    default="all")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--duration", type=float, default=2.5)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}", flush=True)
    if args.part in ("loop", "all"):
        part_loop(args.repeats)
    if args.part in ("batch", "all"):
        part_batch(args.runs, args.rounds, args.duration)
    if args.part in ("cold", "all"):
        part_cold()
    if args.part in ("setup", "all"):
        part_setup(args.repeats)
    print(f"load average after: {os.getloadavg()}", flush=True)


if __name__ == "__main__":
    main()
