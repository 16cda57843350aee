"""Every figure the reports print is what it says, checked against independent computations.

- the closest return to the start compares angles modulo 2 pi (a crank-like chain turns fully);
- a run that never comes back says "no return" instead of a number;
- a run shorter than its transient has no "after the transient" figure, and says why;
- a stalled run and classify name the same Type B point alike;
- closed paths (full-circle arc, closed spline) close after one period in s;
- every null in a JSON output carries its reason in the same object.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.curve.classify import Settings, classify
from sccli.motion.track import closest_return, track, wrapped
from sccli.spec import load_scenario
from sccli.spec.scenario import known_scenarios

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
CRANK = str(EXAMPLES / "five_bar_crank.yaml")
BIFURCATION = str(EXAMPLES / "five_bar_bifurcation.yaml")
runner = CliRunner()


def run(source, sets=()):
    s = load_scenario(source, list(sets))
    return s, track(s.mechanism, s.path, s.q0, s.track_settings, *s.tolerances)


# -- 1. closest return --------------------------------------------------------------------


def test_wrapped_differences_take_each_periodic_coordinate_modulo_its_period():
    per = np.array([np.inf, 2 * np.pi, 2 * np.pi])
    dq = np.array([[5.0, 2 * np.pi + 0.1, -4 * np.pi - 0.2]])
    np.testing.assert_allclose(wrapped(dq, per), [[5.0, 0.1, -0.2]], atol=1e-12)
    np.testing.assert_array_equal(wrapped(dq, None), dq)


def test_crank_returns_with_theta_2_one_turn_ahead():
    s, r = run(CRANK)
    turned = r.q[-1, 2] - r.q[0, 2]
    assert turned > 2 * np.pi  # chain 2's arm turns fully: unwrapped it never comes back
    back = r.closest_return()
    assert back.reason == "" and back.distance < 0.01  # the start is 0.0022 off the curve
    # independently: the state one turn ahead, q0 + (0, 0, 2 pi), by plain differences
    target = r.q[0] + np.array([0.0, 0.0, 2 * np.pi])
    dist = np.linalg.norm(r.q - target, axis=1)
    after = r.t >= r.transient
    k = int(np.argmin(np.where(after, dist, np.inf)))
    assert back.t == pytest.approx(r.t[k], abs=1e-12)
    assert back.distance == pytest.approx(dist[k], rel=1e-9)
    # and the unwrapped distance there is a full turn
    assert np.linalg.norm(r.q[k] - r.q[0]) > 6.0
    # one cycle is the time between the first and the third S1 of chain 2
    s1 = [e.t for e in r.events if e.point.kind == "S1"]
    assert back.t == pytest.approx(s1[2] - s1[0], abs=0.02)
    # classify agrees that the curve is closed
    assert classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options)).closed


@pytest.mark.parametrize("source", ["delta_line", BIFURCATION])
def test_a_run_that_never_comes_back_says_no_return(source):
    sets = ["run.b=-1", "run.duration=30"] if source == BIFURCATION else []
    _, r = run(source, sets)
    back = r.closest_return()
    assert back.t is None and back.distance is None and back.reason.startswith("no return")
    # independently: the wrapped distance to the start after the transient only grows
    after = r.t >= r.transient
    d = np.linalg.norm(wrapped(r.q[after] - r.q[0], r.periods), axis=1)
    assert np.all(np.diff(d) >= 0) or d[-1] < d[:-1].min()


def test_closest_return_of_a_run_ending_before_the_transient():
    t = np.linspace(0, 1, 11)
    q = np.column_stack([t, t, t])
    back = closest_return(t, q, 3.0)
    assert back.t is None and "before the transient" in back.reason


# -- 3. after the transient ---------------------------------------------------------------


def test_run_shorter_than_its_transient_has_no_after_transient_figure(tmp_path):
    _, r = run("rpr3_turn")
    assert r.status == "path_end" and r.t[-1] < r.transient
    assert r.max_eta_after_transient is None
    assert f"ended at t = {r.t[-1]:.4g} s" in r.after_transient_reason
    out = runner.invoke(app, ["track", "rpr3_turn", "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    eta = json.loads((tmp_path / "summary.json").read_text())["eta"]
    assert eta["max_after_transient"] is None
    assert eta["max_after_transient_reason"] == r.after_transient_reason
    assert "before the 3 s transient was over" in " ".join(out.stdout.split())


def test_max_error_gate_on_a_run_shorter_than_its_transient_fails_clearly(tmp_path):
    out = runner.invoke(app, ["track", "rpr3_turn", "--out", str(tmp_path), "--max-error", "1"])
    assert out.exit_code == 1
    assert "--max-error cannot be checked: the run ended at t = 1.948 s" in out.stderr


# -- 2. one classification of a point, whoever asks ----------------------------------------


def test_stalled_track_names_the_point_as_classify_does():
    s, r = run(BIFURCATION, ["run.b=-1", "run.duration=30"])
    assert r.status == "stalled" and r.stall is not None
    c = classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options))
    typeb = [e for e in c.events if e.relation == "B"]
    assert len(typeb) == 1
    e = typeb[0]
    assert (r.stall.point.kind, r.stall.point.chains) == (e.kind, tuple(e.chains)) == ("S4", (1, 2))
    assert r.stall.q[0] == pytest.approx(e.s, abs=1e-9)
    np.testing.assert_allclose(r.stall.q[1:], e.theta, atol=1e-9)
    # independently: both chains fully extended, |p - B_i| = l + m = 2.12
    p = s.path.gamma(r.stall.q[0])
    for base in ([1.0, 0.0], [-1.0, 0.0]):
        assert np.linalg.norm(p - base) == pytest.approx(2.12, abs=1e-9)
    assert "S4, chains [1, 2]" in r.message


# -- 4. closed paths ----------------------------------------------------------------------


def test_full_circle_arc_closes_after_one_period():
    s = load_scenario("stewart_arc", ["path.s_range=null"])
    # the position repeats every 2 pi r = 0.2 pi; the orientation (1 rad per unit s) every
    # 2 pi: the pose repeats after s = 2 pi
    assert s.path.period == pytest.approx(2 * np.pi, rel=1e-12)
    np.testing.assert_allclose(s.path.gamma(0.3 + 2 * np.pi), s.path.gamma(0.3), atol=1e-12)
    c = classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options))
    assert c.closed
    (term,) = c.terminations
    assert abs(term.q[0]) == pytest.approx(2 * np.pi, abs=1e-6)


def test_arc_with_an_orientation_that_never_returns_has_no_period():
    s = load_scenario("stewart_arc", ["path.s_range=null", "path.orientation.rate=0.1234567"])
    assert s.path.period == np.inf


def test_closed_spline_is_periodic_and_closes_after_its_chord_length(tmp_path):
    points = [[0.0, 0.0, 0.0], [0.05, 0.03, 0.0], [0.08, -0.02, 0.0], [0.0, 0.0, 0.0]]
    doc = {
        "name": "rrr3_loop",
        "mechanism": "rrr3_symmetric",
        "path": {"type": "spline", "waypoints": points},
        "start": {"s": 0.0, "modes": [1, 1, 1]},
    }
    f = tmp_path / "loop.yaml"
    f.write_text(json.dumps(doc))
    s = load_scenario(str(f))
    chords = np.linalg.norm(np.diff(np.array(points)[:, :2], axis=0), axis=1).sum()
    assert s.path.period == pytest.approx(chords, rel=1e-12)
    assert s.path.s_range == (-np.inf, np.inf)
    for x in (0.01, 0.07, 0.15):
        np.testing.assert_allclose(s.path.gamma(x + chords), s.path.gamma(x), atol=1e-12)
        np.testing.assert_allclose(s.path.tangent(x + chords), s.path.tangent(x), atol=1e-9)
    c = classify(s.mechanism, s.path, s.q0, Settings(**s.classify_options))
    assert c.closed and abs(c.terminations[0].q[0]) == pytest.approx(chords, abs=1e-6)


def test_closed_spline_of_turning_spatial_poses_is_refused(tmp_path):
    pts = [[0, 0, 0.6, 0, 0, 0], [0.05, 0, 0.6, 0, 0, 0.1], [0, 0.05, 0.6, 0, 0, 0.2],
           [0, 0, 0.6, 0, 0, 0]]  # fmt: skip
    doc = {"mechanism": "stewart_6ups", "path": {"type": "spline", "waypoints": pts},
           "start": {"s": 0.0, "modes": [1] * 6}}  # fmt: skip
    f = tmp_path / "x.yaml"
    f.write_text(json.dumps(doc))
    out = runner.invoke(app, ["show", str(f)])
    assert out.exit_code == 2 and "path.waypoints[3]" in out.stderr
    assert "constant orientation" in out.stderr


# -- 7. nulls with reasons -----------------------------------------------------------------


def unexplained_nulls(x, where="") -> list[str]:
    """Paths of nulls without a ``KEY_reason`` or ``reason`` beside them."""
    bad = []
    if isinstance(x, dict):
        for k, v in x.items():
            if v is None and f"{k}_reason" not in x and "reason" not in x:
                bad.append(f"{where}.{k}")
            bad += unexplained_nulls(v, f"{where}.{k}")
    elif isinstance(x, list):
        for i, v in enumerate(x):
            if v is None:
                bad.append(f"{where}[{i}]")
            bad += unexplained_nulls(v, f"{where}[{i}]")
    return bad


@pytest.mark.parametrize("command", ["classify", "track", "compare"])
@pytest.mark.parametrize("source", [*known_scenarios(), BIFURCATION])
def test_every_null_in_json_output_has_its_reason(command, source):
    args = [command, source, "-f", "json"]
    if command != "classify":
        args += ["--duration", "4.5" if source == "hexa_paper" else "2"]  # hexa: 2 s ramps
    out = runner.invoke(app, args)
    assert out.exit_code in (0, 3), out.output
    doc = json.loads(out.stdout)
    assert unexplained_nulls(doc) == []
