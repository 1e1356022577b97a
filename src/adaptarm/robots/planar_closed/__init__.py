"""Closed-form kernels of planar arms, generated for 1 to 6 joints (``n<N>.py``).

Generated at development time by ``python tools/generate_planar_closed.py`` (SymPy:
M(q) as the Hessian of the kinetic energy, C(q, qd) qd_r from its Christoffel
symbols, G(q) as the gradient of the potential, the regressor as their coefficients
in the standard parameters; common subexpressions shared). Each ``n<N>`` module has
the generic kernels' interface (:mod:`adaptarm.robots.planar`): ``mass_matrix_ws``,
``forward_dynamics_ws`` (straight-line scalar code: M in closed form, the bias torques
by Newton-Euler unrolled, which is cheaper than their closed form ``bias``, and the
solve by the adjugate up to 3 joints, LDL^T beyond), ``regressor_ws``;
``tests/test_planar_closed.py`` checks them against the generic kernels (1e-12
relative at random states) and that regenerating gives the committed files.

:func:`forward_dynamics_ws` (and its :func:`forward_dynamics_keep_ws`,
:func:`forward_dynamics_reuse_ws`), :func:`regressor_ws`, :func:`mass_matrix` pick the
closed form where :data:`FASTER` lists the joint count (the lengths a tuple: the joint
count is then part of the compiled type, so compiled code chooses when it is
compiled), the generic kernel otherwise.
"""

from __future__ import annotations

from numba import types
from numba.extending import overload

from adaptarm.jit import LINKED_ONLY
from adaptarm.robots import planar
from adaptarm.robots.planar_closed import n1, n2, n3, n4, n5, n6

#: Joint count -> its generated module.
MODULES = {1: n1, 2: n2, 3: n3, 4: n4, 5: n5, 6: n6}

#: Operation -> the joint counts whose closed form the planar family uses: those
#: measured faster than the generic kernel (``benchmarks/bench_kernels.py``, and the
#: loop itself for n = 3: docs/benchmarks.md).
FASTER = {"forward_dynamics": frozenset(MODULES), "mass_matrix": frozenset({3}),
          "regressor": frozenset()}


def closed_module(lengths, operation):
    """The generated module ``operation`` uses for these lengths, else None (generic)."""
    if isinstance(lengths, tuple) and len(lengths) in FASTER[operation]:
        return MODULES[len(lengths)]
    return None


def _mass_matrix_generic(lengths, pi, q, ws, out):
    planar.frames(lengths, q, ws)
    planar.first_moments(lengths, pi, ws)
    planar.mass_matrix_ws(lengths, pi, ws, out)


def _closed_mass_matrix(lengths, pi, q, ws, out):
    MODULES[len(lengths)].mass_matrix_ws(lengths, pi, q, ws, out)


def forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    """:func:`adaptarm.robots.planar.forward_dynamics_ws`, in closed form where generated."""
    module = closed_module(lengths, "forward_dynamics")
    fn = planar.forward_dynamics_ws if module is None else module.forward_dynamics_ws
    fn(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out)


def _keep_generic(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    keep[2, 0] = 0.0  # nothing kept: the generic kernel has no terms to keep
    planar.forward_dynamics_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out)


def _reuse_generic(lengths, q, qd, tau, out, keep):
    return False


def forward_dynamics_keep_ws(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    """:func:`forward_dynamics_ws`, keeping its terms in ``keep`` (rows of n).

    Rows 0-1 the state (q, qd), row 2 a flag (``keep[2, 0]`` 1.0: kept, else not), rows
    3 on M's upper triangle and the bias (the generated modules'
    ``forward_dynamics_keep_ws``); the generic kernel keeps nothing.
    """
    module = closed_module(lengths, "forward_dynamics")
    fn = _keep_generic if module is None else module.forward_dynamics_keep_ws
    fn(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep)


def forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep):
    """``out`` from the terms in ``keep`` where they are of (q, qd): True, else False.

    On False ``out`` is untouched and the caller computes it (:func:`forward_dynamics_ws`).
    The caller clears ``keep[2, 0]`` when the parameters change.
    """
    module = closed_module(lengths, "forward_dynamics")
    if module is None:
        return _reuse_generic(lengths, q, qd, tau, out, keep)
    return module.forward_dynamics_reuse_ws(lengths, q, qd, tau, out, keep)


def regressor_ws(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    """:func:`adaptarm.robots.planar.regressor_ws`, in closed form where generated."""
    module = closed_module(lengths, "regressor")
    fn = planar.regressor_ws if module is None else module.regressor_ws
    fn(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out)


def mass_matrix(lengths, pi, q, ws, out):
    """M(q) of ``pi`` into ``out`` (n, n); ``ws`` is scratch of ``planar.workspace``."""
    fn = _mass_matrix_generic if closed_module(lengths, "mass_matrix") is None else \
        _closed_mass_matrix
    fn(lengths, pi, q, ws, out)


def _count(lengths_type, operation):
    if isinstance(lengths_type, types.UniTuple) and lengths_type.count in FASTER[operation]:
        return lengths_type.count
    return None


def _py(fn):
    return getattr(fn, "py_func", fn)


#: Inlined into compiled callers, which alone run them (no Python wrapper, and so no
#: machine code of their own: :mod:`adaptarm.codegen`).
_OPTIONS = {"jit_options": {"error_model": "numpy", "forceinline": True, **LINKED_ONLY}}


@overload(forward_dynamics_ws, **_OPTIONS)
def _forward_dynamics_impl(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out):
    n = _count(lengths, "forward_dynamics")
    return _py(planar.forward_dynamics_ws if n is None else MODULES[n].forward_dynamics_ws)


@overload(forward_dynamics_keep_ws, **_OPTIONS)
def _keep_impl(lengths, gravity, mode, eps, pi, q, qd, tau, ws, out, keep):
    n = _count(lengths, "forward_dynamics")
    return _keep_generic if n is None else _py(MODULES[n].forward_dynamics_keep_ws)


@overload(forward_dynamics_reuse_ws, **_OPTIONS)
def _reuse_impl(lengths, q, qd, tau, out, keep):
    n = _count(lengths, "forward_dynamics")
    return _reuse_generic if n is None else _py(MODULES[n].forward_dynamics_reuse_ws)


@overload(regressor_ws, **_OPTIONS)
def _regressor_impl(lengths, gravity, mode, eps, q, qd, qd_r, qdd, ws, out):
    n = _count(lengths, "regressor")
    return _py(planar.regressor_ws if n is None else MODULES[n].regressor_ws)


@overload(mass_matrix, **_OPTIONS)
def _mass_matrix_impl(lengths, pi, q, ws, out):
    n = _count(lengths, "mass_matrix")
    return _mass_matrix_generic if n is None else _py(MODULES[n].mass_matrix_ws)
