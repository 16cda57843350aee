"""The command line: help, version, show, overrides and every bad-input case."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from sccli import __version__
from sccli.cli import app
from sccli.spec.library import library_path
from sccli.spec.scenario import SCENARIO_DIR

runner = CliRunner()

SCENARIO = """\
name: t
mechanism: five_bar_paper
path: {type: line, start: [0.0, -1.5], angle: 135deg}
start: {theta: [-90deg, -90deg]}
"""


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def write(tmp_path: Path, text: str, name="s.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


def test_help_explains_and_lists_commands():
    r = run("--help")
    assert r.exit_code == 0
    assert "singularit" in r.output and "singularity-consistent" in r.output
    for command in ("show", "scenarios", "mechanisms"):
        assert command in r.output


def test_version():
    r = run("--version")
    assert r.exit_code == 0 and __version__ in r.output


def test_show_table_names_the_start_class():
    r = run("show", "five_bar_paper")
    assert r.exit_code == 0, r.output
    assert "regular" in r.output and "-0.0022" in r.output


def test_show_json_matches_the_model(paper_five_bar, paper_line):
    r = run("show", "five_bar_paper", "--format", "json")
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["schema"] == "sccli.show/1"
    np.testing.assert_allclose(data["eta"], [-0.0022, -0.0022], atol=1e-15)
    J = np.array(data["jacobian"])
    np.testing.assert_allclose(J @ np.array(data["nu"]), 0.0, atol=1e-14)
    assert data["classification"]["kind"] == "regular"


def test_set_overrides_any_field():
    r = run(
        "show",
        "five_bar_paper",
        "-f",
        "json",
        "--set",
        "path.angle=90deg",
        "--set",
        "start.theta=[-1.5,-1.6]",
        "--set",
        "mechanism.legs.0.rod=1.2",
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["theta"] == [-1.5, -1.6]
    b1 = np.array([1 + np.cos(-1.5), np.sin(-1.5)])
    expected = 0.5 * (np.sum((np.array([0.0, -1.5]) - b1) ** 2) - 1.2**2)
    assert data["eta"][0] == pytest.approx(expected, abs=1e-15)
    # j_s = r . (0, 1) for a vertical line
    assert data["jacobian"][0][0] == pytest.approx(-1.5 - np.sin(-1.5), abs=1e-14)


def test_start_from_working_modes_lands_on_the_manifold():
    r = run("show", "five_bar_paper", "-f", "json", "--set", "start={modes: [-1, 1]}")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert max(map(abs, data["eta"])) < 1e-12 and data["modes"] == [-1, 1]


SCENARIOS = ", ".join(sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml")))
MECHANISMS = ", ".join(sorted(yaml.safe_load(library_path().read_text())))

BAD = [
    ("unknown scenario", ["show", "no_such_scenario"], f"built-in scenarios: {SCENARIOS}"),
    (
        "unknown mechanism",
        ["show", "five_bar_paper", "--set", "mechanism=delta9"],
        f"unknown mechanism 'delta9'; known: {MECHANISMS}",
    ),
    (
        "mistyped value",
        ["show", "five_bar_paper", "--set", "path.angle=abc"],
        "path.angle: expected a number or an angle",
    ),
    (
        "unknown field",
        ["show", "five_bar_paper", "--set", "path.angel=1"],
        "path.angel: unknown field",
    ),
    (
        "missing field",
        ["show", "five_bar_paper", "--set", "path={type: line, angle: 1}"],
        "path.start: missing required field",
    ),
    (
        "infinite length",
        ["show", "five_bar_paper", "--set", "mechanism.legs.1.rod=.inf"],
        "mechanism.legs[1].rod: expected a finite number",
    ),
    (
        "negative length",
        ["show", "five_bar_paper", "--set", "mechanism.legs.0.arm=-1"],
        "mechanism.legs[0].arm: expected a positive number",
    ),
    (
        "zero length",
        ["show", "five_bar_paper", "--set", "mechanism.legs.0.arm=0"],
        "mechanism.legs[0].arm: expected a positive number",
    ),
    (
        "wrong theta size",
        ["show", "five_bar_paper", "--set", "start.theta=[1]"],
        "start.theta: expected 2 values, got 1",
    ),
    (
        "unreachable start",
        ["show", "five_bar_paper", "--set", "start={modes: [1, 1]}", "--set", "path.start=[0, -3]"],
        "chain 1 cannot reach",
    ),
    ("bad --set", ["show", "five_bar_paper", "--set", "path.angle"], "expected key=value"),
    (
        "empty s_range",
        ["show", "five_bar_paper", "--set", "path.s_range=[1, 1]"],
        "path.s_range: empty range",
    ),
    ("bad format", ["show", "five_bar_paper", "--format", "xml"], "--format"),
]


@pytest.mark.parametrize("case,args,message", BAD, ids=[b[0] for b in BAD])
def test_bad_input_exits_2_with_one_message(case, args, message):
    r = run(*args)
    assert r.exit_code == 2, r.output
    assert message in " ".join(r.stderr.split()), r.stderr
    assert "Traceback" not in r.output + r.stderr


def test_yaml_syntax_error_gives_file_and_line(tmp_path):
    f = write(tmp_path, SCENARIO + "run: {duration: [1, 2\n")
    r = run("show", f)
    assert r.exit_code == 2
    assert f"{f}:6:" in r.stderr and "YAML syntax error" in r.stderr


def test_yaml_is_loaded_safely(tmp_path):
    f = write(tmp_path, SCENARIO + "extra: !!python/object/apply:os.system ['touch pwned']\n")
    r = run("show", f)
    assert r.exit_code == 2 and not (tmp_path / "pwned").exists()


def test_inline_mechanism_and_file_scenario(tmp_path):
    text = SCENARIO.replace(
        "mechanism: five_bar_paper",
        "mechanism:\n  type: planar_rotary_rod\n  platform: point2\n  legs:\n"
        "    - {base: [1.0, 0.0], arm: 1.0, rod: 1.12}\n"
        "    - {base: [-1.0, 0.0], arm: 1.0, rod: 1.12}",
    )
    r = run("show", write(tmp_path, text), "-f", "json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["eta"] == pytest.approx([-0.0022, -0.0022], abs=1e-15)


def test_leg_count_must_match_platform(tmp_path):
    text = SCENARIO.replace(
        "mechanism: five_bar_paper",
        "mechanism: {type: planar_rotary_rod, platform: point2, legs: "
        "[{base: [1, 0], arm: 1, rod: 1.12}]}",
    )
    r = run("show", write(tmp_path, text))
    assert r.exit_code == 2 and "mechanism.legs: 1 legs given" in r.stderr


def test_missing_file():
    r = run("show", "does/not/exist.yaml")
    assert r.exit_code == 2 and "no such scenario file" in r.stderr


def test_listings():
    assert "five_bar_paper" in run("scenarios").output
    assert "planar_rotary_rod" in run("mechanisms").output
    r = run("scenarios", "five_bar_paper")
    assert r.exit_code == 0 and "135deg" in r.output


def test_installed_command_in_a_subprocess():
    scp = Path(sys.executable).with_name("scp")
    assert scp.exists(), "install the package (pip install -e .) so that scp is on this venv"
    r = subprocess.run(
        [scp, "show", "five_bar_paper", "-f", "json"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["scenario"] == "five_bar_paper"
    r = subprocess.run(
        [sys.executable, "-m", "sccli", "show", "nope"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and "unknown scenario" in r.stderr and "Traceback" not in r.stderr


def test_atomic_write_leaves_no_partial_file_and_usual_permissions(tmp_path, monkeypatch):
    from sccli.report.files import write_atomic

    target = tmp_path / "out" / "a.csv"
    write_atomic(target, "t,s\n0,0\n")
    assert target.read_text() == "t,s\n0,0\n"
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr("sccli.report.files.os.replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(tmp_path / "out" / "b.csv", "t,s\n")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.csv"]
