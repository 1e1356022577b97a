r"""adaptarm: adaptive computed-torque control of manipulators with an on-line supervisor.

Implements De la Sen & Almansa (2002); ``docs/readings.md`` says how each part of the
paper is read. The flow, module by module::

  Config (config/)  --build_robot (build.py)-->  the arm, its parameter split, events
      |                                                  |
      +------------- inputs.prepare ---------------------+
      v
  Model (constant) + Data (mutable) + Recording        (structures.py)
      |
      v   loop.run_loop, compiled (Numba) or the same code interpreted
  +--------------------------- sample k, at t_k ---------------------------------+
  |  faults: the reading q_k, qd_k            (control/faults.py)                |
  |  controller: control/sample.controller_sample                              |
  |     reference -> period T_k (sampling.py) -> loss J_k, rho, c_k / lambda_k  |
  |     (supervisor.py) -> estimator (13) (estimator.py) -> torque (2),(3)     |
  |     (computed_torque.py; Craig, Slotine-Li: comparators.py) -> limits     |
  |  record sample k                                                           |
  |  plant: tau_k held on [t_k, t_k + T_k)     (plants/: planar | Pinocchio |   |
  |         RK4, or MuJoCo's own                         MuJoCo)              |
  +----------------------------------------------------------------------------+
      v
  SimulationResult (results.py): named arrays, metrics, NetCDF, plots
      v
  sweeps (sweep), tuning (tune/), the paper's reproduction and report (experiments/)

The same controller sample runs alone in your own loop: ``adaptarm.Controller(cfg)``
and ``ctl.step(t, q, qd, qdd)`` (controller.py); ``adaptarm.Simulator(cfg)`` is the
config's plant for such a loop (simulator.py), the two giving the simulator's record.

Quick use::

    import adaptarm
    cfg = adaptarm.load_scenario("paper-5.2-unsupervised")
    res = adaptarm.simulate(cfg.with_changes({"estimator.c0": 1e6}))
    print(res.metrics["ise"]); res.to_dataset()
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
from adaptarm.simulator import Simulator  # noqa: E402

__all__ = ["Config", "Controller", "SimulationResult", "Simulator", "load_scenario",
           "scenario_text", "scenarios", "simulate", "simulate_batch", "__version__"]
