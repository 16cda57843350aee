"""The compiled ``%.15g`` formatter of ``trajectory.csv`` (sccli/kernels/compiled/text.py):
its fast path leaves to Python's ``%`` only values near a tie, its worker thread's failures
are raised and leave no file, and the CSV writer uses it only where it pays (a one-shot short
run never loads numba). That it gives Python's bytes for every value and a built-in run's
trajectory is test_csv_text.py (both writers)."""

from __future__ import annotations

import math
import subprocess
import sys
from fractions import Fraction
from importlib.util import find_spec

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


def test_the_fast_path_leaves_to_python_only_values_near_a_tie():
    """Which values the compiled writer leaves to Python's ``%`` (that its bytes are
    Python's for every value: test_csv_text.py)."""
    mantissa = RNG.standard_normal(1_000_000)
    moderate = mantissa * 10.0 ** RNG.uniform(-8, 18, mantissa.size)
    left = left_to_python(moderate)  # ties: above 1e10 a double holds few binary places
    assert len(left) < 0.01 * len(moderate)
    assert all(distance_to_tie(x) < formatter().TIE for x in left)
    steps = np.arange(1_000_000) * 1e-3  # the t column of a 1 kHz run
    assert len(left_to_python(np.concatenate([steps, -steps, steps / 7]))) == 0
    # a 16th significant digit of exactly 5: every exact tie is Python's to round
    sixteen = RNG.integers(10**14, 9 * 10**14, 200_000) * 10 + 5
    exact = np.concatenate([sixteen.astype(float), RNG.integers(10**14, 10**15, 200_000) + 0.5])
    assert len(left_to_python(exact)) == len(exact)
    # a hair from a tie (2**-52 to 1e-2 of the last digit): most are the fast path's
    near = np.array(
        [x for e in range(-85, -40) for x in near_ties(e, np.geomspace(2.0**-52, 1e-2, 120))]
    )
    assert len(left_to_python(near)) < 0.5 * len(near)


def test_blocks_longer_than_one_buffer_and_empty_blocks():
    data = RNG.standard_normal((3 * formatter().BLOCK + 17, 5))
    data[::997, 2] = 1234567890123455.0  # Python's values spliced into several blocks
    assert compiled_rows(data) == python_rows(data)
    assert compiled_rows(np.empty((0, 5))) == b""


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
