"""The ``scp`` command line (also installed as ``sccli``): parse, call the library, render."""

from __future__ import annotations

import inspect
import signal
from typing import Annotated

import typer

from sccli import __version__
from sccli.cli import animate, catalog, check, classify, schema, show, track
from sccli.cli import map as map_cli
from sccli.cli.examples import epilog

app = typer.Typer(
    name="scp",
    help="\b\nFind and classify every singularity a parallel robot meets along a path,\n"
    "and simulate tracking through them with the singularity-consistent method.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
    rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"sccli {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    """Singularities of parallel robots along a path (see the app's help)."""


def command(function, name: str | None = None) -> None:
    """Register a command: its whole first docstring line as the summary `scp --help` shows
    (click would cut it at the first full stop), its examples at the end of its help."""
    name = name or function.__name__
    summary = inspect.getdoc(function).split("\n", 1)[0]
    app.command(name, short_help=summary, epilog=epilog(name))(function)


command(show.show)
command(classify.classify)
command(track.track)
command(track.compare)
command(check.check)
command(map_cli.map_command, "map")
command(animate.animate)
command(catalog.scenarios)
command(catalog.mechanisms)
command(schema.validate)
command(schema.schema)


def main() -> None:
    # A SIGTERM (a CI timeout, `timeout`, kill) unwinds like Ctrl-C, so temporary output
    # files are removed instead of being left behind.
    signal.signal(signal.SIGTERM, _terminate)
    app(prog_name="scp")


def _terminate(signum, frame):
    raise SystemExit(128 + signum)
