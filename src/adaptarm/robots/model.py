"""Arm models as data: named physical parameters with units, values and sources.

A model is geometry plus a table of physical parameters; each parameter is a column
in the family's standard parameter basis (see :mod:`adaptarm.robots.planar`). Which
parameters are unknown to the controller is chosen per run (:meth:`ArmModel.split`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from adaptarm.robots import planar


@dataclass(frozen=True)
class Parameter:
    """One physical parameter of a model.

    Attributes
    ----------
    name : str
        Identifier used in configs (``unknown = ["m1", ...]``) and records.
    value : float
        True value, in ``unit``.
    unit : str
        SI unit.
    description : str
        What the parameter is.
    column : tuple of float
        Its contribution to the standard parameter vector per unit of value.
    """

    name: str
    value: float
    unit: str
    description: str
    column: tuple[float, ...]


@dataclass(frozen=True, kw_only=True)
class ParameterTable:
    """A model's physical parameters and the unknown/known split (any family).

    Attributes
    ----------
    name : str
        Model name.
    parameters : tuple of Parameter
        Physical parameters; the standard vector is ``sum(value * column)``.
    gravity : float
        Gravitational acceleration [m/s^2] (its direction is the family's).
    source : str
        Where the values come from.
    default_unknown : tuple of str
        The split used when a config names none.
    start_deg, goal_deg : tuple of float
        The model's documented start and goal poses [deg], shape (n,); empty: derived
        by the rule of :mod:`adaptarm.robots.defaults`.
    initial : tuple of (str, float)
        Documented initial estimates of some parameters (the paper's); the others
        start at their nominal value (:func:`adaptarm.robots.defaults.initial_estimate`).
    limits : tuple of (float, float)
        Joint position limits ``(lower, upper)`` [rad, or m for a prismatic joint],
        shape (n,); empty: none.
    velocity_limits : tuple of float
        Joint rate limits [rad/s, or m/s], shape (n,) (inf: none); empty: none.
    """

    name: str
    parameters: tuple[Parameter, ...]
    gravity: float = 9.81
    source: str = ""
    default_unknown: tuple[str, ...] = field(default=())
    start_deg: tuple[float, ...] = ()
    goal_deg: tuple[float, ...] = ()
    initial: tuple[tuple[str, float], ...] = ()
    limits: tuple[tuple[float, float], ...] = ()
    velocity_limits: tuple[float, ...] = ()

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        raise NotImplementedError

    @property
    def n_standard(self) -> int:
        """Length s of the standard parameter vector."""
        return len(self.parameters[0].column)

    @property
    def names(self) -> tuple[str, ...]:
        """Parameter names in table order."""
        return tuple(p.name for p in self.parameters)

    def values(self) -> dict[str, float]:
        """True parameter values by name."""
        return {p.name: p.value for p in self.parameters}

    def with_values(self, changes: dict[str, float]):
        """A copy with some true parameter values replaced.

        Raises
        ------
        ValueError
            If a name is not a parameter of the model.
        """
        bad = sorted(set(changes) - set(self.names))
        if bad:
            raise ValueError(f"unknown parameter(s) {bad} for model {self.name!r}; "
                             f"allowed: {list(self.names)}")
        params = tuple(Parameter(p.name, float(changes.get(p.name, p.value)), p.unit,
                                 p.description, p.column) for p in self.parameters)
        return replace(self, parameters=params)

    def _nonnegative(self) -> list[tuple[str, int]]:
        """Entries of the standard vector a physical arm has >= 0, with their names."""
        return []

    def physical_problems(self) -> list[str]:
        """Negative masses, diagonal inertias or friction coefficients of the true arm.

        Returns
        -------
        list of str
            One ``"what = value"`` per problem; empty for a physical arm.
        """
        pi = self.standard()
        return [f"{label} = {pi[i]:.6g}" for label, i in self._nonnegative() if pi[i] < 0]

    def standard(self) -> np.ndarray:
        """Standard parameter vector of the true arm, shape (s,)."""
        return self.columns() @ np.array([p.value for p in self.parameters])

    def columns(self) -> np.ndarray:
        """All parameter columns side by side, shape (s, n_params)."""
        return np.array([p.column for p in self.parameters], dtype=float).T

    def split(self, unknown) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Split the parameters into unknown and known.

        Parameters
        ----------
        unknown : sequence of str
            Names of the parameters the controller estimates, in estimator order.

        Returns
        -------
        a_unknown : ndarray, shape (s, r)
            Columns of the unknown parameters: ``W = Y @ a_unknown``.
        pi_known : ndarray, shape (s,)
            Standard vector of the known part: ``tau_known = Y @ pi_known``.
        p_true : ndarray, shape (r,)
            True values of the unknown parameters.

        Raises
        ------
        ValueError
            If a name is unknown, repeated, or the list is empty.
        """
        unknown = list(unknown)
        if not unknown:
            raise ValueError("robot.unknown: name at least one parameter")
        names = self.names
        bad = [u for u in unknown if u not in names]
        if bad:
            raise ValueError(f"robot.unknown: {bad} not parameters of {self.name!r}; "
                             f"allowed: {list(names)}")
        if len(set(unknown)) != len(unknown):
            raise ValueError(f"robot.unknown: repeated names in {unknown}")
        by_name = {p.name: p for p in self.parameters}
        a_unknown = np.array([by_name[u].column for u in unknown], dtype=float).T
        pi_known = np.zeros(self.n_standard)
        for p in self.parameters:
            if p.name not in unknown:
                pi_known += p.value * np.asarray(p.column)
        p_true = np.array([by_name[u].value for u in unknown])
        return a_unknown, pi_known, p_true


@dataclass(frozen=True, kw_only=True)
class ArmModel(ParameterTable):
    """A planar serial arm with revolute joints (gravity along ``-y``).

    Attributes
    ----------
    lengths : tuple of float
        Link lengths [m], shape (n,).
    """

    lengths: tuple[float, ...]

    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return len(self.lengths)

    @property
    def friction_offsets(self) -> tuple[int, int]:
        """Indices of v_1 and k_1 in the standard vector (each followed by the others)."""
        return 4 * self.n_joints, 5 * self.n_joints

    def physical_problems(self) -> list[str]:
        """:meth:`ParameterTable.physical_problems`, and negative inertias about a centre.

        A link whose inertia about its joint is >= 0 may still have a negative one about
        its mass centre (``robot.true_values`` of ``I2 = -0.01`` on a rod): its kinetic
        energy, and M(q), could be negative.
        """
        out = super().physical_problems()
        pi = self.standard()
        for k in range(self.n_joints):
            m, hx, hy, j = (float(v) for v in pi[4 * k:4 * k + 4])
            about = j - hx * (hx / m) - hy * (hy / m) if m > 0 else 0.0
            if j >= 0 and about < -1e-12 * j:
                out.append(f"inertia of link {k + 1} about its centre of mass = {about:.6g}")
        return out

    def _nonnegative(self) -> list[tuple[str, int]]:
        n = self.n_joints
        out = []
        for k in range(n):
            out += [(f"mass of link {k + 1}", 4 * k),
                    (f"inertia of link {k + 1} about its joint", 4 * k + 3)]
        return out + [(f"viscous friction of joint {k + 1}", 4 * n + k) for k in range(n)] \
            + [(f"Coulomb friction of joint {k + 1}", 5 * n + k) for k in range(n)]


def _unit(n: int, entries: dict[int, float]) -> tuple[float, ...]:
    col = np.zeros(planar.n_standard(n))
    for i, v in entries.items():
        col[i] = v
    return tuple(float(v) for v in col)


def point_mass_column(n: int, link: int, distance: float) -> tuple[float, ...]:
    """Column of a point mass on ``link`` (0-based) at ``distance`` [m] from its joint."""
    return _unit(n, {4 * link: 1.0, 4 * link + 1: distance, 4 * link + 3: distance**2})


def inertia_column(n: int, link: int) -> tuple[float, ...]:
    """Column of a rotational inertia about the centre of mass of ``link``."""
    return _unit(n, {4 * link + 3: 1.0})


def friction_columns(n: int, joint: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Columns of the viscous and Coulomb friction coefficients of ``joint``."""
    return _unit(n, {4 * n + joint: 1.0}), _unit(n, {5 * n + joint: 1.0})


def planar_arm(*, lengths, masses, coms, inertias, viscous, coulomb, gravity=9.81,
               name="planar", source="user-defined") -> ArmModel:
    """Build an n-link planar arm from per-link data.

    Parameters
    ----------
    lengths, masses, coms, inertias, viscous, coulomb : sequence of float, length n
        Link length [m], mass [kg], distance of the centre of mass from the joint
        along the link [m], inertia about the centre of mass [kg m^2], viscous
        [N m s/rad] and Coulomb [N m] friction of each joint.
    gravity : float
        Gravity along ``-y`` [m/s^2].

    Returns
    -------
    ArmModel
        Parameters named ``m1..mn``, ``I1..In``, ``v1..vn``, ``k1..kn`` (1-based);
        the default unknown split is every mass and inertia.
    """
    n = len(lengths)
    for fname, seq in (("masses", masses), ("coms", coms), ("inertias", inertias),
                       ("viscous", viscous), ("coulomb", coulomb)):
        if len(seq) != n:
            raise ValueError(f"{fname}: need {n} values (one per link), got {len(seq)}")
    params = []
    for i in range(n):
        params.append(Parameter(f"m{i + 1}", float(masses[i]), "kg", f"mass of link {i + 1}",
                                point_mass_column(n, i, float(coms[i]))))
        params.append(Parameter(f"I{i + 1}", float(inertias[i]), "kg m^2",
                                f"inertia of link {i + 1} about its centre of mass",
                                inertia_column(n, i)))
    for i in range(n):
        cv, ck = friction_columns(n, i)
        params.append(Parameter(f"v{i + 1}", float(viscous[i]), "N m s/rad",
                                f"viscous friction of joint {i + 1}", cv))
        params.append(Parameter(f"k{i + 1}", float(coulomb[i]), "N m",
                                f"Coulomb friction of joint {i + 1}", ck))
    unknown = tuple(f"{s}{i + 1}" for i in range(n) for s in ("m", "I"))
    return ArmModel(name=name, lengths=tuple(float(v) for v in lengths),
                    parameters=tuple(params), gravity=float(gravity), source=source,
                    default_unknown=unknown)
