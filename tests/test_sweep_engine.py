"""The sweep's rows: the same, bit for bit, whatever the engine, chunking or workers; and
what they record agrees with one-by-one runs."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from sweep_support import MIXED, write_sweep

from sccli.curve.classify import Settings, classify
from sccli.spec import load_scenario
from sccli.sweep import engine
from sccli.sweep.cases import Cases
from sccli.sweep.spec import load_sweep
from sccli.sweep.work import Job, ScenarioSource, kernels


@pytest.fixture(scope="module")
def cluster():
    """A two-worker LocalCluster on 127.0.0.1 (one thread each, no dashboard)."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as c:  # fmt: skip
        yield c


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    spec = load_sweep(write_sweep(tmp_path_factory.mktemp("mixed"), MIXED))
    job = Job(ScenarioSource.of(spec.scenario), spec.sets, spec.run, tuple(spec.columns))
    return spec, job, list(Cases(spec))


def collect(job, cases, choice):
    got = []
    report = engine.execute(job, cases, choice, got.extend)
    assert not report.lost
    return report, sorted(got, key=lambda r: r["case"])


def text(rows):
    """The rows as the checkpoint writes them (floats by repr: equal text = equal bits)."""
    return [json.dumps(r, sort_keys=True) for r in rows]


@pytest.fixture(scope="module")
def reference(mixed):
    spec, job, cases = mixed
    return collect(job, cases, engine.Choice("sync", chunk=len(cases)))[1]


def test_rows_record_what_one_by_one_runs_find(mixed, reference):
    spec, _, cases = mixed
    assert [r["case"] for r in reference] == list(range(6))
    for case, row in zip(cases, reference, strict=True):
        if case.values[1] == -4.0:
            assert row["status"] == "exit-2" and row["result"] == "invalid"
            assert "not reachable" in row["message"]
            continue
        sc_ = load_scenario("five_bar_paper", list(case.sets))
        settings = Settings(**sc_.classify_options)
        with kernels("numpy"):  # as the job pins them (numba may be loaded in this process)
            result = classify(sc_.mechanism, sc_.path, sc_.q0, settings)
        assert row["result"] == result.status and row["closed"] == result.closed
        assert row["labels"] == " ".join(e.label for e in result.events)
        for kind, n in result.counts().items():
            assert row[f"n_{kind}"] == n
        for kind, n in result.counts(near=True).items():
            assert row[f"n_near_{kind}"] == n
        assert row["first_s"] == result.events[0].s and row["first_arc"] == result.events[0].arc
        # the smallest measures are at most every sample's and every located event's
        assert row["min_s"] <= result.curve.s.min() and row["min_nu"] <= result.curve.nu.min()
        for e in result.events:
            deciding = {"S1": "min_theta", "S2": "min_s", "S3": "min_nu", "S4": "min_nu",
                        "P": "min_p"}[e.kind]  # fmt: skip
            assert row[deciding] <= e.measure
    by_angle = {r["path.angle"]: r for r in reference if r["path.start.1"] == -1.5}
    # 90 deg: the line through (0, -sqrt(2.12^2 - 1)), both chains fully extended: S4, stalled
    assert by_angle["90deg"]["n_S4"] == 1 and by_angle["90deg"]["result"] == "stalled"
    assert by_angle["90deg"]["status"] == "ok"  # classify exits 0 on a stall
    assert by_angle["90deg"]["min_nu"] < 1e-6
    # 135 deg is the paper's run: four S1 and the near-S2, a closed curve
    paper = by_angle["135deg"]
    assert (paper["n_S1"], paper["n_near_S2"], paper["closed"]) == (4, 1, True)
    assert paper["min_s"] == pytest.approx(min(e["measure"] for e in paper["events"]
                                               if e["label"] == "near-S2"))  # fmt: skip


@pytest.mark.parametrize("chunk", [1, 4])
def test_chunking_in_this_process_changes_no_bit(mixed, reference, chunk):
    _, job, cases = mixed
    rows = collect(job, cases, engine.Choice("sync", chunk=chunk))[1]
    assert text(rows) == text(reference)


def test_a_local_cluster_gives_the_same_bits(mixed, reference, cluster):
    _, job, cases = mixed
    choice = engine.Choice(scheduler=cluster.scheduler_address, chunk=2)
    report, rows = collect(job, cases, choice)
    assert report.engine == cluster.scheduler_address and report.workers == 2
    assert text(rows) == text(reference)
    # in a different order of submission (reversed cases), still the same rows
    rows = collect(job, cases[::-1], engine.Choice(scheduler=cluster.scheduler_address, chunk=3))[1]
    assert text(rows) == text(reference)


def test_the_scheduler_address_comes_from_the_environment(mixed, reference, cluster, monkeypatch):
    _, job, cases = mixed
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
    report, rows = collect(job, cases[:3], engine.Choice("sync", chunk=1))
    assert report.engine == cluster.scheduler_address
    assert text(rows) == text(reference[:3])


def test_an_unreachable_scheduler_is_an_engine_error(mixed, monkeypatch):
    _, job, cases = mixed
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT", 1.0)
    with pytest.raises(engine.EngineError, match="cannot reach the Dask scheduler"):
        engine.execute(job, cases[:1], engine.Choice(scheduler="tcp://127.0.0.1:9"), print)


def test_auto_stays_in_this_process_for_a_few_seconds_of_work(mixed, reference):
    _, job, cases = mixed
    report, rows = collect(job, cases, engine.Choice("auto", workers=2, chunk=2))
    assert report.engine == "synchronous" and text(rows) == text(reference)


def test_chunk_sizes_balance_the_workers():
    assert engine.chunk_size(10_000, 2) == engine.MAX_CHUNK
    assert engine.chunk_size(100, 2) == 13  # 8 chunks: 4 per worker
    assert engine.chunk_size(3, 8) == 1
    assert engine.chunk_size(100, 2, chunk=7) == 7


def test_a_worker_without_the_scenario_file_reads_a_private_copy(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\n")
    source = ScenarioSource.of(str(path))
    assert source.local() == str(path)
    path.write_text("name: changed\n")  # as if this path held another file on a worker
    copy = source.local()
    assert copy != str(path) and copy.endswith("/mine.yaml")
    assert Path(copy).read_text() == "name: mine\n"
    assert ScenarioSource.of("five_bar_paper").local() == "five_bar_paper"


def test_compiled_kernels_pinned_for_the_sweep_give_the_same_bits_everywhere(mixed, cluster):
    """The batch core picks compiled kernels by the batch's work; a sweep pins one choice for
    every chunk, so chunks of 1 and of 6 and a cluster still agree bit for bit."""
    pytest.importorskip("numba")
    from dataclasses import replace

    _, job, cases = mixed
    job = replace(job, kernels="numba")
    one = collect(job, cases, engine.Choice("sync", chunk=1))[1]
    assert "sccli.kernels.compiled" in sys.modules  # the compiled path did run
    whole = collect(job, cases, engine.Choice("sync", chunk=6))[1]
    spread = collect(job, cases, engine.Choice(scheduler=cluster.scheduler_address, chunk=2))[1]
    assert text(one) == text(whole) == text(spread)


def test_a_track_sweep_records_the_track_metrics(tmp_path, monkeypatch):
    from sccli.motion.track import track

    doc = {"scenario": "five_bar_paper", "run": "track",
           "vary": {"path.angle": ["130deg", "135deg"]}}  # fmt: skip
    sets = ("run.duration=1.0", "run.rate=200")
    spec = load_sweep(write_sweep(tmp_path, doc), sets)
    job = Job(ScenarioSource.of(spec.scenario), spec.sets, spec.run, tuple(spec.columns))
    rows = collect(job, list(Cases(spec)), engine.Choice("sync"))[1]
    monkeypatch.setenv("SCCLI_KERNELS", "numpy")  # as the job pins it
    for case, row in zip(Cases(spec), rows, strict=True):
        sc_ = load_scenario("five_bar_paper", [*sets, *case.sets])
        result = track(sc_.mechanism, sc_.path, sc_.q0, sc_.track_settings, *sc_.tolerances)
        assert row["status"] == "ok" and row["result"] == result.status == "completed"
        assert row["max_joint_speed"] == result.max_joint_speed
        assert row["final_eta"] == result.final_eta and row["t_end"] == 1.0
        assert row["max_eta_after_transient"] == result.max_eta_after_transient
        assert row["labels"] == " ".join(p.point.label for p in result.events)
        if result.events:
            assert row["first_t"] == result.events[0].t
    assert "first_arc" not in rows[0] and "closed" not in rows[0]
