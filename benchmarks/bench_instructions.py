"""Instructions a sample, piece by piece: the loop and bench_sample's pieces under callgrind.

Usage: ``python benchmarks/bench_instructions.py [--calls N]`` (needs valgrind; about
5 minutes: Python's imports run under valgrind, uninstrumented).

Times on the project's hosts drift by up to 25 % within minutes; an instruction count
does not. This runs :mod:`bench_sample`'s pieces (each compiled alone on the loop's
structures) and one paper-5.2-unsupervised run of the compiled loop in a child
process under ``valgrind --tool=callgrind``, with instrumentation switched on only
for those calls (``callgrind_control -i on``), and prints for each its own
instructions a call and those of the library functions it calls (sincos, expm1, ...),
from the per-instruction counts within its machine code's address range. The
machine code's sizes come from a first, native run that builds everything into a
cache of its own (a loop loaded from Numba's cache has no object code to measure).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PIECES = ("fd", "reg", "reg_again", "split", "norm", "update", "reference", "recording",
          "checks", "mass", "metrics_and_reading")


def child(calls, work: Path, instrumented: bool):
    """Build (and time nothing); under valgrind, wait for the switch, then run."""
    import numpy as np

    sys.path.insert(0, str(HERE))
    import bench_sample as bs

    import adaptarm
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    cfg = adaptarm.load_scenario("paper-5.2-unsupervised").with_changes(
        {"simulation.integrator": "rk4", "simulation.substeps": 4})  # as its earlier counts
    model, data, record, _ = prepare(cfg)
    s = bs._scratch(model)
    s.w[:] = np.random.default_rng(0).normal(size=s.w.shape)
    s.p_next[:] = data.controller.p_hat
    args = {name: (model, data, record, s) if name == "recording" else (model, data, s)
            for name in PIECES}
    sizes_file = work / "sizes.json"
    sizes = json.loads(sizes_file.read_text()) if sizes_file.exists() else {}
    ranges = {}

    def locate(disp, name):
        ov = list(disp.overloads.values())[0]
        addr = ov.library.get_pointer_to_function(ov.fndesc.llvm_func_name)
        if name not in sizes:
            obj = work / "obj.o"
            obj.write_bytes(ov.library._get_compiled_object())
            out = subprocess.run(["nm", "-S", "--defined-only", str(obj)], check=True,
                                 capture_output=True, text=True).stdout
            sizes[name] = [int(line.split()[1], 16) for line in out.splitlines()
                           if line.split()[-1] == ov.fndesc.llvm_func_name][0]
        ranges[name] = (addr, sizes[name])

    for name in PIECES:
        getattr(bs, name)(*args[name], 10)
        locate(getattr(bs, name), name)
    m2, d2, r2, _ = prepare(cfg)
    compiled_loop(m2, d2, r2, 1.0)
    locate(compiled_loop, "loop")
    sizes_file.write_text(json.dumps(sizes))
    if not instrumented:
        return
    print("ready", os.getpid(), flush=True)
    while not (work / "go").exists():
        time.sleep(0.5)
    m2, d2, r2, _ = prepare(cfg)
    counts = {"loop": int(compiled_loop(m2, d2, r2, 1.0))}
    for name in PIECES:
        getattr(bs, name)(*args[name], calls)
        counts[name] = calls
    (work / "ranges.json").write_text(json.dumps({"ranges": ranges, "calls": counts}))


def parse(out_file: Path, info):
    """Own instructions and callees' (inclusive) a call, per range."""
    ranges, calls = info["ranges"], info["calls"]
    own = {k: 0 for k in ranges}
    callees = {k: {} for k in ranges}
    in_call, callee = False, None
    for line in out_file.read_text().splitlines():
        if line.startswith("cfn="):
            callee = line[4:].strip()
        elif line.startswith("calls="):
            in_call = True
        elif line.startswith("0x"):
            parts = line.split()
            addr, cost = int(parts[0], 16), int(parts[-1])
            for k, (lo, size) in ranges.items():
                if lo <= addr < lo + size:
                    if in_call:
                        name = re.sub(r"^.*:", "", callee or "?")
                        callees[k][name] = callees[k].get(name, 0) + cost
                    else:
                        own[k] += cost
                    break
            in_call = False
    for k in ranges:
        c = calls[k]
        total_calls = sum(callees[k].values())
        top = sorted(callees[k].items(), key=lambda kv: -kv[1])[:4]
        print(f"  {k:20s} own {own[k] / c:8.0f}  callees {total_calls / c:7.0f}  ("
              + ", ".join(f"{n[:24]} {v / c:.0f}" for n, v in top) + ")")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--child", choices=["build", "run"])
    ap.add_argument("--work")
    args = ap.parse_args()
    if args.child:
        child(args.calls, Path(args.work), args.child == "run")
        return
    for tool in ("valgrind", "callgrind_control"):
        if subprocess.run(["which", tool], capture_output=True).returncode:
            raise SystemExit(f"{tool} not found")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        env = dict(os.environ, NUMBA_CACHE_DIR=str(work / "cache"))
        me = [str(Path(__file__).resolve()), "--work", tmp, "--calls", str(args.calls)]
        subprocess.run([sys.executable, *me, "--child", "build"], check=True, env=env)
        out = work / "callgrind.out"
        proc = subprocess.Popen(
            ["valgrind", "--tool=callgrind", "--instr-atstart=no", "--dump-instr=yes",
             "--compress-pos=no", "--compress-strings=no", f"--callgrind-out-file={out}",
             os.path.realpath(sys.executable), *me, "--child", "run"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = proc.stdout.readline()
        while line and not line.startswith("ready"):
            line = proc.stdout.readline()
        if not line:
            raise SystemExit("the child under valgrind did not start")
        subprocess.run(["callgrind_control", "-i", "on", line.split()[1]], check=True,
                       capture_output=True)
        (work / "go").touch()
        proc.wait()
        info = json.loads((work / "ranges.json").read_text())
        print(f"paper-5.2-unsupervised: instructions a call (the loop: a sample; the "
              f"pieces: a call, {args.calls} calls each)")
        parse(out, info)


if __name__ == "__main__":
    main()
