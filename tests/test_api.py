"""The public Python API: ``import sccli`` stays light, the functions take a Scenario or a name,
and ``to_dict()`` is exactly the JSON the command line prints."""

from __future__ import annotations

import doctest
import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

import sccli
from sccli.cli import app

runner = CliRunner()
PUBLIC = ["Classification", "Comparison", "Scenario", "SpecError", "Tracking", "__version__",
          "classify", "compare", "load_scenario", "track"]  # fmt: skip


def cli_json(*args) -> dict:
    result = runner.invoke(app, [str(a) for a in args])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def paper():
    return sccli.load_scenario("five_bar_paper")


def test_public_names_are_listed_and_shown_by_dir():
    assert sorted(sccli.__all__) == sorted(PUBLIC)
    assert set(PUBLIC) <= set(dir(sccli))
    for name in PUBLIC:
        assert getattr(sccli, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        sccli.nope  # noqa: B018


def test_import_sccli_loads_no_numpy():
    code = "import sys, sccli; print('numpy' in sys.modules, 'sccli.api' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_docstring_examples_run():
    import sccli.api

    failed, attempted = doctest.testmod(sccli.api, optionflags=doctest.ELLIPSIS)
    assert attempted >= 6
    assert failed == 0


def test_classify_to_dict_is_the_cli_json(paper):
    api = sccli.classify(paper).to_dict()
    assert api == cli_json("classify", "five_bar_paper", "--format", "json")
    # the same by name, and events carry the CLI's default direction and order
    assert sccli.classify("five_bar_paper").to_dict() == api
    assert [e["label"] for e in api["events"]] == ["S1", "S1", "P", "near-S2", "P", "S1", "S1"]


def test_classify_options_as_on_the_command_line(paper):
    api = sccli.classify(paper, direction="both", near_tol=0.01).to_dict()
    cli = cli_json("classify", "five_bar_paper", "-f", "json", "--direction", "both",
                   "--near-tol", "0.01")  # fmt: skip
    assert api == cli
    assert api["settings"]["direction"] == "both" and api["settings"]["near_tol"] == 0.01


def test_classify_option_errors_name_the_option(paper):
    with pytest.raises(sccli.SpecError, match=r"^classify\(\): tol: expected a positive number"):
        sccli.classify(paper, tol=-1)
    with pytest.raises(sccli.SpecError, match=r"^classify\(\): direction: expected \+1, -1 or b"):
        sccli.classify(paper, direction=2)


def test_track_to_dict_is_the_summary_the_cli_writes(paper, tmp_path):
    run = sccli.track(paper, duration=1.5, rate=500)
    runner.invoke(app, ["track", "five_bar_paper", "--duration", "1.5", "--rate", "500",
                        "--out", str(tmp_path)])  # fmt: skip
    written = json.loads((tmp_path / "summary.json").read_text())
    assert run.to_dict() == written
    assert written["settings"]["duration"] == 1.5 and written["settings"]["rate"] == 500


def test_track_events_have_a_top_level_kind(paper):
    run = sccli.track(paper, duration=1.5)
    (event,) = run.events
    assert (event.kind, event.label, event.chains) == ("S1", "S1", (2,))
    assert event.kind == event.point.kind and event.s == event.q[0]
    assert run.to_dict()["events"][0]["kind"] == "S1"
    assert run.status == "completed" and run.t[-1] == pytest.approx(1.5)  # falls through


def test_track_of_a_loaded_scenario_keeps_its_overrides(paper):
    turned = sccli.load_scenario(paper, ["path.angle=120deg"])
    assert turned.document["path"]["angle"] == "120deg"
    run = sccli.track(turned, duration=0.5, gain=[5, 20])
    assert run.settings.gain.tolist() == [5.0, 20.0]
    assert run.scenario.document["path"]["angle"] == "120deg"
    assert paper.document["path"]["angle"] == "135deg"  # the loaded one is unchanged


def test_track_b_sets_the_value_of_a_profile():
    run = sccli.track("hexa_paper", duration=4.0, b=2.0e6, rate=200)
    assert run.settings.to_dict()["b"].startswith("quintic 2e+06")


def test_compare_to_dict_is_the_cli_json(paper):
    api = sccli.compare(paper, duration=2.0, rate=500, ramp=0.5).to_dict()
    cli = cli_json("compare", "five_bar_paper", "--duration", "2", "--rate", "500",
                   "--ramp", "0.5", "--format", "json")  # fmt: skip
    assert api == cli
    assert [m["method"] for m in api["methods"]] == ["SC", "resolved-rate", "DLS"]


def test_compare_limit_errors(paper):
    with pytest.raises(sccli.SpecError, match="^damping: expected a positive finite number"):
        sccli.compare(paper, duration=2.0, damping=0)
    with pytest.raises(TypeError, match="unknown compare option 'dampnig'"):
        sccli.compare(paper, duration=2.0, dampnig=0.1)


def test_not_a_scenario_is_refused():
    with pytest.raises(sccli.SpecError, match="expected a scenario, a scenario name or a path"):
        sccli.classify(42)


def test_low_level_functions_stay_available(paper):
    from sccli.curve.classify import classify
    from sccli.motion.track import track

    low = classify(paper.mechanism, paper.path, paper.q0)
    assert [e.label for e in low.events] == [e.label for e in sccli.classify(paper).events]
    run = track(paper.mechanism, paper.path, paper.q0, paper.track_settings)
    assert run.status == "completed"


def test_readme_python_api_example_runs():
    from pathlib import Path

    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    section = readme.split("## Python API", 1)[1].split("\n## ", 1)[0]
    example = section.split("```pycon\n", 1)[1].split("```", 1)[0]
    test = doctest.DocTestParser().get_doctest(example, {}, "README Python API", "README.md", 0)
    assert len(test.examples) == 10
    result = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS).run(test)
    assert result.failed == 0


def test_docs_stand_alone():
    """README and docs/ point to nothing outside the repository and name the paper."""
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    pages = [root / "README.md", *sorted((root / "docs").glob("*.md"))]
    names = {p.name for p in pages}
    assert {"conventions.md", "mechanisms.md", "outputs.md", "ci.md"} <= names
    for page in pages:
        text = page.read_text()
        if page.name != "reproduction.md":  # generated by scripts/reproduce.py
            assert "DESIGN" not in text and "../shared" not in text, page.name
        for target in __import__("re").findall(r"\]\(((?!https?:|#)[^)#]+)", text):
            assert (page.parent / target).exists(), (page.name, target)
    readme = (root / "README.md").read_text()
    assert "Requires Python 3.10 or later." in readme
    assert "Instantaneous-Self-Motion Type Singularities" in readme
