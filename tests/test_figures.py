"""The reproduction's figures hold the data they claim; run plots and the animation."""

import re

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

import adaptarm
from adaptarm.animate import animate, differences, frame_times
from adaptarm.experiments.figures import FIGURES
from adaptarm.experiments.figures_more import BAND
from adaptarm.experiments.paper import run_all
from adaptarm.experiments.plotting import IDENTICAL, draw, envelope, figure


@pytest.fixture(scope="module")
def res():
    return run_all(quick=True)


@pytest.fixture(scope="module")
def figs(res):
    return {name: fn(res) for name, fn in FIGURES.items()}


def labels(fig):
    return [line.get_label() for ax in fig.axes for line in ax.get_lines()]


def line(fig, ax_index, start):
    ax = fig.axes[ax_index]
    found = [ln for ln in ax.get_lines() if ln.get_label().startswith(start)]
    assert found, (start, [ln.get_label() for ln in ax.get_lines()])
    return found[0]


def _legends(fig):
    return list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]


@pytest.mark.slow
def test_every_figure_has_curves_and_its_texts_inside_the_image(figs):
    for name, fig in figs.items():
        assert any(ax.get_lines() for ax in fig.axes), name
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        renderer = canvas.get_renderer()
        box = fig.bbox
        texts = [fig._suptitle] if fig._suptitle is not None else []
        texts += [ax.title for ax in fig.axes] + [t for lg in _legends(fig) for t in lg.texts]
        for text in texts:
            if not text.get_text():
                continue
            ext = text.get_window_extent(renderer)
            assert ext.x0 >= box.x0 - 1 and ext.x1 <= box.x1 + 1, (name, text.get_text())
            assert ext.y0 >= box.y0 - 1 and ext.y1 <= box.y1 + 1, (name, text.get_text())
        for ax in fig.axes:  # a note on a line (c_min = 5) lies inside its panel
            for text in ax.texts:
                ext, inner = text.get_window_extent(renderer), ax.bbox
                assert inner.x0 - 1 <= ext.x0 and ext.x1 <= inner.x1 + 1, (name, text.get_text())
                assert inner.y0 - 1 <= ext.y0 and ext.y1 <= inner.y1 + 1, (name, text.get_text())


#: Height of DejaVu Sans's capitals, per em (1493 / 2048).
CAP = 0.729


@pytest.mark.slow
def test_legend_tick_and_note_text_is_at_least_9_px_high(figs):
    """Capitals of 9 px or more in the PNG (shown at its own size in the report)."""
    from adaptarm.experiments.plotting import DPI

    for name, fig in figs.items():
        FigureCanvasAgg(fig).draw()
        texts = [t for lg in _legends(fig) for t in lg.texts]
        for ax in fig.axes:
            texts += [ax.title, *ax.texts]
            texts += [t for axis in (ax.xaxis, ax.yaxis) for t in axis.get_ticklabels()]
        small = {(t.get_text(), t.get_fontsize()) for t in texts
                 if t.get_text() and t.get_fontsize() * DPI / 72 * CAP < 9.0}
        assert not small, (name, sorted(small))


def _solid_columns(ax, line) -> int:
    """Pixel columns of ``ax`` in which ``line`` spans over 30 % of the panel's height.

    A curve that switches from sample to sample, drawn as a line, paints such columns
    one after the other: a solid block that hides what is under it.
    """
    xy = ax.transData.transform(np.asarray(line.get_xydata(), float))
    xy = xy[np.isfinite(xy).all(axis=1)]
    if len(xy) < 3:
        return 0
    col = np.floor(xy[:, 0]).astype(int)
    col -= col.min()
    lo = np.full(col.max() + 1, np.inf)
    hi = np.full(col.max() + 1, -np.inf)
    for end in (xy[:-1, 1], xy[1:, 1]):  # a segment counts in the column it ends in
        np.minimum.at(lo, col[1:], end)
        np.maximum.at(hi, col[1:], end)
    return int(np.sum(hi - lo > 0.3 * ax.bbox.height))


@pytest.mark.slow
def test_no_curve_is_drawn_as_a_solid_block(figs):
    for name, fig in figs.items():
        FigureCanvasAgg(fig).draw()
        for ax in fig.axes:
            for ln in ax.get_lines():
                assert _solid_columns(ax, ln) < 20, (name, ln.get_label())


def test_solid_columns_finds_a_switching_line_and_passes_steps():
    fig, ax = figure()
    t = np.linspace(0, 1, 4000)
    switching = ax[0, 0].plot(t, np.where(np.arange(t.size) % 2, 4.0, 0.0))[0]
    steps = ax[0, 0].step(t, np.floor(t * 5), where="post")[0]
    FigureCanvasAgg(fig).draw()
    assert _solid_columns(ax[0, 0], switching) > 200
    assert _solid_columns(ax[0, 0], steps) < 5


def test_identical_runs_are_drawn_once_and_marked(res, figs):
    np.testing.assert_array_equal(res["5.1-supervised-text"].arrays["q"],
                                  res["5.1-supervised-captions"].arrays["q"])
    merged = [lb for lb in labels(figs["fig05_theta2"]) if IDENTICAL in lb]
    assert merged and "text" in merged[0] and "captions" in merged[0]
    assert not any(lb.startswith("supervised, N1 = 5") for lb in labels(figs["fig05_theta2"]))
    n1 = labels(figs["fig11_horizon_n1"])
    assert any(lb.startswith("N1 = 0") for lb in n1)


def test_draw_merges_only_equal_curves():
    fig, ax = figure()
    x = np.arange(4.0)
    groups = draw(ax[0, 0], [{"label": "a", "x": x, "y": x}, {"label": "b", "x": x, "y": x},
                             {"label": "c", "x": x, "y": x + 1e-12},
                             {"label": "d", "x": x, "y": np.r_[np.nan, x[1:]]},
                             {"label": "e", "x": x, "y": np.r_[np.nan, x[1:]]}])
    assert groups == [["a", "b"], ["c"], ["d", "e"]]
    assert [ln.get_label() for ln in ax[0, 0].get_lines()][0] == f"a = b {IDENTICAL}"


def test_errors_are_against_time(res, figs):
    for name, rid in (("fig10_theta3_sampling", "5.2-fig10-adaptive"),
                      ("fig11_horizon_n1", "5.2-fig11-n1-0"),
                      ("fig12_horizon_n2", "5.2-fig12-n2-0")):
        fig = figs[name]
        assert fig.axes[1].get_xlabel() == "t [s]"
        xs = [ln.get_xdata() for ln in fig.axes[1].get_lines()]
        assert any(np.array_equal(x, res[rid].arrays["t"]) for x in xs), name


def test_torque_figures_show_the_transient(figs):
    for name in ("fig06_tau1", "fig07_tau2"):
        fig = figs[name]
        assert fig.axes[1].get_xlim() == (0.0, 0.03)
        lo, hi = fig.axes[1].get_ylim()
        ln = line(fig, 1, "supervised")
        tau = ln.get_ydata()[ln.get_xdata() <= 0.03]
        assert lo <= tau.min() and tau.max() <= hi
        assert tau.max() - tau.min() > 0.5 * (hi - lo)  # the transient fills the panel


def test_fig8_plain_ticks_and_window(figs):
    fig = figs["fig08_c_wfw"]
    x = line(fig, 0, "supervised").get_xdata()
    assert x[0] == 50 and x[-1] == 65
    for ax in fig.axes:
        assert ax.get_yscale() == "linear"
    FigureCanvasAgg(fig).draw()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            ticks = [t.get_text().replace("\u2212", "-") for t in axis.get_ticklabels()
                     if t.get_visible() and t.get_text()]
            assert ticks or axis is ax.xaxis  # shared x: only the bottom panel labels it
            assert all(re.fullmatch(r"-?\d+(\.\d+)?", t) for t in ticks), ticks
            assert axis.get_offset_text().get_text() == ""  # no offset or x 10^n


def test_new_figures_hold_their_data(res, figs):
    per = figs["fig_periods"]
    law4 = line(per, 0, "Law 4")
    np.testing.assert_array_equal(law4.get_ydata(), res["5.2-law4"].arrays["period"] * 1e3)
    assert per.axes[0].get_xlabel() == "t [s]"
    cw = line(figs["fig_c_whole"], 0, "5.2, constant")
    np.testing.assert_array_equal(cw.get_ydata(), res["5.2-fixed-period"].arrays["c"])
    lam = figs["fig_lambda"]
    # each run as its range over BAND samples: the edges hold the data between them
    upper = line(lam, 0, "adaptarm")
    lower = lam.axes[0].get_lines()[lam.axes[0].get_lines().index(upper) + 1]
    assert lower.get_label() == "_lower edge" and lower.get_color() == upper.get_color()
    data = res["5.2-lambda-4s"].arrays["lam"]
    np.testing.assert_array_equal(np.c_[lower.get_ydata(), upper.get_ydata()],
                                  np.c_[envelope(data, BAND)])
    assert np.all(lower.get_ydata() <= data) and np.all(data <= upper.get_ydata())
    assert any("the rule alone" in lb for lb in labels(lam))  # (quick: identical runs)
    v1 = line(figs["fig_v1"], 0, "5.1 unsupervised")
    np.testing.assert_array_equal(v1.get_ydata(), res["5.1-unsupervised"].arrays["p_hat"][:, 3])
    comp = labels(figs["fig_comparators"])
    for start in ("paper, unsupervised", "Craig, Gamma = I", "Slotine-Li", "CT, true P"):
        assert sum(lb.startswith(start) for lb in comp) >= 2, start  # both experiments
    faults = figs["fig_faults"]
    assert any(lb.startswith("rejected readings") for lb in labels(faults))
    for start in ("plain", "dead zone", "projection"):
        assert any(lb.startswith(start) for lb in labels(faults)), start


def test_envelope_is_the_running_range():
    lo, hi = envelope(np.array([0.0, 1, 0, 1, 0, 5]), 3)
    np.testing.assert_array_equal(lo, [0, 0, 0, 0, 0, 0])
    np.testing.assert_array_equal(hi, [1, 1, 1, 1, 5, 5])


def test_periods_name_each_run_once(res, figs):
    # section 5.2's adaptive run is the Law 2 scenario: the figure draws it as Law 2
    np.testing.assert_array_equal(res["5.2-adaptive"].arrays["period"],
                                  res["5.2-law2"].arrays["period"])
    names = [part.removesuffix(f" {IDENTICAL}") for lb in labels(figs["fig_periods"])
             for part in re.split(r" = (?=[A-Z])", " ".join(lb.split()))]  # not N1 = 3
    assert len(names) == len(set(names)) and "Law 2" in names, names
    assert not any("5.2" in n for n in names), names
    assert "\n" in figs["fig_periods"].axes[0].get_title()  # two lines, broken by hand


def test_faults_panels_have_their_own_legends_and_styles(figs):
    fig = figs["fig_faults"]
    assert not fig.legends and all(ax.get_legend() for ax in fig.axes)
    for ax in fig.axes:  # a panel's legend names its own curves only
        shown = [t.get_text() for t in ax.get_legend().texts]
        assert shown == [ln.get_label() for ln in ax.get_lines()]
    style = {}
    for ln in (ln for ax in fig.axes for ln in ax.get_lines()):
        key = (ln.get_color(), ln.get_linestyle(), ln.get_marker())
        assert style.setdefault(key, ln.get_label()) == ln.get_label(), (key, style[key])


def test_run_plot_panels_backend_and_literal_names(tmp_path):
    backend = matplotlib.get_backend()
    cfg = adaptarm.load_scenario("paper-5.2-payload").with_changes(
        {"simulation.duration": 0.4, "name": "$x^$ run"})
    res = adaptarm.simulate(cfg)
    figs = res.plot(out_dir=tmp_path)
    assert matplotlib.get_backend() == backend
    assert set(figs) == {"angles", "errors", "torques", "estimates", "supervisor"}
    assert (tmp_path / "supervisor.png").stat().st_size > 1000
    ylabels = [ax.get_ylabel() for ax in figs["supervisor"].axes]
    assert ylabels == ["T_k [ms]", "c_k", "lambda_k", "||W F W^T||"]
    assert r"\$x^\$" in figs["angles"].axes[0].get_title()
    truth = [ln for ln in figs["estimates"].axes[0].get_lines() if ln.get_linestyle() == "--"]
    t_event = cfg.robot.events[0].time
    assert [tuple(ln.get_xdata()) for ln in truth][0] == (0.0, t_event)
    assert truth[0].get_ydata()[0] == 0.0  # no payload before the pick-up
    assert truth[1].get_xdata()[0] == t_event
    assert truth[1].get_ydata()[0] == cfg.robot.events[0].true_values["m_payload"]
    for key, fig in figs.items():  # the fixed margins hold every label and tick label
        renderer = FigureCanvasAgg(fig).get_renderer()
        fig.draw(renderer)
        for ax in fig.axes:
            box = ax.get_tightbbox(renderer)  # what is drawn: labels, tick labels, title
            assert fig.bbox.x0 <= box.x0 and box.x1 <= fig.bbox.x1, (key, ax.get_ylabel())
            assert fig.bbox.y0 <= box.y0 and box.y1 <= fig.bbox.y1, (key, ax.get_ylabel())
            label = ax.yaxis.label.get_window_extent(renderer)
            lo, hi = sorted(ax.get_ylim())
            ticks = [tick.label1.get_window_extent(renderer)
                     for tick in ax.yaxis.get_major_ticks()
                     if lo <= tick.get_loc() <= hi and tick.label1.get_text()]
            assert not any(label.overlaps(t) for t in ticks), (key, ax.get_ylabel())


def test_animation_one_clock_titles_and_refused_suffix(res, tmp_path):
    a, b = res["5.2-fig10-constant"], res["5.2-fig10-adaptive"]
    assert len(a.arrays["t"]) != len(b.arrays["t"])
    times = frame_times([a, b], 5)
    assert times[0] == 0.0 and times[-1] == min(a.arrays["t"][-1], b.arrays["t"][-1])
    titles = differences([a.config, b.config])
    assert titles == ["sampling.law = constant", "sampling.law = law2"]
    out = animate([a, b], tmp_path / "two.gif", frames=4)
    assert out.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    with pytest.raises(ValueError, match="--out"):
        animate([a, b], tmp_path / "x.png")
    with pytest.raises(ValueError, match="--out"):
        animate([a], tmp_path / "x.gif", still=True)
    still = animate([a, b], tmp_path / "x.png", still=True)
    assert still.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_animation_frames_are_full_drawings(res, tmp_path):
    """Each frame (drawn on a stored background) has the pixels of a full drawing."""
    import io

    from PIL import Image, ImageSequence

    import adaptarm.animate as anim

    a, b = res["5.2-fig10-constant"], res["5.2-fig10-adaptive"]
    titles = differences([a.config, b.config])
    times = frame_times([a, b], 3)
    gif = animate([a, b], tmp_path / "two.gif", frames=3)
    frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(Image.open(gif))]
    assert len(frames) == 3
    for f in (0, 2):
        fig, _, panels = anim._figure([a, b], titles, times)
        for panel in panels:
            anim._set_frame(panel, f, times)
        png, quantized = io.BytesIO(), io.BytesIO()
        fig.savefig(png, format="png")
        Image.open(png).convert("RGB").save(quantized, format="GIF")
        full = np.asarray(Image.open(quantized).convert("RGB"))
        assert full.shape == frames[f].shape
        assert np.array_equal(full, frames[f]), f"frame {f} differs from a full drawing"
    assert not np.array_equal(frames[0], frames[2])  # the arms moved


def test_laws_table_units():
    from adaptarm.units import METRIC_UNITS, metric_header

    assert metric_header("ise_j3") == "ise_j3 [rad^2 s]"
    assert metric_header("max_abs_error_j3") == "max_abs_error_j3 [rad]"
    assert metric_header("mean_period") == "mean_period [s]"
    assert metric_header("frac_t_max") == "frac_t_max"
    assert METRIC_UNITS["max_abs_error"] == "rad"  # one unit per quantity, as in metrics.csv


def test_one_unit_table_for_every_output():
    """Metrics and parameters take their units from adaptarm.units wherever shown."""
    from adaptarm.cli.run import METRICS_SHOWN
    from adaptarm.experiments.report import METRICS
    from adaptarm.explore.table import _label
    from adaptarm.tune.outputs import header as tune_header
    from adaptarm.units import METRIC_UNITS, metric_header, metric_unit, param_unit

    assert metric_unit("ise_j12") == "rad^2 s" and metric_unit("peak_torque") == "N m"
    assert metric_unit("param_error_m1") == "rel." and metric_unit("nonsense") == ""
    assert [param_unit(p) for p in ("m1", "m23", "mx3", "payload_mz", "payload_m",
                                    "Izz", "payload_Ixy", "v2", "k1", "other")] == [
        "kg", "kg", "kg m", "kg m", "kg", "kg m^2", "kg m^2", "N m s/rad", "N m", "SI"]
    assert metric_unit("p_hat_final_payload_my") == "kg m"
    for key in ("ise", "final_param_error", "p_hat_final_Izz", "max_abs_error_j2"):
        assert tune_header("mean", key) == metric_header(key, "mean")
    assert _label("ise") == metric_header("ise")
    assert all(unit in (METRIC_UNITS[k], "-") for k, _l, unit in METRICS if k in METRIC_UNITS)
    assert all(metric_unit(k) == METRIC_UNITS.get(k, "") for k in METRICS_SHOWN)


def test_figures_drawn_by_the_pool_are_the_bytes_drawn_here(res, tmp_path):
    from adaptarm.experiments.drawing import FigurePool

    names = ["fig09_m1", "fig_v1", "fig_periods", "fig_estimates_52"]
    paths = {}
    for workers in (0, 1):
        out = tmp_path / f"w{workers}"
        out.mkdir()
        with FigurePool(workers, names=names) as pool:
            pool.submit(res, out, svg=False)
            paths[workers] = pool.finish()
        assert list(paths[workers]) == names
        assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.png" for n in names)
    for name in names:
        assert paths[0][name].read_bytes() == paths[1][name].read_bytes(), name


def test_figure_pool_refuses_bad_arguments():
    from adaptarm.experiments.drawing import FigurePool

    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="workers"):
            FigurePool(bad)
    with pytest.raises(ValueError, match="names"):
        FigurePool(0, names=["fig99"])
    with pytest.raises(ValueError, match="submit"):
        FigurePool(0).finish()
