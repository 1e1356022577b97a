"""Physics of the robot models against independent references."""

import numpy as np
import pytest

from adaptarm.control.estimator import max_eig_sym
from adaptarm.enums import Coulomb, Norm
from adaptarm.robots import paper_arm, planar_arm
from adaptarm.robots import planar as pl
from adaptarm.robots import small_linalg as la
from adaptarm.robots.planar_closed import FASTER

EPS = 0.01


def random_planar(n, rng):
    return planar_arm(lengths=rng.uniform(0.2, 1.0, n), masses=rng.uniform(0.5, 5.0, n),
                      coms=rng.uniform(0.0, 1.0, n), inertias=rng.uniform(0.01, 0.5, n),
                      viscous=rng.uniform(0.1, 1.0, n), coulomb=rng.uniform(0.1, 1.0, n),
                      name=f"planar-{n}")


def arm_of(n):
    """The paper arm for n = 3, else a random planar arm; with its lengths and pi."""
    model = paper_arm() if n == 3 else random_planar(n, np.random.default_rng(n))
    return model, np.array(model.lengths), model.standard()


def spec_closed_form(q, qd, qdd, mode):
    """Spec section 2, eqs. (17), typed from the spec, not from the package."""
    m1, m23, izz, l1, l2, g = 4.6, 3.3, 0.1, 0.5, 0.5, 9.81
    c2, s2, c1, c12 = np.cos(q[1]), np.sin(q[1]), np.cos(q[0]), np.cos(q[0] + q[1])
    m = np.array([
        [izz + m1 * l1**2 + m23 * (l1**2 + l2**2 + 2 * l1 * l2 * c2),
         izz + m23 * (l2**2 + l1 * l2 * c2), izz],
        [izz + m23 * (l2**2 + l1 * l2 * c2), izz + m23 * l2**2, izz],
        [izz, izz, izz]])
    v = np.array([-m23 * l1 * l2 * s2 * qd[1] * (2 * qd[0] + qd[1]),
                  m23 * l1 * l2 * s2 * qd[0] ** 2, 0.0])
    gv = np.array([(m1 + m23) * g * l1 * c1 + m23 * g * l2 * c12, m23 * g * l2 * c12, 0.0])
    shape = np.sign(qd) if mode == Coulomb.SIGN else np.tanh(qd / EPS)
    f = 0.5 * qd + 0.5 * shape
    return m, v, gv, f


@pytest.mark.parametrize("mode", [Coulomb.SIGN, Coulomb.TANH])
def test_paper_arm_matches_spec_equations(mode):
    arm = paper_arm()
    lengths, pi = np.array(arm.lengths), arm.standard()
    rng = np.random.default_rng(1)
    for _ in range(200):
        q, qd, qdd = rng.uniform(-3, 3, (3, 3))
        m, v, g, f = spec_closed_form(q, qd, qdd, mode)
        np.testing.assert_allclose(pl.mass_matrix(lengths, pi, q), m, rtol=1e-13, atol=1e-14)
        tau = pl.inverse_dynamics(lengths, 9.81, mode, EPS, pi, q, qd, qdd)
        np.testing.assert_allclose(tau, m @ qdd + v + g + f, rtol=1e-12, atol=1e-12)


def models_and_splits():
    rng = np.random.default_rng(7)
    arm = paper_arm()
    yield arm, ["m1", "m23", "Izz", "v1"]
    yield arm, ["m23", "k2", "v3"]
    yield arm, list(arm.names)
    for n in (2, 4, 6):
        m = random_planar(n, rng)
        yield m, list(m.default_unknown)
        yield m, [f"m{n}", f"I{n}", "v1", f"k{n}"]


@pytest.mark.parametrize("model,unknown", list(models_and_splits()),
                         ids=lambda v: v.name if hasattr(v, "name") else ",".join(v))
@pytest.mark.parametrize("mode", [Coulomb.SIGN, Coulomb.TANH])
def test_regressor_identity(model, unknown, mode):
    """W P + tau_known = M qdd + V + G + F at 1,000 random states (1e-12 relative)."""
    lengths, pi = np.array(model.lengths), model.standard()
    a_u, pi_k, p_true = model.split(unknown)
    n = model.n_joints
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(1000):
        q, qd, qdd = rng.uniform(-3, 3, (3, n))
        y = pl.regressor(lengths, model.gravity, mode, EPS, q, qd, qdd)
        lhs = y @ a_u @ p_true + y @ pi_k
        # independent path: closed-form M, recursive Newton-Euler bias
        bias = pl.inverse_dynamics(lengths, model.gravity, mode, EPS, pi, q, qd, np.zeros(n))
        rhs = pl.mass_matrix(lengths, pi, q) @ qdd + bias
        scale = np.max(np.abs(rhs)) + 1.0
        worst = max(worst, np.max(np.abs(lhs - rhs)) / scale)
    assert worst < 1e-12


@pytest.mark.parametrize("n", [2, 3, 4, 6])
def test_rnea_equals_mass_matrix_times_qdd_plus_bias(n):
    model, lengths, pi = arm_of(n)
    rng = np.random.default_rng(3)
    for _ in range(200):
        q, qd, qdd = rng.uniform(-3, 3, (3, n))
        full = pl.inverse_dynamics(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, qdd)
        bias = pl.inverse_dynamics(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, np.zeros(n))
        np.testing.assert_allclose(full, pl.mass_matrix(lengths, pi, q) @ qdd + bias,
                                   rtol=1e-12, atol=1e-12)
        # forward dynamics inverts inverse dynamics
        back = pl.forward_dynamics(lengths, 9.81, Coulomb.TANH, EPS, pi, q, qd, full)
        np.testing.assert_allclose(back, qdd, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("n", [1, 3, 6])
def test_lengths_tuple_gives_the_array_kernels_numbers_bit_for_bit(n):
    """The simulator's fast path (lengths a tuple: joint loops of known length,
    unrolled) against the general one (lengths an array), at random states; the plant
    with the tuple runs the generated closed form where it is faster
    (adaptarm.robots.planar_closed.FASTER), equal to rounding then."""
    from adaptarm.plants import integrate
    from adaptarm.plants.planar import PlanarPlant

    model, lengths, pi = arm_of(n)
    as_tuple = tuple(float(v) for v in lengths)
    rng = np.random.default_rng(11)
    for _ in range(50):
        q, qd, qdd, tau = rng.uniform(-3, 3, (4, n))
        for fn, args in ((pl.regressor, (9.81, Coulomb.TANH, EPS, q, qd, qdd)),
                         (pl.regressor_sl, (9.81, Coulomb.SIGN, EPS, q, qd, qdd, tau)),
                         (pl.mass_matrix, (pi, q)),
                         (pl.inverse_dynamics, (9.81, Coulomb.TANH, EPS, pi, q, qd, qdd)),
                         (pl.forward_dynamics, (9.81, Coulomb.TANH, EPS, pi, q, qd, tau))):
            assert np.array_equal(fn(as_tuple, *args), fn(lengths, *args)), fn.__name__
        x = np.concatenate([q, qd])
        fast = integrate(PlanarPlant(as_tuple, 9.81, Coulomb.TANH, EPS), pi, x, tau, 6e-4, 4)
        general = integrate(PlanarPlant(lengths, 9.81, Coulomb.TANH, EPS), pi, x, tau, 6e-4, 4)
        if n in FASTER["forward_dynamics"]:  # the tuple's plant runs the closed form
            np.testing.assert_allclose(fast, general, rtol=1e-12, atol=1e-12)
        else:
            assert np.array_equal(fast, general)


@pytest.mark.parametrize("n", [1, 3, 7])
def test_the_regressor_memo_gives_a_fresh_workspace_numbers(n):
    """regressor_ws on one workspace (its memo of angles and Coulomb shapes) over a
    sequence of states that repeat, change one joint, flip a zero's sign or hold NaN:
    each Y equals the one computed on a fresh workspace, bit for bit, compiled and not;
    the frames rows hold the last q's."""
    from numba import njit

    from adaptarm.plants import regressor
    from adaptarm.plants.planar import PlanarPlant

    _, lengths, _ = arm_of(n)
    plant = PlanarPlant(tuple(float(v) for v in lengths), 9.81, Coulomb.TANH, EPS)

    def sequence(plant, states, shared):
        n = states.shape[2]
        out = np.empty((states.shape[0], n, 6 * n))
        ws = pl.workspace(n)
        for k in range(states.shape[0]):
            w = ws if shared else pl.workspace(n)
            q, qd, qdd = states[k, 0], states[k, 1], states[k, 2]
            regressor(plant, q, qd, qd, qdd, w, out[k])
        return out, ws

    rng = np.random.default_rng(5)
    states = []
    q, qd, qdd = rng.uniform(-2, 2, (3, n))
    for step in range(60):
        move = step % 6
        q, qd, qdd = q.copy(), qd.copy(), rng.uniform(-2, 2, n)  # a new acceleration
        if move == 1:
            q[rng.integers(n)] += 1e-9
        elif move == 2:
            qd[rng.integers(n)] *= -1.0
        elif move == 3:  # a zero, then the zero of the other sign
            q[0], qd[0] = 0.0, -0.0
            states.append(np.stack([q, qd, qdd]))
            q, qd = q.copy(), qd.copy()
            q[0], qd[0] = -0.0, 0.0
        elif move == 4:
            qd[n - 1] = np.nan if step % 12 == 4 else 0.5
        elif move == 5:
            q, qd = rng.uniform(-2, 2, (2, n))
        states.append(np.stack([q, qd, qdd]))
    states = np.array(states)
    compiled = njit(cache=False)(sequence)
    for run in (compiled, sequence):
        shared, ws = run(plant, states, True)
        fresh, _ = run(plant, states, False)
        assert np.array_equal(shared, fresh, equal_nan=True)
        assert np.array_equal(np.signbit(shared), np.signbit(fresh))
        assert np.array_equal(ws[9 + n], states[-1, 0])


@pytest.mark.parametrize("n", [2, 3, 4, 6])
def test_mass_matrix_symmetric_positive_definite(n):
    model, lengths, pi = arm_of(n)
    rng = np.random.default_rng(5)
    for _ in range(500):
        m = pl.mass_matrix(lengths, pi, rng.uniform(-np.pi, np.pi, n))
        assert np.array_equal(m, m.T)
        assert np.linalg.eigvalsh(m).min() > 0


def _energy_drift(model, h, steps, x0):
    """Energy error after ``steps`` RK4 steps, relative to the kinetic energy at start."""
    from adaptarm.plants import integrate
    from adaptarm.plants.planar import PlanarPlant

    lengths, pi = np.array(model.lengths), model.standard()
    plant = PlanarPlant(lengths, model.gravity, Coulomb.TANH, EPS)
    n = model.n_joints
    e0 = pl.energy(lengths, model.gravity, pi, x0[:n], x0[n:])
    kinetic = e0 - pl.energy(lengths, model.gravity, pi, x0[:n], np.zeros(n))
    x = integrate(plant, pi, x0, np.zeros(n), h * steps, steps)
    return abs(pl.energy(lengths, model.gravity, pi, x[:n], x[n:]) - e0) / kinetic


@pytest.mark.parametrize("n", [3, 4])
def test_energy_conserved_to_fourth_order(n):
    """No friction, no torque: RK4's energy error shrinks ~h^4 (order measured)."""
    rng = np.random.default_rng(2)
    if n == 3:
        base = paper_arm()
        model = base.with_values({k: 0.0 for k in ("v1", "v2", "v3", "k1", "k2", "k3")})
    else:
        model = planar_arm(lengths=[0.5] * n, masses=[1.0] * n, coms=[0.25] * n,
                           inertias=[0.02] * n, viscous=[0.0] * n, coulomb=[0.0] * n)
    x0 = np.concatenate([rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)])
    t_end = 0.5
    # h = 1.25 ms .. 0.31 ms: the asymptotic range (the simulator's own step is
    # 0.15 ms); at 100 steps the order is still 2.9, and below 0.2 ms rounding dominates.
    steps = np.array([400, 800, 1600])
    drifts = np.array([_energy_drift(model, t_end / s, s, x0) for s in steps])
    orders = np.log2(drifts[:-1] / drifts[1:])
    slope = np.polyfit(np.log(t_end / steps), np.log(drifts), 1)[0]
    assert drifts[-1] < 1e-9  # relative to the initial kinetic energy
    assert np.all((orders > 3.5) & (orders < 4.6)), orders
    assert abs(slope - 4.0) < 0.3, slope


def test_cholesky_solve_matches_numpy():
    rng = np.random.default_rng(0)
    for n in (1, 2, 3, 6, 7):
        a = rng.normal(size=(n, n))
        a = a @ a.T + n * np.eye(n)
        b = rng.normal(size=n)
        out = np.empty(n)
        la.cholesky_solve_inplace(a.copy(), b, out, len(b))
        np.testing.assert_allclose(out, np.linalg.solve(a, b), rtol=1e-12, atol=1e-13)
    out = np.empty(2)
    la.cholesky_solve_inplace(np.array([[1.0, 2.0], [2.0, 1.0]]), np.ones(2), out, 2)
    assert np.all(np.isnan(out))  # not positive definite


def test_positive_definite_test_agrees_with_numpy():
    """Random symmetric matrices, eigenvalues kept away from zero (rounding decides only
    there): PD exactly where numpy's Cholesky succeeds; NaN, inf and zero pivots fail."""
    rng = np.random.default_rng(1)
    for n in (1, 2, 3, 4, 6, 7):
        for _ in range(200):
            u, _ = np.linalg.qr(rng.normal(size=(n, n)))
            lam = rng.choice([-1.0, 1.0], n, p=[0.3, 0.7]) * rng.uniform(0.05, 20.0, n)
            a = (u * lam) @ u.T
            a = (a + a.T) / 2
            try:
                np.linalg.cholesky(a)
                pd = True
            except np.linalg.LinAlgError:
                pd = False
            assert pd == (lam.min() > 0)
            assert la.positive_definite_inplace(a.copy(), n) is pd, (a, lam)
    for bad in ([[np.nan, 0.0], [0.0, 1.0]], [[1.0, 0.0], [0.0, np.inf]],
                [[1.0, np.inf], [np.inf, 2.0]], [[0.0, 0.0], [0.0, 1.0]],
                [[1.0, 1.0], [1.0, 1.0]]):
        assert not la.positive_definite_inplace(np.array(bad), 2), bad


def test_tanh_shape_matches_numpy():
    x = np.concatenate([np.linspace(-25, 25, 20001), [0.0, 1e-12, -1e-300, 5e-3]])
    got = np.array([pl.coulomb(v * EPS, Coulomb.TANH, EPS) for v in x])
    np.testing.assert_allclose(got, np.tanh(x), rtol=4e-16 * 4, atol=1e-300)
    assert pl.coulomb(0.0, Coulomb.SIGN, EPS) == 0.0
    assert pl.coulomb(-1e-300, Coulomb.SIGN, EPS) == -1.0


def test_max_eigenvalue_matches_lapack():
    rng = np.random.default_rng(4)
    for n in (1, 2, 3, 5, 7):
        for _ in range(200):
            a = rng.normal(size=(n, 4))
            s = a @ np.diag(rng.uniform(0, 1e4, 4)) @ a.T
            assert max_eig_sym(s.copy()) == pytest.approx(np.linalg.eigvalsh(s).max(),
                                                          rel=1e-13, abs=1e-12)


def _sym3(rng, kind):
    """A random symmetric PSD 3x3 with chosen eigenvalues: spread, top two close, bottom
    two close, singular, diagonal."""
    u, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if kind == 0:
        lam = rng.uniform(0, 1, 3) * 10 ** rng.uniform(-3, 6)
    elif kind == 1:
        top = rng.uniform(1, 2)
        lam = np.array([top, top * (1 - 10 ** rng.uniform(-14, -1)), rng.uniform(0, 1)])
    elif kind == 2:
        lam = np.array([rng.uniform(1, 2), 1e-3 * (1 + 1e-9 * rng.normal()), 1e-3])
    elif kind == 3:
        lam = np.array([rng.uniform(0, 5), rng.uniform(0, 5), 0.0])
    else:
        return np.diag(rng.uniform(0, 5, 3))
    a = (u * lam) @ u.T
    return (a + a.T) / 2


def test_largest_eigenvalue_of_3x3_in_closed_form():
    """The closed form: as accurate as Jacobi's rotations where it accepts (10,000
    matrices of five kinds; against an extended-precision reference where mpmath is
    installed, and LAPACK); it declines where the two largest nearly meet, and then
    max_eig_sym gives Jacobi's result exactly."""
    from adaptarm.control.estimator import jacobi_max_eig, largest_eig_3

    try:
        import mpmath
    except ImportError:  # the dev extra's (SymPy's)
        mpmath = None
    rng = np.random.default_rng(5)
    declined = {k: 0 for k in range(5)}
    for i in range(10_000):
        a = _sym3(rng, i % 5)
        got = largest_eig_3(a)
        if np.isnan(got):
            declined[i % 5] += 1
            assert max_eig_sym(a.copy()) == jacobi_max_eig(a.copy())
            continue
        if mpmath is not None and i % 7 == 0:
            ref = float(max(mpmath.eigsy(mpmath.matrix(a.tolist()))[0]))
            # as Jacobi: its worst here is 8 eps of the eigenvalue, the closed form's 8.2
            eps = np.finfo(float).eps
            assert abs(got - ref) <= 16 * eps * ref, (a, got, ref)
            assert abs(jacobi_max_eig(a.copy()) - ref) <= 16 * eps * ref
        assert abs(got - np.linalg.eigvalsh(a).max()) <= 1e-14 * np.abs(a).max(), a
        if i % 5 == 4:
            assert got == a.diagonal().max()  # diagonal: exact
    assert declined[2] == declined[4] == 0  # the bottom two close, diagonal: never
    assert declined[0] + declined[3] <= 10  # spread at random: two close by chance only
    assert 0 < declined[1] < 2000  # the top two within 1e-3 of the spread: 2 of 13 decades
    assert np.isnan(largest_eig_3(np.full((3, 3), np.nan)))


def test_split_validation():
    arm = paper_arm()
    with pytest.raises(ValueError, match="not parameters"):
        arm.split(["m1", "nope"])
    with pytest.raises(ValueError, match="repeated"):
        arm.split(["m1", "m1"])
    with pytest.raises(ValueError, match="at least one"):
        arm.split([])
    a_u, pi_k, p = arm.split(["m1", "m23", "Izz", "v1"])
    assert a_u.shape == (18, 4) and pi_k.shape == (18,)
    np.testing.assert_array_equal(p, [4.6, 3.3, 0.1, 0.5])


@pytest.mark.parametrize("n", [2, 3, 5])
def test_slotine_li_regressor_skew_symmetry(n):
    """C(q, qd) x = Y(q, qd, x, 0) pi - Y(q, qd, 0, 0) pi satisfies C qd = V and
    x^T (M_dot - 2 C) x = 0 (the property Slotine and Li's proof uses)."""
    model, lengths, pi = arm_of(n)
    g, mode = model.gravity, Coulomb.TANH
    rng = np.random.default_rng(9)
    z = np.zeros(n)
    for _ in range(100):
        q, qd, x = rng.uniform(-2, 2, (3, n))

        def c_times(v, q=q, qd=qd):
            return (pl.regressor_sl(lengths, g, mode, EPS, q, qd, v, z) @ pi
                    - pl.regressor_sl(lengths, g, mode, EPS, q, qd, z, z) @ pi)

        bias = pl.inverse_dynamics(lengths, g, mode, EPS, pi, q, qd, z)
        static = pl.inverse_dynamics(lengths, g, mode, EPS, pi, q, z, z)
        friction = 0.0 * qd
        for i in range(n):
            friction[i] = pi[4 * n + i] * qd[i] + pi[5 * n + i] * pl.coulomb(qd[i], mode, EPS)
        np.testing.assert_allclose(c_times(qd), bias - static - friction, atol=1e-10)
        h = 1e-6
        m_dot = (pl.mass_matrix(lengths, pi, q + h * qd)
                 - pl.mass_matrix(lengths, pi, q - h * qd)) / (2 * h)
        c = np.column_stack([c_times(e) for e in np.eye(n)])
        assert abs(x @ (m_dot - 2 * c) @ x) < 1e-6 * (1 + np.abs(m_dot).max())


@pytest.mark.parametrize("norm", list(Norm))
def test_estimator_update_is_eq13(norm):
    """The allocating form of the estimator against eq. (13) written out in NumPy."""
    from adaptarm.control.estimator import update

    rng = np.random.default_rng(12)
    for _ in range(50):
        w = rng.normal(size=(3, 4))
        a = rng.normal(size=(4, 4))
        f = a @ a.T + np.eye(4)
        p, e_tau = rng.normal(size=4), rng.normal(size=3)
        c, lam = rng.uniform(0.1, 10), rng.uniform(0.5, 1.0)
        wfw = w @ f @ w.T
        nrm = np.linalg.eigvalsh(wfw).max() if norm == Norm.SPECTRAL else np.linalg.norm(wfw)
        p_ref = p + f @ w.T @ e_tau / (c + nrm)
        f_ref = (f - f @ w.T @ w @ f / (c + nrm)) / lam
        p_new, f_new, got = update(p, f, w, e_tau, c, lam, int(norm))
        assert got == pytest.approx(nrm, rel=1e-12)
        np.testing.assert_allclose(p_new, p_ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f_new, f_ref, rtol=1e-12, atol=1e-12)
        assert np.array_equal(f_new, f_new.T)
