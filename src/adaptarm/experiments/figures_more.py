"""Figures the paper does not print but a reader of the reproduction needs.

The period T_k of the adaptive runs, c_k over the whole run, Remark 4's lambda_k (and
what its trace rule does to trace(F_k)), the v1 estimate that does not converge, the
comparators side by side, and the faults and noise runs. Same conventions as
:mod:`adaptarm.experiments.figures`: time axes, identical curves drawn once.
"""

from __future__ import annotations

import numpy as np

from adaptarm.experiments.plotting import (
    SMALL_PT,
    STYLES,
    draw,
    draw_band,
    figure,
    finish,
    legend_below,
    legend_under,
    series,
    title,
)


def fig_periods(res):
    """T_k against time for the adaptive runs: Laws 1-6 and Fig. 10's run.

    Section 5.2's own adaptive run is the Law 2 run (the same scenario), so it is drawn
    once, as Law 2.
    """
    fig, ax = figure(size=(7, 4.6))
    runs = [(f"5.2-law{i}", f"Law {i}") for i in range(1, 7)]
    runs += [("5.2-fig10-adaptive", "Fig. 10 run: Law 2 with N1 = 3, N2 = 0")]
    draw(ax[0, 0], [series(res, rid, lab, lambda a: a["period"] * 1e3) for rid, lab in runs],
         step=True)
    smp = res["5.2-law2"].config.sampling
    sup = res["5.2-law2"].config.supervisor
    for bound in (smp.t_min, smp.t_max):
        ax[0, 0].axhline(bound * 1e3, color="k", ls=":", lw=1)
    ax[0, 0].set_ylim(smp.t_min * 1e3 - 0.02, smp.t_max * 1e3 + 0.02)
    title(ax[0, 0], f"Sampling period T_k chosen on-line, Laws 1-6 (N1 = {sup.n1}, "
                    f"N2 = {sup.n2})\nC = {smp.c:g}, joint {smp.joint}; dotted: the band "
                    f"[{smp.t_min * 1e3:g}, {smp.t_max * 1e3:g}] ms")
    finish(ax[0, 0], ylabel="T_k [ms]")
    legend_below(fig, ncol=2)
    return fig


def fig_c_whole(res):
    """c_k and ||W F W^T|| over the whole run for the c_k-supervised runs."""
    fig, ax = figure(2, 1, size=(7, 5.6), sharex=True)
    runs = (("5.1-supervised-text", "5.1, N1 = 3, N2 = 1 (text)"),
            ("5.1-supervised-captions", "5.1, N1 = 5, N2 = 2 (captions)"),
            ("5.2-fixed-period", "5.2, constant T_0"), ("5.2-adaptive", "5.2, Law 2"))
    for row, key in enumerate(("c", "wfw_norm")):
        draw(ax[row, 0], [series(res, rid, lab, lambda a, key=key: a[key])
                          for rid, lab in runs], log=True)
    sup = res["5.1-supervised-text"].config.supervisor
    for v, lab, va in ((sup.c_min, "c_min", "top"), (sup.c_max, "c_max", "top"),
                       (sup.k_bound, "K", "bottom")):
        ax[0, 0].axhline(v, color="k", ls=":", lw=0.8)
        ax[0, 0].annotate(f"{lab} = {v:g}", (0.99, v), xycoords=("axes fraction", "data"),
                          ha="right", va=va, fontsize=SMALL_PT)
    # room under c_min (no clipped c_k goes there) for its label: a decade and a half
    lo, hi = ax[0, 0].get_ylim()
    ax[0, 0].set_ylim(min(lo, sup.c_min / 10 ** 1.5), hi)
    title(fig, "c_k (a) and ||W_k F_k W_k^T|| (b) over the whole run, c_k supervised")
    finish(ax[0, 0], xlabel="", ylabel="c_k")
    finish(ax[1, 0], ylabel="||W F W^T||")
    legend_below(fig)
    return fig


#: The samples over which :func:`fig_lambda` draws each run's range: late in the runs
#: lambda_k alternates from one sample to the next.
BAND = 5


def fig_lambda(res):
    """Remark 4: lambda_k, c_k and trace(F_k) / T_r, adaptarm's reading and the rule alone.

    Each run is drawn as its range over :data:`BAND` successive samples
    (:func:`~adaptarm.experiments.plotting.draw_band`).
    """
    fig, ax = figure(3, 1, size=(7, 7.8), sharex=True)
    runs = (("5.2-lambda-4s", "adaptarm: c_k clipped, trace guard"),
            ("read-no-trace-guard", "c_k clipped, no guard (shorter run)"),
            ("read-rule-alone-4s", "the rule alone: c_k unclipped, no guard"))
    t_r = float(res["5.2-lambda"].arrays["trace_f"][0])
    for row, (y, log) in enumerate(((lambda a: a["lam"], False), (lambda a: a["c"], True),
                                    (lambda a: a["trace_f"] / t_r, True))):
        draw_band(ax[row, 0], [series(res, rid, lab, y) for rid, lab in runs], width=BAND,
                  log=log)
    sup = res["5.2-lambda"].config.supervisor
    lo, hi = sup.bounds()
    ax[0, 0].axhline(hi, color="k", ls=":", lw=1, label=f"lambda_max = 1 - delta = {hi:g}")
    ax[2, 0].axhline(1.0, color="k", ls=":", lw=1, label="T_r = trace(F_0)")
    title(fig, "Remark 4, section 5.2 arm: lambda_k (a), c_k (b), trace(F_k) / T_r (c)\n"
               f"each run as its range over {BAND} samples, shaded where it switches sample "
               "to sample", width=84)
    finish(ax[0, 0], xlabel="", ylabel="lambda_k")
    finish(ax[1, 0], xlabel="", ylabel="c_k")
    finish(ax[2, 0], ylabel="trace(F_k) / T_r")
    legend_below(fig)
    return fig


def fig_v1(res):
    """The estimate of v1, which converges slowly (joint 1 barely moves)."""
    fig, ax = figure(size=(7, 3.8))
    runs = (("5.1-unsupervised", "5.1 unsupervised"), ("5.1-supervised-text", "5.1 supervised"),
            ("5.2-unsupervised", "5.2 unsupervised"), ("5.2-fixed-period", "5.2 supervised"))
    draw(ax[0, 0], [series(res, rid, lab, lambda a: a["p_hat"][:, 3]) for rid, lab in runs])
    v1 = res["5.1-unsupervised"].p_true[3]
    ax[0, 0].axhline(v1, color="k", ls="--", lw=1, label=f"v1 = {v1:g} N m s/rad")
    title(ax[0, 0], "Estimate of the viscous friction v1 of joint 1")
    finish(ax[0, 0], ylabel="v1_hat [N m s/rad]")
    legend_below(fig)
    return fig


def _rel_param_error(res, rid):
    r = res[rid]
    return np.linalg.norm(r.arrays["p_hat"] - r.p_true, axis=1) / np.linalg.norm(r.p_true)


def fig_comparators(res):
    """Tracking error and parameter error of the paper's loop and the comparators."""
    fig, ax = figure(2, 2, size=(9, 6.6), sharex=True)
    for col, group in enumerate(("5.1", "5.2")):
        sup = "5.1-supervised-text" if group == "5.1" else "5.2-fixed-period"
        runs = [(f"{group}-unsupervised", "paper, unsupervised"), (sup, "paper, supervised"),
                (f"{group}-craig-gamma-1", "Craig, Gamma = I"),
                (f"{group}-craig", "Craig, scanned gains"),
                (f"{group}-slotine-li", "Slotine-Li"), (f"{group}-ct-true", "CT, true P"),
                (f"{group}-ct-initial", "CT, initial P")]
        draw(ax[0, col], [series(res, rid, lab, lambda a: np.rad2deg(
            np.linalg.norm(a["q_ref"] - a["q"], axis=1)), color=f"C{i}", ls=STYLES[i % 4])
            for i, (rid, lab) in enumerate(runs)], log=True)
        draw(ax[1, col], [series(res, rid, lab, _rel_param_error(res, rid), color=f"C{i}",
                                 ls=STYLES[i % 4])
                          for i, (rid, lab) in enumerate(runs)
                          if not rid.endswith("ct-true")], log=True)
        ax[0, col].set_title(f"Section {group}", fontsize=SMALL_PT + 0.5)
        finish(ax[0, col], xlabel="", ylabel="||e|| [deg]")
        finish(ax[1, col], ylabel="||P_hat - P|| / ||P|| [rel.]")
    title(fig, "The paper's loop and the comparators: tracking error (top), parameter "
               "error (bottom)", width=90)
    legend_below(fig, ncol=3)
    return fig


def _err3(a):
    return np.rad2deg(a["q_ref"][:, 2] - a["q"][:, 2])


def fig_faults(res):
    """Faults and noise: joint-3 error with dropped/NaN readings; Izz_hat under noise.

    The panels show different runs: each has its own legend and its own colours.
    """
    fig, ax = figure(2, 1, size=(7, 7.0))
    draw(ax[0, 0], [series(res, "5.2-adaptive", "no faults", _err3, color="C0", ls="-"),
                    series(res, "5.2-faults", "5 % dropped, 1 % NaN readings", _err3,
                           color="C1", ls="--")])
    a = res["5.2-faults"].arrays
    bad = a["fault"] > 0
    ax[0, 0].plot(a["t"][bad], np.zeros(bad.sum()), "|", color="C3", ms=6,
                  label=f"rejected readings ({int(bad.sum())})")
    ax[0, 0].set_title("(a) paper-5.2, Law 2: readings dropped or NaN", fontsize=SMALL_PT)
    finish(ax[0, 0], ylabel="error of joint 3 [deg]")
    runs = (("5.2-noise-plain", "plain", "C2", "-"),
            ("5.2-noise-dead-zone", "dead zone 1 N m", "C4", "--"),
            ("5.2-noise-projection", "projection onto a box", "C5", "-."))
    curves = []
    for rid, lab, color, ls in runs:
        status = res[rid].status
        end = "" if status == "ok" else f", stopped at t = {res[rid].arrays['t'][-1]:.3g} s"
        curves.append(series(res, rid, lab + end, lambda a: a["p_hat"][:, 2], color=color,
                             ls=ls))
    draw(ax[1, 0], curves)
    izz = res["5.2-noise-plain"].p_true[2]
    ax[1, 0].axhline(izz, color="k", ls=":", lw=1, label=f"Izz = {izz:g} kg m^2")
    ax[1, 0].set_title("(b) paper-5.2-unsupervised, noise on q and qd, differenced "
                       "acceleration", fontsize=SMALL_PT)
    finish(ax[1, 0], ylabel="Izz_hat [kg m^2]")
    for row in range(2):
        legend_under(ax[row, 0])
    title(fig, "Faults and sensor noise")
    return fig


FIGURES = {"fig_periods": fig_periods, "fig_c_whole": fig_c_whole, "fig_lambda": fig_lambda,
           "fig_v1": fig_v1, "fig_comparators": fig_comparators, "fig_faults": fig_faults}
