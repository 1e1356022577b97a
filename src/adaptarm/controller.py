"""The controller alone, for your own control loop: ``tau, T = controller.step(t, q, qd)``.

It is the simulator's own code: :func:`adaptarm.control.sample.controller_sample`
(reference, sampling law, loss and supervisor, estimator, control law, limits) and
:func:`adaptarm.control.sample.commit`, compiled together (run as Python with
``simulation.engine = "python"``), on the structures :mod:`adaptarm.inputs` builds from a
config. A test drives a plant with it and gets the simulator's record bit for bit.

Example::

    ctl = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
    t = 0.0
    while t < 1.0:
        q, qd, qdd = read_sensors()            # qdd only for estimator.acceleration = "ideal"
        tau, period = ctl.step(t, q, qd, qdd)  # hold tau until t + period
        apply(tau); t += period
"""

from __future__ import annotations

import numpy as np

from adaptarm.control.sample import commit, controller_sample
from adaptarm.enums import STATUS_MESSAGES, Fault, Status
from adaptarm.jit import kernel
from adaptarm.plants import compiles
from adaptarm.structures import SCALARS, make_scratch, records

#: What :attr:`Controller.last` holds after a step (record names, ``adaptarm.results``).
CONTROLLER_OUTPUTS = ("period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "loss",
                      "loss_pred", "rho", "supervisor_action", "trace_guard")


def _step(model, ctl, s, t, fault, out_rows):
    """Sample k at the caller's instant ``t``: the controller's sample, then the commit."""
    ctl.clock[0].t = t
    out = out_rows[0]
    fault = controller_sample(model, ctl, s, t, fault, out)
    out.fault = fault
    commit(ctl, s, t, out.period, fault == Fault.OK)


_compiled_step = kernel(_step)


class Controller:
    """The adaptive controller of a config, one sample at a time.

    Parameters
    ----------
    config : Config
        The run's settings; its robot is the model the controller believes, its
        trajectory the reference, its estimator, supervisor and sampling law the
        algorithms. Plant-side settings (faults, duration, substeps) are not used.

    Notes
    -----
    Planar and URDF models run compiled (about 17 us a call from Python for the paper
    arm, most of it the call itself); ``simulation.engine = "python"`` runs the same code
    as Python (``benchmarks/bench_step.py`` has both figures).
    """

    def __init__(self, config):
        from adaptarm.engine import check_arguments

        check_arguments(config)
        self.config = config
        self.reset()

    def reset(self) -> None:
        """Back to the initial estimate, gain and supervisor state (sample 0)."""
        from adaptarm.inputs import build_model, controller_data

        model, rob = build_model(self.config, lean=True)
        self._model = model
        self._data = controller_data(self.config, rob)
        self.param_names = rob.unknown
        self.n_joints = rob.n_joints
        a_unknown = model.controller.a_unknown
        self._scratch = make_scratch(model.plant, self.n_joints, a_unknown.shape[0],
                                     a_unknown.shape[1])
        self._out = records(SCALARS)
        self.compiled = self.config.simulation.engine != "python" and compiles(model.plant)
        self._step_fn = _compiled_step if self.compiled else _step
        self._t_last = -np.inf
        self.last = {}

    def _vector(self, name, value):
        arr = np.asarray(value, dtype=float)
        if arr.shape != (self.n_joints,):
            raise ValueError(f"{name}: shape {arr.shape}; allowed: ({self.n_joints},)")
        return arr

    def step(self, t: float, q, qd, qdd=None) -> tuple[np.ndarray, float]:
        """One sample: the torque to hold from ``t`` and the period to hold it for.

        Parameters
        ----------
        t : float
            Sample instant [s], not before the previous one.
        q, qd : array_like, shape (n,), or None
            Measured angles [rad] and rates [rad/s]; ``None`` for a sample that brought
            no reading. A reading with NaN/Inf, or beyond ``simulation.max_abs_q`` /
            ``max_abs_qd`` (physically absurd), is rejected. Either way the last torque
            is held and the estimator and supervisor skip this sample (``last["fault"]``).
        qdd : array_like, shape (n,), optional
            Measured acceleration just before ``t`` [rad/s^2]; needed when
            ``estimator.acceleration = "ideal"`` (the other sources use ``qd``); NaN/Inf
            in it rejects the reading too.

        Returns
        -------
        tau : ndarray, shape (n,)
            Torque [N m], saturated to ``controller.tau_max`` if set. Always finite: if
            the estimate or the torque would not be (an absurd but finite reading can
            overflow), the controller is diverged (:attr:`status`) and holds its last
            torque until :meth:`reset`.
        period : float
            T_k [s]: the sampling law's choice for the next interval.

        Raises
        ------
        ValueError
            For a shape, a time going backwards, or a missing ``qdd``.
        """
        t = float(t)
        if not np.isfinite(t) or t < self._t_last:
            raise ValueError(f"t: {t}; allowed: finite and >= the previous step's "
                             f"{self._t_last}")
        s = self._scratch
        if q is None or qd is None:
            fault = Fault.DROPPED
        else:
            s.q[:] = self._vector("q", q)
            s.qd[:] = self._vector("qd", qd)
            fault = Fault.OK if (np.all(np.isfinite(s.q)) and np.all(np.isfinite(s.qd))) \
                else Fault.NONFINITE
        if qdd is not None:
            s.qdd[:] = self._vector("qdd", qdd)
            if fault == Fault.OK and not np.all(np.isfinite(s.qdd)):
                fault = Fault.NONFINITE
        elif self.config.estimator.acceleration == "ideal" and self._data.clock.k[0] > 0:
            raise ValueError("qdd: estimator.acceleration = 'ideal' needs the measured "
                             "acceleration; pass qdd or choose 'difference' or 'filtered'")
        self._t_last = t
        if self._data.clock.status[0] != Status.OK:  # diverged: hold until reset()
            self.last = {"fault": int(fault), "status": self.status}
            return self._data.tau_prev.copy(), float(self._data.clock.period[0])
        self._step_fn(self._model, self._data, s, t, int(fault), self._out)
        out = self._out[0]
        self.last = {name: float(out[name]) for name in CONTROLLER_OUTPUTS}
        self.last["fault"] = int(out.fault)
        self.last["status"] = self.status
        return s.tau.copy(), float(out.period)

    @property
    def status(self) -> str:
        """``"ok"``, or why the controller diverged (it then holds its last torque)."""
        return STATUS_MESSAGES[Status(int(self._data.clock.status[0]))]

    @property
    def p_hat(self) -> np.ndarray:
        """The current estimate (the one the next step uses), shape (r,)."""
        return self._data.p_hat.copy()
