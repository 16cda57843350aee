"""`scp sweep`: output files, the sccli.sweep/1 document, resuming, --fail-on, figures."""

from __future__ import annotations

import csv
import io
import json
import signal
import subprocess
import sys
import time

import pytest
from sweep_support import MIXED, angles, write_sweep
from typer.testing import CliRunner

from sccli.cli import app
from sccli.sweep.checkpoint import NAME

runner = CliRunner()


def sweep(*args):
    return runner.invoke(app, ["sweep", *args])


@pytest.fixture(scope="module")
def mixed_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mixed")
    path = write_sweep(folder, MIXED)
    r = sweep(str(path), "--out", str(folder / "out"), "--engine", "sync")
    assert r.exit_code == 0, r.output
    return path, folder / "out", r


def test_the_output_files(mixed_run):
    _, out, r = mixed_run
    rows = list(csv.DictReader(io.StringIO((out / "sweep.csv").read_text())))
    assert [row["case"] for row in rows] == [str(i) for i in range(6)]
    assert rows[0]["path.angle"] == "30deg" and rows[1]["path.start.1"] == "-4.0"
    assert [row["status"] for row in rows] == ["ok", "exit-2"] * 3
    events = list(csv.DictReader(io.StringIO((out / "events.csv").read_text())))
    per_case = {}
    for e in events:
        per_case.setdefault(e["case"], []).append(e["label"])
    for row in rows:
        assert " ".join(per_case.get(row["case"], [])) == row["labels"]
    assert (out / "atlas.png").is_file()  # two numeric parameters ('30deg' is one): heat maps
    assert "exit-2" in r.stdout and "not reachable" in r.stdout


def test_the_json_document(mixed_run):
    path, out, _ = mixed_run
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["schema"] == "sccli.sweep/1" and doc["source"] == str(path)
    assert doc["cases"] == doc["done"] == 6
    assert doc["status"] == {"exit-2": 3, "ok": 3}
    assert doc["events"]["S4"] == {"events": 1, "cases": 1}
    assert doc["failures_total"] == 3 and {f["case"] for f in doc["failures"]} == {1, 3, 5}
    assert doc["failures"][0]["values"] == {"path.angle": "30deg", "path.start.1": -4.0}
    timing = doc["timing"]
    assert timing["computed"] == 6 and timing["resumed"] == 0 and timing["engine"] == "synchronous"
    assert doc["spec"] == MIXED


def test_rerunning_skips_every_done_case(mixed_run):
    path, out, _ = mixed_run
    before = (out / "sweep.csv").read_bytes()
    r = sweep(str(path), "--out", str(out), "-f", "json")
    assert r.exit_code == 0
    doc = json.loads(r.stdout)
    assert doc["timing"]["computed"] == 0 and doc["timing"]["resumed"] == 6
    assert (out / "sweep.csv").read_bytes() == before


def test_a_checkpoint_of_another_sweep_is_refused_unless_restarted(mixed_run, tmp_path):
    _, out, _ = mixed_run
    other = write_sweep(tmp_path, angles(2))
    r = sweep(str(other), "--out", str(out))
    assert r.exit_code == 2 and "holds the results of a different sweep" in r.stderr
    copy = tmp_path / "copy"
    copy.mkdir()
    (copy / NAME).write_bytes((out / NAME).read_bytes())
    r = sweep(str(other), "--out", str(copy), "--restart", "-f", "json")
    assert r.exit_code == 0 and json.loads(r.stdout)["timing"]["computed"] == 2


def test_fail_on_lists_the_cases(mixed_run):
    path, out, _ = mixed_run
    r = sweep(str(path), "--out", str(out), "--fail-on", "B")
    assert r.exit_code == 1
    assert "--fail-on B: 1 case(s) met it: case 2 (path.angle=90deg, path.start.1=-1.5): S4" in (
        r.stderr.replace("\n", " ")
    )
    r = sweep(str(path), "--out", str(out), "--fail-on", "failed,S3")
    assert r.exit_code == 1 and "3 case(s) met it" in r.stderr
    r = sweep(str(path), "--out", str(out), "--fail-on", "S3", "-q")
    assert r.exit_code == 0
    (line,) = r.stdout.strip().splitlines()
    assert line.startswith("sweep: 6 of 6 cases (exit-2 3, ok 3); cases with ")
    assert "S1 in 2" in line and "S4 in 1" in line
    r = sweep(str(path), "--out", str(out), "--fail-on", "S5")
    assert r.exit_code == 2 and "--fail-on: unknown kind 'S5'" in r.stderr


def test_dry_run_lists_without_computing(tmp_path):
    path = write_sweep(tmp_path, angles(7))
    r = sweep(str(path), "--dry-run", "--out", str(tmp_path / "out"))
    assert r.exit_code == 0 and "7 cases of five_bar_paper" in r.stdout
    assert "case 6: --set path.angle=160.0deg" in r.stdout
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [(["--engine", "dask"], "--engine: expected one of auto, local, sync"),
     (["--chunk", "0"], "--chunk: expected a positive integer"),
     (["--workers", "0"], "--workers: expected a positive integer"),
     (["--format", "xml"], "--format: expected table or json"),
     (["--locate", "--sweep-set", "vary.path.start.1=[-1.5, -1.2]"], "--locate: needs exactly one"),
     (["--set", "path.angle"], "--set 'path.angle': expected key=value")],
)  # fmt: skip
def test_bad_options_exit_2(tmp_path, args, message):
    path = write_sweep(tmp_path, angles(2))
    r = sweep(str(path), "--out", str(tmp_path / "out"), *args)
    assert r.exit_code == 2 and message in r.stderr.replace("\n", " "), r.output


def test_one_parameter_atlas_and_two_parameter_heat_maps(tmp_path):
    one = write_sweep(tmp_path, angles(4), "one.yaml")
    r = sweep(str(one), "--out", str(tmp_path / "one"))
    assert r.exit_code == 0 and (tmp_path / "one" / "atlas.png").stat().st_size > 10_000
    doc = dict(angles(2))
    doc["vary"]["path.start.1"] = {"from": -1.6, "to": -1.4, "num": 2}
    two = write_sweep(tmp_path, doc, "two.yaml")
    r = sweep(str(two), "--out", str(tmp_path / "two"), "--plot-format", "svg")
    assert r.exit_code == 0 and "<svg" in (tmp_path / "two" / "atlas.svg").read_text()


def test_a_killed_sweep_keeps_every_written_case_and_resumes_to_the_same_bits(tmp_path):
    path = write_sweep(tmp_path, angles(8, 30.0, 150.0))
    reference = tmp_path / "reference"
    assert sweep(str(path), "--out", str(reference), "--engine", "sync").exit_code == 0
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "sccli", "sweep", str(path), "--out", str(out),
           "--engine", "sync", "--chunk", "1", "--no-plot"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        seen = _wait_for_rows(out / NAME, 2, proc)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    lines = (out / NAME).read_bytes().split(b"\n")
    kept = [json.loads(line) for line in lines[:-1]]  # every full line is a whole row
    assert len(kept) - 1 >= seen and len(kept) - 1 < 8  # killed in the middle, nothing lost
    with open(out / NAME, "ab") as f:  # as if the kill had cut a line short
        f.write(b'{"case": 7, "status": "o')
    r = sweep(str(path), "--out", str(out), "--engine", "sync", "-f", "json")
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert doc["timing"]["resumed"] == len(kept) - 1 and doc["done"] == 8
    assert (out / "sweep.csv").read_bytes() == (reference / "sweep.csv").read_bytes()
    assert (out / "events.csv").read_bytes() == (reference / "events.csv").read_bytes()


def _wait_for_rows(path, rows, proc, timeout=120.0):
    """Wait until the checkpoint at ``path`` holds ``rows`` rows; returns the count seen."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if path.is_file():
            n = path.read_bytes().count(b"\n") - 1
            if n >= rows:
                return n
        assert proc.poll() is None, "the sweep ended before it could be stopped"
        time.sleep(0.05)
    raise AssertionError(f"no {rows} rows in {path} after {timeout} s")


def test_a_busy_folder_is_refused(tmp_path):
    path = write_sweep(tmp_path, angles(2))
    out = tmp_path / "out"
    out.mkdir()
    import fcntl

    with open(out / NAME, "ab") as f:
        fcntl.flock(f.fileno(), fcntl.LOCK_EX)
        r = sweep(str(path), "--out", str(out))
    assert r.exit_code == 2 and "another scp sweep is writing into this folder" in r.stderr


def test_help_lists_the_command():
    r = runner.invoke(app, ["sweep", "--help"])
    assert r.exit_code == 0 and "--scheduler" in r.stdout and "--fail-on" in r.stdout


def test_the_command_line_does_not_load_dask_until_a_cluster_is_used():
    code = (
        "import sys, sccli.cli, sccli.sweep.engine, sccli.sweep.work; "
        "print(sorted(m for m in ('dask', 'distributed') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_progress_counts_cases_failures_and_rate():
    from rich.console import Console

    from sccli.cli.sweep_progress import SweepProgress

    bar = SweepProgress(10, 4, Console(file=io.StringIO(), force_terminal=True))
    bar.tick()
    bar.tick()
    assert bar.done + bar.pending == 6 and bar.rate > 0
    bar.rows([{"status": "ok"}, {"status": "exit-2"}, {"status": "ok"}])  # 2 computed + 1 invalid
    assert (bar.done, bar.pending, bar.failures) == (7, 0, 1)
    assert bar.bar.tasks[0].completed == 7 and bar.bar.tasks[0].fields["failures"] == 1
    bar.close()
