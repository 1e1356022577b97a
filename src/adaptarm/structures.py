"""The loop's model and data: named structures, Pinocchio style.

A run is three structures (:func:`adaptarm.inputs.prepare` builds them from a config):

- :class:`Model`, constant: the robot and every setting the loop reads, by section
  (trajectory, controller, estimator, supervisor, sampling, faults, safety,
  simulation). Named tuples of arrays and scalars: Numba compiles a field access to
  the same code as a tuple index, and a model can be shared by many runs.
- :class:`Data`, mutable: what the run carries from sample to sample, the controller's
  (:class:`ControllerData`: estimate, gain, supervisor memory, error history, clock),
  the plant's (:class:`PlantData`: state, acceleration, true parameters) and the
  running metrics (:class:`Metrics`). Arrays are mutated in place, so a run advances
  chunk by chunk; scalars live in one-row record arrays (``clock``, ``memory``) read
  as ``clock = data.controller.clock[0]`` and then by field, ``clock.k``.
- :class:`Recording`, the per-sample record the result is built from (a ring of two
  rows in lean runs).

The buffers of one call of the loop are :class:`adaptarm.scratch.Scratch`.

Shapes: n joints, s standard parameters, r estimated parameters, H rows of error
history, K record rows, m entries of a period sequence, E plant events.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptarm.packed import Packed, arrays, clone, pack, reset  # noqa: F401 (their API)

F8, I8 = np.float64, np.int64

#: The controller's scalars (:attr:`ControllerData.clock`): the sample instant t_k [s],
#: the last period T_{k-1} [s], the instant of the last accepted reading [s], the
#: sample index k, the :class:`~adaptarm.enums.Status`, the number of errors in the
#: history, and whether a reading was ever accepted (0/1).
CLOCK = np.dtype([("t", F8), ("period", F8), ("t_reading", F8), ("k", I8), ("status", I8),
                  ("n_hist", I8), ("have_reading", I8)])
#: The supervisor's memory (:attr:`ControllerData.memory`): rho_{k-1}, rho_{k-2}, J_{k-1},
#: rho's last move, lambda_{k-1} or gamma_{k-1}, and c, lambda, gamma in force.
MEMORY = np.dtype([("rho1", F8), ("rho2", F8), ("j_prev", F8), ("direction", F8),
                   ("prev", F8), ("c", F8), ("lam", F8), ("gamma", F8)])
#: The plant's event cursor (:attr:`PlantData.events`): index of the next event.
EVENTS = np.dtype([("next", I8)])
#: The plant integrator's state between intervals (:attr:`PlantData.integrator`): the
#: step proposal [s] (0: none), the proposal after the last interval's first implicit
#: step [s], ``auto``'s mode (1: implicit) and its counts of explicit steps limited by
#: stability and of those in a row not (:mod:`adaptarm.plants.integrators`).
INTEGRATOR = np.dtype([("h", F8), ("h_first", F8), ("implicit", F8), ("stiff_steps", F8),
                       ("nonstiff_steps", F8)])
#: Running metrics per joint: sum e^2 T, sum |e| T, max |e|, sum e^2 after t_f, max |tau|.
METRICS_JOINT = np.dtype([("ise", F8), ("iae", F8), ("peak", F8), ("sq_after", F8),
                          ("tau_peak", F8)])
#: Running metrics over the joints: max |e|, sum ||e||^2 after t_f, samples after t_f,
#: max |tau|; the plant integrator's (:func:`adaptarm.metrics.accumulate_plant`).
METRICS_TOTAL = np.dtype([("peak", F8), ("sq_after", F8), ("n_after", F8),
                          ("tau_peak", F8), ("plant_steps", F8), ("plant_evals", F8),
                          ("plant_implicit", F8), ("plant_error", F8),
                          ("plant_stiffness", F8), ("t_error", F8), ("t_stiff", F8),
                          ("window_closed", F8)])
#: Per-sample scalars of the record, in order (``adaptarm.results`` documents each).
SCALAR_VARS = ("period", "period_law_raw", "c", "lam", "gamma", "wfw_norm", "trace_f",
               "loss", "loss_pred", "rho", "supervisor_action", "trace_guard", "fault",
               "plant_steps", "plant_evals", "plant_implicit", "plant_error",
               "plant_stiffness")
SCALARS = np.dtype([(name, F8) for name in SCALAR_VARS])


def records(dtype, rows: int = 1, **values) -> np.ndarray:
    """Record array of ``rows`` rows whose fields read as attributes: zeros, but ``values``.

    (Fields are set before the array becomes a record array: NumPy's item assignment,
    not the record array's attribute setter, which costs microseconds in Python.)
    """
    out = np.zeros(rows, dtype)
    for name, value in values.items():
        out[name] = value
    return out.view(np.recarray)


class TrajectoryModel(NamedTuple):
    """The reference (:mod:`adaptarm.trajectories`)."""

    kind: int               #: :class:`~adaptarm.enums.Profile`
    start: np.ndarray       #: (n,) start angles [rad] (the reference at t = 0)
    goal: np.ndarray        #: (n,) goal angles [rad] (piecewise: held from the last time)
    t_f: float              #: duration of the move, last time or period [s]
    start_acceleration: int  #: :class:`~adaptarm.enums.StartAcceleration`
    breaks: np.ndarray      #: (m + 1,) piecewise kinds' break times [s] (else empty)
    coeffs: np.ndarray      #: (m, n, 6) their coefficients, ascending in t - breaks[j]
    omega: float            #: 'fourier': 2 pi base_frequency [rad/s] (else 0)
    a: np.ndarray           #: (n, H) 'fourier': sine, cosine coefficients [rad/s] (else
    b: np.ndarray           #: (0, 0)) and offsets (n,) [rad] (else empty)
    offset: np.ndarray


class ControllerModel(NamedTuple):
    """The control law and the split of the parameters into unknown and known."""

    kind: int               #: :class:`~adaptarm.enums.ControllerKind`
    a_unknown: np.ndarray   #: (s, r) columns of the unknowns: W = Y A_U
    pi_known: np.ndarray    #: (s,) standard vector of the known part
    #: (u,) uintp: the standard parameters not zero in A_U or pi_K (ascending); the
    #: controller's kernels skip the others
    #: (:func:`adaptarm.control.computed_torque.split_pattern`)
    rows: np.ndarray
    a_ptr: np.ndarray       #: (r + 1,) uintp: A_U's columns, compressed: column j's
    a_row: np.ndarray       #: (nnz,) uintp: ... non-zero rows a_row[a_ptr[j]:a_ptr[j + 1]]
    a_val: np.ndarray       #: (nnz,) ... and their values
    k_row: np.ndarray       #: (nk,) uintp: the rows where pi_K is not zero (ascending)
    k_val: np.ndarray       #: (nk,) ... and pi_K there
    kp: np.ndarray          #: (n,) diagonal of Kp [1/s^2]
    kv: np.ndarray          #: (n,) diagonal of Kv [1/s]
    adapt_gain: np.ndarray  #: (r,) Gamma of Craig and Slotine-Li
    psi: np.ndarray         #: (n,) Craig's Psi
    sl_lambda: np.ndarray   #: (n,) Slotine-Li's Lambda
    sl_kd: np.ndarray       #: (n,) Slotine-Li's K_D


class EstimatorModel(NamedTuple):
    """Estimator (13): its norm, acceleration source, dead zone and projection."""

    norm: int               #: :class:`~adaptarm.enums.Norm`
    acceleration: int       #: :class:`~adaptarm.enums.Acceleration`
    filter_tau: float       #: time constant of the filtered acceleration [s]
    dead_zone: float        #: no update while max |E_tau| <= this [N m]
    torque_estimate: int    #: :class:`~adaptarm.enums.TorqueEstimate`
    p_min: np.ndarray       #: (r,) lower bounds of the estimate (-inf: none)
    p_max: np.ndarray       #: (r,) upper bounds (inf: none)


class SupervisorModel(NamedTuple):
    """The supervisor of sections 4.2-4.3 and Remark 4 (``supervisor.*`` of the config)."""

    parameter: int          #: :class:`~adaptarm.enums.Supervised`
    active: bool            #: a parameter is named and N1 + N2 > 0
    n1: int
    n2: int
    sigma: float
    q_c: np.ndarray         #: (n, n)
    q_p: np.ndarray         #: (n, n)
    q_c_diagonal: bool      #: q_c has no off-diagonal non-zeros (the loss skips those terms)
    q_p_diagonal: bool      #: the same for q_p
    prediction: int         #: :class:`~adaptarm.enums.Prediction`
    rule: int               #: :class:`~adaptarm.enums.Rule`
    rise_tol: float
    rho0: float
    delta_rho: float
    k_bound: float
    c_bar: float
    c_min: float
    c_max: float
    c0: float
    lam0: float
    gamma0: float
    lam_bar: float
    lam_min: float
    lam_max: float
    delta: float
    trace_bound: float
    trace_guard: int        #: :class:`~adaptarm.enums.TraceGuard`
    gamma_bar: float
    gamma_min: float
    gamma_max: float
    g_offset: float         #: x in g_k = (K - x) / (||W F W^T|| drho): c_bar or lam_bar
    lam_bound: int          #: :class:`~adaptarm.enums.LambdaBound`


class SamplingModel(NamedTuple):
    """The period law of section 4.4 (``sampling.*``)."""

    law: int                #: :class:`~adaptarm.enums.Law`
    periods: np.ndarray     #: (m,) the fixed laws' periods [s]
    t0: float
    t_min: float
    t_max: float
    c: float
    beta: float
    joint: int              #: 0-based joint of the driving error; -1: the norm
    unit_scale: float       #: 1 (rad) or 180/pi (deg)
    schedule: int           #: :class:`~adaptarm.enums.Schedule`
    schedule_tau: float
    stop_time: float


class FaultModel(NamedTuple):
    """Sensor faults between plant and controller (:mod:`adaptarm.control.faults`)."""

    seed: int
    noise_q: float          #: [rad]
    noise_qd: float         #: [rad/s]
    quantum: float          #: encoder step [rad]; 0: off
    drop_rate: float
    nonfinite_rate: float


class SafetyModel(NamedTuple):
    """Actuator limits and the divergence checks."""

    tau_max: np.ndarray     #: (n,) [N m]; inf: no limit
    max_abs_q: float
    max_abs_qd: float
    max_abs_p: float
    check_mass: bool


class SimulationModel(NamedTuple):
    """The sampled-data simulation: horizon, the plant's integrator, record kind, events."""

    duration: float         #: [s]
    integrator: int         #: :class:`~adaptarm.enums.Integrator`
    rtol: float             #: relative tolerance of a step's local error
    atol: float             #: absolute tolerance [rad, rad/s]
    max_steps: int          #: most steps in one interval
    substeps: int           #: RK4 steps a period (the first step of the others: T_0 / this)
    lean: bool              #: the record is a ring of two rows; metrics accumulate
    event_times: np.ndarray  #: (E + 1,) event instants [s], inf last
    event_pis: np.ndarray   #: (E + 1, s) the plant's standard vector from each event


class Model(NamedTuple):
    """Everything constant in a run (see the module docstring)."""

    plant: Any              #: the robot, a :class:`~adaptarm.plants.Plant`
    trajectory: TrajectoryModel
    controller: ControllerModel
    estimator: EstimatorModel
    supervisor: SupervisorModel
    sampling: SamplingModel
    faults: FaultModel
    safety: SafetyModel
    simulation: SimulationModel


class ControllerData(NamedTuple):
    """What the controller carries from sample to sample (the step API holds one)."""

    clock: np.recarray      #: (1,) :data:`CLOCK`
    memory: np.recarray     #: (1,) :data:`MEMORY`
    p_hat: np.ndarray       #: (r,) the estimate P_k
    f: np.ndarray           #: (r, r) the gain F_k
    tau_prev: np.ndarray    #: (n,) the torque held since the last sample
    qd_prev: np.ndarray     #: (n,) rates of the last accepted reading
    acc: np.ndarray         #: (n,) the acceleration estimate (the filter's state)
    hist_e: np.ndarray      #: (H, n) the last accepted errors, oldest first
    hist_t: np.ndarray      #: (H,) their instants


class PlantData(NamedTuple):
    """The simulated plant's state."""

    x: np.ndarray           #: (2n,) (q, qd)
    qdd: np.ndarray         #: (n,) acceleration just before the current sample
    pi: np.ndarray          #: (s,) true standard parameters (events rewrite them)
    events: np.recarray     #: (1,) :data:`EVENTS`
    integrator: np.recarray  #: (1,) :data:`INTEGRATOR`
    ode: Any                #: the integrators' :class:`~adaptarm.plants.integrators.OdeWorkspace`


class Metrics(NamedTuple):
    """Running metrics, the lean record's only memory (:mod:`adaptarm.results`)."""

    joints: np.recarray     #: (n,) :data:`METRICS_JOINT`
    total: np.recarray      #: (1,) :data:`METRICS_TOTAL`
    #: (2, r, r) sum of W_k^T W_k (upper triangle) over the estimator's regressors: the
    #: run's, and the first :data:`adaptarm.metrics.FIRST_WINDOW` seconds'
    information: np.ndarray


class Data(NamedTuple):
    """Everything a run mutates."""

    controller: ControllerData
    plant: PlantData
    metrics: Metrics


class Recording(NamedTuple):
    """Per-sample record, K rows (two in lean runs, used as a ring)."""

    t: np.ndarray           #: (K,)
    q: np.ndarray           #: (K, n) the true plant state at t_k
    qd: np.ndarray          #: (K, n)
    q_ref: np.ndarray       #: (K, n)
    qd_ref: np.ndarray      #: (K, n)
    qdd_ref: np.ndarray     #: (K, n)
    tau: np.ndarray         #: (K, n) the torque applied on [t_k, t_{k+1})
    p_hat: np.ndarray       #: (K, r) the estimate at t_k
    scalars: np.recarray    #: (K,) :data:`SCALARS`
    f: np.ndarray           #: (K, r, r), or (0, r, r) when not recorded

