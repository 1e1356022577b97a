"""The estimator's and the supervisor's loss kernels at the unrolled sizes
(:data:`adaptarm.jit.UNROLLED_N`, ``_R``) give the numbers of the same loops with the sizes
read at run time, bit for bit, compiled and interpreted."""

import numpy as np
import pytest
from numba import njit

from adaptarm.control.estimator import apply_into, apply_sized, gain_into, gain_norm_into, sym_norm
from adaptarm.control.supervisor import is_diagonal, loss, loss_sized
from adaptarm.enums import Norm, Prediction
from adaptarm.jit import UNROLLED_N, UNROLLED_R


def _unrolled(f, w, e_tau, p_hat, c, lam, gamma, norm):
    r, n = f.shape[0], w.shape[0]
    fw, wfw = np.empty((r, n)), np.empty((n, n))
    p_out, f_out = np.empty(r), np.empty((r, r))
    nrm = gain_norm_into(f, w, norm, fw, wfw)  # the constant-size copy at (3, 4)
    apply_into(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out)
    return fw, nrm, p_out, f_out


def _run_time(f, w, e_tau, p_hat, c, lam, gamma, norm, n, r):
    fw, wfw = np.empty((r, n)), np.empty((n, n))
    p_out, f_out = np.empty(r), np.empty((r, r))
    gain_into(f, w, fw, wfw, n, r)  # n, r: arguments, not known when compiled
    nrm = sym_norm(wfw, norm)
    apply_sized(p_hat, f, fw, e_tau, c, lam, gamma, nrm, p_out, f_out, n, r)
    return fw, nrm, p_out, f_out


@pytest.mark.parametrize("norm", [Norm.SPECTRAL, Norm.FROBENIUS])
def test_the_unrolled_estimator_equals_the_run_time_sized_loops(norm):
    unrolled, run_time = njit(cache=False)(_unrolled), njit(cache=False)(_run_time)
    rng = np.random.default_rng(int(norm.value))
    n, r = UNROLLED_N, UNROLLED_R
    for _ in range(200):
        g = rng.normal(size=(r, r)) * 10.0 ** rng.integers(-2, 5)
        f = g @ g.T + np.eye(r)
        w = rng.normal(size=(n, r)) * 10.0 ** rng.integers(-3, 3)
        e_tau, p_hat = rng.normal(size=n), rng.normal(size=r)
        args = (f, w, e_tau, p_hat, 10.0 ** rng.uniform(-2, 6), rng.uniform(0.9, 1.0),
                rng.uniform(0.5, 1.5), norm.value)
        got = unrolled(*args)
        for want in (run_time(*args, n, r), _run_time(*args, n, r), _unrolled(*args)):
            for a, b in zip(got, want, strict=True):
                assert np.array_equal(a, b)
        fw, nrm = got[0], got[1]
        np.testing.assert_allclose(fw, f @ w.T, rtol=1e-12, atol=1e-12 * np.abs(fw).max())
        wfw = w @ f @ w.T
        ref = np.linalg.eigvalsh(wfw)[-1] if norm == Norm.SPECTRAL else np.linalg.norm(wfw)
        assert nrm == pytest.approx(ref, rel=1e-12)


def _loss_unrolled(he, ht, count, n1, n2, qc, qp, dc, dp, pred, period):
    return loss(he, ht, count, n1, n2, 0.7, qc, qp, dc, dp, pred, period,
                np.empty((4, he.shape[1])))


def _loss_run_time(he, ht, count, n1, n2, qc, qp, dc, dp, pred, period, n):
    return loss_sized(he, ht, count, n1, n2, 0.7, qc, qp, dc, dp, pred, period,
                      np.empty((4, he.shape[1])), n)


@pytest.mark.parametrize("pred", [Prediction.PAPER, Prediction.QUADRATIC])
def test_the_unrolled_loss_equals_the_run_time_sized_loops(pred):
    unrolled, run_time = njit(cache=False)(_loss_unrolled), njit(cache=False)(_loss_run_time)
    rng = np.random.default_rng(7 + int(pred.value))
    n = UNROLLED_N
    for _ in range(300):
        he = rng.normal(size=(6, n)) * 10.0 ** rng.integers(-4, 2)
        ht = np.cumsum(rng.uniform(1e-4, 1e-3, 6))
        full = rng.normal(size=(n, n))
        qc = np.diag(rng.uniform(0.1, 2.0, n)) if rng.random() < 0.5 else full @ full.T
        full = rng.normal(size=(n, n))
        qp = np.diag(rng.uniform(0.1, 2.0, n)) if rng.random() < 0.5 else full @ full.T
        args = (he, ht, int(rng.integers(1, 7)), int(rng.integers(0, 6)),
                int(rng.integers(0, 4)), qc, qp, bool(is_diagonal(qc)), bool(is_diagonal(qp)),
                int(pred.value), float(rng.uniform(5e-4, 7e-4)))
        got = unrolled(*args)
        for want in (run_time(*args, n), _loss_run_time(*args, n), _loss_unrolled(*args)):
            assert got == want
        # the diagonal flag skips exact zeros only: the full sums give the same numbers
        assert unrolled(*args[:7], False, False, *args[9:]) == got
