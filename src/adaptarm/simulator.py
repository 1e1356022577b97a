"""``adaptarm.Simulator``: the plant a config describes, stepped by your own loop.

The simulator's side of do-mpc's split between the model a controller believes and the
plant it drives: :class:`~adaptarm.Controller` is the controller of a config, and
:class:`Simulator` is its plant (the arm with its true parameters and payload events,
or MuJoCo's, as ``simulation.plant`` says), integrated as :func:`adaptarm.simulate`
integrates it (``simulation.integrator``, ``rtol``, ``atol``, ``max_steps``,
``substeps``). A loop of the two gives the simulator's record bit for bit
(``tests/test_controller.py``)::

    ctl, sim = adaptarm.Controller(cfg), adaptarm.Simulator(cfg)
    while sim.t < cfg.simulation.duration:
        tau, period = ctl.step(sim.t, sim.q, sim.qd, sim.qdd)
        sim.step(tau, period)

The readings are the plant's true state: the config's sensor faults (``faults``: noise,
quantization, dropped or non-finite readings) are the simulator's model of a sensor and
are not applied here. Two differences from :func:`adaptarm.simulate` remain:

- ``simulate()`` stops a run whose state leaves ``simulation.max_abs_q`` /
  ``max_abs_qd`` or whose estimate's M_hat(q) is not positive definite; the pair goes
  on (``Simulator.status`` says when the state is out of bounds; the M_hat check is
  made by neither).
- With ``simulation.plant = "mujoco"`` on a URDF arm, ``simulate()``'s controller reads
  Pinocchio's regressor (its run is interpreted) and ``Controller`` the compiled tree
  kernels: the torques agree to about 1e-13 relative, not bit for bit.
"""

from __future__ import annotations

import numbers

import numpy as np

from adaptarm.control.safety import check
from adaptarm.enums import STATUS_MESSAGES, Status
from adaptarm.inputs import prepare
from adaptarm.plants import acceleration, integrate, integrator_state

__all__ = ["Simulator", "plant_of"]


def plant_of(config, model, arm):
    """The plant a run of ``config`` moves: the model's own, or MuJoCo's.

    ``model`` and ``arm`` are :func:`adaptarm.inputs.prepare`'s model and
    ``meta["arm"]``; with ``simulation.plant = "mujoco"`` the motion is MuJoCo's and the
    regressor and mass matrix stay the model's
    (:class:`~adaptarm.plants.mujoco.MujocoPlant`).
    """
    if config.simulation.plant == "mujoco":
        from adaptarm.plants.mujoco import MujocoPlant  # MuJoCo imported for its runs only

        return MujocoPlant(model.plant, config.robot.model, arm=arm)
    return model.plant


class Simulator:
    """The plant of ``config``, one held torque at a time.

    Parameters
    ----------
    config : Config
        The run whose plant this is (its robot, events, initial state, integration).

    Attributes
    ----------
    t : float
        The plant's time [s]: the sum of the periods stepped.
    n_joints : int
        n.
    plant : Plant
        The plant object (:class:`adaptarm.plants.Plant`).
    """

    def __init__(self, config):
        self.config = config.checked()
        model, data, _, meta = prepare(self.config, lean=True)
        self.plant = plant_of(self.config, model, meta["arm"])
        self._start = (data.plant.x.copy(), data.plant.pi.copy(), data.plant.qdd.copy())
        self._times = model.simulation.event_times.copy()
        self._pis = model.simulation.event_pis.copy()
        sim = self.config.simulation
        self._substeps = int(sim.substeps)
        self._settings = dict(integrator=sim.integrator, rtol=float(sim.rtol),
                              atol=float(sim.atol), max_steps=int(sim.max_steps))
        self.n_joints = int(data.plant.qdd.shape[0])
        self.reset()

    def reset(self) -> None:
        """Back to t = 0: the initial state, the true parameters before any event."""
        x, pi, qdd = self._start
        self._x, self._pi, self._qdd = x.copy(), pi.copy(), qdd.copy()
        self._next = 0
        self._state = integrator_state(self.n_joints)
        self.t = 0.0
        self._events()

    def __getstate__(self) -> dict:
        """The config and the plant's state; a copy or a pickle makes its plant anew.

        MuJoCo's model cannot be pickled: it is loaded again from the config.
        """
        return {"config": self.config, "x": self._x, "pi": self._pi, "qdd": self._qdd,
                "next": self._next, "t": self.t, "integrator": self._state}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["config"])
        self._x, self._pi, self._qdd = state["x"], state["pi"], state["qdd"]
        self._next, self.t, self._state = state["next"], state["t"], state["integrator"]

    def _events(self) -> None:
        """The true parameters of the events due at ``t`` (a payload...)."""
        while self._next < len(self._pis) and self.t >= self._times[self._next]:
            self._pi = self._pis[self._next].copy()
            self._next += 1

    @property
    def status(self) -> str:
        """``"ok"``, or why :func:`adaptarm.simulate` would have stopped at this state.

        The plant state's check of the loop (:func:`adaptarm.control.safety.check`:
        ``simulation.max_abs_q``, ``max_abs_qd``), said as a run's ``status`` says it;
        the estimate's checks are the controller's (:attr:`adaptarm.Controller.status`).
        """
        sim = self.config.simulation
        code = check(self._x, np.zeros(0), sim.max_abs_q, sim.max_abs_qd, np.inf)
        status = STATUS_MESSAGES[Status(code)]
        return status if code == Status.OK else f"{status} at t={self.t:.6g} s"

    @property
    def q(self) -> np.ndarray:
        """Joint angles now, shape (n,) [rad] (a copy)."""
        return self._x[:self.n_joints].copy()

    @property
    def qd(self) -> np.ndarray:
        """Joint rates now, shape (n,) [rad/s] (a copy)."""
        return self._x[self.n_joints:].copy()

    @property
    def qdd(self) -> np.ndarray:
        """Joint accelerations now under the last torque held, shape (n,) [rad/s^2].

        The 'ideal' acceleration reading the simulator gives its controller; zero
        before the first step.
        """
        return self._qdd.copy()

    @property
    def pi(self) -> np.ndarray:
        """The plant's true standard parameters now, shape (s,).

        Those of the events due at ``t`` included: an event at ``t`` acts from ``t`` on.
        """
        return self._pi.copy()

    def step(self, tau, period: float) -> None:
        """Hold ``tau`` over ``[t, t + period)``: the events due at ``t`` first.

        Parameters
        ----------
        tau : array_like, shape (n,)
            The torque held [N m].
        period : float
            How long [s], > 0.

        Raises
        ------
        ValueError
            If ``tau`` is not n finite real numbers (a masked array, text, complex
            numbers refused) or ``period`` not a finite number > 0 with ``t + period``
            finite.
        RuntimeError
            If the plant's integrator could not meet its tolerance (the run's status
            "stopped: the plant's integrator ..."), or the state it reached is not
            finite. The plant is then left as it was.
        """
        tau = _torque(tau, self.n_joints)
        if isinstance(period, bool) or not isinstance(period, numbers.Real) or \
                not np.isfinite(period) or period <= 0 or not np.isfinite(self.t + period):
            raise ValueError(f"period: {period!r}; allowed: a finite number of seconds > 0 "
                             f"(t + period finite)")
        n = self.n_joints
        x = integrate(self.plant, self._pi, self._x, tau, float(period), self._substeps,
                      state=self._state, **self._settings)
        if not np.all(np.isfinite(x)):
            raise RuntimeError(f"the plant's state is not finite after holding tau over "
                               f"{float(period):g} s from t = {self.t:.6g} s (the step "
                               f"too long for simulation.integrator = "
                               f"{self._settings['integrator']!r}?)")
        self._x = x
        self._qdd = acceleration(self.plant, self._pi, x[:n], x[n:], tau)
        self.t += float(period)
        self._events()


def _torque(tau, n: int) -> np.ndarray:
    """``tau`` as n finite float64 torques, or a one-line ``ValueError`` saying why not."""
    if isinstance(tau, np.ma.MaskedArray) and np.ma.is_masked(tau):
        raise ValueError(f"tau: masked values; allowed: {n} finite torques [N m]")
    a = np.asarray(tau)
    if a.dtype.kind not in "iuf":
        raise ValueError(f"tau: {a.dtype} values; allowed: {n} finite real torques [N m]")
    if a.shape != (n,):
        raise ValueError(f"tau: shape {a.shape}; allowed: ({n},), torques [N m]")
    a = a.astype(float)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"tau: {a.tolist()}; allowed: {n} finite torques [N m]")
    return a
