"""Sweep files: validation naming the field, the Cartesian product, reproducible draws, exact
values through ``--set``."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from sccli.cli import app
from sccli.spec import SpecError, parse_angle
from sccli.spec.overrides import parse_assignment
from sccli.sweep.cases import Cases, assignment, yaml_text
from sccli.sweep.spec import Variable, load_sweep

runner = CliRunner()


def write(tmp_path, doc, name="sweep.yaml"):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else yaml.safe_dump(doc, sort_keys=False))
    return path


BAD = [
    ({"vary": {"path.angle": [1]}}, "scenario: missing required field"),
    ({"scenario": "five_bar_paper"}, "vary: missing required field"),
    ({"scenario": "five_bar_paper", "vary": {}}, "vary: expected at least one varied key"),
    ({"scenario": "nope", "vary": {"path.angle": [1]}}, "scenario: unknown scenario 'nope'"),
    ({"scenario": "x.yaml", "vary": {"path.angle": [1]}}, "scenario: no such scenario file"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": 3}}, "vary.path.angle: expected a grid"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": []}}, "vary.path.angle: expected a non"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": {"from": 0, "to": 1}}},
     "vary.path.angle.num: missing required field"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": {"from": 0, "to": 1, "num": 0}}},
     "vary.path.angle.num: expected an integer >= 1"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": {"from": "x", "to": 1, "num": 2}}},
     "vary.path.angle.from: expected a number or an angle"),
    ({"scenario": "five_bar_paper", "vary": {"path.angle": {"from": 0, "to": 1, "step": 2}}},
     "vary.path.angle.step: unknown field"),
    ({"scenario": "five_bar_paper", "vary": {"a": {"uniform": [1, 2]}}},
     "random variables (uniform:) need 'samples: N'"),
    ({"scenario": "five_bar_paper", "vary": {"a": {"uniform": [2, 1]}}, "samples": 3},
     "vary.a.uniform: low (2) must not be above high (1)"),
    ({"scenario": "five_bar_paper", "vary": {"a": [1]}, "samples": 3},
     "samples: 'samples' counts random draws, but no variable is random"),
    ({"scenario": "five_bar_paper", "vary": {"a": [1]}, "run": "map"},
     "run: expected one of classify, track"),
    ({"scenario": "five_bar_paper", "vary": {"a": [1]}, "seeds": 1}, "seeds: unknown field"),
    ({"scenario": "five_bar_paper", "vary": {"a": {"from": 0, "to": 1, "num": 10**8}}},
     "vary.a.num: expected at most"),
]  # fmt: skip


@pytest.mark.parametrize(("doc", "message"), BAD, ids=[m for _, m in BAD])
def test_bad_sweep_files_exit_2_naming_the_field(tmp_path, doc, message):
    path = write(tmp_path, doc)
    r = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert r.exit_code == 2, r.output
    assert f"{path}: " in r.stderr and message in r.stderr.replace("\n", " ")
    assert "Traceback" not in r.output
    assert not (tmp_path / "out").exists()  # refused before any work


def test_a_key_the_scenario_does_not_have_is_refused_before_work(tmp_path):
    path = write(tmp_path, {"scenario": "five_bar_paper", "vary": {"path.angel": [1, 2]}})
    r = runner.invoke(app, ["sweep", str(path), "--out", str(tmp_path / "out")])
    assert r.exit_code == 2
    assert "vary:" in r.stderr and "path.angel: unknown field" in r.stderr.replace("\n", " ")
    assert not (tmp_path / "out").exists()


def test_a_set_that_breaks_every_case_is_refused_before_work(tmp_path):
    path = write(tmp_path, {"scenario": "five_bar_paper", "vary": {"path.angle": [1, 2]}})
    r = runner.invoke(app, ["sweep", str(path), "--set", "classify.tol=-1",
                            "--out", str(tmp_path / "out")])  # fmt: skip
    assert r.exit_code == 2 and "every case is invalid" in r.stderr
    assert "classify.tol: expected a positive number" in r.stderr.replace("\n", " ")


def test_bad_yaml_names_the_line(tmp_path):
    path = write(tmp_path, "scenario: five_bar_paper\nvary: [\n")
    r = runner.invoke(app, ["sweep", str(path)])
    assert r.exit_code == 2 and f"{path}:3" in r.stderr


def test_the_product_is_the_cartesian_product_last_key_fastest(tmp_path):
    doc = {"scenario": "five_bar_paper",
           "vary": {"path.angle": {"from": "0deg", "to": "90deg", "num": 3},
                    "path.start.1": [-1.8, -1.5], "start.theta": [[0.1, 0.2], "keep"]}}  # fmt: skip
    spec = load_sweep(write(tmp_path, doc))
    cases = Cases(spec)
    expected = list(itertools.product([0.0, 45.0, 90.0], [-1.8, -1.5], [[0.1, 0.2], "keep"]))
    assert len(cases) == spec.size == 12
    assert [c.values for c in cases] == [tuple(v) for v in expected]
    assert spec.columns == ["path.angle_deg", "path.start.1", "start.theta"]
    assert cases[5].sets == ("path.angle=45.0deg", "path.start.1=-1.8", "start.theta=keep")
    assert cases[0].sets[2] == "start.theta=[0.1, 0.2]"


def test_random_draws_are_reproducible_in_bounds_and_cross_the_grid(tmp_path):
    doc = {"scenario": "five_bar_paper", "samples": 50, "seed": 7,
           "vary": {"path.start.1": [-1.8, -1.5], "mechanism.legs.0.rod": {"uniform": [1.0, 1.3]},
                    "mechanism.legs.1.rod": {"uniform": [1.1, 1.2]}}}  # fmt: skip
    path = write(tmp_path, doc)
    a, b = Cases(load_sweep(path)), Cases(load_sweep(path))
    assert len(a) == 100
    assert [c.values for c in a] == [c.values for c in b]
    rods = np.array([c.values[1:] for c in a])
    assert (rods[:, 0] >= 1.0).all() and (rods[:, 0] < 1.3).all()
    assert (rods[:, 1] >= 1.1).all() and (rods[:, 1] < 1.2).all()
    # the draws are numpy's default generator with the seed, in the file's order
    rng = np.random.default_rng(7)
    first, second = rng.uniform(1.0, 1.3, 50), rng.uniform(1.1, 1.2, 50)
    assert rods[:50, 0].tolist() == first.tolist() and rods[50:, 1].tolist() == second.tolist()
    assert [c.values[0] for c in a] == [-1.8] * 50 + [-1.5] * 50
    doc["seed"] = 8
    other = Cases(load_sweep(write(tmp_path, doc, "other.yaml")))
    assert [c.values for c in other] != [c.values for c in a]


def test_a_scenario_file_is_found_beside_the_sweep_file(tmp_path):
    (tmp_path / "sub").mkdir()
    write(tmp_path / "sub", {"name": "x"}, "scen.yaml")
    spec = load_sweep(write(tmp_path / "sub", {"scenario": "scen.yaml", "vary": {"a": [1]}}))
    assert spec.scenario == str(tmp_path / "sub" / "scen.yaml")


def test_sweep_set_overrides_the_sweep_file(tmp_path):
    doc = {"scenario": "five_bar_paper", "vary": {"path.angle": {"from": 0, "to": 1, "num": 11}}}
    spec = load_sweep(write(tmp_path, doc), overrides=["vary.path.angle.num=3"])
    assert spec.variables[0].values == (0.0, 0.5, 1.0)
    with pytest.raises(SpecError, match="--sweep-set 'vary.path.angle.num': expected key=value"):
        load_sweep(write(tmp_path, doc), overrides=["vary.path.angle.num"])
    with pytest.raises(SpecError, match="vary.path.angle.num: expected an integer"):
        load_sweep(write(tmp_path, doc), overrides=["vary.path.angle.num.x=3"])


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_numbers_go_through_set_exactly(x):
    _, value = parse_assignment(f"k={yaml_text(x)}")
    assert value == x and isinstance(value, float)


@given(st.floats(min_value=-1e5, max_value=1e5, allow_nan=False))
def test_degrees_go_through_set_as_the_angle_parser_reads_them(x):
    text = assignment(Variable("k", "grid", "deg", (x,)), x)
    assert parse_angle(text.split("=", 1)[1]) == math.radians(x)
