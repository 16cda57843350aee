"""The ``scp`` command line (also installed as ``sccli``): parse, call the library, render."""

from __future__ import annotations

import signal
from typing import Annotated

import typer

from sccli import __version__
from sccli.cli.lazy import lazy_app

#: The commands, in the order of ``scp --help``: name -> "module:function". Each module is
#: imported only when its command runs (or shows its help), so ``scp --help`` stays instant.
COMMANDS = {
    "show": "sccli.cli.show:show",
    "classify": "sccli.cli.classify:classify",
    "track": "sccli.cli.track:track",
    "compare": "sccli.cli.track:compare",
    "scenarios": "sccli.cli.catalog:scenarios",
    "mechanisms": "sccli.cli.catalog:mechanisms",
    "map": "sccli.cli.map:map_command",
    "animate": "sccli.cli.animate:animate",
}
#: Settings shared by the app and its commands.
SETTINGS = {
    "add_completion": False,
    "pretty_exceptions_enable": False,
    "context_settings": {"help_option_names": ["-h", "--help"]},
    "rich_markup_mode": None,
}

app = lazy_app(
    COMMANDS,
    SETTINGS,
    name="scp",
    help="\b\nFind and classify every singularity a parallel robot meets along a path,\n"
    "and simulate tracking through them with the singularity-consistent method.",
    no_args_is_help=True,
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


def main() -> None:
    # A SIGTERM (a CI timeout, `timeout`, kill) unwinds like Ctrl-C, so temporary output
    # files are removed instead of being left behind.
    signal.signal(signal.SIGTERM, _terminate)
    app(prog_name="scp")


def _terminate(signum, frame):
    raise SystemExit(128 + signum)
