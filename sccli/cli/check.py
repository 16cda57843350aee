"""``scp check``: a CI gate over many scenarios in one process."""

from pathlib import Path
from typing import Annotated

import typer

from sccli.cli.common import (
    EXIT_CHECK,
    EXIT_COMPUTE,
    EXIT_USAGE,
    err,
    out,
    output_file,
    user_errors,
)


def check(
    sources: Annotated[
        list[str],
        typer.Argument(
            metavar="FILE_OR_DIR...",
            help="Scenario files, folders of them (*.yaml, searched recursively) or built-in"
            " scenario names.",
        ),
    ],
    fail_on: Annotated[
        str,
        typer.Option(
            "--fail-on",
            metavar="KINDS",
            help="Fail a scenario with an event of these kinds, e.g. S3,S4 or B (as classify"
            " --fail-on; near-events only when named, e.g. near-S2).",
        ),
    ] = "",
    max_error: Annotated[
        float,
        typer.Option(
            "--max-error",
            metavar="X",
            help="Also track each scenario (its run block); fail when max |eta| after the"
            " transient exceeds X.",
        ),
    ] = None,
    junit: Annotated[
        Path,
        typer.Option("--junit", metavar="FILE", help="Write a JUnit XML report to FILE."),
    ] = None,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="Print only the scenarios that do not pass.")
    ] = False,
    verbose: Annotated[
        bool,
        typer.Option("--verbose", "-v", help="Give every gate's reason, also for failing ones."),
    ] = False,
) -> None:
    """CI gate: classify (and track) many scenarios, one line each.

    Runs classify on every scenario (and track, with --max-error) in one process and
    applies the gates.

    Exit code 0: every scenario passes; 1: a gate failed; 2: bad input (a file or an option);
    3: a run could not be completed.

    """
    from sccli.check import check_scenario, parse_gates, scenario_files
    from sccli.check.junit import junit_xml
    from sccli.report.files import write_atomic

    with user_errors():
        # a new gate (e.g. --max-torque) is one option above and one entry here
        gates = parse_gates({"fail_on": fail_on, "max_error": max_error})
        files = scenario_files(sources)
        if junit is not None:
            output_file(junit, "--junit")
    checks = []
    for source in files:
        result = check_scenario(source, gates)
        checks.append(result)
        if not quiet or result.status != "pass":
            out.print(result.line(verbose), soft_wrap=True, markup=False, highlight=False)
    if junit is not None:
        write_atomic(junit, junit_xml(checks))
        err.print(f"wrote {junit}", soft_wrap=True)
    failed = {c.status for c in checks}
    passed = sum(c.status == "pass" for c in checks)
    err.print(f"{passed} of {len(checks)} scenario(s) passed", soft_wrap=True)
    if any(c.input_error for c in checks):
        raise typer.Exit(EXIT_USAGE)
    if "error" in failed:
        raise typer.Exit(EXIT_COMPUTE)
    if "fail" in failed:
        raise typer.Exit(EXIT_CHECK)
