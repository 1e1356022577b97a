"""The two unsupervised paper scenarios and the effect of each interpretation option.

Prints the Markdown table of docs/results.md: ``python examples/unsupervised_variants.py``.
Errors in degrees; ISE in rad^2 s.
"""

import numpy as np

import adaptarm

VARIANTS = [
    ("default (ideal acceleration, tanh Coulomb, spectral norm)", {}),
    ("acceleration: finite difference", {"estimator.acceleration": "difference"}),
    ("acceleration: filtered difference, 2 ms", {"estimator.acceleration": "filtered"}),
    ("Coulomb: exact sign", {"robot.coulomb": "sign"}),
    ("norm: Frobenius", {"estimator.norm": "frobenius"}),
]

print("| scenario | variant | ISE | ISE joint 2 | max abs e [deg] | RMS e after t_f [deg] "
      "| param. error start -> end | final estimates |")
print("|---|---|---|---|---|---|---|---|")
for name in ("paper-5.1-unsupervised", "paper-5.2-unsupervised"):
    base = adaptarm.load_scenario(name)
    p0 = np.array(base.estimator.p0)
    for label, changes in VARIANTS:
        res = adaptarm.simulate(base.with_changes(changes))
        m = res.metrics
        e0 = np.linalg.norm(p0 - res.p_true) / np.linalg.norm(res.p_true)
        est = ", ".join(f"{n} = {m['p_hat_final_' + n]:.3f}" for n in res.param_names)
        print(f"| {name} | {label} | {m['ise']:.3e} | {m['ise_j2']:.3e} "
              f"| {np.rad2deg(m['max_abs_error']):.3f} "
              f"| {np.rad2deg(m['rms_error_after_tf']):.3f} "
              f"| {e0:.3f} -> {m['final_param_error']:.4f} | {est} |")
