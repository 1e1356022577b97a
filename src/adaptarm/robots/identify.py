"""Identifiable (base) parameters of an unknown split: QR with column pivoting.

Method. Stack the unknown part of the regressor, ``W_i = Y(q_i, qd_i, qdd_i) A_U``, at
``samples`` random states (angles uniform in [-pi, pi], rates and accelerations
standard normal, a fixed seed), scale each column to unit norm, and factor
``W P = Q R`` with column pivoting (``scipy.linalg.qr``). The numerical rank ``b`` is
the number of ``|R_ii| > rtol |R_00|``; the first ``b`` pivoted columns are
independent (``B``), the others (``D``) are combinations of them,
``W_D = W_B K`` with ``K = R_11^-1 R_12`` (unscaled). Then ``W p = W_B (p_B + K p_D)``
for every p, so the base parameters are ``p_base = p_B + K p_D`` and their columns
``A_U[:, B]``. A column of zeros (a parameter that never moves a torque) is dependent
with ``K = 0``: it drops out. Entries of K below ``rtol`` (relative) are rounding noise
and set to 0. For the paper's planar arm this gives the textbook regrouping, e.g.
``Izz1 + l1^2 (m2 + m3)`` and ``mx1 + l1 (m2 + m3)``.

Check. On as many fresh states (another seed) the reduced model must reproduce the
torques: ``max |W p - W_B p_base| <= check_tol * max |W p|`` for random p; otherwise
:func:`base_parameters` raises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg


@dataclass(frozen=True)
class BaseReduction:
    """How an unknown split reduces to its base parameters.

    Attributes
    ----------
    full_names : tuple of str
        The unknown parameters, in estimator order (length r).
    independent : ndarray of int, shape (b,)
        Indices (into ``full_names``) of the base columns, in increasing order.
    dependent : ndarray of int, shape (r - b,)
        Indices of the parameters folded into the base ones.
    combination : ndarray, shape (b, r - b)
        ``K``: ``p_base = p[independent] + K @ p[dependent]``.
    residual : float
        The check's largest relative torque error.
    """

    full_names: tuple[str, ...]
    independent: np.ndarray
    dependent: np.ndarray
    combination: np.ndarray
    residual: float

    @property
    def names(self) -> tuple[str, ...]:
        """Base parameter names: the independent parameter's name, ``+`` if it absorbs others."""
        out = []
        for row, i in enumerate(self.independent):
            folded = np.any(np.abs(self.combination[row]) > 0)
            out.append(self.full_names[i] + ("+" if folded else ""))
        return tuple(out)

    def reduce(self, p) -> np.ndarray:
        """Base values of a full vector ``p`` (r,): ``p_B + K p_D``, shape (b,)."""
        p = np.asarray(p, float)
        return p[self.independent] + self.combination @ p[self.dependent]

    def describe(self) -> list[str]:
        """One line per base parameter: its combination of the named parameters."""
        lines = []
        for row, (name, i) in enumerate(zip(self.names, self.independent, strict=True)):
            terms = [self.full_names[i]]
            for col, j in enumerate(self.dependent):
                k = self.combination[row, col]
                if k != 0.0:
                    terms.append(f"{k:+.6g} {self.full_names[j]}")
            lines.append(f"{name} = " + " ".join(terms))
        dropped = [self.full_names[j] for col, j in enumerate(self.dependent)
                   if not np.any(self.combination[:, col] != 0.0)]
        if dropped:
            lines.append("not identifiable (no effect on the torques): " + ", ".join(dropped))
        return lines


def _states(n: int, samples: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        yield (rng.uniform(-np.pi, np.pi, n), rng.standard_normal(n), rng.standard_normal(n))


def base_parameters(regressor, a_unknown, names, *, n_joints: int, samples: int = 60,
                    seed: int = 0, rtol: float = 1e-9, check_tol: float = 1e-9,
                    zero_tol: float = 1e-12) -> BaseReduction:
    """Reduce an unknown split to identifiable parameters (see the module docstring).

    Parameters
    ----------
    regressor : callable
        ``regressor(q, qd, qdd)`` returns the standard regressor Y, shape (n, s).
    a_unknown : ndarray, shape (s, r)
        Columns of the unknown parameters.
    names : sequence of str
        Their names (length r).
    n_joints : int
        n.
    samples : int
        Random states stacked (``samples * n >= r`` rows are needed).
    seed : int
        Seed of the states; the check uses ``seed + 1``.
    rtol : float
        Rank threshold on the pivoted ``|R_ii| / |R_00|`` of the unit-norm columns.
    check_tol : float
        Allowed relative torque error of the reduced model.
    zero_tol : float
        Columns with a norm below ``zero_tol`` times the largest are zero (dropped).

    Raises
    ------
    ValueError
        If no column moves a torque, or the reduced model fails the check.
    """
    a_unknown = np.asarray(a_unknown, float)
    r = a_unknown.shape[1]
    if samples * n_joints < r:
        raise ValueError(f"samples: {samples}; allowed: >= {int(np.ceil(r / n_joints))} "
                         f"(samples * n_joints >= {r} unknowns)")
    w = np.vstack([regressor(q, qd, qdd) @ a_unknown
                   for q, qd, qdd in _states(n_joints, samples, seed)])
    norms = np.linalg.norm(w, axis=0)
    if not np.any(norms > 0):
        raise ValueError(f"robot.unknown: {list(names)} move no torque; nothing to estimate")
    live = np.flatnonzero(norms > zero_tol * norms.max())
    _, rr, piv = scipy.linalg.qr(w[:, live] / norms[live], mode="economic", pivoting=True)
    diag = np.abs(np.diag(rr))
    rank = int(np.sum(diag > rtol * diag[0]))
    ind_local, dep_local = piv[:rank], piv[rank:]
    k_scaled = scipy.linalg.solve_triangular(rr[:rank, :rank], rr[:rank, rank:])
    # unscale: W_D = W_B K with K_ij = k_scaled_ij * |w_D_j| / |w_B_i|
    k_full = k_scaled * norms[live][dep_local][None, :] / norms[live][ind_local][:, None]
    independent = live[ind_local]
    dependent_live = live[dep_local]
    dead = np.setdiff1d(np.arange(r), live)
    order = np.argsort(independent)
    independent = independent[order]
    k_full = k_full[order]
    dependent = np.concatenate([dependent_live, dead]).astype(int)
    combination = np.hstack([k_full, np.zeros((rank, dead.size))])
    d_order = np.argsort(dependent)
    dependent, combination = dependent[d_order], combination[:, d_order]
    # rounding noise of the factorization (1e-17 where the exact entry is 0): dropped,
    # so the combinations read as the textbook regrouping; the check below still runs
    if combination.size:
        combination[np.abs(combination) < rtol * max(1.0, np.abs(combination).max())] = 0.0
    red = BaseReduction(tuple(names), independent, dependent, combination, 0.0)
    # check on fresh states: the reduced model reproduces the torques of random p
    rng = np.random.default_rng(seed + 1)
    worst = 0.0
    for q, qd, qdd in _states(n_joints, samples, seed + 1):
        p = rng.standard_normal(r)
        wq = regressor(q, qd, qdd) @ a_unknown
        full = wq @ p
        reduced = wq[:, independent] @ red.reduce(p)
        scale = max(np.max(np.abs(full)), 1e-300)
        worst = max(worst, float(np.max(np.abs(full - reduced)) / scale))
    if worst > check_tol:
        raise ValueError(f"robot.base_parameters: the reduced model misses the torques by "
                         f"{worst:.3g} (relative; allowed {check_tol:g}); the regressor "
                         f"is ill-conditioned at rtol = {rtol:g}")
    return BaseReduction(tuple(names), independent, dependent, combination, worst)
