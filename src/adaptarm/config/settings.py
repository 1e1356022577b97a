"""The settings sections of a run, one frozen pydantic model each (TOML one to one).

Every field carries its unit and allowed range in its description, which the README's
configuration reference is generated from. Field-level rules (types, ranges) are
checked here; rules that relate fields to one another, or to the robot, are checked
for a whole :class:`~adaptarm.config.Config` at once (:mod:`adaptarm.config.checks`),
so that every problem is reported in one go.
"""

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from adaptarm.enums import (
    Acceleration,
    ControllerKind,
    DrivingError,
    Engine,
    FixedParameters,
    Integrator,
    LambdaBound,
    LambdaG,
    Law,
    Norm,
    PlantKind,
    Prediction,
    Rule,
    Schedule,
    Supervised,
    TorqueEstimate,
    TraceGuard,
)
from adaptarm.robots.defaults import INITIAL_FACTOR


class Frozen(BaseModel):
    """Base of every settings section: frozen, unknown keys refused, NaN/Inf refused."""

    # NaN and +-Inf are refused in every numeric field (with the field's name)
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True,
                              allow_inf_nan=False)


Gains = float | list[float]

#: Fields derived from the robot when unset (rule: :mod:`adaptarm.robots.defaults`);
#: the configuration reference shows ``derived`` as their default.
DERIVED = ("trajectory.start_deg", "trajectory.goal_deg", "estimator.p0",
           "robot.links[].com", "robot.links[].inertia")


class ControllerSettings(Frozen):
    """The control law: the paper's adaptive computed torque, or a comparator (spec 10)."""

    kind: ControllerKind.literal() = Field(
        "adaptive-ct", description="'adaptive-ct': law (2)-(3) with estimator (13) (the "
        "paper); 'computed-torque': the same law with fixed parameters; 'craig': Craig, "
        "Hsu & Sastry's adaptive computed torque; 'slotine-li': Slotine and Li's "
        "adaptive law.")
    kp: Gains = Field(100.0, description="Diagonal of Kp [1/s^2]: a scalar for every "
                      "joint, or one per joint; each > 0.")
    kv: Gains = Field(100.0, description="Diagonal of Kv [1/s]: a scalar for every "
                      "joint, or one per joint; each > 0.")
    fixed: FixedParameters.literal() = Field(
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


class EstimatorSettings(Frozen):
    """Estimator (13) and its free parameters when no supervisor drives them."""

    p0: list[float] | None = Field(
        None, description="Initial estimate, one per unknown parameter, in robot.unknown "
        "order [SI]; derived when unset: the model's documented estimate (paper arm: m1 = "
        f"10, m23 = 5, Izz = 1, v1 = 1), else, on planar arms, {INITIAL_FACTOR:g} times the "
        "parameter's nominal value in the model before true_values (a payload, or another "
        "value 0: 0), on URDF arms that nominal value itself (tool_mass: 0). A run whose "
        "estimate starts at the truth and stays there (no event changes it) warns: "
        "nothing to learn.")
    f0: float | list[float] | list[list[float]] = Field(
        1e4, description="Initial gain F_0: a scalar (times I), a diagonal, or a full "
        "symmetric positive definite matrix.")
    c0: float = Field(5e6, gt=0, description="Free parameter c_k when held constant "
                      "(units of ||W F W^T||), > 0.")
    lam: float = Field(1.0, gt=0, le=1, description="Forgetting factor lambda_k, in (0, 1].")
    norm: Norm.literal() = Field(
        "spectral", description="Norm in ||W F W^T||.")
    acceleration: Acceleration.literal() = Field(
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
    torque_estimate: TorqueEstimate.literal() = Field(
        "previous", description="Estimate in the torque (2) at t_k: 'previous', P_hat_k, "
        "as eq. (12) is indexed (default); 'updated', P_hat_{k+1}, which (13) computes at "
        "t_k from data already measured. Controller 'adaptive-ct' only (the comparators "
        "use their estimate at t_k). See docs/readings.md.")


Weight = float | list[float] | list[list[float]]


class SupervisorSettings(Frozen):
    """On-line supervision of one free parameter of (13): sections 4.1-4.3, Remark 4."""

    parameter: Supervised.literal() = Field(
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
    prediction: Prediction.literal() = Field(
        "paper", description="Error prediction: the paper's Taylor form (exact to degree 1) "
        "or the exact quadratic extrapolation; both on actual sample times.")
    rule: Rule.literal() = Field(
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
                         "= [delta, 1 - delta) and of the trace rule, in (0, 0.5).")
    lam_min: float | None = Field(None, description="Lower bound of lambda_k; default delta.")
    lam_max: float | None = Field(None, description="Upper bound of lambda_k; default 1 - "
                                  "delta (excluded with lambda_bound = 'open').")
    trace_bound: float | None = Field(None, description="T_r >= trace(F_0); default trace(F_0).")
    lambda_bound: LambdaBound.literal() = Field(
        "open", description="With 'lambda': 'open', lambda_k in [delta, 1 - delta) as "
        "Remark 4's domain says (a lambda_bar_k at or above lam_max leaves lambda_k at "
        "lambda_{k-1}, where the trace rule's c_k is finite); 'closed', lambda_k = lam_max "
        "there, as the printed clip says (the rule then has no finite c_k: c_max). See "
        "docs/readings.md.")
    trace_guard: TraceGuard.literal() = Field(
        "scale", description="With 'lambda': 'scale' rescales F_{k+1} to trace T_r when the "
        "trace rule alone would exceed it (the rule cannot ensure it when W is poor); "
        "'none' applies the paper's rule only.")
    lambda_g: LambdaG.literal() = Field(
        "lam_bar", description="With 'lambda': the constant x in the bound g_k = (K - x) / "
        "(||W F W^T|| delta_rho) of rho's step: 'lam_bar', Remark 4's change c_bar -> "
        "lambda_bar applied to g_k as well (then K must exceed lam_bar); 'c_bar', Step 1's "
        "g_k unchanged. See docs/readings.md.")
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


class SamplingSettings(Frozen):
    """Sampling instants t_{k+1} = t_k + T_k: fixed, or the period supervisor of 4.4."""

    law: Law.literal() = Field(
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
    error: DrivingError.literal() = Field(
        "joint", description="Driving error: one joint's tracking error, or the Euclidean "
        "norm of the error vector.")
    joint: int = Field(3, ge=1, description="Joint (1-based) whose error drives the law "
                       "(paper: 3).")
    error_unit: Literal["rad", "deg"] = Field(
        "rad", description="Unit of the driving error in the law's formula.")
    schedule: Schedule.literal() = Field(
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

    def shortest(self) -> float:
        """The shortest period the law can choose [s]."""
        if self.law == "sequence":
            return min(self.periods)
        return min(self.t0, self.t_min) if self.adaptive else self.t0


class FaultSettings(Frozen):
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


class SimulationSettings(Frozen):
    """Sampled-data simulation: ZOH torque, the plant integrated between samples."""

    duration: float = Field(1.0, gt=0, le=1e4, description="Simulated time [s], in (0, 1e4].")
    integrator: Integrator.literal() = Field(
        "auto", description="The internal plant's integrator over each hold interval: "
        "'auto' (Dormand-Prince 5(4) with error control, switching to the L-stable "
        "Rosenbrock-W method ROS34PW2 where its stiffness estimate says the step is "
        "limited by stability: Coulomb friction near rest on a light link), 'dopri5' or "
        "'rosenbrock' alone, or 'rk4': fixed steps (substeps a period), its error and "
        "stability estimated and reported, not controlled. See adaptarm.plants.integrators.")
    rtol: float = Field(1e-6, gt=0, lt=1, description="Relative tolerance of the plant's "
                        "local error a step, in (0, 1); 'rk4' is checked against it.")
    atol: float = Field(1e-8, gt=0, description="Absolute tolerance of the plant's local "
                        "error a step [rad and rad/s], > 0.")
    max_steps: int = Field(20000, ge=1, le=10**7, description="Most integrator steps in one "
                           "hold interval before the run stops (status 'stopped: the "
                           "plant's integrator ...'), in [1, 1e7].")
    substeps: int = Field(4, ge=1, le=10000, description="'rk4': steps per sample period; "
                          "the error-controlled integrators: the first step of the run is "
                          "t0 / substeps. In [1, 10000].")
    initial_q_deg: float | list[float] | None = Field(
        None, description="Initial angles [deg], one per joint or a scalar; default: the "
        "trajectory start.")
    initial_qd: float | list[float] | None = Field(
        None, description="Initial rates [rad/s], one per joint or a scalar; default 0.")
    plant: PlantKind.literal() = Field(
        "internal", description="The plant: adaptarm's RK4 integrator, or MuJoCo (its "
        "forward dynamics and RK4: the paper arm's MJCF ships with the package, URDF "
        "arms are read from their URDF). 'mujoco' runs the loop's Python engine.")
    engine: Engine.literal() = Field(
        "auto", description="'compiled' Numba loop, 'python' loop (same code, "
        "interpreted kernels), or 'auto' (compiled where the model allows).")
    record_covariance: bool = Field(False, description="Also record F_k at every sample.")
    max_samples: int = Field(
        20_000_000, ge=1, description="Most samples a run may take (simulation.duration over "
        "the shortest period the sampling law can choose); a config over it is refused "
        "before any work, so that a slip of a unit does not start days of CPU (raise it to "
        "ask for such a run). >= 1.")
    max_record_bytes: float = Field(
        2e9, gt=0, description="Most bytes a run's full per-sample record may take in "
        "memory (its run.nc is as large; memory peaks at about twice it while the file is "
        "written); a full-record run over it is refused before any work. Lean runs "
        "(sweeps, tunes, simulate(lean=True)) keep no record and are not limited by it. "
        "[bytes], > 0.")
    max_abs_q: float = Field(1e3, gt=0, description="Divergence bound on |q| [rad], > 0.")
    max_abs_qd: float = Field(1e4, gt=0, description="Divergence bound on |qd| [rad/s], > 0.")
    max_abs_p: float = Field(1e12, gt=0, description="Divergence bound on |P_hat|, > 0.")
    check_mass_matrix: bool = Field(True, description="Stop when M_hat(q_k) of the estimate "
                                    "is not positive definite.")
