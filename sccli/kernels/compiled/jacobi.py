"""The smallest singular value of a small matrix by one-sided Jacobi, compiled: the platform
measure ``p`` of :mod:`sccli.kernels.compiled.measure`.

A sweep's cost is mostly its square roots and divisions (the processor starts one every few
cycles, and a 6 x 6 matrix takes ~60 rotations in ~5.6 sweeps): the rotation is formed with
two square roots and one division (:func:`rotation`), one division and no square root for an
angle below ~1e-8, and the convergence test of a pair compares squares (:func:`orthogonal`).
Together 1.53 -> 1.28 us a hexa sample (its 10,001 samples in one process), the same
accuracy (the tests against LAPACK and 50-digit arithmetic).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: A pair of columns counts as orthogonal when ``|gamma| <= ORTHOGONAL sqrt(alpha beta)``.
ORTHOGONAL = 1e-15
#: Magnitudes between which a square neither overflows nor loses precision to underflow.
LOW_SQUARE, HIGH_SQUARE = 1e-150, 1e150
#: Products ``alpha beta`` for which the convergence test compares squares (no square root):
#: ``gamma^2`` may underflow only where ``|gamma|`` is far below the test's threshold.
LOW_PRODUCT, HIGH_PRODUCT = 1e-200, 1e200


@njit(cache=True, error_model="numpy")
def sigma_min(b):
    """Smallest singular value of the ``(m, k)`` matrix ``b`` (``m >= k``; destroyed), by
    one-sided Jacobi (:func:`sweeps`): the smallest norm of the orthogonalised columns."""
    sweeps(b)
    return smallest_norm(b)


@njit(cache=True, error_model="numpy")
def sweeps(b) -> bool:
    """One-sided Jacobi on the ``(m, k)`` matrix ``b`` in place: columns are rotated until
    orthogonal, their norms are then the singular values (accurate to about ``eps`` times
    the largest, as LAPACK's). Returns whether every pair passed :func:`orthogonal` in the
    last sweep (False after 60 sweeps without).

    A sweep takes the pairs of columns in a round-robin order (:func:`round_robin`: rounds of
    disjoint pairs), not row by row: the rotations of one round do not depend on each other,
    so the processor overlaps their chains of divisions and square roots (6 x 6: 30% faster,
    as many sweeps, the same accuracy; a parallel ordering converges as the cyclic one)."""
    m, k = b.shape
    even = k + k % 2  # an odd k plays against an absent column once a round
    for _ in range(60):
        rotated = False
        for rnd in range(even - 1):
            for j in range(even // 2):
                p, r = round_robin(rnd, j, even)
                if r >= k:
                    continue
                alpha, beta, gamma = 0.0, 0.0, 0.0
                for i in range(m):
                    alpha += b[i, p] * b[i, p]
                    beta += b[i, r] * b[i, r]
                    gamma += b[i, p] * b[i, r]
                if orthogonal(alpha, beta, gamma):
                    continue
                rotated = True
                c, s = rotation(beta - alpha, 2.0 * gamma)
                for i in range(m):
                    x, y = b[i, p], b[i, r]
                    b[i, p] = c * x - s * y
                    b[i, r] = s * x + c * y
        if not rotated:
            return True
    return False


@njit(cache=True, error_model="numpy", inline="always")
def sigma_min_2(x0, x1, y0, y1):
    """:func:`sigma_min` of the 2 x 2 matrix of columns ``x, y`` written on scalars: the
    operations of :func:`sweeps` (one pair, ``0.0 +`` included) and :func:`smallest_norm`,
    so the same bits, without arrays or calls (the five-bar's platform measure)."""
    for _ in range(60):
        alpha = (0.0 + x0 * x0) + x1 * x1
        beta = (0.0 + y0 * y0) + y1 * y1
        gamma = (0.0 + x0 * y0) + x1 * y1
        if orthogonal(alpha, beta, gamma):
            break
        c, s = rotation(beta - alpha, 2.0 * gamma)
        x0, y0 = c * x0 - s * y0, s * x0 + c * y0
        x1, y1 = c * x1 - s * y1, s * x1 + c * y1
    low = min(np.inf, math.sqrt((0.0 + x0 * x0) + x1 * x1))
    return min(low, math.sqrt((0.0 + y0 * y0) + y1 * y1))


@njit(cache=True, error_model="numpy", inline="always")
def smallest_norm(b):
    """The smallest norm of the columns of ``b``."""
    m, k = b.shape
    low = np.inf
    for p in range(k):
        total = 0.0
        for i in range(m):
            total += b[i, p] * b[i, p]
        low = min(low, math.sqrt(total))
    return low


#: States of a warm start (:func:`sigma_min_warm`): none yet (the next matrix starts cold),
#: the basis holds the previous matrix's right singular vectors ``V``, or its left ones ``U``;
#: ``NEVER``: every matrix starts cold (one-point calls).
COLD, RIGHT, LEFT, NEVER = 0, 1, 2, -1


#: Fewest columns for which a warm start pays (smooth runs of 10,000 matrices: 2 x 2 cold
#: 0.47 ms, warm 0.90 ms, its one rotation cheaper than the product; 3 x 3 2.7 / 2.4 ms;
#: 4 x 4 4.3 / 3.4 ms; the hexa's 6 x 6 ~12.5 / 9.4 ms).
WARM_MIN = 3


@njit(cache=True, error_model="numpy")
def warm_scratch(k, warm):
    """``(basis (k, k), state (1,))`` for :func:`sigma_min_warm` (``warm`` False or fewer
    than :data:`WARM_MIN` columns: NEVER, every matrix cold)."""
    warm = warm and k >= WARM_MIN
    state = np.full(1, COLD if warm else NEVER, dtype=np.int64)
    return np.empty((k, k) if warm else (0, 0)), state


@njit(cache=True, error_model="numpy")
def sigma_min_warm(a, basis, b, state):
    """:func:`sigma_min` of the square ``a (k, k)`` (kept) in a run of nearby matrices, started
    from the previous one's singular vectors; ``b (k, k)``: scratch; ``basis, state``:
    :func:`warm_scratch`, carried from one matrix to the next.

    Jacobi's converged columns are ``U Sigma`` (of ``a W``) or ``V Sigma`` (of ``a^T W``):
    normalised, they are the next matrix's start for free, orthonormal to the convergence
    test (pairs at most ``ORTHOGONAL`` apart: no rotations accumulated, no drift). So the
    matrices alternate: ``a V_prev`` (its columns give ``U``), then ``a^T U_prev`` (giving
    ``V``), each nearly orthogonal already, as ``a`` moves little between samples (hexa:
    3.8 sweeps and 30 rotations instead of 5.6 and 61). ``a Q`` with ``Q`` orthonormal to
    ``delta`` has the singular values of ``a`` to a relative ``delta`` (the class of the
    convergence test itself). The next matrix starts cold after 60 sweeps without
    convergence, or where a column's squared norm is below :data:`LOW_PRODUCT` (its
    direction is noise: a squared norm near underflow passes the test spuriously)."""
    k = a.shape[0]
    mode = state[0]
    if mode == RIGHT:
        for i in range(k):
            for j in range(k):
                acc = 0.0
                for m in range(k):
                    acc += a[i, m] * basis[m, j]
                b[i, j] = acc
    elif mode == LEFT:
        for i in range(k):
            for j in range(k):
                acc = 0.0
                for m in range(k):
                    acc += a[m, i] * basis[m, j]
                b[i, j] = acc
    else:
        for i in range(k):
            for j in range(k):
                b[i, j] = a[i, j]
    converged = sweeps(b)
    low = smallest_norm(b)
    if mode == NEVER:
        return low
    nxt = (LEFT if mode != LEFT else RIGHT) if converged else COLD
    for j in range(k):
        total = 0.0
        for i in range(k):
            total += b[i, j] * b[i, j]
        if not total >= LOW_PRODUCT:  # no reliable direction (its square underflowing)
            nxt = COLD
        inv = 1.0 / math.sqrt(total)  # a multiplication per entry: a start needs no more
        for i in range(k):
            basis[i, j] = b[i, j] * inv
    state[0] = nxt
    return low


@njit(cache=True, error_model="numpy", inline="always")
def orthogonal(alpha, beta, gamma) -> bool:
    """``|gamma| <= ORTHOGONAL sqrt(alpha beta)`` (or ``gamma = 0``) for two columns of
    squared norms ``alpha, beta`` and dot product ``gamma``: compared as squares where no
    square under- or overflows (:data:`LOW_PRODUCT`), else through the square roots."""
    ab = alpha * beta
    if LOW_PRODUCT <= ab <= HIGH_PRODUCT:
        return gamma * gamma <= ORTHOGONAL * ORTHOGONAL * ab
    # the roots apart: alpha beta itself may under- or overflow
    return gamma == 0.0 or abs(gamma) <= ORTHOGONAL * (math.sqrt(alpha) * math.sqrt(beta))


@njit(cache=True, error_model="numpy", inline="always")
def rotation(d, g):
    """``(c, s)`` of the Jacobi rotation that makes two columns orthogonal, from the
    difference of their squared norms ``d = beta - alpha`` and twice their dot product
    ``g = 2 gamma != 0`` (the smaller angle: ``t = s / c`` the smaller root of
    ``t^2 + 2 zeta t - 1 = 0``, ``zeta = d / g``).

    With ``r = sqrt(d^2 + g^2)`` and ``w = |d| + r``: ``1 + t^2 = 2 r / w``, so
    ``c = w / q`` and ``s = sign(d) g / q`` with ``q = sqrt(2 r w)`` (two square roots, one
    division; through ``zeta`` it takes three divisions). Where ``g^2`` is below half an ulp
    of ``d^2`` (an angle below ~1e-8) ``c`` is 1 to rounding and ``s = g / (2 d)``.
    Squares that could overflow or underflow take the scale-free form through ``zeta``.
    Each form is orthogonal to rounding (``c^2 + s^2 = 1``); they differ in the rounding of
    the angle only."""
    if LOW_SQUARE < abs(g) < HIGH_SQUARE and abs(d) < HIGH_SQUARE:
        dd = d * d
        total = dd + g * g
        if total == dd:
            return 1.0, g / (2.0 * d)
        r = math.sqrt(total)
        w = abs(d) + r
        inv = 1.0 / math.sqrt(2.0 * r * w)
        return w * inv, (g if d >= 0 else -g) * inv
    zeta = d / g
    t = (1.0 if zeta >= 0 else -1.0) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
    c = 1.0 / math.sqrt(1.0 + t * t)
    return c, c * t


@njit(cache=True, error_model="numpy", inline="always")
def round_robin(rnd, j, even):
    """Pair ``j`` (``0 <= j < even / 2``) of round ``rnd`` (``0 <= rnd < even - 1``) of a
    round-robin tournament of ``even`` columns (the polygon method): ``(rnd, even - 1)`` and
    ``rnd +- j`` modulo ``even - 1``; the pairs of a round are disjoint, and every pair of
    columns meets once in the ``even - 1`` rounds. Returns ``(p, r)``, ``p < r``."""
    if j == 0:
        return rnd, even - 1
    a, c = rnd + j, rnd - j  # modulo even - 1 by one test each (a division costs more)
    if a >= even - 1:
        a -= even - 1
    if c < 0:
        c += even - 1
    return min(a, c), max(a, c)
