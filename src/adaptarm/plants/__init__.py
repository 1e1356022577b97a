"""The robot the loop runs: one protocol for every family, one generic function an operation.

The loop and the controller never ask what kind of robot they have. They call
:func:`workspace`, :func:`regressor`, :func:`mass_matrix`, :func:`forward_dynamics`
and :func:`hold_torque` with the run's ``plant``, an object with the methods of
:class:`Plant`:

- **compiled families** (:mod:`adaptarm.plants.planar`, the paper's arm is one;
  :mod:`adaptarm.plants.tree`, every URDF serial arm) are
  named tuples registered with :func:`register_compiled`. In compiled code each
  generic function becomes the family's kernel, chosen from the plant's type when the
  loop is compiled (Numba overloads: no run-time dispatch, and the loop is cached);
  their methods call the same kernels, for Python callers.
- **Python families** (:mod:`adaptarm.plants.mujoco` for MuJoCo as the plant;
  :mod:`adaptarm.plants.pinocchio`, the tests' reference for URDF arms) are ordinary objects: the
  loop's code (:func:`adaptarm.loop.run_loop`, written once) then runs
  interpreted, and each generic function calls the object's method.

The compiled families' ``hold_torque`` is :func:`adaptarm.plants.integrators.hold`
(the error-controlled integrators, or RK4). Three more are optional:
:func:`forward_dynamics_keep` and :func:`forward_dynamics_reuse`
(the loop's acceleration after a hold keeps forward dynamics' terms, and the next hold's
first stage, at the same state, reuses them), and :func:`joints` (the number of joints
as a constant of the compiled loop, where the family's type holds it). A family without
the methods (or the registered kernels) gets :func:`forward_dynamics` for the first two,
and the run-time count for the third.

The protocol and the generic functions are :mod:`adaptarm.plants.dispatch` (the only
place that knows the difference: :func:`compiles`); a plant integrated from Python,
:mod:`adaptarm.plants.direct`. Both are re-exported here.
"""

from __future__ import annotations

from adaptarm.plants import planar as _planar  # noqa: F401  (registers the family)
from adaptarm.plants import tree as _tree  # noqa: F401  (registers the family)
from adaptarm.plants.direct import IntegratorState, acceleration, integrate, integrator_state
from adaptarm.plants.dispatch import (
    STAGE_ROWS,
    Plant,
    compiles,
    forget_kept,
    forward_dynamics,
    forward_dynamics_keep,
    forward_dynamics_reuse,
    hold_torque,
    joints,
    mass_matrix,
    register_compiled,
    regressor,
    stage_rows,
    workspace,
)

__all__ = ["STAGE_ROWS", "IntegratorState", "Plant", "acceleration", "compiles",
           "forget_kept", "forward_dynamics", "forward_dynamics_keep",
           "forward_dynamics_reuse", "hold_torque", "integrate", "integrator_state",
           "joints", "mass_matrix", "register_compiled", "regressor", "stage_rows",
           "workspace"]
