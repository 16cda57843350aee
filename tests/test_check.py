"""``scp check``: many scenarios in one process, one line each, exit codes 0/1/2/3, and a
JUnit XML report read back with junitparser (a JUnit consumer's parser)."""

from __future__ import annotations

from pathlib import Path

import junitparser
import pytest
import yaml
from typer.testing import CliRunner

import sccli
from sccli.cli import app
from sccli.spec.scenario import SCENARIO_DIR

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


def scenario(folder: Path, name: str, base: str, **run) -> Path:
    """A copy of a shipped scenario with a shorter run."""
    source = SCENARIO_DIR / f"{base}.yaml" if "/" not in base else ROOT / base
    document = yaml.safe_load(source.read_text())
    document["name"] = name
    document.setdefault("run", {}).update(run)
    path = folder / f"{name}.yaml"
    folder.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(document))
    return path


def check(*args):
    return runner.invoke(app, ["check", *map(str, args)])


def test_fail_on_over_a_folder_one_line_each(tmp_path):
    scenario(tmp_path, "a_paper", "five_bar_paper")
    scenario(tmp_path / "sub", "b_bifurcation", "examples/five_bar_bifurcation.yaml")
    result = check(tmp_path, "--fail-on", "S3,S4")
    assert result.exit_code == 1
    assert result.stdout.splitlines() == [
        f"PASS  {tmp_path}/a_paper.yaml: 7 events: S1 x4, P x2, near-S2 x1; Type B: 0"
        " (trace closed); no S3,S4 event",
        f"FAIL  {tmp_path}/sub/b_bifurcation.yaml: --fail-on S3,S4: found S4 at s = 0.733488",
    ]
    assert result.stderr == "1 of 2 scenario(s) passed\n"
    quiet = check(tmp_path, "--fail-on", "S3,S4", "-q")
    assert quiet.stdout.splitlines() == result.stdout.splitlines()[1:]


def test_all_pass_exits_0(tmp_path):
    result = check("five_bar_paper", "delta_line", "--fail-on", "B")
    assert result.exit_code == 0
    assert [line.split(":")[0] for line in result.stdout.splitlines()] == [
        "PASS  five_bar_paper",
        "PASS  delta_line",
    ]
    assert result.stderr == "2 of 2 scenario(s) passed\n"


def test_max_error_tracks_and_judges(tmp_path):
    good = scenario(tmp_path, "good", "five_bar_paper", duration=4.0)
    loose = scenario(tmp_path, "loose", "five_bar_paper", duration=4.0, gain=0.5, transient=1.0)
    result = check(good, loose, "--max-error", "1e-6")
    assert result.exit_code == 1
    first, second = result.stdout.splitlines()
    assert first.startswith(f"PASS  {good}: 7 events: S1 x4, P x2, near-S2 x1; Type B: 0 (trace")
    error = sccli.track(good).max_eta_after_transient  # transient: half the 4 s run
    assert first.endswith(f"; tracked 4 s: completed; max |eta| after 2 s = {error:.3g} <= 1e-06")
    error = sccli.track(loose).max_eta_after_transient
    assert error > 1e-6
    assert second == f"FAIL  {loose}: max |eta| after 1 s = {error:.3g} > --max-error 1e-06"


def test_bad_input_is_reported_and_the_rest_still_checked(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("mechanism: five_bar_paper\npath: {start: [0, -1.5], angle: 135deg}\nrun: 3\n")
    result = check(bad, "five_bar_paper", "--fail-on", "S4")
    assert result.exit_code == 2
    assert result.stdout.splitlines()[0] == f"ERROR {bad}: {bad}: run: expected a mapping, got 3"
    assert result.stdout.splitlines()[1].startswith("PASS  five_bar_paper: ")


def test_a_run_that_cannot_complete_exits_3(tmp_path):
    stall = scenario(tmp_path, "stall", "examples/five_bar_bifurcation.yaml", duration=3.0, b=-1)
    result = check(stall, "--max-error", "1e-6")
    assert result.exit_code == 3
    assert result.stdout.startswith(f"ERROR {stall}: tracked 3 s: stalled: stalled at a Type B")
    assert result.stdout.endswith("; --max-error not judged: the run did not complete\n")


@pytest.mark.parametrize(
    "args, message",
    [
        (["five_bar_paper", "--fail-on", "S5"], "--fail-on: unknown kind 'S5'"),
        (["five_bar_paper", "--max-error", "0"], "--max-error: expected a positive number, got 0"),
        (["{empty}"], "{empty}: no scenario files (*.yaml, *.yml) in this folder"),
    ],
)
def test_bad_options_exit_2_before_any_run(tmp_path, args, message):
    empty = tmp_path / "empty"
    empty.mkdir()
    args = [a.replace("{empty}", str(empty)) for a in args]
    result = check(*args)
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr.startswith(f"error: {message.replace('{empty}', str(empty))}")


def test_junit_report_read_by_junitparser(tmp_path):
    ok = scenario(tmp_path, "ok", "five_bar_paper", duration=4.0)
    fork = scenario(tmp_path, "fork", "examples/five_bar_bifurcation.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("mechanism: nope\npath: {start: [0, 0], angle: 0}\n")
    report = tmp_path / "out" / "check.xml"
    result = check(ok, fork, bad, "--fail-on", "S3,S4", "--junit", report)
    assert result.exit_code == 2
    assert result.stderr.splitlines()[0] == f"wrote {report}"
    xml = junitparser.JUnitXml.fromfile(str(report))
    (suite,) = list(xml)
    assert (suite.name, suite.tests, suite.failures, suite.errors) == ("scp check", 5, 1, 1)
    cases = [(c.classname, c.name, type(c.result[0]).__name__ if c.result else "pass")
             for c in suite]  # fmt: skip
    assert cases == [
        ("ok", "classify", "pass"),
        ("ok", "fail-on S3,S4", "pass"),
        ("fork", "classify", "pass"),
        ("fork", "fail-on S3,S4", "Failure"),
        ("bad", "load", "Error"),
    ]
    failure = list(suite)[3].result[0]
    assert failure.message == "--fail-on S3,S4: found S4 at s = 0.733488"
    assert list(suite)[4].result[0].message.startswith(f"{bad}: mechanism: unknown mechanism")
    assert all(case.time >= 0 for case in suite)


def test_verbose_gives_every_gate_reason():
    result = check("examples/five_bar_bifurcation.yaml", "--fail-on", "S4", "-v")
    assert result.exit_code == 1
    assert result.stdout == (
        "FAIL  examples/five_bar_bifurcation.yaml: 5 events: S1 x1, S4 x1, P x3; Type B: 1 (trace"
        " stalled); --fail-on S4: found S4 at s = 0.733488\n"
    )
