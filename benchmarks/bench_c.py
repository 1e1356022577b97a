"""The machine's limit: paper-5.2's loops in plain C (gcc -O3) against adaptarm's.

Usage: ``python benchmarks/bench_c.py [--repeats N] [--rounds N]``

Builds, in a temporary folder, with ``gcc -O3``:

- ``loop_c.c.txt``: a transliteration of adaptarm's own algorithm (generic planar
  regressor and mass matrix, Cholesky, Jacobi spectral norm), supervised paper-5.2;
- ``loop_closed_c.c.txt``: a closed-form loop written from the paper's equations
  (M, V, G, F by (17), the 3x3 solve through M's structure, a 3x3 eigenvalue in closed
  form), built twice: as is, paper-5.2-unsupervised; with ``-DSUPERVISED``, paper-5.2.

Each C loop is checked against adaptarm's run of its scenario (same number of
samples, same final estimates to 1e-6); then everything is timed in the same run on
the same machine (best of ``--repeats`` a round; ``--rounds`` rounds alternate which of
C and adaptarm goes first, and the best of each over the rounds is compared, since
this host's speed drifts from minute to minute) and the ratios printed. adaptarm is timed as
it runs by default (full record, divergence and M_hat checks) and lean with the M_hat
check off, which is the closest to the C loops' work.
"""

import argparse
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent

#: name -> (source, extra gcc flags, adaptarm scenario it reproduces)
LOOPS = {
    "C transliteration, paper-5.2": ("loop_c.c.txt", [], "paper-5.2"),
    "C closed form, paper-5.2-unsupervised": ("loop_closed_c.c.txt", [],
                                              "paper-5.2-unsupervised"),
    "C closed form, paper-5.2": ("loop_closed_c.c.txt", ["-DSUPERVISED"], "paper-5.2"),
}


#: The plant the C loops integrate: fixed-step RK4, 4 steps a period (adaptarm's default
#: plant is error-controlled since 2026-12-24; this keeps the comparison like with like).
RK4 = {"simulation.integrator": "rk4", "simulation.substeps": 4}

def build_c(tmp: Path, source: str, flags, name: str) -> Path:
    src = tmp / f"{name}.c"
    src.write_text((HERE / source).read_text())
    exe = tmp / name
    subprocess.run(["gcc", "-O3", *flags, "-o", str(exe), str(src), "-lm"], check=True)
    return exe


def run_c(exe: Path, repeats: int):
    out = subprocess.run([str(exe), str(repeats)], check=True, capture_output=True,
                         text=True).stdout.split()
    return int(out[0]), float(out[1]), np.array([float(v) for v in out[2:]])


def time_adaptarm(cfg, repeats, lean):
    from adaptarm.inputs import prepare
    from adaptarm.loop import compiled_loop

    best = np.inf
    for _ in range(repeats + 1):
        model, data, record, _ = prepare(cfg, lean=lean)
        t0 = time.perf_counter()
        samples = compiled_loop(model, data, record, cfg.simulation.duration)
        best = min(best, time.perf_counter() - t0)
    return best / samples, int(samples), data.controller.p_hat.copy()


def _round(exes, repeats, adaptarm, c_first):
    """One round: every C loop and adaptarm's scenarios, in the order ``c_first`` says."""
    c_res, ours = {}, {}

    def c_part():
        for name, exe in exes.items():
            c_res[name] = run_c(exe, repeats)

    def ours_part():
        for scenario in sorted({sc for _, _, sc in LOOPS.values()}):
            cfg = adaptarm.load_scenario(scenario).with_changes(RK4)  # the C loops' plant
            full, n, p = time_adaptarm(cfg, repeats, lean=False)
            lean, _, _ = time_adaptarm(cfg.with_changes(
                {"simulation.check_mass_matrix": False}), repeats, lean=True)
            ours[scenario] = (full, lean, n, p)

    for part in ((c_part, ours_part) if c_first else (ours_part, c_part)):
        part()
    return c_res, ours


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3,
                    help="rounds of (C, adaptarm), alternating which goes first; the best "
                         "of each over the rounds is compared")
    args = ap.parse_args()
    if shutil.which("gcc") is None:
        raise SystemExit("gcc not found")
    import adaptarm

    best_c, best_ours = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        exes = {name: build_c(Path(tmp), source, flags, f"loop{i}")
                for i, (name, (source, flags, _)) in enumerate(LOOPS.items())}
        for k in range(args.rounds):
            c_res, ours = _round(exes, args.repeats, adaptarm, c_first=k % 2 == 0)
            print(f"round {k + 1}: " + ", ".join(
                f"{name.removeprefix('C ')} {t / n * 1e6:.2f}" for name, (n, t, _) in
                c_res.items()) + "; adaptarm full " + ", ".join(
                f"{sc} {v[0] * 1e6:.2f}" for sc, v in ours.items()))
            for name, res in c_res.items():
                if name not in best_c or res[1] < best_c[name][1]:
                    best_c[name] = res
            for sc, res in ours.items():
                old = best_ours.get(sc)
                best_ours[sc] = res if old is None else \
                    (min(old[0], res[0]), min(old[1], res[1]), res[2], res[3])
    print(f"1 s runs, best of {args.repeats} a round, best of {args.rounds} rounds; "
          "us per sample")
    for scenario, (full, lean, n, _) in best_ours.items():
        print(f"adaptarm {scenario} ({n} samples): full {full * 1e6:.2f}, "
              f"lean without the M_hat check {lean * 1e6:.2f}")
    for name, (c_n, c_time, c_p) in best_c.items():
        full, lean, n, p = best_ours[LOOPS[name][2]]
        per = c_time / c_n
        same = n == c_n and np.allclose(p, c_p, rtol=1e-6, atol=0.0)
        print(f"{name:40s}: {per * 1e6:5.2f}  adaptarm/C: full {full / per:.2f}x, "
              f"lean {lean / per:.2f}x; same run (samples, P_hat to 1e-6): {same}, "
              f"max |P_hat difference| {np.abs(p - c_p).max():.1e}")


if __name__ == "__main__":
    main()
