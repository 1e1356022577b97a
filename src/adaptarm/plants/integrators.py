"""The plant over one hold interval: error-controlled by default, fixed-step RK4 on request.

The torque is held on [t_k, t_k + T_k), so over an interval the plant is the autonomous
ODE ``x' = f(x) = (qd, qdd(q, qd, tau))`` of ``x = (q, qd)``. :func:`hold` integrates
it with the method of ``simulation.integrator`` (:class:`~adaptarm.enums.Integrator`):

- ``auto`` (the default): Dormand-Prince until its own stiffness estimate says its
  step is limited by stability (:func:`_stiff_now`), then Rosenbrock until, at the end
  of an interval that formed a Jacobian, that Jacobian says an explicit step of the
  implicit method's size would be stable.
- ``dopri5``: Dormand & Prince's 5(4) pair alone (the 5th-order solution kept, first
  stage same as last), with step-size control. Right on a stiff plant too, at the cost
  of steps limited by stability.
- ``rosenbrock``: the linearly implicit, L-stable Rosenbrock-W method ROS34PW2 of Rang
  & Angermann (2005) alone, order 3 with an embedded order-2 solution. A W-method keeps
  its order with any approximation of the Jacobian, so one forward-difference
  Jacobian serves steps and intervals until a step fails with it, or it has served
  ``JACOBIAN_STEPS n`` steps of one interval, or the plant's parameters change (the
  loop's events). For stiff
  plants: Coulomb friction ``tanh(qd / eps)`` near rest on a light link, where
  ``(k / eps) M^-1`` reaches 10^5-10^6 /s.
- ``rk4``: classic RK4, ``substeps`` equal steps, its error and stability estimated
  but not controlled (:mod:`adaptarm.plants.rk4`).

The steps are :mod:`adaptarm.plants.steppers`'. A step is accepted when ``max_i
|err_i| / (atol + rtol max(|x_i|, |x_new_i|)) <= 1`` (``simulation.rtol``,
``simulation.atol``, the same for angles [rad] and rates [rad/s]). Steps carry over
from interval to interval: the last proposal starts the next one (where the last
interval began with an implicit transient, its first step does), and the run's first
is ``T_0 / substeps``. More than ``simulation.max_steps`` tries in one interval, or a
step below :data:`H_MIN` of the period, is a failure: :func:`hold` returns False and
the loop stops the run with :attr:`~adaptarm.enums.Status.PLANT`.

Every method leaves in ``qdd`` the acceleration at the end of the interval under the
held torque (the 'ideal' reading of the next sample), with forward dynamics' terms
kept for the next interval's first stage (:func:`adaptarm.plants.forward_dynamics_keep`),
and writes the interval's work and accuracy into the record row ``out``
(``plant_steps``: accepted steps; ``plant_evals``: forward-dynamics evaluations;
``plant_implicit``: implicit steps; ``plant_error``: the largest normalized error
estimate, <= 1 within the tolerance; ``plant_stiffness``: the largest ``h lambda``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptarm.enums import Integrator
from adaptarm.jit import inline_kernel
from adaptarm.plants.dispatch import (
    STAGE_ROWS,
    forward_dynamics,
    forward_dynamics_keep,
    forward_dynamics_reuse,
    joints,
)
from adaptarm.plants.rk4 import RK4_STABILITY, rk4_hold
from adaptarm.plants.steppers import dopri5_step, jacobian, rosenbrock_step

__all__ = ["DOPRI5_STABILITY", "RK4_STABILITY", "OdeWorkspace", "hold", "ode_workspace"]

#: Dormand-Prince 5(4)'s stability limit, as its stiffness test uses it (Hairer's DOPRI5).
DOPRI5_STABILITY = 3.25
#: ``auto``'s switch to the implicit method (:func:`_stiff_now`): explicit steps with
#: ``h lambda`` above STIFF_LIMIT, STIFF_STEPS of them not parted by NONSTIFF_STEPS in a
#: row below it (the counts carried from interval to interval), in an interval that has
#: taken EXPLICIT_STEPS explicit steps at least (fewer cost less than the implicit
#: method's Jacobian, 2n evaluations, and its four a step).
STIFF_LIMIT = 0.8 * DOPRI5_STABILITY
STIFF_STEPS = 4
NONSTIFF_STEPS = 6
EXPLICIT_STEPS = 3
#: Accepted implicit steps of one interval that one Jacobian serves before it is formed
#: again, a joint (a W-method keeps its order with any, but an old one can hold its
#: steps small: the arm breaking away from friction leaves a Jacobian that still holds
#: the friction's stiffness, and its steps shrink without failing). Forming one costs
#: 2n evaluations, the steps it serves 4 each: at most a fifth of the work goes to them.
JACOBIAN_STEPS = 2
#: A remainder of the interval up to this factor times the proposed step is taken in one
#: step (no sliver left for a step of its own).
STRETCH = 1.01
#: Smallest step, as a fraction of the period; below it an interval fails.
H_MIN = 1e-12
#: Step-size control: safety factor, and the largest shrink and growth of a step.
SAFETY, SHRINK, GROW = 0.9, 0.2, 5.0


class OdeWorkspace(NamedTuple):
    """The plant integrators' arrays, n joints (a run's :class:`~adaptarm.structures.PlantData`).

    Scratch but for the Jacobian (``a_q``, ``a_v``, ``rho``, ``jacobian_age``), which
    the implicit method carries from interval to interval: so a run is the same
    however it is cut into calls of the loop.
    """

    k_q: np.ndarray         #: (7, n) stages' derivatives of q (the rates); row 0: f(x)
    k_v: np.ndarray         #: (7, n) and of qd (the accelerations)
    y: np.ndarray           #: (2n,) a state (RK4: the last step's start)
    y_stage: np.ndarray     #: (2n,) a stage's state
    y_new: np.ndarray       #: (2n,) the step's new state
    u: np.ndarray           #: (4, 2n) Rosenbrock's stage increments
    r: np.ndarray           #: (2n,) a right-hand side
    a_q: np.ndarray         #: (n, n) d qdd / d q
    a_v: np.ndarray         #: (n, n) d qdd / d qd
    lu: np.ndarray          #: (n, n) an LU factorization
    pivot: np.ndarray       #: (n,) its row exchanges
    rho: np.ndarray         #: (1,) the Jacobian's spectral radius, an upper bound [1/s]
    #: (1,) 0: no Jacobian (of these parameters); else 1 + the steps accepted with it
    jacobian_age: np.ndarray


def ode_workspace(n: int) -> OdeWorkspace:
    """Zero-filled :class:`OdeWorkspace` of n joints."""
    return OdeWorkspace(np.zeros((7, n)), np.zeros((7, n)), np.zeros(2 * n), np.zeros(2 * n),
                        np.zeros(2 * n), np.zeros((4, 2 * n)), np.zeros(2 * n),
                        np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)), np.zeros(n),
                        np.zeros(1), np.zeros(1))


@inline_kernel
def hold(plant, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
    """Advance ``x`` = (q, qd) (2n,) over ``period`` under ``tau`` held; True if it could.

    ``qdd`` (n,) receives the acceleration at the end under ``tau``; ``stages``
    ((:func:`~adaptarm.plants.stage_rows`, n): RK4's stages and the kept terms) and
    ``ode`` (:class:`OdeWorkspace`) are scratch; ``state`` is the run's integrator
    state (:data:`adaptarm.structures.INTEGRATOR`, a record row: the step proposal
    and the mode of ``auto``) and ``out`` the record row of the sample (its
    ``plant_*`` fields). ``sim`` is the run's
    :class:`~adaptarm.structures.SimulationModel`.
    """
    if sim.integrator == Integrator.RK4:
        rk4_hold(plant, pi, x, qdd, tau, period, sim.substeps, ws, stages, ode, sim.rtol,
                 sim.atol, out)
        return True
    return adaptive_hold(plant, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out)


@inline_kernel
def _step_factor(err, order):
    """How much to scale a step whose normalized error is ``err`` (error of order ``order``)."""
    if err == 0.0:
        return GROW
    if not err < 1e300:  # NaN or inf: shrink as far as allowed
        return SHRINK
    return min(GROW, max(SHRINK, SAFETY * err ** (-1.0 / order)))


@inline_kernel
def adaptive_hold(plant, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
    """Dormand-Prince, Rosenbrock or both (``auto``) with error control; True if it could.

    See the module docstring. ``ode.k_q[0]``, ``ode.k_v[0]`` hold f(x) at the current
    point throughout (the first from the terms kept at x where there are some), and the
    interval's tallies build up in ``out``. On False ``x`` is where the steps stopped.
    """
    n = joints(plant, tau.shape[0])
    keep = stages[STAGE_ROWS:]
    for i in range(n):
        ode.k_q[0, i] = x[n + i]
    if not forward_dynamics_reuse(plant, pi, x[:n], x[n:], tau, ws, ode.k_v[0], keep):
        forward_dynamics(plant, pi, x[:n], x[n:], tau, ws, ode.k_v[0])
    out.plant_steps, out.plant_evals, out.plant_implicit = 0.0, 1.0, 0.0
    out.plant_error, out.plant_stiffness = 0.0, 0.0
    auto = sim.integrator == Integrator.AUTO
    implicit = sim.integrator == Integrator.ROSENBROCK or (auto and state.implicit > 0.0)
    h = state.h if state.h > 0.0 else period / sim.substeps
    if implicit and 0.0 < state.h_first < h:
        # the last interval began with a transient (a torque step on a stiff plant):
        # begin as it did, not with the step its end had grown to
        h = state.h_first
    # the Jacobian's age (a W-method keeps its order with any Jacobian, so one serves
    # steps and intervals): 0 none, else 1 + the steps accepted with it
    age = ode.jacobian_age[0]
    used = 0  # the steps accepted with it in this interval
    formed = False  # a Jacobian formed in this interval (its rho is of now)
    first = 0.0  # the proposal after this interval's first implicit step
    rejected = False  # the last try was rejected: the next accepted one does not grow
    explicit_steps = 0
    done = 0.0
    tries = 0
    while done < period:
        remaining = period - done
        last = h * STRETCH >= remaining  # a remainder up to 1 % over the step: one step
        step = remaining if last else h
        if tries >= sim.max_steps or (step < H_MIN * period and not last):
            out.plant_error = np.inf
            ode.jacobian_age[0] = age
            return False
        tries += 1
        if implicit and (age == 0.0 or used >= JACOBIAN_STEPS * n):
            jacobian(plant, pi, x, tau, ws, ode, n)
            out.plant_evals += 2 * n
            age, used, formed = 1.0, 0, True
        err, stiff = _try_step(plant, pi, x, tau, step, sim, ws, keep, ode, n, implicit, out)
        factor = _step_factor(err, 3.0 if implicit else 5.0)
        if err <= 1.0:
            _accept(plant, pi, x, tau, ws, keep, ode, n, implicit, err, stiff, out)
            done = period if last else done + step
            grow = min(1.0, factor) if rejected else factor
            rejected = False
            # the next proposal; a last step cut short to the interval's end does not
            # shrink it, unless its own error asks for a smaller one
            h = max(h, step * grow) if last and step < h and grow >= 1.0 else step * grow
            if implicit:
                age += 1.0
                used += 1
                # the next interval begins as this one did, or up to twice as big where
                # its first step let the step grow
                first = min(h, 2.0 * step) if first == 0.0 else first
            elif auto:
                explicit_steps += 1
                if _stiff_now(stiff, state) and explicit_steps >= EXPLICIT_STEPS:
                    implicit, age = True, 0.0  # a fresh Jacobian, of where it was found
        else:
            h = step * min(1.0, factor)
            rejected = True
            if implicit and age > 1.0:
                age = 0.0  # a fresh Jacobian where a step failed with one used before
    ode.jacobian_age[0] = age
    if auto and implicit and formed and \
            ode.rho[0] * min(h, period) < 0.5 * DOPRI5_STABILITY:
        implicit = False  # the Jacobian's stiffness allows explicit steps of this size
    state.h = h
    state.h_first = first
    state.implicit = 1.0 if implicit else 0.0
    for i in range(n):
        qdd[i] = ode.k_v[0, i]
    return True


@inline_kernel
def _try_step(plant, pi, x, tau, h, sim, ws, keep, ode, n, implicit, out):
    """One step of size ``h`` by the method in force: ``(error, stiffness)``."""
    if implicit:
        out.plant_evals += 3.0
        return rosenbrock_step(plant, pi, x, tau, h, ws, ode, n, sim.rtol, sim.atol)
    out.plant_evals += 6.0
    return dopri5_step(plant, pi, x, tau, h, ws, keep, ode, n, sim.rtol, sim.atol)


@inline_kernel
def _accept(plant, pi, x, tau, ws, keep, ode, n, implicit, err, stiff, out):
    """Move ``x`` to the step's new point and f(x) to ``ode.k_q[0]``, ``ode.k_v[0]``.

    Dormand-Prince's last stage is f there (FSAL); after a Rosenbrock step it is
    evaluated, with its terms kept (the interval's last keeps them for the next one).
    """
    out.plant_steps += 1.0
    out.plant_error = max(out.plant_error, err)
    out.plant_stiffness = max(out.plant_stiffness, stiff)
    for i in range(2 * n):
        x[i] = ode.y_new[i]
    if implicit:
        out.plant_implicit += 1.0
        out.plant_evals += 1.0
        for i in range(n):
            ode.k_q[0, i] = x[n + i]
        forward_dynamics_keep(plant, pi, x[:n], x[n:], tau, ws, ode.k_v[0], keep)
    else:
        for i in range(n):
            ode.k_q[0, i] = ode.k_q[6, i]
            ode.k_v[0, i] = ode.k_v[6, i]


@inline_kernel
def _stiff_now(stiff, state):
    """Whether ``auto``'s explicit steps have been limited by stability (counts carried).

    Hairer's test in DOPRI5, looser: a step counts where ``h lambda`` exceeds
    :data:`STIFF_LIMIT` (a step the controller holds at the stability limit swings
    about it), :data:`STIFF_STEPS` of them switch, :data:`NONSTIFF_STEPS` in a row
    below it start the count again.
    """
    if stiff > STIFF_LIMIT:
        state.stiff_steps += 1.0
        state.nonstiff_steps = 0.0
    else:
        state.nonstiff_steps += 1.0
        if state.nonstiff_steps >= NONSTIFF_STEPS:
            state.stiff_steps = 0.0
    if state.stiff_steps >= STIFF_STEPS:
        state.stiff_steps = 0.0
        return True
    return False
