"""Rows of ``%.15g`` text (``trajectory.csv``), compiled: the bytes Python's ``"%.15g" % x``
gives for every value of a float64 block, comma-separated, each row ending in ``"\\n"``.

The fast path rounds ``|x|`` to 15 significant digits through double-double arithmetic:
``|x| * 10**k`` (``k = 14 - X``, ``X`` the decimal exponent) as an unevaluated sum
``hi + lo`` from Dekker's exact product of ``|x|`` and the double-double ``10**k`` of
:data:`POW_HI`, :data:`POW_LO` (built exactly from Python integers at import). Its error is
below ``1e-15`` of the last digit; a value whose rounding is within :data:`TIE` of a tie
(exact ties such as ``1234567890123455.0`` among them), or outside
``[FAST_MIN, FAST_MAX)`` (subnormals, huge exponents), is left to Python's own ``%``
(:func:`csv_pieces`), so the result never depends on the fast path in a hard case.

Then ``%g``'s rules: fixed notation when ``-4 <= X < 15``, else ``d.ddde+XX`` (at least two
exponent digits), trailing zeros and a trailing point removed; ``nan``, ``inf``, ``-inf``,
``0``, ``-0``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, uint8, uint64

from sccli.core.digits15 import (
    DIGITS,
    FAST_MAX,
    FAST_MIN,
    HIGH,
    LOW,
    POW_HI,
    POW_LO,
    POW_MIN,
    TIE,
    scaled_by,
)

#: Most bytes one value and its separator take (``-1.23456789012345e-300,``).
WIDTH = 23
COMMA, NEWLINE, ZERO, POINT, MINUS, PLUS, E = (ord(c) for c in ",\n0.-+e")
LETTER_N, LETTER_A, LETTER_I, LETTER_F = (ord(c) for c in "naif")
#: Unsigned powers of ten for the digit split (unsigned division by a constant is a
#: multiplication; signed floor division needs sign fix-ups, twice the time).
U2, U4, U8 = (np.uint64(10**k) for k in (2, 4, 8))
#: ``"00" .. "99"``: two digits at a time.
PAIRS = np.frombuffer("".join(f"{i:02d}" for i in range(100)).encode(), dtype=np.uint8)
#: Trailing zeros of each pair ``"00" .. "99"`` (2 for ``"00"``).
PAIR_ZEROS = np.array([len(f"{i:02d}") - len(f"{i:02d}".rstrip("0")) for i in range(100)])


_scaled_by = njit(cache=True, inline="always")(scaled_by)


@njit(cache=True, inline="always")
def _scaled(a, k):
    """``a * 10**k`` as ``(h, l)`` (:func:`sccli.core.digits15.scaled_by`)."""
    return _scaled_by(a, POW_HI[k - POW_MIN], POW_LO[k - POW_MIN])


@njit(cache=True, inline="always")
def digits(a, x):
    """``(n, x, ok)``: ``a > 0`` rounded to 15 significant digits is ``n * 10**(x - 14)``,
    ``10**14 <= n < 10**15``, from the guess ``x`` (then ``log10``, then steps of one);
    ``ok`` False where Python must decide (within :data:`TIE` of a tie, outside
    ``[FAST_MIN, FAST_MAX)``, or no exponent settles in four tries)."""
    if not (FAST_MIN <= a < FAST_MAX):
        return 0, x, False
    for attempt in range(4):
        hi, lo = _scaled(a, DIGITS - 1 - x)
        if LOW <= hi < HIGH:
            f = math.floor(hi)
            r = (hi - f) + lo  # the part below the last digit, in [-1/16, 17/16)
            if abs(r - 0.5) < TIE:
                return 0, x, False
            n = np.int64(f) + (1 if r > 0.5 else 0)
            if n == HIGH:
                return LOW, x + 1, True
            return n, x, True
        if attempt == 0:
            x = int(math.floor(math.log10(a)))  # may be one off near a power of ten
        elif hi >= HIGH:
            x += 1
        else:
            x -= 1
    return 0, x, False


@njit(cache=True, inline="always")
def _pair(buf, at, v):
    buf[at] = PAIRS[2 * v]
    buf[at + 1] = PAIRS[2 * v + 1]


@njit(cache=True, inline="always")
def _fifteen(buf, at, n0):
    """The 15 digits of ``0 <= n0 < 10**15`` into ``buf[at:at + 15]``, two at a time
    (``ddd dd dd dd dd dd dd``); returns how many of them are trailing zeros."""
    n = uint64(n0)
    a = n // U8
    b = n - U8 * a
    a1 = a // U4
    a2 = a - U4 * a1
    b1 = b // U4
    b2 = b - U4 * b1
    h1, h2, h3, h4 = a1 // U2, a2 // U2, b1 // U2, b2 // U2
    l1, l2, l3, l4 = a1 - U2 * h1, a2 - U2 * h2, b1 - U2 * h3, b2 - U2 * h4
    buf[at] = uint8(ZERO + h1)
    _pair(buf, at + 1, l1)
    _pair(buf, at + 3, h2)
    _pair(buf, at + 5, l2)
    _pair(buf, at + 7, h3)
    _pair(buf, at + 9, l3)
    _pair(buf, at + 11, h4)
    _pair(buf, at + 13, l4)
    zeros = PAIR_ZEROS[l4]  # from the last pair on, while pairs are all zeros
    if l4 == 0:
        zeros += PAIR_ZEROS[h4]
        if h4 == 0:
            zeros += PAIR_ZEROS[l3]
            if l3 == 0:
                zeros += PAIR_ZEROS[h3]
                if h3 == 0:
                    zeros += PAIR_ZEROS[l2]
                    if l2 == 0:
                        zeros += PAIR_ZEROS[h2]
                        if h2 == 0:
                            zeros += PAIR_ZEROS[l1]  # h1 (the first digit) is never 0
    return zeros


@njit(cache=True, inline="always")
def put(buf, pos, v, guess):
    """``"%.15g" % v`` into ``buf`` from ``pos`` (``WIDTH`` bytes free): the position after
    it, or -1 for a value left to Python (nothing written); and the decimal exponent
    (``guess``, the one of the value before in the column, if none)."""
    if v != v:
        buf[pos], buf[pos + 1], buf[pos + 2] = LETTER_N, LETTER_A, LETTER_N
        return pos + 3, guess
    if v < 0 or (v == 0 and math.copysign(1.0, v) < 0):
        buf[pos] = MINUS
        pos += 1
    a = abs(v)
    if a == 0:
        buf[pos] = ZERO
        return pos + 1, guess
    if a == math.inf:
        buf[pos], buf[pos + 1], buf[pos + 2] = LETTER_I, LETTER_N, LETTER_F
        return pos + 3, guess
    n, x, ok = digits(a, guess)
    if not ok:
        return -1, x
    if 0 <= x < DIGITS:  # ddd.ddd or ddd: the digits one place on, the first x + 1 back
        zeros = _fifteen(buf, pos + 1, n)
        for i in range(x + 1):
            buf[pos + i] = buf[pos + 1 + i]
        if zeros >= DIGITS - 1 - x:
            for i in range(pos + DIGITS - zeros, pos + x + 1):
                buf[i] = ZERO
            return pos + x + 1, x
        buf[pos + x + 1] = POINT
        return pos + 1 + DIGITS - zeros, x
    if -4 <= x < 0:  # 0.000ddd
        buf[pos], buf[pos + 1], buf[pos + 2], buf[pos + 3], buf[pos + 4] = (
            ZERO, POINT, ZERO, ZERO, ZERO)  # fmt: skip
        pos += 1 - x
        return pos + DIGITS - _fifteen(buf, pos, n), x
    zeros = _fifteen(buf, pos + 1, n)  # d.ddde+XX
    buf[pos] = buf[pos + 1]
    end = pos + 1
    if zeros < DIGITS - 1:
        buf[pos + 1] = POINT
        end = pos + 1 + DIGITS - zeros
    buf[end] = E
    buf[end + 1] = MINUS if x < 0 else PLUS
    e = abs(x)
    if e >= 100:
        buf[end + 2] = ZERO + e // 100
        e %= 100
        end += 1
    _pair(buf, end + 2, e)
    return end + 4, x


@njit(cache=True, nogil=True)
def format_rows(data, buf, hard):
    """The rows of ``data (m, c)`` into ``buf`` (``m * (c * WIDTH + 1)`` bytes at least);
    a value left to Python is not written: its position in ``buf`` and flat index in
    ``data`` go to ``hard (m * c, 2)``. Returns ``(bytes written, values left)``. Releases
    the GIL."""
    pos, count = 0, 0
    guess = np.zeros(data.shape[1], dtype=np.int64)  # each column's last exponent
    for i in range(data.shape[0]):
        for j in range(data.shape[1]):
            if j:
                buf[pos] = COMMA
                pos += 1
            end, guess[j] = put(buf, pos, data[i, j], guess[j])
            if end < 0:
                hard[count, 0], hard[count, 1] = pos, i * data.shape[1] + j
                count += 1
            else:
                pos = end
        buf[pos] = NEWLINE
        pos += 1
    return pos, count


#: Rows formatted per call of :func:`format_rows` (its buffers are reused).
BLOCK = 2048


def csv_pieces(data: np.ndarray):
    """The ``%.15g`` rows of ``data (m, c)`` as successive bytes-like pieces (views of one
    reused buffer: use each before asking for the next); the values :func:`format_rows`
    leaves are Python's ``"%.15g" % x``."""
    data = np.ascontiguousarray(data, dtype=np.float64)
    if data.ndim != 2:
        raise ValueError(f"expected a 2-D block, got shape {data.shape}")
    rows = min(BLOCK, len(data))
    buf = np.empty(rows * (data.shape[1] * WIDTH + 1), dtype=np.uint8)
    hard = np.empty((rows * data.shape[1], 2), dtype=np.int64)
    for start in range(0, len(data), BLOCK):
        block = data[start : start + BLOCK]
        size, count = format_rows(block, buf, hard)
        done, flat = 0, block.ravel()
        for pos, index in hard[:count].tolist():
            yield buf[done:pos]
            yield ("%.15g" % float(flat[index])).encode()  # noqa: UP031 (Python's own %)
            done = pos
        yield buf[done:size]
