"""Headless Chromium for the page tests (the report's layout, the explorer), or a skip."""

from __future__ import annotations

import shutil
from contextlib import contextmanager

import pytest

#: Chromium's flags for a test: no sandbox (root in CI), software rendering, and nothing
#: fetched on its own (the pages are checked to ask for nothing off their server).
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


#: Defines ``window.__deep(selector)``: the first match in the page or in any shadow root
#: under it (Panel's components draw into shadow roots).
DEEP = """
window.__deep = (sel) => {
  const walk = (root) => {
    const hit = root.querySelector(sel);
    if (hit) return hit;
    for (const el of root.querySelectorAll('*')) {
      if (el.shadowRoot) { const f = walk(el.shadowRoot); if (f) return f; }
    }
    return null;
  };
  return walk(document);
};
"""


#: Set a field's text and report [ms to the new numbers, the cell's text, ms to the plots
#: drawn]: the numbers when the metrics cell changes, the plots two frames after their
#: data changed. Each frame it looks in the metrics pane's own shadow root and at the
#: two sources found once: a walk of every shadow root of the page (window.__deep) at
#: each frame took the page's thread about 12 ms a change, which the measure counted.
CHANGE = """async ([css, text, cell, wait]) => {
  const host = window.__deep('.' + css);
  const input = host.shadowRoot ? host.shadowRoot.querySelector('input') : host;
  const pane = window.__deep('.metrics-pane');
  const find = () => pane.shadowRoot.querySelector(cell);
  const old = find();
  const before = old ? old.textContent : null;
  const doc = Bokeh.documents[0];
  const sources = ['a-errors', 'b-errors'].map(n => doc.get_model_by_name(n));
  const data = () => sources.map(m => m.data);
  const was = data();
  const frame = () => new Promise(r => requestAnimationFrame(r));
  input.value = text;
  const t0 = performance.now();
  input.dispatchEvent(new Event('change', {bubbles: true}));
  let numbers = null, drawn = null;
  while (performance.now() - t0 < (wait || 30000) && (numbers === null || drawn === null)) {
    await frame();
    const now = find();
    if (numbers === null && now && now.textContent !== before) numbers = performance.now() - t0;
    if (drawn === null && data().some((d, i) => d !== was[i])) {
      await frame(); await frame();
      drawn = performance.now() - t0;
    }
  }
  return [numbers, find() ? find().textContent : null, drawn];
}"""


@contextmanager
def chromium(unchecked: str):
    """A launched headless Chromium (Playwright's), closed afterwards.

    The test is skipped when Chromium or Playwright is not installed; ``unchecked``
    says what then goes unchecked.
    """
    exe = next((p for p in map(shutil.which, ("chromium", "chromium-browser")) if p), None)
    if exe is None:
        pytest.skip(f"Chromium is not installed here (apt-get install chromium); {unchecked}")
    sync = pytest.importorskip("playwright.sync_api", reason="playwright not installed")
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=ARGS)
        try:
            yield browser
        finally:
            browser.close()
