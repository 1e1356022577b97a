"""Per-sample cost of this tree against another checkout, in the same run (A/B).

Usage: ``python benchmarks/bench_ab.py BASE_CHECKOUT [--rounds N] [--reps N]``
(make BASE with ``git worktree add --detach ../base <commit>``).

Alternates one process per tree for ``--rounds`` rounds (each process loads its own
tree through ``PYTHONPATH``, warms its loop up, then times every scenario ``--reps``
times alternately); prints each round and the medians over rounds, with the ratio
this tree / base. Scenarios: paper-5.2-unsupervised, paper-5.2-fixed-period,
paper-5.2 (full record) and paper-5.2 lean, each over 1 s. This tree runs with the
readings that commits before the readings became options hard-wired
(:data:`OLD_READINGS`, skipped for a base that has the options); each process also
prints paper-5.2's sample count and ISE, which must agree for the comparison to hold
(the ISE to 1e-9 relative: kernels that round differently move it in the last digits).
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ("paper-5.2-unsupervised", "paper-5.2-fixed-period", "paper-5.2")
#: The readings hard-wired before trajectory.start_acceleration, estimator.torque_estimate
#: and supervisor.lambda_g existed (issue 18).
OLD_READINGS = {"trajectory.start_acceleration": "zero",
                "estimator.torque_estimate": "previous", "supervisor.lambda_g": "c_bar"}


def _run(cfg, lean):
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    prepared = prepare(cfg, lean=lean)
    if hasattr(prepared[0], "plant"):          # named structures: model, data, record
        args = prepared[:3]
    else:                                      # positional tuples (before the house)
        args = prepared[0]
    t0 = time.perf_counter()
    n = compiled_loop(*args, 1.0)
    return (time.perf_counter() - t0) / n, int(n)


def child(reps):
    import adaptarm

    fields = adaptarm.Config.model_json_schema()["$defs"]
    has_options = "torque_estimate" in fields["EstimatorSettings"]["properties"]
    cfgs = {}
    for name in SCENARIOS:
        changes = {"simulation.duration": 1.0, **(OLD_READINGS if has_options else {})}
        cfgs[name] = adaptarm.load_scenario(name).with_changes(changes)
    keys = [(name, False) for name in SCENARIOS] + [("paper-5.2", True)]
    for name, lean in keys:
        _run(cfgs[name], lean)
    times = {f"{n}{' lean' if lean else ''}": [] for n, lean in keys}
    for _ in range(reps):
        for name, lean in keys:
            times[f"{name}{' lean' if lean else ''}"].append(_run(cfgs[name], lean)[0])
    res = adaptarm.simulate(cfgs["paper-5.2"])
    print(json.dumps({"us": {k: float(np.median(v) * 1e6) for k, v in times.items()},
                      "samples": res.metrics["n_samples"], "ise": res.metrics["ise"]}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", nargs="?", help="the other checkout's root")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.reps)
    if not args.base or not (Path(args.base) / "src" / "adaptarm").is_dir():
        raise SystemExit(f"BASE: {args.base!r} is not a checkout of adaptarm (no src/adaptarm)")
    trees = {"base": Path(args.base).resolve(), "this": ROOT}
    res = {k: [] for k in trees}
    for i in range(args.rounds):
        for kind, tree in trees.items():
            env = dict(os.environ, PYTHONPATH=str(tree / "src"))
            out = subprocess.run([sys.executable, __file__, "--child", "--reps",
                                  str(args.reps)], env=env, capture_output=True, text=True,
                                 cwd=tree, check=True).stdout
            d = json.loads(out.strip().splitlines()[-1])
            res[kind].append(d)
            print(f"round {i} {kind:4s}", {k: round(v, 3) for k, v in d["us"].items()},
                  f"paper-5.2: {d['samples']} samples, ISE {d['ise']:.6e}", flush=True)
    print("\nmedian over rounds, us per sample")
    for k in res["base"][0]["us"]:
        b = np.median([d["us"][k] for d in res["base"]])
        c = np.median([d["us"][k] for d in res["this"]])
        print(f"{k:28s} base {b:6.3f}  this {c:6.3f}  this/base {c / b:.3f}")
    runs = [d for side in res.values() for d in side]
    same = len({d["samples"] for d in runs}) == 1 and np.allclose(
        [d["ise"] for d in runs], runs[0]["ise"], rtol=1e-9, atol=0)
    print("same run on both sides (samples equal, ISE to 1e-9 relative):", same)


if __name__ == "__main__":
    main()
