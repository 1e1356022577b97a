"""URDF arms as a plant: Pinocchio's regressor, mass matrix and ABA (a Python family).

:class:`PinocchioPlant` implements :class:`adaptarm.plants.Plant` with Pinocchio's
C++ calls. URDF runs use the compiled family :mod:`adaptarm.plants.tree`; this one is
its independent reference in the tests, and the controller's model when MuJoCo is the
plant (the loop then runs interpreted, where these C++ calls are the fast ones). The
plant's inertias and friction follow the standard vector ``pi`` it is given (a payload
event rewrites it), so plant and regressor share one parameter vector.
"""

from __future__ import annotations

import numpy as np

from adaptarm.plants.integrators import hold
from adaptarm.robots import planar
from adaptarm.robots.tree import pin_configuration
from adaptarm.robots.urdf import body_from_parameters

_coulomb = getattr(planar.coulomb, "py_func", planar.coulomb)


def inertia_from_parameters(pin, values):
    """A ``pin.Inertia`` from 10 dynamic parameters (origin inertia), mass 0 allowed."""
    m, c, i_com = body_from_parameters(values)
    return pin.Inertia(m, c, i_com)


class PinocchioPlant:
    """A :class:`~adaptarm.robots.urdf.UrdfArm` as a plant (:class:`adaptarm.plants.Plant`).

    Parameters
    ----------
    arm : UrdfArm
        The model (its file's kinematics; inertias come from parameter vectors).
    mode : int
        Coulomb shape, :class:`~adaptarm.enums.Coulomb`.
    eps : float
        Velocity scale of the tanh shape [rad/s].
    """

    def __init__(self, arm, mode: int, eps: float):
        import pinocchio as pin

        self.pin = pin
        self.n = arm.n_joints
        self.coulomb, self.eps = int(mode), float(eps)
        self.kin = arm.pin_model()            # regressors: inertias play no part
        self.kin_data = self.kin.createData()
        self.kin0 = arm.pin_model()           # the same without gravity: M's columns
        self.kin0.gravity = pin.Motion.Zero()
        self.kin0_data = self.kin0.createData()
        self.plant = arm.pin_model()          # ABA: inertias from the true parameters
        self.plant_data = self.plant.createData()
        self._plant_pi = None
        self._zero = np.zeros(self.n)

    def friction(self, pi, qd, out) -> None:
        """Viscous and Coulomb friction torque of parameters ``pi`` at rates ``qd``."""
        n = self.n
        for i in range(n):
            out[i] = (pi[10 * n + i] * qd[i]
                      + pi[11 * n + i] * _coulomb(float(qd[i]), self.coulomb, self.eps))

    def workspace(self):
        """No scratch: Pinocchio keeps its own data."""
        return None

    def regressor(self, q, qd, qd_r, qdd, ws, out) -> None:
        """Fill ``out`` (n, 12 n): ``Y pi = M qdd + C(q, qd) qd_r + G + F(qd)``.

        With ``qd_r`` the same array as ``qd`` this is the inverse-dynamics regressor (one call of
        ``computeJointTorqueRegressor``). Otherwise (Slotine and Li) the velocity term
        is the symmetric bilinear form of the Christoffel symbols, by polarization:
        ``h(a, b) = (h(a + b, a + b) - h(a - b, a - b)) / 4``, ``h(v, v) = C(q, v) v``,
        so ``M - 2C`` of that C is skew-symmetric (tests/test_urdf.py).
        """
        pin, m, d, n = self.pin, self.kin, self.kin_data, self.n
        nb = 10 * n
        q = pin_configuration(m, q)  # continuous joints: (cos, sin)
        if qd_r is qd:
            out[:, :nb] = pin.computeJointTorqueRegressor(m, d, q, qd, qdd)
        else:
            y = pin.computeJointTorqueRegressor(m, d, q, self._zero, qdd).copy()
            y += 0.25 * pin.computeJointTorqueRegressor(self.kin0, self.kin0_data, q,
                                                        qd + qd_r, self._zero)
            y -= 0.25 * pin.computeJointTorqueRegressor(self.kin0, self.kin0_data, q,
                                                        qd - qd_r, self._zero)
            out[:, :nb] = y
        out[:, nb:] = 0.0
        for i in range(n):
            out[i, nb + i] = qd[i]
            out[i, nb + n + i] = _coulomb(float(qd[i]), self.coulomb, self.eps)

    def inverse_dynamics_regressor(self, q, qd, qdd) -> np.ndarray:
        """``Y(q, qd, qdd)``, shape (n, 12 n), as a new array (:meth:`regressor`)."""
        out = np.zeros((self.n, 12 * self.n))
        self.regressor(q, qd, qd, qdd, None, out)
        return out

    def mass_matrix(self, pi, q, ws, out) -> None:
        """Fill ``out`` (n, n) with M(q) of standard parameters ``pi`` (any values).

        Column j is the gravity-free regressor at ``(q, 0, e_j)`` times ``pi``: linear
        in ``pi``, so an estimate need not be a physical body.
        """
        pin, n = self.pin, self.n
        acc = np.zeros(n)
        body = pi[:10 * n]
        q = pin_configuration(self.kin0, q)
        for j in range(n):
            acc[j] = 1.0
            out[:, j] = pin.computeJointTorqueRegressor(self.kin0, self.kin0_data, q,
                                                        self._zero, acc) @ body
            acc[j] = 0.0

    def sync(self, pi) -> None:
        """Make the ABA plant's inertias those of the standard vector ``pi`` (cached)."""
        if self._plant_pi is not None and np.array_equal(pi, self._plant_pi):
            return
        for b in range(self.n):
            self.plant.inertias[b + 1] = inertia_from_parameters(self.pin,
                                                                 pi[10 * b:10 * b + 10])
        self._plant_pi = np.array(pi, copy=True)

    def forward_dynamics(self, pi, q, qd, tau, ws, out) -> None:
        """Fill ``out`` (n,) with qdd of the arm ``pi`` under ``tau``: ABA with friction."""
        self.sync(pi)
        net = np.empty(self.n)
        self.friction(pi, qd, net)
        out[:] = self.pin.aba(self.plant, self.plant_data, pin_configuration(self.plant, q), qd,
                              tau - net)

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out) -> bool:
        """The plant over a hold interval (:func:`adaptarm.plants.integrators.hold`)."""
        return hold(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out)
