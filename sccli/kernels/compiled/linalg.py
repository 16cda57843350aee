"""Gaussian elimination with partial pivoting (as LAPACK's ``getrf``), compiled: the solve of
the Newton correctors and the determinant of the platform measure share one elimination step."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def _eliminate(a, c):
    """Step ``c`` of the elimination on the rows of ``a (m, m + r)`` (the matrix and ``r``
    right sides after it), in place: the largest ``|a[i, c]|`` of rows ``i >= c`` is swapped
    to row ``c`` and the entries below it are eliminated. Returns ``-1.0`` after a swap,
    ``1.0`` without, ``0.0`` when the column has no pivot (the matrix is exactly singular).
    The right sides are columns of ``a``, not a separate array: a test per element for an
    absent one made the 2 x 2 determinant three times as slow."""
    m, width = a.shape
    p = c
    for r in range(c + 1, m):
        if abs(a[r, c]) > abs(a[p, c]):
            p = r
    if a[p, c] == 0.0:
        return 0.0
    sign = 1.0
    if p != c:
        for k in range(width):
            a[c, k], a[p, k] = a[p, k], a[c, k]
        sign = -1.0
    for r in range(c + 1, m):
        f = a[r, c] / a[c, c]
        for k in range(c, width):
            a[r, k] -= f * a[c, k]
    return sign


@njit(cache=True, error_model="numpy")
def solve(a, b):
    """``a^-1 b`` (as LAPACK ``gesv``); returns ``(x, ok)``, ``ok`` False for an exactly
    singular ``a``."""
    m = a.shape[0]
    aug = np.empty((m, m + 1))
    aug[:, :m] = a
    aug[:, m] = b
    for c in range(m):
        if _eliminate(aug, c) == 0.0:
            return aug[:, m].copy(), False
    x = aug[:, m].copy()
    for c in range(m - 1, -1, -1):
        acc = x[c]
        for k in range(c + 1, m):
            acc -= aug[c, k] * x[k]
        x[c] = acc / aug[c, c]
    return x, True


@njit(cache=True, error_model="numpy")
def determinant(a):
    """``det a``: the product of the pivots, its sign flipped by each row swap."""
    return determinant_in_place(a.copy())


@njit(cache=True, error_model="numpy", inline="always")
def determinant_in_place(a):
    """:func:`determinant` of ``a``, which it destroys (no copy: for a loop with scratch)."""
    det = 1.0
    for c in range(a.shape[0]):
        sign = _eliminate(a, c)
        if sign == 0.0:
            return 0.0
        det = det * sign * a[c, c]
    return det


@njit(cache=True, error_model="numpy", inline="always")
def determinant_2(a00, a01, a10, a11):
    """:func:`determinant_in_place` of ``[[a00, a01], [a10, a11]]`` written out, the same
    operations (the same bits: the pivots' product, its sign flipped by the row swap; the
    factors ``+-1.0`` of the loop are exact), without its loops (the five-bar's 2 x 2
    determinant: ~10x faster)."""
    sign = 1.0
    if abs(a10) > abs(a00):
        a00, a01, a10, a11 = a10, a11, a00, a01
        sign = -1.0
    if a00 == 0.0:
        return 0.0
    a11 -= a10 / a00 * a01
    if a11 == 0.0:
        return 0.0
    return sign * a00 * a11
