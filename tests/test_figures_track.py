"""Track figures (Fig. 3, 4, 5, 7) for both paper examples, rendered headless.

Each figure is read back and its pixel size compared with what the function reports;
the events marked must be the run's events; and where a marker's place has an
independent meaning it is checked: at an S1 of chain i the passive angle psi_i is 0 or
180 deg (the chain is extended or folded), and the marked active-joint point lies on
the plotted curve.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import matplotlib.image as mpimg
import numpy as np
import pytest
from typer.testing import CliRunner

from sccli.cli import app
from sccli.motion.track import track
from sccli.report import figures_track as ft
from sccli.report.style import DPI
from sccli.spec import load_scenario

FAST = {"five_bar_paper": ["run.rate=200"], "hexa_paper": ["run.rate=200", "run.duration=4"]}


def tracked(name):
    sc_ = load_scenario(name, FAST[name])
    tol, near = sc_.tolerances
    run = sc_.track_settings
    return sc_, track(sc_.mechanism, sc_.path, sc_.q0, run, tol, near)


@pytest.fixture(scope="module")
def five():
    return tracked("five_bar_paper")


@pytest.fixture(scope="module")
def hexa():
    return tracked("hexa_paper")


def run_events(result):
    return sorted((e.point.kind, round(e.t, 9)) for e in result.events)


def check_image(fig):
    img = mpimg.imread(fig.path)
    assert img.shape[:2] == (fig.size[1], fig.size[0])
    assert img.shape[2] in (3, 4) and np.ptp(img[..., :3]) > 0.5  # not blank


@pytest.mark.parametrize("name", ["five_bar_paper", "hexa_paper"])
@pytest.mark.parametrize("func", [ft.plot_frames, ft.plot_errors, ft.plot_histories])
def test_figure_renders_and_marks_every_event(tmp_path, five, hexa, name, func):
    sc_, result = five if name == "five_bar_paper" else hexa
    assert result.events, "the paper runs pass singularities"
    fig = func(sc_.mechanism, sc_.path, result, tmp_path / "f.png")
    check_image(fig)
    assert sorted((m["kind"], round(m["t"], 9)) for m in fig.events) == run_events(result)


def test_joint_curves_mark_s1_where_the_chain_is_extended(tmp_path, five):
    sc_, result = five
    fig = ft.plot_joint_curves(sc_.mechanism, sc_.path, result, tmp_path / "c.png")
    check_image(fig)
    for space in ("active", "passive"):
        marks = [m for m in fig.events if m["space"] == space]
        assert sorted((m["kind"], round(m["t"], 9)) for m in marks) == run_events(result)
    by_time = {round(e.t, 9): e for e in result.events}
    curve = np.degrees(np.unwrap(result.q[:, 1:], axis=0))
    for m in fig.events:
        e = by_time[round(m["t"], 9)]
        if m["space"] == "active":
            assert np.min(np.linalg.norm(curve - m["xy"], axis=1)) < 1.0  # deg, on the curve
        elif e.point.kind == "S1" and not e.point.near:
            (chain,) = e.point.chains
            psi = m["xy"][chain - 1] % 180.0
            assert min(psi, 180.0 - psi) < 1e-3


def test_joint_curves_refuse_spatial_mechanisms(tmp_path, hexa):
    sc_, result = hexa
    with pytest.raises(ValueError, match="planar two-chain"):
        ft.plot_joint_curves(sc_.mechanism, sc_.path, result, tmp_path / "c.png")


def page_size_pt(path):
    """The drawing's size in points, read from the SVG root or the PDF's MediaBox."""
    data = path.read_bytes()
    if path.suffix == ".svg":
        root = ET.fromstring(data)
        assert root.tag.endswith("svg")
        return tuple(float(root.get(k).removesuffix("pt")) for k in ("width", "height"))
    (box,) = re.findall(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", data)
    return tuple(float(v) for v in box)


@pytest.mark.parametrize("fmt", ["svg", "pdf"])
def test_plot_track_formats(tmp_path, five, fmt):
    sc_, result = five
    made = ft.plot_track(sc_.mechanism, sc_.path, result, tmp_path, fmt)
    assert set(made) == {"joint_curves", "frames", "errors", "histories"}
    for fig in made.values():
        assert fig.path.suffix == f".{fmt}"
        # the vector drawing has the size the function reports (pixels at its dpi)
        width, height = page_size_pt(fig.path)
        assert width == pytest.approx(fig.size[0] * 72 / DPI, abs=0.5)
        assert height == pytest.approx(fig.size[1] * 72 / DPI, abs=0.5)
        if fmt == "svg":  # every marked event is drawn: one marker path per event at least
            assert fig.path.read_text().count("<path") >= len(fig.events)


def test_plot_track_skips_joint_curves_for_hexa(tmp_path, hexa):
    sc_, result = hexa
    made = ft.plot_track(sc_.mechanism, sc_.path, result, tmp_path)
    assert set(made) == {"frames", "errors", "histories"}


def test_cli_track_plot_writes_the_figures(tmp_path):
    r = CliRunner().invoke(
        app, ["track", "five_bar_paper", "--out", str(tmp_path), "--plot", "--set", "run.rate=200"]
    )
    assert r.exit_code == 0, r.output
    for stem in ("joint_curves", "frames", "errors", "histories"):
        assert mpimg.imread(tmp_path / f"{stem}.png").ndim == 3


def test_cli_track_bad_plot_format_exits_2_before_running(tmp_path):
    r = CliRunner().invoke(
        app, ["track", "five_bar_paper", "--out", str(tmp_path / "o"), "--plot-format", "gif"]
    )
    assert r.exit_code == 2
    assert "--plot-format: expected one of png, svg, pdf, got 'gif'" in r.output
    assert not (tmp_path / "o").exists()


def test_overview_figure_marks_every_event(tmp_path, five, hexa):
    from sccli.report.figures_overview import plot_overview

    sc_, result = five
    fig = plot_overview(sc_.mechanism, sc_.path, result, tmp_path / "o.png", resolution=80)
    check_image(fig)
    assert sorted((m["kind"], round(m["t"], 9)) for m in fig.events) == run_events(result)
    with pytest.raises(ValueError, match="planar"):
        plot_overview(hexa[0].mechanism, hexa[0].path, hexa[1], tmp_path / "h.png")
