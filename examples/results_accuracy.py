"""The simulator's accuracy: the numbers of docs/results.md's section on it.

Usage: ``python examples/results_accuracy.py``. Runs paper-5.2 (the paper's arm, Law 2)
and ur5-payload (a URDF arm, a payload picked up mid-motion) with the default plant and
with fixed-step RK4, and measures each against two references: every sampled hold
interval integrated again from the recorded state under the recorded torque by SciPy's
DOP853 on dynamics that share no code with the plant
(:func:`adaptarm.accuracy.replay_intervals`), and the whole closed-loop run made again
with the default plant at a far tighter tolerance. Prints Markdown. About 15 s.
"""

import numpy as np

import adaptarm
from adaptarm.accuracy import replay_intervals

SCENARIOS = ("paper-5.2", "ur5-payload")
RK4_SUBSTEPS = (2, 4, 8)
REPLAY = {"rtol": 1e-12, "atol": 1e-14}  # SciPy's tolerances in the interval replay
TIGHT = {"simulation.rtol": 1e-12, "simulation.atol": 1e-14}  # the closed-loop reference


def sci(x):
    """A difference in the table: 0 where the runs are the same to the bit."""
    return f"{x:.1e}" if x else "0"


def measure(base, changes, tight):
    res = adaptarm.simulate(base.with_changes(changes))
    rep = replay_intervals(res, **REPLAY)
    same = len(res.t) == len(tight.t)
    m = res.metrics
    return {"status": res.status, "steps": m["plant_steps_per_sample"],
            "evals": m["plant_evals_per_sample"], "estimate": m["plant_error_max"],
            "q": rep["q"], "qd": rep["qd"], "n": len(rep["samples"]),
            "gq": float(np.abs(res.q - tight.q).max()) if same else np.nan,
            "gqd": float(np.abs(res.qd - tight.qd).max()) if same else np.nan}


def main():
    sim = adaptarm.load_scenario(SCENARIOS[0]).simulation
    print(f"The default plant is `simulation.integrator = \"{sim.integrator}\"`, error-"
          f"controlled to rtol {sim.rtol:g} and atol {sim.atol:g} a step "
          f"(`simulation.rtol`, `simulation.atol`); `\"rk4\"` takes `substeps` fixed steps "
          f"a sample (default {sim.substeps}) and only estimates its error. Columns: the "
          "largest normalized error estimate of the run (<= 1 is within the tolerance), "
          f"the largest difference at the end of a hold interval from SciPy's DOP853 at "
          f"rtol {REPLAY['rtol']:g}, atol {REPLAY['atol']:g} (the first 20 intervals and 60 "
          "spread over the run), and the largest difference over the whole run from the "
          f"default plant at rtol {TIGHT['simulation.rtol']:g}, atol "
          f"{TIGHT['simulation.atol']:g}.")
    print()
    print("| scenario | plant | status | steps a sample | evaluations a sample | error "
          "estimate (of tol.) | interval error q [rad] / qd [rad/s] | whole-run difference "
          "q [rad] / qd [rad/s] |")
    print("|---|---|---|---|---|---|---|---|")
    found, same_steps = {}, {}
    for name in SCENARIOS:
        base = adaptarm.load_scenario(name)
        tight = adaptarm.simulate(base.with_changes(TIGHT))
        default = adaptarm.simulate(base)
        same_steps[name] = len(tight.t) == len(default.t) and np.array_equal(
            tight.plant_steps, default.plant_steps)
        rows = [("default", {})] + [(f"rk4, {s} substeps", {"simulation.integrator": "rk4",
                                                           "simulation.substeps": s})
                                    for s in RK4_SUBSTEPS]
        for label, changes in rows:
            r = measure(base, changes, tight)
            found[name, label] = r
            print(f"| {name} ({base.simulation.duration:g} s) | {label} | {r['status']} | "
                  f"{r['steps']:.2f} | {r['evals']:.1f} | {r['estimate']:.2g} | "
                  f"{sci(r['q'])} / {sci(r['qd'])} | {sci(r['gq'])} / {sci(r['gqd'])} |")
    print()
    for name in SCENARIOS:
        d = found[name, "default"]
        within = "within" if d["estimate"] <= 1.0 else "beyond"
        rk4 = [found[name, f"rk4, {s} substeps"] for s in RK4_SUBSTEPS]
        cheaper = [s for s, r in zip(RK4_SUBSTEPS, rk4, strict=True)
                   if r["evals"] < d["evals"]]
        ok = [s for s, r in zip(RK4_SUBSTEPS, rk4, strict=True) if r["status"] == "ok"]
        fine, coarse = found[name, f"rk4, {RK4_SUBSTEPS[-1]} substeps"], \
            found[name, f"rk4, {RK4_SUBSTEPS[-2]} substeps"]
        ratio = coarse["qd"] / fine["qd"] if fine["qd"] > 0 else np.inf
        order = np.log2(ratio) if np.isfinite(ratio) and ratio > 0 else np.nan
        flagged = [(s, r) for s, r in zip(RK4_SUBSTEPS, rk4, strict=True)
                   if r["status"] != "ok"]
        whole = (f"the whole run within {d['gq']:.1e} rad of the tight-tolerance one"
                 if not same_steps[name] else
                 "the tight-tolerance run takes the very same steps (they are bounded by "
                 "the sample period, not by the tolerance), so here the replay is the "
                 "reference")
        print(f"- **{name}**: the default plant stays {within} its tolerance (estimate "
              f"{d['estimate']:.2g}) at {d['evals']:.1f} evaluations a sample; each interval "
              f"ends within {d['q']:.1e} rad and {d['qd']:.1e} rad/s of the independent "
              f"replay, and {whole}. Fixed-step RK4 is ok by its own estimate at "
              + (", ".join(map(str, ok)) + " substeps" if ok else "none of these substeps")
              + (", and flags itself at " + "; ".join(
                  f"{s} (\"{r['status'].split(': ', 1)[-1]}\"; measured interval error "
                  f"{r['qd']:.1e} rad/s)" for s, r in flagged) if flagged else "")
              + ("; it is cheaper than the default at " + ", ".join(map(str, cheaper))
                 + " substeps" if cheaper else "; at none of them is it cheaper than the "
                 "default") + ".")
        if np.isfinite(order) and fine["qd"] > 1e3 * np.finfo(float).eps:
            fourth = "as a fourth-order method's should" if abs(order - 4) < 0.5 else \
                "not the fourth order it should have"
            print(f"  Its interval error in qd falls {ratio:.3g} times from "
                  f"{RK4_SUBSTEPS[-2]} to {RK4_SUBSTEPS[-1]} substeps: order {order:.2g}, "
                  f"{fourth} over a fixed interval.")
        else:
            print("  Its interval errors are at the rounding level, so they show no order.")


if __name__ == "__main__":
    main()
