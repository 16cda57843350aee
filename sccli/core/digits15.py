"""The arithmetic of ``%.15g`` text, shared by the two writers of ``trajectory.csv``: numpy's
(:mod:`sccli.report.fifteen`) and the compiled one (:mod:`sccli.kernels.compiled.text`).

A value ``|x|`` is rounded to 15 significant digits from ``|x| * 10**k`` (``k = 14 - X``,
``X`` its decimal exponent) computed as an unevaluated double-double sum ``hi + lo``: Dekker's
exact product of ``|x|`` and ``10**k``'s nearest double, plus ``|x|`` times the rest
(:func:`scaled_by`, on the tables :data:`POW_HI`, :data:`POW_LO`). Its error is below
``1e-15`` of the last digit; a value within :data:`TIE` of a tie, or outside ``[FAST_MIN,
FAST_MAX)``, is left to Python's own ``%`` by both writers.
"""

from __future__ import annotations

import numpy as np

#: Significant digits (``%.15g``).
DIGITS = 15
#: The fast path's range of ``|x|``; values outside go to Python's ``%``.
FAST_MIN, FAST_MAX = 1e-280, 1e280
#: Half-integers closer than this to the scaled value (in units of the last digit) go to
#: Python's ``%``; the double-double error is below ``1e-15`` of a unit.
TIE = 1e-9
#: Dekker's splitting constant ``2**27 + 1``.
SPLIT = 134217729.0
#: The range of the 15-digit integer ``n``: ``LOW <= n < HIGH``.
LOW, HIGH = 10 ** (DIGITS - 1), 10**DIGITS
#: The exponents ``k`` of the tables: every scale a fast-path value needs (``|X| <= 284``)
#: with room to spare; ``SPLIT * 10**POW_MAX`` is finite.
POW_MIN, POW_MAX = -300, 300


def _powers(first: int, last: int) -> tuple[np.ndarray, np.ndarray]:
    """``10**k`` for ``k = first..last`` as ``hi + lo``: ``hi`` the nearest double, ``lo``
    the nearest double to the rest (exact integers, correctly rounded divisions)."""
    hi, lo = [], []
    for k in range(first, last + 1):
        num, den = (10**k, 1) if k >= 0 else (1, 10**-k)
        h = num / den
        p, q = h.as_integer_ratio()
        hi.append(h)
        lo.append((num * q - p * den) / (den * q))  # (num / den - p / q), rounded once
    return np.array(hi), np.array(lo)


#: ``10**k = POW_HI[k - POW_MIN] + POW_LO[k - POW_MIN]`` (double-doubles).
POW_HI, POW_LO = _powers(POW_MIN, POW_MAX)


def scaled_by(a, b, b_lo):
    """``a * (b + b_lo)`` as ``(h, l)``, ``h + l`` within ``4 * 2**-106`` of it: Dekker's exact
    product of ``a`` and ``b`` plus ``a * b_lo``. Plain arithmetic: floats or arrays (numpy's
    writer), and compiled as it is by numba (the compiled writer), the same operations in the
    same order, so both give the same bits."""
    p = a * b
    t = SPLIT * a
    ah = t - (t - a)
    al = a - ah
    t = SPLIT * b
    bh = t - (t - b)
    bl = b - bh
    e = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    s = e + a * b_lo
    h = p + s
    return h, s - (h - p)
