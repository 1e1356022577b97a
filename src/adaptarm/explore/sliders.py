"""The number controls' sliders: their ranges, read from the fields' bounds, and widgets.

:func:`slide_of` (no Panel) gives a number or integer control's slider: its ends, its
step and whether it moves in decades. :class:`Sliders` makes a page's slider widgets,
one under each number's field, and keeps each in step with its field: a slider moved
types its value into the field (which runs it), a value typed puts the slider there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

from adaptarm.explore.controls import Control, text_of

__all__ = ["DECADES", "STEPS", "Slide", "Sliders", "prioritized", "slide_of"]

#: The decades a logarithmic slider spans each side of the value it starts at.
DECADES = 2
#: The exponents a decade slider stays within: 10 to them is a normal float64.
EXPONENTS = (-300.0, 308.0)
#: The positions of a slider between its ends.
STEPS = 400


@dataclass(frozen=True)
class Slide:
    """A number control's slider: its ends, its step, and whether it moves in decades.

    A logarithmic slide's ends and step are exponents (the value is ``10**position``).
    """

    start: float
    end: float
    step: float
    log: bool = False

    def value(self, position: float) -> float:
        """The field's value at a slider ``position``, short.

        Three significant figures on a decade slide, the step's own decimals on a
        linear one.
        """
        position = min(max(float(position), self.start), self.end)
        if self.log:
            exact, short = 10.0 ** position, float(f"{10.0 ** position:.3g}")
        else:
            exact = position
            short = round(position, max(0, 1 - math.floor(math.log10(self.step))))
        ends = (self.start, self.end) if not self.log else (10.0 ** self.start,
                                                            10.0 ** self.end)
        return short if ends[0] <= short <= ends[1] else exact  # not rounded past an end

    def position(self, value: float) -> float | None:
        """Where ``value`` sits on the slider, within its ends; None where it cannot."""
        if self.log:
            if not (isinstance(value, int | float) and value > 0 and math.isfinite(value)):
                return None
            value = math.log10(value)
        if not (isinstance(value, int | float) and math.isfinite(value)):
            return None
        return min(max(float(value), self.start), self.end)


def prioritized(w):
    """Panel widget ``w``, its value's changes handled as they come.

    Panel's default is 50 ms after the browser sent one, in case more come.
    """
    w._priority_changes = ["value"]
    return w


def slide_of(c: Control) -> Slide | None:
    """The slider of a number or integer control, or None (a choice, a non-number).

    - An integer: from its lower bound (or 0) to four times the value (at least ten
      more), cut at its upper bound.
    - A value above zero, of a field with no negative values allowed, that is not an
      angle and not within a decade of its upper bound: in decades, :data:`DECADES` each
      side of the value, in steps of a hundredth of one, cut at the bounds (gains,
      ``c0``, periods, friction: their effects follow ratios, not differences).
    - Else linear: between the bounds where both are finite, or round the value (within
      180 of it for degrees, twice its size, at least 1, otherwise), cut at a bound.

    An open end (``> 0``) is one step inside it.
    """
    value = c.value
    if c.kind not in ("number", "integer") or isinstance(value, bool) \
            or not isinstance(value, int | float) or not math.isfinite(value):
        return None
    lo, hi = c.limits
    open_lo = c.bounds.startswith(("in (", ">")) and not c.bounds.startswith(">=")
    open_hi = c.bounds.endswith(")") or (c.bounds.startswith("<")
                                         and not c.bounds.startswith("<="))
    if c.kind == "integer":
        start = int(lo) + open_lo if lo is not None else 0
        end = max(start + 10, 4 * int(value))
        return Slide(float(start), float(min(end, hi - open_hi) if hi is not None else end),
                     1.0)
    near_top = hi is not None and hi <= 10 * value
    if value > 0 and (lo is None or lo >= 0) and c.unit != "deg" and not near_top:
        e, step = math.log10(value), 0.01
        start, end = max(e - DECADES, EXPONENTS[0]), min(e + DECADES, EXPONENTS[1])
        if lo is not None and lo > 0:
            start = max(start, math.log10(lo) + step * open_lo)
        if hi is not None:
            end = min(end, math.log10(hi) - step * open_hi)
        return Slide(start, end, step, log=True)
    if lo is not None and hi is not None:
        start, end = lo, hi
    else:
        width = 180.0 if c.unit == "deg" else 2 * max(abs(value), 1.0)
        start = value - width if lo is None else max(value - width, lo)
        end = value + width if hi is None else min(value + width, hi)
    step = (end - start) / STEPS
    return Slide(start + step * (open_lo and start == lo),
                 end - step * (open_hi and end == hi), step)


class Sliders:
    """A page's sliders, by control key, each kept in step with its field.

    Parameters
    ----------
    controls : list of Control
        The page's controls; the numbers and integers get a slider (:func:`slide_of`).
    fields : dict
        The page's field widgets by control key (Panel text inputs): a slider moved
        sets its field's text, whose watcher runs the change.
    """

    def __init__(self, controls, fields: dict):
        import panel as pn  # here: slide_of and Slide need no Panel

        from adaptarm.explore.arm_view import named  # (a Panel module)

        self.fields, self.widgets, self.slides = fields, {}, {}
        self._syncing = False  # a slider or a field being set from the other
        for c in controls:
            slide = slide_of(c)
            if slide is None:
                continue
            kind = pn.widgets.IntSlider if c.kind == "integer" else pn.widgets.FloatSlider
            ends = dict(start=slide.start, end=slide.end, step=slide.step)
            if c.kind == "integer":
                ends = {k: int(v) for k, v in ends.items()}
            w = kind(**named(""), value=type(ends["start"])(slide.position(c.value)),
                     show_value=False, tooltips=False, sizing_mode="stretch_width",
                     css_classes=[c.css.replace("ctl-", "slide-", 1)],
                     margin=(0, 12, 6, 12), **ends)
            prioritized(w)  # as the fields (adaptarm.explore.cards)
            w.param.watch(partial(self._moved, c, slide), "value")
            self.widgets[c.key], self.slides[c.key] = w, slide

    def __getitem__(self, key: str):
        return self.widgets[key]

    def under(self, key: str) -> list:
        """The slider to place under the field ``key``: ``[widget]``, or ``[]``."""
        return [self.widgets[key]] if key in self.widgets else []

    def _moved(self, c: Control, slide: Slide, event) -> None:
        """Type the moved slider's value into its field, which runs it.

        The slider itself stays where the hand put it (not moved to the rounded value's
        place while it is dragged).
        """
        if self._syncing:
            return
        self._syncing = True
        try:
            self.fields[c.key].value = text_of(slide.value(event.new))
        finally:
            self._syncing = False

    @property
    def setting(self) -> bool:
        """Whether a slider (or a field) is being set from the other now."""
        return self._syncing

    def follow(self, c: Control, value) -> None:
        """Put a number's slider where its field's new ``value`` is (if it can be)."""
        w = self.widgets.get(c.key)
        at = self.slides[c.key].position(value) if w is not None else None
        if at is None or self._syncing:
            return
        self._syncing = True
        try:
            w.value = type(w.value)(round(at) if c.kind == "integer" else at)
        finally:
            self._syncing = False
