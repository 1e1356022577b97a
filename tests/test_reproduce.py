"""adaptarm reproduce (quick form, same code path): files, tables, verdicts, browser render."""

import html as htmllib
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from browser_helpers import chromium

from adaptarm.experiments.figures import FIGURES
from adaptarm.experiments.grid import grid_ids
from adaptarm.experiments.paper import MAY_STOP, RUNS, all_runs
from adaptarm.experiments.sensitivity import is_variant
from adaptarm.experiments.verdicts import claims, summarize
from adaptarm.results import SimulationResult

PNG = b"\x89PNG\r\n\x1a\n"

#: Every test here shares one ``reproduce --quick`` (about 12 s warm): the slow set.
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("repro")
    r = subprocess.run([sys.executable, "-m", "adaptarm", "reproduce", "--quick", "--out",
                        str(d)], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "The paper's claims" in r.stdout
    return d


@pytest.fixture(scope="module")
def facts(out):
    return summarize({s.id: SimulationResult.load(out / "runs" / f"{s.id}.nc") for s in RUNS})


def test_every_figure_is_a_nonempty_image_and_quick_drops_the_svgs(out):
    import matplotlib.image as mpimg

    for name in FIGURES:
        png = out / f"{name}.png"
        assert png.read_bytes()[:8] == PNG, name
        img = mpimg.imread(png)
        assert img.shape[0] > 100 and img.shape[1] > 100 and img.std() > 0.01, name
        assert not (out / f"{name}.svg").exists(), name  # quick: no SVG copies
    gif = (out / "arm_5.1.gif").read_bytes()
    assert gif[:6] in (b"GIF89a", b"GIF87a") and len(gif) > 10_000
    assert not list(out.glob(".*.tmp")) and not list(out.glob(".*"))  # no temporary left


def _may_stop(rid):
    """Runs that may end early: MAY_STOP's, Craig's grid, and the readings' variants (a
    variant's status is evidence the verdicts read: sensitivity.with_readings says it)."""
    return (rid in MAY_STOP or any(rid in grid_ids(g)[1] for g in ("5.1", "5.2"))
            or is_variant(rid))


def test_metrics_csv_has_every_run_with_units_in_its_headers(out):
    df = pd.read_csv(out / "metrics.csv")
    assert sorted(df["run"]) == sorted(s.id for s in all_runs())
    assert len(all_runs()) > 4 * len(RUNS)  # every verdict re-run under each open reading
    ok = df[df["status"] == "ok"]
    for col in ("ise [rad^2 s]", "iae [rad s]", "max_abs_error [rad]",
                "rms_error_after_tf [rad]", "final_param_error [rel.]", "ise_j2 [rad^2 s]",
                "ise_j3 [rad^2 s]", "p_hat_final_m1 [kg]", "p_hat_final_Izz [kg m^2]",
                "p_hat_final_v1 [N m s/rad]", "wall_time_s [s]"):
        assert np.all(np.isfinite(ok[col])), col
    for col in df.columns:  # every quantity with a unit says it
        if col.startswith(("ise", "iae", "max_abs", "rms", "final_param", "p_hat", "param_")):
            assert re.search(r" \[.+\]$", col), col
    stopped = df.loc[df["status"] != "ok", "run"]
    assert all(_may_stop(rid) for rid in stopped), list(stopped)
    for spec in RUNS:
        assert (out / "runs" / f"{spec.id}.nc").stat().st_size > 0
    assert not [f for f in (out / "runs").iterdir() if is_variant(f.name)]  # rows only


def _report(out):
    return (out / "report.html").read_text()


def test_report_references_every_figure_readings_and_no_shared_folder(out):
    page = _report(out)
    for name in FIGURES:
        assert f'alt="{name}"' in page
    assert page.count("data:image/png;base64,") == len(FIGURES)
    assert "data:image/gif;base64," in page
    assert "Quick mode" in page
    assert "shared/" not in page
    assert "readings.md" in page
    for row in ("reference acceleration at t = 0", "torque (2) at t_k with P_hat_{k+1}",
                "Remark 4: the trace rule alone", "Remark 4: g_k with c_bar",
                "Remark 4: c_k clipped to [c_min, c_max], no trace guard",
                "Remark 4, the rule alone over 4 s: lambda_k = 1 - delta at the top",
                "sampling period (none in the paper): 0.5 ms",
                "free parameter supervised: gamma_k"):
        assert htmllib.escape(row) in page, row
    for unit in ("ISE [rad^2 s]", "max |e| [rad]", "final param. error [rel.]"):
        assert htmllib.escape(unit) in page
    # the setup names the plant the runs had (it said "RK4" after the default changed)
    import adaptarm
    from adaptarm.experiments.report import plant_words

    plant = plant_words(adaptarm.load_scenario("paper-5.2").simulation)
    assert "error-controlled" in plant and htmllib.escape(plant) in page
    assert "RK4 plant" not in page
    # the Craig grid rows that equal computed torque on P_hat_0 say why, with their runs
    df = pd.read_csv(out / "metrics.csv").set_index("run")
    same = [r for r in ("5.1-craig-gamma-100000", "5.2-craig-gamma-100000")
            if df.loc[r, "status"] == "ok" and df.loc[r, "ise [rad^2 s]"] ==
            df.loc[r.split("-")[0] + "-ct-initial", "ise [rad^2 s]"]]
    for rid in same:
        assert rid in page.split("Why some Craig grid rows equal")[1], rid


def test_report_verdicts_follow_from_the_runs(out, facts):
    """The report's verdicts are those the verdict logic gives on the saved records."""
    page = htmllib.unescape(_report(out))
    found = claims(facts)
    shown = re.findall(r"Verdict: <b class=\"\w+\">([a-z ]+)</b>", page)
    assert shown == [c["verdict"] for c in found]
    for c in found:
        assert c["claim"] in page
        for p in c["parts"]:
            assert f"{p['what']}: <b class=\"{p['verdict'].split()[0]}\">{p['verdict']}" in page
    # beside each verdict: which of the open readings flip it, which only move it
    assert page.count("Readings (") == len(found)
    assert page.count('class="reading"') > len(found)
    sampling = next(c for c in found if c["claim"].startswith("Adaptive sampling"))
    ratio = facts["5.2-fig10-adaptive"]["ise_j3"] / facts["5.2-fig10-constant"]["ise_j3"]
    assert f"{ratio:.3g}" in sampling["parts"][0]["numbers"]


LAYOUT = """() => {
  const vw = document.documentElement.clientWidth;
  const imgs = Array.from(document.images).map(i => {
    const r = i.getBoundingClientRect();
    const a = i.closest('a');
    return {alt: i.alt, ok: i.complete && i.naturalWidth > 0, left: r.left, right: r.right,
            shown: r.width, natural: i.naturalWidth, src: i.getAttribute('src'),
            href: a ? a.getAttribute('href') : null};
  });
  const clipped = Array.from(document.querySelectorAll('h1, h2, h3, figcaption, .claim, p'))
    .filter(e => e.scrollWidth > e.clientWidth + 1).map(e => e.textContent.slice(0, 60));
  return {vw: vw, page: document.documentElement.scrollWidth,
          body: document.body.scrollWidth, imgs: imgs, clipped: clipped};
}"""


def _full_size(out, img):
    """Whether ``img`` (LAYOUT's) links to a file of ``out`` holding the bytes it shows."""
    import base64

    if not img["href"] or "/" in img["href"] or not (out / img["href"]).is_file():
        return False
    return base64.b64decode(img["src"].split(",", 1)[1]) == (out / img["href"]).read_bytes()


@pytest.mark.parametrize("width", [1400, 420])
def test_report_fits_the_screen_in_headless_chromium(out, tmp_path, width):
    """Nothing sideways; every image loads; at 1400 px the figures are shown at their
    own size (their 9 pt legends as drawn, tests/test_figures.py); an image shown smaller
    (all of them at 420 px) links to its full-size file beside the report."""
    with chromium("the report's layout is not checked") as browser:
        page = browser.new_page(viewport={"width": width, "height": 900})
        page.goto(Path(out / "report.html").as_uri())
        page.wait_for_load_state("load")
        layout = page.evaluate(LAYOUT)
        tap = page.locator(".tap").is_visible()
        shot = tmp_path / f"report-{width}.png"
        page.screenshot(path=str(shot), full_page=True)
        title = page.title()
    imgs = layout["imgs"]
    assert [i["alt"] for i in imgs] == [*FIGURES, "arm_5.1"]
    assert all(i["ok"] for i in imgs), [i["alt"] for i in imgs if not i["ok"]]
    wide = [i["alt"] for i in imgs if i["left"] < 0 or i["right"] > layout["vw"]]
    assert not wide, (width, wide)
    assert layout["page"] <= layout["vw"], "the page scrolls sideways"
    assert layout["body"] <= layout["vw"], "the body is wider than the screen"
    assert not layout["clipped"], layout["clipped"]
    shrunk = [i for i in imgs if i["shown"] < i["natural"] - 1]
    if width == 1400:
        assert not shrunk, [(i["alt"], i["shown"], i["natural"]) for i in shrunk]
        assert not tap
    else:
        assert len(shrunk) == len(imgs) and tap  # 420 px: every figure is wider
    unlinked = [i["alt"] for i in shrunk if not _full_size(out, i)]
    assert not unlinked, (width, unlinked)
    assert "De la Sen" in title
    assert shot.stat().st_size > 50_000
