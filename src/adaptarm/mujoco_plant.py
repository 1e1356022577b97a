"""MuJoCo as the plant: the held torque drives a MuJoCo model instead of our integrator.

``simulation.plant = "mujoco"`` runs the loop on its Python engine with MuJoCo's
forward dynamics and MuJoCo's RK4 (``mj_step``) between samples: the torque is applied
as ``qfrc_applied`` and held over ``substeps`` MuJoCo steps of ``T_k / substeps`` each,
so variable periods are honoured exactly. The controller side (its model, regressor,
estimator, supervisor) is unchanged. Coulomb friction, which MuJoCo models as a
constraint (``frictionloss``) rather than adaptarm's tanh or sign, is applied by
adaptarm as a force evaluated at the start of each MuJoCo step (our integrator
evaluates it at every RK4 stage: the two agree to first order in the step).

Shipped model: the paper's arm, ``robots/mjcf/paper_3r.xml``.
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from adaptarm.robots import planar

#: MJCF files shipped with the package, by ``robot.model``.
MJCF = {"paper-3r": "mjcf/paper_3r.xml"}


def load(model_name: str):
    """``(MjModel, MjData)`` of a shipped MJCF model.

    Raises
    ------
    ValueError
        If no MJCF file ships for ``model_name``.
    """
    import mujoco

    if model_name not in MJCF:
        raise ValueError(f"simulation.plant: 'mujoco' has a model for {sorted(MJCF)}, "
                         f"not robot.model {model_name!r}")
    path = resources.files("adaptarm.robots").joinpath(MJCF[model_name])
    mj = mujoco.MjModel.from_xml_path(str(path))
    return mj, mujoco.MjData(mj)


def _coulomb(model, qd):
    n = qd.shape[0]
    pi, mode, eps = model[4], model[2], model[3]
    return np.array([pi[5 * n + i] * planar.coulomb(qd[i], mode, eps) for i in range(n)])


def forward_dynamics(model, q, qd, tau, ws, out):
    """Plant acceleration from MuJoCo (``mj_forward``) into ``out`` (n,)."""
    import mujoco

    mj, data = model[5], model[6]
    data.qpos[:] = q
    data.qvel[:] = qd
    data.qfrc_applied[:] = tau - _coulomb(model, qd)
    mujoco.mj_forward(mj, data)
    out[:] = data.qacc


def hold_torque(model, x, tau, period, substeps, ws, stages):
    """Hold ``tau`` over one period with MuJoCo's RK4; ``x`` = (q, qd) updated in place."""
    import mujoco

    mj, data = model[5], model[6]
    n = tau.shape[0]
    data.qpos[:] = x[:n]
    data.qvel[:] = x[n:]
    mj.opt.timestep = period / substeps
    for _ in range(substeps):
        data.qfrc_applied[:] = tau - _coulomb(model, data.qvel)
        mujoco.mj_step(mj, data)
    x[:n] = data.qpos
    x[n:] = data.qvel
