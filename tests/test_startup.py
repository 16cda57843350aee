"""Start-up: ``scp --help`` and ``--version`` import neither numpy nor rich; no command that
does not need it imports ``scipy.optimize``; the lazily loaded commands are the same commands."""

from __future__ import annotations

import inspect
import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from sccli.cli import COMMANDS, app
from sccli.cli.lazy import docstring

PROBE = """
import json, sys
sys.argv = ["scp", *json.loads(sys.argv[1])]
from sccli.cli import main
try:
    main()
except SystemExit:
    pass
heavy = ("numpy", "rich", "scipy", "yaml", "matplotlib", "sympy")
print(json.dumps(sorted({m.split(".")[0] for m in sys.modules if m.startswith(heavy)}
                        | {m for m in sys.modules if m.startswith("scipy.optimize")})))
"""


def imported(*args: str) -> list[str]:
    """Top-level heavy packages (and scipy.optimize) imported by ``scp ARGS`` in a fresh process."""
    run = subprocess.run([sys.executable, "-c", PROBE, json.dumps(args)], capture_output=True,
                         text=True, check=True)  # fmt: skip
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("args", [("--help",), ("--version",), ()])
def test_help_and_version_import_no_heavy_package(args):
    assert imported(*args) == []


@pytest.mark.parametrize("args", [("classify", "five_bar_paper", "-q"), ("show", "five_bar_paper")])
def test_commands_do_not_import_scipy_optimize(args):
    loaded = imported(*args)
    assert "numpy" in loaded  # the probe sees the command's imports
    assert not any(m.startswith("scipy.optimize") for m in loaded)


def test_help_lists_every_command_with_its_docstring():
    result = CliRunner().invoke(app, ["--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    rows = [line.split(maxsplit=1) for line in result.output.split("Commands:")[1].splitlines()
            if line.strip()]  # fmt: skip
    assert [row[0] for row in rows] == list(COMMANDS)
    shown = dict(rows)
    for name, target in COMMANDS.items():
        module, function = target.split(":")
        func = getattr(__import__(module, fromlist=[function]), function)
        assert docstring(target) == inspect.getdoc(func)
        words = inspect.getdoc(func).split()
        assert shown[name].split()[:3] == words[:3]


def test_a_lazy_command_runs_and_a_typo_is_suggested():
    runner = CliRunner()
    assert runner.invoke(app, ["scenarios"]).exit_code == 0
    typo = runner.invoke(app, ["clasify", "five_bar_paper"])
    assert typo.exit_code == 2
    assert "classify" in typo.output


ENVIRONMENT_PROBE = """
import gc, json, os, sys
sys.argv = ["scp", "scenarios"]
from sccli.cli import main
try:
    main()
except SystemExit:
    pass
print(json.dumps([os.environ.get("OPENBLAS_NUM_THREADS"), gc.isenabled()]))
"""


@pytest.mark.parametrize("given", [None, "3"])
def test_scp_runs_one_blas_thread_unless_told_and_leaves_collection_on(given):
    import os

    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    run = subprocess.run([sys.executable, "-c", ENVIRONMENT_PROBE], capture_output=True,
                         text=True, check=True, env=env)  # fmt: skip
    threads, collecting = json.loads(run.stdout.strip().splitlines()[-1])
    assert threads == (given or "1")
    assert collecting
