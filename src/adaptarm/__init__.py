r"""adaptarm: adaptive computed-torque control of manipulators with an on-line supervisor.

Implements De la Sen & Almansa (2002); ``docs/readings.md`` says how each part is read.

The loop (everything on the controller side happens at the sampling instants t_k)::

    reference q_d(t) --> computed-torque law (2),(3) with P_hat --> ZOH tau_k on
         ^                       ^                                  [t_k, t_k + T_k)
         |                       |                                        |
         |              estimator (13) <-- measured q, qd (and qdd) <-- arm (1), RK4
         |                       ^
         +----- supervisor: c_k or lambda_k, and the next period T_k (later issues)

Quick use (and ``adaptarm.Controller(cfg).step(t, q, qd, qdd)`` in your own loop)::

    import adaptarm
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    res = adaptarm.simulate(cfg.with_changes({"estimator.c0": 1e6}))
    print(res.metrics["ise"]); res.to_dataset()

Modules: :mod:`~adaptarm.robots` (models, dynamics, regressor),
:mod:`~adaptarm.trajectories`, :mod:`~adaptarm.control` (control law, estimator),
:mod:`~adaptarm.simulate` (the sampled-data loop), :mod:`~adaptarm.results`
(record, metrics), :mod:`~adaptarm.config`, :mod:`~adaptarm.experiments` (scenarios),
:mod:`~adaptarm.cli`.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("adaptarm")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+src"

from adaptarm.batch import simulate_batch  # noqa: E402
from adaptarm.config import Config  # noqa: E402
from adaptarm.controller import Controller  # noqa: E402
from adaptarm.experiments import load_scenario, scenario_text, scenarios  # noqa: E402
from adaptarm.results import SimulationResult  # noqa: E402
from adaptarm.simulate import simulate  # noqa: E402

__all__ = ["Config", "Controller", "SimulationResult", "load_scenario", "scenario_text",
           "scenarios", "simulate", "simulate_batch", "__version__"]
