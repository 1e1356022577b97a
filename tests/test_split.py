"""The controller's products with the parameter split (A_U, pi_K) skip its zeros
(:func:`adaptarm.control.computed_torque.split_pattern`): the same sums, in the same
order, as the dense products, so the numbers are the dense loops' bit for bit."""

import numpy as np
import pytest

import adaptarm
from adaptarm.control.comparators import standard_estimate
from adaptarm.control.computed_torque import computed_torque, parameter_regressor, split_pattern
from adaptarm.inputs import prepare


class _Ctrl:
    """The fields of a ControllerModel that the products read."""

    def __init__(self, a_unknown, pi_known):
        self.a_unknown, self.pi_known = a_unknown, pi_known
        (self.rows, self.a_ptr, self.a_row, self.a_val, self.k_row,
         self.k_val) = split_pattern(a_unknown, pi_known)


def _dense(y, a, pk, p):
    """The dense loops the kernels replaced (every term, ascending m)."""
    n, s = y.shape
    w, known, tau, pi = np.zeros((n, a.shape[1])), np.zeros(n), np.zeros(n), np.zeros(s)
    for i in range(n):
        kn = 0.0
        for m in range(s):
            kn += y[i, m] * pk[m]
        known[i] = kn
        for j in range(a.shape[1]):
            v = 0.0
            for m in range(s):
                v += y[i, m] * a[m, j]
            w[i, j] = v
    for m in range(s):
        pm = pk[m]
        for j in range(len(p)):
            pm += a[m, j] * p[j]
        pi[m] = pm
        for i in range(n):
            tau[i] += y[i, m] * pm
    return w, known, tau, pi


def _random_split(rng, n, r):
    s = 6 * n
    a = np.where(rng.random((s, r)) < 0.15, rng.normal(size=(s, r)), 0.0)
    a[rng.integers(s, size=r), np.arange(r)] = rng.normal(size=r)  # no empty column
    pk = np.where(rng.random(s) < 0.3, rng.normal(size=s), 0.0)
    return a, pk


@pytest.mark.parametrize("seed", range(20))
def test_the_sparse_products_equal_the_dense_loops_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n, r = int(rng.integers(1, 8)), int(rng.integers(1, 9))
    a, pk = _random_split(rng, n, r)
    ctrl = _Ctrl(a, pk)
    y, p = rng.normal(size=(n, 6 * n)) * 10.0 ** rng.integers(-3, 4), rng.normal(size=r)
    w, known, tau, pi = np.full((n, r), np.nan), np.full(n, np.nan), np.full(n, np.nan), \
        np.full(6 * n, np.nan)
    parameter_regressor(y, ctrl, w, known)
    computed_torque(y, ctrl, p, np.full(6 * n, np.nan), tau)
    standard_estimate(ctrl, p, pi)
    ref = _dense(y, a, pk, p)
    for got, want in zip((w, known, tau, pi), ref, strict=True):
        assert np.array_equal(got, want)
    np.testing.assert_allclose(w, y @ a, rtol=1e-12, atol=1e-12 * np.abs(y).max())
    np.testing.assert_allclose(tau, y @ (a @ p + pk), rtol=1e-12, atol=1e-11 * np.abs(y).max())


def test_the_pattern_of_an_all_known_or_all_zero_split():
    a, pk = np.zeros((6, 2)), np.zeros(6)
    a[3, 0], a[5, 1] = 2.0, -1.0
    rows, ptr, row, val, k_row, k_val = split_pattern(a, pk)
    assert rows.tolist() == [3, 5] and ptr.tolist() == [0, 1, 2]
    assert row.tolist() == [3, 5] and val.tolist() == [2.0, -1.0]
    assert len(k_row) == len(k_val) == 0
    rows, ptr, row, val, k_row, k_val = split_pattern(np.zeros((6, 0)), np.arange(6.0))
    assert rows.tolist() == [1, 2, 3, 4, 5] and ptr.tolist() == [0] and len(row) == 0
    assert k_row.tolist() == [1, 2, 3, 4, 5] and k_val.tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    # unsigned: Numba indexes with them without a run-time wraparound test
    assert rows.dtype == ptr.dtype == row.dtype == k_row.dtype == np.uintp


@pytest.mark.parametrize("scenario", ["paper-5.2", "ur5-payload"])
def test_a_scenario_model_carries_its_split_pattern(scenario):
    model, *_ = prepare(adaptarm.load_scenario(scenario))
    c = model.controller
    rows, ptr, row, val, k_row, k_val = split_pattern(c.a_unknown, c.pi_known)
    assert np.array_equal(c.rows, rows) and np.array_equal(c.a_ptr, ptr)
    assert np.array_equal(c.a_row, row) and np.array_equal(c.a_val, val)
    assert np.array_equal(c.k_row, k_row) and np.array_equal(c.k_val, k_val)
    assert len(c.a_row) == np.count_nonzero(c.a_unknown)
