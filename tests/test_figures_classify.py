"""Classify figures and the map's event overlay, against the five-bar's geometry.

The paper's line meets S1 where one chain is fully extended: ``|P - B_i| = l + m``.
The map must show classify's S1 events on its ``det J_theta = 0`` locus and the near-S2
event next to its ``det D_p phi = 0`` locus (rods aligned), to plot resolution.
"""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.core import workspace
from sccli.curve.classify import Settings, classify
from sccli.report.figures_classify import (
    events_for_map,
    plot_classify,
    plot_classify_measures,
    plot_classify_path,
)
from sccli.report.map_plot import plot_map
from sccli.spec import load_scenario

BASES = np.array([[1.0, 0.0], [-1.0, 0.0]])
REACH = 1.0 + 1.12


def classified(name):
    sc_ = load_scenario(name)
    return sc_, classify(sc_.mechanism, sc_.path, sc_.q0,
                         Settings(**sc_.classify_options))  # fmt: skip


@pytest.fixture(scope="module")
def five():
    return classified("five_bar_paper")


@pytest.fixture(scope="module")
def hexa():
    return classified("hexa_paper")


def check_image(fig):
    img = mpimg.imread(fig.path)
    assert img.shape[:2] == (fig.size[1], fig.size[0])
    assert np.ptp(img[..., :3]) > 0.5


def result_events(result):
    return sorted((e.kind, round(e.arc, 9)) for e in result.events)


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper"])
@pytest.mark.parametrize("func", [plot_classify_path, plot_classify_measures])
def test_classify_figures_mark_every_event(tmp_path, five, hexa, name, func):
    sc_, result = five if name == "five_bar_paper" else hexa
    assert result.events
    fig = func(sc_.mechanism, sc_.path, result, tmp_path / "c.png")
    check_image(fig)
    assert sorted((m["kind"], round(m["arc"], 9)) for m in fig.events) == result_events(result)


def test_s1_markers_sit_where_a_chain_is_extended(tmp_path, five):
    sc_, result = five
    fig = plot_classify_path(sc_.mechanism, sc_.path, result, tmp_path / "p.png")
    s1 = [m for m in fig.events if m["kind"] == "S1"]
    assert len(s1) == 4
    for m in s1:
        rho = np.linalg.norm(m["xy"] - BASES, axis=1)
        assert np.min(np.abs(rho - REACH)) < 1e-8


def test_measures_figure_draws_tolerances_and_event_values(tmp_path, five):
    sc_, result = five
    fig = plot_classify_measures(sc_.mechanism, sc_.path, result, tmp_path / "m.png")
    for m, e in zip(sorted(fig.events, key=lambda m: m["arc"]), result.events, strict=True):
        assert m["xy"][1] == pytest.approx(max(e.measure, 1e-17))


def test_plot_classify_writes_both(tmp_path, five):
    sc_, result = five
    made = plot_classify(sc_.mechanism, sc_.path, result, tmp_path, "svg")
    assert sorted(made) == ["classify_measures", "classify_path"]
    assert all(f.path.read_text().lstrip().startswith("<?xml") for f in made.values())


def test_map_shows_the_paper_line_meeting_the_loci_at_classify_events(tmp_path, five):
    sc_, result = five
    mech, path = sc_.mechanism, sc_.path
    wmap = workspace.workspace_map(mech, resolution=200)
    fig = plot_map(wmap, mech, tmp_path / "map.png", path=path,
                   events=events_for_map(mech, path, result))  # fmt: skip
    assert fig.events
    for m in fig.events:
        k = m["panel"]
        loci = fig.jtheta_loci[k] if m["kind"] == "S1" else fig.dp_loci[k]
        distance = min(np.min(np.linalg.norm(poly - m["xy"], axis=1)) for poly in loci)
        # S1 on det J_theta = 0 to plot resolution; near-S2 (s-measure 0.0045) next to the
        # rods-aligned locus of its own working mode
        assert distance < (wmap.cell if m["kind"] == "S1" else 3 * wmap.cell), m
    # each S1 is drawn on the two panels that differ only in the singular chain's mode
    s1 = [e for e in result.events if e.kind == "S1"]
    assert sum(m["kind"] == "S1" for m in fig.events) == 2 * len(s1)


def test_cli_map_with_scenario_marks_the_events(tmp_path, five):
    sc_, result = five
    out = tmp_path / "m.png"
    r = CliRunner().invoke(
        app, ["map", "five_bar_paper", "--scenario", "five_bar_paper", "-o", str(out), "-r", "60"]
    )
    assert r.exit_code == 0, r.output
    assert f"{len(result.events)} events" in r.output
    assert mpimg.imread(out).ndim == 3


def test_cli_classify_plot(tmp_path):
    r = CliRunner().invoke(
        app, ["classify", "five_bar_paper", "--plot", "--out", str(tmp_path), "-q"]
    )
    assert r.exit_code == 0, r.output
    for stem in ("classify_path", "classify_measures"):
        assert mpimg.imread(tmp_path / f"{stem}.png").ndim == 3
