"""``scp track`` / ``scp compare`` through typer's CliRunner: files, exit codes, messages."""

from __future__ import annotations

import csv
import json
import os

import pytest
from typer.testing import CliRunner

from sccli.cli import app

runner = CliRunner()
SHORT = ["--duration", "4"]


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_track_writes_csv_and_summary(tmp_path):
    r = run("track", "five_bar_paper", *SHORT, "--out", tmp_path)
    assert r.exit_code == 0, r.output
    rows = list(csv.reader((tmp_path / "trajectory.csv").open()))
    head = rows[0]
    assert head[:4] == ["t", "s", "theta_1", "theta_2"] and head[-1] == "b"
    for col in ("sdot", "thetadot_1", "thetadot_2", "eta_1", "eta_2", "nu_0", "nu_1", "nu_2"):
        assert col in head
    assert len(rows) == 1 + 4001 and float(rows[-1][0]) == pytest.approx(4.0)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["schema"] == "sccli.track/1" and summary["status"] == "completed"
    kinds = [e["kind"] for e in summary["events"]]
    assert kinds.count("S1") == 2 and all("t" in e for e in summary["events"])
    assert summary["eta"]["max_after_transient"] < 1e-9
    assert summary["max_joint_speed"] > 0
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_json_format_and_max_error(tmp_path):
    r = run("track", "five_bar_paper", *SHORT, "--out", tmp_path, "--format", "json")
    assert r.exit_code == 0 and json.loads(r.stdout)["schema"] == "sccli.track/1"
    r = run("track", "five_bar_paper", *SHORT, "--out", tmp_path, "--max-error", "1e-6")
    assert r.exit_code == 0
    r = run("track", "five_bar_paper", *SHORT, "--out", tmp_path, "--max-error", "1e-16")
    assert r.exit_code == 1 and "--max-error" in r.output


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["--duration", "-1"], "run.duration"),
        (["--duration", "0"], "run.duration"),
        (["--rate", "0"], "run.rate"),
        (["--gain", "-2"], "run.gain"),
        (["--gain", "[10,0]"], "run.gain[1]"),
        (["--integrator", "euler"], "run.integrator"),
        (["--set", "run.b={profile: quintic, value: 1, ramp: [3, 2]}"], "run.b.ramp"),
        (["--set", "run.b={profile: constant, value: 1, ramp: [1, 1]}"], "run.b.ramp"),
        (["--set", "run.speed=3"], "run.speed"),
        (["--format", "xml"], "--format"),
    ],
)
def test_bad_input_exits_2_naming_the_field(tmp_path, args, field):
    r = run("track", "five_bar_paper", "--duration", "4", *args, "--out", tmp_path)
    assert r.exit_code == 2, r.output
    assert field in r.output and "Traceback" not in r.output
    assert not (tmp_path / "trajectory.csv").exists()


def test_gain_message_says_positive_definite(tmp_path):
    r = run("track", "five_bar_paper", "--gain", "-2", "--out", tmp_path)
    assert "positive definite" in r.output


def test_quintic_b_override_keeps_the_ramps(tmp_path):
    b = "run.b={profile: quintic, value: 1, ramp: [1, 1]}"
    r = run("track", "five_bar_paper", *SHORT, "--set", b, "--b", "2", "--out", tmp_path)
    assert r.exit_code == 0, r.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["settings"]["b"].startswith("quintic 2")
    rows = list(csv.reader((tmp_path / "trajectory.csv").open()))
    assert float(rows[1][-1]) == 0.0 and float(rows[2001][-1]) == 2.0


def test_reaching_the_end_of_the_path_ends_the_run(tmp_path):
    r = run("track", "five_bar_paper", *SHORT, "--set", "path.s_range=[-0.1, 3]", "--out", tmp_path)
    assert r.exit_code == 0 and "s_range" in r.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "path_end"
    # s leaves [-0.1, 3] downwards (nu_0 < 0 at the paper's start): the run stops just past -0.1
    rows = list(csv.reader((tmp_path / "trajectory.csv").open()))
    assert -0.1 - 2e-3 < float(rows[-1][1]) < -0.1


def test_type_b_stall_is_reported_not_crashed(tmp_path):
    # chain 1 folds (|P - B_1| = |l - m|) where the line is tangent to its inner circle: S3
    sets = ["path={type: line, start: [0.8, -0.12], angle: 0}", "start={modes: [1, 1]}"]
    args = [a for s in sets for a in ("--set", s)]
    r = run("track", "five_bar_paper", "--duration", "10", *args, "--out", tmp_path)
    assert r.exit_code == 3, r.output
    assert "stalled" in r.output and "S3" in r.output and "Traceback" not in r.output
    assert json.loads((tmp_path / "summary.json").read_text())["status"] == "stalled"


def test_interrupted_write_leaves_no_truncated_csv(tmp_path, monkeypatch):
    from sccli.report import files

    good = tmp_path / "trajectory.csv"
    good.write_text("t,s\n0,0\n")  # a previous run's complete file
    real = os.fdopen

    class Broken:
        def __init__(self, *a, **k):
            self.handle = real(*a, **k)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def write(self, text):
            self.handle.write(text[: len(text) // 2])
            raise KeyboardInterrupt

    monkeypatch.setattr(files.os, "fdopen", Broken)
    r = run("track", "five_bar_paper", "--duration", "1", "--out", tmp_path)
    assert r.exit_code != 0
    assert good.read_text() == "t,s\n0,0\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trajectory.csv"]


def test_compare_table_and_json():
    r = run("compare", "five_bar_paper", "--duration", "3", "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["schema"] == "sccli.compare/1"
    methods = {m["method"]: m for m in data["methods"]}
    assert methods["SC"]["passed_first_singular_point"]
    assert methods["resolved-rate"]["failure"]["kind"] == "joint speed limit exceeded"
    assert methods["DLS"]["failure"]["kind"] == "path left"
    r = run("compare", "five_bar_paper", "--duration", "3")
    assert r.exit_code == 0 and "resolved-rate" in r.output and "DLS" in r.output


@pytest.mark.parametrize("opt", ["--joint-speed-limit", "--path-tol", "--damping"])
def test_compare_bad_limits(opt):
    r = run("compare", "five_bar_paper", opt, "0")
    assert r.exit_code == 2 and opt in r.output


def test_a_long_csv_run_points_to_npz_and_a_short_one_does_not(tmp_path, monkeypatch):
    """The note appears from LONG_CSV samples on (the threshold lowered to keep the test
    short) and never with --trajectory npz or for a shorter run."""
    from sccli.cli import track as track_cli

    monkeypatch.setattr(track_cli, "LONG_CSV", 4001)
    long_ = run("track", "five_bar_paper", *SHORT, "--out", tmp_path / "a")
    short = run("track", "five_bar_paper", "--duration", "3.999", "--out", tmp_path / "b")
    npz = run("track", "five_bar_paper", *SHORT, "--trajectory", "npz", "--out", tmp_path / "c")
    assert long_.exit_code == short.exit_code == npz.exit_code == 0
    assert "4,001 samples as CSV" in long_.output and "--trajectory npz" in long_.output
    assert "samples as CSV" not in short.output and "samples as CSV" not in npz.output
