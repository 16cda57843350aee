"""``scp scenarios`` and ``scp mechanisms``: what is built in."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.syntax import Syntax
from rich.table import Table

from sccli.cli.common import echo_raw, out, user_errors
from sccli.spec import build_mechanism, known_mechanisms, known_scenarios
from sccli.spec.fields import Field
from sccli.spec.library import library_path
from sccli.spec.scenario import scenario_file


def scenarios(
    name: Annotated[
        str, typer.Argument(help="Print this built-in scenario's YAML (to copy and edit).")
    ] = "",
) -> None:
    """List the built-in scenarios, or print one as YAML."""
    with user_errors():
        if name:
            from sccli.spec.yamlio import read_text

            text = read_text(scenario_file(name))
            if out.is_terminal:
                out.print(Syntax(text, "yaml"))
            else:  # redirected: the file exactly, so that `> my.yaml` gives a usable copy
                echo_raw(text)
            return
        table = Table(title="built-in scenarios", title_justify="left")
        table.add_column("name")
        table.add_column("description")
        from sccli.spec.yamlio import read_yaml

        for s in known_scenarios():
            doc = read_yaml(scenario_file(s)) or {}
            table.add_row(s, str(doc.get("description", "")))
        out.print(table)


def mechanisms() -> None:
    """List the built-in mechanism library (mechanisms.yaml)."""
    with user_errors():
        table = Table(title=f"mechanism library ({library_path().name})", title_justify="left")
        for col in ("name", "type", "n", "platform", "description"):
            table.add_column(col)
        for name in known_mechanisms():
            m = build_mechanism(Field(name, "mechanism", "library"))
            table.add_row(name, m.kind, str(m.n), m.platform.name, m.description)
        out.print(table)
