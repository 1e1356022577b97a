"""The explorer's page (Panel): controls on the left, the live results on the right.

One :class:`Explorer` a browser session. A control's change rebuilds the config from
the one the page was started with and every control's value
(:func:`adaptarm.explore.controls.apply_changes`); a config the schema refuses shows
its messages beside the control they name and runs nothing; an accepted one goes to
the session's :class:`~adaptarm.explore.runner.LatestRunner`, which runs
:func:`adaptarm.simulate` off the page's thread. Only the latest result is drawn; the
one before it stays, faded; "pin" keeps the current run, dotted, until unpinned.
"""

from __future__ import annotations

import html
import threading
from functools import partial
from pathlib import Path

import panel as pn

from adaptarm.explore.arm import ArmDrawing
from adaptarm.explore.arm_view import ArmView
from adaptarm.explore.arm_view import named as _named
from adaptarm.explore.cards import Cards
from adaptarm.explore.controls import (
    Control,
    Refused,
    apply_changes,
    control_specs,
    parse_value,
    placed,
)
from adaptarm.explore.plots import FIGURES, TABS, RunPlots, figure_data
from adaptarm.explore.runner import LatestRunner, Superseded
from adaptarm.explore.saving import save_config, save_figures
from adaptarm.explore.table import metrics_html

__all__ = ["CSS", "Explorer", "SAY_RUNNING_MS"]

#: A run not drawn this long (ms) after its change is said to be running.
SAY_RUNNING_MS = 250

CSS = """
table.metrics {border-collapse: collapse; font-size: 13px; width: 100%;}
table.metrics th, table.metrics td {padding: 2px 8px; border-bottom: 1px solid #e4e4e4;
  text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap;}
table.metrics th:first-child {text-align: left; font-weight: normal; color: #333;}
table.metrics thead th {font-weight: 600; border-bottom: 2px solid #bbb;}
td[data-run="prev"] {color: #999;}
div[data-refusal] {color: #b00020; font-size: 12px; margin: -6px 0 4px 0;}
.status {font-size: 13px;} .status.bad {color: #b00020;}
.note {color: #555; font-size: 12px;}
"""


def _work(job, stale=lambda: False):
    """The worker's job: run a config, thin its record, compute its metrics.

    The run stops part way (:class:`~adaptarm.explore.runner.Superseded`) once
    ``stale()`` is true: a newer change came while it ran.
    """
    from adaptarm import simulate

    def progress(_done, _total):
        if stale():
            raise Superseded

    result = simulate(job, progress=progress)
    return result, figure_data(result), dict(result.metrics)


class Explorer:
    """The page of one session, for the config it starts from.

    Parameters
    ----------
    cfg : Config
        The starting config (a scenario's, a file's).
    out : path
        Folder the save buttons write into.
    """

    def __init__(self, cfg, out):
        from adaptarm.build import build_robot

        self.base, self.cfg, self.out = cfg, cfg, Path(out)
        self.doc = None  # the session's document, given by attach()
        self._early = None  # a result that came before the page had its document
        self._drawn = 0  # the token of the run drawn last
        self._follow = {}  # key -> (control, value): changes the controls follow (_tidy)
        self._lock = threading.Lock()
        self.runner = LatestRunner(_work, self._done)
        self.values: dict = {}
        self.controls = control_specs(cfg)
        self.results = {"now": None, "prev": None, "pin": None}
        self.data = {"now": None, "prev": None, "pin": None}
        self.metrics = {"now": None, "prev": None, "pin": None}
        rob = build_robot(cfg.robot)
        self.plots = RunPlots(rob.n_joints, rob.unknown)
        self._build_widgets()
        self.arm = ArmView(ArmDrawing(rob.arm), cfg)
        self.layout = self._layout()
        self._say("running ...")
        # the first run once the page is built (beside it, the two would share the
        # interpreter): it runs while the browser loads the page's scripts, and is
        # drawn into the document the browser then pulls, or sent when it ends
        self.runner.submit(cfg)

    # --- widgets -------------------------------------------------------------------
    def _build_widgets(self) -> None:
        self.side = Cards(self.controls, self._changed, CSS)
        # the controls' widgets, sliders and refusal panes, by field key
        self.widgets, self.sliders = self.side.widgets, self.side.sliders
        self.refusals, self.cards = self.side.refusals, self.side.cards
        self.status = pn.pane.HTML("", css_classes=["status-pane"], stylesheets=[CSS],
                                   sizing_mode="stretch_width")
        self.table = pn.pane.HTML(metrics_html(self.metrics), css_classes=["metrics-pane"],
                                  stylesheets=[CSS],
                                  sizing_mode="stretch_width")
        self.pin = pn.widgets.Button(**_named("pin this run"), **_primary(),
                                     css_classes=["pin"])
        self.unpin = pn.widgets.Button(**_named("unpin"), css_classes=["unpin"], disabled=True)
        self.folder = pn.widgets.TextInput(**_named("save into folder"), value=str(self.out),
                                           sizing_mode="stretch_width")
        self.save_cfg = pn.widgets.Button(**_named("save config"), css_classes=["save-config"])
        self.save_figs = pn.widgets.Button(**_named("save figures"), css_classes=["save-figures"])
        self.saved = pn.pane.HTML("", css_classes=["note", "saved"], stylesheets=[CSS],
                                  sizing_mode="stretch_width")
        self.pin.on_click(self._pin)
        self.unpin.on_click(self._unpin)
        self.save_cfg.on_click(self._save_config)
        self.save_figs.on_click(self._save_figures)

    def _layout(self):
        side = pn.Column(*self.cards.values(), pn.Row(self.pin, self.unpin), self.folder,
                         pn.Row(self.save_cfg, self.save_figs), self.saved, width=340,
                         scroll=True, styles={"max-height": "100vh", "position": "sticky",
                                              "top": "0"})
        # one pane a figure, in FIGURES' order; the tabs are dynamic: a hidden tab's
        # figures are not in the browser, so a new run repaints only the shown ones,
        # and they are made when their tab is first opened (_place_figures)
        self.time_panes = [pn.pane.Bokeh(None, sizing_mode="stretch_width")
                           for _ in FIGURES]
        pane = dict(zip(FIGURES, self.time_panes, strict=True))
        self.tabs = pn.Tabs(*[(title, pn.Row(*[pn.Column(*[pane[k] for k in col],
                                                         sizing_mode="stretch_width")
                                               for col in cols], sizing_mode="stretch_width"))
                              for title, cols in TABS.items()],
                            dynamic=True, sizing_mode="stretch_width", css_classes=["plot-tabs"])
        self.opened_tabs = {0}  # the tabs shown so far: their figures are made
        self._place_figures()
        self.tabs.param.watch(self._opened, "active")
        header = pn.pane.HTML(
            f"<h2 style='margin:4px 0'>adaptarm explore: {html.escape(self.base.name)}</h2>"
            f"<div class='note'>{html.escape(self.base.description)}</div>",
            sizing_mode="stretch_width")
        top = pn.Row(pn.Column(header, self.status, self.table, sizing_mode="stretch_width"),
                     pn.Column(*self.arm.widgets(),
                               width=350), sizing_mode="stretch_width")
        main = pn.Column(top, pn.pane.HTML("<span class='note'>full colour: this run; "
                                           "faded: the previous run; dotted: the pinned run. "
                                           "Click a legend entry to hide its curve.</span>"),
                         self.tabs, sizing_mode="stretch_width")
        return pn.Row(side, main, sizing_mode="stretch_width", stylesheets=[CSS])

    def _place_figures(self) -> None:
        """Each opened tab's figures into their panes (made now if new)."""
        keys = {k for i, cols in enumerate(TABS.values()) if i in self.opened_tabs
                for col in cols for k in col}
        for pane, key in zip(self.time_panes, FIGURES, strict=True):
            if key in keys and pane.object is not self.plots.figure(key):
                pane.object = self.plots.figure(key)

    def _opened(self, event) -> None:
        """A tab shown: its figures made and placed, with the runs drawn so far."""
        if event.new not in self.opened_tabs:
            self.opened_tabs.add(event.new)
            self._place_figures()

    # --- changes -------------------------------------------------------------------
    def _changed(self, c: Control, event) -> None:
        """A control's new value: run the config it makes, or show why it is refused.

        A run is all the change does at once: the controls follow it (its slider, the
        refusals cleared) with the run's drawings, in their message (:meth:`_tidy`).
        A message sent now, while the server still writes its reply to the browser's
        change, would wait for that write and then delay the run's own messages.
        """
        self.values[c.key] = parse_value(c, event.new)
        if self.sliders.setting:  # a slider moved stays where the hand put it
            self._follow.pop(c.key, None)
        else:
            self._follow[c.key] = (c, self.values[c.key])
        found = apply_changes(self.base, self.values)
        if not isinstance(found, Refused):
            self._submit(found)
            return
        self.runner.cancel()
        with pn.io.hold(self.doc):
            self._tidy()
            self.side.refuse(placed(found.lines, list(self.widgets), c.key))
            self._say("refused by the config, nothing runs: " + "; ".join(found.lines),
                      bad=True)

    def _tidy(self) -> None:
        """The controls follow the changes made: sliders at their fields' values, no refusal."""
        follow, self._follow = self._follow, {}
        for c, value in follow.values():
            self.sliders.follow(c, value)
        self.side.clear()

    def _say(self, line: str, *, notes=(), bad: bool = False) -> None:
        """The status line (red when ``bad``), each note on a line of its own."""
        body = html.escape(line) + "".join(f"<br>note: {html.escape(n)}" for n in notes)
        self.status.object = f'<div class="status{" bad" if bad else ""}">{body}</div>'

    def _submit(self, cfg) -> None:
        """Run ``cfg``; "running ..." is said if it is not drawn :data:`SAY_RUNNING_MS` after.

        A run of the paper's arm is drawn before: the message, and the browser's
        drawing of it, would only delay its plots.
        """
        self.cfg = cfg
        token = self.runner.submit(cfg)
        if self.doc is not None and self.doc.session_context is not None:
            self.doc.add_timeout_callback(partial(self._running, token), SAY_RUNNING_MS)
        else:
            self._running(token)

    def _running(self, token: int) -> None:
        """The run of ``token`` not drawn yet: the controls follow, "running ..." is said.

        Nothing if a newer change came since (it shows what it is, a refusal too) or
        the run is drawn already.
        """
        if token != self.runner.latest or token == self._drawn:
            return
        with pn.io.hold(self.doc):
            self._tidy()
            self._say("running ...")

    def attach(self, doc) -> None:
        """Give the page its browser session's document (every page is built without).

        A run that ended before (the first run, when the page was built ahead of
        its browser by :func:`adaptarm.explore.serve.make_server`) is drawn now,
        into the page the browser receives first; one that ends later is drawn into
        the document before the browser pulls it, or sent to it.
        """
        with self._lock:
            early, self._early = self._early, None
            if early is not None:
                self._show(*early)
            self.doc = doc
        if doc is not None and doc.session_context is not None:
            doc.add_next_tick_callback(self._settle)
            pn.state.onload(self.place_sliders)

    def place_sliders(self) -> None:
        """Put each number's slider under its field: once the browser has drawn the page.

        The sliders are a third of the page's widgets, and drawing them took the
        browser about as long as the rest of the page: the first run's plots and
        metrics come first, the sliders a moment after (``pn.state.onload``: the
        browser's "document ready").
        """
        with pn.io.hold(self.doc):
            self.side.place_sliders()

    def _settle(self) -> None:
        """Render the text panes once more, as the session begins.

        Panel gives an HTML pane new style-sheet models at its first update in a
        session, and Bokeh then walks every model of the document again (about 0.2 s
        a pane on the UR5's page). Done here, while the browser loads its scripts,
        rather than in the first change's reply.
        """
        with self.doc.models.freeze():
            for pane in (self.status, self.table):
                pane.param.trigger("object")

    def _done(self, token, result, seconds) -> None:
        """On the worker thread: hand the result to the page's thread.

        Kept for :meth:`attach` while the page has no document.
        """
        with self._lock:
            if self.doc is None:
                self._early = (token, result, seconds)
                return
            doc = self.doc
        doc.add_next_tick_callback(partial(self._show, token, result, seconds))

    def _show(self, token, result, seconds) -> None:
        if token != self.runner.latest:
            return  # superseded while it waited
        self._draw(token, result, seconds)

    def _draw(self, token, result, seconds) -> None:
        self._drawn = token  # shown, its failure too: no "running ..." over it
        if isinstance(result, Exception):
            with pn.io.hold(self.doc):
                self._tidy()
                self._say(f"the run failed: {result}", bad=True)
            return
        res, data, metrics = result
        if tuple(res.param_names) != self.plots.params:
            self._new_plots(res)
        for key in ("results", "data", "metrics"):
            d = getattr(self, key)
            d["prev"] = d["now"]
        self.results["now"], self.data["now"], self.metrics["now"] = res, data, metrics
        self.table.object = metrics_html(self.metrics)  # the numbers first, then
        with pn.io.hold(self.doc):  # the drawings and the status: one message
            self.plots.push(data, res)
            self.arm.draw(self.results)
            self._tidy()
            self._say(f"run {token}: {metrics['status']}, {metrics['n_samples']} samples, "
                      f"simulated in {seconds * 1e3:.0f} ms ({res.engine}); "
                      f"{self.runner.superseded} runs superseded so far",
                      notes=res.warnings, bad=metrics["status"] != "ok")

    def _new_plots(self, res) -> None:
        """New figures for a new set of estimates; the other runs' curves are dropped."""
        self.plots = RunPlots(res.q.shape[1], tuple(res.param_names))
        self._place_figures()
        for role in ("prev", "pin", "now"):
            self.results[role] = self.data[role] = self.metrics[role] = None
        self.unpin.disabled = True

    # --- buttons -------------------------------------------------------------------
    def _pin(self, _event) -> None:
        if self.results["now"] is None:
            return
        self.results["pin"], self.data["pin"] = self.results["now"], self.data["now"]
        self.metrics["pin"] = self.metrics["now"]
        self.plots.pin(self.data["pin"])
        self.table.object = metrics_html(self.metrics)
        self.unpin.disabled = False
        self.arm.draw(self.results)

    def _unpin(self, _event) -> None:
        self.results["pin"] = self.data["pin"] = self.metrics["pin"] = None
        self.plots.pin(None)
        self.table.object = metrics_html(self.metrics)
        self.unpin.disabled = True
        self.arm.draw(self.results)

    def _refused_now(self) -> bool:
        """Whether the controls hold a value the config refuses, said on the page.

        The view is then the last valid run's, not the controls': nothing is saved.
        """
        if isinstance(apply_changes(self.base, self.values), Refused):
            self.saved.object = ("not saved: a control holds a value the config refuses "
                                 "(its message is beside it); the plots are the last valid "
                                 "run's")
            return True
        return False

    def _save_config(self, _event) -> None:
        if self._refused_now():
            return
        try:
            path = save_config(self.cfg, self.folder.value)
        except OSError as exc:
            self.saved.object = f"not saved: {html.escape(str(exc))}"
            return
        self.saved.object = (f"wrote {html.escape(str(path))}; <code>adaptarm run "
                             f"{html.escape(str(path))}</code> reruns it")

    def _save_figures(self, _event) -> None:
        if self._refused_now():
            return
        res = self.results["now"]
        if res is None or res.config != self.cfg.resolved():
            self.saved.object = "no figures: the current config has not run yet"
            return
        try:
            paths = save_figures(res, self.folder.value)
        except OSError as exc:
            self.saved.object = f"not saved: {html.escape(str(exc))}"
            return
        self.saved.object = (f"wrote {len(paths)} files (PNG and SVG) into "
                             f"{html.escape(str(paths[0].parent))}")

    def close(self) -> None:
        """Stop the session's worker."""
        self.runner.close()


def _primary() -> dict:
    """A button's primary look: Panel's ``color`` where it has it (``button_type`` old)."""
    return {"color" if "color" in pn.widgets.Button.param else "button_type": "primary"}
