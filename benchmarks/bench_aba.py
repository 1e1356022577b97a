"""URDF chains' forward dynamics: the articulated-body algorithm vs CRBA + Cholesky (issue 16).

Usage: ``python benchmarks/bench_aba.py [--calls N] [--rounds R] [--seed S]``

One call, compiled (Numba, an entry point built as the loop's are, the arrays borrowed
as the loop borrows them: :func:`adaptarm.borrow.unowned`), of

- ``forward_dynamics`` (:mod:`adaptarm.robots.tree_dynamics`: mass matrix by Jacobian
  columns, RNEA at zero acceleration, Cholesky; the plant's before issue 16's item);
- ``articulated_forward_dynamics`` (:mod:`adaptarm.robots.tree_aba`: Featherstone's ABA);
- Pinocchio's ``aba`` called from Python (its C++ plus the Python call), and that less
  the call overhead (``aba`` of a one-joint model timed the same way): the reference,

for the UR5 (6 joints), the Panda (7) and random chains of 3 to 7 joints (mixed
revolute, prismatic and continuous joints about random axes). ``--calls`` calls at a
state that changes every call, the three alternated within each of ``--rounds``
rounds, best of rounds. The kernels are compiled in this process into a fresh Numba
cache (both the same way), not loaded. Whether the loop gains is ``bench_urdf.py --part
loop``'s to say (the plant's forward dynamics built each way).
"""

import argparse
import os
import tempfile
import time

import numpy as np


def random_chain(rng, n):
    """A Pinocchio serial chain of n joints with random axes, placements and inertias."""
    import pinocchio as pin

    model, parent = pin.Model(), 0
    for i in range(n):
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        joint = [pin.JointModelRevoluteUnaligned(axis), pin.JointModelPrismaticUnaligned(axis),
                 pin.JointModelRY(), pin.JointModelRUBZ()][rng.integers(4)]
        placement = pin.SE3(pin.exp3(rng.standard_normal(3)), rng.uniform(-0.5, 0.5, 3))
        parent = model.addJoint(parent, joint, placement, f"joint{i}")
        a = rng.standard_normal((3, 3))
        model.appendBodyToJoint(parent, pin.Inertia(rng.uniform(0.5, 5.0),
                                                    rng.uniform(-0.2, 0.2, 3),
                                                    0.05 * (a @ a.T) + 0.01 * np.eye(3)),
                                pin.SE3.Identity())
    return model


def _timers():
    from adaptarm.borrow import unowned
    from adaptarm.jit import kernel
    from adaptarm.robots.tree_aba import aba_workspace, articulated_forward_dynamics
    from adaptarm.robots.tree_dynamics import forward_dynamics, tree_workspace

    def make(fd, workspace):
        @kernel
        def calls(tree, pi, q, qd, tau, out, reps):
            ws = workspace(q.shape[0])
            tree, pi, q, qd, tau, ws, out = unowned((tree, pi, q, qd, tau, ws, out))
            n = q.shape[0]
            acc = 0.0
            for _ in range(reps):
                q[0] += 1e-9
                qd[n - 1] += 1e-9
                fd(tree, pi, q, qd, tau, ws, out)
                acc += out[0]
            return acc

        return calls

    return {"crba+cholesky": make(forward_dynamics, tree_workspace),
            "aba": make(articulated_forward_dynamics, aba_workspace)}


def _pin_seconds(model, data, q, qd, tau, calls):
    import pinocchio as pin

    from adaptarm.robots.tree import pin_configuration

    qs = [pin_configuration(model, q + 1e-9 * k) for k in range(16)]
    t0 = time.perf_counter()
    for k in range(calls):
        pin.aba(model, data, qs[k & 15], qd, tau)
    return (time.perf_counter() - t0) / calls


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=200_000)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--seed", type=int, default=16)
    args = ap.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="bench_aba_")
    import pinocchio as pin

    from adaptarm.plants.tree import tree_plant
    from adaptarm.robots.urdf import shipped_arm

    rng = np.random.default_rng(args.seed)
    models = [("ur5", shipped_arm("ur5").pin_model()), ("panda", shipped_arm("panda").pin_model())]
    models += [(f"random-{n}", random_chain(rng, n)) for n in range(3, 8)]
    timers = _timers()
    one = pin.Model()
    j = one.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    one.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Identity())
    one_data, z = one.createData(), np.zeros(1)
    setups = []
    for name, model in models:
        n = model.nv
        pi = np.zeros(10 * n)
        for b in range(n):
            pi[10 * b:10 * b + 10] = model.inertias[b + 1].toDynamicParameters()
        q, qd, tau = (rng.uniform(-1, 1, n) for _ in range(3))
        setups.append((name, model, model.createData(), tree_plant(model, mode=1, eps=0.01),
                       pi, q, qd, tau))
    t0 = time.perf_counter()
    for _name, _, _, tree, pi, q, qd, tau in setups:
        for fn in timers.values():
            fn(tree, pi, q.copy(), qd.copy(), tau, np.zeros(q.shape[0]), 10)
    print(f"compiled both kernels in {time.perf_counter() - t0:.1f} s; load average "
          f"{os.getloadavg()}", flush=True)
    best = {s[0]: dict.fromkeys((*timers, "pin.aba", "overhead"), np.inf) for s in setups}
    for _ in range(args.rounds):
        for name, model, data, tree, pi, q, qd, tau in setups:
            row = best[name]
            for kind, fn in timers.items():
                q1, qd1, out = q.copy(), qd.copy(), np.zeros(q.shape[0])
                t0 = time.perf_counter()
                fn(tree, pi, q1, qd1, tau, out, args.calls)
                row[kind] = min(row[kind], (time.perf_counter() - t0) / args.calls)
            pin_calls = args.calls // 10
            row["pin.aba"] = min(row["pin.aba"], _pin_seconds(model, data, q, qd, tau, pin_calls))
            row["overhead"] = min(row["overhead"], _pin_seconds(one, one_data, z, z, z, pin_calls))
    print(f"ns a call, best of {args.rounds} rounds x {args.calls} calls (Pinocchio "
          f"{args.calls // 10}); load average after {os.getloadavg()}")
    print(f"{'chain':10} {'n':>2} {'CRBA+Chol':>10} {'ABA':>8} {'ABA/CRBA':>9} "
          f"{'pin.aba(Py)':>12} {'pin C++ ~':>10} {'ABA/pin C++':>12}")
    for name, model, *_ in setups:
        row = {k: v * 1e9 for k, v in best[name].items()}
        cpp = row["pin.aba"] - row["overhead"]
        print(f"{name:10} {model.nv:2d} {row['crba+cholesky']:10.1f} {row['aba']:8.1f} "
              f"{row['aba'] / row['crba+cholesky']:9.2f} {row['pin.aba']:12.1f} {cpp:10.1f} "
              f"{row['aba'] / cpp:12.2f}")


if __name__ == "__main__":
    main()
