"""Defaults sized to the robot: a run's start, goal and initial estimate, by one rule.

The config fields whose length depends on the robot, ``trajectory.start_deg``,
``trajectory.goal_deg`` and ``estimator.p0``, are *derived* when unset: once the robot
is built (:func:`adaptarm.build.build_robot`) this module fills them, and
``adaptarm config show`` prints what it filled. The rule:

- **start** (``start_deg``): the model's documented start pose, if it has one (the
  paper's arm, ``paper-3r`` and ``paper-3r-urdf``: [0, 30, 20] deg, section 5);
  otherwise every joint at 0, or at the middle of its limits where 0 lies outside them
  (a URDF's ``<limit>``; continuous joints and planar arms have none).
- **goal** (``goal_deg``): the model's documented goal (the paper's [10, -50, -20]
  deg); otherwise the start plus :data:`GOAL_OFFSET_DEG` on every joint (less on a
  joint whose rate limit the default move would pass: :data:`RATE_SHARE`), minus it
  where plus would pass the joint's upper limit, clipped into the limits.
- **initial estimate** (``p0``, in ``robot.unknown`` order): the model's documented
  initial estimate of a parameter (the paper's arm: m1 = 10, m23 = 5, Izz = 1, v1 = 1,
  section 5), otherwise, on a planar arm, :data:`INITIAL_FACTOR` times its nominal
  value in the model (the links' values, (18)) before ``robot.true_values`` and
  events: 10 % low, so that a planar run has something to learn. Low, because the
  first corrections of estimator (13) then raise the estimate; with the default
  F_0 = 1e4 I and c_0 = 5e6 an estimate starting high, or far off, drives a light
  arm's small inertias negative at once and stops the run (M_hat(q) not positive
  definite; the measurements are in the commit that chose the factor). On a URDF
  arm the nominal value itself (the URDF's inertias: a body's parameters scaled one
  by one need not be a physical body). A payload (``tool_mass``, ``payload_*``,
  ``m_payload``), or any parameter whose nominal value is 0, starts at 0: its truth
  once the payload is picked up is not. A run that starts at the truth and keeps it
  (the UR5's ``tool_mass`` without a payload) says so in its warnings
  (:func:`adaptarm.results.result_of_run`).
- **a planar link's centre of mass and inertia** (``robot.links[].com``,
  ``inertia``): a uniform rod's, ``length / 2`` and ``mass * length^2 / 12``
  (:func:`link_com`, :func:`link_inertia`), so that a link given by its length and
  mass alone is a physical body that its joint moves.

Angles are in degrees; a prismatic joint's "degrees" are its position [m] times
180 / pi, as everywhere in the config (the loop takes ``deg2rad`` of them).
"""

from __future__ import annotations

import numpy as np

#: The goal's offset from the start on every joint when the model documents none [deg].
GOAL_OFFSET_DEG = 20.0
#: The goal's offset is smaller on a joint whose rate limit the default move (a quintic,
#: peak rate 1.875 offset / t_f, in the default t_f = 0.5 s) would pass: at most this
#: share of the limit (a URDF's ``velocity``; a torso's lift joint at 0.035 m/s, say).
RATE_SHARE = 0.9
DEFAULT_T_F, QUINTIC_PEAK = 0.5, 1.875
#: A planar arm's undocumented initial estimate: this times the nominal value.
INITIAL_FACTOR = 0.9


def link_com(link) -> float:
    """A planar link's centre of mass from its joint [m]: ``com``, or ``length / 2``."""
    return link.length / 2 if link.com is None else link.com


def link_inertia(link) -> float:
    """A planar link's inertia about its centre [kg m^2]: ``inertia``, or a rod's.

    A uniform rod's: ``mass * length^2 / 12``.
    """
    return link.mass * link.length * link.length / 12 if link.inertia is None else link.inertia


def _limits_deg(arm) -> tuple[np.ndarray, np.ndarray]:
    n = arm.n_joints
    if not arm.limits:
        return np.full(n, -np.inf), np.full(n, np.inf)
    lim = np.rad2deg(np.array(arm.limits, float).reshape(n, 2))
    return lim[:, 0], lim[:, 1]


def start_pose(arm) -> np.ndarray:
    """The derived start pose [deg], shape (n,) (see the module docstring)."""
    if arm.start_deg:
        return np.array(arm.start_deg, float)
    lo, hi = _limits_deg(arm)
    bounded = np.isfinite(lo) & np.isfinite(hi)
    middle = np.where(bounded, 0.5 * (np.where(bounded, lo, 0.0) + np.where(bounded, hi, 0.0)),
                      np.clip(0.0, lo, hi))
    return np.where((lo <= 0.0) & (0.0 <= hi), 0.0, middle)


def goal_pose(arm, start) -> np.ndarray:
    """The derived goal pose [deg], shape (n,), for the start ``start`` (n,) [deg]."""
    if arm.goal_deg:
        return np.array(arm.goal_deg, float)
    lo, hi = _limits_deg(arm)
    start = np.asarray(start, float)
    offset = np.full(start.shape, GOAL_OFFSET_DEG)
    if arm.velocity_limits:
        rate = np.rad2deg(np.array(arm.velocity_limits, float))
        offset = np.minimum(offset, RATE_SHARE * rate * DEFAULT_T_F / QUINTIC_PEAK)
    up = start + offset
    return np.clip(np.where(up <= hi, up, start - offset), lo, hi)


def initial_estimate(arm, names) -> np.ndarray:
    """The derived initial estimate of the parameters ``names``, shape (r,) [SI].

    ``arm`` is the model as read (before ``robot.true_values``).
    """
    from adaptarm.robots.model import ArmModel

    documented = dict(arm.initial)
    values = arm.values()
    factor = INITIAL_FACTOR if isinstance(arm, ArmModel) else 1.0
    return np.array([documented.get(name, factor * values[name]) for name in names], float)
