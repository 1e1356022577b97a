"""``adaptarm explore``'s latency: from a change of a field to the new metrics, and to the
plots drawn.

Usage: ``python benchmarks/bench_explore_latency.py [--changes N] [--rounds R]
[--scenario NAME] [--field KEY] [--against REV]``

Each round starts the command in a fresh process, opens its page in a headless
Chromium (software rendering, as the browser test), and types ``--changes`` values
into the field, one a second (the page idle between two), timing each as the browser
test does (``browser_helpers.CHANGE``): to the metrics cell changed, and to two frames
after the plots' data changed. The field's values step from its starting value, by a
hundredth of it a change.

The baseline, in the same run: with ``--against REV``, the same rounds from the
package at the git revision REV (a worktree of it, first on the path), alternating
with this tree's, and the ratio of the medians. Needs Chromium and Playwright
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
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import explore_tree  # noqa: E402  (beside this file)
from browser_helpers import ARGS, CHANGE, DEEP  # noqa: E402  (the browser tests' own)


def _round(browser, args, css: str, values, out: str, src: str | None = None) -> list:
    """One page's changes: [(ms to the metrics, ms to the plots drawn), ...]."""
    port = explore_tree.port()
    proc = subprocess.Popen([sys.executable, "-m", "adaptarm", "explore", "--scenario",
                             args.scenario, "--port", str(port), "--no-browser", "--out",
                             out], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=explore_tree.env_for(src))
    try:
        while f"localhost:{port}/" not in proc.stdout.readline():
            if proc.poll() is not None:
                raise SystemExit(f"adaptarm explore did not start: {proc.stderr.read()}")
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.add_init_script(DEEP)
        page.goto(f"http://localhost:{port}/")
        page.wait_for_function(explore_tree.METRICS_SHOWN, timeout=60000)
        page.wait_for_timeout(2000)  # the sliders placed, the page idle
        times = []
        for v in values:
            page.wait_for_timeout(1000)
            numbers, _text, drawn = page.evaluate(CHANGE, [css, v, explore_tree.CELL, 30000])
            if numbers is None or drawn is None:
                raise SystemExit(f"no new run shown after {args.field} = {v}")
            times.append((numbers, drawn))
        page.close()
        return times
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)


def _summary(times: list) -> dict:
    numbers, drawn = [t[0] for t in times], [t[1] for t in times]
    return {"metrics": statistics.median(numbers), "drawn": statistics.median(drawn),
            "drawn_p90": sorted(drawn)[int(0.9 * len(drawn))], "drawn_max": max(drawn),
            "changes": len(times)}


def _line(name: str, s: dict) -> str:
    return (f"  {name}: to the new metrics median {s['metrics']:.0f} ms; to the plots "
            f"drawn median {s['drawn']:.0f} ms (p90 {s['drawn_p90']:.0f}, max "
            f"{s['drawn_max']:.0f}); {s['changes']} changes")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--changes", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--scenario", default="paper-5.1-unsupervised")
    ap.add_argument("--field", default="estimator.c0")
    ap.add_argument("--against", metavar="REV", help="also time the package at this git "
                    "revision, rounds alternating")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    import adaptarm
    from adaptarm.explore.controls import control_specs

    controls = {c.key: c for c in control_specs(adaptarm.load_scenario(args.scenario))}
    control = controls.get(args.field)
    numbers = [k for k, c in controls.items() if c.kind == "number"]
    if control is None or control.kind != "number":
        raise SystemExit(f"--field: {args.field!r} is not a number control of the page; "
                         f"those are {', '.join(numbers)}")
    start = float(control.value)
    values = [f"{start * (1 + 0.01 * (k + 1)):.6g}" for k in range(args.changes)]
    exe = next((p for p in map(shutil.which, ("chromium", "chromium-browser")) if p), None)
    if exe is None:
        raise SystemExit("Chromium is not installed here (apt-get install chromium)")
    mine, theirs = [], []
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p, \
            explore_tree.revision(args.against, args.scenario, tmp) as other:
        browser = p.chromium.launch(executable_path=exe, args=ARGS)
        try:
            for _ in range(args.rounds):
                mine += _round(browser, args, control.css, values, tmp)
                if other:
                    theirs += _round(browser, args, control.css, values, tmp, other)
        finally:
            browser.close()
    print(f"adaptarm explore --scenario {args.scenario}, {args.field} changed "
          f"{args.changes} times a round, {args.rounds} rounds (headless Chromium, "
          f"software rendering)")
    result = {"this": _summary(mine)}
    print(_line("this tree", result["this"]))
    if theirs:
        result["against"] = {"rev": args.against, **_summary(theirs)}
        print(_line(f"at {args.against}", result["against"]))
        mine_, them = result["this"], result["against"]
        print(f"  this / that: to the metrics x{mine_['metrics'] / them['metrics']:.2f}, "
              f"to the plots drawn x{mine_['drawn'] / them['drawn']:.2f}")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
