"""Drop the adaptive controller into your own loop (``adaptarm.Controller``).

``python examples/step_api.py``: a hand-written loop drives a plant -- here the config's
own (``adaptarm.Simulator``) stands in for your robot or your simulator -- with the
controller of the paper's section 5.2 (c_k supervised, adaptive sampling), and prints
the tracking error and the estimates at the end.
"""

import numpy as np

import adaptarm

cfg = adaptarm.load_scenario("paper-5.2")
controller = adaptarm.Controller(cfg)
plant = adaptarm.Simulator(cfg)  # replace it with your robot's or simulator's
reference = adaptarm.trajectories.paper_reference()

worst = 0.0
while plant.t < 1.0:
    worst = max(worst, np.abs(reference(plant.t)[0] - plant.q).max())
    tau, period = controller.step(plant.t, plant.q, plant.qd, plant.qdd)  # hold tau, how long
    plant.step(tau, period)  # the plant moves under the held torque

print(f"max tracking error {np.rad2deg(worst):.4f} deg; estimates "
      + ", ".join(f"{n} = {v:.4f}" for n, v in zip(controller.param_names, controller.p_hat,
                                                    strict=True)))
