"""Generic vs generated closed-form planar kernels, one call each, compiled (Numba).

Usage: ``python benchmarks/bench_kernels.py [--calls N]``

For n = 1 .. 6 joints (random arm, lengths a tuple as the loop has them) times
forward dynamics (closed form: straight-line scalar code, M in closed form, bias by
Newton-Euler unrolled, ``trig.cos_sin``), the regressor, the mass matrix and the bias
torques (closed form: Christoffel, without friction; generic: Newton-Euler with
friction) of :mod:`adaptarm.robots.planar`
(generic) and :mod:`adaptarm.robots.planar_closed` (generated), ``--calls`` calls at a
state that changes every call, best of 5; prints ns a call and the ratio.
"""

import argparse
import time

import numpy as np
from numba import njit

from adaptarm.robots import planar
from adaptarm.robots.planar_closed import MODULES


def _bench(body):
    @njit(error_model="numpy")
    def run(lengths, pi, q, qd, tau, calls):
        n = q.shape[0]
        ws = planar.workspace(n)
        y = np.zeros((n, 6 * n))
        m = np.zeros((n, n))
        out = np.zeros(n)
        acc = 0.0
        for _ in range(calls):
            for i in range(n):  # every angle and rate moves: the regressor's memo misses
                q[i] += 1e-9
                qd[i] += 1e-9
            acc += body(lengths, pi, q, qd, tau, ws, y, m, out)
        return acc

    return run


def _kernels():
    out = {}

    @njit(inline="always")
    def fd_g(lengths, pi, q, qd, tau, ws, y, m, out):
        planar.forward_dynamics_ws(lengths, 9.81, 1, 0.01, pi, q, qd, tau, ws, out)
        return out[0]

    @njit(inline="always")
    def y_g(lengths, pi, q, qd, tau, ws, y, m, out):
        planar.regressor_ws(lengths, 9.81, 1, 0.01, q, qd, qd, tau, ws, y)
        return y[0, 0]

    @njit(inline="always")
    def m_g(lengths, pi, q, qd, tau, ws, y, m, out):
        planar.frames(lengths, q, ws)
        planar.first_moments(lengths, pi, ws)
        planar.mass_matrix_ws(lengths, pi, ws, m)
        return m[0, 0]

    @njit(inline="always")
    def b_g(lengths, pi, q, qd, tau, ws, y, m, out):
        planar.frames(lengths, q, ws)
        planar.first_moments(lengths, pi, ws)
        planar.inverse_dynamics_ws(lengths, 9.81, 1, 0.01, pi, qd, None, ws, out)
        return out[0]

    out["generic"] = {"forward dynamics": _bench(fd_g), "regressor": _bench(y_g),
                      "mass matrix": _bench(m_g), "bias torques": _bench(b_g)}
    for n, mod in MODULES.items():
        fd_c = mod.forward_dynamics_ws
        y_c = mod.regressor_ws
        m_c = mod.mass_matrix_ws
        b_c = mod.bias

        @njit(inline="always")
        def fd_k(lengths, pi, q, qd, tau, ws, y, m, out, fd_c=fd_c):
            fd_c(lengths, 9.81, 1, 0.01, pi, q, qd, tau, ws, out)
            return out[0]

        @njit(inline="always")
        def y_k(lengths, pi, q, qd, tau, ws, y, m, out, y_c=y_c):
            y_c(lengths, 9.81, 1, 0.01, q, qd, qd, tau, ws, y)
            return y[0, 0]

        @njit(inline="always")
        def m_k(lengths, pi, q, qd, tau, ws, y, m, out, m_c=m_c):
            m_c(lengths, pi, q, ws, m)
            return m[0, 0]

        @njit(inline="always")
        def b_k(lengths, pi, q, qd, tau, ws, y, m, out, b_c=b_c):
            b_c(lengths, 9.81, pi, q, qd, out)
            return out[0]

        out[n] = {"forward dynamics": _bench(fd_k), "regressor": _bench(y_k),
                  "mass matrix": _bench(m_k), "bias torques": _bench(b_k)}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=200_000)
    ap.add_argument("--sizes", type=int, nargs="*", default=sorted(MODULES))
    args = ap.parse_args()
    kernels = _kernels()
    rng = np.random.default_rng(0)
    print(f"ns a call, best of 5 x {args.calls} calls; generic / closed form")
    for n in args.sizes:
        lengths = tuple(float(v) for v in rng.uniform(0.3, 1.0, n))
        pi = np.zeros(6 * n)
        for k in range(n):
            pi[4 * k:4 * k + 4] = (1.0, 0.4 * lengths[k], 0.01, 0.3 * lengths[k] ** 2)
        pi[4 * n:] = 0.5
        q, qd, tau = (rng.uniform(-1, 1, n) for _ in range(3))
        row = []
        for op in ("forward dynamics", "regressor", "mass matrix", "bias torques"):
            ns = []
            for which in ("generic", n):
                fn = kernels[which][op]
                fn(lengths, pi, q.copy(), qd.copy(), tau, 10)
                best = np.inf
                for _ in range(5):
                    t0 = time.perf_counter()
                    fn(lengths, pi, q.copy(), qd.copy(), tau, args.calls)
                    best = min(best, time.perf_counter() - t0)
                ns.append(best / args.calls * 1e9)
            row.append(f"{op} {ns[0]:6.1f} / {ns[1]:6.1f} ({ns[0] / ns[1]:.2f}x)")
        print(f"n = {n}: " + "; ".join(row))


if __name__ == "__main__":
    main()
