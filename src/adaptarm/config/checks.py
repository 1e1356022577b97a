"""Rules that relate a config's fields to one another and to the robot, checked at once.

:func:`problems` returns one line per problem (``field: what is wrong; allowed: ...``),
every rule's, so a config with three unrelated mistakes is told all three. The robot
comes from :func:`adaptarm.build.build_robot`, the same build the loop's inputs use;
rules that need the joint or parameter count are skipped when the robot itself cannot
be built (its problems are reported instead).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from adaptarm.values import check_definite, diagonal, initial_gain, square_matrix


def _guard(out: list[str], fn, *args, **kwargs):
    """``fn(*args, **kwargs)``, a ValueError's message appended to ``out`` instead of raised."""
    try:
        return fn(*args, **kwargs)
    except ValueError as exc:
        out.append(str(exc))
        return None


def problems(cfg) -> list[str]:
    """Every cross-field problem of ``cfg`` (empty for a valid config)."""
    from adaptarm.build import build_robot

    out = _robot_section(cfg) + _supervisor_section(cfg.supervisor) + _sampling_section(
        cfg.sampling) + _work(cfg)
    try:
        robot = build_robot(cfg.robot)
    except ValueError as exc:
        return out + list(exc.args[0])
    out += _plant_rules(cfg) + list(degenerate_arm(robot))
    n, r = robot.n_joints, len(robot.named_unknown)
    lengths = _joint_lengths(cfg, n)
    out += lengths or _reference_rules(cfg, robot, n)
    out += _estimator_rules(cfg, robot.named_unknown, n)
    out += _controller_rules(cfg, n, r)
    out += _supervision_rules(cfg, n, r)
    return out


def _robot_section(cfg) -> list[str]:
    from adaptarm.robots import is_urdf

    out, rob = [], cfg.robot
    if rob.urdf is not None and rob.model != "urdf":
        out.append(f"robot.urdf: set for robot.model {rob.model!r}; allowed only with model "
                   "'urdf'")
    for field in ("tool_frame", "tip", "base", "locked_joints", "locked_pose"):
        if getattr(rob, field) not in (None, [], {}) and not is_urdf(rob.model):
            out.append(f"robot.{field}: set for robot.model {rob.model!r}; allowed only with "
                       "a URDF model")
    return out


def _supervisor_section(sup) -> list[str]:
    out = []
    if sup.c_min >= sup.c_max:
        out.append(f"supervisor.c_min: {sup.c_min} must be below c_max {sup.c_max}")
    if sup.k_bound <= sup.c_bar:
        out.append(f"supervisor.k_bound: {sup.k_bound}; allowed: > c_bar ({sup.c_bar}), so "
                   "that g_k > 0")
    if sup.parameter == "lambda" and sup.lambda_g == "lam_bar" and sup.k_bound <= sup.lam_bar:
        out.append(f"supervisor.k_bound: {sup.k_bound}; allowed with lambda_g = 'lam_bar': "
                   f"> lam_bar ({sup.lam_bar}), so that g_k > 0")
    lo, hi = sup.bounds()
    if not (0 < lo < hi <= 1):
        out.append(f"supervisor.lam_min/lam_max: [{lo}, {hi}]; allowed: 0 < lam_min < "
                   "lam_max <= 1")
    if sup.gamma_min >= sup.gamma_max:
        out.append(f"supervisor.gamma_min: {sup.gamma_min} must be below gamma_max "
                   f"{sup.gamma_max}")
    return out


def _sampling_section(smp) -> list[str]:
    out = []
    if smp.law == "sequence":
        if not smp.periods:
            out.append("sampling.periods: the 'sequence' law needs a non-empty list")
        else:
            bad = [p for p in smp.periods if not (1e-6 <= p <= 1.0)]
            if bad:
                out.append(f"sampling.periods: {bad}; allowed: each in [1e-6, 1] s")
    if smp.adaptive and not (smp.t_min <= smp.t0 <= smp.t_max):
        out.append(f"sampling.t0: {smp.t0}; allowed with an adaptive law: [t_min, t_max] = "
                   f"[{smp.t_min}, {smp.t_max}]")
    return out


def _work(cfg) -> list[str]:
    """A run over ``simulation.max_samples`` samples, refused before any work."""
    sim, smp = cfg.simulation, cfg.sampling
    if smp.law == "sequence" and not smp.periods:
        return []  # said by _sampling_section
    samples = sim.duration / smp.shortest()
    if samples <= sim.max_samples:
        return []
    return [f"simulation.duration: {sim.duration:g} s at periods down to {smp.shortest():g} s "
            f"is up to {samples:.3g} samples, more than simulation.max_samples = "
            f"{sim.max_samples}; allowed: a shorter run or a longer period, or raise "
            "simulation.max_samples to ask for it"]


def _plant_rules(cfg) -> list[str]:
    from adaptarm.robots import is_urdf

    out, rob = [], cfg.robot
    if cfg.simulation.plant != "mujoco":
        return out
    if is_urdf(rob.model):  # MuJoCo reads the URDF itself: it may refuse what Pinocchio takes
        from adaptarm.build import build_robot
        from adaptarm.plants.mujoco import mujoco_problem

        problem = mujoco_problem(build_robot(rob).arm)
        return [problem] if problem else []
    if rob.model == "planar":
        return ["simulation.plant: 'mujoco' has models for 'paper-3r' and the URDF arms, not "
                "robot.model 'planar'"]
    if rob.events:
        out.append("robot.events: not supported with simulation.plant = 'mujoco' on the "
                   "paper arm (its MJCF masses are fixed); allowed: plant 'internal', or a "
                   "URDF model")
    fixed = sorted(k for k in rob.true_values if k[0] not in "vk")
    if fixed:
        out.append(f"robot.true_values: {fixed} cannot change the paper arm's MJCF "
                   "(simulation.plant = 'mujoco'); allowed there: the friction values "
                   "v1..v3, k1..k3")
    return out


@lru_cache(maxsize=32)
def degenerate_arm(robot) -> tuple[str, ...]:
    """The motions without kinetic energy of a planar build's plants, a line each.

    ``robot`` is a :class:`~adaptarm.build.RobotBuild` (its plants: the arm with
    ``robot.true_values``, then after each event); the rule is
    :mod:`adaptarm.robots.degenerate`. A problem the links as given already have names
    the link's field (``robot.links.1.inertia: ...``); one the true values or an event
    bring, that field.
    """
    from adaptarm.build import is_urdf_arm
    from adaptarm.robots import robot_model

    if is_urdf_arm(robot.arm):
        return ()
    section = robot.section
    base = robot_model(section)
    given = {_key(m) for m in _motions(base)} if section.model == "planar" else set()
    plants, values = [("robot.true_values", robot.arm)], dict(section.true_values)
    for i, ev in enumerate(section.events):
        values.update(ev.true_values)
        plants.append((f"robot.events.{i}.true_values", base.with_values(values)))
    lines, seen = [], set()
    for where, arm in plants:
        for m in _motions(arm):
            if _key(m) in seen:
                continue
            seen.add(_key(m))
            if _key(m) in given:
                lines.append(f"robot.links.{m.link}.{m.field}: {m.value:.6g} {m.why}; "
                             f"allowed: {m.allowed}")
            else:
                lines.append(f"{where}: they make the plant degenerate: link {m.link + 1}'s "
                             f"{m.field} {m.value:.6g} {m.why}; allowed: {m.allowed}")
    return tuple(lines)


def _motions(arm) -> list:
    from adaptarm.robots.degenerate import ill_conditioned, singular_motions

    found = singular_motions(arm)
    near = None if found else ill_conditioned(arm)
    return found + ([near] if near is not None else [])


def _key(motion) -> tuple:
    return motion.link, motion.field, motion.why


def _joint_lengths(cfg, n: int) -> list[str]:
    """Per-joint fields: a scalar or one value per joint (unset: derived or default)."""
    out = []
    ctl = cfg.controller
    for field, value in (("trajectory.start_deg", cfg.trajectory.start_deg),
                         ("trajectory.goal_deg", cfg.trajectory.goal_deg),
                         ("controller.kp", ctl.kp), ("controller.kv", ctl.kv),
                         ("simulation.initial_q_deg", cfg.simulation.initial_q_deg),
                         ("simulation.initial_qd", cfg.simulation.initial_qd)):
        if isinstance(value, list) and len(value) != n:
            out.append(f"{field}: {len(value)} values given; allowed: {n} (one per joint: "
                       f"robot {cfg.robot.model!r} has {n} joints) or a scalar")
        elif value is not None and not np.all(np.isfinite(value)):
            out.append(f"{field}: values must be finite")
    for field, value in (("controller.kp", ctl.kp), ("controller.kv", ctl.kv)):
        if np.size(value) and np.min(value) <= 0:
            out.append(f"{field}: {value}; allowed: each > 0")
    return out


#: The fields of each kind of reference; those of another kind must stay unset.
KIND_FIELDS = {"waypoints": ("times", "points_deg", "velocities_deg_s"), "file": ("file",),
               "fourier": ("base_frequency", "a", "b", "offset_deg")}


def _reference_rules(cfg, robot, n: int) -> list[str]:
    """The reference's fields for its kind, the reference itself, and the joint limits."""
    from adaptarm.config.derive import reference_fields
    from adaptarm.limits import joint_limits, reference_problems
    from adaptarm.references import reference

    tr, out = cfg.trajectory, []
    own = KIND_FIELDS.get(tr.kind, ())
    for kind, fields in KIND_FIELDS.items():
        for field in fields:
            if field not in own and getattr(tr, field) is not None:
                out.append(f"trajectory.{field}: set for trajectory.kind {tr.kind!r}; "
                           f"allowed only with kind {kind!r}")
    out += _limit_fields(cfg.robot.limits, n)
    if out:
        return out
    try:
        if tr.point_to_point:
            ref = reference(cfg.resolved().trajectory, n)
        else:
            derived = reference_fields(tr, n)
            out += _derived_kept(tr, derived)
            if tr.start_acceleration != "profile":
                out.append(f"trajectory.start_acceleration: {tr.start_acceleration!r}; "
                           "allowed only with the point-to-point kinds (else 'profile')")
            ref = reference(tr, n)
    except ValueError as exc:
        return out + [str(exc)]
    limits = joint_limits(robot.arm, cfg.robot.limits, n)
    made_of = ("start_deg", "goal_deg", "t_f") if tr.point_to_point else own
    return out + reference_problems(ref, limits, names=getattr(robot.arm, "joint_names", None),
                                    fields=", ".join(f"trajectory.{f}" for f in made_of))


def _derived_kept(tr, derived: dict) -> list[str]:
    """start_deg, goal_deg, t_f of a reference given as data: unset, or its own values.

    Unset is the field's default (t_f's 0.5 too: a config written out with its
    defaults, ``to_toml``, reads back as it was).
    """
    from adaptarm.config.trajectory import TrajectorySettings

    out = []
    for field, value in derived.items():
        given = getattr(tr, field)
        if given is None or given == TrajectorySettings.model_fields[field].default:
            continue
        if not np.allclose(np.broadcast_to(given, np.shape(value)), value, rtol=1e-9,
                           atol=1e-9):
            out.append(f"trajectory.{field}: {given}; with kind {tr.kind!r} it is the "
                       f"reference's own, {np.round(value, 9).tolist()} (leave it unset)")
    return out


def _limit_fields(lim, n: int) -> list[str]:
    out = []
    if lim.position_deg is not None:
        if len(lim.position_deg) != n or any(len(row) != 2 for row in lim.position_deg):
            out.append(f"robot.limits.position_deg: {lim.position_deg}; allowed: {n} pairs "
                       "[lower, upper] (one per joint)")
        elif any(not lo < hi for lo, hi in lim.position_deg):
            out.append(f"robot.limits.position_deg: {lim.position_deg}; allowed: lower < "
                       "upper on every joint")
    for field in ("velocity_deg_s", "acceleration_deg_s2"):
        value = getattr(lim, field)
        if value is None:
            continue
        arr = _guard(out, diagonal, value, n, f"robot.limits.{field}")
        if arr is not None and np.any(arr <= 0):
            out.append(f"robot.limits.{field}: {value}; allowed: each > 0")
    return out


def _estimator_rules(cfg, unknown, n: int) -> list[str]:
    out, e, r = [], cfg.estimator, len(unknown)
    for field, bound in (("estimator.p_min", e.p_min), ("estimator.p_max", e.p_max)):
        if bound is not None and len(bound) != r:
            out.append(f"{field}: {len(bound)} values for {r} unknown parameters "
                       f"{list(unknown)}")
    if e.p_min is not None and e.p_max is not None and len(e.p_min) == len(e.p_max) and any(
            lo > hi for lo, hi in zip(e.p_min, e.p_max, strict=True)):
        out.append("estimator.p_min: must not exceed estimator.p_max")
    if e.p0 is not None and len(e.p0) != r:
        out.append(f"estimator.p0: {len(e.p0)} values given; allowed: {r} (one per unknown "
                   f"parameter {list(unknown)}), or unset (derived)")
    if cfg.robot.base_parameters:
        for field, value in (("estimator.f0", e.f0),
                             ("controller.adapt_gain", cfg.controller.adapt_gain)):
            if not isinstance(value, int | float):
                out.append(f"{field}: {value}; allowed with robot.base_parameters: a scalar "
                           "(the number of base parameters is found at run time)")
        if e.p_min is not None or e.p_max is not None:
            out.append("estimator.p_min: bounds are on named parameters; allowed with "
                       "robot.base_parameters: unset p_min and p_max")
    return out


def _controller_rules(cfg, n: int, r: int) -> list[str]:
    out, ctl = [], cfg.controller
    if ctl.tau_max is not None:
        lim = _guard(out, diagonal, ctl.tau_max, n, "controller.tau_max")
        if lim is not None and np.any(lim <= 0):
            out.append(f"controller.tau_max: {ctl.tau_max}; allowed: each > 0")
    for field, g, size in (("controller.adapt_gain", ctl.adapt_gain, r),
                           ("controller.psi", ctl.psi, n),
                           ("controller.sl_lambda", ctl.sl_lambda, n),
                           ("controller.sl_kd", ctl.sl_kd, n)):
        arr = _guard(out, diagonal, g, size, field)
        if arr is not None and (np.any(arr <= 0) or not np.all(np.isfinite(arr))):
            out.append(f"{field}: {g}; allowed: each > 0")
    psi = _guard([], diagonal, ctl.psi, n, "controller.psi")
    kv = _guard([], diagonal, ctl.kv, n, "controller.kv")
    if ctl.kind == "craig" and psi is not None and kv is not None and np.any(psi >= kv):
        out.append(f"controller.psi: {ctl.psi}; allowed: each below kv {ctl.kv} "
                   "(0 < psi_i < kv_i)")
    if ctl.kind != "adaptive-ct" and cfg.supervisor.parameter != "none":
        out.append(f"supervisor.parameter: {cfg.supervisor.parameter!r} supervises estimator "
                   f"(13); controller.kind {ctl.kind!r} does not use it (allowed: 'none')")
    smp = cfg.sampling
    if smp.adaptive and smp.error == "joint" and smp.joint > n:
        out.append(f"sampling.joint: {smp.joint}; allowed: 1..{n}")
    return out


def _supervision_rules(cfg, n: int, r: int) -> list[str]:
    out, sup, e = [], cfg.supervisor, cfg.estimator
    f0 = _guard(out, initial_gain, e.f0, r)
    if f0 is not None:
        _guard(out, check_definite, "estimator.f0", f0, strict=True)
    for field, w in (("supervisor.q_c", sup.q_c), ("supervisor.q_p", sup.q_p)):
        mat = _guard(out, square_matrix, w, n, field)
        if mat is not None:
            _guard(out, check_definite, field, mat, strict=False)
    if f0 is not None and sup.trace_bound is not None and \
            sup.trace_bound < np.trace(f0) * (1 - 1e-12):
        out.append(f"supervisor.trace_bound: {sup.trace_bound}; allowed: >= trace(F_0) = "
                   f"{np.trace(f0):g}")
    if sup.active:
        if not sup.c_min <= e.c0 <= sup.c_max:
            out.append(f"estimator.c0: {e.c0}; allowed with supervision: [c_min, c_max] = "
                       f"[{sup.c_min}, {sup.c_max}]")
        lo, hi = sup.bounds()
        if sup.parameter == "lambda" and not lo <= e.lam <= hi:
            out.append(f"estimator.lam: {e.lam}; allowed with lambda supervision: "
                       f"[lam_min, lam_max] = [{lo}, {hi}]")
        if sup.parameter == "gamma" and not sup.gamma_min <= e.gamma <= sup.gamma_max:
            out.append(f"estimator.gamma: {e.gamma}; allowed with gamma supervision: "
                       f"[{sup.gamma_min}, {sup.gamma_max}]")
    return out
