"""Does adaptive sampling help? The paper's claims of section 5.2 measured (issue 4).

``python examples/sampling_effect.py`` prints Markdown tables for docs/results.md:
Fig. 10's conditions (c_k supervised, N1 = 3, N2 = 0), constant T_0 against each law,
with the driving error of joint 3 read in rad (as adaptarm computes) and in deg (as the
paper's trajectories (19) are written). A law that samples faster on average is also
compared with a *constant* period equal to its mean period: that separates "adaptive"
from "simply faster".
"""

import numpy as np

import adaptarm
from adaptarm.experiments.laws import compare_laws

FIG10 = {"supervisor.n1": 3, "supervisor.n2": 0}


def table(unit):
    cfg = adaptarm.load_scenario("paper-5.2").with_changes({**FIG10,
                                                           "sampling.error_unit": unit})
    rows = compare_laws(cfg)
    const = rows[0]
    print(f"Driving error of joint 3 in **{unit}**:\n")
    print("| law | samples | mean T [ms] | ISE j3 / constant | max abs e j3 / constant "
          "| at T_min | at T_max | ISE j3 / same-mean constant "
          "| max abs e j3 / same-mean constant |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        same = cfg.with_changes({"sampling.law": "constant", "sampling.t0": r["mean_period"]})
        m = adaptarm.simulate(same).metrics
        print(f"| {r['law']} | {r['samples']} | {r['mean_period'] * 1e3:.4f} "
              f"| {r['ise_j3'] / const['ise_j3']:.3f} "
              f"| {r['max_abs_error_j3'] / const['max_abs_error_j3']:.3f} "
              f"| {r['frac_t_min']:.1%} | {r['frac_t_max']:.1%} "
              f"| {r['ise_j3'] / m['ise_j3']:.3f} "
              f"| {r['max_abs_error_j3'] / m['max_abs_error_j3']:.3f} |")
    print()


table("rad")
table("deg")
m0 = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
    {**FIG10, "sampling.law": "constant"})).metrics
print(f"Constant T_0 = 0.6 ms, Fig. 10 conditions: ISE j3 = {m0['ise_j3']:.4e} rad^2 s, "
      f"max abs e j3 = {np.rad2deg(m0['max_abs_error_j3']):.4f} deg.")
print()
print("Sensitivity to the sample grid alone (constant periods a hair apart):\n")
print("| constant T [ms] | ISE j3 / at 0.6 ms | max abs e j3 / at 0.6 ms |")
print("|---|---|---|")
for t0 in (0.6e-3, 0.6001e-3, 0.601e-3, 0.605e-3):
    m = adaptarm.simulate(adaptarm.load_scenario("paper-5.2").with_changes(
        {**FIG10, "sampling.law": "constant", "sampling.t0": t0})).metrics
    print(f"| {t0 * 1e3:.4f} | {m['ise_j3'] / m0['ise_j3']:.3f} "
          f"| {m['max_abs_error_j3'] / m0['max_abs_error_j3']:.4f} |")
