"""Turn a :class:`~adaptarm.config.Config` into the arrays the sampled-data loop takes."""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np

from adaptarm.control.safety import STATUS_OK
from adaptarm.results import SCALAR_VARS, metric_accumulators
from adaptarm.robots import planar


def _periods(cfg) -> np.ndarray:
    smp = cfg.sampling
    return np.array(smp.periods if smp.law == "sequence" else [smp.t0], float)


def _capacity(cfg, n: int, r: int) -> int:
    """Samples the full record holds: the most the run can take, plus two.

    Raises
    ------
    ValueError
        If those arrays would not fit in this machine's memory.
    """
    sim = cfg.simulation
    cap = int(np.ceil(sim.duration / cfg.sampling.shortest())) + 2
    floats = 1 + 6 * n + r + len(SCALAR_VARS) + (r * r if sim.record_covariance else 0)
    need = 8.0 * cap * floats
    try:
        have = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):  # no sysconf (Windows): no check
        have = np.inf
    if need > have:
        raise ValueError(
            f"simulation.duration: {sim.duration} s at periods down to "
            f"{cfg.sampling.shortest()} s is up to {cap} samples, a full record of "
            f"{need / 2**30:.3g} GiB, more than this machine's {have / 2**30:.3g} GiB; "
            "allowed: a shorter duration, a longer shortest period (sampling.t0, t_min or "
            "periods), or the lean mode (metrics only)")
    return cap


class _Content:
    """A settings section, hashed and compared by its content (a cache key).

    The content is the section's JSON: exact for floats (shortest round-trip form, so
    ``-0.0`` is not ``0.0``), and made by pydantic's compiled serializer.
    """

    __slots__ = ("section", "key")

    def __init__(self, section):
        self.section, self.key = section, section.model_dump_json()

    def __hash__(self):
        return hash(self.key)

    def __eq__(self, other):
        return isinstance(other, _Content) and self.key == other.key


@lru_cache(maxsize=32)
def _robot_inputs(content: _Content) -> dict:
    """The robot section's part of the loop's inputs (arrays, and the arm itself).

    The arm, its friction shape and link lengths (``None`` for a URDF arm), the
    unknowns' split, the event plants. Pure in the section's content, so a sweep over
    other settings computes them once (the base-parameter identification included).
    The caller copies the arrays.
    """
    from adaptarm.robots import is_urdf, robot_model
    from adaptarm.robots.identify import base_parameters

    robot = content.section
    base_arm = robot_model(robot)
    arm = base_arm.with_values(robot.true_values)
    unknown = tuple(robot.unknown) if robot.unknown is not None else arm.default_unknown
    a_unknown, pi_known, p_true = arm.split(unknown)
    mode = planar.COULOMB_SIGN if robot.coulomb == "sign" else planar.COULOMB_TANH
    eps = float(robot.coulomb_eps)
    # planar: the lengths as a tuple, so the joint count is part of the compiled type
    lengths = None if is_urdf(robot.model) else tuple(float(v) for v in arm.lengths)
    reduction = None
    if robot.base_parameters:
        if lengths is None:
            from adaptarm.urdf_plant import PinocchioDynamics

            regressor = PinocchioDynamics(arm, mode, eps).inverse_dynamics_regressor
        else:
            def regressor(q, qd, qdd):
                return planar.regressor(lengths, float(arm.gravity), mode, eps, q, qd, qdd)
        reduction = base_parameters(regressor, a_unknown, unknown, n_joints=arm.n_joints)
        a_unknown = np.ascontiguousarray(a_unknown[:, reduction.independent])
        p_true = reduction.reduce(p_true)
        unknown = reduction.names
    values = dict(robot.true_values)
    pis = []
    for ev in robot.events:  # each event's plant, cumulative
        values.update(ev.true_values)
        pis.append(base_arm.with_values(values).standard())
    standard = arm.standard()
    # the truth the estimates are judged against: the plant after its last event
    final_arm = arm.with_values(values) if robot.events else arm
    p_final = final_arm.split(reduction.full_names if reduction else unknown)[2]
    return {"arm": arm, "mode": mode, "eps": eps, "lengths": lengths,
            "unknown": unknown, "base": reduction, "a_unknown": a_unknown,
            "pi_known": pi_known, "p_true": p_true, "standard": standard,
            "event_times": np.array([ev.time for ev in robot.events] + [np.inf]),
            "event_pis": np.array(pis + [standard]).reshape(len(pis) + 1, -1),
            "p_final": reduction.reduce(p_final) if reduction else p_final}


def prepare(cfg, *, lean: bool = False):
    """Arrays the loop needs for ``cfg``.

    Parameters
    ----------
    cfg : Config
        The run.
    lean : bool
        Record nothing per sample (a ring of two samples) and keep only the running
        metrics: memory constant in the run's length.

    Returns
    -------
    args : tuple
        ``(model, ctrl, est, sup, traj, timing, faults, safety, state, rec)``, the
        loop's arguments
        before ``t_stop``.
    meta : dict
        The resolved model, parameter names and true values.
    """
    from adaptarm.control.comparators import KINDS as COMPARATORS
    from adaptarm.control.estimator import ACCELERATIONS, NORMS
    from adaptarm.control.sampling import LAWS, SCHEDULES
    from adaptarm.control.supervisor import PARAMETERS, PREDICTIONS, RULES
    from adaptarm.control.supervisor import SETTINGS as SUPERVISOR_SETTINGS
    from adaptarm.trajectories import KINDS, STARTS
    from adaptarm.values import diagonal, initial_gain, square_matrix

    rob = _robot_inputs(_Content(cfg.robot))
    arm, unknown, reduction = rob["arm"], rob["unknown"], rob["base"]
    a_unknown, pi_known, p_true = (rob[k].copy() for k in ("a_unknown", "pi_known", "p_true"))
    mode, eps, geometry = rob["mode"], rob["eps"], rob["lengths"]
    if geometry is None:  # a URDF arm: Pinocchio's data is per run
        from adaptarm.urdf_plant import PinocchioDynamics

        geometry = PinocchioDynamics(arm, mode, eps)
    model = (geometry, float(arm.gravity), mode, eps, rob["standard"].copy())
    n, r = arm.n_joints, len(unknown)
    ctl = cfg.controller
    ctrl = (a_unknown, pi_known, np.array(ctl.kp, float), np.array(ctl.kv, float),
            COMPARATORS[ctl.kind], diagonal(ctl.adapt_gain, r), diagonal(ctl.psi, n),
            diagonal(ctl.sl_lambda, n), diagonal(ctl.sl_kd, n))
    e = cfg.estimator
    est = (NORMS[e.norm], ACCELERATIONS[e.acceleration], float(e.acceleration_filter_tau),
           float(e.dead_zone), e.torque_estimate == "updated")
    fl = cfg.faults
    faults = (int(fl.seed), float(fl.noise_q), float(fl.noise_qd),
              2 * np.pi / fl.encoder_counts if fl.encoder_counts else 0.0,
              float(fl.drop_rate), float(fl.nonfinite_rate))
    sim = cfg.simulation
    safety = (diagonal(ctl.tau_max, n) if ctl.tau_max is not None else np.full(n, np.inf),
              np.array(e.p_min, float) if e.p_min is not None else np.full(r, -np.inf),
              np.array(e.p_max, float) if e.p_max is not None else np.full(r, np.inf),
              float(sim.max_abs_q), float(sim.max_abs_qd), float(sim.max_abs_p),
              bool(sim.check_mass_matrix))
    sv = cfg.supervisor
    f0 = initial_gain(e.f0, r)
    lam_min, lam_max = sv.bounds()
    named = {
        "mode": PARAMETERS[sv.parameter], "active": bool(sv.active), "n1": int(sv.n1),
        "n2": int(sv.n2), "sigma": float(sv.sigma),
        "q_c": square_matrix(sv.q_c, n, "supervisor.q_c"),
        "q_p": square_matrix(sv.q_p, n, "supervisor.q_p"),
        "prediction": PREDICTIONS[sv.prediction],
        "rule": RULES[sv.rule], "rise_tol": float(sv.rise_tol), "rho0": float(sv.rho0),
        "delta_rho": float(sv.delta_rho), "k_bound": float(sv.k_bound),
        "c_bar": float(sv.c_bar), "c_min": float(sv.c_min), "c_max": float(sv.c_max),
        "c0": float(e.c0), "lam0": float(e.lam), "gamma0": float(e.gamma),
        "lam_bar": float(sv.lam_bar), "lam_min": float(lam_min), "lam_max": float(lam_max),
        "delta": float(sv.delta),
        "trace_bound": float(sv.trace_bound if sv.trace_bound is not None else np.trace(f0)),
        "guard": 1 if sv.trace_guard == "scale" else 0, "gamma_bar": float(sv.gamma_bar),
        "gamma_min": float(sv.gamma_min), "gamma_max": float(sv.gamma_max),
        "g_offset": float(sv.lam_bar if sv.parameter == "lambda" and sv.lambda_g == "lam_bar"
                          else sv.c_bar)}
    sup = tuple(named[key] for key in SUPERVISOR_SETTINGS)
    tr = cfg.trajectory
    traj = (KINDS[tr.kind], np.deg2rad(np.array(tr.start_deg, float)),
            np.deg2rad(np.array(tr.goal_deg, float)), float(tr.t_f),
            STARTS[tr.start_acceleration])
    smp = cfg.sampling
    timing = (_periods(cfg), int(cfg.simulation.substeps), float(cfg.simulation.duration),
              LAWS[smp.law], float(smp.t0), float(smp.t_min), float(smp.t_max), float(smp.c),
              float(smp.beta), smp.joint - 1 if smp.error == "joint" else -1,
              1.0 if smp.error_unit == "rad" else 180.0 / np.pi, SCHEDULES[smp.schedule],
              float(smp.schedule_tau), float(smp.stop_time), bool(lean),
              rob["event_times"].copy(), rob["event_pis"].copy())
    q_init = np.deg2rad(np.array(sim.initial_q_deg if sim.initial_q_deg is not None
                                 else tr.start_deg, float))
    qd_init = np.array(sim.initial_qd if sim.initial_qd is not None else np.zeros(n), float)
    h_len = max(sv.n1, 2) + 1
    p0 = np.array(e.p0, float) if reduction is None else reduction.reduce(e.p0)
    if ctl.kind == "computed-torque" and ctl.fixed == "true":
        p0 = p_true.copy()
    state = (np.concatenate([q_init, qd_init]), p0, f0, np.zeros(n),
             qd_init.copy(), np.zeros(n), np.zeros(n), np.array([0.0, cfg.sampling.t0, 0.0]),
             np.array([0, STATUS_OK, 0, 0, 0], dtype=np.int64),
             np.array([sv.rho0, sv.rho0 - sv.delta_rho, 0.0, 1.0,
                       e.lam if sv.parameter == "lambda" else e.gamma, e.c0, e.lam, e.gamma]),
             np.zeros((h_len, n)), np.zeros(h_len), metric_accumulators(n))
    cap = 2 if lean else _capacity(cfg, n, r)
    rec = (np.zeros(cap), np.zeros((cap, n)), np.zeros((cap, n)), np.zeros((cap, n)),
           np.zeros((cap, n)), np.zeros((cap, n)), np.zeros((cap, n)), np.zeros((cap, r)),
           np.zeros((cap, len(SCALAR_VARS))),
           np.zeros((cap if (sim.record_covariance and not lean) else 0, r, r)))
    meta = {"arm": arm, "unknown": unknown, "base": reduction,
            "p_true": rob["p_final"].copy()}
    return (model, ctrl, est, sup, traj, timing, faults, safety, state, rec), meta
