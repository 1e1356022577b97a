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
are not applied here.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["Simulator", "plant_of"]


def plant_of(config, model, arm):
    """The plant a run of ``config`` moves: the model's own, or MuJoCo's.

    ``model`` and ``arm`` are :func:`adaptarm.inputs.prepare`'s model and
    ``meta["arm"]``; with ``simulation.plant = "mujoco"`` the motion is MuJoCo's and the
    regressor and mass matrix stay the model's
    (:class:`~adaptarm.plants.mujoco.MujocoPlant`).
    """
    if config.simulation.plant == "mujoco":
        from adaptarm.plants.mujoco import MujocoPlant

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
        from adaptarm.inputs import prepare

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
        from adaptarm.plants import integrator_state

        x, pi, qdd = self._start
        self._x, self._pi, self._qdd = x.copy(), pi.copy(), qdd.copy()
        self._next = 0
        self._state = integrator_state(self.n_joints)
        self.t = 0.0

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
        """The plant's true standard parameters now, shape (s,) (after the events due)."""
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
            If ``tau`` is not n finite numbers or ``period`` not a finite number > 0.
        RuntimeError
            If the plant's integrator could not meet its tolerance (the run's status
            "stopped: the plant's integrator ...").
        """
        from adaptarm.plants import acceleration, integrate

        tau = np.asarray(tau, dtype=float)
        if tau.shape != (self.n_joints,) or not np.all(np.isfinite(tau)):
            raise ValueError(f"tau: {self.n_joints} finite torques [N m] allowed; got "
                             f"shape {tau.shape}")
        if isinstance(period, bool) or not (isinstance(period, numbers.Real)
                                            and np.isfinite(period) and period > 0):
            raise ValueError(f"period: {period!r}; allowed: a finite number of seconds > 0")
        while self.t >= self._times[self._next]:  # plant events (a payload...)
            self._pi = self._pis[self._next].copy()
            self._next += 1
        n = self.n_joints
        self._x = integrate(self.plant, self._pi, self._x, tau, float(period),
                            self._substeps, state=self._state, **self._settings)
        self._qdd = acceleration(self.plant, self._pi, self._x[:n], self._x[n:], tau)
        self.t += float(period)
