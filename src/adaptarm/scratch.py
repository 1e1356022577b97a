"""The buffers of one call of the loop or of one controller step (:class:`Scratch`).

Made by :func:`make_scratch` for a plant (its workspace, its integrator's stage rows),
zero-filled; the loop (:mod:`adaptarm.loop`), the step API (:mod:`adaptarm.controller`)
and the excitation design read and write them.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptarm.jit import inline_kernel
from adaptarm.plants import stage_rows, workspace

__all__ = ["Scratch", "make_scratch"]


class Scratch(NamedTuple):
    """Buffers of one call of the loop or of one controller step (zero-filled)."""

    ws: Any                 #: the plant's workspace
    q: np.ndarray           #: (n,) the reading of the angles
    qd: np.ndarray          #: (n,) and rates
    qdd: np.ndarray         #: (n,) the measured acceleration (source 'ideal')
    q_ref: np.ndarray       #: (n,) the reference at t_k
    qd_ref: np.ndarray
    qdd_ref: np.ndarray
    e: np.ndarray           #: (n,) q_ref - q
    ed: np.ndarray          #: (n,) qd_ref - qd
    y: np.ndarray           #: (n, s) a standard regressor
    w: np.ndarray           #: (n, r) W = Y A_U
    known: np.ndarray       #: (n,) Y pi_K
    e_tau: np.ndarray       #: (n,) the torque prediction error
    p_next: np.ndarray      #: (r,) P_{k+1}
    f_next: np.ndarray      #: (r, r) F_{k+1}
    fw: np.ndarray          #: (r, n) F W^T
    wfw: np.ndarray         #: (n, n) W F W^T (Jacobi's rotations, where they run, overwrite it)
    stages: np.ndarray      #: (stage_rows(n), n) RK4 stages, and the terms kept across
    loss: np.ndarray        #: (4, n) the loss's extrapolation points
    pi: np.ndarray          #: (s,) a standard vector (of an estimate)
    m: np.ndarray           #: (n, n) a mass matrix (its Cholesky factor)
    e1: np.ndarray          #: (n,) a right-hand side
    qd_r: np.ndarray        #: (n,) Slotine-Li's reference rate
    sl_s: np.ndarray        #: (n,) Slotine-Li's s
    a_cmd: np.ndarray       #: (n,) the commanded acceleration
    tau: np.ndarray         #: (n,) the torque of this sample
    pm: np.ndarray          #: (s,) the estimate's standard parameters that a torque uses


@inline_kernel
def make_scratch(plant, n, s, r):
    """Zero-filled :class:`Scratch` for an n-joint plant, s standard and r estimated parameters.

    Zero-filled: no sample may ever read uninitialized memory.
    """
    return Scratch(workspace(plant), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                   np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, s)),
                   np.zeros((n, r)), np.zeros(n), np.zeros(n), np.zeros(r), np.zeros((r, r)),
                   np.zeros((r, n)), np.zeros((n, n)), np.zeros((stage_rows(n), n)),
                   np.zeros((4, n)), np.zeros(s), np.zeros((n, n)), np.zeros(n), np.zeros(n),
                   np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(s))
