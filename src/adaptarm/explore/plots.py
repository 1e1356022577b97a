"""The page's live plots (Bokeh): one figure a quantity, three runs drawn in each.

Each figure draws the current run ("now", full colour), the previous one ("prev",
faded) and a pinned one ("pin", dotted), from ``ColumnDataSource`` slots named
``<slot>-<figure>`` (what the browser test reads; :class:`RunPlots`). A new result
replaces only one slot's data; the figures stay. The record is thinned to at most
:data:`adaptarm.explore.runner.MAX_POINTS` instants a figure
(:func:`adaptarm.explore.runner.envelope_index`).
"""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, Legend, LegendItem, Span
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

from adaptarm.explore.runner import MAX_POINTS, envelope_index

__all__ = ["FIGURES", "TABS", "RunPlots", "figure_data"]

#: The time figures: key -> (title, y label, log y axis).
FIGURES = {
    "angles": ("joint angles against the reference (dashed)", "q [deg]", False),
    "errors": ("tracking error q_ref - q", "e [deg]", False),
    "torques": ("held torque", "tau [N m]", False),
    "estimates": ("estimates against the truth (black dashed)", "P_hat [SI]", False),
    "c": ("c_k, the estimator's free parameter", "c_k", True),
    "lam": ("lambda_k, the forgetting factor", "lambda_k", False),
    "period": ("T_k, the sampling period", "T_k [ms]", False),
}

#: The page's tabs of time figures: title -> columns of figure keys. Only the shown
#: tab is in the browser, so a run repaints its figures only; the first is shown.
TABS = {
    "angles and errors": (("angles",), ("errors",)),
    "torques and estimates": (("torques",), ("estimates",)),
    "c_k, lambda_k, T_k": (("c", "lam"), ("period",)),
}

#: The data slots of each figure (:class:`RunPlots`).
SLOTS = ("a", "b", "pin")

#: How each run is drawn: alpha, line width, dash.
STYLE = {"now": (1.0, 1.8, "solid"), "prev": (0.22, 1.6, "solid"),
         "pin": (0.75, 1.4, "dotted")}

_TOOLS = "xpan,xwheel_zoom,box_zoom,reset,save"


def _color(j: int) -> str:
    return Category10_10[j % 10]


def _columns(result) -> dict[str, dict[str, np.ndarray]]:
    """Every figure's columns for one result, unthinned."""
    a = result.arrays
    t = a["t"]
    q, ref = np.rad2deg(a["q"]), np.rad2deg(a["q_ref"])
    cols = {"angles": {"t": t, **{f"q{j}": q[:, j] for j in range(q.shape[1])},
                       **{f"r{j}": ref[:, j] for j in range(q.shape[1])}},
            "errors": {"t": t, **{f"y{j}": ref[:, j] - q[:, j] for j in range(q.shape[1])}},
            "torques": {"t": t, **{f"y{j}": a["tau"][:, j] for j in range(q.shape[1])}},
            "estimates": {"t": t, **{f"y{i}": a["p_hat"][:, i]
                                     for i in range(a["p_hat"].shape[1])}}}
    c = np.where(a["c"] > 0, a["c"], np.nan)
    cols["c"] = {"t": t, "y0": c}
    cols["lam"] = {"t": t, "y0": a["lam"]}
    cols["period"] = {"t": t, "y0": a["period"] * 1e3}
    return cols


def figure_data(result, limit: int = MAX_POINTS) -> dict[str, dict[str, np.ndarray]]:
    """Each figure's source data for ``result``, thinned to about ``limit`` instants."""
    out = {}
    for key, cols in _columns(result).items():
        ys = np.column_stack([v for k, v in cols.items() if k != "t"])
        idx = envelope_index(ys, limit)
        # float32 is finer than the screen, half the bytes sent
        out[key] = {k: np.asarray(v, np.float32)[idx] for k, v in cols.items()}
    return out


def truth_data(result) -> dict[str, list]:
    """The true values of the estimates as steps: ``t`` and ``y<i>`` (events included)."""
    steps = result.truth_steps()
    end = float(result.arrays["t"][-1]) if len(result.arrays["t"]) else 0.0
    t = [s[0] for s in steps] + [max(end, steps[-1][0])]
    vals = [s[1] for s in steps] + [steps[-1][1]]
    return {"t": t, **{f"y{i}": [float(v[i]) for v in vals]
                       for i in range(len(result.param_names))}}


class RunPlots:
    """The time figures for an arm of ``n`` joints and estimates named ``params``.

    Two slots, ``a`` and ``b``, hold the current run and the previous one: a new run's
    data goes into the slot of the run before the previous (sent to the browser once),
    and the two slots swap styles (a few properties), so that the previous run is
    never sent again. ``pin`` holds the pinned run.

    Parameters
    ----------
    n : int
        Joints.
    params : tuple of str
        The estimated parameters' names.
    """

    def __init__(self, n: int, params: tuple):
        self.n, self.params = n, tuple(params)
        self.current = "b"  # the first push goes into "a"
        self.sources = {(slot, key): ColumnDataSource(self._empty(key), name=f"{slot}-{key}")
                        for slot in SLOTS for key in FIGURES}
        self.truth = ColumnDataSource({"t": [], **{f"y{i}": [] for i in range(len(params))}},
                                      name="now-truth")
        self.renderers = {}
        self.events: list[list[Span]] = []
        self.figures = {}
        shared = None
        for key, (title, ylabel, log) in FIGURES.items():
            fig = figure(title=title, height=210, sizing_mode="stretch_width", min_width=300,
                         x_axis_label="t [s]", y_axis_label=ylabel, tools=_TOOLS,
                         y_axis_type="log" if log else "linear",
                         **({"x_range": shared} if shared is not None else {}))
            shared = shared or fig.x_range
            fig.toolbar.logo = None
            fig.title.text_font_size = "11pt"
            self._glyphs(fig, key)
            self.figures[key] = fig
        self._truth_glyphs(self.figures["estimates"])

    def _curves(self, key: str) -> list[tuple[str, str, str]]:
        """(column, legend label, colour) of each curve of a figure."""
        if key == "angles":
            return [(f"q{j}", f"joint {j + 1}", _color(j)) for j in range(self.n)]
        if key in ("errors", "torques"):
            return [(f"y{j}", f"joint {j + 1}", _color(j)) for j in range(self.n)]
        if key == "estimates":
            return [(f"y{i}", name, _color(i)) for i, name in enumerate(self.params)]
        return [("y0", None, _color(0))]

    def _empty(self, key: str) -> dict:
        """A source's columns, empty (no run drawn)."""
        cols = [c for c, _, _ in self._curves(key)]
        if key == "angles":
            cols += [f"r{j}" for j in range(self.n)]
        return {"t": [], **{c: [] for c in cols}}

    def _glyphs(self, fig, key: str) -> None:
        step = key in ("torques", "period", "c", "lam")
        items = {}
        for slot in SLOTS:
            alpha, width, dash = STYLE["pin" if slot == "pin" else "now"]
            src = self.sources[(slot, key)]
            drawn = []
            for col, label, color in self._curves(key):
                kw = dict(x="t", y=col, source=src, line_color=color, line_alpha=alpha,
                          line_width=width, line_dash=dash)
                r = fig.step(mode="after", **kw) if step else fig.line(**kw)
                drawn.append((r, False))
                items.setdefault(label, []).append(r)
            if key == "angles":
                for j in range(self.n):
                    r = fig.line(x="t", y=f"r{j}", source=src, line_color=_color(j),
                                 line_alpha=alpha * 0.8, line_width=1.0, line_dash="dashed")
                    drawn.append((r, True))
                    items[f"joint {j + 1}"].append(r)
            self.renderers[(slot, key)] = drawn
        if self._curves(key)[0][1] is None:
            return
        legend = []
        for _col, label, color in self._curves(key):  # a swatch that keeps its colour
            swatch = fig.line(x=[], y=[], line_color=color, line_width=1.8)
            legend.append(LegendItem(label=label, renderers=[swatch, *items[label]]))
        fig.add_layout(Legend(items=legend, location="top_left", click_policy="hide",
                              orientation="horizontal", label_text_font_size="8pt",
                              glyph_width=16, padding=2, margin=2, border_line_alpha=0),
                       "above")  # off the curves; the figures' widths stay alike

    def _truth_glyphs(self, fig) -> None:
        for i in range(len(self.params)):
            fig.step(x="t", y=f"y{i}", source=self.truth, mode="after", line_color="black",
                     line_dash="dashed", line_width=1.2)

    def _restyle(self, slot: str, role: str) -> None:
        alpha, width, _dash = STYLE[role]
        for key in FIGURES:
            for r, ref in self.renderers[(slot, key)]:
                r.glyph.line_alpha = alpha * (0.8 if ref else 1.0)
                if not ref:
                    r.glyph.line_width = width

    def push(self, data: dict) -> None:
        """Draw ``data`` (:func:`figure_data`) as the current run; the last one fades."""
        slot = "a" if self.current == "b" else "b"
        for key in FIGURES:
            self.sources[(slot, key)].data = dict(data[key])
        self._restyle(slot, "now")
        self._restyle(self.current, "prev")
        self.current = slot

    def pin(self, data: dict | None) -> None:
        """Draw ``data`` as the pinned run (None: none)."""
        for key in FIGURES:
            self.sources[("pin", key)].data = dict(data[key]) if data else self._empty(key)

    def show_truth(self, result) -> None:
        """The true values of the current run's estimates, and its events as lines."""
        self.truth.data = truth_data(result)
        times = [float(ev.time) for ev in result.config.robot.events]
        while len(self.events) < len(times):  # one dotted line an event, each figure
            spans = [Span(dimension="height", line_color="gray", line_dash="dotdash",
                          line_width=1, location=0.0) for _ in self.figures]
            for fig, span in zip(self.figures.values(), spans, strict=True):
                fig.add_layout(span)
            self.events.append(spans)
        for i, spans in enumerate(self.events):
            for span in spans:
                span.visible = i < len(times)
                span.location = times[i] if i < len(times) else 0.0
