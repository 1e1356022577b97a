"""Settings values to arrays: a scalar, a diagonal or a matrix; the definiteness check.

Every error names the config field it concerns.
"""

from __future__ import annotations

import functools

import numpy as np


def check_definite(field: str, mat: np.ndarray, *, strict: bool) -> None:
    """Check a settings matrix; raise a ValueError naming ``field`` if it fails.

    It must be finite, symmetric (``numpy.allclose`` to its transpose), and positive
    definite (``strict``) or semidefinite. The verdict of a matrix is cached: a sweep's
    load validates the same matrices once per axis value.
    """
    mat = np.asarray(mat, dtype=float)
    problem = _definiteness(mat.tobytes(), mat.shape, strict)
    if problem:
        raise ValueError(f"{field}: {problem}")


@functools.lru_cache(maxsize=256)
def _definiteness(data: bytes, shape: tuple, strict: bool) -> str:
    """What is wrong with the matrix ``data`` (empty if nothing); see check_definite."""
    mat = np.frombuffer(data, dtype=float).reshape(shape)
    if not np.all(np.isfinite(mat)):
        return "values must be finite"
    try:
        ok = np.allclose(mat, mat.T) and (
            np.linalg.eigvalsh(0.5 * (mat + mat.T)).min() > (0 if strict else -1e-12))
    except (np.linalg.LinAlgError, FloatingPointError, ValueError):
        ok = False
    kind = "positive definite" if strict else "positive semidefinite"
    return "" if ok else f"must be a symmetric {kind} matrix of usable size"


def initial_gain(f0, r: int) -> np.ndarray:
    """``F_0`` as an (r, r) array (see :func:`square_matrix`)."""
    return square_matrix(f0, r, "estimator.f0")


def _array(value, field: str, allowed: str) -> np.ndarray:
    """``value`` as a float array; a ragged or non-numeric nesting is refused by name."""
    try:
        return np.asarray(value, dtype=float)
    except (ValueError, TypeError):
        raise ValueError(f"{field}: {value!r} is not a scalar, a list or a list of equal-"
                         f"length lists of numbers; allowed: {allowed}") from None


def diagonal(g, n: int, field: str = "gain") -> np.ndarray:
    """A diagonal gain as an (n,) array from a scalar or a list.

    Raises
    ------
    ValueError
        Naming ``field``, if a list does not have ``n`` entries or is ragged.
    """
    arr = _array(g, field, f"a scalar or {n} values")
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape == (n,):
        return arr.copy()
    what = f"{len(arr)} values" if arr.ndim == 1 else f"shape {arr.shape}"
    raise ValueError(f"{field}: {what}; allowed: a scalar or {n} values")


def square_matrix(value, n: int, field: str) -> np.ndarray:
    """An (n, n) array from a scalar (times I), a diagonal (n,) or a full (n, n) matrix.

    Raises
    ------
    ValueError
        Naming ``field``, if the shape fits none of these (or the lists are ragged).
    """
    arr = _array(value, field, f"scalar, ({n},) or ({n}, {n})")
    if arr.ndim == 0:
        return float(arr) * np.eye(n)
    if arr.shape == (n,):
        return np.diag(arr)
    if arr.shape == (n, n):
        return arr.copy()
    raise ValueError(f"{field}: shape {arr.shape}; allowed: scalar, ({n},) or ({n}, {n})")
