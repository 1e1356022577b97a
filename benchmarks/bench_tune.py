"""Wall time of a tune, and where it goes (issue 19's target).

``python benchmarks/bench_tune.py`` tunes section 5.2's supervisor
(``examples/tune_paper52_supervisor.toml``: 200 trials x 32 training draws = 6,400
runs of 1 s, plus the held-out scoring of the best 5 trials on 64 draws) into a fresh
folder and prints the wall time and its shares: inside ``simulate_batch`` (the compiled
batch, with its per-run set-up), in the sampler's ``ask`` (TPE), and the rest (study
storage, scoring, outputs, figures). Target: <= 2 min on 2 cores, >= 80 % in the batch.

``--trials N --train D`` shrink it (a smoke test: ``--trials 4 --train 2``); the
numbers in docs/benchmarks.md come from the full size on a quiet machine.
"""

import argparse
import os
import tempfile
import time
import tomllib
from pathlib import Path

import adaptarm
from adaptarm.tune import tune_spec
from adaptarm.tune.load import parse_tune

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--train", type=int, default=32)
    ap.add_argument("--holdout", type=int, default=64)
    args = ap.parse_args()
    path = ROOT / "examples" / "tune_paper52_supervisor.toml"
    data = tomllib.loads(path.read_text())
    data["trials"] = args.trials
    data["scenarios"]["train"] = args.train
    data["scenarios"]["holdout"] = args.holdout
    spec, base = parse_tune(data, path.parent)
    adaptarm.simulate_batch([base] * 2, lean=True)  # compile / load the cache first
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = tune_spec(spec, path.read_text(), base, Path(tmp) / "tune")
        wall = time.perf_counter() - t0
    tm = res["timing"]
    runs = args.trials * args.train + min(5, args.trials) * args.holdout
    print(f"{args.trials} trials x {args.train} draws (+ held-out {args.holdout} draws for "
          f"the best {min(5, args.trials)}): {runs} runs on {os.cpu_count()} cores")
    print(f"wall {wall:.1f} s ({runs / wall:.0f} runs/s)")
    sb, sa = tm["search_batch_s"], tm["ask_s"]
    print(f"search loop {tm['search_s']:.1f} s:")
    print(f"  in simulate_batch  {sb:7.1f} s  {sb / tm['search_s']:6.1%}")
    print(f"  in the sampler     {sa:7.1f} s  {sa / tm['search_s']:6.1%}")
    other = tm["search_s"] - sb - sa
    print(f"  the rest           {other:7.1f} s  {other / tm['search_s']:6.1%}  (study "
          "storage, scoring, set-up)")
    after = wall - tm["search_s"]
    print(f"after the search {after:.1f} s (held-out runs {tm['batch_s'] - sb:.1f} s; "
          "tables, figures)")
    print(f"whole tune: {tm['batch_s'] / wall:.1%} of the wall time in simulate_batch")
    print(f"best training mean ISE {res['best'].values[0]:.4g} rad^2 s")


if __name__ == "__main__":
    main()
