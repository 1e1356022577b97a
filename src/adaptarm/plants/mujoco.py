"""MuJoCo as the plant: the held torque drives a MuJoCo model instead of our integrator.

``simulation.plant = "mujoco"`` runs the loop on its Python engine with MuJoCo's
forward dynamics and MuJoCo's RK4 (``mj_step``) between samples: the torque is applied
as ``qfrc_applied`` and held over ``substeps`` MuJoCo steps of ``T_k / substeps`` each,
so variable periods are honoured exactly. The controller side (its model, regressor,
estimator, supervisor) is unchanged. Coulomb friction, which MuJoCo models as a
constraint (``frictionloss``) rather than adaptarm's tanh or sign, is applied by
adaptarm as a force evaluated at the start of each MuJoCo step (our integrator
evaluates it at every RK4 stage: the two agree to first order in the step).

Models: the paper's arm, ``robots/mjcf/paper_3r.xml``, and every URDF arm, which MuJoCo
reads from the URDF text Pinocchio reads (the arm selected by ``robot.tip``, every other
joint fixed at its locked pose, geometry dropped: :func:`mjcf_from_urdf`); a file MuJoCo
refuses is one line naming ``simulation.plant`` (:func:`mujoco_problem`, checked with
the config).
Viscous friction is MuJoCo's joint damping, set from the run's true parameters; a
payload event on a URDF arm is added to the MuJoCo body of its joint
(:meth:`MujocoPlant.sync`).
"""

from __future__ import annotations

import contextlib
import copy
from importlib import resources

import numpy as np

from adaptarm.enums import Coulomb, Integrator
from adaptarm.robots import planar
from adaptarm.robots.filecache import by_file
from adaptarm.robots.urdf import body_from_parameters, body_parameters

#: MJCF files shipped with the package, by ``robot.model``.
MJCF = {"paper-3r": "mjcf/paper_3r.xml"}

#: Compiler options added to a URDF's ``<robot>`` (as its ``<mujoco>`` element) so MuJoCo
#: keeps every link and the file's inertias.
_COMPILER = {"discardvisual": "true", "fusestatic": "false", "balanceinertia": "false",
             "inertiafromgeom": "false"}


def mjcf_from_urdf(path: str, selection=()) -> str:
    """A URDF's text as MuJoCo loads it: the arm selected, inertias kept, no meshes.

    The text is the one Pinocchio reads (:func:`adaptarm.robots.urdf_select.prepare`:
    the chain to ``robot.tip``, every other joint fixed at its locked pose, mimic joints
    with their masters, negligible bodies as point masses, links and joints only), with
    compiler options that keep every link and the file's inertias.

    Parameters
    ----------
    path : str
        The URDF file.
    selection : Selection or sequence of str
        What moves (:class:`~adaptarm.robots.urdf_select.Selection`), or the joints to lock.

    Raises
    ------
    ValueError
        One line naming the field, as for Pinocchio's model.
    """
    import xml.etree.ElementTree as ET

    from adaptarm.robots.urdf_select import Selection, prepare

    root = ET.fromstring(prepare(path, Selection.of(selection)).text)
    compiler = ET.Element("mujoco")
    ET.SubElement(compiler, "compiler", _COMPILER)
    root.insert(0, compiler)
    return ET.tostring(root, encoding="unicode")


@by_file(maxsize=16)
def _urdf_model(path: str, selection, joints: tuple):
    """MuJoCo's model of a URDF arm, its joints checked against Pinocchio's ``joints``."""
    import mujoco

    try:
        mj = mujoco.MjModel.from_xml_string(mjcf_from_urdf(path, selection))
    except ValueError as exc:  # MuJoCo's compiler: "Error: ...\nElement name 'x', id 3"
        said = "; ".join(line.strip() for line in str(exc).splitlines() if line.strip())
        raise ValueError(f"simulation.plant: MuJoCo refuses robot.urdf {path!r}: {said}; "
                         "allowed: simulation.plant 'internal'") from None
    names = tuple(mj.joint(i).name for i in range(mj.njnt))
    if names != joints:
        raise ValueError(f"simulation.plant: MuJoCo's joints of robot.urdf {path!r} are "
                         f"{list(names)}, not the arm's {list(joints)}; allowed: "
                         "simulation.plant 'internal'")
    return mj


def mujoco_problem(arm) -> str | None:
    """Why MuJoCo cannot be a URDF arm's plant (one line), or None."""
    try:
        _urdf_model(arm.path, arm.selection, tuple(arm.joint_names))
    except ValueError as exc:
        return str(exc)
    return None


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
        If there is no MuJoCo model for ``model_name``, or MuJoCo refuses the URDF.
    """
    import mujoco

    if model_name in MJCF:
        path = resources.files("adaptarm.robots").joinpath(MJCF[model_name])
        mj = mujoco.MjModel.from_xml_path(str(path))
    elif arm is not None and hasattr(arm, "path"):
        mj = copy.copy(_urdf_model(arm.path, arm.selection, tuple(arm.joint_names)))
        mj.dof_frictionloss[:] = 0.0  # Coulomb friction is adaptarm's (see the docstring)
    else:
        raise ValueError(f"simulation.plant: 'mujoco' has a model for {sorted(MJCF)} and "
                         f"the URDF models, not robot.model {model_name!r}")
    mj.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    return mj, mujoco.MjData(mj)


def _body_parameters(mujoco, mass, ipos, inertia, iquat):
    """10 dynamic parameters (about the body origin) of a MuJoCo body's inertial."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, iquat)
    rot = rot.reshape(3, 3)
    return body_parameters(mass, ipos, rot @ np.diag(inertia) @ rot.T)


class MujocoPlant:
    """MuJoCo as the plant, with a robot model's regressor for the controller.

    Implements :class:`adaptarm.plants.Plant`: :meth:`forward_dynamics` and
    :meth:`hold_torque` are MuJoCo's, the rest is ``robot``'s (the controller's model).

    Parameters
    ----------
    robot : Plant
        The controller's model of the arm (its regressor and mass matrix).
    model_name : str
        ``robot.model``: ``"paper-3r"`` (the shipped MJCF) or a URDF model.
    arm : ParameterTable
        The arm (its friction layout; for URDF models, its file).
    """

    def __init__(self, robot, model_name: str, *, arm):
        import mujoco

        if hasattr(arm, "path"):
            # the loop runs interpreted: Pinocchio's C++ calls are the fast controller
            # model from Python (the tree kernels, same values, run as Python there)
            from adaptarm.plants.pinocchio import PinocchioPlant

            robot = PinocchioPlant(arm, robot.coulomb, robot.eps)
        self.robot, self.mujoco = robot, mujoco
        self.mj, self.data = load(model_name, arm=arm)
        self.n = arm.n_joints
        self.viscous, self.coulomb_at = arm.friction_offsets
        self.coulomb_mode, self.eps = int(robot.coulomb), float(robot.eps)
        self.bodies = [int(self.mj.jnt_bodyid[j]) for j in range(self.mj.njnt)]
        self.sameframe = {b: int(self.mj.body_sameframe[b]) for b in self.bodies}
        self.original = {b: (float(self.mj.body_mass[b]), self.mj.body_ipos[b].copy(),
                             self.mj.body_inertia[b].copy(), self.mj.body_iquat[b].copy())
                         for b in self.bodies}
        self.pi_file = None  # the parameters MuJoCo's bodies have: the file's
        if hasattr(arm, "path"):
            from adaptarm.robots.urdf import urdf_arm

            self.pi_file = urdf_arm(arm.path, selection=arm.selection,
                                    tool_frame=arm.tool_frame).standard()
        self._pi = None

    def workspace(self):
        """The robot model's workspace."""
        return self.robot.workspace()

    def regressor(self, q, qd, qd_r, qdd, ws, out):
        """The robot model's regressor (the controller's)."""
        self.robot.regressor(q, qd, qd_r, qdd, ws, out)

    def mass_matrix(self, pi, q, ws, out):
        """The robot model's mass matrix (the controller's)."""
        self.robot.mass_matrix(pi, q, ws, out)

    def sync(self, pi) -> None:
        """Make MuJoCo's bodies and damping follow the true parameters ``pi``.

        For URDF arms the difference between a body's 10 parameters and the file's (a
        changed true value, a payload event) is added to the MuJoCo body of that joint
        (same frame: the URDF link's); the viscous coefficients become MuJoCo's joint
        damping.
        """
        if self._pi is not None and np.array_equal(pi, self._pi):
            return
        n, mj = self.n, self.mj
        mj.dof_damping[:n] = pi[self.viscous:self.viscous + n]
        if self.pi_file is not None:
            for j, b in enumerate(self.bodies[:n]):
                delta = pi[10 * j:10 * j + 10] - self.pi_file[10 * j:10 * j + 10]
                if np.any(delta):
                    self._set_body(b, _body_parameters(self.mujoco, *self.original[b]) + delta)
                else:  # the file's body again (a payload taken off, a reset)
                    self._restore_body(b)
        self._pi = pi.copy()

    def _restore_body(self, b) -> None:
        """Body ``b`` as the file made it: its mass, inertial frame and inertia."""
        mass, ipos, inertia, iquat = self.original[b]
        self.mj.body_mass[b], self.mj.body_ipos[b] = mass, ipos
        self.mj.body_inertia[b], self.mj.body_iquat[b] = inertia, iquat
        self.mj.body_sameframe[b] = self.sameframe[b]

    def _set_body(self, b, values) -> None:
        m, c, i_com = body_from_parameters(values)
        principal, axes = np.linalg.eigh(i_com)
        if np.linalg.det(axes) < 0:
            axes[:, 0] = -axes[:, 0]
        quat = np.zeros(4)
        self.mujoco.mju_mat2Quat(quat, axes.reshape(9))
        self.mj.body_mass[b], self.mj.body_ipos[b] = m, c
        self.mj.body_inertia[b], self.mj.body_iquat[b] = np.maximum(principal, 0.0), quat
        # MuJoCo's compiler marks a body whose inertial frame has the body's orientation
        # (or origin) and then skips iquat (ipos) in its kinematics: no longer so
        self.mj.body_sameframe[b] = self.mujoco.mjtSameFrame.mjSAMEFRAME_NONE

    def _coulomb(self, pi, qd):
        k = self.coulomb_at
        return np.array([pi[k + i] * planar.coulomb(qd[i], self.coulomb_mode, self.eps)
                         for i in range(self.n)])

    @contextlib.contextmanager
    def _friction(self, pi):
        """The plant's Coulomb torque as MuJoCo's passive force while the block runs.

        A ``mjcb_passive`` callback, so every stage of MuJoCo's RK4 sees the friction of
        its own velocity (as adaptarm's integrators do); the callback in force before
        (MuJoCo's is process-wide) is put back after.
        """
        n, mode, eps, k = self.n, self.coulomb_mode, self.eps, pi[self.coulomb_at:]
        shape = getattr(planar.coulomb, "py_func", planar.coulomb)

        def passive(model, data):
            for i in range(n):
                data.qfrc_passive[i] -= k[i] * shape(float(data.qvel[i]), mode, eps)

        before = self.mujoco.get_mjcb_passive()
        self.mujoco.set_mjcb_passive(passive)
        try:
            yield
        finally:
            self.mujoco.set_mjcb_passive(before)

    def forward_dynamics(self, pi, q, qd, tau, ws, out):
        """Plant acceleration from MuJoCo (``mj_forward``) into ``out`` (n,)."""
        self.sync(pi)
        n, data = self.n, self.data
        data.qpos[:n] = q
        data.qvel[:n] = qd
        data.qfrc_applied[:n] = tau
        with self._friction(pi):
            self.mujoco.mj_forward(self.mj, data)
        out[:] = data.qacc[:n]

    def _advance(self, x, tau, period, steps) -> np.ndarray:
        """The state (2n,) after ``steps`` MuJoCo RK4 steps over ``period`` from ``x``."""
        n, data = self.n, self.data
        data.qpos[:n] = x[:n]
        data.qvel[:n] = x[n:]
        data.qfrc_applied[:n] = tau
        self.mj.opt.timestep = period / steps
        for _ in range(steps):
            self.mujoco.mj_step(self.mj, data)
        return np.concatenate([data.qpos[:n], data.qvel[:n]])

    def stiffness(self, pi, x) -> float:
        """The friction's rate [1/s] at ``x``: max_i (d friction_i / d qd_i) (M^-1)_ii."""
        n, data = self.n, self.data
        data.qpos[:n] = x[:n]
        data.qvel[:n] = x[n:]
        self.mujoco.mj_forward(self.mj, data)
        m = np.zeros((self.mj.nv, self.mj.nv))
        self.mujoco.mj_fullM(self.mj, data, m)
        inv = np.diag(np.linalg.inv(m[:n, :n]))
        slope = pi[self.viscous:self.viscous + n].copy()
        if self.coulomb_mode == Coulomb.TANH:
            slope += pi[self.coulomb_at:self.coulomb_at + n] / (
                self.eps * np.cosh(np.clip(x[n:] / self.eps, -350, 350)) ** 2)
        return float(np.max(slope * inv))

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
        """Hold ``tau`` over one period with MuJoCo's RK4; ``x`` = (q, qd) updated in place.

        The error of N MuJoCo steps over the period is estimated by Richardson's
        extrapolation against N/2 (``(x_N - x_{N/2}) / 15``, RK4 being of order 4).
        ``simulation.integrator = "rk4"``: N = ``sim.substeps`` (against 2N where N is
        odd), the estimate reported, not acted on. Otherwise N is doubled until that
        estimate of the whole interval meets ``simulation.rtol`` and ``atol`` (the last
        interval's N first; a per-interval tolerance, where the internal plant's is
        per step). ``qdd`` receives MuJoCo's acceleration at the end; ``out`` the work
        (every MuJoCo step, at 4 evaluations each) and the estimates, the stiffness as
        ``h lambda`` of :meth:`stiffness` at the start. False: the tolerance needs more
        than ``sim.max_steps`` steps.
        """
        self.sync(pi)
        n = self.n
        lam = self.stiffness(pi, x)
        fixed = sim.integrator == Integrator.RK4
        steps = sim.substeps if fixed or state.h <= 0.0 else max(2, round(period / state.h))
        steps += steps % 2  # N even: N / 2 is the coarse run
        work = 0
        with self._friction(pi):
            if fixed and sim.substeps % 2:  # N odd: against 2N, N kept
                kept, other = (self._advance(x, tau, period, sim.substeps),
                               self._advance(x, tau, period, 2 * sim.substeps))
                steps, work = sim.substeps, 3 * sim.substeps
            while not (fixed and sim.substeps % 2):
                other = self._advance(x, tau, period, steps // 2)
                kept = self._advance(x, tau, period, steps)
                work += steps + steps // 2
                weight = sim.atol + sim.rtol * np.maximum(np.abs(x), np.abs(kept))
                if fixed or float(np.max(np.abs(kept - other) / weight)) / 15.0 <= 1.0 \
                        or 2 * steps > sim.max_steps:
                    break
                steps *= 2
        weight = sim.atol + sim.rtol * np.maximum(np.abs(x), np.abs(kept))
        err = float(np.max(np.abs(kept - other) / weight)) / 15.0
        err *= 16.0 if fixed and sim.substeps % 2 else 1.0  # N's error from N against 2N
        ok = fixed or err <= 1.0
        out.plant_steps = steps
        out.plant_evals = 4 * work + 1
        out.plant_implicit = 0.0
        out.plant_error = err if ok else np.inf
        out.plant_stiffness = lam * period / steps
        x[:] = kept
        if not fixed:  # the next interval's first count
            grow = min(2.0, max(0.5, 0.9 * err ** -0.25)) if err > 0.0 else 2.0
            state.h = period / max(2, round(steps / grow))
        self.forward_dynamics(pi, x[:n], x[n:], tau, ws, qdd)
        return ok
