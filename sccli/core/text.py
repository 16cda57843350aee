"""Numbers written into messages and descriptions (one format, shared)."""

from __future__ import annotations

import numpy as np


def vector(x, digits: int = 6, brackets: str = "[]") -> str:
    """``x`` as ``[v1, v2, ...]``, each value in ``g`` format with ``digits`` digits.

    Examples
    --------
    >>> vector([1.0, 0.1234567])
    '[1, 0.123457]'
    >>> vector(2.0, 4, "()")
    '(2)'
    """
    opening, closing = brackets
    return opening + ", ".join(f"{v:.{digits}g}" for v in np.atleast_1d(x)) + closing
