"""The two unsupervised paper scenarios and the effect of each interpretation option.

``python examples/unsupervised_variants.py`` prints Markdown for docs/results.md: the
table (errors in degrees, ISE in rad^2 s), the readings the runs use, and the findings,
each computed from the runs.
"""

import numpy as np
from results_common import bullets, deg, names, num, run, short, span, table

SCENARIOS = ("paper-5.1-unsupervised", "paper-5.2-unsupervised")
VARIANTS = [
    ("default", {}),
    ("acceleration: finite difference", {"estimator.acceleration": "difference"}),
    ("acceleration: filtered difference", {"estimator.acceleration": "filtered"}),
    ("Coulomb: exact sign", {"robot.coulomb": "sign"}),
    ("norm: Frobenius", {"estimator.norm": "frobenius"}),
]
#: A parameter "ends close to its true value" within this relative error.
CLOSE = 0.10
#: The horizon over which velocity reversals are looked for [s].
LONG = 1.5
START = {"profile": "the reference's own acceleration at t = 0",
         "zero": "a reference acceleration replaced by 0 at t = 0"}
TORQUE = {"previous": "the torque (2) at t_k with the estimate P_hat_k, as eq. (12) is indexed",
          "updated": "the torque (2) at t_k with the estimate P_hat_(k+1) computed at t_k"}


def rows(runs):
    out = []
    for name in SCENARIOS:
        for label, _ in VARIANTS:
            res = runs[name][label]
            m, cfg = res.metrics, res.config
            if label == "default":
                label = (f"default ({cfg.estimator.acceleration} acceleration, "
                         f"{cfg.robot.coulomb} Coulomb, {cfg.estimator.norm} norm)")
            elif label.endswith("filtered difference"):
                label += f", {cfg.estimator.acceleration_filter_tau * 1e3:g} ms"
            est = ", ".join(f"{n} = {m['p_hat_final_' + n]:.3f}" for n in res.param_names)
            out.append([name, label, f"{m['ise']:.3e}", f"{m['ise_j2']:.3e}",
                        f"{deg(m['max_abs_error']):.3f}", f"{deg(m['rms_error_after_tf']):.3f}",
                        f"{start_error(res):.3f} -> {m['final_param_error']:.4f}", est])
    return out


def start_error(res):
    p0 = np.array(res.config.estimator.p0)
    return np.linalg.norm(p0 - res.p_true) / np.linalg.norm(res.p_true)


def readings(runs):
    """The sentence naming the readings the runs use, from their configs."""
    cfgs = [r.config for by in runs.values() for r in by.values()]
    start = {c.trajectory.start_acceleration for c in cfgs}
    torque = {c.estimator.torque_estimate for c in cfgs}
    res = runs[SCENARIOS[0]]["default"]
    field = {"start": type(res.config.trajectory).model_fields["start_acceleration"].default,
             "torque": type(res.config.estimator).model_fields["torque_estimate"].default}
    defaults = start == {field["start"]} and torque == {field["torque"]}
    smp, n = res.config.sampling, {r.metrics["n_samples"] for by in runs.values()
                                   for r in by.values()}
    law = f"a constant T_0 = {smp.t0 * 1e3:g} ms" if smp.law == "constant" else smp.law
    return (f"Each run: {res.config.simulation.duration:g} s at {law} "
            f"({names([str(k) for k in sorted(n)])} samples), plant integrator "
            f"`{res.config.simulation.integrator}`. These runs use "
            f"{names([START[s] for s in sorted(start)])} and "
            f"{names([TORQUE[t] for t in sorted(torque)])} (docs/readings.md; options "
            f"`trajectory.start_acceleration` and `estimator.torque_estimate`, "
            f"{'their defaults' if defaults else 'not both at their defaults'}).")


def parameters(runs):
    """Findings on the final estimates."""
    base = {s: runs[s]["default"] for s in SCENARIOS}
    res0 = base[SCENARIOS[0]]
    rel = {s: {n: abs(r.metrics["p_hat_final_" + n] - p) / abs(p)
               for n, p in zip(r.param_names, r.p_true, strict=True)} for s, r in base.items()}
    close = [n for n in res0.param_names if all(rel[s][n] <= CLOSE for s in SCENARIOS)]
    far = [n for n in res0.param_names if n not in close]
    truth = ", ".join(f"{p:g}" for p in res0.p_true)
    moves = " and ".join(f"from {start_error(r):.2f} to {r.metrics['final_param_error']:.3g} "
                         f"({short(s)})" for s, r in base.items())
    each = "; ".join(f"{n} " + " / ".join(f"{rel[s][n]:.1%}" for s in SCENARIOS)
                     for n in res0.param_names)
    out = [f"The relative parameter error falls {moves} within "
           f"{res0.config.simulation.duration:g} s (P_true = [{truth}]). Final error of each "
           f"estimate ({' / '.join(short(s) for s in SCENARIOS)}): {each}; within "
           f"{CLOSE:.0%} of the true value in both scenarios: {names(close)}."]
    for n in far:
        ends = " and ".join(f"{base[s].metrics['p_hat_final_' + n]:.2f} ({short(s)})"
                            for s in SCENARIOS)
        true = res0.p_true[res0.param_names.index(n)]
        text = (f"**{n} does not end within {CLOSE:.0%}** in "
                f"{res0.config.simulation.duration:g} s: it ends at {ends} against {true:g}.")
        if n.startswith("v") and n[1:].isdigit():
            j = int(n[1:]) - 1
            moved = span([deg(np.ptp(base[s].arrays["q_ref"][:, j])) for s in SCENARIOS],
                         ".3g", " deg")
            text += (f" Joint {j + 1}'s reference moves by {moved} only, so the viscous "
                     f"term {n} qd{j + 1} is weakly excited and the estimator (13) does not "
                     "separate it from the other columns on this reference; not tuned away.")
        out.append(text)
    return out


def slow_mode(runs):
    """The closed loop's slow mode and the hold-phase error."""
    cfg = runs[SCENARIOS[0]]["default"].config
    kp, kv = (np.atleast_1d(cfg.controller.kp), np.atleast_1d(cfg.controller.kv))
    poles = [np.roots([1.0, v, p]).real.max() for p, v in zip(kp, kv, strict=True)]
    rms = " and ".join(f"{deg(runs[s]['default'].metrics['rms_error_after_tf']):.2f} deg "
                       f"in {short(s)}" for s in SCENARIOS)
    decay = []
    for s in SCENARIOS:
        a = runs[s]["default"].arrays
        err = np.linalg.norm(a["q_ref"] - a["q"], axis=1)
        at_tf = err[np.searchsorted(a["t"], cfg.trajectory.t_f)]
        decay.append(f"{err[-1] / at_tf:.2f} ({short(s)})")
    return [f"With Kp = {span(kp, 'g')} and Kv = {span(kv, 'g')} the error dynamics "
            f"s^2 + Kv s + Kp have a slowest pole at {span(poles, '.3g')} 1/s (time constant "
            f"{span([-1 / p for p in poles], '.3g')} s), so an error left by the early wrong "
            f"estimates decays slowly. The hold-phase RMS error ({rms}) is that residue: the "
            f"error norm at the end of the run is {' and '.join(decay)} of its value at "
            f"t_f = {cfg.trajectory.t_f:g} s."]


def acceleration(runs):
    cfg = runs[SCENARIOS[0]]["default"].config
    diff = max(abs(ise_ratio(runs, s, "acceleration: finite difference") - 1)
               for s in SCENARIOS)
    filt = " and ".join(f"{ise_ratio(runs, s, 'acceleration: filtered difference'):.3g} "
                        f"({short(s)})" for s in SCENARIOS)
    tau = cfg.estimator.acceleration_filter_tau
    return [f"Acceleration source (option `estimator.acceleration`): the default is "
            f"`{cfg.estimator.acceleration}`; under `ideal` (the plant's true acceleration "
            "just before t_k) the regressor identity is exact and Theorem 1's invariants "
            "hold to rounding at every sample (tests/test_simulate.py). A finite difference "
            f"of measured velocities changes ISE by {diff:.2%} at most in both scenarios. A "
            f"first-order filter of {tau * 1e3:g} ms (about {tau / cfg.sampling.t0:.2g} "
            f"samples) multiplies ISE by {filt}."]


def ise_ratio(runs, scenario, label):
    return runs[scenario][label].metrics["ise"] / runs[scenario]["default"].metrics["ise"]


def reversals(res):
    """Times at which some joint's velocity changes sign."""
    s = np.sign(res.arrays["qd"])
    flip = ((s[1:] != s[:-1]) & (s[1:] != 0) & (s[:-1] != 0)).any(axis=1)
    return res.arrays["t"][1:][flip]


def coulomb(runs):
    cfg = runs[SCENARIOS[0]]["default"].config
    ise = span([ise_ratio(runs, s, "Coulomb: exact sign") for s in SCENARIOS], ".3f")
    parts = []
    for s in SCENARIOS:
        long = {m: run(s, {"robot.coulomb": m, "simulation.duration": LONG})
                for m in ("tanh", "sign")}
        flips = {m: reversals(r) for m, r in long.items()}
        last = max(f.max() for f in flips.values() if f.size)
        steps, joint = {}, long["tanh"].arrays["tau"].shape[1]
        for m, r in long.items():
            after = r.arrays["t"] >= last
            steps[m] = np.abs(np.diff(r.arrays["tau"][after, -1])).max()
        after_tf = {m: int(np.sum(f > cfg.trajectory.t_f)) for m, f in flips.items()}
        parts.append(f"in {short(s)} no joint velocity changes sign after t = {last:.3g} s "
                     f"(reversals after t_f: {after_tf['tanh']} with tanh, "
                     f"{after_tf['sign']} with sign); from then on the held torque of "
                     f"joint {joint} steps by up to {num(steps['sign'], '.1e')} N m between "
                     f"samples with the exact sign, {num(steps['tanh'], '.1e')} N m with tanh")
    return [f"Coulomb friction (option `robot.coulomb`): the exact sign gives {ise} times "
            f"the ISE of the smooth `tanh(qd / {cfg.robot.coulomb_eps:g} rad/s)` default. "
            f"Over {LONG:g} s, " + "; ".join(parts) + ". Not implemented: a stick-slip "
            "(Karnopp) model. With the exact sign, a joint held at rest by less than its "
            "Coulomb torque would see its velocity flip sign at every integrator step; the "
            "paper's scenarios do not exercise that case."]


def norm(runs):
    diff = max(abs(ise_ratio(runs, s, "norm: Frobenius") - 1) for s in SCENARIOS)
    c0 = runs[SCENARIOS[0]]["default"].config.estimator.c0
    below = " and ".join(f"{np.mean(r.arrays['wfw_norm'] < r.config.estimator.c0):.1%} "
                         f"({short(s)})" for s, r in ((s, runs[s]["default"]) for s in SCENARIOS))
    return [f"Norm in ||W F W^T|| (option `estimator.norm`): Frobenius and spectral differ "
            f"by {diff:.2%} at most in ISE; the spectral norm is below c_0 = {num(c0)} at "
            f"{below} of samples, so c_0 dominates the normalization."]


def main():
    runs = {s: {label: run(s, ch) for label, ch in VARIANTS} for s in SCENARIOS}
    print(table(["scenario", "variant", "ISE", "ISE joint 2", "max abs e [deg]",
                 "RMS e after t_f [deg]", "param. error start -> end", "final estimates"],
                rows(runs)))
    print()
    print(readings(runs))
    print()
    print("**What this shows.**")
    print()
    print(bullets(parameters(runs) + slow_mode(runs) + acceleration(runs) + coulomb(runs)
                  + norm(runs)))


if __name__ == "__main__":
    main()
