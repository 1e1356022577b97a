"""Faults, noise and limits: the numbers of docs/results.md's section on issue 9.

Usage: ``python examples/results_faults.py``. Prints Markdown: dropped samples and
NaN/Inf readings on paper-5.2, measurement noise with the plain, dead-zone and projected
estimators on paper-5.2-unsupervised, the torque limit with Theorem 1's V, and a state
bound that stops a run. Every number and verdict below is computed here (about 5 s).
"""

import re

import numpy as np

import adaptarm
from adaptarm.metrics import _parameter_metrics

FAULTS = {"faults.drop_rate": 0.05, "faults.nonfinite_rate": 0.01}
SEEDS = (0, 1, 2)
NOISE = {"faults.noise_qd": 1e-3, "faults.noise_q": 1e-5,
         "estimator.acceleration": "difference", "faults.seed": 1,
         "simulation.duration": 5.0}
DEAD_ZONES = (1.0, 3.0, 6.0)
BOX = ([3.0, 2.0, 0.05, 0.1], [6.0, 5.0, 0.2, 1.0])
TAU_MAX = [30.0, 20.0, 2.0]


def peak_deg(a):
    return float(np.rad2deg(np.abs(a["q_ref"] - a["q"]).max()))


def faults():
    base = adaptarm.load_scenario("paper-5.2")
    clean = adaptarm.simulate(base)
    runs = [adaptarm.simulate(base.with_changes({**FAULTS, "faults.seed": s})) for s in SEEDS]
    finite = all(np.isfinite(r.arrays[k]).all() for r in runs for k in ("tau", "q", "qd"))
    held = True
    for r in runs:
        idx = np.nonzero(r.arrays["fault"] > 0)[0]
        idx = idx[idx > 0]
        held &= bool(np.array_equal(r.arrays["tau"][idx], r.arrays["tau"][idx - 1]))
    ok = all(r.status == "ok" for r in runs)
    drop = [float(np.mean(r.arrays["fault"] == 1)) for r in runs]
    bad = [float(np.mean(r.arrays["fault"] == 2)) for r in runs]
    peaks = [peak_deg(r.arrays) for r in runs]
    dur = base.simulation.duration
    print(f"**Dropped samples and NaN/Inf readings** (`faults.drop_rate = "
          f"{FAULTS['faults.drop_rate']:g}`, `faults.nonfinite_rate = "
          f"{FAULTS['faults.nonfinite_rate']:g}`, paper-5.2 for {dur:g} s, seeds "
          f"{', '.join(map(str, SEEDS))}, ideal accelerations):")
    print()
    print("| seed | status | samples dropped | readings rejected | peak tracking error [deg] |")
    print("|---|---|---|---|---|")
    for s, r, d, b, p in zip(SEEDS, runs, drop, bad, peaks, strict=True):
        print(f"| {s} | {r.status} | {100 * d:.2f} % | {100 * b:.2f} % | {p:.4f} |")
    print(f"| no faults | {clean.status} | 0 | 0 | {peak_deg(clean.arrays):.4f} |")
    print()
    verdict = "every run completes with status ok" if ok else "not every run completes"
    nan = "no NaN or Inf reaches the plant" if finite else "a NaN or Inf reaches the plant"
    hold = ("every rejected sample holds the last torque" if held
            else "a rejected sample does not always hold the last torque")
    print(f"With the faults {verdict}, {nan} (the record's torque and state stay finite), "
          f"and {hold}. The peak error is {min(peaks) / peak_deg(clean.arrays):.2f}-"
          f"{max(peaks) / peak_deg(clean.arrays):.2f} times that of the run without faults "
          "(NaN readings are drawn only on samples that were not dropped; "
          "`tests/test_reliability.py` checks the same over more seeds and with "
          "finite-difference accelerations).")
    print()


def stop_time(status):
    found = re.search(r"at t=([0-9.eE+-]+)", status)
    return float(found.group(1)) if found else None


def noise():
    base = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(NOISE)
    rows = [("plain", {})] + [(f"dead zone {d:g} N m", {"estimator.dead_zone": d})
                              for d in DEAD_ZONES]
    lo, hi = BOX
    box = " x ".join(f"[{a:g}, {b:g}]" for a, b in zip(lo, hi, strict=True))
    rows.append((f"projection onto {box}", {"estimator.p_min": lo, "estimator.p_max": hi}))
    print(f"**Measurement noise.** paper-5.2-unsupervised for "
          f"{NOISE['simulation.duration']:g} s with `faults.noise_qd = "
          f"{NOISE['faults.noise_qd']:g}` rad/s, `faults.noise_q = "
          f"{NOISE['faults.noise_q']:g}` rad, `estimator.acceleration = \"difference\"`, "
          f"seed {NOISE['faults.seed']} (unknowns {', '.join(base.robot.unknown)}):")
    print()
    print("| estimator | outcome | final (or last) param. error |")
    print("|---|---|---|")
    out = {}
    for label, changes in rows:
        r = adaptarm.simulate(base.with_changes(changes))
        last = r.arrays["p_hat"][-1]
        err = _parameter_metrics(last, r.p_true, base.robot.unknown)["final_param_error"]
        stop = stop_time(r.status)
        if r.status == "ok":
            inside = bool(np.all(r.arrays["p_hat"] >= lo) and np.all(r.arrays["p_hat"] <= hi)) \
                if changes.get("estimator.p_min") else None
            outcome = "completes" + ("; every estimate inside its box" if inside else
                                     "; an estimate left its box" if inside is False else "")
        else:
            why = r.status.split(": ", 1)[1].split(" at t=")[0]
            outcome = f"stops at t = {stop:.2f} s: \"{why}\""
        izz = base.robot.unknown.index("Izz") if "Izz" in base.robot.unknown else None
        if izz is not None and r.status != "ok":
            outcome += f" (Izz_hat {r.arrays['p_hat'][:, izz].min():.2g} at its least)"
        print(f"| {label} | {outcome} | {err:.2f} |")
        out[label] = (r.status, stop, err)
    print()
    plain, zones = out["plain"], [out[f"dead zone {d:g} N m"] for d in DEAD_ZONES]
    proj = out[rows[-1][0]]
    earlier = all(z[1] is not None and plain[1] is not None and z[1] < plain[1] for z in zones)
    worse = "worse" if earlier else "no better" if all(z[1] is not None for z in zones) \
        else "better"
    remedy = "completes" if proj[0] == "ok" else "stops too"
    print(f"The plain estimator {'stops' if plain[1] is not None else 'completes'}; with "
          f"a dead zone the run is {worse} ("
          + ", ".join(f"{d:g} N m: " + (f"stops at {z[1]:.2f} s" if z[1] is not None
                                        else "completes") for d, z in zip(DEAD_ZONES, zones,
                                                                          strict=True))
          + f"); projection {remedy}." + (
              " The noise enters the *regressor* (through the differenced acceleration), so "
              "the noise-driven updates come with a large E_tau and pass a dead zone, while "
              "the small, informative updates near convergence are the ones it suppresses; "
              "a dead zone is the classic remedy for additive torque noise, which this run "
              "does not model." if earlier else ""))
    print()


def limits():
    base = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"controller.tau_max": TAU_MAX, "simulation.record_covariance": True,
         "simulation.duration": 0.5})
    r = adaptarm.simulate(base)
    a = r.arrays
    lim = np.array(TAU_MAX)
    within = bool(np.all(np.abs(a["tau"]) <= lim + 1e-12))
    at_limit = np.mean(np.abs(a["tau"]) >= lim - 1e-12, axis=0)
    err = r.p_true - a["p_hat"]
    v = np.array([e @ np.linalg.solve(fk, e) for e, fk in zip(err, a["f"], strict=True)])
    ratio = v[2:] / v[1:-1]  # V_(k+1) / V_k from the second sample on
    holds = "holds" if np.all(ratio <= 1.0 + 1e-9) else "does not hold"
    print(f"**Actuator limits** (`controller.tau_max = {TAU_MAX}` N m, "
          f"paper-5.2-unsupervised for {base.simulation.duration:g} s): the applied torque "
          f"{'never exceeds' if within else 'exceeds'} the limit; it sits at the limit on "
          + ", ".join(f"{100 * f:.1f} %" for f in at_limit)
          + " of the samples (joints 1, 2, 3). Because the estimator is told the torque "
          f"actually applied, Theorem 1's V_(k+1) <= V_k {holds} at every sample with the "
          f"limit active (V_(k+1) / V_k at most {ratio.max():.6f}).")
    print()
    bound = 0.5
    stopped = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {"simulation.max_abs_qd": bound}))
    print(f"**Divergence**: a run whose state leaves `simulation.max_abs_q`/`max_abs_qd`, "
          "whose estimate turns non-finite or exceeds `max_abs_p`, or whose estimated "
          "M_hat(q) stops being positive definite ends with a status that says why and "
          f"when; paper-5.2 with `simulation.max_abs_qd = {bound:g}` ends with "
          f"`{stopped.status}` after {len(stopped.arrays['t'])} samples. Its record up to "
          "that sample is kept and saved, and `adaptarm run` exits with status 3.")


def main():
    faults()
    noise()
    limits()


if __name__ == "__main__":
    main()
