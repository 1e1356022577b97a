"""The payload pick-up on the URDF arms (UR5, Panda): supervised vs unsupervised.

Usage: ``python examples/payload_urdf.py``. Runs ur5-payload and panda-payload
(lambda_k supervised), the same with c_k supervised (lambda = 1), unsupervised
(c = c0, lambda = 1), and computed torque that ignores the payload, and prints the
Markdown table of docs/results.md; then, on the UR5, the same pick-up with the payload's
centre of mass unknown too (4 and 10 unknowns instead of ``tool_mass``); last, the
UR5 pick-up with other payload masses (lambda_k vs c_k supervised).
"""

import numpy as np

import adaptarm
from adaptarm.robots.urdf import BODY, point_mass, shipped_arm

VARIANTS = (
    ("lambda_k supervised (the scenario)", {}),
    ("c_k supervised, lambda = 1", {"supervisor.parameter": "c", "estimator.lam": 1.0}),
    ("unsupervised, c_0 = 5e6, lambda = 1", {"supervisor.parameter": "none",
                                             "estimator.lam": 1.0}),
    ("computed torque, payload ignored", {"supervisor.parameter": "none",
                                          "controller.kind": "computed-torque"}),
)
TIMES = (0.6, 1.0, 1.5, 2.5)


def main():
    print("| arm | estimator | tool_mass_hat at " + " / ".join(f"{t:g}" for t in TIMES)
          + " s [kg] | max abs e after the pick-up [deg] | ISE [rad^2 s] |")
    print("|---|---|---|---|---|")
    for scenario in ("ur5-payload", "panda-payload"):
        base = adaptarm.load_scenario(scenario)
        pick = base.robot.events[0].time
        for label, changes in VARIANTS:
            res = adaptarm.simulate(base.with_changes(changes))
            a = res.arrays
            idx = [min(int(np.searchsorted(a["t"], t)), len(a["t"]) - 1) for t in TIMES]
            after = a["t"] >= pick
            peak = np.rad2deg(np.max(np.abs(a["q_ref"][after] - a["q"][after])))
            est = " / ".join(f"{a['p_hat'][i][0]:.3f}" for i in idx)
            print(f"| {base.robot.model} | {label} | {est} | {peak:.3f} | "
                  f"{res.metrics['ise']:.3g} |")

    print()
    print("| unknowns (UR5) | estimator | status | payload mass at 2.5 s [kg] | "
          "max abs e after the pick-up [deg] |")
    print("|---|---|---|---|---|")
    base = adaptarm.load_scenario("ur5-payload")
    tool = shipped_arm("ur5").parameters[-1].column  # tool_mass: a point at tool0
    body = point_mass(1.5, [0.0, 0.0823, 0.0])
    assert np.allclose(np.array(tool)[50:60] * 1.5, list(body.values()))
    for unknown in ([f"payload_{f}" for f in BODY[:4]], [f"payload_{f}" for f in BODY]):
        for label, changes in VARIANTS[:3]:
            cfg = base.with_changes({**changes, "robot.unknown": unknown,
                                     "estimator.p0": [0.0] * len(unknown),
                                     "robot.events": [{"time": 0.4, "true_values": body}]})
            res = adaptarm.simulate(cfg)
            a = res.arrays
            after = a["t"] >= 0.4
            peak = np.rad2deg(np.max(np.abs(a["q_ref"][after] - a["q"][after])))
            print(f"| {len(unknown)}: {', '.join(unknown[:4])}{', ...' if len(unknown) > 4 else ''}"
                  f" | {label} | {res.status} | {res.final_p_hat[0]:.3f} | {peak:.3f} |")

    print()
    print("| payload [kg] | lambda_k supervised: estimate at 2.5 s [kg] | "
          "c_k supervised: estimate at 2.5 s [kg] |")
    print("|---|---|---|")
    for mass in (0.5, 1.0, 1.5, 2.0, 3.0):
        est = []
        for changes in (VARIANTS[0][1], VARIANTS[1][1]):
            cfg = base.with_changes({**changes, "robot.events.0.true_values.tool_mass": mass})
            est.append(adaptarm.simulate(cfg, lean=True).final_p_hat[0])
        print(f"| {mass:g} | {est[0]:.3f} | {est[1]:.3f} |")


if __name__ == "__main__":
    main()
