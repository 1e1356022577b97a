"""The page's arm: its figure, the clock, the player, and a URDF arm's view sliders.

:class:`ArmView` draws the current run's arm (full colour), the previous one (faded),
the pinned one (dotted) and the reference pose (dashed) at the clock's time, from
``ColumnDataSource`` slots named ``arm-<role>`` (what the browser test reads). The
player moves the clock through the run in :data:`FRAMES` steps, in the browser's own
timer; a URDF arm's azimuth and elevation sliders turn its 3-D stick view
(:class:`adaptarm.explore.arm.ArmDrawing`).
"""

from __future__ import annotations

import html

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Legend, LegendItem
from bokeh.plotting import figure

from adaptarm.explore.plots import STYLE, bare, nowhere

__all__ = ["FRAMES", "ArmView", "named"]

#: The steps of the arm's play through a run.
FRAMES = 100


def named(text: str) -> dict:
    """A widget's caption: Panel's ``label`` where it has one (``name`` is deprecated)."""
    return {"label" if "label" in pn.widgets.TextInput.param else "name": text}


class ArmView:
    """The arm's figure and its controls, for one page.

    Parameters
    ----------
    drawing : ArmDrawing
        The arm's joint positions on the page.
    cfg : Config
        The starting config (its duration and ``t_f`` place the clock).
    """

    def __init__(self, drawing, cfg):
        self.drawing = drawing
        self.results: dict = {}
        end = float(cfg.simulation.duration)
        self.clock = pn.widgets.FloatSlider(**named("arm at t [s]"), start=0.0, end=end,
                                            step=end / 500,
                                            value=min(float(cfg.trajectory.t_f), end),
                                            sizing_mode="stretch_width", css_classes=["clock"])
        self.clock.param.watch(lambda _e: self._redraw(), "value")
        self.player = pn.widgets.Player(start=0, end=FRAMES, value=0, interval=40,
                                        loop_policy="once", show_value=False,
                                        show_loop_controls=False, css_classes=["arm-play"],
                                        visible_buttons=["first", "pause", "play"],
                                        sizing_mode="stretch_width")
        self.player.param.watch(
            lambda e: setattr(self.clock, "value", self.clock.end * e.new / FRAMES), "value")
        self.view = []
        if drawing.urdf:  # a 3-D arm: the view turns
            for i, (label, lo, hi) in enumerate((("view azimuth [deg]", -180, 180),
                                                 ("view elevation [deg]", -90, 90))):
                w = pn.widgets.IntSlider(**named(label), start=lo, end=hi,
                                         value=int(drawing.view[i]),
                                         sizing_mode="stretch_width", css_classes=[f"view-{i}"])
                w.param.watch(self._turn, "value")
                self.view.append(w)
        self.figure = self._figure()
        self.note = pn.pane.HTML(self._caption(), sizing_mode="stretch_width")
        self._ranged = False

    def _figure(self):
        fig = figure(title="the arm (faded: previous run; dotted: pinned)", height=330,
                     width=330, match_aspect=True, tools="pan,wheel_zoom,reset",
                     x_axis_label="[m]")
        fig.toolbar.logo = None
        self.sources = {r: ColumnDataSource({"x": [], "y": []}, name=f"arm-{r}")
                        for r in (*STYLE, "ref")}
        fig.line("x", "y", source=self.sources["ref"], line_color="gray", line_dash="dashed",
                 line_width=2)
        self.poses = {}  # role -> its renderers, drawn while the role holds a run
        for role, (alpha, width, dash) in STYLE.items():
            self.poses[role] = [
                fig.line("x", "y", source=self.sources[role], line_color="#1f77b4",
                         line_alpha=alpha, line_width=width * 2, line_dash=dash,
                         visible=False),
                fig.scatter("x", "y", source=self.sources[role], size=6, color="#1f77b4",
                            alpha=alpha, visible=False)]
        # swatches of their own: a legend that refers to the drawn poses is redrawn at
        # every move of the clock (plots.RunPlots says why)
        swatch = nowhere()
        swatches = [LegendItem(label=label, renderers=[fig.line(
            x="x", y="y", source=swatch, line_color=color, line_dash=dash, line_width=2)])
            for label, color, dash in (("reference", "gray", "dashed"),
                                       ("arm", "#1f77b4", "solid"))]
        fig.add_layout(Legend(items=swatches, location="bottom_right",
                              label_text_font_size="8pt"))
        return bare(fig)

    def _caption(self) -> str:
        return f'<span class="note">{html.escape(self.drawing.caption)}</span>'

    def widgets(self) -> list:
        """The figure and its controls, in the page's order."""
        return [pn.pane.Bokeh(self.figure), self.clock, self.player, *self.view, self.note]

    def draw(self, results: dict) -> None:
        """Draw the runs of ``results`` (role -> SimulationResult or None) at the clock."""
        self.results = results
        self._redraw()

    def _redraw(self) -> None:
        now = self.results.get("now")
        if now is None:
            return
        if not self._ranged:
            idx = np.linspace(0, len(now.t) - 1, 40).astype(int)
            (x0, x1), (y0, y1) = self.drawing.extent(np.concatenate([now.q[idx],
                                                                     now.q_ref[idx]]))
            self.figure.x_range.start, self.figure.x_range.end = x0, x1
            self.figure.y_range.start, self.figure.y_range.end = y0, y1
            self._ranged = True
        t = float(self.clock.value)
        self.clock.end = max(float(now.t[-1]), 1e-9)
        for role in STYLE:
            res = self.results.get(role)
            self.sources[role].data = self._pose(res, "q", t) if res is not None else {
                "x": [], "y": []}
            for r in self.poses[role]:  # an empty role's not drawn (plots.RunPlots)
                r.visible = res is not None
        self.sources["ref"].data = self._pose(now, "q_ref", t)

    def _turn(self, _event) -> None:
        """A view slider moved: the URDF arm seen from there, its ranges fitted again."""
        self.drawing.view = tuple(float(w.value) for w in self.view)
        self.note.object = self._caption()
        self._ranged = False
        self._redraw()

    def _pose(self, res, name: str, t: float) -> dict:
        k = int(np.clip(np.searchsorted(res.t, t, side="right") - 1, 0, len(res.t) - 1))
        pts = self.drawing.points(getattr(res, name)[k])
        return {"x": pts[:, 0].tolist(), "y": pts[:, 1].tolist()}
