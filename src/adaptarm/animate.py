"""Animated drawing of a planar arm following its reference (``adaptarm animate``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def joint_positions(lengths, q):
    """Points of the chain for angles ``q`` (K, n): shape (K, n + 1, 2), base first."""
    phi = np.cumsum(q, axis=-1)
    steps = np.stack([np.cos(phi), np.sin(phi)], axis=-1) * np.asarray(lengths)[:, None]
    zero = np.zeros(q.shape[:-1] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def animate(results, out, *, frames: int = 60, fps: int = 15, titles=None) -> Path:
    """Write a GIF of one or two runs side by side (arm, and reference as a ghost).

    Parameters
    ----------
    results : sequence of SimulationResult
        One or two runs (planar arms).
    out : path
        The GIF to write.
    frames, fps : int
        Number of frames over the run, and playback rate.
    titles : sequence of str, optional
        One title per run (default: the run names).

    Returns
    -------
    Path
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    from adaptarm.robots import is_urdf, robot_model

    results = list(results)
    if not 1 <= len(results) <= 2:
        raise ValueError(f"animate: give one or two runs, got {len(results)}")
    spatial = [r.config.robot.model for r in results if is_urdf(r.config.robot.model)]
    if spatial:
        raise ValueError(f"animate: draws planar arms only; allowed: 'paper-3r' or "
                         f"'planar' runs, not {spatial}")
    fig, axes = plt.subplots(1, len(results), figsize=(4.2 * len(results), 4.2), squeeze=False)
    artists = []
    reach = 0.0
    for i, res in enumerate(results):
        cfg = res.config
        lengths = robot_model(cfg.robot).lengths
        reach = max(reach, float(np.sum(lengths)))
        a = res.arrays
        idx = np.linspace(0, len(a["t"]) - 1, frames).astype(int)
        arm = joint_positions(lengths, a["q"][idx])
        ref = joint_positions(lengths, a["q_ref"][idx])
        ax = axes[0, i]
        ghost, = ax.plot([], [], "o--", color="0.6", lw=2, ms=4, label="reference")
        body, = ax.plot([], [], "o-", color="C0", lw=3, ms=6, label="arm")
        label = ax.text(0.02, 0.95, "", transform=ax.transAxes, fontsize=9, va="top")
        ax.set_title((titles[i] if titles else cfg.name), fontsize=9)
        ax.legend(loc="lower right", fontsize=8)
        artists.append((ghost, body, label, arm, ref, a["t"][idx],
                        np.rad2deg(np.abs(a["q_ref"][idx] - a["q"][idx]).max(axis=1))))
    for ax in axes[0]:
        ax.set_xlim(-1.05 * reach, 1.05 * reach)
        ax.set_ylim(-1.05 * reach, 1.05 * reach)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)

    def update(f):
        out_artists = []
        for ghost, body, label, arm, ref, t, err in artists:
            ghost.set_data(ref[f, :, 0], ref[f, :, 1])
            body.set_data(arm[f, :, 0], arm[f, :, 1])
            label.set_text(f"t = {t[f]:.3f} s, max |e| = {err[f]:.3f} deg")
            out_artists += [ghost, body, label]
        return out_artists

    anim = FuncAnimation(fig, update, frames=frames, blit=True)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    anim.save(out, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return out
