"""MuJoCo as the plant: the held torque drives a MuJoCo model instead of our integrator.

``simulation.plant = "mujoco"`` runs the loop on its Python engine with MuJoCo's
forward dynamics and MuJoCo's RK4 (``mj_step``) between samples: the torque is applied
as ``qfrc_applied`` and held over ``substeps`` MuJoCo steps of ``T_k / substeps`` each,
so variable periods are honoured exactly. The controller side (its model, regressor,
estimator, supervisor) is unchanged. Coulomb friction, which MuJoCo models as a
constraint (``frictionloss``) rather than adaptarm's tanh or sign, is applied by
adaptarm as a force evaluated at the start of each MuJoCo step (our integrator
evaluates it at every RK4 stage: the two agree to first order in the step).

Models: the paper's arm, ``robots/mjcf/paper_3r.xml``, and every URDF arm, which
MuJoCo reads from its URDF (geometry dropped, locked joints fixed: :func:`mjcf_from_urdf`).
Viscous friction is MuJoCo's joint damping, set from the run's true parameters; a
payload event on a URDF arm is added to the MuJoCo body of its joint (:func:`sync`).
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np

from adaptarm.robots import planar
from adaptarm.robots.urdf import body_from_parameters, body_parameters

#: MJCF files shipped with the package, by ``robot.model``.
MJCF = {"paper-3r": "mjcf/paper_3r.xml"}

#: Added to a URDF's ``<robot>`` so MuJoCo keeps every link and the file's inertias.
_COMPILER = ('<mujoco><compiler discardvisual="true" fusestatic="false" '
             'balanceinertia="false" inertiafromgeom="false"/></mujoco>')


def mjcf_from_urdf(path: str, locked=()) -> str:
    """A URDF's text as MuJoCo loads it: no meshes, locked joints fixed, inertias kept.

    Visual and collision geometry are dropped (the dynamics need neither, and mesh
    paths such as ``package://`` do not resolve), and each joint in ``locked`` becomes
    ``fixed`` (as Pinocchio's reduced model locks it at 0).
    """
    text = Path(path).read_text()
    text = re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<collision\b.*?</collision>", "", text, flags=re.S)
    for joint in locked:
        text = re.sub(rf'(<joint\s+name="{re.escape(joint)}"\s+type=")\w+(")', r"\1fixed\2",
                      text)
    return re.sub(r"(<robot\b[^>]*>)", r"\1" + _COMPILER, text, count=1)


def _layout(model):
    """``(n, index of v_1, index of k_1)`` in the model's standard vector."""
    pi = model[4]
    if isinstance(model[0], tuple):  # planar (link lengths): 6 entries a joint
        n = pi.shape[0] // 6
        return n, 4 * n, 5 * n
    n = pi.shape[0] // 12                 # URDF: 12 entries a joint
    return n, 10 * n, 11 * n


def load(model_name: str, *, arm=None):
    """``(MjModel, MjData)`` of a run's robot, as MuJoCo has it (the file's inertias).

    Parameters
    ----------
    model_name : str
        ``robot.model``: ``"paper-3r"`` (the shipped MJCF) or a URDF model (then
        ``arm``).
    arm : UrdfArm, optional
        The URDF arm, for URDF models.

    Raises
    ------
    ValueError
        If there is no MuJoCo model for ``model_name``.
    """
    import mujoco

    if model_name in MJCF:
        path = resources.files("adaptarm.robots").joinpath(MJCF[model_name])
        mj = mujoco.MjModel.from_xml_path(str(path))
    elif arm is not None and hasattr(arm, "path"):
        mj = mujoco.MjModel.from_xml_string(mjcf_from_urdf(arm.path, arm.locked))
        mj.dof_frictionloss[:] = 0.0  # Coulomb friction is adaptarm's (see the docstring)
    else:
        raise ValueError(f"simulation.plant: 'mujoco' has a model for {sorted(MJCF)} and "
                         f"the URDF models, not robot.model {model_name!r}")
    mj.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    return mj, mujoco.MjData(mj)


def attach(model, model_name: str, *, arm=None) -> tuple:
    """The loop's model tuple with MuJoCo appended: ``model + (MjModel, MjData, state)``.

    The run's true parameters ``model[4]`` set MuJoCo's joint damping (viscous
    friction) and, for URDF arms, its bodies: where they differ from the file's (a
    changed true value, a later payload event) the difference is added to the MuJoCo
    body of that joint (:func:`sync`).
    """
    mj, data = load(model_name, arm=arm)
    bodies = [int(mj.jnt_bodyid[j]) for j in range(mj.njnt)]
    original = {b: (float(mj.body_mass[b]), mj.body_ipos[b].copy(), mj.body_inertia[b].copy(),
                    mj.body_iquat[b].copy()) for b in bodies}
    pi_file = None  # the parameters MuJoCo's bodies have: the file's
    if arm is not None and hasattr(arm, "path"):
        from adaptarm.robots.urdf import urdf_arm

        pi_file = urdf_arm(arm.path, locked=arm.locked, tool_frame=arm.tool_frame).standard()
    state = {"pi": None, "bodies": bodies, "original": original, "pi0": pi_file}
    out = tuple(model) + (mj, data, state)
    sync(out)
    return out


def _body_parameters(mujoco, mass, ipos, inertia, iquat):
    """10 dynamic parameters (about the body origin) of a MuJoCo body's inertial."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, iquat)
    rot = rot.reshape(3, 3)
    return body_parameters(mass, ipos, rot @ np.diag(inertia) @ rot.T)


def sync(model) -> None:
    """Make MuJoCo's bodies and damping follow the model's true parameters ``model[4]``.

    For URDF arms the difference between a body's 10 parameters and the file's (a
    changed true value, a payload event) is added to the MuJoCo body of that joint
    (same frame: the URDF link's); the viscous coefficients become MuJoCo's joint
    damping.
    """
    import mujoco

    mj, state, pi = model[5], model[7], model[4]
    if state["pi"] is not None and np.array_equal(pi, state["pi"]):
        return
    n, iv, _ = _layout(model)
    mj.dof_damping[:n] = pi[iv:iv + n]
    if not isinstance(model[0], tuple) and state["pi0"] is not None:
        for j, b in enumerate(state["bodies"][:n]):
            delta = pi[10 * j:10 * j + 10] - state["pi0"][10 * j:10 * j + 10]
            if not np.any(delta):
                continue
            m, c, i_com = body_from_parameters(
                _body_parameters(mujoco, *state["original"][b]) + delta)
            principal, axes = np.linalg.eigh(i_com)
            if np.linalg.det(axes) < 0:
                axes[:, 0] = -axes[:, 0]
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, axes.reshape(9))
            mj.body_mass[b], mj.body_ipos[b] = m, c
            mj.body_inertia[b], mj.body_iquat[b] = np.maximum(principal, 0.0), quat
    state["pi"] = pi.copy()


def _coulomb(model, qd):
    n, _, ik = _layout(model)
    pi, mode, eps = model[4], model[2], model[3]
    return np.array([pi[ik + i] * planar.coulomb(qd[i], mode, eps) for i in range(n)])


def forward_dynamics(model, q, qd, tau, ws, out):
    """Plant acceleration from MuJoCo (``mj_forward``) into ``out`` (n,)."""
    import mujoco

    sync(model)
    mj, data = model[5], model[6]
    n = q.shape[0]
    data.qpos[:n] = q
    data.qvel[:n] = qd
    data.qfrc_applied[:n] = tau - _coulomb(model, qd)
    mujoco.mj_forward(mj, data)
    out[:] = data.qacc[:n]


def hold_torque(model, x, tau, period, substeps, ws, stages):
    """Hold ``tau`` over one period with MuJoCo's RK4; ``x`` = (q, qd) updated in place."""
    import mujoco

    sync(model)
    mj, data = model[5], model[6]
    n = tau.shape[0]
    data.qpos[:n] = x[:n]
    data.qvel[:n] = x[n:]
    mj.opt.timestep = period / substeps
    for _ in range(substeps):
        data.qfrc_applied[:n] = tau - _coulomb(model, data.qvel[:n])
        mujoco.mj_step(mj, data)
    x[:n] = data.qpos[:n]
    x[n:] = data.qvel[:n]
