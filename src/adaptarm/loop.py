"""The sampled-data loop: the controller at t_k, the torque held, the plant in between.

:func:`run_loop` is written once. With a compiled plant family (the planar arms) it
runs compiled by Numba (:data:`compiled_loop`, ``cache=True``: a second process loads
it from disk); with a plant that is a Python object (Pinocchio, MuJoCo) the same
function runs interpreted (:mod:`adaptarm.plants` explains how). At sample k
(``t_{k+1} = t_k + T_k``)::

    plant events due at t_k             the plant's true parameters change
    reading = faults(plant state)       (:mod:`adaptarm.control.faults`)
    controller sample                   (:func:`adaptarm.control.sample.controller_sample`)
    record sample k                     true state, reference, torque, estimate, scalars
    hold tau_k on [t_k, t_k + T_k)      the plant's integrator (:mod:`adaptarm.plants.
                                        integrators`: error-controlled, or RK4), and the
                                        acceleration at t_{k+1}; its work and error
    status                              divergence and M_hat checks
    commit                              P_{k+1}, F_{k+1} current; t_{k+1}

The structures are :mod:`adaptarm.structures`' and :mod:`adaptarm.scratch`'; a run
advances chunk by chunk (:func:`adaptarm.simulate`, its progress callback) and stops
cleanly, with its record, on divergence.
"""

from __future__ import annotations

from adaptarm.arrays import copy_into, copy_matrix_into
from adaptarm.borrow import keep_alive, unowned
from adaptarm.control.faults import measure
from adaptarm.control.safety import status_after_sample
from adaptarm.control.sample import commit, controller_sample, forms_regressor
from adaptarm.enums import Fault, Status
from adaptarm.jit import inline_kernel, loop_kernel
from adaptarm.metrics import accumulate_information, accumulate_metrics, accumulate_plant
from adaptarm.plants import STAGE_ROWS, forget_kept, hold_torque, joints
from adaptarm.scratch import make_scratch

__all__ = ["compiled_loop", "run_loop"]


def run_loop(model, data, record, t_stop):
    """Advance the run from its current sample to ``t_stop`` (or the record's end).

    Parameters
    ----------
    model : Model
        The run's constant structure (:class:`adaptarm.structures.Model`).
    data : Data
        Its mutable structure; advanced in place.
    record : Recording
        The per-sample record (K rows; a ring of two in lean runs).
    t_stop : float
        Stop before the first sample at or after ``t_stop`` [s].

    Returns
    -------
    int
        Number of samples taken so far.
    """
    model = unowned(model)  # one call each: Numba's alias analysis follows them
    data = unowned(data)
    record = unowned(record)
    sim, ctl, plant = model.simulation, data.controller, data.plant
    clock = ctl.clock[0]
    events = plant.events[0]
    # a constant where the plant's type holds it: the scratch's lengths are known when
    # compiled, and the loops over them unroll (plants.joints)
    n = joints(model.plant, model.trajectory.start.shape[0])
    scratch = make_scratch(model.plant, n, model.controller.a_unknown.shape[0],
                           model.controller.a_unknown.shape[1])
    s = unowned(scratch)
    capacity = record.t.shape[0]
    keep_f = record.f.shape[0] > 0
    while clock.status == Status.OK and (sim.lean or clock.k < capacity) and \
            clock.t < t_stop and clock.t < sim.duration:
        k = clock.k
        row = k % capacity if sim.lean else k  # lean: the record is a ring
        t = clock.t
        while t >= sim.event_times[events.next]:  # plant events (a payload...)
            copy_into(sim.event_pis[events.next], plant.pi)
            events.next += 1
            forget_kept(s.stages[STAGE_ROWS:])  # the terms kept are of the old parameters,
            plant.ode.jacobian_age[0] = 0.0  # and so is the integrator's Jacobian
        fault = measure(plant.x, k, model.faults, s.q, s.qd)  # the controller's reading
        copy_into(plant.qdd, s.qdd)
        out = record.scalars[row]
        fault = controller_sample(model, ctl, s, t, fault, out)
        if forms_regressor(fault == Fault.OK, k, clock):  # before commit, as the sample
            accumulate_information(data.metrics, s.w, t)
        store(record, row, t, plant.x, s, ctl, keep_f)
        out.fault = fault
        accumulate_metrics(data.metrics, s.q_ref, plant.x, s.tau, out.period,
                           t >= model.trajectory.t_f)
        # the plant: the torque held over [t_k, t_k + T_k), and the acceleration at
        # t_{k+1} (the 'ideal' reading; its terms kept for the next hold's first stage)
        held = hold_torque(model.plant, plant.pi, plant.x, plant.qdd, s.tau, out.period, sim,
                           s.ws, s.stages, plant.ode, plant.integrator[0], out)
        accumulate_plant(data.metrics, out, t, sim.integrator)
        if clock.status == Status.OK:  # the controller may have diverged already
            clock.status = status_after_sample(model, s, plant.x) if held else Status.PLANT
        commit(ctl, s, t, out.period, fault == Fault.OK)
    keep_alive(scratch)
    return clock.k


@inline_kernel
def store(record, row, t, x, s, ctl, keep_f):
    """Record sample k in ``row``: the true plant state, the torque applied, P_k, trace(F_k)."""
    n = s.q.shape[0]
    record.t[row] = t
    for i in range(n):
        record.q[row, i] = x[i]
        record.qd[row, i] = x[n + i]
        record.q_ref[row, i] = s.q_ref[i]
        record.qd_ref[row, i] = s.qd_ref[i]
        record.qdd_ref[row, i] = s.qdd_ref[i]
        record.tau[row, i] = s.tau[i]
    copy_into(ctl.p_hat, record.p_hat[row])
    tr = 0.0
    for i in range(ctl.f.shape[0]):
        tr += ctl.f[i, i]
    record.scalars[row].trace_f = tr
    if keep_f:
        copy_matrix_into(ctl.f, record.f[row])


#: The loop compiled; it releases the GIL, so threads run several at once
#: (:func:`adaptarm.batch.simulate_batch`).
compiled_loop = loop_kernel(run_loop)
