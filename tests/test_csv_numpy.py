"""The numpy ``%.15g`` formatter of ``trajectory.csv`` (sccli/report/fifteen.py): blocks
longer than one and empty, and its digit and bit helpers against Python's integers. That it
gives Python's bytes for every value and a built-in run's trajectory is test_csv_text.py
(both writers)."""

from __future__ import annotations

import numpy as np
import pytest
from test_csv_format import python_rows

from sccli.report import fifteen

RNG = np.random.default_rng(20261217)


def test_blocks_longer_than_one_and_empty_blocks():
    data = RNG.standard_normal((3 * fifteen.BLOCK + 17, 5))
    data[::997, 2] = 1234567890123455.0  # Python's values spliced into several blocks
    data[::1013, 4] = 1e-300
    assert fifteen.csv_rows(data) == python_rows(data)
    assert fifteen.csv_rows(np.empty((0, 5))) == b""
    with pytest.raises(ValueError, match="2-D"):
        fifteen.csv_rows(np.ones(3))


def test_eight_digits_and_their_trailing_zeros_agree_with_python_integers():
    n = np.concatenate([RNG.integers(0, 10**8, 100_000), [0, 1, 9, 10, 99_999_999, 10**7]])
    words = fifteen.ascii8(n.astype(np.uint64)) + fifteen.ASCII_ZEROS
    assert words.tobytes() == "".join(f"{k:08d}" for k in n.tolist()).encode()
    text = [f"{k:08d}" for k in n.tolist()]
    zeros = fifteen._top_zero_bytes(fifteen.ascii8(n.astype(np.uint64)))
    assert zeros.tolist() == [len(t) - len(t.rstrip("0")) for t in text]
