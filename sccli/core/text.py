"""Numbers written into messages and descriptions (one format, shared)."""

from __future__ import annotations

import numpy as np

#: Entries of a vector below this fraction of its largest are written as 0 (round-off).
ROUND_OFF = 1e-12


def vector(x, digits: int = 6, brackets: str = "[]") -> str:
    """``x`` as ``[v1, v2, ...]``, each value in ``g`` format with ``digits`` digits.

    Examples
    --------
    >>> vector([1.0, 0.1234567])
    '[1, 0.123457]'
    >>> vector(2.0, 4, "()")
    '(2)'

    Entries below ``1e-12`` of the largest are round-off and shown as 0:

    >>> vector([6.123233995736766e-17, -1.0], 4, "()")
    '(0, -1)'
    """
    opening, closing = brackets
    x = np.atleast_1d(np.asarray(x, dtype=float))
    tiny = ROUND_OFF * (float(np.max(np.abs(x))) if x.size else 0.0)
    return opening + ", ".join("0" if abs(v) < tiny else f"{v:.{digits}g}" for v in x) + closing
