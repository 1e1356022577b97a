"""The paper's figures 5-12 (and the 5.2 estimates) drawn from reproduction results.

Each ``fig*`` function takes the ``{run id: SimulationResult}`` dict of
:func:`adaptarm.experiments.paper.run_all` and returns a matplotlib Figure. Where the
paper's text and caption disagree, both runs are drawn; runs whose curves coincide are
drawn once and labelled as identical. Errors are drawn against time (runs with
different periods have different sample counts). :data:`FIGURES` lists every figure,
these and those of :mod:`adaptarm.experiments.figures_more`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptarm.experiments import figures_more
from adaptarm.experiments.plotting import (
    DPI,
    SMALL_PT,
    draw,
    figure,
    finish,
    legend_below,
    plain_ticks,
    save,
    series,
    title,
)

TEXT = "supervised, N1 = 3, N2 = 1 (text)"
CAPTIONS = "supervised, N1 = 5, N2 = 2 (captions)"


def _err(j):
    return lambda a: np.rad2deg(a["q_ref"][:, j] - a["q"][:, j])


def _q(j):
    return lambda a: np.rad2deg(a["q"][:, j])


def fig05_theta2(res):
    """Fig. 5: theta_2(t) with and without supervision of c_k, and its error."""
    fig, ax = figure(2, 1, size=(7, 5.6), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    runs = (("5.1-unsupervised", "unsupervised, c_k = c_0 = 5e6"),
            ("5.1-supervised-text", TEXT), ("5.1-supervised-captions", CAPTIONS))
    draw(ax[0, 0], [series(res, "5.1-unsupervised", "reference",
                           lambda a: np.rad2deg(a["q_ref"][:, 1]),
                           color="k", ls="--", lw=1)] +
         [series(res, rid, lab, _q(1)) for rid, lab in runs])
    draw(ax[1, 0], [series(res, rid, lab, _err(1)) for rid, lab in runs])
    title(fig, "Fig. 5: angle of joint 2 with and without supervision of c_k")
    finish(ax[0, 0], xlabel="", ylabel="theta_2 [deg]")
    finish(ax[1, 0], ylabel="error of joint 2 [deg]")
    legend_below(fig)
    return fig


def _ylim(ax, curves, sel, pad=0.08):
    vals = np.concatenate([c["y"][sel(c["x"])] for c in curves])
    lo, hi = float(vals.min()), float(vals.max())
    margin = pad * (hi - lo) if hi > lo else 1.0
    ax.set_ylim(lo - margin, hi + margin)
    return lo - margin, hi + margin


#: The transient panel of Figs 6 and 7 [s].
TRANSIENT = 0.03


def _torque(res, joint, num):
    fig, ax = figure(2, 1, size=(7, 5.6))
    runs = (("5.1-supervised-text", TEXT), ("5.1-supervised-captions", CAPTIONS),
            ("5.1-unsupervised", "unsupervised (for comparison)"))
    tau = [series(res, rid, lab, lambda a: a["tau"][:, joint]) for rid, lab in runs]
    draw(ax[0, 0], tau, step=True)
    lo, hi = _ylim(ax[0, 0], tau, lambda x: x > 0.02)
    early = np.concatenate([c["y"][c["x"] <= 0.02] for c in tau])
    off = early[(early < lo) | (early > hi)]
    note = (f"; the first 20 ms reach {off[np.argmax(np.abs(off))]:.3g} N m, off this scale"
            if off.size else ", full scale")
    ax[0, 0].set_title(f"(a) whole run{note}", fontsize=SMALL_PT)
    draw(ax[1, 0], tau, step=True)
    ax[1, 0].set_xlim(0.0, TRANSIENT)
    _ylim(ax[1, 0], tau, lambda x: x <= TRANSIENT)
    ax[1, 0].set_title(f"(b) the transient, t in [0, {TRANSIENT * 1e3:g}] ms", fontsize=SMALL_PT)
    title(fig, f"Fig. {num}: torque of joint {joint + 1} under supervision of c_k "
               "(conditions of Fig. 5)")
    finish(ax[0, 0], ylabel=f"tau_{joint + 1} [N m]")
    finish(ax[1, 0], ylabel=f"tau_{joint + 1} [N m]")
    legend_below(fig)
    return fig


def fig06_tau1(res):
    """Fig. 6: tau_1(t), supervised: the whole run and its transient."""
    return _torque(res, 0, 6)


def fig07_tau2(res):
    """Fig. 7: tau_2(t), supervised: the whole run and its transient."""
    return _torque(res, 1, 7)


#: Fig. 8's window: the caption's "50 to 65 secs" read as samples 50-65 of a 1 s run.
FIG8_WINDOW = (50, 65)


def fig08_c_wfw(res):
    """Fig. 8: c_k and ||W F W^T|| over samples 50-65 (the caption's '50 to 65')."""
    fig, ax = figure(2, 1, size=(7, 5.2), sharex=True)
    lo, hi = FIG8_WINDOW
    runs = (("5.1-supervised-text", TEXT), ("5.1-supervised-captions", CAPTIONS))
    for row, key in enumerate(("c", "wfw_norm")):
        curves = []
        for rid, lab in runs:
            a = res[rid].arrays
            k = np.arange(len(a["t"]))
            sel = (k >= lo) & (k <= hi)
            curves.append({"label": lab, "x": k[sel], "y": a[key][sel],
                           "style": {"marker": "o", "ms": 3}})
        draw(ax[row, 0], curves)
        plain_ticks(ax[row, 0])
    t = res["5.1-supervised-text"].arrays["t"]
    title(fig, f"Fig. 8: c_k (a) and ||W_k F_k W_k^T|| (b), samples {lo}-{hi}\n"
               f"(t = {t[lo] * 1e3:.1f}-{t[min(hi, len(t) - 1)] * 1e3:.1f} ms)")
    finish(ax[0, 0], xlabel="", ylabel="c_k")
    finish(ax[1, 0], xlabel="sample k (the caption's '50 to 65 secs' read as samples)",
           ylabel="||W F W^T||")
    legend_below(fig)
    return fig


def fig09_m1(res):
    """Fig. 9: m1_hat(t) against m1."""
    fig, ax = figure(size=(7, 3.8))
    runs = (("5.1-supervised-text", "supervised, m1_hat(0) = 10 (initial vector)"),
            ("5.1-supervised-captions", CAPTIONS + ", m1_hat(0) = 10"),
            ("5.1-supervised-m1-9.2", "supervised, m1_hat(0) = 9.2 (Fig. 9 text)"),
            ("5.1-unsupervised", "unsupervised, m1_hat(0) = 10"))
    draw(ax[0, 0], [series(res, rid, lab, lambda a: a["p_hat"][:, 0]) for rid, lab in runs])
    m1 = res["5.1-unsupervised"].p_true[0]
    ax[0, 0].axhline(m1, color="k", ls="--", lw=1, label=f"m1 = {m1:g} kg")
    title(ax[0, 0], "Fig. 9: estimate of m1")
    finish(ax[0, 0], ylabel="m1_hat [kg]")
    legend_below(fig)
    return fig


def _joint3(res, runs, text):
    fig, ax = figure(2, 1, size=(7, 5.8), sharex=True)
    ref = runs[0][0]
    draw(ax[0, 0], [series(res, ref, "reference", lambda a: np.rad2deg(a["q_ref"][:, 2]),
                           color="k", ls="--", lw=1)] +
         [series(res, rid, lab, _q(2)) for rid, lab in runs])
    draw(ax[1, 0], [series(res, rid, lab, _err(2)) for rid, lab in runs])
    title(fig, text)
    finish(ax[0, 0], xlabel="", ylabel="theta_3 [deg]")
    finish(ax[1, 0], ylabel="error of joint 3 [deg]")
    legend_below(fig)
    return fig


def fig10_theta3_sampling(res):
    """Fig. 10: joint 3 under constant and adaptive sampling (N1 = 3, N2 = 0)."""
    return _joint3(res, [("5.2-fig10-constant", "constant T_0 = 0.6 ms"),
                         ("5.2-fig10-adaptive", "adaptive, Law 2, T in [0.5, 0.7] ms")],
                   "Fig. 10: joint 3, constant vs adaptive sampling, N1 = 3, N2 = 0")


def fig11_horizon_n1(res):
    """Fig. 11: joint 3 for N1 in {0, 1, 6}, N2 = 0, adaptive sampling."""
    return _joint3(res, [(f"5.2-fig11-n1-{n}", f"N1 = {n}, N2 = 0" +
                          (" (c_k unsupervised)" if n == 0 else "")) for n in (0, 1, 6)],
                   "Fig. 11: joint 3, adaptive sampling, correction horizons N1 = 0, 1, 6")


def fig12_horizon_n2(res):
    """Fig. 12: joint 3 for N1 = 5 and N2 in {0, 2, 3}, adaptive sampling."""
    return _joint3(res, [(f"5.2-fig12-n2-{n}", f"N1 = 5, N2 = {n}") for n in (0, 2, 3)],
                   "Fig. 12: joint 3, adaptive sampling, N1 = 5, prediction horizons 0, 2, 3")


def fig_estimates_52(res):
    """Section 5.2's estimates of m2 + m3 and Izz."""
    fig, ax = figure(2, 1, size=(7, 5.2), sharex=True)
    runs = (("5.2-adaptive", "c_k supervised + Law 2"),
            ("5.2-fixed-period", "c_k supervised, constant T_0"),
            ("5.2-unsupervised", "unsupervised, constant T_0"))
    p = res["5.2-adaptive"].p_true
    for row, (i, unit, name) in enumerate(((1, "kg", "m2 + m3"), (2, "kg m^2", "Izz"))):
        draw(ax[row, 0], [series(res, rid, lab, lambda a, i=i: a["p_hat"][:, i])
                          for rid, lab in runs])
        ax[row, 0].axhline(p[i], color="k", ls="--", lw=1, label=f"{name} = {p[i]:g} {unit}")
        finish(ax[row, 0], xlabel="" if row == 0 else "t [s]",
               ylabel=f"({name})_hat [{unit}]")
    title(fig, "Section 5.2: estimates of m2 + m3 and Izz")
    legend_below(fig)
    return fig


#: Every figure of the reproduction: name -> function (the paper's first).
FIGURES = {"fig05_theta2": fig05_theta2, "fig06_tau1": fig06_tau1, "fig07_tau2": fig07_tau2,
           "fig08_c_wfw": fig08_c_wfw, "fig09_m1": fig09_m1,
           "fig10_theta3_sampling": fig10_theta3_sampling,
           "fig11_horizon_n1": fig11_horizon_n1, "fig12_horizon_n2": fig12_horizon_n2,
           "fig_estimates_52": fig_estimates_52, **figures_more.FIGURES}


def draw_one(res, out_dir, name: str, *, svg: bool = True) -> Path:
    """Write figure ``name`` of :data:`FIGURES` as ``<name>.png`` (and ``.svg``).

    The SVG keeps the layout the PNG was drawn with (computed once: the layout is most
    of a figure's drawing time). Returns the PNG's path.
    """
    out = Path(out_dir)
    fig = FIGURES[name](res)
    save(fig, out / f"{name}.png", dpi=DPI)
    if svg:
        fig.set_layout_engine("none")
        save(fig, out / f"{name}.svg")
    return out / f"{name}.png"
