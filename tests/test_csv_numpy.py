"""The numpy ``%.15g`` formatter of ``trajectory.csv`` (sccli/report/fifteen.py) gives, for
every value, the bytes of Python's own ``"%.15g" % x``: on random bit patterns, moderate
values, integers near 1e15 and 1e16, exact ties and values a hair from one, the neighbours
of powers of ten, every decimal exponent, the special values and the trajectory of a
built-in run; its digit and bit helpers agree with Python's integers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_csv_format import near_ties, python_rows

from sccli.report import fifteen

RNG = np.random.default_rng(20261217)


def assert_same(values, columns: int = 8) -> None:
    flat = np.ascontiguousarray(values, dtype=float).ravel()
    flat = flat[: len(flat) - len(flat) % columns].reshape(-1, columns)
    got, want = fifteen.csv_rows(flat), python_rows(flat)
    if got != want:  # name the first value that differs, not a megabyte of bytes
        for x in flat.ravel():
            one = fifteen.csv_rows(np.array([[x]]))
            assert one == python_rows(np.array([[x]])), (float(x).hex(), one)
    assert got == want


def test_random_bit_patterns():
    bits = RNG.integers(0, 2**64, size=1_000_000, dtype=np.uint64, endpoint=False)
    assert_same(bits.view(np.float64))


def test_random_moderate_values():
    mantissa = RNG.standard_normal(1_000_000)
    assert_same(mantissa * 10.0 ** RNG.uniform(-8, 18, mantissa.size))


def test_short_decimals_and_trajectory_like_columns():
    steps = np.arange(500_000) * 1e-3  # the t column of a 1 kHz run
    assert_same(np.concatenate([steps, -steps, steps / 7, np.round(steps, 2), steps * 0 + 1]))


def test_integers_near_1e15_and_1e16():
    around = np.arange(-100_000, 100_000, dtype=np.int64)
    values = np.concatenate([10**15 + around, 10**16 + 2 * around, 2**53 + 2 * around,
                             10**14 + around, 999_999_999_999_000 + around])  # fmt: skip
    assert_same(values.astype(float))


def test_exact_ties_and_values_a_hair_from_one():
    sixteen = RNG.integers(10**14, 9 * 10**14, 100_000) * 10 + 5  # a 16th digit of 5
    halves = RNG.integers(10**14, 10**15, 100_000) + 0.5
    twos = [2.0**-k for k in range(1, 1075)] + [1234567890123455.0, 2.384185791015625e-07]
    assert_same(np.concatenate([sixteen.astype(float), halves, twos]), columns=1)
    fractions = np.geomspace(2.0**-52, 1e-2, 60)
    near = np.array([x for e in range(-85, -40) for x in near_ties(e, fractions)])
    assert len(near) > 2000
    assert_same(np.concatenate([near, -near]), columns=1)


def test_neighbours_of_powers_of_ten_and_rounding_boundaries():
    values = []
    for k in range(-6, 18):
        for c in (10.0**k, float(f"9.999999999999995e{k}"), float(f"1.000000000000005e{k}")):
            below = above = c
            for _ in range(40):
                below, above = np.nextafter(below, -np.inf), np.nextafter(above, np.inf)
                values += [below, above]
            values.append(c)
    values = np.array(values)
    assert_same(np.concatenate([values, -values]), columns=3)


def test_every_decimal_exponent_and_the_edges_of_the_fast_range():
    powers = np.array([float(f"1e{k}") for k in range(-330, 308)])
    spread = RNG.uniform(1, 9.9, powers.size)
    values = np.concatenate([1.5 * powers, 1.25 * powers, spread * powers])
    edges = [fifteen.FAST_MIN, fifteen.FAST_MAX, 5e-324, 2.2250738585072014e-308,
             1.7976931348623157e308]  # fmt: skip
    with np.errstate(over="ignore"):  # the largest double's neighbour above is inf
        near = [np.nextafter(e, d) for e in edges for d in (-np.inf, np.inf)]
    assert_same(np.concatenate([values, edges, near, -values]), columns=1)


def test_special_values_in_every_column_position():
    payloads = np.array([0x7FF8000000000001, 0xFFF8000000000000], dtype=np.uint64)
    special = np.array([0.0, -0.0, np.nan, -np.nan, np.inf, -np.inf, 1.0, -1.0, 0.5, 100.0])
    values = np.concatenate([special, payloads.view(np.float64)])
    for columns in (1, 3, 4, 12):
        assert_same(np.resize(values, 12 * columns), columns=columns)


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


def test_the_writer_of_a_built_in_run_gives_pythons_bytes(tmp_path, monkeypatch):
    from sccli.motion.samples import Collect
    from sccli.motion.track import track_stream
    from sccli.report.trajectory import CsvTrajectory, csv_columns
    from sccli.spec import load_scenario

    sc_ = load_scenario("five_bar_paper")
    keep = Collect()
    track_stream(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, keep)
    samples = keep.samples()
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")  # never the compiled formatter
    writer = CsvTrajectory(tmp_path, sc_.mechanism.n)
    writer.write(samples)
    writer.finish().close()
    data = np.column_stack([samples.t, samples.q, samples.qdot, samples.eta, samples.nu,
                            samples.b])  # fmt: skip
    header = (",".join(csv_columns(sc_.mechanism.n)) + "\n").encode()
    assert writer.background is None
    assert Path(writer.file.tmp).read_bytes() == header + python_rows(data)
    writer.discard()
