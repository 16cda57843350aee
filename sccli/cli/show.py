"""``scp show``: the model at the start point."""

from typing import Annotated

from sccli.cli.common import (
    ScenarioArg,
    SetOption,
    check_format,
    echo_raw,
    format_option,
    out,
    quiet_option,
    titled,
    user_errors,
    verbose_option,
)
from sccli.core.point import describe_point
from sccli.report.files import to_json
from sccli.spec import load_scenario


def show(
    scenario: ScenarioArg,
    fmt: Annotated[str, format_option()] = "table",
    quiet: Annotated[bool, quiet_option("Print only the point's class.")] = False,
    verbose: Annotated[bool, verbose_option("Also print every scale-free measure.")] = False,
    sets: SetOption = None,
) -> None:
    """eta, J, nu and the class of the scenario's start point.

    J = [j_s | J_theta] is the augmented Jacobian and nu the null space function (paper
    eq. 8-9) at the start; the class is regular, S1..S4 or a near-event.
    """
    from sccli.report.show import classification_text, point_sheets, render_point

    with user_errors():
        check_format(fmt)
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
    if fmt == "csv":
        echo_raw(point_sheets(report, "")[0].csv())
        return
    line = classification_text(report.point_class)
    if quiet:
        out.print(line)
        return
    caption = f"{sc_.path.describe()}; start: {sc_.start_note}"
    out.print(render_point(report, f"{titled(sc_)} at the start point", caption, out.width))
    if verbose:
        values = report.point_class.values
        out.print("measures: " + ", ".join(f"{k} {v:.4g}" for k, v in values.items()))
