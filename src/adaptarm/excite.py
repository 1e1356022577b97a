"""Exciting trajectories: a Fourier series that makes the estimator's parameters identifiable.

Swevers, Ganseman, Tukel, De Schutter & Van Brussel (1997): a periodic reference
``q_i(t) = q_i0 + sum_l a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t)`` whose
coefficients minimize the condition number of the regressor stacked over one period
(or maximize ``log det(W^T W)``, D-optimal), within the joints' position, rate and
acceleration limits. Here W is the estimator's own regressor ``W = Y A_U``: the
columns of the parameters the config leaves unknown (``robot.unknown``), the
:func:`adaptarm.control.excitation.stacked_regressor_into` kernel.

Feasible by construction: each joint's part of the series is scaled, after the
optimizer proposes it, to the largest amplitude its limits allow
(:data:`MARGIN` of them, on the grid the run's own check uses:
:func:`adaptarm.limits.check_times`). A limit the arm's description and
``robot.limits`` leave unset is :data:`DEFAULT_RATE_DEG_S` or
:data:`DEFAULT_ACCELERATION_DEG_S2` for the design, said in :attr:`Excitation.notes`.

:func:`design` is what ``adaptarm excite`` runs.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

#: Share of each limit the designed motion may use (the rest: the grid's spacing).
MARGIN = 0.95
#: The design's rate and acceleration limits where the arm has none [deg/s, deg/s^2].
DEFAULT_RATE_DEG_S = 90.0
DEFAULT_ACCELERATION_DEG_S2 = 360.0
#: Offsets stay this far inside finite position limits [rad]; free joints within +-pi.
OFFSET_INSET = 0.1


@dataclass
class Excitation:
    """A designed excitation (angles [rad], rates [rad/s]) and how well it conditions W.

    Attributes
    ----------
    base_frequency : float
        [Hz]; the period is its inverse.
    a, b : ndarray, shape (n, H)
        Sine and cosine coefficients [rad/s].
    offset : ndarray, shape (n,)
        [rad].
    condition : float
        cond(W) stacked over one period at :attr:`points` instants.
    random_condition : float
        The median of the same over :attr:`candidates` random feasible series: random
        coefficients (seeded normal draws) and offsets, scaled by one factor into the
        limits.
    full_range_condition : float
        The median over the same draws with each joint scaled to the full range its
        limits allow (the design's starting points: a stronger baseline).
    own_condition : float
        The same over the config's own reference, sampled over the run's duration.
    criterion : str
        ``"condition"`` or ``"d-optimal"``.
    seconds : float
        Time the design took.
    notes : list of str
        Limits the design assumed, and what the optimizer said.
    """

    base_frequency: float
    a: np.ndarray
    b: np.ndarray
    offset: np.ndarray
    condition: float
    random_condition: float
    full_range_condition: float
    own_condition: float
    criterion: str
    seconds: float
    points: int
    candidates: int
    notes: list = field(default_factory=list)
    #: (n,) the rate and acceleration limits the design kept within [rad/s, rad/s^2]
    rate_limit: np.ndarray = field(default_factory=lambda: np.zeros(0))
    acceleration_limit: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: (candidates, 2): each draw's cond(W), scaled by one factor and joint by joint
    random_conditions: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    def fragment(self) -> str:
        """The ``[trajectory]`` of a config (``adaptarm run --with``), degrees as elsewhere."""
        import tomli_w

        table = {"kind": "fourier", "base_frequency": float(self.base_frequency),
                 "a": np.rad2deg(self.a).tolist(), "b": np.rad2deg(self.b).tolist(),
                 "offset_deg": np.rad2deg(self.offset).tolist()}
        head = (f"# adaptarm excite: cond(W) = {self.condition:.6g} over one period "
                f"({self.criterion}); median of random feasible series "
                f"{self.random_condition:.6g} (each joint to its full range: "
                f"{self.full_range_condition:.6g}); the config's own motion "
                f"{self.own_condition:.6g}\n")
        return head + tomli_w.dumps({"trajectory": table})

    def reference(self):
        """The :class:`adaptarm.references.Reference` of the series."""
        from adaptarm.references import fourier

        return fourier(self.base_frequency, self.a, self.b, self.offset)


class _Problem:
    """The design's objective over x = (a, b, offset) for one config's arm and split."""

    def __init__(self, cfg, harmonics, base_frequency, points, criterion):
        from adaptarm.inputs import build_model
        from adaptarm.limits import CHECK_POINTS, joint_limits

        self.model, rob = build_model(cfg)
        self.n, self.h = rob.n_joints, harmonics
        self.r = self.model.controller.a_unknown.shape[1]
        self.f = base_frequency
        self.criterion = criterion
        lim = joint_limits(rob.arm, cfg.robot.limits, self.n)
        self.notes = []
        self.rate = self._limit(lim.velocity, DEFAULT_RATE_DEG_S, "rate", "deg/s",
                                "velocity_deg_s")
        self.acc = self._limit(lim.acceleration, DEFAULT_ACCELERATION_DEG_S2,
                               "acceleration", "deg/s^2", "acceleration_deg_s2")
        self.lower, self.upper = lim.lower, lim.upper
        lo = np.where(np.isfinite(lim.lower), lim.lower + OFFSET_INSET, -np.pi)
        hi = np.where(np.isfinite(lim.upper), lim.upper - OFFSET_INSET, np.pi)
        mid = 0.5 * (np.where(np.isfinite(lim.lower), lim.lower, 0.0)
                     + np.where(np.isfinite(lim.upper), lim.upper, 0.0))
        free = np.flatnonzero(~(np.isfinite(lim.lower) & np.isfinite(lim.upper))) + 1
        if free.size:
            self.notes.append(f"no position limit on joint(s) {', '.join(map(str, free))}: "
                              "their offsets within +-180 deg, their angles free")
        if self.r <= 1:
            self.notes.append(f"{self.r} unknown parameter(s): cond(W) is 1 (or undefined) "
                              "for any motion that excites it; the design has nothing to "
                              "gain")
        narrow = lo >= hi  # a joint whose range is narrower than the inset: its middle
        self.off_lo, self.off_hi = np.where(narrow, mid, lo), np.where(narrow, mid, hi)
        period = 1.0 / base_frequency
        # the limits on 1,000 instants a period (the run checks 4,001: MARGIN covers the rest)
        self.check_t = np.linspace(0.0, period, min(CHECK_POINTS, 1000))
        self.fit_t = np.linspace(0.0, period, points, endpoint=False)
        self.size = 2 * self.n * self.h + self.n

    def _limit(self, values, default, what, unit, name):
        values = values.copy()
        free = ~np.isfinite(values)
        if free.any():
            values[free] = np.deg2rad(default)
            joints = ", ".join(map(str, np.flatnonzero(free) + 1))
            self.notes.append(f"no {what} limit on joint(s) {joints} in the description or "
                              f"robot.limits.{name}: the design used {default:g} {unit}")
        return values

    def split(self, x):
        nh = self.n * self.h
        a = x[:nh].reshape(self.n, self.h)
        b = x[nh:2 * nh].reshape(self.n, self.h)
        return a, b, np.clip(x[2 * nh:], self.off_lo, self.off_hi)

    def feasible(self, x, *, joint_by_joint: bool = True):
        """``(a, b, offset)`` scaled into the limits.

        Each joint to the largest amplitude its limits allow (``joint_by_joint``), or
        every joint by the smallest of those factors.
        """
        from adaptarm.references import fourier, sample_reference

        a, b, off = self.split(x)
        q, qd, qdd = sample_reference(fourier(self.f, a, b, np.zeros(self.n)), self.check_t)
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.minimum(self.rate / np.abs(qd).max(0), self.acc / np.abs(qdd).max(0))
            top, bottom = q.max(0), q.min(0)
            scale = np.minimum(scale, np.where(top > 0, (self.upper - off) / top, np.inf))
            scale = np.minimum(scale, np.where(bottom < 0, (off - self.lower) / -bottom,
                                               np.inf))
        scale = MARGIN * np.where(np.isfinite(scale), scale, 0.0)
        if not joint_by_joint:
            scale = np.full(self.n, scale.min())
        return a * scale[:, None], b * scale[:, None], off

    def condition(self, ref, times) -> float:
        """cond(W) stacked over the reference at ``times``."""
        sv = self.singular_values(ref, times)
        return float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")

    def singular_values(self, ref, times):
        from adaptarm.control.excitation import stacked_regressor_into
        from adaptarm.references import sample_reference

        q, qd, qdd = sample_reference(ref, times)
        w = np.zeros((len(times) * self.n, self.r))
        stacked_regressor_into(self.model, q, qd, qdd, w)
        return np.linalg.svd(w, compute_uv=False)

    def objective(self, x) -> float:
        from adaptarm.references import fourier

        a, b, off = self.feasible(x)
        sv = self.singular_values(fourier(self.f, a, b, off), self.fit_t)
        if not sv[-1] > 0 or not np.isfinite(sv).all():
            return 1e3
        if self.criterion == "d-optimal":
            return float(-2.0 * np.log(sv).sum() / self.r)
        return float(np.log(sv[0] / sv[-1]))


def design(cfg, *, harmonics: int = 5, base_frequency: float = 0.2, points: int = 100,
           criterion: str = "condition", candidates: int = 64, starts: int = 2,
           max_iterations: int = 60, seed: int = 0) -> Excitation:
    """Design a Fourier excitation for the arm and unknown split of ``cfg``.

    Parameters
    ----------
    cfg : Config
        The arm (``robot``: its limits, its unknowns) and the motion to compare with.
    harmonics : int
        H, harmonics per joint.
    base_frequency : float
        f [Hz]: the period 1 / f.
    points : int
        Instants over one period at which W is stacked.
    criterion : str
        ``"condition"`` (cond(W), Swevers') or ``"d-optimal"`` (``-log det(W^T W)``).
    candidates, starts, max_iterations, seed : int
        Random feasible series drawn (seeded), how many of the best are refined by
        L-BFGS-B, and its iterations each.

    Returns
    -------
    Excitation
    """
    from scipy.optimize import minimize

    from adaptarm.references import fourier, reference

    began = time.perf_counter()
    cfg = cfg.checked().resolved()
    prob = _Problem(cfg, harmonics, base_frequency, points, criterion)
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(candidates):
        x = np.concatenate([rng.normal(size=2 * prob.n * prob.h),
                            rng.uniform(prob.off_lo, prob.off_hi)])
        draws.append((prob.objective(x), x))
    randoms = np.array([[prob.condition(fourier(prob.f, *prob.feasible(x, joint_by_joint=j)),
                                        prob.fit_t) for j in (False, True)]
                        for _, x in draws])
    draws.sort(key=lambda d: d[0])
    bounds = [(None, None)] * (2 * prob.n * prob.h) + list(zip(prob.off_lo, prob.off_hi,
                                                               strict=True))
    best = None
    for value, x0 in draws[:starts]:
        res = minimize(prob.objective, x0, method="L-BFGS-B", bounds=bounds,
                       options={"maxiter": max_iterations})
        got = (res.fun, res.x) if res.fun < value else (value, x0)
        if best is None or got[0] < best[0]:
            best = got
    a, b, off = prob.feasible(best[1])
    ref = fourier(prob.f, a, b, off)
    tr = cfg.trajectory
    own_t = np.linspace(0.0, max(cfg.simulation.duration, tr.t_f), points, endpoint=False)
    own = prob.condition(reference(tr, prob.n), own_t)
    return Excitation(base_frequency=base_frequency, a=a, b=b, offset=off,
                      condition=prob.condition(ref, prob.fit_t),
                      random_condition=float(np.median(randoms[:, 0])),
                      full_range_condition=float(np.median(randoms[:, 1])), own_condition=own,
                      criterion=criterion, seconds=time.perf_counter() - began,
                      points=points, candidates=candidates, notes=prob.notes,
                      rate_limit=prob.rate, acceleration_limit=prob.acc,
                      random_conditions=randoms)
