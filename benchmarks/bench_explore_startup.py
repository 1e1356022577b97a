"""Where ``adaptarm explore``'s start-up goes: from the command to the first metrics.

Usage: ``python benchmarks/bench_explore_startup.py [--rounds R] [--scenario NAME]``

Each round starts the command in a fresh process, as the browser test does, with a
headless Chromium already running (software rendering), and times from the command's
start (wall clock, the median of ``--rounds``, after one round that fills the disk
caches):

- ``address``: the server listens and prints its address;
- ``page``: the page's first byte reaches the browser (the page's first run is drawn
  into it when it has ended by then);
- ``scripts``: Bokeh's and Panel's scripts loaded and run (the document is interactive);
- ``metrics``: the first run's metrics are in the page (what the test reports);
- ``sliders``: the numbers' sliders are in the page (they are sent once the browser
  has drawn the rest).

The baseline, in the same run: the imports the command cannot start without
(``adaptarm.cli`` and Panel) in a fresh process of their own, the median of the rounds.
With ``--against REV``, a second baseline: the same command from the package at the
git revision REV (a worktree of it, first on the path), its rounds alternating with
this one's, and each phase's ratio. Needs Chromium and Playwright
(``pip install 'adaptarm[test]'``); ``--against`` needs git.
"""

import argparse
import json
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import explore_tree  # noqa: E402  (beside this file)
from browser_helpers import ARGS, DEEP  # noqa: E402  (the browser tests' flags and finder)

SLIDER = "() => window.__deep('.slide-estimator-c0') !== null"
NAV = ("() => { const n = performance.getEntriesByType('navigation')[0];"
       " return [performance.timeOrigin, n.responseStart, n.domInteractive]; }")


def _round(browser, scenario: str, out: str, src: str | None = None) -> dict:
    """One start-up's phases; ``src``: the package's folder to run instead (first on
    the path), None for the installed one."""
    port = explore_tree.port()
    env = explore_tree.env_for(src)
    began = time.time()
    proc = subprocess.Popen([sys.executable, "-m", "adaptarm", "explore", "--scenario",
                             scenario, "--port", str(port), "--no-browser", "--out", out],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    try:
        while f"localhost:{port}/" not in proc.stdout.readline():
            if proc.poll() is not None:
                raise SystemExit(f"adaptarm explore did not start: {proc.stderr.read()}")
        address = time.time() - began
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.add_init_script(DEEP)
        page.goto(f"http://localhost:{port}/")
        page.wait_for_function(explore_tree.METRICS_SHOWN, timeout=60000, polling=10)
        metrics = time.time() - began
        page.wait_for_function(SLIDER, timeout=60000, polling=10)
        sliders = time.time() - began
        origin, first_byte, interactive = page.evaluate(NAV)
        page.close()
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
    start = origin / 1e3 - began
    return {"address": address, "page": start + first_byte / 1e3,
            "scripts": start + interactive / 1e3, "metrics": metrics, "sliders": sliders}


def _imports() -> float:
    code = ("import time; t = time.perf_counter(); import adaptarm.cli, panel; "
            "print(time.perf_counter() - t)")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--scenario", default="paper-5.1-unsupervised")
    ap.add_argument("--against", metavar="REV", help="also time the package at this git "
                    "revision, rounds alternating")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    exe = next((p for p in map(shutil.which, ("chromium", "chromium-browser")) if p), None)
    if exe is None:
        raise SystemExit("Chromium is not installed here (apt-get install chromium)")
    rounds, base, theirs = [], [], []
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p, \
            explore_tree.revision(args.against, args.scenario, tmp) as other:
        browser = p.chromium.launch(executable_path=exe, args=ARGS)
        try:
            _round(browser, args.scenario, tmp)  # fills the disk caches
            if other:
                _round(browser, args.scenario, tmp, other)  # and the revision's
            for _ in range(args.rounds):
                rounds.append(_round(browser, args.scenario, tmp))
                base.append(_imports())
                if other:
                    theirs.append(_round(browser, args.scenario, tmp, other))
        finally:
            browser.close()
    med = {k: statistics.median(r[k] for r in rounds) for k in rounds[0]}
    imports = statistics.median(base)
    print(f"adaptarm explore --scenario {args.scenario}: from the command, the median of "
          f"{args.rounds} rounds (headless Chromium, already running)")
    for k, v in med.items():
        each = ", ".join(f"{r[k]:.2f}" for r in rounds)
        print(f"  {k:8s} {v:5.2f} s  (rounds: {each})")
    print(f"baseline: import adaptarm.cli, panel in a fresh process {imports:.2f} s; "
          f"first metrics / baseline x{med['metrics'] / imports:.2f}")
    result = {"median": med, "imports": imports}
    if theirs:
        them = {k: statistics.median(r[k] for r in theirs) for k in theirs[0]}
        print(f"against {args.against}, rounds alternating with these:")
        for k, v in them.items():
            each = ", ".join(f"{r[k]:.2f}" for r in theirs)
            print(f"  {k:8s} {v:5.2f} s  (rounds: {each})  this / that x{med[k] / v:.2f}")
        result["against"] = {"rev": args.against, "median": them}
    print(json.dumps(result))


if __name__ == "__main__":
    main()
