"""The contract every plant family keeps, checked: Gymnasium's ``check_env`` for plants.

:func:`check_plant` takes any :class:`~adaptarm.plants.Plant` (a compiled family, a
Python one, a user's own) and its true standard parameters, and checks at random
states what the loop relies on, each against an independent computation:

- **a fresh workspace**: :meth:`~adaptarm.plants.Plant.workspace` gives a new object
  each call (a family may keep a memo in it), and a workspace used at another state
  gives what a fresh one gives (a memo follows the state);
- **the mass matrix**: M(q) symmetric and positive definite;
- **M is in the regressor**: ``Y(q, 0, 0, e_j) pi - Y(q, 0, 0, 0) pi`` is M's column j,
  for the true parameters and for others (M of the ``pi`` it is given);
- **the regressor is the inverse dynamics**: ``Y(q, qd, qd, qdd) pi`` gives back the
  torque whose acceleration forward dynamics said was ``qdd``;
- **the hold is the motion**: :func:`adaptarm.plants.integrate` (the family's own
  ``hold_torque``, error-controlled) agrees with SciPy's DOP853 on the family's
  forward dynamics over one period (allowing for DOP853's own error, estimated from a
  second solve at a tolerance ten times tighter).

A non-finite value is a problem, and so is an exception a method raises: each is one
line, and the check goes on. It returns the problems (an empty list: the plant keeps
the contract); ``tests/test_plant_contract.py`` runs it over every family, and on
plants broken on purpose, one way each.

Not checked: the ``qd_r`` slot of the regressor (Slotine and Li's reference rate) and
the acceleration a hold writes at its end.
"""

from __future__ import annotations

import numbers

import numpy as np

from adaptarm.plants import acceleration, integrate

__all__ = ["check_plant"]


def _off(a, b, scale: float) -> float:
    """The largest difference of ``a`` and ``b`` over ``scale``; inf where not finite."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return np.inf
    return float(np.max(np.abs(a - b), initial=0.0)) / scale


def _said(off: float, of: str = "") -> str:
    """How far off: ``"off by 1.2e-05 of it"``, or ``"not finite"``."""
    return "not finite" if not np.isfinite(off) else f"off by {off:.1e}{of}"


def _arguments(pi, n_joints, seed, states, period, tol, q_range) -> list[str]:
    """The arguments' problems, one line each (checked before any work)."""
    out = []
    if pi.ndim != 1 or pi.size == 0 or not np.all(np.isfinite(pi)):
        out.append(f"pi: shape {pi.shape}; allowed: a vector of finite parameters")
    for name, value, low in (("n_joints", n_joints, 1), ("seed", seed, 0),
                             ("states", states, 1)):
        if value is not None and (isinstance(value, bool) or not isinstance(
                value, numbers.Integral) or value < low):
            out.append(f"{name}: {value!r}; allowed: an integer >= {low}")
    for name, value in (("period", period), ("tol", tol)):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
                not np.isfinite(value) or value <= 0:
            out.append(f"{name}: {value!r}; allowed: a finite number > 0")
    lo, hi = (np.asarray(v, float) for v in q_range)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo < hi)):
        out.append(f"q_range: {q_range!r}; allowed: finite lows below their highs [rad]")
    return out


def check_plant(plant, pi, *, n_joints: int | None = None, seed: int = 0, states: int = 4,
                period: float = 1e-3, tol: float = 1e-7, q_range=None) -> list[str]:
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
        How many random states: q uniform in ``q_range``, qd normal (1 rad/s), tau
        normal (5 N m).
    period : float
        The period of the hold checked [s].
    tol : float
        The largest difference allowed, relative to the size of what is compared (the
        torques for the regressor, M's largest entry, the state for the hold).
    q_range : (low, high), optional
        The angles the states are drawn in [rad], scalars or (n,) arrays. None: within
        the joint limits of a plant that enforces them (MuJoCo's: its model's limited
        joints' ranges), else [-pi, pi].

    Returns
    -------
    list of str
        Empty when the plant keeps the contract.

    Raises
    ------
    ValueError
        An argument out of its range (one line naming it), or a plant whose joint count
        cannot be read.
    """
    pi = np.asarray(pi, float)
    problems = _arguments(pi, n_joints, seed, states, period, tol,
                          q_range if q_range is not None else (-np.pi, np.pi))
    if problems:
        raise ValueError("; ".join(problems))
    n = n_joints or _joints(plant)
    if q_range is None:
        q_range = _enforced_limits(plant, n)
    try:
        a, b = plant.workspace(), plant.workspace()
        if a is not None and a is b:
            problems.append("workspace: the same object twice; allowed: a new one each call")
    except Exception as exc:  # noqa: BLE001 - reported, as every method's
        return [f"workspace: raised {type(exc).__name__}: {exc}"]
    rng = np.random.default_rng(seed)
    lo, hi = (np.broadcast_to(np.asarray(v, float), (n,)) for v in q_range)
    used = plant.workspace()  # one workspace through every state: its memo must follow
    for k in range(states):
        q, qd, tau = rng.uniform(lo, hi), rng.normal(0.0, 1.0, n), rng.normal(0.0, 5.0, n)
        scaled = pi * (1.0 + 0.5 * rng.uniform(0.0, 1.0, pi.shape))
        for check in (_mass, _inverse, _memo, _hold):
            try:
                line = check(plant, pi, scaled, q, qd, tau, n, tol, period, used)
            except Exception as exc:  # noqa: BLE001 - a method failing is a problem too
                line = f"{_CHECKED[check.__name__]} raised {type(exc).__name__}: {exc}"
            if line:
                problems.append(f"state {k}: {line}")
    return problems


#: What each check calls, as its problem line names it when a call raises.
_CHECKED = {"_mass": "M(q) or its regressor columns", "_inverse": "the forward dynamics or "
            "the regressor", "_memo": "the regressor", "_hold": "the hold"}


def _regressor(plant, s: int, q, qd, qd_r, qdd, ws=None) -> np.ndarray:
    y = np.zeros((q.shape[0], s))
    plant.regressor(q, qd, qd_r, qdd, plant.workspace() if ws is None else ws, y)
    return y


def _mass(plant, pi, scaled, q, qd, tau, n, tol, period, used) -> str | None:
    """M(q): symmetric, positive definite, and the regressor's for any parameters."""
    for which, p in (("the true parameters", pi), ("other parameters", scaled)):
        m = np.zeros((n, n))
        plant.mass_matrix(p, q, plant.workspace(), m)
        big = max(float(np.abs(m).max(initial=0.0)), 1e-300) if np.all(np.isfinite(m)) \
            else 1.0
        if which == "the true parameters":
            if _off(m, m.T, big) > tol:
                return f"M(q) not symmetric ({_said(_off(m, m.T, big), ' of its largest entry')})"
            least = float(np.linalg.eigvalsh(m).min())
            if least <= 0.0:
                return f"M(q) not positive definite (least eigenvalue {least:.3e})"
        zero = np.zeros(n)
        still = _regressor(plant, p.shape[0], q, zero, zero, zero) @ p
        cols = np.column_stack([_regressor(plant, p.shape[0], q, zero, zero, e) @ p - still
                                for e in np.eye(n)])
        if _off(cols, m, big) > tol:
            return (f"M(q) of {which} is not the regressor's "
                    f"({_said(_off(cols, m, big), ' of its largest entry')})")
    return None


def _inverse(plant, pi, scaled, q, qd, tau, n, tol, period, used) -> str | None:
    """The regressor: the inverse of forward dynamics."""
    acc = acceleration(plant, pi, q, qd, tau.copy())
    back = _regressor(plant, pi.shape[0], q, qd, qd, acc) @ pi
    off = _off(back, tau, max(float(np.abs(tau).max()), 1.0))
    if off > tol:
        return ("Y(q, qd, qd, qdd) pi is not the torque forward dynamics took "
                f"({_said(off, ' of it')})")
    return None


def _memo(plant, pi, scaled, q, qd, tau, n, tol, period, used) -> str | None:
    """The workspace's memo: a workspace used before gives what a fresh one gives."""
    qdd = np.ones(n)
    fresh = _regressor(plant, pi.shape[0], q, qd, qd, qdd)
    again = _regressor(plant, pi.shape[0], q, qd, qd, qdd, used)
    off = _off(again, fresh, max(float(np.abs(fresh).max()), 1.0))
    if off > tol:
        return f"a workspace used at another state gives another regressor ({_said(off)})"
    return None


def _hold(plant, pi, scaled, q, qd, tau, n, tol, period, used) -> str | None:
    """The hold: the motion of the forward dynamics."""
    from scipy.integrate import solve_ivp

    x0 = np.concatenate([q, qd])
    held = integrate(plant, pi, x0, tau.copy(), period, integrator="auto", rtol=1e-11,
                     atol=1e-13, max_steps=200000)

    def rate(_t, x):
        return np.concatenate([x[n:], acceleration(plant, pi, x[:n], x[n:], tau.copy())])

    ref, finer = (solve_ivp(rate, (0.0, period), x0, method="DOP853", rtol=r,
                            atol=r * 1e-2).y[:, -1] for r in (1e-11, 1e-12))
    size = max(float(np.abs(finer).max()), 1.0)
    off = _off(held, finer, size) - 10.0 * _off(ref, finer, size)  # less the reference's
    if not np.isfinite(off) or off > tol:
        return (f"the hold over {period:g} s is not the motion of the forward dynamics "
                f"({_said(_off(held, finer, size))} from SciPy's DOP853)")
    return None


def _enforced_limits(plant, n: int) -> tuple:
    """The angles a plant's own dynamics allow, within [-pi, pi].

    A MuJoCo model's limited joints' ranges (MuJoCo enforces them); [-pi, pi] for the
    other plants.
    """
    mj = getattr(plant, "mj", None)
    if mj is None or not hasattr(mj, "jnt_range"):
        return (-np.pi, np.pi)
    limited = np.asarray(mj.jnt_limited[:n], bool)
    ranges = np.asarray(mj.jnt_range[:n], float)
    return (np.maximum(np.where(limited, ranges[:, 0], -np.pi), -np.pi),
            np.minimum(np.where(limited, ranges[:, 1], np.pi), np.pi))


def _joints(plant) -> int:
    """The plant's joint count: its ``n``, its link lengths' or its joint axes' count."""
    if isinstance(getattr(plant, "n", None), int):
        return plant.n
    for name in ("lengths", "axis"):
        if getattr(plant, name, None) is not None:
            return len(getattr(plant, name))
    raise ValueError("plant: its joint count is not known; allowed: a plant with an "
                     "attribute n (int), or give check_plant(..., n_joints=N)")
