"""Progress: nothing for short work or a non-terminal stderr; past the delay a bar that names
each stage after the computation (post-processing, writing), never a silent 100%."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from sccli.cli import progress as progress_module
from sccli.cli.progress import LazyProgress


@pytest.fixture
def terminal(monkeypatch):
    buffer = io.StringIO()
    console = Console(file=buffer, force_terminal=True, width=120, color_system=None)
    monkeypatch.setattr(progress_module, "err", console)
    return buffer


def test_stages_are_named_on_the_bar(terminal):
    with LazyProgress("tracking x", delay=0.0, after="finding the singular points") as bar:
        bar(0.5)
        bar.bar.refresh()
        assert "tracking x" in terminal.getvalue()
        bar(1.0)
        bar.bar.refresh()
        assert "tracking x: finding the singular points" in terminal.getvalue()
        bar.stage("writing run/trajectory.csv")
        bar.bar.refresh()
        assert "writing run/trajectory.csv" in terminal.getvalue()
        bar.stage("encoding a.gif")
        bar.steps(3, 10)
        bar.bar.refresh()
        assert " 30%" in terminal.getvalue()
    assert bar.bar is None  # closed on leaving


def test_nothing_before_the_delay(terminal):
    with LazyProgress("tracking x", delay=60.0) as bar:
        bar(0.5)
        bar.stage("writing")
    assert terminal.getvalue() == ""


def test_nothing_when_stderr_is_not_a_terminal(monkeypatch):
    buffer = io.StringIO()
    monkeypatch.setattr(progress_module, "err", Console(file=buffer, force_terminal=False))
    with LazyProgress("tracking x", delay=0.0) as bar:
        bar(1.0)
        bar.stage("writing")
    assert buffer.getvalue() == ""
