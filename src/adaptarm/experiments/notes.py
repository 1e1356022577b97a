"""What each figure shows, in numbers computed from the runs (the report's captions).

:func:`figure_notes` returns, per figure, what the paper says about it (quoted or
paraphrased, fixed text about the paper) and what our runs show (every number and
comparison computed here from ``results`` and the facts of
:func:`adaptarm.experiments.verdicts.summarize`).
"""

from __future__ import annotations

import numpy as np

from adaptarm.experiments.plotting import same


def _g(x) -> str:
    return f"{x:.3g}"


def _ratio(s, a, b, key):
    return s[a][key] / s[b][key]


def identical(res, a, b, key="q") -> str:
    """``"identical"`` or how far apart runs ``a`` and ``b`` are in ``key``."""
    x, y = res[a].arrays[key], res[b].arrays[key]
    if same(x, y):
        return "identical"
    if x.shape != y.shape:
        return "different (different sample counts)"
    return f"different (by up to {np.nanmax(np.abs(x - y)):.3g})"


def _fig05(res, s):
    sup, uns = "5.1-supervised-text", "5.1-unsupervised"
    return ("The supervised design yields a much better transient response which is "
            "practically close to the reference signal.",
            f"Joint 2, supervised / unsupervised: peak error "
            f"{_g(_ratio(s, sup, uns, 'max_abs_error_j2'))}, ISE "
            f"{_g(_ratio(s, sup, uns, 'ise_j2'))}. The text's and the captions' horizons "
            f"give {identical(res, sup, '5.1-supervised-captions')} trajectories.")


def _torque(joint):
    def note(res, s):
        a = res["5.1-supervised-text"].arrays
        tau, t = a["tau"][:, joint], a["t"]
        late = t > 0.02
        return (f"Torque of joint {joint + 1} under supervision (no number given).",
                f"Supervised: tau_{joint + 1}(0) = {tau[0]:.3g} N m; peak |tau| "
                f"{np.abs(tau).max():.3g} N m over the run, {np.abs(tau[~late]).max():.3g} "
                f"N m in the first 20 ms, {np.abs(tau[late]).max():.3g} N m after.")
    return note


def _fig08(res, s):
    from adaptarm.experiments.figures import FIG8_WINDOW

    lo, hi = FIG8_WINDOW
    a = res["5.1-supervised-text"].arrays
    k = np.arange(len(a["t"]))
    w = (k >= lo) & (k <= hi)
    return ("c_k and ||W F W^T|| 'from time 50 secs to time 65 secs' (of runs that end at "
            "1 s).",
            f"Read as samples {lo}-{hi}: c_k in [{_g(a['c'][w].min())}, "
            f"{_g(a['c'][w].max())}], ||W F W^T|| in [{_g(a['wfw_norm'][w].min())}, "
            f"{_g(a['wfw_norm'][w].max())}].")


def _settle(a, i, truth, tol=0.01):
    """First time after which p_hat[:, i] stays within ``tol`` (relative) of ``truth``."""
    off = np.abs(a["p_hat"][:, i] - truth) > tol * abs(truth)
    if off[-1]:
        return None
    idx = np.nonzero(off)[0]
    return float(a["t"][idx[-1] + 1]) if idx.size else 0.0


def _fig09(res, s):
    m1 = res["5.1-unsupervised"].p_true[0]
    parts = []
    for rid in ("5.1-supervised-text", "5.1-supervised-m1-9.2", "5.1-unsupervised"):
        t = _settle(res[rid].arrays, 0, m1)
        when = f"within 1 % of m1 from t = {t:.3g} s" if t is not None else \
            "not within 1 % of m1 at the end"
        parts.append(f"{rid}: final {s[rid]['p_hat_final_m1']:.4g} kg, {when}")
    return ("The network learns the inverse dynamics quite well (m1_hat -> m1).",
            "; ".join(parts) + f"; m1 = {m1:g} kg.")


def _fig10(res, s):
    ad, co = "5.2-fig10-adaptive", "5.2-fig10-constant"
    return ("The transient is improved under adaptive sampling.",
            f"Joint 3, adaptive / constant: ISE {_g(_ratio(s, ad, co, 'ise_j3'))}, peak "
            f"error {_g(_ratio(s, ad, co, 'max_abs_error_j3'))}.")


def _fig11(res, s):
    ids = [f"5.2-fig11-n1-{n}" for n in (0, 1, 6)]
    return ("The transient improves as the horizon increases (N1 = 0, 1, 6).",
            "Joint 3 ISE: " + ", ".join(f"N1 = {n}: {s[i]['ise_j3']:.4e} rad^2 s"
                                        for n, i in zip((0, 1, 6), ids, strict=True))
            + f". N1 = 1 and N1 = 6: {identical(res, ids[1], ids[2])} trajectories.")


def _fig12(res, s):
    ids = {n: f"5.2-fig12-n2-{n}" for n in (0, 2, 3)}
    same_all = [identical(res, ids[0], ids[n]) for n in (2, 3)]
    return ("With a prediction horizon the transient error and even the set-point error "
            "are smaller than with the correction horizon alone.",
            "Joint 3 ISE / RMS error after t_f: " + ", ".join(
                f"N2 = {n}: {s[i]['ise_j3']:.4e} rad^2 s / {s[i]['rms_error_after_tf_j3']:.4e}"
                f" rad" for n, i in ids.items()) + f". N2 = 2 and N2 = 3 against N2 = 0: "
            f"{same_all[0]}, {same_all[1]} trajectories.")


def _fig_estimates(res, s):
    p = res["5.2-adaptive"].p_true
    return ("The estimates of m2 + m3 and Izz are updated on-line (5.2).",
            "Final (m2 + m3)_hat / Izz_hat: " + "; ".join(
                f"{rid} {s[rid]['p_hat_final_m23']:.4g} kg / {s[rid]['p_hat_final_Izz']:.4g} "
                "kg m^2" for rid in ("5.2-adaptive", "5.2-fixed-period", "5.2-unsupervised"))
            + f" (true {p[1]:g} kg, {p[2]:g} kg m^2).")


def _fig_periods(res, s):
    laws = [f"5.2-law{i}" for i in range(1, 7)]
    near = [i + 1 for i, r in enumerate(laws) if s[r]["frac_t_max"] == 0 and
            res[r].arrays["period"].max() > s[r]["t_max"] * (1 - 1e-3)]
    twins = [f"Law {i + 1}" for i, r in enumerate(laws[1:], 1)
             if same(res[r].arrays["period"], res[laws[1]].arrays["period"])]
    return ("The sampling rate results to be bang-bang under the law (the period at the "
            "boundary of its interval).",
            "Samples at T_min / T_max: " + ", ".join(
                f"Law {i + 1} {s[r]['frac_t_min']:.1%} / {s[r]['frac_t_max']:.1%}"
                for i, r in enumerate(laws)) + ". Same periods as Law 2: "
            + (", ".join(twins) if twins else "none")
            + (". Within 0.1 % of T_max without reaching it: Law "
               + ", ".join(map(str, near)) if near else "") + ".")


def _fig_c_whole(res, s):
    parts = []
    for rid in ("5.1-supervised-text", "5.2-fixed-period", "5.2-adaptive"):
        c = res[rid].arrays["c"]
        sup = res[rid].config.supervisor
        parts.append(f"{rid}: c_k at c_max at {np.mean(c >= sup.c_max):.1%} and at c_min "
                     f"at {np.mean(c <= sup.c_min):.1%} of samples, final {_g(c[-1])}")
    return ("Step 1 keeps c_k in [c_min, c_max]; Remark 2: g_k keeps c_k below K.",
            "; ".join(parts) + ".")


def _fig_lambda(res, s):
    a = res["5.2-lambda-4s"].arrays
    t_from = min(1.0, float(a["t"][-1]) / 2)
    late = a["t"] >= t_from
    jumps = np.abs(np.diff(a["lam"][late]))
    alone, clip = s["read-rule-alone-4s"], s["read-no-trace-guard"]

    def dur(rid):
        return f"{res[rid].config.simulation.duration:g} s"

    return ("Remark 4: the trace rule keeps trace(F_k) <= T_r for all time.",
            f"The rule alone: trace(F_k) > T_r at {alone['trace_violations']} of "
            f"{alone['n_samples']} samples over {dur('read-rule-alone-4s')}; c_k clipped "
            f"without the guard: at {clip['trace_violations']} of {clip['n_samples']} over "
            f"{dur('read-no-trace-guard')}. adaptarm's default after t = {t_from:.3g} s: "
            f"lambda_k in [{_g(a['lam'][late].min())}, {_g(a['lam'][late].max())}], moving "
            f"by more than 0.1 between samples at {np.mean(jumps > 0.1):.1%} of them.")


def _fig_v1(res, s):
    v1 = res["5.1-unsupervised"].p_true[3]
    runs = ("5.1-unsupervised", "5.1-supervised-text", "5.2-unsupervised", "5.2-fixed-period")
    return ("(Not shown in the paper; v1 is one of the four unknowns.)",
            "Final v1_hat: " + ", ".join(f"{r} {s[r]['p_hat_final_v1']:.3g}" for r in runs)
            + f" N m s/rad (true {v1:g}); relative error " + ", ".join(
                f"{s[r]['param_error_v1']:.2g}" for r in runs) + ".")


def _fig_comparators(res, s):
    parts = []
    for g in ("5.1", "5.2"):
        runs = (f"{g}-unsupervised", f"{g}-craig-gamma-1", f"{g}-craig", f"{g}-slotine-li")
        parts.append(f"{g}: " + ", ".join(f"{r} {s[r]['ise']:.3e} rad^2 s / "
                                          f"{s[r]['final_param_error']:.2g}" for r in runs))
    return ("Without supervision the results are comparable to conventional adaptive "
            "computed torque.", "Total ISE / final relative parameter error, " +
            "; ".join(parts) + ".")


def _fig_faults(res, s):
    a = res["5.2-faults"].arrays
    noise = []
    for rid in ("5.2-noise-plain", "5.2-noise-dead-zone", "5.2-noise-projection"):
        r = res[rid]
        noise.append(f"{rid}: {r.status}, final Izz_hat {r.final_p_hat[2]:.3g} kg m^2")
    return ("A unique sample leads to unsuitable actions when measurement failures arise "
            "(section 4.1): the loss uses a horizon of samples.",
            f"Dropped or NaN readings at {int((a['fault'] > 0).sum())} of {len(a['t'])} "
            f"samples: joint-3 peak error {s['5.2-faults']['max_abs_error_j3']:.3g} rad "
            f"against {s['5.2-adaptive']['max_abs_error_j3']:.3g} rad without faults. "
            "Noise: " + "; ".join(noise) + ".")


NOTES = {"fig05_theta2": _fig05, "fig06_tau1": _torque(0), "fig07_tau2": _torque(1),
         "fig08_c_wfw": _fig08, "fig09_m1": _fig09, "fig10_theta3_sampling": _fig10,
         "fig11_horizon_n1": _fig11, "fig12_horizon_n2": _fig12,
         "fig_estimates_52": _fig_estimates, "fig_periods": _fig_periods,
         "fig_c_whole": _fig_c_whole, "fig_lambda": _fig_lambda, "fig_v1": _fig_v1,
         "fig_comparators": _fig_comparators, "fig_faults": _fig_faults}


def figure_notes(res, s) -> dict:
    """For each figure: (what the paper says, what our runs show)."""
    return {name: fn(res, s) for name, fn in NOTES.items()}
