"""Degenerate planar arms: a joint motion that moves no mass and no inertia.

A planar arm's kinetic energy is ``T = 1/2 qd^T M(q) qd``, the sum of its links'. Link
``k`` carries a mass ``m_k`` with its centre at ``c_k`` along the link and an inertia
``I_k`` about that centre; by what it can hold still, it is

- *full* (``m_k > 0``, ``I_k > 0``): it has energy unless it is at rest;
- a *point mass* (``m_k > 0``, ``I_k = 0``): unless its centre is at rest;
- a *rotor* (``m_k = 0``, ``I_k > 0``): unless it does not turn;
- *nothing* (``m_k = 0``, ``I_k = 0``): never.

``M(q)`` is singular at ``q`` exactly when some ``qd != 0`` gives ``T = 0``. In the links'
absolute angular velocities ``w_k = qd_1 + ... + qd_k`` (``qd_k = w_k - w_{k-1}``) a full
link or rotor asks ``w_k = 0``, and each mass centre asks that its velocity, the sum
of ``w_i`` times the perpendicular of the chain's segments from the base to it, be 0.
Between two consecutive mass centres (the base first) the segments are: the rest of
the first centre's link (length ``l - c``), the whole of each link between them, and
the second's link up to its centre (``c``); a point mass's ``w`` enters the segment
before its centre (times ``c``) and the one after it (times ``l - c``). At the
straight pose ``q = 0`` every segment is in line and each condition is one equation;
elsewhere it is a plane vector's two, which never allow more. Solving these
equations link by link gives the rule (and with it: ``M(q)`` is singular at some ``q``
exactly when ``M(0)`` is, and then wherever the links involved are in line). ``M(q)``
is singular somewhere exactly when

1. a link that is nothing has no mass centre beyond it (its ``w`` is free: it turns,
   the links after it keeping their orientation, at every pose);
2. two links that are nothing have no mass centre between them (in line they turn
   against each other); or
3. a run of consecutive point masses (no full link among them) starts *loose* --
   its first mass at its joint (``c = 0``), or a link that is nothing between it and
   the mass before -- and ends loose: its last mass at its link's tip (``c = l``), a
   link that is nothing between it and the next mass, or no mass beyond it. The
   paper's arm (two point masses at their links' tips, then a rotor) starts tight;
   the issue's minimal 2-link arm of masses at their joints is loose at both ends.

:func:`singular_motions` finds each case (the smallest run of case 3) with a motion
``qd`` at ``q = 0`` whose kinetic energy is 0; tests check it against the package's
mass matrix and the rule against ``M(q)`` at random poses. Zeros are exact, up to
rounding of the standard parameters (:data:`ROUNDING`); an arm the rule passes whose
``M(0)`` is nonetheless singular to working precision (a mass of 1e-300 kg, say) is
found by :func:`ill_conditioned` (:data:`COND_LIMIT`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Relative size under which a computed inertia about a mass centre, or a centre's
#: distance from its link's tip, is rounding (of the standard parameters) for a zero.
ROUNDING = 1e-12
#: Condition number of ``M(0)`` above which an arm is singular to working precision.
COND_LIMIT = 1e12


@dataclass(frozen=True)
class Motion:
    """A motion with no kinetic energy: where ``M(q)`` is singular, and why.

    Attributes
    ----------
    link : int
        The link (0-based) whose ``field`` the problem is reported on.
    field : str
        ``"inertia"``, ``"com"`` or ``"mass"``.
    value : float
        That field's value (an inertia about the mass centre; 0 where it is rounding).
    why : str
        What makes it degenerate, in words, after the value (no field name).
    allowed : str
        What would not be.
    qd : ndarray, shape (n,)
        Joint velocities at ``q = 0`` with no kinetic energy (the smallest eigenvector
        of ``M(0)`` for :func:`ill_conditioned`).
    """

    link: int
    field: str
    value: float
    why: str
    allowed: str
    qd: np.ndarray


def straight_mass_matrix(arm) -> np.ndarray:
    """``M(0)`` of a planar arm (every link along ``x``), shape (n, n), in NumPy.

    The closed form of :func:`adaptarm.robots.planar.mass_matrix_ws` at ``q = 0``.
    """
    pi, n = arm.standard(), arm.n_joints
    x = np.concatenate([[0.0], np.cumsum(arm.lengths)[:-1]])  # joint positions
    out = np.zeros((n, n))
    for k in range(n):
        m, hx, j = pi[4 * k], pi[4 * k + 1], pi[4 * k + 3]
        d = x[k] - x[:k + 1]
        out[:k + 1, :k + 1] += j + hx * (d[:, None] + d[None, :]) + m * np.outer(d, d)
    return out


def _kinds(arm):
    """Per link (kind, centre of mass), kind 'full', 'point', 'rotor' or 'none'.

    None if a first moment lies off a link's axis (no model has one).
    """
    pi, out = arm.standard(), []
    for k in range(arm.n_joints):
        m, hx, hy, j = (float(v) for v in pi[4 * k:4 * k + 4])
        if hy != 0.0:
            return None
        if m > 0.0:
            point = j - hx * (hx / m) <= ROUNDING * j
            out.append(("point" if point else "full", hx / m))
        else:
            out.append(("rotor" if j > 0.0 else "none", np.nan))
    return out


def _velocities(w) -> np.ndarray:
    """Joint velocities of absolute angular velocities ``w``."""
    return np.diff(np.concatenate([[0.0], w]))


def _links(ks) -> str:
    return f"link {ks[0] + 1}" if len(ks) == 1 else f"links {ks[0] + 1}-{ks[-1] + 1}"


ROD = "(unset com and inertia: a uniform rod)"


def singular_motions(arm) -> list[Motion]:
    """Every case of the module's rule in ``arm`` (a planar ArmModel); empty if none.

    Assumes a physical arm (masses and inertias >= 0).
    """
    kinds = _kinds(arm)
    if kinds is None:
        return []
    n, lengths = len(kinds), np.asarray(arm.lengths, float)
    massive = [k for k in range(n) if kinds[k][0] in ("full", "point")]
    found = []
    last = massive[-1] if massive else -1
    for k in range(last + 1, n):
        if kinds[k][0] == "none":
            w = np.zeros(n)
            w[k] = 1.0
            found.append(Motion(k, "inertia", 0.0, "on a massless link with no mass beyond it: "
                                f"link {k + 1} turns (the links after it keeping their "
                                "orientation) without moving any mass or inertia, so M(q) "
                                "is singular at every pose", "inertia > 0, or a mass off "
                                f"joint {k + 1} on this link or beyond it", _velocities(w)))
    # the links that are nothing before each mass centre, after the centre before it
    rows = [[k for k in range(b + 1, e) if kinds[k][0] == "none"]
            for b, e in zip(([-1] + massive)[:-1], massive, strict=True)]
    for row in rows:
        for a, b in zip(row[:-1], row[1:], strict=True):
            w = np.zeros(n)
            w[a], w[b] = 1.0 / lengths[a], -1.0 / lengths[b]
            found.append(Motion(b, "inertia", 0.0, f"on a massless link, as link {a + 1} "
                                "before it, with no mass between them: in line, links "
                                f"{a + 1} and {b + 1} turn against each other without moving "
                                "any mass or inertia, so M(q) is singular at the straight "
                                "pose q = 0 and wherever they are in line",
                                f"inertia > 0 on link {a + 1} or {b + 1} {ROD}",
                                _velocities(w)))
    found += _point_runs(arm, kinds, massive, rows, lengths)
    return found


def _point_runs(arm, kinds, massive, rows, lengths) -> list[Motion]:
    """Case 3 of the rule: the smallest loose runs of point masses."""
    m, found, start = len(massive), [], None
    com = [kinds[k][1] for k in massive]
    for t, k in enumerate(massive):
        if kinds[k][0] != "point":
            start = None
            continue
        if com[t] == 0.0 or rows[t]:
            start = t
        at_tip = abs(lengths[k] - com[t]) <= ROUNDING * lengths[k]
        if start is not None and (at_tip or t == m - 1 or rows[t + 1]):
            found.append(_run_motion(arm, kinds, massive, rows, lengths, start, t))
            start = None
    return found


def _run_motion(arm, kinds, massive, rows, lengths, i, j) -> Motion:
    """The motion of the run of point masses ``massive[i..j]`` and why it is loose."""
    n, ks = len(kinds), massive[i:j + 1]
    c = {k: kinds[k][1] for k in ks}
    w = np.zeros(n)
    w[ks[0]] = 1.0
    for prev, k in zip(ks[:-1], ks[1:], strict=True):
        w[k] = -(lengths[prev] - c[prev]) * w[prev] / c[k]
    first, end = ks[0], ks[-1]
    if c[first] == 0.0:
        start = "its mass at its joint (com 0)"
    else:
        a = rows[i][0]
        w[a] = -c[first] * w[first] / lengths[a]
        start = f"the massless, inertia-free link {a + 1} before it"
    if abs(lengths[end] - c[end]) <= ROUNDING * lengths[end]:
        stop = f"link {end + 1}'s mass at its tip (com = length)"
    elif j == len(massive) - 1:
        stop = "no mass beyond it" if end == first else f"no mass beyond link {end + 1}"
    else:
        b = rows[j + 1][0]
        w[b] = -(lengths[end] - c[end]) * w[end] / lengths[b]
        stop = f"the massless, inertia-free link {b + 1} after link {end + 1}"
    moving = [k for k in range(n) if w[k] != 0.0]
    if moving == [first] and c[first] == 0.0:
        why = (f"with {start} and {stop}: link {first + 1} turns (the links after "
               "it keeping their orientation) without moving any mass or inertia, so M(q) "
               "is singular at every pose")
        allowed = f"inertia > 0, or com != 0 {ROD}"
    else:
        why = (f"makes link {first + 1} a point mass, with {start} and {stop}: in "
               f"line, {_links(moving)} move without moving any mass or inertia, so M(q) "
               "is singular at the straight pose q = 0 and wherever they are in line")
        allowed = (f"inertia > 0 {ROD}" if len(ks) == 1 else
                   f"inertia > 0 on one of {_links(ks)} {ROD}")
    return Motion(first, "inertia", 0.0, why, allowed, _velocities(w))


def ill_conditioned(arm) -> Motion | None:
    """The near-null motion of an arm whose ``M(0)`` is singular to working precision.

    None when the condition number of ``M(0)`` is at most :data:`COND_LIMIT`, or when
    ``M(0)`` is not finite (the links are refused where they are read). The link
    named is the one turning most in that motion; the field, its smallest relative to
    the arm: the mass to the heaviest link's, the centre's distance from joint or tip
    to the length, the inertia to a rod's of that length and the heaviest mass (the
    mass where a rod's two are alike).
    """
    mat = straight_mass_matrix(arm)
    if not np.all(np.isfinite(mat)):  # refused as not finite where the links are read
        return None
    vals, vecs = np.linalg.eigh(mat)
    if vals[-1] > 0.0 and vals[0] > vals[-1] / COND_LIMIT:
        return None  # (M(0) = 0: every entry underflowed, a link of 1e-300 m)
    w = np.cumsum(vecs[:, 0])
    k = int(np.flatnonzero(np.abs(w) >= np.abs(w).max() * (1 - 1e-9))[-1])
    pi, length = arm.standard(), float(arm.lengths[k])
    m, hx, j = float(pi[4 * k]), float(pi[4 * k + 1]), float(pi[4 * k + 3])
    com = hx / m if m > 0 else 0.0
    inertia = max(j - m * com**2, 0.0)
    heaviest = float(pi[0:4 * arm.n_joints:4].max())
    rod = heaviest * length**2 / 12 if heaviest > 0 else float(pi[3:4 * arm.n_joints:4].max())
    sizes = {"mass": m / heaviest if heaviest > 0 else np.inf,
             "com": min(abs(com), abs(length - com)) / length if m > 0 else np.inf,
             "inertia": inertia / max(rod, 1e-300)}
    field = min(sizes, key=sizes.get)
    if sizes["mass"] <= 1.01 * sizes[field]:
        field = "mass"
    value = {"mass": m, "com": com, "inertia": inertia}[field]
    with np.errstate(over="ignore"):
        cond = vals[-1] / vals[0] if vals[0] > 0 else np.inf
    return Motion(k, field, value, "leaves M(q) at the straight pose q = 0 singular to "
                  f"working precision (condition number {cond:.3g}): link {k + 1} turns "
                  "moving almost no mass or inertia",
                  f"a condition number up to {COND_LIMIT:g} {ROD}", vecs[:, 0].copy())
