"""Where the gap to C comes from: one forward-dynamics call, C specialized vs generic vs Numba.

Usage: ``python benchmarks/bench_fd.py``. Forward dynamics is 17 of the loop's calls a
sample (4 RK4 stages x 4 substeps + the plant acceleration). This times one call:

- C, gcc -O3, the ``fd`` of ``loop_c.c.txt`` as the loop benchmark builds it (n = 3 and
  the link lengths compile-time constants);
- the same C text with n and the lengths read at run time (what adaptarm's kernels
  are: one code for every planar arm);
- adaptarm's compiled ``forward_dynamics`` (Numba), as the loop calls it: the link
  lengths a tuple (the joint count known when compiling) and the arrays borrowed
  (:func:`adaptarm.borrow.unowned`); and with the lengths an array (one code for every
  joint count), for comparison.

Each is called 10^6 times at a state that changes every call (no hoisting), best of 10.
"""

import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from adaptarm.borrow import unowned
from adaptarm.plants import forward_dynamics
from adaptarm.plants.planar import PlanarPlant

HERE = Path(__file__).parent
MAIN = r"""
int main(int argc, char **argv) {
  if (argc > 1) NN = atoi(argv[1]);
  double pi[S]; for (int j = 0; j < S; j++) pi[j] = 0.1 + 0.01 * j;
  double q[N] = {0.1, 0.2, 0.3}, qd[N] = {0.1, -0.2, 0.3}, tau[N] = {1, 2, 3}, out[N];
  struct timespec a, b; double best = 1e30, acc = 0;
  for (int r = 0; r < 10; r++) { clock_gettime(CLOCK_MONOTONIC, &a);
    for (int i = 0; i < 1000000; i++) {
      q[0] += 1e-9; qd[1] += 1e-9; fd(pi, q, qd, tau, out); acc += out[0]; }
    clock_gettime(CLOCK_MONOTONIC, &b);
    double dt = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec); if (dt < best) best = dt; }
  printf("%.3f %.17g\n", best * 1e3, acc); return 0; }
"""


def c_sources() -> tuple[str, str]:
    """The loop's ``coul``, ``frames`` and ``fd``: as written, and with run-time n, L."""
    text = (HERE / "loop_c.c.txt").read_text()
    head = text[:text.index("static void regressor")]
    fd = text[text.index("static void fd"):text.index("static double maxeig")]
    special = head.replace("#define R 4\n", "#define R 4\nint NN = 3;\n") + fd + MAIN
    frames = head[head.index("static void frames"):]
    generic_frames = frames.replace("k < N;", "k < NN;")
    generic_fd = re.sub(r"\b([ijk]) < N\b", r"\1 < NN", fd)
    generic_fd = generic_fd.replace("= N - 1", "= NN - 1").replace("4*N+k", "4*NN+k")
    generic_fd = generic_fd.replace("5*N+k", "5*NN+k")
    generic_head = head.replace("static const double L[N] = {0.5, 0.5, 0.3};",
                                "double L[8] = {0.5, 0.5, 0.3};")
    generic_head = generic_head.replace("#define R 4\n", "#define R 4\nint NN = 3;\n")
    generic_head = generic_head.replace(frames, generic_frames)
    return special, generic_head + generic_fd + MAIN


def time_c(source: str, tmp: Path, name: str) -> float:
    src = tmp / f"{name}.c"
    src.write_text(source)
    exe = tmp / name
    subprocess.run(["gcc", "-O3", "-o", str(exe), str(src), "-lm"], check=True)
    return float(subprocess.run([str(exe), "3"], check=True, capture_output=True,
                                text=True).stdout.split()[0])


@njit(error_model="numpy")
def _numba_calls(plant, pi, q, qd, tau, ws, out, reps):
    q, qd, tau, ws, out = unowned((q, qd, tau, ws, out))
    acc = 0.0
    for _ in range(reps):
        q[0] += 1e-9
        qd[1] += 1e-9
        forward_dynamics(plant, pi, q, qd, tau, ws, out)
        acc += out[0]
    return acc


def time_numba(lengths) -> float:
    pi = 0.1 + 0.01 * np.arange(18)
    plant = PlanarPlant(lengths, 9.81, 1, 0.01)
    q, qd = np.array([0.1, 0.2, 0.3]), np.array([0.1, -0.2, 0.3])
    tau, out, ws = np.array([1.0, 2.0, 3.0]), np.zeros(3), np.zeros((13, 3))
    _numba_calls(plant, pi, q, qd, tau, ws, out, 10)
    best = np.inf
    for _ in range(10):
        t0 = time.perf_counter()
        _numba_calls(plant, pi, q, qd, tau, ws, out, 1_000_000)
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


def main():
    special, generic = c_sources()
    with tempfile.TemporaryDirectory() as tmp:
        c_special = time_c(special, Path(tmp), "fd_special")
        c_generic = time_c(generic, Path(tmp), "fd_generic")
    nb = time_numba((0.5, 0.5, 0.3))
    nb_array = time_numba(np.array([0.5, 0.5, 0.3]))
    print("one forward-dynamics call, paper arm (ns), best of 10 x 10^6 calls:")
    print(f"C, n and lengths compile-time constants : {c_special:7.1f}")
    print(f"C, n and lengths at run time            : {c_generic:7.1f}  "
          f"({c_generic / c_special:.2f}x the specialized C)")
    print(f"adaptarm (Numba), lengths a tuple (loop): {nb:7.1f}  "
          f"({nb / c_special:.2f}x specialized C, {nb / c_generic:.2f}x generic C)")
    print(f"adaptarm (Numba), lengths an array      : {nb_array:7.1f}  "
          f"({nb_array / c_special:.2f}x specialized C, {nb_array / c_generic:.2f}x generic C)")


if __name__ == "__main__":
    main()
