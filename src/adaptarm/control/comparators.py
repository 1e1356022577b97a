"""Classic adaptive controllers to compare against (spec section 10), as pure functions.

- ``computed-torque``: the law (2)-(3) with fixed parameters (true or initial).
- ``craig``: Craig, Hsu & Sastry's adaptive computed torque: the same law, and
  ``dP/dt = Gamma W^T M_hat^-1 E1``, ``E1 = de + Psi e`` (0 < psi_i < kv_i), with the
  measured acceleration in W; an update that would make M_hat(q_k) indefinite is not
  taken. Discretized at the sampling instants: ``P_{k+1} = P_k + T_k dP/dt``.
- ``slotine-li``: ``s = de + Lambda e``, ``qd_r = qd_d + Lambda e``,
  ``tau = Y(q, qd, qd_r, qdd_r) P + K_D s``, ``dP/dt = Gamma Y^T s``; no acceleration.
"""

from __future__ import annotations

from adaptarm._jit import inline_kernel

#: Controller kinds (config ``controller.kind``).
KINDS = {"adaptive-ct": 0, "computed-torque": 1, "craig": 2, "slotine-li": 3}


@inline_kernel
def standard_estimate(a_unknown, pi_known, p_hat, out):
    """``A_U P_hat + pi_K`` into ``out`` (s,): the standard vector the controller believes."""
    for m in range(out.shape[0]):
        v = pi_known[m]
        for j in range(p_hat.shape[0]):
            v += a_unknown[m, j] * p_hat[j]
        out[m] = v


@inline_kernel
def gradient_step(p_hat, w, v, gamma, period, out):
    """``out = P + T Gamma W^T v`` for W (n, r), v (n,), Gamma diagonal (r,)."""
    for j in range(p_hat.shape[0]):
        acc = 0.0
        for i in range(v.shape[0]):
            acc += w[i, j] * v[i]
        out[j] = p_hat[j] + period * gamma[j] * acc
