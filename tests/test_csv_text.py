"""Both ``%.15g`` writers of ``trajectory.csv``, numpy's (sccli/report/fifteen.py) and the
compiled one (sccli/kernels/compiled/text.py), give for every value the bytes of Python's own
``"%.15g" % x``: on random bit patterns (every exponent, subnormals, signs, NaN payloads),
moderate values, short decimals, integers near 1e15 and 1e16, exact ties and values a hair
from one, the neighbours of powers of ten and rounding boundaries, every decimal exponent and
the edges of the fast range, the special values in every column position, and the
trajectory of a built-in run. (What only one writer has is tested beside it:
test_csv_format.py, test_csv_numpy.py.)"""

from __future__ import annotations

from importlib.util import find_spec
from pathlib import Path

import numpy as np
import pytest
from test_csv_format import compiled_rows, near_ties, python_rows

from sccli.core.digits15 import FAST_MAX, FAST_MIN
from sccli.report import fifteen

RNG = np.random.default_rng(20261218)
NO_NUMBA = pytest.mark.skipif(find_spec("numba") is None, reason="numba is not installed")


@pytest.fixture(params=["numpy", pytest.param("compiled", marks=NO_NUMBA)])
def same(request):
    """``same(values, columns)``: assert the writer's rows of ``values`` are Python's."""
    rows = fifteen.csv_rows if request.param == "numpy" else compiled_rows

    def check(values, columns: int = 8) -> None:
        flat = np.ascontiguousarray(values, dtype=float).ravel()
        flat = flat[: len(flat) - len(flat) % columns].reshape(-1, columns)
        got, want = rows(flat), python_rows(flat)
        if got != want:  # name the first value that differs, not a megabyte of bytes
            for x in flat.ravel():
                one = rows(np.array([[x]]))
                assert one == python_rows(np.array([[x]])), (float(x).hex(), one)
        assert got == want

    return check


def test_random_bit_patterns(same):
    bits = RNG.integers(0, 2**64, size=1_000_000, dtype=np.uint64, endpoint=False)
    same(bits.view(np.float64))


def test_random_moderate_values(same):
    mantissa = RNG.standard_normal(1_000_000)
    same(mantissa * 10.0 ** RNG.uniform(-8, 18, mantissa.size))


def test_short_decimals_and_trajectory_like_columns(same):
    steps = np.arange(500_000) * 1e-3  # the t column of a 1 kHz run
    same(np.concatenate([steps, -steps, steps / 7, np.round(steps, 2), steps * 0 + 1]))


def test_integers_near_1e15_and_1e16(same):
    around = np.arange(-100_000, 100_000, dtype=np.int64)
    values = np.concatenate([10**15 + around, 10**16 + 2 * around, 2**53 + 2 * around,
                             10**14 + around, 999_999_999_999_000 + around])  # fmt: skip
    same(values.astype(float))


def test_exact_ties_and_values_a_hair_from_one(same):
    # a 16th significant digit of exactly 5: integers below 2**53, halves, powers of two
    sixteen = RNG.integers(10**14, 9 * 10**14, 100_000) * 10 + 5
    halves = RNG.integers(10**14, 10**15, 100_000) + 0.5
    twos = [2.0**-k for k in range(1, 1075)] + [1234567890123455.0, 2.384185791015625e-07]
    same(np.concatenate([sixteen.astype(float), halves, twos]), columns=1)
    # from 2**-52 to 1e-2 of the last digit away from a tie, on both sides, at |x| from
    # 1e-9 to 1e3: the fast path's rounding decision where it is closest to being wrong
    fractions = np.geomspace(2.0**-52, 1e-2, 120)
    near = np.array([x for e in range(-85, -40) for x in near_ties(e, fractions)])
    assert len(near) > 5000
    same(np.concatenate([near, -near]), columns=1)


def test_neighbours_of_powers_of_ten_and_rounding_boundaries(same):
    centres = []
    for k in range(-6, 18):
        centres += [10.0**k, float(f"1e{k}"), float(f"9.999999999999995e{k}"),
                    float(f"9.99999999999999e{k}"), float(f"1.000000000000005e{k}")]  # fmt: skip
    values = []
    for c in centres:
        below = above = c
        for _ in range(64):
            below, above = np.nextafter(below, -np.inf), np.nextafter(above, np.inf)
            values += [below, above]
        values.append(c)
    values = np.array(values)
    same(np.concatenate([values, -values]), columns=3)


def test_every_decimal_exponent_and_the_edges_of_the_fast_range(same):
    powers = np.array([float(f"1e{k}") for k in range(-330, 308)])
    spread = RNG.uniform(1, 9.9, powers.size)
    values = np.concatenate([1.5 * powers, 1.25 * powers, spread * powers])
    edges = [FAST_MIN, FAST_MAX, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308]
    with np.errstate(over="ignore"):  # the largest double's neighbour above is inf
        near = [np.nextafter(e, d) for e in edges for d in (-np.inf, np.inf)]
    same(np.concatenate([values, edges, near, -values]), columns=1)


def test_special_values_in_every_column_position(same):
    payloads = np.array([0x7FF8000000000001, 0xFFF8000000000000], dtype=np.uint64)
    special = np.array([0.0, -0.0, np.nan, -np.nan, np.inf, -np.inf, 1.0, -1.0, 0.5, 100.0])
    values = np.concatenate([special, payloads.view(np.float64)])
    for columns in (1, 3, 4, 12):
        same(np.resize(values, 12 * columns), columns=columns)


@pytest.mark.parametrize("mode", ["numpy", pytest.param("numba", marks=NO_NUMBA)])
def test_the_trajectory_of_a_built_in_run_is_pythons_bytes(tmp_path, monkeypatch, mode):
    """The CSV writer as a run uses it: numpy's formatter in the run's thread, or (``numba``,
    however short the run) the compiled one in a worker thread."""
    from sccli.motion.samples import Collect
    from sccli.motion.track import track_stream
    from sccli.report.trajectory import CsvTrajectory, csv_columns
    from sccli.spec import load_scenario

    sc_ = load_scenario("five_bar_paper")
    keep = Collect()
    track_stream(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, keep)
    samples = keep.samples()
    monkeypatch.setenv("SCCLI_KERNELS", mode)
    writer = CsvTrajectory(tmp_path, sc_.mechanism.n)
    writer.write(samples)
    writer.finish().close()
    data = np.column_stack([samples.t, samples.q, samples.qdot, samples.eta, samples.nu,
                            samples.b])  # fmt: skip
    header = (",".join(csv_columns(sc_.mechanism.n)) + "\n").encode()
    assert (writer.background is not None) == (mode == "numba")
    assert Path(writer.file.tmp).read_bytes() == header + python_rows(data)
    writer.discard()
