"""``scp schema`` and ``scp validate``: the scenario format, and checking files against it."""

from pathlib import Path
from typing import Annotated

import typer

from sccli.cli.common import EXIT_USAGE, echo_raw, err, out, output_file, user_errors

#: The schema shipped beside the validators (the modeline of the built-in scenarios names it).
SCHEMA_FILE = Path(__file__).resolve().parent.parent / "spec" / "scenario.schema.json"


def schema_text() -> str:
    """``scp schema``'s output: the JSON Schema of scenario files, as indented JSON."""
    import json

    from sccli.spec import known_mechanisms
    from sccli.spec.schema import scenario_schema

    return json.dumps(scenario_schema(known_mechanisms()), indent=2) + "\n"


def schema(
    out_file: Annotated[
        Path,
        typer.Option("--out", "-o", metavar="FILE", help="Write the schema to FILE, not stdout."),
    ] = None,
) -> None:
    """Print the JSON Schema (draft-07) of scenario files.

    Every field with its type, unit, default and meaning, generated from the table the
    validators use.

    A scenario file that starts with the line
    "# yaml-language-server: $schema=scenario.schema.json" is then completed and checked by
    editors with the YAML language server.
    """
    from sccli.report.files import write_atomic

    text = schema_text()
    if out_file is None:
        echo_raw(text)
        return
    with user_errors():
        output_file(out_file)
    write_atomic(out_file, text)
    err.print(f"wrote {out_file}", soft_wrap=True)


def validate(
    files: Annotated[
        list[str],
        typer.Argument(metavar="FILE...", help="Scenario files or built-in scenario names."),
    ],
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print only the problems.")] = False,
    verbose: Annotated[
        bool,
        typer.Option("--verbose", "-v", help="Say what each valid file describes."),
    ] = False,
) -> None:
    """Check scenario files without computing (exit 0 or 2).

    One line per invalid file, naming the file and the field.

    """
    from sccli.spec import SpecError, load_scenario

    bad = 0
    for name in files:
        try:
            sc_ = load_scenario(name)
        except SpecError as e:
            bad += 1
            out.print(str(e), soft_wrap=True, markup=False)
            continue
        if verbose:
            m = sc_.mechanism
            about = f"{m.name} ({m.kind}, {m.n} chains); {sc_.path.describe()}; {sc_.start_note}"
            out.print(f"{name}: ok: {about}", soft_wrap=True, markup=False)
        elif not quiet:
            out.print(f"{name}: ok", soft_wrap=True, markup=False)
    if bad:
        err.print(f"{bad} of {len(files)} file(s) invalid", soft_wrap=True)
        raise typer.Exit(EXIT_USAGE)
