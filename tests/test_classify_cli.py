"""`scp classify`: exit codes, message text, JSON schema, CSV and --out files."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import sccli.curve.classify as classify_module
from sccli.cli import app

runner = CliRunner()


def run(*args):
    return runner.invoke(app, ["classify", *args])


@pytest.fixture(scope="module")
def paper_json():
    res = run("five_bar_paper", "--format", "json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def s3_scenario(tmp_path):
    """Chain 1's inner circle |p - B_1| = 0.5 touched at s = 0.6 (see test_classify)."""
    phi = np.radians(-60)
    touch = np.array([1.0, 0.0]) + 0.5 * np.array([np.cos(phi), np.sin(phi)])
    d = np.array([-np.sin(phi), np.cos(phi)])
    doc = {
        "name": "s3_line",
        "mechanism": {
            "type": "planar_rotary_rod",
            "platform": "point2",
            "legs": [
                {"base": [1.0, 0.0], "arm": 1.0, "rod": 1.5},
                {"base": [-1.0, 0.0], "arm": 1.0, "rod": 1.5},
            ],
        },
        "path": {"type": "line", "start": (touch - 0.6 * d).tolist(), "direction": d.tolist()},
        "start": {"s": 0.0, "modes": [1, 1]},
        "classify": {"direction": "+1"},
    }
    path = tmp_path / "s3.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_json_schema(paper_json):
    doc = paper_json
    assert doc["schema"] == "sccli.classify/1"
    assert doc["scenario"] == "five_bar_paper" and doc["mechanism"] == "five_bar_paper"
    assert doc["summary"]["counts"] == {"S1": 4, "S2": 0, "S3": 0, "S4": 0, "P": 2}
    assert doc["summary"]["near"]["S2"] == 1
    assert doc["summary"]["relation"] == {"A": 6, "B": 0}  # P points are Type A (nu != 0)
    assert doc["summary"]["closed"] is True and doc["summary"]["status"] == "closed"
    assert [e["index"] for e in doc["events"]] == [1, 2, 3, 4, 5, 6, 7]
    for e in doc["events"]:
        assert e["kind"] in ("S1", "S2", "S3", "S4", "P") and e["relation"] in ("A", "B")
        assert isinstance(e["near"], bool) and isinstance(e["s"], float)
        assert len(e["theta"]) == 2 and e["chains"] and isinstance(e["measure"], float)
        assert e["meaning"]
    s1 = [e for e in doc["events"] if e["kind"] == "S1"]
    assert all("reconfigures" in e["meaning"] and "pauses" in e["meaning"] for e in s1)
    assert doc["termination"][0]["status"] == "closed"


def test_table_output():
    res = run("five_bar_paper")
    assert res.exit_code == 0
    assert "S1" in res.stdout and "S2" in res.stdout
    assert "output link pauses and reverses; chain 1 reconfigures" in res.stdout
    assert "pulled onto eta = 0" in res.stdout
    assert "7 events: S1 x4, P x2, near-S2 x1; Type B: 0. Trace closed" in res.stdout
    assert "with the motors locked the platform can move along twist" in res.stdout


def test_quiet_prints_only_the_summary():
    res = run("five_bar_paper", "--quiet")
    assert res.exit_code == 0
    assert res.stdout.strip().splitlines() == [
        line for line in res.stdout.strip().splitlines() if line.startswith("7 events")
    ]
    assert len(res.stdout.strip().splitlines()) == 1


def test_csv_output(paper_json):
    res = run("five_bar_paper", "--format", "csv")
    assert res.exit_code == 0
    rows = list(csv.DictReader(io.StringIO(res.stdout)))
    assert [r["label"] for r in rows] == [e["label"] for e in paper_json["events"]]
    assert [float(r["s"]) for r in rows] == [e["s"] for e in paper_json["events"]]
    assert {"theta_1", "theta_2", "chains", "measure", "meaning"} <= set(rows[0])


def test_out_writes_both_files(tmp_path, paper_json):
    res = run("five_bar_paper", "--out", str(tmp_path / "o"), "--quiet")
    assert res.exit_code == 0
    doc = json.loads((tmp_path / "o" / "classify.json").read_text())
    assert doc["events"] == paper_json["events"]
    rows = list(csv.DictReader(io.StringIO((tmp_path / "o" / "events.csv").read_text())))
    assert len(rows) == 7
    assert not list((tmp_path / "o").glob(".*tmp"))


@pytest.mark.parametrize(
    ("kinds", "code"),
    [
        ("S1", 1),
        ("A", 1),
        ("S3,S4", 0),
        ("B", 0),
        ("S2", 0),  # the paper's S2 is only near: not counted ...
        ("near-S2", 1),  # ... unless asked for
        ("s4, near-s2", 1),
        ("P", 1),  # the two platform singularities, |p| = m (test_platform.py)
        ("near-P", 0),
    ],
)
def test_fail_on_paper(kinds, code):
    res = run("five_bar_paper", "--fail-on", kinds, "--quiet")
    assert res.exit_code == code, res.output
    assert "7 events" in res.stdout  # the report is printed before exiting
    if code:
        assert "--fail-on" in res.stderr


def test_fail_on_s3(tmp_path):
    path = s3_scenario(tmp_path)
    res = run(str(path), "--fail-on", "S3,S4", "--format", "json")
    assert res.exit_code == 1
    doc = json.loads(res.stdout)
    assert [(e["kind"], e["chains"]) for e in doc["events"] if not e["near"]] == [("S3", [1])]
    assert doc["summary"]["status"] == "stalled"
    assert "tracking stalls here" in doc["summary"]["message"]
    assert run(str(path), "--fail-on", "S1,S2").exit_code == 0


def test_set_overrides_the_scenario(tmp_path):
    res = run("five_bar_paper", "--set", "path.s_range=[-0.1, 1.0]", "-f", "json")
    assert res.exit_code == 0
    doc = json.loads(res.stdout)
    assert doc["summary"]["status"] == "left_s_range" and doc["events"] == []
    res = run("five_bar_paper", "--set", "classify.near_tol=0.001", "-f", "json")
    assert json.loads(res.stdout)["summary"]["near"]["S2"] == 0  # 0.0045 is no longer near


def test_direction_option():
    plus = json.loads(run("five_bar_paper", "-f", "json").stdout)
    minus = json.loads(run("five_bar_paper", "-f", "json", "--direction", "-1").stdout)
    # the same closed curve, travelled the other way round
    assert [e["label"] for e in minus["events"]] == [e["label"] for e in plus["events"]][::-1]
    assert minus["settings"]["direction"] == "-1"


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["--tol", "0"], "--tol"),
        (["--tol", "-1e-6"], "--tol"),
        (["--near-tol", "1e-9"], "--near-tol"),
        (["--max-arc", "0"], "--max-arc"),
        (["--set", "classify.tol=0"], "classify.tol"),
        (["--set", "classify.step=-1"], "classify.step"),
        (["--set", "classify.foo=1"], "classify.foo"),
        (["--set", "path.s_range=[1, 1]"], "path.s_range"),
        (["--set", "path.start=[0, -5]"], "start.s"),
        (["--direction", "up"], "--direction"),
        (["--format", "xml"], "--format"),
        (["--fail-on", "S5"], "--fail-on"),
    ],
)
def test_bad_input_exits_2_naming_the_field(args, field):
    res = run("five_bar_paper", *args)
    assert res.exit_code == 2, res.output
    assert field in res.stderr
    assert "Traceback" not in res.output


def test_unreachable_start_message():
    res = run("five_bar_paper", "--set", "path.start=[0, -5]")
    assert "not reachable" in res.stderr and "chain" in res.stderr


@pytest.mark.parametrize("kernels", ["numpy", "numba"])
def test_numerical_failure_exits_3_and_keeps_events(tmp_path, monkeypatch, kernels):
    """A corrector that gives up past arc length 4 (after the first S1, before the curve
    closes at 12.5): exit 3, place and reason, the events found so far written; on either
    stepper (Python's, or the compiled one of the quiet steps)."""
    if kernels == "numba":
        pytest.importorskip("numba")
    monkeypatch.setenv("SCCLI_KERNELS", kernels)

    class Failing(classify_module.Stepper):
        def advance(self):
            if abs(self.last.arc) > 4.0:
                return None, "injected corrector failure"
            return super().advance()

    from sccli.kernels.trace import CompiledCurve

    quiet = CompiledCurve.quiet

    def failing_quiet(self, stepper, samples, left, ends, budget):
        if abs(stepper.last.arc) > 4.0:
            return [], None, "injected corrector failure", left, 0
        return quiet(self, stepper, samples, left, ends, 1)  # one step at a time

    monkeypatch.setattr(classify_module, "Stepper", Failing)
    monkeypatch.setattr(CompiledCurve, "quiet", failing_quiet)
    res = run("five_bar_paper", "--direction", "+1", "--out", str(tmp_path), "--quiet")
    assert res.exit_code == 3
    assert "numerical failure at s =" in res.stderr and "injected corrector failure" in res.stderr
    doc = json.loads((tmp_path / "classify.json").read_text())
    assert doc["summary"]["status"] == "failed" and doc["summary"]["success"] is False
    assert [e["kind"] for e in doc["events"]] == ["S1"]  # the first S1, at arc 2.8
    rows = list(csv.DictReader(io.StringIO((tmp_path / "events.csv").read_text())))
    assert len(rows) == len(doc["events"])
