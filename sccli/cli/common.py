"""What every command shares: consoles, error handling, the ``--set`` option."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

from sccli.spec import SpecError

# emoji=False: a ":name:" in a file name or message is printed as it is
out = Console(highlight=False, emoji=False)
err = Console(stderr=True, highlight=False, emoji=False)

#: Exit codes (README "Exit codes").
EXIT_OK, EXIT_CHECK, EXIT_USAGE, EXIT_COMPUTE = 0, 1, 2, 3

SetOption = Annotated[
    list[str],
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Override any scenario field, e.g. --set path.angle=120deg "
        "--set start.theta=[0.1,-0.2]. Repeatable; values are read as YAML.",
    ),
]

ScenarioArg = Annotated[
    str,
    typer.Argument(
        metavar="SCENARIO",
        help="A scenario YAML file, or the name of a built-in scenario (see `scp scenarios`).",
        show_default=False,
    ),
]


PlotOption = Annotated[
    bool, typer.Option("--plot", help="Also write the figures of the run into the --out folder.")
]
PlotFormatOption = Annotated[
    str, typer.Option("--plot-format", help="Figure format for --plot: png, svg or pdf.")
]


def check_plot_format(fmt: str, plot: bool = True) -> str:
    """A valid ``--plot-format`` (png, svg, pdf), else a usage error; warns when it is given
    without ``--plot`` (it would do nothing)."""
    from sccli.report.style import FORMATS

    if fmt.lower() not in FORMATS:
        raise SpecError(f"--plot-format: expected one of {', '.join(FORMATS)}, got {fmt!r}")
    if not plot and fmt.lower() != "png":
        err.print(f"warning: --plot-format {fmt} has no effect without --plot", soft_wrap=True)
    return fmt.lower()


def fail(code: int, message: str):
    """Print one clear message to stderr and exit with ``code``."""
    err.print(f"[bold red]error:[/] {escape(message)}", markup=True, soft_wrap=True)
    raise typer.Exit(code)


@contextmanager
def user_errors():
    """Turn bad input (SpecError, bad values) into exit code 2 with its message."""
    try:
        yield
    except SpecError as e:
        fail(EXIT_USAGE, str(e))


def out_path(text) -> Path:
    """Parser of ``--out``: a path; ``''`` and ``'-'`` (standard output) are refused."""
    if isinstance(text, Path):  # a default
        return text
    if not text.strip():
        raise typer.BadParameter("expected a folder or file name, got ''")
    if text.strip() == "-":
        raise typer.BadParameter(
            "'-' (standard output) is not accepted: the outputs are files; name a folder"
            " (use --format json for the summary on standard output)"
        )
    return Path(text)


def _shown(path) -> str:
    """A path for a message: as is, or quoted with escapes when it is not plain printable
    text, cut to 80 characters."""
    text = str(path)
    if not text.isprintable() or text != text.strip():
        text = repr(text)
    return text if len(text) <= 80 else text[:77] + "..."


def output_dir(path, option: str = "--out", files: tuple[str, ...] = ()):
    """The output folder of a command, checked before any computation (exit 2 if unusable);
    ``files`` are the names it will hold (each must not be a folder)."""
    from sccli.report.files import check_output_dir

    try:
        return check_output_dir(path, files)
    except OSError as e:
        raise SpecError(f"{option}: cannot write to {_shown(path)}: {e.strerror or e}") from None
    except ValueError as e:  # a NUL byte, a lone surrogate
        raise SpecError(f"{option}: {_shown(path)} is not a usable path: {e}") from None


def output_file(path, option: str = "--out"):
    """An output file path, checked before any computation (exit 2 if unusable)."""
    from sccli.report.files import check_output_file

    try:
        return check_output_file(path)
    except OSError as e:
        raise SpecError(f"{option}: cannot write {_shown(path)}: {e.strerror or e}") from None
    except ValueError as e:
        raise SpecError(f"{option}: {_shown(path)} is not a usable path: {e}") from None


@contextmanager
def writing(folder):
    """Turn a failed write (a full disk, a file replaced by a folder meanwhile) into exit 3."""
    try:
        yield
    except OSError as e:
        fail(EXIT_COMPUTE, f"cannot write to {_shown(folder)}: {e.strerror or e}")


def echo_raw(text: str) -> None:
    """Write machine-readable text to stdout unchanged (no rich wrapping or markup)."""
    sys.stdout.write(text)
    sys.stdout.flush()


#: ``-f/--format`` of every command with a table.
TABLE_FORMATS = ("table", "json", "csv")


def format_option(formats=TABLE_FORMATS):
    """The ``-f/--format`` option (same flag and wording on every command)."""
    return typer.Option("--format", "-f", help=f"Output format: {', '.join(formats)}.")


def check_format(fmt: str, formats=TABLE_FORMATS) -> str:
    """A valid ``--format`` value, else a usage error."""
    if fmt not in formats:
        raise SpecError(f"--format: expected one of {', '.join(formats)}, got {fmt!r}")
    return fmt


def quiet_option(what: str = "Print only the one-line summary."):
    return typer.Option("--quiet", "-q", help=what)


def verbose_option(what: str):
    return typer.Option("--verbose", "-v", help=what)


def default_folder(name: str):
    """Where a command writes when not told: ``./scp-out/<name>``, the scenario's name made
    one safe path component (:func:`sccli.report.files.safe_name`): a scenario file never
    chooses where files go."""
    from sccli.report.files import safe_name

    return Path("scp-out") / safe_name(name)


def titled(sc_) -> str:
    """The scenario's name in titles (:func:`sccli.report.tables.display_name`)."""
    from sccli.report.tables import display_name

    return display_name(sc_.name, sc_.mechanism.name)


def wrote(paths) -> None:
    """The ``wrote ...`` line of every command: on stderr, so stdout holds only results."""
    err.print(f"wrote {', '.join(map(str, paths))}", soft_wrap=True, markup=False)
