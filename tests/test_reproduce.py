"""adaptarm reproduce (quick form, same code path): files, table, report, browser render."""

import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from adaptarm.experiments.figures import FIGURES
from adaptarm.experiments.paper import RUNS

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("repro")
    r = subprocess.run([sys.executable, "-m", "adaptarm", "reproduce", "--quick", "--out",
                        str(d)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "The paper's claims" in r.stdout
    return d


@pytest.mark.slow
def test_every_figure_is_a_nonempty_image(out):
    import matplotlib.image as mpimg

    for name in FIGURES:
        png = out / f"{name}.png"
        assert png.read_bytes()[:8] == PNG, name
        img = mpimg.imread(png)
        assert img.shape[0] > 100 and img.shape[1] > 100 and img.std() > 0.01, name
        svg = (out / f"{name}.svg").read_text()
        assert "<svg" in svg and len(svg) > 5000, name
    gif = (out / "arm_5.1.gif").read_bytes()
    assert gif[:6] in (b"GIF89a", b"GIF87a") and len(gif) > 10_000


@pytest.mark.slow
def test_metrics_csv_has_every_run_with_finite_numbers(out):
    df = pd.read_csv(out / "metrics.csv")
    assert sorted(df["run"]) == sorted(s.id for s in RUNS)
    for col in ("ise", "iae", "max_abs_error", "rms_error_after_tf", "final_param_error",
                "ise_j2", "ise_j3"):
        assert np.all(np.isfinite(df[col])), col
    assert (df["status"] == "ok").all()
    for spec in RUNS:
        assert (out / "runs" / f"{spec.id}.nc").stat().st_size > 0


@pytest.mark.slow
def test_report_references_every_figure_and_claim(out):
    html = (out / "report.html").read_text()
    for name in FIGURES:
        assert f'alt="{name}"' in html
    assert html.count("data:image/png;base64,") == len(FIGURES)
    assert "data:image/gif;base64," in html
    assert html.count("Verdict:") == 5
    for verdict in ("holds", "does not hold", "depends"):
        assert verdict in html
    assert "Where we read the paper differently" in html


def _chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.mark.slow
def test_report_renders_in_headless_chromium(out, tmp_path):
    exe = _chromium()
    if exe is None:
        pytest.skip("Chromium is not installed here (.ci/run installs Debian's chromium)")
    sync = pytest.importorskip("playwright.sync_api", reason="playwright not installed")
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=[
            "--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--no-first-run"])
        page = browser.new_page(viewport={"width": 1100, "height": 900})
        page.goto((out / "report.html").as_uri())
        page.wait_for_load_state("load")
        images = page.evaluate(
            "() => Array.from(document.images).map(i => [i.alt, i.complete, i.naturalWidth])")
        shot = tmp_path / "report.png"
        page.screenshot(path=str(shot), full_page=True)
        title = page.title()
        browser.close()
    assert len(images) == len(FIGURES) + 1
    broken = [alt for alt, done, width in images if not (done and width > 0)]
    assert not broken, broken
    assert "De la Sen" in title
    assert shot.stat().st_size > 50_000
