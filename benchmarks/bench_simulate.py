"""A single run's fixed cost: ``simulate()`` of a 1 s run against a 10 s run, a sample.

Usage: ``python benchmarks/bench_simulate.py [--rounds R]``

paper-5.2-unsupervised and ur5-payload (compiled, the loop loaded first), lean and
with the full record, the 1 s and 10 s runs alternating, ``--rounds`` each; the figure
is the median microseconds a sample of each and their ratio (1 s / 10 s): the share of
a run's time that does not grow with it (preparing the structures, Numba's dispatch
into the loop, the result). Issue 33's target: at most 1.2.
"""

import argparse
import time

import numpy as np


def main():
    import adaptarm

    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    args = ap.parse_args()
    for name in ("paper-5.2-unsupervised", "ur5-payload"):
        base = adaptarm.load_scenario(name).with_changes({"simulation.engine": "compiled"})
        for lean in (True, False):
            cfgs = {d: base.with_changes({"simulation.duration": d}) for d in (1.0, 10.0)}
            for cfg in cfgs.values():
                adaptarm.simulate(cfg, lean=lean)
            per = {d: [] for d in cfgs}
            for _ in range(args.rounds):
                for d, cfg in cfgs.items():
                    t0 = time.perf_counter()
                    res = adaptarm.simulate(cfg, lean=lean)
                    per[d].append((time.perf_counter() - t0) / res.metrics["n_samples"])
            med = {d: 1e6 * float(np.median(v)) for d, v in per.items()}
            print(f"{name}, {'lean' if lean else 'full record'}: 1 s run {med[1.0]:.2f} "
                  f"us/sample, 10 s run {med[10.0]:.2f} us/sample, ratio "
                  f"{med[1.0] / med[10.0]:.2f}", flush=True)


if __name__ == "__main__":
    main()
