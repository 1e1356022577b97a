"""References given as data: waypoints, a file, a Fourier series.

The loop evaluates a reference from arrays, not a closure
(:class:`~adaptarm.structures.TrajectoryModel`, :func:`adaptarm.trajectories.reference_into`):

- **piecewise** (``waypoints``, ``file``): break times ``breaks`` (m + 1,) [s] and
  coefficients ``coeffs`` (m, n, 6), ascending powers of the local time
  ``t - breaks[j]`` on segment j; the first point held before ``breaks[0]``, the last
  after ``breaks[m]``.
- **fourier**: ``omega`` = 2 pi f [rad/s], ``a``, ``b`` (n, H) [rad/s], ``offset`` (n,)
  [rad] (Swevers et al. 1997): ``q_i = offset_i + sum_l a_il / (omega l) sin(omega l t)
  - b_il / (omega l) cos(omega l t)``.

Waypoints are joined by quintic Hermite segments whose rates and accelerations at the
points are those of least integrated squared jerk (:func:`min_jerk`): the quintic spline
of minimum jerk through the points, C4 (the same as SciPy's ``make_interp_spline(k=5)``
with the ends' rate and acceleration given, which a test checks), at rest at both ends.
A file's samples are joined by a not-a-knot cubic spline (rates absent) or by quintic
Hermite segments (rates given: accelerations of minimum jerk, or the file's).

:func:`reference` builds one for a trajectory section (cached by its content and the
file's); :func:`adaptarm.limits.reference_problems` checks it against the joint limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as _field

import numpy as np

from adaptarm.enums import Profile


@dataclass(frozen=True, eq=False)
class Reference:
    """A reference as the loop evaluates it (see the module docstring). Angles [rad].

    Attributes
    ----------
    kind : int
        A :class:`~adaptarm.enums.Profile`.
    start, goal : ndarray, shape (n,)
        The reference at t = 0 and at ``t_f`` (point-to-point: the start and goal;
        piecewise: the first and last points, held before and after).
    rate0 : ndarray, shape (n,)
        The reference rate at t = 0 [rad/s].
    t_f : float
        The move's duration, the last time, or one period [s].
    breaks : ndarray, shape (m + 1,)
    coeffs : ndarray, shape (m, n, 6)
    omega : float
    a, b : ndarray, shape (n, H)
    offset : ndarray, shape (n,)
    """

    kind: int
    start: np.ndarray
    goal: np.ndarray
    rate0: np.ndarray
    t_f: float
    breaks: np.ndarray
    coeffs: np.ndarray
    omega: float = 0.0
    a: np.ndarray = _field(default_factory=lambda: np.zeros((0, 0)))
    b: np.ndarray = _field(default_factory=lambda: np.zeros((0, 0)))
    offset: np.ndarray = _field(default_factory=lambda: np.zeros(0))


def hermite(h, q0, v0, a0, q1, v1, a1) -> np.ndarray:
    """Coefficients (..., 6), ascending, of the quintic with these end values on [0, h]."""
    h = np.asarray(h, float)[..., None] if np.ndim(q0) > np.ndim(h) else np.asarray(h, float)
    dq = q1 - q0
    c3 = (20 * dq - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h**2) / (2 * h**3)
    c4 = (-30 * dq + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h**2) / (2 * h**4)
    c5 = (12 * dq - 6 * (v1 + v0) * h - (a0 - a1) * h**2) / (2 * h**5)
    return np.stack([q0, v0, a0 / 2, c3, c4, c5], axis=-1)


def _jerk_hessian(h: float) -> np.ndarray:
    """(6, 6) Hessian of the integrated squared jerk of :func:`hermite` in (q0 v0 a0 q1 v1 a1)."""
    lin = np.array([[-20 / h**3, -12 / h**2, -3 / h, 20 / h**3, -8 / h**2, 1 / h],
                    [30 / h**4, 16 / h**3, 3 / h**2, -30 / h**4, 14 / h**3, -2 / h**2],
                    [-12 / h**5, -6 / h**4, -1 / h**3, 12 / h**5, -6 / h**4, 1 / h**3]]) / 2
    gram = np.array([[36 * h, 72 * h**2, 120 * h**3],
                     [72 * h**2, 192 * h**3, 360 * h**4],
                     [120 * h**3, 360 * h**4, 720 * h**5]])
    return lin.T @ gram @ lin


def min_jerk(times, q, v=None, a=None, *, rest: bool = True):
    """Rates and accelerations at the knots of least integrated squared jerk.

    Parameters
    ----------
    times : ndarray, shape (K,)
        Increasing knot times [s].
    q : ndarray, shape (K, n)
        Positions at the knots.
    v, a : ndarray, shape (K, n), optional
        Rates and accelerations given at the knots (kept); the others are chosen.
    rest : bool
        The ends at rest: rate (where not given) and acceleration zero at both ends.

    Returns
    -------
    v, a : ndarray, shape (K, n)
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import spsolve

    times, q = np.asarray(times, float), np.asarray(q, float)
    k_n, n = q.shape
    fixed = np.zeros((k_n, 3), bool)
    fixed[:, 0] = True
    values = np.zeros((k_n, 3, n))
    values[:, 0] = q
    if v is not None:
        fixed[:, 1], values[:, 1] = True, v
    if a is not None:
        fixed[:, 2], values[:, 2] = True, a
    if rest:
        fixed[[0, -1], 1:] = True  # rates given stay as given; the accelerations are 0
    rows, cols, vals = [], [], []
    for j, h in enumerate(np.diff(times)):
        idx = np.arange(3 * j, 3 * j + 6)
        hess = _jerk_hessian(h)
        rows.append(np.repeat(idx, 6))
        cols.append(np.tile(idx, 6))
        vals.append(hess.ravel())
    size = 3 * k_n
    big = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                     shape=(size, size)).tocsr()
    fix = fixed.ravel()
    free = np.flatnonzero(~fix)
    z = values.reshape(size, n)
    if free.size:
        h_ff = big[free][:, free]
        rhs = -(big[free][:, np.flatnonzero(fix)] @ z[fix])
        scale = 1 / np.sqrt(h_ff.diagonal())  # Jacobi: rates and accelerations differ by 1/h
        from scipy.sparse import diags

        d = diags(scale)
        sol = spsolve((d @ h_ff @ d).tocsc(), d @ rhs)
        z = z.copy()
        z[free] = (scale[:, None] * sol.reshape(free.size, n))
    z = z.reshape(k_n, 3, n)
    return z[:, 1], z[:, 2]


def piecewise(times, q, v=None, a=None, *, rest: bool, kind: int) -> Reference:
    """A :class:`Reference` through ``q`` at ``times`` (quintic Hermite, :func:`min_jerk`)."""
    times = np.asarray(times, float)
    v, a = min_jerk(times, q, v, a, rest=rest)
    h = np.diff(times)
    coeffs = hermite(h[:, None], q[:-1], v[:-1], a[:-1], q[1:], v[1:], a[1:])
    return _piecewise(kind, times, coeffs, q[0], q[-1], v[0])


def cubic_spline(times, q, *, kind: int) -> Reference:
    """A :class:`Reference` by SciPy's not-a-knot cubic spline through ``q`` at ``times``."""
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(times, q, bc_type="not-a-knot")
    coeffs = np.zeros((len(times) - 1, q.shape[1], 6))
    coeffs[..., :4] = np.moveaxis(spline.c[::-1], 0, -1)
    return _piecewise(kind, np.asarray(times, float), coeffs, np.asarray(q[0], float),
                      np.asarray(q[-1], float), spline(times[0], 1))


def _piecewise(kind, times, coeffs, first, last, rate0) -> Reference:
    rate0 = rate0 if times[0] == 0 else np.zeros_like(first)  # held before its first time
    return Reference(kind=kind, start=np.array(first, float), goal=np.array(last, float),
                     rate0=np.array(rate0, float), t_f=float(times[-1]),
                     breaks=np.ascontiguousarray(times), coeffs=np.ascontiguousarray(coeffs))


def fourier(base_frequency: float, a, b, offset) -> Reference:
    """A :class:`Reference` of Swevers' series; ``a``, ``b`` [rad/s] (n, H), offset [rad]."""
    a, b = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(b, float))
    omega = 2 * np.pi * float(base_frequency)
    harmonics = np.arange(1, a.shape[1] + 1)
    q0 = np.asarray(offset, float) - (b / (omega * harmonics)).sum(axis=1)
    return Reference(kind=int(Profile.FOURIER), start=q0, goal=q0.copy(),
                     rate0=a.sum(axis=1), t_f=1.0 / float(base_frequency),
                     breaks=np.zeros(0), coeffs=np.zeros((0, a.shape[0], 6)), omega=omega,
                     a=np.ascontiguousarray(a), b=np.ascontiguousarray(b),
                     offset=np.asarray(offset, float).copy())


def point_to_point(kind: int, start, goal, t_f: float, n: int) -> Reference:
    """The point-to-point move as a :class:`Reference` (angles [rad])."""
    return Reference(kind=kind, start=np.asarray(start, float), goal=np.asarray(goal, float),
                     rate0=np.zeros(n), t_f=float(t_f), breaks=np.zeros(0),
                     coeffs=np.zeros((0, n, 6)))


def reference(tr, n: int) -> Reference:
    """The reference of a trajectory section for an ``n``-joint arm (checked, cached).

    Point-to-point kinds need ``start_deg`` and ``goal_deg`` filled (a resolved config).

    Raises
    ------
    ValueError
        One line naming the field (or the file's row) that cannot make a reference.
    """
    from adaptarm.build import content_key
    from adaptarm.robots.filecache import file_stamp

    key = (content_key(tr), file_stamp(tr.file), n)
    ref = _CACHE.get(key)
    if ref is None:
        ref = _CACHE[key] = _reference(tr, n)
        while len(_CACHE) > 64:
            _CACHE.pop(next(iter(_CACHE)))
    return ref


#: :func:`reference`'s cache: the section's JSON, its file's stamp and n -> Reference.
_CACHE: dict = {}


def _reference(tr, n) -> Reference:
    from adaptarm.values import diagonal

    if tr.point_to_point:
        return point_to_point(Profile.of(tr.kind),
                              np.deg2rad(diagonal(tr.start_deg, n, "trajectory.start_deg")),
                              np.deg2rad(diagonal(tr.goal_deg, n, "trajectory.goal_deg")),
                              tr.t_f, n)
    if tr.kind == "waypoints":
        times, q, v = _waypoints(tr, n)
        with _quiet():
            return piecewise(times, q, v, rest=True, kind=int(Profile.WAYPOINTS))
    if tr.kind == "file":
        from adaptarm.reference_files import read_motion

        if not tr.file:
            raise ValueError("trajectory.file: unset; kind 'file' needs trajectory.file, a "
                             "CSV or .npz path")
        times, q, v, a = read_motion(tr.file, n)
        with _quiet():
            if v is None:
                return cubic_spline(times, q, kind=int(Profile.FILE))
            return piecewise(times, q, v, a, rest=False, kind=int(Profile.FILE))
    with _quiet():
        return _fourier(tr, n)


def _quiet():
    """Overflow and a singular solve silenced while a reference is made.

    :func:`adaptarm.limits.reference_problems` refuses a reference that is not finite.
    """
    import contextlib
    import warnings

    stack = contextlib.ExitStack()
    stack.enter_context(np.errstate(all="ignore"))
    stack.enter_context(warnings.catch_warnings())
    warnings.simplefilter("ignore")
    return stack


def _waypoints(tr, n):
    if tr.times is None or tr.points_deg is None:
        raise ValueError("trajectory.times: kind 'waypoints' needs trajectory.times and "
                         "trajectory.points_deg")
    times = np.asarray(tr.times, float)
    if times.size < 2:
        raise ValueError(f"trajectory.times: {times.size} time(s); allowed: at least 2")
    bad = np.flatnonzero(np.diff(times) <= 0)
    if bad.size:
        raise ValueError(f"trajectory.times: time {bad[0] + 2} ({times[bad[0] + 1]:g} s) is "
                         f"not after time {bad[0] + 1} ({times[bad[0]]:g} s); allowed: "
                         "increasing times")
    if times[0] < 0:
        raise ValueError(f"trajectory.times: the first, {times[0]:g} s; allowed: >= 0")
    rows = {}
    for field in ("points_deg", "velocities_deg_s"):
        value = getattr(tr, field)
        if value is None:
            continue
        if len(value) != times.size:
            raise ValueError(f"trajectory.{field}: {len(value)} rows for {times.size} times; "
                             "allowed: one row per time")
        for i, row in enumerate(value):
            if len(row) != n:
                raise ValueError(f"trajectory.{field}: row {i + 1} has {len(row)} values; "
                                 f"allowed: {n} (one per joint)")
        rows[field] = np.deg2rad(np.asarray(value, float))
    v = rows.get("velocities_deg_s")
    if v is not None:
        for row, name in ((-1, "the last"), (0, "the first")):
            if np.any(v[row] != 0) and (row == -1 or times[0] > 0):
                raise ValueError(f"trajectory.velocities_deg_s: {name} row "
                                 f"{tr.velocities_deg_s[row]}; allowed: zeros (the reference "
                                 f"is held at {name} point, at rest: a rate there would jump)")
    return times, rows["points_deg"], v


def _fourier(tr, n):
    if tr.base_frequency is None or tr.a is None:
        raise ValueError("trajectory.a: kind 'fourier' needs trajectory.base_frequency and "
                         "trajectory.a")
    for field in ("a", "b"):
        value = getattr(tr, field)
        if value is None:
            continue
        if len(value) != n:
            raise ValueError(f"trajectory.{field}: {len(value)} rows; allowed: {n} (one per "
                             "joint)")
        sizes = {len(row) for row in value} | {len(tr.a[0])}
        if len(sizes) != 1 or 0 in sizes:
            raise ValueError(f"trajectory.{field}: rows of {sorted(sizes)} harmonics; "
                             "allowed: one entry per harmonic, the same number (>= 1) on "
                             "every joint and in a and b")
    from adaptarm.values import diagonal

    a = np.deg2rad(np.asarray(tr.a, float))
    b = np.deg2rad(np.asarray(tr.b, float)) if tr.b is not None else np.zeros_like(a)
    offset = np.deg2rad(diagonal(tr.offset_deg if tr.offset_deg is not None else 0.0, n,
                                 "trajectory.offset_deg"))
    return fourier(tr.base_frequency, a, b, offset)


def as_model(ref: Reference, start_acceleration: int = 0):
    """The loop's :class:`~adaptarm.structures.TrajectoryModel` of a :class:`Reference`.

    Its arrays are copies: a run's model shares nothing with the cache or another run.
    """
    from adaptarm.structures import TrajectoryModel

    return TrajectoryModel(int(ref.kind), ref.start.copy(), ref.goal.copy(), float(ref.t_f),
                           int(start_acceleration), ref.breaks.copy(), ref.coeffs.copy(),
                           float(ref.omega), ref.a.copy(), ref.b.copy(), ref.offset.copy())


def sample_reference(ref, times, start_acceleration: int = 0):
    """A :class:`adaptarm.references.Reference` at ``times`` (K,) [s]: q, qd, qdd (K, n)."""
    from adaptarm.trajectories import sample_reference_into

    times = np.ascontiguousarray(times, float)
    n = ref.start.shape[0]
    q, qd, qdd = (np.empty((times.shape[0], n)) for _ in range(3))
    sample_reference_into(as_model(ref, start_acceleration), times, q, qd, qdd)
    return q, qd, qdd
