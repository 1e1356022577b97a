"""The generated closed-form planar kernels: against the generic ones and their generator."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from adaptarm.enums import Coulomb
from adaptarm.robots import planar as pl
from adaptarm.robots import planar_closed
from adaptarm.robots.planar_closed import MODULES

ROOT = Path(__file__).resolve().parents[1]
EPS = 0.01
RTOL = 1e-12


def _arm(n, rng):
    """Random lengths (a tuple, as the plant has them) and a physical standard vector."""
    lengths = tuple(float(v) for v in rng.uniform(0.2, 1.0, n))
    pi = np.zeros(6 * n)
    for k in range(n):
        m = rng.uniform(0.5, 5.0)
        cx, cy = rng.uniform(0.0, lengths[k]), rng.uniform(-0.1, 0.1)
        pi[4 * k:4 * k + 4] = (m, m * cx, m * cy, m * (cx * cx + cy * cy) + rng.uniform(0.01, 0.5))
    pi[4 * n:] = rng.uniform(0.1, 1.0, 2 * n)
    return lengths, pi


def _close(a, b):
    """Equal to 1e-12 relative to the largest entry (entries near zero cancel)."""
    scale = np.abs(b).max()
    assert np.abs(a - b).max() <= RTOL * max(scale, 1e-300), (np.abs(a - b).max(), scale)


def test_every_size_is_generated():
    assert sorted(MODULES) == [1, 2, 3, 4, 5, 6]


@pytest.mark.parametrize("n", sorted(MODULES))
@pytest.mark.parametrize("mode", [Coulomb.SIGN, Coulomb.TANH])
def test_closed_forms_equal_the_generic_kernels(n, mode):
    """Regressor (qd_r != qd), M(q), the bias torques, forward dynamics: 40 random states."""
    rng = np.random.default_rng(100 + n)
    mod = MODULES[n]
    for _ in range(40):
        lengths, pi = _arm(n, rng)
        q, qd, qd_r, qdd, tau = rng.uniform(-3, 3, (5, n))
        ws = pl.workspace(n)
        y_ref, y = np.empty((n, 6 * n)), np.full((n, 6 * n), np.nan)
        pl.regressor_ws(lengths, 9.81, mode, EPS, q, qd, qd_r, qdd, ws, y_ref)
        mod.regressor_ws(lengths, 9.81, mode, EPS, q, qd, qd_r, qdd, pl.workspace(n), y)
        for i in range(n):
            _close(y[i], y_ref[i])
        m_ref = pl.mass_matrix(np.array(lengths), pi, q)
        m = np.full((n, n), np.nan)
        mod.mass_matrix_ws(lengths, pi, q, pl.workspace(n), m)
        _close(m, m_ref)
        b_ref = pl.inverse_dynamics(np.array(lengths), 9.81, mode, EPS, pi, q, qd, 0.0 * q)
        b = np.full(n, np.nan)
        mod.bias(lengths, 9.81, pi, q, qd, b)
        _close(b + pi[4 * n:5 * n] * qd + pi[5 * n:] * [pl.coulomb(v, mode, EPS) for v in qd],
               b_ref)
        a_ref = pl.forward_dynamics(np.array(lengths), 9.81, mode, EPS, pi, q, qd, tau)
        a = np.full(n, np.nan)
        mod.forward_dynamics_ws(lengths, 9.81, mode, EPS, pi, q, qd, tau, pl.workspace(n), a)
        # M^-1 amplifies M's rounding by its condition number: relative to that
        _close(a, a_ref) if np.linalg.cond(m_ref) < 1e3 else np.testing.assert_allclose(
            a, a_ref, rtol=RTOL * np.linalg.cond(m_ref))


@pytest.mark.parametrize("n", sorted(MODULES))
@pytest.mark.parametrize("mode", [Coulomb.SIGN, Coulomb.TANH])
def test_forward_dynamics_without_the_last_links_first_moment(n, mode):
    """The paper's arm: the last link's centre of mass on its joint. The closed form then
    skips that link's angle (every term with it is zero); the generic kernel does not."""
    rng = np.random.default_rng(200 + n)
    for _ in range(40):
        lengths, pi = _arm(n, rng)
        pi[4 * (n - 1) + 1:4 * (n - 1) + 3] = 0.0
        q, qd, tau = rng.uniform(-3, 3, (3, n))
        a_ref = pl.forward_dynamics(np.array(lengths), 9.81, mode, EPS, pi, q, qd, tau)
        a = np.full(n, np.nan)
        MODULES[n].forward_dynamics_ws(lengths, 9.81, mode, EPS, pi, q, qd, tau,
                                       pl.workspace(n), a)
        cond = np.linalg.cond(pl.mass_matrix(np.array(lengths), pi, q))
        _close(a, a_ref) if cond < 1e3 else np.testing.assert_allclose(a, a_ref,
                                                                       rtol=RTOL * cond)


@pytest.mark.parametrize("n", sorted(MODULES))
@pytest.mark.parametrize("mode", [Coulomb.SIGN, Coulomb.TANH])
def test_a_last_link_rotor(n, mode):
    """The paper's arm again: its last link has no mass and no first moment (inertia only).

    The closed forms' branches without their terms (forward dynamics, M) equal the
    generic kernels, and give the full branches' numbers bit for bit: a mass of the
    smallest subnormal sends the same state down the full branch, where its terms are
    too small to change a sum.
    """
    rng = np.random.default_rng(300 + n)
    last = slice(4 * (n - 1), 4 * (n - 1) + 3)
    for _ in range(40):
        lengths, pi = _arm(n, rng)
        pi[last] = 0.0
        q, qd, tau = rng.uniform(-3, 3, (3, n))
        a_ref = pl.forward_dynamics(np.array(lengths), 9.81, mode, EPS, pi, q, qd, tau)
        a, a_full = np.full(n, np.nan), np.full(n, np.nan)
        MODULES[n].forward_dynamics_ws(lengths, 9.81, mode, EPS, pi, q, qd, tau,
                                       pl.workspace(n), a)
        cond = np.linalg.cond(pl.mass_matrix(np.array(lengths), pi, q))
        _close(a, a_ref) if cond < 1e3 else np.testing.assert_allclose(a, a_ref,
                                                                       rtol=RTOL * cond)
        tiny = pi.copy()
        tiny[last.start] = 5e-324
        MODULES[n].forward_dynamics_ws(lengths, 9.81, mode, EPS, tiny, q, qd, tau,
                                       pl.workspace(n), a_full)
        np.testing.assert_array_equal(a, a_full)
        m, m_full = np.full((n, n), np.nan), np.full((n, n), np.nan)
        MODULES[n].mass_matrix_ws(lengths, pi, q, pl.workspace(n), m)
        _close(m, pl.mass_matrix(np.array(lengths), pi, q))
        MODULES[n].mass_matrix_ws(lengths, tiny, q, pl.workspace(n), m_full)
        np.testing.assert_array_equal(m, m_full)


def _solve(n, m, h, tau, reduced=None):
    """``forward_dynamics_solve`` of the terms of M (n, n) and h (run as Python).

    ``reduced``: True/False asserts that the rotor's reduced solve ran, or did not (the
    lines executed, traced).
    """
    import inspect
    import sys

    terms = tuple(float(m[i, j]) for i in range(n) for j in range(i, n)) + tuple(map(float, h))
    out = np.full(n, -1.0)
    fn = MODULES[n].forward_dynamics_solve
    code = getattr(fn, "py_func", fn).__code__
    lines, first = inspect.getsourcelines(code)
    reduced_line = first + next(i for i, line in enumerate(lines) if "b0_0 = " in line)
    ran = set()

    def trace(frame, event, arg):
        if frame.f_code is code:
            ran.add(frame.f_lineno)
            return trace
        return None

    sys.settrace(trace)
    try:
        fn(terms, tau, out)
    finally:
        sys.settrace(None)
    if reduced is not None:
        assert (reduced_line in ran) == reduced, (n, reduced)
    return out


@pytest.mark.parametrize("n", [k for k in sorted(MODULES) if k > 1])
def test_the_solve_of_a_constant_last_column(n):
    """M's last column one number I (a rotor last link): the reduced system of the other
    joints, (A - I 1 1^T) x = r - r_last, solves M x = r as numpy does (to 1e-12 times
    M's condition number), and as the general solve does with that column moved by an ulp.
    Not positive definite (I <= 0, the reduced block indefinite, NaN): NaN."""
    rng = np.random.default_rng(400 + n)
    k = n - 1
    for trial in range(300):
        g = rng.normal(size=(k, k)) * 10.0 ** rng.uniform(-2, 1)
        inertia = 10.0 ** rng.uniform(-3, 1)
        m = np.full((n, n), inertia)
        m[:k, :k] += g @ g.T + 10.0 ** rng.uniform(-3, 0) * np.eye(k)
        h, tau = rng.normal(size=(2, n))
        want = np.linalg.solve(m, tau - h)
        got = _solve(n, m, h, tau, reduced=True if trial < 5 else None)
        tol = RTOL * np.linalg.cond(m) * max(np.abs(want).max(), 1e-300)
        assert np.abs(got - want).max() <= tol, (trial, got, want)
        moved = m.copy()
        moved[0, k] = moved[k, 0] = np.nextafter(inertia, np.inf)  # the general solve
        assert np.abs(_solve(n, moved, h, tau, reduced=False if trial < 5 else None)
                      - got).max() <= 10 * tol
    m = np.full((n, n), 0.5)
    m[:k, :k] += np.eye(k)
    for bad in ("inertia", "zero", "block", "nan"):
        b = m.copy()
        if bad == "inertia":
            b[:, k] = b[k, :] = -0.5
            b[:k, :k] += -1.0  # A - I 1 1^T stays the identity: only I < 0 is wrong
        elif bad == "zero":
            b[:, k] = b[k, :] = 0.0
            b[:k, :k] -= 0.5
        elif bad == "block":
            b[k - 1, k - 1] = 0.5 - 1.0  # a reduced pivot below zero
        else:
            b[0, 0] = np.nan
        assert np.isnan(_solve(n, b, np.zeros(n), np.ones(n))).all(), bad


@pytest.mark.parametrize("n", sorted(MODULES))
def test_forward_dynamics_of_a_mass_matrix_not_positive_definite_is_nan(n):
    """As the generic kernel's Cholesky: NaN when a link's inertia J_k makes M indefinite
    (the first, a middle or the last pivot fails), or when the state is NaN."""
    rng = np.random.default_rng(200 + n)
    lengths, pi = _arm(n, rng)
    q, qd, tau = rng.uniform(-3, 3, (3, n))
    cases = []
    for k in range(n):
        bad = pi.copy()
        bad[4 * k + 3] = -100.0
        cases.append((bad, q))
    cases.append((pi, np.full(n, np.nan)))
    for p, qq in cases:
        a_ref = pl.forward_dynamics(np.array(lengths), 9.81, Coulomb.TANH, EPS, p, qq, qd, tau)
        assert np.isnan(a_ref).all()
        a = np.zeros(n)
        MODULES[n].forward_dynamics_ws(lengths, 9.81, Coulomb.TANH, EPS, p, qq, qd, tau,
                                       pl.workspace(n), a)
        assert np.isnan(a).all(), (p, qq, a)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6])
def test_dispatch_compiled_equals_python(n):
    """The dispatching kernels pick the same code compiled (tuple lengths) as in Python."""
    from numba import njit

    @njit(error_model="numpy")
    def both(lengths, pi, q, qd, tau, ws, y, m, a):
        planar_closed.regressor_ws(lengths, 9.81, Coulomb.TANH, EPS, q, qd, qd, tau, ws, y)
        planar_closed.mass_matrix(lengths, pi, q, ws, m)
        planar_closed.forward_dynamics_ws(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, tau, ws,
                                          a)

    rng = np.random.default_rng(n)
    lengths, pi = _arm(n, rng)
    q, qd, tau = rng.uniform(-2, 2, (3, n))
    outs = []
    for fn in (both, both.py_func):
        y, m, a = np.zeros((n, 6 * n)), np.zeros((n, n)), np.zeros(n)
        fn(lengths, pi, q, qd, tau, pl.workspace(n), y, m, a)
        outs.append((y, m, a))
    for c, p in zip(*outs, strict=True):
        np.testing.assert_array_equal(c, p)


def test_committed_modules_are_what_the_generator_writes():
    pytest.importorskip("sympy")  # the dev extra
    spec = importlib.util.spec_from_file_location(
        "generate_planar_closed", ROOT / "tools" / "generate_planar_closed.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    for n in (1, 2, 3):  # the larger sizes take a minute: run the tool with --check
        assert gen.generate(n) == (gen.OUT / f"n{n}.py").read_text(), n


@pytest.mark.slow
def test_every_committed_module_is_what_the_generator_writes():
    pytest.importorskip("sympy")
    spec = importlib.util.spec_from_file_location(
        "generate_planar_closed", ROOT / "tools" / "generate_planar_closed.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert gen.main(["--check"]) == 0


def _keep_reuse_kernel():
    from numba import njit

    @njit(error_model="numpy")
    def keep_then_reuse(lengths, pi, q, qd, q2, qd2, tau, tau2, ws, keep, a, b):
        planar_closed.forward_dynamics_keep_ws(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, tau,
                                               ws, a, keep)
        if not planar_closed.forward_dynamics_reuse_ws(lengths, q2, qd2, tau2, b, keep):
            planar_closed.forward_dynamics_ws(lengths, 9.81, Coulomb.TANH, EPS, pi, q2, qd2, tau2,
                                              ws, b)

    return keep_then_reuse


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6, 7])
def test_kept_terms_give_the_fresh_forward_dynamics_bit_for_bit(n):
    """forward_dynamics_keep_ws keeps M's triangle and the bias with (q, qd); a reuse at
    the same state (another torque) solves with them, at another state (one ulp, or a
    zero of the other sign, NaN) or with the flag cleared it computes them: always the
    fresh kernel's numbers, compiled and in Python. 7 joints: the generic kernel, nothing
    kept."""
    from adaptarm.plants import STAGE_ROWS, stage_rows

    rng = np.random.default_rng(300 + n)
    lengths, pi = _arm(n, rng)
    fn = _keep_reuse_kernel()
    for case in range(6):
        q, qd, tau, tau2 = rng.uniform(-2, 2, (4, n))
        qd[0] = 0.0
        q2, qd2 = q.copy(), qd.copy()
        if case == 1:
            q2[-1] += 1e-3
        elif case == 2:
            qd2[0] = -0.0
        elif case == 3:
            q[0] = q2[0] = np.nan  # never the same number: computed (NaN)
        elif case == 5:
            qd2[-1] = np.nextafter(qd2[-1], 9.0)
        for run in (fn, fn.py_func):
            keep = np.full((stage_rows(n) - STAGE_ROWS, n), np.nan)
            a, b = np.zeros(n), np.zeros(n)
            if case == 4:  # the flag cleared after the keep: computed
                run(lengths, pi, q, qd, q, qd, tau, tau, pl.workspace(n), keep, a, b)
                keep[2, 0] = 0.0
            run(lengths, pi, q, qd, q2, qd2, tau, tau2, pl.workspace(n), keep, a, b)
            fresh_a, fresh_b = np.zeros(n), np.zeros(n)
            planar_closed.forward_dynamics_ws(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, tau,
                                              pl.workspace(n), fresh_a)
            planar_closed.forward_dynamics_ws(lengths, 9.81, Coulomb.TANH, EPS, pi, q2, qd2, tau2,
                                              pl.workspace(n), fresh_b)
            assert np.array_equal(a, fresh_a, equal_nan=True), (case, a, fresh_a)
            assert np.array_equal(b, fresh_b, equal_nan=True), (case, b, fresh_b)
            assert keep[2, 0] == (1.0 if n in MODULES else 0.0)
            if case == 2:  # -0.0 and 0.0 are not the same reading
                assert not np.array_equal(np.signbit(qd2), np.signbit(qd))


def _rk4(plant, pi, x, tau, ws, stages):
    """RK4's hold of 6e-4 s in 4 steps, in place (its record row and scratch thrown away)."""
    from adaptarm.plants.integrators import ode_workspace
    from adaptarm.plants.rk4 import rk4_hold
    from adaptarm.structures import SCALARS, records

    rk4_hold(plant, pi, x, np.zeros(3), tau, 6e-4, 4, ws, stages, ode_workspace(3), 1e-6,
             1e-8, records(SCALARS)[0])


def test_a_hold_reuses_the_terms_kept_at_its_start():
    """rk4_hold's first stage takes the kept terms (one evaluation fewer) and gives the
    same state as a hold from nothing kept (16 stages, and the end's acceleration)."""
    import adaptarm
    from adaptarm import plants
    from adaptarm.inputs import prepare
    from adaptarm.robots.planar_closed import n3

    model, data, _, _ = prepare(adaptarm.load_scenario("paper-5.2-unsupervised"))
    plant, pi = model.plant, data.plant.pi
    x = np.array([0.1, 0.2, 0.3, 0.4, -0.5, 0.6])
    tau, tau2 = np.array([1.0, 2.0, 3.0]), np.array([-2.0, 0.5, 1.0])
    calls = []
    terms = n3.forward_dynamics_terms

    def counted(*args):
        calls.append(1)
        return terms(*args)

    ends = []
    for kept in (True, False):
        stages, ws, qdd, xk = np.zeros((plants.stage_rows(3), 3)), plant.workspace(), \
            np.zeros(3), x.copy()
        if kept:
            plants.forward_dynamics_keep(plant, pi, xk[:3], xk[3:], tau, ws, qdd,
                                         stages[plants.STAGE_ROWS:])
        n3.forward_dynamics_terms = counted
        try:
            calls.clear()
            _rk4(plant, pi, xk, tau2, ws, stages)
        finally:
            n3.forward_dynamics_terms = terms
        assert len(calls) == (16 if kept else 17)
        ends.append(xk)
    assert np.array_equal(ends[0], ends[1])


def test_the_number_of_joints_is_a_constant_of_the_planar_loop():
    """plants.joints: the planar arms' len(lengths), compiled too (the loop sizes its
    scratch and RK4 with it, so that their loops unroll); a family without it, the
    caller's count. The compiled hold (n a constant) gives the interpreted one's state
    bit for bit."""
    from numba import njit

    import adaptarm
    from adaptarm import plants
    from adaptarm.inputs import prepare

    model, data, _, _ = prepare(adaptarm.load_scenario("paper-5.2-unsupervised"))
    plant, pi = model.plant, data.plant.pi
    assert njit(lambda p, n: plants.joints(p, n))(plant, 7) == 3
    assert plants.joints(plant, 7) == 3
    assert plants.joints(object(), 7) == 7
    x = np.array([0.1, 0.2, 0.3, 0.4, -0.5, 0.6])
    tau = np.array([1.0, 2.0, 3.0])
    compiled = plants.integrate(plant, pi, x, tau, 6e-4, 4)
    interpreted = x.copy()
    _rk4(plant, pi, interpreted, tau, plant.workspace(), np.zeros((plants.stage_rows(3), 3)))
    assert np.array_equal(compiled, interpreted)
