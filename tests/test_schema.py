"""``scp schema`` / ``scp validate``: the JSON Schema is generated from the field registry the
validators use, every shipped scenario passes it (checked with the jsonschema package), and a
broken file is refused by both with the same field named."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from typer.testing import CliRunner

from sccli.cli import app
from sccli.cli.schema import SCHEMA_FILE, schema_text
from sccli.motion.integrate import INTEGRATORS
from sccli.motion.profiles import PROFILES
from sccli.spec import known_mechanisms, library
from sccli.spec.library import MECHANISM_TYPES
from sccli.spec.registry import BLOCKS
from sccli.spec.scenario import PATH_BUILDERS, SCENARIO_DIR

ROOT = Path(__file__).resolve().parent.parent
#: Scenario files shipped (the examples' sweep_*.yaml are sweep files, checked in test_examples).
SHIPPED = sorted(SCENARIO_DIR.glob("*.yaml")) + sorted(
    p for p in (ROOT / "examples").glob("*.yaml") if not p.name.startswith("sweep_")
)
runner = CliRunner()


@pytest.fixture(scope="module")
def schema():
    data = json.loads(schema_text())
    jsonschema.Draft7Validator.check_schema(data)
    return data


def schema_fields(schema, document) -> list[str]:
    """The dotted fields the schema complains about, written as scp writes them."""
    fields = []
    for error in leaves(jsonschema.Draft7Validator(schema).iter_errors(document)):
        path = ""
        for part in error.absolute_path:
            path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else part)
        if error.validator == "additionalProperties":
            extra = sorted(set(error.instance) - set(error.schema["properties"]))
            path = f"{path}.{extra[0]}" if path else extra[0]
        fields.append(path)
    return fields


def leaves(errors) -> list:
    """The errors themselves, or for anyOf/oneOf those of the deepest alternative."""
    out = []
    for error in errors:
        if not error.context:
            out.append(error)
            continue
        inner = leaves(error.context)
        deepest = max(len(e.absolute_path) for e in inner)
        out += [e for e in inner if len(e.absolute_path) == deepest]
    return out


def test_shipped_schema_file_is_the_generated_one():
    assert SCHEMA_FILE.read_text() == schema_text()


def test_scp_schema_prints_it_and_writes_it(tmp_path):
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0 and result.stdout == schema_text()
    target = tmp_path / "s.json"
    result = runner.invoke(app, ["schema", "-o", str(target)])
    assert result.exit_code == 0 and target.read_text() == schema_text()
    assert result.stdout == "" and result.stderr == f"wrote {target}\n"


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scenario_is_valid_and_names_the_schema(schema, path):
    text = path.read_text()
    first = text.splitlines()[0]
    assert first.startswith("# yaml-language-server: $schema=")
    target = (path.parent / first.split("=", 1)[1]).resolve()
    assert target == SCHEMA_FILE.resolve()
    assert schema_fields(schema, yaml.safe_load(text)) == []


@pytest.mark.parametrize("name", known_mechanisms())
def test_library_mechanisms_are_valid_inline_mechanisms(schema, name):
    document = {"mechanism": library()[name], "path": {"start": [0, 0], "angle": 0}}
    assert schema_fields(schema, document) == []


def test_schema_describes_fields_with_units_and_defaults(schema):
    run = schema["definitions"]["run"]["properties"]
    assert run["duration"]["description"] == "Simulated time (s)"
    assert run["duration"]["default"] == 10.0
    assert run["rate"]["description"].endswith("(Hz)")
    assert schema["definitions"]["classify"]["properties"]["tol"]["default"] == 1e-6
    assert schema["required"] == ["mechanism", "path"]
    assert schema["properties"]["mechanism"]["anyOf"][0]["enum"] == known_mechanisms()


def test_registry_choices_are_the_validators_registries():
    def values(block, name):
        return {s.name: s for s in BLOCKS[block]}[name].values

    assert sorted(values("run", "integrator")) == sorted(INTEGRATORS)
    assert sorted(values("run.b", "profile")) == sorted(PROFILES)
    assert sorted(b.split(".")[1] for b in BLOCKS if b.startswith("path.")) == sorted(PATH_BUILDERS)
    assert sorted(b.split(".")[1] for b in BLOCKS if b.startswith("mechanism.")) == sorted(
        MECHANISM_TYPES
    )


BROKEN = [
    ("run.duration=-1", "run.duration", "expected a positive number, got -1"),
    ("run.durat=2", "run.durat", "unknown field; expected one of: duration, b, gain"),
    ("classify.tol=0", "classify.tol", "expected a positive number, got 0"),
    ("run.integrator=euler", "run.integrator", "expected one of adaptive, rk4, got 'euler'"),
    ("start.theta=[a,b]", "start.theta[0]", "expected a number or an angle like"),
    ("run.b.sign=2", "run.b.sign", "expected +1 or -1, got 2"),
    ("colour=red", "colour", "unknown field; expected one of: name, description"),
]


@pytest.mark.parametrize("assignment, field, message", BROKEN, ids=[b[1] for b in BROKEN])
def test_broken_scenario_is_refused_naming_the_same_field(schema, tmp_path, assignment, field,
                                                          message):  # fmt: skip
    from sccli.spec.overrides import apply_overrides

    base = "hexa_paper" if assignment.startswith("run.b.") else "five_bar_paper"
    document = yaml.safe_load((SCENARIO_DIR / f"{base}.yaml").read_text())
    document = apply_overrides(document, [assignment])
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(document))
    assert field in schema_fields(schema, document)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout.startswith(f"{path}: {field}: {message}")
    assert result.stdout.count("\n") == 1
    assert result.stderr == "1 of 1 file(s) invalid\n"


def test_validate_many_files_one_line_each(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("mechanism: five_bar_paper\npath: {type: line, start: [0, -1.5]}\n")
    result = runner.invoke(app, ["validate", "five_bar_paper", str(bad), "examples/nope.yaml"])
    assert result.exit_code == 2
    assert result.stdout == (
        "five_bar_paper: ok\n"
        f"{bad}: path: give exactly one of 'angle' (planar) or 'direction'\n"
        "examples/nope.yaml: no such scenario file\n"
    )
    assert result.stderr == "2 of 3 file(s) invalid\n"
    quiet = runner.invoke(app, ["validate", "-q", *map(str, SHIPPED)])
    assert (quiet.exit_code, quiet.stdout) == (0, "")


def test_validate_verbose_says_what_a_file_describes():
    result = runner.invoke(app, ["validate", "-v", "five_bar_paper"])
    assert result.exit_code == 0
    assert result.stdout == (
        "five_bar_paper: ok: five_bar_paper (planar_rotary_rod, 2 chains); line through"
        " (0, -1.5) along (-0.7071, 0.7071); explicit theta\n"
    )
