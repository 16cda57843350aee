"""Bad input across commands: one message, exit 2, checked before any computation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.spec.scenario import SCENARIO_DIR

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


CASES = [
    (["show", "five_bar_paper", "--set", "path.start=[100,100]"],
     "start.s: the path's pose at s = 0"),
    (["track", "five_bar_paper", "--set", "path.start=[100,100]"], "chain 2 misses it by"),
    (["compare", "five_bar_paper", "--set", "path.start=[100,100]"], "is not reachable"),
    (["show", "five_bar_paper", "--set", "start.theta=[1e400,0]"],
     "start.theta[0]: expected a finite angle"),
    (["show", "five_bar_paper", "--set", "start.theta=[1e300,0]"],
     "start.theta[0]: expected a finite angle of at most"),
    (["show", "five_bar_paper", "--set", "path.angle=1e999deg"], "path.angle: expected a finite"),
    (["compare", "five_bar_paper", "--ramp", "nan"], "--ramp: expected a finite number"),
    (["compare", "five_bar_paper", "--ramp", "100"], "must be shorter than the run"),
    (["compare", "five_bar_paper", "--path-tol", "inf"], "--path-tol: expected a positive"),
    (["track", "five_bar_paper", "--b", "0"], "run.b: b = 0 gives no motion"),
    (["track", "five_bar_paper", "--duration", "1", "--set", "run.transient=100"],
     "run.transient: expected a number >= 0 and below the duration"),
]  # fmt: skip


@pytest.mark.parametrize("args,message", CASES, ids=[" ".join(c[0][:1] + c[0][2:]) for c in CASES])
def test_refused_with_the_field_named(args, message):
    r = run(*args)
    assert r.exit_code == 2, r.output
    assert message in " ".join(r.stderr.split())
    assert "Traceback" not in r.output + r.stderr


def test_merge_keys_bring_in_an_anchor_and_own_keys_win(tmp_path):
    """YAML's ``<<: *anchor`` (was refused as 'could not determine a constructor'); a key
    given twice among a mapping's own keys is still refused."""
    from sccli.spec.fields import SpecError
    from sccli.spec.yamlio import parse_yaml

    doc = parse_yaml(
        "base: &b {duration: 2, rate: 500}\nrun: {<<: *b, rate: 1000, gain: 10}\n", "x"
    )
    assert doc["run"] == {"duration": 2, "rate": 1000, "gain": 10}
    with pytest.raises(SpecError, match="duplicate key 'rate'"):
        parse_yaml("base: &b {duration: 2}\nrun: {<<: *b, rate: 1, rate: 2}\n", "x")
    f = tmp_path / "merged.yaml"
    f.write_text("name: m\nmechanism: five_bar_paper\npath: {type: line, start: [0, -1.5],"
                 " angle: 135deg}\nstart: {theta: [-1.57, -1.57]}\nrun: &r {duration: 2}\n"
                 "classify: {<<: *r}\n")  # fmt: skip
    r = run("show", f)  # merged, then validated: classify has no field 'duration'
    assert r.exit_code == 2 and "classify.duration" in r.stderr and "constructor" not in r.stderr


def test_duplicate_yaml_keys_are_refused_with_their_line(tmp_path):
    f = tmp_path / "dup.yaml"
    f.write_text("name: a\nmechanism: five_bar_paper\nname: b\n")
    r = run("show", f)
    assert r.exit_code == 2 and f"{f}:3:1" in r.stderr and "duplicate key 'name'" in r.stderr


@pytest.mark.parametrize(
    "command",
    [["classify", "five_bar_paper", "--out"], ["classify", "five_bar_paper", "--plot", "--out"],
     ["track", "five_bar_paper", "--out"]],
)  # fmt: skip
def test_an_unusable_output_folder_is_refused_before_computing(tmp_path, command, monkeypatch):
    blocker = tmp_path / "a_file"
    blocker.write_text("keep me")
    monkeypatch.setattr("sccli.motion.track.track", _must_not_run)
    monkeypatch.setattr("sccli.motion.track.track_stream", _must_not_run)
    monkeypatch.setattr("sccli.curve.classify.classify", _must_not_run)
    r = run(*command, blocker)
    assert r.exit_code == 2 and "exists and is not a folder" in r.stderr
    assert blocker.read_text() == "keep me"


@pytest.mark.parametrize(
    "command",
    [["classify", "five_bar_paper", "--out"], ["track", "five_bar_paper", "--out"]],
)
def test_the_guard_catches_a_computation_when_the_folder_is_fine(tmp_path, command, monkeypatch):
    """The control for the test above: the same patch, a usable folder, so the computation
    starts and the guard fires. Without it the test above could pass with a dead patch."""
    monkeypatch.setattr("sccli.motion.track.track", _must_not_run)
    monkeypatch.setattr("sccli.motion.track.track_stream", _must_not_run)
    monkeypatch.setattr("sccli.curve.classify.classify", _must_not_run)
    r = run(*command, tmp_path / "fine")
    assert isinstance(r.exception, AssertionError) and "the computation ran" in str(r.exception)


@pytest.mark.parametrize("command", [["map", "five_bar_paper"], ["animate", "five_bar_paper"]])
def test_an_output_file_that_is_a_folder_is_refused(tmp_path, command):
    folder = tmp_path / ("x.gif" if command[0] == "animate" else "x.png")
    folder.mkdir()
    r = run(*command, "--out", folder)
    assert r.exit_code == 2 and "is a folder, not a file" in r.stderr


def _must_not_run(*args, **kwargs):
    raise AssertionError("the computation ran although the output path was unusable")


def test_scenarios_redirected_is_an_exact_copy(tmp_path):
    r = run("scenarios", "five_bar_paper")
    assert r.exit_code == 0
    assert r.stdout == (SCENARIO_DIR / "five_bar_paper.yaml").read_text()
    copy = tmp_path / "copy.yaml"
    copy.write_text(r.stdout)
    assert run("show", copy).exit_code == 0


def test_classify_lists_events_in_the_order_track_meets_them(tmp_path):
    c = json.loads(run("classify", "five_bar_paper", "-f", "json").stdout)
    r = run("track", "five_bar_paper", "--out", tmp_path, "-f", "json")
    t = json.loads(r.stdout)
    first_classify = [(e["kind"], e["chains"]) for e in c["events"]][:3]
    first_track = [(e["kind"], e["chains"]) for e in t["events"]][:3]
    assert first_classify == first_track
    assert Path(tmp_path / "trajectory.csv").exists()


EQ_EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "five_bar_equations.yaml"

LIMITS = [
    (["animate", "five_bar_paper", "--duration", "inf"], "--duration: expected a positive"),
    (["animate", "five_bar_paper", "--duration", "1e9"], "at most 10000 frames"),
    (["animate", str(EQ_EXAMPLE), "--frames", "3"], "has no leg geometry to draw"),
    (["track", "five_bar_paper", "--set", "run.duration=1e9"], "control steps; at most"),
    (["track", "hexa_paper", "--duration", "2"], "= 4 s do not fit in the run's duration"),
]  # fmt: skip


@pytest.mark.parametrize("args,message", LIMITS, ids=[" ".join(c[0][:3]) for c in LIMITS])
def test_runs_too_large_or_undrawable_are_refused_before_computing(args, message):
    r = run(*args)
    assert r.exit_code == 2, r.output
    assert message in " ".join(r.stderr.split())


@pytest.mark.parametrize("integrator", ["rk4", "adaptive"])
def test_exploding_motion_fails_cleanly_with_exit_3(tmp_path, integrator):
    """b = 1e6 on the five-bar: the first steps leave every domain; no traceback, no hang."""
    r = run("track", "five_bar_paper", "--duration", "2", "--b", "1e6", "--integrator",
            integrator, "--out", tmp_path)  # fmt: skip
    assert r.exit_code == 3 and "tracking failed" in r.stderr
    assert json.loads((tmp_path / "summary.json").read_text())["status"] == "failed"


def test_plot_on_an_equation_spec_makes_the_figures_that_apply(tmp_path):
    r = run("track", EQ_EXAMPLE, "--duration", "1", "--plot", "--out", tmp_path)
    assert r.exit_code == 0, r.output
    assert (tmp_path / "histories.png").exists() and (tmp_path / "errors.png").exists()
    assert not (tmp_path / "frames.png").exists()  # no leg geometry to draw
