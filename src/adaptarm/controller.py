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

from adaptarm.borrow import borrowed, held
from adaptarm.control.sample import commit, controller_sample
from adaptarm.enums import STATUS_MESSAGES, Fault, Status
from adaptarm.jit import inline_kernel, kernel
from adaptarm.plants import compiles
from adaptarm.scratch import make_scratch
from adaptarm.structures import SCALARS, records

_ARRAY, _F64, _INF = np.ndarray, np.dtype(np.float64), float("inf")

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


def _hold(model, data, scratch, rows):
    """The controller's structures held on the compiled side, as bytes (:func:`held`).

    Entering compiled code with the structures themselves types and unboxes every array
    of them, each call (tens of microseconds); the step enters with the bytes' address,
    a number, and reads back the fields it uses (:func:`borrowed`). The arrays are the
    Python side's: what a step writes, the Python side reads. The Controller keeps the
    structures, so the arrays outlive the bytes.
    """
    return held((model, data, scratch, rows))


def _held_step(address, ty, t, q, qd, qdd, reading, tau):
    """:func:`_step` on the structures :func:`_hold` stored at ``address`` (of type ``ty``).

    The compiled step's entry: ``address`` an integer, ``ty`` a ``TypeRef`` (nothing to
    unbox), so a call unboxes two integers, a float and four arrays.
    """
    model, data, scratch, rows = borrowed(address, ty)
    return _inlined_step(model, data, scratch, t, q, qd, qdd, reading, rows, tau)


_compiled_hold = kernel(_hold)
_compiled_held_step = kernel(_held_step)


def held_entry(structures, reading: np.ndarray, tau: np.ndarray):
    """``(bytes, ty, entry)``: the structures held, their type, the step's entry.

    The structures are held by :func:`_hold`; ``ty`` is their Numba type, and ``entry``
    the compiled step's machine-code entry for it, built or loaded from the disk cache:
    ``entry(bytes.ctypes.data, ty, t, q, qd, qdd, reading, tau)`` runs a step without
    Numba's dispatch (typing every argument, choosing the overload): the caller passes
    arguments of exactly the types it was built for (``t`` a float, ``reading`` an int,
    the others float64 arrays of shape (n,), any strides; ``tau`` writable).
    """
    from numba import typeof, types

    held_bytes = _compiled_hold(*structures)
    ty = typeof(tuple(structures))
    vector = types.Array(types.float64, 1, "A")  # any strides: a row or column of a table
    sig = (types.intp, types.TypeRef(ty), types.float64, vector, vector, vector, types.intp,
           vector)
    if sig not in _compiled_held_step.overloads:
        _compiled_held_step.compile(sig)
    return held_bytes, ty, _compiled_held_step.overloads[sig].entry_point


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
        self._entry = None  # the compiled step, made by the first step or by warm_up()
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
            # the bytes own none of the arrays they point into: each is held here
            # until the step has run
            tau, rows = np.empty(self.n_joints), records(SCALARS)
            held_bytes, ty, entry = held_entry((self._model, data, scratch, rows), reading,
                                               tau)
            entry(held_bytes.ctypes.data, ty, 0.0, reading, reading, reading, 2, tau)
            del held_bytes, rows, data, scratch
            self._held()
        else:
            _step(self._model, data, scratch, 0.0, reading, reading, reading, 2,
                  records(SCALARS), np.empty(self.n_joints))
        return time.perf_counter() - start

    def _held(self):
        """The compiled step's entry, on the structures held (:func:`held_entry`), made once."""
        if self._entry is None:
            self._bytes, ty, entry = held_entry(
                (self._model, self._data, self._scratch, self._out), self._none,
                np.empty(self.n_joints))
            self._address, self._ty, self._entry = self._bytes.ctypes.data, ty, entry
        return self._entry

    def __getstate__(self):
        """The state a copy or a pickle takes, without the held bytes and the entry.

        The bytes point into this controller's arrays: a copy holds its own again at its
        first step.
        """
        state = dict(self.__dict__)
        for name in ("_bytes", "_address", "_ty"):
            state.pop(name, None)
        state["_entry"] = None
        return state

    def _vector(self, name, value):
        """``value`` as the step takes it: a float64 array of shape (n,) (the slow path).

        A masked reading's masked values are NaN (a rejected reading); a complex one
        is refused.
        """
        if isinstance(value, np.ma.MaskedArray):
            value = value.astype(np.float64).filled(np.nan)
        if np.iscomplexobj(value):
            raise ValueError(f"{name}: complex values; allowed: real numbers")
        arr = np.asarray(value, dtype=np.float64)
        if arr.shape != self._shape:
            raise ValueError(f"{name}: shape {arr.shape}; allowed: ({self.n_joints},)")
        return arr

    @staticmethod
    def _instant(t) -> float:
        """``t`` as a float (the slow path): a real number, not text."""
        if isinstance(t, str | bytes) or np.iscomplexobj(t):
            raise ValueError(f"t: {t!r}; allowed: a real number [s]")
        try:
            return float(t)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"t: {t!r}; allowed: a finite real number [s]") from None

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
            Where to write the torque (and returned; writable, any strides): a call
            then allocates nothing.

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
        if type(t) is not float:
            t = self._instant(t)
        if not self._t_last <= t < _INF:  # NaN fails
            raise ValueError(f"t: {t}; allowed: finite and >= the previous step's "
                             f"{self._t_last}")
        shape = self._shape  # the checks below are what the compiled entry relies on
        if q is None or qd is None:
            reading, q, qd = 0, self._none, self._none
        else:
            reading = 1
            if type(q) is not _ARRAY or q.dtype is not _F64 or q.shape != shape:
                q = self._vector("q", q)
            if type(qd) is not _ARRAY or qd.dtype is not _F64 or qd.shape != shape:
                qd = self._vector("qd", qd)
        if qdd is not None:
            if type(qdd) is not _ARRAY or qdd.dtype is not _F64 or qdd.shape != shape:
                qdd = self._vector("qdd", qdd)
            reading = 2 if reading else 0
        elif self._needs_qdd and self._started:
            raise ValueError("qdd: estimator.acceleration = 'ideal' needs the measured "
                             "acceleration; pass qdd or choose 'difference' or 'filtered'")
        else:
            qdd = self._none
        if out is None:
            out = np.empty(self.n_joints)
        elif type(out) is not _ARRAY or (out.dtype is not _F64 and out.dtype != _F64) or \
                out.shape != shape or not out.flags.writeable:
            raise ValueError(f"out: allowed: a writable float64 array of shape "
                             f"({self.n_joints},)")
        self._t_last = t
        self._started = True
        if self._entry is not None:
            period = self._entry(self._address, self._ty, t, q, qd, qdd, reading, out)
        elif self.compiled:
            period = self._held()(self._address, self._ty, t, q, qd, qdd, reading, out)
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
