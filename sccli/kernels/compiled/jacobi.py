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
    one-sided Jacobi: columns are rotated until orthogonal, their norms are then the singular
    values (accurate to about ``eps`` times the largest, as LAPACK's).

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
            break
    low = np.inf
    for p in range(k):
        total = 0.0
        for i in range(m):
            total += b[i, p] * b[i, p]
        low = min(low, math.sqrt(total))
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
