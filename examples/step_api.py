"""Drop the adaptive controller into your own loop (``adaptarm.Controller``).

``python examples/step_api.py``: a hand-written loop drives a plant -- here adaptarm's
own planar-arm integrator stands in for your robot or your simulator -- with the
controller of the paper's section 5.2 (c_k supervised, adaptive sampling), and prints
the tracking error and the estimates at the end.
"""

import numpy as np

import adaptarm
from adaptarm.inputs import prepare
from adaptarm.plants import acceleration, integrate

cfg = adaptarm.load_scenario("paper-5.2")
controller = adaptarm.Controller(cfg)

# the plant: replace these lines with your robot's or simulator's
model, data, _, _ = prepare(cfg)
plant, pi = model.plant, data.plant.pi  # the arm and its true parameters
x = np.concatenate([np.deg2rad(cfg.trajectory.start_deg), np.zeros(3)])
qdd = np.zeros(3)

t, worst = 0.0, 0.0
while t < 1.0:
    tau, period = controller.step(t, x[:3], x[3:], qdd)  # torque to hold, for how long
    x = integrate(plant, pi, x, tau, period, 4)  # the plant moves under the held torque
    qdd = acceleration(plant, pi, x[:3], x[3:], tau)  # a sensor's qdd
    t += period
    q_ref = adaptarm.trajectories.paper_reference()(t)[0]
    worst = max(worst, np.abs(q_ref - x[:3]).max())

print(f"max tracking error {np.rad2deg(worst):.4f} deg; estimates "
      + ", ".join(f"{n} = {v:.4f}" for n, v in zip(controller.param_names, controller.p_hat,
                                                    strict=True)))
