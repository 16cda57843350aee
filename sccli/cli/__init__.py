"""The ``scp`` command line (also installed as ``sccli``): parse, call the library, render."""

from __future__ import annotations

import gc
import os
import signal
import warnings
from typing import Annotated

import typer

from sccli import __version__
from sccli.cli.examples import epilog
from sccli.cli.lazy import lazy_app

#: The commands, in the order of ``scp --help``: name -> "module:function". Each module is
#: imported only when its command runs (or shows its help), so ``scp --help`` stays instant.
COMMANDS = {
    "show": "sccli.cli.show:show",
    "classify": "sccli.cli.classify:classify",
    "track": "sccli.cli.track:track",
    "compare": "sccli.cli.track:compare",
    "check": "sccli.cli.check:check",
    "map": "sccli.cli.map:map_command",
    "animate": "sccli.cli.animate:animate",
    "scenarios": "sccli.cli.catalog:scenarios",
    "mechanisms": "sccli.cli.catalog:mechanisms",
    "validate": "sccli.cli.schema:validate",
    "schema": "sccli.cli.schema:schema",
    "sweep": "sccli.cli.sweep:sweep",
}
#: Settings shared by the app and its commands.
SETTINGS = {
    "pretty_exceptions_enable": False,
    "context_settings": {"help_option_names": ["-h", "--help"]},
    "rich_markup_mode": None,
}


def options(name: str, doc: str) -> dict:
    """How a command is registered: its whole first docstring line as the summary `scp --help`
    shows (click would cut it at the first full stop), its examples at the end of its help."""
    return {"short_help": doc.split("\n", 1)[0], "epilog": epilog(name)}


app = lazy_app(
    COMMANDS,
    SETTINGS,
    options,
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


#: Environment defaults of a ``scp`` process (a user's own setting wins). The commands'
#: matrices are small (at most 7 x 7, batched over samples), on which OpenBLAS's worker
#: threads (numpy's BLAS and LAPACK; one per core, started as numpy loads) only spin beside
#: the one thread doing the work, and starting them is most of numpy's import (0.14 s, 0.08 s
#: with one). On the 2-core machine `scp track five_bar_paper` took 0.43 s with them, 0.38 s
#: without; `scp classify five_bar_paper` 0.28 s wall and 0.33 s CPU, 0.23 s and 0.22 s.
#: Dask's worker processes (`scp sweep`) inherit it, one BLAS thread per worker.
ENVIRONMENT = {"OPENBLAS_NUM_THREADS": "1"}


def process_defaults() -> None:
    """Set :data:`ENVIRONMENT` where the user has not; before numpy is first imported (the
    tests and benchmarks call it too, so that they run as a ``scp`` process does)."""
    for name, value in ENVIRONMENT.items():
        os.environ.setdefault(name, value)


def main() -> None:
    process_defaults()
    # No cycle scans while the command's modules load (a few hundred thousand objects, none
    # garbage): the command's loader (sccli.cli.lazy.load) freezes them and turns them back on
    gc.disable()
    # A SIGTERM (a CI timeout, `timeout`, kill) unwinds like Ctrl-C, so temporary output
    # files are removed instead of being left behind.
    signal.signal(signal.SIGTERM, _terminate)
    # numpy's overflow and invalid-value warnings are noise to a user: a run that leaves the
    # finite numbers ends failed (exit 3) and says where
    warnings.simplefilter("ignore", RuntimeWarning)
    try:
        app(prog_name="scp")
    finally:
        # The command is over and its files are written and closed: what is still alive (the
        # imported packages, mostly) is not scanned for reference cycles once more as the
        # interpreter exits (0.03 s of a 0.4 s `scp track`). Cycles made later are collected.
        gc.freeze()
        gc.enable()


def _terminate(signum, frame):
    raise SystemExit(128 + signum)
