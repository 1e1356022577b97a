"""The reproduction's report: tables, verdicts on the paper's claims, one HTML page.

Every verdict is computed here from the runs' metrics, never written by hand:
ratios below 1 favour the first run named. Differences in ISE under 10 % are called
"no measurable difference": moving a constant period by 0.17 % alone changes the
joint-3 ISE of the supervised loop by 10 % (docs/results.md), so smaller ISE
differences are noise of the sample grid.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import numpy as np

#: ISE ratios within this band of 1 are "no measurable difference".
ISE_NOISE = 0.10
#: Metrics of the comparison tables: key, header, scale, unit.
METRICS = (("ise", "ISE", 1.0, "rad^2 s"), ("iae", "IAE", 1.0, "rad s"),
           ("max_abs_error", "max |e|", 180 / np.pi, "deg"),
           ("rms_error_after_tf", "RMS e after t_f", 180 / np.pi, "deg"),
           ("final_param_error", "final param. error", 1.0, "rel."))


def _m(res, rid, key):
    return res[rid].metrics[key]


def _ratio(res, a, b, key):
    return _m(res, a, key) / _m(res, b, key)


def comparison_rows(res) -> list[dict]:
    """Metrics of every controller and paper variant: one dict per run."""
    from adaptarm.experiments.paper import RUNS

    rows = []
    for spec in RUNS:
        if spec.id.startswith("read-"):
            continue
        m = res[spec.id].metrics
        rows.append({"run": spec.id, "group": spec.group, "label": spec.label,
                     **{k: m[k] * scale for k, _, scale, _ in METRICS},
                     "samples": m["n_samples"], "status": m["status"]})
    return rows


def readings(res) -> list[dict]:
    """Effect of each open reading of the paper: ratios against the default run."""
    from adaptarm.experiments.paper import READINGS

    out = []
    for rid, base, what in READINGS:
        out.append({"what": what, "run": rid, "against": base,
                    "ise": _ratio(res, rid, base, "ise"),
                    "max_abs_error": _ratio(res, rid, base, "max_abs_error"),
                    "final_param_error": (_m(res, rid, "final_param_error") + 1e-300)
                    / (_m(res, base, "final_param_error") + 1e-300)})
    return out


def _cmp(ratio):
    if abs(ratio - 1) <= ISE_NOISE:
        return "no measurable difference"
    return "better" if ratio < 1 else "worse"


def claims(res) -> list[dict]:
    """The claims of spec section 9's last paragraph, each with a verdict and numbers."""
    out = []
    r51 = _ratio(res, "5.1-supervised-text", "5.1-unsupervised", "ise")
    r52 = _ratio(res, "5.2-fixed-period", "5.2-unsupervised", "ise")
    best = min(_m(res, f"5.1-unsupervised-c0-{c:g}", "ise_j2") for c in (1e4, 1e5))
    j2 = _m(res, "5.1-supervised-text", "ise_j2") / best
    holds = r51 < 1 and r52 < 1
    out.append({
        "claim": "Supervised c_k gives a smaller transient tracking error than constant c_0.",
        "verdict": ("depends" if holds and j2 > 1 else ("holds" if holds else "does not hold")),
        "numbers": f"ISE supervised / unsupervised (c_0 = 5e6): {r51:.3g} (5.1), {r52:.3g} "
                   f"(5.2). But against a constant c_0 of 1e4 or 1e5, joint 2's ISE "
                   f"(Fig. 5's joint) is {j2:.3g}x the best constant's: the gain comes "
                   "from leaving c_0 = 5e6 more than from the loss-driven tuning."})
    a10 = _ratio(res, "5.2-fig10-adaptive", "5.2-fig10-constant", "ise_j3")
    e10 = _ratio(res, "5.2-fig10-adaptive", "5.2-fig10-constant", "max_abs_error_j3")
    a52 = _ratio(res, "5.2-adaptive", "5.2-fixed-period", "ise")
    at_max = _bounds(res, "5.2-fig10-adaptive")[1]
    out.append({
        "claim": "Adaptive sampling improves the transient further.",
        "verdict": "holds" if (e10 < 0.99 and a10 < 1 - ISE_NOISE) else "does not hold",
        "numbers": f"Fig. 10 conditions (N1 = 3, N2 = 0), Law 2, C = 1: joint-3 ISE "
                   f"{a10:.3g}x and peak error {e10:.3g}x those at constant T_0; total ISE "
                   f"with N1 = 5, N2 = 2: {a52:.3g}x. The period sits at T_max at "
                   f"{at_max:.1%} of samples (Law 2's raw value is far above T_max), so the "
                   "loop simply samples slower."})
    i0 = _m(res, "5.2-fig11-n1-0", "ise_j3")
    i1 = _m(res, "5.2-fig11-n1-1", "ise_j3")
    i6 = _m(res, "5.2-fig11-n1-6", "ise_j3")
    n2 = [_m(res, f"5.2-fig12-n2-{n}", "ise_j3") for n in (0, 2, 3)]
    lo = _m(res, "5.2-n1-3-n2-1", "ise_j3")
    hi = _m(res, "5.2-n1-1-n2-3", "ise_j3")
    helps = i1 / i0 < 1 - ISE_NOISE
    moderate = i1 / i6 < 1 - ISE_NOISE
    order = hi / lo > 1 + ISE_NOISE
    verdict = "holds" if (helps and moderate and order) else (
        "depends" if (helps or moderate or order) else "does not hold")
    out.append({
        "claim": "Moderate horizons (below six samples) help, and N2 should not exceed N1.",
        "verdict": verdict,
        "numbers": f"Joint-3 ISE, adaptive sampling: N1 = 0 / 1 / 6 (N2 = 0): {i0:.3e} / "
                   f"{i1:.3e} / {i6:.3e}; N1 = 5, N2 = 0 / 2 / 3: {n2[0]:.3e} / {n2[1]:.3e} "
                   f"/ {n2[2]:.3e}; N2 > N1 (1, 3) vs N2 < N1 (3, 1): {hi / lo:.3f}x. "
                   "Going from N1 = 0 (no supervision of c_k) to N1 = 1 helps; beyond that "
                   f"the horizon sizes make {_cmp(i1 / i6)}, and N2 > N1 makes "
                   f"{_cmp(hi / lo)} (ISE ratios within 10 % are grid noise)."})
    bad = []
    for rid, r in res.items():
        cfg = r.config
        if not cfg.supervisor.active and not cfg.sampling.adaptive:
            continue
        a = r.arrays
        sup, smp = cfg.supervisor, cfg.sampling
        lo_l, hi_l = sup.bounds()
        ok = r.status == "ok"
        ok &= bool(np.all((a["c"] >= sup.c_min) & (a["c"] <= sup.c_max))) or not sup.active
        if sup.parameter == "lambda" and sup.active:
            ok &= bool(np.all((a["lam"] >= lo_l) & (a["lam"] <= hi_l)))
        if smp.adaptive:
            ok &= bool(np.all((a["period"] >= smp.t_min) & (a["period"] <= smp.t_max)))
        if not ok:
            bad.append(rid)
    n_sup = sum(1 for r in res.values() if r.config.supervisor.active or
                r.config.sampling.adaptive)
    out.append({
        "claim": "The supervised loop keeps c_k, lambda_k and T_k inside their domains and "
                 "stays stable.",
        "verdict": "holds" if not bad else "does not hold",
        "numbers": f"{n_sup - len(bad)} of {n_sup} supervised runs kept every free parameter "
                   "and period inside its domain at every sample and ended with status ok"
                   + (f"; failing: {', '.join(bad)}" if bad else ".")})
    c51 = _ratio(res, "5.1-unsupervised", "5.1-craig", "ise")
    c52 = _ratio(res, "5.2-unsupervised", "5.2-craig", "ise")
    u51 = _ratio(res, "5.1-unsupervised", "5.1-craig-gamma-1", "ise")
    u52 = _ratio(res, "5.2-unsupervised", "5.2-craig-gamma-1", "ise")
    comparable = all(0.5 <= c <= 2.0 for c in (c51, c52))
    out.append({
        "claim": "Without supervision the results are comparable to conventional adaptive "
                 "computed-torque control (Craig 1988).",
        "verdict": "holds" if comparable else "does not hold",
        "numbers": f"ISE unsupervised / Craig-Hsu-Sastry (gains from a coarse scan): "
                   f"{c51:.3g} (5.1), {c52:.3g} (5.2); 'comparable' taken as within a "
                   f"factor 2. Against an untuned Craig (Gamma = 1): {u51:.3g} (5.1), "
                   f"{u52:.3g} (5.2), so the verdict turns on how Craig's law is tuned; the "
                   "paper does not say how it tuned it."})
    return out


def _bounds(res, rid):
    from adaptarm.experiments.laws import fraction_at_bounds

    smp = res[rid].config.sampling
    return fraction_at_bounds(res[rid].arrays["period"], smp.t_min, smp.t_max)


def _img(path: Path) -> str:
    kind = "gif" if path.suffix == ".gif" else "png"
    data = base64.b64encode(path.read_bytes()).decode()
    return f'<img alt="{html.escape(path.stem)}" src="data:image/{kind};base64,{data}">'


def _table(headers, rows) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>"
                   for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _fmt(v):
    return f"{v:.3e}" if isinstance(v, float) else str(v)


def figure_notes(res) -> dict:
    """For each figure: the paper's claim about it, and what our runs show."""
    def m(rid, key):
        return res[rid].metrics["rms_error_after_tf_j3" if key == "rms_j3" else key]

    def r(a, b, key):
        return _ratio(res, a, b, key)

    fig10_ise = r("5.2-fig10-adaptive", "5.2-fig10-constant", "ise_j3")
    fig10_peak = r("5.2-fig10-adaptive", "5.2-fig10-constant", "max_abs_error_j3")
    w = res["5.1-supervised-text"].arrays
    k = np.arange(len(w["t"]))
    win = (k >= 50) & (k <= 65)
    return {
        "fig05_theta2": ("The supervised design yields a much better transient response which "
                         "is practically close to the reference signal.",
                         f"Joint 2: max |e| supervised / unsupervised "
                         f"{r('5.1-supervised-text', '5.1-unsupervised', 'max_abs_error_j2'):.3g}, "
                         f"ISE {r('5.1-supervised-text', '5.1-unsupervised', 'ise_j2'):.3g}. The "
                         "text's and the captions' horizons give the same trajectory."),
        "fig06_tau1": ("Torque of joint 1 under supervision.",
                       f"Peak |tau_1| supervised {np.abs(w['tau'][:, 0]).max():.1f} N m."),
        "fig07_tau2": ("Torque of joint 2 under supervision.",
                       f"Peak |tau_2| supervised {np.abs(w['tau'][:, 1]).max():.1f} N m."),
        "fig08_c_wfw": ("c_k and ||W F W^T|| over the window 50-65.",
                        f"In samples 50-65: c_k in [{w['c'][win].min():.3g}, "
                        f"{w['c'][win].max():.3g}], ||W F W^T|| in "
                        f"[{w['wfw_norm'][win].min():.3g}, {w['wfw_norm'][win].max():.3g}]."),
        "fig09_m1": ("The network learns the inverse dynamics quite well (m1_hat -> m1).",
                     f"Final m1_hat: {m('5.1-supervised-text', 'p_hat_final_m1'):.4f} "
                     f"(supervised), {m('5.1-unsupervised', 'p_hat_final_m1'):.4f} "
                     "(unsupervised); true 4.6."),
        "fig10_theta3_sampling": ("The transient is improved under adaptive sampling.",
                                  f"Joint 3 ISE adaptive / constant {fig10_ise:.3g}, "
                                  f"max |e| {fig10_peak:.3g}."),
        "fig11_horizon_n1": ("The transient improves as the horizon increases (N1 = 0, 1, 6).",
                             "Joint 3 ISE: " + ", ".join(
                                 f"N1 = {n}: {m(f'5.2-fig11-n1-{n}', 'ise_j3'):.3e}"
                                 for n in (0, 1, 6)) + "."),
        "fig12_horizon_n2": ("With a prediction horizon the transient error and even the "
                             "set-point error are smaller than with the correction horizon "
                             "alone.", "Joint 3 ISE / RMS e after t_f [deg]: " + ", ".join(
                                 f"N2 = {n}: {m(f'5.2-fig12-n2-{n}', 'ise_j3'):.3e} / "
                                 f"{np.rad2deg(m(f'5.2-fig12-n2-{n}', 'rms_j3')):.4f}"
                                 for n in (0, 2, 3)) + "."),
        "fig_estimates_52": ("The estimates of m2 + m3 and Izz are updated on-line (5.2).",
                             f"Final (m2 + m3)_hat {m('5.2-adaptive', 'p_hat_final_m23'):.4f}"
                             f" (3.3), Izz_hat {m('5.2-adaptive', 'p_hat_final_Izz'):.4f} (0.1)."),
        "fig_laws_periods": ("The sampling rate results to be bang-bang under the law.",
                             "Fraction of samples at a bound (T_min + T_max): " + ", ".join(
                                 f"Law {i}: {sum(_bounds(res, f'5.2-law{i}')):.1%}"
                                 for i in range(1, 7)) + ". Laws 1 and 5 approach T_max "
                             "without reaching it."),
    }


CSS = """body{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.45}
img{max-width:100%;border:1px solid #ddd}table{border-collapse:collapse;font-size:12px}
td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}td:first-child{text-align:left}
.holds{color:#060}.does{color:#a00}.depends{color:#a60}figure{margin:1.5em 0}
.claim{background:#f6f6f6;padding:.3em .8em;border-left:4px solid #888}"""


def write_html(res, figures: dict, out: Path, *, animation: Path | None = None,
               wall_s: float | None = None) -> Path:
    """Write the self-contained report (figures embedded) to ``out``."""
    from adaptarm import __version__

    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>adaptarm: "
             f"reproduction of De la Sen &amp; Almansa (2002)</title><style>{CSS}</style>"
             "</head><body>",
             "<h1>Reproduction of De la Sen &amp; Almansa (2002)</h1>",
             f"<p>adaptarm {__version__}; {len(res)} runs"
             + (f" in {wall_s:.1f} s" if wall_s else "") + ". Regenerate with "
             "<code>adaptarm reproduce</code>.</p>",
             "<h2>Setup</h2><p>The 3-R planar arm of section 5 (values (18)), unknown "
             "P = [m1, m2 + m3, Izz, v1] = [4.6, 3.3, 0.1, 0.5], Kp = Kv = diag(100); "
             "reference (0, 30, 20) deg to (10, -50, -20) deg in t_f = 0.5 s by cubics, "
             "then hold; 1 s runs; ZOH torque, RK4 plant with 4 substeps a period. "
             "5.1: P_hat(0) = [10, 5, 1, 1]; 5.2: [6, 4, 0.2, 0.8], F_0 = 1e4 I; "
             "c_0 = 5e6; T_0 = 0.6 ms. How each garbled formula is read: shared/spec.md."
             "</p>", "<h2>The paper's claims</h2>"]
    for c in claims(res):
        cls = c["verdict"].split()[0]
        parts.append(f"<p class='claim'><b>{html.escape(c['claim'])}</b><br>"
                     f"Verdict: <b class='{cls}'>{c['verdict']}</b>. "
                     f"{html.escape(c['numbers'])}</p>")
    parts.append("<h2>Figures</h2>")
    notes = figure_notes(res)
    for name, path in figures.items():
        claim, seen = notes.get(name, ("", ""))
        parts.append(f"<figure>{_img(Path(path))}<figcaption><b>{name}</b>. Paper: "
                     f"<i>{html.escape(claim)}</i> Our runs: {html.escape(seen)}"
                     "</figcaption></figure>")
    if animation is not None:
        parts.append("<h2>Animation (5.1)</h2>" + _img(Path(animation)))
    parts.append("<h2>Where we read the paper differently</h2>")
    parts.append(_table(["reading (vs the default)", "ISE ratio", "max |e| ratio",
                         "final param. error ratio"],
                        [[x["what"], f"{x['ise']:.3g}", f"{x['max_abs_error']:.3g}",
                          f"{x['final_param_error']:.3g}"] for x in readings(res)]))
    parts.append("<h2>Every run</h2>")
    rows = comparison_rows(res)
    parts.append(_table(["run", "experiment", "controller / variant"] +
                        [f"{h} [{u}]" for _, h, _, u in METRICS] + ["samples", "status"],
                        [[r["run"], r["group"], r["label"]] + [_fmt(r[k]) for k, *_ in METRICS]
                         + [r["samples"], r["status"]] for r in rows]))
    parts.append("</body></html>")
    out.write_text("\n".join(parts))
    return out
