"""The ``scp`` command line (also installed as ``sccli``): parse, call the library, render."""

from __future__ import annotations

import signal
from typing import Annotated

import typer

from sccli import __version__
from sccli.cli import animate, catalog, classify, show, sweep, track
from sccli.cli import map as map_cli

app = typer.Typer(
    name="scp",
    help="\b\nFind and classify every singularity a parallel robot meets along a path,\n"
    "and simulate tracking through them with the singularity-consistent method.",
    no_args_is_help=True,
    add_completion=False,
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


app.command()(show.show)
app.command()(classify.classify)
app.command()(track.track)
app.command()(track.compare)
app.command()(catalog.scenarios)
app.command()(catalog.mechanisms)
app.command("map")(map_cli.map_command)
app.command()(animate.animate)
app.command()(sweep.sweep)


def main() -> None:
    # A SIGTERM (a CI timeout, `timeout`, kill) unwinds like Ctrl-C, so temporary output
    # files are removed instead of being left behind.
    signal.signal(signal.SIGTERM, _terminate)
    app(prog_name="scp")


def _terminate(signum, frame):
    raise SystemExit(128 + signum)
