"""The controller alone, for your own control loop: ``tau, T = controller.step(t, q, qd)``.

It is the simulator's own code: :func:`adaptarm.simulate._controller` (reference,
sampling law, loss and supervisor, estimator, control law, limits) and
:func:`adaptarm.simulate.commit`, compiled together (run as Python over Pinocchio for
URDF arms), on the arrays
:func:`adaptarm.inputs.prepare` builds from a config. A test drives a plant with it
and gets the simulator's record bit for bit.

Example::

    ctl = adaptarm.Controller(adaptarm.load_scenario("paper-5.2"))
    t = 0.0
    while t < 1.0:
        q, qd, qdd = read_sensors()            # qdd only for estimator.acceleration = "ideal"
        tau, period = ctl.step(t, q, qd, qdd)  # hold tau until t + period
        apply(tau); t += period
"""

from __future__ import annotations

import types

import numpy as np

from adaptarm._jit import kernel
from adaptarm.control.faults import FAULT_DROPPED, FAULT_NONFINITE, FAULT_OK
from adaptarm.simulate import (
    CONTROLLER_OUTPUTS,
    _controller,
    commit,
    compiles,
    make_buffers,
    python_env,
    python_functions,
)


def _step_code(model, ctrl, est, sup, traj, timing, safety, state, buf, t, fault):
    k = state[8][0]
    state[7][0] = t
    out = _controller(model, ctrl, est, sup, traj, timing, safety, state, buf, k, t, fault)
    commit(state, buf, k, t, out[0], fault == 0)
    return out


_step = kernel(_step_code)


def _python_step(config):
    """:func:`_step_code` as Python, with the config's model functions (URDF arms)."""
    env = python_env(*python_functions(config))
    return types.FunctionType(_step_code.__code__, env, "_step_python"), env["make_buffers"]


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
    Planar models run compiled (about 17 us a call from Python, most of it the call
    itself); URDF models (and ``simulation.engine = "python"``) run the same code as
    Python over Pinocchio (``benchmarks/bench_step.py`` has both figures).
    """

    def __init__(self, config):
        self.config = config
        self.compiled = compiles(config)
        if self.compiled:
            self._step_fn, self._make_buffers = _step, make_buffers
        else:
            self._step_fn, self._make_buffers = _python_step(config)
        self.reset()

    def reset(self) -> None:
        """Back to the initial estimate, gain and supervisor state (sample 0)."""
        from adaptarm.inputs import prepare

        args, meta = prepare(self.config, lean=True)
        (self._model, self._ctrl, self._est, self._sup, self._traj, self._timing, _,
         self._safety, self._state, _) = args
        self.param_names = meta["unknown"]
        self.n_joints = meta["arm"].n_joints
        a_unknown = self._ctrl[0]
        self._buf = self._make_buffers(self._model, self.n_joints, a_unknown.shape[0],
                                       a_unknown.shape[1])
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
            no reading. A reading with NaN/Inf is rejected. Either way the last torque
            is held and the estimator and supervisor skip this sample.
        qdd : array_like, shape (n,), optional
            Measured acceleration just before ``t`` [rad/s^2]; needed when
            ``estimator.acceleration = "ideal"`` (the other sources use ``qd``).

        Returns
        -------
        tau : ndarray, shape (n,)
            Torque [N m], saturated to ``controller.tau_max`` if set.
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
        buf_q, buf_qd = self._buf[16], self._buf[17]
        if q is None or qd is None:
            fault = FAULT_DROPPED
        else:
            buf_q[:] = self._vector("q", q)
            buf_qd[:] = self._vector("qd", qd)
            fault = FAULT_OK if (np.all(np.isfinite(buf_q)) and np.all(np.isfinite(buf_qd))) \
                else FAULT_NONFINITE
        if qdd is not None:
            self._state[6][:] = self._vector("qdd", qdd)
        elif self.config.estimator.acceleration == "ideal" and self._state[8][0] > 0:
            raise ValueError("qdd: estimator.acceleration = 'ideal' needs the measured "
                             "acceleration; pass qdd or choose 'difference' or 'filtered'")
        out = self._step_fn(self._model, self._ctrl, self._est, self._sup, self._traj,
                            self._timing, self._safety, self._state, self._buf, t, fault)
        self._t_last = t
        self.last = dict(zip(CONTROLLER_OUTPUTS, (float(v) for v in out), strict=True))
        self.last["fault"] = int(fault)
        return self._buf[24].copy(), float(out[0])

    @property
    def p_hat(self) -> np.ndarray:
        """The current estimate (the one the next step uses), shape (r,)."""
        return self._state[1].copy()
