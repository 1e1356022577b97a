"""Small dense linear algebra of the hot path: a Cholesky solve, a positive-definite test, LU.

Hand-written because LAPACK's call overhead dominates at n <= 7 in the loop; ``n`` is
given rather than read from the shapes so that a compile-time one (``len`` of a
model's length tuple) unrolls the loops. ``tests/test_robots.py`` checks both against
``numpy.linalg``.
"""

from __future__ import annotations

import numpy as np

from adaptarm.jit import inline_kernel


@inline_kernel
def cholesky_solve_inplace(a, b, out, n):
    """Solve ``a x = b`` into ``out`` for a small symmetric positive definite ``a``.

    ``b`` and ``out`` may be the same array (the solves read each entry of ``b``
    before writing it). ``a`` (n, n) is overwritten by its Cholesky factor; one not
    positive definite gives NaN.
    """
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= a[j, k] * a[j, k]
        if not d > 0.0:
            out[:] = np.nan
            return
        ljj = np.sqrt(d)
        a[j, j] = ljj
        for i in range(j + 1, n):
            v = a[i, j]
            for k in range(j):
                v -= a[i, k] * a[j, k]
            a[i, j] = v / ljj
    for i in range(n):
        v = b[i]
        for k in range(i):
            v -= a[i, k] * out[k]
        out[i] = v / a[i, i]
    for i in range(n - 1, -1, -1):
        v = out[i]
        for k in range(i + 1, n):
            v -= a[k, i] * out[k]
        out[i] = v / a[i, i]


@inline_kernel
def positive_definite_inplace(a, n):
    """Whether the small symmetric ``a`` (n, n) is positive definite (and finite).

    Its LDL^T factorization (no square roots, no solve: the test only): every pivot
    finite and > 0. ``a`` is overwritten (L below the diagonal, L D above it). The
    pivots are Cholesky's squared, so this and :func:`cholesky_solve_inplace`'s NaN
    agree but within rounding of a zero pivot; about a third of its cost at n = 3.
    NaN or inf in ``a`` gives False.
    """
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= a[j, k] * a[k, j]
        if not (0.0 < d < np.inf):
            return False
        for i in range(j + 1, n):
            e = a[i, j]
            for k in range(j):
                e -= a[i, k] * a[k, j]
            a[j, i] = e
            a[i, j] = e / d
    return True


@inline_kernel
def lu_factor(a, pivot, n):
    """LU factorization of ``a`` (n, n) in place, partial pivoting; rows swapped in ``pivot``.

    ``pivot[k]`` (floats) is the row exchanged with row k. A zero pivot leaves inf/NaN
    in the solve (a Rosenbrock step is then rejected: ``steppers.finite_step``).
    """
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        pivot[k] = p
        if p != k:
            for j in range(n):
                t = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = t
        d = a[k, k]
        for i in range(k + 1, n):
            a[i, k] /= d
            f = a[i, k]
            for j in range(k + 1, n):
                a[i, j] -= f * a[k, j]


@inline_kernel
def lu_solve(lu, pivot, b, n):
    """Solve ``A x = b`` in place with :func:`lu_factor`'s factors."""
    for k in range(n):
        p = int(pivot[k])
        if p != k:
            t = b[k]
            b[k] = b[p]
            b[p] = t
    for i in range(n):
        v = b[i]
        for j in range(i):
            v -= lu[i, j] * b[j]
        b[i] = v
    for i in range(n - 1, -1, -1):
        v = b[i]
        for j in range(i + 1, n):
            v -= lu[i, j] * b[j]
        b[i] = v / lu[i, i]
