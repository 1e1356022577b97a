"""Where a warm ``adaptarm reproduce`` spends its time, and the animation's drawing.

Usage: ``python benchmarks/bench_reproduce.py [--frames N]``

Times, in one process with Numba's cache warm (a first call loads it): the 82 runs
(:func:`adaptarm.experiments.paper.run_all`), saving their records, the figures (PNG
and SVG), the 5.1 animation and the report. The animation is also drawn the way it
was before it drew on a stored background (each frame a full ``savefig`` and a PNG
decode, the baseline), in the same run, on the same frames: the ratio is the figure
to compare across machines. The two give the same pixels (tests/test_figures.py).
"""

import argparse
import io
import tempfile
import time
from pathlib import Path


def full_drawings(results, titles, times):
    """The baseline: every frame a full drawing (layout included), PNG-encoded, decoded."""
    from PIL import Image

    import adaptarm.animate as anim

    fig, _, panels = anim._figure(results, titles, times)
    images = []
    for f in range(len(times)):
        for panel in panels:
            anim._set_frame(panel, f, times)
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        images.append(Image.open(io.BytesIO(buf.getvalue())).convert("RGB"))
    return images


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=40)
    args = ap.parse_args()
    from adaptarm.animate import animate, differences, frame_times
    from adaptarm.experiments.figures import FIGURES, draw_one
    from adaptarm.experiments.paper import run_all
    from adaptarm.experiments.report import write_html
    from adaptarm.experiments.reproduce import save_runs, write_metrics
    from adaptarm.experiments.verdicts import summarize

    run_all(quick=True)  # loads the compiled loop from the cache (or compiles it)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        (out / "runs").mkdir()
        t = time.perf_counter()
        res = run_all()
        rows.append(("82 runs", time.perf_counter() - t))
        t = time.perf_counter()
        save_runs(res, out)
        write_metrics(res, out / "metrics.csv")
        rows.append(("records and metrics.csv", time.perf_counter() - t))
        t = time.perf_counter()
        facts = summarize(res)
        figures = {name: draw_one(res, out, name) for name in FIGURES}
        rows.append(("verdicts and figures (PNG + SVG)", time.perf_counter() - t))
        pair = [res["5.1-unsupervised"], res["5.1-supervised-text"]]
        t = time.perf_counter()
        gif = animate(pair, out / "arm.gif", frames=args.frames)
        blit = time.perf_counter() - t
        rows.append((f"animation, {args.frames} frames", blit))
        t = time.perf_counter()
        write_html(res, facts, figures, out / "report.html", animation=gif, wall_s=0.0)
        rows.append(("report.html", time.perf_counter() - t))
        t = time.perf_counter()
        full_drawings(pair, differences([r.config for r in pair]),
                      frame_times(pair, args.frames))
        full = time.perf_counter() - t
    for name, dt in rows:
        print(f"{name:34s} {dt:7.2f} s")
    print(f"{'total':34s} {sum(dt for _, dt in rows):7.2f} s")
    print(f"animation baseline (full drawing a frame): {full:.2f} s; "
          f"drawn on a stored background: {blit:.2f} s ({full / blit:.1f}x)")


if __name__ == "__main__":
    main()
