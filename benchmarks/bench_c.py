"""The machine's limit: paper-5.2's loop in plain C (gcc -O3) against adaptarm's.

Usage: ``python benchmarks/bench_c.py [--repeats N]``

Writes ``loop_c.c.txt`` (the same algorithm, specialized to 3 joints and 4 unknowns)
into a temporary folder, builds it with ``gcc -O3``, checks that it reproduces
adaptarm's run (same number of samples, same final estimates to 1e-6), then times
both on the same machine in the same run and prints the ratio. adaptarm is timed as
it runs by default (full record, divergence and M_hat checks, fault hooks) and in lean
mode with the M_hat check off, which is the closest to the C loop's work.
"""

import argparse
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent


def build_c(tmp: Path) -> Path:
    src = tmp / "loop.c"
    src.write_text((HERE / "loop_c.c.txt").read_text())
    exe = tmp / "loop"
    subprocess.run(["gcc", "-O3", "-o", str(exe), str(src), "-lm"], check=True)
    return exe


def time_adaptarm(cfg, repeats, lean):
    from adaptarm.inputs import prepare
    from adaptarm.simulate import compiled_loop

    best = np.inf
    for _ in range(repeats + 1):
        model, data, record, _ = prepare(cfg, lean=lean)
        t0 = time.perf_counter()
        samples = compiled_loop(model, data, record, cfg.simulation.duration)
        best = min(best, time.perf_counter() - t0)
    return best, int(samples), data.controller.p_hat.copy()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    if shutil.which("gcc") is None:
        raise SystemExit("gcc not found")
    import adaptarm

    cfg = adaptarm.load_scenario("paper-5.2")
    with tempfile.TemporaryDirectory() as tmp:
        exe = build_c(Path(tmp))
        out = subprocess.run([str(exe), str(args.repeats)], check=True, capture_output=True,
                             text=True).stdout.split()
    c_samples, c_time = int(out[0]), float(out[1])
    c_p = np.array([float(v) for v in out[2:]])
    full, n, p = time_adaptarm(cfg, args.repeats, lean=False)
    lean, n_lean, _ = time_adaptarm(cfg.with_changes({"simulation.check_mass_matrix": False}),
                                    args.repeats, lean=True)
    same = n == c_samples and np.allclose(p, c_p, rtol=1e-6)
    print(f"paper-5.2 (c_k supervised, Law 2), 1 s, {n} samples; best of {args.repeats}")
    print(f"C (gcc -O3)               : {c_time / c_samples * 1e6:6.2f} us/sample "
          f"({c_time * 1e3:.2f} ms a run)")
    print(f"adaptarm compiled, full   : {full / n * 1e6:6.2f} us/sample  "
          f"ratio to C {full / n / (c_time / c_samples):.2f}x")
    print(f"adaptarm compiled, lean, no M_hat check: {lean / n_lean * 1e6:6.2f} us/sample  "
          f"ratio to C {lean / n_lean / (c_time / c_samples):.2f}x")
    print(f"same run as C (samples, final estimates to 1e-6): {same}; "
          f"max |P_hat difference| {np.abs(p - c_p).max():.2e}")


if __name__ == "__main__":
    main()
