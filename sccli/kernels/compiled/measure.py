"""The scale-free measures of :func:`sccli.core.sc.measures` (platform measures included)
and the null space function, compiled, at one point or a batch."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sccli.kernels.compiled.jacobi import (
    NEVER,
    sigma_min,
    sigma_min_2,
    sigma_min_warm,
    warm_scratch,
)
from sccli.kernels.compiled.linalg import determinant_2, determinant_in_place


@njit(cache=True, error_model="numpy")
def measures_diagonal(d_pose, tangent, j_s, d_theta, w, scale, theta, s_chain, s, nu):
    """The scale-free measures of :func:`sccli.core.sc.measures` for diagonal ``J_theta`` at
    ``N`` points, into ``theta, s_chain (N, n)`` and ``s, nu (N,)``."""
    n = d_pose.shape[1]
    col_a, col_b, rows = np.empty(n), np.empty(n), np.empty(n)
    for k in range(d_pose.shape[0]):
        s[k], nu[k] = measures_at(
            d_pose[k], tangent[k], j_s[k], d_theta[k], w, scale, theta[k], s_chain[k], col_a,
            col_b, rows,
        )  # fmt: skip


@njit(cache=True, error_model="numpy")
def measures_at(d_pose, tangent, j_s, d_theta, w, scale, theta, s_chain, col_a, col_b, rows):
    """:func:`measures_diagonal` at one point: ``theta, s_chain (n,)`` in place, returns the
    ``s`` and ``nu`` measures (``col_a, col_b``: scratch, shape ``(n,)``; ``rows (n,)``
    receives the norms of the weighted rows of ``D_p phi``, which :func:`platform_rows`
    takes)."""
    n, dof = d_pose.shape
    speed = 0.0
    for j in range(dof):
        speed += (tangent[j] * w[j]) ** 2
    speed = max(math.sqrt(speed), 1e-300)
    top = 0.0
    for i in range(n):
        row = 0.0
        for j in range(dof):
            row += (d_pose[i, j] / w[j]) ** 2
        row = max(math.sqrt(row), 1e-300)
        rows[i] = row
        js_hat = j_s[i] / (row * speed)
        jt_hat = d_theta[i] / (row * scale[i])
        theta[i] = abs(jt_hat)
        s_chain[i] = abs(js_hat)
        # a NaN makes the maximum NaN, as numpy's (numba's max would skip it)
        top = np.nan if js_hat != js_hat or top != top else max(top, abs(js_hat))
        norm = math.sqrt(1.0 + jt_hat * jt_hat)
        col_b[i] = js_hat / norm
        col_a[i] = jt_hat / norm
    return top, sigma_min_diagonal(col_a, col_b)


@njit(cache=True, error_model="numpy")
def measures_one(d_pose, tangent, j_s, d_theta, w, scale, out):
    """Every measure of :func:`sccli.core.sc.measures` at one point (diagonal ``J_theta``),
    platform measures included, in one call: ``out (2n + 4,)`` = ``theta (n), s_chain (n),
    s, nu, p, p_det``."""
    n = d_pose.shape[0]
    out[2 * n], out[2 * n + 1] = measures_at(
        d_pose, tangent, j_s, d_theta, w, scale, out[:n], out[n : 2 * n], np.empty(n),
        np.empty(n), np.empty(n),
    )  # fmt: skip
    out[2 * n + 2], out[2 * n + 3] = platform_one(d_pose, w)


@njit(cache=True, error_model="numpy")
def null_space_one(j_s, d, out):
    """:func:`sccli.core.sc.null_space_diagonal` at one point into ``out (n + 1,)``:
    ``nu_0 = prod d_i``, ``nu_i = -j_s,i prod_{j != i} d_j`` (prefix and suffix products)."""
    null_space_into(j_s, d, np.empty(len(d)), out)


@njit(cache=True, error_model="numpy")
def null_space_into(j_s, d, before, out):
    """:func:`null_space_one` with the prefix products' scratch ``before (n,)``."""
    n = len(d)
    acc = 1.0
    for i in range(n):
        before[i] = acc
        acc *= d[i]
    after = 1.0
    for i in range(n - 1, -1, -1):
        others = before[i] * after
        out[i + 1] = -j_s[i] * others
        if i == 0:
            out[0] = others * d[0]  # in numpy's order: (prod_{j != 0} d_j) d_0
        after *= d[i]


@njit(cache=True, error_model="numpy")
def sigma_min_diagonal(a, b):
    """Smallest singular value of ``M = [b | diag(a)]`` (``n x (n+1)``): the square root of
    the smallest eigenvalue of ``M M^T = diag(a^2) + b b^T``.

    With ``d_j = a_j^2``, ``d_1`` the smallest, ``lambda = d_1 + mu`` and ``mu`` the root of
    ``F(mu) = mu (1 + psi(mu)) - b_1^2``, ``psi(mu) = sum_{j != 1} b_j^2 / (d_j - d_1 - mu)``
    in ``[0, delta)`` (``delta`` the next pole): ``F`` is increasing and convex there, so
    Newton from the right of the root (safeguarded by bisection) converges monotonically, and
    ``mu`` has high relative accuracy (no cancellation), like a bidiagonal SVD's.
    """
    n = len(a)
    for j in range(n):
        if not (math.isfinite(a[j]) and math.isfinite(b[j])):
            return np.nan  # as numpy's SVD of a matrix with a non-finite entry (sc._svd)
    if n == 2:
        return _sigma_min_2(a[0], a[1], b[0], b[1])
    low = 0
    for j in range(1, n):
        if a[j] * a[j] < a[low] * a[low]:
            low = j
    d1 = a[low] * a[low]
    z1 = b[low] * b[low]
    delta = np.inf  # the next pole: an index with b_j != 0 (others are eigenvalues d_j)
    cap = np.inf  # smallest eigenvalue offset from a deflated index (b_j = 0)
    for j in range(n):
        if j == low:
            continue
        dj = a[j] * a[j] - d1
        if b[j] == 0.0:
            cap = min(cap, dj)
        else:
            delta = min(delta, dj)
    if z1 == 0.0 or delta == 0.0 or cap == 0.0:
        return math.sqrt(d1)
    lo, hi = 0.0, min(delta, cap)

    def f_and_slope(mu):
        psi, slope = 0.0, 0.0
        for j in range(n):
            if j != low and b[j] != 0.0:
                gap = a[j] * a[j] - d1 - mu
                if gap <= 0.0:  # at or past the pole: right of the root
                    return np.inf, 1.0
                inv = 1.0 / gap  # one division, not two (hexa: 2.5 -> 2.1 ms a run)
                term = b[j] * b[j] * inv
                psi += term
                slope += term * inv
        return mu * (1.0 + psi) - z1, 1.0 + psi + mu * slope

    psi0 = f_and_slope(0.0)[1] - 1.0
    mu = z1 / (1.0 + psi0)  # F(mu) >= 0 here: right of the root, if below the pole
    if not mu < hi:
        mu = 0.5 * hi
    for _ in range(200):
        f, slope = f_and_slope(mu)
        if f == 0.0:
            break
        if f > 0.0:
            hi = mu
        else:
            lo = mu
        step = mu - f / slope
        if step == mu:  # a correction below half an ulp: converged (a bisection would
            break  # crawl back to mu, ~50 steps: 10.5 -> 7.0 iterations a hexa sample)
        nxt = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(nxt - mu) <= 1e-16 * mu or hi - lo <= 1e-16 * hi:
            mu = nxt
            break
        mu = nxt
    mu = min(mu, cap)
    return math.sqrt(d1 + mu)


@njit(cache=True, error_model="numpy", inline="always")
def _sigma_min_2(a1, a2, b1, b2):
    """:func:`sigma_min_diagonal` for ``n = 2`` in closed form, with high relative accuracy:
    ``lambda_min = det / lambda_max`` of ``M M^T``, where ``det`` is the sum of the squared
    2 x 2 minors of ``M`` (Cauchy-Binet: ``a1^2 b2^2 + a2^2 b1^2 + a1^2 a2^2``, no
    cancellation) and ``lambda_max = (tr + sqrt((m11 - m22)^2 + 4 m12^2)) / 2`` (none either).
    The entries are first scaled by a power of two (exact) so that the largest is in
    ``[0.5, 1)``: squares of tiny entries do not underflow (the measures' entries are at most 1,
    where the scale is 1 or 1/2 and changes no bit)."""
    big = max(abs(a1), abs(a2), abs(b1), abs(b2))
    if big == 0.0:
        return 0.0
    e = math.frexp(big)[1]
    a1, a2, b1, b2 = math.ldexp(a1, -e), math.ldexp(a2, -e), math.ldexp(b1, -e), math.ldexp(b2, -e)
    m11, m22, m12 = a1 * a1 + b1 * b1, a2 * a2 + b2 * b2, b1 * b2
    top = 0.5 * (m11 + m22 + math.sqrt((m11 - m22) ** 2 + 4.0 * m12 * m12))
    det = (a1 * b2) ** 2 + (a2 * b1) ** 2 + (a1 * a2) ** 2
    return math.ldexp(math.sqrt(det / top), e)


@njit(cache=True, error_model="numpy")
def platform(dp_hat, p, p_det):
    """The platform measures of :func:`sccli.core.platform.platform_measures` at ``N`` points from
    ``dp_hat (N, n, dof)``: ``p`` the smallest singular value, ``p_det`` the determinant when
    square; NaN where an entry is not finite (and ``p_det`` NaN unless ``n = dof``)."""
    n, dof = dp_hat.shape[1], dp_hat.shape[2]
    b, lu = platform_scratch(n, dof)
    basis, state = warm_scratch(n, n == dof)
    for k in range(dp_hat.shape[0]):
        p[k], p_det[k] = _platform_of(dp_hat[k], b, lu, basis, state)


@njit(cache=True, error_model="numpy")
def platform_one(d_pose, w):
    """``(p, p_det)`` of :func:`sccli.core.platform.platform_measures` at one point from the raw
    ``D_p phi (n, dof)`` and the twist weights (the row-normalised, weighted matrix of
    :func:`sccli.core.platform.platform_matrix` is formed here)."""
    n, dof = d_pose.shape
    b, lu = platform_scratch(n, dof)
    return platform_into(d_pose, w, np.empty((n, dof)), b, lu)  # cold: the one point alone


@njit(cache=True, error_model="numpy")
def platform_scratch(n, dof):
    """The scratch of :func:`platform_into` for ``D_p phi (n, dof)``: ``(max, min)`` for the
    SVD, ``(n, n)`` for the determinant (empty unless square)."""
    square = n if n == dof else 0
    return np.empty((max(n, dof), min(n, dof))), np.empty((square, square))


@njit(cache=True, error_model="numpy")
def platform_into(d_pose, w, dp_hat, b, lu):
    """:func:`platform_one` with scratch: ``dp_hat (n, dof)`` receives the row-normalised,
    weighted matrix (as :func:`sccli.core.platform.platform_matrix` forms it); ``b, lu``:
    :func:`platform_scratch`."""
    n, dof = d_pose.shape
    for i in range(n):
        row = 0.0
        for j in range(dof):
            dp_hat[i, j] = d_pose[i, j] / w[j]
            row += dp_hat[i, j] ** 2
        row = max(math.sqrt(row), 1e-300)
        for j in range(dof):
            dp_hat[i, j] /= row
    basis, state = warm_scratch(n, False)
    return _platform_of(dp_hat, b, lu, basis, state)


@njit(cache=True, error_model="numpy")
def platform_rows(d_pose, w, rows, dp_hat, b, lu, basis, state):
    """:func:`platform_into` with the weighted rows' norms ``rows (n,)`` known (from
    :func:`measures_at`, the same operations: the same bits), not computed again, and the
    SVD warm-started from the previous point's (``basis, state``:
    :func:`~sccli.kernels.compiled.jacobi.warm_scratch`), as :func:`platform`'s."""
    n, dof = d_pose.shape
    for i in range(n):
        for j in range(dof):
            dp_hat[i, j] = d_pose[i, j] / w[j] / rows[i]
    return _platform_of(dp_hat, b, lu, basis, state)


@njit(cache=True, error_model="numpy", inline="always")
def _platform_of(a, b, lu, basis, state):
    """``(p, p_det)`` of one row-normalised ``D_p phi`` ``a (n, dof)`` (see :func:`platform`);
    ``b, lu``: :func:`platform_scratch` (``a`` is copied into them); ``basis, state``: the
    warm start of a square ``a`` (:func:`~sccli.kernels.compiled.jacobi.sigma_min_warm`)."""
    n, dof = a.shape
    zero = 0.0
    for i in range(n):
        for j in range(dof):
            zero += 0.0 * a[i, j]  # NaN if any entry is not finite
    if zero != 0.0:
        return np.nan, np.nan
    if n == 2 and dof == 2:
        p = sigma_min_2(a[0, 0], a[1, 0], a[0, 1], a[1, 1])
        return p, determinant_2(a[0, 0], a[0, 1], a[1, 0], a[1, 1])
    if n != dof or state[0] == NEVER:
        for i in range(n):
            for j in range(dof):
                if n >= dof:
                    b[i, j] = a[i, j]
                else:
                    b[j, i] = a[i, j]
        p = sigma_min(b)
        if n != dof:
            return p, np.nan
    else:
        p = sigma_min_warm(a, basis, b, state)
    for i in range(n):
        for j in range(n):
            lu[i, j] = a[i, j]
    return p, determinant_in_place(lu)
