"""The 3-R planar arm of De la Sen & Almansa (2002), section 5, eqs. (17), (18).

Point masses ``m1`` at the end of link 1 and ``m2`` at the end of link 2; link 3 has
mass ``m3`` at its proximal end (the same point as ``m2``) and inertia ``Izz`` about
it. ``m2`` and ``m3`` appear only as ``m23 = m2 + m3``, so the model's parameter is
``m23``; the identifiable unknown vector of the paper is ``P = [m1, m23, Izz, v1]``.
"""

from __future__ import annotations

from functools import lru_cache

from adaptarm.robots.model import (
    ArmModel,
    Parameter,
    friction_columns,
    inertia_column,
    point_mass_column,
)

SOURCE = "De la Sen & Almansa (2002), eqs. (17)-(18); spec section 2"

#: Values (18), SI. ``l3`` is not given by the paper; it does not enter the dynamics
#: (link 3 carries its mass at its proximal end) and is used only for drawings.
VALUES = {
    "m1": 4.6, "m2": 2.3, "m3": 1.0, "Izz": 0.1,
    "l1": 0.5, "l2": 0.5, "l3": 0.3,
    "v1": 0.5, "v2": 0.5, "v3": 0.5, "k1": 0.5, "k2": 0.5, "k3": 0.5,
}

#: The paper's split of the unknown parameters (spec section 3).
PAPER_UNKNOWN = ("m1", "m23", "Izz", "v1")

#: The paper's move (section 5) [deg]: the model's documented start and goal poses.
PAPER_START_DEG = (0.0, 30.0, 20.0)
PAPER_GOAL_DEG = (10.0, -50.0, -20.0)

#: The paper's initial estimates of its unknowns (section 5), SI.
PAPER_INITIAL = (("m1", 10.0), ("m23", 5.0), ("Izz", 1.0), ("v1", 1.0))


@lru_cache(maxsize=1)
def paper_arm() -> ArmModel:
    """The paper's arm with the values of (18); default unknown split ``PAPER_UNKNOWN``.

    Built once (the model is immutable; a batch of runs asks for it once each).
    """
    v = VALUES
    n = 3
    params = [
        Parameter("m1", v["m1"], "kg", "point mass at the end of link 1",
                  point_mass_column(n, 0, v["l1"])),
        Parameter("m23", v["m2"] + v["m3"], "kg",
                  "m2 (end of link 2) + m3 (proximal end of link 3), same point",
                  point_mass_column(n, 1, v["l2"])),
        Parameter("Izz", v["Izz"], "kg m^2", "inertia of link 3 about joint 3",
                  inertia_column(n, 2)),
        Parameter("m_payload", 0.0, "kg", "payload: a point mass at the end of link 3 "
                  "(l3 from joint 3); 0 in the paper", point_mass_column(n, 2, v["l3"])),
    ]
    for i in range(n):
        cv, ck = friction_columns(n, i)
        params.append(Parameter(f"v{i + 1}", v[f"v{i + 1}"], "N m s/rad",
                                f"viscous friction of joint {i + 1}", cv))
    for i in range(n):
        cv, ck = friction_columns(n, i)
        params.append(Parameter(f"k{i + 1}", v[f"k{i + 1}"], "N m",
                                f"Coulomb friction of joint {i + 1}", ck))
    return ArmModel(name="paper-3r", lengths=(v["l1"], v["l2"], v["l3"]),
                    parameters=tuple(params), gravity=9.81, source=SOURCE,
                    default_unknown=PAPER_UNKNOWN, start_deg=PAPER_START_DEG,
                    goal_deg=PAPER_GOAL_DEG, initial=PAPER_INITIAL)
