"""``scp show``: the model at the start point."""

from __future__ import annotations

from typing import Annotated

import typer
from rich.markup import escape

from sccli.cli.common import ScenarioArg, SetOption, echo_raw, out, user_errors
from sccli.core.point import describe_point
from sccli.report.files import to_json
from sccli.report.show import render_point
from sccli.spec import load_scenario


def show(
    scenario: ScenarioArg,
    fmt: Annotated[
        str, typer.Option("--format", "-f", help="Output format: table or json.")
    ] = "table",
    sets: SetOption = None,
) -> None:
    """Show eta, the augmented Jacobian J, nu and the point's class at the scenario's start."""
    with user_errors():
        if fmt not in ("table", "json"):
            from sccli.spec import SpecError

            raise SpecError(f"--format: expected table or json, got {fmt!r}")
        sc_ = load_scenario(scenario, sets or [])
        tol, near = sc_.tolerances
        report = describe_point(sc_.mechanism, sc_.path, sc_.q0, tol, near)
    if fmt == "json":
        data = {
            "schema": "sccli.show/1",
            "scenario": sc_.name,
            "mechanism": sc_.mechanism.name,
            "start": sc_.start_note,
            **report.to_dict(),
        }
        echo_raw(to_json(data))
        return
    caption = f"{sc_.path.describe()}; start: {sc_.start_note}"
    title = escape(f"{sc_.name}: {sc_.mechanism.name} at the start point")
    out.print(render_point(report, title, escape(caption)))
