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
from numba.typed import List

from adaptarm.control.sample import commit, controller_sample
from adaptarm.enums import STATUS_MESSAGES, Fault, Status
from adaptarm.jit import inline_kernel, kernel
from adaptarm.plants import compiles
from adaptarm.structures import SCALARS, make_scratch, records

#: What :attr:`Controller.last` holds after a step (record names, ``adaptarm.results``).
CONTROLLER_OUTPUTS = ("period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "loss",
                      "loss_pred", "rho", "supervisor_action", "trace_guard")


def _step(model, ctl, s, t, q, qd, qdd, reading, out_rows, tau):
    """Sample k at ``t`` from the reading ``q``, ``qd``, ``qdd``: the torque into ``tau``.

    ``reading``: 0 none (a dropped sample), 1 ``q`` and ``qd``, 2 those and ``qdd``. A
    reading with NaN/Inf is rejected here (the fault NONFINITE). Then the controller's
    sample and the commit, as the simulator runs them; a diverged controller holds its
    last torque. Returns the period T_k [s]; the sample's scalars are in ``out_rows[0]``.
    """
    out = out_rows[0]
    clock = ctl.clock[0]
    n = s.q.shape[0]
    fault = Fault.DROPPED.value if reading == 0 else Fault.OK.value
    for i in range(n if reading > 0 else 0):
        s.q[i] = q[i]
        s.qd[i] = qd[i]
        if not (np.isfinite(q[i]) and np.isfinite(qd[i])):
            fault = Fault.NONFINITE.value
    for i in range(n if reading == 2 else 0):
        s.qdd[i] = qdd[i]
        if not np.isfinite(qdd[i]):
            fault = Fault.NONFINITE.value
    if clock.status != Status.OK:  # diverged: hold until reset()
        out.fault = fault
        for i in range(n):
            tau[i] = ctl.tau_prev[i]
        return clock.period
    clock.t = t
    fault = controller_sample(model, ctl, s, t, fault, out)
    out.fault = fault
    commit(ctl, s, t, out.period, fault == Fault.OK)
    for i in range(n):
        tau[i] = s.tau[i]
    return out.period


_compiled_step = kernel(_step)
_inlined_step = inline_kernel(_step)


def _box(model, data, scratch, rows):
    """The controller's structures held on the compiled side: a one-item typed list.

    Entering compiled code with the structures themselves types and unboxes every array
    of them, each call (tens of microseconds); a typed list is one pointer to unbox.
    The list holds the same buffers: what a step writes, the Python side reads.
    """
    box = List()
    box.append((model, data, scratch, rows))
    return box


def _boxed_step(box, t, q, qd, qdd, reading, tau):
    """:func:`_step` on the structures of a :func:`_box` (the compiled step's entry)."""
    model, data, scratch, rows = box[0]
    return _inlined_step(model, data, scratch, t, q, qd, qdd, reading, rows, tau)


_compiled_box = kernel(_box)
_compiled_boxed_step = kernel(_boxed_step)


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
    Planar and URDF models run compiled; ``simulation.engine = "python"`` runs the same
    code as Python. The first step builds the compiled step (or loads it from the disk
    cache): call :meth:`warm_up` first in a real-time loop. What a call costs, and its
    latency percentiles: ``benchmarks/bench_step.py``, ``benchmarks/bench_step_latency.py``
    (docs/benchmarks.md).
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
        self._model, self._robot = model, rob
        self._data = controller_data(self.config, rob)
        self.param_names = rob.unknown
        self.n_joints = rob.n_joints
        a_unknown = model.controller.a_unknown
        self._scratch = make_scratch(model.plant, self.n_joints, a_unknown.shape[0],
                                     a_unknown.shape[1])
        self._out = records(SCALARS)
        self.compiled = self.config.simulation.engine != "python" and compiles(model.plant)
        self._box = None  # built by the first step, or by warm_up()
        self._t_last = -np.inf
        self._started = False  # a step was taken since reset()
        self._shape = (self.n_joints,)
        self._none = np.zeros(self.n_joints)  # a reading's place where none came
        self._needs_qdd = self.config.estimator.acceleration == "ideal"

    def warm_up(self) -> float:
        """Build, or load from Numba's disk cache, everything a step runs; the seconds taken.

        Call it before a real-time loop: after it no step compiles, imports or builds
        anything, so the first step costs what the others do. It runs one step on a
        throwaway copy of the controller's state: the controller itself is untouched
        (its next step is still sample 0).
        """
        import time

        from adaptarm.inputs import controller_data

        start = time.perf_counter()
        data = controller_data(self.config, self._robot)
        a_unknown = self._model.controller.a_unknown
        scratch = make_scratch(self._model.plant, self.n_joints, a_unknown.shape[0],
                               a_unknown.shape[1])
        reading = np.zeros(self.n_joints)
        if self.compiled:
            _compiled_boxed_step(_compiled_box(self._model, data, scratch, records(SCALARS)),
                                 0.0, reading, reading, reading, 2, np.empty(self.n_joints))
            self._boxed()
        else:
            _step(self._model, data, scratch, 0.0, reading, reading, reading, 2,
                  records(SCALARS), np.empty(self.n_joints))
        return time.perf_counter() - start

    def _boxed(self):
        """The structures as the compiled step takes them (:func:`_box`), made once."""
        if self._box is None:
            self._box = _compiled_box(self._model, self._data, self._scratch, self._out)
        return self._box

    def _vector(self, name, value):
        if type(value) is np.ndarray and value.dtype == np.float64 and \
                value.shape == self._shape:
            return value  # as it comes (the kernel only reads it)
        arr = np.asarray(value, dtype=float)
        if arr.shape != self._shape:
            raise ValueError(f"{name}: shape {arr.shape}; allowed: ({self.n_joints},)")
        return arr

    def step(self, t: float, q, qd, qdd=None, *, out=None) -> tuple[np.ndarray, float]:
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
        out : ndarray, shape (n,), float64, optional
            Where to write the torque (and returned): a call then allocates nothing.

        Returns
        -------
        tau : ndarray, shape (n,)
            Torque [N m] (``out`` if given, else a new array), saturated to
            ``controller.tau_max`` if set. Always finite: if the estimate or the torque
            would not be (an absurd but finite reading can overflow), the controller is
            diverged (:attr:`status`) and holds its last torque until :meth:`reset`.
        period : float
            T_k [s]: the sampling law's choice for the next interval.

        Raises
        ------
        ValueError
            For a shape, a time going backwards, or a missing ``qdd``.
        """
        t = float(t)
        if not t >= self._t_last or t == np.inf:  # NaN fails the first
            raise ValueError(f"t: {t}; allowed: finite and >= the previous step's "
                             f"{self._t_last}")
        if q is None or qd is None:
            reading, q, qd = 0, self._none, self._none
        else:
            reading, q, qd = 1, self._vector("q", q), self._vector("qd", qd)
        if qdd is not None:
            qdd = self._vector("qdd", qdd)
            reading = 2 if reading else 0
        elif self._needs_qdd and self._started:
            raise ValueError("qdd: estimator.acceleration = 'ideal' needs the measured "
                             "acceleration; pass qdd or choose 'difference' or 'filtered'")
        else:
            qdd = self._none
        if out is None:
            out = np.empty(self.n_joints)
        elif not (type(out) is np.ndarray and out.dtype == np.float64 and
                  out.shape == self._shape and out.flags.c_contiguous and
                  out.flags.writeable):
            raise ValueError(f"out: allowed: a writable C-contiguous float64 array of shape "
                             f"({self.n_joints},)")
        self._t_last = t
        self._started = True
        if self.compiled:
            box = self._box if self._box is not None else self._boxed()
            period = _compiled_boxed_step(box, t, q, qd, qdd, reading, out)
        else:
            period = _step(self._model, self._data, self._scratch, t, q, qd, qdd, reading,
                           self._out, out)
        return out, period

    @property
    def last(self) -> dict:
        """The last step's scalars, read from its record row when asked.

        The record's names (:data:`CONTROLLER_OUTPUTS`), ``fault`` and ``status``; empty
        before the first step.
        """
        if not self._started:
            return {}
        row = dict(zip(SCALARS.names, self._out.view(np.ndarray).tolist()[0], strict=True))
        last = {name: float(row[name]) for name in CONTROLLER_OUTPUTS}
        last["fault"] = int(row["fault"])
        last["status"] = self.status
        return last

    @property
    def status(self) -> str:
        """``"ok"``, or why the controller diverged (it then holds its last torque)."""
        return STATUS_MESSAGES[Status(int(self._data.clock.status[0]))]

    @property
    def p_hat(self) -> np.ndarray:
        """The current estimate (the one the next step uses), shape (r,)."""
        return self._data.p_hat.copy()
