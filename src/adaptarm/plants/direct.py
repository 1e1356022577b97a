"""A plant integrated from Python: one period under a held torque, the acceleration.

:func:`integrate` is the simulator's own hold (:mod:`adaptarm.plants.integrators`) for
one period, bit for bit with the loop's where it is given the run's settings and one
:class:`IntegratorState` carried from period to period (:class:`adaptarm.Simulator`
and the plant contract use it); :func:`acceleration` is forward dynamics at a state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from adaptarm.enums import Integrator
from adaptarm.jit import kernel
from adaptarm.plants.dispatch import compiles, forward_dynamics, hold_torque, stage_rows, workspace
from adaptarm.plants.integrators import ode_workspace
from adaptarm.structures import INTEGRATOR, SCALARS, SimulationModel, records

__all__ = ["IntegratorState", "acceleration", "integrate", "integrator_state"]


@kernel
def _integrate_compiled(plant, pi, x, qdd, tau, period, sim, stages, ode, state, row):
    return hold_torque(plant, pi, x, qdd, tau, period, sim, workspace(plant), stages, ode,
                       state, row)


@dataclass
class IntegratorState:
    """What :func:`integrate` carries from period to period (the simulator's plant data).

    ``record``: (1,) ``adaptarm.structures.INTEGRATOR`` (the step proposal, ``auto``'s
    mode); ``ode``: :class:`~adaptarm.plants.integrators.OdeWorkspace` (the implicit
    method's Jacobian); ``pi``: the parameters that Jacobian is of (a change, a payload
    picked up, makes it form a new one, as the simulator's events do).
    """

    record: np.recarray
    ode: Any
    pi: np.ndarray | None = None


def integrator_state(n: int) -> IntegratorState:
    """A fresh :class:`IntegratorState` for :func:`integrate`, n joints."""
    return IntegratorState(records(INTEGRATOR), ode_workspace(n))


def integrate(plant, pi, x, tau, period: float, substeps: int = 4, *,
              integrator: str = "rk4", rtol: float = 1e-6, atol: float = 1e-8,
              max_steps: int = 20000, state: IntegratorState | None = None) -> np.ndarray:
    """The plant state after one period under a held torque: a copy of ``x`` advanced.

    The simulator's own integration (:mod:`adaptarm.plants.integrators`): with the run's
    ``simulation.integrator``, ``rtol``, ``atol``, ``max_steps`` and ``substeps``, and
    one ``state`` (:func:`integrator_state`) carried from period to period, it gives the
    simulator's plant bit for bit.

    Parameters
    ----------
    plant : Plant
        The robot (``model.plant`` of :func:`adaptarm.inputs.prepare`).
    pi : ndarray, shape (s,)
        Its true standard parameters (``data.plant.pi``).
    x : ndarray, shape (2n,)
        (q, qd) at the start of the period.
    tau : ndarray, shape (n,)
        The torque held [N m].
    period : float
        [s].
    substeps : int
        ``"rk4"``: its steps over the period; the others: the first step is
        ``period / substeps`` (where ``state`` holds no proposal yet).
    integrator : {"rk4", "dopri5", "rosenbrock", "auto"}
        :class:`~adaptarm.enums.Integrator`'s label.
    rtol, atol : float
        Tolerances of a step's local error (``atol`` in rad and rad/s).
    max_steps : int
        Most steps in the period.
    state : IntegratorState, optional
        The integrator's state, updated (the next step proposal, ``auto``'s mode, the
        implicit method's Jacobian); a fresh one when None.

    Raises
    ------
    RuntimeError
        If the integrator could not meet the tolerance within ``max_steps`` steps.
    """
    x, tau = np.asarray(x, float), np.asarray(tau, float)
    n = tau.shape[0]
    sim = SimulationModel(float(period), Integrator.of(integrator), float(rtol), float(atol),
                          int(max_steps), int(substeps), False, np.array([np.inf]),
                          np.zeros((1, np.asarray(pi).shape[0])))
    state = integrator_state(n) if state is None else state
    if state.pi is None or not np.array_equal(state.pi, pi):
        state.ode.jacobian_age[0] = 0.0  # the Jacobian is of other parameters
        state.pi = np.array(pi, float)
    out, qdd, row = x.copy(), np.zeros(n), records(SCALARS)[0]
    stages = np.zeros((stage_rows(n), n))
    if compiles(plant):
        ok = _integrate_compiled(plant, pi, out, qdd, tau, float(period), sim, stages,
                                 state.ode, state.record[0], row)
    else:
        ok = plant.hold_torque(pi, out, qdd, tau, period, sim, plant.workspace(), stages,
                               state.ode, state.record[0], row)
    if not ok:
        raise RuntimeError(f"the plant's integrator ({integrator}) could not meet rtol = "
                           f"{rtol:g}, atol = {atol:g} within {max_steps} steps")
    return out


@kernel
def _acceleration_compiled(plant, pi, q, qd, tau):
    out = np.empty(tau.shape[0])
    forward_dynamics(plant, pi, q, qd, tau, workspace(plant), out)
    return out


def acceleration(plant, pi, q, qd, tau) -> np.ndarray:
    """The plant's joint acceleration (n,) at (q, qd) under ``tau`` (see :func:`integrate`)."""
    q, qd, tau = (np.asarray(a, float) for a in (q, qd, tau))
    if compiles(plant):
        return _acceleration_compiled(plant, pi, q, qd, tau)
    out = np.empty(tau.shape[0])
    plant.forward_dynamics(pi, q, qd, tau, plant.workspace(), out)
    return out
