"""Where one sample of paper-5.2-unsupervised goes: the loop's pieces timed alone.

Usage: ``python benchmarks/bench_sample.py [--calls N]``

Each piece of :func:`adaptarm.loop.run_loop` is compiled alone, on the loop's own
structures (``prepare`` of the scenario, borrowed as the loop borrows them), and
called ``--calls`` times at a state that changes every call, best of 5: ns a call and
its count a sample (17 forward dynamics: 4 RK4 stages x 4 substeps and the plant's
acceleration; 2 regressors: the update's, and the control law's at the same reading,
which reuses the first's angles and friction shapes). The whole loop is
timed the same way (1 s run, lean and full) for the sum to be compared with.
"""

import argparse
import time

import numpy as np
from numba import njit

import adaptarm
from adaptarm.borrow import keep_alive, unowned
from adaptarm.control.computed_torque import computed_torque, parameter_regressor
from adaptarm.control.estimator import apply_into, gain_norm_into
from adaptarm.control.faults import measure
from adaptarm.control.safety import status_after_sample
from adaptarm.control.sample import reference_and_errors
from adaptarm.inputs import prepare
from adaptarm.loop import compiled_loop, store
from adaptarm.metrics import accumulate_metrics
from adaptarm.plants import forward_dynamics, mass_matrix, regressor
from adaptarm.scratch import make_scratch

JIT = {"error_model": "numpy", "cache": True}  # cached: bench_instructions runs them under valgrind


def _scratch(model):
    n = model.trajectory.start.shape[0]
    return make_scratch(model.plant, n, model.controller.a_unknown.shape[0],
                        model.controller.a_unknown.shape[1])


@njit(**JIT)
def fd(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    x = data.plant.x
    n = s.tau.shape[0]
    acc = 0.0
    for _ in range(calls):
        x[0] += 1e-9
        forward_dynamics(model.plant, data.plant.pi, x[:n], x[n:], s.tau, s.ws, s.e1)
        acc += s.e1[0]
    return acc


@njit(**JIT)
def reg(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    acc = 0.0
    for _ in range(calls):
        s.q[0] += 1e-9
        for i in range(s.qd.shape[0]):  # every rate moves: the memo's Coulomb shapes miss
            s.qd[i] += 1e-9
        regressor(model.plant, s.q, s.qd, s.qd, s.a_cmd, s.ws, s.y)
        acc += s.y[0, 0]
    return acc


@njit(**JIT)
def reg_again(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    acc = 0.0
    for _ in range(calls):
        s.a_cmd[0] += 1e-9  # the same reading, another acceleration: the memo hits
        regressor(model.plant, s.q, s.qd, s.qd, s.a_cmd, s.ws, s.y)
        acc += s.y[0, 0]
    return acc


@njit(**JIT)
def mass(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    acc = 0.0
    for _ in range(calls):
        s.q[0] += 1e-9
        mass_matrix(model.plant, data.plant.pi, s.q, s.ws, s.m)
        acc += s.m[0, 0]
    return acc


@njit(**JIT)
def split(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    ctrl, ctl = model.controller, data.controller
    acc = 0.0
    for _ in range(calls):
        s.y[0, 0] += 1e-9
        parameter_regressor(s.y, ctrl, s.w, s.known)
        computed_torque(s.y, ctrl, ctl.p_hat, s.pm, s.tau)
        acc += s.tau[0] + s.w[0, 0]
    return acc


@njit(**JIT)
def norm(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    ctl = data.controller
    acc = 0.0
    for _ in range(calls):
        s.w[0, 0] += 1e-9
        acc += gain_norm_into(ctl.f, s.w, model.estimator.norm, s.fw, s.wfw)
    return acc


@njit(**JIT)
def update(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    ctl = data.controller
    acc = 0.0
    for _ in range(calls):
        s.e_tau[0] += 1e-9
        apply_into(ctl.p_hat, ctl.f, s.fw, s.e_tau, 5e6, 1.0, 1.0, 1e5, s.p_next, s.f_next)
        acc += s.p_next[0]
    return acc


@njit(**JIT)
def reference(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    acc = 0.0
    t = 0.0
    for _ in range(calls):
        t += 1e-7
        reference_and_errors(model.trajectory, t, s)
        acc += s.e[0]
    return acc


@njit(**JIT)
def recording(model, data, record, s, calls):
    model, data, s, record = unowned(model), unowned(data), unowned(s), unowned(record)
    cap = record.t.shape[0]
    acc = 0.0
    for i in range(calls):
        store(record, i % cap, 1e-7 * i, data.plant.x, s, data.controller, False)
        acc += record.t[i % cap]
    return acc


@njit(**JIT)
def checks(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    x = data.plant.x
    acc = 0
    for _ in range(calls):
        x[0] += 1e-9
        acc += status_after_sample(model, s, x)
        s.tau[0] += 1e-9
    return acc


@njit(**JIT)
def metrics_and_reading(model, data, s, calls):
    model, data, s = unowned(model), unowned(data), unowned(s)
    x = data.plant.x
    acc = 0
    for k in range(calls):
        x[0] += 1e-9
        acc += measure(x, k, model.faults, s.q, s.qd)
        accumulate_metrics(data.metrics, s.q_ref, x, s.tau, 6e-4, False)
    return acc


def _time(fn, args, calls):
    fn(*args, 10)
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        fn(*args, calls)
        best = min(best, time.perf_counter() - t0)
    return best / calls * 1e9


def _loop(cfg, lean, repeats=10):
    best = np.inf
    for _ in range(repeats + 1):
        model, data, record, _ = prepare(cfg, lean=lean)
        t0 = time.perf_counter()
        n = compiled_loop(model, data, record, cfg.simulation.duration)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e9


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--calls", type=int, default=200_000)
    ap.add_argument("--scenario", default="paper-5.2-unsupervised")
    args = ap.parse_args()
    cfg = adaptarm.load_scenario(args.scenario).with_changes(  # 17 evaluations a sample
        {"simulation.integrator": "rk4", "simulation.substeps": 4})
    model, data, record, _ = prepare(cfg)
    s = _scratch(model)
    # a W like the loop's (all entries non-zero; a zero-filled one makes W F W^T diagonal)
    s.w[:] = np.random.default_rng(0).normal(size=s.w.shape)
    s.p_next[:] = data.controller.p_hat  # an estimate whose M_hat is positive definite
    pieces = [
        ("forward dynamics (true arm)", fd, (model, data, s), 17),
        ("regressor", reg, (model, data, s), 1),
        ("regressor at the same reading (memo)", reg_again, (model, data, s), 1),
        ("W = Y A_U, tau_known, tau = Y pi_hat", split, (model, data, s), 1),
        ("F W^T, W F W^T, spectral norm", norm, (model, data, s), 1),
        ("estimator (13) update of P, F", update, (model, data, s), 1),
        ("reference and errors", reference, (model, data, s), 1),
        ("recording (full record)", recording, (model, data, record, s), 1),
        ("status checks incl. M_hat LDL^T test", checks, (model, data, s), 1),
        ("M_hat(q) alone (in the checks)", mass, (model, data, s), 0),
        ("reading and metrics", metrics_and_reading, (model, data, s), 1),
    ]
    total = 0.0
    print(f"{args.scenario}: ns a call (best of 5 x {args.calls}), calls a sample, "
          "ns a sample")
    for name, fn, fargs, count in pieces:
        ns = _time(fn, fargs, args.calls)
        total += ns * count
        print(f"  {name:42s} {ns:7.1f} x {count:2d} = {ns * count:7.1f}")
    keep_alive(s)
    full = _loop(cfg, lean=False)
    lean = _loop(cfg.with_changes({"simulation.check_mass_matrix": False}), lean=True)
    print(f"  sum of the pieces: {total:.0f} ns; the loop: full {full:.0f} ns, "
          f"lean without the M_hat check {lean:.0f} ns")


if __name__ == "__main__":
    main()
