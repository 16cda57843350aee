"""The compiled ``%.15g`` formatter of ``trajectory.csv`` (sccli/kernels/compiled/text.py)
gives, for every value, the bytes of Python's own ``"%.15g" % x``: on random bit patterns
(every exponent, subnormals, signs, NaN payloads), moderate values, integers near 1e15 and
1e16, exact ties, the neighbours of every power of ten and rounding boundary, the special
values, and the trajectory of a built-in run; and the CSV writer uses it only where it pays
(a one-shot short run never loads numba)."""

from __future__ import annotations

import math
import subprocess
import sys
from fractions import Fraction
from importlib.util import find_spec
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(find_spec("numba") is None, reason="numba is not installed")


def formatter():
    """:mod:`sccli.kernels.compiled.text`, imported when a test runs (importing it at
    collection would load the compiled kernels for every other test module)."""
    from sccli.kernels.compiled import text

    return text


RNG = np.random.default_rng(20261216)


def python_rows(data: np.ndarray) -> bytes:
    """The rows as the old writer made them: Python's ``%`` on every value."""
    row = ",".join(["%.15g"] * data.shape[1]) + "\n"
    return ((row * len(data)) % tuple(data.ravel().tolist())).encode()


def compiled_rows(data: np.ndarray) -> bytes:
    return b"".join(bytes(piece) for piece in formatter().csv_pieces(data))


def left_to_python(values: np.ndarray) -> np.ndarray:
    """The values of ``values`` the fast path leaves to Python's ``%``."""
    data = np.ascontiguousarray(values, dtype=float).reshape(-1, 1)
    buf = np.empty(len(data) * (formatter().WIDTH + 1), dtype=np.uint8)
    hard = np.empty((len(data), 2), dtype=np.int64)
    count = formatter().format_rows(data, buf, hard)[1]
    return data.ravel()[hard[:count, 1]]


def distance_to_tie(x: float) -> Fraction:
    """Exactly: how far ``|x|`` scaled to 15 integer digits is from a half-integer."""
    a = abs(Fraction(x))
    e = len(str(int(a))) - 1 if a >= 1 else -len(str(int(1 / a)))
    while a >= Fraction(10) ** (e + 1):
        e += 1
    while a < Fraction(10) ** e:
        e -= 1
    y = a * Fraction(10) ** (14 - e)
    return abs(y - int(y) - Fraction(1, 2))


def assert_same(values, columns: int = 8) -> None:
    flat = np.ascontiguousarray(values, dtype=float).ravel()
    flat = flat[: len(flat) - len(flat) % columns].reshape(-1, columns)
    got, want = compiled_rows(flat), python_rows(flat)
    if got != want:  # name the first value that differs, not a megabyte of bytes
        for x in flat.ravel():
            one = compiled_rows(np.array([[x]]))
            assert one == python_rows(np.array([[x]])), (float(x).hex(), one)
    assert got == want


def test_random_bit_patterns():
    bits = RNG.integers(0, 2**64, size=2_000_000, dtype=np.uint64, endpoint=False)
    assert_same(bits.view(np.float64))


def test_random_moderate_values():
    mantissa = RNG.standard_normal(2_000_000)
    values = mantissa * 10.0 ** RNG.uniform(-8, 18, mantissa.size)
    assert_same(values)
    left = left_to_python(values)  # ties: above 1e10 a double holds few binary places
    assert len(left) < 0.01 * len(values)
    assert all(distance_to_tie(x) < formatter().TIE for x in left)


def test_short_decimals_and_trajectory_like_columns():
    steps = np.arange(1_000_000) * 1e-3  # the t column of a 1 kHz run
    values = np.concatenate([steps, -steps, steps / 7, np.round(steps, 2)])
    assert_same(values)
    assert len(left_to_python(values)) == 0


def test_integers_near_1e15_and_1e16():
    around = np.arange(-200_000, 200_000, dtype=np.int64)
    values = np.concatenate([10**15 + around, 10**16 + 2 * around, 2**53 + 2 * around,
                             10**14 + around, 999_999_999_999_000 + around])  # fmt: skip
    assert_same(values.astype(float))


def test_exact_ties_round_half_even_through_python():
    # a 16th significant digit of exactly 5: integers below 2**53, halves, powers of two
    sixteen = RNG.integers(10**14, 9 * 10**14, 200_000) * 10 + 5
    halves = RNG.integers(10**14, 10**15, 200_000) + 0.5
    twos = [2.0**-k for k in range(1, 1075)] + [1234567890123455.0, 2.384185791015625e-07]
    ties = np.concatenate([sixteen.astype(float), halves, twos])
    assert_same(ties)
    exact = np.concatenate([sixteen.astype(float), halves])
    assert len(left_to_python(exact)) == len(exact)  # every exact tie is Python's to round


def near_ties(binary_exponent: int, fractions) -> list[float]:
    """Doubles ``m * 2**E`` (``2**52 <= m < 2**53``) whose scaled value is exactly
    ``n + 1/2 + d / 2**D``, ``d = +-round(f * 2**D)`` for each ``f`` of ``fractions``:
    ``m * 5**k`` is solved modulo ``2**D`` (``k = 14 - X``, ``D = -E - k``), so the
    distance to the tie is known exactly."""
    out = []
    low = math.floor((52 + binary_exponent) * math.log10(2))
    for x10 in (low - 1, low, low + 1):
        k = 14 - x10
        bits = -binary_exponent - k
        if not 0 < bits <= 52 or k < 0:
            continue
        inverse = pow(5**k, -1, 2**bits)
        offsets = {max(1, round(f * 2**bits)) for f in fractions}
        for d in [s * d for d in offsets for s in (1, -1)]:
            m = ((2 ** (bits - 1) + d) * inverse) % 2**bits
            lifts = range(-(-(2**52 - m) // 2**bits), (2**53 - 1 - m) // 2**bits + 1)
            m += 2**bits * lifts[int(RNG.integers(len(lifts)))]
            x = math.ldexp(m, binary_exponent)
            if Fraction(10) ** x10 <= x < Fraction(10) ** (x10 + 1):  # X as assumed
                assert distance_to_tie(x) == Fraction(abs(d), 2**bits)
                out.append(x)
    return out


def test_values_a_hair_from_a_tie():
    # from 2**-52 to 1e-2 of the last digit away from a tie, on both sides, at |x| from
    # 1e-9 to 1e3: the fast path's rounding decision where it is closest to being wrong
    fractions = np.geomspace(2.0**-52, 1e-2, 120)
    values = np.array([x for e in range(-85, -40) for x in near_ties(e, fractions)])
    assert len(values) > 5000
    assert_same(np.concatenate([values, -values]), columns=1)
    assert len(left_to_python(values)) < 0.5 * len(values)  # most are the fast path's


def test_neighbours_of_powers_of_ten_and_rounding_boundaries():
    centres = []
    for k in range(-5, 17):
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
    assert_same(np.concatenate([values, -values]), columns=1)


def test_every_decimal_exponent_and_the_edges_of_the_fast_range():
    powers = np.array([float(f"1e{k}") for k in range(-330, 308)])
    spread = RNG.uniform(1, 1.7, powers.size)
    values = np.concatenate([1.5 * powers, 1.25 * powers, spread * powers])
    text = formatter()
    edges = [text.FAST_MIN, text.FAST_MAX, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308]
    with np.errstate(over="ignore"):  # the largest double's neighbour above is inf
        near = [np.nextafter(e, d) for e in edges for d in (-np.inf, np.inf)]
    assert_same(np.concatenate([values, edges, near]), columns=1)


def test_special_values():
    nan_payload = np.array([0x7FF8000000000001, 0xFFF8000000000000], dtype=np.uint64)
    special = np.array([0.0, -0.0, np.nan, -np.nan, np.inf, -np.inf, 1.0, -1.0, 0.5, 100.0])
    values = np.concatenate([special, nan_payload.view(np.float64)])
    assert_same(values, columns=1)
    assert_same(values.reshape(3, 4), columns=4)


def test_blocks_longer_than_one_buffer_and_empty_blocks():
    data = RNG.standard_normal((3 * formatter().BLOCK + 17, 5))
    data[::997, 2] = 1234567890123455.0  # Python's values spliced into several blocks
    assert compiled_rows(data) == python_rows(data)
    assert compiled_rows(np.empty((0, 5))) == b""


def test_trajectory_of_a_built_in_run_is_the_old_writers_bytes(tmp_path, monkeypatch):
    from sccli.motion.samples import Collect
    from sccli.report.trajectory import CsvTrajectory, csv_columns
    from sccli.spec import load_scenario

    sc_ = load_scenario("five_bar_paper")
    keep = Collect()
    from sccli.motion.track import track_stream

    track_stream(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, keep)
    samples = keep.samples()
    monkeypatch.setenv("SCCLI_KERNELS", "numba")  # the compiled formatter, however short
    writer = CsvTrajectory(tmp_path, sc_.mechanism.n)
    writer.write(samples)
    writer.finish().close()
    data = np.column_stack([samples.t, samples.q, samples.qdot, samples.eta, samples.nu,
                            samples.b])  # fmt: skip
    header = (",".join(csv_columns(sc_.mechanism.n)) + "\n").encode()
    assert writer.background is not None
    assert Path(writer.file.tmp).read_bytes() == header + python_rows(data)
    writer.discard()


def test_a_one_shot_short_run_does_not_load_numba(tmp_path):
    code = (
        "import sys; from sccli.cli import main; sys.argv = ['scp', 'track', 'five_bar_paper',"
        f" '--out', {str(tmp_path)!r}, '-q']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('numba' in sys.modules)"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "SCCLI_KERNELS"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)  # fmt: skip
    assert out.stdout.strip().splitlines()[-1] == "False"
    assert (tmp_path / "trajectory.csv").stat().st_size > 0


def test_the_policy_pays_for_long_outputs_only(monkeypatch):
    from sccli.kernels import policy
    from sccli.report import trajectory

    monkeypatch.setenv("SCCLI_KERNELS", "auto")
    monkeypatch.setattr(policy, "cached", lambda modules=(): True)
    monkeypatch.setattr(policy, "loaded", lambda: False)
    short = 14_001 * 13  # scp track five_bar_paper: 14 s at 1 kHz, 13 columns
    assert not trajectory.compiled_text(short)
    assert trajectory.compiled_text(1_400_001 * 13)
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")
    assert not trajectory.compiled_text(10**9)


def test_a_write_failing_in_the_worker_is_raised_and_leaves_no_file(tmp_path, monkeypatch):
    from sccli.motion.samples import Samples
    from sccli.report.trajectory import CsvTrajectory

    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    m = 1000
    q, qdot, eta, nu = (RNG.standard_normal((m, k)) for k in (3, 3, 2, 3))
    samples = Samples(np.arange(m) * 1e-3, q, qdot, eta, nu, np.ones(m))
    writer = CsvTrajectory(tmp_path, 2)
    writer.write(samples)  # starts the worker
    assert writer.background is not None

    def full(piece):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(writer.file, "write", full)
    with pytest.raises(OSError, match="No space"):
        try:
            for _ in range(4):  # the worker's error comes back by a later write or finish
                writer.write(samples)
            writer.finish()
        except BaseException:
            writer.discard()
            raise
    assert not writer.background.thread.is_alive()
    assert list(tmp_path.iterdir()) == []


def test_a_compiled_run_failing_midway_leaves_no_file(tmp_path, monkeypatch):
    from sccli.motion.track import track_stream
    from sccli.report.trajectory import CsvTrajectory
    from sccli.spec import load_scenario

    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    sc_ = load_scenario("five_bar_paper", ["run.duration=1"])
    writer = CsvTrajectory(tmp_path, sc_.mechanism.n)

    class Failing:
        chunks = 0

        def write(self, samples):
            self.chunks += 1
            if self.chunks == 3:
                raise OSError(28, "No space left on device")
            writer.write(samples)

    with pytest.raises(OSError):
        try:
            track_stream(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, Failing(), chunk=100)
        except BaseException:
            writer.discard()
            raise
    assert writer.background is not None and not writer.background.thread.is_alive()
    assert list(tmp_path.iterdir()) == []
