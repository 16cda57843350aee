"""`scp show` on equation specs: the examples work, hostile expressions are refused with exit 2
and the offending token, and nothing in them is ever executed."""

import builtins
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from sccli.cli import app
from sccli.core import sc
from sccli.spec import Field, SpecError, build_mechanism, load_scenario

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
runner = CliRunner()

GOOD = [
    "0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)",
    "0.5*((x + a - l*cos(t2))**2 + (y - l*sin(t2))**2 - m**2)",
]


def scenario(constraint=GOOD[0], start=None, path_start=(0.0, -1.5)) -> dict:
    return {
        "mechanism": {
            "type": "equations",
            "outputs": ["x", "y"],
            "actuators": ["t1", "t2"],
            "params": {"a": 1.0, "l": 1.0, "m": 1.12},
            "constraints": [constraint, GOOD[1]],
        },
        "path": {"type": "line", "start": list(path_start), "angle": "135deg"},
        "start": start if start is not None else {"theta": ["-90deg", "-90deg"]},
    }


def show(tmp_path, doc, *args):
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return runner.invoke(app, ["show", str(spec), *args])


@pytest.mark.parametrize("name", ["five_bar_equations", "five_bar_coupled"])
def test_examples_show_a_point_on_the_manifold_with_the_builtin_nu(name):
    result = runner.invoke(app, ["show", str(EXAMPLES / f"{name}.yaml"), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["eta_norm"] < 1e-12 and "Newton" in data["start"]
    assert data["classification"]["kind"] == "regular"
    # The same point in the built-in model (theta = A^-1 u for the coupled example).
    a_inv = np.eye(2) if name == "five_bar_equations" else np.array([[1, -1], [-1, 2]])
    theta = a_inv @ np.array(data["theta"])
    builtin = load_scenario("five_bar_paper")
    lin = sc.linearize(builtin.mechanism, builtin.path, np.concatenate([[data["s"]], theta]))
    assert np.linalg.norm(lin.eta) < 1e-12
    # nu_0 = det J_theta is invariant (det A = 1); for the diagonal model all of nu agrees.
    assert data["nu"][0] == pytest.approx(lin.nu()[0], abs=1e-12)
    if name == "five_bar_equations":
        np.testing.assert_allclose(data["nu"], lin.nu(), atol=1e-12)


def test_table_output_works_too():
    result = runner.invoke(app, ["show", str(EXAMPLES / "five_bar_equations.yaml")])
    assert result.exit_code == 0, result.output
    assert "regular" in result.stdout and "Newton" in result.stdout


HOSTILE = [
    ("x.__class__", "attribute access", "x.__class__"),
    ("x.__class__.__mro__[1].__subclasses__()", "attribute access", "__subclasses__"),
    ("__import__('os').system('echo hi')", "not allowed", "__import__"),
    ("__builtins__", "names starting with '_'", "__builtins__"),
    ("x + __name__", "names starting with '_'", "__name__"),
    ("(lambda: 1)() + x", "lambda", "lambda: 1"),
    ("sin(t1 for t1 in (1, 2))", "comprehension", "t1 for t1 in"),
    ("[x for x in (1,)]", "comprehension", "[x for x in (1,)]"),
    ("x[0]", "subscript", "x[0]"),
    ("x + 'abc'", "strings", "'abc'"),
    ("sin(x=1)", "keyword arguments", "x=1"),
    ("atan2(*t1)", "starred", "*t1"),
    ("(t1 := 5) + x", "assignment expression", "t1 := 5"),
    ("x" + "+x" * 1200, "too long", "+x"),
    ("(" * 60 + "x" + ")" * 60, "nested deeper", "("),
    ("x**10**10", "exponent too large", "10**10"),
    ("x**t1", "must be a constant", "t1"),
    ("x + foo", "undeclared name", "foo"),
    ("open('pwned', 'w')", "not allowed", "open"),
    ("eval('x')", "not allowed", "eval"),
    ("getattr(x, 'real')", "not allowed", "getattr"),
    ("x // 2", "operator not allowed", "x // 2"),
    ("x if t1 else y", "conditional expression", "x if t1 else y"),
    ("x < y", "comparison", "x < y"),
    ("f'{x}' + x", "f-string", "f'{x}'"),
    ("1j*x", "only real numbers", "1j"),
    ("x + True", "only real numbers", "True"),
    ("x + \u03b8", "character not allowed", "\u03b8"),
    ("x +* y", "syntax error", "*"),
    ("*".join(f"sin(x*t1 + {i})" for i in range(80)), "too large to compile", "at most 50000"),
]


@pytest.mark.parametrize(("expr", "problem", "token"), HOSTILE, ids=[h[1] for h in HOSTILE])
def test_hostile_expression_is_refused_with_exit_2_and_its_token(tmp_path, expr, problem, token):
    result = show(tmp_path, scenario(expr))
    assert result.exit_code == 2, result.output
    message = result.stderr
    assert "spec.yaml: mechanism.constraints[0]:" in message
    assert problem in message and token in message
    assert "Traceback" not in result.output and result.stdout == ""


# Expressions that would leave a trace if any part of them ran.
ATTACKS = [
    "__import__('os').system('touch pwned_system')",
    "open('pwned_open', 'w').write('x')",
    "(lambda: open('pwned_lambda', 'w'))()",
    "[open('pwned_comp', 'w') for _ in (1,)]",
    "x.__class__.__init__.__globals__['__builtins__']['open']('pwned_attr', 'w')",
    "globals().__setitem__('SCCLI_PWNED', 1)",
    "setattr(__builtins__, 'SCCLI_PWNED', 1)",
    "(SCCLI_PWNED := 1) + x",
    "exec('import builtins; builtins.SCCLI_PWNED = 1')",
]


def test_nothing_in_a_refused_expression_is_executed(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    events = []
    recording = [False]

    def hook(event, args):  # process-wide and permanent, so it records only when asked
        if recording[0] and event in ("exec", "os.system", "subprocess.Popen", "open"):
            events.append((event, str(args)[:80]))

    sys.addaudithook(hook)
    for attack in ATTACKS:
        result = show(tmp_path, scenario(attack))  # the CLI: exit 2
        assert result.exit_code == 2, (attack, result.output)
        recording[0] = True  # the library call alone (typer itself evals annotations)
        try:
            with pytest.raises(SpecError):
                load_scenario(str(tmp_path / "spec.yaml"))
        finally:
            recording[0] = False
    assert sorted(p.name for p in tmp_path.iterdir()) == ["spec.yaml"]
    assert not hasattr(builtins, "SCCLI_PWNED")
    import sccli.spec.equations as builder
    import sccli.spec.expressions as parser

    assert "SCCLI_PWNED" not in vars(parser) and "SCCLI_PWNED" not in vars(builder)
    opened = [e for e in events if e[0] == "open" and "spec.yaml" not in e[1]]
    executed = [e for e in events if e[0] != "open"]
    assert executed == [] and opened == [], events  # no code ran, no process, no file


def test_valid_specs_never_reach_a_string_parser(monkeypatch):
    import sympy.parsing.sympy_parser as sympy_parser

    calls = []
    monkeypatch.setattr(sympy_parser, "parse_expr", lambda *a, **k: calls.append(a))
    entry = scenario()["mechanism"]
    mech = build_mechanism(Field(entry, "mechanism", "test.yaml"))
    assert mech.eta(np.array([0.0, -1.5]), np.array([-1.0, -2.0])).shape == (2,)
    assert calls == []


def test_modes_are_refused_for_equation_mechanisms(tmp_path):
    result = show(tmp_path, scenario(start={"modes": [1, -1]}))
    assert result.exit_code == 2
    assert "start.modes" in result.stderr and "start.theta" in result.stderr
    result = show(tmp_path, scenario(start={"s": 0.0}))
    assert result.exit_code == 2 and "give start.theta" in result.stderr


def test_newton_failure_names_start_theta(tmp_path):
    result = show(tmp_path, scenario(path_start=(0.0, 5.0)))
    assert result.exit_code == 2
    assert "spec.yaml: start.theta:" in result.stderr and "did not reach eta = 0" in result.stderr
    result = show(tmp_path, scenario(constraint="sqrt(x - 10) + t1"))
    assert result.exit_code == 2
    assert "start.theta:" in result.stderr and "not finite" in result.stderr


@pytest.mark.parametrize(
    ("change", "field", "text"),
    [
        ({"outputs": ["x", "sin"]}, "mechanism.outputs[1]", "reserved"),
        ({"actuators": ["x", "t2"]}, "mechanism.actuators[0]", "already declared"),
        ({"actuators": ["t1", "_t"]}, "mechanism.actuators[1]", "expected a name"),
        ({"actuators": ["t1"]}, "mechanism.actuators", "one actuator per output"),
        ({"params": {"lambda": 1.0}}, "mechanism.params.lambda", "reserved"),
        ({"params": {"a": "big"}}, "mechanism.params.a", "expected a number"),
        ({"constraints": [GOOD[0]]}, "mechanism.constraints", "expected 2 constraints"),
        ({"constraints": [GOOD[0], "x + y"]}, "mechanism.constraints[1]", "any actuator"),
        ({"constraints": [GOOD[0], "t2**2 - 1"]}, "mechanism.constraints[1]", "any output"),
        ({"constraints": [GOOD[0], 3]}, "mechanism.constraints[1]", "expected a string"),
        ({"scale": -1}, "mechanism.scale", "positive"),
        ({"typo": 1}, "mechanism.typo", "unknown field"),
    ],
)
def test_bad_declarations_name_their_field(tmp_path, change, field, text):
    doc = scenario()
    doc["mechanism"].update(change)
    result = show(tmp_path, doc)
    assert result.exit_code == 2, result.output
    assert f"{field}:" in result.stderr and text in result.stderr


def test_sympy_is_imported_only_for_equation_specs():
    code = (
        "import sys; from sccli.spec import load_scenario; load_scenario('five_bar_paper');"
        "a = 'sympy' in sys.modules; load_scenario(sys.argv[1]); print(a, 'sympy' in sys.modules)"
    )
    example = str(EXAMPLES / "five_bar_equations.yaml")
    out = subprocess.run([sys.executable, "-c", code, example], capture_output=True, text=True)
    assert out.stdout.split() == ["False", "True"], out.stderr
