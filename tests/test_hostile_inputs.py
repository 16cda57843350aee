"""Hostile input: every case gets a clear answer (exit 0-3), never a traceback or a hang,
an exit 2 names what is wrong, and no file lands outside the output folder.

Two parts: the reproducers of the classes found by a campaign of 2,601 hostile cases (one
test each, before the fix each of them failed), then property-based cases from the
generator in ``tests/hostile_cases.py`` (the same one ``scripts/hostile_campaign.py``
runs by the thousand), derandomised so CI draws the same cases every time.
"""

from __future__ import annotations

import os
import tempfile
import time
import traceback
from pathlib import Path

import hostile_cases as hc
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from sccli.cli import app

runner = CliRunner()
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
#: Seconds one case may take in-process (a run is 0.2 s of simulated time).
CASE_BUDGET = 30.0


def run_case(case: hc.Case) -> tuple[hc.Outcome, list[str]]:
    """Run ``case`` in-process in a fresh sandbox; returns its outcome and its problems."""
    with tempfile.TemporaryDirectory() as tmp:
        sandbox = Path(tmp)
        cwd = hc.prepare(case, sandbox)
        before = hc.snapshot(sandbox)
        old = os.getcwd()
        os.chdir(cwd)
        start = time.perf_counter()
        try:
            r = runner.invoke(app, case.args)
        finally:
            os.chdir(old)
        seconds = time.perf_counter() - start
        after = hc.snapshot(sandbox)
    stderr = r.stderr
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        stderr += "Traceback (most recent call last):\n" + "".join(
            traceback.format_exception(r.exception)
        )
    outcome = hc.Outcome(r.exit_code, r.stdout, stderr, seconds)
    problems = hc.judge(case, outcome, before, after)
    if seconds > CASE_BUDGET:
        problems.append(f"took {seconds:.1f} s (budget {CASE_BUDGET:g} s)")
    return outcome, problems


def cli(args, files=None, expect=(2,), outputs=("scp-out",)) -> hc.Outcome:
    """Run one hand-written case; it must be answered well, with an exit code in ``expect``."""
    case = hc.Case("reproducer", [str(a) for a in args], files or {}, frozenset(expect),
                   list(outputs), "")  # fmt: skip
    outcome, problems = run_case(case)
    assert not problems, (problems, outcome.stderr[-2000:])
    return outcome


def message(outcome: hc.Outcome) -> str:
    return " ".join(outcome.stderr.split())


SCENARIO = (
    "name: x\nmechanism: five_bar_paper\npath: {type: line, start: [0.0, -1.5], angle: 135deg}\n"
)


# -- reproducers: tracebacks ----------------------------------------------------------


def test_deeply_nested_yaml_is_refused_with_its_line():
    deep = "[" * 1200 + "]" * 1200
    o = cli(["show", "case.yaml"], {"case.yaml": SCENARIO + f"description: {deep}\n"})
    assert "case.yaml:4:" in o.stderr and "nested deeper than 100 levels" in message(o)


def test_deeply_nested_set_value_is_refused_naming_the_set():
    o = cli(["show", "five_bar_paper", "--set", "path.start=" + "[" * 1200 + "]" * 1200])
    assert "--set 'path.start=[[[" in o.stderr and "nested deeper than" in message(o)


@pytest.mark.parametrize("value", ["99999999999", "1" + "0" * 400, "1" + "0" * 5000])
def test_huge_integers_are_refused_as_numbers(value):
    o = cli(["show", "five_bar_paper", "--set", f"path.start.0={value}"])
    assert "path.start[0]" in o.stderr


def test_an_output_file_that_is_a_folder_is_refused_before_computing():
    o = cli(["classify", "five_bar_paper", "--out", "res"], {"res/events.csv": None})
    assert "--out: cannot write to res: res/events.csv is a folder" in message(o)


def test_an_unwritable_output_fails_with_exit_3_naming_the_folder(monkeypatch):
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr("sccli.report.files.write_set", refuse)
    o = cli(["classify", "five_bar_paper", "--max-arc", "1", "--out", "res"], expect=(3,),
            outputs=["res"])  # fmt: skip
    assert "cannot write to res: Permission denied" in message(o)


@pytest.mark.parametrize("arg", ["x" * 300, "x" * 300 + ".yaml"])
def test_a_scenario_name_beyond_the_file_name_limit_is_named(arg):
    o = cli(["show", arg])
    assert "SCENARIO 'xxx" in o.stderr and "File name too long" in message(o)


def test_a_map_argument_beyond_the_file_name_limit_is_named():
    """Found by the final campaign (seed 7777) after merging main's SCENARIO_OR_MECHANISM."""
    o = cli(["map", "x" * 300, "-r", "20", "--out", "map.png"])
    assert "MECHANISM 'xxx" in o.stderr and "File name too long" in message(o)


def test_scp_scenarios_refuses_a_binary_file_naming_it():
    o = cli(["scenarios", "binary.yaml"], {"binary.yaml": "\udcff\udcfe\x00garbage"})
    assert "binary.yaml: not a UTF-8 text file" in o.stderr


@pytest.mark.parametrize("name,char", [("a\\ud800b", "lone surrogate"), ("a\\0b", "control")])
def test_names_with_unwritable_characters_are_refused(name, char):
    text = SCENARIO.replace("name: x", f'name: "{name}"')
    o = cli(["track", "case.yaml", "--duration", "0.2"], {"case.yaml": text})
    assert o.code == 2
    if "YAML syntax error" in o.stderr:  # libyaml refuses a lone surrogate escape itself
        assert char == "lone surrogate" and "case.yaml:1:" in o.stderr
        assert "invalid Unicode character" in o.stderr
    else:
        assert "case.yaml: name: expected printable text" in o.stderr and char in o.stderr


def test_adaptive_integrator_with_enormous_b_stops_with_exit_3():
    o = cli(["track", "five_bar_paper", "--set", "run.b=-1e300", "--integrator", "adaptive",
             "--duration", "0.2"], expect=(3,))  # fmt: skip
    assert "tracking failed: integration failed at t = 0 s" in message(o)


def test_bifurcation_example_with_enormous_b_stops_with_exit_3():
    o = cli(["track", EXAMPLES / "five_bar_bifurcation.yaml", "--set", "run.b=1e12",
             "--duration", "0.2"], expect=(3,))  # fmt: skip
    # the float loop sees the state overflow; the compiled loop (when numba is loaded in the
    # process, as after the kernel tests) meets the domain error one stage earlier
    assert "tracking failed" in o.stderr
    assert "non-finite state" in o.stderr or "math domain error" in o.stderr


def test_a_spline_waypoint_angle_of_1e20_is_refused():
    o = cli(["show", "rrr3_spline", "--set", "path.waypoints.1=[0.05, 0.03, 1e20]"])
    assert "path.waypoints[1][2]: expected a finite angle" in message(o)


def test_a_spline_step_lost_against_a_long_chord_is_refused():
    big = "--set", "path.waypoints.1=[0.05, 0.03, 1e5]"
    o = cli(["show", "rrr3_spline", *big, "--set", "path.waypoints.2=[0.05, 0.03, 1e5]"])
    assert "path.waypoints[2]" in o.stderr


def test_a_rotation_component_of_minus_1e308_is_refused():
    o = cli(["show", "hexa_paper", "--set", "path.start.3=-1.0e308"])
    assert "path.start[3]: expected a finite angle" in message(o)


POW = """name: pow
mechanism:
  type: equations
  outputs: [x, y]
  actuators: [t1, t2]
  params: {a: 1.0, l: 1.0, m: 1.12}
  constraints:
    - 0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)
    - "((y**10)**10)**3 - t2"
path: {type: line, start: [0.0, -1.5], angle: 135deg}
start: {theta: [-90deg, -90deg]}
"""


def test_an_actuator_scale_of_1e308_is_refused_as_a_length():
    """Found by the campaign (seed 2026): scale 1e308 reached a least-squares solve."""
    o = cli(["track", EXAMPLES / "five_bar_equations.yaml", "--set", "mechanism.scale=1.0e308"])
    assert "mechanism.scale: expected a length between 1e-06 and 1e+06 m" in message(o)


def test_nested_powers_that_overflow_along_the_run_stop_with_exit_3():
    o = cli(["track", "case.yaml", "--duration", "2"], {"case.yaml": POW}, expect=(3,))
    assert "non-finite state" in o.stderr


# -- reproducers: hangs -----------------------------------------------------------------


def test_twenty_nested_exp_are_answered_quickly():
    tower = "x"
    for _ in range(20):
        tower = f"exp({tower})"
    text = POW.replace('"((y**10)**10)**3 - t2"', f'"{tower} - t2"')
    start = time.perf_counter()
    o = cli(["show", "case.yaml"], {"case.yaml": text})
    assert time.perf_counter() - start < 10 and "start.theta" in o.stderr


@pytest.mark.parametrize("width,levels", [(9, 9), (2, 40)])
def test_alias_bombs_are_refused_before_they_expand(width, levels):
    parts = [f"&a0 [{', '.join(['lol'] * width)}]"]
    parts += [f"&a{k} [{', '.join([f'*a{k - 1}'] * width)}]" for k in range(1, levels)]
    text = SCENARIO + f"description: [{', '.join(parts)}]\n"
    start = time.perf_counter()
    o = cli(["show", "case.yaml"], {"case.yaml": text})
    assert time.perf_counter() - start < 5
    assert "case.yaml:4:" in o.stderr and "expands to more than 100000 values" in o.stderr


STEWART = "stewart_arc"


def _legs(points, key, n):
    return [f"mechanism.legs.{i}.{key}={points}" for i in range(n)]


@pytest.mark.parametrize(
    "scenario,sets,reason",
    [
        (STEWART, _legs("[0,0,0]", "attach", 6), "all legs attach at one platform point"),
        (STEWART, _legs("[0.3,0,0]", "base", 6), "all prismatic legs start at one base point"),
        ("rpr3_turn", _legs("[0.5,0]", "base", 3), "all prismatic legs start at one base"),
        ("rrr3_spline", _legs("[0,0]", "attach", 3), "all legs attach at one platform point"),
        ("hexa_paper", _legs("[0,0,0]", "attach", 6), "all legs attach at one platform point"),
        ("hexa_paper", _legs("{r: 0.07, angle: 0}", "attach", 6), "all legs attach at one"),
        ("five_bar_paper", _legs("1e-9", "arm", 2), "expected a length between 1e-06"),
        ("stewart_arc", ["mechanism.legs.1.base={r: 0.5, angle: -15deg}",
                         "mechanism.legs.1.attach={r: 0.3, angle: -45deg}"],
         "legs 1 and 2 have the same base and attachment"),
    ],
)  # fmt: skip
def test_degenerate_geometry_is_refused_before_computing(scenario, sets, reason, monkeypatch):
    monkeypatch.setattr("sccli.motion.track.track", _must_not_run)
    args = ["track", scenario]
    for s in sets:
        args += ["--set", s]
    o = cli(args)
    assert "mechanism.legs" in o.stderr and reason in message(o)


def _must_not_run(*args, **kwargs):
    raise AssertionError("computed although the geometry was refused")


@pytest.mark.parametrize(
    "axis,unit",
    [('[0, 0, "1e308"]', (0, 0, 1)), ("[1.0e308, 1.0e308, 0]", (0.5**0.5, 0.5**0.5, 0))],
)
def test_a_rotation_axis_of_1e308_is_normalised_without_overflow(axis, unit):
    """``|axis|`` overflows for (1e308, 1e308, 0); scaled first, the axis is still the unit
    vector along it (not the zero vector of ``v / inf``)."""
    import numpy as np

    from sccli.spec import load_scenario

    start = time.perf_counter()
    cli(["show", "stewart_arc", "--set", f"path.orientation.axis={axis}"], expect=(0,))
    assert time.perf_counter() - start < 10
    omega = load_scenario("stewart_arc", [f"path.orientation.axis={axis}"]).path.orientation.omega
    assert np.allclose(omega, unit, atol=1e-15)  # rate 1 rad per unit s about the unit axis


def test_an_empty_integrator_is_refused_or_the_default():
    o = cli(["track", "case.yaml"],
            {"case.yaml": SCENARIO + "run: {integrator: '', duration: 0.2}\n"})  # fmt: skip
    assert "case.yaml: run.integrator: expected one of adaptive, rk4, got ''" in message(o)
    cli(["track", "five_bar_paper", "--integrator", "", "--duration", "0.2"], expect=(0,))


# -- reproducers: output paths and messages ---------------------------------------------


@pytest.mark.parametrize(
    "name,folder",
    [("..", "scenario"), ("../x", "_x"), ("{outside}/abs", None), ("", "scenario"),
     ("-rf", "rf"), ("a/b", "a_b"), ("[/]", "scenario")],
)  # fmt: skip
def test_a_scenario_name_never_chooses_where_files_go(name, folder):
    text = SCENARIO.replace("name: x", f"name: '{name.replace('{outside}', 'OUTSIDE')}'")
    o = cli(["track", "case.yaml", "--duration", "0.2"], {"case.yaml": text}, expect=(0,))
    written = o.stderr.split("wrote ")[-1].split(",")[0].strip()
    parts = Path(written).parts
    assert parts[0] == "scp-out" and len(parts) == 3 and parts[2] == "trajectory.csv"
    assert folder is None or parts[1] == folder


@pytest.mark.parametrize("out", ["", "-"])
def test_out_empty_or_dash_is_refused(out):
    o = cli(["track", "five_bar_paper", "--out", out])
    assert "Invalid value for '--out'" in o.stderr


@pytest.mark.parametrize(
    "arg,reason",
    [("*.yaml", "a pattern is not expanded"), (".", "is a folder, not a scenario file"),
     ("", "expected a scenario file or a built-in name")],
)  # fmt: skip
def test_a_glob_or_folder_scenario_argument_is_named(arg, reason):
    o = cli(["show", arg])
    assert {".": "SCENARIO '.'", "": "SCENARIO:"}.get(arg, f"{arg}: ") in o.stderr
    assert reason in message(o)


@pytest.mark.parametrize(
    "block", ["run: {duration: .nan}", "classify: {direction: sideways}", "run: {b: 0}",
              "classify: {tol: -1}", "run: {gain: [1, 2, 3]}", "classify: {max_arc: .inf}",
              "start: {s: .nan}", "start: {modes: [1, 1, 1]}", "description: [1]",
              "name: 5", "path: {type: line, start: [0, -1.5], angle: 135deg, s_range: [1, 0]}",
              "mechanism: {type: prismatic, platform: point2, legs: [{base: [0, 0]}]}"],
)  # fmt: skip
def test_show_validates_every_block(block):
    """``show`` uses only the mechanism, path and start, yet refuses a bad block of any kind:
    a file is valid or not whatever the command."""
    key = block.split(":")[0]
    text = "\n".join(line for line in SCENARIO.splitlines() if not line.startswith(key + ":"))
    o = cli(["show", "case.yaml"], {"case.yaml": text + "\n" + block + "\n"})
    assert f"case.yaml: {key}" in o.stderr


def test_rich_markup_in_an_output_path_is_printed_as_text():
    o = cli(["track", "five_bar_paper", "--duration", "0.2", "--out", "[/]x"], expect=(0,),
            outputs=["[/]x"])  # fmt: skip
    assert "wrote [/]x/trajectory.csv" in o.stderr


# -- property-based: the generator -------------------------------------------------------

#: Cases per class: at least 500 in all.
PER_CLASS = -(-505 // len(hc.CLASSES))


class HypothesisDraw:
    def __init__(self, data):
        self.data = data

    def choice(self, options):
        return self.data.draw(st.sampled_from(list(options)))

    def integer(self, lo, hi):
        return self.data.draw(st.integers(lo, hi))


@pytest.mark.parametrize("kind", hc.CLASSES)
@settings(max_examples=PER_CLASS, derandomize=True, deadline=None, database=None,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(data=st.data())
def test_hostile_cases_are_answered(kind, data):
    case = hc.make_case(HypothesisDraw(data), kind)
    outcome, problems = run_case(case)
    assert not problems, (case.describe(), problems, outcome.stderr[-1500:])
