"""`classify --branches`: the branch graph past every Type B point of a five-bar."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sccli.branches.graph import branch_graph
from sccli.core.paths import Line
from sccli.curve.classify import Settings, classify
from sccli.mechanisms import Mechanism, PlanarRotaryRod, PointPlatform

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])
ON_CURVE = 1e-10


def five_bar(rod, arm=1.0):
    legs = PlanarRotaryRod(BASES.copy(), np.full(2, arm), np.full(2, rod))
    return Mechanism("test", "", PointPlatform(2), legs, np.zeros((2, 2)))


def tangent_line():
    phi = np.radians(-60)
    touch = BASES[0] + 0.5 * np.array([np.cos(phi), np.sin(phi)])
    d = np.array([-np.sin(phi), np.cos(phi)])
    return Line(touch - 0.6 * d, d)


def graph_from(s0, modes, max_arc=5.0):
    mech, path = five_bar(1.5), tangent_line()
    q0 = np.concatenate([[s0], mech.inverse(path.gamma(s0), np.array(modes))])
    st = Settings(direction=0, max_arc=max_arc)
    return mech, path, branch_graph(mech, path, classify(mech, path, q0, st), st)


def wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


@pytest.mark.parametrize("s0, modes", [(0.0, (1, 1)), (0.8, (-1, 1)), (0.8, (1, -1))])
def test_every_edge_lies_on_eta_zero(s0, modes):
    mech, path, g = graph_from(s0, modes)
    assert g.status == "complete" and g.points
    for e in g.edges:
        eta = mech.eta(path.gamma(e.q[:, 0]), e.q[:, 1:])
        assert np.abs(eta).max() < ON_CURVE, e.index
    for node in g.points:  # every half-branch of every crossing is travelled exactly once
        assert node.point.kind == "crossing"
        assert len(node.used) == 2 * node.point.branches


def between_points(g):
    """Curves between Type B nodes: (sorted node places, arc length, event places). The start
    node splits the curve it lies on in two edges: those are joined."""
    place = {n.index: tuple(np.round(np.r_[n.q[0], wrap(n.q[1:])], 7)) for n in g.points}
    pieces = [(e.start, e.end, float(e.arc[-1]), [round(ev.s, 7) for ev in e.events])
              for e in g.edges]  # fmt: skip
    from_start = [p for p in pieces if p[0] == 0]
    if len(from_start) == 2 and all(p[1] in place for p in from_start):
        (_, a, la, ea), (_, b, lb, eb) = from_start
        pieces = [p for p in pieces if p[0] != 0] + [(a, b, la + lb, ea + eb)]
    out = []
    for a, b, arc, events in pieces:
        if a in place and b in place:
            out.append((tuple(sorted([place[a], place[b]])), arc, sorted(events)))
    return sorted(out)


def test_branches_from_either_side_of_a_crossing_are_the_same_curves():
    """Starting before the S3 point (s = 0.6) or after it, on any mode, gives the same Type B
    points and the same pieces of curve between them (arc lengths agree to the tracer's
    1e-3 accuracy, the events on them to 1e-7)."""
    graphs = [graph_from(s0, m)[2] for s0, m in [(0.0, (1, 1)), (0.8, (-1, 1))]]
    pts = [sorted(tuple(np.round(np.r_[n.q[0], wrap(n.q[1:])], 7)) for n in g.points)
           for g in graphs]  # fmt: skip
    assert pts[0] == pts[1] and len(pts[0]) == 2
    a, b = (between_points(g) for g in graphs)
    assert len(a) == len(b) >= 2
    for x, y in zip(a, b, strict=True):
        assert x[0] == y[0] and x[2] == y[2]
        assert abs(x[1] - y[1]) <= 1e-3 * max(x[1], 1.0)


def test_max_points_limits_the_graph():
    mech, path, g = graph_from(0.0, (1, 1))
    mech, path = five_bar(1.5), tangent_line()
    q0 = np.concatenate([[0.0], mech.inverse(path.gamma(0.0), np.array((1, 1)))])
    st = Settings(direction=0, max_arc=5.0)
    small = branch_graph(mech, path, classify(mech, path, q0, st), st, max_points=1)
    assert small.status == "truncated" and len(small.points) == 1
    assert any(n.status == "branch_limit" for n in small.nodes)
    assert len(g.points) == 2


def test_document_section_and_schema(tmp_path):
    from typer.testing import CliRunner

    from sccli.cli import app

    out = tmp_path / "o"
    res = CliRunner().invoke(app, ["classify", "examples/five_bar_bifurcation.yaml", "--branches",
                                   "--out", str(out), "-q"])  # fmt: skip
    assert res.exit_code == 0, res.output
    doc = json.loads((out / "classify.json").read_text())
    assert doc["schema"] == "sccli.classify/2"
    (node,) = [n for n in doc["branches"]["nodes"] if n["kind"] == "type_b"]
    assert node["structure"]["kind"] == "crossing" and node["structure"]["branches"] == 2
    res = CliRunner().invoke(app, ["classify", "examples/five_bar_bifurcation.yaml", "--out",
                                   str(tmp_path / "p"), "-q"])  # fmt: skip
    plain = json.loads((tmp_path / "p" / "classify.json").read_text())
    assert plain["schema"] == "sccli.classify/1" and "branches" not in plain
    assert {k: v for k, v in doc.items() if k not in ("schema", "branches")} == {
        k: v for k, v in plain.items() if k != "schema"
    }


def test_figures_and_map_draw_the_branches(tmp_path):
    """At the double extension all four working-mode combinations meet (each half-branch is
    one of them), so the map shows a branch piece ending at the S4 point in every panel."""
    from typer.testing import CliRunner

    from sccli.branches.graph import branch_graph
    from sccli.report.figures_branches import map_pieces, plot_branches
    from sccli.spec import load_scenario

    sc_ = load_scenario("examples/five_bar_s4_branches.yaml")
    st = Settings(**sc_.classify_options)
    g = branch_graph(sc_.mechanism, sc_.path, classify(sc_.mechanism, sc_.path, sc_.q0, st), st)
    fig = plot_branches(sc_.mechanism, sc_.path, g, tmp_path / "b.png")
    assert fig.path.exists() and [m["kind"] for m in fig.events].count("S4") == 1
    (node,) = g.points
    x = sc_.path.gamma(node.q[0])
    ending = {p["modes"] for p in map_pieces(sc_.mechanism, sc_.path, g)
              if min(np.linalg.norm(p["xy"] - x, axis=1)) < 1e-6}  # fmt: skip
    assert ending == {(1, 1), (1, -1), (-1, 1), (-1, -1)}
    from sccli.cli import app

    res = CliRunner().invoke(app, ["map", "five_bar_paper", "--scenario",
                                   "examples/five_bar_s4_branches.yaml", "--branches", "-r", "60",
                                   "-o", str(tmp_path / "m.png")])  # fmt: skip
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(app, ["map", "rrr3_symmetric", "--branches", "-o",
                                   str(tmp_path / "n.png")])  # fmt: skip
    assert res.exit_code == 2 and "--scenario" in res.output


def test_bad_branch_limit_is_a_usage_error():
    from typer.testing import CliRunner

    from sccli.cli import app

    res = CliRunner().invoke(app, ["classify", "examples/five_bar_bifurcation.yaml", "--branches",
                                   "--max-branch-points", "0"])  # fmt: skip
    assert res.exit_code == 2 and "--max-branch-points" in res.output


def test_equation_mechanism_gives_the_same_branches(tmp_path):
    """The five-bar written as constraint equations (examples/five_bar_equations.yaml) on the S4
    line of five_bar_s4_branches: the same point, structure and tangents as the leg model."""
    from sccli.spec import load_scenario

    text = (Path(__file__).parent.parent / "examples" / "five_bar_equations.yaml").read_text()
    text = text.replace("  start: [0.0, -1.5]", "  start: [0.3, -1.2]")
    text = text.replace("  angle: 135deg", "  direction: [-0.3, -0.6693314312876679]")
    text = text.replace("  theta: [-90deg, -90deg]", "  theta: [-1.1754, -1.3675]")
    (tmp_path / "eq.yaml").write_text(text)
    points = []
    for name in (str(tmp_path / "eq.yaml"), "examples/five_bar_s4_branches.yaml"):
        s = load_scenario(name)
        st = Settings(**s.classify_options)
        g = branch_graph(s.mechanism, s.path, classify(s.mechanism, s.path, s.q0, st), st)
        (node,) = g.points
        points.append(node.point)
    a, b = points
    assert a.kind == b.kind == "crossing" and np.allclose(a.q, b.q, atol=1e-9)
    for t in a.tangents:
        assert min(min(np.abs(t - u).max(), np.abs(t + u).max()) for u in b.tangents) < 1e-8
