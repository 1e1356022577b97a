"""Coarse grid scan of the comparators' gains on the paper's arm (issue 5).

``python examples/tune_comparators.py`` prints, for Craig-Hsu-Sastry and Slotine-Li,
the stable gain sets with the lowest total ISE on paper-5.1-unsupervised's arm,
reference and initial estimates (1 s). The gains used by ``adaptarm reproduce``
(``adaptarm.experiments.paper.COMPARATOR_GAINS``) are the best of this scan; the
paper gives none. Gamma is diagonal per parameter [m1, m23, Izz, v1].
"""

import itertools

import numpy as np

import adaptarm


def scan(kind, grid):
    base = adaptarm.load_scenario("paper-5.1-unsupervised")
    rows = []
    for values in itertools.product(*grid.values()):
        changes = {"controller.kind": kind}
        for key, v in zip(grid, values, strict=True):
            changes[key] = v
        res = adaptarm.simulate(base.with_changes(changes))
        if res.status == "ok":
            rows.append((res.metrics["ise"], res.metrics["final_param_error"], changes))
    rows.sort(key=lambda r: r[0])
    return rows


def gammas(ms, izz, vs):
    return [[m, m, i, v] for m, i, v in itertools.product(ms, izz, vs)]


if __name__ == "__main__":
    craig = scan("craig", {"controller.adapt_gain": gammas([1, 10, 100], [0.01, 0.1, 1],
                                                           [0.1, 1, 10]),
                           "controller.psi": [1.0, 10.0, 50.0]})
    sl = scan("slotine-li", {"controller.adapt_gain": gammas([1, 10, 100], [0.01, 0.1, 1],
                                                             [0.1, 1, 10]),
                             "controller.sl_lambda": [10.0, 30.0],
                             "controller.sl_kd": [10.0, 30.0, 100.0]})
    for name, rows in (("craig", craig), ("slotine-li", sl)):
        print(f"{name}: {len(rows)} stable gain sets; best 3 by ISE")
        for ise, perr, ch in rows[:3]:
            gains = {k.split(".")[1]: v for k, v in ch.items() if k != "controller.kind"}
            print(f"  ISE {ise:.3e}  final param error {perr:.3f}  {gains}")
    print("ISE of the adaptive computed torque of the paper (c_0 = 5e6) on the same run: "
          f"{adaptarm.simulate(adaptarm.load_scenario('paper-5.1-unsupervised')).metrics['ise']:.3e}"
          f"; median ISE of the stable Craig sets {np.median([r[0] for r in craig]):.3e}")
