"""What a warm ``adaptarm run --scenario paper-5.2`` costs, and where it goes.

Usage: ``python benchmarks/bench_cli_run.py [--rounds R] [--scenario NAME]``

The command itself is timed as a user runs it: a fresh process, wall clock, the median
of ``--rounds`` (after one run that fills the disk caches). The baseline, in the same
run: its parts timed one after the other in a fresh process of their own, the same
way the command does them:

- the interpreter's start (``python -c pass``, timed apart, the median of the rounds);
- the imports of the command line (``adaptarm.cli``), their objects then frozen out of
  the garbage collector's reach, as the command does;
- the scenario loaded and validated;
- the run (``adaptarm.simulate``; of it, loading the compiled loop from Numba's cache);
- its record written (``run.nc``, ``metrics.json``);
- its five figures drawn and written.

"left" is the command's wall time less the sum of its parts: what the command costs
beyond its imports and its run (the table, the progress bar, the checks of ``--out``,
and whatever else). A process still running once the command has returned is looked for
too (a background build of the compiled loop: none should start on a warm cache).
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

_PARTS = r"""
import json, sys, time
from pathlib import Path
t0 = time.perf_counter()
import adaptarm.cli  # noqa: F401
import gc
gc.freeze()  # as the command does (adaptarm.cli.main)
t1 = time.perf_counter()
import adaptarm
cfg = adaptarm.load_scenario(sys.argv[1])
t2 = time.perf_counter()
res = adaptarm.simulate(cfg)
t3 = time.perf_counter()
out = Path(sys.argv[2])
res.save(out, plots=False)
t4 = time.perf_counter()
from adaptarm.fileio import save_figures
save_figures(res.plot(), out, dpi=110)
t5 = time.perf_counter()
print(json.dumps({"imports": t1 - t0, "config": t2 - t1, "run": t3 - t2,
                  "loading": res.compile_time, "record": t4 - t3, "figures": t5 - t4}))
"""


def _wall(cmd) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def _left_behind(before: set) -> list:
    out = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True).stdout
    return [line for line in out.splitlines()[1:]
            if "adaptarm" in line and "bench_cli_run" not in line
            and int(line.split()[0]) not in before]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--scenario", default="paper-5.2")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cli = [sys.executable, "-m", "adaptarm", "run", "--scenario", args.scenario,
               "--out", str(Path(tmp) / "cli")]
        _wall(cli)  # the disk caches filled
        before = {int(p.split()[0]) for p in subprocess.run(
            ["ps", "-eo", "pid"], capture_output=True, text=True).stdout.split()[1:]}
        walls, starts, parts = [], [], []
        for _ in range(args.rounds):
            walls.append(_wall(cli))
            starts.append(_wall([sys.executable, "-c", "pass"]))
            r = subprocess.run([sys.executable, "-c", _PARTS, args.scenario,
                                str(Path(tmp) / "parts")], check=True, capture_output=True,
                               text=True)
            parts.append(json.loads(r.stdout.strip().splitlines()[-1]))
        left = _left_behind(before)

    def med(values):
        return sorted(values)[len(values) // 2]

    wall, start = med(walls), med(starts)
    part = {k: med([p[k] for p in parts]) for k in parts[0]}
    total = start + sum(v for k, v in part.items() if k != "loading")
    print(f"adaptarm run --scenario {args.scenario}, warm, median of {args.rounds} "
          f"(wall clock, a fresh process each)")
    print(f"  the command                  {wall:6.2f} s")
    print(f"  the interpreter's start      {start:6.2f} s")
    print(f"  imports of adaptarm.cli      {part['imports']:6.2f} s")
    print(f"  the scenario validated       {part['config']:6.2f} s")
    print(f"  the run                      {part['run']:6.2f} s  (of it, loading the "
          f"compiled loop {part['loading']:.2f} s)")
    print(f"  run.nc and metrics.json      {part['record']:6.2f} s")
    print(f"  five figures                 {part['figures']:6.2f} s")
    print(f"  the parts' sum               {total:6.2f} s")
    print(f"  left (the command - the sum) {wall - total:6.2f} s  "
          f"({(wall - total) / wall:.0%} of the command)")
    print(f"  processes left running after it: {len(left)}"
          + "".join(f"\n    {line}" for line in left))


if __name__ == "__main__":
    main()
