"""Singularity maps: fields and loci against the five-bar's geometry computed here.

For the paper's five-bar (bases (+-1, 0), arm l = 1, rod m = 1.12) chain i reaches
exactly the annulus |l - m| <= |P - B_i| <= l + m; det J_theta = 0 on the annulus
circles (chain extended or folded) and det D_p phi = 0 where the two rods are parallel.
"""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.core import workspace
from sccli.report.map_plot import plot_map, zero_contour

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])
L, M = 1.0, 1.12
runner = CliRunner()


@pytest.fixture(scope="module")
def wmap():
    from tests.conftest import five_bar

    return five_bar(), workspace.workspace_map(five_bar(), resolution=161)


def annulus_distance(p):
    """Distance of points (k, 2) to the nearest reach circle of either chain, shape (k,)."""
    rho = np.linalg.norm(p[:, None, :] - BASES, axis=-1)
    return np.min(np.minimum(np.abs(rho - (L + M)), np.abs(rho - abs(L - M))), axis=1)


def rod_sine(p, modes):
    """Sine of the angle between the rods at points p (k, 2), IK solved here by circles."""
    out = []
    for point in p:
        rods = []
        for base, mode in zip(BASES, modes, strict=False):
            d = point - base
            rho = np.linalg.norm(d)
            a = (L**2 - M**2 + rho**2) / (2 * rho)  # along d to the chord's foot
            h = np.sqrt(max(L**2 - a**2, 0.0))
            perp = np.array([-d[1], d[0]]) / rho
            for sign in (1, -1):
                elbow = base + a * d / rho + sign * h * perp
                e, r = elbow - base, point - elbow
                if np.sign(e[0] * r[1] - e[1] * r[0]) == mode:
                    rods.append(r / np.linalg.norm(r))
                    break
        out.append(rods[0][0] * rods[1][1] - rods[0][1] * rods[1][0])
    return np.abs(np.array(out))


def test_reachable_region_is_the_annulus_intersection(wmap):
    _, m = wmap
    X, Y = np.meshgrid(m.x, m.y)
    p = np.stack([X, Y], -1)
    rho = np.linalg.norm(p[..., None, :] - BASES, axis=-1)
    truth = np.all((rho <= L + M) & (rho >= abs(L - M)), axis=-1)
    assert np.array_equal(m.reachable, truth)
    for k in range(len(m.modes)):
        assert np.array_equal(m.jtheta[k] >= 0, truth)
        assert np.array_equal(np.isfinite(m.dp[k]), truth)


def test_modes_cover_every_combination_once(wmap):
    _, m = wmap
    assert sorted(map(tuple, m.modes)) == [(-1, -1), (-1, 1), (1, -1), (1, 1)]


def test_jtheta_locus_lies_on_the_reach_circles(wmap):
    _, m = wmap
    for k in range(len(m.modes)):
        loci = zero_contour(m.x, m.y, m.jtheta[k])
        assert loci
        pts = np.concatenate(loci)
        assert annulus_distance(pts).max() < 0.5 * m.cell


def test_dp_locus_is_where_the_rods_align(wmap):
    _, m = wmap
    for k, modes in enumerate(m.modes):
        pts = np.concatenate(zero_contour(m.x, m.y, m.dp[k]))
        inner = pts[annulus_distance(pts) > 2 * m.cell]  # away from the region's edge
        assert len(inner) > 10
        assert rod_sine(inner, modes).max() < 0.05
        # and the locus is not trivially everywhere: a random reachable node is not on it
        assert np.nanmax(np.abs(m.dp[k])) > 0.9


def line_circle_hits(start, direction, centre, radius):
    """s where start + s direction meets the circle (closed form)."""
    w = start - centre
    b = w @ direction
    disc = b**2 - (w @ w - radius**2)
    return [] if disc < 0 else [-b - np.sqrt(disc), -b + np.sqrt(disc)]


def test_paper_line_meets_the_locus_where_a_chain_extends(wmap):
    """Where the paper's 135 deg line leaves the workspace one chain is fully extended (S1)."""
    mech, m = wmap
    start, direction = np.array([0.0, -1.5]), np.array([-1.0, 1.0]) / np.sqrt(2)
    hits = []
    for base in BASES:
        for s in line_circle_hits(start, direction, base, L + M):
            p = start + s * direction
            if np.all(np.linalg.norm(p - BASES, axis=1) <= L + M + 1e-9):
                hits.append(p)
    assert len(hits) == 2
    for k in range(len(m.modes)):
        pts = np.concatenate(zero_contour(m.x, m.y, m.jtheta[k]))
        for p in hits:
            assert np.min(np.linalg.norm(pts - p, axis=1)) < m.cell


def test_map_figure_file_size_and_marked_events(tmp_path, wmap):
    from sccli.core.paths import line_from_angle

    mech, m = wmap
    path = line_from_angle([0.0, -1.5], 3 * np.pi / 4)
    events = [
        {"kind": "S1", "near": False, "chains": [1], "xy": [-1.0, -0.5], "modes": [1, -1]},
        {"kind": "S2", "near": True, "chains": [1, 2], "xy": [-0.5, -1.0], "modes": [-1, 1]},
    ]
    fig = plot_map(m, mech, tmp_path / "m.png", path=path, events=events)
    img = mpimg.imread(fig.path)
    assert img.shape[:2] == (fig.size[1], fig.size[0])
    # S1 of chain 1: on the panels where chain 2 is in mode -1; near-S2 on its own panel only
    s1 = {e["panel"] for e in fig.events if e["kind"] == "S1"}
    s2 = {e["panel"] for e in fig.events if e["kind"] == "S2"}
    assert s1 == {k for k, c in enumerate(m.modes) if c[1] == -1}
    assert s2 == {k for k, c in enumerate(m.modes) if tuple(c) == (-1, 1)}
    assert {e["label"] for e in fig.events} == {"S1 (chain 1)", "near-S2"}


def test_path_polyline_is_clipped_to_the_box():
    from sccli.core.paths import line_from_angle

    path = line_from_angle([0.0, -1.5], 3 * np.pi / 4)
    s, xy = workspace.path_polyline(path, (-2, 2, -2, 2))
    assert np.all(np.abs(xy) <= 2 + 1e-9)
    assert np.isclose(xy[:, 1].min(), -2) or np.isclose(xy[:, 0].max(), 2)
    assert np.allclose(xy, path.gamma(s))


def test_cli_map_writes_the_image(tmp_path):
    out = tmp_path / "map.png"
    r = runner.invoke(
        app,
        ["map", "five_bar_paper", "--scenario", "five_bar_paper", "--no-events", "-o", str(out),
         "-r", "40"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert out.is_file() and mpimg.imread(out).ndim == 3
    r = runner.invoke(
        app, ["map", "five_bar_paper", "--path", "start=[0,-1.5]", "--path", "angle=120deg",
              "-o", str(tmp_path / "m.svg"), "-r", "30"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert (tmp_path / "m.svg").read_text().lstrip().startswith("<?xml")


@pytest.mark.parametrize(
    ("args", "text"),
    [
        (["nope"], "unknown mechanism 'nope'"),
        (["five_bar_paper", "-o", "x.gif"], "unknown image format 'gif'"),
        (["five_bar_paper", "--path", "angle=abc", "--path", "start=[0,0]"], "path.angle"),
        (["five_bar_paper", "--path", "angle=1"], "path.start: missing required field"),
        (["rrr3_symmetric", "--set", "path.angle=1"], "rrr3_symmetric is a mechanism: give a"),
    ],
)
def test_cli_map_bad_input_exits_2_without_a_file(tmp_path, monkeypatch, args, text):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["map", *args, "-r", "30"])
    assert r.exit_code == 2, r.output
    assert text in r.output
    assert not list(tmp_path.iterdir())


def test_touching_rods_locus_is_where_both_elbows_meet_at_the_origin(wmap):
    """a = l: both elbows can sit at the origin; the rods coincide for |P| = m, and
    det D_p phi touches zero there without a sign change. The elbow signs then follow
    from P alone: chain 1 (arm along -x) has mode sign(-P_y), chain 2 (arm along +x)
    sign(P_y)."""
    _, m = wmap
    found = 0
    for k, modes in enumerate(m.modes):
        pts = workspace.touching_zeros(m.x, m.y, m.dp[k], m.touch_tol())
        if not len(pts):
            continue
        found += len(pts)
        assert np.abs(np.linalg.norm(pts, axis=1) - M).max() < 4 * m.cell
        expected = np.stack([np.sign(-pts[:, 1]), np.sign(pts[:, 1])], axis=1)
        assert np.all(expected == modes)
    assert found > 20
