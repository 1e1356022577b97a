"""The paper's figures 5-12 (and the 5.2 estimates) drawn from reproduction results.

Each ``fig*`` function takes the ``{run id: SimulationResult}`` dict of
:func:`adaptarm.experiments.paper.run_all` and returns a matplotlib Figure;
:func:`draw_all` writes them as PNG and SVG. Where the paper's text and caption
disagree, both runs are drawn and the legend says which is which.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _deg(x):
    return np.rad2deg(x)


def fig05_theta2(res):
    """Fig. 5: theta_2(t) with and without supervision of c_k."""
    plt = _plt()
    fig, (ax, ax_e) = plt.subplots(2, 1, figsize=(7, 5.6), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 2]})
    a = res["5.1-unsupervised"].arrays
    ax.plot(a["t"], _deg(a["q_ref"][:, 1]), "k--", lw=1, label="reference")
    runs = (("5.1-unsupervised", "-", "unsupervised, c_k = c_0 = 5e6"),
            ("5.1-supervised-text", "-", "supervised, N1 = 3, N2 = 1 (text)"),
            ("5.1-supervised-captions", ":", "supervised, N1 = 5, N2 = 2 (caption)"))
    for rid, style, lab in runs:
        b = res[rid].arrays
        ax.plot(b["t"], _deg(b["q"][:, 1]), style, lw=1.5, label=lab)
        ax_e.plot(b["t"], _deg(b["q_ref"][:, 1] - b["q"][:, 1]), style, lw=1.5, label=lab)
    ax.set(ylabel="theta_2 [deg]",
           title="Fig. 5: angle of joint 2 with and without supervision of c_k")
    ax_e.set(xlabel="t [s]", ylabel="error of joint 2 [deg]")
    for axis in (ax, ax_e):
        axis.legend(fontsize=8)
        axis.grid(alpha=0.3)
    return fig


def _torque(res, joint, num):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for rid, lab in (("5.1-supervised-text", "supervised, N1 = 3, N2 = 1 (text)"),
                     ("5.1-supervised-captions", "supervised, N1 = 5, N2 = 2 (caption)"),
                     ("5.1-unsupervised", "unsupervised (for comparison)")):
        a = res[rid].arrays
        ax.step(a["t"], a["tau"][:, joint], where="post", lw=1, label=lab,
                alpha=0.6 if rid == "5.1-unsupervised" else 1.0)
    ax.set(xlabel="t [s]", ylabel=f"tau_{joint + 1} [N m]",
           title=f"Fig. {num}: torque of joint {joint + 1} under supervision of c_k "
                 "(conditions of Fig. 5)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def fig06_tau1(res):
    """Fig. 6: tau_1(t), supervised."""
    return _torque(res, 0, 6)


def fig07_tau2(res):
    """Fig. 7: tau_2(t), supervised."""
    return _torque(res, 1, 7)


def fig08_c_wfw(res):
    """Fig. 8: c_k and ||W F W^T|| over the window 50-65 (read as samples)."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for rid, lab in (("5.1-supervised-text", "N1 = 3, N2 = 1 (text)"),
                     ("5.1-supervised-captions", "N1 = 5, N2 = 2 (caption)")):
        a = res[rid].arrays
        k = np.arange(len(a["t"]))
        sel = (k >= 50) & (k <= 65)
        axes[0].semilogy(k[sel], a["c"][sel], "o-", ms=3, label=lab)
        axes[1].semilogy(k[sel], a["wfw_norm"][sel], "o-", ms=3, label=lab)
    axes[0].set(ylabel="c_k", title="Fig. 8: (a) c_k, (b) ||W_k F_k W_k^T||, samples 50-65 "
                "(the caption's '50 to 65 secs' read as samples)")
    axes[1].set(xlabel="sample k", ylabel="||W F W^T||")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    return fig


def fig09_m1(res):
    """Fig. 9: m1_hat(t) against m1."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for rid, lab in (("5.1-supervised-text", "supervised, m1_hat(0) = 10 (initial vector)"),
                     ("5.1-supervised-m1-9.2", "supervised, m1_hat(0) = 9.2 (Fig. 9 text)"),
                     ("5.1-unsupervised", "unsupervised, m1_hat(0) = 10")):
        a = res[rid].arrays
        ax.plot(a["t"], a["p_hat"][:, 0], lw=1.3, label=lab)
    ax.axhline(res["5.1-unsupervised"].p_true[0], color="k", ls="--", lw=1, label="m1 = 4.6")
    ax.set(xlabel="t [s]", ylabel="m1_hat [kg]", title="Fig. 9: estimate of m1")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def _joint3(res, runs, title):
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.6))
    ref = res[runs[0][0]].arrays
    axes[0].plot(ref["t"], _deg(ref["q_ref"][:, 2]), "k--", lw=1, label="reference")
    for rid, lab in runs:
        a = res[rid].arrays
        axes[0].plot(a["t"], _deg(a["q"][:, 2]), lw=1.2, label=lab)
        axes[1].plot(np.arange(len(a["t"])), _deg(a["q_ref"][:, 2] - a["q"][:, 2]), lw=1.2,
                     label=lab)
    axes[0].set(xlabel="t [s] (the captions: versus time)", ylabel="theta_3 [deg]",
                title=title)
    axes[1].set(xlabel="sample k (the text: versus number of samples)",
                ylabel="error of joint 3 [deg]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def fig10_theta3_sampling(res):
    """Fig. 10: joint 3 under constant and adaptive sampling (N1 = 3, N2 = 0)."""
    return _joint3(res, [("5.2-fig10-constant", "constant T_0 = 0.6 ms"),
                         ("5.2-fig10-adaptive", "adaptive, Law 2, T in [0.5, 0.7] ms")],
                   "Fig. 10: joint 3, constant vs adaptive sampling, N1 = 3, N2 = 0")


def fig11_horizon_n1(res):
    """Fig. 11: joint 3 for N1 in {0, 1, 6}, N2 = 0, adaptive sampling."""
    return _joint3(res, [(f"5.2-fig11-n1-{n}", f"N1 = {n}, N2 = 0" +
                          (" (unsupervised c_k)" if n == 0 else "")) for n in (0, 1, 6)],
                   "Fig. 11: joint 3, adaptive sampling, correction horizons N1 = 0, 1, 6")


def fig12_horizon_n2(res):
    """Fig. 12: joint 3 for N1 = 5 and N2 in {0, 2, 3}, adaptive sampling."""
    return _joint3(res, [(f"5.2-fig12-n2-{n}", f"N1 = 5, N2 = {n}") for n in (0, 2, 3)],
                   "Fig. 12: joint 3, adaptive sampling, N1 = 5, prediction horizons 0, 2, 3")


def fig_estimates_52(res):
    """Section 5.2's estimates of m2 + m3 and Izz."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for rid, lab in (("5.2-adaptive", "c_k supervised + Law 2"),
                     ("5.2-unsupervised", "unsupervised, constant T_0")):
        a = res[rid].arrays
        axes[0].plot(a["t"], a["p_hat"][:, 1], lw=1.3, label=lab)
        axes[1].plot(a["t"], a["p_hat"][:, 2], lw=1.3, label=lab)
    p = res["5.2-adaptive"].p_true
    axes[0].axhline(p[1], color="k", ls="--", lw=1, label="m2 + m3 = 3.3")
    axes[1].axhline(p[2], color="k", ls="--", lw=1, label="Izz = 0.1")
    axes[0].set(ylabel="(m2 + m3)_hat [kg]", title="Section 5.2: estimates of m2 + m3 and Izz")
    axes[1].set(xlabel="t [s]", ylabel="Izz_hat [kg m^2]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return fig


def fig_laws_periods(res):
    """The period T_k chosen by each of the six laws (section 5.2's supervisor)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.8))
    for i in range(1, 7):
        a = res[f"5.2-law{i}"].arrays
        ax.plot(np.arange(len(a["t"])), a["period"] * 1e3, lw=1, label=f"Law {i}")
    ax.set(xlabel="sample k", ylabel="T_k [ms]", ylim=(0.48, 0.72),
           title="Sampling period chosen by Laws 1-6 (C = 1, joint 3, [0.5, 0.7] ms)")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    return fig


FIGURES = {
    "fig05_theta2": fig05_theta2, "fig06_tau1": fig06_tau1, "fig07_tau2": fig07_tau2,
    "fig08_c_wfw": fig08_c_wfw, "fig09_m1": fig09_m1,
    "fig10_theta3_sampling": fig10_theta3_sampling, "fig11_horizon_n1": fig11_horizon_n1,
    "fig12_horizon_n2": fig12_horizon_n2, "fig_estimates_52": fig_estimates_52,
    "fig_laws_periods": fig_laws_periods,
}


def draw_all(res, out_dir) -> dict:
    """Write every figure as ``<name>.png`` and ``<name>.svg``; returns name -> PNG path."""
    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, fn in FIGURES.items():
        fig = fn(res)
        fig.tight_layout()
        fig.savefig(out / f"{name}.png", dpi=100)
        fig.savefig(out / f"{name}.svg")
        plt.close(fig)
        paths[name] = out / f"{name}.png"
    return paths
