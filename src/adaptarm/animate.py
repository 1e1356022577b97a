"""Animated drawing of a planar arm following its reference (``adaptarm animate``).

Two runs are drawn side by side on one clock: frame i shows each run at the same time
t_i (its last sample at or before t_i), whatever their periods. Each panel is titled
with the settings in which its run differs from the other. Drawn with matplotlib's
object API (no backend is selected) and written with Pillow, atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def joint_positions(lengths, q):
    """Points of the chain for angles ``q`` (K, n): shape (K, n + 1, 2), base first."""
    phi = np.cumsum(q, axis=-1)
    steps = np.stack([np.cos(phi), np.sin(phi)], axis=-1) * np.asarray(lengths)[:, None]
    zero = np.zeros(q.shape[:-1] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


def _flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        else:
            out[key] = v
    return out


def differences(configs, *, limit: int = 4) -> list[str]:
    """Per config, the settings in which it differs from the others (``"a.b = v"``).

    One per line; ``name`` and ``description`` are left out; at most ``limit`` entries,
    then "...".
    With one config: its name.
    """
    if len(configs) == 1:
        return [configs[0].name]
    flat = [_flat(c.model_dump(exclude={"name", "description"})) for c in configs]
    keys = sorted(set().union(*flat))
    diff = [k for k in keys if len({repr(f.get(k)) for f in flat}) > 1]
    out = []
    for f in flat:
        items = [f"{k} = {f.get(k)!r}".replace("'", "") for k in diff]
        out.append("\n".join(items[:limit] + (["..."] if len(items) > limit else []))
                   or "same settings")
    return out


def frame_times(results, frames: int) -> np.ndarray:
    """``frames`` common instants from 0 to the end of the shorter run [s]."""
    end = min(float(r.arrays["t"][-1]) for r in results)
    return np.linspace(0.0, end, frames)


def _check_out(out, still: bool) -> Path:
    out = Path(out)
    want = ".png" if still else ".gif"
    if out.suffix.lower() != want:
        what = ("a still (one PNG frame, the last)" if still else
                "an animated GIF; for one PNG frame ask for a still")
        raise ValueError(f"--out: {out.name} has suffix {out.suffix or '(none)'!r}; "
                         f"animate writes {what}: allowed suffix {want!r}")
    return out


def _panel(ax, res, title, times):
    from adaptarm.experiments.plotting import literal
    from adaptarm.robots import robot_model

    lengths = robot_model(res.config.robot).lengths
    a = res.arrays
    idx = np.clip(np.searchsorted(a["t"], times, side="right") - 1, 0, len(a["t"]) - 1)
    arm = joint_positions(lengths, a["q"][idx])
    ref = joint_positions(lengths, a["q_ref"][idx])
    err = np.rad2deg(np.abs(a["q_ref"][idx] - a["q"][idx]).max(axis=1))
    ghost, = ax.plot([], [], "o--", color="0.6", lw=2, ms=4, label="reference")
    body, = ax.plot([], [], "o-", color="C0", lw=3, ms=6, label="arm")
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, fontsize=8, va="top")
    ax.set_title(literal(title), fontsize=8)
    ax.legend(loc="lower right", fontsize=7)
    reach = 1.05 * float(np.sum(lengths))
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), aspect="equal", xlabel="x [m]",
           ylabel="y [m]")
    ax.grid(alpha=0.3)
    return ghost, body, label, arm, ref, a["t"][idx], err


def _figure(results, titles, times):
    """The animation's figure at 80 dpi, its axes and one :func:`_panel` per run."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.4 * len(results), 4.8), layout="constrained", dpi=80)
    axes = fig.subplots(1, len(results), squeeze=False)[0]
    panels = [_panel(ax, r, t, times) for ax, r, t in zip(axes, results, titles, strict=True)]
    return fig, axes, panels


def _set_frame(panel, f, times):
    """Put frame ``f``'s arm, reference and label into one panel."""
    ghost, body, label, arm, ref, t, err = panel
    ghost.set_data(ref[f, :, 0], ref[f, :, 1])
    body.set_data(arm[f, :, 0], arm[f, :, 1])
    label.set_text(f"t = {times[f]:.3f} s (sample at {t[f]:.4f} s)\n"
                   f"max |e| = {err[f]:.3f} deg")


def _frames(results, titles, times) -> list:
    """One RGB image a time of ``times``, each the pixels of a full drawing.

    The layout and everything that does not move are drawn once (the arms, their labels
    and the legends above them are "animated": left out of that drawing); each frame
    restores that background and draws the moving artists on it in the full drawing's
    order (tests/test_figures.py compares a frame with a full drawing, pixel for pixel).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig, axes, panels = _figure(results, titles, times)
    canvas = FigureCanvasAgg(fig)
    moving = [[ghost, body, label, ax.get_legend()]
              for ax, (ghost, body, label, *_) in zip(axes, panels, strict=True)]
    for artist in (a for group in moving for a in group):
        artist.set_animated(True)
    canvas.draw()
    fig.set_layout_engine("none")
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for f in range(len(times)):
        canvas.restore_region(background)
        for ax, panel, group in zip(axes, panels, moving, strict=True):
            _set_frame(panel, f, times)
            for artist in group:
                ax.draw_artist(artist)
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())).convert("RGB"))
    return images


def animate(results, out, *, frames: int = 60, fps: int = 15, titles=None,
            still: bool = False) -> Path:
    """Write a GIF of one or two runs side by side, on one clock (or a still PNG).

    Parameters
    ----------
    results : sequence of SimulationResult
        One or two runs (planar arms).
    out : path
        The GIF to write (suffix ``.gif``), or with ``still`` the PNG (``.png``).
    frames, fps : int
        Number of frames over the shorter run, and playback rate.
    titles : sequence of str, optional
        One title per panel (default: what differs between the runs' configs); taken
        literally (``$`` is not mathtext).
    still : bool
        Write one PNG frame, the last, instead of an animation.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        Naming ``--out`` for a suffix that does not match what is written; for not one
        or two runs, or a spatial (URDF) arm.
    """
    from adaptarm.fileio import atomic_path
    from adaptarm.robots import is_urdf

    results = list(results)
    out = _check_out(out, still)
    if not 1 <= len(results) <= 2:
        raise ValueError(f"animate: give one or two runs, got {len(results)}")
    spatial = [r.config.robot.model for r in results if is_urdf(r.config.robot.model)]
    if spatial:
        raise ValueError(f"animate: draws planar arms only; allowed: 'paper-3r' or "
                         f"'planar' runs, not {spatial}")
    titles = list(titles) if titles else differences([r.config for r in results])
    times = frame_times(results, max(frames, 2))
    if still:
        times = times[-1:]
    images = _frames(results, titles, times)
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out) as tmp:
        if still:
            images[0].save(tmp, format="PNG")
        else:
            images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                           duration=int(1000 / fps), loop=0)
    return out
