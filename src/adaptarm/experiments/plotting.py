"""Drawing helpers of the reproduction's figures (matplotlib's object API, no pyplot).

Figures are :class:`matplotlib.figure.Figure` objects: nothing here selects a backend,
so a notebook's stays the user's, and saving works headless. Curves that coincide
exactly are drawn once, their labels joined and marked "identical".
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import numpy as np

#: Line styles of successive curves, so that curves that nearly coincide stay visible.
STYLES = ("-", "--", "-.", ":")
#: The marker appended to the label of curves drawn once for several runs.
IDENTICAL = "(identical)"
#: Resolution of the saved PNGs [dots per inch]; the report shows them at this size.
DPI = 100
#: Font size of legends, panel titles and notes [pt]: 9 pt at :data:`DPI` is 12.5 px,
#: capitals about 9 px high (tick and axis labels keep matplotlib's 10 pt).
SMALL_PT = 9.0


def figure(rows: int = 1, cols: int = 1, *, size=(7.0, 4.0), **kw):
    """A new Figure and its axes array (always 2-D), constrained layout."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False, **kw)
    return fig, axes


def literal(text: str) -> str:
    """``text`` with ``$`` escaped, so matplotlib shows it as written (no mathtext)."""
    return str(text).replace("$", r"\$")


def title(ax_or_fig, text: str, *, width: int = 74, size: float = 10.5) -> None:
    """A title wrapped to ``width`` characters (so it fits the figure), taken literally.

    A newline in ``text`` starts a line of its own (each line is wrapped alone).
    """
    wrapped = "\n".join("\n".join(textwrap.wrap(line, width))
                        for line in literal(text).split("\n"))
    if hasattr(ax_or_fig, "suptitle"):
        ax_or_fig.suptitle(wrapped, fontsize=size)
    else:
        ax_or_fig.set_title(wrapped, fontsize=size)


def same(a, b) -> bool:
    """Equal shapes and values element for element (NaN equal to NaN)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


def group_identical(series):
    """Series whose ``x`` and ``y`` are equal element for element, grouped.

    Parameters
    ----------
    series : list of dict
        Each with ``label``, ``x``, ``y`` (1-D arrays) and optional ``style`` (kwargs).
        Equal means :func:`same` on both ``x`` and ``y``.

    Returns
    -------
    list of (dict, list of str)
        The first series of each group and the labels of all its members, in order.
    """
    groups = []
    for s in series:
        for first, labels in groups:
            if same(first["x"], s["x"]) and same(first["y"], s["y"]):
                labels.append(s["label"])
                break
        else:
            groups.append((s, [s["label"]]))
    return groups


def joined(labels, width: int = 70) -> str:
    """One legend entry for ``labels``: ``"a = b (identical)"`` when there are several.

    Wrapped to ``width`` characters a line.
    """
    text = labels[0] if len(labels) == 1 else " = ".join(labels) + f" {IDENTICAL}"
    return "\n".join(textwrap.wrap(text, width))


def draw(ax, series, *, step: bool = False, log: bool = False) -> list[list[str]]:
    """Draw ``series`` on ``ax``, identical curves once; returns the label groups."""
    auto, styled = 0, []
    for s in series:  # colour and line style by position, the same in every panel
        st = dict(s.get("style", {}))
        if "color" not in st:
            st.setdefault("ls", STYLES[auto % len(STYLES)])
            st["color"] = f"C{auto % 10}"
            auto += 1
        styled.append({**s, "style": st})
    out = []
    for s, labels in group_identical(styled):
        kw = {"lw": 1.3, **s["style"]}
        fn = ax.step if step else (ax.semilogy if log else ax.plot)
        if step:
            kw["where"] = "post"
        fn(s["x"], s["y"], label=literal(joined(labels)), **kw)
        out.append(labels)
    if log and step:
        ax.set_yscale("log")
    return out


def envelope(y, width: int):
    """Running minimum and maximum of ``y`` over ``width`` successive samples (centred).

    The ends repeat the first and last values; a NaN in a window gives NaN there.
    """
    from numpy.lib.stride_tricks import sliding_window_view

    y = np.asarray(y, float)
    pad = width // 2
    windows = sliding_window_view(np.pad(y, (pad, width - 1 - pad), mode="edge"), width)
    return windows.min(axis=1), windows.max(axis=1)


def draw_band(ax, series, *, width: int = 5, log: bool = False) -> list[list[str]]:
    """Draw each of ``series`` as its running range over ``width`` samples.

    For curves that switch from sample to sample: drawn as a line, such a curve fills
    the band it switches across with solid colour and hides the curves under it. Here
    the band's edges (:func:`envelope`) are lines, light shading lies between them,
    and where the curve is smooth the two edges are the curve. Identical series are
    drawn once (as :func:`draw`); colours and line styles are as in :func:`draw`.
    """
    out = []
    for i, (s, labels) in enumerate(group_identical(series)):
        st = {"lw": 1.2, "color": f"C{i % 10}", "ls": STYLES[i % len(STYLES)],
              **s.get("style", {})}
        lo, hi = envelope(s["y"], width)
        ax.fill_between(s["x"], lo, hi, color=st["color"], alpha=0.2, lw=0,
                        zorder=st.get("zorder", 2) - 0.5)
        ax.plot(s["x"], hi, label=literal(joined(labels)), **st)
        ax.plot(s["x"], lo, label="_lower edge", **st)
        out.append(labels)
    if log:
        ax.set_yscale("log")
    return out


def series(res, rid, label, y, **style) -> dict:
    """A curve of run ``rid`` against its sample times: ``y`` is an array or a function."""
    a = res[rid].arrays
    return {"label": label, "x": a["t"], "y": y(a) if callable(y) else y, "style": style}


def finish(ax, *, xlabel="t [s]", ylabel="", legend=False, fontsize=SMALL_PT) -> None:
    """Axis labels and grid; ``legend=True`` adds a legend inside the axes."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=fontsize, loc="best", framealpha=0.85)


def legend_below(fig, *, ncol: int = 1, fontsize: float = SMALL_PT) -> None:
    """One legend for the whole figure, below its axes: every label once, in order."""
    seen = {}
    for ax in fig.axes:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(label, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol,
                   fontsize=fontsize, frameon=False)


def legend_under(ax, *, ncol: int = 2, fontsize: float = SMALL_PT, drop: float = 30.0
                 ) -> None:
    """A legend of ``ax`` alone, under its x label (``drop`` points below the axes).

    For a figure whose panels show different runs: each panel names its own curves.
    """
    from matplotlib.transforms import ScaledTranslation

    if ax.get_legend_handles_labels()[0]:
        shift = ScaledTranslation(0, -drop / 72, ax.figure.dpi_scale_trans)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0),
                  bbox_transform=ax.transAxes + shift, ncol=ncol, fontsize=fontsize,
                  frameon=False)


def plain_ticks(ax) -> None:
    """Plain numbers on both axes (no offset, no scientific notation)."""
    from matplotlib.ticker import ScalarFormatter

    for axis in (ax.xaxis, ax.yaxis):
        fmt = ScalarFormatter(useOffset=False)
        fmt.set_scientific(False)
        axis.set_major_formatter(fmt)


def save(fig, path, **kw) -> Path:
    """``fig.savefig`` into memory, then written atomically; format from the suffix."""
    from adaptarm.fileio import write_bytes

    buf = io.BytesIO()
    fig.savefig(buf, format=Path(path).suffix.lstrip("."), **kw)
    return write_bytes(path, buf.getvalue())
