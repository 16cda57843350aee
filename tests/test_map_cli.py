"""``scp map`` refuses mismatched input with exit 2 and a message naming the option."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from sccli.cli import app

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def inline_five_bar(tmp_path, monkeypatch):
    """A copy of the built-in five-bar scenario with the library five-bar written inline."""
    monkeypatch.chdir(tmp_path)
    doc = yaml.safe_load((ROOT / "sccli/scenarios/five_bar_paper.yaml").read_text())
    doc["mechanism"] = yaml.safe_load((ROOT / "mechanisms.yaml").read_text())["five_bar_paper"]
    (tmp_path / "fb_inline.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path


def run(*args):
    return runner.invoke(app, ["map", *args, "-r", "30", "--no-events"])


def test_inline_scenario_needs_its_own_file_as_mechanism(inline_five_bar):
    for other in ("rrr3_symmetric", "five_bar_paper"):
        r = run(other, "-s", "fb_inline.yaml")
        assert r.exit_code == 2, r.output
        assert "defines its mechanism inline" in r.output
        assert "scp map fb_inline.yaml" in r.output
    assert sorted(p.name for p in inline_five_bar.iterdir()) == ["fb_inline.yaml"]
    # the same file, spelled differently (relative vs absolute), is accepted
    absolute = str(inline_five_bar / "fb_inline.yaml")
    r = run("./fb_inline.yaml", "-s", absolute, "-o", "m.png")
    assert r.exit_code == 0, r.output
    assert (inline_five_bar / "m.png").stat().st_size > 0


def test_named_scenario_mechanism_must_be_the_mechanism_given(inline_five_bar):
    r = run("rrr3_symmetric", "-s", "rpr3_turn")
    assert r.exit_code == 2, r.output
    assert "uses mechanism 'rpr3_symmetric', not MECHANISM 'rrr3_symmetric'" in r.output
    # an inline file is not the library mechanism even when its content is the same
    r = run("fb_inline.yaml", "-s", "five_bar_paper")
    assert r.exit_code == 2, r.output
    assert "not MECHANISM 'fb_inline.yaml'" in r.output
    assert not list(inline_five_bar.glob("*.png"))


@pytest.mark.parametrize(
    ("mechanism", "words"),
    [
        ("rpr3_symmetric", "'rpr3_symmetric' has prismatic legs (on planar_pose)"),
        ("delta_williams", "'delta_williams' has spatial rotary-arm legs (on point3)"),
        (str(ROOT / "examples/five_bar_equations.yaml"), "five_bar_equations.yaml' has constraint"),
    ],
)
def test_unsupported_mechanism_says_what_is_supported(tmp_path, monkeypatch, mechanism, words):
    monkeypatch.chdir(tmp_path)
    r = run(mechanism)
    assert r.exit_code == 2, r.output
    text = " ".join(r.output.split())  # rich may wrap long lines
    assert "supports planar rotary-arm legs (planar_rotary_rod on point2/planar_pose)" in text
    assert words in text
    assert "'inline'" not in text
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("scenario", [[], ["-s", "five_bar_paper"]])
@pytest.mark.parametrize(
    ("field", "text"),
    [("noequals", "--path 'noequals': expected key=value"), ("=1", "--path '=1'")],
)
def test_bad_path_field_names_the_path_option(tmp_path, monkeypatch, scenario, field, text):
    monkeypatch.chdir(tmp_path)
    r = run("five_bar_paper", *scenario, "--path", field)
    assert r.exit_code == 2, r.output
    assert text in r.output
    assert "--set" not in r.output
    assert not list(tmp_path.iterdir())


def test_path_field_error_inside_a_scenario_path_names_the_path_option(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = run("five_bar_paper", "-s", "five_bar_paper", "--path", "start.7=1")
    assert r.exit_code == 2, r.output
    assert "--path 'start.7=1'" in r.output and "--set" not in r.output


def test_format_and_out_suffix_must_agree(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = run("five_bar_paper", "--out", "m.svg", "--plot-format", "pdf")
    assert r.exit_code == 2, r.output
    assert "--plot-format pdf: --out m.svg has suffix .svg" in r.output
    assert not list(tmp_path.iterdir())
    # agreeing (any case), unknown suffix, or no --out: --plot-format decides (--format, its
    # old name, still works)
    assert run("five_bar_paper", "--out", "a.SVG", "--plot-format", "svg").exit_code == 0
    assert run("five_bar_paper", "--out", "b.img", "--format", "pdf").exit_code == 0
    assert run("five_bar_paper", "--plot-format", "pdf").exit_code == 0
    assert (tmp_path / "a.SVG").read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "b.img").read_bytes().startswith(b"%PDF")
    folder = tmp_path / "scp-out" / "five_bar_paper"
    assert (folder / "map.pdf").read_bytes().startswith(b"%PDF")
    # no --plot-format: the suffix decides; the default is where every command writes
    r = run("five_bar_paper")
    assert (r.exit_code, r.stdout) == (0, "")
    assert r.stderr.startswith(f"wrote {Path('scp-out/five_bar_paper/map.png')} (4 working-mode")
    assert (folder / "map.png").read_bytes().startswith(b"\x89PNG")


def test_out_creates_missing_folders_and_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    r = run("five_bar_paper", "--out", "new/deeper/m.png")
    assert r.exit_code == 0, r.output
    assert (tmp_path / "new/deeper/m.png").read_bytes().startswith(b"\x89PNG")
    help_text = runner.invoke(app, ["map", "--help"]).output.replace("│", " ")
    help_text = " ".join(help_text.split())  # rich wraps help inside a box
    assert "missing folders are created" in help_text


def test_map_scenario_takes_the_mechanism_from_the_scenario(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    new = run("five_bar_paper", "-o", "new.png")
    old = run("five_bar_paper", "--scenario", "five_bar_paper", "-o", "old.png")
    assert new.exit_code == old.exit_code == 0
    assert new.stderr.replace("new.png", "x") == old.stderr.replace("old.png", "x")
    assert (tmp_path / "new.png").read_bytes() == (tmp_path / "old.png").read_bytes()
    # a mechanism alone (no scenario of that name) still maps without a path
    r = run("rrr3_symmetric", "-o", "m.png", "-q")
    assert (r.exit_code, r.stdout, r.stderr) == (0, "", "")
