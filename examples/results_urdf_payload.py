"""The payload pick-up on the UR5 and the Panda: docs/results.md's tables and findings.

Usage: ``python examples/results_urdf_payload.py``. Runs ur5-payload and panda-payload
with the variants of ``examples/payload_urdf.py`` (lambda_k supervised, c_k supervised,
unsupervised, computed torque ignoring the payload), the UR5 pick-up with other payload
masses, and with the payload's centre of mass unknown too, and prints Markdown in which
every number and verdict is computed here. About 10 s.
"""

import numpy as np

import adaptarm
from adaptarm.robots.urdf import BODY, point_mass, shipped_arm

#: The runs of examples/payload_urdf.py: (label, short name, changes to the scenario).
VARIANTS = (
    ("lambda_k supervised (the scenario)", "lambda_k supervised", {}),
    ("c_k supervised, lambda = 1", "c_k supervised", {"supervisor.parameter": "c",
                                                      "estimator.lam": 1.0}),
    ("unsupervised, c_0 = {c0}, lambda = 1", "unsupervised",
     {"supervisor.parameter": "none", "estimator.lam": 1.0}),
    ("computed torque, payload ignored", "computed torque ignoring the payload",
     {"supervisor.parameter": "none", "controller.kind": "computed-torque"}),
)
TIMES = (0.6, 1.0, 1.5, 2.5)
MASSES = (0.5, 1.0, 1.5, 2.0, 3.0)
EXACT = 1e-3  # an estimate within this fraction of the payload is "exact"
LIKE = 0.05  # peaks within this fraction of each other are "about" the same


def at(a, t):
    return min(int(np.searchsorted(a["t"], t)), len(a["t"]) - 1)


def peak_after(a, pick):
    after = a["t"] >= pick
    return float(np.rad2deg(np.abs(a["q_ref"][after] - a["q"][after]).max())) \
        if after.any() else float("nan")


def supervisor_words(res, cfg):
    """What the supervisor did around the pick-up, in words: c_k and the trace guard."""
    a, pick, sup = res.arrays, cfg.robot.events[0].time, cfg.supervisor
    before = float(a["c"][at(a, pick) - 1])
    guard = np.nonzero(a["trace_guard"])[0]
    low = np.nonzero((a["t"] >= pick) & (a["c"] <= sup.c_min))[0]
    if before <= sup.c_min:
        c = f"c_k is at c_min, {sup.c_min:g}, before the pick-up"
    else:
        c = (f"c_k sits at {before:.3g} before the pick-up (c_max {sup.c_max:.3g}) and "
             + (f"comes down to c_min, {sup.c_min:g}, at {a['t'][low[0]]:.3g} s" if low.size
                else "does not come down to c_min after it"))
    g = (f"the trace guard acts from {a['t'][guard[0]]:.4g} s" if guard.size
         else "the trace guard never acts")
    return f"{c}; {g}", (float(a["t"][guard[0]]) if guard.size else None,
                         float(a["t"][low[0]]) if low.size else None)


def label_of(variant, cfg):
    return variant[0].format(c0=f"{cfg.estimator.c0:g}".replace("e+0", "e"))


def first_table():
    """The four variants on both arms: {(arm, short name): (estimates, peak, ise, res, cfg)}."""
    table = {}
    print("| arm | estimator | tool_mass_hat at " + " / ".join(f"{t:g}" for t in TIMES)
          + " s [kg] | max abs e after the pick-up [deg] | ISE [rad^2 s] |")
    print("|---|---|---|---|---|")
    for scenario in ("ur5-payload", "panda-payload"):
        base = adaptarm.load_scenario(scenario)
        pick = base.robot.events[0].time
        for variant in VARIANTS:
            res = adaptarm.simulate(base.with_changes(variant[2]))
            a = res.arrays
            est = [float(a["p_hat"][at(a, t)][0]) for t in TIMES]
            row = (est, peak_after(a, pick), res.metrics["ise"], res, base)
            table[base.robot.model, variant[1]] = row
            print(f"| {base.robot.model} | {label_of(variant, base)} | "
                  + " / ".join(f"{e:.3f}" for e in est) + f" | {row[1]:.3f} | {row[2]:.3g} |")
    print()
    return table


def first_findings(table, mass):
    names = [v[1] for v in VARIANTS]
    lam_n, c_n, un_n, ct_n = names
    for arm in ("ur5", "panda"):
        lam, ck, un, ct = (table[arm, v] for v in names)
        best = min(names, key=lambda v: table[arm, v][1])
        exact = [t for t, e in zip(TIMES, lam[0], strict=True) if abs(e - mass) <= EXACT * mass]
        ident = (f"identifies the payload by {exact[0]:g} s" if exact else
                 f"reaches {lam[0][-1]:.3f} kg of {mass:g} by {TIMES[-1]:g} s")
        like = ("about that of ignoring the payload" if abs(lam[1] - ct[1]) <= LIKE * ct[1]
                else "below that of ignoring it" if lam[1] < ct[1] else
                "above that of ignoring it")
        words, _ = supervisor_words(lam[3], lam[4])
        print(f"- **{arm}**: the {lam_n} estimator {ident} ({words}); its peak error after "
              f"the pick-up, {lam[1]:.2f} deg, is {like} ({ct[1]:.2f}). The best peak of "
              f"the four is {best}'s ({table[arm, best][1]:.2f} deg). With lambda = 1 the "
              f"estimate creeps, as on the paper arm: {ck[0][-1]:.3f} kg at {TIMES[-1]:g} s "
              f"with c_k supervised (peak {ck[1]:.2f} deg), {un[0][-1]:.3f} kg unsupervised "
              f"(peak {un[1]:.2f} deg).")
    print()
    c_wins = all(table[a, c_n][1] < table[a, un_n][1] for a in ("ur5", "panda"))
    lam_fast = all(any(abs(e - mass) <= EXACT * mass for e in table[a, lam_n][0])
                   for a in ("ur5", "panda"))
    print(f"So the paper's supervisor values carry over to these arms "
          f"{'well' if c_wins and lam_fast else 'only partly'}: the supervised c_k "
          f"{'beats' if c_wins else 'does not always beat'} the unsupervised estimator's "
          f"peak on both arms, and the supervised lambda_k "
          f"{'identifies the payload on both' if lam_fast else 'needs its own tuning per arm'}.")
    print()


def mass_sweep(base):
    c_changes = VARIANTS[1][2]
    dur = base.simulation.duration
    print(f"The UR5 pick-up with other payloads (`examples/sweep_ur5_payload.toml` sweeps "
          f"the mass as a Monte Carlo), estimates at {dur:g} s:")
    print()
    print("| payload [kg] | lambda_k supervised [kg] | its trace guard from [s] | its c_k "
          "before the pick-up / at the end | c_k supervised [kg] |")
    print("|---|---|---|---|---|")
    exact, fractions = [], []
    for m in MASSES:
        cfg = base.with_changes({"robot.events.0.true_values.tool_mass": m})
        lam = adaptarm.simulate(cfg)
        ck = adaptarm.simulate(cfg.with_changes(c_changes), lean=True).final_p_hat[0]
        _, (guard, _) = supervisor_words(lam, cfg)
        c = lam.arrays["c"]
        c_pick = c[at(lam.arrays, cfg.robot.events[0].time) - 1]
        est = lam.final_p_hat[0]
        exact.append(abs(est - m) <= EXACT * m)
        fractions.append(ck / m)
        print(f"| {m:g} | {est:.3f} | " + (f"{guard:.4g}" if guard is not None else "never")
              + f" | {c_pick:.3g} / {c[-1]:.3g} | {ck:.3f} |")
    print()
    hits = [f"{m:g}" for m, e in zip(MASSES, exact, strict=True) if e]
    which = (f"every one of these {len(MASSES)} payloads" if len(hits) == len(MASSES) else
             f"{', '.join(hits)} kg of these {len(MASSES)} payloads" if hits else
             f"none of these {len(MASSES)} payloads")
    reach = (f"{min(fractions):.0%}" if f"{min(fractions):.0%}" == f"{max(fractions):.0%}"
             else f"{min(fractions):.0%}-{max(fractions):.0%}")
    verdict = ("holds for all of them" if len(hits) == len(MASSES) else
               f"holds for {len(hits)} of the {len(MASSES)}, not for all")
    print(f"With lambda_k supervised the estimate at {dur:g} s is exact (within "
          f"{EXACT:.1%}) for {which}; with c_k supervised it reaches {reach} of every "
          f"payload. The scenario's headline (the payload identified exactly) {verdict}.")
    print()


def rigid_body(base, mass):
    pick = base.robot.events[0].time
    arm = shipped_arm("ur5")
    n = arm.n_joints
    tool = np.array(arm.parameters[-1].column)[10 * (n - 1):10 * n]  # tool_mass: a point
    body = dict(zip((f"payload_{f}" for f in BODY), mass * tool, strict=True))
    assert np.allclose(list(body.values()), list(point_mass(mass, tool[1:4] / tool[0]).values()))
    print("When the payload's centre of mass is unknown too (the same UR5 pick-up, the "
          "payload as the `payload_*` parameters of a rigid body on the last link):")
    print()
    print("| unknowns | estimator | status | payload mass at the end [kg] | "
          "max abs e after the pick-up [deg] |")
    print("|---|---|---|---|---|")
    found = []
    for unknown in ([f"payload_{f}" for f in BODY[:4]], [f"payload_{f}" for f in BODY]):
        for variant in VARIANTS[:3]:
            cfg = base.with_changes({**variant[2], "robot.unknown": unknown,
                                     "estimator.p0": [0.0] * len(unknown),
                                     "robot.events": [{"time": pick, "true_values": body}]})
            res = adaptarm.simulate(cfg)
            found.append((len(unknown), variant[1], res, peak_after(res.arrays, pick)))
            print(f"| {len(unknown)}: {', '.join(unknown[:4])}"
                  f"{', ...' if len(unknown) > 4 else ''} | {label_of(variant, cfg)} | "
                  f"{res.status} | {res.arrays['p_hat'][-1][0]:.3f} | "
                  f"{peak_after(res.arrays, pick):.3f} |")
    print()
    point = peak_after(adaptarm.simulate(base).arrays, pick)
    four = [(v, p) for k, v, r, p in found if k == 4 and r.status == "ok"]
    stops = [(v, r) for k, v, r, _ in found if k == len(BODY) and r.status != "ok"]
    goes = [(v, p) for k, v, r, p in found if k == len(BODY) and r.status == "ok"]
    parts = []
    if four:
        parts.append("with the mass and first moments unknown the tracking error after the "
                     "pick-up reaches " + ", ".join(f"{p:.1f} deg ({v})" for v, p in four)
                     + f", against {point:.1f} deg with `tool_mass` alone")
    if stops:
        after = [1e3 * (float(r.status.rsplit("t=", 1)[1].split()[0]) - pick) for _, r in stops]
        parts.append(f"with all {len(BODY)} unknown, {' and '.join(v for v, _ in stops)} "
                     f"stop{'s' if len(stops) == 1 else ''} "
                     + (f"{after[0]:.0f}" if len({f"{a:.0f}" for a in after}) == 1
                        else " and ".join(f"{a:.0f}" for a in after))
                     + " ms after the pick-up "
                     "(the status above)")
    for v, p in goes:
        parts.append(f"{v} with all {len(BODY)} unknown completes but tracks at {p:.1f} deg")
    print("; ".join(parts)[:1].upper() + "; ".join(parts)[1:] + ".")
    print()
    print(f"Naming only the mass and first moments leaves the parallel-axis inertia out, so "
          f"the estimate is not a rigid body; with all {len(BODY)} unknown a single "
          "point-to-point move does not excite the inertia directions. Physically "
          "consistent estimation (an LMI constraint on each body) is not implemented.")


def main():
    table = first_table()
    base = adaptarm.load_scenario("ur5-payload")
    mass = base.robot.events[0].true_values["tool_mass"]
    print(f"Both scenarios pick up {mass:g} kg at t = {base.robot.events[0].time:g} s "
          f"({base.simulation.duration:g} s runs).")
    print()
    first_findings(table, mass)
    mass_sweep(base)
    rigid_body(base, mass)


if __name__ == "__main__":
    main()
