"""Gaussian elimination with partial pivoting (as LAPACK's ``getrf``), compiled: the solve of
the Newton correctors and the determinant of the platform measure share one elimination step."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _eliminate(a, x, c):
    """Step ``c`` of the elimination on ``a`` (and the right side ``x`` when it is not empty),
    in place: the largest ``|a[r, c]|`` of rows ``r >= c`` is swapped to row ``c`` and the
    entries below it are eliminated. Returns ``-1.0`` after a swap, ``1.0`` without, ``0.0``
    when the column has no pivot (``a`` is exactly singular)."""
    m = a.shape[0]
    p = c
    for r in range(c + 1, m):
        if abs(a[r, c]) > abs(a[p, c]):
            p = r
    if a[p, c] == 0.0:
        return 0.0
    sign = 1.0
    if p != c:
        for k in range(m):
            a[c, k], a[p, k] = a[p, k], a[c, k]
        if len(x):
            x[c], x[p] = x[p], x[c]
        sign = -1.0
    for r in range(c + 1, m):
        f = a[r, c] / a[c, c]
        for k in range(c, m):
            a[r, k] -= f * a[c, k]
        if len(x):
            x[r] -= f * x[c]
    return sign


@njit(cache=True)
def solve(a, b):
    """``a^-1 b`` (as LAPACK ``gesv``); returns ``(x, ok)``, ``ok`` False for an exactly
    singular ``a``."""
    m = a.shape[0]
    a = a.copy()
    x = b.copy()
    for c in range(m):
        if _eliminate(a, x, c) == 0.0:
            return x, False
    for c in range(m - 1, -1, -1):
        acc = x[c]
        for k in range(c + 1, m):
            acc -= a[c, k] * x[k]
        x[c] = acc / a[c, c]
    return x, True


@njit(cache=True)
def determinant(a):
    """``det a``: the product of the pivots, its sign flipped by each row swap."""
    return determinant_in_place(a.copy(), np.empty(0))


@njit(cache=True)
def determinant_in_place(a, none):
    """:func:`determinant` of ``a``, which it destroys; ``none``: an empty array (the absent
    right side). No allocation: for a loop with scratch."""
    det = 1.0
    for c in range(a.shape[0]):
        sign = _eliminate(a, none, c)
        if sign == 0.0:
            return 0.0
        det = det * sign * a[c, c]
    return det
