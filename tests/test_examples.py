"""The example scenario files work as their comments say."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
runner = CliRunner()


SWEEPS = sorted(EXAMPLES.glob("sweep_*.yaml"))


@pytest.mark.parametrize(
    "path", sorted(set(EXAMPLES.glob("*.yaml")) - set(SWEEPS)), ids=lambda p: p.stem
)
def test_every_example_loads(path):
    r = runner.invoke(app, ["show", str(path)])
    assert r.exit_code == 0, r.output


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.stem)
def test_every_sweep_example_checks(path):
    r = runner.invoke(app, ["sweep", str(path), "--dry-run"])
    assert r.exit_code == 0 and " cases of " in r.stdout, r.output


def test_bifurcation_example_is_refused_by_a_ci_gate():
    path = EXAMPLES / "five_bar_bifurcation.yaml"
    r = runner.invoke(app, ["classify", str(path), "--fail-on", "B", "-f", "json"])
    assert r.exit_code == 1 and "found 1 event(s): S4" in r.stderr
    s4 = [e for e in json.loads(r.stdout)["events"] if e["kind"] == "S4"]
    # independently: the point at distance l + m = 2.12 from both bases (+-1, 0)
    target = np.array([0.0, -np.sqrt(2.12**2 - 1.0)])
    assert len(s4) == 1 and s4[0]["s"] == pytest.approx(np.hypot(0.3, target[1] + 1.2), abs=1e-9)


def test_a_path_just_beside_the_s4_point_reports_near_s4():
    """Rounding the direction moves the line ~4e-7 m off the double extension: chain 1
    still reaches full extension (S1), chain 2 comes within a hair of it (near-S4)."""
    path = EXAMPLES / "five_bar_bifurcation.yaml"
    r = runner.invoke(
        app, ["classify", str(path), "-f", "json", "--set", "path.direction=[-0.3, -0.669331]"]
    )
    assert r.exit_code == 0
    events = json.loads(r.stdout)["events"]
    near = [e for e in events if e["label"] == "near-S4"]
    s1 = [e for e in events if e["kind"] == "S1" and e["chains"] == [1]]
    assert near and all(e["chains"] == [1, 2] and e["measure"] < 1e-2 for e in near)
    assert s1 and all(abs(e["s"] - near[0]["s"]) < 1e-6 for e in s1)
    assert not [e for e in events if e["kind"] == "S4" and not e["near"]]


@pytest.mark.parametrize(
    "stem, kind",
    [
        ("five_bar_s4_branches", "S4"),
        ("five_bar_s3_branches", "S3"),
        ("delta_s3_branches", "S3"),
        ("delta_s4_branches", "S4"),
    ],
)
def test_branch_examples_cross_and_are_passed(stem, kind, tmp_path):
    path = EXAMPLES / f"{stem}.yaml"
    r = runner.invoke(app, ["classify", str(path), "--branches", "-f", "json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    points = [n["structure"] for n in doc["branches"]["nodes"] if n["kind"] == "type_b"]
    assert points and all(p["kind"] == "crossing" and p["branches"] >= 2 for p in points)
    assert kind in {p["class"] for p in points}
    r = runner.invoke(app, ["track", str(path), "--out", str(tmp_path), "-f", "json"])
    assert r.exit_code == 0, r.output
    (p,) = json.loads(r.stdout)["branch_passages"]
    assert p["kind"] == kind and p["max_eta_after"] < 1e-9
    if stem == "delta_s4_branches":  # symmetric: three half-branches turn equally little
        assert "not unique" in p["note"] and "lowest-numbered" in p["note"]
        # the continuation flips all three modes; a turn onto any other branch flips two
        flips = sum(a != b for a, b in zip(p["modes_before"], p["modes_after"], strict=True))
        assert flips == 2
