"""Run configuration: frozen, validated settings that map one to one onto TOML.

Every field carries its unit and allowed range in its description; unknown keys are
rejected. ``Config.with_changes({"estimator.c0": 1e6})`` returns a new validated copy.
"""

from __future__ import annotations

import tomllib
from typing import Any, Literal

import numpy as np
import tomli_w
from pydantic import BaseModel, ConfigDict, Field, model_validator

from adaptarm.values import _check_definite, diagonal, initial_gain, square_matrix


class _Frozen(BaseModel):
    # NaN and +-Inf are refused in every numeric field (with the field's name)
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True,
                              allow_inf_nan=False)


class LinkSettings(_Frozen):
    """One link of a ``planar`` robot."""

    length: float = Field(gt=0, description="Link length [m], > 0.")
    mass: float = Field(ge=0, description="Link mass [kg], >= 0.")
    com: float = Field(0.0, description="Centre of mass along the link from its joint [m].")
    inertia: float = Field(0.0, ge=0,
                           description="Inertia about the centre of mass [kg m^2], >= 0.")
    viscous: float = Field(0.0, ge=0,
                           description="Viscous friction of the joint [N m s/rad], >= 0.")
    coulomb: float = Field(0.0, ge=0, description="Coulomb friction of the joint [N m], >= 0.")


class PlantEvent(_Frozen):
    """A change of the plant at a time (a payload picked up, say); the controller is not told."""

    time: float = Field(ge=0, description="When [s], >= 0.")
    true_values: dict[str, float] = Field(description="New true values by parameter name.")


class RobotSettings(_Frozen):
    """The arm: the plant, and which of its parameters the controller must learn."""

    model: Literal["paper-3r", "planar", "ur5", "panda", "paper-3r-urdf", "urdf"] = Field(
        "paper-3r", description="'paper-3r' (spec section 2), 'planar' (give links), a "
        "URDF arm through Pinocchio: 'ur5', 'panda' (7 joints, fingers locked), "
        "'paper-3r-urdf' (the paper's arm as a URDF), or 'urdf' (give robot.urdf).")
    links: list[LinkSettings] | None = Field(
        None, description="Links of a 'planar' model, base first.")
    urdf: str | None = Field(None, description="URDF file of model 'urdf'.")
    locked_joints: list[str] = Field(
        default_factory=list, description="Joints of model 'urdf' locked at their neutral "
        "position (a gripper's, say).")
    tool_frame: str | None = Field(
        None, description="URDF models: the frame, fixed to the last link, where the "
        "parameter tool_mass sits; default: the model's (ur5: tool0, panda: "
        "panda_hand_tcp, paper-3r-urdf: tool; 'urdf': the last link's origin).")
    unknown: list[str] | None = Field(
        None, description="Parameters the estimator learns, in order; default: the "
        "model's (paper: m1, m23, Izz, v1; URDF arms: tool_mass). The rest is known "
        "exactly.")
    base_parameters: bool = Field(
        False, description="Estimate the identifiable combinations of the unknowns "
        "instead (QR of stacked regressors, see adaptarm.robots.identify); estimator.p0 "
        "stays in the named parameters and is mapped; f0 and adapt_gain must be scalars "
        "and p_min/p_max unset.")
    true_values: dict[str, float] = Field(
        default_factory=dict, description="Override true parameter values of the plant "
        "by name (the controller's known part uses them too).")
    events: list[PlantEvent] = Field(
        default_factory=list, description="Changes of the plant's true values at given "
        "times, in order (e.g. a payload: m_payload on the paper arm).")
    coulomb: Literal["tanh", "sign"] = Field(
        "tanh", description="Coulomb friction shape: smooth tanh(qd/coulomb_eps) or the "
        "exact sign function (sign(0) = 0).")
    coulomb_eps: float = Field(0.01, gt=0, description="Velocity scale of tanh [rad/s], > 0.")


class TrajectorySettings(_Frozen):
    """Point-to-point reference with zero end velocity, held after t_f."""

    kind: Literal["cubic", "quintic"] = Field("cubic", description="Polynomial profile.")
    start_deg: list[float] = Field([0.0, 30.0, 20.0], description="Start angles [deg].")
    goal_deg: list[float] = Field([10.0, -50.0, -20.0], description="Goal angles [deg].")
    t_f: float = Field(0.5, gt=0, description="Duration of the move [s], > 0.")


Gains = float | list[float]


class ControllerSettings(_Frozen):
    """The control law: the paper's adaptive computed torque, or a comparator (spec 10)."""

    kind: Literal["adaptive-ct", "computed-torque", "craig", "slotine-li"] = Field(
        "adaptive-ct", description="'adaptive-ct': law (2)-(3) with estimator (13) (the "
        "paper); 'computed-torque': the same law with fixed parameters; 'craig': Craig, "
        "Hsu & Sastry's adaptive computed torque; 'slotine-li': Slotine and Li's "
        "adaptive law.")
    kp: list[float] = Field([100.0] * 3, description="Diagonal of Kp [1/s^2], each > 0.")
    kv: list[float] = Field([100.0] * 3, description="Diagonal of Kv [1/s], each > 0.")
    fixed: Literal["initial", "true"] = Field(
        "initial", description="Parameters of 'computed-torque': estimator.p0 or the "
        "true values.")
    adapt_gain: Gains = Field(1.0, description="Adaptation gain Gamma of 'craig' and "
                              "'slotine-li': scalar or diagonal (one per unknown), > 0.")
    psi: Gains = Field(10.0, description="Craig's filter E1 = de + Psi e: scalar or "
                       "diagonal, each in (0, kv_i).")
    sl_lambda: Gains = Field(10.0, description="Slotine-Li's Lambda in s = de + Lambda e "
                             "[1/s]: scalar or diagonal, > 0.")
    sl_kd: Gains = Field(10.0, description="Slotine-Li's K_D [N m s/rad]: scalar or "
                         "diagonal, > 0.")
    tau_max: Gains | None = Field(None, description="Actuator limit |tau_i| <= tau_max_i "
                                  "[N m]: scalar or per joint, > 0; unset: no limit. The "
                                  "estimator is told the torque actually applied.")


class EstimatorSettings(_Frozen):
    """Estimator (13) and its free parameters when no supervisor drives them."""

    p0: list[float] = Field([10.0, 5.0, 1.0, 1.0], description="Initial estimate, one per "
                            "unknown parameter, in robot.unknown order [SI].")
    f0: float | list[float] | list[list[float]] = Field(
        1e4, description="Initial gain F_0: a scalar (times I), a diagonal, or a full "
        "symmetric positive definite matrix.")
    c0: float = Field(5e6, gt=0, description="Free parameter c_k when held constant "
                      "(units of ||W F W^T||), > 0.")
    lam: float = Field(1.0, gt=0, le=1, description="Forgetting factor lambda_k, in (0, 1].")
    norm: Literal["spectral", "frobenius"] = Field(
        "spectral", description="Norm in ||W F W^T||.")
    acceleration: Literal["ideal", "difference", "filtered"] = Field(
        "ideal", description="Joint acceleration in the update's regressor: the plant's "
        "true one just before t_k, a finite difference of measured velocities, or that "
        "difference low-pass filtered.")
    acceleration_filter_tau: float = Field(
        2e-3, gt=0, description="Time constant of the 'filtered' source [s], > 0.")
    gamma: float = Field(1.0, gt=0, lt=2, description="Step gamma of the parameter "
                         "correction when not supervised, in (0, 2); 1 is eq. (13).")
    p_min: list[float] | None = Field(None, description="Projection: lower bounds of the "
                                      "estimates (robot.unknown order); unset: none.")
    p_max: list[float] | None = Field(None, description="Projection: upper bounds of the "
                                      "estimates; unset: none.")
    dead_zone: float = Field(0.0, ge=0, description="Skip the update of (13) while "
                             "max |E_tau| <= dead_zone [N m], >= 0 (0: off).")


Weight = float | list[float] | list[list[float]]


class SupervisorSettings(_Frozen):
    """On-line supervision of one free parameter of (13): sections 4.1-4.3, Remark 4."""

    parameter: Literal["none", "c", "lambda", "gamma"] = Field(
        "none", description="Supervised free parameter: 'c' (Step 1), 'lambda' (Remark 4, "
        "c_k from the trace rule), 'gamma' (step of the correction, in (0, 2)), or 'none'.")
    n1: int = Field(0, ge=0, le=100, description="Correction horizon N1 [samples], in "
                    "[0, 100]. N1 = N2 = 0 switches supervision off.")
    n2: int = Field(0, ge=0, le=100, description="Prediction horizon N2 [samples], in [0, 100].")
    q_c: Weight = Field(0.9, description="Weight Q_c of the correction horizon: scalar (times "
                        "I), diagonal or matrix; positive semidefinite.")
    q_p: Weight = Field(0.2, description="Weight Q_p of the prediction horizon (and of E_k): "
                        "scalar, diagonal or matrix; positive semidefinite.")
    sigma: float = Field(0.5, gt=0, le=1, description="Forgetting factor of the loss, in (0, 1].")
    prediction: Literal["paper", "quadratic"] = Field(
        "paper", description="Error prediction: the paper's Taylor form (exact to degree 1) "
        "or the exact quadratic extrapolation; both on actual sample times.")
    rule: Literal["literal", "direction-memory"] = Field(
        "direction-memory", description="Reading of the rho rule (spec section 6): as printed "
        "(freezes once rho stops) or keeping the direction of the last move.")
    rise_tol: float = Field(1e-6, ge=0, description="Relative loss rise below which "
                            "'direction-memory' holds rho, >= 0.")
    rho0: float = Field(2.0, description="Initial rho_0.")
    delta_rho: float = Field(0.1, gt=0, description="Step of rho, > 0.")
    k_bound: float = Field(10.0, description="K of the bound g_k = (K - c_bar) / "
                           "(||W F W^T|| delta_rho); must exceed c_bar.")
    c_bar: float = Field(5.0, gt=0, description="c_bar in c_k = rho_k ||W F W^T|| + c_bar, > 0.")
    c_min: float = Field(5.0, gt=0, description="Lower bound of c_k, > 0.")
    c_max: float = Field(5e7, gt=0, description="Upper bound of c_k, > c_min.")
    lam_bar: float = Field(0.98, gt=0, description="lambda_bar in lambda_k = rho_k "
                           "lambda_{k-1} + lambda_bar, > 0.")
    delta: float = Field(0.01, gt=0, lt=0.5, description="delta of [lambda_min, lambda_max] "
                         "= [delta, 1 - delta] and of the trace rule, in (0, 0.5).")
    lam_min: float | None = Field(None, description="Lower bound of lambda_k; default delta.")
    lam_max: float | None = Field(None, description="Upper bound of lambda_k; default 1 - "
                                  "delta (where the trace rule gives c_k = c_max).")
    trace_bound: float | None = Field(None, description="T_r >= trace(F_0); default trace(F_0).")
    trace_guard: Literal["scale", "none"] = Field(
        "scale", description="With 'lambda': 'scale' rescales F_{k+1} to trace T_r when the "
        "trace rule alone would exceed it (the rule cannot ensure it when W is poor); "
        "'none' applies the paper's rule only.")
    gamma_bar: float = Field(0.5, gt=0, description="gamma_bar in gamma_k = rho_k "
                             "gamma_{k-1} + gamma_bar, > 0.")
    gamma_min: float = Field(0.05, gt=0, lt=2, description="Lower bound of gamma_k, in (0, 2).")
    gamma_max: float = Field(1.95, gt=0, lt=2, description="Upper bound of gamma_k, in (0, 2).")

    @property
    def active(self) -> bool:
        """Whether the supervisor acts (a parameter is named and N1 + N2 > 0)."""
        return self.parameter != "none" and (self.n1 > 0 or self.n2 > 0)

    def bounds(self) -> tuple[float, float]:
        """``(lam_min, lam_max)`` with their defaults filled in."""
        lo = self.delta if self.lam_min is None else self.lam_min
        hi = 1.0 - self.delta if self.lam_max is None else self.lam_max
        return lo, hi

    @model_validator(mode="after")
    def _check(self):
        if self.c_min >= self.c_max:
            raise ValueError(f"supervisor.c_min: {self.c_min} must be below c_max {self.c_max}")
        if self.k_bound <= self.c_bar:
            raise ValueError(f"supervisor.k_bound: {self.k_bound}; allowed: > c_bar "
                             f"({self.c_bar}), so that g_k > 0")
        lo, hi = self.bounds()
        if not (0 < lo < hi <= 1):
            raise ValueError(f"supervisor.lam_min/lam_max: [{lo}, {hi}]; allowed: "
                             "0 < lam_min < lam_max <= 1")
        if self.gamma_min >= self.gamma_max:
            raise ValueError(f"supervisor.gamma_min: {self.gamma_min} must be below "
                             f"gamma_max {self.gamma_max}")
        return self


class SamplingSettings(_Frozen):
    """Sampling instants t_{k+1} = t_k + T_k: fixed, or the period supervisor of 4.4."""

    law: Literal["constant", "sequence", "eq14", "law1", "law2", "law3", "law4", "law5",
                 "law6", "second-difference"] = Field(
        "constant", description="'constant': T_k = t0. 'sequence': T_k = periods[k mod "
        "len(periods)]. 'eq14', 'law1'..'law6': the adaptive laws of section 4.4; "
        "'second-difference': law2 with beta |second difference| added to |d eps|.")
    t0: float = Field(6e-4, ge=1e-6, le=1.0,
                      description="Nominal period T_0 [s], in [1e-6, 1].")
    periods: list[float] | None = Field(
        None, description="Periods of the 'sequence' law [s], each in [1e-6, 1].")
    t_min: float = Field(5e-4, ge=1e-6, le=1.0, description="Lower bound T_min of "
                         "adaptive laws [s], in [1e-6, t0].")
    t_max: float = Field(7e-4, ge=1e-6, le=1.0, description="Upper bound T_max of adaptive "
                         "laws [s], >= t0.")
    c: float = Field(1.0, gt=0, description="The law's constant C, > 0.")
    beta: float = Field(1.0, ge=0, description="Weight of the second difference in "
                        "'second-difference', >= 0.")
    error: Literal["joint", "norm"] = Field(
        "joint", description="Driving error: one joint's tracking error, or the Euclidean "
        "norm of the error vector.")
    joint: int = Field(3, ge=1, description="Joint (1-based) whose error drives the law "
                       "(paper: 3).")
    error_unit: Literal["rad", "deg"] = Field(
        "rad", description="Unit of the driving error in the law's formula.")
    schedule: Literal["none", "shrink", "converge", "stop"] = Field(
        "none", description="'shrink': the band closes on t0 as exp(-t/schedule_tau) "
        "(Rule 3's variant); 'converge': T_k tends to t0 as exp(-t/schedule_tau) "
        "(Remark 5); 'stop': T_k = t0 from stop_time on (Theorem 1 (ii)).")
    schedule_tau: float = Field(0.2, gt=0, description="Time constant of 'shrink' and "
                                "'converge' [s], > 0.")
    stop_time: float = Field(0.5, ge=0, description="Time after which 'stop' holds t0 [s].")

    @property
    def adaptive(self) -> bool:
        """Whether the period is chosen on-line by a law."""
        return self.law not in ("constant", "sequence")

    @model_validator(mode="after")
    def _periods(self):
        if self.law == "sequence":
            if not self.periods:
                raise ValueError("sampling.periods: the 'sequence' law needs a non-empty list")
            bad = [p for p in self.periods if not (1e-6 <= p <= 1.0)]
            if bad:
                raise ValueError(f"sampling.periods: {bad}; allowed: each in [1e-6, 1] s")
        if self.adaptive and not (self.t_min <= self.t0 <= self.t_max):
            raise ValueError(f"sampling.t0: {self.t0}; allowed with an adaptive law: "
                             f"[t_min, t_max] = [{self.t_min}, {self.t_max}]")
        return self

    def shortest(self) -> float:
        """The shortest period the law can choose [s]."""
        if self.law == "sequence":
            return min(self.periods)
        return min(self.t0, self.t_min) if self.adaptive else self.t0


class FaultSettings(_Frozen):
    """Sensor faults between plant and controller (the controller sees these readings)."""

    seed: int = Field(0, ge=0, lt=2**63, description="Seed of every fault draw, >= 0.")
    noise_q: float = Field(0.0, ge=0, description="Std of Gaussian noise on q [rad], >= 0.")
    noise_qd: float = Field(0.0, ge=0, description="Std of Gaussian noise on qd [rad/s], >= 0.")
    encoder_counts: int | None = Field(None, ge=1, description="Encoder counts per "
                                       "revolution: q is quantized to 2 pi / counts.")
    drop_rate: float = Field(0.0, ge=0, lt=1, description="Probability that a sample "
                             "brings no reading, in [0, 1).")
    nonfinite_rate: float = Field(0.0, ge=0, lt=1, description="Probability that a "
                                  "reading holds a NaN or Inf, in [0, 1).")


class SimulationSettings(_Frozen):
    """Sampled-data simulation: ZOH torque, RK4 plant between samples."""

    duration: float = Field(1.0, gt=0, le=1e4, description="Simulated time [s], in (0, 1e4].")
    substeps: int = Field(4, ge=1, le=10000, description="RK4 steps per sample period, "
                          "in [1, 10000].")
    initial_q_deg: list[float] | None = Field(
        None, description="Initial angles [deg]; default: the trajectory start.")
    initial_qd: list[float] | None = Field(None, description="Initial rates [rad/s]; default 0.")
    plant: Literal["internal", "mujoco"] = Field(
        "internal", description="The plant: adaptarm's RK4 integrator, or MuJoCo (its "
        "forward dynamics and RK4: the paper arm's MJCF ships with the package, URDF "
        "arms are read from their URDF). 'mujoco' runs the loop's Python engine.")
    engine: Literal["auto", "compiled", "python"] = Field(
        "auto", description="'compiled' Numba loop, 'python' loop (same code, "
        "interpreted kernels), or 'auto' (compiled where the model allows).")
    record_covariance: bool = Field(False, description="Also record F_k at every sample.")
    max_abs_q: float = Field(1e3, gt=0, description="Divergence bound on |q| [rad], > 0.")
    max_abs_qd: float = Field(1e4, gt=0, description="Divergence bound on |qd| [rad/s], > 0.")
    max_abs_p: float = Field(1e12, gt=0, description="Divergence bound on |P_hat|, > 0.")
    check_mass_matrix: bool = Field(True, description="Stop when M_hat(q_k) of the estimate "
                                    "is not positive definite.")


def _check_physical(field: str, arm) -> None:
    problems = arm.physical_problems()
    if problems:
        raise ValueError(f"{field}: the plant would not be a physical arm: "
                         f"{'; '.join(problems)}; allowed: masses, diagonal inertias and "
                         "friction coefficients >= 0")


class Config(_Frozen):
    """A complete run: robot, reference, controller, estimator, sampling, simulation."""

    name: str = Field("custom", description="Run name.")
    description: str = Field("", description="Free text.")
    robot: RobotSettings = RobotSettings()
    trajectory: TrajectorySettings = TrajectorySettings()
    controller: ControllerSettings = ControllerSettings()
    estimator: EstimatorSettings = EstimatorSettings()
    supervisor: SupervisorSettings = SupervisorSettings()
    sampling: SamplingSettings = SamplingSettings()
    faults: FaultSettings = FaultSettings()
    simulation: SimulationSettings = SimulationSettings()

    @model_validator(mode="after")
    def _cross_checks(self):
        from adaptarm.robots import is_urdf, robot_model

        if (self.robot.urdf is not None or self.robot.locked_joints) and \
                self.robot.model != "urdf":
            raise ValueError(f"robot.urdf: set for robot.model {self.robot.model!r}; allowed "
                             "only with model 'urdf' (with locked_joints)")
        if self.robot.tool_frame is not None and not is_urdf(self.robot.model):
            raise ValueError(f"robot.tool_frame: set for robot.model {self.robot.model!r}; "
                             "allowed only with a URDF model")
        model = robot_model(self.robot)
        n = model.n_joints
        try:
            model = model.with_values(self.robot.true_values)
        except ValueError as exc:
            raise ValueError(f"robot.true_values: {exc}") from None
        times = [ev.time for ev in self.robot.events]
        if times != sorted(times):
            raise ValueError(f"robot.events: times {times}; allowed: in increasing order")
        _check_physical("robot.true_values", model)
        plant = model
        for i, ev in enumerate(self.robot.events):  # cumulative, as the plant sees them
            try:
                plant = plant.with_values(ev.true_values)
            except ValueError as exc:
                raise ValueError(f"robot.events[{i}].true_values: {exc}") from None
            _check_physical(f"robot.events[{i}].true_values", plant)
        if self.simulation.plant == "mujoco" and not is_urdf(self.robot.model):
            if self.robot.events:
                raise ValueError("robot.events: not supported with simulation.plant = "
                                 "'mujoco' on the paper arm (its MJCF masses are fixed); "
                                 "allowed: plant 'internal', or a URDF model")
            fixed = sorted(k for k in self.robot.true_values if k[0] not in "vk")
            if fixed:
                raise ValueError(f"robot.true_values: {fixed} cannot change the paper arm's "
                                 "MJCF (simulation.plant = 'mujoco'); allowed there: the "
                                 "friction values v1..v3, k1..k3")
        unknown = self.robot.unknown if self.robot.unknown is not None else model.default_unknown
        model.split(unknown)
        for field, seq in (("trajectory.start_deg", self.trajectory.start_deg),
                           ("trajectory.goal_deg", self.trajectory.goal_deg),
                           ("controller.kp", self.controller.kp),
                           ("controller.kv", self.controller.kv),
                           ("simulation.initial_q_deg", self.simulation.initial_q_deg),
                           ("simulation.initial_qd", self.simulation.initial_qd)):
            if seq is not None and len(seq) != n:
                raise ValueError(f"{field}: {len(seq)} values given; the robot has {n} joints")
            if seq is not None and not np.all(np.isfinite(seq)):
                raise ValueError(f"{field}: values must be finite")
        for field, seq in (("controller.kp", self.controller.kp),
                           ("controller.kv", self.controller.kv)):
            if min(seq) <= 0:
                raise ValueError(f"{field}: {seq}; allowed: each > 0")
        e = self.estimator
        for field, bound in (("estimator.p_min", e.p_min), ("estimator.p_max", e.p_max)):
            if bound is not None and len(bound) != len(unknown):
                raise ValueError(f"{field}: {len(bound)} values for {len(unknown)} unknown "
                                 f"parameters {list(unknown)}")
        if e.p_min is not None and e.p_max is not None and any(
                lo > hi for lo, hi in zip(e.p_min, e.p_max, strict=True)):
            raise ValueError("estimator.p_min: must not exceed estimator.p_max")
        if self.controller.tau_max is not None:
            lim = diagonal(self.controller.tau_max, n, "controller.tau_max")
            if np.any(lim <= 0):
                raise ValueError(f"controller.tau_max: {self.controller.tau_max}; allowed: "
                                 "each > 0")
        if len(self.estimator.p0) != len(unknown):
            raise ValueError(f"estimator.p0: {len(self.estimator.p0)} values for "
                             f"{len(unknown)} unknown parameters {list(unknown)}")
        f0 = initial_gain(self.estimator.f0, len(unknown))
        _check_definite("estimator.f0", f0, strict=True)
        ctl = self.controller
        for field, g, size in (("controller.adapt_gain", ctl.adapt_gain, len(unknown)),
                               ("controller.psi", ctl.psi, n),
                               ("controller.sl_lambda", ctl.sl_lambda, n),
                               ("controller.sl_kd", ctl.sl_kd, n)):
            arr = diagonal(g, size, field)
            if np.any(arr <= 0) or not np.all(np.isfinite(arr)):
                raise ValueError(f"{field}: {g}; allowed: each > 0")
        if ctl.kind == "craig" and np.any(diagonal(ctl.psi, n) >= np.array(ctl.kv)):
            raise ValueError(f"controller.psi: {ctl.psi}; allowed: each below kv "
                             f"{ctl.kv} (0 < psi_i < kv_i)")
        if ctl.kind != "adaptive-ct" and self.supervisor.parameter != "none":
            raise ValueError(f"supervisor.parameter: {self.supervisor.parameter!r} "
                             f"supervises estimator (13); controller.kind {ctl.kind!r} "
                             "does not use it (allowed: 'none')")
        if is_urdf(self.robot.model) and self.simulation.engine == "compiled":
            raise ValueError(f"simulation.engine: 'compiled' runs the planar models only; "
                             f"allowed for robot.model {self.robot.model!r}: 'auto' or "
                             "'python' (Pinocchio runs the loop's Python engine)")
        if self.robot.base_parameters:
            for field, value in (("estimator.f0", e.f0),
                                 ("controller.adapt_gain", ctl.adapt_gain)):
                if not isinstance(value, int | float):
                    raise ValueError(f"{field}: {value}; allowed with robot.base_parameters: "
                                     "a scalar (the number of base parameters is found "
                                     "at run time)")
            if e.p_min is not None or e.p_max is not None:
                raise ValueError("estimator.p_min: bounds are on named parameters; allowed "
                                 "with robot.base_parameters: unset p_min and p_max")
        if self.simulation.plant == "mujoco" and self.robot.model == "planar":
            raise ValueError("simulation.plant: 'mujoco' has models for 'paper-3r' and the "
                             "URDF arms, not robot.model 'planar'")
        smp = self.sampling
        if smp.adaptive and smp.error == "joint" and smp.joint > n:
            raise ValueError(f"sampling.joint: {self.sampling.joint}; allowed: 1..{n}")
        sup = self.supervisor
        for field, w in (("supervisor.q_c", sup.q_c), ("supervisor.q_p", sup.q_p)):
            _check_definite(field, square_matrix(w, n, field), strict=False)
        if sup.trace_bound is not None and sup.trace_bound < np.trace(f0) * (1 - 1e-12):
            raise ValueError(f"supervisor.trace_bound: {sup.trace_bound}; allowed: >= "
                             f"trace(F_0) = {np.trace(f0):g}")
        if sup.active:
            e = self.estimator
            if not sup.c_min <= e.c0 <= sup.c_max:
                raise ValueError(f"estimator.c0: {e.c0}; allowed with supervision: "
                                 f"[c_min, c_max] = [{sup.c_min}, {sup.c_max}]")
            lo, hi = sup.bounds()
            if sup.parameter == "lambda" and not lo <= e.lam <= hi:
                raise ValueError(f"estimator.lam: {e.lam}; allowed with lambda supervision: "
                                 f"[lam_min, lam_max] = [{lo}, {hi}]")
            if sup.parameter == "gamma" and not sup.gamma_min <= e.gamma <= sup.gamma_max:
                raise ValueError(f"estimator.gamma: {e.gamma}; allowed with gamma "
                                 f"supervision: [{sup.gamma_min}, {sup.gamma_max}]")
        return self

    def with_changes(self, changes: dict[str, Any]) -> Config:
        """A validated copy with fields replaced by dotted name, e.g. ``{"estimator.c0": 1e6}``.

        A list entry is addressed by its index: ``"robot.events.0.true_values.tool_mass"``.

        Raises
        ------
        ValueError
            If a name is not a field, or the result does not validate.
        """
        data = self.model_dump()
        for dotted, value in changes.items():
            node = data
            parts = dotted.split(".")
            for part in parts[:-1]:
                node = _child(node, part, dotted)
            last = parts[-1]
            if isinstance(node, list):
                _child(node, last, dotted)  # the index must exist
                node[int(last)] = value
                continue
            if last not in node and not _free(parts[:-1]):
                raise ValueError(f"{dotted}: no such config field")
            node[last] = value
        return Config.model_validate(data)

    def to_toml(self) -> str:
        """The full configuration as TOML text (every field, defaults included)."""
        return tomli_w.dumps(self.model_dump(exclude_none=True))

    @classmethod
    def from_toml(cls, text: str) -> Config:
        """Parse and validate TOML text."""
        return cls.model_validate(tomllib.loads(text))


def flat_changes(changes: dict, prefix: str = "") -> dict:
    """Nested tables of changes as dotted names: ``{"a": {"b": 1}}`` -> ``{"a.b": 1}``.

    So that ``[set.simulation]`` or ``--set 'simulation={duration = 1}'`` changes the
    fields it names and keeps the section's others (an empty table stays a value).
    """
    flat = {}
    for key, value in changes.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            flat.update(flat_changes(value, f"{name}."))
        else:
            flat[name] = value
    return flat


#: Dict fields whose keys are free (``with_changes`` may add one); ``*`` stands for a
#: list index.
FREE_DICTS = {"robot.true_values", "robot.events.*.true_values"}


def _free(parts: list[str]) -> bool:
    return ".".join("*" if p.isdigit() else p for p in parts) in FREE_DICTS


def _child(node, part: str, dotted: str):
    """The section or list entry ``part`` of ``node``, for :meth:`Config.with_changes`."""
    if isinstance(node, list):
        if part.isdigit() and int(part) < len(node):
            return node[int(part)]
        raise ValueError(f"{dotted}: {part!r} is not an entry of that list; allowed: "
                         f"0..{len(node) - 1}" if node else f"{dotted}: that list is empty")
    if isinstance(node, dict) and isinstance(node.get(part), dict | list):
        return node[part]
    raise ValueError(f"{dotted}: no such config section {part!r}")


# The config as text for people (error lines, the reference): adaptarm.config_text.
from adaptarm.config_text import (  # noqa: E402, F401 - re-exported
    format_validation_error,
    readable_errors,
    reference_markdown,
    toml_value,
)
