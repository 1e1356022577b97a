"""The quick figures of one run (:meth:`adaptarm.results.SimulationResult.plot`)."""

from __future__ import annotations

import numpy as np


def _panels(rows: int, height: float):
    """A figure of ``rows`` panels sharing the time axis, 7 in wide.

    Margins fixed in inches (room for 7-character tick labels and a label): a
    constrained layout measured every text twice a figure, half of the plots' time.
    """
    from matplotlib.figure import Figure

    w, h = 7.0, height * rows + 1
    fig = Figure(figsize=(w, h))
    fig.subplots_adjust(left=0.95 / w, right=1 - 0.2 / w, top=1 - 0.4 / h, bottom=0.5 / h,
                        hspace=0.12)
    return fig, fig.subplots(rows, 1, sharex=True, squeeze=False)


def run_figures(result) -> dict:
    """Angles vs reference, errors, torques, estimates and the supervisor's signals.

    Parameters
    ----------
    result : SimulationResult
        A run with its full record.

    Returns
    -------
    dict of str to matplotlib Figure
        Keys ``angles``, ``errors``, ``torques``, ``estimates``, ``supervisor``.
    """
    from adaptarm.units import param_unit

    a = result.arrays
    t = a["t"]
    n = a["q"].shape[1]
    name = str(result.config.name).replace("$", r"\$")

    figs = {}
    for key, title in (("angles", "joint angles [deg]"), ("errors", "tracking error [deg]"),
                       ("torques", "held torque [N m]")):
        fig, axes = _panels(n, 1.8)
        for j in range(n):
            ax = axes[j, 0]
            if key == "angles":
                ax.plot(t, np.rad2deg(a["q_ref"][:, j]), "k--", lw=1, label="reference")
                ax.plot(t, np.rad2deg(a["q"][:, j]), lw=1.2, label="measured")
            elif key == "errors":
                ax.plot(t, np.rad2deg(a["q_ref"][:, j] - a["q"][:, j]), lw=1.2)
            else:
                ax.step(t, a["tau"][:, j], where="post", lw=1)
            ax.set_ylabel(f"joint {j + 1}")
            ax.grid(alpha=0.3)
        axes[0, 0].set_title(f"{name}: {title}")
        if key == "angles":
            axes[0, 0].legend(loc="best", fontsize=8)
        axes[-1, 0].set_xlabel("t [s]")
        figs[key] = fig
    r = len(result.param_names)
    fig, axes = _panels(r, 1.6)
    steps = result.truth_steps()
    edges = [s[0] for s in steps[1:]] + [float(t[-1]) if len(t) else 0.0]
    for i, pname in enumerate(result.param_names):
        ax = axes[i, 0]
        ax.plot(t, a["p_hat"][:, i], lw=1.2, label="estimate")
        for (t0, vals), t1 in zip(steps, edges, strict=True):
            ax.plot([t0, max(t1, t0)], [vals[i]] * 2, color="k", ls="--", lw=1,
                    label="true" if t0 == 0.0 else None)
        ax.set_ylabel(f"{pname} [{param_unit(pname)}]".replace("$", r"\$"))
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(f"{name}: parameter estimates")
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    figs["estimates"] = fig
    fig, axes = _panels(4, 1.5)
    for ax, (key, label, scale) in zip(axes[:, 0], (
            ("period", "T_k [ms]", 1e3), ("c", "c_k", 0), ("lam", "lambda_k", 1),
            ("wfw_norm", "||W F W^T||", 0)), strict=True):  # scale 0: log axis
        ax.step(t, a[key] * (scale or 1.0), where="post", lw=1)
        ax.set(ylabel=label, yscale="log" if not scale and np.nanmin(
            a[key], initial=np.inf) > 0 else "linear")
        ax.grid(alpha=0.3, which="both")
    axes[0, 0].set_title(f"{name}: sampling period and the estimator's free parameters")
    axes[-1, 0].set_xlabel("t [s]")
    figs["supervisor"] = fig
    return figs


def excitation_figure(excitation):
    """An excitation over one period (angles, rates, accelerations) and cond(W) compared.

    ``excitation``: an :class:`adaptarm.excite.Excitation`; the rate and acceleration
    limits it kept within drawn dotted.
    """
    from matplotlib.figure import Figure

    from adaptarm.references import sample_reference

    ref = excitation.reference()
    t = np.linspace(0.0, ref.t_f, 1000)
    q, qd, qdd = (np.rad2deg(v) for v in sample_reference(ref, t))
    n = q.shape[1]
    fig = Figure(figsize=(11, 6.5))
    fig.subplots_adjust(left=0.07, right=0.98, top=0.88, bottom=0.1, wspace=0.3, hspace=0.15)
    grid = fig.add_gridspec(3, 2, width_ratios=(2.2, 1))
    axes = [fig.add_subplot(grid[i, 0]) for i in range(3)]
    for ax, values, label, bound in zip(
            axes, (q, qd, qdd), ("angle [deg]", "rate [deg/s]", "accel. [deg/s^2]"),
            (None, excitation.rate_limit, excitation.acceleration_limit), strict=True):
        for j in range(n):
            line, = ax.plot(t, values[:, j], lw=1.2, label=f"joint {j + 1}")
            if bound is not None and np.isfinite(bound[j]):
                for sign in (-1, 1):
                    ax.axhline(sign * np.rad2deg(bound[j]), color=line.get_color(),
                               ls=":", lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("t [s] (one period)")
    axes[0].legend(ncol=min(n, 7), fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0),
                   frameon=False)  # above the panel: no curve under it
    bars = fig.add_subplot(grid[:, 1])
    names = ("designed", "random,\none\nfactor", "random,\nfull\nrange", "config's\nmotion")
    values = (excitation.condition, excitation.random_condition,
              excitation.full_range_condition, excitation.own_condition)
    shown = [v if np.isfinite(v) else np.nan for v in values]
    bars.bar(range(4), shown, color=("tab:green", "tab:gray", "tab:gray", "tab:red"))
    bars.set_yscale("log")
    bars.set_xticks(range(4), names, fontsize=9)
    for i, v in enumerate(values):
        bars.annotate(f"{v:.3g}", (i, shown[i] if np.isfinite(shown[i]) else 1.0),
                      ha="center", va="bottom", fontsize=9)
    bars.set_ylabel("cond(W) over one period (log)")
    bars.grid(alpha=0.3, axis="y")
    fig.suptitle(f"Fourier excitation, {excitation.a.shape[1]} harmonics at "
                 f"{excitation.base_frequency:g} Hz ({excitation.criterion})")
    return fig
