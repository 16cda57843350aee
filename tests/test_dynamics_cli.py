"""``scp track --dynamics``: torque columns, the summary block, ``--max-torque``, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from sccli.cli import app
from sccli.spec.library import library_entry

runner = CliRunner()
#: Far enough to pass the paper run's two platform singularities (t = 4.87 s and 6.13 s).
SEVEN = ["--duration", "7"]


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def read_csv(path):
    head = path.read_text().splitlines()[0].split(",")
    return head, np.loadtxt(path, delimiter=",", skiprows=1)


def test_dynamics_adds_torque_and_power_columns_and_a_summary_block(tmp_path):
    r = run("track", "five_bar_paper", *SEVEN, "--dynamics", "--plot", "--out", tmp_path)
    assert r.exit_code == 0, r.output
    head, data = read_csv(tmp_path / "trajectory.csv")
    assert head[-4:] == ["tau_1", "tau_2", "power_1", "power_2"]
    col = {name: data[:, i] for i, name in enumerate(head)}
    for i in (1, 2):  # power is torque times joint speed, sample by sample
        assert np.allclose(col[f"power_{i}"], col[f"tau_{i}"] * col[f"thetadot_{i}"], rtol=1e-12)
    summary = json.loads((tmp_path / "summary.json").read_text())
    dyn = summary["dynamics"]
    assert dyn["unit"] == "N m" and len(dyn["peak"]) == len(dyn["rms"]) == 2
    for p in dyn["peak"]:  # the peak is the column's largest |tau|, at its time
        k = int(np.argmax(np.abs(col[f"tau_{p['actuator']}"])))
        assert p["value"] == pytest.approx(col[f"tau_{p['actuator']}"][k], rel=1e-14)  # %.15g
        assert p["t"] == pytest.approx(col["t"][k])
        assert p["event"] == "P"
    labels = [e["label"] for e in dyn["events"]]
    assert labels.count("P") == 2 and labels.count("S1") == 2
    assert all(e["feasible"] == (e["label"] != "P") for e in dyn["events"])
    assert dyn["energy_balance"]["relative_residual"] < 1e-6
    assert (tmp_path / "torques.png").stat().st_size > 0


def test_max_torque_exits_1_naming_actuator_time_and_event(tmp_path):
    r = run("track", "five_bar_paper", *SEVEN, "--max-torque", "1000", "--out", tmp_path)
    assert r.exit_code == 1, r.output
    text = " ".join(r.output.split())
    assert "actuator 1" in text and "t = 4.87" in text and "at P" in text


def test_max_torque_that_holds_exits_0(tmp_path):
    short = ["--duration", "3"]  # two S1 passages, no platform singularity
    r = run("track", "five_bar_paper", *short, "--max-torque", "[100, 100]", "--out", tmp_path)
    assert r.exit_code == 0, r.output


def test_run_dynamics_in_the_scenario_turns_the_torques_on(tmp_path):
    r = run("track", "rrr3_spline", "--duration", "1", "--set", "run.dynamics=true", "--out",
            tmp_path)  # fmt: skip
    assert r.exit_code == 0, r.output
    head, _ = read_csv(tmp_path / "trajectory.csv")
    assert "tau_3" in head and "power_3" in head


def test_bad_max_torque_is_bad_usage(tmp_path):
    for value in ("[1, 2, 3]", "-5", "lots"):
        r = run("track", "five_bar_paper", "--max-torque", value, "--out", tmp_path)
        assert r.exit_code == 2 and "--max-torque" in r.output, r.output
    assert not (tmp_path / "trajectory.csv").exists()


def inline_scenario(tmp_path, dynamics=None, payload=None):
    mech = dict(library_entry("five_bar_paper"))
    mech.pop("dynamics")
    if dynamics is not None:
        mech["dynamics"] = dynamics
    doc = {"mechanism": mech, "path": {"type": "line", "start": [0, -1.5], "angle": "135deg"},
           "start": {"modes": [1, -1]}, "run": {"duration": 1.0}}  # fmt: skip
    if payload is not None:
        doc["payload"] = payload
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_dynamics_without_inertial_data_is_bad_input(tmp_path):
    r = run("track", inline_scenario(tmp_path), "--dynamics", "--out", tmp_path / "o")
    assert r.exit_code == 2 and "'dynamics' block" in r.output and "payload" in r.output
    assert not (tmp_path / "o" / "trajectory.csv").exists()


def test_a_payload_alone_is_enough(tmp_path):
    scenario = inline_scenario(tmp_path, payload={"mass": 2.0, "wrench": {"force": [0, -3]}})
    r = run("track", scenario, "--dynamics", "--out", tmp_path / "o")
    assert r.exit_code == 0, r.output


def test_bad_inertial_data_names_the_field(tmp_path):
    cases = [
        ({"actuators": {"mass": -1}}, None, "mechanism.dynamics.actuators.mass"),
        ({"actuators": {"gear": [1, 0]}}, None, "mechanism.dynamics.actuators.gear[1]"),
        ({"platform": {"inertia": 0.1}}, None, "mechanism.dynamics.platform.inertia"),
        ({"gravity": [0, 0, -9.81]}, None, "mechanism.dynamics.gravity"),
        ({"colour": 1}, None, "mechanism.dynamics.colour"),
        (None, {"mass": -2}, "payload.mass"),
        (None, {"wrench": {"force": [0, -1], "moment": 1}}, "payload.wrench.moment"),
        (None, {"wrench": {"s": [0, 1], "force": [[0, 0]]}}, "payload.wrench.force"),
        (None, {"wrench": {"s": [1, 0], "force": [[0, 0], [1, 1]]}}, "payload.wrench.s"),
    ]
    for dynamics, payload, field in cases:
        r = run("track", inline_scenario(tmp_path, dynamics, payload), "--out", tmp_path / "o")
        assert r.exit_code == 2 and field in " ".join(r.output.split()), (field, r.output)


def test_a_stalled_run_still_gets_its_torques(tmp_path):
    # the Type B stall of test_track_cli: eq. 19 has no unique rate at the stationary point
    sets = ["path={type: line, start: [0.8, -0.12], angle: 0}", "start={modes: [1, 1]}"]
    args = [a for s in sets for a in ("--set", s)]
    r = run("track", "five_bar_paper", "--duration", "10", *args, "--dynamics", "--out", tmp_path)
    assert r.exit_code == 3 and "stalled" in r.output and "Traceback" not in r.output
    head, data = read_csv(tmp_path / "trajectory.csv")
    assert "tau_2" in head and np.isfinite(data[:-1, head.index("tau_2")]).all()
