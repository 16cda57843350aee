"""Streamed tracking: chunked runs equal whole runs, the streamed CSV is the old whole-text CSV,
the npz holds the same arrays, a failed run leaves no file, memory stays bounded, and runs that
must be held in memory are refused up front with an estimate."""

from __future__ import annotations

import importlib
import io
import json
import tracemalloc

import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.motion.samples import ARRAYS, Collect, RunStats, Samples
from sccli.motion.track import track, track_stream
from sccli.report.trajectory import CsvTrajectory, NpzTrajectory, csv_columns, write_track
from sccli.spec import load_scenario

STALL = ["path={type: line, start: [0.8, -0.12], angle: 0}", "start={modes: [1, 1]}"]


@pytest.fixture(autouse=True)
def numpy_path(monkeypatch):
    """Bitwise comparisons run on the numpy path: once numba is loaded (by another test), the
    compiled batched kernels are chosen by batch size, and a chunk's size then decides which
    of two paths (agreeing to 1e-12, tests/test_kernels.py) computes it."""
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")


def scenario(duration, sets=()):
    return load_scenario("five_bar_paper", [f"run.duration={duration}", *sets])


def whole_text_csv(result) -> str:
    """The CSV as the old writer built it: every row at once with numpy.savetxt."""
    n = result.eta.shape[1]
    data = np.column_stack([result.t, result.q, result.qdot, result.eta, result.nu, result.b])
    buffer = io.StringIO()
    np.savetxt(buffer, data, fmt="%.15g", delimiter=",", header=",".join(csv_columns(n)),
               comments="")  # fmt: skip
    return buffer.getvalue()


def streamed(sc_, chunk, sink=None):
    keep = Collect() if sink is None else sink
    run = track_stream(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, keep, chunk=chunk)
    return run, keep


@pytest.mark.parametrize(
    "duration, sets, chunk",
    # tiny chunks are slow: a shorter run for them, still across an S1 (near t = 1.3 s)
    [(2, (), 1), (2, (), 2), (2, (), 3), (10, (), 997), (10, STALL, 7), (10, STALL, 4096)],
)
def test_chunked_run_is_the_whole_run(duration, sets, chunk):
    sc_ = scenario(duration, sets)
    whole = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    run, keep = streamed(sc_, chunk)
    got = keep.samples()
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(got, name), getattr(whole, name), err_msg=name)
    assert (run.status, run.message) == (whole.status, whole.message)
    assert [e.to_dict() for e in run.events] == [e.to_dict() for e in whole.events]
    assert run.stats == whole.stats
    assert run.status == ("stalled" if sets else "completed")
    assert sets or len(run.events) >= 1


@pytest.mark.parametrize("name", ["five_bar_paper", "examples/five_bar_crank.yaml"])
def test_run_stats_are_the_figures_of_the_arrays(name):
    sc_ = load_scenario(name)
    r = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    norm = np.linalg.norm(r.eta, axis=1)
    after = r.t >= r.transient
    stats = RunStats(r.transient, r.periods)
    for k in range(0, len(r.t), 613):  # in uneven pieces
        stats.update(r.t[k : k + 613], r.q[k : k + 613], r.qdot[k : k + 613], r.eta[k : k + 613])
    assert stats.samples == len(r.t) and stats.t_end == r.t[-1]
    assert stats.max_eta == norm.max() and stats.initial_eta == norm[0]
    assert stats.max_eta_after_transient == norm[after].max() and stats.final_eta == norm[-1]
    assert stats.max_joint_speed == np.abs(r.qdot[:, 1:]).max()
    assert stats.max_sdot == np.abs(r.qdot[:, 0]).max()
    # the closest return: the smallest interior local minimum of the distance to the start,
    # angles compared modulo 2 pi
    dq = r.q[after] - r.q[0]
    dq[:, 1:] = (dq[:, 1:] + np.pi) % (2 * np.pi) - np.pi
    dist = np.linalg.norm(dq, axis=1)
    inner = [k for k in range(1, len(dist) - 1) if dist[k - 1] > dist[k] <= dist[k + 1]]
    back = stats.closest_return()
    assert inner, "both runs come back near their start"
    best = min(inner, key=lambda k: (dist[k], k))
    assert back.t == r.t[after][best]
    assert back.distance == pytest.approx(dist[best], abs=1e-12)
    assert back == r.closest_return()


def test_streamed_csv_is_the_whole_text_csv(tmp_path):
    sc_ = scenario(3)
    whole = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    writer = CsvTrajectory(tmp_path, sc_.mechanism.n)
    run, _ = streamed(sc_, 500, writer)
    write_track(tmp_path, writer, {"status": run.status})
    assert (tmp_path / "trajectory.csv").read_text() == whole_text_csv(whole)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json", "trajectory.csv"]


def test_npz_holds_the_same_arrays(tmp_path):
    sc_ = scenario(3)
    whole = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    writer = NpzTrajectory(tmp_path, sc_.mechanism.n)
    streamed(sc_, 700, writer)
    write_track(tmp_path, writer, {})
    with np.load(tmp_path / "trajectory.npz") as data:
        assert sorted(data.files) == sorted(ARRAYS)
        for name in ARRAYS:
            assert data[name].dtype == np.float64
            np.testing.assert_array_equal(data[name], getattr(whole, name), err_msg=name)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json", "trajectory.npz"]


def test_cli_npz_and_csv_agree(tmp_path):
    runner = CliRunner()
    for fmt in ("csv", "npz"):
        r = runner.invoke(app, ["track", "five_bar_paper", "--duration", "2", "--trajectory",
                                fmt, "--out", str(tmp_path / fmt)])  # fmt: skip
        assert r.exit_code == 0, r.output
    rows = np.loadtxt(tmp_path / "csv" / "trajectory.csv", delimiter=",", skiprows=1)
    with np.load(tmp_path / "npz" / "trajectory.npz") as data:
        joined = np.column_stack([data[name] for name in ARRAYS])
    np.testing.assert_allclose(rows, joined, rtol=1e-14, atol=1e-300)
    summaries = [json.loads((tmp_path / f / "summary.json").read_text()) for f in ("csv", "npz")]
    assert summaries[0] == summaries[1]
    bad = runner.invoke(app, ["track", "five_bar_paper", "--trajectory", "xlsx"])
    assert bad.exit_code == 2 and "--trajectory" in bad.output


class Failing:
    """A sink that fails at its third chunk (as a full disk would)."""

    def __init__(self, writer):
        self.writer, self.chunks = writer, 0

    def write(self, samples):
        self.chunks += 1
        if self.chunks == 3:
            raise OSError(28, "No space left on device")
        self.writer.write(samples)


@pytest.mark.parametrize("kind", [CsvTrajectory, NpzTrajectory])
def test_a_run_failing_midway_leaves_no_file(tmp_path, kind):
    sc_ = scenario(1)
    writer = kind(tmp_path, sc_.mechanism.n)
    with pytest.raises(OSError):
        try:
            streamed(sc_, 100, Failing(writer))
        except BaseException:
            writer.discard()
            raise
    assert list(tmp_path.iterdir()) == []


def test_streamed_memory_does_not_grow_with_the_run():
    """Peak traced memory of a streamed run to a sink that keeps nothing: a run 4x longer
    needs about the same (an in-memory run would need 4x)."""

    class Drop:
        def write(self, samples):
            pass

    peaks = []
    for duration in (3, 12):
        sc_ = scenario(duration)
        tracemalloc.start()
        streamed(sc_, 1000, Drop())
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] < 1.5 * peaks[0]
    kept = Samples(*(np.zeros((12001, 3)) for _ in ARRAYS))
    assert peaks[1] < sum(getattr(kept, name).nbytes for name in ARRAYS) / 2


@pytest.mark.parametrize(
    "args",
    [
        ["track", "five_bar_paper", "--duration", "10000", "--plot"],
        ["track", "hexa_paper", "--rate", "1e6", "--integrator", "adaptive"],
        ["compare", "five_bar_paper", "--duration", "10000"],
        ["animate", "hexa_paper", "--set", "run.rate=1e6", "--frames", "10"],
    ],
)
def test_runs_held_in_memory_are_refused_with_an_estimate(tmp_path, args, monkeypatch):
    def must_not_run(*a, **k):
        raise AssertionError("the run started")

    # compare binds track when it is first imported: imported here, before track is patched,
    # it binds the real one, which the patch of compare.track then restores (imported by
    # the patch itself, it would keep the stand-in for every later test)
    importlib.import_module("sccli.motion.compare")
    for name in ("track.track", "track.track_stream", "compare.track"):
        monkeypatch.setattr(f"sccli.motion.{name}", must_not_run)
    out = {"track": [str(tmp_path)], "animate": [str(tmp_path / "a.gif")]}.get(args[0])
    r = CliRunner().invoke(app, [*args, "--out", *out] if out else args)
    assert r.exit_code == 2, r.output
    assert "GiB" in r.output and "in memory" in r.output and "Traceback" not in r.output
    assert list(tmp_path.iterdir()) == []


def test_chunked_run_on_the_compiled_kernels_agrees_to_1e12(monkeypatch):
    pytest.importorskip("numba")
    monkeypatch.setenv("SCCLI_KERNELS", "numba")
    sc_ = scenario(6)
    whole = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings)
    run, keep = streamed(sc_, 700)
    got = keep.samples()
    for name in ARRAYS:
        np.testing.assert_allclose(getattr(got, name), getattr(whole, name), rtol=0, atol=1e-12)
    assert [e.point.label for e in run.events] == [e.point.label for e in whole.events]
    assert np.allclose([e.t for e in run.events], [e.t for e in whole.events], atol=1e-9)
