"""Help texts: every command's help ends with 2-4 examples that parse, `scp --help` shows each
whole one-line summary, and shell completion is offered (typer's own)."""

from __future__ import annotations

import inspect
import shlex
import subprocess
import sys

import pytest
import typer
from typer.testing import CliRunner

from sccli.cli import app
from sccli.cli.examples import EXAMPLES

runner = CliRunner()
GROUP = typer.main.get_command(app)
COMMANDS = sorted(GROUP.commands)


def help_text(args, width: int) -> str:
    result = runner.invoke(app, [*args, "--help"], env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    return result.stdout


def test_every_command_has_examples():
    assert sorted(EXAMPLES) == COMMANDS


@pytest.mark.parametrize("width", [80, 120])
@pytest.mark.parametrize("name", COMMANDS)
def test_help_ends_with_two_to_four_examples(name, width):
    text = help_text([name], width)
    head, tail = text.rsplit("\n  Examples:\n", 1)
    lines = tail.rstrip("\n").split("\n")
    assert 2 <= len(lines) <= 4
    assert lines == [f"    {e}" for e in EXAMPLES[name]]
    assert "Options:" in head  # the examples come after the options
    assert all(len(line) <= width for line in text.splitlines())


@pytest.mark.parametrize("name", COMMANDS)
def test_examples_are_real_commands_with_known_options(name):
    for example in EXAMPLES[name]:
        words = shlex.split(example.split(" > ")[0])
        assert words[:2] == ["scp", name]
        command = GROUP.commands[name]
        # parsing checks every option and argument (unknown ones raise a usage error)
        command.make_context(name, words[2:])


@pytest.mark.parametrize("width", [80, 120])
def test_top_help_shows_every_whole_summary(width):
    text = help_text([], width)
    listing = " ".join(text.split("Commands:", 1)[1].split())
    for name, command in GROUP.commands.items():
        summary = inspect.getdoc(command.callback).split("\n", 1)[0]
        assert f"{name} {summary}" in listing
        assert "..." not in listing
    assert all(len(line) <= width for line in text.splitlines())


def test_summaries_fit_on_one_line_at_80_columns():
    text = help_text([], 80)
    commands = text.split("Commands:\n", 1)[1].splitlines()
    assert len([line for line in commands if line.strip()]) == len(COMMANDS)


def test_shell_completion_is_offered():
    text = help_text([], 120)
    assert "--install-completion" in text and "--show-completion" in text
    # typer detects the shell from the parent process: run scp from bash, as a user would
    command = f"{shlex.quote(sys.executable)} -m sccli --show-completion; exit $?"  # no exec
    result = subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "_SCP_COMPLETE=complete_bash" in result.stdout
