"""The page's live plots (Bokeh): one figure a quantity, three runs drawn in each.

Each figure draws the current run ("now", full colour), the previous one ("prev",
faded) and a pinned one ("pin", dotted), from ``ColumnDataSource`` slots named
``<slot>-<figure>`` (what the browser test reads; :class:`RunPlots`). A new result
replaces only one slot's data; the figures stay. The record is thinned to at most
:data:`adaptarm.explore.runner.MAX_POINTS` instants a figure
(:func:`adaptarm.explore.runner.envelope_index`).
"""

from __future__ import annotations

from functools import partial

import numpy as np
from bokeh.models import (
    CDSView,
    ColumnDataSource,
    GlyphRenderer,
    Legend,
    LegendItem,
    Range1d,
    Span,
)
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

from adaptarm.explore.ranges import set_range, span, sticky_range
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
        self.roles = {"a": "now", "b": "now", "pin": "pin"}  # each slot's style
        self.sources = {(slot, key): ColumnDataSource(self._empty(key), name=f"{slot}-{key}")
                        for slot in SLOTS for key in FIGURES}
        self.truth = ColumnDataSource({"t": [], **{f"y{i}": [] for i in range(len(params))}},
                                      name="now-truth")
        self.nowhere = nowhere()  # the legends' swatches' one point, not drawn
        self.renderers = {}  # (slot, key) -> [(renderer, is the reference's), ...]
        self.labels = {}  # (slot, key) -> each renderer's legend label, in that order
        self.filled = dict.fromkeys(SLOTS, False)  # slots that hold a run
        self.hidden = set()  # (key, label) of the curves hidden by a click on the legend
        self.events: list[list[Span]] = []
        self.event_times: list[float] = []
        self.figures = {}  # the figures made so far (figure())
        self.shown = {"now": None, "prev": None, "pin": None}
        self.truth_values = None
        self.x_range = Range1d(0.0, 1.0)
        self.y_ranges = {key: Range1d(0.1, 1.0) if log else Range1d(-1.0, 1.0)
                         for key, (_title, _label, log) in FIGURES.items()}

    def figure(self, key: str):
        """The figure of ``key`` (in :data:`FIGURES`), made at its first call.

        A figure is made when its tab is first shown: the hidden tabs' figures (five
        of the seven, about 0.4 s of Bokeh models) are not made before the first page.
        Made later, it draws the runs already in its sources, in their styles, and
        the events' lines.
        """
        if key not in self.figures:
            title, ylabel, log = FIGURES[key]
            fig = figure(title=title, height=210, sizing_mode="stretch_width", min_width=300,
                         x_axis_label="t [s]", y_axis_label=ylabel, tools=_TOOLS,
                         y_axis_type="log" if log else "linear", x_range=self.x_range,
                         y_range=self.y_ranges[key])
            fig.toolbar.logo = None
            fig.title.text_font_size = "11pt"
            self._glyphs(fig, key)
            if key == "estimates":
                self._truth_glyphs(fig)
            bare(fig)
            self.figures[key] = fig  # its curves drawn in their slots' roles (_glyphs)
            self._event_lines()
        return self.figures[key]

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
        for slot in SLOTS:
            alpha, width, dash = STYLE[self.roles[slot]]
            src = self.sources[(slot, key)]
            drawn, labels = [], []
            for col, label, color in self._curves(key):
                kw = dict(x="t", y=col, source=src, line_color=color, line_alpha=alpha,
                          line_width=width, line_dash=dash)
                r = fig.step(mode="after", **kw) if step else fig.line(**kw)
                drawn.append((r, False))
                labels.append(label)
            if key == "angles":
                for j in range(self.n):
                    r = fig.line(x="t", y=f"r{j}", source=src, line_color=_color(j),
                                 line_alpha=alpha * 0.8, line_width=1.0, line_dash="dashed")
                    drawn.append((r, True))
                    labels.append(f"joint {j + 1}")
            self.renderers[(slot, key)], self.labels[(slot, key)] = drawn, labels
            self._show_slot(slot, key)
        if self._curves(key)[0][1] is None:
            return
        legend = []
        for _col, label, color in self._curves(key):
            # The legend holds a swatch only: a legend is redrawn at any change of what
            # it refers to, so it must not refer to the curves a run restyles and
            # refills. One point, not drawn (NaN): Bokeh draws no swatch for a glyph of
            # no data. Hiding the swatch (a click) hides its curves (on the server).
            swatch = fig.line(x="x", y="y", source=self.nowhere, line_color=color,
                              line_width=1.8, visible=(key, label) not in self.hidden)
            swatch.on_change("visible", partial(self._follow, key, label))
            legend.append(LegendItem(label=label, renderers=[swatch]))
        fig.add_layout(Legend(items=legend, location="top_left", click_policy="hide",
                              orientation="horizontal", label_text_font_size="8pt",
                              glyph_width=16, padding=2, margin=2, border_line_alpha=0),
                       "above")  # off the curves; the figures' widths stay alike

    def _show_slot(self, slot: str, key: str) -> None:
        """The curves of ``slot`` in figure ``key``: drawn if it holds a run, and not hidden.

        An empty slot's curves are not drawn at all: the browser's cost of a figure's
        repaint goes with the number of its curves, empty or not (the pinned slot is
        empty until a run is pinned; a third of the curves).
        """
        for (r, _ref), label in zip(self.renderers[(slot, key)], self.labels[(slot, key)],
                                    strict=True):
            r.visible = self.filled[slot] and (key, label) not in self.hidden

    def _fill(self, slot: str, filled: bool) -> None:
        if self.filled[slot] != filled:
            self.filled[slot] = filled
            for key in self.figures:
                self._show_slot(slot, key)

    def _follow(self, key: str, label: str, _attr, _old, new) -> None:
        """A legend swatch's visibility, given to the curves it names."""
        (self.hidden.discard if new else self.hidden.add)((key, label))
        for slot in SLOTS:
            self._show_slot(slot, key)

    def _truth_glyphs(self, fig) -> None:
        for i in range(len(self.params)):
            fig.step(x="t", y=f"y{i}", source=self.truth, mode="after", line_color="black",
                     line_dash="dashed", line_width=1.2)

    def _restyle(self, slot: str, role: str) -> None:
        """The curves of ``slot`` in the figures made as ``role`` (and later ones too)."""
        self.roles[slot] = role
        alpha, width, _dash = STYLE[role]
        for key in self.figures:
            for r, ref in self.renderers[(slot, key)]:
                r.glyph.line_alpha = alpha * (0.8 if ref else 1.0)
                if not ref:
                    r.glyph.line_width = width

    def push(self, data: dict, result=None) -> None:
        """Draw ``data`` (:func:`figure_data`) as the current run; the last one fades.

        ``result`` (its SimulationResult) gives the estimates' true values and the
        events' lines; the ranges are fitted once, to all of it.
        """
        if result is not None:
            self._truth(result)
        slot = "a" if self.current == "b" else "b"
        for key in FIGURES:
            self.sources[(slot, key)].data = dict(data[key])
        self._restyle(slot, "now")
        self._restyle(self.current, "prev")
        self._fill(slot, True)
        self.current = slot
        self.shown["prev"], self.shown["now"] = self.shown["now"], data
        self._fit()

    def pin(self, data: dict | None) -> None:
        """Draw ``data`` as the pinned run (None: none)."""
        for key in FIGURES:
            self.sources[("pin", key)].data = dict(data[key]) if data else self._empty(key)
        self._fill("pin", data is not None)
        self.shown["pin"] = data
        self._fit()

    def _fit(self) -> None:
        """Each figure's ranges around the runs drawn.

        Set here: the browser's own fitting would paint and lay the figures out a
        second time.
        """
        runs = [d for d in self.shown.values() if d is not None]
        if not runs:
            return
        ends = [float(d["angles"]["t"][-1]) for d in runs if len(d["angles"]["t"])]
        end = max(ends) if ends else 1.0
        set_range(self.x_range, 0.0, end if end > 0 else 1.0)
        for key, (_title, _label, log) in FIGURES.items():
            ys = [np.asarray(v, float).ravel() for d in runs for c, v in d[key].items()
                  if c != "t"]
            if key == "estimates" and self.truth_values is not None:
                ys.append(self.truth_values)
            rng = self.y_ranges[key]
            extent = span(np.concatenate(ys) if ys else np.empty(0), log)
            set_range(rng, *sticky_range((rng.start, rng.end), extent, log))

    def _truth(self, result) -> None:
        """The true values of the current run's estimates, and its events as lines."""
        self.truth.data = truth_data(result)
        self.truth_values = np.array([v for k, col in self.truth.data.items() if k != "t"
                                      for v in col], float)
        self.event_times = [float(ev.time) for ev in result.config.robot.events]
        self._event_lines()

    def _event_lines(self) -> None:
        """One dotted line an event of the current run, in each figure made."""
        times, figs = self.event_times, list(self.figures.values())
        while len(self.events) < len(times):
            self.events.append([])
        for spans in self.events:
            while len(spans) < len(figs):
                span = Span(dimension="height", line_color="gray", line_dash="dotdash",
                            line_width=1, location=0.0)
                figs[len(spans)].add_layout(span)
                spans.append(span)
        for i, spans in enumerate(self.events):
            for span in spans:
                span.visible = i < len(times)
                span.location = times[i] if i < len(times) else 0.0


def nowhere() -> ColumnDataSource:
    """A source of one point that is not drawn (NaN), for the legends' swatches."""
    return ColumnDataSource({"x": [np.nan], "y": [np.nan]})


def bare(fig):
    """``fig``, its curves without the models the page does not use; returns ``fig``.

    Bokeh gives each curve a glyph for a selection and one for a mute, and a view of
    its source of its own: the page selects and mutes nothing, and the curves of one
    source drawn by glyphs of one kind can share its view (all its rows). A quarter
    of the first page's models fewer, which the page's document and the browser's
    build of it cost.
    """
    views = {}
    for r in fig.renderers:
        if isinstance(r, GlyphRenderer):
            r.nonselection_glyph = r.muted_glyph = None
            # (one view a source and kind of glyph: the browser keeps on the view
            # which of the source's points its glyph draws)
            r.view = views.setdefault((id(r.data_source), type(r.glyph)), CDSView())
    return fig
