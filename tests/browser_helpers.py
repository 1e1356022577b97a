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
