"""A user's loop of the step API: Controller.step driving the config's own plant."""

import numpy as np

import adaptarm


def drive(cfg) -> dict:
    """Controller and Simulator of ``cfg`` over its duration: each sample's reading q,
    the torque and period the controller returned, and its estimate before the step,
    as arrays named as :attr:`adaptarm.SimulationResult.arrays` names them."""
    ctl, sim = adaptarm.Controller(cfg), adaptarm.Simulator(cfg)
    out = {"q": [], "tau": [], "period": [], "p_hat": []}
    while sim.t < cfg.simulation.duration:
        out["q"].append(sim.q)
        out["p_hat"].append(ctl.p_hat)
        tau, period = ctl.step(sim.t, sim.q, sim.qd, sim.qdd)
        out["tau"].append(tau)
        out["period"].append(period)
        sim.step(tau, period)
    return {k: np.array(v) for k, v in out.items()}
