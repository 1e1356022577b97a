"""Which engine runs a config: the compiled loop, or the same code interpreted.

:func:`plan` decides for one run (see :func:`adaptarm.simulate`); the background build
of the compiled loop is :mod:`adaptarm.precompile`.
"""

from __future__ import annotations

import inspect
from typing import NamedTuple

import numpy as np

from adaptarm import precompile
from adaptarm.loop import compiled_loop, run_loop
from adaptarm.plants import compiles


def runs_compiled(config) -> bool:
    """Whether a config runs :data:`compiled_loop` (a compiled plant, adaptarm's integrator).

    Every robot model has a compiled family (planar arms, URDF chains); MuJoCo as the
    plant and ``simulation.engine = "python"`` run the loop interpreted.
    """
    return config.simulation.engine != "python" and config.simulation.plant == "internal"


class Plan(NamedTuple):
    """How a run is executed (:func:`plan`)."""

    loop: object         #: :data:`compiled_loop` or :func:`run_loop` (interpreted)
    engine: str          #: "compiled" or "python"
    building: bool       #: the compiled loop is being built in the background meanwhile
    compiles_here: bool  #: the compiled loop is not cached: this process builds it first


def loop_for(config, model):
    """The loop that can run ``model``: compiled, or the same code interpreted."""
    if config.simulation.engine != "python" and config.simulation.plant == "internal" and \
            compiles(model.plant):
        return compiled_loop
    return run_loop


def plan(config, model, args, *, start_build: bool = True) -> Plan:
    """Which engine runs ``args`` (the loop's arguments) under ``simulation.engine``.

    ``"auto"``: the compiled loop if it is built (in this process or Numba's disk
    cache); if not, the interpreted engine now (the same numbers, bit for bit) while
    the compiled loop builds in the background for the next runs
    (:mod:`adaptarm.precompile`; with ``start_build`` False nothing is started, and
    the plan says what a run would do).
    ``"compiled"``: the compiled loop, built here first if needed. ``"python"``, or MuJoCo
    as the plant: interpreted.
    """
    if loop_for(config, model) is run_loop:
        return Plan(run_loop, "python", False, False)
    if precompile.available(compiled_loop, args):
        return Plan(compiled_loop, "compiled", False, False)
    if config.simulation.engine == "auto" and precompile.enabled():
        sig = precompile.signature(compiled_loop, args)
        if precompile.running(sig) or not start_build or precompile.start(config, sig):
            return Plan(run_loop, "python", True, False)
    return Plan(compiled_loop, "compiled", False, True)


#: :attr:`Plan.engine` of a run that began interpreted and went on compiled (:func:`handover`).
HANDED_OVER = "python, then compiled"


def handover(how: Plan, args):
    """The compiled loop for the rest of a run, if its background build has just landed.

    A run interpreted while the compiled loop builds (``how.building``) asks between
    chunks; once the build is done and cached, the rest of the run is compiled: the
    loop's structures are the same, and the two engines give the same numbers bit for
    bit, so the record is the one either engine alone would write. Only a run whose
    interim model is its own (a planar arm: :func:`interim_model`) is handed over.

    Returns
    -------
    Plan or None
        A plan of :data:`compiled_loop` (engine :data:`HANDED_OVER`), or None to go on
        as before.
    """
    if not how.building:
        return None
    sig = precompile.signature(compiled_loop, args)
    if precompile.running(sig) or not precompile.available(compiled_loop, args):
        return None
    return Plan(compiled_loop, HANDED_OVER, False, False)


def interim_model(model, arm):
    """The model an interim interpreted run uses while the compiled loop builds.

    A planar arm keeps its plant (interpreted, its kernels give the compiled record bit
    for bit). A URDF arm's tree kernels interpreted cost about 30 ms a sample, so the
    interim run takes Pinocchio's C++ dynamics instead
    (:class:`~adaptarm.plants.pinocchio.PinocchioPlant`, the same standard vector): about
    0.5 ms a sample, its record equal to the compiled one's to about 1e-9
    (tests/test_tree.py), not bit for bit.
    """
    from adaptarm.build import is_urdf_arm

    if not is_urdf_arm(arm):
        return model
    from adaptarm.plants.pinocchio import PinocchioPlant

    return model._replace(plant=PinocchioPlant(arm, model.plant.coulomb, model.plant.eps))


def plan_for(config) -> Plan:
    """:func:`plan` for a config, without starting anything (what a run would do)."""
    from adaptarm.inputs import prepare

    model, data, record, _ = prepare(config, lean=True)
    return plan(config, model, (model, data, record, 0.0), start_build=False)


def check_arguments(config=None, *, progress=None, lean=False, configs=None) -> None:
    """Refuse a run's arguments of the wrong kind, each with a ValueError naming it.

    Raises
    ------
    ValueError
        If ``config`` (or an entry of ``configs``) is not a :class:`~adaptarm.Config`,
        ``progress`` is neither None nor callable, or ``lean`` is not a bool.
    """
    from adaptarm.config import Config

    for name, cfg in ([("config", config)] if configs is None else
                      [(f"configs[{i}]", c) for i, c in enumerate(configs)]):
        if not isinstance(cfg, Config):
            raise ValueError(f"{name}: a {type(cfg).__name__}; allowed: an adaptarm.Config "
                             "(adaptarm.load_scenario, Config.from_toml, "
                             "Config.model_validate)")
    if progress is not None and not (callable(progress) and _takes_two(progress)):
        raise ValueError(f"progress: {progress!r}; allowed: None or a callable "
                         "progress(done, total)")
    if not isinstance(lean, (bool, np.bool_)):
        raise ValueError(f"lean: {lean!r}; allowed: True or False")


def _takes_two(fn) -> bool:
    """Whether ``fn(done, total)`` binds (True where its signature cannot be read)."""
    try:
        inspect.signature(fn).bind(0, 0)
    except TypeError:
        return False
    except ValueError:  # no signature (some builtins)
        return True
    return True

