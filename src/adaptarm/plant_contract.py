"""The contract every plant family keeps, checked: Gymnasium's ``check_env`` for plants.

:func:`check_plant` takes any :class:`~adaptarm.plants.Plant` (a compiled family, a
Python one, a user's own) and its true standard parameters, and checks at random
states what the loop relies on, each against an independent computation:

- **a fresh workspace**: :meth:`~adaptarm.plants.Plant.workspace` gives a new object
  each call (a family may keep a memo in it);
- **the mass matrix**: M(q) symmetric and positive definite;
- **the regressor is the inverse dynamics**: ``Y(q, qd, qd, qdd) pi`` gives back the
  torque whose acceleration forward dynamics said was ``qdd``;
- **M is in the regressor**: ``Y(q, 0, 0, e_j) pi - Y(q, 0, 0, 0) pi`` is M's column j;
- **the hold is the motion**: :func:`adaptarm.plants.integrate` (the family's own
  ``hold_torque``, error-controlled) agrees with SciPy's DOP853 at rtol 1e-11 on the
  family's forward dynamics over one period.

It returns the problems, one line each (an empty list: the plant keeps the
contract); ``tests/test_plant_contract.py`` runs it over every family, and on
plants broken on purpose, one way each.
"""

from __future__ import annotations

import numpy as np

__all__ = ["check_plant"]


def _states(rng, n: int, count: int):
    for _ in range(count):
        yield rng.uniform(-np.pi, np.pi, n), rng.normal(0.0, 1.0, n), rng.normal(0.0, 5.0, n)


def _regressor(plant, s: int, q, qd, qd_r, qdd) -> np.ndarray:
    y = np.zeros((q.shape[0], s))
    plant.regressor(q, qd, qd_r, qdd, plant.workspace(), y)
    return y


def _off(a, b, scale: float) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b)))) / scale


def check_plant(plant, pi, *, n_joints: int | None = None, seed: int = 0, states: int = 4,
                period: float = 1e-3, tol: float = 1e-7) -> list[str]:
    """The ways ``plant`` breaks the plant contract (the module docstring), one line each.

    Parameters
    ----------
    plant : Plant
        The plant (``model.plant`` of :func:`adaptarm.inputs.prepare`, or one's own).
    pi : array_like, shape (s,)
        Its true standard parameters (``data.plant.pi``).
    n_joints : int, optional
        Its joint count; read from the plant where None (``n``, its link lengths or
        joint axes).
    seed : int
        The random states' seed (the check is deterministic).
    states : int
        How many random states (q uniform in [-pi, pi] rad, qd and tau normal).
    period : float
        The period of the hold checked [s].
    tol : float
        The largest difference allowed, relative to the size of what is compared (the
        torques for the regressor, M's largest entry, the state for the hold).

    Returns
    -------
    list of str
        Empty when the plant keeps the contract.
    """
    from scipy.integrate import solve_ivp

    from adaptarm.plants import acceleration, integrate

    pi = np.asarray(pi, float)
    s, n = pi.shape[0], n_joints or _joints(plant)
    problems = []
    a, b = plant.workspace(), plant.workspace()
    if a is not None and a is b:
        problems.append("workspace: the same object twice; allowed: a new one each call")
    rng = np.random.default_rng(seed)
    for k, (q, qd, tau) in enumerate(_states(rng, n, states)):
        m = np.zeros((n, n))
        plant.mass_matrix(pi, q, plant.workspace(), m)
        big = max(float(np.abs(m).max()), 1e-300)
        if _off(m, m.T, big) > tol:
            problems.append(f"state {k}: M(q) not symmetric (off by {_off(m, m.T, big):.1e} "
                            "of its largest entry)")
        elif np.linalg.eigvalsh(m).min() <= 0.0:
            problems.append(f"state {k}: M(q) not positive definite (least eigenvalue "
                            f"{np.linalg.eigvalsh(m).min():.3e})")
        acc = acceleration(plant, pi, q, qd, tau)
        back = _regressor(plant, s, q, qd, qd, acc) @ pi
        scale = max(float(np.abs(tau).max()), 1.0)
        if not np.all(np.isfinite(acc)) or _off(back, tau, scale) > tol:
            problems.append(f"state {k}: Y(q, qd, qd, qdd) pi is not the torque forward "
                            f"dynamics took (off by {_off(back, tau, scale):.1e} of it)")
        zero, still = np.zeros(n), _regressor(plant, s, q, np.zeros(n), np.zeros(n),
                                              np.zeros(n)) @ pi
        cols = np.column_stack([_regressor(plant, s, q, zero, zero, e) @ pi - still
                                for e in np.eye(n)])
        if _off(cols, m, big) > tol:
            problems.append(f"state {k}: M(q) is not the regressor's (off by "
                            f"{_off(cols, m, big):.1e} of its largest entry)")
        x0 = np.concatenate([q, qd])
        held = integrate(plant, pi, x0, tau, period, integrator="auto", rtol=1e-11,
                         atol=1e-13, max_steps=200000)

        def rate(_t, x, tau=tau):
            return np.concatenate([x[n:], acceleration(plant, pi, x[:n], x[n:], tau)])

        ref = solve_ivp(rate, (0.0, period), x0, method="DOP853", rtol=1e-11,
                        atol=1e-13).y[:, -1]
        size = max(float(np.abs(ref).max()), 1.0)
        if _off(held, ref, size) > tol:
            problems.append(f"state {k}: the hold over {period:g} s is not the motion of the "
                            f"forward dynamics (off by {_off(held, ref, size):.1e} from "
                            "SciPy's DOP853)")
    return problems


def _joints(plant) -> int:
    """The plant's joint count: its ``n``, its link lengths' or its joint axes' count."""
    if isinstance(getattr(plant, "n", None), int):
        return plant.n
    for name in ("lengths", "axis"):
        if getattr(plant, name, None) is not None:
            return len(getattr(plant, name))
    raise ValueError("plant: its joint count is not known; allowed: a plant with an "
                     "attribute n (int), or give check_plant(..., n_joints=N)")
