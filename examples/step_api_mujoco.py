"""adaptarm.Controller driving a MuJoCo simulation (the paper's arm, shipped as MJCF).

``python examples/step_api_mujoco.py``: MuJoCo integrates the arm; the adaptive
controller of section 5.2 (c_k supervised, adaptive sampling) runs in this loop.
"""

import mujoco
import numpy as np

import adaptarm
from adaptarm.plants.mujoco import load
from adaptarm.trajectories import paper_reference

controller = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
model, data = load("paper-3r")  # robots/mjcf/paper_3r.xml
data.qpos[:] = np.deg2rad([0.0, 30.0, 20.0])
mujoco.mj_forward(model, data)
reference = paper_reference()
substeps, worst = 4, 0.0

while data.time < 1.0:
    tau, period = controller.step(data.time, data.qpos, data.qvel, data.qacc)
    model.opt.timestep = period / substeps  # the controller chose the sample period
    for _ in range(substeps):
        coulomb = 0.5 * np.tanh(data.qvel / 0.01)  # the paper's Coulomb friction, k = 0.5
        data.qfrc_applied[:] = tau - coulomb  # hold tau over the period (ZOH)
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)  # qacc at the end of the period, for the estimator
    worst = max(worst, np.abs(reference(data.time)[0] - data.qpos).max())

print(f"MuJoCo, 1 s: max tracking error {np.rad2deg(worst):.4f} deg; estimates "
      + ", ".join(f"{n} = {v:.4f}" for n, v in
                  zip(controller.param_names, controller.p_hat, strict=True)))
