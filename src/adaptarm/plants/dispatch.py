"""The plant protocol and its generic operations, one function an operation.

:class:`Plant` is what the loop and the controller ask of a robot; :func:`workspace`,
:func:`regressor`, :func:`mass_matrix`, :func:`forward_dynamics`, :func:`hold_torque`
and the optional :func:`forward_dynamics_keep`, :func:`forward_dynamics_reuse` and
:func:`joints` call a compiled family's registered kernels (:func:`register_compiled`;
Numba overloads, chosen from the plant's type when the loop is compiled) or a Python
family's methods. The package's docstring (:mod:`adaptarm.plants`) tells the families
apart; this module is the only place that knows the difference (:func:`compiles`).
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from numba.core.errors import TypingError
from numba.extending import overload

from adaptarm.jit import LINKED_ONLY, inline_kernel


@runtime_checkable
class Plant(Protocol):
    """What the loop asks of a robot model (shapes: n joints, s standard parameters).

    ``pi`` is a standard parameter vector (s,): the estimate's, for the controller's
    mass matrix, or the true one, for the plant's motion (events change it, so it is
    passed rather than stored). ``ws`` is the object :meth:`workspace` returns, and it
    belongs to that plant: a family may keep a memo in it (the planar one keeps the
    angles and Coulomb shapes of its last regressor), so a workspace made by hand or
    shared with another plant (other lengths, friction shape or ``eps``) can give stale
    numbers.
    """

    def workspace(self) -> Any:
        """Scratch memory for the other methods (None if the family needs none).

        A new one for each plant that uses it, from this method only (see above).
        """

    def regressor(self, q, qd, qd_r, qdd, ws, out) -> None:
        """Fill ``out`` (n, s): ``Y pi = M(q) qdd + C(q, qd) qd_r + G(q) + F(qd)``.

        ``qd_r`` is ``qd`` itself for inverse dynamics, a reference rate for Slotine-Li.
        """

    def mass_matrix(self, pi, q, ws, out) -> None:
        """Fill ``out`` (n, n) with M(q) of the standard vector ``pi``."""

    def forward_dynamics(self, pi, q, qd, tau, ws, out) -> None:
        """Fill ``out`` (n,) with qdd of the arm ``pi`` under the torque ``tau``."""

    def hold_torque(self, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out) -> bool:
        """Advance ``x`` = (q, qd) (2n,) in place over ``period`` under ``tau`` held.

        ``qdd`` (n,) receives the acceleration at the end under ``tau``. ``sim`` is the
        run's :class:`~adaptarm.structures.SimulationModel` (the integrator and its
        tolerances), ``stages`` (:func:`stage_rows`, n) and ``ode`` scratch, ``state``
        the integrator's state carried between intervals, ``out`` the sample's record
        row (its ``plant_*`` fields: steps, evaluations, error and stiffness
        estimates). False: the integrator could not meet its tolerance. The compiled
        families' is :func:`adaptarm.plants.integrators.hold`.
        """


#: Compiled families: named tuple class -> its kernels (a namespace with the five
#: operations of :class:`Plant`, and any of the optional ones, each a Numba kernel
#: taking the plant first).
COMPILED: dict[type, Any] = {}


def register_compiled(cls: type, kernels: Any) -> None:
    """Make a named-tuple family compile into the loop (see the module docstring)."""
    COMPILED[cls] = kernels


def compiles(plant) -> bool:
    """Whether the loop runs compiled with this plant."""
    return type(plant) in COMPILED


def _kernel(plant_type, operation: str):
    """The family's kernel for ``operation``, as the Python function Numba compiles."""
    cls = getattr(plant_type, "instance_class", None)
    if cls not in COMPILED:
        raise TypingError(f"{plant_type} is not a compiled plant family; run it through "
                          "the loop's Python engine (adaptarm.plants.compiles is False)")
    fn = getattr(COMPILED[cls], operation)
    return getattr(fn, "py_func", fn)


def workspace(plant):
    """The plant's scratch memory (:meth:`Plant.workspace`)."""
    return plant.workspace()


def regressor(plant, q, qd, qd_r, qdd, ws, out):
    """The standard regressor into ``out`` (:meth:`Plant.regressor`)."""
    plant.regressor(q, qd, qd_r, qdd, ws, out)


def mass_matrix(plant, pi, q, ws, out):
    """M(q) of ``pi`` into ``out`` (:meth:`Plant.mass_matrix`)."""
    plant.mass_matrix(pi, q, ws, out)


def forward_dynamics(plant, pi, q, qd, tau, ws, out):
    """The plant's acceleration into ``out`` (:meth:`Plant.forward_dynamics`)."""
    plant.forward_dynamics(pi, q, qd, tau, ws, out)


def hold_torque(plant, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
    """The plant over one period under a held torque (:meth:`Plant.hold_torque`)."""
    return plant.hold_torque(pi, x, qdd, tau, period, sim, ws, stages, ode, state, out)


#: Rows of the RK4 scratch ``stages`` before ``keep`` (:func:`forward_dynamics_keep`).
STAGE_ROWS = 9


@inline_kernel
def stage_rows(n):
    """Rows of the RK4 scratch ``stages`` of n joints: :data:`STAGE_ROWS`, then ``keep``'s.

    ``keep``: the state (2 rows), a flag, and forward dynamics' terms, M's upper
    triangle and the bias, ``n (n + 3) / 2`` numbers in rows of n.
    """
    return STAGE_ROWS + 3 + (n + 4) // 2


@inline_kernel
def forget_kept(keep):
    """Mark the terms in ``keep`` as not kept (its flag, ``keep[2, 0]``)."""
    keep[2, 0] = 0.0


def forward_dynamics_keep(plant, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics`, keeping what a next call at the same state can reuse.

    ``keep`` is ``stages[STAGE_ROWS:]`` (:func:`stage_rows`). A family with closed-form
    terms (the planar arms) keeps them there with the state; the next stage at that
    state, :func:`forward_dynamics_reuse` (another torque: the loop's next sample),
    solves with them: the same numbers, one evaluation of M and the bias fewer a
    sample. Other families keep nothing.
    """
    fn = getattr(plant, "forward_dynamics_keep", None)
    if fn is None:
        forget_kept(keep)
        plant.forward_dynamics(pi, q, qd, tau, ws, out)
    else:
        fn(pi, q, qd, tau, ws, out, keep)


def forward_dynamics_reuse(plant, pi, q, qd, tau, ws, out, keep):
    """``out`` from the terms in ``keep`` where they are of (q, qd): True, else False.

    On False ``out`` is untouched: the caller computes it (:func:`forward_dynamics`).
    The caller keeps the terms of the parameters ``pi``: it calls :func:`forget_kept`
    when they change (the loop's plant events).
    """
    fn = getattr(plant, "forward_dynamics_reuse", None)
    return False if fn is None else fn(pi, q, qd, tau, ws, out, keep)


def joints(plant, n):
    """The plant's number of joints, ``n`` (the caller's run-time count) where unknown.

    A compiled family whose type holds it (the planar arms: their ``lengths`` tuple)
    returns it as a constant of the compiled loop: arrays the loop makes of that size
    have a length known when compiled, and loops over them unroll.
    """
    fn = getattr(plant, "joints", None)
    return n if fn is None else fn()


#: Inlined by LLVM (``forceinline``: alwaysinline), as the loop's pieces are
#: (:mod:`adaptarm.jit`): a real call costs 7 % of the paper-5.2 loop (measured).
#: Not cached on their own: a kernel's Python function is also a dispatcher's (the
#: family's methods call it from Python), and the two would share one cache entry;
#: the callers' caches hold them. No Python wrapper: only compiled callers run them
#: (so no machine code of their own either, :mod:`adaptarm.codegen`).
_OPTIONS = {"jit_options": {"error_model": "numpy", "forceinline": True, **LINKED_ONLY}}


@overload(workspace, **_OPTIONS)
def _workspace(plant):
    return _kernel(plant, "workspace")


@overload(regressor, **_OPTIONS)
def _regressor(plant, q, qd, qd_r, qdd, ws, out):
    return _kernel(plant, "regressor")


@overload(mass_matrix, **_OPTIONS)
def _mass_matrix(plant, pi, q, ws, out):
    return _kernel(plant, "mass_matrix")


@overload(forward_dynamics, **_OPTIONS)
def _forward_dynamics(plant, pi, q, qd, tau, ws, out):
    return _kernel(plant, "forward_dynamics")


def _keep_nothing(plant, pi, q, qd, tau, ws, out, keep):
    forget_kept(keep)
    forward_dynamics(plant, pi, q, qd, tau, ws, out)


def _reuse_nothing(plant, pi, q, qd, tau, ws, out, keep):
    return False


def _kernel_or(plant_type, operation: str, default):
    cls = getattr(plant_type, "instance_class", None)
    if cls in COMPILED and not hasattr(COMPILED[cls], operation):
        return default
    return _kernel(plant_type, operation)


@overload(forward_dynamics_keep, **_OPTIONS)
def _forward_dynamics_keep(plant, pi, q, qd, tau, ws, out, keep):
    return _kernel_or(plant, "forward_dynamics_keep", _keep_nothing)


@overload(forward_dynamics_reuse, **_OPTIONS)
def _forward_dynamics_reuse(plant, pi, q, qd, tau, ws, out, keep):
    return _kernel_or(plant, "forward_dynamics_reuse", _reuse_nothing)


def _joints_unknown(plant, n):
    return n


@overload(joints, **_OPTIONS)
def _joints(plant, n):
    return _kernel_or(plant, "joints", _joints_unknown)


@overload(hold_torque, **_OPTIONS)
def _hold_torque(plant, pi, x, qdd, tau, period, sim, ws, stages, ode, state, out):
    return _kernel(plant, "hold_torque")
