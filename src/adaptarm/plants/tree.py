"""URDF serial arms as a compiled plant: :mod:`adaptarm.robots.tree_dynamics`' kernels.

:class:`TreePlant` carries the chain as arrays (:class:`~adaptarm.robots.tree.ChainArrays`'
fields), so one compiled loop serves every URDF arm whatever its joint count (the
joint loops run to the arrays' length). The standard vector is
:mod:`adaptarm.robots.urdf`'s (10 parameters a body, then viscous and Coulomb friction);
payloads are parameter columns onto the last body's block, so they need nothing here.

Run as Python (``simulation.engine = "python"``) the same kernels give the compiled
loop's record bit for bit (tests/test_tree.py), slowly (about 30 ms a UR5 sample:
docs/benchmarks.md); while the compiled loop builds in the background, a run takes
:class:`adaptarm.plants.pinocchio.PinocchioPlant` instead
(:func:`adaptarm.engine.interim_model`), which also stays as the independent reference
the tests compare with.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import NamedTuple

import numpy as np

from adaptarm.jit import inline_kernel
from adaptarm.plants.dispatch import register_compiled
from adaptarm.plants.integrators import hold
from adaptarm.robots import planar
from adaptarm.robots.filecache import by_file
from adaptarm.robots.tree_dynamics import forward_dynamics, mass_matrix, tree_workspace
from adaptarm.robots.tree_regressor import body_regressor


@inline_kernel
def _workspace(plant):
    return tree_workspace(plant.axis.shape[0])


@inline_kernel
def _regressor(plant, q, qd, qd_r, qdd, ws, out):
    n = q.shape[0]
    body_regressor(plant, q, qd, qd_r, qdd, ws, out)
    for i in range(n):
        for j in range(n):
            out[i, 10 * n + j] = 0.0
            out[i, 11 * n + j] = 0.0
        out[i, 10 * n + i] = qd[i]
        out[i, 11 * n + i] = planar.coulomb(qd[i], plant.coulomb, plant.eps)


@inline_kernel
def _mass_matrix(plant, pi, q, ws, out):
    mass_matrix(plant, pi, q, ws, out)


@inline_kernel
def _forward_dynamics(plant, pi, q, qd, tau, ws, out):
    n = q.shape[0]
    for i in range(n):
        ws.net[i] = tau[i] - (pi[10 * n + i] * qd[i] + pi[11 * n + i]
                              * planar.coulomb(qd[i], plant.coulomb, plant.eps))
    forward_dynamics(plant, pi, q, qd, ws.net, ws, out)


class TreePlant(NamedTuple):
    """A URDF serial arm as the loop runs it (n joints; see the module docstring).

    Attributes
    ----------
    rotation, translation, axis, prismatic, gravity : ndarray
        The chain (:class:`~adaptarm.robots.tree.ChainArrays`).
    coulomb : int
        Coulomb friction shape, :class:`~adaptarm.enums.Coulomb`.
    eps : float
        Velocity scale of the tanh shape [rad/s].
    """

    rotation: np.ndarray
    translation: np.ndarray
    axis: np.ndarray
    prismatic: np.ndarray
    gravity: np.ndarray
    coulomb: int
    eps: float

    # the Plant protocol for Python callers: the same kernels
    def workspace(self):
        """Scratch of the tree kernels (:class:`~adaptarm.robots.tree_dynamics.TreeWorkspace`)."""
        return _workspace(self)

    def regressor(self, q, qd, qd_r, qdd, ws, out):
        """See :meth:`adaptarm.plants.Plant.regressor`."""
        _regressor(self, q, qd, qd_r, qdd, ws, out)

    def mass_matrix(self, pi, q, ws, out):
        """See :meth:`adaptarm.plants.Plant.mass_matrix`."""
        _mass_matrix(self, pi, q, ws, out)

    def forward_dynamics(self, pi, q, qd, tau, ws, out):
        """See :meth:`adaptarm.plants.Plant.forward_dynamics`."""
        _forward_dynamics(self, pi, q, qd, tau, ws, out)

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
        """The plant over a hold interval (:func:`adaptarm.plants.integrators.hold`)."""
        return hold(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out)


register_compiled(TreePlant, SimpleNamespace(
    workspace=_workspace, regressor=_regressor, mass_matrix=_mass_matrix,
    forward_dynamics=_forward_dynamics, hold_torque=hold))


@by_file(maxsize=16)
def _chain(path: str, selection):
    import pinocchio as pin

    from adaptarm.robots.tree import chain_arrays
    from adaptarm.robots.urdf import load_model

    return chain_arrays(pin.Model(load_model(path, selection)))


def tree_plant(arm, *, mode: int, eps: float) -> TreePlant:
    """The compiled plant of a :class:`~adaptarm.robots.urdf.UrdfArm` (or a Pinocchio model).

    Parameters
    ----------
    arm : UrdfArm or pinocchio.Model
        The arm (its kinematics; inertias come from parameter vectors).
    mode : int
        Coulomb shape, :class:`~adaptarm.enums.Coulomb`.
    eps : float
        Velocity scale of the tanh shape [rad/s].
    """
    if hasattr(arm, "path"):
        chain = _chain(arm.path, arm.selection)
    else:
        from adaptarm.robots.tree import chain_arrays

        chain = chain_arrays(arm)
    return TreePlant(*(np.array(a) for a in chain), int(mode), float(eps))
