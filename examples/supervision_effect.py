"""Does the supervisor help? The paper's claim measured (docs/results.md, issue 3).

``python examples/supervision_effect.py`` prints Markdown tables: supervised vs
unsupervised ratios, the reading options (literal vs direction-memory, paper vs
quadratic prediction), the lambda- and gamma-supervised variants, and unsupervised
runs at other constant c_0 to see where the gain comes from. Ratios < 1 favour the
first run named.
"""

import numpy as np

import adaptarm


def run(name, changes=None):
    return adaptarm.simulate(adaptarm.load_scenario(name).with_changes(changes or {})).metrics


def row(label, a, b):
    return (f"| {label} | {a['ise'] / b['ise']:.3g} | {a['ise_j2'] / b['ise_j2']:.3g} "
            f"| {a['max_abs_error'] / b['max_abs_error']:.3g} "
            f"| {a['max_abs_error_j2'] / b['max_abs_error_j2']:.3g} |")


print("| supervised vs unsupervised | ISE ratio | ISE ratio joint 2 | max abs e ratio "
      "| max abs e ratio joint 2 |")
print("|---|---|---|---|---|")
u51, u52 = run("paper-5.1-unsupervised"), run("paper-5.2-unsupervised")
pairs = [
    ("paper-5.1 (N1 = 3, N2 = 1) / paper-5.1-unsupervised", run("paper-5.1"), u51),
    ("paper-5.1-captions (N1 = 5, N2 = 2) / paper-5.1-unsupervised",
     run("paper-5.1-captions"), u51),
    ("paper-5.1, literal rule / paper-5.1-unsupervised",
     run("paper-5.1", {"supervisor.rule": "literal"}), u51),
    ("paper-5.1, quadratic prediction / paper-5.1-unsupervised",
     run("paper-5.1", {"supervisor.prediction": "quadratic"}), u51),
    ("paper-5.1, finite-difference acceleration / same unsupervised",
     run("paper-5.1", {"estimator.acceleration": "difference"}),
     run("paper-5.1-unsupervised", {"estimator.acceleration": "difference"})),
    ("paper-5.2-fixed-period / paper-5.2-unsupervised", run("paper-5.2-fixed-period"), u52),
    ("paper-5.2-lambda / paper-5.2-unsupervised", run("paper-5.2-lambda"), u52),
    ("paper-5.2, gamma supervised (c = c_0) / paper-5.2-unsupervised",
     run("paper-5.2-fixed-period", {"supervisor.parameter": "gamma"}), u52),
]
for label, a, b in pairs:
    print(row(label, a, b))

print()
print("| run | ISE | ISE joint 2 | max abs e [deg] | final param. error |")
print("|---|---|---|---|---|")
s51 = run("paper-5.1")
print(f"| paper-5.1 (supervised, c_0 = 5e6 at k = 0) | {s51['ise']:.3e} | {s51['ise_j2']:.3e} "
      f"| {np.rad2deg(s51['max_abs_error']):.4f} | {s51['final_param_error']:.2e} |")
for c0 in (5.0, 1e2, 1e4, 1e5, 1e6, 5e6):
    m = run("paper-5.1-unsupervised", {"estimator.c0": c0})
    print(f"| paper-5.1-unsupervised, constant c_0 = {c0:g} | {m['ise']:.3e} | {m['ise_j2']:.3e} "
          f"| {np.rad2deg(m['max_abs_error']):.4f} | {m['final_param_error']:.2e} |")
