"""Rows of ``%.15g`` text with numpy: the bytes of Python's ``"%.15g" % x`` for every value of
a float64 block, comma-separated, each row ending in ``"\\n"`` (``trajectory.csv``), at a
fraction of the cost of Python's ``%`` (which formats each value with David Gay's bignum
path: 15 digits are one more than its floating-point shortcut takes).

Each value becomes a fixed slot of :data:`SLOT` bytes, NUL where a character is absent, and
the NULs are dropped at the end (the text has none):

``sign, prefix (0.000, nan, inf) | integer digits, point, fraction digits | exponent, separator``

(a word, two words, a word: the fraction's digits are the digits shifted one byte on, past
the point).

The digits are those of :mod:`sccli.kernels.compiled.text` (the same double-double rounding
of ``|x| * 10**(14 - X)``, its powers of ten :data:`POW_HI`, :data:`POW_LO`), written eight
at a time in the bytes of a uint64 (:func:`ascii8`). A value whose rounding is within
:data:`TIE` of a tie, or outside ``[FAST_MIN, FAST_MAX)`` (subnormals, huge exponents), is
Python's own ``%``: the result never depends on the fast path in a hard case.
"""

from __future__ import annotations

import numpy as np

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

#: Attempts at the decimal exponent (``log10``, then steps of one near a power of ten).
ATTEMPTS = 4
#: Words (uint64) of one value's slot, and its bytes.
WORDS = 4
SLOT = 8 * WORDS
#: Where the separator goes in the last word (after an exponent of at most 5 bytes).
SEPARATOR_BYTE = 6
ASCII_ZEROS = np.uint64(0x3030303030303030)
EIGHT, BYTE = np.uint64(10**8), np.uint64(8)
#: Prefix kinds (byte 1 on of the first word): none, ``0.``, ``0.0``, ``0.00``, ``0.000``,
#: ``nan``, ``inf``.
PREFIX_TEXT = ["", "0.", "0.0", "0.00", "0.000", "nan", "inf"]
NAN_PREFIX, INF_PREFIX = 5, 6
#: Exponents of ``d.ddde+XX`` by ``X + EXP_OFFSET + 1`` (0: none), as the bytes of a word.
EXP_OFFSET = 400


def _word(text: str, shift: int = 0) -> int:
    """The bytes of ``text`` as a little-endian word, from byte ``shift``."""
    return int.from_bytes(text.encode(), "little") << (8 * shift)


PREFIX = np.array([_word(t, 1) for t in PREFIX_TEXT], dtype=np.uint64)
EXPONENT = np.array(
    [0] + [_word(f"e{x:+03d}") for x in range(-EXP_OFFSET, EXP_OFFSET + 1)], dtype=np.uint64
)
MINUS = np.uint64(ord("-"))
COMMA = np.uint64(ord(",") << (8 * SEPARATOR_BYTE))
NEWLINE = np.uint64(ord("\n") << (8 * SEPARATOR_BYTE))


def scaled(a: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a * 10**k`` as ``(h, l)`` arrays (:func:`sccli.core.digits15.scaled_by`; shapes of
    ``a``)."""
    return scaled_by(a, POW_HI[k - POW_MIN], POW_LO[k - POW_MIN])


def digits(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(n, x, ok)`` for ``a > 0`` (shape ``(m,)``): ``a`` rounded to 15 significant digits
    is ``n * 10**(x - 14)``, ``10**14 <= n < 10**15``; ``ok`` False where Python decides
    (within :data:`TIE` of a tie, or no exponent settled in :data:`ATTEMPTS`)."""
    with np.errstate(divide="ignore"):
        x = np.floor(np.log10(a)).astype(np.int64)  # may be one off near a power of ten
    hi, lo = scaled(a, DIGITS - 1 - x)
    for _ in range(ATTEMPTS - 1):
        off = np.flatnonzero((hi < LOW) | (hi >= HIGH))
        if not len(off):
            break
        x[off] += np.where(hi[off] >= HIGH, 1, -1)
        hi[off], lo[off] = scaled(a[off], DIGITS - 1 - x[off])
    ok = (hi >= LOW) & (hi < HIGH)
    f = np.floor(hi)
    r = (hi - f) + lo  # the part below the last digit
    ok &= np.abs(r - 0.5) >= TIE
    n = f.astype(np.uint64) + (r > 0.5)
    top = n == HIGH
    n[top] = LOW
    x[top] += 1
    return n, x, ok


def ascii8(n: np.ndarray) -> np.ndarray:
    """The 8 decimal digits of ``0 <= n < 10**8`` (uint64, shape ``(m,)``) as the bytes of a
    little-endian word, most significant first (values 0..9, not yet ASCII): two 4-digit
    halves in 32-bit lanes, then 2-digit, then 1-digit lanes, each lane's quotient by a
    multiplication (``x // 100 = x * 5243 >> 19`` for ``x < 10**4``, ``x // 10 =
    x * 103 >> 10`` for ``x < 100``)."""
    high = n // np.uint64(10_000)
    v = high | ((n - high * np.uint64(10_000)) << np.uint64(32))
    q = ((v * np.uint64(5243)) >> np.uint64(19)) & np.uint64(0x0000007F0000007F)
    v = q | ((v - q * np.uint64(100)) << np.uint64(16))
    q = ((v * np.uint64(103)) >> np.uint64(10)) & np.uint64(0x000F000F000F000F)
    return q | ((v - q * np.uint64(10)) << np.uint64(8))


def _top_zero_bytes(w: np.ndarray) -> np.ndarray:
    """Zero bytes atop each word of digits (bytes 0..9; 8 for 0): from the ``frexp``
    exponent of the word as a double, whose rounding up cannot reach the next byte (the
    top byte is at most 9, far below 256)."""
    return (64 - np.frexp(w.astype(np.float64))[1]) // 8


def _masks(start: int, stop: int) -> tuple[int, int]:
    """Bytes ``start <= p < stop`` of a two-word layout, as the two words' masks."""
    bits = ((1 << (8 * max(stop, start))) - 1) & ~((1 << (8 * start)) - 1)
    return bits & (2**64 - 1), bits >> 64


#: The body's byte masks (digits ``0..14`` at bytes ``0..14`` of two words), one table per
#: word: the integer part's ``INTEGER[w][lead]`` (bytes ``0..lead - 1``), the point's
#: ``POINTS[w][lead]`` (byte ``lead``) and the fraction's ``FRACTION[w][16 * lead + sig]``
#: (bytes ``lead + 1..sig``, of the digits shifted one byte on).
INTEGER = np.array([_masks(0, lead) for lead in range(16)], dtype=np.uint64).T.copy()
POINTS = np.array([_masks(lead, lead + 1) for lead in range(16)], dtype=np.uint64).T.copy()
POINTS &= np.uint64(0x2E2E2E2E2E2E2E2E)  # "." in every byte, kept where the mask is
FRACTION = np.array([_masks(lead + 1, sig + 1) for lead in range(16) for sig in range(16)],
                    dtype=np.uint64).T.copy()  # fmt: skip


#: Rows formatted at a time: the temporaries of a block stay in the cache (8192 rows of 13
#: columns at once took twice as long).
BLOCK = 1024


def csv_rows(data: np.ndarray) -> bytes:
    """The ``%.15g`` rows of ``data`` (shape ``(m, c)``): ``(row * m) % tuple(values)`` with
    ``row = ",".join(["%.15g"] * c) + "\\n"``, encoded, byte for byte."""
    return b"".join(csv_pieces(data))


def csv_pieces(data: np.ndarray):
    """:func:`csv_rows` of ``data`` as successive pieces of bytes, :data:`BLOCK` rows each."""
    data = np.ascontiguousarray(data, dtype=np.float64)
    if data.ndim != 2:
        raise ValueError(f"expected a 2-D block, got shape {data.shape}")
    for start in range(0, len(data), BLOCK):
        yield _block(data[start : start + BLOCK])


def _block(data: np.ndarray) -> bytes:
    """:func:`csv_rows` of a C-contiguous float64 block ``(m, c)``."""
    v = data.ravel()
    a = np.abs(v)
    fast = (a >= FAST_MIN) & (a < FAST_MAX)
    n, x, ok = digits(np.where(fast, a, 1.0))
    ok &= fast
    other = np.flatnonzero(~ok)  # zeros, NaN, infinities, hard values: few
    n[other] = 0
    # digits 0..6 at bytes 1..7 (byte 0: the leading zero of n // 10**8), 7..14 at 0..7
    high, low = ascii8(n // EIGHT), ascii8(n % EIGHT)
    # significant digits: 15 less the trailing zeros (zero bytes atop the second word)
    tail = _top_zero_bytes(low)
    tail = np.where(tail < 8, tail, 8 + _top_zero_bytes(high))
    sig = DIGITS - tail
    eight = np.uint64(56)
    text = ((high >> BYTE) | (low << eight)) + ASCII_ZEROS, (low >> BYTE) + ASCII_ZEROS
    after = text[0] << BYTE, (text[1] << BYTE) | (text[0] >> eight)  # one byte on
    fixed = (x >= -4) & (x < DIGITS)
    small = fixed & (x < 0)  # 0.000ddd
    lead = np.where(fixed, np.maximum(x + 1, 0), 1)  # integer digits: ddd.ddd, 0.ddd, d.ddde+X
    prefix = np.where(small, -x, 0)
    exponent = np.where(fixed, 0, x + (EXP_OFFSET + 1))
    zero, nan, inf = a[other] == 0, np.isnan(v[other]), a[other] == np.inf
    lead[other] = sig[other] = zero  # "0" (or "-0"), else nothing
    prefix[other] = np.where(nan, NAN_PREFIX, np.where(inf, INF_PREFIX, 0))
    exponent[other] = 0
    out = np.empty((len(v), WORDS), dtype="<u8")  # the slots are little-endian words
    out[:, 0] = PREFIX[prefix] | (np.signbit(v) * MINUS)
    point = (sig > lead) & ~small
    pair = 16 * lead + sig
    for w in (0, 1):
        body = (text[w] & INTEGER[w].take(lead)) | (after[w] & FRACTION[w].take(pair))
        out[:, 1 + w] = body | (POINTS[w].take(lead) * point)
    out[:, 3] = EXPONENT[exponent] | COMMA
    out.reshape(data.shape + (WORDS,))[:, -1, 3] ^= COMMA ^ NEWLINE
    out[other[nan], 0] = PREFIX[NAN_PREFIX]  # no sign
    for i in other[~(zero | nan | inf)].tolist():  # the hard values: Python's own text
        piece = ("%.15g" % v[i]).encode()  # noqa: UP031 (Python's own %)
        out[i, : WORDS - 1] = 0  # (24 bytes: '-1.23456789012345e-100' is 22)
        out.view(np.uint8)[i, : len(piece)] = np.frombuffer(piece, dtype=np.uint8)
    return out.tobytes().translate(None, b"\0")
