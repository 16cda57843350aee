"""A run's samples evaluated in one compiled pass: the linearization, ``nu`` and every measure
at each sample (what ``track`` records and its passage tests read), without the numpy batch
calls, temporaries and allocations of one :func:`~sccli.kernels.compiled.linear.linearize`,
:func:`~sccli.kernels.compiled.measure.measures_diagonal` and
:func:`~sccli.kernels.compiled.measure.platform` call after the other (the same functions
per point, so the same bits)."""

from __future__ import annotations

import numpy as np
from numba import njit

from sccli.kernels.compiled.jacobi import warm_scratch
from sccli.kernels.compiled.linear import linearize_one
from sccli.kernels.compiled.measure import (
    measures_at,
    null_space_into,
    platform_rows,
    platform_scratch,
)


@njit(cache=True, error_model="numpy")
def evaluate(chains, u, q, tangent, w, scale, eta, js, d, d_pose, nu, theta, s_chain, scalars):
    """Everything of :func:`~sccli.kernels.compiled.linear.evaluate_one` at ``N`` samples.

    Parameters
    ----------
    chains, u, tangent, w, scale : ndarray
        The model's arrays (:class:`sccli.kernels.model.Model`).
    q : ndarray, shape (N, n+1)
    eta, js, d : ndarray, shape (N, n)
        Out: ``eta``, ``j_s`` and the diagonal of ``D_theta phi``.
    d_pose : ndarray, shape (N, n, dof)
        Out: ``D_p phi`` on the twist.
    nu : ndarray, shape (N, n+1)
        Out: the null space function.
    theta, s_chain : ndarray, shape (N, n)
        Out: the per-chain measures.
    scalars : ndarray, shape (4, N)
        Out: the measures ``s``, ``nu``, ``p``, ``p_det``.
    """
    n, dof = chains.shape[0], len(tangent)
    # one point's arrays as scratch, copied out: a view per sample (q[k], eta[k], ...) would
    # cost more than the arithmetic
    x, nu_k, d_pose_k = np.empty(n + 1), np.empty(n + 1), np.empty((n, dof))
    eta_k, js_k, d_k = np.empty(n), np.empty(n), np.empty(n)
    theta_k, s_chain_k = np.empty(n), np.empty(n)
    col_a, col_b, before, rows = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    dp_hat = np.empty((n, dof))
    b, lu = platform_scratch(n, dof)
    basis, state = warm_scratch(n, n == dof)  # the SVD started from the previous sample's
    for k in range(q.shape[0]):
        for i in range(n + 1):
            x[i] = q[k, i]
        linearize_one(chains, u, x, eta_k, js_k, d_k, d_pose_k)
        null_space_into(js_k, d_k, before, nu_k)
        scalars[0, k], scalars[1, k] = measures_at(
            d_pose_k, tangent, js_k, d_k, w, scale, theta_k, s_chain_k, col_a, col_b, rows
        )
        scalars[2, k], scalars[3, k] = platform_rows(d_pose_k, w, rows, dp_hat, b, lu, basis, state)
        for i in range(n):
            eta[k, i], js[k, i], d[k, i] = eta_k[i], js_k[i], d_k[i]
            theta[k, i], s_chain[k, i] = theta_k[i], s_chain_k[i]
            for c in range(dof):
                d_pose[k, i, c] = d_pose_k[i, c]
        for i in range(n + 1):
            nu[k, i] = nu_k[i]
