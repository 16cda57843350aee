"""Tables at 80 and 120 columns: no line is wider than the console, no number is split across
lines and no word is broken; near-events carry one label (near-S2) everywhere."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import sccli
from sccli.cli import app
from sccli.report.tables import num

runner = CliRunner()
WIDTHS = [80, 120]


def invoke(width: int, *args) -> str:
    result = runner.invoke(app, [str(a) for a in args], env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    return result.stdout


def tokens(text: str) -> list[str]:
    return text.replace(",", " ").replace("[", " ").replace("]", " ").split()


def assert_fits(text: str, width: int) -> None:
    too_wide = [line for line in text.splitlines() if len(line) > width]
    assert not too_wide, too_wide


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("name", ["delta_line", "hexa_paper", "examples/five_bar_coupled.yaml"])
def test_show_keeps_every_number_whole(width, name):
    text = invoke(width, "show", name)
    assert_fits(text, width)
    data = json.loads(invoke(width, "show", name, "-f", "json"))
    words = tokens(text)
    for i in range(len(data["eta"])):
        assert num(data["theta"][i], 6) in words
        assert num(data["eta"][i], 3) in words
        assert num(data["jacobian"][i][0]) in words
    assert f"(measure {data['classification']['measure']:.3g})" in text


def test_show_delta_line_at_80_columns():
    """What a new user sees: one table row per chain, nothing cropped or repeated."""
    lines = invoke(80, "show", "delta_line").splitlines()
    assert lines[0] == "delta_line (delta_williams) at the start point"
    header = " ".join(" ".join(lines[1:3]).split())
    assert header == "theta theta passive chain (rad) (deg) mode (deg) eta_i j_s,i d_ii"
    rows = [line.split() for line in lines[4:7]]
    assert [r[0] for r in rows] == ["1", "2", "3"]
    assert all(len(r) == 8 for r in rows)  # every cell on its row, none split
    assert rows[0][1:] == ["-0.100432", "-5.754", "+1", "128", "-2.22e-16", "-8.679e-18", "-0.5139"]
    assert (
        lines[7].rstrip()
        == "line through (0, 0, -1) along (1, 0, 0); start: inverse kinematics, modes +1 +1"
    )


@pytest.mark.parametrize("width", WIDTHS)
def test_classify_preamble_and_table_keep_words_and_numbers(width):
    sc = sccli.load_scenario("five_bar_paper")
    found = sccli.classify(sc)
    text = invoke(width, "classify", "five_bar_paper")
    assert_fits(text, width)
    words = tokens(text)
    preamble = f"{sc.path.describe()}; {found.result.start_note}"
    for word in tokens(preamble):
        assert word in words  # wrapped between words, never inside one
    assert "(-0.7071, 0.7071)" in text  # a vector is not split either
    for e in found.events:
        assert num(e.s, 7) in words and f"{e.measure:.2g}" in words
        for x in e.theta:
            assert f"{x:.4f}" in words
    rows = [line.split() for line in text.splitlines() if line[:1].isdigit()]
    labels = [r[1] for r in rows if r[2] in "AB"]
    assert labels == ["S1", "S1", "P", "near-S2", "P", "S1", "S1"]
    assert "yes" not in words  # no separate "near" column
    assert ("meaning" in words) == (width >= 120)


@pytest.mark.parametrize("width", WIDTHS)
def test_track_and_compare_tables_fit(width, tmp_path):
    text = invoke(width, "track", "five_bar_paper", "--duration", "6", "-o", tmp_path)
    assert_fits(text, width)
    summary = json.loads((tmp_path / "summary.json").read_text())
    words = tokens(text)
    for e in summary["events"]:
        assert f"{e['t']:.6f}" in words and e["label"] in words and num(e["s"], 7) in words
    assert [e["label"] for e in summary["events"]] == ["S1", "S1", "P", "near-S2"]
    text = invoke(width, "compare", "five_bar_paper", "--duration", "3", "--rate", "500")
    assert_fits(text, width)
    assert "SC" in tokens(text) and "resolved-rate" in tokens(text)


def test_a_table_too_wide_for_the_console_is_stacked():
    text = invoke(40, "show", "delta_line")
    assert_fits(text, 40)
    assert "theta (rad)    -0.100432" in text  # one "header  value" line per cell
    assert text.count("chain          ") == 3


def test_csv_formats_are_full_precision(tmp_path):
    rows = invoke(80, "show", "delta_line", "-f", "csv").splitlines()
    head = 'chain,theta (rad),theta (deg),mode,passive (deg),eta_i,"j_s,i",J_theta_1,J_theta_2'
    assert rows[0] == head + ",J_theta_3"
    data = json.loads(invoke(80, "show", "delta_line", "-f", "json"))
    first = rows[1].split(",")
    assert float(first[1]) == data["theta"][0]
    assert np.allclose([float(x) for x in first[7:10]], data["jacobian"][0][1:], rtol=0, atol=0)
    track = invoke(80, "track", "five_bar_paper", "--duration", "2", "-f", "csv", "-o", tmp_path)
    assert track.splitlines()[0] == "t (s),kind,s,chains,sdot,max |thetadot|,measure,note"
    compare = invoke(80, "compare", "five_bar_paper", "--duration", "2", "-f", "csv")
    assert compare.splitlines()[0].startswith("method,max |thetadot|,max |eta|,after transient")
