"""The explorer's controls: a card a config section, a field's widget, slider and refusal.

:class:`Cards` makes a widget for each control (:func:`adaptarm.explore.controls.
control_specs`), puts them in one card a section, and shows the config's refusal lines
under the fields they name. What the first page does not show is made when first shown:
the controls of a card that starts collapsed (with their refusal panes, hidden) when it
is opened, the sliders once the browser has drawn the page (:meth:`Cards.place_sliders`).
A card's children are set only then: setting them makes the browser draw the card's
widgets anew, which would take the focus from a field being typed in, or the handle
from a slider being dragged.
"""

from __future__ import annotations

import html
from functools import partial

import panel as pn

from adaptarm.explore.arm_view import named as _named
from adaptarm.explore.controls import TITLES, Control, text_of
from adaptarm.explore.sliders import Sliders, prioritized

__all__ = ["COLLAPSED", "Cards"]

#: The sections whose cards the page shows collapsed (their controls: once opened).
COLLAPSED = ("robot", "simulation")


def _widget(c: Control, changed):
    """The widget of control ``c``; ``changed(c, event)`` watches its value."""
    name = f"{c.label} \u00b7 {c.bounds}" if c.bounds else c.label
    common = dict(**_named(name), css_classes=[c.css], sizing_mode="stretch_width",
                  description=c.help or None)
    if c.kind == "choice":
        w = pn.widgets.Select(options=list(c.options), value=c.value, **common)
    elif c.kind == "multi":
        w = pn.widgets.MultiChoice(options=list(c.options), value=list(c.value), **common)
    else:
        w = pn.widgets.TextInput(value=text_of(c.value), **common)
    # Panel waits 50 ms (its default) before it handles a browser's change: a third
    # of the latency the page aims at. A "priority" change is handled at once. (The
    # page then sends nothing until the run is drawn, Explorer._changed: a message
    # sent while Panel still writes its acknowledgement would wait 10 ms for it.)
    prioritized(w)
    w.param.watch(partial(changed, c), "value")
    return w


class Cards:
    """The controls of ``controls`` in their section's cards.

    Parameters
    ----------
    controls : list of Control
        The page's controls.
    changed : callable
        ``changed(control, event)``: a widget's value changed.
    css : str
        The style sheet of the refusal panes.
    """

    def __init__(self, controls, changed, css: str):
        self.controls, self.css = controls, css
        self.section_of = {c.key: c.section for c in controls}
        self.widgets = {c.key: _widget(c, changed) for c in controls}
        self.refusals = {}  # a field's refusal pane (hidden), made with its card's controls
        self.sliders = Sliders(controls, self.widgets)
        self.sliders_placed = False
        self.opened = set()  # the sections whose cards hold their controls
        for section in TITLES:
            if section not in COLLAPSED:
                self._open(section)
        self.cards = {}
        for section, title in TITLES.items():
            if section in self.section_of.values():
                card = pn.Card(*self._items(section), title=title, sizing_mode="stretch_width",
                               collapsed=section in COLLAPSED)
                card.param.watch(partial(self._toggled, section), "collapsed")
                self.cards[section] = card

    def _open(self, section: str) -> None:
        """The section's controls made part of its card: their refusal panes made."""
        self.opened.add(section)
        for c in self.controls:
            if c.section == section and c.key not in self.refusals:
                self.refusals[c.key] = pn.pane.HTML(
                    "", css_classes=["refusal", f"refusal-{c.css}"], stylesheets=[self.css],
                    sizing_mode="stretch_width", visible=False)

    def _items(self, section: str) -> list:
        """A section card's widgets: each field, its slider, its refusal pane.

        The sliders once placed; no widget while the card has never been opened.
        """
        if section not in self.opened:
            return []
        return [w for c in self.controls if c.section == section
                for w in (self.widgets[c.key],
                          *(self.sliders.under(c.key) if self.sliders_placed else ()),
                          self.refusals[c.key])]

    def _refill(self, section: str) -> None:
        """The card of ``section`` given its items anew (Panel keeps the unchanged)."""
        items = self._items(section)
        if self.cards[section].objects != items:
            self.cards[section].objects = items

    def _toggled(self, section: str, event) -> None:
        """A collapsed card's controls are made into the page when it is first opened."""
        if not event.new and section not in self.opened:
            self._open(section)
            self._refill(section)

    def place_sliders(self) -> None:
        """Put each number's slider under its field (the page calls it once drawn)."""
        self.sliders_placed = True
        for section in self.cards:
            self._refill(section)

    def clear(self) -> None:
        """No refusal shown.

        Only the panes that show one are changed: each change of a pane is a message
        to the browser.
        """
        for pane in self.refusals.values():
            if pane.visible:
                pane.object, pane.visible = "", False

    def refuse(self, where: dict[str, list[str]]) -> None:
        """Show each field's refusal lines (``where``: key -> lines) under it.

        A card that holds one and was never opened is opened, for the message to be
        seen (its controls made then); the others' children stay as they are.
        """
        for section in {self.section_of[key] for key in where}:
            if section not in self.opened:
                self._open(section)
                self.cards[section].collapsed = False
                self._refill(section)
        for key, lines in where.items():
            pane = self.refusals[key]
            pane.object = (f'<div data-refusal="{html.escape(key)}">'
                           + "<br>".join(html.escape(line) for line in lines) + "</div>")
            pane.visible = True
