"""The singularity-consistent closed-loop controller (paper eq. 19).

``qdot = -J^+ Lambda eta + b(t) nu(q)``, with ``J = D_q eta`` the ``n x (n+1)``
augmented Jacobian, ``nu`` its null space function (eq. 8-9) and ``Lambda`` positive
definite (here diagonal: a gain per chain). ``J^+ v`` is the minimum-norm solution
``x`` of ``J x = v``; as ``nu`` spans the null space of ``J`` (where ``nu != 0``: regular
points and S1), ``x`` is the unique solution of the square system

    [J; nu^T] x = [v; 0],      det [J; nu^T] = (-1)^n |nu|^2,

so no SVD is needed. For diagonal ``J_theta = diag(d)`` the solution has a closed form
without division by any ``d_i`` (derived from ``J^T adj(J J^T) v / |nu|^2`` with
``J J^T = diag(d)^2 + j_s j_s^T``): with ``P_i = prod_{j != i} d_j`` and
``Q_il = prod_{j != i, l} d_j``,

    x_0 = sum_i j_i P_i^2 v_i / |nu|^2,
    x_i = d_i [P_i^2 v_i + sum_{l != i} Q_il^2 j_l (j_l v_i - j_i v_l)] / |nu|^2.

It is exact at S1 (``d_k = 0``, ``nu != 0``). Two implementations of the same formulas:
numpy, batched and general (:func:`min_norm`, :func:`sc_rate`) for recording and for
full ``J_theta``; plain floats (:func:`min_norm_diagonal`, :func:`sc_rate_diagonal`) for
the integrators' inner loop (:mod:`sccli.motion.fused` has the same arithmetic written out
for small ``n``). Tests hold them to :func:`numpy.linalg.pinv` and to each other.
"""

from __future__ import annotations

import math

import numpy as np

from sccli.core import sc


def min_norm(J: np.ndarray, nu: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``J^+ v`` by solving ``[J; nu^T] x = [v; 0]``.

    Parameters
    ----------
    J : ndarray, shape (..., n, n+1)
    nu : ndarray, shape (..., n+1)
        Null space function of ``J`` (must be nonzero).
    v : ndarray, shape (..., n)

    Returns
    -------
    x : ndarray, shape (..., n+1)
    """
    A = np.concatenate([J, nu[..., None, :]], axis=-2)
    rhs = np.concatenate([v, np.zeros_like(v[..., :1])], axis=-1)
    return np.linalg.solve(A, rhs[..., None])[..., 0]


def sc_rate(lin: sc.Linearization, b, gain, normalize: bool = False) -> np.ndarray:
    """Eq. 19 at points ``lin.q``: ``qdot``, shape ``(..., n+1)``; ``b`` shape ``(...)``.

    A large diagonal batch goes to the compiled kernel when numba is already loaded
    (:func:`sccli.kernels.batched.rates`; NaN where ``nu = 0`` exactly)."""
    from sccli.kernels.batched import rates

    fast = rates(lin, b, gain, normalize)
    if fast is not None:
        return fast
    nu = lin.nu()
    x = min_norm(lin.jacobian(), nu, np.asarray(gain) * lin.eta)
    scale = np.asarray(b, dtype=float)
    if normalize:
        scale = scale / np.linalg.norm(nu, axis=-1)
    return -x + scale[..., None] * nu


def min_norm_diagonal(js: list[float], d: list[float], v: list[float]):
    """``(J^+ v, nu)`` for ``J = [j_s | diag(d)]`` in closed form, plain floats (module doc).

    Returns two lists of ``n + 1`` floats; raises ZeroDivisionError where ``nu = 0``.
    """
    n = len(d)
    pre, suf = [1.0] * (n + 1), [1.0] * (n + 1)
    for i in range(n):  # prefix and suffix products of d
        pre[i + 1] = pre[i] * d[i]
        suf[n - 1 - i] = suf[n - i] * d[n - 1 - i]
    nu0 = pre[n]
    nu, acc = [nu0], []
    nn, x0 = nu0 * nu0, 0.0
    for i in range(n):
        p = pre[i] * suf[i + 1]  # P_i = prod_{j != i} d_j
        nu_i = -js[i] * p
        nu.append(nu_i)
        nn += nu_i * nu_i
        a = p * p * v[i]
        acc.append(a)
        x0 += js[i] * a
    for i in range(n - 1):
        mid = 1.0
        for k in range(i + 1, n):
            q = pre[i] * mid * suf[k + 1]  # Q_ik = prod_{j != i, k} d_j
            cross = q * q * (js[k] * v[i] - js[i] * v[k])
            acc[i] += js[k] * cross
            acc[k] -= js[i] * cross
            mid *= d[k]
    inv = 1.0 / nn
    return [x0 * inv] + [di * a * inv for di, a in zip(d, acc, strict=True)], nu


def sc_rate_diagonal(eta, js, d, b: float, gain, normalize: bool = False) -> list[float]:
    """Eq. 19 for diagonal ``J_theta`` on plain floats: ``qdot`` as a list of ``n + 1``."""
    x, nu = min_norm_diagonal(js, d, [g * e for g, e in zip(gain, eta, strict=True)])
    if normalize:
        b = b / math.sqrt(sum(y * y for y in nu))
    return [b * y - xi for xi, y in zip(x, nu, strict=True)]


def sc_rate_full(eta, js, d_theta, b: float, gain, normalize: bool = False) -> list[float]:
    """Eq. 19 for a full ``J_theta`` (any ``n``) at one point, through :func:`min_norm`."""
    J = np.column_stack([js, d_theta])
    nu = sc.null_space(J)
    x = min_norm(J, nu, np.asarray(gain) * np.asarray(eta))
    if normalize:
        b = b / float(np.linalg.norm(nu))
    return (b * nu - x).tolist()


def sc_field(kernel, profile, gain, normalize: bool, diagonal: bool):
    """The vector field ``f(t, q) -> qdot`` (lists of floats) of eq. 19 for an integrator."""
    rate = sc_rate_diagonal if diagonal else sc_rate_full
    gain = [float(g) for g in gain]

    def field(t, q):
        eta, js, d = kernel(q[0], q[1:])
        return rate(eta, js, d, profile(t), gain, normalize)

    return field
