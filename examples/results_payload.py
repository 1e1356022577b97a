"""The payload pick-up on the paper arm: the numbers of docs/results.md's section.

Usage: ``python examples/results_payload.py``. Runs paper-5.2-payload (lambda_k
supervised), the same with c_k supervised (lambda = 1) and unsupervised (lambda = 1),
then c_k supervised with the arm's own parameters unknown too, and prints Markdown
(a table and the findings, every number computed here). About 3 s.
"""

import numpy as np

import adaptarm

VARIANTS = (
    ("lambda_k supervised (the scenario)", {}),
    ("c_k supervised, lambda = 1", {"supervisor.parameter": "c", "estimator.lam": 1.0}),
    ("unsupervised, c_0 = {c0:g}, lambda = 1", {"supervisor.parameter": "none",
                                                 "estimator.lam": 1.0}),
)
TIMES = (0.3, 0.5, 1.0, 1.5)
REACHED = 1e-3  # an estimate within this fraction of the mass has reached it
HELPS = 0.05  # supervising c_k "helps" when it takes this fraction off the peak error


def at(a, t):
    return min(int(np.searchsorted(a["t"], t)), len(a["t"]) - 1)


def main():
    base = adaptarm.load_scenario("paper-5.2-payload")
    pick = base.robot.events[0].time
    mass = base.robot.events[0].true_values["m_payload"]
    dur = base.simulation.duration
    times = [t for t in TIMES if t <= dur]
    print(f"Pick-up of {mass:g} kg at t = {pick:g} s, {dur:g} s runs:")
    print()
    print("| estimator | m_payload_hat at " + " / ".join(f"{t:g}" for t in times)
          + " s [kg] | final param. error | max abs e after the pick-up [deg] | ISE |")
    print("|---|---|---|---|---|")
    rows = []
    for label, changes in VARIANTS:
        res = adaptarm.simulate(base.with_changes(changes))
        a = res.arrays
        est = [float(a["p_hat"][at(a, t)][0]) for t in times]
        after = a["t"] >= pick
        peak = float(np.rad2deg(np.abs(a["q_ref"][after] - a["q"][after]).max()))
        m = res.metrics
        rows.append((est, m["final_param_error"], peak, m["ise"]))
        print(f"| {label.format(c0=base.estimator.c0).replace('e+0', 'e')} | "
              + " / ".join(f"{e:.4f}" for e in est)
              + f" | {m['final_param_error']:.2e} | {peak:.4f} | {m['ise']:.3e} |")
    print()
    (lam, lam_err, lam_peak, _), (c_est, c_err, c_peak, _), (u_est, _, u_peak, _) = rows
    close = [t for t, e in zip(times, lam, strict=True) if abs(e - mass) <= REACHED * mass]
    reach = (f"reaches {mass:g} kg (within {REACHED:.1%}) by t = {close[0]:g} s" if close else
             f"is {lam[-1]:.4f} kg at {times[-1]:g} s, not yet {mass:g} kg")
    gain = (u_peak - c_peak) / u_peak  # what supervising c_k takes off the peak
    helps = (f"supervising c_k helps there ({gain:.1%} off the peak)" if gain > HELPS else
             f"supervising c_k hardly changes that ({gain:+.1%} of the peak), because the "
             "bottleneck is F, not c_k")
    print(f"With the forgetting factor supervised (Remark 4) the estimate {reach} (final "
          f"relative error {lam_err:.1e}); the tracking error after the pick-up peaks at "
          f"{lam_peak:.2f} deg. With lambda = 1 the gain F has shrunk during the first "
          f"{pick:g} s, so the estimate creeps towards the new payload ({c_est[-1]:.3f} kg "
          f"at {times[-1]:g} s with c_k supervised, {u_est[-1]:.3f} kg unsupervised) and the "
          f"tracking error reaches {c_peak:.2f} deg ({u_peak:.2f} unsupervised): {helps}.")
    print()

    paper = adaptarm.load_scenario("paper-5.2")
    unknown = list(paper.robot.unknown) + ["m_payload"]
    cfg = base.with_changes({**VARIANTS[1][1], "robot.unknown": unknown,
                             "estimator.p0": list(paper.estimator.p0) + [0.0]})
    res = adaptarm.simulate(cfg)
    p = dict(zip(unknown, res.final_p_hat, strict=True))
    truth = dict(zip(unknown, res.p_true, strict=True))
    print(f"When the arm's own parameters are unknown too (P = [{', '.join(unknown)}], "
          f"p0 of paper-5.2 and 0 for the payload, c_k supervised, lambda = 1): after "
          f"{dur:g} s m23_hat = {p['m23']:.2f} kg against {truth['m23']:g} and the payload "
          f"{p['m_payload']:.2f} kg against {mass:g} (status {res.status}). "
          + ("m23 absorbs part of the payload: a mass at the end of link 2 and one at the "
             "end of link 3 load joints 1 and 2 alike on this short reference, and the "
             "reference does not separate them." if p["m23"] > truth["m23"]
             and p["m_payload"] < mass else ""))


if __name__ == "__main__":
    main()
