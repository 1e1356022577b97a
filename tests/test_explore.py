"""adaptarm explore: controls from the schema, changes, refusals, saving; the page in Chromium."""

import json
import os
import re
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
import urllib.request

import numpy as np
import pytest
from browser_helpers import CHANGE, DEEP, chromium

import adaptarm
from adaptarm.config import Config, readable_errors
from adaptarm.explore.controls import (
    Refused,
    apply_changes,
    bounds_text,
    control_specs,
    field_info,
    parse_value,
    placed,
    unit_of,
)
from adaptarm.explore.runner import LatestRunner, envelope_index
from adaptarm.explore.saving import save_config
from adaptarm.explore.sliders import slide_of
from adaptarm.explore.table import keys_of, metrics_html, shown

# --- the pure parts (everyday set) -------------------------------------------------


def _by_key(cfg):
    return {c.key: c for c in control_specs(cfg)}


def test_controls_come_from_the_schema():
    cfg = adaptarm.load_scenario("paper-5.1")
    ctl = _by_key(cfg)
    c0, lam, law = ctl["estimator.c0"], ctl["estimator.lam"], ctl["sampling.law"]
    assert c0.kind == "number" and c0.value == cfg.estimator.c0
    assert c0.help == field_info("estimator", "c0").description
    assert lam.bounds == "in (0, 1]" and c0.bounds == "> 0"
    assert ctl["supervisor.n1"].kind == "integer" and ctl["supervisor.n1"].bounds == "in [0, 100]"
    assert law.kind == "choice" and "law1" in law.options and law.unit == ""
    assert ctl["sampling.t0"].unit == "s" and ctl["sampling.t0"].label == "t0 [s]"
    assert ctl["controller.kp"].unit == "1/s^2" and ctl["controller.kp"].value == 100.0
    assert [ctl[f"trajectory.goal_deg.{j}"].value for j in range(3)] == cfg.trajectory.goal_deg
    assert ctl["robot.unknown"].value == ["m1", "m23", "Izz", "v1"]
    assert ctl["robot.true_values.v1"].unit == "N m s/rad"
    for key in ("supervisor.rule", "supervisor.c_min", "sampling.t_min", "sampling.t_max",
                "sampling.c", "estimator.gamma", "trajectory.t_f", "robot.true_values.k3"):
        assert key in ctl
    assert not any(k.startswith("robot.events") for k in ctl)  # no event in 5.1


def test_payload_event_and_urdf_arm_controls():
    ctl = _by_key(adaptarm.load_scenario("paper-5.2-payload"))
    assert ctl["robot.events.0.time"].value == 0.25
    mass = ctl["robot.events.0.true_values.m_payload"]
    assert mass.value == 0.5 and mass.unit == "kg"
    ur5 = _by_key(adaptarm.load_scenario("ur5-payload"))
    assert len([k for k in ur5 if k.startswith("trajectory.goal_deg.")]) == 6
    assert ur5["robot.events.0.true_values.tool_mass"].value == 1.5


def test_trajectory_controls_follow_the_kind():
    base = adaptarm.load_scenario("paper-5.1")
    ctl = _by_key(base)
    assert ctl["trajectory.kind"].options == ("cubic", "quintic")
    assert apply_changes(base, {"trajectory.kind": "quintic"}).trajectory.kind == "quintic"
    wp = base.with_changes({"trajectory.kind": "waypoints", "trajectory.goal_deg": None,
                            "trajectory.times": [0.0, 0.4, 0.7, 1.5],
                            "trajectory.points_deg": [[0, 30, 20], [5, 10, -10],
                                                      [20, -20, 0], [0, -50, -20]]})
    ctl = _by_key(wp)
    assert [ctl[f"trajectory.times.{i}"].value for i in range(4)] == wp.trajectory.times
    assert ctl["trajectory.points_deg.2.1"].value == -20.0
    assert ctl["trajectory.points_deg.2.1"].unit == "deg" and "trajectory.kind" not in ctl
    moved = apply_changes(wp, {"trajectory.points_deg.2.1": -25.0})
    assert moved.trajectory.points_deg[2] == [20.0, -25.0, 0.0]
    refused = apply_changes(wp, {"trajectory.times.2": 0.3})   # the config's own rule
    assert isinstance(refused, Refused) and refused.lines[0].startswith("trajectory.times:")
    assert placed(refused.lines, list(ctl), "trajectory.times.2") == {
        "trajectory.times.2": list(refused.lines)}
    fo = base.with_changes({"trajectory.kind": "fourier", "trajectory.goal_deg": None,
                            "trajectory.base_frequency": 0.5, "trajectory.a": [[10.0]] * 3,
                            "trajectory.offset_deg": [0.0, 30.0, 20.0]})
    ctl = _by_key(fo)
    assert ctl["trajectory.base_frequency"].bounds == "> 0"
    assert [ctl[f"trajectory.offset_deg.{j}"].value for j in range(3)] == [0.0, 30.0, 20.0]
    assert apply_changes(fo, {"trajectory.base_frequency": 0.8}).trajectory.base_frequency == 0.8


def test_units_and_bounds_read_from_descriptions():
    assert unit_of("Nominal period T_0 [s], in [1e-6, 1].") == "s"
    assert unit_of("delta of [lambda_min, lambda_max] = [delta, 1 - delta]") == ""
    assert bounds_text(field_info("estimator", "gamma")) == "in (0, 2)"
    assert bounds_text(field_info("sampling", "t0")) == "in [1e-06, 1]"
    assert bounds_text(field_info("supervisor", "rule")) == ""


def _inside(v, c):
    lo, hi = c.limits
    low_ok = lo is None or (v > lo if c.bounds.startswith(("in (", "> ")) else v >= lo)
    high_ok = hi is None or (v < hi if c.bounds.endswith(")") or c.bounds.startswith("< ")
                             else v <= hi)
    return low_ok and high_ok


@pytest.mark.parametrize("name", adaptarm.scenarios())
def test_every_slider_stays_inside_its_fields_bounds_and_starts_at_its_value(name):
    """A slider's ends and every position in between give a value its field allows; it
    starts where the field's value is, and gives it back (to 3 significant figures on a
    decade slider, to the step's decimals on a linear one)."""
    for c in control_specs(adaptarm.load_scenario(name)):
        slide = slide_of(c)
        if c.kind not in ("number", "integer"):
            assert slide is None
            continue
        assert slide is not None and slide.start < slide.end, c.key
        positions = np.linspace(slide.start, slide.end, 41)
        for p in positions:
            assert _inside(slide.value(p), c), (c.key, p, slide.value(p))
        at = slide.position(c.value)
        assert slide.start <= at <= slide.end
        back = slide.value(at)
        if slide.log:
            assert back == pytest.approx(c.value, rel=5e-3), c.key
        else:
            assert abs(back - c.value) <= slide.step, c.key
        if slide.log:  # ratios: the same step a decade apart is the same ratio
            assert slide.value(at + 1.0) == pytest.approx(10 * back, rel=1e-2) or \
                at + 1.0 > slide.end


@pytest.mark.parametrize("changes,key", [
    ({"sampling.t0": 0.5, "sampling.t_max": 1.0}, "sampling.t0"),  # linear on [1e-6, 1]
    ({"estimator.c0": 1e307}, "estimator.c0"),                      # past float64's top
    ({"estimator.c0": 1e-300}, "estimator.c0"),
    ({"controller.kp": 1e308}, "controller.kp"),
])
def test_a_slider_s_ends_are_inside_the_bounds_at_extreme_values(changes, key):
    c = _by_key(adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(changes))[key]
    slide = slide_of(c)
    for p in (slide.start, slide.end, *np.linspace(slide.start, slide.end, 9)):
        v = slide.value(p)
        assert np.isfinite(v) and _inside(v, c), (p, v)


def test_a_slider_moves_in_decades_where_ratios_matter():
    ctl = _by_key(adaptarm.load_scenario("paper-5.1"))
    assert slide_of(ctl["estimator.c0"]).log and slide_of(ctl["controller.kp"]).log
    assert slide_of(ctl["sampling.t0"]).log   # [1e-6, 1]: six decades
    assert not slide_of(ctl["estimator.lam"]).log   # within a decade of its top, 1
    assert not slide_of(ctl["trajectory.goal_deg.0"]).log   # an angle: any sign
    n1 = slide_of(ctl["supervisor.n1"])
    assert (n1.start, n1.step) == (0.0, 1.0) and not n1.log
    assert slide_of(ctl["supervisor.rule"]) is None
    assert slide_of(ctl["estimator.c0"]).position(-1.0) is None  # no place for it


def test_parse_value():
    ctl = _by_key(adaptarm.load_scenario("paper-5.1"))
    assert parse_value(ctl["estimator.c0"], " 1e6 ") == 1e6
    assert parse_value(ctl["supervisor.n1"], "4") == 4 and isinstance(
        parse_value(ctl["supervisor.n1"], "4"), int)
    assert parse_value(ctl["estimator.c0"], "abc") == "abc"  # the config says why not
    assert parse_value(ctl["sampling.law"], "law2") == "law2"


def test_changes_map_onto_the_config():
    base = adaptarm.load_scenario("paper-5.1")
    cfg = apply_changes(base, {"estimator.c0": 1e6, "trajectory.goal_deg.1": -40.0,
                               "controller.kp": 150.0, "robot.true_values.v2": 0.7})
    assert cfg == base.with_changes({"estimator.c0": 1e6, "trajectory.goal_deg":
                                     [10.0, -40.0, -20.0], "controller.kp": 150.0,
                                     "robot.true_values.v2": 0.7})
    assert apply_changes(base, {}) is base


def test_unknowns_change_with_their_initial_estimates():
    base = adaptarm.load_scenario("paper-5.1")
    cfg = apply_changes(base, {"robot.unknown": ["m1", "Izz", "m_payload"]})
    assert cfg.robot.unknown == ["m1", "Izz", "m_payload"]
    # m1 and Izz keep the scenario's initial estimates; m_payload starts derived
    derived = base.with_changes({"robot.unknown": ["m_payload"], "estimator.p0": None})
    assert cfg.estimator.p0 == [10.0, 1.0, derived.resolved().estimator.p0[0]]


def test_a_refused_value_gives_the_configs_message():
    base = adaptarm.load_scenario("paper-5.1")
    found = apply_changes(base, {"estimator.c0": -1.0})
    assert isinstance(found, Refused)
    with pytest.raises(ValueError) as exc:
        base.with_changes({"estimator.c0": -1.0})
    assert list(found.lines) == readable_errors(exc.value)
    assert found.lines[0].startswith("estimator.c0: ")
    keys = list(_by_key(base))
    assert placed(found.lines, keys, "estimator.lam") == {"estimator.c0": list(found.lines)}
    # a message on a whole table goes beside the control changed in it
    bad = apply_changes(base, {"robot.true_values.v2": -1.0})
    assert isinstance(bad, Refused)
    assert list(placed(bad.lines, keys, "robot.true_values.v2")) == ["robot.true_values.v2"]
    text = apply_changes(base, {"estimator.c0": "abc"})
    assert isinstance(text, Refused) and "valid number" in text.lines[0]


def test_saved_toml_round_trips(tmp_path):
    base = adaptarm.load_scenario("paper-5.2-payload")
    cfg = apply_changes(base, {"estimator.c0": 2e6, "robot.events.0.time": 0.3,
                               "robot.events.0.true_values.m_payload": 0.8})
    path = save_config(cfg, tmp_path / "out")
    assert path.name == "explore.toml"
    back = Config.from_file(path)
    assert back == cfg
    assert back.robot.events[0].time == 0.3


def test_saved_toml_reruns_to_the_same_metrics(tmp_path):
    cfg = apply_changes(adaptarm.load_scenario("paper-5.1"), {"estimator.c0": 1e5,
                                                               "supervisor.n1": 4})
    path = save_config(cfg, tmp_path)
    r = subprocess.run([sys.executable, "-m", "adaptarm", "run", str(path), "--out",
                        str(tmp_path / "run")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    ran = json.loads((tmp_path / "run" / "metrics.json").read_text())
    want = adaptarm.simulate(cfg).metrics
    for key in keys_of(want):  # a deterministic run: the very same numbers
        assert ran[key] == want[key], key


def test_envelope_keeps_extremes_and_bounds_the_points():
    k = 100_000
    y = np.sin(np.linspace(0, 20, k))
    y[12345] = 50.0  # a spike
    z = np.cos(np.linspace(0, 7, k))
    z[777] = -9.0
    idx = envelope_index(np.column_stack([y, z]), 2000)
    assert len(idx) <= 2002 and np.all(np.diff(idx) > 0)
    assert {0, k - 1, 12345, 777} <= set(idx.tolist())
    assert np.array_equal(envelope_index(y[:500], 2000), np.arange(500))


def test_sticky_ranges_hold_while_the_data_fill_them():
    from adaptarm.explore.ranges import sticky_range

    new = sticky_range((-1.0, 1.0), (-54.2, 34.0), False)  # data outside: a round range
    assert new[0] <= -54.2 and new[1] >= 34.0 and (34.0 + 54.2) >= 0.5 * (new[1] - new[0])
    assert new == tuple(float(round(v)) for v in new)
    assert sticky_range(new, (-50.0, 30.0), False) == new   # inside and filling it: kept
    small = sticky_range(new, (-5.0, 3.0), False)           # a tenth of it: refitted
    assert small != new and small[0] <= -5.0 and small[1] >= 3.0
    assert sticky_range(new, None, False) == new            # nothing finite: kept
    dec = sticky_range((0.1, 1.0), (3e4, 7e5), True)        # log axis: whole decades
    assert dec == (1e4, 1e6) and sticky_range(dec, (2e4, 9e5), True) == dec
    assert sticky_range((-1.0, 1.0), (5.0, 5.0), False)[0] < 5.0  # a flat curve


def test_legends_do_not_refer_to_the_restyled_curves():
    """A Bokeh legend is redrawn at any change of what it refers to (a fifth of a
    change's browser time when it named the curves): only swatches, which a click
    still hides with their curves. A slot's curves are drawn only while it holds a run."""
    pytest.importorskip("bokeh")
    from bokeh.models import Legend

    from adaptarm.explore.plots import FIGURES, RunPlots

    plots = RunPlots(3, ("m1", "m23"))
    figures = [plots.figure(key) for key in FIGURES]
    curves = {r for drawn in plots.renderers.values() for r, _ in drawn}
    for fig in figures:
        for legend in fig.select(Legend):
            for item in legend.items:
                assert not set(item.renderers) & curves
                assert all(np.isnan(r.data_source.data["y"]).all() for r in item.renderers)
    swatch = plots.figures["angles"].select(Legend)[0].items[0].renderers[0]
    joint1 = [r for slot in ("a", "pin") for r, _ in plots.renderers[(slot, "angles")]
              if r.glyph.line_color == swatch.glyph.line_color]
    pinned = plots.renderers[("pin", "angles")][0][0]
    a_curves = [r for r, _ in plots.renderers[("a", "angles")]]
    assert not any(r.visible for r in curves)  # no run: nothing drawn
    data = {key: {c: np.zeros(3) for c in plots._empty(key)} for key in FIGURES}
    plots.push(data)
    assert all(r.visible for r in a_curves) and not pinned.visible  # the empty pin: not
    swatch.visible = False  # what the browser's click sends
    assert len(joint1) == 4 and not any(r.visible for r in joint1)
    plots.pin(data)
    assert not pinned.visible  # pinned, but its joint hidden
    swatch.visible = True
    assert all(r.visible for r in joint1)
    plots.pin(None)
    assert not pinned.visible and all(r.visible for r in a_curves)


def test_a_figure_made_when_its_tab_opens_draws_what_one_made_first_draws():
    """The hidden tabs' figures are made when first shown, after runs were pushed: they
    must show those runs in their roles' styles, the pinned run and the events' lines,
    as figures made before the runs do."""
    pytest.importorskip("bokeh")
    from bokeh.models import Span

    from adaptarm.explore.page import _work
    from adaptarm.explore.plots import FIGURES, RunPlots

    cfg = adaptarm.load_scenario("paper-5.2-payload")
    runs = [_work(cfg.with_changes({"estimator.c0": c0})) for c0 in (1e3, 1e5, 1e7)]
    names = tuple(runs[0][0].param_names)
    early, late = RunPlots(2, names), RunPlots(2, names)
    for key in FIGURES:
        early.figure(key)
    for plots in (early, late):
        for res, data, _metrics in runs[:2]:
            plots.push(data, res)
        plots.pin(runs[2][1])
        plots.push(runs[2][1], runs[2][0])

    def look(plots, key):
        fig = plots.figure(key)
        curves = [(r.data_source.name, r.glyph.y, r.glyph.line_alpha, r.glyph.line_width,
                   r.visible) for r in fig.renderers]
        spans = [(s.location, s.visible) for s in fig.center if isinstance(s, Span)]
        return curves, spans, (fig.y_range.start, fig.y_range.end)

    assert cfg.robot.events  # the payload's lines are drawn
    for key in FIGURES:
        assert look(late, key) == look(early, key), key
        assert late.sources[("pin", key)].data.keys() == early.sources[("pin", key)].data.keys()


def test_latest_runner_drops_the_superseded():
    gate = threading.Event()
    seen = []

    def work(job, stale):
        if job == 1:
            gate.wait(5)
        return job * 10

    runner = LatestRunner(work, lambda token, result, s: seen.append((token, result)))
    runner.submit(1)       # starts, blocks
    time.sleep(0.05)
    runner.submit(2)       # replaced before it starts
    runner.submit(3)
    gate.set()
    assert runner.wait_idle()
    assert seen == [(3, 30)]   # job 1's result came after 2 and 3 were asked: dropped
    assert runner.dropped == 1 and runner.discarded == 1
    runner.cancel()
    runner.close()


def test_a_started_run_is_cancelled_by_the_next_change():
    """The page's run stops at its next chunk once a newer change is submitted."""
    from adaptarm.explore.page import _work
    from adaptarm.explore.runner import Superseded

    cfg = adaptarm.load_scenario("ur5-payload")
    seen, started = [], threading.Event()

    def work(job, stale):
        started.set()
        return _work(job, stale)

    runner = LatestRunner(work, lambda token, result, s: seen.append((token, result, s)))
    t0 = time.perf_counter()
    _work(cfg)
    whole = time.perf_counter() - t0
    runner.submit(cfg.with_changes({"simulation.duration": 10.0}))  # four times as long
    started.wait(5)
    time.sleep(0.02)
    runner.submit(cfg)
    assert runner.wait_idle(30)
    assert runner.cancelled == 1 and runner.discarded == 0
    [(token, (res, _data, metrics), seconds)] = seen
    want = adaptarm.simulate(cfg).metrics
    assert token == 2 and {k: metrics[k] for k in keys_of(want)} == {
        k: want[k] for k in keys_of(want)}
    assert seconds < 2 * whole + 1.0   # not behind a whole 10 s run
    with pytest.raises(Superseded):
        _work(cfg, lambda: True)
    runner.close()


def test_metrics_table_cells():
    m = adaptarm.simulate(adaptarm.load_scenario("paper-5.2-payload")).metrics
    page = metrics_html({"now": m, "prev": None, "pin": m})
    assert f'data-key="ise" data-run="now">{shown(m["ise"])}<' in page
    assert 'data-run="pin"' in page and 'data-run="prev"' not in page
    assert "final estimate m_payload [kg]" in page


# --- the page in a real browser (slow) ------------------------------------------------

# Type a value into a control, send its change, and time until a metrics cell changes
# (the numbers), then until a figure's data changed and the next two frames were painted
# (the drawings); null where that did not come within the time allowed.
TEXT = "(sel) => { const e = window.__deep(sel); return e ? e.textContent : null; }"
SOURCE = "(name) => Array.from(Bokeh.documents[0].get_model_by_name(name).data['y0'] || [])"


def _free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def _start(args, tmp_path):
    port = _free_port()
    _start.began = time.monotonic()  # for the start-up's figure: command to first metrics
    proc = subprocess.Popen([sys.executable, "-m", "adaptarm", "explore", *args, "--port",
                             str(port), "--no-browser", "--out", str(tmp_path / "saved")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    end = time.monotonic() + 120
    while time.monotonic() < end:
        line = proc.stdout.readline()
        if f"http://localhost:{port}/" in line:
            return proc, f"http://localhost:{port}/"
        if proc.poll() is not None:
            break
    proc.kill()
    pytest.fail(f"adaptarm explore did not start: {proc.stderr.read()}")


def _stop(proc):
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "Traceback" not in out, err


def _metrics_cells(page, cfg):
    want = adaptarm.simulate(cfg).metrics
    return {k: page.evaluate(TEXT, f'td[data-key="{k}"][data-run="now"]')
            for k in keys_of(want)}, {k: shown(want[k]) for k in keys_of(want)}


def _latencies(page, css, values, cell):
    """Milliseconds from each change of a control to the new numbers, and to the drawings.

    Each change waits for the page to be idle (1 s after the one before).
    """
    numbers, drawn = [], []
    for v in values:
        page.wait_for_timeout(1000)
        ms, _, paint = page.evaluate(CHANGE, [css, v, cell, 30000])
        assert ms is not None and paint is not None, f"no new run shown after {css} = {v}"
        numbers.append(ms)
        drawn.append(paint)
    return numbers, drawn


FIELD = ("(css) => { const h = window.__deep('.' + css); "
         "return (h.shadowRoot ? h.shadowRoot.querySelector('input') : h).value; }")
HANDLE = ("(css) => { const h = window.__deep('.' + css); const r = h.shadowRoot"
          ".querySelector('.noUi-handle').getBoundingClientRect(); "
          "return [r.x + r.width / 2, r.y + r.height / 2]; }")
RUN = "() => Number((window.__deep('.status').textContent.match(/run (\\d+)/) || [0, 0])[1])"
#: Click the header of the card whose title holds the text given (the title is drawn in
#: shadow roots inside the card's own); true if one was found.
OPEN_CARD = """(title) => {
  const text = (n) => (n.shadowRoot ? Array.from(n.shadowRoot.childNodes).map(text).join('')
                                    : '') +
    Array.from(n.childNodes || []).map(c => c.nodeType === 3 ? c.textContent : text(c)).join('');
  const cards = [];
  const walk = (root) => { for (const el of root.querySelectorAll('*')) {
    if (el.classList && el.classList.contains('card')) cards.push(el);
    if (el.shadowRoot) walk(el.shadowRoot); } };
  walk(document);
  for (const c of cards) {
    const row = c.shadowRoot.querySelector('.card-header-row');
    if (row && text(row).includes(title)) {
      c.shadowRoot.querySelector('button.card-header').click(); return true; }
  }
  return false;
}"""
_INPUT = "const h = window.__deep('.' + css); const i = h.shadowRoot ? " \
         "h.shadowRoot.querySelector('input') : h;"
#: Keep a field's input element; then whether it is still that element, in the page.
KEEP = "(css) => { " + _INPUT + " window.__kept = i; return true; }"
KEPT = "(css) => { " + _INPUT + " return window.__kept === i && i.isConnected; }"


def _dragged(page, css, moves):
    """Drag a slider's handle right in ``moves`` steps of 5 px, 80 ms apart; the runs
    that ended while the mouse was down."""
    page.wait_for_function("(css) => window.__deep('.' + css) !== null", arg=css,
                           timeout=30000)  # the sliders come once the page is drawn
    x, y = page.evaluate(HANDLE, css)
    first = page.evaluate(RUN)
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, moves + 1):
        page.mouse.move(x + 5 * k, y)
        page.wait_for_timeout(80)
    runs = page.evaluate(RUN) - first
    page.mouse.up()
    page.wait_for_timeout(500)
    return runs


@pytest.fixture
def browser():
    with chromium("the explorer page is not checked") as b:
        yield b


def _open(browser, url):
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    asked = []
    page.on("request", lambda r: asked.append(r.url))
    page.add_init_script(DEEP)
    page.goto(url)
    page.wait_for_function("() => window.__deep && window.__deep("
                           "'td[data-key=\"ise\"][data-run=\"now\"]') !== null",
                           timeout=60000)
    return page, asked


CELL = 'td[data-key="ise"][data-run="now"]'


@pytest.mark.slow
@pytest.mark.serial
def test_page_follows_the_controls_in_chromium(browser, tmp_path, capsys):
    """Offline, live, equal to adaptarm.simulate; a refused value shows the config's line;
    a dragged slider's runs; the hidden tabs and a collapsed card, made when opened."""
    base = adaptarm.load_scenario("paper-5.1-unsupervised")  # c_k = c0: c0 matters
    proc, url = _start(["--scenario", "paper-5.1-unsupervised"], tmp_path)
    try:
        page, asked = _open(browser, url)
        startup = time.monotonic() - _start.began
        got, want = _metrics_cells(page, base)
        assert got == want
        before = page.evaluate(SOURCE, "a-errors")  # the first run's slot
        assert before and not page.evaluate(SOURCE, "b-errors")
        ms, text, _ = page.evaluate(CHANGE, ["ctl-estimator-c0", "100000", CELL, 0])
        assert ms is not None, "the metrics did not change"
        cfg = base.with_changes({"estimator.c0": 1e5})
        page.wait_for_timeout(300)
        got, want = _metrics_cells(page, cfg)
        assert got == want and text == want["ise"]
        # the new run in the other slot, drawn in full; the first one kept, faded
        after = page.evaluate(SOURCE, "b-errors")
        assert after and after != before and page.evaluate(SOURCE, "a-errors") == before
        # the previous run in its column
        assert page.evaluate(TEXT, 'td[data-key="ise"][data-run="prev"]') == shown(
            adaptarm.simulate(base).metrics["ise"])
        # a value the config refuses: its message beside the control, nothing runs
        page.evaluate(CHANGE, ["ctl-estimator-c0", "-1", CELL, 1500])
        line = readable_errors(_refusal(base, {"estimator.c0": -1.0}))[0]
        assert page.evaluate(TEXT, 'div[data-refusal="estimator.c0"]') == line
        assert page.evaluate(TEXT, CELL) == want["ise"]
        # save config: the TOML of what is shown (c0 back to a valid value first)
        page.evaluate(CHANGE, ["ctl-estimator-c0", "200000", CELL, 0])
        page.evaluate("() => window.__deep('.save-config').shadowRoot"
                      ".querySelector('button').click()")
        saved = tmp_path / "saved" / "explore.toml"
        for _ in range(100):
            if saved.exists():
                break
            time.sleep(0.05)
        assert Config.from_file(saved) == base.with_changes({"estimator.c0": 2e5})
        # a slider dragged: runs follow the hand, its field holds the value it set,
        # and the page ends on that value's run
        runs = _dragged(page, "slide-estimator-c0", 8)
        assert runs >= 2, f"{runs} runs while the slider moved"
        text = page.evaluate(FIELD, "ctl-estimator-c0")
        assert float(text) > 2e5        # dragged right: c0 up, in decades
        slid = base.with_changes({"estimator.c0": float(text)})
        want = shown(adaptarm.simulate(slid).metrics["ise"])
        page.wait_for_function("([sel, want]) => { const e = window.__deep(sel); "
                               "return e !== null && e.textContent === want; }",
                               arg=[CELL, want], timeout=30000)
        got, want = _metrics_cells(page, slid)
        assert got == want
        here = url.rstrip("/")
        offsite = [u for u in asked if not u.startswith((here, "blob:" + here, "data:"))]
        assert not offsite, offsite  # every script, style and font from this server
        with urllib.request.urlopen(url, timeout=30) as r:
            served = r.read().decode()
        links = re.findall(r"https?://[^\s\"'<>)]+", served)
        assert not [u for u in links if not u.startswith(here)], links  # no CDN named
        paper = _latencies(page, "ctl-estimator-c0",
                           ["300000", "400000", "500000", "600000", "700000"], CELL)
        # play: the arm moves through the run in the page (the browser's own timer)
        pose = page.evaluate("() => JSON.stringify(Bokeh.documents[0].get_model_by_name("
                             "'arm-now').data)")
        page.evaluate("() => window.__deep('.arm-play').shadowRoot"
                      ".querySelector('button.play').click()")
        page.wait_for_function("(p) => JSON.stringify(Bokeh.documents[0].get_model_by_name("
                               "'arm-now').data) !== p", arg=pose, timeout=30000)
        # the hidden tabs' figures reach the browser when their tab is opened, with the
        # latest run's data (the timings above: only the shown tab's figures painted)
        assert page.evaluate("() => Bokeh.documents[0].get_model_by_name('a-lam')") is None
        page.evaluate("() => Array.from(window.__deep('.plot-tabs').shadowRoot"
                      ".querySelectorAll('.bk-tab')).find(e => e.textContent.includes("
                      "'lambda_k')).click()")
        page.wait_for_function("() => { const m = Bokeh.documents[0].get_model_by_name("
                               "'b-lam'); return m !== null && m.data.y0.length > 0; }",
                               timeout=30000)
        # a collapsed card's controls reach the page when it is opened; a refusal there
        # leaves the card as it is drawn (the field's input is the same element)
        v1 = "ctl-robot-true-values-v1"
        assert page.evaluate(f"() => window.__deep('.{v1}')") is None
        assert page.evaluate(OPEN_CARD, "Plant:")
        page.wait_for_function(f"() => window.__deep('.{v1}') !== null", timeout=30000)
        page.evaluate(KEEP, v1)
        page.evaluate(CHANGE, [v1, "-2", CELL, 1500])
        line = readable_errors(_refusal(base, {"robot.true_values.v1": -2.0}))[0]
        assert page.evaluate(TEXT, 'div[data-refusal="robot.true_values.v1"]') == line
        assert page.evaluate(KEPT, v1)
        # a valid value runs (the metrics only: the errors' figure is in the hidden tab)
        valid = base.with_changes({"estimator.c0": 700000.0, "robot.true_values.v1": 0.9})
        want = shown(adaptarm.simulate(valid).metrics["ise"])
        page.evaluate(CHANGE, [v1, "0.9", CELL, 1])
        page.wait_for_function("([sel, want]) => { const e = window.__deep(sel); "
                               "return e !== null && e.textContent === want; }",
                               arg=[CELL, want], timeout=30000)
        got, want = _metrics_cells(page, valid)
        assert got == want
        page.close()
    finally:
        _stop(proc)
    proc, url = _start(["--scenario", "ur5-payload"], tmp_path)
    try:
        page, _ = _open(browser, url)
        # lambda_k supervised: c_k comes from the trace rule, c0 changes nothing here
        ur5 = _latencies(page, "ctl-controller-kp", ["300", "350", "450", "500", "420"],
                         CELL)
        got, want = _metrics_cells(page, adaptarm.load_scenario("ur5-payload").with_changes(
            {"controller.kp": 420.0}))
        assert got == want
        page.close()
    finally:
        _stop(proc)
    with capsys.disabled():
        for name, (numbers, drawn), target in (("paper-5.1-unsupervised (1 s)", paper, 150),
                                               ("ur5-payload (2.5 s)", ur5, 500)):
            print(f"\nexplore latency, {name}, {len(numbers)} changes: to the new metrics "
                  f"median {statistics.median(numbers):.0f} ms (max {max(numbers):.0f}), to "
                  f"the plots drawn median {statistics.median(drawn):.0f} ms (max "
                  f"{max(drawn):.0f}); target {target} ms")
        print(f"explore start-up, paper-5.1-unsupervised: from the command to the first "
              f"metrics in the page {startup:.1f} s (warm cache; target 5 s)")


def _refusal(base, changes):
    try:
        base.with_changes(changes)
    except ValueError as exc:
        return exc
    raise AssertionError("not refused")


def test_page_logic_without_a_browser(tmp_path):
    """The page's objects: a change runs, a new set of unknowns gets new figures, pin, save."""
    pn = pytest.importorskip("panel")
    from adaptarm.explore.page import Explorer, _work

    base = adaptarm.load_scenario("paper-5.1-unsupervised")
    ex = Explorer(base, tmp_path)
    try:
        ex._show(ex.runner.latest, _work(base), 0.0)
        assert ex.plots.current == "a" and len(ex.plots.sources[("a", "errors")].data["t"])
        ex.widgets["estimator.c0"].value = "1e5"          # the watcher submits it
        assert ex.cfg == base.with_changes({"estimator.c0": 1e5})
        ex._show(ex.runner.latest, _work(ex.cfg), 0.0)
        assert ex.plots.current == "b" and ex.metrics["prev"]["ise"] != ex.metrics["now"]["ise"]
        ex.pin.clicks += 1
        assert ex.metrics["pin"] is ex.metrics["now"] and not ex.unpin.disabled
        assert ex.sliders.under("estimator.c0")[0] not in ex.cards["estimator"]
        ex.place_sliders()                                # as the browser's page is ready
        assert ex.sliders["estimator.c0"].value == pytest.approx(5.0)  # the field's 1e5
        assert "robot.true_values.v1" not in ex.refusals  # made when its card opens
        children = list(ex.cards["estimator"].objects)
        ex.widgets["estimator.c0"].value = "-1"           # refused: nothing submitted
        assert ex.refusals["estimator.c0"].visible and ex.cfg.estimator.c0 == 1e5
        # the card's children are as they were: the browser draws no widget anew (the
        # field being typed in keeps its focus, a slider being dragged its handle)
        assert ex.cards["estimator"].objects == children
        assert children[:3] == [
            ex.widgets["estimator.c0"], ex.sliders["estimator.c0"], ex.refusals["estimator.c0"]]
        assert ex.sliders["estimator.c0"].value == pytest.approx(5.0)  # no place for -1
        ex.widgets["estimator.c0"].value = "1e5"
        assert not ex.refusals["estimator.c0"].visible
        # a valid change, then a refused one before the first was drawn: the first's
        # "running ..." (its timeout, in a browser's session) leaves the refusal shown
        ex.widgets["estimator.c0"].value = "2e5"
        valid = ex.runner.latest
        ex.widgets["estimator.c0"].value = "-1"
        ex._running(valid)
        assert ex.refusals["estimator.c0"].visible and "refused" in ex.status.object
        ex.widgets["estimator.c0"].value = "1e5"
        assert not ex.refusals["estimator.c0"].visible
        ex.sliders["estimator.c0"].value = 5.5            # the slider types its value
        assert ex.widgets["estimator.c0"].value == "316000"
        assert ex.cfg == base.with_changes({"estimator.c0": 316000.0})
        # in a browser's session a typed value's slider moves when its run is drawn
        # (or said running); the slider dragged before then stays where the hand put it
        running, ex._running = ex._running, lambda _token: None  # the timeout not yet
        ex.widgets["estimator.c0"].value = "1e5"
        ex.sliders["estimator.c0"].value = 5.52
        assert not ex._follow                                  # the typed value's dropped
        running(ex.runner.latest)
        assert ex.sliders["estimator.c0"].value == 5.52
        del ex._running
        # a run that failed is said so, and its "running ..." (its timeout) says nothing
        ex.widgets["estimator.c0"].value = "2e5"
        ex._show(ex.runner.latest, RuntimeError("boom"), 0.0)
        ex._running(ex.runner.latest)
        assert "the run failed: boom" in ex.status.object
        ex.sliders["supervisor.n1"].value = 3
        assert ex.widgets["supervisor.n1"].value == "3" and ex.cfg.supervisor.n1 == 3
        ex.widgets["estimator.c0"].value = "1e5"
        ex.widgets["supervisor.n1"].value = "0"
        assert ex.cfg == base.with_changes({"estimator.c0": 1e5})
        # a collapsed card's controls: in the page once it is opened, or when one of
        # its fields is refused (opened then, to show the message)
        assert ex.cards["robot"].collapsed and ex.cards["robot"].objects == []
        assert ex.cards["simulation"].collapsed and ex.cards["simulation"].objects == []
        ex.widgets["robot.true_values.v1"].value = "-2"
        assert not ex.cards["robot"].collapsed and ex.refusals["robot.true_values.v1"].visible
        objects = ex.cards["robot"].objects
        at = objects.index(ex.widgets["robot.true_values.v1"])
        assert objects[0] is ex.widgets["robot.unknown"] and objects[at:at + 3] == [
            ex.widgets["robot.true_values.v1"], ex.sliders["robot.true_values.v1"],
            ex.refusals["robot.true_values.v1"]]
        ex.widgets["robot.true_values.v1"].value = "0.5"
        assert not ex.refusals["robot.true_values.v1"].visible
        ex.cards["simulation"].collapsed = False
        assert ex.cards["simulation"].objects[0] is ex.widgets["simulation.duration"]
        ex.widgets["robot.unknown"].value = ["m1", "m23"]
        ex._show(ex.runner.latest, _work(ex.cfg), 0.0)
        assert ex.plots.params == ("m1", "m23") and ex.metrics["pin"] is None
        assert ex.tabs.dynamic and ex.tabs.active == 0  # angles and errors shown first
        assert [p.object for p in ex.tabs[0].select(pn.pane.Bokeh)] == [
            ex.plots.figures["angles"], ex.plots.figures["errors"]]
        assert set(ex.plots.figures) == {"angles", "errors"}  # the others: when opened
        assert ex.time_panes[3].object is None
        ex.tabs.active = 1
        assert ex.time_panes[3].object is ex.plots.figures["estimates"]
        ex.save_cfg.clicks += 1
        assert Config.from_file(tmp_path / "explore.toml") == ex.cfg
        ex.save_figs.clicks += 1
        assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == [
            f"{name}.{fmt}" for name in ("angles", "errors", "estimates", "supervisor",
                                         "torques") for fmt in ("png", "svg")]
        assert (tmp_path / "figures" / "angles.svg").read_text().lstrip().startswith("<?xml")
    finally:
        ex.close()


@pytest.mark.parametrize("scenario", ["paper-5.2-payload", "ur5-payload"])
def test_the_pages_documents_pass_bokehs_checks(tmp_path, scenario):
    """The server skips Bokeh's check of each session's document (a tenth of a second
    of the start-up): the page's documents are checked here, every part of them shown
    (each tab, each card, the sliders, a refusal)."""
    pn = pytest.importorskip("panel")
    from bokeh.core.validation import check_integrity
    from bokeh.document import Document

    from adaptarm.explore.page import Explorer, _work

    base = adaptarm.load_scenario(scenario)
    ex = Explorer(base, tmp_path)
    try:
        doc = Document()
        doc.add_root(ex.layout.get_root(doc))
        assert check_integrity(doc.models) == check_integrity([])  # no error, no warning
        ex._show(ex.runner.latest, _work(base), 0.0)
        ex.place_sliders()
        for i in range(len(ex.tabs)):
            ex.tabs.active = i
        for card in ex.cards.values():
            card.collapsed = False
        ex.widgets["estimator.c0"].value = "-1"
        assert ex.refusals["estimator.c0"].visible
        assert len(doc.models) > 300
        assert check_integrity(doc.models) == check_integrity([])
        assert isinstance(ex.layout, pn.Row)
    finally:
        ex.close()


def test_the_arm_plays_and_a_urdf_arm_turns(tmp_path):
    pytest.importorskip("panel")
    from adaptarm.explore.arm_view import FRAMES
    from adaptarm.explore.page import Explorer, _work

    base = adaptarm.load_scenario("ur5-payload")
    ex = Explorer(base, tmp_path)
    try:
        assert not any(r.visible for rs in ex.arm.poses.values() for r in rs)  # no run yet
        ex._show(ex.runner.latest, _work(base), 0.0)
        drawn = {role: all(r.visible for r in rs) for role, rs in ex.arm.poses.items()}
        assert drawn == {"now": True, "prev": False, "pin": False}  # an empty role: not
        ex.arm.player.value = FRAMES // 2                      # play, half way
        assert ex.arm.clock.value == pytest.approx(ex.arm.clock.end / 2)
        before = dict(ex.arm.sources["now"].data)
        ex.arm.player.value = FRAMES
        assert ex.arm.clock.value == pytest.approx(ex.arm.clock.end)
        assert ex.arm.sources["now"].data != before
        q = ex.results["now"].q[-1]
        ex.arm.view[1].value = 0                                  # level: page up is z
        seen = ex.arm.drawing.points(q)
        ex.arm.view[0].value = 135                                # turn round z
        assert ex.arm.drawing.view == (135.0, 0.0) and "azimuth 135" in ex.arm.note.object
        turned = ex.arm.drawing.points(q)
        # the same arm seen from elsewhere round the vertical: heights kept, not widths
        assert np.allclose(seen[:, 1], turned[:, 1]) and not np.allclose(seen, turned)
        assert ex.arm.sources["now"].data["x"] == turned[:, 0].tolist()
    finally:
        ex.close()
    paper = Explorer(adaptarm.load_scenario("paper-5.1"), tmp_path)
    try:
        assert paper.arm.view == []                               # a planar arm: its plane
    finally:
        paper.close()


def test_an_out_that_is_a_file_is_refused_at_start(tmp_path):
    from adaptarm.cli.explore import _out_problem

    afile = tmp_path / "f"
    afile.write_text("")
    assert "not a folder" in _out_problem(afile)
    assert _out_problem(tmp_path / "new" / "deeper") is None
