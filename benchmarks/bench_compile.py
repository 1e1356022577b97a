"""The compiled loop's build from an empty cache: CPU time, and where it goes.

Usage: ``python benchmarks/bench_compile.py [BASE_CHECKOUT] [--scenario NAME ...]``
(make BASE with ``git worktree add --detach ../base <commit>``).

For each scenario (default: paper-5.2, then ur5-payload) and each tree (this one, and
BASE when given, alternately), a fresh process with an empty ``NUMBA_CACHE_DIR``
compiles the loop for that scenario (``compiled_loop`` on its prepared structures, no
sample run) and then the step API's kernel on the same cache. It prints the CPU
seconds of each build and Numba's own split of the loop's build: the time under its
LLVM lock (LLVM's optimization and code generation) against the rest (Numba's
front end: bytecode analysis, type inference, lowering). CPU time, not wall time, so
that another job on the machine moves the figures less; still best run alone.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def child(name: str) -> None:
    import numpy as np

    import adaptarm
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    cfg = adaptarm.load_scenario(name).with_changes({"simulation.duration": 0.01})
    model, data, record, _ = prepare(cfg, lean=True)
    c0 = time.process_time()
    compiled_loop(model, data, record, 0.0)
    loop_s = time.process_time() - c0
    timers = next(iter(compiled_loop.overloads.values())).metadata["timers"]
    n = model.trajectory.start.shape[0]
    ctl = adaptarm.Controller(cfg)
    c0 = time.process_time()
    ctl.step(t=0.0, q=np.zeros(n), qd=np.zeros(n))
    step_s = time.process_time() - c0
    print(json.dumps({"loop_cpu_s": loop_s, "llvm_s": timers["llvm_lock"],
                      "numba_s": timers["compiler_lock"], "step_cpu_s": step_s}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base", nargs="?", help="another checkout's root, built alternately")
    ap.add_argument("--scenario", action="append", help="scenario(s) to build")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child)
    trees = {"this": ROOT}
    if args.base:
        if not (Path(args.base) / "src" / "adaptarm").is_dir():
            raise SystemExit(f"BASE: {args.base!r} is not a checkout of adaptarm")
        trees["base"] = Path(args.base).resolve()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    for name in args.scenario or ["paper-5.2", "ur5-payload"]:
        for kind, tree in trees.items():
            with tempfile.TemporaryDirectory() as cache:
                env = dict(os.environ, PYTHONPATH=str(tree / "src"), NUMBA_CACHE_DIR=cache,
                           ADAPTARM_BACKGROUND_COMPILE="0")
                out = subprocess.run([sys.executable, __file__, "--child", name], env=env,
                                     capture_output=True, text=True, cwd=tree, check=True)
            d = json.loads(out.stdout.strip().splitlines()[-1])
            front = d["numba_s"] - d["llvm_s"]
            print(f"{name:14s} {kind:4s} loop {d['loop_cpu_s']:6.1f} s CPU (LLVM "
                  f"{d['llvm_s']:5.1f} s, Numba's front end {front:5.1f} s); then the step "
                  f"API {d['step_cpu_s']:5.1f} s", flush=True)
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
