"""The planar family as a compiled plant: :mod:`adaptarm.robots.planar`'s kernels.

Where a generated closed form is measured faster (:data:`adaptarm.robots.planar_closed.FASTER`),
:mod:`adaptarm.robots.planar_closed` runs it instead, for both engines alike.

:class:`PlanarPlant` carries the link lengths as a tuple, so the joint count is part
of the compiled type: Numba compiles the loop once per joint count, with every joint
loop of known length (LLVM unrolls them).
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import NamedTuple

from adaptarm.jit import inline_kernel
from adaptarm.plants.dispatch import register_compiled
from adaptarm.plants.integrators import hold
from adaptarm.robots import planar, planar_closed


@inline_kernel
def _workspace(plant):
    return planar.workspace(len(plant.lengths))


@inline_kernel
def _regressor(plant, q, qd, qd_r, qdd, ws, out):
    planar_closed.regressor_ws(plant.lengths, plant.gravity, plant.coulomb, plant.eps, q, qd,
                               qd_r, qdd, ws, out)


@inline_kernel
def _mass_matrix(plant, pi, q, ws, out):
    planar_closed.mass_matrix(plant.lengths, pi, q, ws, out)


@inline_kernel
def _forward_dynamics(plant, pi, q, qd, tau, ws, out):
    planar_closed.forward_dynamics_ws(plant.lengths, plant.gravity, plant.coulomb, plant.eps,
                                      pi, q, qd, tau, ws, out)


@inline_kernel
def _forward_dynamics_keep(plant, pi, q, qd, tau, ws, out, keep):
    planar_closed.forward_dynamics_keep_ws(plant.lengths, plant.gravity, plant.coulomb,
                                           plant.eps, pi, q, qd, tau, ws, out, keep)


@inline_kernel
def _forward_dynamics_reuse(plant, pi, q, qd, tau, ws, out, keep):
    return planar_closed.forward_dynamics_reuse_ws(plant.lengths, q, qd, tau, out, keep)


class PlanarPlant(NamedTuple):
    """A planar serial arm with revolute joints, as the loop runs it.

    Attributes
    ----------
    lengths : tuple of float
        Link lengths [m], base first (a tuple: see the module docstring).
    gravity : float
        Gravity along ``-y`` [m/s^2].
    coulomb : int
        Coulomb friction shape, :class:`~adaptarm.enums.Coulomb`.
    eps : float
        Velocity scale of the tanh shape [rad/s].
    """

    lengths: tuple
    gravity: float
    coulomb: int
    eps: float

    # the Plant protocol for Python callers: the same compiled kernels
    def workspace(self):
        """Scratch of the planar kernels, (12 + n, n)."""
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

    def forward_dynamics_keep(self, pi, q, qd, tau, ws, out, keep):
        """See :func:`adaptarm.plants.forward_dynamics_keep`."""
        _forward_dynamics_keep(self, pi, q, qd, tau, ws, out, keep)

    def forward_dynamics_reuse(self, pi, q, qd, tau, ws, out, keep):
        """See :func:`adaptarm.plants.forward_dynamics_reuse`."""
        return _forward_dynamics_reuse(self, pi, q, qd, tau, ws, out, keep)

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
        """The plant over a hold interval (:func:`adaptarm.plants.integrators.hold`)."""
        return hold(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out)

    def joints(self):
        """The number of joints, ``len(lengths)`` (:func:`adaptarm.plants.joints`)."""
        return len(self.lengths)


@inline_kernel
def _joints(plant, n):
    """``len(plant.lengths)``: a constant of the compiled loop (``n`` unused)."""
    return len(plant.lengths)


register_compiled(PlanarPlant, SimpleNamespace(
    workspace=_workspace, regressor=_regressor, mass_matrix=_mass_matrix,
    forward_dynamics=_forward_dynamics, forward_dynamics_keep=_forward_dynamics_keep,
    forward_dynamics_reuse=_forward_dynamics_reuse, hold_torque=hold,
    joints=_joints))
