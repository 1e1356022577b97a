"""``adaptarm sweep-plot``: heat maps, line plots and box plots of a finished sweep.

What is drawn: a heat map of the metric over two grid axes (with more than two, the
two named by ``axes``, averaged over the others and the draws); a line of the
metric's mean over a single grid axis; box plots over the draws (Monte Carlo). Every
label is literal text (no matplotlib mathtext: a ``$`` in a value is a dollar sign).
"""

from __future__ import annotations

from pathlib import Path

LITERAL = {"parse_math": False}


def _heatmap(df, spec, metric: str, a: str, b: str):
    from matplotlib.figure import Figure

    pa, pb = f"param:{a}", f"param:{b}"
    pivot = df.pivot_table(index=pa, columns=pb, values=metric, aggfunc="mean")
    fig = Figure(figsize=(6, 4.5))
    ax = fig.subplots()
    im = ax.imshow(pivot.values, origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(len(pivot.columns)), [str(c) for c in pivot.columns], **LITERAL)
    ax.set_yticks(range(len(pivot.index)), [str(i) for i in pivot.index], **LITERAL)
    others = [g.field for g in spec.grid if g.field not in (a, b)]
    over = f"{spec.draws} draw(s)" + (f" and {', '.join(others)}" if others else "")
    ax.set_xlabel(b, **LITERAL)
    ax.set_ylabel(a, **LITERAL)
    ax.set_title(f"{metric} (mean over {over})", **LITERAL)
    fig.colorbar(im, ax=ax)
    return {f"heatmap_{metric}": fig}


def _line(df, spec, metric: str, a: str):
    from matplotlib.figure import Figure

    mean = df.groupby(f"param:{a}")[metric].mean()
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    ax.plot(range(len(mean)), mean.values, "o-")
    ax.set_xticks(range(len(mean)), [str(v) for v in mean.index], **LITERAL)
    ax.set_xlabel(a, **LITERAL)
    ax.set_ylabel(metric, **LITERAL)
    ax.set_title(f"{metric} (mean over {spec.draws} draw(s))", **LITERAL)
    ax.grid(alpha=0.3)
    return {f"line_{metric}": fig}


def _box(df, spec, metric: str):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    if spec.grid:
        key = f"param:{spec.grid[0].field}"
        groups = [(str(k), g[metric].dropna().values) for k, g in df.groupby(key)]
    else:
        groups = [("all runs", df[metric].dropna().values)]
    ax.boxplot([g for _, g in groups])
    ax.set_xticks(range(1, len(groups) + 1), [k for k, _ in groups], **LITERAL)
    ax.set_ylabel(metric, **LITERAL)
    ax.set_xlabel(spec.grid[0].field if spec.grid else "", **LITERAL)
    ax.set_title(f"{metric}: {len(df)} runs", **LITERAL)
    return {f"box_{metric}": fig}


def plot(out_dir, metric: str = "ise", *, axes: tuple[str, str] | None = None) -> list[Path]:
    """Draw a finished sweep's figures as PNG in its folder; returns their paths.

    Parameters
    ----------
    out_dir : path
        The sweep's folder (``sweep.json``, ``metrics.parquet``).
    metric : str
        A numeric column of metrics.parquet.
    axes : (str, str), optional
        The two grid fields of the heat map when the grid has more than two axes.

    Raises
    ------
    ValueError
        With lines in ``args[0]``: no finished sweep there, an unknown metric or axis,
        more than two grid axes and no ``axes``, or nothing to plot.
    """
    import tomllib

    import pandas as pd

    from adaptarm.fileio import save_figures
    from adaptarm.sweep.runner import sweep_meta
    from adaptarm.sweep.spec import SweepSpec

    out = Path(out_dir)
    meta = sweep_meta(out)
    spec = SweepSpec.model_validate(tomllib.loads(meta["sweep"]))
    try:
        df = pd.read_parquet(out / "metrics.parquet")
    except (OSError, ValueError) as exc:
        raise ValueError([f"DIR {out}: metrics.parquet unreadable ({exc}); rerun the sweep "
                          "to rewrite it"]) from None
    numeric = [c for c in df.columns if c != "run_id" and not c.startswith("param:")
               and pd.api.types.is_numeric_dtype(df[c])]
    if metric not in numeric:
        raise ValueError([f"--metric {metric!r}: not a numeric column; allowed: "
                          f"{', '.join(numeric[:8])}{', ...' if len(numeric) > 8 else ''}"])
    fields = [g.field for g in spec.grid]
    if axes is not None:
        bad = [a for a in axes if a not in fields]
        if bad or len(set(axes)) != 2:
            raise ValueError([f"--axes {','.join(axes)}: allowed: two different grid fields "
                              f"of the sweep ({', '.join(fields) or 'none'})"])
    elif len(fields) > 2:
        raise ValueError([f"DIR {out}: the sweep has {len(fields)} grid axes "
                          f"({', '.join(fields)}); a heat map shows two: pick them with "
                          "--axes FIELD1,FIELD2 (the others are averaged)"])
    figs = {}
    if axes is not None or len(fields) == 2:
        figs.update(_heatmap(df, spec, metric, *(axes or fields)))
    elif len(fields) == 1:
        figs.update(_line(df, spec, metric, fields[0]))
    if spec.random or spec.draws > 1:
        figs.update(_box(df, spec, metric))
    for fig in figs.values():
        fig.tight_layout()
    if not figs:
        raise ValueError([f"DIR {out}: nothing to plot: the sweep has one run (no grid "
                          "axis, no draws)"])
    return save_figures(figs, out, dpi=100)
