"""A config's robot-sized fields: derived ones filled, per-joint ones as lists.

:func:`resolve` is :meth:`adaptarm.config.Config.resolved`: the fields of
:data:`~adaptarm.config.settings.DERIVED` that are unset are filled for the config's
robot by the rule of :mod:`adaptarm.robots.defaults` (the robot is built once, cached:
:func:`adaptarm.build.build_robot`). Everything else is left as given: a scalar gain
stays a scalar, which the loop applies to every joint.

:func:`sized_list` gives a per-joint or per-unknown field as the list that runs (a
scalar broadcast, a derived field filled), so that ``with_changes`` can address one
entry of it (``"controller.kp.0"``).
"""

from __future__ import annotations

#: Fields with one value per joint ("joint") or per unknown parameter ("unknown").
SIZED = {"trajectory.start_deg": "joint", "trajectory.goal_deg": "joint",
         "controller.kp": "joint", "controller.kv": "joint", "controller.psi": "joint",
         "controller.sl_lambda": "joint", "controller.sl_kd": "joint",
         "controller.tau_max": "joint", "simulation.initial_q_deg": "joint",
         "simulation.initial_qd": "joint", "estimator.p0": "unknown",
         "controller.adapt_gain": "unknown"}


def resolve(cfg):
    """``cfg`` with its unset derived fields filled for its robot (``cfg`` if none is).

    The config must be valid (its robot builds); the values filled are the robot
    build's (:class:`adaptarm.build.RobotBuild` ``start_deg``, ``goal_deg``, ``p0``),
    a reference that is not point-to-point its own start, goal and t_f
    (:func:`reference_fields`), and a planar link's unset ``com`` and ``inertia`` a uniform rod's
    (:func:`adaptarm.robots.defaults.link_com`, ``link_inertia``).
    """
    from adaptarm.build import build_robot

    tr, est = cfg.trajectory, cfg.estimator
    links = cfg.robot.links or []
    rods = any(lk.com is None or lk.inertia is None for lk in links)
    if tr.start_deg is not None and tr.goal_deg is not None and est.p0 is not None \
            and not rods and tr.point_to_point:
        return cfg
    rob = build_robot(cfg.robot)
    update = {"robot": _rods(cfg.robot)} if rods else {}
    if not tr.point_to_point:  # start, goal and t_f are the reference's own
        update["trajectory"] = tr.model_copy(update=reference_fields(tr, rob.n_joints))
    elif tr.start_deg is None or tr.goal_deg is None:
        update["trajectory"] = tr.model_copy(update={
            "start_deg": rob.start_deg.tolist() if tr.start_deg is None else tr.start_deg,
            "goal_deg": rob.goal_deg.tolist() if tr.goal_deg is None else tr.goal_deg})
    if est.p0 is None:
        update["estimator"] = est.model_copy(update={"p0": rob.p0.tolist()})
    return cfg.model_copy(update=update)


def reference_fields(tr, n: int) -> dict:
    """``start_deg``, ``goal_deg`` and ``t_f`` of a reference that is not point-to-point."""
    import numpy as np

    from adaptarm.references import reference

    ref = reference(tr, n)
    if tr.kind == "waypoints":  # the points as given, not through radians and back
        return {"start_deg": list(map(float, tr.points_deg[0])),
                "goal_deg": list(map(float, tr.points_deg[-1])), "t_f": ref.t_f}
    return {"start_deg": np.rad2deg(ref.start).tolist(),
            "goal_deg": np.rad2deg(ref.goal).tolist(), "t_f": ref.t_f}


def _rods(robot):
    """``robot`` with its links' unset ``com`` and ``inertia`` filled (uniform rods)."""
    from adaptarm.robots.defaults import link_com, link_inertia

    return robot.model_copy(update={"links": [
        lk.model_copy(update={"com": link_com(lk), "inertia": link_inertia(lk)})
        for lk in robot.links]})


def sized_list(cfg, field: str):
    """The field ``field`` (a key of :data:`SIZED`) of ``cfg`` as the list that runs.

    A scalar becomes one value per joint (or unknown); an unset derived field its
    derived value; ``initial_q_deg`` unset the trajectory's start, ``initial_qd`` unset
    zeros. None for a field that stays unset (``tau_max``: no limit).
    """
    from adaptarm.build import build_robot

    full = resolve(cfg)
    section, name = field.split(".")
    value = getattr(getattr(full, section), name)
    if value is None and field == "simulation.initial_q_deg":
        value = full.trajectory.start_deg
    if value is None and field == "simulation.initial_qd":
        value = 0.0
    if value is None or isinstance(value, list):
        return value
    rob = build_robot(cfg.robot)
    size = rob.n_joints if SIZED[field] == "joint" else len(rob.named_unknown)
    return [value] * size
